#!/usr/bin/env bash
# W9 (issue 7): the seed-001 frequency–amplitude workload, the whole process:
#   gearwhirl response --preset backlash-gear-pair --param pinion_speed_rpm --from 8000 --to 18000
#     --steps 11 --set newmark.steps_per_mesh_period=80 --json
# torque 10 N·m (the default), 0.03 s simulated per point (the default), statistics over the last
# 40 % (the default), full Newton per step with contact switches located, up and then down with
# continuation: 22 points, about 287 000 Newmark steps. Runs it N times and prints the median and
# minimum wall time, the Newmark step count, the cost per step and the failures (must be 0). The
# issue's reference point: a straightforward numpy/scipy implementation needs about 100 s.
# Usage: scripts/bench-w9.sh [N=7] [extra --set arguments…]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-7}
shift || true
cargo build --release --quiet -p gearwhirl-cli
python3 - "$n" target/release/gearwhirl "$@" <<'PY'
import json, statistics, subprocess, sys, time
n, gw, extra = int(sys.argv[1]), sys.argv[2], sys.argv[3:]
cmd = [gw, "response", "--preset", "backlash-gear-pair", "--param", "pinion_speed_rpm",
       "--from", "8000", "--to", "18000", "--steps", "11",
       "--set", "newmark.steps_per_mesh_period=80", "--json", *extra]
subprocess.run(cmd, check=True, capture_output=True)  # warm-up
walls, out = [], None
for _ in range(n):
    t = time.perf_counter()
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    walls.append(time.perf_counter() - t)
d = json.loads(out)
steps = d["newmark_steps"]
med = statistics.median(walls)
sep = max(p.get("separation_fraction") or 0.0 for p in d["points"])
print(f"W9, {n} runs: median {med:.3f} s (min {min(walls):.3f} s) whole process; "
      f"{steps} Newmark steps, {1e6 * med / steps:.2f} µs per step; {len(d['points'])} points, "
      f"{d['failures']} failed; largest separation fraction {sep:.3f}; "
      f"{100.0 / med:.0f}× the 100 s numpy/scipy figure")
PY
