//! Classification of seed-000 rotor responses with known answers, through the sweep machinery a
//! `gearwhirl bifurcation --mle` run uses, at the default study settings (800 + 100
//! revolutions, sub-stepped RK4, per-point exponent of up to 400 revolutions with the
//! sequential stop). Each answer is established by evidence independent of the classifier:
//!
//! - s = 0.5, **period-1**: the orbit is attracting with exponent ln ρ(M)/2π ≈ −0.113 per unit τ
//!   (the spectral radius of the linearised period map, `tests/lyapunov_variants.rs`);
//! - s = 0.33, **chaotic**: the paper's chaotic window; two runs from initial states 1e-9 apart
//!   separate to the size of the attractor within 100 revolutions (checked here);
//! - s = 2.0, **quasi-periodic** (a torus): the section points lie on one closed curve
//!   (`section_is_closed_curve`, checked here) and a run twice as long shows no period either;
//! - s = 2.1, **period-7** (a mode-locked window): a run of 2 000 revolutions ends on the same
//!   seven section points as the 800-revolution run, to 1e-9 of the clearance;
//! - s = 1.2, **period-1**, weakly attracting (λ ≈ −0.0025 per unit τ, so after 800
//!   revolutions its section still moves by ~1e-6 C per revolution): a run of 4 000 revolutions
//!   repeats to 1e-9. The earlier fixed rules (tolerance 1e-3 of the section's spread, |λ| ≤ 0.01
//!   taken as zero) called it quasi-periodic.

use gearwhirl::analysis::bifurcation::{run_sweep, Continuation, SweepOptions, SweepPoint};
use gearwhirl::analysis::classify::{section_is_closed_curve, ClassifySettings, ResponseClass};
use gearwhirl::analysis::response::run_response;
use gearwhirl::config::{RawStudy, Study, SweepParameter, POINT_LYAPUNOV_SIGNIFICANCE};
use gearwhirl::model::water_gear_rotor::{WaterGearRotor, STATES};

/// x_b, x_r, x_g: the components the command line classifies on.
const COMPONENTS: [usize; 3] = [0, 4, 6];

fn study() -> Study {
    RawStudy::minimal().validate().expect("default study")
}

fn points(values: &[f64]) -> Vec<SweepPoint> {
    let base = study();
    let build = |s: f64| -> Result<(WaterGearRotor, [f64; STATES]), String> {
        let st = base
            .at(&SweepParameter::SpeedRatio, s)
            .map_err(|e| e.to_string())?;
        let m: WaterGearRotor = st.build().map_err(|e| e.to_string())?;
        let x0 = st.initial_state_of(&m).map_err(|e| e.to_string())?;
        Ok((m, x0))
    };
    let opts = SweepOptions {
        continuation: Continuation::None,
        store: None,
        progress: &|_| {},
        reliability_tolerance: base.tolerance,
        parallel: true,
        fingerprint: 0,
        mle: Some(base.point_lyapunov),
    };
    run_sweep::<_, _, STATES, { 2 * STATES }>("s", values, build, &base.response, &opts).points
}

fn settings() -> ClassifySettings {
    ClassifySettings {
        significance: POINT_LYAPUNOV_SIGNIFICANCE,
        ..ClassifySettings::default()
    }
}

/// The section of a plain run of `revolutions` (+ `recorded`) at speed ratio `s`.
fn section(s: f64, transient: u32, recorded: u32) -> Vec<[f64; STATES]> {
    let st = study().at(&SweepParameter::SpeedRatio, s).unwrap();
    let m: WaterGearRotor = st.build().unwrap();
    let mut settings = st.response;
    settings.transient_revolutions = transient;
    settings.recorded_revolutions = recorded;
    let r = run_response(&m, st.initial_state_of(&m).unwrap(), &settings);
    assert!(r.report.status.is_ok());
    r.section.points.clone()
}

#[test]
fn rotor_responses_have_their_known_classes() {
    let values = [0.5, 0.33, 2.0, 2.1, 1.2];
    let pts = points(&values);
    let class = |i: usize| {
        let c = pts[i].classify(&COMPONENTS, &settings()).expect("ok point");
        eprintln!(
            "s = {}: {} (λ = {:?} ± {:?} over {:?} revolutions; {})",
            values[i],
            c.class.name(),
            pts[i].mle,
            pts[i].mle_standard_error,
            pts[i].mle_revolutions,
            c.reason
        );
        c
    };
    for p in &pts {
        assert_eq!(p.mle_status.as_deref(), Some("ok"), "s = {}", p.value);
    }

    let c = class(0);
    assert_eq!(c.class, ResponseClass::Periodic { period: 1 });
    assert!(!c.converging);

    assert_eq!(class(1).class, ResponseClass::Chaotic);
    // Independent evidence of chaos: 1e-9 apart, two runs differ by ≥ 1e-2 C (a sizeable part
    // of the attractor) after 100 revolutions.
    {
        let st = study().at(&SweepParameter::SpeedRatio, 0.33).unwrap();
        let m: WaterGearRotor = st.build().unwrap();
        let mut rs = st.response;
        rs.transient_revolutions = 100;
        rs.recorded_revolutions = 1;
        let x0 = st.initial_state_of(&m).unwrap();
        let mut x1 = x0;
        x1[0] += 1e-9;
        let a = run_response(&m, x0, &rs).report.x;
        let b = run_response(&m, x1, &rs).report.x;
        let d = a
            .iter()
            .zip(&b)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(d > 1e-2, "no sensitive dependence at s = 0.33: {d:e}");
    }

    assert_eq!(class(2).class, ResponseClass::QuasiPeriodic);
    let torus: Vec<Vec<f64>> = pts[2].section.clone();
    assert!(
        section_is_closed_curve(&torus, (0, 4)),
        "s = 2.0 section is not one closed curve"
    );
    let long: Vec<Vec<f64>> = section(2.0, 800, 200).iter().map(|p| p.to_vec()).collect();
    assert!(
        gearwhirl::analysis::classify::detect_period(&long, &COMPONENTS, 1e-5, &settings())
            .is_none(),
        "a longer section of the s = 2.0 torus shows a period"
    );

    let c = class(3);
    assert_eq!(c.class, ResponseClass::Periodic { period: 7 });
    let late = section(2.1, 2000, 7);
    let early = &pts[3].section;
    // The long run's 7 points are the early run's 7 points (in some rotation).
    let matched = (0..7).any(|shift| {
        (0..7).all(|k| {
            COMPONENTS
                .iter()
                .all(|&c| (late[k][c] - early[(k + shift) % 7][c]).abs() < 1e-9)
        })
    });
    assert!(
        matched,
        "s = 2.1: the 2 000-revolution run is not on the same 7-cycle"
    );

    assert_eq!(class(4).class, ResponseClass::Periodic { period: 1 });
    let late = section(1.2, 4000, 3);
    for k in 1..3 {
        for &c in &COMPONENTS {
            assert!(
                (late[k][c] - late[0][c]).abs() < 1e-9,
                "s = 1.2 is not period-1 after 4 000 revolutions"
            );
        }
    }
}
