//! W1 workload (used by `scripts/bench-w1.sh`): one seed-000 point, plain RK4 at Δτ = π/300,
//! 900 revolutions; prints x_b at revolutions 801..900 like the C yardstick.
use gearwhirl::integrate::observers::Stroboscopic;
use gearwhirl::integrate::rk4::{integrate_grid, Rk4Config, Rk4Mode};
use gearwhirl::model::water_gear_rotor::{Options, Parameters, WaterGearRotor};
use std::f64::consts::PI;
fn main() {
    let s: f64 = std::env::args()
        .nth(1)
        .map(|a| a.parse().unwrap())
        .unwrap_or(1.0);
    let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), s).unwrap();
    let cfg = Rk4Config {
        step: PI / 300.0,
        mode: Rk4Mode::Plain { probe_interval: 0 },
    };
    let mut strobe = Stroboscopic::<18>::with_capacity(600, 801 * 600, 100);
    let t = std::time::Instant::now();
    let r = integrate_grid(
        &m,
        0.0,
        m.default_initial_state(),
        900 * 600,
        &cfg,
        &mut strobe,
    );
    eprintln!(
        "{:?} {:.3}s tab={}",
        r.status,
        t.elapsed().as_secs_f64(),
        r.tabulated_inputs
    );
    for (k, p) in strobe.points.iter().enumerate() {
        println!("{} {:.17e}", 801 + k, p[0]);
    }
}
