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
        (
            &["--set", "model.film_law=finite-element"],
            "unknown variant",
        ),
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

/// Published Hénon D₂ (Grassberger & Procaccia 1983: 1.21 ± 0.01 from 15 000 points;
/// reference-values §1).
const HENON_D2: f64 = 1.21;

/// Published Hénon λ₁ per iteration (Sprott 2003; reference-values §1).
const HENON_LAMBDA: f64 = 0.41922;
/// Relative band on λ₁ from data: the library's band for the same estimators (issue 3's
/// ±10 %, `lyapunov_data.rs`); the curve of a map saturates within ~15 steps, so only a
/// handful of points are fitted.
const HENON_LAMBDA_BAND: f64 = 0.10;

/// The time-series commands on a Hénon series. `dimension` on 15 000 points (as GP 1983), m = 2,
/// delay 1, no Theiler window (a map), radii 10⁻³ … 1 sd (`--radii 0.001:1:40`, three decades:
/// reference-values §1 asks for a wide range because the local slopes oscillate) gives
/// D₂ = `HENON_D2` within `D2_BAND`, with the JSON keys `d2`, `fit_range`, `embedding`, `delay`,
/// `theiler`, `radii_sd`; `embed` has `delay_autocorrelation`, `delay_mutual_information`,
/// `embedding_fnn` (FNN suggests m = 2 for Hénon: Kennel et al. 1992); `lyapunov --data`
/// (Rosenstein and Kantz) has `mle` and `unit`, within `HENON_LAMBDA_BAND` of `HENON_LAMBDA`. Bad data (missing column, constant
/// series, malformed file) and a bad `--radii` exit 2 with nothing on stdout.
#[test]
fn time_series_commands_on_henon_data() {
    let dir = tmp("series");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("henon.csv");
    henon_csv(&csv, 15_000);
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
        "--radii",
        "0.001:1:40",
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
    assert!((d2 - HENON_D2).abs() < D2_BAND, "D2 = {d2}");
    assert!(v["fit_range"].as_array().unwrap().len() == 2);
    assert_eq!(v["embedding"], 2);
    assert_eq!(v["delay"], 1);
    assert_eq!(v["theiler"], 0);
    assert_eq!(v["radii_sd"], serde_json::json!([0.001, 1.0, 40]));
    assert_eq!(v["radii"].as_array().unwrap().len(), 40);
    for bad in [
        "0:1:10",
        "0.5:0.1:10",
        "0.1:0.5:1",
        "0.1:0.5",
        "a:b:c",
        "0.1:inf:8",
        "0.1:0.5:5000",
    ] {
        let o = run(&[
            "dimension",
            "--data",
            c,
            "--column",
            "x",
            "--radii",
            bad,
            "--json",
        ]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("--radii") && err.contains("0 < LO < HI"),
            "{bad}: {err}"
        );
        assert!(o.stdout.is_empty(), "{bad}");
    }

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
    let l = v["mle"].as_f64().unwrap();
    assert!(
        (l - HENON_LAMBDA).abs() < HENON_LAMBDA_BAND * HENON_LAMBDA,
        "{l}"
    );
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
    let l = v["mle"].as_f64().unwrap();
    assert!(
        (l - HENON_LAMBDA).abs() < HENON_LAMBDA_BAND * HENON_LAMBDA,
        "Kantz {l}"
    );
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

/// A `diagnostics` study at speed ratio `s` with `transient` + `recorded` revolutions.
fn diagnostics_study(dir: &Path, s: f64, transient: u32, recorded: u32, signals: &str) -> PathBuf {
    let study = dir.join(format!("study-{s}.toml"));
    std::fs::write(
        &study,
        format!(
            "preset = \"water-gear-rotor\"\n[model]\nspeed_ratio = {s}\n[integration]\n\
             transient_revolutions = {transient}\nrecorded_revolutions = {recorded}\n\
             [[analysis]]\nkind = \"diagnostics\"\nsignals = [{signals}]\n"
        ),
    )
    .unwrap();
    study
}

/// Runs `run STUDY --out OUT --json` and returns the first analysis of the summary.
fn run_first_analysis(study: &Path, out: &Path) -> Value {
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
    v["analyses"][0].clone()
}

/// The project's band on a D₂ estimate (reference-values §1, test design 4: "assert D₂ within
/// ±0.05").
const D2_BAND: f64 = 0.05;

/// The `diagnostics` analysis at the period-1 point s = 1.0 (the stroboscopic section is a fixed
/// point there: `simulate_json_has_status_and_poincare`), against the oracles of a limit cycle:
/// - each signal traces a closed curve, so D₂ = 1 (the sine test's oracle), within `D2_BAND`;
/// - neighbours on a periodic orbit do not separate: Rosenstein reports the specific warning
///   "no exponential divergence" (the curve rises by less than `min_growth` = 1) and its
///   whole-curve slope is bounded by that rise: a least-squares slope over K steps of a curve
///   whose range is below 1 is below 1.5/K per sample (the extreme is a unit step at K/2), i.e.
///   1.5/(K·Δτ) per unit τ;
/// - the model's Benettin exponent is negative (a stable cycle);
///
/// and the figures are written.
#[test]
fn diagnostics_of_a_period_one_orbit() {
    let dir = tmp("diag1");
    std::fs::create_dir_all(&dir).unwrap();
    let study = diagnostics_study(&dir, 1.0, 300, 20, "\"x_b\", \"x_g\", \"x_r\"");
    let out = dir.join("out");
    let a = run_first_analysis(&study, &out);
    assert_eq!(a["kind"], "diagnostics");
    assert!(a["mle"].as_f64().unwrap() < 0.0, "{}", a["mle"]);
    assert!(a["unit"].as_str().unwrap().contains("τ"));
    // 20 revolutions of 600 samples: K = min(12 000/20, 500) steps of Δτ = 2π/600.
    let slope_bound = 1.5 / (500.0 * std::f64::consts::TAU / 600.0);
    let sigs = a["signals"].as_array().unwrap();
    assert_eq!(sigs.len(), 3);
    for s in sigs {
        let d2 = s["d2"].as_f64().unwrap_or_else(|| panic!("{s}"));
        assert!((d2 - 1.0).abs() < D2_BAND, "{}: D2 = {d2}", s["signal"]);
        let warnings: Vec<&str> = s["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w.as_str().unwrap())
            .collect();
        assert!(
            warnings
                .iter()
                .any(|w| w.starts_with("Rosenstein") && w.contains("no exponential divergence")),
            "{warnings:?}"
        );
        let l = s["mle_rosenstein"].as_f64().unwrap();
        assert!(l.abs() < slope_bound, "{}: {l}", s["signal"]);
        assert_eq!(s["theiler"], 600, "one revolution");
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

/// Issue 6, item 3: at s = 0.33 (chaotic: the model's exponent is positive, 1.2 per unit τ in
/// the full run) the Rosenstein divergence curve of x_b has no linear region. An exponent fitted
/// to the fallback range (3.33 per τ in the issue, against 1.2 from the equations) must not be
/// published: `mle_rosenstein` and its per-revolution value are null, with the "no linear
/// region" warning, as D₂ is null without a plateau.
#[test]
fn diagnostics_withhold_an_exponent_without_a_linear_region() {
    let dir = tmp("diag033");
    std::fs::create_dir_all(&dir).unwrap();
    let study = diagnostics_study(&dir, 0.33, 100, 20, "\"x_b\"");
    let a = run_first_analysis(&study, &dir.join("out"));
    assert!(a["mle"].as_f64().unwrap() > 0.0, "{}", a["mle"]);
    let s = &a["signals"][0];
    assert_eq!(s["signal"], "x_b");
    assert!(
        s["warnings"].as_array().unwrap().iter().any(|w| {
            let w = w.as_str().unwrap();
            w.starts_with("Rosenstein") && w.contains("no linear region")
        }),
        "{s}"
    );
    assert!(s["mle_rosenstein"].is_null(), "{s}");
    assert!(s["mle_rosenstein_per_revolution"].is_null(), "{s}");
    assert!(s["mle_rosenstein_fit_range"].is_null(), "{s}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Writes the first `n` values of the Lorenz x series of `shared/bench/lorenz_data.py`
/// (σ = 10, ρ = 28, β = 8/3, classical RK4 with dt = 0.01 from (1, 1, 1), 1000 samples
/// discarded; the stages in the script's order) as a CSV with the header `x`.
fn lorenz_csv(path: &Path, n: usize) {
    let f = |s: [f64; 3]| {
        [
            10.0 * (s[1] - s[0]),
            s[0] * (28.0 - s[2]) - s[1],
            s[0] * s[1] - 8.0 / 3.0 * s[2],
        ]
    };
    let h = 0.01;
    let mut s = [1.0f64, 1.0, 1.0];
    let mut text = String::from("x\n");
    for k in 0..1000 + n {
        if k >= 1000 {
            text.push_str(&format!("{:?}\n", s[0]));
        }
        let a = f(s);
        let b = f([0, 1, 2].map(|i| s[i] + 0.5 * h * a[i]));
        let c = f([0, 1, 2].map(|i| s[i] + 0.5 * h * b[i]));
        let d = f([0, 1, 2].map(|i| s[i] + h * c[i]));
        s = [0, 1, 2].map(|i| s[i] + h / 6.0 * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]));
    }
    std::fs::write(path, text).unwrap();
}

/// Runs a command that must succeed and returns its JSON summary.
fn json_of(args: &[&str]) -> Value {
    let o = run(args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("one JSON object on stdout")
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap().to_string())
        .collect()
}

/// Issue 6, item 1: `embed` applies Smith's criterion N ≥ 42^M with the library's M = m − 1 for
/// a suggested embedding dimension m (an attractor of dimension D needs m > D, so
/// ⌊D⌋ ≤ m − 1; seed 000 §7.5), not M = m. Lorenz (D ≈ 2.06) is unfolded by m = 3 (Kennel et
/// al. 1992), so M = 2 and 42² = 1764 samples are needed: 60 000 samples meet it (no warning;
/// the old command printed "42^3 = 74088"), 1 500 do not (one warning naming 42^2 = 1764).
#[test]
fn embed_applies_smith_with_m_minus_one() {
    let dir = tmp("smith");
    std::fs::create_dir_all(&dir).unwrap();
    let long = dir.join("lorenz60k.csv");
    lorenz_csv(&long, 60_000);
    let v = json_of(&[
        "embed",
        "--data",
        long.to_str().unwrap(),
        "--column",
        "x",
        "--json",
    ]);
    assert_eq!(v["embedding_fnn"], 3);
    assert_eq!(
        v["smith"],
        serde_json::json!({"integer_dimension": 2, "required_samples": 1764.0, "samples": 60000, "met": true})
    );
    let w = strings(&v["warnings"]);
    assert!(!w.iter().any(|w| w.contains("Smith")), "{w:?}");

    let short = dir.join("lorenz1500.csv");
    lorenz_csv(&short, 1500);
    let v = json_of(&[
        "embed",
        "--data",
        short.to_str().unwrap(),
        "--column",
        "x",
        "--delay",
        "10",
        "--max-dimension",
        "4",
        "--json",
    ]);
    assert_eq!(v["embedding_fnn"], 3);
    assert_eq!(v["smith"]["met"], false);
    let smith: Vec<String> = strings(&v["warnings"])
        .into_iter()
        .filter(|w| w.contains("Smith"))
        .collect();
    assert_eq!(smith.len(), 1, "{smith:?}");
    assert!(smith[0].contains("42^2 = 1764"), "{smith:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--threads N` configures the worker pool of every command, also those that read `--data`
/// and never load a study (it used to be applied only when a study was loaded, so
/// `dimension --data … --threads 1` ran on every core). Oracle: the pool size the command
/// reports (rayon's `current_num_threads`) equals N; `--threads 0` exits 2.
#[test]
fn threads_flag_sets_the_pool_of_every_command() {
    let dir = tmp("threads");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("henon.csv");
    henon_csv(&csv, 2000);
    let c = csv.to_str().unwrap();
    for t in ["1", "3"] {
        for cmd in [
            vec![
                "dimension",
                "--data",
                c,
                "--column",
                "x",
                "--embedding",
                "2",
                "--delay",
                "1",
            ],
            vec![
                "embed",
                "--data",
                c,
                "--column",
                "x",
                "--max-dimension",
                "3",
            ],
            vec![
                "lyapunov",
                "--data",
                c,
                "--column",
                "x",
                "--embedding",
                "2",
                "--delay",
                "1",
            ],
        ] {
            let mut a = cmd.clone();
            a.extend_from_slice(&["--threads", t, "--json"]);
            let v = json_of(&a);
            assert_eq!(v["threads"].to_string(), t, "{a:?}");
        }
    }
    let o = run(&["dimension", "--data", c, "--threads", "0", "--json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--threads"));
    assert!(o.stdout.is_empty());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The first lag with a non-positive biased autocorrelation (direct sum).
fn acf_first_zero(x: &[f64]) -> Option<usize> {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    (1..n / 10).find(|&k| {
        (0..n - k)
            .map(|t| (x[t] - mean) * (x[t + k] - mean))
            .sum::<f64>()
            <= 0.0
    })
}

/// Issue 6, item 2: for the signals of a simulated rotor the default Theiler window is one
/// revolution and the default delay the autocorrelation delay (seed 000 §7.5; reference-values
/// §6), and the JSON names the rule. Oracles: one revolution is steps_per_revolution / every
/// samples (600 at the default 600 steps and every sample; 200 with
/// `output.series_every = 3`); the delay equals the first zero of the autocorrelation of the same
/// signal, computed here by a direct sum from the series `simulate` writes. (The mean-period
/// window was 97–276 samples at s = 0.33, dominated by the mesh frequency.) A `--data` series
/// keeps the data-driven window (one mean period).
#[test]
fn model_signals_default_to_one_revolution_and_the_acf_delay() {
    let dir = tmp("modeldefaults");
    let sets = [
        "--set",
        "model.speed_ratio=0.33",
        "--set",
        "integration.transient_revolutions=100",
        "--set",
        "integration.recorded_revolutions=10",
    ];
    let mut a = vec!["dimension", "--radii", "0.1:0.5:8", "--json"];
    a.extend_from_slice(&sets);
    let v = json_of(&a);
    let sigs = v["signals"].as_array().unwrap();
    assert_eq!(sigs.len(), 3);
    let out = dir.join("sim");
    let mut s = vec!["simulate", "--out", out.to_str().unwrap()];
    s.extend_from_slice(&sets);
    assert_eq!(run(&s).status.code(), Some(0));
    let npy = out.join("simulate-series.npy");
    let columns = std::fs::read_to_string(out.join("simulate-series.columns.txt")).unwrap();
    let names: Vec<&str> = columns.trim().split(',').collect();
    for sig in sigs {
        let name = sig["signal"].as_str().unwrap();
        assert_eq!(sig["theiler"], 600, "{name}");
        assert_eq!(
            sig["theiler_rule"], "one revolution (600 samples)",
            "{name}"
        );
        assert_eq!(
            sig["delay_rule"], "first zero of the autocorrelation",
            "{name}"
        );
        let col = names.iter().position(|c| *c == name).unwrap().to_string();
        let x = gearwhirl::io::read_series(&npy, Some(&col)).unwrap();
        assert_eq!(x.len(), 6000);
        let zero = acf_first_zero(&x).unwrap();
        assert_eq!(sig["delay"], zero, "{name}");
        assert_eq!(sig["delay_choice"]["autocorrelation_first_zero"], zero);
    }
    let mut a = vec!["dimension", "--radii", "0.1:0.5:8", "--json"];
    a.extend_from_slice(&sets);
    a.extend_from_slice(&["--set", "output.series_every=3"]);
    let v = json_of(&a);
    assert_eq!(v["theiler"], 200);
    assert_eq!(v["theiler_rule"], "one revolution (200 samples)");
    // A measured series: one mean period, and the smaller of the AMI and ACF delays.
    let csv = dir.join("lorenz.csv");
    lorenz_csv(&csv, 5000);
    let v = json_of(&[
        "dimension",
        "--data",
        csv.to_str().unwrap(),
        "--radii",
        "0.1:0.5:8",
        "--json",
    ]);
    assert_eq!(
        v["theiler_rule"],
        "one mean period (spectral mean frequency)"
    );
    assert_eq!(v["delay_rule"], "first minimum of the mutual information");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 6, item 3, for `lyapunov --data`: independent noise has no deterministic divergence
/// (the nearest neighbours' separation jumps to the attractor size at the first step), so the
/// divergence curve has no linear region and neither Rosenstein nor Kantz may publish an
/// exponent: `mle`, `mle_per_sample` and `fit_range` are null, with the "no linear region"
/// warning (they used to be numbers from the 10–50 % fallback fit).
#[test]
fn lyapunov_data_publishes_no_exponent_without_a_linear_region() {
    let dir = tmp("noise");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("noise.csv");
    // SplitMix64 uniform samples in [−1, 1).
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut text = String::from("x\n");
    for _ in 0..5000 {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        text.push_str(&format!(
            "{:?}\n",
            (z >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        ));
    }
    std::fs::write(&csv, text).unwrap();
    for method in ["rosenstein", "kantz"] {
        let v = json_of(&[
            "lyapunov",
            "--data",
            csv.to_str().unwrap(),
            "--column",
            "x",
            "--embedding",
            "3",
            "--delay",
            "1",
            "--method",
            method,
            "--json",
        ]);
        assert!(v["mle"].is_null(), "{method}: {}", v["mle"]);
        assert!(v["mle_per_sample"].is_null(), "{method}");
        assert!(v["fit_range"].is_null(), "{method}");
        assert!(
            strings(&v["warnings"])
                .iter()
                .any(|w| w.contains("no linear region")),
            "{method}: {}",
            v["warnings"]
        );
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

/// The amplitude at `order` of `column` in a CSV whose first or third column is the order.
fn amplitude_at(csv: &str, order_col: usize, order: f64, col: usize) -> f64 {
    csv.lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .find(|r| r[order_col] == order)
        .map(|r| r[col])
        .expect("order present")
}

/// The seed-000 spectrum cascade. Oracle: on a period-1 orbit (s = 0.5) the cascade run,
/// started from the sweep point's final state, repeats the recorded revolutions of `simulate`
/// at the same point, so its 1× amplitude equals simulate's spectrum (relative 1e-9); the
/// largest component of the synchronous response is 1×; a signal that is not a state exits 2
/// and writes nothing.
#[test]
fn seed000_waterfall_matches_the_simulated_spectrum() {
    let set = [
        "--set",
        "integration.transient_revolutions=100",
        "--set",
        "integration.recorded_revolutions=20",
    ];
    let out = tmp("waterfall");
    let mut args = vec![
        "bifurcation",
        "--param",
        "s",
        "--from",
        "0.5",
        "--to",
        "0.7",
        "--steps",
        "2",
        "--waterfall",
        "x_b",
        "--json",
        "--out",
    ];
    args.push(out.to_str().unwrap());
    args.extend(set);
    let o = run(&args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let lines = v["waterfall"]["lines"].as_array().unwrap();
    assert_eq!(lines.len(), 2);
    for l in lines {
        assert_eq!(l["status"], "ok");
        assert_eq!(l["peak_order"], 1.0, "{l}");
    }
    assert_eq!(v["points"].as_array().unwrap().len(), 2);
    assert!(out.join("bifurcation-s-waterfall.png").is_file());
    let cascade = std::fs::read_to_string(out.join("bifurcation-s-waterfall.csv")).unwrap();
    let sim = tmp("waterfall-sim");
    let mut args = vec!["simulate", "--set", "model.speed_ratio=0.5", "--out"];
    args.push(sim.to_str().unwrap());
    args.extend(set);
    assert_eq!(run(&args).status.code(), Some(0));
    let spectrum = std::fs::read_to_string(sim.join("simulate-spectrum.csv")).unwrap();
    let a = cascade
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|v| v.parse::<f64>().unwrap())
                .collect::<Vec<_>>()
        })
        .find(|r| r[0] == 0.5 && r[2] == 1.0)
        .map(|r| r[4])
        .unwrap();
    let b = amplitude_at(&spectrum, 0, 1.0, 1);
    assert!(((a - b) / b).abs() < 1e-9, "cascade {a} vs simulate {b}");
    let bad = tmp("waterfall-bad");
    let o = run(&[
        "bifurcation",
        "--param",
        "s",
        "--from",
        "0.5",
        "--to",
        "0.7",
        "--steps",
        "2",
        "--waterfall",
        "x_nope",
        "--out",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--waterfall"));
    assert!(!bad.exists());
}

/// `--set parameters.water_temperature_c=40` (an optional key) takes the viscosity from the
/// Vogel law: the mean Reynolds number rises by μ(default 1.0e-3 Pa·s)/μ_Vogel(40 °C) = 1.535
/// (±0.005, the law's value 6.51e-4 Pa·s); 140 °C is bad input naming the key, exit 2, nothing
/// written.
#[test]
fn water_temperature_key_sets_the_viscosity() {
    let re = |extra: &[&str]| -> f64 {
        let mut args = vec!["simulate", "--json"];
        args.extend(FAST);
        args.extend(extra);
        let o = run(&args);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v: Value = serde_json::from_slice(&o.stdout).unwrap();
        v["reynolds"].as_f64().unwrap()
    };
    let ratio = re(&["--set", "parameters.water_temperature_c=40"]) / re(&[]);
    assert!((ratio - 1.535).abs() < 0.005, "{ratio}");
    let out = tmp("hot-water");
    let o = run(&[
        "simulate",
        "--set",
        "parameters.water_temperature_c=140",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("parameters.water_temperature_c"));
    assert!(!out.exists());
}

/// A bundled example study file.
fn example(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
        .to_str()
        .unwrap()
        .to_string()
}

/// One invocation of every command that takes `--out`, with the study it needs (defaults
/// that would compute for seconds to minutes if the `--out` check came after the work).
fn every_out_command() -> Vec<Vec<String>> {
    let cmds: [&[&str]; 11] = [
        &["simulate"],
        &[
            "bifurcation",
            "--param",
            "s",
            "--from",
            "1",
            "--to",
            "2",
            "--steps",
            "2",
        ],
        &["run", &example("quick-speed-sweep.toml")],
        &["map", &example("seed000-map-s-xi.toml")],
        &["lyapunov"],
        &["dimension"],
        &["embed"],
        &["equilibrium"],
        &["stability"],
        &["bearing"],
        &[
            "response",
            "--param",
            "pinion_speed_rpm",
            "--from",
            "8000",
            "--to",
            "9000",
            "--steps",
            "2",
        ],
    ];
    cmds.iter()
        .map(|c| c.iter().map(|s| s.to_string()).collect())
        .collect()
}

/// `--out` naming an existing regular file is refused by every command at once (exit 2, the
/// message names `--out` and the path), and the file is left as it was. Before this check,
/// `simulate --out FILE` ran all its revolutions and then failed with exit 1.
#[test]
fn out_that_is_a_file_is_refused_by_every_command_before_computing() {
    let dir = tmp("out-file");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("results.txt");
    std::fs::write(&file, "keep me").unwrap();
    for cmd in every_out_command() {
        let mut a: Vec<&str> = cmd.iter().map(String::as_str).collect();
        a.extend(["--out", file.to_str().unwrap()]);
        let o = run(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{cmd:?}: {err}");
        assert!(
            err.contains("--out") && err.contains(file.to_str().unwrap()),
            "{cmd:?}: {err}"
        );
        assert!(err.contains("existing file"), "{cmd:?}: {err}");
        assert!(o.stdout.is_empty(), "{cmd:?}");
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep me");
    }
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().collect();
    assert_eq!(left.len(), 1, "nothing but the file in {}", dir.display());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--out` below a regular file (a path component that is a file, so the folder cannot be
/// created) is refused before any work: exit 2, `--out` and the path named, nothing created.
#[test]
fn out_below_a_file_is_refused_and_nothing_is_created() {
    let dir = tmp("out-below-file");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("plain");
    std::fs::write(&file, "x").unwrap();
    let out = file.join("sub").join("deeper");
    for cmd in [
        vec!["simulate"],
        vec!["equilibrium"],
        vec!["run", "EXAMPLE"],
    ] {
        let ex = example("quick-speed-sweep.toml");
        let mut a: Vec<&str> = cmd
            .iter()
            .map(|s| if *s == "EXAMPLE" { ex.as_str() } else { s })
            .collect();
        a.extend(["--out", out.to_str().unwrap()]);
        let o = run(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{cmd:?}: {err}");
        assert!(
            err.contains("--out") && err.contains(out.to_str().unwrap()),
            "{cmd:?}: {err}"
        );
        assert!(err.contains("cannot create"), "{cmd:?}: {err}");
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The writability probe leaves no trace: an existing results folder is reused by a second
/// run (its files replaced, nothing else added), a new nested folder works, and a refused
/// input after a passing `--out` check leaves no folder behind.
#[test]
fn out_probe_keeps_existing_folders_working_and_leaves_no_trace() {
    let out = tmp("out-rerun").join("nested").join("results");
    let mut a = vec!["simulate", "--out", out.to_str().unwrap()];
    a.extend_from_slice(&FAST);
    let o = run(&a);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let names = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    };
    let first = names(&out);
    assert!(first.iter().any(|n| n == "manifest.json"), "{first:?}");
    let o = run(&a);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(
        names(&out),
        first,
        "a re-run writes the same files, no probe left"
    );
    assert!(!first.iter().any(|n| n.contains("probe")), "{first:?}");
    // Bad input after the --out check: the probe's folders are removed again.
    let fresh = tmp("out-fresh").join("a").join("b");
    let o = run(&[
        "simulate",
        "--set",
        "model.speed_ratio=-1",
        "--out",
        fresh.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!fresh.parent().unwrap().parent().unwrap().exists());
    std::fs::remove_dir_all(out.parent().unwrap().parent().unwrap()).unwrap();
}

/// Physically absurd values are refused before any output: exit 2, the message names the
/// field and its allowed range, no output folder appears (seed 000, sweeps and seed 001).
#[test]
fn absurd_values_name_field_and_range_before_output() {
    let cases: [(&[&str], &str, &str); 9] = [
        (
            &["simulate", "--set", "model.speed_ratio=1e308"],
            "`model.speed_ratio` = 1e308",
            "(0, 100]",
        ),
        (
            &["simulate", "--set", "parameters.radial_clearance_m=0.5"],
            "parameters.radial_clearance_m",
            "(0, 0.1)",
        ),
        (
            &["simulate", "--set", "parameters.rotor_mass_kg=1e9"],
            "parameters.rotor_mass_kg",
            "(0, 1e6]",
        ),
        (
            &["simulate", "--set", "parameters.mesh_damping_ratio=50"],
            "parameters.mesh_damping_ratio",
            "[0, 10]",
        ),
        (
            &[
                "simulate",
                "--set",
                "integration.recorded_revolutions=4000000000",
            ],
            "integration.recorded_revolutions",
            "[1, 1000000]",
        ),
        (
            &[
                "simulate",
                "--set",
                "integration.recorded_revolutions=100000",
            ],
            "integration.recorded_revolutions",
            "recorded steps, at most 10000000",
        ),
        (
            &[
                "bifurcation",
                "--param",
                "xi_r",
                "--from",
                "0.1",
                "--to",
                "20",
                "--steps",
                "3",
            ],
            "xi_r (damping ratio)",
            "[0, 10]",
        ),
        (
            &["equilibrium", "--set", "operating.pinion_speed_rpm=1e9"],
            "operating.pinion_speed_rpm",
            "(0, 1e6]",
        ),
        (
            &["stability", "--set", "newmark.duration_s=1e6"],
            "newmark.duration_s",
            "(0, 100]",
        ),
    ];
    for (args, field, range) in cases {
        let out = tmp("absurd");
        let mut a = args.to_vec();
        a.extend(["--out", out.to_str().unwrap()]);
        let o = run(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(field) && err.contains(range),
            "{args:?}: {err}"
        );
        assert!(o.stdout.is_empty(), "{args:?}");
        assert!(!out.exists(), "no output folder for {args:?}");
    }
}

/// A `--data` CSV with a ragged row, a non-numeric cell or a NaN is refused (exit 2) with the
/// 1-based line (and the field counts, or the column), and nothing is written to `--out`.
#[test]
fn data_csv_errors_name_the_line_and_write_nothing() {
    let dir = tmp("ragged");
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("series.csv");
    for (text, needles) in [
        (
            "t,x\n0,1\n1,2\n2,3,4\n",
            &["line 4 has 3 fields", "header (line 1) has 2"][..],
        ),
        (
            "t,x\n0,1\n1,oops\n",
            &["line 3, column `x`", "not a number"][..],
        ),
        (
            "t,x\n0,1\n1,NaN\n",
            &["line 3, column `x`", "not finite"][..],
        ),
        ("t,x\n", &["empty"][..]),
    ] {
        std::fs::write(&csv, text).unwrap();
        let out = dir.join("out");
        for cmd in ["embed", "dimension", "lyapunov"] {
            let o = run(&[
                cmd,
                "--data",
                csv.to_str().unwrap(),
                "--column",
                "x",
                "--out",
                out.to_str().unwrap(),
            ]);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{cmd} {text:?}: {err}");
            for n in needles {
                assert!(err.contains(n), "{cmd} {text:?}: {err}");
            }
            assert!(!out.exists(), "{cmd} {text:?}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
