//! Tests of the rough, turbulent and deformable film of the finite solver ([`super::film`]):
//! smooth and laminar limits, uniform-film turbulence, the short-bearing limit against the
//! Level-1 quadrature, Greenwood–Tripp contact against direct quadrature, a constant
//! deformation against a larger clearance, Newton equilibrium with contact, and bad input.

use super::film::FilmModel;
use super::*;
use crate::model::bearing::average::{AverageShortFilm, MixedFilm};
use crate::model::bearing::mixed::{f52_fit, AsperityContact, ContactFactor, Roughness};
use crate::model::bearing::turbulence::{Turbulence, TurbulenceModel};
use std::f64::consts::TAU;

/// Water-like lubricant and a 50 mm journal, C = 0.1 mm (spec §11), the given L/D.
fn water_bearing(l_over_d: f64) -> JournalBearing {
    JournalBearing::plain(0.05, 0.1 * l_over_d, 1e-4, 1e-3)
}

fn workspace(n: usize, m: usize) -> ReynoldsWorkspace {
    let settings = SolverSettings {
        tolerance: 1e-10,
        max_iterations: 100_000,
        ..SolverSettings::default()
    };
    ReynoldsWorkspace::new(GridSpec::new(n, m), settings).unwrap()
}

/// A rough film: roughness σ on the bush (smooth journal), Peklenik γ, optional contact
/// (ηβσ = 0.05, σ/β = 0.001, E′ given) and turbulence.
fn rough(
    sigma_m: f64,
    gamma: f64,
    modulus_pa: Option<f64>,
    turbulence: Option<Turbulence>,
) -> FilmModel {
    FilmModel {
        roughness: Some(Roughness::new(0.0, sigma_m, gamma, gamma).unwrap()),
        contact_factor: ContactFactor::WuZheng,
        turbulence,
        density_kg_per_m3: 998.0,
        asperity: modulus_pa.map(|e| AsperityContact::new(0.05, 0.001, e).unwrap()),
    }
}

fn rel(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1]) / b[0].hypot(b[1])
}

const CAVITATIONS: [Cavitation; 3] = [
    Cavitation::HalfSommerfeld,
    Cavitation::SwiftStieber,
    Cavitation::RaimondiBoyd,
];

/// Oracle: the smooth solver. A nearly smooth rough film (σ/C = 10⁻⁵, so H = h/σ ≥ 4·10⁴ and
/// φ_x, φ_z, φ_c → 1, φ_s → 0 to far below round-off of the fits' exponentials) reproduces the
/// smooth force, peak pressure and friction within 10⁻³ relative (the brief's tolerance;
/// measured ~1e-15 for the forces) for three cavitation models; asperity contact is exactly 0.
#[test]
fn nearly_smooth_film_reproduces_the_smooth_solution() {
    let b = water_bearing(0.8);
    let st = JournalState::from_polar(0.7, -1.3, 300.0);
    let mut ws = workspace(120, 20);
    for cav in CAVITATIONS {
        ws.set_film(FilmModel::smooth()).unwrap();
        let s = ws.solve(&b, &st, cav).unwrap();
        ws.set_film(rough(1e-9, 1.0, Some(5e8), None)).unwrap();
        let r = ws.solve(&b, &st, cav).unwrap();
        let e = rel(r.force_n, s.force_n);
        eprintln!("{cav:?}: nearly smooth vs smooth force {e:.2e}");
        assert!(e < 1e-3, "{cav:?}: {e}");
        assert!((r.max_pressure_pa / s.max_pressure_pa - 1.0).abs() < 1e-3);
        assert!((r.friction_force_n / s.friction_force_n - 1.0).abs() < 1e-3);
        assert!((r.side_flow_m3_s / s.side_flow_m3_s - 1.0).abs() < 1e-3);
        assert!((r.inlet_flow_m3_s / s.inlet_flow_m3_s - 1.0).abs() < 1e-3);
        assert_eq!(r.contact_load_n, 0.0);
        assert!(ws.contact_pressure().iter().all(|&p| p == 0.0));
    }
}

/// Oracle: the smooth solver, bit for bit. A turbulence model whose factors are exactly 1
/// (laminar, k = 12: g = 12/12 = 1) takes the film-model code path (face conductances,
/// content and squeeze factors, general friction and flow integrals) and must give the same
/// pressure field and force to the last bit for all four cavitation models (multiplication by
/// exactly 1.0 is exact); friction and flows, summed in another order, agree to 1e-12.
#[test]
fn laminar_factors_reproduce_the_smooth_solver_bit_for_bit() {
    let b = water_bearing(0.8);
    let st = JournalState::from_polar(0.6, -1.0, 300.0);
    let mut ws = workspace(96, 16);
    let laminar = FilmModel {
        turbulence: Some(Turbulence::new(TurbulenceModel::Laminar)),
        ..FilmModel::smooth()
    };
    for cav in [
        Cavitation::HalfSommerfeld,
        Cavitation::SwiftStieber,
        Cavitation::RaimondiBoyd,
        Cavitation::Jfo,
    ] {
        ws.set_film(FilmModel::smooth()).unwrap();
        let s = ws.solve(&b, &st, cav).unwrap();
        let ps = ws.pressure().to_vec();
        ws.set_film(laminar).unwrap();
        let r = ws.solve(&b, &st, cav).unwrap();
        assert_eq!(ws.pressure(), &ps[..], "{cav:?}");
        assert_eq!(r.force_n, s.force_n, "{cav:?}");
        assert_eq!(r.film_force_n, s.force_n);
        assert_eq!(r.contact_force_n, [0.0, 0.0]);
        for (a, c) in [
            (r.friction_force_n, s.friction_force_n),
            (r.side_flow_m3_s, s.side_flow_m3_s),
            (r.inlet_flow_m3_s, s.inlet_flow_m3_s),
        ] {
            assert!((a / c - 1.0).abs() < 1e-12, "{cav:?}: {a} vs {c}");
        }
    }
}

/// Oracle: the uniform film. At ε = 10⁻³ the film is uniform to 0.1 %, so local turbulence
/// sees Re_h = Re everywhere and the linearised problem g_x ∂ΘΘP + g_z ∂ζζP = s ∂ΘH has the
/// exact mode solution P ∝ sin Θ·(1 − cosh(kζ)/cosh(kλ))/g_x with k = √(g_x/g_z), λ = L/(2R):
/// the force ratio turbulent/laminar is T = (λ − tanh(kλ)/k)/(g_x(λ − tanh λ)). That ratio
/// must hold within 2·10⁻³ (O(ε) film variation and the discretisation, which largely cancels
/// in the ratio). Its limits are the bulk factors of turbulence.rs: k_z/12 for a short
/// bearing (L/D = 1/8: within 1 %, the O(λ²(k² − 1)) correction) and k_x/12 for a long one
/// (L/D = 4: within 10 %, the end effect O((1 − 1/k)/λ); measured values printed).
#[test]
fn uniform_film_turbulence_tends_to_the_bulk_factors() {
    let omega = 1000.0;
    let model = Turbulence::new(TurbulenceModel::NgPan);
    let turb = FilmModel {
        turbulence: Some(model),
        ..FilmModel::smooth()
    };
    for (ld, tol_bulk) in [(0.125, 0.01), (4.0, 0.10)] {
        let b = water_bearing(ld);
        let re = 998.0 * omega * b.radius_m * b.radial_clearance_m / b.viscosity_pa_s;
        let (kx, kz) = (model.kx(re), model.kz(re));
        let (gx, gz) = (12.0 / kx, 12.0 / kz);
        let k = (gx / gz).sqrt();
        let lam = ld;
        let exact = (lam - (k * lam).tanh() / k) / (gx * (lam - lam.tanh()));
        let st = JournalState::from_polar(1e-3, -1.0, omega);
        let mut ws = workspace(120, 40);
        let lam_f = ws
            .solve(&b, &st, Cavitation::HalfSommerfeld)
            .unwrap()
            .load_n;
        ws.set_film(turb).unwrap();
        let tur_f = ws
            .solve(&b, &st, Cavitation::HalfSommerfeld)
            .unwrap()
            .load_n;
        let t = tur_f / lam_f;
        let bulk = if ld < 1.0 { kz / 12.0 } else { kx / 12.0 };
        eprintln!(
            "L/D = {ld}, Re = {re:.0}: T = {t:.5}, mode solution {exact:.5}, bulk {bulk:.5} \
             ({:+.3} %)",
            100.0 * (t / bulk - 1.0)
        );
        assert!((t / exact - 1.0).abs() < 2e-3, "L/D = {ld}: {t} vs {exact}");
        assert!(
            (t / bulk - 1.0).abs() < tol_bulk,
            "L/D = {ld}: {t} vs {bulk}"
        );
    }
}

/// Oracle: the Level-1 short-bearing quadrature [`AverageShortFilm`] (spec §5.5) with the
/// same roughness (σ/C = 0.1 on the bush, γ = 1, Wu–Zheng φ_c), local Ng–Pan turbulence and
/// Greenwood–Tripp contact, at L/D = 1/8. The finite solver (half-Sommerfeld, the Gümbel
/// condition of Level 1) differs from the short-bearing reduction by the short-bearing error
/// at that L/D, which for the smooth laminar film against Capone is e_s (measured, printed);
/// the rough turbulent film must agree with Level 1 within |e_s| + 1 % (the factors change
/// the short-bearing error only slightly), and the contact forces, which involve no
/// short-bearing approximation, within 10⁻⁴ (both are quadratures of the same smooth
/// integrand).
#[test]
fn short_rough_film_tends_to_the_level1_quadrature() {
    let omega = 1000.0;
    let b = water_bearing(0.125);
    let (r, l, c, mu) = (
        b.radius_m,
        b.length_m,
        b.radial_clearance_m,
        b.viscosity_pa_s,
    );
    let fb = mu * omega * r * l * l * l / (4.0 * c * c);
    let re = 998.0 * omega * r * c / mu;
    let turb = Turbulence::new(TurbulenceModel::NgPan);
    let film = rough(0.1 * c, 1.0, Some(5e8), Some(turb));
    let asperity = film.asperity;
    let mixed = MixedFilm::new(
        film.roughness.unwrap(),
        c,
        l,
        mu,
        omega,
        ContactFactor::WuZheng,
        asperity,
    )
    .unwrap();
    let level1 = AverageShortFilm::new(4096, turb, re, Some(mixed)).unwrap();
    let smooth1 =
        AverageShortFilm::new(4096, Turbulence::new(TurbulenceModel::Laminar), 0.0, None).unwrap();
    let mut ws = workspace(240, 20);
    for (eps, angle) in [(0.5, -1.2), (0.8, 0.4)] {
        let st = JournalState::from_polar(eps, angle, omega);
        let [x, y] = st.position;
        ws.set_film(FilmModel::smooth()).unwrap();
        let s = ws.solve(&b, &st, Cavitation::HalfSommerfeld).unwrap();
        let e_s = rel(
            s.force_n.map(|v| v / fb),
            smooth1.force_unit_spin(x, y, 0.0, 0.0),
        );
        ws.set_film(film).unwrap();
        let f = ws.solve(&b, &st, Cavitation::HalfSommerfeld).unwrap();
        let (film1, contact1) = level1.forces_unit_spin(x, y, 0.0, 0.0);
        let e_r = rel(f.film_force_n.map(|v| v / fb), film1);
        eprintln!(
            "ε = {eps}: smooth vs Capone {:.3} %, rough turbulent vs Level 1 {:.3} %, contact \
             {:.3e} of the film load",
            100.0 * e_s,
            100.0 * e_r,
            f.contact_load_n / f.film_load_n
        );
        assert!(e_r < e_s + 0.01, "ε = {eps}: {e_r} vs {e_s}");
        if contact1[0].hypot(contact1[1]) > 0.0 {
            let e_c = rel(f.contact_force_n.map(|v| v / fb), contact1);
            assert!(e_c < 1e-4, "contact: {e_c}");
        }
    }
}

/// Oracle: direct quadrature of the Greenwood–Tripp law. With σ/C = 0.5 every H = h/σ lies
/// in (0.8, 3.2) ⊂ (0, 4), so p_c = K′E′F_{5/2}(H(Θ)) is analytic and periodic in Θ and
/// independent of z: the contact force is −R L ∫ p_c (cos Θ, sin Θ) dΘ, evaluated by the
/// 20 000-point midpoint rule (spectrally accurate). The solver's contact force must match it
/// within 10⁻⁶ relative (the brief's tolerance) on the 180 × 20 grid (stretched: the
/// Jacobian-weighted rule is still spectral), the nodal field must equal the law to 10⁻¹²,
/// and the force must be anti-parallel to the displacement (perpendicular part < 10⁻⁹ of it,
/// by the symmetry of H about the displacement).
#[test]
fn contact_load_is_the_quadrature_of_the_greenwood_tripp_law() {
    let b = water_bearing(0.8);
    let (r, l, c) = (b.radius_m, b.length_m, b.radial_clearance_m);
    let film = rough(0.5 * c, 1.0, Some(5e8), None);
    let a = film.asperity.unwrap();
    let mut ws = workspace(180, 20);
    ws.set_film(film).unwrap();
    for (eps, angle) in [(0.6, -1.3), (0.75, 2.0)] {
        let st = JournalState::from_polar(eps, angle, 300.0);
        let s = ws.solve(&b, &st, Cavitation::SwiftStieber).unwrap();
        let [x, y] = st.position;
        let pc =
            |t: f64| a.k_prime * a.modulus_pa * f52_fit((1.0 - x * t.cos() - y * t.sin()) * 2.0);
        let n = 20_000;
        let (mut fx, mut fy) = (0.0, 0.0);
        for k in 0..n {
            let t = TAU * (k as f64 + 0.5) / n as f64;
            fx -= pc(t) * t.cos();
            fy -= pc(t) * t.sin();
        }
        let want = [fx * r * l * TAU / n as f64, fy * r * l * TAU / n as f64];
        let e = rel(s.contact_force_n, want);
        eprintln!(
            "ε = {eps}: contact {:.6e} N vs quadrature {:.6e} N ({e:.2e}), film {:.4e} N",
            s.contact_load_n,
            want[0].hypot(want[1]),
            s.film_load_n
        );
        assert!(e < 1e-6, "{e}");
        let m = ws.grid().n_axial;
        for (i, th) in ws.theta().iter().enumerate() {
            for j in [0, m / 2, m - 1] {
                let got = ws.contact_pressure()[i * m + j];
                assert!((got - pc(*th)).abs() <= 1e-12 * pc(*th).max(1.0));
            }
        }
        let u = [x / eps, y / eps];
        let along = -(s.contact_force_n[0] * u[0] + s.contact_force_n[1] * u[1]);
        let across = s.contact_force_n[0] * u[1] - s.contact_force_n[1] * u[0];
        assert!(
            along > 0.0 && across.abs() < 1e-9 * along,
            "{along} {across}"
        );
        let total = [
            s.film_force_n[0] + s.contact_force_n[0],
            s.film_force_n[1] + s.contact_force_n[1],
        ];
        assert_eq!(s.force_n, total);
        assert!((s.max_contact_pressure_pa / pc(angle) - 1.0).abs() < 1e-3);
    }
}

/// Oracle: a larger clearance. A uniform deformation δ = d adds d to the film everywhere, so
/// h = C(1 − x cos Θ − y sin Θ) + d is the film of a bearing with clearance C + d and the
/// journal at (x, y)·C/(C + d); the discrete equations of the two are the same after scaling
/// (every factor is a function of h in metres), so forces, peak and contact pressure agree to
/// the solver tolerance: within 10⁻⁶ relative (SOR tolerance 10⁻¹⁰; half-Sommerfeld with a
/// deformation runs SOR, the rigid bearing the direct solver). Checked with a rough,
/// turbulent film with contact and a smooth one; the grid is not adapted to ε (ε differs).
#[test]
fn constant_deformation_is_a_larger_clearance() {
    let b = water_bearing(0.8);
    let d = 0.25 * b.radial_clearance_m;
    let mut big = b.clone();
    big.radial_clearance_m += d;
    let scale = b.radial_clearance_m / big.radial_clearance_m;
    let grid = GridSpec {
        adapt_to_eccentricity: false,
        ..GridSpec::new(120, 20)
    };
    let settings = SolverSettings {
        tolerance: 1e-11,
        max_iterations: 200_000,
        ..SolverSettings::default()
    };
    let mut ws = ReynoldsWorkspace::new(grid, settings).unwrap();
    let delta = vec![d; 120 * 20];
    let films = [
        FilmModel::smooth(),
        rough(
            0.2 * b.radial_clearance_m,
            1.0 / 3.0,
            Some(5e8),
            Some(Turbulence::new(TurbulenceModel::NgPan)),
        ),
    ];
    for film in films {
        ws.set_film(film).unwrap();
        for cav in CAVITATIONS {
            let st = JournalState::from_polar(0.9, -1.0, 1000.0);
            ws.set_deformation(&delta).unwrap();
            let a = ws.solve(&b, &st, cav).unwrap();
            ws.clear_deformation();
            let st2 = JournalState::at_rest(st.position[0] * scale, st.position[1] * scale, 1000.0);
            let e2 = ws.solve(&big, &st2, cav).unwrap();
            let e = rel(a.force_n, e2.force_n);
            eprintln!(
                "{cav:?}, rough = {}: deformed vs larger clearance {e:.2e} (contact {:.3e} N)",
                film.roughness.is_some(),
                a.contact_load_n
            );
            assert!(e < 1e-6, "{cav:?}: {e}");
            assert!((a.max_pressure_pa / e2.max_pressure_pa - 1.0).abs() < 1e-6);
            if e2.contact_load_n > 0.0 {
                assert!(rel(a.contact_force_n, e2.contact_force_n) < 1e-9);
                assert!(
                    (a.max_contact_pressure_pa / e2.max_contact_pressure_pa - 1.0).abs() < 1e-9
                );
            }
        }
    }
}

/// Oracle: the load balance of spec §5.8. A stiff-polymer bush (E′ = 0.5 GPa, σ = 10 µm on
/// the bush, σ/C = 0.1) at 300 rpm under a load large enough for asperity contact to carry
/// part of it: Newton must reach |F_film + F_contact + W| ≤ 10⁻⁶ |W| (the default tolerance)
/// with a contact share above 1 %, for Swift–Stieber cavitation.
#[test]
fn newton_equilibrium_balances_film_and_contact() {
    let b = water_bearing(0.8);
    let mut ws = workspace(180, 20);
    ws.set_film(rough(1e-5, 1.0, Some(5e8), None)).unwrap();
    let omega = 300.0 * TAU / 60.0;
    let load = [0.0, -3000.0];
    let (eq, s) = solve_equilibrium(
        &mut ws,
        &b,
        load,
        omega,
        Cavitation::SwiftStieber,
        &EquilibriumSettings::default(),
    )
    .unwrap();
    let res = (s.film_force_n[0] + s.contact_force_n[0] + load[0])
        .hypot(s.film_force_n[1] + s.contact_force_n[1] + load[1])
        / 3000.0;
    eprintln!(
        "ε = {:.4}, film {:.2} N, contact {:.2} N, p_c,max = {:.3e} Pa, residual {res:.2e} ({} \
         Newton steps)",
        eq.eccentricity, s.film_load_n, s.contact_load_n, s.max_contact_pressure_pa, eq.iterations
    );
    assert!(res <= 1e-6, "{res}");
    assert!(s.contact_load_n > 0.01 * 3000.0, "{}", s.contact_load_n);
}

/// Reversing ω and mirroring the state in the x axis mirrors the force for a rough film
/// too: the shear-flow term s(σ/C)∂Θφ_s scales with the signed spin (spec §5.1 identity of
/// the smooth solver; 1e-6 relative, the SOR tolerance).
#[test]
fn reversing_rotation_mirrors_the_rough_force() {
    let b = water_bearing(0.8);
    let mut ws = workspace(120, 20);
    ws.set_film(rough(
        2e-5,
        1.0,
        Some(5e8),
        Some(Turbulence::new(TurbulenceModel::NgPan)),
    ))
    .unwrap();
    let a = ws
        .solve(
            &b,
            &JournalState::at_rest(0.5, -0.6, 500.0),
            Cavitation::SwiftStieber,
        )
        .unwrap();
    let m = ws
        .solve(
            &b,
            &JournalState::at_rest(0.5, 0.6, -500.0),
            Cavitation::SwiftStieber,
        )
        .unwrap();
    let e = rel([m.force_n[0], -m.force_n[1]], a.force_n);
    assert!(e < 1e-6, "{e}");
    // The shear flow matters: dropping the roughness changes the force by more than 1 %.
    ws.set_film(FilmModel::smooth()).unwrap();
    let s = ws
        .solve(
            &b,
            &JournalState::at_rest(0.5, -0.6, 500.0),
            Cavitation::SwiftStieber,
        )
        .unwrap();
    assert!(rel(s.force_n, a.force_n) > 0.01);
}

/// Bad input names the field: a deformation of the wrong length, a non-finite one, one that
/// closes the film; asperity contact without roughness; a turbulent film without density;
/// the mass-conserving model with roughness.
#[test]
fn bad_film_input_names_the_field() {
    let b = water_bearing(0.8);
    let mut ws = workspace(48, 8);
    let st = JournalState::from_polar(0.5, -1.0, 300.0);
    let e = ws.set_deformation(&[0.0; 10]).unwrap_err().to_string();
    assert!(e.contains("deformation.len"), "{e}");
    let mut bad = vec![0.0; 48 * 8];
    bad[5] = f64::NAN;
    let e = ws.set_deformation(&bad).unwrap_err().to_string();
    assert!(e.contains("deformation[5]"), "{e}");
    ws.set_deformation(&vec![-0.6e-4; 48 * 8]).unwrap();
    let e = ws
        .solve(&b, &st, Cavitation::SwiftStieber)
        .unwrap_err()
        .to_string();
    assert!(e.contains("deformation"), "{e}");
    ws.clear_deformation();
    let no_rough = FilmModel {
        asperity: Some(AsperityContact::new(0.05, 0.001, 1e8).unwrap()),
        ..FilmModel::smooth()
    };
    let e = ws.set_film(no_rough).unwrap_err().to_string();
    assert!(e.contains("film.asperity"), "{e}");
    let no_rho = FilmModel {
        turbulence: Some(Turbulence::new(TurbulenceModel::NgPan)),
        density_kg_per_m3: 0.0,
        ..FilmModel::smooth()
    };
    let e = ws.set_film(no_rho).unwrap_err().to_string();
    assert!(e.contains("lubricant.density_kg_per_m3"), "{e}");
    ws.set_film(rough(1e-5, 1.0, None, None)).unwrap();
    let e = ws.solve(&b, &st, Cavitation::Jfo).unwrap_err().to_string();
    assert!(e.contains("bearing.cavitation"), "{e}");
}

/// Oracle: the closed form itself. The two branches of the Patir–Cheng φ_f meet at H = 3
/// (z = 1) with the value (35/32)(16/15) = 7/6 (1e-9 on either side), φ_f tends to 1 at
/// large H (within 1 % at H = 29.9, then exactly 1), and φ_f + φ_fs of a rough bush on a
/// smooth journal stays positive over 0.5 ≤ H ≤ 7 (the Couette shear never reverses).
#[test]
fn couette_shear_factor_branches_and_limits() {
    use super::film::couette_shear_factor;
    let want = 35.0 / 32.0 * 16.0 / 15.0;
    assert!((couette_shear_factor(3.0) - want).abs() < 1e-12);
    assert!((couette_shear_factor(3.0 + 1e-9) - want).abs() < 1e-6);
    assert!((couette_shear_factor(29.9) - 1.0).abs() < 0.01);
    assert_eq!(couette_shear_factor(40.0), 1.0);
    let r = Roughness::new(0.0, 1e-6, 1.0, 1.0).unwrap();
    for k in 0..=65 {
        let h = 0.5 + 0.1 * k as f64;
        let f = couette_shear_factor(h) + r.shear_stress(h);
        assert!(f > 0.0, "H = {h}: {f}");
    }
}
