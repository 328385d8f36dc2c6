#!/usr/bin/env bash
# The test command (README "Tests"): Rust unit and integration tests, the header check, the C
# harness (plain and under valgrind memcheck). Hosts' tests (C#, Python) and the fuzz smoke run
# are appended here by their owners so that one command runs everything.
set -euo pipefail
cd "$(dirname "$0")/.."

# `cargo test` includes tests/hosts.rs: the C# binding under mono (+ its valgrind run) and the Python
# binding (plain and under valgrind); without mcs/mono/python3 they skip unless APPG_REQUIRE_HOSTS=1.
cargo test
