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

/// Bound on the force change of the E = 7.8 GPa bush at ε = 0.6: the film force scales
/// locally like h⁻³, so δ_max ≈ 20 nm on h_min = C(1 − ε) = 40 µm changes it by at most
/// ~3·δ_max/h_min = 1.5·10⁻³.
const STIFF_FORCE_CHANGE: f64 = 2e-3;

/// Oracle: the rigid solver. A bush 1000× stiffer than nitrile (E = 7.8 GPa, δ_max ≈ 20 nm
/// = 2·10⁻⁴ C) changes the force by less than [`STIFF_FORCE_CHANGE`] relative, and the change
/// shrinks with the compliance (the 10 000× stiffer bush changes it at least 5× less); both
/// models.
///
/// With the default Aitken coupling the influence model's change is 1.14·10⁻³; the fixed
/// ω = 0.2 gave 9.5·10⁻⁴ because it stops short of the fixed point on so weak a coupling:
/// the whole effect is ~10⁻³ of p, so ‖Δp‖/‖p‖ falls below 10⁻⁴ after a few steps of rate
/// 1 − ω = 0.8, while Aitken takes ω → 1 and reaches it.
#[test]
fn a_stiff_bush_tends_to_the_rigid_solution() {
    const _: () = assert!(STIFF_FORCE_CHANGE < 1.0);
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
        assert!(
            d[0] < STIFF_FORCE_CHANGE && d[1] < d[0] / 5.0,
            "{model:?}: {d:?}"
        );
    }
}

/// Oracle: the Winkler law itself, δ = c·(p̄ + p_c) with c = t(1+ν)(1−2ν)/((1−ν)E),
/// evaluated on the pressure the workspace holds after the solve. At the fixed point the
/// returned δ matches it within 2 % of max δ (the relaxation stops at ‖Δp‖/‖p‖ < 10⁻⁴; with
/// a fixed ω = 0.2 the remaining mismatch is ~(1−ω)/ω·10⁻⁴·(a gain), 6.6·10⁻⁴ measured; the
/// default Aitken coupling leaves 1.5·10⁻⁴);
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

/// The short, highly loaded case of `examples/seed000-bearing-elastic.toml` at L/D = 0.4:
/// R = 50 mm, L = 40 mm, C = 0.1 mm, water at 20 °C (Vogel), 3000 rpm, 300 N downward,
/// the spec §11 nitrile bush (E = 7.8 MPa, ν = 0.47, t = 10 mm) through the influence
/// operator, 120 × 12 grid, Swift–Stieber. The journal sits at ε ≈ 0.88 with δ_max ≈ 0.4 C:
/// the coupling gain is large there.
mod short_soft {
    use super::*;
    use crate::model::bearing::bush::{CouplingSettings, RelaxationScheme};
    use crate::model::bearing::lubricant::vogel_water_viscosity_pa_s;

    pub fn bearing() -> JournalBearing {
        JournalBearing::plain(0.05, 0.04, 1e-4, vogel_water_viscosity_pa_s(20.0))
    }

    pub fn grid() -> GridSpec {
        GridSpec::new(120, 12)
    }

    pub const LOAD: [f64; 2] = [0.0, -300.0];

    pub fn bush(scheme: RelaxationScheme, relaxation: f64) -> ElasticBush {
        let mut b = ElasticBush::nitrile(BushModel::Influence);
        b.coupling = CouplingSettings {
            scheme,
            relaxation,
            ..b.coupling
        };
        b
    }

    /// The runner's Newton tolerance: 10× the coupling tolerance (10⁻⁴).
    pub fn newton() -> EquilibriumSettings {
        EquilibriumSettings {
            tolerance: 1e-3,
            ..EquilibriumSettings::default()
        }
    }

    pub fn equilibrium(
        bush: &ElasticBush,
    ) -> Result<(Equilibrium, StaticSolution, ElasticReport), ReynoldsError> {
        let b = bearing();
        let mut ws = ReynoldsWorkspace::new(grid(), SolverSettings::default()).unwrap();
        let mut es = ElasticSolver::new(bush, &b, grid()).unwrap();
        solve_elastic_equilibrium(
            &mut ws,
            &mut es,
            &b,
            LOAD,
            OMEGA,
            Cavitation::SwiftStieber,
            &newton(),
        )
    }
}

/// Oracle: the load balance of the elastic Newton (tolerance 10⁻³, the runner's 10× the
/// coupling tolerance) on the L/D = 0.4 soft-bush case of the example ([`short_soft`]).
/// The spec's fixed ω = 0.2 first fails there (`BushNotConverged`: the mode of gain g > 9
/// grows at |1 − 0.2(1 + g)| > 1); the Aitken relaxation started at the same ω carries the
/// 300 N at ε ≈ 0.88 with the deformed film still open.
#[test]
fn aitken_converges_where_fixed_relaxation_diverges() {
    use crate::model::bearing::bush::RelaxationScheme;
    match short_soft::equilibrium(&short_soft::bush(RelaxationScheme::Fixed, 0.2)) {
        Err(ReynoldsError::BushNotConverged {
            residual,
            iterations,
            ..
        }) => eprintln!(
            "fixed 0.2: BushNotConverged after {iterations} steps, residual {residual:.3e}"
        ),
        other => panic!("fixed 0.2 should fail: {other:?}"),
    }
    let (eq, s, r) =
        short_soft::equilibrium(&short_soft::bush(RelaxationScheme::Aitken, 0.2)).unwrap();
    let balance = rel(s.force_n, [-short_soft::LOAD[0], -short_soft::LOAD[1]]);
    eprintln!(
        "aitken 0.2: eps {:.4}, Newton {} steps, last coupling {} steps (residual {:.2e}, \
         mismatch {:.2e}), delta_max {:.3e} m, h_min {:.3e} m, balance {balance:.2e}",
        eq.eccentricity,
        eq.iterations,
        r.iterations,
        r.residual,
        r.deformation_mismatch,
        r.max_deformation_m,
        r.min_film_m
    );
    assert!(balance <= short_soft::newton().tolerance, "{balance}");
    assert!(r.residual < 1e-4);
    assert!(
        eq.eccentricity > 0.8 && eq.eccentricity < 0.95,
        "{}",
        eq.eccentricity
    );
    assert!(r.max_deformation_m > 0.2 * short_soft::bearing().radial_clearance_m);
    assert!(r.min_film_m > 0.0);
}

/// Coupling tolerance τ of [`aitken_agrees_with_a_small_fixed_relaxation`].
const TIGHT_COUPLING: f64 = 1e-7;

/// Newton tolerance (load balance) of [`aitken_agrees_with_a_small_fixed_relaxation`]: 100τ,
/// above the force noise of the coupling (≤ ρ/(1 − ρ)·τ = 19τ for ω = 0.05, ρ = 0.95, the
/// rate of its slowest mode).
const TIGHT_NEWTON: f64 = 100.0 * TIGHT_COUPLING;

/// Agreement of the two equilibria. Each balances the load within [`TIGHT_NEWTON`] with a
/// coupled force within 19τ of its fixed point, so their forces at a common position differ
/// by ≤ 2·(10⁻⁵ + 1.9·10⁻⁶) relative; at ε ≈ 0.88 the load grows like (1 − ε²)⁻² (d ln W/dε
/// ≈ 16 for the rigid short bearing; the soft bush lowers it, take ≥ 1), so ε, the attitude
/// (rad) and δ_max (relative) agree within 10× that sum.
const SCHEME_AGREEMENT: f64 = 10.0 * 2.0 * (TIGHT_NEWTON + 19.0 * TIGHT_COUPLING);

/// Oracle: the fixed relaxation with a small, safe ω = 0.05 (it converges on this case; the
/// example used it). The L/D = 0.4 soft-bush equilibrium ([`short_soft`]) with both schemes
/// coupled to ‖Δp‖/‖p‖ < [`TIGHT_COUPLING`] and balanced to [`TIGHT_NEWTON`] has the same
/// eccentricity, attitude and δ_max within [`SCHEME_AGREEMENT`].
#[test]
fn aitken_agrees_with_a_small_fixed_relaxation() {
    use crate::model::bearing::bush::RelaxationScheme;
    let b = short_soft::bearing();
    let mut out = Vec::new();
    for (scheme, omega) in [
        (RelaxationScheme::Fixed, 0.05),
        (RelaxationScheme::Aitken, 0.2),
    ] {
        let mut bush = short_soft::bush(scheme, omega);
        bush.coupling.tolerance = TIGHT_COUPLING;
        bush.coupling.max_iterations = 5000;
        let mut ws = ReynoldsWorkspace::new(short_soft::grid(), SolverSettings::default()).unwrap();
        let mut es = ElasticSolver::new(&bush, &b, short_soft::grid()).unwrap();
        let settings = EquilibriumSettings {
            tolerance: TIGHT_NEWTON,
            ..EquilibriumSettings::default()
        };
        let (eq, s, r) = solve_elastic_equilibrium(
            &mut ws,
            &mut es,
            &b,
            short_soft::LOAD,
            OMEGA,
            Cavitation::SwiftStieber,
            &settings,
        )
        .unwrap();
        eprintln!(
            "{scheme:?} {omega}: eps {:.7}, attitude {:.7} rad, delta_max {:.7e} m, load {:.5} N, \
             Newton {} steps, last coupling {} steps, mismatch {:.2e}",
            eq.eccentricity,
            s.attitude_rad,
            r.max_deformation_m,
            s.load_n,
            eq.iterations,
            r.iterations,
            r.deformation_mismatch
        );
        out.push((eq, s, r));
    }
    let ((ef, sf, rf), (ea, sa, ra)) = (out[0], out[1]);
    let de = (ea.eccentricity - ef.eccentricity).abs();
    let dt = (sa.attitude_rad - sf.attitude_rad).abs();
    let dd = (ra.max_deformation_m - rf.max_deformation_m).abs() / rf.max_deformation_m;
    eprintln!(
        "differences: eps {de:.2e}, attitude {dt:.2e} rad, delta_max {dd:.2e} \
         (bound {SCHEME_AGREEMENT:.1e})"
    );
    assert!(de < SCHEME_AGREEMENT, "{de:e}");
    assert!(dt < SCHEME_AGREEMENT, "{dt:e}");
    assert!(dd < SCHEME_AGREEMENT, "{dd:e}");
}

/// Oracle: the step count (film solves after the first, deterministic) on cases where the
/// spec's fixed ω = 0.2 converges: ε = 0.6, L/D = 0.8, the nitrile bush, both bush models,
/// tolerance 10⁻⁴, each from a rigid start with a fresh workspace. Aitken started at the same
/// ω needs fewer steps (measured counts in the assertion message and docs/theory-bush.md).
#[test]
fn aitken_needs_fewer_film_solves_than_fixed_relaxation() {
    use crate::model::bearing::bush::RelaxationScheme;
    let b = bearing();
    let st = JournalState::from_polar(0.6, -1.2, OMEGA);
    for model in [BushModel::Winkler, BushModel::Influence] {
        let mut n = [0; 2];
        let mut load = [0.0; 2];
        for (k, scheme) in [RelaxationScheme::Fixed, RelaxationScheme::Aitken]
            .into_iter()
            .enumerate()
        {
            let mut bush = ElasticBush::nitrile(model);
            bush.coupling.scheme = scheme;
            let mut ws = workspace();
            let mut es = ElasticSolver::new(&bush, &b, grid()).unwrap();
            let (s, r) = es
                .solve(&mut ws, &b, &st, Cavitation::SwiftStieber)
                .unwrap();
            n[k] = r.iterations;
            load[k] = s.load_n;
        }
        eprintln!(
            "{model:?}: fixed 0.2 {} steps, aitken {} steps; load {:.4} / {:.4} N",
            n[0], n[1], load[0], load[1]
        );
        assert!(n[1] < n[0], "{model:?}: fixed {} aitken {}", n[0], n[1]);
    }
}

/// The study key `bush.relaxation_scheme`: the default is `aitken`, `fixed` selects the
/// spec's fixed ω, and an unknown value is an input error naming the key and both allowed
/// values (oracle: the key table of `finite/study.rs`; exact strings).
#[test]
fn relaxation_scheme_study_key() {
    use super::study::BearingStudy;
    use crate::model::bearing::bush::RelaxationScheme;
    let set = |v: &str| vec![("bush.relaxation_scheme".to_string(), v.to_string())];
    let default = BearingStudy::load(None, "test", &[]).unwrap();
    assert_eq!(
        default.elastic_bush().unwrap().coupling.scheme,
        RelaxationScheme::Aitken
    );
    let fixed = BearingStudy::load(None, "test", &set("fixed")).unwrap();
    assert_eq!(
        fixed.elastic_bush().unwrap().coupling.scheme,
        RelaxationScheme::Fixed
    );
    let text = "preset = \"journal-bearing\"\n[bush]\nrelaxation_scheme = \"aitken\"\n";
    let parsed = BearingStudy::load(Some(text), "study.toml", &[]).unwrap();
    assert_eq!(
        parsed.elastic_bush().unwrap().coupling.scheme,
        RelaxationScheme::Aitken
    );
    for e in [
        BearingStudy::load(None, "test", &set("newton")).unwrap_err(),
        BearingStudy::load(
            Some("preset = \"journal-bearing\"\n[bush]\nrelaxation_scheme = \"irons\"\n"),
            "study.toml",
            &[],
        )
        .unwrap_err(),
    ] {
        let m = e.to_string();
        assert!(m.contains("bush.relaxation_scheme"), "{m}");
        assert!(m.contains("aitken") && m.contains("fixed"), "{m}");
    }
}

/// Oracle: the elastic equilibrium's response to a load increment. For the nitrile Winkler
/// bush at 300 N, the *compliant* stiffness (`compliant_coefficients`: the bush coupled again
/// in every perturbed solve) predicts the journal displacement under ±1 % load steps along and
/// across the load, dq = K⁻¹ dW (central difference of two coupled equilibria), within 1 %
/// (measured 2e-5); the *frozen* stiffness (the converged deformation held fixed) misses the
/// response along the load by more than 10 % (measured 32 %: the bush adds its compliance in
/// series with the film there; across the load, where the pressure peak only turns, both
/// agree), and is stiffer. With a rigid bush the two are
/// the same coefficients up to the film solver's tolerance (10⁻⁸ relative, amplified by the
/// 1/(2·10⁻³) of the central difference: 1e-4 relative; the rigid coupled solve starts cold).
#[test]
fn compliant_stiffness_predicts_the_elastic_equilibrium_response() {
    use super::coefficients::{compliant_coefficients, dynamic_coefficients, PerturbationSteps};
    let b = bearing();
    let mut ws = workspace();
    let mut nitrile = bush(BushModel::Winkler, 7.8e6);
    nitrile.coupling.tolerance = 1e-7;
    nitrile.coupling.max_iterations = 5000;
    let mut es = ElasticSolver::new(&nitrile, &b, grid()).unwrap();
    let settings = EquilibriumSettings {
        tolerance: 1e-6,
        ..EquilibriumSettings::default()
    };
    let cav = Cavitation::SwiftStieber;
    let w0 = [0.0, -300.0];
    let equilibrium = |ws: &mut ReynoldsWorkspace, es: &mut ElasticSolver, w: [f64; 2]| {
        solve_elastic_equilibrium(ws, es, &b, w, OMEGA, cav, &settings)
            .unwrap()
            .0
            .position
    };
    let q0 = equilibrium(&mut ws, &mut es, w0);
    let state = JournalState::at_rest(q0[0], q0[1], OMEGA);
    let steps = PerturbationSteps::default();
    let compliant = compliant_coefficients(&mut ws, &mut es, &b, &state, cav, steps).unwrap();
    let frozen = dynamic_coefficients(&mut ws, &b, &state, cav, steps).unwrap();
    let solve2 = |k: [[f64; 2]; 2], r: [f64; 2]| {
        let det = k[0][0] * k[1][1] - k[0][1] * k[1][0];
        [
            (k[1][1] * r[0] - k[0][1] * r[1]) / det,
            (k[0][0] * r[1] - k[1][0] * r[0]) / det,
        ]
    };
    let c = b.radial_clearance_m;
    for dw in [[0.0, -3.0], [3.0, 0.0]] {
        let qp = equilibrium(&mut ws, &mut es, [w0[0] + dw[0], w0[1] + dw[1]]);
        let qm = equilibrium(&mut ws, &mut es, [w0[0] - dw[0], w0[1] - dw[1]]);
        let measured = [0.5 * (qp[0] - qm[0]) * c, 0.5 * (qp[1] - qm[1]) * c];
        let e_compliant = rel(solve2(compliant.stiffness_n_per_m, dw), measured);
        let e_frozen = rel(solve2(frozen.stiffness_n_per_m, dw), measured);
        eprintln!(
            "dW = {dw:?}: dq = {measured:?} m; compliant K predicts it within {e_compliant:.2e}, \
             frozen K within {e_frozen:.2e}"
        );
        assert!(e_compliant < 1e-2, "{e_compliant}");
        if dw[0] == 0.0 {
            // Along the load the bush adds its compliance in series (measured: 32 %).
            assert!(e_frozen > 0.1, "{e_frozen} vs {e_compliant}");
        }
    }
    let trace = |k: [[f64; 2]; 2]| k[0][0] + k[1][1];
    assert!(trace(compliant.stiffness_n_per_m) < trace(frozen.stiffness_n_per_m));
    // A rigid bush: the compliant coefficients are the rigid film's.
    let mut rigid = ElasticSolver::new(&bush(BushModel::Rigid, 1.0), &b, grid()).unwrap();
    ws.clear_deformation();
    let a = compliant_coefficients(&mut ws, &mut rigid, &b, &state, cav, steps).unwrap();
    ws.clear_deformation();
    let r = dynamic_coefficients(&mut ws, &b, &state, cav, steps).unwrap();
    for i in 0..2 {
        assert!(
            rel(a.stiffness_n_per_m[i], r.stiffness_n_per_m[i]) < 1e-4
                && rel(a.damping_n_s_per_m[i], r.damping_n_s_per_m[i]) < 1e-4,
            "{a:?} vs {r:?}"
        );
    }
}
