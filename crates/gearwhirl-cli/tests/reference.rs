//! End-to-end tests of the reference presets (`--preset lorenz | rossler | henon | logistic |
//! duffing | linear-oscillator`): known answers through the whole command line, the W8
//! yardstick's exponents, files and JSON, and bad input. Each run takes well under a second
//! in the optimised test profile.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearwhirl"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearwhirl-ref-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("binary runs")
}

/// Runs a command that must succeed and returns its JSON summary.
fn json_of(args: &[&str]) -> Value {
    let o = run(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("one JSON object on stdout")
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn rel(got: f64, want: f64) -> f64 {
    ((got - want) / want).abs()
}

/// The W8 settings as keys: RK4 Δt = 0.01 from (1, 1, 1), 1 000 transient steps of the state
/// alone, T = 10⁴, renormalised every step.
const W8: [&str; 10] = [
    "--set",
    "integration.time_step=0.01",
    "--set",
    "integration.transient_time=10",
    "--set",
    "integration.duration=10000",
    "--set",
    "lyapunov.renormalisation_interval=1",
    "--preset",
    "lorenz",
];

/// The W8 C program (`shared/bench/lyap_c/lorenz_lyap.c`) compiled with
/// `gcc -O3 -march=native -ffp-contract=off` and printing 17 digits: `mle`, then `spectrum`.
const C_W8_MLE: f64 = 0.905_545_271_375_663_32;
/// See [`C_W8_MLE`].
const C_W8_SPECTRUM: [f64; 3] = [
    0.905_499_743_817_142_16,
    -0.000_159_084_944_345_15,
    -14.571_905_120_101_980_91,
];

/// Oracle: the example, `lyapunov --preset lorenz --spectrum` with the W8 keys:
/// reference-values §1, λ = (0.9056, 0, −14.5723) (Sprott) with λ₁ within 1 %, |λ₂| < 0.01,
/// λ₃ within 0.5 %; per unit time; `mle` is λ₁ of the spectrum. And the C yardstick: the same
/// arithmetic (the C program without FMA contraction) gives the same state trajectory bit for
/// bit, so the exponents agree up to the rounding of the tangent normalisation (reciprocal
/// instead of division, two Gram–Schmidt passes, logs of products): measured ≤ 6e-13; 1e-10.
/// (The stock `-march=native` C build fuses multiply-adds and differs by ~5e-4, the finite-T
/// scatter of a different trajectory.)
#[test]
fn lorenz_w8_spectrum_and_mle_match_sprott_and_the_c_yardstick() {
    const LAMBDA1_REL: f64 = 0.01;
    const LAMBDA2_ABS: f64 = 0.01;
    const LAMBDA3_REL: f64 = 0.005;
    const C_AGREEMENT_ABS: f64 = 1e-10;
    let mut args = vec!["lyapunov", "--spectrum", "--json"];
    args.extend_from_slice(&W8);
    let d = json_of(&args);
    let l = f64s(&d["spectrum"]);
    let known = f64s(&d["known_answer"]["exponents"]);
    assert_eq!(known, vec![0.9056, 0.0, -14.5723]);
    assert!(rel(l[0], known[0]) < LAMBDA1_REL, "{l:?}");
    assert!(l[1].abs() < LAMBDA2_ABS, "{l:?}");
    assert!(rel(l[2], known[2]) < LAMBDA3_REL, "{l:?}");
    assert_eq!(d["mle"].as_f64(), Some(l[0]));
    assert_eq!(d["unit"], "1/t (per unit time)");
    let ky = d["kaplan_yorke_dimension"].as_f64().unwrap();
    assert!((ky - 2.062).abs() < 0.005, "D_KY {ky}");
    for k in 0..3 {
        assert!(
            (l[k] - C_W8_SPECTRUM[k]).abs() < C_AGREEMENT_ABS,
            "λ{} = {} vs C {}",
            k + 1,
            l[k],
            C_W8_SPECTRUM[k]
        );
    }
    let mut args = vec!["lyapunov", "--json"];
    args.extend_from_slice(&W8);
    let d = json_of(&args);
    let mle = d["mle"].as_f64().unwrap();
    assert!(rel(mle, known[0]) < LAMBDA1_REL, "{mle}");
    assert!(
        (mle - C_W8_MLE).abs() < C_AGREEMENT_ABS,
        "{mle} vs C {C_W8_MLE}"
    );
    assert!(d["method"].as_str().unwrap().contains("tangent vector"));
}

/// Oracle: reference-values §1, Σλ = −(σ + 1 + β) exactly (constant divergence), to 1e-6
/// relative: at Δt = 0.002 RK4's determinant error is ~1e-8 relative (it is 7.5e-6 at
/// Δt = 0.01, falling like Δt⁴). The sum does not need a long run: T = 100. Also through a
/// study file with `preset = "lorenz"` (same schema as the `--set` keys).
#[test]
fn lorenz_spectrum_sum_is_the_divergence_also_from_a_study_file() {
    const SUM_REL: f64 = 1e-6;
    let dir = tmp("lorenz-file");
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("lorenz.toml");
    std::fs::write(
        &f,
        "preset = \"lorenz\"\n[parameters]\nrho = 28.0\n[integration]\ntime_step = 0.002\nduration = 100.0\n",
    )
    .unwrap();
    let from_file = json_of(&["lyapunov", f.to_str().unwrap(), "--spectrum", "--json"]);
    let from_sets = json_of(&[
        "lyapunov",
        "--preset",
        "lorenz",
        "--set",
        "integration.time_step=0.002",
        "--set",
        "integration.duration=100",
        "--spectrum",
        "--json",
    ]);
    assert_eq!(from_file["spectrum"], from_sets["spectrum"]);
    let sum = from_file["spectrum_sum"].as_f64().unwrap();
    let exact = from_file["known_answer"]["sum"].as_f64().unwrap();
    assert_eq!(exact, -(10.0 + 1.0 + 8.0 / 3.0));
    assert!(rel(sum, exact) < SUM_REL, "{sum} vs {exact}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Oracle: reference-values §1, Hénon λ = (0.41922, −1.62319) (Sprott) within 1 % (10⁶
/// iterations) and Σλ = ln b exactly (every factor has ln|det J| = ln 0.3; rounding only):
/// 1e-10 relative; per iteration. The logistic map at r = 4: λ = ln 2 within 1 %.
#[test]
fn henon_and_logistic_known_answers() {
    const LAMBDA_REL: f64 = 0.01;
    const SUM_REL: f64 = 1e-10;
    let d = json_of(&[
        "lyapunov",
        "--preset",
        "henon",
        "--spectrum",
        "--set",
        "integration.iterations=1000000",
        "--json",
    ]);
    let l = f64s(&d["spectrum"]);
    assert!(rel(l[0], 0.41922) < LAMBDA_REL, "{l:?}");
    assert!(rel(l[1], -1.62319) < LAMBDA_REL, "{l:?}");
    let sum = d["spectrum_sum"].as_f64().unwrap();
    assert!(rel(sum, 0.3f64.ln()) < SUM_REL, "{sum}");
    assert_eq!(d["unit"], "per iteration");
    let d = json_of(&[
        "lyapunov",
        "--preset",
        "logistic",
        "--set",
        "integration.iterations=1000000",
        "--json",
    ]);
    let mle = d["mle"].as_f64().unwrap();
    assert!(rel(mle, std::f64::consts::LN_2) < LAMBDA_REL, "{mle}");
    assert_eq!(d["unit"], "per iteration");
}

/// Oracle: reference-values §5, the stroboscopic section of the damped forced linear
/// oscillator is the steady-state phasor `steady_state(0)` (closed form, printed as
/// `exact_fixed_point`): every point within 1e-8 at 400 steps per period (RK4's steady-state
/// error is O((ΩΔt)⁴), 3.8e-7 at 100 steps per period). `--out` writes the trajectory (CSV,
/// NPY), the section CSV, the figures and the manifest.
#[test]
fn linear_oscillator_section_is_the_phasor_and_files_are_written() {
    const FIXED_POINT_TOL: f64 = 1e-8;
    let out = tmp("linear");
    let d = json_of(&[
        "simulate",
        "--preset",
        "linear-oscillator",
        "--set",
        "integration.steps_per_period=400",
        "--set",
        "integration.periods=20",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(d["status"], "ok");
    let s = &d["section"];
    assert_eq!(s["kind"], "stroboscopic");
    assert_eq!(s["points"], 20);
    let exact = [
        s["exact_fixed_point"]["x"].as_f64().unwrap(),
        s["exact_fixed_point"]["v"].as_f64().unwrap(),
    ];
    for (i, name) in ["x", "v"].iter().enumerate() {
        for p in f64s(&s[*name]) {
            assert!(
                (p - exact[i]).abs() < FIXED_POINT_TOL,
                "{name}: {p} vs {}",
                exact[i]
            );
        }
    }
    assert!(d["final_state"]["x"].is_f64() && d["final_state"]["v"].is_f64());
    for f in [
        "linear-oscillator-trajectory.csv",
        "linear-oscillator-trajectory.npy",
        "linear-oscillator-section.csv",
        "linear-oscillator-series.png",
        "linear-oscillator-phase.svg",
        "linear-oscillator-section.png",
        "manifest.json",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let csv = std::fs::read_to_string(out.join("linear-oscillator-trajectory.csv")).unwrap();
    assert_eq!(csv.lines().next(), Some("t,x,v"));
    assert_eq!(csv.lines().count(), 1 + 20 * 400 + 1);
    std::fs::remove_dir_all(&out).unwrap();
}

/// Oracle: reference-values §1 test design item 4, D₂ within ±0.05 fitted over at least 1.5
/// decades of r: Hénon 1.21 (GP 1983, 20 000 iterates) and Lorenz 2.05 (GP 1983; x sampled
/// every 0.04 over T = 1 000, 25 001 samples), with the data-driven defaults (delay from the
/// mutual information / autocorrelation, m = 4, Theiler window of one mean period). `embed`
/// finds m = 3 for Lorenz x (false nearest neighbours).
#[test]
fn dimension_and_embed_on_simulated_series() {
    const D2_ABS: f64 = 0.05;
    const MIN_DECADES: f64 = 1.5;
    let check = |d: &Value, want: f64| {
        let d2 = d["d2"].as_f64().expect("a D2");
        let r = f64s(&d["fit_range"]);
        assert!((d2 - want).abs() < D2_ABS, "D2 {d2} vs {want}");
        assert!((r[1] / r[0]).log10() >= MIN_DECADES, "fit range {r:?}");
    };
    let h = json_of(&["dimension", "--preset", "henon", "--json"]);
    assert_eq!(h["signal"], "x");
    check(&h, 1.21);
    let lorenz_series = [
        "--preset",
        "lorenz",
        "--set",
        "integration.duration=1000",
        "--set",
        "output.series_every=4",
        "--json",
    ];
    let mut args = vec!["dimension"];
    args.extend_from_slice(&lorenz_series);
    let l = json_of(&args);
    assert_eq!(l["samples"], 25_001);
    check(&l, 2.05);
    let mut args = vec!["embed", "--column", "x"];
    args.extend_from_slice(&lorenz_series);
    let e = json_of(&args);
    assert_eq!(e["embedding_fnn"], 3);
    assert_eq!(e["signal"], "x");
}

/// Bad input exits with 2, names the key (and the allowed range where there is one), prints
/// nothing on stdout and writes no output folder: an unknown key, a NaN, a non-positive step,
/// a duration that is not a whole number of steps, an unknown state, a value of the wrong
/// type, a key of another kind of preset, an unknown key in a study file.
#[test]
fn bad_input_exits_2_naming_the_key_and_writes_nothing() {
    let cases: [(&str, &[&str], &[&str]); 8] = [
        ("lorenz", &["parameters.sigmaa=1"], &["parameters.sigmaa"]),
        (
            "lorenz",
            &["parameters.rho=nan"],
            &["parameters.rho", "NaN", "finite"],
        ),
        (
            "lorenz",
            &["integration.time_step=0"],
            &["integration.time_step", "> 0"],
        ),
        (
            "rossler",
            &["integration.duration=10.005"],
            &["integration.duration", "whole multiple"],
        ),
        (
            "henon",
            &["analysis.signal=z"],
            &["analysis.signal", "x, y"],
        ),
        (
            "logistic",
            &["integration.iterations=many"],
            &["integration.iterations"],
        ),
        (
            "duffing",
            &["integration.time_step=0.01"],
            &["integration.time_step"],
        ),
        (
            "linear-oscillator",
            &["parameters.damping_ratio=-0.1"],
            &["parameters.damping_ratio", ">= 0"],
        ),
    ];
    for (preset, sets, needles) in cases {
        for command in ["simulate", "lyapunov"] {
            let out = tmp("bad");
            let mut a = vec![command, "--preset", preset, "--out", out.to_str().unwrap()];
            for s in sets {
                a.extend_from_slice(&["--set", s]);
            }
            let o = run(&a);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{a:?}: {err}");
            for n in needles {
                assert!(err.contains(n), "{a:?}: `{err}` lacks `{n}`");
            }
            assert!(o.stdout.is_empty(), "nothing on stdout for bad input");
            assert!(!out.exists(), "no output folder for bad input {a:?}");
        }
    }
    let dir = tmp("badfile");
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("s.toml");
    std::fs::write(&f, "preset = \"lorenz\"\n[integration]\nstep = 0.01\n").unwrap();
    let out = dir.join("out");
    let o = run(&[
        "simulate",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown field `step`"));
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A diverging run (Lorenz with Δt = 0.5, beyond RK4's stability) exits 1 and is reported as
/// `diverged`, with no numbers written: `simulate` writes no folder and no final state,
/// `lyapunov` prints nothing on stdout.
#[test]
fn divergence_is_reported_not_written() {
    let out = tmp("diverge");
    let o = run(&[
        "simulate",
        "--preset",
        "lorenz",
        "--set",
        "integration.time_step=0.5",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let d: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(d["status"], "diverged");
    assert!(d["final_state"].is_null() && d["section"].is_null());
    assert!(!out.exists());
    let o = run(&[
        "lyapunov",
        "--preset",
        "lorenz",
        "--set",
        "integration.time_step=0.5",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(o.stdout.is_empty());
    assert!(String::from_utf8_lossy(&o.stderr).contains("not finite"));
}

fn keys_of(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success());
    String::from_utf8(o.stdout).unwrap()
}

/// `keys --preset NAME` lists that preset's keys with their defaults (a study file that loads
/// back unchanged); `keys` alone still lists the rotor keys; the Lorenz hyperplane section and
/// its plane z = ρ − 1 are part of `simulate`.
#[test]
fn keys_per_preset_and_the_lorenz_section() {
    let k = keys_of(&["keys", "--preset", "lorenz"]);
    for line in [
        "sigma = 10.0",
        "rho = 28.0",
        "time_step = 0.01",
        "transient_time = 10.0",
        "renormalisation_interval = 1",
        "signal = \"z\"",
    ] {
        assert!(
            k.contains(line),
            "keys --preset lorenz lacks `{line}`:\n{k}"
        );
    }
    let k = keys_of(&["keys", "--preset", "henon"]);
    assert!(
        k.contains("a = 1.4") && k.contains("iterations = 20000"),
        "{k}"
    );
    assert!(!k.contains("[section]"));
    let rotor = keys_of(&["keys"]);
    assert!(rotor.contains("radial_clearance_m"), "{rotor}");
    let o = run(&["keys", "--preset", "pendulum"]);
    assert_eq!(o.status.code(), Some(2));

    let dir = tmp("keys");
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("lorenz.toml");
    std::fs::write(&f, keys_of(&["keys", "--preset", "lorenz"])).unwrap();
    let a = json_of(&[
        "simulate",
        f.to_str().unwrap(),
        "--set",
        "integration.duration=20",
        "--json",
    ]);
    let b = json_of(&[
        "simulate",
        "--preset",
        "lorenz",
        "--set",
        "integration.duration=20",
        "--json",
    ]);
    assert_eq!(a["final_state"], b["final_state"]);
    let s = &b["section"];
    assert_eq!(s["kind"], "hyperplane");
    assert_eq!(s["signal"], "z");
    assert_eq!(s["value"].as_f64(), Some(27.0));
    assert!(s["points"].as_u64().unwrap() > 10, "{s}");
    assert!(f64s(&s["z"]).iter().all(|z| (z - 27.0).abs() < 1e-9));
    remove(&dir);
}

fn remove(dir: &Path) {
    std::fs::remove_dir_all(dir).unwrap();
}

/// The rotor-only commands (`bifurcation`, `run`, `map`) refuse a reference preset (or a study
/// file naming one) with exit 2 and say which commands take it; the example study file
/// `examples/reference-lorenz-w8.toml` stays valid (run here with a short duration) and is the
/// W8 setting.
#[test]
fn rotor_commands_refuse_reference_presets_and_the_example_file_runs() {
    let example = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/reference-lorenz-w8.toml"
    );
    for args in [
        vec![
            "bifurcation",
            "--preset",
            "henon",
            "--param",
            "s",
            "--from",
            "1",
            "--to",
            "2",
            "--steps",
            "3",
        ],
        vec!["run", example],
        vec!["map", example],
    ] {
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains("reference system") && err.contains("lyapunov"),
            "{err}"
        );
    }
    let keys = keys_of(&["keys", "--preset", "lorenz"]);
    assert!(keys.contains("duration = 1000.0"));
    let d = json_of(&[
        "lyapunov",
        example,
        "--set",
        "integration.duration=10",
        "--json",
    ]);
    assert_eq!(d["clock"]["time_step"].as_f64(), Some(0.01));
    assert_eq!(d["clock"]["transient_steps"], 1000);
    assert_eq!(d["clock"]["steps"], 1000);
    assert_eq!(d["renormalisation_interval"], 1);
}
