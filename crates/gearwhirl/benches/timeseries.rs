//! Benchmarks of the time-series estimators (see `shared/bench/README.md`, W7).
//!
//! - `w7_correlation_sum_{1,2}_threads`: the Grassberger–Procaccia correlation sum of the
//!   W7 workload — the first 60 000 values of the Lorenz x series of `lorenz_data.py`
//!   (RK4 dt = 0.01 from (1, 1, 1), 1000 samples discarded), m = 4, τ = 19, Theiler window
//!   100, 32 log-spaced radii from 0.1 to 0.5 sd, Euclidean distance, all pairs i < j with
//!   j − i > w — on one and on two rayon threads. The yardstick is the C program
//!   `shared/bench/gp_c/gp.c` (`gp lorenz_x.txt 60000 100 19`), which does the same work
//!   single-threaded over all pairs; its counts are identical to ours (unit test
//!   `w7_counts_equal_the_c_program`).
//! - `w7_default_radii_{1,2}_threads`: the same with the default radii of `dimension` (32
//!   from 0.01 to 1 sd), where 9.3 % of the pairs are within the largest radius.
//! - `rosenstein_{20k,60k}`: Rosenstein's λ₁ of the first 20 000 and 60 000 values (m = 5,
//!   τ = 10, 600 steps), and `default_delay_{20k,60k}`: the default delay of a measured
//!   series (ACF by FFT, AMI evaluated up to the ACF delay): together the work of
//!   `lyapunov --data` without `--delay`, which must grow like N (log N), not N².
//!
//! Run: `cargo bench -p gearwhirl --bench timeseries`. The whole-process W7 command and the
//! C yardstick, interleaved: `scripts/bench-w7.sh`.

#![allow(missing_docs)] // criterion_group! generates an undocumented public function.

use criterion::{criterion_group, criterion_main, Criterion};
use gearwhirl::analysis::timeseries::{
    correlation_sum, default_delay, rosenstein, CorrelationSumConfig, Metric, Radii,
    RosensteinConfig, SeriesOrigin, TheilerWindow,
};
use gearwhirl::reference::Lorenz;
use gearwhirl::system::DynamicalSystem;
use std::hint::black_box;

/// The first `n` values of the Lorenz x series of `lorenz_data.py`, bit for bit: the fixed
/// step 0.01 and the stage order of the script (the library's `integrate_grid` steps by
/// differences of an exact clock, which changes the last bits).
fn lorenz_x(n: usize) -> Vec<f64> {
    let sys = Lorenz::default();
    let f = |s: [f64; 3]| {
        let mut d = [0.0; 3];
        sys.rhs(0.0, &s, &mut d);
        d
    };
    let h = 0.01;
    let mut s = [1.0, 1.0, 1.0];
    let mut out = Vec::with_capacity(n);
    for k in 0..1000 + n {
        if k >= 1000 {
            out.push(s[0]);
        }
        let a = f(s);
        let b = f([0, 1, 2].map(|i| s[i] + 0.5 * h * a[i]));
        let c = f([0, 1, 2].map(|i| s[i] + 0.5 * h * b[i]));
        let d = f([0, 1, 2].map(|i| s[i] + h * c[i]));
        s = [0, 1, 2].map(|i| s[i] + h / 6.0 * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]));
    }
    out
}

fn w7(c: &mut Criterion) {
    let x = lorenz_x(60_000);
    assert_eq!(x[0], -4.902819483748822, "not the lorenz_data.py series");
    let cfg = CorrelationSumConfig {
        dimension: 4,
        delay: 19,
        theiler: TheilerWindow::Fixed(100),
        radii: Radii::RelativeToSd {
            lo: 0.1,
            hi: 0.5,
            count: 32,
        },
        metric: Metric::Euclidean,
    };
    let mut g = c.benchmark_group("timeseries");
    g.sample_size(10);
    for (name, radii) in [
        ("w7_correlation_sum", cfg.radii.clone()),
        ("w7_default_radii", Radii::default()),
    ] {
        let cfg = CorrelationSumConfig {
            radii,
            ..cfg.clone()
        };
        for threads in [1, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            g.bench_function(format!("{name}_{threads}_threads"), |b| {
                b.iter(|| pool.install(|| black_box(correlation_sum(&x, &cfg).unwrap().counts[31])))
            });
        }
    }
    let ros = RosensteinConfig {
        sample_interval: 0.01,
        ..RosensteinConfig::new(5, 10, 600)
    };
    for n in [20_000, 60_000] {
        let x = &x[..n];
        g.bench_function(format!("rosenstein_{}k", n / 1000), |b| {
            b.iter(|| black_box(rosenstein(x, &ros).unwrap().lambda_per_time))
        });
        g.bench_function(format!("default_delay_{}k", n / 1000), |b| {
            b.iter(|| black_box(default_delay(x, SeriesOrigin::Measured).unwrap().delay))
        });
    }
    g.finish();
}

criterion_group!(benches, w7);
criterion_main!(benches);
