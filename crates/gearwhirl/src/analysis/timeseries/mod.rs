//! Nonlinear time-series estimators: delay and embedding-dimension selection, correlation
//! sums and the correlation dimension, and the largest Lyapunov exponent from data.
//!
//! Everything here works on one scalar series `u_0 … u_{N−1}` sampled at a fixed interval,
//! reconstructed with delay vectors `X_i = (u_i, u_{i+τ}, …, u_{i+(m−1)τ})`,
//! `i = 0 … N − (m−1)τ − 1` (seed 000 §7.5). The delay vectors are never stored as an
//! `N × N` structure: every estimator is linear in `N` in memory.
//!
//! | question | functions | file |
//! |---|---|---|
//! | which delay τ? | [`delay_from_autocorrelation`], [`average_mutual_information`] | `delay.rs` |
//! | default delay and Theiler window (measured series or model signal) | [`default_delay`], [`default_theiler`] | `defaults.rs` |
//! | which embedding dimension m? | [`false_nearest_neighbours`], [`cao_embedding`], [`smith_criterion`], [`smith_criterion_for_embedding`] | `embedding.rs` |
//! | correlation sum C(r) | [`correlation_sum`] | `correlation.rs` |
//! | correlation dimension D₂ | [`correlation_dimension`], [`correlation_dimension_scan`] | `dimension.rs` |
//! | largest Lyapunov exponent λ₁ | [`rosenstein`], [`kantz`] | `lyapunov_data.rs` |
//!
//! **Theiler window.** Pairs of delay vectors closer in time than `w` samples are excluded
//! from every neighbour search and pair count: for a finely sampled flow they are near each
//! other because they are on the same stretch of trajectory, not because the attractor
//! folds back (reference-values §6). The default, [`TheilerWindow::MeanPeriod`], is one
//! mean period estimated from the mean frequency of the power spectrum (as nolds'
//! `lyap_r`); [`TheilerWindow::MeanZeroCrossing`] uses the mean interval between upward
//! crossings of the mean instead, and [`TheilerWindow::Fixed`] takes a number of samples.
//! Every result records the window it used.
//!
//! **Errors.** Invalid input (an empty, constant or non-finite series, a series too short
//! for the requested embedding, a parameter out of range) is reported as a
//! [`TimeSeriesError`] naming the value and, for short series, the length required. No
//! function panics on bad input or returns a NaN.

pub mod correlation;
pub mod defaults;
pub mod delay;
pub mod dimension;
mod divergence_fit;
pub mod embedding;
pub mod lyapunov_data;
mod neighbours;
mod pair_count;

#[cfg(test)]
pub(crate) mod testdata;

pub use correlation::{
    correlation_sum, log_spaced_radii, CorrelationSum, CorrelationSumConfig, Radii,
};
pub use defaults::{
    default_delay, default_theiler, DelayChoice, DelayRule, SeriesOrigin, TheilerChoice,
    TheilerRule,
};
pub use delay::{
    autocorrelation, average_mutual_information, delay_from_autocorrelation,
    first_minimum_of_mutual_information, AutocorrelationDelay, HistogramBins, MutualInformation,
};
pub use dimension::{
    correlation_dimension, correlation_dimension_scan, fit_correlation_dimension,
    CorrelationDimension, DimensionScan, DimensionWarning, ScalingRegionConfig,
};
pub use embedding::{
    cao_embedding, false_nearest_neighbours, smith_criterion, smith_criterion_for_embedding,
    CaoConfig, CaoEmbedding, EmbeddingWarning, FalseNearestNeighbours, FnnConfig, SmithCriterion,
};
pub use lyapunov_data::{
    kantz, rosenstein, DivergenceFit, KantzConfig, KantzRadius, LyapunovFromData, LyapunovMethod,
    LyapunovWarning, RosensteinConfig,
};

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

/// Why a time-series estimate could not be computed; each variant carries the numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimeSeriesError {
    /// The series has no samples.
    #[error("the series is empty")]
    Empty,
    /// Every sample has the same value, so distances and normalisations degenerate.
    #[error("the series is constant (every sample is {value})")]
    Constant {
        /// The value of every sample.
        value: f64,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} of the series is {value}, not a finite number")]
    NonFinite {
        /// Index of the first offending sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The series is too short for the estimator with the requested parameters.
    #[error("the series has {len} samples; {what} needs at least {required}")]
    TooShort {
        /// What needs the samples (the estimator and its parameters).
        what: String,
        /// Samples given.
        len: usize,
        /// Samples required.
        required: usize,
    },
    /// A parameter is out of its allowed range.
    #[error("{name} = {value} is invalid: expected {expected}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value, formatted.
        value: String,
        /// The allowed range or form.
        expected: &'static str,
    },
    /// No delay vector found an admissible neighbour: every candidate is inside the Theiler
    /// window, an exact repeat of the vector, or (Kantz) farther than the radius.
    #[error("{what}: no delay vector has an admissible neighbour ({reason})")]
    NoNeighbours {
        /// The estimator.
        what: &'static str,
        /// The likely cause.
        reason: &'static str,
    },
    /// The mean period (for a data-driven Theiler window) is undefined: the series crosses
    /// its mean fewer than twice, or its spectrum has no power away from zero frequency.
    #[error("the mean period of the series is undefined ({reason}); give a fixed Theiler window")]
    NoMeanPeriod {
        /// Why.
        reason: &'static str,
    },
}

impl TimeSeriesError {
    /// Shorthand for [`TimeSeriesError::InvalidParameter`].
    pub(crate) fn invalid(
        name: &'static str,
        value: impl std::fmt::Display,
        expected: &'static str,
    ) -> Self {
        TimeSeriesError::InvalidParameter {
            name,
            value: value.to_string(),
            expected,
        }
    }

    /// Shorthand for [`TimeSeriesError::TooShort`].
    pub(crate) fn too_short(what: impl Into<String>, len: usize, required: usize) -> Self {
        TimeSeriesError::TooShort {
            what: what.into(),
            len,
            required,
        }
    }
}

/// The distance between delay vectors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Metric {
    /// `‖d‖₂ = √Σ d_k²` (Grassberger–Procaccia, Rosenstein, Kennel's FNN).
    #[default]
    Euclidean,
    /// `‖d‖∞ = max |d_k|` (Cao's method; TISEAN's default).
    Maximum,
}

/// How the Theiler window `w` (in samples) is chosen. Pairs `(i, j)` with `|i − j| ≤ w` are
/// excluded; `Fixed(0)` keeps every pair `i ≠ j`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TheilerWindow {
    /// A fixed number of samples.
    Fixed(usize),
    /// One mean period `⌈1/f̄⌉` samples, with `f̄ = Σ f_k P_k / Σ P_k` the mean frequency of
    /// the power spectrum `P_k = |X_k|²` of the mean-removed series (`k ≥ 1`, cycles per
    /// sample): the rule of nolds' `lyap_r` (which zero-pads the series to 2N − 1 points
    /// first; this estimate does not). The default.
    #[default]
    MeanPeriod,
    /// One mean period `⌈T̄⌉` samples, with `T̄` the mean interval between upward crossings
    /// of the series mean.
    MeanZeroCrossing,
}

impl TheilerWindow {
    /// The window in samples for `series` (validated first).
    pub fn resolve(&self, series: &[f64]) -> Result<usize, TimeSeriesError> {
        match *self {
            TheilerWindow::Fixed(w) => Ok(w),
            TheilerWindow::MeanPeriod => {
                Ok(mean_period(series, PeriodMethod::SpectralMeanFrequency)?.ceil() as usize)
            }
            TheilerWindow::MeanZeroCrossing => {
                Ok(mean_period(series, PeriodMethod::MeanZeroCrossing)?.ceil() as usize)
            }
        }
    }
}

/// How [`mean_period`] estimates the mean period of a series.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PeriodMethod {
    /// `1/f̄` with `f̄` the power-weighted mean frequency of the spectrum (see
    /// [`TheilerWindow::MeanPeriod`]).
    SpectralMeanFrequency,
    /// The mean interval between upward crossings of the mean (linearly interpolated
    /// crossing times).
    MeanZeroCrossing,
}

/// The mean period of `series` in samples (a real number ≥ 1 for the spectral estimate).
///
/// Errors: the series checks of [`TimeSeriesError`], and [`TimeSeriesError::NoMeanPeriod`]
/// when the period is undefined.
pub fn mean_period(series: &[f64], method: PeriodMethod) -> Result<f64, TimeSeriesError> {
    let stats = validate_series(series)?;
    match method {
        PeriodMethod::SpectralMeanFrequency => {
            let n = series.len();
            if n < 4 {
                return Err(TimeSeriesError::too_short("a spectral mean period", n, 4));
            }
            let mut buf: Vec<Complex<f64>> = series
                .iter()
                .map(|&v| Complex::new(v - stats.mean, 0.0))
                .collect();
            FftPlanner::<f64>::new()
                .plan_fft_forward(n)
                .process(&mut buf);
            let (mut num, mut den) = (0.0, 0.0);
            for (k, c) in buf.iter().enumerate().take(n / 2 + 1).skip(1) {
                let p = c.norm_sqr();
                num += p * k as f64 / n as f64;
                den += p;
            }
            if !(den > 0.0 && num > 0.0) {
                return Err(TimeSeriesError::NoMeanPeriod {
                    reason: "no spectral power away from zero frequency",
                });
            }
            Ok(den / num)
        }
        PeriodMethod::MeanZeroCrossing => {
            let mut first = None;
            let mut last = 0.0;
            let mut crossings = 0usize;
            for i in 1..series.len() {
                let (a, b) = (series[i - 1] - stats.mean, series[i] - stats.mean);
                if a < 0.0 && b >= 0.0 {
                    let t = (i - 1) as f64 + a / (a - b);
                    first.get_or_insert(t);
                    last = t;
                    crossings += 1;
                }
            }
            match first {
                Some(f) if crossings >= 2 => Ok((last - f) / (crossings - 1) as f64),
                _ => Err(TimeSeriesError::NoMeanPeriod {
                    reason: "fewer than two upward crossings of the mean",
                }),
            }
        }
    }
}

/// Mean and sample standard deviation of a validated series.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SeriesStats {
    pub(crate) mean: f64,
    /// Sample standard deviation (divisor `N − 1`; 0 for one sample).
    pub(crate) sd: f64,
}

/// Checks that `series` is non-empty, finite and not constant, and returns its mean and
/// sample standard deviation, summed in index order exactly as the C yardstick `gp.c`
/// does (so radii relative to the standard deviation agree bit for bit).
pub(crate) fn validate_series(series: &[f64]) -> Result<SeriesStats, TimeSeriesError> {
    if series.is_empty() {
        return Err(TimeSeriesError::Empty);
    }
    if let Some((index, &value)) = series.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(TimeSeriesError::NonFinite { index, value });
    }
    let first = series[0];
    if series.iter().all(|&v| v == first) {
        return Err(TimeSeriesError::Constant { value: first });
    }
    let n = series.len() as f64;
    let mut mean = 0.0;
    for &v in series {
        mean += v;
    }
    mean /= n;
    let mut ss = 0.0;
    for &v in series {
        ss += (v - mean) * (v - mean);
    }
    let sd = if series.len() > 1 {
        (ss / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    Ok(SeriesStats { mean, sd })
}

/// Number of delay vectors of dimension `dim` and delay `delay` in a series of `len`
/// samples, `len − (dim − 1)·delay`, or 0 when the series is shorter than one vector.
pub fn delay_vector_count(len: usize, dim: usize, delay: usize) -> usize {
    let span = dim.saturating_sub(1).saturating_mul(delay);
    len.saturating_sub(span)
}

/// Checks an embedding dimension and delay (both ≥ 1).
pub(crate) fn check_embedding(dim: usize, delay: usize) -> Result<(), TimeSeriesError> {
    if dim == 0 {
        return Err(TimeSeriesError::invalid("dimension", dim, ">= 1"));
    }
    if delay == 0 {
        return Err(TimeSeriesError::invalid("delay", delay, ">= 1"));
    }
    Ok(())
}

/// The delay vectors `X_0 … X_{n−1}` of dimension `dim`, row-major (`n·dim` values).
pub(crate) fn delay_vectors(series: &[f64], dim: usize, delay: usize, n: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(n * dim);
    for i in 0..n {
        for k in 0..dim {
            out.push(series[i + k * delay]);
        }
    }
    out
}

/// Least-squares slope and intercept of `y` against `x` (at least two distinct `x`).
pub(crate) fn least_squares(x: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let n = x.len();
    if n < 2 || y.len() != n {
        return None;
    }
    let mx = x.iter().sum::<f64>() / n as f64;
    let my = y.iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
    }
    if sxx > 0.0 {
        let slope = sxy / sxx;
        Some((slope, my - slope * mx))
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::testdata::{sine, white_noise};
    use super::*;

    /// Oracle: the validation rules of the module documentation (exact).
    #[test]
    fn invalid_series_are_errors() {
        assert_eq!(validate_series(&[]), Err(TimeSeriesError::Empty));
        assert_eq!(
            validate_series(&[2.0; 10]),
            Err(TimeSeriesError::Constant { value: 2.0 })
        );
        let mut s = vec![0.0, 1.0, 2.0];
        s[1] = f64::NAN;
        assert!(matches!(
            validate_series(&s),
            Err(TimeSeriesError::NonFinite { index: 1, .. })
        ));
        s[1] = f64::INFINITY;
        assert!(matches!(
            validate_series(&s),
            Err(TimeSeriesError::NonFinite { index: 1, .. })
        ));
    }

    /// Relative tolerance on the mean period of a sampled sine (5000 samples, P = 100.7:
    /// k₀ = N/P = 49.65 cycles, a fractional bin offset δ = 0.35). Spectral estimate: with a
    /// rectangular window the power leaks into bin k₀ + j as sin²(πδ)/(π²(j − δ)²); the leaked
    /// power above and below the line does not balance because the spectrum stops at k = 1 and
    /// at N/2, and the net shift of the power-weighted mean frequency is at most about
    /// sin²(πδ)/π² · ln(N/2k₀) ≈ 0.08 · 3.9 ≈ 0.3 bins, 0.6 % of k₀. Zero crossings: exact up to
    /// the linear interpolation of each crossing time (≪ 1 %). 2 % is three times the larger
    /// bound.
    const PERIOD_RELATIVE_TOLERANCE: f64 = 0.02;

    /// Oracle: a sine of period 100.7 samples has mean period 100.7 by both estimates.
    #[test]
    fn mean_period_of_a_sine() {
        let p = 100.7;
        let s = sine(5000, p);
        let spec = mean_period(&s, PeriodMethod::SpectralMeanFrequency).unwrap();
        let zc = mean_period(&s, PeriodMethod::MeanZeroCrossing).unwrap();
        eprintln!("sine period {p}: spectral {spec:.3}, zero crossings {zc:.3}");
        assert!((spec - p).abs() < PERIOD_RELATIVE_TOLERANCE * p);
        assert!((zc - p).abs() < PERIOD_RELATIVE_TOLERANCE * p);
        assert_eq!(TheilerWindow::MeanZeroCrossing.resolve(&s).unwrap(), 101);
    }

    /// Theiler window of white noise: 4 samples (mean frequency ¼), ±1 for the scatter of
    /// the periodogram's power-weighted mean (each bin's power is χ²₂-distributed, so the
    /// mean frequency of 2048 bins scatters by ~1 %, but ⌈·⌉ can tip either way).
    const NOISE_THEILER_RANGE: std::ops::RangeInclusive<usize> = 3..=5;

    /// Oracle: a monotone ramp never crosses its mean twice: the zero-crossing period is
    /// undefined (an error, not a NaN).
    #[test]
    fn mean_period_undefined_is_an_error() {
        let ramp: Vec<f64> = (0..100).map(|i| i as f64).collect();
        assert!(matches!(
            mean_period(&ramp, PeriodMethod::MeanZeroCrossing),
            Err(TimeSeriesError::NoMeanPeriod { .. })
        ));
        // White noise has a flat spectrum on (0, ½] cycles per sample, mean frequency ¼:
        // a window of ⌈4⌉ samples, give or take the scatter of a 4096-point periodogram.
        let w = TheilerWindow::MeanPeriod
            .resolve(&white_noise(4096, 7))
            .unwrap();
        assert!(NOISE_THEILER_RANGE.contains(&w), "{w}");
    }
}
