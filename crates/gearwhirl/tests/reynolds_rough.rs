#![allow(unsafe_code)] // the shared counting global allocator needs `unsafe impl GlobalAlloc`.
//! The rough, turbulent, deformable film of the finite Reynolds solver allocates nothing per
//! solve (the brief's rule for hot loops), like the smooth solver in `tests/reynolds.rs`.

#[path = "support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::thread_allocations;

use gearwhirl::model::bearing::finite::{
    dynamic_coefficients, solve_equilibrium, Cavitation, EquilibriumSettings, FilmModel, GridSpec,
    JournalBearing, JournalState, PerturbationSteps, ReynoldsWorkspace, SolverSettings,
};
use gearwhirl::model::bearing::mixed::{AsperityContact, ContactFactor, Roughness};
use gearwhirl::model::bearing::turbulence::{Turbulence, TurbulenceModel};

/// After the workspace, the film model and the deformation field are set, static solves with
/// a rough, turbulent film with asperity contact (three cavitation models, rigid and with a
/// deformation field), the eight coefficients and a load-driven equilibrium make zero heap
/// allocations on the calling thread (the shared per-thread counting allocator). Exact.
#[test]
fn rough_film_solves_allocate_nothing() {
    let (n, m) = (96, 16);
    let mut ws = ReynoldsWorkspace::new(GridSpec::new(n, m), SolverSettings::default()).unwrap();
    let bearing = JournalBearing::plain(0.05, 0.08, 1e-4, 1e-3);
    let film = FilmModel {
        roughness: Some(Roughness::new(0.0, 1e-5, 1.0, 1.0).unwrap()),
        contact_factor: ContactFactor::WuZheng,
        turbulence: Some(Turbulence::new(TurbulenceModel::NgPan)),
        density_kg_per_m3: 998.0,
        asperity: Some(AsperityContact::new(0.05, 0.001, 6e8).unwrap()),
    };
    ws.set_film(film).unwrap();
    let delta: Vec<f64> = (0..n * m).map(|k| 2e-6 * ((k / m) as f64).sin()).collect();
    let st = JournalState::from_polar(0.85, -1.2, 300.0);
    let cavs = [
        Cavitation::HalfSommerfeld,
        Cavitation::SwiftStieber,
        Cavitation::RaimondiBoyd,
    ];
    let before = thread_allocations();
    let mut acc = 0.0;
    for cav in cavs {
        acc += ws.solve(&bearing, &st, cav).unwrap().contact_load_n;
    }
    ws.set_deformation(&delta).unwrap();
    for cav in cavs {
        acc += ws.solve(&bearing, &st, cav).unwrap().load_n;
    }
    ws.clear_deformation();
    let co = dynamic_coefficients(
        &mut ws,
        &bearing,
        &st,
        Cavitation::SwiftStieber,
        PerturbationSteps::default(),
    )
    .unwrap();
    acc += co.stiffness_n_per_m[0][0];
    let (eq, sol) = solve_equilibrium(
        &mut ws,
        &bearing,
        [0.0, -3000.0],
        300.0,
        Cavitation::SwiftStieber,
        &EquilibriumSettings::default(),
    )
    .unwrap();
    acc += eq.eccentricity + sol.contact_load_n;
    let after = thread_allocations();
    assert!(acc.is_finite());
    assert!(sol.contact_load_n > 0.0, "contact is exercised");
    assert_eq!(after - before, 0, "allocations in the rough solver");
}
