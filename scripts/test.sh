#!/usr/bin/env bash
# The test command (README "Tests"): Rust unit and integration tests, the header check, the C
# harness (plain and under valgrind memcheck), the host bindings (C# under Mono, Python ctypes)
# and the fuzz smoke run: one command runs everything.
set -euo pipefail
cd "$(dirname "$0")/.."

# `cargo test` includes tests/hosts.rs: the C# binding under mono (+ its valgrind run) and the Python
# binding (plain and under valgrind); without mcs/mono/python3 they skip unless APPG_REQUIRE_HOSTS=1.
cargo test

# Bounded fuzz smoke run of the parsers and mesh construction (fuzz/smoke.sh; a long run takes a
# larger number of seconds per target). Found crashes are kept as regression inputs.
bash fuzz/smoke.sh "${APPG_FUZZ_SECONDS:-20}"
