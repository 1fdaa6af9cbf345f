#![allow(unsafe_code)] // a counting global allocator needs `unsafe impl GlobalAlloc`.
//! The hot loop allocates nothing per step: a counting global allocator shows that the number
//! of allocations of a run does not grow with the number of steps.

use gearwhirl::analysis::response::{run_response, ResponseSettings};
use gearwhirl::integrate::rk4::Rk4Mode;
use gearwhirl::model::water_gear_rotor::{Options, Parameters, WaterGearRotor};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator, only counting calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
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
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let r = run_response(&m, m.default_initial_state(), &st);
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    assert!(r.report.status.is_ok());
    after - before
}

/// Oracle: a run of 10 and one of 200 transient revolutions (6 000 vs 120 000 steps) make
/// exactly the same number of allocations (the input table and the reserved section), in both
/// RK4 modes. Tolerance: equality.
#[test]
fn integration_allocates_nothing_per_step() {
    // The test harness may run other tests' threads; this binary holds only this test.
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
