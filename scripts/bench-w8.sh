#!/usr/bin/env bash
# W8 yardstick: Lorenz Lyapunov exponents (RK4 dt = 0.01 from (1, 1, 1), 1 000 transient steps of
# the state alone, T = 10^4, tangent vectors renormalised every step), the largest exponent (one
# tangent vector) and the spectrum (QR), in C (gcc -O3 -march=native) and with
# `gearwhirl lyapunov --preset lorenz [--spectrum]`, whole process. Runs C and gearwhirl
# interleaved, N times each, and prints the median wall (ns clock) and user (/usr/bin/time) times,
# their ratios and the exponents of both. The median of a loaded machine is still noisy: note
# the uptime it prints.
#
# The stock C build contracts multiply-adds into FMA instructions, so its trajectory differs from
# ours at rounding level and, the flow being chaotic, its exponents agree with ours only to the
# finite-T scatter (~1e-3). A second C build with -ffp-contract=off does the same arithmetic as
# gearwhirl; the script prints the largest difference of the exponents against it (~1e-13).
# Usage: scripts/bench-w8.sh [N=7]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-7}
bench_c=../shared/bench/lyap_c/lorenz_lyap.c
[ -f "$bench_c" ] || { echo "missing $bench_c" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
gcc -O3 -march=native -o "$tmp/lorenz_lyap" "$bench_c" -lm
# The same program printing 17 digits, without FMA contraction (for the agreement check only).
sed 's/%\.6f/%.17g/' "$bench_c" > "$tmp/lorenz_lyap17.c"
gcc -O3 -march=native -ffp-contract=off -o "$tmp/lorenz_lyap17" "$tmp/lorenz_lyap17.c" -lm
cargo build --release --quiet -p gearwhirl-cli
gw=./target/release/gearwhirl
keys=(--preset lorenz --set integration.time_step=0.01 --set integration.transient_time=10
      --set integration.duration=10000 --set lyapunov.renormalisation_interval=1 --json)
echo "uptime: $(uptime)"
median() { python3 -c 'import sys,statistics; print(statistics.median(float(x) for x in sys.argv[1:]))' "$@"; }
for mode in mle spectrum; do
  flag=(); [ "$mode" = spectrum ] && flag=(--spectrum)
  cw=(); cu=(); gwall=(); guser=()
  for _ in $(seq "$n"); do
    # Wall time to the nanosecond from `date` around the process; user time from /usr/bin/time
    # (10 ms resolution).
    a=$(date +%s%N)
    /usr/bin/time -f "%e %U" -o "$tmp/t" "$tmp/lorenz_lyap" "$mode" > "$tmp/c.txt"
    b=$(date +%s%N); read -r _ u < "$tmp/t"
    cw+=("$(python3 -c "print(($b-$a)/1e9)")"); cu+=("$u")
    a=$(date +%s%N)
    /usr/bin/time -f "%e %U" -o "$tmp/t" "$gw" lyapunov "${flag[@]}" "${keys[@]}" > "$tmp/g.json"
    b=$(date +%s%N); read -r _ u < "$tmp/t"
    gwall+=("$(python3 -c "print(($b-$a)/1e9)")"); guser+=("$u")
  done
  "$tmp/lorenz_lyap17" "$mode" > "$tmp/c17.txt"
  mcw=$(median "${cw[@]}"); mcu=$(median "${cu[@]}"); mgw=$(median "${gwall[@]}"); mgu=$(median "${guser[@]}")
  python3 - "$mode" "$tmp/c.txt" "$tmp/c17.txt" "$tmp/g.json" "$mcw" "$mcu" "$mgw" "$mgu" <<'PY'
import json, sys
mode, c_txt, c17_txt, g_json = sys.argv[1:5]
mcw, mcu, mgw, mgu = map(float, sys.argv[5:9])
c = [float(v) for v in open(c_txt).read().split(":")[1].split()]
c17 = [float(v) for v in open(c17_txt).read().split(":")[1].split()]
g = json.load(open(g_json))
ours = g["spectrum"] if mode == "spectrum" else [g["mle"]]
ratio = lambda a, b: a / b if b > 0 else float("nan")
print(f"W8 {mode}: C median {mcw:.3f} s wall ({mcu:.3f} s user), gearwhirl {mgw:.3f} s wall "
      f"({mgu:.3f} s user); ratio wall {ratio(mgw, mcw):.2f}, user {ratio(mgu, mcu):.2f}")
print(f"  C (stock, FMA):            {' '.join(f'{v:.6f}' for v in c)}")
print(f"  C (-ffp-contract=off):     {' '.join(f'{v:.15f}' for v in c17)}")
print(f"  gearwhirl:                 {' '.join(f'{v:.15f}' for v in ours)}")
print(f"  max |gearwhirl - C no-FMA| = {max(abs(a - b) for a, b in zip(ours, c17)):.3e}; "
      f"max |gearwhirl - C stock| = {max(abs(a - b) for a, b in zip(ours, c)):.3e}")
PY
done
