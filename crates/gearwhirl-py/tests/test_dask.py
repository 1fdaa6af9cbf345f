"""Sharded sweeps driven by Dask (dask.distributed LocalCluster, worker processes): the merged
result equals the single-machine run of the same study byte for byte (data, figures), and
every point and the manifest equal it but for wall times and the manifest's command line.

Oracle: the single-machine `gw.run`/`gw.bifurcation` of the same study (exact equality).
Skipped only when dask is not installed and GEARWHIRL_REQUIRE_DASK is unset; scripts/ci-python.sh
installs dask[distributed] and sets GEARWHIRL_REQUIRE_DASK=1 so CI cannot skip it."""

import json
import os
from pathlib import Path

import pytest

import gearwhirl as gw

if os.environ.get("GEARWHIRL_REQUIRE_DASK") == "1":
    import dask.distributed  # noqa: F401  (a missing dask fails the run in CI)
else:
    pytest.importorskip("dask.distributed")

import gearwhirl.dask as gwd
from dask.distributed import Client, LocalCluster

# A 7-point speed sweep and a 3 x 2 map, tiny integrations (20 + 8 revolutions).
STUDY = """
preset = "water-gear-rotor"
title = "dask test"

[integration]
transient_revolutions = 20
recorded_revolutions = 8

[[analysis]]
kind = "bifurcation"
param = "s"
from = 0.5
to = 2.0
steps = 7
signals = ["x_b"]

[[analysis]]
kind = "map"
x = "s"
x_from = 0.5
x_to = 1.5
x_steps = 3
y = "xi_r"
y_from = 0.02
y_to = 0.05
y_steps = 2
"""

TIMES = {"wall_seconds"}


def _files(d: Path):
    return sorted(p.relative_to(d) for p in d.rglob("*") if p.is_file())


def _strip(v):
    if isinstance(v, dict):
        return {k: _strip(x) for k, x in v.items() if k not in TIMES}
    if isinstance(v, list):
        return [_strip(x) for x in v]
    return v


def assert_same_folder(whole: Path, merged: Path) -> int:
    """The oracle comparison of crates/gearwhirl-cli/tests/shard.rs: the same files; data and
    figures identical bytes; JSON identical but for wall times (and the manifest's
    `arguments`). Returns the number of files compared byte for byte."""
    a, b = _files(whole), _files(merged)
    assert a == b
    exact = 0
    for f in a:
        x, y = (whole / f).read_bytes(), (merged / f).read_bytes()
        if f.suffix == ".json":
            x, y = json.loads(x), json.loads(y)
            if f.name == "manifest.json":
                x.pop("arguments", None)
                y.pop("arguments", None)
            assert _strip(x) == _strip(y), f
        else:
            assert x == y, f
            exact += 1
    return exact


@pytest.fixture(scope="module")
def client():
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, Client(cluster) as c:
        yield c


def test_dask_run_equals_single_machine(tmp_path, client):
    whole = tmp_path / "whole"
    # The default thread count, as the merge's (the manifest records it).
    gw.run(STUDY, out=whole)
    seen = []
    r = gwd.run_sharded(
        client, STUDY, shards=3, out=tmp_path / "merged", threads=1,
        shards_dir=tmp_path / "shards", progress=lambda d, t: seen.append((d, t)),
    )
    assert sorted(p.name for p in (tmp_path / "shards").iterdir()) == [
        f"shard-{k}-of-3.json" for k in (1, 2, 3)
    ]
    assert seen == [(1, 3), (2, 3), (3, 3)]
    assert isinstance(r, dict)
    exact = assert_same_folder(whole, tmp_path / "merged")
    # The figures and tables of both analyses were among the exact comparisons.
    assert exact >= 8, exact


def test_dask_bifurcation_equals_single_machine(tmp_path, client):
    sets = {"integration.transient_revolutions": 20, "integration.recorded_revolutions": 8}
    sweep = dict(param="s", from_=0.5, to=2.5, steps=5)
    gw.bifurcation(set=sets, out=tmp_path / "whole", **sweep)
    gwd.run_sharded(
        client, "water-gear-rotor", command="bifurcation", shards=2, set=sets,
        out=tmp_path / "merged", threads=1, **sweep,
    )
    assert assert_same_folder(tmp_path / "whole", tmp_path / "merged") >= 2


def test_dask_bad_input_is_refused(tmp_path, client):
    with pytest.raises(ValueError, match="shards"):
        gwd.run_sharded(client, STUDY, shards=0, out=tmp_path / "x")
    with pytest.raises(ValueError, match="command"):
        gwd.run_sharded(client, STUDY, shards=2, command="simulate", out=tmp_path / "x")
    # Bad study input fails in the worker with the field named, and nothing is merged.
    with pytest.raises(ValueError, match="parameters.radial_clearance_m"):
        gwd.run_sharded(
            client, STUDY, shards=2, out=tmp_path / "bad",
            set={"parameters.radial_clearance_m": -1.0},
        )
    assert not (tmp_path / "bad").exists()


def test_dask_example_script_runs(tmp_path):
    """examples/python/dask_sweep.py (quick form: 13 points, 3 shards on its own LocalCluster)
    writes the merged sweep; its CSV equals a single-machine run of the same quick study."""
    import subprocess
    import sys

    root = Path(__file__).resolve().parents[3]
    out = tmp_path / "example"
    env = dict(os.environ, GEARWHIRL_EXAMPLE_QUICK="1")
    p = subprocess.run(
        [sys.executable, str(root / "examples" / "python" / "dask_sweep.py"), "--shards", "3",
         "--out", str(out)],
        capture_output=True, text=True, env=env, cwd=tmp_path, timeout=600,
    )
    assert p.returncode == 0, p.stderr[-2000:]
    assert "merged 3 shards" in p.stdout
    text = (root / "examples" / "quick-speed-sweep.toml").read_text().replace(
        "steps = 121", "steps = 13"
    )
    gw.run(text, out=tmp_path / "whole", set={
        "integration.transient_revolutions": 20, "integration.recorded_revolutions": 8,
    })
    for f in ["bifurcation-s.csv", "bifurcation-s.npy", "bifurcation-s.png"]:
        assert (out / f).read_bytes() == (tmp_path / "whole" / f).read_bytes(), f
