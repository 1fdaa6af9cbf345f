"""Results equal the command line's `--json` summary for the same study, bit for bit."""

import gearwhirl as gw
from conftest import TINY, assert_same, cli_json


def test_simulate_equals_cli():
    py = gw.simulate(set=TINY, series=False)
    assert_same(py, cli_json("simulate", sets=TINY))


def test_simulate_series_keeps_summary():
    sets = {**TINY, "model.speed_ratio": 0.33}
    py = gw.simulate(set=sets)
    assert_same(py, cli_json("simulate", sets=sets))


def test_bifurcation_equals_cli(tmp_path):
    args = ["--param", "s", "--from", "0.5", "--to", "1.5", "--steps", "3"]
    cli = cli_json("bifurcation", *args, "--out", str(tmp_path / "cli"), sets=TINY)
    py = gw.bifurcation(param="s", from_=0.5, to=1.5, steps=3, set=TINY, out=tmp_path / "py")
    assert_same(py, cli)


def test_lyapunov_spectrum_equals_cli():
    cli = cli_json("lyapunov", "--spectrum", sets=TINY)
    assert_same(gw.lyapunov(spectrum=True, set=TINY), cli)
    assert_same(gw.spectrum(set=TINY), cli)


def test_dimension_equals_cli():
    assert_same(gw.dimension(set=TINY), cli_json("dimension", sets=TINY))


def test_equilibrium_and_stability_equal_cli():
    assert_same(gw.equilibrium(), cli_json("equilibrium"))
    assert_same(gw.stability(), cli_json("stability"))


def test_bearing_equals_cli(tmp_path):
    cli = cli_json("bearing", "--out", str(tmp_path / "cli"))
    assert_same(gw.bearing(out=tmp_path / "py"), cli)


def test_reference_preset_equals_cli():
    assert_same(gw.simulate("lorenz"), cli_json("simulate", "--preset", "lorenz"))


def test_run_equals_cli(tmp_path):
    study = str(tmp_path / "quick.toml")
    with open(study, "w") as f:
        f.write(
            'preset = "water-gear-rotor"\n[integration]\ntransient_revolutions = 20\n'
            'recorded_revolutions = 8\n[[analysis]]\nkind = "bifurcation"\nparam = "s"\n'
            "from = 0.5\nto = 1.0\nsteps = 2\n"
        )
    cli = cli_json("run", study, "--out", str(tmp_path / "cli"))
    py = gw.run(study, out=tmp_path / "py")
    cli.pop("out")
    assert py.pop("out") == str(tmp_path / "py")
    assert_same(py, cli)


def test_embed_equals_cli():
    assert_same(gw.embed(set=TINY), cli_json("embed", sets=TINY))


def test_response_equals_cli():
    ks = ["--preset", "kahraman-singh", "--param", "forcing_frequency", "--from", "0.5",
          "--to", "1.0", "--steps", "3"]
    py = gw.response(preset="kahraman-singh", param="forcing_frequency", from_=0.5, to=1.0,
                     steps=3)
    assert_same(py, cli_json("response", *ks))
    gp = ["--param", "pinion_speed_rpm", "--from", "8000", "--to", "9000", "--steps", "2"]
    py = gw.response("backlash-gear-pair", param="pinion_speed_rpm", from_=8000, to=9000,
                     steps=2)
    assert_same(py, cli_json("response", "--preset", "backlash-gear-pair", *gp))


def test_map_equals_cli(tmp_path):
    study = tmp_path / "map.toml"
    study.write_text(
        'preset = "water-gear-rotor"\n[integration]\ntransient_revolutions = 20\n'
        'recorded_revolutions = 8\n[[analysis]]\nkind = "map"\nx = "s"\nx_from = 0.5\n'
        'x_to = 1.5\nx_steps = 2\ny = "xi_r"\ny_from = 0.05\ny_to = 0.1\ny_steps = 2\n'
    )
    cli = cli_json("map", str(study), "--out", str(tmp_path / "cli"))
    py = gw.map(study, out=tmp_path / "py")
    cli.pop("out")
    py.pop("out")
    assert_same(py, cli)
