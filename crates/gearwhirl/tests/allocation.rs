#![allow(unsafe_code)] // a counting global allocator needs `unsafe impl GlobalAlloc`.
//! The hot loop allocates nothing per step: a counting global allocator shows that the number
//! of allocations of a run does not grow with the number of steps.

use gearwhirl::analysis::response::{run_response, ResponseSettings};
use gearwhirl::integrate::rk4::Rk4Mode;
use gearwhirl::model::water_gear_rotor::{Options, Parameters, WaterGearRotor};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Allocations made by *this* thread. The test harness (its output capture, other tests,
    /// the main thread) allocates concurrently on other threads; a process-wide counter saw
    /// those and failed 7 times in 30 under load. `const` initialisation and a `Cell<usize>`
    /// (no destructor) mean the thread-local itself never allocates, so it is safe to touch
    /// from inside the allocator.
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

fn allocations_of(transient: u32, mode: Rk4Mode) -> usize {
    let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), 1.0).unwrap();
    let st = ResponseSettings {
        mode,
        transient_revolutions: transient,
        recorded_revolutions: 5,
        ..Default::default()
    };
    let before = thread_allocations();
    let r = run_response(&m, m.default_initial_state(), &st);
    let after = thread_allocations();
    assert!(r.report.status.is_ok());
    after - before
}

/// Oracle: a run of 10 and one of 200 transient revolutions (6 000 vs 120 000 steps) make
/// exactly the same number of allocations (the input table and the reserved section), in both
/// RK4 modes. Tolerance: equality.
#[test]
fn integration_allocates_nothing_per_step() {
    // Only this thread's allocations are counted (the run is single-threaded).
    for mode in [Rk4Mode::Plain { probe_interval: 64 }, Rk4Mode::default()] {
        let short = allocations_of(10, mode);
        let long = allocations_of(200, mode);
        assert_eq!(
            short, long,
            "{mode:?}: allocations grow with the run length"
        );
        assert!(short <= 8, "{mode:?}: {short} allocations for one run");
    }
}

fn benettin_allocations(transient_revolutions: u64) -> usize {
    use gearwhirl::analysis::lyapunov::{benettin_flow, BenettinSettings};
    use gearwhirl::integrate::rk4::Rk4Config;
    use gearwhirl::model::water_gear_rotor::STATES;
    let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), 1.0).unwrap();
    let bs = BenettinSettings::revolutions(600, transient_revolutions, 5);
    let cfg = Rk4Config {
        step: std::f64::consts::TAU / 600.0,
        mode: Rk4Mode::default(),
    };
    let before = thread_allocations();
    let e =
        benettin_flow::<_, STATES, { 2 * STATES }>(&m, 0.0, m.default_initial_state(), &cfg, &bs)
            .unwrap();
    let after = thread_allocations();
    assert!(e.mle.is_finite());
    after - before
}

/// Oracle: the Benettin estimator's transient (integration and renormalisation, nothing
/// recorded) allocates nothing per step or per interval: 5 and 60 transient revolutions
/// (3 000 vs 36 000 steps of the stacked pair) make the same number of allocations.
/// Tolerance: equality.
#[test]
fn benettin_allocates_nothing_per_step() {
    let short = benettin_allocations(5);
    let long = benettin_allocations(60);
    assert_eq!(short, long, "Benettin allocations grow with the run length");
}
