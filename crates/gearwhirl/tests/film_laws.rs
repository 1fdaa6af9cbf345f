//! The film-force trait in the seed-000 dynamics (issue 8): every `model.film_law` builds,
//! the monomorphised and the run-time models agree bit for bit, and the Level-1 and finite
//! laws reduce to Level 0 in their limits at the level of the model's right-hand side.

use gearwhirl::config::RawStudy;
use gearwhirl::model::bearing::film::{CaponeShort, Film, FilmForceLaw};
use gearwhirl::model::bearing::turbulence::{Turbulence, TurbulenceModel};
use gearwhirl::model::bearing::FilmLaw;
use gearwhirl::model::water_gear_rotor::{
    FilmSettings, Options, Parameters, WaterGearRotor, STATES,
};
use gearwhirl::system::DynamicalSystem;

/// A state near the spec §11 start with a displaced, moving journal (ε ≈ 0.45).
fn state(m: &WaterGearRotor) -> [f64; STATES] {
    let mut z = m.default_initial_state();
    z[2] = 0.2; // x_j
    z[3] = -0.5; // y_j
    z[STATES / 2 + 2] = 0.05; // x_j'
    z[STATES / 2 + 3] = -0.02; // y_j'
    z
}

fn rhs<F: FilmForceLaw + Clone>(m: &WaterGearRotor<F>, z: &[f64; STATES]) -> [f64; STATES] {
    let mut d = [0.0; STATES];
    m.rhs(0.3, z, &mut d);
    d
}

/// Relative difference of two right-hand sides over the journal accelerations (the states
/// the film drives), floor 1e-9.
fn journal_rel_err(a: &[f64; STATES], b: &[f64; STATES]) -> f64 {
    let v = STATES / 2;
    let (ax, ay) = (a[v + 2], a[v + 3]);
    let (bx, by) = (b[v + 2], b[v + 3]);
    (ax - bx).hypot(ay - by) / bx.hypot(by).max(1e-9)
}

/// Oracle: monomorphisation does not change the numbers. The model built over the law type
/// `CaponeShort` (`WaterGearRotor<CaponeShort>`) and the run-time model (`Film::ShortCapone`,
/// what the CLI runs) give the same right-hand side bit for bit at a moving state.
#[test]
fn monomorphised_and_runtime_models_agree_bit_for_bit() {
    let (p, o) = (Parameters::default(), Options::default());
    let run_time = WaterGearRotor::new(&p, &o, 1.3).unwrap();
    assert_eq!(run_time.station().law(), &Film::ShortCapone);
    let typed = WaterGearRotor::with_film(&p, &o, 1.3, CaponeShort).unwrap();
    let z = state(&run_time);
    let (a, b) = (rhs(&run_time, &z), rhs(&typed, &z));
    for i in 0..STATES {
        assert_eq!(a[i].to_bits(), b[i].to_bits(), "state {i}");
    }
}

/// Oracle: spec §5.5 ("with φ = 1, A = 1 and T = 1 this reduces exactly to §5.2(a)"). A
/// Level-1 model with a smooth laminar film (the fast arc-wise Gauss–Legendre law, within
/// 1e-11 of Capone on its own) has the right-hand side of the Level-0 Capone model with
/// laminar flow, to 1e-8 relative on the journal accelerations.
/// With local Ng–Pan turbulence instead, the Level-1 model differs from the Level-0 model with
/// the global factor T(Re) by more than 1 % at this ε ≈ 0.45 (the thin film is less
/// turbulent) but by less than 30 % (T varies by (1 ± ε)^0.96 around the mean).
#[test]
fn level1_smooth_laminar_is_level0() {
    let p = Parameters::default();
    let laminar = Turbulence::new(TurbulenceModel::Laminar);
    let level0 = Options {
        turbulence: laminar,
        ..Options::default()
    };
    let level1 = Options {
        film_law: FilmLaw::Level1,
        film: FilmSettings {
            rough: None,
            ..FilmSettings::default()
        },
        ..level0
    };
    let m0 = WaterGearRotor::new(&p, &level0, 1.3).unwrap();
    let m1 = WaterGearRotor::new(&p, &level1, 1.3).unwrap();
    assert_eq!(m1.station().law().name(), "level-1");
    let z = state(&m0);
    let e = journal_rel_err(&rhs(&m1, &z), &rhs(&m0, &z));
    assert!(e < 1e-8, "smooth laminar Level 1 vs Level 0: {e}");

    let turbulent0 = WaterGearRotor::new(&p, &Options::default(), 1.3).unwrap();
    let turbulent1 = WaterGearRotor::new(
        &p,
        &Options {
            turbulence: Turbulence::new(TurbulenceModel::NgPan),
            ..level1
        },
        1.3,
    )
    .unwrap();
    assert_eq!(
        turbulent1.groups().turbulence_factor,
        1.0,
        "no global factor at Level 1"
    );
    assert!(turbulent0.groups().turbulence_factor > 1.0);
    let e = journal_rel_err(&rhs(&turbulent1, &z), &rhs(&turbulent0, &z));
    assert!((0.01..0.3).contains(&e), "local vs global turbulence: {e}");
}

/// Oracle: the short-bearing limit of the finite-length film in the dynamics. With
/// L/D = 1/8 (spec default R, L shortened) and laminar flow, the tabulated Swift–Stieber
/// film gives the journal accelerations of the Capone model within 5 % (the finite-length
/// correction at L/D = 1/8, and the table's interpolation error of ~1 %).
#[test]
fn finite_film_short_limit_is_capone() {
    let mut p = Parameters::default();
    p.bearing_length_m = 0.25 * p.bearing_radius_m;
    let laminar = Turbulence::new(TurbulenceModel::Laminar);
    let capone = Options {
        turbulence: laminar,
        ..Options::default()
    };
    let mut finite = Options {
        film_law: FilmLaw::Finite,
        ..capone
    };
    finite.film.finite.n_circumferential = 72;
    finite.film.finite.n_axial = 12;
    finite.film.finite.table_eccentricities = 24;
    finite.film.finite.table_directions = 48;
    let m0 = WaterGearRotor::new(&p, &capone, 1.3).unwrap();
    let mf = WaterGearRotor::new(&p, &finite, 1.3).unwrap();
    assert_eq!(mf.station().law().name(), "finite");
    let z = state(&m0);
    let e = journal_rel_err(&rhs(&mf, &z), &rhs(&m0, &z));
    assert!(e < 0.05, "finite L/D = 1/8 vs Capone: {e}");
}

/// Oracle: Level 2 reduces to Level 1 for a rigid bush. With E = 10¹⁸ Pa (compliance
/// ~10⁻²⁰ m/Pa, deformations ~10⁻¹⁰ C) the Level-2 model's journal accelerations equal the
/// Level-1 model's to 1e-8 relative, for Winkler and for the finite-element influence
/// coefficients; the spec's nitrile bush (E = 7.8 MPa) changes them by more than 1 % and
/// softens the film (the journal force falls), at the same state.
#[test]
fn level2_with_a_rigid_bush_is_level1() {
    use gearwhirl::model::water_gear_rotor::BushModel;
    let p = Parameters::default();
    let level1 = Options {
        film_law: FilmLaw::Level1,
        ..Options::default()
    };
    let m1 = WaterGearRotor::new(&p, &level1, 1.3).unwrap();
    let z = state(&m1);
    let r1 = rhs(&m1, &z);
    for model in [BushModel::Winkler, BushModel::Influence] {
        let mut o = Options {
            film_law: FilmLaw::Level2,
            ..level1
        };
        o.film.bush.model = model;
        o.film.bush.modulus_pa = 1e18;
        let stiff = WaterGearRotor::new(&p, &o, 1.3).unwrap();
        assert_eq!(stiff.station().law().name(), "level-2");
        let e = journal_rel_err(&rhs(&stiff, &z), &r1);
        assert!(e < 1e-8, "{model:?}, rigid bush: {e}");
        o.film.bush.modulus_pa = 7.8e6;
        let soft = WaterGearRotor::new(&p, &o, 1.3).unwrap();
        let kin = gearwhirl::model::bearing::film::JournalKinematics::unit_spin(
            z[2] - z[0],
            z[3] - z[1],
            z[STATES / 2 + 2] - z[STATES / 2],
            z[STATES / 2 + 3] - z[STATES / 2 + 1],
        );
        let e = soft.station().law().evaluate(&kin);
        assert!(e.status.is_converged(), "{model:?}: {e:?}");
        let f1 = m1.station().law().force(&kin);
        assert!(
            e.force[0].hypot(e.force[1]) < f1[0].hypot(f1[1]),
            "{model:?}: soft {:?} vs rigid {f1:?}",
            e.force
        );
        let de = journal_rel_err(&rhs(&soft, &z), &r1);
        assert!(
            de > 0.01,
            "{model:?}: nitrile bush changes the film by {de}"
        );
    }
}

/// Bad film settings are errors naming their `film.` key, at load, before anything runs.
#[test]
fn bad_film_settings_name_their_key() {
    let cases = [
        ("film.quadrature_points", "8"),
        ("film.bush_peklenik", "20"),
        ("film.composite_modulus_pa", "-1"),
        ("film.finite_cavitation", "jfo"),
        ("film.table_max_eccentricity", "1.2"),
        ("film.bush_poisson", "0.5"),
        ("film.bush_thickness_m", "0"),
        ("film.bush_relaxation", "1.5"),
    ];
    for (key, value) in cases {
        let law = if key.contains("finite") || key.contains("table") {
            "finite"
        } else if key.contains("quadrature") || key.contains("bush_") {
            "level-2"
        } else {
            "level-1"
        };
        let raw = RawStudy::minimal()
            .with_sets(&[
                ("model.film_law".into(), law.into()),
                (key.into(), value.into()),
            ])
            .unwrap();
        let e = raw.validate().unwrap_err().to_string();
        assert!(e.contains(key), "{key} = {value}: {e}");
    }
    let raw = RawStudy::minimal()
        .with_sets(&[("film.roughness".into(), "1".into())])
        .unwrap_err()
        .to_string();
    assert!(raw.contains("film.roughness"), "{raw}");
}

mod gear_pair {
    use gearwhirl::config::TurbulenceName;
    use gearwhirl::model::backlash_gear_pair::equilibrium::{
        quasistatic_equilibrium, EquilibriumSettings,
    };
    use gearwhirl::model::backlash_gear_pair::parameters::{
        BearingFilmLaw, GearPairParameters, OperatingPoint,
    };
    use gearwhirl::model::backlash_gear_pair::BacklashGearPair;
    use gearwhirl::model::bearing::film::FilmForceLaw;

    fn with(law: BearingFilmLaw) -> GearPairParameters {
        GearPairParameters {
            bearing_film_law: law,
            bearing_turbulence: TurbulenceName::Laminar,
            ..GearPairParameters::default()
        }
    }

    /// Oracle: the seed-001 bearing law is selectable. A Level-1 film with a smooth bush and
    /// laminar flow is the Capone law (spec §5.5 reduction; the fast rule is within 1e-11 of
    /// it) to 1e-8 of the force, for both journals (which turn at different speeds and in
    /// opposite senses), at a moving state.
    #[test]
    fn level1_smooth_laminar_is_capone_on_both_journals() {
        let op = OperatingPoint::default();
        let capone = BacklashGearPair::new(&GearPairParameters::default(), &op).unwrap();
        let level1 = BacklashGearPair::new(&with(BearingFilmLaw::Level1), &op).unwrap();
        assert_eq!(level1.films()[0].name(), "level-1");
        let c = 100e-6;
        let q = [0.3 * c, -0.4 * c, 0.0, -0.2 * c, -0.45 * c, 0.0];
        let v = [0.01, -0.02, 0.0, 0.015, 0.005, 0.0];
        let (a, b) = (level1.bearing_forces(&q, &v), capone.bearing_forces(&q, &v));
        for k in 0..2 {
            let e = (a[k][0] - b[k][0]).hypot(a[k][1] - b[k][1]) / b[k][0].hypot(b[k][1]);
            assert!(e < 1e-8, "journal {k}: {:?} vs {:?} ({e})", a[k], b[k]);
        }
    }

    /// Oracle: the short-bearing theory over-predicts the film pressure of a finite bearing
    /// (it ignores the circumferential pressure flow), so at the default L/D = 0.5 the
    /// quasistatic equilibrium with the finite film sits at a larger eccentricity than with
    /// Capone, for both journals, by less than 40 % (at L/D = 0.5 Ocvirk's S is within
    /// ~20–30 % of the finite solution, reference-values §2). Newton converges with the
    /// finite law's finite-difference Jacobian.
    #[test]
    fn finite_film_equilibrium_is_more_eccentric() {
        let op = OperatingPoint::default();
        let s = EquilibriumSettings::default();
        let capone = BacklashGearPair::new(&GearPairParameters::default(), &op).unwrap();
        let finite = BacklashGearPair::new(&with(BearingFilmLaw::Finite), &op).unwrap();
        assert_eq!(finite.films()[1].name(), "finite");
        let a = quasistatic_equilibrium(&capone, None, &s).unwrap();
        let b = quasistatic_equilibrium(&finite, None, &s).unwrap();
        for (name, ea, eb) in [
            (
                "pinion",
                a.pinion.eccentricity_ratio,
                b.pinion.eccentricity_ratio,
            ),
            ("gear", a.gear.eccentricity_ratio, b.gear.eccentricity_ratio),
        ] {
            eprintln!("{name}: Capone ε = {ea:.4}, finite ε = {eb:.4}");
            assert!(eb > ea && eb < 1.4 * ea, "{name}: {ea} vs {eb}");
        }
    }

    /// Oracle: Level 2 → Level 1 as the liner's compliance → 0 (the Level-2 force is the
    /// Level-1 force plus the grid change caused by the deformation, zero without it). With
    /// a liner of 10¹⁸ Pa the two laws agree to 1e-8 of the force on both journals; with a
    /// soft liner (10 MPa, 5 mm) the coupling converges and lowers the force of the
    /// journals, which are pressed toward the bush, by more than 0.1 % (the deformation
    /// opens the film where the pressure is high). The quasistatic Newton converges with the
    /// Level-2 law's finite-difference Jacobian (default white-metal liner).
    #[test]
    fn level2_tends_to_level1_and_a_soft_liner_lowers_the_force() {
        let op = OperatingPoint::default();
        let level1 = BacklashGearPair::new(&with(BearingFilmLaw::Level1), &op).unwrap();
        let stiff = GearPairParameters {
            bearing_bush_modulus_pa: 1e18,
            ..with(BearingFilmLaw::Level2)
        };
        let level2 = BacklashGearPair::new(&stiff, &op).unwrap();
        assert_eq!(level2.films()[0].name(), "level-2");
        let c = 100e-6;
        let q = [0.5 * c, -0.6 * c, 0.0, -0.3 * c, -0.65 * c, 0.0];
        let v = [0.01, -0.02, 0.0, 0.015, 0.005, 0.0];
        let (a, b) = (level2.bearing_forces(&q, &v), level1.bearing_forces(&q, &v));
        for k in 0..2 {
            let e = (a[k][0] - b[k][0]).hypot(a[k][1] - b[k][1]) / b[k][0].hypot(b[k][1]);
            assert!(e < 1e-8, "journal {k}: {:?} vs {:?} ({e})", a[k], b[k]);
        }
        let soft = GearPairParameters {
            bearing_bush_modulus_pa: 1e7,
            bearing_bush_thickness_m: 5e-3,
            ..with(BearingFilmLaw::Level2)
        };
        let soft = BacklashGearPair::new(&soft, &op).unwrap();
        let s = soft.bearing_forces(&q, &v);
        for k in 0..2 {
            let (fs, f1) = (s[k][0].hypot(s[k][1]), b[k][0].hypot(b[k][1]));
            eprintln!("journal {k}: soft liner {fs:.6e} N vs rigid {f1:.6e} N");
            assert!(
                fs.is_finite() && fs < 0.999 * f1,
                "journal {k}: {fs} vs {f1}"
            );
        }
        let default = BacklashGearPair::new(&with(BearingFilmLaw::Level2), &op).unwrap();
        let eq = quasistatic_equilibrium(&default, None, &EquilibriumSettings::default()).unwrap();
        assert!(eq.pinion.eccentricity_ratio > 0.0 && eq.pinion.eccentricity_ratio < 1.0);
    }

    /// The gear pair's film keys are validated with their names.
    #[test]
    fn bad_bearing_film_keys_name_their_field() {
        let p = GearPairParameters {
            bearing_roughness_m: -1e-6,
            ..with(BearingFilmLaw::Level1)
        };
        let e = p
            .validate(&OperatingPoint::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("parameters.bearing_roughness_m"), "{e}");
        let p = GearPairParameters {
            bearing_finite_cavitation:
                gearwhirl::model::bearing::finite::study::CavitationName::Jfo,
            ..with(BearingFilmLaw::Finite)
        };
        let e = p
            .validate(&OperatingPoint::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("parameters.bearing_finite_cavitation"), "{e}");
    }
}

/// A closed Level-2 film is named as such (issue 8: film closure showed as "state component 0
/// is not finite"). Oracle: the film law's own status. A last admissible state with the journal
/// at ε = 1.5 (a smooth film is closed there, `average/deformable.rs`) gives `FilmClosed` at
/// that ε; a slow journal at ε = 0.5 over one output step (2π/600), other faults and the rigid
/// laws (which never call it) keep the fault as it was.
#[test]
fn a_closed_level2_film_is_reported_as_closed() {
    use gearwhirl::model::bearing::film::{FilmStatus, JournalKinematics};
    use gearwhirl::model::water_gear_rotor::{index, VELOCITY_OFFSET};
    use gearwhirl::system::StateFault;
    let p = Parameters::default();
    let mut o = Options {
        film_law: FilmLaw::Level2,
        ..Options::default()
    };
    o.film.rough = None;
    let m = WaterGearRotor::new(&p, &o, 2.3).unwrap();
    assert!(m.explains_faults());
    let level0 = WaterGearRotor::new(&p, &Options::default(), 2.3).unwrap();
    assert!(!level0.explains_faults());
    let nan = StateFault::NonFinite { index: 0 };
    let dt = std::f64::consts::TAU / 600.0;
    let mut last = [0.0; STATES];
    last[index::Y_J] = -1.5;
    let k = JournalKinematics::unit_spin(0.0, -1.5, 0.0, 0.0);
    assert_eq!(
        m.station().law().evaluate(&k).status,
        FilmStatus::OutOfRange
    );
    match m.explain_fault(0.0, &last, dt, nan.clone()) {
        StateFault::FilmClosed { eccentricity_ratio } => {
            assert_eq!(eccentricity_ratio, 1.5);
            let text = StateFault::FilmClosed { eccentricity_ratio }.to_string();
            assert!(text.contains("film closed"), "{text}");
        }
        other => panic!("expected FilmClosed, got {other:?}"),
    }
    // A slow journal well inside the clearance: the fault stays as it was.
    last[index::Y_J] = -0.5;
    last[index::Y_J + VELOCITY_OFFSET] = -0.01;
    assert_eq!(m.explain_fault(0.0, &last, dt, nan.clone()), nan);
    let beyond = StateFault::BeyondBound {
        index: 3,
        value: 1e9,
        bound: 1e6,
    };
    last[index::Y_J] = -1.5;
    assert_eq!(m.explain_fault(0.0, &last, dt, beyond.clone()), beyond);
}
