#!/usr/bin/env bash
# W1 yardstick: one seed-000 point (plain RK4, Δτ = π/300, 900 revolutions, x_b at the last 100
# revolutions) in C (gcc -O3 -march=native) and in gearwhirl; prints the median wall times of
# N runs each, their ratio, and the largest difference of the printed section values.
# Usage: scripts/bench-w1.sh [N=7] [s=1.0]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-7}
s=${2:-1.0}
bench_c=../shared/bench/seed000_c/seed000.c
[ -f "$bench_c" ] || { echo "missing $bench_c" >&2; exit 1; }
tmp=$(mktemp -d)
gcc -O3 -march=native -o "$tmp/seed000" "$bench_c" -lm
cargo build --release --quiet -p gearwhirl --example w1
median() { python3 -c 'import sys,statistics; print(statistics.median(float(x) for x in sys.argv[1:]))' "$@"; }
tc=(); tr=()
for _ in $(seq "$n"); do
  a=$(date +%s.%N); "$tmp/seed000" "$s" > "$tmp/c.txt"; b=$(date +%s.%N)
  tc+=("$(python3 -c "print($b-$a)")")
  a=$(date +%s.%N); ./target/release/examples/w1 "$s" > "$tmp/r.txt" 2>/dev/null; b=$(date +%s.%N)
  tr+=("$(python3 -c "print($b-$a)")")
done
mc=$(median "${tc[@]}"); mr=$(median "${tr[@]}")
diff=$(paste <(tail -n +2 "$tmp/c.txt") "$tmp/r.txt" | awk '{d=$2-$4; if(d<0)d=-d; if(d>m)m=d} END{printf "%.3e", m}')
echo "W1 s=$s: C median ${mc} s, gearwhirl median ${mr} s, ratio $(python3 -c "print(round($mr/$mc,3))"), max |Δx_b| = $diff"
rm -rf "$tmp"
