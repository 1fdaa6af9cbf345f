//! Scratch: compare plain vs sub-stepped at a speed ratio.
use gearwhirl::analysis::response::{run_response, ResponseSettings};
use gearwhirl::integrate::rk4::Rk4Mode;
use gearwhirl::model::water_gear_rotor::{Options, Parameters, WaterGearRotor};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let s: f64 = a[1].parse().unwrap();
    let tol: f64 = a.get(2).map(|v| v.parse().unwrap()).unwrap_or(0.0);
    let revs: u32 = a.get(3).map(|v| v.parse().unwrap()).unwrap_or(800);
    let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), s).unwrap();
    let mode = if tol > 0.0 {
        Rk4Mode::SubStepped {
            tolerance: tol,
            max_substeps: 4096,
        }
    } else {
        Rk4Mode::Plain { probe_interval: 16 }
    };
    let st = ResponseSettings {
        mode,
        transient_revolutions: revs,
        recorded_revolutions: 10,
        ..Default::default()
    };
    let r = run_response(&m, m.default_initial_state(), &st);
    println!(
        "s={s} tol={tol} status={} t={:.2}s maxerr={:.3e} maxsub={} ratio={:.3} evals={}",
        r.report.status,
        r.wall_seconds,
        r.report.max_error_estimate,
        r.report.max_substeps,
        r.report.max_stability_ratio,
        r.report.rhs_evaluations
    );
    for p in r.section.points.iter().take(4) {
        println!(
            "  x_b={:.8} x_j={:.8} y_j={:.8} x_g={:.8} x_r={:.8}",
            p[0], p[2], p[3], p[6], p[4]
        );
    }
}
