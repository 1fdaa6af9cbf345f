#![allow(unsafe_code)] // the shared counting global allocator needs `unsafe impl GlobalAlloc`.
//! The tangent-dynamics kernels (QR spectrum, tangent-vector MLE) allocate nothing per step:
//! with the same number of convergence records, a run 10× longer makes exactly as many
//! allocations.

use gearwhirl::analysis::lyapunov::{
    mle_flow, mle_map, spectrum_flow, spectrum_map, JacobianSource, QrSettings, TimeBase,
};
use gearwhirl::reference::{Henon, Lorenz};
#[path = "support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::thread_allocations;

/// Settings with `measured` intervals and always 10 convergence records.
fn settings(measured: u64, jacobian: JacobianSource) -> QrSettings {
    QrSettings {
        reorthonormalisation_interval: 1,
        transient_intervals: 100,
        measured_intervals: measured,
        jacobian,
        record_every: measured / 10,
        time_base: TimeBase::UnitTime,
    }
}

fn count(f: impl FnOnce()) -> usize {
    let before = thread_allocations();
    f();
    thread_allocations() - before
}

/// Oracle: 10⁴ and 10⁵ measured steps (iterations) with 10 records each make exactly the same
/// number of allocations (the result's strings and vectors), for the flow and map kernels,
/// spectrum and MLE, analytic and finite-difference Jacobians. Tolerance: equality.
#[test]
fn tangent_kernels_allocate_nothing_per_step() {
    // The test harness may run other tests' threads; this binary holds only this test.
    let x0 = [1.0, 1.0, 1.0];
    for jacobian in [JacobianSource::Analytic, JacobianSource::FiniteDifference] {
        let runs = |m: u64| {
            let s = settings(m, jacobian);
            [
                count(|| {
                    spectrum_flow(&Lorenz::default(), 0.0, x0, 0.01, &s).unwrap();
                }),
                count(|| {
                    mle_flow(&Lorenz::default(), 0.0, x0, 0.01, &s).unwrap();
                }),
                count(|| {
                    spectrum_map(&Henon::default(), [0.1, 0.1], &s).unwrap();
                }),
                count(|| {
                    mle_map(&Henon::default(), [0.1, 0.1], &s).unwrap();
                }),
            ]
        };
        let short = runs(10_000);
        let long = runs(100_000);
        assert_eq!(
            short, long,
            "{jacobian:?}: allocations grow with the run length"
        );
    }
}
