"""Study sources, overrides and the errors of bad input."""

import subprocess

import pytest

import gearwhirl as gw
from conftest import TINY, assert_same, cli_binary


def test_dict_and_toml_text_equal_preset_with_sets():
    want = gw.simulate("water-gear-rotor", set=TINY, series=False)
    as_dict = {"preset": "water-gear-rotor",
               "integration": {"transient_revolutions": 20, "recorded_revolutions": 8}}
    assert_same(gw.simulate(as_dict, series=False), want)
    text = ('preset = "water-gear-rotor"\n[integration]\ntransient_revolutions = 20\n'
            "recorded_revolutions = 8\n")
    assert_same(gw.simulate(text, series=False), want)


def test_study_file_path(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text('preset = "water-gear-rotor"\n[integration]\ntransient_revolutions = 20\nrecorded_revolutions = 8\n')
    assert_same(gw.simulate(p, series=False), gw.simulate(set=TINY, series=False))


def test_unknown_key_is_value_error_naming_it():
    with pytest.raises(ValueError, match="model.no_such_key"):
        gw.simulate(set={"model.no_such_key": 1})


def test_negative_clearance_is_value_error_naming_the_field():
    with pytest.raises(ValueError, match="parameters.radial_clearance_m") as e:
        gw.simulate(set={"parameters.radial_clearance_m": -1})
    # The same message as the command line's.
    p = subprocess.run([str(cli_binary()), "simulate", "--set",
                        "parameters.radial_clearance_m=-1"], capture_output=True, text=True)
    assert p.returncode == 2
    assert f"error: {e.value}" in p.stderr


def test_bad_gear_pair_input_and_bad_options():
    with pytest.raises(ValueError, match="parameters.pinion_teeth"):
        gw.simulate(preset="backlash-gear-pair", set={"parameters.pinion_teeth": 4})
    with pytest.raises(ValueError, match="continuation"):
        gw.bifurcation(param="s", from_=1, to=2, steps=2, continuation="sideways")
    with pytest.raises(ValueError, match="threads"):
        gw.simulate(set=TINY, threads=0)
    with pytest.raises(ValueError):
        gw.simulate(preset="no-such-preset")


def test_keys_match_cli():
    for preset in [None, "backlash-gear-pair", "journal-bearing", "lorenz"]:
        args = [str(cli_binary()), "keys"] + (["--preset", preset] if preset else [])
        text = subprocess.run(args, capture_output=True, text=True, check=True).stdout
        assert gw.keys_text(preset) + "\n" == text
        keys = gw.keys(preset)
        for line in text.splitlines():
            if "=" in line and not line.startswith("#"):
                name = line.split("=", 1)[0].strip()
                assert any(k == name or k.endswith("." + name) for k in keys), name
    assert gw.keys()["model.speed_ratio"] == gw.keys("water-gear-rotor")["model.speed_ratio"]


def test_failed_computation_is_runtime_error_with_status():
    sets = {**TINY, "model.speed_ratio": 0.01}
    with pytest.raises(RuntimeError, match="above tolerance") as e:
        gw.simulate(set=sets, series=False)
    p = subprocess.run([str(cli_binary()), "simulate", "--json"]
                       + [a for k, v in sets.items() for a in ("--set", f"{k}={v}")],
                       capture_output=True, text=True)
    assert p.returncode == 1
    assert f"error: {e.value}" in p.stderr
    # The summary printed before the failure rides on the exception.
    import json
    cli = json.loads(p.stdout.strip().splitlines()[-1])
    assert_same(e.value.result, cli)
    assert e.value.result["status"] != "ok"


def test_help_shows_the_documented_keys():
    assert "(n_theta, n_axial)" in gw.bearing.__doc__
    assert "diagram" in gw.bifurcation.__doc__
