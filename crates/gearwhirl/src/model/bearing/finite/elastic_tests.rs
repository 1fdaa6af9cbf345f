//! Tests of the elastic bush in the static solver ([`super::elastic`]): node layout against
//! the solver, the stiff-bush limit against the rigid solver, the Winkler fixed point against
//! δ = c·p recomputed from the returned field, softer bushes lowering the peak pressure,
//! the elastic load balance, and non-convergence.

use super::elastic::*;
use super::*;
use crate::model::bearing::bush::BushMaterial;
use std::f64::consts::TAU;

/// A 50 mm water-lubricated journal, L/D = 0.8, C = 0.1 mm, μ = 1 mPa·s (spec §11 geometry).
fn bearing() -> JournalBearing {
    JournalBearing::plain(0.05, 0.08, 1e-4, 1e-3)
}

/// 3000 rpm: at ε = 0.6 the rigid peak is ~0.2 MPa, so the nitrile bush (2·10⁻¹⁰ m/Pa)
/// deforms by ~20 µm = 0.2 C.
const OMEGA: f64 = 3000.0 * TAU / 60.0;

fn grid() -> GridSpec {
    GridSpec::new(72, 10)
}

fn workspace() -> ReynoldsWorkspace {
    ReynoldsWorkspace::new(grid(), SolverSettings::default()).unwrap()
}

fn bush(model: BushModel, modulus_pa: f64) -> ElasticBush {
    let mut b = ElasticBush::nitrile(model);
    b.material = BushMaterial {
        modulus_pa,
        ..b.material
    };
    b
}

fn rel(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1]) / b[0].hypot(b[1])
}

/// Oracle: the solver's own nodes. [`node_angles`] reproduces [`ReynoldsWorkspace::theta`]
/// exactly (same arithmetic; tolerance 0) on a stretched (ε = 0.8) and a uniform grid.
#[test]
fn node_angles_match_the_solver() {
    let mut ws = workspace();
    let mut t = vec![0.0; 72];
    for (eps, ang) in [(0.8, -1.2), (0.3, 2.0)] {
        let st = JournalState::from_polar(eps, ang, OMEGA);
        ws.solve(&bearing(), &st, Cavitation::SwiftStieber).unwrap();
        node_angles(grid(), st.position, &mut t);
        assert_eq!(&t[..], ws.theta());
    }
}

/// Oracle: the rigid solver. A bush 1000× stiffer than nitrile (E = 7.8 GPa, δ_max ≈ 20 nm
/// = 2·10⁻⁴ C) changes the force by less than 10⁻³ relative, and the change shrinks with the
/// compliance (the 10 000× stiffer bush changes it at least 5× less); both models.
#[test]
fn a_stiff_bush_tends_to_the_rigid_solution() {
    let b = bearing();
    let mut ws = workspace();
    let st = JournalState::from_polar(0.6, -1.2, OMEGA);
    ws.clear_deformation();
    let rigid = ws.solve(&b, &st, Cavitation::SwiftStieber).unwrap();
    for model in [BushModel::Winkler, BushModel::Influence] {
        let mut d = [0.0; 2];
        for (k, e) in [7.8e9, 7.8e10].into_iter().enumerate() {
            let mut es = ElasticSolver::new(&bush(model, e), &b, grid()).unwrap();
            let (s, r) = es
                .solve(&mut ws, &b, &st, Cavitation::SwiftStieber)
                .unwrap();
            d[k] = rel(s.force_n, rigid.force_n);
            assert!(r.max_deformation_m < 1e-7, "{model:?}: {r:?}");
        }
        eprintln!(
            "{model:?}: force change {:.3e} (E = 7.8 GPa), {:.3e} (78 GPa)",
            d[0], d[1]
        );
        assert!(d[0] < 1e-3 && d[1] < d[0] / 5.0, "{model:?}: {d:?}");
    }
}

/// Oracle: the Winkler law itself, δ = c·(p̄ + p_c) with c = t(1+ν)(1−2ν)/((1−ν)E),
/// evaluated on the pressure the workspace holds after the solve. At the fixed point the
/// returned δ matches it within 2 % of max δ (the relaxation stops at ‖Δp‖/‖p‖ < 10⁻⁴; with
/// ω = 0.2 the remaining mismatch is ~(1−ω)/ω·10⁻⁴·(a gain) — measured in the test output);
/// the film opens by that δ, so the peak pressure falls below the rigid one.
#[test]
fn winkler_fixed_point_matches_the_law() {
    let b = bearing();
    let mut ws = workspace();
    let st = JournalState::from_polar(0.6, -1.2, OMEGA);
    ws.clear_deformation();
    let rigid = ws.solve(&b, &st, Cavitation::SwiftStieber).unwrap();
    let nitrile = ElasticBush::nitrile(BushModel::Winkler);
    let c = nitrile.material.winkler_compliance();
    let mut es = ElasticSolver::new(&nitrile, &b, grid()).unwrap();
    let (s, r) = es
        .solve(&mut ws, &b, &st, Cavitation::SwiftStieber)
        .unwrap();
    let scale = ws.pressure_scale_pa();
    let mut err = 0.0f64;
    for (d, p) in es.deformation().iter().zip(ws.pressure()) {
        err = err.max((d - c * p * scale).abs());
    }
    let err = err / r.max_deformation_m;
    eprintln!(
        "Winkler: {} steps, delta_max = {:.3e} m, law mismatch {err:.3e}, p_max {:.4e} -> {:.4e} Pa",
        r.iterations, r.max_deformation_m, rigid.max_pressure_pa, s.max_pressure_pa
    );
    assert!(err < 0.02, "{err}");
    assert!(r.max_deformation_m > 0.1 * b.radial_clearance_m);
    assert!(s.max_pressure_pa < 0.8 * rigid.max_pressure_pa);
    assert_eq!(ws.deformation(), Some(es.deformation()));
}

/// Property (spec §5.6): at a fixed load, a softer bush spreads the load, so the peak film
/// pressure falls monotonically (rigid > E = 78 MPa > 7.8 MPa > 3.9 MPa) for both models,
/// and the elastic equilibrium balances the load within the Newton tolerance 10⁻³ (the
/// coupling tolerance 10⁻⁴ sets the force noise; see `solve_elastic_equilibrium`).
#[test]
fn softer_bush_lowers_the_peak_pressure_at_fixed_load() {
    let b = bearing();
    let mut ws = workspace();
    let load = [0.0, -300.0];
    let settings = EquilibriumSettings {
        tolerance: 1e-3,
        ..EquilibriumSettings::default()
    };
    for model in [BushModel::Winkler, BushModel::Influence] {
        let mut peaks = Vec::new();
        for e in [f64::INFINITY, 7.8e7, 7.8e6, 3.9e6] {
            let m = if e.is_finite() {
                model
            } else {
                BushModel::Rigid
            };
            let mut es =
                ElasticSolver::new(&bush(m, if e.is_finite() { e } else { 1.0 }), &b, grid())
                    .unwrap();
            let (eq, s, r) = solve_elastic_equilibrium(
                &mut ws,
                &mut es,
                &b,
                load,
                OMEGA,
                Cavitation::SwiftStieber,
                &settings,
            )
            .unwrap();
            let balance = rel(s.force_n, [-load[0], -load[1]]);
            eprintln!(
                "{model:?} E = {e:e}: eps {:.4}, p_max {:.4e} Pa, h_min {:.3e} m, delta_max {:.3e} m, \
                 load residual {:.2e} (Newton {} steps)",
                eq.eccentricity, s.max_pressure_pa, r.min_film_m, r.max_deformation_m, balance,
                eq.iterations
            );
            assert!(balance <= settings.tolerance, "{balance}");
            assert!((balance - eq.residual).abs() < 1e-3 * settings.tolerance);
            peaks.push(s.max_pressure_pa);
        }
        assert!(
            peaks.windows(2).all(|w| w[1] < w[0]),
            "{model:?}: {peaks:?}"
        );
    }
}

/// Non-convergence is an error naming the residual: one relaxation step (ω = 0.2) cannot
/// reach ‖Δp‖/‖p‖ < 10⁻⁴ from the rigid start at δ ≈ 0.2 C.
#[test]
fn one_relaxation_step_is_a_named_error() {
    let b = bearing();
    let mut ws = workspace();
    let mut nb = ElasticBush::nitrile(BushModel::Influence);
    nb.coupling.max_iterations = 1;
    let mut es = ElasticSolver::new(&nb, &b, grid()).unwrap();
    let st = JournalState::from_polar(0.6, -1.2, OMEGA);
    match es.solve(&mut ws, &b, &st, Cavitation::SwiftStieber) {
        Err(
            e @ ReynoldsError::BushNotConverged {
                residual,
                iterations: 1,
                ..
            },
        ) => {
            assert!(residual > 1e-4, "{residual}");
            assert!(e.to_string().contains("residual"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    assert!(es.deformation().iter().all(|d| *d == 0.0));
    // A different grid than the compliance's is named.
    let mut other =
        ReynoldsWorkspace::new(GridSpec::new(48, 10), SolverSettings::default()).unwrap();
    let e = es
        .solve(&mut other, &b, &st, Cavitation::SwiftStieber)
        .unwrap_err();
    assert!(e.to_string().contains("bush.grid"), "{e}");
}
