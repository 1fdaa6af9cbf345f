#![allow(unsafe_code)] // the shared counting global allocator needs `unsafe impl GlobalAlloc`.
//! The Newmark step loop allocates nothing: a counting global allocator (thread-local
//! counter, the pattern of `tests/allocation.rs`) shows that the number of allocations of a
//! run does not grow with the number of steps, for both schemes, with switch location, on the
//! 1-DOF Kahraman–Singh oscillator and on a 6-DOF chain with a dead zone (D ≥ 5 takes
//! nalgebra's LU path of `try_inverse`, D ≤ 4 its closed forms).

use gearwhirl::integrate::newmark::{newmark_run, NewmarkConfig, NewmarkScheme};
use gearwhirl::reference::kahraman_singh::{KahramanSingh, KahramanSinghParameters};
use gearwhirl::second_order::{Matrix, SecondOrderSystem};
#[path = "support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::thread_allocations;

/// Six unit masses in a chain, grounded at the left, unit springs and dampers 0.02; the
/// spring between masses 3 and 4 has a dead zone of half-width 0.1; mass 6 is forced by
/// 0.05 + 0.2 cos(0.8 t).
struct Chain;

impl SecondOrderSystem<6> for Chain {
    type Inputs = f64;
    fn inputs(&self, t: f64) -> f64 {
        (0.8 * t).cos()
    }
    fn mass(&self) -> Matrix<6> {
        let mut m = [[0.0; 6]; 6];
        for (i, row) in m.iter_mut().enumerate() {
            row[i] = 1.0;
        }
        m
    }
    fn force_with(&self, _t: f64, u: &f64, q: &[f64; 6], v: &[f64; 6], f: &mut [f64; 6]) {
        *f = [0.0; 6];
        f[0] -= q[0] + 0.02 * v[0];
        for i in 0..5 {
            let d = q[i + 1] - q[i];
            let s = if i == 2 {
                if d > 0.1 {
                    d - 0.1
                } else if d < -0.1 {
                    d + 0.1
                } else {
                    0.0
                }
            } else {
                d
            };
            let force = s + 0.02 * (v[i + 1] - v[i]);
            f[i] += force;
            f[i + 1] -= force;
        }
        f[5] += 0.05 + 0.2 * u;
    }
    fn switch_signature(&self, _t: f64, q: &[f64; 6]) -> u64 {
        let d = q[3] - q[2];
        u64::from(d > 0.1) | (u64::from(d < -0.1) << 1)
    }
}

fn allocations_of<S: SecondOrderSystem<D>, const D: usize>(
    system: &S,
    q0: [f64; D],
    step: f64,
    scheme: NewmarkScheme,
    steps: u64,
) -> (usize, u64) {
    let mut cfg = NewmarkConfig::average_acceleration(step, [1e-10; D]);
    cfg.scheme = scheme;
    let before = thread_allocations();
    let r = newmark_run(system, 0.0, q0, [0.0; D], &cfg, steps, &mut ()).unwrap();
    let after = thread_allocations();
    assert!(r.status.is_ok(), "{:?}", r.status);
    assert_eq!(r.steps, steps);
    (after - before, r.switches_located)
}

/// Oracle: 1 000 and 20 000 steps make the same number of allocations (zero here: the
/// configuration, mass and state are all on the stack), for both schemes, while switches are
/// located (the long runs locate many). Tolerance: equality.
#[test]
fn newmark_allocates_nothing_per_step() {
    let ks = KahramanSingh::new(KahramanSinghParameters {
        damping_ratio: 0.05,
        mean_force: 0.1,
        alternating_force: 0.2,
        forcing_frequency: 0.9,
    })
    .unwrap();
    let ks_step = ks.period() / 100.0;
    for scheme in [NewmarkScheme::FullNewton, NewmarkScheme::FixedPoint] {
        let (short, _) = allocations_of(&ks, [1.1], ks_step, scheme, 1_000);
        let (long, switches) = allocations_of(&ks, [1.1], ks_step, scheme, 20_000);
        assert_eq!(
            short, long,
            "{scheme:?}: allocations grow with the run length"
        );
        assert!(
            switches > 10,
            "{scheme:?}: the run must exercise switch location"
        );
        assert_eq!(long, 0, "{scheme:?}");
        let (short, _) = allocations_of(&Chain, [0.0; 6], 0.05, scheme, 1_000);
        let (long, switches) = allocations_of(&Chain, [0.0; 6], 0.05, scheme, 20_000);
        assert_eq!(
            short, long,
            "{scheme:?}: chain allocations grow with the run length"
        );
        assert!(switches > 10, "{scheme:?}: chain switches {switches}");
    }
}
