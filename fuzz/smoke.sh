#!/usr/bin/env bash
# Bounded fuzz run of every target, seeded from fuzz/seeds/<target>/.
# Inputs that crash, leak, run out of memory or time out are copied to
# fuzz/regressions/<target>/, which `cargo test` replays (tests/fuzz_regressions.rs). Slow inputs
# (libFuzzer's slow-unit, under the timeout: e.g. 1e-3 mm layers on a whole tube) are listed only.
#
# Usage: fuzz/smoke.sh [SECONDS_PER_TARGET]   (default 25: 4 targets, about 100 s of fuzzing)
#        fuzz/smoke.sh 3600                    (a long run)
# Exit status 1 when a target found something.
set -uo pipefail
cd "$(dirname "$0")"
seconds="${1:-25}"

command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
# cargo-fuzz needs nightly flags (-Zsanitizer); without a nightly toolchain, let the stable
# compiler accept them.
if rustup toolchain list 2>/dev/null | grep -q '^nightly'; then
    fuzz=(cargo +nightly fuzz)
else
    export RUSTC_BOOTSTRAP=1
    fuzz=(cargo fuzz)
fi

"${fuzz[@]}" build || exit 2
found=0
for target in $("${fuzz[@]}" list); do
    mkdir -p "corpus/$target" "artifacts/$target" "regressions/$target"
    cp -n seeds/"$target"/* "corpus/$target/" 2>/dev/null
    log="artifacts/$target/last-run.log"
    "${fuzz[@]}" run "$target" "corpus/$target" -- \
        -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
        >"$log" 2>&1
    status=$?
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
    for slow in artifacts/"$target"/slow-unit-*; do
        [ -e "$slow" ] && echo "  $target: slow input (not a failure) $slow"
    done
    for crash in artifacts/"$target"/{crash,leak,oom,timeout}-*; do
        [ -e "$crash" ] || continue
        cp "$crash" "regressions/$target/"
        echo "  $target: kept $(basename "$crash") in fuzz/regressions/$target/"
        found=1
    done
    if [ "$status" -ne 0 ]; then
        found=1
        grep -m1 -A12 -E '^(thread .* panicked|==[0-9]+==ERROR)' "$log" | sed 's/^/    /'
    fi
    echo "$target: ${runs:-?} executions in ${seconds} s, exit $status, corpus $(ls "corpus/$target" | wc -l) inputs"
done
exit "$found"
