#![allow(unsafe_code)] // a counting global allocator needs `unsafe impl GlobalAlloc`.
//! The tangent-dynamics kernels (QR spectrum, tangent-vector MLE) allocate nothing per step:
//! with the same number of convergence records, a run 10× longer makes exactly as many
//! allocations.

use gearwhirl::analysis::lyapunov::{
    mle_flow, mle_map, spectrum_flow, spectrum_map, JacobianSource, QrSettings, TimeBase,
};
use gearwhirl::reference::{Henon, Lorenz};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Allocations made by *this* thread. The test harness (output capture, the main thread)
    /// allocates concurrently on other threads; the process-wide counter this test used before
    /// saw those and failed under load (23 against 19 allocations, 2026-12-16). `const`
    /// initialisation and a `Cell<usize>` mean the thread-local itself never allocates.
    static THREAD_ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count_one() {
    // `try_with` fails only while the thread is being torn down; those calls are not ours.
    let _ = THREAD_ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

fn thread_allocations() -> usize {
    THREAD_ALLOCATIONS.with(|c| c.get())
}

// SAFETY: forwards to the system allocator, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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
