//! End-to-end tests of the seed-001 gear pair (`backlash-gear-pair`) and the Kahraman–Singh
//! preset on the command line: JSON keys the issue names, exit codes, no output on bad input,
//! the example studies staying valid.

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearwhirl"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearwhirl-gp-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("binary runs")
}

fn json_of(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "exit {:?}: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

fn example(name: &str) -> String {
    format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// `equilibrium --json` has the keys the issue names, a converged residual, journals inside
/// their clearances and the static drive-flank deflection F_st/k̄ (oracle: T/(r_p^b k̄) =
/// 10/(0.035238·4e8) = 7.0946e-7 m, tolerance 1e-9 relative).
#[test]
fn equilibrium_json_has_the_named_keys() {
    let v = json_of(&run(&[
        "equilibrium",
        "--preset",
        "backlash-gear-pair",
        "--json",
    ]));
    for j in ["pinion", "gear"] {
        for k in ["eccentricity", "attitude_deg", "x_m", "y_m"] {
            assert!(v[j][k].is_f64(), "{j}.{k}");
        }
        let e = v[j]["eccentricity"].as_f64().unwrap();
        assert!(e > 0.0 && e < 1.0, "{j} eccentricity {e}");
    }
    assert!(v["effective_backlash_m"].is_f64());
    assert_eq!(v["wedged"], Value::Bool(false));
    assert!(v["residual"].as_f64().unwrap() < 1e-6);
    let rb = 0.0375 * 20f64.to_radians().cos();
    let expected = 10.0 / (rb * 4.0e8);
    let ste = v["static_transmission_error_m"].as_f64().unwrap();
    assert!(
        (ste - expected).abs() < 1e-9 * expected,
        "{ste} vs {expected}"
    );
}

/// A gear bearing shifted 150 µm toward the pinion wedges the teeth at the equilibrium, and the
/// journals relieve part of the interference: b_eff lies between the assembled b₀ < 0 and 0
/// (spec §8.1). Oracle: b₀ = b′ + 2 sin α · s_x^g (spec §3.3), exactly.
#[test]
fn shortened_centre_distance_wedges_and_journals_relieve_it() {
    let v = json_of(&run(&[
        "equilibrium",
        "--preset",
        "backlash-gear-pair",
        "--set",
        "parameters.gear_bearing_shift_x_m=-150e-6",
        "--json",
    ]));
    let b0 = v["assembled_backlash_m"].as_f64().unwrap();
    let expected = 50e-6 + 2.0 * 20f64.to_radians().sin() * -150e-6;
    assert!((b0 - expected).abs() < 1e-15, "{b0} vs {expected}");
    let b = v["effective_backlash_m"].as_f64().unwrap();
    assert!(b0 < b && b < 0.0, "b0 {b0}, b_eff {b}");
    assert_eq!(v["wedged"], Value::Bool(true));
}

/// `stability --json`: the whirl onset with the keys the issue names; at 2 N·m the onset is a
/// gear-journal whirl at half its speed (oracle: the short-bearing threshold ratio ½, the
/// classical result for a rigid rotor in short bearings; tolerance 1 %). The onset itself is
/// checked against direct simulation in `gearwhirl/tests/gear_pair_verification.rs`.
#[test]
fn stability_reports_the_whirl_onset() {
    let v = json_of(&run(&[
        "stability",
        "--preset",
        "backlash-gear-pair",
        "--set",
        "operating.input_torque_nm=2",
        "--json",
    ]));
    let onset = v["whirl_onset_rpm"]
        .as_f64()
        .expect("an onset below 60 000 rpm");
    assert!(onset > 1000.0 && onset < 60000.0, "{onset}");
    let ratio = v["whirl_frequency_ratio"].as_f64().unwrap();
    assert!((ratio - 0.5).abs() < 0.005, "{ratio}");
    assert_eq!(v["unstable_journal"], "gear");
    // Searched from the lowest speed of the study's range up to 60 000 rpm by default.
    assert_eq!(v["searched_rpm"][1].as_f64(), Some(60000.0));
    // A lower upper end that stays below the onset finds none.
    let v = json_of(&run(&[
        "stability",
        "--preset",
        "backlash-gear-pair",
        "--set",
        "operating.input_torque_nm=2",
        "--set",
        &format!("stability.upper_rpm={}", (onset * 0.9).round()),
        "--json",
    ]));
    assert!(v["whirl_onset_rpm"].is_null());
}

/// `response` sweeps both directions with the per-point keys the issue names; contact
/// fractions sum to one (drive + separation + back + wedging), a partition of the samples.
#[test]
fn response_sweeps_up_and_down_with_the_named_keys() {
    let v = json_of(&run(&[
        "response",
        "--preset",
        "backlash-gear-pair",
        "--param",
        "pinion_speed_rpm",
        "--from",
        "12000",
        "--to",
        "14000",
        "--steps",
        "3",
        "--set",
        "newmark.duration_s=0.01",
        "--set",
        "newmark.steps_per_mesh_period=60",
        "--json",
    ]));
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 6);
    let dirs: Vec<&str> = pts
        .iter()
        .map(|p| p["direction"].as_str().unwrap())
        .collect();
    assert_eq!(dirs, ["up", "up", "up", "down", "down", "down"]);
    for p in pts {
        assert_eq!(p["status"], "ok", "{p}");
        for k in [
            "speed_rpm",
            "dte_pp_m",
            "dte_rms_m",
            "separation_fraction",
            "back_contact_fraction",
            "wedging_fraction",
        ] {
            assert!(p[k].is_f64(), "{k} in {p}");
        }
        let sum: f64 = [
            "drive_fraction",
            "separation_fraction",
            "back_contact_fraction",
            "wedging_fraction",
        ]
        .iter()
        .map(|k| p[k].as_f64().unwrap())
        .sum();
        assert!((sum - 1.0).abs() < 1e-12, "{sum}");
        assert!(p["dte_pp_m"].as_f64().unwrap() > 0.0);
    }
}

/// Bad input: each exits 2, names the quantity, writes nothing.
#[test]
fn bad_gear_pair_input_exits_2_and_writes_nothing() {
    let cases: [(&[&str], &str); 7] = [
        (
            &["--set", "parameters.pinion_teeth=4"],
            "parameters.pinion_teeth",
        ),
        (
            &["--set", "parameters.pressure_angle_deg=50"],
            "parameters.pressure_angle_deg",
        ),
        (
            &["--set", "parameters.bearing_clearance_m=0"],
            "parameters.bearing_clearance_m",
        ),
        (
            &["--set", "parameters.backlash_m=-500e-6"],
            "parameters.backlash_m",
        ),
        (
            &["--set", "operating.input_torque_nm=0"],
            "operating.input_torque_nm",
        ),
        (
            &["--set", "operating.pinion_speed_rpm=nan"],
            "operating.pinion_speed_rpm",
        ),
        (
            &["--set", "parameters.no_such_key=1"],
            "parameters.no_such_key",
        ),
    ];
    for (i, (sets, field)) in cases.iter().enumerate() {
        for cmd in ["equilibrium", "simulate"] {
            let out_dir = tmp(&format!("bad-{cmd}-{i}"));
            let mut args = vec![cmd, "--preset", "backlash-gear-pair"];
            args.extend_from_slice(sets);
            let od = out_dir.display().to_string();
            args.extend_from_slice(&["--out", &od]);
            let out = run(&args);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{cmd} {sets:?}: {err}");
            assert!(err.contains(field), "{cmd} {sets:?}: {err}");
            assert!(!out_dir.exists(), "{cmd} {sets:?} wrote output");
        }
    }
    // A gear-pair command refuses another family's preset, naming what it takes.
    let out = run(&["equilibrium", "--preset", "lorenz"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("equilibrium"));
}

/// `keys --preset backlash-gear-pair` lists the family's own tables.
#[test]
fn keys_lists_the_gear_pair_schema() {
    let out = run(&["keys", "--preset", "backlash-gear-pair"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for k in [
        "[parameters]",
        "[operating]",
        "[newmark]",
        "pinion_speed_rpm",
        "bearing_clearance_m",
        "backlash_m",
    ] {
        assert!(text.contains(k), "{k}");
    }
    let out = run(&["keys", "--preset", "kahraman-singh"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("alternating_force"));
}

/// `simulate --out` writes the orbit, series and spectrum figures and a manifest.
#[test]
fn simulate_writes_figures() {
    let dir = tmp("simulate");
    let od = dir.display().to_string();
    let out = run(&[
        "simulate",
        "--preset",
        "backlash-gear-pair",
        "--set",
        "newmark.duration_s=0.01",
        "--out",
        &od,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "manifest.json",
        "simulation-orbits.png",
        "simulation-series.png",
        "simulation-spectrum.png",
        "simulation-series.csv",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The seed-001 example studies stay valid: each runs through `run` with a reduced workload.
#[test]
fn seed001_examples_run() {
    for (file, sets) in [
        ("seed001-equilibrium-grid.toml", vec![]),
        ("seed001-wedging.toml", vec![]),
        (
            "seed001-frequency-response.toml",
            vec![
                "newmark.duration_s=0.004",
                "newmark.steps_per_mesh_period=40",
            ],
        ),
        ("seed001-whirl-case.toml", vec!["newmark.duration_s=0.01"]),
        ("seed001-whirl-onset.toml", vec!["stability.grid_points=12"]),
    ] {
        let dir = tmp(file);
        let od = dir.display().to_string();
        let ex = example(file);
        let mut args = vec!["run", ex.as_str(), "--out", &od];
        for s in &sets {
            args.push("--set");
            args.push(s);
        }
        let out = run(&args);
        assert!(
            out.status.success(),
            "{file}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(dir.join("manifest.json").exists(), "{file}");
        let pngs = std::fs::read_dir(&dir)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .path()
                    .extension()
                    .is_some_and(|x| x == "png")
            })
            .count();
        assert!(pngs >= 1, "{file}: no figure");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// Kahraman & Singh: below the critical forcing the steady response is the exact linear branch
/// (oracle: reference-values.md §4, 2A(Ω); tolerance 1e-3 relative, the Newmark period error at
/// 200 steps per period is ~1e-5); the light-load sweep separates near resonance.
#[test]
fn kahraman_singh_response_follows_the_linear_branch_until_separation() {
    let v = json_of(&run(&[
        "response",
        "--preset",
        "kahraman-singh",
        "--param",
        "forcing_frequency",
        "--from",
        "0.5",
        "--to",
        "1.1",
        "--steps",
        "13",
        "--json",
    ]));
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 26);
    let mut separated = false;
    for p in pts {
        assert_eq!(p["status"], "ok");
        let sep = p["separation_fraction"].as_f64().unwrap();
        if sep == 0.0 && p["x_min"].as_f64().unwrap() > 1.0 {
            let pp = p["peak_to_peak"].as_f64().unwrap();
            let lin = p["linear_peak_to_peak"].as_f64().unwrap();
            assert!((pp - lin).abs() < 1e-3 * lin, "{p}");
        } else {
            separated = true;
        }
    }
    assert!(
        separated,
        "the light-load sweep must separate near resonance"
    );
}
