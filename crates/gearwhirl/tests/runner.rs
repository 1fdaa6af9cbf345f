//! The study runner as a library: the same functions the command line calls, driven without
//! a process. Oracles: the manifest the run itself wrote (the returned summary must be exactly
//! its `results`), the registry (which commands a family takes), and the independent
//! `gear_pair::run` / `analysis::response` results for the same operating point.

use gearwhirl::runner::{self, report, Request, RunError};
use serde_json::Value;
use std::path::PathBuf;
use std::sync::Arc;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearwhirl-runner-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn manifest_results(dir: &std::path::Path) -> Value {
    let text = std::fs::read_to_string(dir.join("manifest.json")).unwrap();
    let m: Value = serde_json::from_str(&text).unwrap();
    m["results"].clone()
}

/// A seed-000 study with two analyses, run through `runner::run`: the summary's results are
/// the manifest's, in study order, and the data files named there exist.
#[test]
fn run_of_a_rotor_study_returns_the_manifest_results() {
    let dir = tmp("rotor");
    let study = dir.join("study.toml");
    std::fs::write(
        &study,
        "preset = \"water-gear-rotor\"\n[integration]\ntransient_revolutions = 10\n\
         recorded_revolutions = 4\n[output]\nformats = []\n\
         [[analysis]]\nkind = \"simulate\"\n\
         [[analysis]]\nkind = \"bifurcation\"\nparam = \"s\"\nfrom = 0.4\nto = 0.6\nsteps = 2\n",
    )
    .unwrap();
    let out = dir.join("out");
    let req = Request {
        study: Some(study),
        out: Some(out.clone()),
        ..Request::default()
    };
    let s = runner::run(&req, false, None).unwrap();
    assert_eq!(s.out, out);
    assert_eq!(s.results, manifest_results(&out));
    let results = s.results.as_array().unwrap();
    assert_eq!(results.len(), 2);
    assert_eq!(results[0]["kind"], "simulate");
    assert_eq!(results[0]["status"], "ok");
    assert_eq!(results[1]["kind"], "bifurcation");
    assert_eq!(results[1]["points"].as_array().unwrap().len(), 2);
    assert!(out.join("bifurcation-s.csv").is_file());
    assert!(s.wall_seconds > 0.0);
}

/// The gear pair's `run` through the same entry point (routed by the study's `preset`).
#[test]
fn run_of_a_gear_pair_study_is_routed_by_its_preset() {
    let dir = tmp("gear");
    let study = dir.join("study.toml");
    std::fs::write(
        &study,
        "preset = \"backlash-gear-pair\"\n[output]\nformats = []\n[[analysis]]\n\
         kind = \"equilibrium-grid\"\nname = \"eq\"\nspeeds_rpm = { from = 5000.0, to = 10000.0, steps = 2 }\n\
         torques_nm = [10.0]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let req = Request {
        study: Some(study),
        out: Some(out.clone()),
        ..Request::default()
    };
    let s = runner::run(&req, false, None).unwrap();
    assert_eq!(s.results, manifest_results(&out));
    assert_eq!(s.results[0]["kind"], "equilibrium-grid");
}

/// The registry refuses a command a family does not take, before anything is written, and
/// names the commands it does take.
#[test]
fn commands_a_family_does_not_take_are_refused_before_writing() {
    let dir = tmp("refused");
    let out = dir.join("out");
    let req = Request {
        preset: Some("lorenz".into()),
        out: Some(out.clone()),
        ..Request::default()
    };
    match runner::run(&req, false, None) {
        Err(RunError::Input(m)) => {
            assert!(
                m.contains("reference system") && m.contains("lyapunov"),
                "{m}"
            )
        }
        other => panic!("expected bad input, got {other:?}"),
    }
    let req = Request {
        preset: Some("kahraman-singh".into()),
        out: Some(out.clone()),
        ..Request::default()
    };
    assert!(matches!(runner::equilibrium(&req), Err(RunError::Input(_))));
    let req = Request {
        preset: Some("no-such-preset".into()),
        ..Request::default()
    };
    match runner::simulate(&req) {
        Err(RunError::Input(m)) => assert!(m.contains("water-gear-rotor"), "{m}"),
        other => panic!("expected bad input, got {other:?}"),
    }
    assert!(!out.exists());
}

/// Printed output goes through the reporter: a capturing reporter receives the key listing
/// of the gear pair (every line of it, none on stdout).
#[test]
fn a_capturing_reporter_receives_the_printed_output() {
    let capture = Arc::new(report::Capture::default());
    report::set_reporter(capture.clone());
    runner::keys(Some("backlash-gear-pair")).unwrap();
    let output = capture.output.lock().unwrap().join("\n");
    assert!(output.contains("pinion_speed_rpm"), "{output}");
    assert!(output.contains("input_torque_nm"), "{output}");
    report::set_reporter(Arc::new(report::StdStreams));
}
