//! `gearwhirl bearing` (preset `journal-bearing`): the JSON keys the issue names, a
//! Raimondi–Boyd table row, a load-driven equilibrium, the example study, and bad input.

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gearwhirl"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearwhirl-bearing-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn json_of(o: &Output) -> Value {
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("one JSON object")
}

/// Oracle: Raimondi & Boyd (1958), full journal bearing, L/D = 1, h₀/C = 0.4 (ε = 0.6):
/// S = 0.121, φ = 50.58° (Shigley ch. 12), with their convention (film from h_max,
/// Swift–Stieber at rupture): S within 2 %, φ within 0.6° (the library's table test). The JSON
/// carries every key the issue names, the coefficient matrices are 2 × 2, and the load frame's
/// dimensionless stiffness trace equals the bearing frame's (a rotation), 1e-9 relative.
#[test]
fn json_keys_and_a_raimondi_boyd_row() {
    let v = json_of(&run(&[
        "bearing",
        "--set",
        "bearing.cavitation=raimondi-boyd",
        "--set",
        "bearing.eccentricity_ratio=0.6",
        "--json",
    ]));
    for k in [
        "eccentricity",
        "attitude_deg",
        "sommerfeld",
        "min_film_m",
        "max_pressure_pa",
        "friction_coefficient",
        "flow_m3_per_s",
        "stiffness",
        "damping",
        "stiffness_load_frame_dimensionless",
        "damping_load_frame_dimensionless",
        "grid",
    ] {
        assert!(!v[k].is_null(), "missing {k}");
    }
    let s = v["sommerfeld"].as_f64().unwrap();
    let phi = v["attitude_deg"].as_f64().unwrap();
    assert!(((s - 0.121) / 0.121).abs() < 0.02, "S = {s}");
    assert!((phi - 50.58).abs() < 0.6, "φ = {phi}");
    let m = |k: &str| -> Vec<Vec<f64>> {
        v[k].as_array()
            .unwrap()
            .iter()
            .map(|r| {
                r.as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            })
            .collect()
    };
    let (k, kl) = (m("stiffness"), m("stiffness_load_frame"));
    assert_eq!((k.len(), k[0].len()), (2, 2));
    let (t, tl) = (k[0][0] + k[1][1], kl[0][0] + kl[1][1]);
    assert!(((t - tl) / t).abs() < 1e-9, "{t} vs {tl}");
    let c = 1e-4;
    assert!((v["min_film_m"].as_f64().unwrap() - c * 0.4).abs() < 1e-12);
}

/// A load-driven equilibrium on the example (a rough stiff-polymer bush with asperity
/// contact): film + contact carry the applied 2000 N to the Newton tolerance
/// (|F_film + F_contact + W|/|W| ≤ 1e-6, checked from the JSON forces to 2e-6), the journal
/// sits in the lower half of the clearance and leads the load in the rotation sense (positive
/// attitude); contact carries part of the load at every L/D; the example study writes its data
/// and figures, with one profile per L/D, eccentricity falling as L/D grows.
#[test]
fn load_driven_equilibrium_and_the_example() {
    let out = tmp("example");
    let v = json_of(&run(&[
        "bearing",
        "../../examples/seed000-bearing-ld.toml",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(v["equilibrium_residual"].as_f64().unwrap() <= 1e-6);
    assert!((v["load_n"].as_f64().unwrap() - 2000.0).abs() < 4e-3);
    let f = |k: &str, c: usize| v[k][c].as_f64().unwrap();
    let balance = (f("film_force_n", 0) + f("contact_force_n", 0))
        .hypot(f("film_force_n", 1) + f("contact_force_n", 1) - 2000.0)
        / 2000.0;
    assert!(balance <= 2e-6, "{balance}");
    assert!(v["contact_load_n"].as_f64().unwrap() > 1.0);
    assert!(v["max_contact_pressure_pa"].as_f64().unwrap() > 0.0);
    assert!(v["film_load_n"].as_f64().unwrap() < 2000.0);
    for p in v["profiles"].as_array().unwrap() {
        assert!(p["contact_load_n"].as_f64().unwrap() > 0.0, "{p}");
    }
    assert!(v["position"][1].as_f64().unwrap() < 0.0);
    assert!(v["attitude_deg"].as_f64().unwrap() > 0.0);
    let eps: Vec<f64> = v["profiles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["eccentricity"].as_f64().unwrap())
        .collect();
    assert_eq!(eps.len(), 5);
    assert!(eps.windows(2).all(|w| w[1] < w[0]), "{eps:?}");
    for f in [
        "manifest.json",
        "bearing-pressure.csv",
        "bearing-midplane.png",
        "bearing-map.png",
        "bearing-profiles.png",
        "bearing-design.png",
        "bearing-design.csv",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let csv = std::fs::read_to_string(out.join("bearing-profiles.csv")).unwrap();
    assert!(csv.lines().next().unwrap().contains("contact_pressure_pa"));
    let _ = std::fs::remove_dir_all(&out);
}

/// The default film is smooth and laminar: no contact, film load = load (exactly, the same
/// force), and the keys exist; a rough film without contact changes the load at the same ε
/// (the flow factors act) but carries no contact load.
#[test]
fn smooth_default_and_rough_film_keys() {
    let v = json_of(&run(&["bearing", "--json"]));
    assert_eq!(v["contact_load_n"].as_f64(), Some(0.0));
    assert_eq!(v["max_contact_pressure_pa"].as_f64(), Some(0.0));
    assert_eq!(v["film_load_n"].as_f64(), v["load_n"].as_f64());
    let r = json_of(&run(&[
        "bearing",
        "--set",
        "film.roughness_m=2e-5",
        "--set",
        "film.turbulence=hirs",
        "--set",
        "film.transition_reynolds=500",
        "--json",
    ]));
    assert_eq!(r["contact_load_n"].as_f64(), Some(0.0));
    let (a, b) = (v["load_n"].as_f64().unwrap(), r["load_n"].as_f64().unwrap());
    assert!((a / b - 1.0).abs() > 1e-3, "{a} vs {b}");
}

/// Bad film input exits 2 and names the key: an unknown model name, an unknown surface, a
/// Peklenik number outside the tables, contact without roughness, a transition without
/// turbulence, a zero density, an unknown `[film]` key, the mass-conserving model with
/// roughness.
#[test]
fn bad_film_input_names_the_key() {
    for (sets, field) in [
        (vec!["film.turbulence=fast"], "film.turbulence"),
        (vec!["film.rough_surface=top"], "film.rough_surface"),
        (
            vec!["film.roughness_m=1e-5", "film.peklenik=20"],
            "film.peklenik",
        ),
        (vec!["film.asperity=true"], "film.asperity"),
        (
            vec!["film.transition_reynolds=900"],
            "film.transition_reynolds",
        ),
        (
            vec!["lubricant.density_kg_per_m3=0"],
            "lubricant.density_kg_per_m3",
        ),
        (vec!["film.no_such_key=1"], "film.no_such_key"),
        (
            vec!["film.roughness_m=1e-5", "bearing.cavitation=jfo"],
            "bearing.cavitation",
        ),
    ] {
        let mut args = vec!["bearing"];
        for s in &sets {
            args.push("--set");
            args.push(s);
        }
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{sets:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(field), "{sets:?}: {err}");
    }
}

/// Bad input exits 2, names the key and writes nothing: ε ≥ 1, L/D ≤ 0, C ≤ 0, zero speed,
/// overlapping grooves, a too-coarse grid, an unknown key.
#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = tmp("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let grooves = dir.join("grooves.toml");
    std::fs::write(
        &grooves,
        "preset = \"journal-bearing\"\n[[bearing.grooves]]\ncenter_deg = 90.0\nwidth_deg = 40.0\n\
         length_fraction = 0.8\n[[bearing.grooves]]\ncenter_deg = 100.0\nwidth_deg = 40.0\n\
         length_fraction = 0.8\n",
    )
    .unwrap();
    let out = dir.join("out");
    for (set, field) in [
        (
            "bearing.eccentricity_ratio=1.0",
            "bearing.eccentricity_ratio",
        ),
        ("bearing.length_to_diameter=0", "bearing.length_to_diameter"),
        (
            "bearing.radial_clearance_m=-1e-4",
            "bearing.radial_clearance_m",
        ),
        ("bearing.speed_rpm=0", "bearing.speed_rpm"),
        ("grid.n_circumferential=10", "grid.n_circumferential"),
        ("bearing.no_such_key=1", "bearing.no_such_key"),
    ] {
        let o = run(&["bearing", "--set", set, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{set}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(field), "{set}: {err}");
        assert!(!out.exists(), "{set} wrote output");
    }
    let o = run(&[
        "bearing",
        grooves.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("grooves"));
    assert!(!out.exists());
    let o = run(&["bearing", "--preset", "lorenz"]);
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The bundled elastic example (nitrile bush, influence operator, 300 N at 3000 rpm): the JSON
/// gains the bush keys, the bush deforms by 5–50 µm (Winkler estimate 2·10⁻¹⁰ m/Pa × ~80 kPa
/// ≈ 16 µm; the influence operator spreads it), the load balance is within 10× the coupling
/// tolerance, the peak pressure is below the rigid one at the same load (run with
/// `bush.model=none`), and the CSVs carry a deformation column.
#[test]
fn elastic_example_runs_and_lowers_the_peak() {
    let example = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/seed000-bearing-elastic.toml");
    let ex = example.to_str().unwrap();
    let out = tmp("elastic");
    let v = json_of(&run(&[
        "bearing",
        ex,
        "--set",
        "profiles.length_to_diameter=[0.8]",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]));
    let d = v["max_deformation_m"].as_f64().unwrap();
    assert!((5e-6..5e-5).contains(&d), "{d}");
    assert!(v["bush_iterations"].as_u64().unwrap() >= 1);
    assert!(v["bush_residual"].as_f64().unwrap() < 1e-4);
    assert!(v["equilibrium_residual"].as_f64().unwrap() <= 1e-3);
    let rigid = json_of(&run(&[
        "bearing",
        ex,
        "--set",
        "bush.model=none",
        "--set",
        "profiles.length_to_diameter=[0.8]",
        "--json",
    ]));
    assert!(rigid["max_deformation_m"].is_null());
    let (pe, pr) = (
        v["max_pressure_pa"].as_f64().unwrap(),
        rigid["max_pressure_pa"].as_f64().unwrap(),
    );
    assert!(pe < 0.95 * pr, "elastic {pe} rigid {pr}");
    let csv = std::fs::read_to_string(out.join("bearing-midplane.csv")).unwrap();
    assert!(csv.lines().next().unwrap().contains("deformation_m"));
    let csv = std::fs::read_to_string(out.join("bearing-pressure.csv")).unwrap();
    assert!(csv.lines().next().unwrap().contains("deformation_m"));
}

/// Bad `[bush]` values and unknown keys name the key.
#[test]
fn bad_bush_keys_are_named() {
    for (set, key) in [
        ("bush.poisson=0.5", "bush.poisson"),
        ("bush.modulus_pa=-1", "bush.modulus_pa"),
        ("bush.relaxation=1.5", "bush.relaxation"),
        ("bush.max_iterations=0", "bush.max_iterations"),
        ("bush.stiffness=3", "bush.stiffness"),
    ] {
        let o = run(&["bearing", "--set", set, "--set", "bush.model=winkler"]);
        assert_eq!(o.status.code(), Some(2), "{set}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(key), "{set}: {e}");
    }
    let o = run(&["bearing", "--set", "bush.model=hard"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bush.model"));
}
