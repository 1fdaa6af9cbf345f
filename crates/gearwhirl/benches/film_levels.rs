//! Benchmarks of one film-force evaluation at each fidelity level (spec seed000 §5.9), per
//! evaluation, at a dynamic state (ε ≈ 0.72, x′, y′ ≈ 0.1):
//!
//! - `level0_capone`: the Capone closed form (Level 0 without the constant turbulence factor).
//! - `level1_midpoint_144`: the Level-1 reference, midpoint rule on 144 points, rough film
//!   with contact and Ng–Pan turbulence (exact factor functions at every point).
//! - `level1_fast_smooth_laminar`, `level1_fast_smooth_turbulent`, `level1_fast_rough`,
//!   `level1_fast_rough_contact_turbulent`: the fast Level 1 (arc-wise Gauss–Legendre in the
//!   Sommerfeld variable, tabulated factors).
//! - `level2_winkler_144`, `level2_dense_144`: Level 2 on 144 points, rough film with contact
//!   and turbulence, with a Winkler compliance and with a dense circulant row.
//!
//! Run: `cargo bench -p gearwhirl --bench film_levels` (`-- --quick` on a loaded machine).

#![allow(missing_docs)] // criterion_group! generates an undocumented public function.

use criterion::{criterion_group, criterion_main, Criterion};
use gearwhirl::model::bearing::average::{
    AverageShortFilm, BushCompliance, CouplingSettings, DeformableShortFilm, FastAverageShortFilm,
    MixedFilm,
};
use gearwhirl::model::bearing::mixed::{AsperityContact, ContactFactor, Roughness};
use gearwhirl::model::bearing::short::capone_force;
use gearwhirl::model::bearing::turbulence::{Turbulence, TurbulenceModel};
use std::hint::black_box;

const STATE: [f64; 4] = [0.55, -0.47, 0.08, 0.11];

fn rough(contact: bool) -> MixedFilm {
    let c = 1e-4;
    let r = Roughness::new(0.0, 0.03 * c, 1.0, 1.0).unwrap();
    let a = contact.then(|| AsperityContact::new(0.055, 0.001, 15e6).unwrap());
    MixedFilm::new(r, c, 0.05, 1e-3, 100.0, ContactFactor::WuZheng, a).unwrap()
}

fn benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("film_levels");
    let [x, y, xd, yd] = STATE;
    let lam = Turbulence::new(TurbulenceModel::Laminar);
    let ng = Turbulence::new(TurbulenceModel::NgPan);
    group.bench_function("level0_capone", |b| {
        b.iter(|| capone_force(black_box(x), black_box(y), black_box(xd), black_box(yd)))
    });
    let mid = AverageShortFilm::new(144, ng, 3000.0, Some(rough(true))).unwrap();
    group.bench_function("level1_midpoint_144", |b| {
        b.iter(|| mid.force_unit_spin(black_box(x), black_box(y), black_box(xd), black_box(yd)))
    });
    for (name, t, re, m) in [
        ("level1_fast_smooth_laminar", lam, 0.0, None),
        ("level1_fast_smooth_turbulent", ng, 3000.0, None),
        ("level1_fast_rough", lam, 0.0, Some(rough(false))),
        (
            "level1_fast_rough_contact_turbulent",
            ng,
            3000.0,
            Some(rough(true)),
        ),
    ] {
        let f = FastAverageShortFilm::new(t, re, m).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| f.force_unit_spin(black_box(x), black_box(y), black_box(xd), black_box(yd)))
        });
    }
    let mut row = vec![0.0; 144];
    for (j, r) in row.iter_mut().enumerate() {
        // A smooth, decaying influence row (neighbours share the load), symmetric in j.
        let d = j.min(144 - j) as f64;
        *r = 2e-11 * (-d / 3.0).exp();
    }
    for (name, c) in [
        ("level2_winkler_144", BushCompliance::Winkler(5e-11)),
        ("level2_dense_144", BushCompliance::Circulant(row)),
    ] {
        let f = DeformableShortFilm::new(
            144,
            ng,
            3000.0,
            Some(rough(true)),
            c,
            1e-4,
            0.05,
            1e-3,
            100.0,
            CouplingSettings::default(),
        )
        .unwrap();
        let st = f.evaluate(x, y, xd, yd).status;
        eprintln!("{name}: {st:?}");
        group.bench_function(name, |b| {
            b.iter(|| f.force_unit_spin(black_box(x), black_box(y), black_box(xd), black_box(yd)))
        });
    }
    group.finish();
}

criterion_group!(film_levels, benches);
criterion_main!(film_levels);
