//! End-to-end tests of the `gearwhirl` binary: exit codes, JSON keys, no output on bad input,
//! divergence reporting, and resume after a kill.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearwhirl"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearwhirl-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("binary runs")
}

/// A few cheap revolutions so that each test takes well under a second per point.
const FAST: [&str; 4] = [
    "--set",
    "integration.transient_revolutions=20",
    "--set",
    "integration.recorded_revolutions=5",
];

/// Every bad input exits with 2, names the field and writes no output folder.
#[test]
fn bad_input_exits_2_names_the_field_and_writes_nothing() {
    let cases: [(&[&str], &str); 10] = [
        (
            &["--set", "parameters.radial_clearance_m=-1e-4"],
            "parameters.radial_clearance_m",
        ),
        (
            &["--set", "parameters.rotor_mass_kg=0"],
            "parameters.rotor_mass_kg",
        ),
        (
            &["--set", "parameters.bearing_length_m=nan"],
            "parameters.bearing_length_m",
        ),
        (&["--set", "initial.y_j=-1.1"], "initial"),
        (&["--set", "model.no_such_key=1"], "model.no_such_key"),
        (
            &["--set", "integration.steps_per_revolution=0"],
            "integration.steps_per_revolution",
        ),
        (&["--set", "model.film_law=finite"], "unknown variant"),
        (&["--preset", "pump"], "pump"),
        (
            &[
                "--set",
                "model.mesh_stiffness=rectangular",
                "--set",
                "model.contact_ratio=1.9",
                "--set",
                "parameters.mesh_stiffness_variation=0.6",
            ],
            "parameters.mesh_stiffness_variation",
        ),
        (
            &[
                "--set",
                "integration.lyapunov_min_revolutions=500",
                "--set",
                "integration.lyapunov_revolutions=400",
            ],
            "integration.lyapunov_min_revolutions",
        ),
    ];
    for (args, needle) in cases {
        let out = tmp("bad");
        let mut a = vec!["simulate", "--out", out.to_str().unwrap()];
        a.extend_from_slice(args);
        let o = run(&a);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "nothing on stdout for bad input");
        assert!(!out.exists(), "no output folder for bad input {args:?}");
    }
    // Sweep-range errors: inverted range and zero steps.
    for (args, needle) in [
        (["--from", "2", "--to", "1", "--steps", "5"], "--to"),
        (["--from", "1", "--to", "2", "--steps", "0"], "--steps"),
    ] {
        let out = tmp("badsweep");
        let mut a = vec![
            "bifurcation",
            "--param",
            "s",
            "--out",
            out.to_str().unwrap(),
        ];
        a.extend_from_slice(&args);
        let o = run(&a);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(needle));
        assert!(!out.exists());
    }
    // A sweep value that makes the study invalid is caught before any work.
    let out = tmp("badvalue");
    let o = run(&[
        "bifurcation",
        "--param",
        "radial_clearance_m",
        "--from",
        "-1",
        "--to",
        "1",
        "--steps",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.exists());
    // An unknown study-file key.
    let dir = tmp("badfile");
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("s.toml");
    std::fs::write(
        &f,
        "preset = \"water-gear-rotor\"\n[integration]\nsteps = 3\n",
    )
    .unwrap();
    let o = run(&["simulate", f.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown field `steps`"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `simulate --json` prints one JSON object with `status` and the six Poincaré series in
/// units of C; a period-1 point (s = 1.0) has identical section points to 1e-9.
#[test]
fn simulate_json_has_status_and_poincare() {
    let mut a = vec!["simulate", "--json", "--set", "model.speed_ratio=1.0"];
    a.extend_from_slice(&[
        "--set",
        "integration.transient_revolutions=300",
        "--set",
        "integration.recorded_revolutions=10",
    ]);
    let o = run(&a);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).expect("one JSON object on stdout");
    assert_eq!(v["status"], "ok");
    for k in ["x_b", "y_b", "x_g", "y_g", "x_r", "y_r"] {
        let s = v["poincare"][k].as_array().unwrap();
        assert_eq!(s.len(), 10, "{k}");
        let first = s[0].as_f64().unwrap();
        for p in s {
            assert!(
                (p.as_f64().unwrap() - first).abs() < 1e-9,
                "{k} is period-1 at s = 1"
            );
        }
    }
}

/// A run that blows up is reported as diverged (exit 1), with no section numbers and no
/// files: plain RK4 at 20 steps per revolution and s = 0.2 is far beyond its stability limit
/// for the squeeze-film damping (spec §7.2).
#[test]
fn divergence_is_reported_not_written() {
    let out = tmp("diverge");
    let mut a = vec!["simulate", "--json", "--out", out.to_str().unwrap()];
    a.extend_from_slice(&FAST);
    a.extend_from_slice(&[
        "--set",
        "integration.method=rk4-plain",
        "--set",
        "integration.steps_per_revolution=20",
        "--set",
        "model.speed_ratio=0.2",
    ]);
    let o = run(&a);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["status"], "diverged");
    assert!(v["status_detail"]
        .as_str()
        .unwrap()
        .contains("diverged at t"));
    assert_eq!(v["poincare"]["x_b"].as_array().unwrap().len(), 0);
    assert!(!out.exists(), "no data files for a diverged run");
}

fn csv_of(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("bifurcation-s.csv")).unwrap()
}

/// A sweep killed part-way and resumed with `--resume` gives the same data as an
/// uninterrupted sweep (byte for byte), and `bifurcation --json` lists each value's status
/// and Poincaré points.
#[test]
fn killed_sweep_resumes_to_the_same_result() {
    let sweep = |out: &Path, extra: &[&str]| {
        let mut a = vec![
            "bifurcation",
            "--param",
            "s",
            "--from",
            "0.3",
            "--to",
            "3.0",
            "--steps",
            "12",
            "--threads",
            "1",
            "--out",
            out.to_str().unwrap(),
        ];
        a.extend_from_slice(&[
            "--set",
            "integration.transient_revolutions=60",
            "--set",
            "integration.recorded_revolutions=5",
        ]);
        a.extend_from_slice(extra);
        a.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let full = tmp("full");
    let o = bin().args(sweep(&full, &["--json"])).output().unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 12);
    for p in pts {
        assert!(p["value"].is_f64());
        assert!(p["status"].is_string());
        assert!(p["poincare"]["x_b"].is_array());
    }

    let part = tmp("part");
    let mut child = bin()
        .args(sweep(&part, &[]))
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let points = part.join("points").join("bifurcation-s");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
    let saved = loop {
        let n = std::fs::read_dir(&points)
            .map(|d| {
                d.filter_map(|e| e.ok())
                    .filter(|e| e.path().extension().is_some_and(|x| x == "json"))
                    .count()
            })
            .unwrap_or(0);
        if n >= 3 || std::time::Instant::now() > deadline {
            break n;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    child.kill().unwrap();
    let _ = child.wait();
    assert!(
        (3..12).contains(&saved),
        "the kill must interrupt the sweep part-way ({saved} points saved)"
    );
    assert!(
        !part.join("bifurcation-s.csv").exists(),
        "a killed sweep writes no result table"
    );
    let o = bin().args(sweep(&part, &["--resume"])).output().unwrap();
    assert_eq!(o.status.code(), Some(0));
    assert_eq!(
        csv_of(&part),
        csv_of(&full),
        "resumed sweep equals the uninterrupted one"
    );
    std::fs::remove_dir_all(&full).unwrap();
    std::fs::remove_dir_all(&part).unwrap();
}

/// `run` on a study writes data, figures and a manifest with per-point status.
#[test]
fn run_writes_data_figures_and_manifest() {
    let dir = tmp("run");
    std::fs::create_dir_all(&dir).unwrap();
    let study = dir.join("study.toml");
    std::fs::write(
        &study,
        "preset = \"water-gear-rotor\"\n[integration]\ntransient_revolutions = 20\nrecorded_revolutions = 5\n\
         [[analysis]]\nkind = \"bifurcation\"\nparam = \"xi_r\"\nfrom = 0.02\nto = 0.2\nsteps = 3\ncontinuation = \"both\"\n\
         [[analysis]]\nkind = \"orbits\"\nvalues = [0.5, 2.0]\nrevolutions_shown = 3\n\
         [[analysis]]\nkind = \"simulate\"\n\
         [[analysis]]\nkind = \"section\"\nsignal = \"x_j\"\nvalue = -0.1\npoints = 3\n",
    )
    .unwrap();
    let out = dir.join("out");
    let o = run(&[
        "run",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for f in [
        "manifest.json",
        "bifurcation-xi_r.csv",
        "bifurcation-xi_r.npy",
        "bifurcation-xi_r.png",
        "bifurcation-xi_r.svg",
        "bifurcation-xi_r-status.csv",
        "orbits-s.png",
        "orbits-s.svg",
        "simulate-orbits.png",
        "simulate-spectrum.png",
        "simulate-series.npy",
        "section-x_j.csv",
        "section-x_j.png",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let m: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["command"], "run");
    assert!(m["study_toml"]
        .as_str()
        .unwrap()
        .contains("water-gear-rotor"));
    let bif = &m["results"][0];
    assert_eq!(
        bif["points"].as_array().unwrap().len(),
        6,
        "two branches of three points"
    );
    assert!(bif["points"][0]["status"].is_string());
    assert!(m["gearwhirl_version"].is_string());
    let sec = &m["results"][3];
    assert_eq!(sec["kind"], "section");
    assert_eq!(
        sec["status"], "stopped",
        "stops after the 3 requested crossings"
    );
    assert_eq!(sec["points"], 3);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `lyapunov --json` on the model: keys `mle` and `unit`; at the period-1 point s = 1.0 the
/// largest exponent is negative (oracle: the stroboscopic section is a fixed point there);
/// with `--spectrum` the spectrum has 18 entries whose first agrees with the Benettin MLE to
/// 0.01 per unit τ (two independent methods; short runs).
#[test]
fn lyapunov_json_on_the_model() {
    let o = run(&[
        "lyapunov",
        "--json",
        "--spectrum",
        "--set",
        "model.speed_ratio=1.0",
        "--set",
        "integration.transient_revolutions=60",
        "--set",
        "integration.recorded_revolutions=60",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let mle = v["mle"].as_f64().unwrap();
    // Oracle: the period-1 orbit's Floquet exponent ln ρ(M)/2π = −0.02152 per τ, from the
    // spectral radius of its linearised period map (tests/lyapunov_variants.rs). A 60-interval
    // estimate differs from it by at most ln(cond V)/(2π·60) ≈ 0.018 for an eigenvector basis
    // with cond V ≤ 10³; and its own spread must resolve the sign (3 standard errors).
    const FLOQUET_EXPONENT: f64 = -0.02152;
    const ALIGNMENT_BOUND: f64 = 0.02;
    assert!(
        (mle - FLOQUET_EXPONENT).abs() < ALIGNMENT_BOUND,
        "MLE {mle} against the Floquet exponent {FLOQUET_EXPONENT}"
    );
    let se = v["mle_standard_error"].as_f64().unwrap();
    assert!(mle < -3.0 * se, "sign not resolved: {mle} ± {se}");
    assert!(v["unit"].as_str().unwrap().contains("τ"));
    let sp = v["spectrum"].as_array().unwrap();
    assert_eq!(sp.len(), 18);
    assert!(
        (sp[0].as_f64().unwrap() - mle).abs() < 0.01,
        "{} vs {mle}",
        sp[0]
    );
    let o = run(&["lyapunov", "--separation", "-1"]);
    assert_eq!(o.status.code(), Some(2));
}

/// Writes the Hénon x series (a = 1.4, b = 0.3, 1 000 transient iterations dropped) as CSV.
fn henon_csv(path: &Path, n: usize) {
    let (mut x, mut y) = (0.1f64, 0.1f64);
    let mut s = String::from("t,x\n");
    for k in 0..n + 1000 {
        let xn = 1.0 - 1.4 * x * x + y;
        y = 0.3 * x;
        x = xn;
        if k >= 1000 {
            s.push_str(&format!("{},{x:?}\n", k - 1000));
        }
    }
    std::fs::write(path, s).unwrap();
}

/// The time-series commands on a Hénon series: `dimension` gives D₂ = 1.21 ± 0.1 (Grassberger
/// & Procaccia 1983: 1.21 ± 0.01; a 5 000-point series, m = 2, delay 1, so a looser band), with
/// the JSON keys `d2`, `fit_range`, `embedding`, `delay`, `theiler`; `embed` has
/// `delay_autocorrelation`, `delay_mutual_information`, `embedding_fnn` (FNN suggests m = 2
/// for Hénon); `lyapunov --data` has `mle` and `unit` and is positive (0.419 per iteration).
/// Bad data (missing column, constant series, malformed file) exits 2.
#[test]
fn time_series_commands_on_henon_data() {
    let dir = tmp("series");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("henon.csv");
    henon_csv(&csv, 5000);
    let c = csv.to_str().unwrap();
    let o = run(&[
        "dimension",
        "--data",
        c,
        "--column",
        "x",
        "--embedding",
        "2",
        "--delay",
        "1",
        "--theiler",
        "0",
        "--json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let d2 = v["d2"].as_f64().unwrap();
    assert!((d2 - 1.21).abs() < 0.1, "D2 = {d2}");
    assert!(v["fit_range"].as_array().unwrap().len() == 2);
    assert_eq!(v["embedding"], 2);
    assert_eq!(v["delay"], 1);
    assert_eq!(v["theiler"], 0);

    let o = run(&["embed", "--data", c, "--column", "x", "--json"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["delay_autocorrelation"].is_u64());
    assert!(v.get("delay_mutual_information").is_some());
    assert_eq!(v["embedding_fnn"], 2);

    let o = run(&[
        "lyapunov",
        "--data",
        c,
        "--column",
        "x",
        "--embedding",
        "2",
        "--delay",
        "1",
        "--json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["mle"].as_f64().unwrap() > 0.2, "{}", v["mle"]);
    assert_eq!(v["unit"], "per sample");
    let o = run(&[
        "lyapunov",
        "--data",
        c,
        "--column",
        "x",
        "--embedding",
        "2",
        "--delay",
        "1",
        "--method",
        "kantz",
        "--json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["mle"].as_f64().unwrap() > 0.2, "Kantz {}", v["mle"]);
    assert!(v["method"].as_str().unwrap().starts_with("Kantz"));

    let o = run(&["dimension", "--data", c, "--column", "nope", "--json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no column `nope`"));
    let flat = dir.join("flat.csv");
    std::fs::write(&flat, format!("x\n{}", "1.0\n".repeat(500))).unwrap();
    let o = run(&["dimension", "--data", flat.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("constant"));
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "x\n1\n2\nthree\n").unwrap();
    let o = run(&["embed", "--data", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(o.stdout.is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The `diagnostics` analysis writes the D₂ and Lyapunov figures with the orbit/spectrum set,
/// and reports per signal `d2` (or null with a warning), `fit_range`, `mle_rosenstein`, and the
/// model's `mle` with its unit. At s = 0.33 the model's exponent is positive (chaotic window of
/// the default set; 1.16 per unit τ in the full-length run): asserted by sign only (short run).
#[test]
fn diagnostics_analysis_writes_dimension_and_lyapunov_figures() {
    let dir = tmp("diag");
    std::fs::create_dir_all(&dir).unwrap();
    let study = dir.join("study.toml");
    std::fs::write(
        &study,
        "preset = \"water-gear-rotor\"\n[model]\nspeed_ratio = 0.33\n[integration]\ntransient_revolutions = 100\nrecorded_revolutions = 20\n\
         [[analysis]]\nkind = \"diagnostics\"\nsignals = [\"x_b\", \"x_r\"]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let o = run(&[
        "run",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let a = &v["analyses"][0];
    assert_eq!(a["kind"], "diagnostics");
    assert!(a["mle"].as_f64().unwrap() > 0.0);
    assert!(a["unit"].as_str().unwrap().contains("τ"));
    let sigs = a["signals"].as_array().unwrap();
    assert_eq!(sigs.len(), 2);
    for s in sigs {
        assert!(s["d2"].is_f64() || !s["warnings"].as_array().unwrap().is_empty());
        assert!(s["mle_rosenstein"].is_f64());
    }
    for f in [
        "diagnostics-dimension.png",
        "diagnostics-lyapunov.svg",
        "diagnostics-orbits.png",
        "diagnostics-spectrum.png",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `gearwhirl map` runs a study's two-parameter map: one cell per (x, y) with status, class and
/// MLE, a CSV with a row per cell and a figure; the period-1 corner (s = 1.0, large damping) is
/// classified period-1 with a negative exponent; a study without a map is bad input (exit 2).
#[test]
fn map_writes_a_class_grid() {
    let dir = tmp("map");
    std::fs::create_dir_all(&dir).unwrap();
    let study = dir.join("m.toml");
    std::fs::write(
        &study,
        "preset = \"water-gear-rotor\"\n[integration]\ntransient_revolutions = 150\nrecorded_revolutions = 10\n\
         [[analysis]]\nkind = \"map\"\nx = \"s\"\nx_from = 0.6\nx_to = 1.0\nx_steps = 3\ny = \"xi_r\"\ny_from = 0.1\ny_to = 0.3\ny_steps = 2\n",
    )
    .unwrap();
    let out = dir.join("out");
    let o = run(&[
        "map",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let cells = v["analyses"][0]["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 6);
    let corner = cells
        .iter()
        .find(|c| c["x"] == 1.0 && c["y"] == 0.3)
        .unwrap();
    assert_eq!(corner["class"], "period-1");
    assert!(corner["mle"].as_f64().unwrap() < 0.0);
    assert_eq!(corner["mle_status"], "ok");
    assert!(corner["mle_standard_error"].as_f64().unwrap() > 0.0);
    assert_eq!(
        std::fs::read_to_string(out.join("map-s-xi_r.csv"))
            .unwrap()
            .lines()
            .count(),
        7
    );
    assert!(out.join("map-s-xi_r.png").exists());
    let plain = dir.join("plain.toml");
    std::fs::write(
        &plain,
        "preset = \"water-gear-rotor\"\n[[analysis]]\nkind = \"simulate\"\n",
    )
    .unwrap();
    let o = run(&["map", plain.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).unwrap();
}
