#!/usr/bin/env bash
# W1 yardstick: one seed-000 point (plain RK4, Δτ = π/300, 900 revolutions, x_b at the last 100
# revolutions), the whole process: `gearwhirl simulate --set model.speed_ratio=S --set
# integration.method=rk4-plain --json` (error probe every 64 steps, the default) against the C
# program `shared/bench/seed000_c/seed000.c` (gcc -O3 -march=native). Runs the two interleaved
# N times each and prints the median and minimum wall times, their ratios, and the largest
# difference of the printed section values.
# Usage: scripts/bench-w1.sh [N=15] [s=1.0]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-15}
s=${2:-1.0}
bench_c=../shared/bench/seed000_c/seed000.c
[ -f "$bench_c" ] || { echo "missing $bench_c" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
gcc -O3 -march=native -o "$tmp/seed000" "$bench_c" -lm
cargo build --release --quiet -p gearwhirl-cli
python3 - "$n" "$s" "$tmp/seed000" target/release/gearwhirl <<'PY'
import json, statistics, subprocess, sys, time
n, s, c_bin, gw = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4]
c_cmd = [c_bin, s]
gw_cmd = [gw, "simulate", "--set", f"model.speed_ratio={s}",
          "--set", "integration.method=rk4-plain", "--json"]
def run(cmd):
    t = time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return time.perf_counter() - t, out
for cmd in (c_cmd, gw_cmd):  # warm-up (page cache, CPU frequency)
    run(cmd)
tc, tg = [], []
for _ in range(n):
    t, c_out = run(c_cmd); tc.append(t)
    t, g_out = run(gw_cmd); tg.append(t)
c_xb = [float(l.split()[1]) for l in c_out.splitlines() if l and not l.startswith("#")]
g_xb = json.loads(g_out)["poincare"]["x_b"]
diff = max(abs(a - b) for a, b in zip(c_xb, g_xb))
mc, mg = statistics.median(tc), statistics.median(tg)
print(f"W1 s={s}, {n} interleaved runs: C median {mc:.4f} s (min {min(tc):.4f}), "
      f"gearwhirl median {mg:.4f} s (min {min(tg):.4f}); ratio {mg / mc:.3f} (median), "
      f"{min(tg) / min(tc):.3f} (min); max |Δx_b| = {diff:.2e} over {len(c_xb)} section points")
PY
