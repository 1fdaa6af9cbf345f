//! Benchmarks of the seed-000 workloads (see `shared/bench/README.md`, W1).
//!
//! - `w1_point_plain`: one parameter point of the default workload — Level-0 forces, plain
//!   fixed RK4 at Δτ = π/300 without sub-steps, 900 revolutions, stroboscopic recording. The
//!   yardstick is the C program `shared/bench/seed000_c/seed000.c` (`scripts/bench-w1.sh`
//!   runs both and prints the ratio).
//! - `w1_point_substep`: the same point with the default sub-stepped RK4 (tolerance 1e-6).
//! - `w1_point_plain_{level1,finite}`: the same plain point with the Level-1 film (spec §11
//!   rough film, local Ng–Pan turbulence, asperity contact) and with the tabulated
//!   finite-length film (the table is built once, outside the timing): the cost ratio to
//!   `w1_point_plain` is the issue-8 "Level-1 point ≤ 10× Level-0 point" figure.
//! - `sweep_8_points_{1,2}_threads`: a fresh-start sweep of 8 points (200 revolutions each),
//!   on one and on two threads, for the parallel scaling.
//!
//! Run: `cargo bench -p gearwhirl --bench seed000`.

#![allow(missing_docs)] // criterion_group! generates an undocumented public function.

use criterion::{criterion_group, criterion_main, Criterion};
use gearwhirl::analysis::bifurcation::{linspace, run_sweep, Continuation, SweepOptions};
use gearwhirl::analysis::response::{run_response, ResponseSettings};
use gearwhirl::integrate::rk4::Rk4Mode;
use gearwhirl::model::bearing::FilmLaw;
use gearwhirl::model::water_gear_rotor::{Options, Parameters, WaterGearRotor, STATES};
use std::hint::black_box;

fn w1_settings(mode: Rk4Mode) -> ResponseSettings {
    ResponseSettings {
        mode,
        transient_revolutions: 800,
        recorded_revolutions: 100,
        ..Default::default()
    }
}

fn point(c: &mut Criterion) {
    let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), 1.0).unwrap();
    let mut g = c.benchmark_group("seed000");
    g.sample_size(20);
    let plain = w1_settings(Rk4Mode::Plain { probe_interval: 0 });
    g.bench_function("w1_point_plain", |b| {
        b.iter(|| {
            let r = run_response(&m, m.default_initial_state(), &plain);
            black_box(r.section.points.last().copied())
        })
    });
    let sub = w1_settings(Rk4Mode::default());
    g.sample_size(10);
    g.bench_function("w1_point_substep", |b| {
        b.iter(|| {
            let r = run_response(&m, m.default_initial_state(), &sub);
            black_box(r.section.points.last().copied())
        })
    });
    for (name, law) in [
        ("w1_point_plain_level1", FilmLaw::Level1),
        ("w1_point_plain_finite", FilmLaw::Finite),
    ] {
        let o = Options {
            film_law: law,
            ..Options::default()
        };
        let m = WaterGearRotor::new(&Parameters::default(), &o, 1.0).unwrap();
        g.sample_size(10);
        g.bench_function(name, |b| {
            b.iter(|| {
                let r = run_response(&m, m.default_initial_state(), &plain);
                black_box(r.section.points.last().copied())
            })
        });
    }
    g.finish();
}

fn build(s: f64) -> Result<(WaterGearRotor, [f64; STATES]), String> {
    let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), s)
        .map_err(|e| e.to_string())?;
    let x0 = m.default_initial_state();
    Ok((m, x0))
}

fn sweep(c: &mut Criterion) {
    let values = linspace(0.5, 4.0, 8);
    let settings = ResponseSettings {
        mode: Rk4Mode::Plain { probe_interval: 0 },
        transient_revolutions: 150,
        recorded_revolutions: 50,
        ..Default::default()
    };
    let mut g = c.benchmark_group("seed000");
    g.sample_size(10);
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        g.bench_function(format!("sweep_8_points_{threads}_threads"), |b| {
            b.iter(|| {
                pool.install(|| {
                    let opts = SweepOptions {
                        continuation: Continuation::None,
                        store: None,
                        progress: &|_| {},
                        reliability_tolerance: 1e-6,
                        parallel: true,
                        fingerprint: 0,
                        mle: None,
                    };
                    black_box(
                        run_sweep::<_, _, STATES, { 2 * STATES }>(
                            "s", &values, build, &settings, &opts,
                        )
                        .points
                        .len(),
                    )
                })
            })
        });
    }
    g.finish();
}

criterion_group!(benches, point, sweep);
criterion_main!(benches);
