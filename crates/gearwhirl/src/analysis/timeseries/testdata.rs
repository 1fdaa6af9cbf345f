//! Test series for the time-series estimators (test builds only).

use crate::reference::testing::SplitMix64;
use crate::reference::{Henon, Lorenz};
use crate::system::{DiscreteMap, DynamicalSystem};

/// Samples discarded before the Lorenz series starts (as `lorenz_data.py`).
pub(crate) const LORENZ_TRANSIENT: u64 = 1000;
/// The Lorenz sample interval (RK4 step) of `lorenz_data.py`.
pub(crate) const LORENZ_DT: f64 = 0.01;

/// The first `n` values of the Lorenz x series of `/work/shared/bench/lorenz_data.py`:
/// σ = 10, ρ = 28, β = 8/3, classical RK4 with the fixed step dt = 0.01 from (1, 1, 1),
/// samples 1000 … 1000 + n − 1, with the stages evaluated in the script's order so the
/// series is the same bit for bit (checked in `lorenz_series_matches_the_python_script`).
/// The library's `integrate_grid` is not used: it steps by `t_{n+1} − t_n` on an exact
/// clock, which differs from 0.01 by rounding and changes the last bits.
pub(crate) fn lorenz_x(n: usize) -> Vec<f64> {
    let sys = Lorenz::default();
    let f = |s: [f64; 3]| {
        let mut d = [0.0; 3];
        sys.rhs(0.0, &s, &mut d);
        d
    };
    let h = LORENZ_DT;
    let mut s = [1.0, 1.0, 1.0];
    let mut out = Vec::with_capacity(n);
    for k in 0..LORENZ_TRANSIENT as usize + n {
        if k >= LORENZ_TRANSIENT as usize {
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

/// `n` values of the Hénon (a = 1.4, b = 0.3) x series from (0.1, 0.1) after 1000
/// discarded iterations.
pub(crate) fn henon_x(n: usize) -> Vec<f64> {
    let map = Henon::default();
    let mut x = [0.1, 0.1];
    let mut out = Vec::with_capacity(n);
    for k in 0..1000 + n {
        let mut next = [0.0; 2];
        map.iterate(&x, &mut next);
        x = next;
        if k >= 1000 {
            out.push(x[0]);
        }
    }
    out
}

/// `n` samples of `sin(2π i / period)`.
pub(crate) fn sine(n: usize, period: f64) -> Vec<f64> {
    (0..n)
        .map(|i| (std::f64::consts::TAU * i as f64 / period).sin())
        .collect()
}

/// `n` independent uniform samples in `[−1, 1)` from SplitMix64 seeded with `seed`.
pub(crate) fn white_noise(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = SplitMix64(seed);
    (0..n).map(|_| rng.uniform(-1.0, 1.0)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Oracle: `python3 /work/shared/bench/lorenz_data.py` prints x[0] = -4.902819483748822
    /// and x[59999] = 0.3952090221405232 (repr, exact round trip) and
    /// sum = -3073.7990945484016 (Python's left-to-right float sum). Exact equality: the
    /// correlation-sum counts are compared with the C program's on this series.
    #[test]
    fn lorenz_series_matches_the_python_script() {
        let x = lorenz_x(60_000);
        assert_eq!(x.len(), 60_000);
        assert_eq!(x[0], -4.902819483748822);
        assert_eq!(x[59_999], 0.3952090221405232);
        let mut sum = 0.0;
        for v in &x {
            sum += v;
        }
        assert_eq!(sum, -3073.7990945484016);
    }
}
