//! The automatic linear region of a divergence curve (the algorithm is documented in
//! [`super::lyapunov_data`]): a plateau of local slopes, with a fall-back to a fixed
//! fraction of the rise.

use super::lyapunov_data::LyapunovWarning;

/// Running least-squares sums of points `(x, y)`.
#[derive(Clone, Copy, Default)]
struct Sums {
    n: f64,
    x: f64,
    y: f64,
    xx: f64,
    xy: f64,
}

impl Sums {
    fn add(&mut self, x: f64, y: f64) {
        self.n += 1.0;
        self.x += x;
        self.y += y;
        self.xx += x * x;
        self.xy += x * y;
    }

    fn slope(&self) -> f64 {
        let den = self.n * self.xx - self.x * self.x;
        if den > 0.0 {
            (self.n * self.xy - self.x * self.y) / den
        } else {
            0.0
        }
    }
}

/// The automatic linear region of the module documentation.
pub(super) fn linear_region(
    y: &[f64],
    tolerance: f64,
    min_growth: f64,
    h: usize,
    warnings: &mut Vec<LyapunovWarning>,
) -> (usize, usize) {
    let last = y.len() - 1;
    let peak = (0..y.len()).fold(0, |b, k| if y[k] > y[b] { k } else { b });
    let start = (0..=peak).fold(0, |b, k| if y[k] < y[b] { k } else { b });
    let rise = y[peak] - y[start];
    if peak == last {
        warnings.push(LyapunovWarning::NotSaturated);
    }
    if rise < min_growth || peak == start {
        warnings.push(LyapunovWarning::NoExponentialGrowth { growth: rise });
        return (0, last);
    }
    // Local slopes over k − h … k + h within 0 … peak. Abscissae relative to the window
    // start keep the running sums well conditioned.
    let local: Vec<f64> = (0..=peak)
        .map(|k| {
            let (a, b) = (k.saturating_sub(h), (k + h).min(peak));
            let mut s = Sums::default();
            for j in a..=b {
                s.add((j - a) as f64, y[j]);
            }
            s.slope()
        })
        .collect();
    let min_len = (2 * h).max(2);
    let mut best: Option<(usize, f64, usize, usize)> = None;
    for a in 0..=peak {
        let mut sums = Sums::default();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for b in a..=peak {
            sums.add((b - a) as f64, y[b]);
            lo = lo.min(local[b]);
            hi = hi.max(local[b]);
            if b - a < min_len {
                continue;
            }
            let s = sums.slope();
            let dev = (hi - s).max(s - lo);
            if s > 0.0 && dev <= tolerance * s {
                let better = match best {
                    None => true,
                    Some((len, d, ..)) => b - a > len || (b - a == len && dev / s < d),
                };
                if better {
                    best = Some((b - a, dev / s, a, b));
                }
            }
        }
    }
    if let Some((_, _, a, b)) = best {
        return (a, b);
    }
    warnings.push(LyapunovWarning::NoLinearRegion);
    let lo_level = y[start] + FALLBACK_LOW * rise;
    let hi_level = y[start] + FALLBACK_HIGH * rise;
    let a = (start..=peak).find(|&k| y[k] >= lo_level).unwrap_or(start);
    let b = (a..=peak).find(|&k| y[k] >= hi_level).unwrap_or(peak);
    let b = b.max((a + 2).min(last));
    let a = a.min(b.saturating_sub(2));
    (a, b)
}

/// Fallback fit range when no linear region is found: from 10 % …
const FALLBACK_LOW: f64 = 0.1;
/// … to 50 % of the total rise of the curve.
const FALLBACK_HIGH: f64 = 0.5;
