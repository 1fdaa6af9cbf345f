#![allow(unsafe_code)] // the shared counting global allocator needs `unsafe impl GlobalAlloc`.
//! The hot loop allocates nothing per step: a counting global allocator shows that the number
//! of allocations of a run does not grow with the number of steps.

use gearwhirl::analysis::response::{run_response, ResponseSettings};
use gearwhirl::integrate::rk4::Rk4Mode;
use gearwhirl::model::water_gear_rotor::{Options, Parameters, WaterGearRotor};
#[path = "support/counting_allocator.rs"]
mod counting_allocator;
use counting_allocator::thread_allocations;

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
