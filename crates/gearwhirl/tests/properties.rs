//! Property tests (proptest) of the film-force laws over random valid journal states (issue 9,
//! "Hardening"): the force is finite, mirror-symmetric under reversed rotation and Lipschitz
//! continuous. Each property runs proptest's default 256 cases from a fixed ChaCha seed, so a
//! run is deterministic (no dependence on time or test order); a failure shrinks to a minimal
//! case and prints it, to be pinned as a regression test.

use gearwhirl::model::bearing::film::{
    CaponeShort, FilmForceLaw, JournalKinematics, LongPiFilm, PiFilmShort,
};
use gearwhirl::model::bearing::FilmLaw;
use gearwhirl::model::water_gear_rotor::{build_film, Options, Parameters};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// The laws under test with their mirror-symmetry tolerance (relative to |F| + 1): the three
/// Level-0 closed forms and Level 1 (the spec's rough film with contact and local turbulence,
/// built as the seed-000 model builds it at s = 1) are symmetric to round-off (1e-9). The
/// finite-film table is not: a reversed rotation reads it at the direction α + π, a different
/// static solve of the discrete solver, whose Swift–Stieber solution is not mirror-exact on
/// its grid (found by this test: 7e-8 relative at the centred journal, 9e-5 at ε = 0.68 at
/// rest, 1.4e-3 at ε = 0.89 moving), so the table's own accuracy against direct solves, 2 %.
fn laws() -> Vec<(&'static str, Box<dyn FilmForceLaw>, f64)> {
    let p = Parameters::default();
    let build = |law: FilmLaw| {
        let o = Options {
            film_law: law,
            ..Options::default()
        };
        build_film(&p, &o, 1.0).unwrap()
    };
    vec![
        ("short-capone", Box::new(CaponeShort), 1e-9),
        ("short-pi-film", Box::new(PiFilmShort), 1e-9),
        (
            "long-pi-film",
            Box::new(LongPiFilm {
                long_to_short: 24.0 * 0.25,
            }),
            1e-9,
        ),
        (
            "level-1",
            Box::new(build(FilmLaw::Level1)) as Box<dyn FilmForceLaw>,
            1e-9,
        ),
        ("finite", Box::new(build(FilmLaw::Finite)), 2e-2),
    ]
}

/// A valid state: ε ≤ 0.9 (inside every law's range, the finite table's 0.97 included, with a
/// margin for the continuity step), velocities |ẋ|, |ẏ| ≤ 1.5, |ω| ∈ [0.2, 3], either sense.
fn kinematics() -> impl Strategy<Value = JournalKinematics> {
    (
        0.0f64..0.9,
        0.0f64..std::f64::consts::TAU,
        -1.5f64..1.5,
        -1.5f64..1.5,
        0.2f64..3.0,
        any::<bool>(),
    )
        .prop_map(|(e, a, xd, yd, w, neg)| JournalKinematics {
            position: [e * a.cos(), e * a.sin()],
            velocity: [xd, yd],
            omega: if neg { -w } else { w },
        })
}

fn runner() -> TestRunner {
    TestRunner::new_with_rng(
        Config::default(),
        TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]),
    )
}

fn force(law: &dyn FilmForceLaw, k: &JournalKinematics) -> [f64; 2] {
    law.force(k)
}

/// Finite force, and mirror symmetry: reversing the rotation is the mirror image y → −y, so
/// F(x, −y, ẋ, −ẏ, −ω) = (F_x, −F_y) (the Reynolds equation's symmetry), to the law's tolerance
/// ([`laws`]) times |F| + 1.
#[test]
fn forces_are_finite_and_mirror_symmetric() {
    for (name, law, mirror_tol) in laws() {
        runner()
            .run(&kinematics(), |k| {
                let f = force(law.as_ref(), &k);
                prop_assert!(
                    f[0].is_finite() && f[1].is_finite(),
                    "{name}: {k:?} -> {f:?}"
                );
                let m = JournalKinematics {
                    position: [k.position[0], -k.position[1]],
                    velocity: [k.velocity[0], -k.velocity[1]],
                    omega: -k.omega,
                };
                let g = force(law.as_ref(), &m);
                let tol = mirror_tol * (f[0].hypot(f[1]) + 1.0);
                prop_assert!(
                    (g[0] - f[0]).abs() <= tol && (g[1] + f[1]).abs() <= tol,
                    "{name}: {k:?}: {f:?} vs mirrored {g:?}"
                );
                Ok(())
            })
            .unwrap();
    }
}

/// Lipschitz continuity: a step δ = 1e-7 (units of C) in a random direction of the position
/// and the velocity changes the force by at most 1e4·δ·(|F| + 1). The closed forms' gradient is
/// at most ~|F|/(1 − ε)² ≈ 100|F| at ε = 0.9; a jump in the force (a missed pressure arc, a
/// table seam) would exceed the bound by orders of magnitude.
#[test]
fn forces_are_lipschitz_continuous() {
    let direction = || (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0);
    for (name, law, _) in laws() {
        runner()
            .run(&(kinematics(), direction()), |(k, d)| {
                let n = (d.0 * d.0 + d.1 * d.1 + d.2 * d.2 + d.3 * d.3)
                    .sqrt()
                    .max(1e-3);
                let h = 1e-7 / n;
                let moved = JournalKinematics {
                    position: [k.position[0] + h * d.0, k.position[1] + h * d.1],
                    velocity: [k.velocity[0] + h * d.2, k.velocity[1] + h * d.3],
                    omega: k.omega,
                };
                let (a, b) = (force(law.as_ref(), &k), force(law.as_ref(), &moved));
                let change = (a[0] - b[0]).hypot(a[1] - b[1]);
                let bound = 1e4 * 1e-7 * (a[0].hypot(a[1]) + 1.0);
                prop_assert!(
                    change <= bound,
                    "{name}: {k:?}: |ΔF| = {change:e} > {bound:e}"
                );
                Ok(())
            })
            .unwrap();
    }
}
