#!/usr/bin/env bash
# The test command (README "Tests"): Rust unit and integration tests, the header check, the C
# harness (plain and under valgrind memcheck), the host bindings (C# under Mono, Python ctypes)
# and the fuzz smoke run: one command runs everything.
set -euo pipefail
cd "$(dirname "$0")/.."

# What the tests need, checked first, so a missing tool is named rather than found as a failing
# test half an hour in. Hosts (mcs, mono, python3) may be missing unless APPG_REQUIRE_HOSTS=1;
# cargo-fuzz is installed by fuzz/smoke.sh. Debian/Ubuntu: .ci/run installs them all.
missing=()
for tool in cargo gcc g++ valgrind; do
    command -v "$tool" >/dev/null || missing+=("$tool")
done
hosts=()
for tool in mcs mono python3; do
    command -v "$tool" >/dev/null || hosts+=("$tool")
done
if [ "${APPG_REQUIRE_HOSTS:-0}" = 1 ]; then
    missing+=("${hosts[@]}")
elif [ ${#hosts[@]} -gt 0 ]; then
    echo "test.sh: ${hosts[*]} not found: their host binding tests are skipped" >&2
fi
if [ ${#missing[@]} -gt 0 ]; then
    echo "test.sh: missing ${missing[*]}; install them (Debian/Ubuntu: apt-get install build-essential valgrind mono-mcs mono-runtime python3; Rust: rustup.rs), or run .ci/run, which does" >&2
    exit 2
fi
free_kb=$(df -Pk . | awk 'NR == 2 {print $4}')
if [ "${free_kb:-0}" -lt $((7 * 1024 * 1024)) ]; then
    echo "test.sh: under 7 GB free here; the debug, release and fuzz builds need about that much" >&2
fi

# `cargo test` includes tests/hosts.rs: the C# binding under mono (+ its valgrind run) and the Python
# binding (plain and under valgrind); without mcs/mono/python3 they skip unless APPG_REQUIRE_HOSTS=1.
cargo test

# Bounded fuzz smoke run of the parsers and mesh construction (fuzz/smoke.sh; a long run takes a
# larger number of seconds per target). Found crashes are kept as regression inputs.
bash fuzz/smoke.sh "${APPG_FUZZ_SECONDS:-20}"
