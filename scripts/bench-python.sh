#!/usr/bin/env bash
# Python vs command line on the same sweep: the seed-000 speed sweep of
# examples/quick-speed-sweep.toml (121 speed ratios) with 40 + 10 revolutions per point,
# timed interleaved N times (default 7). Prints the medians of the whole processes and of the
# call inside Python (without the interpreter's start-up and `import gearwhirl`, ~0.2 s).
# Needs the release CLI and gearwhirl importable by $PY (default: the ci-python.sh venv).
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-7}
bin=target/release/gearwhirl
py=${PY:-${GEARWHIRL_PY_VENV:-/tmp/gearwhirl-py-venv}/bin/python}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sets=(--set integration.transient_revolutions=40 --set integration.recorded_revolutions=10)
for k in $(seq "$n"); do
  rm -rf "$tmp/cli" "$tmp/py"
  s=$(date +%s.%N)
  "$bin" bifurcation --param s --from 0.1 --to 6.1 --steps 121 "${sets[@]}" --out "$tmp/cli" \
    --json > "$tmp/cli.json" 2>/dev/null
  e=$(date +%s.%N)
  echo "cli $(echo "$e - $s" | bc)" >> "$tmp/times"
  s=$(date +%s.%N)
  "$py" - "$tmp/py" >> "$tmp/times" 2>/dev/null <<'PY'
import sys, time
import gearwhirl as gw
t = time.perf_counter()
gw.bifurcation(param="s", from_=0.1, to=6.1, steps=121, out=sys.argv[1],
               set={"integration.transient_revolutions": 40,
                    "integration.recorded_revolutions": 10})
print("call", time.perf_counter() - t)
PY
  e=$(date +%s.%N)
  echo "python $(echo "$e - $s" | bc)" >> "$tmp/times"
done
python3 - "$tmp/times" <<'PY'
import statistics, sys
t = {}
for line in open(sys.argv[1]):
    k, v = line.split()
    t.setdefault(k, []).append(float(v))
cli, proc, call = (statistics.median(t[k]) for k in ("cli", "python", "call"))
print(f"{len(t['cli'])} runs, medians: CLI {cli:.3f} s, Python process {proc:.3f} s "
      f"({100 * (proc / cli - 1):+.1f} %), Python call {call:.3f} s ({100 * (call / cli - 1):+.1f} %)")
PY
