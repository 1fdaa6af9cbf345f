//! Benchmarks of the finite-length Reynolds solver (`model::bearing::finite`), L/D = 1,
//! R = 25 mm, C = 25 µm, μ = 0.02 Pa·s, ω = 300 rad/s.
//!
//! - `static_180x40_swift_stieber_cold`: one Swift–Stieber solve at ε = 0.6 on 180 × 40
//!   (40 intervals over the half length, i.e. 180 × 80 over the full length), started cold
//!   (from the clipped half-Sommerfeld field; the workspace is invalidated each time).
//! - `static_180x20_swift_stieber_cold`: the same on 180 × 20 (180 × 40 over the full
//!   length, the brief's grid).
//! - `static_180x40_raimondi_boyd_cold`, `static_180x40_half_sommerfeld` (direct solver),
//!   `static_180x40_jfo_cold` (mass-conserving, lexicographic Gauss–Seidel).
//! - `equilibrium_180x40_swift_stieber`: load-driven Newton for W = 20 kN (ε ≈ 0.6) from
//!   the Ocvirk estimate, cold workspace.
//! - `coefficients_180x40_swift_stieber`: the eight coefficients (nine solves) at ε = 0.6,
//!   cold workspace.
//! - `design_table_6x4_raimondi_boyd`: 6 eccentricities × 4 L/D (¼, ½, 1, 2) on 180 × 40,
//!   each L/D swept in ε with warm starts.
//!
//! - `static_180x40_rough_swift_stieber_cold`: the same bearing and state with a rough film
//!   (σ = 2.5 µm on the bush, σ/C = 0.1, γ = 1, Wu–Zheng), local Ng–Pan turbulence
//!   (ρ = 998 kg/m³) and Greenwood–Tripp contact (E′ = 0.5 GPa): per-column coefficients.
//! - `static_180x40_rough_deformed_swift_stieber_cold`: the same with a deformation field
//!   (per-node coefficients).
//!
//! Run: `cargo bench -p gearwhirl --bench reynolds`.

#![allow(missing_docs)] // criterion_group! generates an undocumented public function.

use criterion::{criterion_group, criterion_main, Criterion};
use gearwhirl::model::bearing::finite::{
    design_point, dynamic_coefficients, solve_equilibrium, Cavitation, EquilibriumSettings,
    FilmModel, GridSpec, JournalBearing, JournalState, PerturbationSteps, ReynoldsWorkspace,
    SolverSettings,
};
use gearwhirl::model::bearing::mixed::{AsperityContact, ContactFactor, Roughness};
use gearwhirl::model::bearing::turbulence::{Turbulence, TurbulenceModel};
use std::hint::black_box;

const OMEGA: f64 = 300.0;

fn bearing() -> JournalBearing {
    JournalBearing::plain(0.025, 0.05, 25e-6, 0.02)
}

fn workspace(n: usize, m: usize) -> ReynoldsWorkspace {
    ReynoldsWorkspace::new(GridSpec::new(n, m), SolverSettings::default()).unwrap()
}

fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("reynolds");
    group.sample_size(20);
    let b = bearing();
    let st = JournalState::from_polar(0.6, -1.2, OMEGA);
    for (name, n, m, cav) in [
        (
            "static_180x40_swift_stieber_cold",
            180,
            40,
            Cavitation::SwiftStieber,
        ),
        (
            "static_180x20_swift_stieber_cold",
            180,
            20,
            Cavitation::SwiftStieber,
        ),
        (
            "static_180x40_raimondi_boyd_cold",
            180,
            40,
            Cavitation::RaimondiBoyd,
        ),
        (
            "static_180x40_half_sommerfeld",
            180,
            40,
            Cavitation::HalfSommerfeld,
        ),
        ("static_180x40_jfo_cold", 180, 40, Cavitation::Jfo),
    ] {
        let mut ws = workspace(n, m);
        group.bench_function(name, |bn| {
            bn.iter(|| {
                ws.invalidate();
                black_box(ws.solve(&b, black_box(&st), cav).unwrap())
            })
        });
    }
    let rough = FilmModel {
        roughness: Some(Roughness::new(0.0, 2.5e-6, 1.0, 1.0).unwrap()),
        contact_factor: ContactFactor::WuZheng,
        turbulence: Some(Turbulence::new(TurbulenceModel::NgPan)),
        density_kg_per_m3: 998.0,
        asperity: Some(AsperityContact::new(0.05, 0.001, 5e8).unwrap()),
    };
    let delta: Vec<f64> = (0..180 * 40)
        .map(|k| 1e-6 * ((k / 40) as f64 * 0.1).sin())
        .collect();
    for (name, deformed) in [
        ("static_180x40_rough_swift_stieber_cold", false),
        ("static_180x40_rough_deformed_swift_stieber_cold", true),
    ] {
        let mut ws = workspace(180, 40);
        ws.set_film(rough).unwrap();
        if deformed {
            ws.set_deformation(&delta).unwrap();
        }
        group.bench_function(name, |bn| {
            bn.iter(|| {
                ws.invalidate();
                black_box(
                    ws.solve(&b, black_box(&st), Cavitation::SwiftStieber)
                        .unwrap(),
                )
            })
        });
    }
    let mut ws = workspace(180, 40);
    group.bench_function("equilibrium_180x40_swift_stieber", |bn| {
        bn.iter(|| {
            ws.invalidate();
            black_box(
                solve_equilibrium(
                    &mut ws,
                    &b,
                    [0.0, -20_000.0],
                    OMEGA,
                    Cavitation::SwiftStieber,
                    &EquilibriumSettings::default(),
                )
                .unwrap(),
            )
        })
    });
    group.bench_function("coefficients_180x40_swift_stieber", |bn| {
        bn.iter(|| {
            ws.invalidate();
            black_box(
                dynamic_coefficients(
                    &mut ws,
                    &b,
                    &st,
                    Cavitation::SwiftStieber,
                    PerturbationSteps::default(),
                )
                .unwrap(),
            )
        })
    });
    group.sample_size(10);
    group.bench_function("design_table_6x4_raimondi_boyd", |bn| {
        bn.iter(|| {
            let mut acc = 0.0;
            for ld in [0.25, 0.5, 1.0, 2.0] {
                ws.invalidate();
                for eps in [0.1, 0.2, 0.4, 0.6, 0.8, 0.9] {
                    acc += design_point(&mut ws, ld, eps, Cavitation::RaimondiBoyd)
                        .unwrap()
                        .sommerfeld;
                }
            }
            black_box(acc)
        })
    });
    group.finish();
}

criterion_group!(reynolds, benches);
criterion_main!(reynolds);
