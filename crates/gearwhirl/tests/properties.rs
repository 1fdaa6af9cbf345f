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

// ---------------------------------------------------------------------------------------
// Integrators: energy balance of undamped linear systems, determinism across thread counts.
// ---------------------------------------------------------------------------------------

use gearwhirl::integrate::newmark::{newmark_run, NewmarkConfig, NewmarkStatus, ObserveFn};
use gearwhirl::integrate::rk4::{integrate_grid, Rk4Config, Rk4Mode};
use gearwhirl::second_order::{Matrix, SecondOrderSystem};
use gearwhirl::system::DynamicalSystem;
use std::ops::ControlFlow;

/// An undamped linear two-mass chain `M q̈ = −K q`: masses `m₁`, `m₂` on springs `k₁`, `k₂`
/// to ground, coupled by `k_c` (`K = [[k₁+k_c, −k_c], [−k_c, k₂+k_c]]`, SPD).
#[derive(Debug, Clone, Copy)]
struct Chain {
    m: [f64; 2],
    k: [[f64; 2]; 2],
}

impl Chain {
    fn energy(&self, q: &[f64; 2], v: &[f64; 2]) -> f64 {
        let kinetic = 0.5 * (self.m[0] * v[0] * v[0] + self.m[1] * v[1] * v[1]);
        let kq = [
            self.k[0][0] * q[0] + self.k[0][1] * q[1],
            self.k[1][0] * q[0] + self.k[1][1] * q[1],
        ];
        kinetic + 0.5 * (q[0] * kq[0] + q[1] * kq[1])
    }

    /// The two natural frequencies `ω` (`det(K − ω²M) = 0`), ascending.
    fn frequencies(&self) -> [f64; 2] {
        let [m1, m2] = self.m;
        let k = &self.k;
        let a = m1 * m2;
        let b = -(k[0][0] * m2 + k[1][1] * m1);
        let c = k[0][0] * k[1][1] - k[0][1] * k[1][0];
        let root = (b * b - 4.0 * a * c).max(0.0).sqrt();
        [(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)].map(f64::sqrt)
    }
}

impl SecondOrderSystem<2> for Chain {
    type Inputs = ();
    fn inputs(&self, _t: f64) {}
    fn mass(&self) -> Matrix<2> {
        [[self.m[0], 0.0], [0.0, self.m[1]]]
    }
    fn force_with(&self, _t: f64, _u: &(), q: &[f64; 2], _v: &[f64; 2], f: &mut [f64; 2]) {
        f[0] = -(self.k[0][0] * q[0] + self.k[0][1] * q[1]);
        f[1] = -(self.k[1][0] * q[0] + self.k[1][1] * q[1]);
    }
    fn tangent_with(
        &self,
        t: f64,
        u: &(),
        q: &[f64; 2],
        v: &[f64; 2],
        f: &mut [f64; 2],
        k: &mut Matrix<2>,
        c: &mut Matrix<2>,
    ) {
        self.force_with(t, u, q, v, f);
        *k = self.k;
        *c = [[0.0; 2]; 2];
    }
}

/// The chain as a first-order system `(q, q̇)` for RK4.
impl DynamicalSystem<4> for Chain {
    type Inputs = ();
    fn inputs(&self, _t: f64) {}
    fn rhs_with(&self, _t: f64, _u: &(), x: &[f64; 4], dx: &mut [f64; 4]) {
        let k = &self.k;
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = -(k[0][0] * x[0] + k[0][1] * x[1]) / self.m[0];
        dx[3] = -(k[1][0] * x[0] + k[1][1] * x[1]) / self.m[1];
    }
}

/// A random chain (masses 0.5–5, springs 0.5–50, coupling 0–20) and a random initial state
/// (|q|, |q̇| ≤ 1, energy ≥ 1e-3 so relative drifts are meaningful).
fn chain_and_state() -> impl Strategy<Value = (Chain, [f64; 2], [f64; 2])> {
    (
        (0.5f64..5.0, 0.5f64..5.0),
        (0.5f64..50.0, 0.5f64..50.0, 0.0f64..20.0),
        (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
    )
        .prop_map(|((m1, m2), (k1, k2, kc), (q1, q2, v1, v2))| {
            let chain = Chain {
                m: [m1, m2],
                k: [[k1 + kc, -kc], [-kc, k2 + kc]],
            };
            (chain, [q1, q2], [v1, v2])
        })
        .prop_filter("energy ≥ 1e-3", |(c, q, v)| c.energy(q, v) >= 1e-3)
}

/// Newmark average acceleration (β = ¼, γ = ½) on random undamped linear chains, with a random
/// step from 0.05 to 3 times the fastest mode's `1/ω` (far beyond any explicit limit: the rule
/// is unconditionally stable). Oracle: the rule is the trapezoidal rule, whose update is a
/// Cayley transform of the system matrix, so `½q̇ᵀMq̇ + ½qᵀKq` is conserved exactly.
/// Tolerance: 1e-11 relative, the largest deviation over 2000 steps — round-off only (~1e-16
/// per step, accumulated at most linearly: 2000 · 1e-16 · (condition ≤ 100) = 2e-11 in the
/// worst case, a random walk gives ~1e-13); Newton's increment tolerance 1e-14 of the
/// coordinates' scale leaves no iteration error (the system is linear: the second iteration's
/// increment is at round-off).
#[test]
fn newmark_conserves_energy_of_undamped_linear_systems() {
    const RELATIVE_TOLERANCE: f64 = 1e-11;
    const STEPS: u64 = 2000;
    runner()
        .run(
            &(chain_and_state(), 0.05f64..3.0),
            |((chain, q0, v0), omega_h)| {
                let h = omega_h / chain.frequencies()[1];
                let cfg = NewmarkConfig::average_acceleration(h, [1e-14; 2]);
                let e0 = chain.energy(&q0, &v0);
                let mut worst: f64 = 0.0;
                let mut obs = ObserveFn(|_n, _t, q: &[f64; 2], v: &[f64; 2], _a: &[f64; 2]| {
                    worst = worst.max((chain.energy(q, v) - e0).abs() / e0);
                    ControlFlow::Continue(())
                });
                let r = newmark_run(&chain, 0.0, q0, v0, &cfg, STEPS, &mut obs).unwrap();
                prop_assert_eq!(r.status, NewmarkStatus::Ok);
                prop_assert_eq!(r.steps, STEPS);
                prop_assert!(
                    worst <= RELATIVE_TOLERANCE,
                    "{chain:?} {q0:?} {v0:?} ωh = {omega_h}: energy drift {worst:e}"
                );
                Ok(())
            },
        )
        .unwrap();
}

/// RK4's energy factor of one step on a mode of frequency `ω`: `|R(iωh)|²` with
/// `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`, i.e. `1 − x⁶/72 + x⁸/576` for `x = ωh`.
fn rk4_energy_factor(x: f64) -> f64 {
    1.0 - x.powi(6) / 72.0 + x.powi(8) / 576.0
}

/// Relative energy loss of plain RK4 on `chain` from `(q0, v0)` over `steps` steps of `h`.
fn rk4_energy_loss(chain: &Chain, q0: [f64; 2], v0: [f64; 2], h: f64, steps: u64) -> f64 {
    let cfg = Rk4Config {
        step: h,
        mode: Rk4Mode::Plain { probe_interval: 0 },
    };
    let x0 = [q0[0], q0[1], v0[0], v0[1]];
    let r = integrate_grid(chain, 0.0, x0, steps, &cfg, &mut ());
    let e0 = chain.energy(&q0, &v0);
    (e0 - chain.energy(&[r.x[0], r.x[1]], &[r.x[2], r.x[3]])) / e0
}

/// The chain's energy split over its two modes, with their frequencies: `(ω_i, E_i)`. Modes
/// `φ_i` solve `(K − ω_i²M)φ_i = 0`; with modal coordinates `η_i = φ_iᵀMq / φ_iᵀMφ_i` the
/// energy is `Σ ½ φ_iᵀMφ_i (η̇_i² + ω_i² η_i²)`.
fn modal_energies(chain: &Chain, q: &[f64; 2], v: &[f64; 2]) -> [(f64, f64); 2] {
    let k = &chain.k;
    let m = chain.m;
    chain.frequencies().map(|w| {
        let l = w * w;
        // Either row of K − λM gives the mode; take the better conditioned one.
        let a = [-k[0][1], k[0][0] - l * m[0]];
        let b = [k[1][1] - l * m[1], -k[1][0]];
        let phi = if a[0].hypot(a[1]) >= b[0].hypot(b[1]) {
            a
        } else {
            b
        };
        let mass = m[0] * phi[0] * phi[0] + m[1] * phi[1] * phi[1];
        let eta = (m[0] * phi[0] * q[0] + m[1] * phi[1] * q[1]) / mass;
        let eta_dot = (m[0] * phi[0] * v[0] + m[1] * phi[1] * v[1]) / mass;
        (w, 0.5 * mass * (eta_dot * eta_dot + l * eta * eta))
    })
}

/// Plain RK4 on random undamped linear chains, over 5 periods of the fastest mode with a step
/// `h` such that `ω_max h` ∈ [0.15, 0.4].
///
/// Oracle 1, the modal energy balance: RK4 is linear and each mode evolves in its own plane,
/// where one step is a scaled rotation (in `(ωη, η̇)`) of modulus `|R(iωh)|`,
/// `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`; so after `n` steps the energy is exactly
/// `Σ E_i |R(iω_i h)|^{2n}`. Tolerance: 1e-6 relative to the predicted loss plus 1e-13
/// absolute (round-off of the energies, ~1e-16 each, summed over ≤ 1000 steps).
///
/// Oracle 2, the order: the loss per period of a mode is `2π/(ωh) · (ωh)⁶/72 ∝ h⁵` — RK4's
/// global error is O(h⁴), but its energy error on an undamped linear system is dissipative and
/// one order higher (h⁶ per step) — so halving `h` over the same time divides the loss by
/// 2⁵ = 32. Asserted as a measured order `log₂(loss(h)/loss(h/2))` in [4.8, 5.2] (the
/// (ωh)⁸ term moves it by at most 0.03 at ωh = 0.4) whenever the half-step loss is ≥ 1e-9
/// (below, round-off of 1e-13 would move the order by more than 0.01; most cases qualify,
/// counted and required to be ≥ 80 %).
#[test]
fn rk4_energy_drift_of_undamped_linear_systems_follows_its_order() {
    const RELATIVE_TOLERANCE: f64 = 1e-6;
    const ROUND_OFF: f64 = 1e-13;
    const ORDER_RANGE: std::ops::RangeInclusive<f64> = 4.8..=5.2;
    const ORDER_MEASURABLE: f64 = 1e-9;
    let (cases, ordered) = (std::cell::Cell::new(0u32), std::cell::Cell::new(0u32));
    runner()
        .run(
            &(chain_and_state(), 0.15f64..0.4),
            |((chain, q0, v0), omega_h)| {
                cases.set(cases.get() + 1);
                let w_max = chain.frequencies()[1];
                let h = omega_h / w_max;
                let steps = (5.0 * std::f64::consts::TAU / omega_h).ceil() as u64;
                let e0 = chain.energy(&q0, &v0);
                let predicted = |h: f64, n: u64| {
                    let left: f64 = modal_energies(&chain, &q0, &v0)
                        .iter()
                        .map(|&(w, e)| e * rk4_energy_factor(w * h).powi(n as i32))
                        .sum();
                    (e0 - left) / e0
                };
                let loss = rk4_energy_loss(&chain, q0, v0, h, steps);
                let expected = predicted(h, steps);
                prop_assert!(
                    (loss - expected).abs() <= RELATIVE_TOLERANCE * expected.abs() + ROUND_OFF,
                    "{chain:?} {q0:?} {v0:?}: loss {loss:e}, modal prediction {expected:e}"
                );
                let half = rk4_energy_loss(&chain, q0, v0, h / 2.0, 2 * steps);
                if half >= ORDER_MEASURABLE {
                    ordered.set(ordered.get() + 1);
                    let order = (loss / half).log2();
                    prop_assert!(
                        ORDER_RANGE.contains(&order),
                        "{chain:?} {q0:?} {v0:?}: measured order {order} (losses {loss:e}, {half:e})"
                    );
                }
                Ok(())
            },
        )
        .unwrap();
    eprintln!(
        "RK4 energy order measured in {} of {} cases",
        ordered.get(),
        cases.get()
    );
    assert!(
        ordered.get() * 5 >= cases.get() * 4,
        "order measurable in only {} of {} cases",
        ordered.get(),
        cases.get()
    );
}

/// Determinism across thread counts: a small speed sweep of the seed-000 model (6 values of
/// s from 0.3 to 2.5, fresh starts in parallel, and both continuation branches run side by
/// side with `rayon::join`) computed in rayon pools of 1, 2 and 3 threads. Oracle: the
/// 1-thread run; tolerance: none — every point bit-identical (all fields but the wall time,
/// compared through their JSON text, in which a float is written with its shortest exact
/// representation, and through `same_result`).
#[test]
fn sweeps_are_bit_identical_across_thread_counts() {
    use gearwhirl::analysis::bifurcation::{
        linspace, run_sweep, BifurcationDiagram, Continuation, SweepOptions,
    };
    use gearwhirl::analysis::response::ResponseSettings;
    use gearwhirl::model::water_gear_rotor::{Options, WaterGearRotor, STATES};
    let build = |s: f64| -> Result<(WaterGearRotor, [f64; STATES]), String> {
        let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), s)
            .map_err(|e| e.to_string())?;
        let x0 = m.default_initial_state();
        Ok((m, x0))
    };
    let settings = ResponseSettings {
        transient_revolutions: 10,
        recorded_revolutions: 4,
        ..Default::default()
    };
    let values = linspace(0.3, 2.5, 6);
    let sweep = |threads: usize, continuation: Continuation| -> BifurcationDiagram {
        let opts = SweepOptions {
            continuation,
            store: None,
            progress: &|_| {},
            reliability_tolerance: 1e-6,
            parallel: true,
            fingerprint: 1,
            mle: None,
        };
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                run_sweep::<_, _, STATES, { 2 * STATES }>("s", &values, build, &settings, &opts)
            })
    };
    let text = |d: &BifurcationDiagram| -> Vec<String> {
        d.points
            .iter()
            .map(|p| {
                let mut p = p.clone();
                p.wall_seconds = 0.0;
                serde_json::to_string(&p).unwrap()
            })
            .collect()
    };
    for continuation in [Continuation::None, Continuation::Both] {
        let one = sweep(1, continuation);
        assert_eq!(one.failures(), 0, "{continuation:?}");
        for threads in [2, 3] {
            let many = sweep(threads, continuation);
            assert_eq!(one.points.len(), many.points.len());
            for (a, b) in one.points.iter().zip(&many.points) {
                assert!(
                    a.same_result(b),
                    "{continuation:?}, {threads} threads: point {} differs",
                    a.index
                );
            }
            assert_eq!(
                text(&one),
                text(&many),
                "{continuation:?}, {threads} threads"
            );
        }
    }
}
