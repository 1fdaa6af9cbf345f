#![allow(unsafe_code)] // the shared counting global allocator needs `unsafe impl GlobalAlloc`.
//! The fast Level-1 and the Level-2 film forces allocate nothing per evaluation: a counting
//! global allocator (thread-local counter, the pattern of `tests/allocation.rs`) sees zero
//! allocations over 2 000 evaluations of each, after construction.

use gearwhirl::model::bearing::average::{
    BushCompliance, CouplingSettings, DeformableShortFilm, FastAverageShortFilm, MixedFilm,
};
use gearwhirl::model::bearing::mixed::{AsperityContact, ContactFactor, Roughness};
use gearwhirl::model::bearing::turbulence::{Turbulence, TurbulenceModel};
#[path = "support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::thread_allocations;

fn rough() -> MixedFilm {
    let r = Roughness::new(0.0, 3e-6, 1.0, 1.0).unwrap();
    let a = AsperityContact::new(0.055, 0.001, 15e6).unwrap();
    MixedFilm::new(r, 1e-4, 0.05, 1e-3, 100.0, ContactFactor::WuZheng, Some(a)).unwrap()
}

/// Oracle: the allocation counter. Tolerance: zero allocations (equality) for the fast
/// Level 1 (smooth and rough with contact and turbulence) and Level 2 (Winkler and a dense
/// circulant row), over states sweeping ε from 0 to 0.95 with velocities.
#[test]
fn film_force_evaluations_allocate_nothing() {
    let ng = Turbulence::new(TurbulenceModel::NgPan);
    let smooth = FastAverageShortFilm::new(ng, 3000.0, None).unwrap();
    let rough_film = FastAverageShortFilm::new(ng, 3000.0, Some(rough())).unwrap();
    let mut row = vec![1e-12; 144];
    row[0] = 5e-11;
    let level2 = [
        BushCompliance::Winkler(5e-11),
        BushCompliance::Circulant(row),
    ]
    .map(|c| {
        DeformableShortFilm::new(
            144,
            ng,
            3000.0,
            Some(rough()),
            c,
            1e-4,
            0.05,
            1e-3,
            100.0,
            CouplingSettings::default(),
        )
        .unwrap()
    });
    let before = thread_allocations();
    let mut acc = 0.0;
    for i in 0..2000 {
        let e = 0.95 * (i as f64 / 1999.0);
        let a = 0.01 * i as f64;
        let (x, y, xd, yd) = (e * a.cos(), e * a.sin(), 0.1 * a.sin(), -0.05 * a.cos());
        acc += smooth.force_unit_spin(x, y, xd, yd)[0];
        acc += rough_film.force_unit_spin(x, y, xd, yd)[1];
        if i % 10 == 0 {
            for f in &level2 {
                acc += f.force_unit_spin(x, y, xd, yd)[0];
            }
        }
    }
    let after = thread_allocations();
    assert!(acc.is_finite());
    assert_eq!(after - before, 0, "allocations in force evaluations");
}
