//! Tests of the reference-study schema: defaults, `--set`, files, bad input, keys.

use super::*;
use std::f64::consts::TAU;

fn load(preset: &str, sets: &[(&str, &str)]) -> Result<ReferenceStudy, InputError> {
    let sets: Vec<(String, String)> = sets
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    ReferenceStudy::load(ReferenceSource::Preset(preset), &sets)
}

fn err(preset: &str, sets: &[(&str, &str)]) -> String {
    load(preset, sets).unwrap_err().to_string()
}

/// Oracle: the standard parameters of reference-values §1 and the reference modules
/// (Lorenz 10, 28, 8/3; Rössler 0.2, 0.2, 5.7; Hénon 1.4, 0.3; logistic 4; Ueda Duffing),
/// and the documented clocks: W8's Δt = 0.01 with 1 000 transient steps; forced flows at
/// P/100; maps 1 000 + 20 000.
#[test]
fn every_preset_loads_with_its_standard_parameters() {
    for name in REFERENCE_PRESETS {
        let s = load(name, &[]).unwrap();
        assert_eq!(s.preset, name);
        assert_eq!(s.initial.len(), s.state_names.len());
    }
    let l = load("lorenz", &[]).unwrap();
    assert_eq!(l.system, ReferenceSystem::Lorenz(Lorenz::default()));
    assert_eq!(
        l.clock,
        Clock::Flow {
            time_step: 0.01,
            transient_steps: 1000,
            steps: 100_000,
            steps_per_period: None
        }
    );
    let sec = l.section.as_ref().unwrap();
    assert_eq!((sec.index, sec.value), (2, 27.0));
    assert_eq!(
        load("rossler", &[]).unwrap().system,
        ReferenceSystem::Rossler(Rossler {
            a: 0.2,
            b: 0.2,
            c: 5.7
        })
    );
    assert_eq!(
        load("henon", &[]).unwrap().system,
        ReferenceSystem::Henon(Henon { a: 1.4, b: 0.3 })
    );
    assert_eq!(
        load("logistic", &[]).unwrap().system,
        ReferenceSystem::Logistic(Logistic { r: 4.0 })
    );
    let d = load("duffing", &[]).unwrap();
    assert_eq!(d.system, ReferenceSystem::Duffing(Duffing::ueda()));
    assert!(d.section.is_none());
    match d.clock {
        Clock::Flow {
            time_step,
            steps_per_period: Some(100),
            transient_steps: 10_000,
            steps: 100_000,
        } => assert_eq!(time_step, TAU / 100.0),
        other => panic!("{other:?}"),
    }
    assert_eq!(
        load("henon", &[]).unwrap().clock,
        Clock::Map {
            transient_iterations: 1000,
            iterations: 20_000
        }
    );
}

/// `--set` reaches parameters, initial states, integration and section keys; the section
/// level follows ρ unless set.
#[test]
fn sets_apply() {
    let s = load(
        "lorenz",
        &[
            ("parameters.rho", "20"),
            ("initial.z", "5"),
            ("integration.duration", "10000"),
            ("lyapunov.renormalisation_interval", "10"),
            ("analysis.signal", "z"),
        ],
    )
    .unwrap();
    assert_eq!(
        s.system,
        ReferenceSystem::Lorenz(Lorenz {
            rho: 20.0,
            ..Lorenz::default()
        })
    );
    assert_eq!(s.initial, vec![1.0, 1.0, 5.0]);
    assert_eq!(s.clock.measured(), 1_000_000);
    assert_eq!(s.lyapunov.renormalisation_interval, 10);
    assert_eq!(s.signal, 2);
    assert_eq!(s.section.as_ref().unwrap().value, 19.0);
    let s = load("lorenz", &[("section.value", "3.5")]).unwrap();
    assert_eq!(s.section.unwrap().value, 3.5);
    let s = load("duffing", &[("parameters.omega", "1.2")]).unwrap();
    match s.clock {
        Clock::Flow { time_step, .. } => assert_eq!(time_step, TAU / 1.2 / 100.0),
        other => panic!("{other:?}"),
    }
}

/// Bad input names the key, the value and the allowed range.
#[test]
fn bad_inputs_name_the_key_and_the_range() {
    type Case<'a> = (&'a str, &'a [(&'a str, &'a str)], &'a [&'a str]);
    let cases: [Case; 14] = [
        (
            "lorenz",
            &[("parameters.sigmaa", "1")],
            &["parameters.sigmaa", "keys --preset lorenz"],
        ),
        (
            "lorenz",
            &[("parameters.sigma", "nan")],
            &["parameters.sigma", "NaN", "finite"],
        ),
        (
            "lorenz",
            &[("integration.time_step", "0")],
            &["integration.time_step", "> 0"],
        ),
        (
            "lorenz",
            &[("integration.time_step", "-0.01")],
            &["integration.time_step", "> 0"],
        ),
        (
            "lorenz",
            &[("integration.duration", "10.005")],
            &["integration.duration", "whole multiple"],
        ),
        (
            "lorenz",
            &[("integration.transient_time", "-1")],
            &["integration.transient_time", ">= 0"],
        ),
        ("lorenz", &[("initial.w", "1")], &["initial.w"]),
        (
            "lorenz",
            &[("section.direction", "up")],
            &["section.direction", "rising"],
        ),
        (
            "lorenz",
            &[("lyapunov.renormalisation_interval", "0")],
            &["lyapunov.renormalisation_interval", "[1,"],
        ),
        (
            "lorenz",
            &[("lyapunov.renormalisation_interval", "3")],
            &["lyapunov.renormalisation_interval", "divisor"],
        ),
        (
            "logistic",
            &[("parameters.r", "4.5")],
            &["parameters.r", "(0, 4]"],
        ),
        (
            "henon",
            &[("integration.iterations", "0")],
            &["integration.iterations", ">= 1"],
        ),
        ("duffing", &[("section.value", "1")], &["section.value"]),
        (
            "linear-oscillator",
            &[("parameters.natural_frequency", "0")],
            &["parameters.natural_frequency", "> 0"],
        ),
    ];
    for (preset, sets, needles) in cases {
        let e = err(preset, sets);
        for n in needles {
            assert!(e.contains(n), "{preset} {sets:?}: `{e}` lacks `{n}`");
        }
    }
    let e = err("lorenz", &[("integration.duration", "\"long\"")]);
    assert!(e.contains("--set integration.duration"), "{e}");
    assert!(err("pendulum", &[]).contains("unknown reference preset"));
}

/// Study files use the same schema: unknown keys are rejected by serde with their name,
/// missing tables take the defaults, `[section]` is refused for a forced flow.
#[test]
fn study_files_use_the_same_schema() {
    let file = |text: &str| {
        ReferenceStudy::load(
            ReferenceSource::File {
                text,
                source: "s.toml",
            },
            &[],
        )
    };
    let s = file("preset = \"lorenz\"\n[parameters]\nrho = 24.0\n[initial]\nx = 2.0\n[section]\ndirection = \"rising\"\n")
        .unwrap();
    assert_eq!(s.initial, vec![2.0, 1.0, 1.0]);
    let sec = s.section.unwrap();
    assert_eq!((sec.value, sec.direction), (23.0, Direction::Rising));
    let e = file("preset = \"lorenz\"\n[integration]\nstep = 0.01\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown field `step`"), "{e}");
    let e = file("preset = \"duffing\"\n[section]\nsignal = \"x\"\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("section") && e.contains("stroboscopic"), "{e}");
    let e = file("[parameters]\nrho = 1\n").unwrap_err().to_string();
    assert!(e.contains("preset"), "{e}");
}

/// The keys listing is valid TOML that loads back to exactly the defaults, and every key
/// carries a comment with its meaning and range.
#[test]
fn keys_listing_round_trips() {
    for name in REFERENCE_PRESETS {
        let text = ReferenceStudy::keys(name).unwrap();
        let s = ReferenceStudy::load(
            ReferenceSource::File {
                text: &text,
                source: "keys",
            },
            &[],
        )
        .unwrap();
        assert_eq!(s, load(name, &[]).unwrap(), "{name}");
        for line in text.lines() {
            let t = line.trim();
            if t.is_empty() || t.starts_with('#') || t.starts_with('[') {
                continue;
            }
            assert!(line.contains("    # "), "{name}: undocumented key `{line}`");
        }
    }
}
