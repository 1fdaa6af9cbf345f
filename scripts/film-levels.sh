#!/usr/bin/env bash
# The seed-000 speed sweep at film Levels 0, 1 and 2 (examples/seed000-film-levels.toml) and
# their comparison on one sheet (scripts/film-levels.py): OUT/film-levels.png, OUT/film-levels.md.
#
#   scripts/film-levels.sh [OUT]      (default gearwhirl-out/film-levels; about 15-25 min on 2
#                                      cores, almost all of it Level 2; --resume continues)
#
# Builds the release CLI, runs the three sweeps, and draws with numpy + matplotlib from a venv
# (bench/.venv-plot, gitignored: created and filled here).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/gearwhirl-out/film-levels}
cd "$root"
cargo build --release -p gearwhirl-cli
for level in short-capone level-1 level-2; do
    echo "== $level"
    start=$SECONDS
    target/release/gearwhirl run examples/seed000-film-levels.toml \
        --set model.film_law=$level --resume --out "$out/$level"
    echo "$level: $((SECONDS - start)) s"
done
venv=$root/bench/.venv-plot
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/python" -c "import numpy, matplotlib" 2>/dev/null ||
    "$venv/bin/pip" install -q --disable-pip-version-check numpy matplotlib
"$venv/bin/python" scripts/film-levels.py "$out"
