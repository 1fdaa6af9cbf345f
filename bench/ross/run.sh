#!/usr/bin/env bash
# ROSS 2.3 against gearwhirl on the Raimondi-Boyd and two-axial-groove cases (see README.md).
# Creates bench/ross/.venv (gitignored), installs ross-rotordynamics 2.3 (plotly < 6: ROSS
# 2.3's plot theme uses `scattermapbox`, which plotly 6 removed, so `import ross` fails with
# a newer plotly), builds the gearwhirl CLI in release mode and runs ross_bench.py.
# Usage: bench/ross/run.sh [--skip-ross] [--quick]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import ross" >/dev/null 2>&1; then
    "$venv/bin/pip" install --quiet "ross-rotordynamics==2.3.*" "plotly<6"
fi
(cd "$root" && cargo build --release -p gearwhirl-cli)
cd "$here"
exec "$venv/bin/python" -W ignore ross_bench.py --gearwhirl "$root/target/release/gearwhirl" "$@"
