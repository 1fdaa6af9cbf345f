#!/usr/bin/env bash
# Builds the Python module (crates/gearwhirl-py) as a wheel, installs it in a fresh venv and
# runs its pytest suite against the release `gearwhirl` binary.
#
# Cost: the wheel is built into the workspace's target/ (the py crate is its own Cargo workspace
# but shares CARGO_TARGET_DIR and the workspace's locked versions; gearwhirl-cli's Cargo.toml
# aligns the features of the shared dependencies), so after .ci/run's builds the shared
# registry crates are reused; gearwhirl itself is compiled again (cargo hashes a path package
# relative to its workspace root). Not `--locked`: when the library gains a dependency, cargo
# adds just that package to crates/gearwhirl-py/Cargo.lock instead of failing (commit the
# update).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
export CARGO_TERM_COLOR=never
export CARGO_TARGET_DIR="$root/target"
venv=${GEARWHIRL_PY_VENV:-/tmp/gearwhirl-py-venv}
wheels=$(mktemp -d)
trap 'rm -rf "$wheels"' EXIT
start=$SECONDS

echo "== python venv ($venv): maturin, pytest, numpy, dask[distributed]"
python3 -m venv "$venv"
"$venv/bin/pip" install -q --disable-pip-version-check "maturin>=1.5,<2" pytest numpy \
  "dask[distributed]"

echo "== cargo fmt / clippy of the Python crate (its own workspace: not covered by --workspace)"
cargo fmt --manifest-path crates/gearwhirl-py/Cargo.toml -- --check
(cd crates/gearwhirl-py && cargo clippy --all-targets -- -D warnings)

echo "== the CLI the tests compare with (a no-op after .ci/run's release build)"
cargo build --release -p gearwhirl-cli

# The library is compiled in 16 code units here (not 1): quicker on 2 cores, and the numbers do
# not depend on it (no fast-math; the parity tests compare with the release CLI bit for bit).
# Wheels for use (README) and scripts/bench-python.sh build with the plain release profile.
echo "== wheel (maturin build --release, the library in 16 code units)"
(cd crates/gearwhirl-py && "$venv/bin/maturin" build --release -o "$wheels" \
  -i "$venv/bin/python" --config 'profile.release.package.gearwhirl.codegen-units=16')
"$venv/bin/pip" install -q --disable-pip-version-check --force-reinstall "$wheels"/gearwhirl-*.whl

echo "== pytest"
# From the tests folder, so `import gearwhirl` is the installed wheel, not the source tree.
(cd crates/gearwhirl-py/tests &&
  GEARWHIRL_BIN="$root/target/release/gearwhirl" GEARWHIRL_REQUIRE_DASK=1 \
    "$venv/bin/python" -m pytest -q -p no:cacheprovider .)
echo "ci-python: $((SECONDS - start)) s"
