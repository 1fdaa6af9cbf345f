//! Choosing the embedding delay τ: the autocorrelation function and the average mutual
//! information.
//!
//! - **Autocorrelation** (seed 000 §7.5, after Nayfeh): the biased estimator
//!   `ρ(k) = Σ_{t<N−k} (u_t − ū)(u_{t+k} − ū) / Σ_t (u_t − ū)²`, computed by FFT with zero
//!   padding (`O(N log N)`). The delay is the first lag with `ρ(k) ≤ 0` (first zero) or
//!   `ρ(k) ≤ 1/e`; both are also given linearly interpolated between samples.
//! - **Average mutual information** (Fraser & Swinney, *Phys. Rev. A* 33 (1986) 1134):
//!   `I(k) = Σ_{ab} p_ab(k) ln(p_ab(k) / (p_a(k) p_b(k)))` in nats, from a joint histogram
//!   of the pairs `(u_t, u_{t+k})`, `t < N − k`, over `B` equal-width bins spanning the
//!   range of the whole series; the marginals are the histogram's row and column sums. The
//!   delay is the first local minimum of `I(k)`.
//!
//!   The histogram uses *linear binning* ("cloud in cell"): a sample at `x` is shared
//!   between the two bins whose centres bracket it, with weights linear in its distance to
//!   them (a sample beyond the outermost centre goes to that bin), and a pair is shared
//!   among the four cells with the product weights. With hard bins the estimate for a
//!   smooth deterministic signal is rough from one lag to the next (the curve
//!   `(u_t, u_{t+k})` enters and leaves cells, and `−p ln p` is steep at small `p`): the
//!   first local minimum of a sine of period 100.7 samples then falls at lag 4 instead of
//!   25. Linear binning makes the cell weights continuous in the data, and the minimum
//!   lands at 25.
//!
//!   Bin rule: Sturges', `B = ⌈log₂ N⌉ + 1` (17 bins for 60 000 samples) by default,
//!   or a fixed count ([`HistogramBins`]).

use super::{validate_series, TimeSeriesError};
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

/// The autocorrelation `ρ(0 …= max_lag)` of `series` (the biased estimator of the module
/// documentation; `ρ(0) = 1`).
///
/// Errors: the series checks, and `max_lag ≥ N` (invalid parameter).
pub fn autocorrelation(series: &[f64], max_lag: usize) -> Result<Vec<f64>, TimeSeriesError> {
    let stats = validate_series(series)?;
    let n = series.len();
    if max_lag >= n {
        return Err(TimeSeriesError::invalid(
            "max_lag",
            max_lag,
            "smaller than the series length",
        ));
    }
    let len = (2 * n).next_power_of_two();
    let mut buf: Vec<Complex<f64>> = series
        .iter()
        .map(|&v| Complex::new(v - stats.mean, 0.0))
        .chain(std::iter::repeat(Complex::new(0.0, 0.0)))
        .take(len)
        .collect();
    let mut planner = FftPlanner::<f64>::new();
    planner.plan_fft_forward(len).process(&mut buf);
    for c in buf.iter_mut() {
        *c = Complex::new(c.norm_sqr(), 0.0);
    }
    planner.plan_fft_inverse(len).process(&mut buf);
    let r0 = buf[0].re;
    Ok(buf[..=max_lag].iter().map(|c| c.re / r0).collect())
}

/// Delays read from the autocorrelation function.
#[derive(Debug, Clone, PartialEq)]
pub struct AutocorrelationDelay {
    /// `ρ(0 …= max_lag)`.
    pub acf: Vec<f64>,
    /// First lag with `ρ(k) ≤ 0`, if within `max_lag`.
    pub first_zero: Option<usize>,
    /// The zero crossing interpolated linearly between `k − 1` and `k`.
    pub first_zero_interpolated: Option<f64>,
    /// First lag with `ρ(k) ≤ 1/e`, if within `max_lag`.
    pub first_one_over_e: Option<usize>,
    /// The 1/e crossing interpolated linearly.
    pub first_one_over_e_interpolated: Option<f64>,
}

/// The first-zero and first-1/e delays of `series`, searching lags up to `max_lag`.
pub fn delay_from_autocorrelation(
    series: &[f64],
    max_lag: usize,
) -> Result<AutocorrelationDelay, TimeSeriesError> {
    let acf = autocorrelation(series, max_lag)?;
    let crossing = |level: f64| -> (Option<usize>, Option<f64>) {
        match (1..acf.len()).find(|&k| acf[k] <= level) {
            Some(k) => {
                let (a, b) = (acf[k - 1] - level, acf[k] - level);
                let frac = if a - b > 0.0 { a / (a - b) } else { 1.0 };
                (Some(k), Some((k - 1) as f64 + frac))
            }
            None => (None, None),
        }
    };
    let (z, zi) = crossing(0.0);
    let (e, ei) = crossing((-1.0f64).exp());
    Ok(AutocorrelationDelay {
        acf,
        first_zero: z,
        first_zero_interpolated: zi,
        first_one_over_e: e,
        first_one_over_e_interpolated: ei,
    })
}

/// How many equal-width bins the mutual-information histogram has per axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HistogramBins {
    /// Sturges' rule `⌈log₂ N⌉ + 1`.
    #[default]
    Sturges,
    /// A fixed count (≥ 2).
    Count(usize),
}

/// The average mutual information and the delay it suggests.
#[derive(Debug, Clone, PartialEq)]
pub struct MutualInformation {
    /// `I(0 …= max_lag)` in nats.
    pub ami: Vec<f64>,
    /// Bins per axis used.
    pub bins: usize,
    /// The first local minimum, the suggested delay: the smallest `k ≥ 1` with
    /// `I(k) < I(k−1)` and `I(k) ≤ I(k+1)`, if within `max_lag − 1`.
    pub first_minimum: Option<usize>,
}

/// The average mutual information of `series` with itself at lags `0 …= max_lag`.
///
/// Errors: the series checks; `max_lag ≥ N − 1` or fewer than 2 bins (invalid parameter).
pub fn average_mutual_information(
    series: &[f64],
    max_lag: usize,
    bins: HistogramBins,
) -> Result<MutualInformation, TimeSeriesError> {
    let mut h = AmiHistogram::new(series, max_lag, bins)?;
    let ami: Vec<f64> = (0..=max_lag).map(|k| h.at_lag(k)).collect();
    let first_minimum = (1..max_lag).find(|&k| ami[k] < ami[k - 1] && ami[k] <= ami[k + 1]);
    Ok(MutualInformation {
        ami,
        bins: h.bins,
        first_minimum,
    })
}

/// The first local minimum of the average mutual information within `max_lag` (the
/// [`MutualInformation::first_minimum`] of [`average_mutual_information`], the same
/// values), evaluating lag after lag and stopping at the minimum: `O(N·(k* + 2))` for a
/// minimum at `k*` instead of `O(N·max_lag)`.
///
/// Errors: as [`average_mutual_information`].
pub fn first_minimum_of_mutual_information(
    series: &[f64],
    max_lag: usize,
    bins: HistogramBins,
) -> Result<Option<usize>, TimeSeriesError> {
    let mut h = AmiHistogram::new(series, max_lag, bins)?;
    if max_lag < 2 {
        return Ok(None);
    }
    let (mut before, mut here) = (h.at_lag(0), h.at_lag(1));
    for k in 1..max_lag {
        let next = h.at_lag(k + 1);
        if here < before && here <= next {
            return Ok(Some(k));
        }
        (before, here) = (here, next);
    }
    Ok(None)
}

/// The linear-binning joint histogram of the module documentation, reused lag after lag
/// (no allocation per lag).
struct AmiHistogram<'a> {
    /// `share[t] = (j, w)`: weight w in bin j and 1 − w in bin j + 1.
    share: Vec<(usize, f64)>,
    series: &'a [f64],
    bins: usize,
    joint: Vec<f64>,
    row: Vec<f64>,
    col: Vec<f64>,
}

impl<'a> AmiHistogram<'a> {
    fn new(
        series: &'a [f64],
        max_lag: usize,
        bins: HistogramBins,
    ) -> Result<Self, TimeSeriesError> {
        validate_series(series)?;
        let n = series.len();
        if max_lag + 1 >= n {
            return Err(TimeSeriesError::invalid(
                "max_lag",
                max_lag,
                "at most the series length minus 2",
            ));
        }
        let b = match bins {
            HistogramBins::Sturges => (n as f64).log2().ceil() as usize + 1,
            HistogramBins::Count(b) => b,
        };
        if b < 2 {
            return Err(TimeSeriesError::invalid("bins", b, ">= 2"));
        }
        let (lo, hi) = series
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, z), &v| {
                (a.min(v), z.max(v))
            });
        // Linear binning: bin j has its centre at lo + (j + ½)·width.
        let scale = b as f64 / (hi - lo);
        let share: Vec<(usize, f64)> = series
            .iter()
            .map(|&v| {
                let x = (v - lo) * scale - 0.5;
                if x <= 0.0 {
                    (0, 1.0)
                } else if x >= (b - 1) as f64 {
                    (b - 2, 0.0)
                } else {
                    let j = (x.floor() as usize).min(b - 2);
                    (j, 1.0 - (x - j as f64))
                }
            })
            .collect();
        Ok(AmiHistogram {
            share,
            series,
            bins: b,
            joint: vec![0.0; b * b],
            row: vec![0.0; b],
            col: vec![0.0; b],
        })
    }

    /// `I(k)` in nats.
    fn at_lag(&mut self, k: usize) -> f64 {
        let (b, share) = (self.bins, &self.share);
        let joint = &mut self.joint;
        joint.fill(0.0);
        let m = self.series.len() - k;
        for t in 0..m {
            let (p, wp) = share[t];
            let (q, wq) = share[t + k];
            let (vp, vq) = (1.0 - wp, 1.0 - wq);
            let r0 = p * b + q;
            joint[r0] += wp * wq;
            joint[r0 + 1] += wp * vq;
            joint[r0 + b] += vp * wq;
            joint[r0 + b + 1] += vp * vq;
        }
        let (row, col) = (&mut self.row, &mut self.col);
        row.fill(0.0);
        col.fill(0.0);
        for p in 0..b {
            for q in 0..b {
                row[p] += joint[p * b + q];
                col[q] += joint[p * b + q];
            }
        }
        let total = m as f64;
        let mut i = 0.0;
        for p in 0..b {
            for q in 0..b {
                let c = joint[p * b + q];
                if c > 0.0 {
                    i += c / total * (c * total / (row[p] * col[q])).ln();
                }
            }
        }
        i.max(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::super::testdata::{lorenz_x, sine};
    use super::*;

    /// The sine's period in samples (not an integer, so no lag is an exact multiple).
    const PERIOD: f64 = 100.7;

    /// Tolerance on the interpolated ACF zero of a sine, in samples: the biased estimator
    /// of a sine is `cos(2πk/P)·(N−k)/N` plus end effects of order P/N ≈ 0.02 relative, and
    /// linear interpolation of a cosine near its zero is accurate to ≪ 0.1 sample.
    const ACF_ZERO_TOLERANCE_SAMPLES: f64 = 0.5;

    /// Oracle: for a sine of period P the ACF is cos(2πk/P) up to the (N−k)/N taper, so its
    /// first zero is a quarter period and its 1/e crossing is P·acos(1/e)/(2π).
    #[test]
    fn acf_delays_of_a_sine() {
        let s = sine(5000, PERIOD);
        let d = delay_from_autocorrelation(&s, 200).unwrap();
        let zero = d.first_zero_interpolated.unwrap();
        let e = d.first_one_over_e_interpolated.unwrap();
        let e_exact = PERIOD * (-1.0f64).exp().acos() / std::f64::consts::TAU;
        eprintln!(
            "sine P = {PERIOD}: ACF zero {zero:.3} (P/4 = {:.3}), 1/e {e:.3} ({e_exact:.3})",
            PERIOD / 4.0
        );
        assert!((zero - PERIOD / 4.0).abs() < ACF_ZERO_TOLERANCE_SAMPLES);
        assert_eq!(d.first_zero, Some(26));
        assert!((e - e_exact).abs() < ACF_ZERO_TOLERANCE_SAMPLES);
    }

    /// Tolerance on the FFT autocorrelation against the direct sum (rounding of the FFT,
    /// ~log₂(len)·ε relative to ρ(0) = 1).
    const FFT_ACF_TOLERANCE: f64 = 1e-12;

    /// Oracle: the direct O(N·K) sum of the biased estimator.
    #[test]
    fn acf_equals_direct_sum() {
        let x = lorenz_x(3000);
        let acf = autocorrelation(&x, 50).unwrap();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let r0: f64 = x.iter().map(|v| (v - mean) * (v - mean)).sum();
        for (k, &a) in acf.iter().enumerate() {
            let rk: f64 = (0..x.len() - k)
                .map(|t| (x[t] - mean) * (x[t + k] - mean))
                .sum();
            assert!((a - rk / r0).abs() < FFT_ACF_TOLERANCE, "lag {k}");
        }
    }

    /// Tolerance on the AMI minimum of a sine, in samples: the pairs (sin θ, sin(θ + ωk)) at
    /// lag P/2 − k are those at lag k with the first coordinate reflected, u → −u, and the
    /// linear-binning histogram over the (symmetric) range of a sine is invariant under that
    /// reflection, so the estimated AMI is symmetric about P/4 = 25.18 and its minimum over the
    /// integers is at one of the two lags bracketing P/4 (25 or 26): within one sample. (The
    /// sampled range is symmetric only to O((2π/P)²) ≈ 0.4 %, too little to move a minimum by
    /// a lag.)
    const AMI_MINIMUM_TOLERANCE_SAMPLES: f64 = 1.0;

    /// Oracle: the AMI of a sine has its first minimum at a quarter period (see the
    /// tolerance).
    #[test]
    fn ami_minimum_of_a_sine() {
        let s = sine(5000, PERIOD);
        let mi = average_mutual_information(&s, 60, HistogramBins::Sturges).unwrap();
        let k = mi.first_minimum.unwrap();
        eprintln!(
            "sine P = {PERIOD}: AMI first minimum {k} (P/4 = {:.2}), {} bins",
            PERIOD / 4.0,
            mi.bins
        );
        assert!((k as f64 - PERIOD / 4.0).abs() <= AMI_MINIMUM_TOLERANCE_SAMPLES);
        assert_eq!(mi.bins, 14);
    }

    /// Bound on the AMI of independent samples: the plug-in estimate is biased upwards by
    /// about (B − 1)²/(2N) = 0.0056 nats for B = 16, N = 20 000 (Miller–Madow), and
    /// linear binning only smooths it; 0.01 nats.
    const NOISE_AMI_BOUND: f64 = 0.01;

    /// Oracle: independent samples share no information at any lag k ≥ 1.
    #[test]
    fn ami_of_noise_is_near_zero() {
        let x = super::super::testdata::white_noise(20_000, 17);
        let mi = average_mutual_information(&x, 10, HistogramBins::Sturges).unwrap();
        eprintln!("noise AMI {:?}", mi.ami);
        assert!(mi.ami[0] > 1.0);
        assert!(mi.ami[1..]
            .iter()
            .all(|&v| (0.0..NOISE_AMI_BOUND).contains(&v)));
    }

    /// Oracle (the property the default-delay rule relies on, `defaults.rs`): for the Lorenz
    /// x series at dt = 0.01 the autocorrelation stays high across the slow switching between
    /// the lobes, so its first zero comes many correlation times late (≈ 318 samples on
    /// 20 000 samples), and the first AMI minimum precedes even its first 1/e crossing: the
    /// "smaller of the two" rule picks the AMI here. Exact comparisons of integers.
    #[test]
    fn ami_of_lorenz() {
        let x = lorenz_x(20_000);
        let mi = average_mutual_information(&x, 100, HistogramBins::Sturges).unwrap();
        let acf = delay_from_autocorrelation(&x, 1000).unwrap();
        eprintln!(
            "lorenz x: AMI first minimum {:?}, ACF 1/e {:?}, zero {:?}",
            mi.first_minimum, acf.first_one_over_e, acf.first_zero
        );
        let k = mi.first_minimum.unwrap();
        let e = acf.first_one_over_e.unwrap();
        assert!(
            k < e && e < acf.first_zero.unwrap(),
            "{k}, {e}, {:?}",
            acf.first_zero
        );
    }

    /// Oracle: the full curve of `average_mutual_information` (exact equality: the same
    /// histogram code evaluates each lag), for a flow, a map, a sine and a series without a
    /// minimum within the lags searched (a monotone ramp: None from both).
    #[test]
    fn early_stopping_minimum_equals_the_full_curve() {
        let ramp: Vec<f64> = (0..500).map(|i| (i as f64).sqrt()).collect();
        for (x, max_lag) in [
            (lorenz_x(6000), 300),
            (super::super::testdata::henon_x(3000), 40),
            (sine(3000, PERIOD), 60),
            (ramp, 30),
        ] {
            let full = average_mutual_information(&x, max_lag, HistogramBins::Sturges).unwrap();
            let early =
                first_minimum_of_mutual_information(&x, max_lag, HistogramBins::Sturges).unwrap();
            assert_eq!(early, full.first_minimum);
        }
        assert!(matches!(
            first_minimum_of_mutual_information(&sine(100, 10.0), 99, HistogramBins::Sturges),
            Err(TimeSeriesError::InvalidParameter { .. })
        ));
    }

    /// Oracle: the error rules of the module documentation.
    #[test]
    fn invalid_inputs_are_errors() {
        let s = sine(100, 10.0);
        assert!(matches!(
            autocorrelation(&s, 100),
            Err(TimeSeriesError::InvalidParameter { .. })
        ));
        assert!(matches!(
            average_mutual_information(&s, 99, HistogramBins::Sturges),
            Err(TimeSeriesError::InvalidParameter { .. })
        ));
        assert!(matches!(
            average_mutual_information(&s, 10, HistogramBins::Count(1)),
            Err(TimeSeriesError::InvalidParameter { .. })
        ));
        assert_eq!(autocorrelation(&[], 0), Err(TimeSeriesError::Empty));
        assert!(matches!(
            average_mutual_information(&[3.0; 10], 2, HistogramBins::Sturges),
            Err(TimeSeriesError::Constant { .. })
        ));
    }
}
