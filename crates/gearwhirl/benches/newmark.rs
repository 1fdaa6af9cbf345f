//! Benchmarks of the Newmark integrator (`integrate::newmark`), average acceleration, full
//! Newton, 10 000 steps per iteration; criterion's throughput (`Elements(10 000)`) reports the
//! cost per step.
//!
//! - `kahraman_singh_10k_located` / `_unlocated`: the dead-zone gear oscillator
//!   (ζ = 0.05, F_m = 0.1, F_a = 0.2, Ω = 0.9, 100 steps per period, from x = 1.1), which
//!   separates and impacts twice a period; with and without switch location by bisection
//!   (the difference is the cost of about 30 trial solves per switch).
//! - `chain6_10k_full_newton`: six unit masses in a grounded chain with a dead zone of
//!   half-width 0.1 in the middle spring, forced at the free end (6 × 6 effective stiffness
//!   re-inverted at every iteration), with switch location.
//!
//! Run: `cargo bench -p gearwhirl --bench newmark`.

#![allow(missing_docs)] // criterion_group! generates an undocumented public function.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use gearwhirl::integrate::newmark::{newmark_run, NewmarkConfig};
use gearwhirl::reference::kahraman_singh::{KahramanSingh, KahramanSinghParameters};
use gearwhirl::second_order::{Matrix, SecondOrderSystem};
use std::hint::black_box;

const STEPS: u64 = 10_000;

/// The 6-DOF chain with a dead zone (same as `tests/newmark_alloc.rs`).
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
    fn tangent_with(
        &self,
        t: f64,
        u: &f64,
        q: &[f64; 6],
        v: &[f64; 6],
        f: &mut [f64; 6],
        k: &mut Matrix<6>,
        c: &mut Matrix<6>,
    ) {
        self.force_with(t, u, q, v, f);
        *k = [[0.0; 6]; 6];
        *c = [[0.0; 6]; 6];
        k[0][0] = 1.0;
        c[0][0] = 0.02;
        for i in 0..5 {
            let ks = if i == 2 {
                f64::from(u8::from((q[3] - q[2]).abs() > 0.1))
            } else {
                1.0
            };
            k[i][i] += ks;
            k[i + 1][i + 1] += ks;
            k[i][i + 1] -= ks;
            k[i + 1][i] -= ks;
            c[i][i] += 0.02;
            c[i + 1][i + 1] += 0.02;
            c[i][i + 1] -= 0.02;
            c[i + 1][i] -= 0.02;
        }
    }
    fn switch_signature(&self, _t: f64, q: &[f64; 6]) -> u64 {
        let d = q[3] - q[2];
        u64::from(d > 0.1) | (u64::from(d < -0.1) << 1)
    }
}

fn bench_newmark(c: &mut Criterion) {
    let ks = KahramanSingh::new(KahramanSinghParameters {
        damping_ratio: 0.05,
        mean_force: 0.1,
        alternating_force: 0.2,
        forcing_frequency: 0.9,
    })
    .unwrap();
    let mut group = c.benchmark_group("newmark");
    group.throughput(Throughput::Elements(STEPS));
    for (name, locate) in [
        ("kahraman_singh_10k_located", true),
        ("kahraman_singh_10k_unlocated", false),
    ] {
        let mut cfg = NewmarkConfig::average_acceleration(ks.period() / 100.0, [1e-10]);
        cfg.locate_switches = locate;
        group.bench_function(name, |b| {
            b.iter(|| {
                let r = newmark_run(&ks, 0.0, [1.1], [0.0], &cfg, STEPS, &mut ()).unwrap();
                assert!(r.status.is_ok());
                black_box(r.q)
            })
        });
    }
    let cfg = NewmarkConfig::average_acceleration(0.05, [1e-10; 6]);
    group.bench_function("chain6_10k_full_newton", |b| {
        b.iter(|| {
            let r = newmark_run(&Chain, 0.0, [0.0; 6], [0.0; 6], &cfg, STEPS, &mut ()).unwrap();
            assert!(r.status.is_ok());
            black_box(r.q)
        })
    });
    group.finish();
}

criterion_group!(benches, bench_newmark);
criterion_main!(benches);
