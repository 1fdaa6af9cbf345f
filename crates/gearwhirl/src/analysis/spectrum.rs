//! One-sided amplitude spectra of sampled signals.
//!
//! [`amplitude_spectrum`] takes `N` equally spaced samples `x_n` (interval `Δ`) and returns
//! the amplitude at the frequencies `f_k = s·k/(NΔ)`, `k = 0 … ⌊N/2⌋`, where `s` is the
//! caller's `frequency_scale`:
//!
//! 1. the mean is removed (so the DC bin reflects only rounding, and a large offset such as
//!    a static journal eccentricity does not leak into the low bins through the window); the
//!    removed mean is kept in [`Spectrum::mean`];
//! 2. the window `w_n` is applied: [`Window::Hann`] (default) is the *periodic* Hann window
//!    `w_n = ½(1 − cos(2πn/N))`, whose DFT has only three non-zero bins, so a sinusoid
//!    exactly on a bin leaks only into its two neighbours and its own bin is exact;
//!    [`Window::Rectangular`] is `w_n = 1`;
//! 3. `X_k = Σ w_n x_n e^{−2πikn/N}` (RustFFT), and the one-sided amplitude
//!    `A_k = 2|X_k| / Σw_n` for `0 < k < N/2`, `A_k = |X_k| / Σw_n` for `k = 0` and (even
//!    `N`) `k = N/2`. Dividing by `Σw_n` is the coherent-gain correction (`Σw = N/2` for
//!    Hann, `N` for rectangular): a sinusoid `A sin(2πf_k t + φ)` exactly on bin `k` gives
//!    `A_k = A`.
//!
//! With the rectangular window Parseval's theorem reads
//! `mean((x − x̄)²) = A_0² + Σ_{0<k<N/2} A_k²/2 + A_{N/2}²`.
//!
//! **Frequency units.** With `frequency_scale = 1` the frequencies are in cycles per unit of
//! the sample interval's time unit. For a rotor simulated in the non-dimensional time
//! `τ = ωt` (one revolution = 2π), sampled every `Δτ`, `frequency_scale = 2π` expresses the
//! frequency in multiples of the spin frequency: `f_k = 2π·k/(NΔτ)` (so synchronous whirl
//! is at 1, half-frequency oil whirl near 0.5). `unit` names the resulting unit for labels
//! (`"× spin"`, `"Hz"`).
//!
//! ```
//! use gearwhirl::analysis::spectrum::{amplitude_spectrum, dominant_peaks, Window};
//! use std::f64::consts::TAU;
//!
//! // 32 revolutions of a rotor in τ = ωt, 64 samples per revolution: synchronous whirl of
//! // amplitude 1 plus half-frequency whirl of amplitude 0.3.
//! let dtau = TAU / 64.0;
//! let x: Vec<f64> = (0..64 * 32)
//!     .map(|i| (i as f64 * dtau).cos() + 0.3 * (0.5 * i as f64 * dtau).cos())
//!     .collect();
//! let s = amplitude_spectrum(&x, dtau, Window::Hann, TAU, "× spin").unwrap();
//! let peaks = dominant_peaks(&s, 2, 0.05);
//! assert!((peaks[0].frequency - 1.0).abs() < 1e-12 && (peaks[0].amplitude - 1.0).abs() < 1e-12);
//! assert!((peaks[1].frequency - 0.5).abs() < 1e-12 && (peaks[1].amplitude - 0.3).abs() < 1e-12);
//! ```

use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use std::f64::consts::TAU;

/// The taper applied before the transform.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Window {
    /// Periodic Hann window `½(1 − cos(2πn/N))`: low leakage, main lobe four bins wide.
    #[default]
    Hann,
    /// No taper: exact Parseval, strong leakage off-bin.
    Rectangular,
}

impl Window {
    /// The window's value at sample `n` of `len`.
    #[inline]
    pub fn weight(self, n: usize, len: usize) -> f64 {
        match self {
            Window::Hann => 0.5 * (1.0 - (TAU * n as f64 / len as f64).cos()),
            Window::Rectangular => 1.0,
        }
    }

    /// A short label (`hann`, `rectangular`).
    pub fn label(self) -> &'static str {
        match self {
            Window::Hann => "hann",
            Window::Rectangular => "rectangular",
        }
    }
}

/// A one-sided amplitude spectrum with the settings that produced it.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies `frequency_scale·k/(NΔ)`, `k = 0 … ⌊N/2⌋`.
    pub frequency: Vec<f64>,
    /// Amplitude at each frequency (a sinusoid of amplitude A on a bin gives A).
    pub amplitude: Vec<f64>,
    /// The window applied.
    pub window: Window,
    /// The sample interval Δ of the signal.
    pub sample_interval: f64,
    /// The unit of [`Self::frequency`], as given by the caller.
    pub frequency_unit: String,
    /// The factor applied to `k/(NΔ)` to get [`Self::frequency`].
    pub frequency_scale: f64,
    /// The mean removed from the signal before the transform.
    pub mean: f64,
    /// Number of samples N.
    pub samples: usize,
}

impl Spectrum {
    /// Frequency resolution (bin spacing), in [`Self::frequency_unit`].
    pub fn resolution(&self) -> f64 {
        self.frequency_scale / (self.samples as f64 * self.sample_interval)
    }

    /// Number of bins (`⌊N/2⌋ + 1`).
    pub fn len(&self) -> usize {
        self.amplitude.len()
    }

    /// `true` when there are no bins (never, for a spectrum that was computed).
    pub fn is_empty(&self) -> bool {
        self.amplitude.is_empty()
    }
}

/// Why a spectrum could not be computed; each variant names the input and its value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpectrumError {
    /// No samples.
    #[error("signal is empty")]
    EmptySignal,
    /// Too few samples for a meaningful one-sided spectrum.
    #[error("signal has {len} samples; at least {min} are needed")]
    TooFewSamples {
        /// Samples given.
        len: usize,
        /// Samples needed.
        min: usize,
    },
    /// A sample is NaN or infinite.
    #[error("signal[{index}] = {value} is not finite")]
    NonFiniteSample {
        /// Index of the sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// The sample interval is not a positive finite number.
    #[error("sample_interval = {value} must be positive and finite")]
    InvalidSampleInterval {
        /// The value given.
        value: f64,
    },
    /// The frequency scale is not a positive finite number.
    #[error("frequency_scale = {value} must be positive and finite")]
    InvalidFrequencyScale {
        /// The value given.
        value: f64,
    },
}

/// Fewest samples accepted by [`amplitude_spectrum`].
pub const MIN_SAMPLES: usize = 4;

/// The one-sided amplitude spectrum of `signal` sampled every `sample_interval`, windowed by
/// `window`, with the mean removed, frequencies multiplied by `frequency_scale` and labelled
/// `unit` (see the module documentation for the normalisation and the units).
///
/// Allocates the FFT plan and one complex buffer per call.
pub fn amplitude_spectrum(
    signal: &[f64],
    sample_interval: f64,
    window: Window,
    frequency_scale: f64,
    unit: &str,
) -> Result<Spectrum, SpectrumError> {
    if signal.is_empty() {
        return Err(SpectrumError::EmptySignal);
    }
    if signal.len() < MIN_SAMPLES {
        return Err(SpectrumError::TooFewSamples {
            len: signal.len(),
            min: MIN_SAMPLES,
        });
    }
    if let Some((index, &value)) = signal.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(SpectrumError::NonFiniteSample { index, value });
    }
    if !(sample_interval.is_finite() && sample_interval > 0.0) {
        return Err(SpectrumError::InvalidSampleInterval {
            value: sample_interval,
        });
    }
    if !(frequency_scale.is_finite() && frequency_scale > 0.0) {
        return Err(SpectrumError::InvalidFrequencyScale {
            value: frequency_scale,
        });
    }

    let n = signal.len();
    let mean = signal.iter().sum::<f64>() / n as f64;
    let mut window_sum = 0.0;
    let mut buffer: Vec<Complex<f64>> = signal
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            let w = window.weight(i, n);
            window_sum += w;
            Complex::new(w * (v - mean), 0.0)
        })
        .collect();
    FftPlanner::<f64>::new()
        .plan_fft_forward(n)
        .process(&mut buffer);

    let bins = n / 2 + 1;
    let df = frequency_scale / (n as f64 * sample_interval);
    let frequency = (0..bins).map(|k| k as f64 * df).collect();
    let amplitude = (0..bins)
        .map(|k| {
            let single = k == 0 || (n.is_multiple_of(2) && k == n / 2);
            let factor = if single { 1.0 } else { 2.0 };
            factor * buffer[k].norm() / window_sum
        })
        .collect();
    Ok(Spectrum {
        frequency,
        amplitude,
        window,
        sample_interval,
        frequency_unit: unit.to_owned(),
        frequency_scale,
        mean,
        samples: n,
    })
}

/// A local maximum of a spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Bin index.
    pub index: usize,
    /// Bin frequency.
    pub frequency: f64,
    /// Bin amplitude.
    pub amplitude: f64,
}

/// The (at most) `n` highest local maxima of `spectrum`, highest first, with amplitude at
/// least `min_rel_height` times the highest amplitude.
///
/// A local maximum is a bin not lower than its left neighbour and higher than its right one
/// (so a flat top counts once, at its left end); the last bin needs only to be not lower than
/// its left neighbour. The DC bin is skipped (the mean was removed). `min_rel_height` is
/// clamped into [0, 1] (NaN counts as 0).
pub fn dominant_peaks(spectrum: &Spectrum, n: usize, min_rel_height: f64) -> Vec<Peak> {
    let a = &spectrum.amplitude;
    let len = a.len();
    if n == 0 || len < 2 {
        return Vec::new();
    }
    let rel = if min_rel_height.is_nan() {
        0.0
    } else {
        min_rel_height.clamp(0.0, 1.0)
    };
    let highest = a[1..].iter().copied().fold(0.0, f64::max);
    let threshold = rel * highest;
    let mut peaks: Vec<Peak> = (1..len)
        .filter(|&k| {
            let left_ok = a[k] >= a[k - 1];
            let right_ok = k + 1 == len || a[k] > a[k + 1];
            left_ok && right_ok && a[k] > 0.0 && a[k] >= threshold
        })
        .map(|k| Peak {
            index: k,
            frequency: spectrum.frequency[k],
            amplitude: a[k],
        })
        .collect();
    peaks.sort_by(|p, q| {
        q.amplitude
            .total_cmp(&p.amplitude)
            .then(p.index.cmp(&q.index))
    });
    peaks.truncate(n);
    peaks
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On-bin amplitude: with the periodic Hann or rectangular window a sinusoid exactly on
    /// a bin is reproduced exactly in exact arithmetic; the FFT of N = 1024 points sums ~N
    /// terms of size ~A, so rounding is ~ε·log₂N·A ≈ 1e-14·A. 1e-12 (asked) holds easily.
    const ON_BIN_TOLERANCE: f64 = 1e-12;

    /// Parseval identity for the rectangular window: both sides are sums of N squares, so
    /// the relative difference is rounding (~1e-15); 1e-12 relative.
    const PARSEVAL_RELATIVE_TOLERANCE: f64 = 1e-12;

    fn sine(n: usize, dt: f64, amplitude: f64, frequency: f64, phase: f64) -> Vec<f64> {
        (0..n)
            .map(|i| amplitude * (TAU * frequency * i as f64 * dt + phase).sin())
            .collect()
    }

    /// Oracle: a sinusoid of amplitude 2 on bin 37 of 1024 (plus an offset of 5, removed)
    /// gives a peak of 2 at `37/(NΔ)`, for both windows; all bins away from the main lobe
    /// are at rounding level.
    #[test]
    fn on_bin_sine_has_exact_amplitude() {
        let (n, dt, k) = (1024usize, 0.01, 37usize);
        let f = k as f64 / (n as f64 * dt);
        let signal: Vec<f64> = sine(n, dt, 2.0, f, 0.3).iter().map(|v| v + 5.0).collect();
        for window in [Window::Hann, Window::Rectangular] {
            let s = amplitude_spectrum(&signal, dt, window, 1.0, "Hz").unwrap();
            assert_eq!(s.len(), n / 2 + 1);
            assert!((s.mean - 5.0).abs() < 1e-12);
            let peaks = dominant_peaks(&s, 1, 0.0);
            assert_eq!(peaks[0].index, k);
            assert!((peaks[0].frequency - f).abs() < 1e-12 * f);
            let err = (s.amplitude[k] - 2.0).abs();
            eprintln!("{window:?}: |A - 2| = {err:.3e}");
            assert!(err < ON_BIN_TOLERANCE, "{window:?}: {}", s.amplitude[k]);
            let lobe = if window == Window::Hann { 1 } else { 0 };
            let far = s
                .amplitude
                .iter()
                .enumerate()
                .filter(|(i, _)| i.abs_diff(k) > lobe)
                .map(|(_, a)| *a)
                .fold(0.0, f64::max);
            assert!(far < 1e-12, "{window:?}: leakage {far}");
        }
    }

    /// Oracle: the frequency scale for a rotor in τ = ωt: 64 revolutions sampled 128 times
    /// each, with components at 1× and 0.5× spin, appear at exactly 1 and 0.5 "× spin".
    #[test]
    fn frequency_in_multiples_of_spin() {
        let per_rev = 128usize;
        let revs = 64usize;
        let n = per_rev * revs;
        let dtau = TAU / per_rev as f64;
        let signal: Vec<f64> = (0..n)
            .map(|i| {
                let tau = i as f64 * dtau;
                tau.cos() + 0.4 * (0.5 * tau).sin()
            })
            .collect();
        let s = amplitude_spectrum(&signal, dtau, Window::Hann, TAU, "× spin").unwrap();
        assert!((s.resolution() - 1.0 / revs as f64).abs() < 1e-15);
        let peaks = dominant_peaks(&s, 2, 0.1);
        assert_eq!(peaks.len(), 2);
        assert!((peaks[0].frequency - 1.0).abs() < 1e-12);
        assert!((peaks[0].amplitude - 1.0).abs() < ON_BIN_TOLERANCE);
        assert!((peaks[1].frequency - 0.5).abs() < 1e-12);
        assert!((peaks[1].amplitude - 0.4).abs() < ON_BIN_TOLERANCE);
        assert_eq!(s.frequency_unit, "× spin");
    }

    /// Oracle: two sinusoids (amplitudes 1.5 and 0.6, one off-bin) are the two dominant peaks,
    /// in order, at their bins; a 1 % threshold keeps Hann sidelobes out; `n` truncates.
    #[test]
    fn two_sines_are_found() {
        let (n, dt) = (2000usize, 1e-3);
        let f1 = 50.0; // on bin 100
        let f2 = 123.4; // between bins 246 and 247
        let signal: Vec<f64> = sine(n, dt, 1.5, f1, 0.0)
            .iter()
            .zip(sine(n, dt, 0.6, f2, 1.0))
            .map(|(a, b)| a + b)
            .collect();
        let s = amplitude_spectrum(&signal, dt, Window::default(), 1.0, "Hz").unwrap();
        let peaks = dominant_peaks(&s, 5, 0.01);
        assert_eq!(peaks.len(), 2, "{peaks:?}");
        assert!((peaks[0].frequency - f1).abs() < 1e-9);
        // The off-bin sine leaks into bin 100 through Hann sidelobes, ~0.6/(π·147³) ≈ 6e-8.
        assert!((peaks[0].amplitude - 1.5).abs() < 1e-6);
        assert!((peaks[1].frequency - f2).abs() <= 0.5 * s.resolution());
        // Off-bin: Hann scalloping loss is at most 1.42 dB (factor 0.85).
        assert!(peaks[1].amplitude > 0.6 * 0.84 && peaks[1].amplitude <= 0.6);
        assert_eq!(dominant_peaks(&s, 1, 0.0).len(), 1);
        assert!(dominant_peaks(&s, 0, 0.0).is_empty());
    }

    /// Oracle: Parseval's theorem for the rectangular window on a pseudo-random signal of
    /// even and odd length, to `PARSEVAL_RELATIVE_TOLERANCE`.
    #[test]
    fn parseval_rectangular() {
        for n in [1000usize, 999] {
            let mut state = 12345u64;
            let signal: Vec<f64> = (0..n)
                .map(|_| {
                    state = state
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    (state >> 11) as f64 / (1u64 << 53) as f64 - 0.3
                })
                .collect();
            let s = amplitude_spectrum(&signal, 0.5, Window::Rectangular, 1.0, "Hz").unwrap();
            let mean = signal.iter().sum::<f64>() / n as f64;
            let power: f64 = signal.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
            let bins = s.len();
            let mut from_spectrum = s.amplitude[0].powi(2);
            for k in 1..bins {
                let single = n % 2 == 0 && k == n / 2;
                from_spectrum += if single {
                    s.amplitude[k].powi(2)
                } else {
                    0.5 * s.amplitude[k].powi(2)
                };
            }
            let rel = (from_spectrum - power).abs() / power;
            eprintln!("parseval n = {n}: relative difference {rel:.3e}");
            assert!(rel < PARSEVAL_RELATIVE_TOLERANCE);
        }
    }

    /// Oracle: the documented error conditions, each naming the input and the value.
    #[test]
    fn invalid_input_is_rejected() {
        let ok = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(
            amplitude_spectrum(&[], 1.0, Window::Hann, 1.0, ""),
            Err(SpectrumError::EmptySignal)
        );
        assert_eq!(
            amplitude_spectrum(&ok[..3], 1.0, Window::Hann, 1.0, ""),
            Err(SpectrumError::TooFewSamples { len: 3, min: 4 })
        );
        let mut bad = ok;
        bad[2] = f64::NAN;
        let e = amplitude_spectrum(&bad, 1.0, Window::Hann, 1.0, "").unwrap_err();
        assert!(matches!(e, SpectrumError::NonFiniteSample { index: 2, value } if value.is_nan()));
        assert!(e.to_string().contains("signal[2] = NaN"));
        bad[2] = f64::INFINITY;
        assert!(matches!(
            amplitude_spectrum(&bad, 1.0, Window::Hann, 1.0, ""),
            Err(SpectrumError::NonFiniteSample { index: 2, .. })
        ));
        for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = amplitude_spectrum(&ok, dt, Window::Hann, 1.0, "").unwrap_err();
            assert!(matches!(e, SpectrumError::InvalidSampleInterval { .. }));
            assert!(e.to_string().starts_with("sample_interval = "));
        }
        assert!(matches!(
            amplitude_spectrum(&ok, 1.0, Window::Hann, 0.0, ""),
            Err(SpectrumError::InvalidFrequencyScale { .. })
        ));
        assert!(amplitude_spectrum(&ok[..4], 1.0, Window::Hann, 1.0, "").is_ok());
    }
}
