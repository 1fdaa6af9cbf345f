//! Axis ranges, tick positions and tick-label formatting.
//!
//! Positions are in *axis space*: the data value on a linear axis, `log10(value)` on a log axis.

/// A tick mark with its label (empty for minor ticks).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Tick {
    pub pos: f64,
    pub label: String,
}

/// Ticks of one axis.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Ticks {
    pub major: Vec<Tick>,
    pub minor: Vec<f64>,
    /// Power of ten factored out of linear tick labels (appended to the axis label).
    pub exponent: i32,
}

const MINUS: char = '\u{2212}';

/// `10^k` with Unicode superscripts, e.g. `10⁻³`.
pub(crate) fn pow10_label(k: i32) -> String {
    let mut s = String::from("10");
    s.push_str(&superscript(k));
    s
}

fn superscript(k: i32) -> String {
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if k < 0 {
        s.push('⁻');
    }
    for c in k.unsigned_abs().to_string().chars() {
        s.push(SUP[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// The text appended to an axis label when tick labels are scaled: ` (×10⁻³)`.
pub(crate) fn exponent_suffix(exponent: i32) -> String {
    if exponent == 0 {
        String::new()
    } else {
        format!(" (×{})", pow10_label(exponent))
    }
}

/// The smallest "nice" step (1, 2, 2.5 or 5 times a power of ten) that puts at most
/// `max_ticks` ticks in `[lo, hi]`.
fn nice_step(lo: f64, hi: f64, max_ticks: f64) -> f64 {
    let raw = (hi - lo) / max_ticks;
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    if !(mag.is_finite() && mag > 0.0) {
        return raw;
    }
    for m in [1.0, 2.0, 2.5, 5.0, 10.0, 20.0, 25.0, 50.0, 100.0] {
        let step = m * mag;
        let n = (hi / step + 1e-9).floor() - (lo / step - 1e-9).ceil() + 1.0;
        if n <= max_ticks {
            return step;
        }
    }
    100.0 * mag
}

/// Smallest number of decimals that shows `step` exactly (at most 12).
fn decimals_for(step: f64) -> usize {
    for d in 0..=12usize {
        let v = step * 10f64.powi(d as i32);
        if (v - v.round()).abs() <= 1e-6 * v.abs().max(1e-300) {
            return d;
        }
    }
    12
}

fn format_fixed(v: f64, decimals: usize) -> String {
    let s = format!("{:.*}", decimals, v);
    // "-0.0" → "0.0"
    let s = if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    };
    s.replace('-', &MINUS.to_string())
}

/// Linear ticks over `[lo, hi]`, about `target` of them.
pub(crate) fn linear_ticks(lo: f64, hi: f64, target: usize) -> Ticks {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return Ticks::default();
    }
    let target = target.max(2) as f64;
    let step = nice_step(lo, hi, target + 1.0);
    if !(step.is_finite() && step > 0.0) {
        return Ticks::default();
    }
    let first = (lo / step - 1e-9).ceil();
    let last = (hi / step + 1e-9).floor();
    let count = (last - first) as i64;
    if !(0..=1000).contains(&count) {
        return Ticks::default();
    }
    let values: Vec<f64> = (0..=count)
        .map(|i| {
            let v = (first + i as f64) * step;
            // snap values that should be zero
            if v.abs() < step * 1e-9 {
                0.0
            } else {
                v
            }
        })
        .collect();
    // Factor out a power of ten for very large or very small magnitudes.
    let max_abs = lo.abs().max(hi.abs());
    let exponent = if max_abs >= 1e5 || (max_abs < 1e-3 && max_abs > 0.0) {
        let e = max_abs.log10().floor() as i32;
        // multiples of 3 read better (engineering notation)
        e.div_euclid(3) * 3
    } else {
        0
    };
    let scale = 10f64.powi(-exponent);
    let decimals = decimals_for(step * scale);
    let major = values
        .iter()
        .map(|&v| Tick {
            pos: v,
            label: format_fixed(v * scale, decimals),
        })
        .collect();
    Ticks {
        major,
        minor: Vec::new(),
        exponent,
    }
}

/// Log ticks over `[lo, hi]` in log10 space.
pub(crate) fn log_ticks(lo: f64, hi: f64, target: usize) -> Ticks {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return Ticks::default();
    }
    let k0 = (lo - 1e-9).ceil() as i64;
    let k1 = (hi + 1e-9).floor() as i64;
    let n = k1 - k0 + 1;
    if n < 2 {
        // less than two decades marked: linear-looking ticks in value space
        let (vlo, vhi) = (10f64.powf(lo), 10f64.powf(hi));
        let lin = linear_ticks(vlo, vhi, target.min(5));
        let major = lin
            .major
            .into_iter()
            .filter(|t| t.pos > 0.0)
            .map(|t| Tick {
                pos: t.pos.log10(),
                label: if lin.exponent == 0 {
                    t.label
                } else {
                    format!("{}×{}", t.label, pow10_label(lin.exponent))
                },
            })
            .collect();
        return Ticks {
            major,
            minor: Vec::new(),
            exponent: 0,
        };
    }
    let target = target.max(2) as i64;
    let mut stride = 1i64;
    for s in [1i64, 2, 3, 4, 5, 10, 20, 25, 50, 100] {
        stride = s;
        if (n + s - 1) / s <= target {
            break;
        }
    }
    let start = k0 + (stride - k0.rem_euclid(stride)) % stride;
    let mut major = Vec::new();
    let mut k = start;
    while k <= k1 {
        major.push(Tick {
            pos: k as f64,
            label: pow10_label(k as i32),
        });
        k += stride;
    }
    let mut minor = Vec::new();
    if stride == 1 && span <= 14.0 {
        let mut d = lo.floor() as i64;
        while (d as f64) <= hi {
            for m in 2..=9 {
                let p = d as f64 + (m as f64).log10();
                if p > lo && p < hi {
                    minor.push(p);
                }
            }
            d += 1;
        }
    } else if stride > 1 {
        let mut k = k0;
        while k <= k1 {
            if (k - start).rem_euclid(stride) != 0 {
                minor.push(k as f64);
            }
            k += 1;
        }
    }
    Ticks {
        major,
        minor,
        exponent: 0,
    }
}

/// Padded, non-degenerate range of finite values. `pad` is a fraction of the span.
pub(crate) fn fit_range(min: f64, max: f64, pad: f64) -> (f64, f64) {
    if !(min.is_finite() && max.is_finite()) {
        return (0.0, 1.0);
    }
    let (min, max) = if min <= max { (min, max) } else { (max, min) };
    let span = max - min;
    if span <= max.abs().max(min.abs()) * 1e-12 || span == 0.0 {
        let c = 0.5 * (min + max);
        let d = if c != 0.0 { c.abs() * 0.1 } else { 1.0 };
        return (c - d, c + d);
    }
    (min - pad * span, max + pad * span)
}

/// Extends `[lo, hi]` to the nearest round values when they are within `tol` (fraction of
/// the span) — so that a time axis of data on [0, 19.998] runs to 20 with a tick there.
pub(crate) fn snap_range(lo: f64, hi: f64, tol: f64) -> (f64, f64) {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return (lo, hi);
    }
    let step = nice_step(lo, hi, 9.0);
    let nlo = (lo / step).floor() * step;
    let nhi = (hi / step).ceil() * step;
    (
        if lo - nlo <= tol * span { nlo } else { lo },
        if nhi - hi <= tol * span { nhi } else { hi },
    )
}

/// Whole-decade range in log10 space for positive data `[min, max]`, spanning at most
/// `max_decades` (the top is kept).
pub(crate) fn fit_log_range(min: f64, max: f64, max_decades: f64) -> (f64, f64) {
    if !(min.is_finite() && max.is_finite() && min > 0.0 && max > 0.0) {
        return (0.0, 1.0);
    }
    let (min, max) = if min <= max { (min, max) } else { (max, min) };
    let mut lo = (min.log10() + 1e-9).floor();
    let mut hi = (max.log10() - 1e-9).ceil();
    if hi <= lo {
        lo -= 1.0;
        hi += 1.0;
    }
    if hi - lo > max_decades {
        lo = hi - max_decades.floor().max(1.0);
    }
    (lo, hi)
}

/// A user-given range made usable: ordered, finite, non-degenerate.
pub(crate) fn sanitize_range(r: (f64, f64)) -> Option<(f64, f64)> {
    if r.0.is_finite() && r.1.is_finite() {
        Some(fit_range(r.0, r.1, 0.0))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_linear_ticks() {
        let t = linear_ticks(0.0, 1.0, 5);
        let labels: Vec<_> = t.major.iter().map(|t| t.label.as_str()).collect();
        assert_eq!(labels, ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let t = linear_ticks(-2.0, 2.0, 4);
        let labels: Vec<_> = t.major.iter().map(|t| t.label.clone()).collect();
        assert_eq!(labels, ["−2", "−1", "0", "1", "2"]);
        let t = linear_ticks(0.0, 3e-5, 4);
        assert_eq!(t.exponent, -6);
        assert_eq!(t.major[1].label, "10");
    }

    #[test]
    fn log_ticks_are_decades() {
        let t = log_ticks(-6.0, 0.0, 8);
        let labels: Vec<_> = t.major.iter().map(|t| t.label.clone()).collect();
        assert_eq!(labels[0], "10⁻⁶");
        assert_eq!(labels.last().unwrap(), "10⁰");
        assert!(!t.minor.is_empty());
        let t = log_ticks(-16.0, 0.0, 5);
        assert!(t.major.len() <= 5, "{:?}", t.major);
    }

    #[test]
    fn degenerate_ranges_widen() {
        assert_eq!(fit_range(2.0, 2.0, 0.05), (1.8, 2.2));
        assert_eq!(fit_range(0.0, 0.0, 0.05), (-1.0, 1.0));
        assert_eq!(fit_log_range(1.0, 1.0, 8.0), (-1.0, 1.0));
        assert_eq!(fit_log_range(1e-20, 3.0, 8.0), (-7.0, 1.0));
    }

    #[test]
    fn snapping_to_round_ends() {
        assert_eq!(snap_range(0.0, 7.998, 0.02), (0.0, 8.0));
        assert_eq!(snap_range(0.0, 19.999, 0.02), (0.0, 20.0));
        assert_eq!(snap_range(0.13, 7.5, 0.01), (0.13, 7.5));
    }
}
