//! Renders one example of each figure type from synthetic data.
//!
//! `cargo run -p gearwhirl-plot --example demo [-- OUT_DIR]` (default `/tmp/plot-demo`).

use std::f64::consts::PI;
use std::path::PathBuf;
use std::time::Instant;

use gearwhirl_plot::*;

/// Logistic-map attractor as a stand-in bifurcation diagram, with a crude period class.
fn bifurcation_data(n_param: usize, n_keep: usize) -> (Vec<ClassedPoint>, Vec<ClassedPoint>) {
    let mut a = Vec::new();
    let mut b = Vec::new();
    for i in 0..n_param {
        let s = 0.1 + 5.9 * i as f64 / (n_param - 1) as f64;
        let r = 2.9 + 1.1 * (s - 0.1) / 5.9;
        let mut x = 0.5;
        for _ in 0..500 {
            x = r * x * (1.0 - x);
        }
        let mut orbit = Vec::with_capacity(n_keep);
        for _ in 0..n_keep {
            x = r * x * (1.0 - x);
            orbit.push(x);
        }
        let mut distinct: Vec<f64> = Vec::new();
        for &v in &orbit {
            if !distinct.iter().any(|d| (d - v).abs() < 1e-4) {
                distinct.push(v);
                if distinct.len() > 8 {
                    break;
                }
            }
        }
        let class = match distinct.len() {
            1 => 0,
            2 => 1,
            3..=8 => 2,
            _ => 3,
        };
        for (k, &v) in orbit.iter().enumerate() {
            a.push((s, v - 0.5, class));
            let w = orbit[(k + 1) % orbit.len()];
            b.push((s, 0.8 * (w - v), class));
        }
    }
    (a, b)
}

fn orbit_case(s: f64, body: usize) -> OrbitCase {
    let ratio = 1.0 + s * 0.37; // frequency ratio of the two components
    let amp = 0.2 + 0.12 * body as f64;
    let ecc = (0.15 * body as f64, -0.3 + 0.05 * s);
    let n = 6000;
    let periods = 40.0;
    let orbit: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let t = periods * 2.0 * PI * i as f64 / n as f64;
            let x = ecc.0 + amp * t.cos() + 0.3 * amp * (ratio * t).cos();
            let y = ecc.1 + 0.8 * amp * t.sin() + 0.3 * amp * (ratio * t).sin();
            (x, y)
        })
        .collect();
    let poincare = (0..periods as usize)
        .map(|k| {
            let t = 2.0 * PI * k as f64;
            (
                ecc.0 + amp * t.cos() + 0.3 * amp * (ratio * t).cos(),
                ecc.1 + 0.8 * amp * t.sin() + 0.3 * amp * (ratio * t).sin(),
            )
        })
        .collect();
    OrbitCase { orbit, poincare }
}

fn spectrum(peaks: &[(f64, f64)], floor: f64) -> Vec<(f64, f64)> {
    (0..4000)
        .map(|i| {
            let f = i as f64 * 0.002;
            let mut a = floor * (1.0 + 0.5 * ((i * 7919 % 101) as f64 / 101.0));
            for &(f0, a0) in peaks {
                let w = 0.004;
                a += a0 * w * w / ((f - f0) * (f - f0) + w * w);
            }
            (f, a)
        })
        .collect()
}

fn main() -> Result<(), PlotError> {
    let out: PathBuf = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "/tmp/plot-demo".into())
        .into();

    let t = Instant::now();
    let (a, b) = bifurcation_data(1500, 200);
    let n = a.len() + b.len();
    let fig = bifurcation_figure_classified(
        "s = Ω / ω_n",
        &[("x_b / C", a.clone()), ("y_b / C", b.clone())],
        &["period 1", "period 2", "period 3–8", "chaotic"],
    )
    .with_title("Bifurcation diagram (synthetic)");
    let w = write_figure(
        &fig,
        &out.join("bifurcation_classified"),
        Format::BOTH,
        &Style::for_figure(&fig),
    )?;
    println!("{n} points: {:?} in {:?}", w, t.elapsed());

    let t = Instant::now();
    let plain: Vec<(f64, f64)> = a.iter().map(|&(x, y, _)| (x, y)).collect();
    let fig = bifurcation_figure("s = Ω / ω_n", &[("x_b / C", plain)]);
    let w = write_figure(
        &fig,
        &out.join("bifurcation"),
        Format::BOTH,
        &Style::for_figure(&fig),
    )?;
    println!("{:?} in {:?}", w, t.elapsed());

    let t = Instant::now();
    let s_values = [0.1, 0.5, 1.0, 1.2, 2.0, 6.0];
    let bodies = [
        OrbitBody {
            name: "bearing",
            x_label: "x_b / C",
            y_label: "y_b / C",
        },
        OrbitBody {
            name: "journal",
            x_label: "x_j / C",
            y_label: "y_j / C",
        },
        OrbitBody {
            name: "rotor",
            x_label: "x_r / C",
            y_label: "y_r / C",
        },
        OrbitBody {
            name: "gear centre",
            x_label: "x_g / C",
            y_label: "y_g / C",
        },
    ];
    let cases: Vec<Vec<OrbitCase>> = s_values
        .iter()
        .map(|&s| (0..bodies.len()).map(|j| orbit_case(s, j)).collect())
        .collect();
    let fig = orbit_poincare_figure("s", &s_values, &bodies, &cases)
        .with_title("Orbits and Poincaré points (synthetic)");
    let w = write_figure(
        &fig,
        &out.join("orbits"),
        Format::BOTH,
        &Style::for_figure(&fig),
    )?;
    println!("{:?} in {:?}", w, t.elapsed());

    let t = Instant::now();
    let fig = spectrum_figure(
        "f / f_s",
        &[
            (
                "|X_b| / C",
                spectrum(&[(1.0, 0.3), (2.0, 0.02), (3.0, 1e-3), (0.5, 0.05)], 1e-9),
            ),
            (
                "|X_g| / C",
                spectrum(&[(1.0, 0.1), (4.0, 0.03), (5.0, 0.004)], 1e-12),
            ),
        ],
    )
    .with_title("Amplitude spectra (synthetic)");
    let w = write_figure(
        &fig,
        &out.join("spectrum"),
        Format::BOTH,
        &Style::for_figure(&fig),
    )?;
    println!("{:?} in {:?}", w, t.elapsed());

    let t = Instant::now();
    let ts: Vec<f64> = (0..20000).map(|i| i as f64 * 0.001).collect();
    let sig = |f: &dyn Fn(f64) -> f64| ts.iter().map(|&t| (t, f(t))).collect::<Vec<_>>();
    let fig = time_series_figure(
        "t / T_s",
        &[
            (
                "x_b / C",
                sig(&|t| 0.3 * (2.0 * PI * t).cos() + 0.05 * (4.0 * PI * t).sin()),
            ),
            (
                "y_b / C",
                sig(&|t| 0.25 * (2.0 * PI * t).sin() * (1.0 + 0.2 * (0.6 * t).cos())),
            ),
            (
                "F_m / N",
                sig(&|t| 1.2e4 + 800.0 * (2.0 * PI * 23.0 * t).sin()),
            ),
        ],
    )
    .with_title("Time histories (synthetic)");
    let w = write_figure(
        &fig,
        &out.join("time_series"),
        Format::BOTH,
        &Style::for_figure(&fig),
    )?;
    println!("{:?} in {:?}", w, t.elapsed());
    Ok(())
}
