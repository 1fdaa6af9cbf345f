#!/usr/bin/env bash
# Fuzzes gearwhirl's readers: runs every cargo-fuzz target in fuzz/ for SECONDS each (default 60).
#
#   scripts/fuzz.sh [SECONDS]          e.g. scripts/fuzz.sh 300
#   FUZZ_TARGETS="csv_series npy_series" scripts/fuzz.sh 30    (a subset)
#
# Needs the nightly toolchain; installs cargo-fuzz (`cargo install cargo-fuzz --locked`) if it
# is missing. Each target starts
# from its seeds (fuzz/seeds/TARGET: the example studies, small CSV/NPY/shard files) and the
# corpus it grew before (fuzz/corpus/TARGET, not committed); a crash leaves its input in
# fuzz/artifacts/TARGET/ (reproduce with `cargo +nightly fuzz run TARGET FILE`). Limits: 2 GB of
# memory and 10 s per input (more is a hang). Prints per target its seconds, executions and
# outcome; exits 1 if any target crashed. Builds into fuzz/target (its own workspace).
set -uo pipefail
secs=${1:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
targets=${FUZZ_TARGETS:-"study_toml set_override csv_series npy_series shard_file"}
mkdir -p fuzz/logs
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    echo "== installing cargo-fuzz (cargo install cargo-fuzz --locked)"
    cargo install cargo-fuzz --locked || exit 1
fi
cargo +nightly fuzz build --fuzz-dir fuzz || exit 1
failed=0
summary=""
for t in $targets; do
    mkdir -p "fuzz/corpus/$t"
    log="fuzz/logs/$t.log"
    cargo +nightly fuzz run --fuzz-dir fuzz "$t" "fuzz/corpus/$t" "fuzz/seeds/$t" -- \
        -max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 >"$log" 2>&1
    rc=$?
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
    took=$(grep -o 'Done [0-9]* runs in [0-9]* second' "$log" | grep -o 'in [0-9]*' | grep -o '[0-9]*' | tail -1)
    if [ "$rc" -eq 0 ]; then outcome="no crash"; else outcome="CRASH (rc $rc, see $log and fuzz/artifacts/$t/)"; failed=1; fi
    summary+=$(printf '%-14s %6ss %12s execs  %s' "$t" "${took:-?}" "${runs:-?}" "$outcome")$'\n'
done
printf '\ntarget          seconds   executions  outcome\n%s' "$summary"
exit $failed
