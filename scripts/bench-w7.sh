#!/usr/bin/env bash
# W7 yardstick (shared/bench/README.md): the Grassberger–Procaccia correlation sum of the first
# 60 000 Lorenz x values (m = 4, delay 19, Theiler window 100) by the single-thread all-pairs C
# program gp.c (gcc -O3 -march=native) and by the whole `gearwhirl dimension` process, run
# interleaved N times each; prints the median wall and CPU (user + sys) times, the ratios, and
# checks that gearwhirl's 32 counts equal the C program's. Also times `lyapunov --data` (default
# delay, Rosenstein) at 20 000 and 60 000 samples, whose cost must grow like N, not N².
# Usage: scripts/bench-w7.sh [N=5] [THREADS=2]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-5}
threads=${2:-2}
bench=../shared/bench
[ -f "$bench/gp_c/gp.c" ] || { echo "missing $bench/gp_c/gp.c" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
gcc -O3 -march=native -o "$tmp/gp" "$bench/gp_c/gp.c" -lm
python3 "$bench/lorenz_data.py" "$tmp/lorenz_x.txt" > /dev/null
{ echo x; head -n 60000 "$tmp/lorenz_x.txt"; } > "$tmp/lorenz60k.csv"
{ echo x; head -n 20000 "$tmp/lorenz_x.txt"; } > "$tmp/lorenz20k.csv"
cargo build --release --quiet -p gearwhirl-cli
gw=./target/release/gearwhirl
w7=(dimension --data "$tmp/lorenz60k.csv" --column x --embedding 4 --delay 19 --theiler 100 --json)
timed() { # label, command...: appends "wall cpu" to $tmp/<label>
  local label=$1; shift
  /usr/bin/time -f "%e %U %S" -a -o "$tmp/$label" "$@" > "$tmp/$label.out" 2> /dev/null
}
for _ in $(seq "$n"); do
  timed c "$tmp/gp" "$tmp/lorenz_x.txt" 60000 100 19
  timed w7 "$gw" "${w7[@]}" --radii 0.1:0.5:32 --threads "$threads"
  timed default "$gw" "${w7[@]}" --threads "$threads"
  timed w7_1thread "$gw" "${w7[@]}" --radii 0.1:0.5:32 --threads 1
  timed lyap20k "$gw" lyapunov --data "$tmp/lorenz20k.csv" --column x --sample-interval 0.01 --json --threads "$threads"
  timed lyap60k "$gw" lyapunov --data "$tmp/lorenz60k.csv" --column x --sample-interval 0.01 --json --threads "$threads"
done
python3 - "$tmp" <<'PY'
import json, statistics, sys
tmp = sys.argv[1]
def med(label):
    rows = [l.split() for l in open(f"{tmp}/{label}") if l.strip() and l[0].isdigit()]
    return (statistics.median(float(r[0]) for r in rows),
            statistics.median(float(r[1]) + float(r[2]) for r in rows), len(rows))
c = med("c")
print(f"C gp.c (1 thread, all pairs): wall {c[0]:.3f} s, CPU {c[1]:.3f} s (median of {c[2]})")
for label, what in [("w7", "--radii 0.1:0.5:32"), ("default", "default radii 0.01:1:32"),
                    ("w7_1thread", "--radii 0.1:0.5:32 --threads 1")]:
    w, u, k = med(label)
    print(f"gearwhirl dimension {what}: wall {w:.3f} s, CPU {u:.3f} s -> {c[0] / w:.1f}x faster (wall)")
for label in ["lyap20k", "lyap60k"]:
    w, u, k = med(label)
    print(f"gearwhirl lyapunov --data {label[4:]}: wall {w:.3f} s, CPU {u:.3f} s")
counts = [int(l.split()[3]) for l in open(f"{tmp}/c.out") if l[0].isdigit()]
ours = json.load(open(f"{tmp}/w7.out"))["counts"]
print("counts identical to gp.c:", counts == ours)
PY
uptime
