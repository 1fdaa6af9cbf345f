"""Arrays have the documented shapes and dtypes; progress and interruption."""

import numpy as np
import pytest

import gearwhirl as gw
from conftest import TINY

SECTION = ["x_b", "y_b", "x_g", "y_g", "x_r", "y_r"]


def test_simulate_section_and_series():
    r = gw.simulate(set=TINY)
    for k in SECTION:
        a = r["poincare"][k]
        assert a.dtype == np.float64 and a.shape == (8,), k
    s = r["series"]
    n = s["tau"].shape[0]
    assert n > 8 * 100
    for k, a in s.items():
        assert a.dtype == np.float64 and a.shape == (n,), k


def test_bifurcation_diagram_long_format(tmp_path):
    r = gw.bifurcation(param="s", from_=0.5, to=1.5, steps=3, set=TINY, out=tmp_path)
    assert r["values"].shape == (3,) and r["values"].dtype == np.float64
    d = r["diagram"]
    assert set(d) == {"value", *SECTION}
    assert all(a.shape == (24,) and a.dtype == np.float64 for a in d.values())
    assert np.array_equal(np.unique(d["value"]), r["values"])


def test_dimension_and_lyapunov_arrays():
    d = gw.dimension(set=TINY)
    n = d["radii"].shape[0]
    assert d["correlation_sum"].shape == (n,) and d["correlation_sum"].dtype == np.float64
    assert d["counts"].dtype == np.int64
    assert d["local_slopes"].ndim == 2 and d["local_slopes"].shape[1] == 2
    lyap = gw.spectrum(set=TINY)
    assert lyap["spectrum"].shape == (18,) and lyap["spectrum"].dtype == np.float64
    assert isinstance(lyap["mle"], float)


def test_bearing_and_equilibrium_arrays():
    b = gw.bearing()
    assert b["stiffness"].shape == (2, 2) and b["damping"].dtype == np.float64
    p = b["pressure"]
    nt, nz = p["theta_deg"].shape[0], p["z_m"].shape[0]
    assert p["pressure_pa"].shape == (nt, nz) and nt * nz > 100
    # The summary's peak is located between grid nodes: the grid's peak is within 0.1 %.
    assert abs(p["pressure_pa"].max() - b["max_pressure_pa"]) <= 1e-3 * b["max_pressure_pa"]
    e = gw.equilibrium()
    assert isinstance(e["pinion"]["eccentricity"], float) and e["wedged"] is False


def test_progress_callback_reaches_total(tmp_path):
    seen = []
    gw.bifurcation(param="s", from_=0.5, to=1.5, steps=3, set=TINY, out=tmp_path,
                   progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1] == (3, 3)
    assert all(t == 3 for _, t in seen)


class Stop(Exception):
    pass


def test_interrupt_keeps_finished_points_and_resume_finishes(tmp_path):
    """An exception from the progress callback stops the sweep like Ctrl-C: it is raised,
    the finished points stay saved and `resume=True` reuses them."""
    sweep = dict(param="s", from_=0.5, to=2.0, steps=6, set=TINY, threads=1)

    def stop(done, total):
        if done >= 1:
            raise Stop

    with pytest.raises(Stop):
        gw.bifurcation(out=tmp_path / "a", progress=stop, **sweep)
    saved = list((tmp_path / "a" / "points").rglob("*"))
    assert 1 <= len([p for p in saved if p.is_file()]) < 6
    resumed = gw.bifurcation(out=tmp_path / "a", resume=True, **sweep)
    whole = gw.bifurcation(out=tmp_path / "b", **sweep)
    assert [p["poincare"]["x_b"].tolist() for p in resumed["points"]] == [
        p["poincare"]["x_b"].tolist() for p in whole["points"]
    ]
