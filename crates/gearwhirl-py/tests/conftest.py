"""Shared helpers: the `gearwhirl` binary to compare with, and an exact comparison."""

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[3]
# Tiny studies: a transient of 20 revolutions and 8 recorded ones.
TINY = {"integration.transient_revolutions": 20, "integration.recorded_revolutions": 8}
# Keys that are timings, not results.
TIMINGS = {"wall_seconds", "seconds_per_step"}


def cli_binary() -> Path:
    b = Path(os.environ.get("GEARWHIRL_BIN", ROOT / "target" / "release" / "gearwhirl"))
    if not b.exists():
        pytest.skip(f"no gearwhirl binary at {b} (cargo build --release -p gearwhirl-cli)")
    return b


def cli_json(*args: str, sets=None):
    """The `--json` summary of `gearwhirl ARGS --set k=v ...`."""
    cmd = [str(cli_binary()), *args, "--json"]
    for k, v in (sets or {}).items():
        cmd += ["--set", f"{k}={v}"]
    p = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return json.loads(p.stdout.strip().splitlines()[-1])


def _bits(x) -> str:
    return "nan" if x is None or (isinstance(x, float) and math.isnan(x)) else float(x).hex()


def assert_same(py, cli, path="$"):
    """`py` (a gearwhirl result) equals `cli` (the CLI's JSON) bit for bit on numbers,
    ignoring timings; arrays are compared with the JSON lists they come from."""
    if isinstance(cli, dict):
        assert isinstance(py, dict), path
        want = {k for k in cli if k not in TIMINGS}
        got = {k for k in py if k not in TIMINGS}
        assert want <= got, (path, want - got)
        for k in want:
            assert_same(py[k], cli[k], f"{path}.{k}")
    elif isinstance(cli, np.ndarray):
        assert isinstance(py, np.ndarray) and py.dtype == cli.dtype, path
        assert py.shape == cli.shape and py.tobytes() == cli.tobytes(), path
    elif isinstance(cli, list) and isinstance(py, np.ndarray):
        flat = np.asarray(cli, dtype=object).ravel().tolist() if py.ndim == 2 else cli
        assert py.size == len(flat), path
        if py.dtype == np.int64:
            assert py.tolist() == flat, path
        else:
            assert py.dtype == np.float64, path
            assert [_bits(x) for x in py.ravel().tolist()] == [_bits(x) for x in flat], path
    elif isinstance(cli, list):
        assert isinstance(py, list) and len(py) == len(cli), path
        for k, (a, b) in enumerate(zip(py, cli)):
            assert_same(a, b, f"{path}[{k}]")
    elif isinstance(cli, float):
        assert isinstance(py, float) and _bits(py) == _bits(cli), (path, py, cli)
    else:
        assert type(py) is type(cli) and py == cli, (path, py, cli)
