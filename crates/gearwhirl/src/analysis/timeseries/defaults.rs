//! The default delay and Theiler window of a series, chosen by where the series comes from.
//!
//! | default | measured series ([`SeriesOrigin::Measured`]) | signal of a simulated model ([`SeriesOrigin::Model`]) |
//! |---|---|---|
//! | delay τ | the smaller of the first minimum of the average mutual information and the autocorrelation delay | the autocorrelation delay: first zero of the ACF, else its first 1/e crossing (seed 000 §7.5) |
//! | Theiler window w | one mean period, `⌈1/f̄⌉` from the spectral mean frequency ([`TheilerWindow::MeanPeriod`], reference-values §6) | one revolution, `⌈steps_per_revolution / every⌉` samples (seed 000 §7.5, reference-values §6) |
//!
//! **Why two rules.** A measured series carries no clock of its own, so the window and the
//! delay must come from the data. For the delay the smaller of the two classic rules guards
//! each one's failure: the ACF zero of a flow can be many correlation times late (Lorenz x at
//! dt = 0.01: 318 samples against 20 for the AMI), and the AMI of a map decays at once, so its
//! "first minimum" is noise (Hénon: 18 against 1). A rotor signal has a clock, the
//! revolution, and a component at the mesh frequency (z_p = 20 times the spin): that
//! component dominates the spectral mean frequency, so the mean period (97–276 samples for
//! x_b, x_g, x_r at s = 0.33, 600 samples per revolution) excludes far less than the
//! revolution over which the orbit repeats its large-scale motion, and the AMI's first minimum
//! falls near a quarter mesh period. The spec asks for one revolution as the window and the
//! ACF delay for the model signals, so those are their defaults.
//!
//! **Cost.** The autocorrelation is one FFT (`O(N log N)`). The AMI is evaluated lag after
//! lag and only up to one lag past the ACF delay ([`first_minimum_of_mutual_information`]):
//! a minimum beyond the ACF delay could not be the smaller of the two anyway, so the result
//! is that of the full curve, in `O(N·min(k_AMI, k_ACF))` instead of `O(N·N/10)`.

use super::delay::{
    delay_from_autocorrelation, first_minimum_of_mutual_information, HistogramBins,
};
use super::{TheilerWindow, TimeSeriesError};
use std::fmt;

/// The lags searched for the delay: `N / DEFAULT_MAX_LAG_DIVISOR`, clamped to
/// `2 ..= DEFAULT_MAX_LAG_CAP` (a tenth of the record: a delay longer than that leaves too
/// few vectors for the estimators).
pub const DEFAULT_MAX_LAG_DIVISOR: usize = 10;
/// Upper limit of the lags searched for the delay.
pub const DEFAULT_MAX_LAG_CAP: usize = 20_000;

/// The largest lag searched for the default delay of a series of `len` samples.
pub fn default_max_lag(len: usize) -> usize {
    (len / DEFAULT_MAX_LAG_DIVISOR).clamp(2, DEFAULT_MAX_LAG_CAP)
}

/// Where a series comes from, which decides its default delay and Theiler window.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesOrigin {
    /// A measured (or imported) series: data-driven rules.
    Measured,
    /// A signal of a simulated rotor model, sampled this many times per revolution.
    Model {
        /// Samples per revolution (≥ 1).
        samples_per_revolution: usize,
    },
}

impl SeriesOrigin {
    /// A model signal recorded every `every` output steps of a run with
    /// `steps_per_revolution` output steps per revolution: `⌈steps_per_revolution / every⌉`
    /// samples per revolution (rounded up, so the window covers at least a revolution).
    pub fn model(steps_per_revolution: u32, every: u64) -> Self {
        let every = every.max(1);
        SeriesOrigin::Model {
            samples_per_revolution: (steps_per_revolution as u64).div_ceil(every).max(1) as usize,
        }
    }
}

/// Which rule chose a delay.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DelayRule {
    /// Given by the caller.
    Given,
    /// The first minimum of the average mutual information (measured series, smaller than
    /// the autocorrelation delay).
    MutualInformationFirstMinimum,
    /// The first zero of the autocorrelation.
    AutocorrelationFirstZero,
    /// The first 1/e crossing of the autocorrelation (no zero within the lags searched).
    AutocorrelationOneOverE,
    /// One sample: the autocorrelation crosses neither 0 nor 1/e within the lags searched.
    NoCrossingOneSample,
}

impl fmt::Display for DelayRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            DelayRule::Given => "given",
            DelayRule::MutualInformationFirstMinimum => "first minimum of the mutual information",
            DelayRule::AutocorrelationFirstZero => "first zero of the autocorrelation",
            DelayRule::AutocorrelationOneOverE => "first 1/e crossing of the autocorrelation",
            DelayRule::NoCrossingOneSample => {
                "1 sample (the autocorrelation crosses neither 0 nor 1/e)"
            }
        })
    }
}

/// A default delay with the rule that chose it and the quantities it was chosen from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DelayChoice {
    /// The delay in samples (≥ 1).
    pub delay: usize,
    /// The rule that chose it.
    pub rule: DelayRule,
    /// The series' origin.
    pub origin: SeriesOrigin,
    /// The largest lag searched.
    pub max_lag: usize,
    /// First lag with ACF ≤ 0.
    pub autocorrelation_first_zero: Option<usize>,
    /// First lag with ACF ≤ 1/e.
    pub autocorrelation_first_one_over_e: Option<usize>,
    /// The first minimum of the mutual information, when it was searched (measured series)
    /// and lies at or before the autocorrelation delay.
    pub mutual_information_first_minimum: Option<usize>,
}

/// The default delay of `series` from `origin` (see the module documentation).
///
/// Errors: the series checks, and a series of fewer than 4 samples (no lag to search).
pub fn default_delay(series: &[f64], origin: SeriesOrigin) -> Result<DelayChoice, TimeSeriesError> {
    let max_lag = default_max_lag(series.len());
    let a = delay_from_autocorrelation(series, max_lag)?;
    let (acf, acf_rule) = match (a.first_zero, a.first_one_over_e) {
        (Some(z), _) => (z.max(1), DelayRule::AutocorrelationFirstZero),
        (None, Some(e)) => (e.max(1), DelayRule::AutocorrelationOneOverE),
        (None, None) => (1, DelayRule::NoCrossingOneSample),
    };
    let mut choice = DelayChoice {
        delay: acf,
        rule: acf_rule,
        origin,
        max_lag,
        autocorrelation_first_zero: a.first_zero,
        autocorrelation_first_one_over_e: a.first_one_over_e,
        mutual_information_first_minimum: None,
    };
    if origin == SeriesOrigin::Measured {
        // A minimum after the ACF delay cannot win: search one lag past it (the minimum at
        // k needs I(k + 1)).
        let limit = max_lag.min(acf + 1);
        let ami = first_minimum_of_mutual_information(series, limit, HistogramBins::Sturges)?;
        choice.mutual_information_first_minimum = ami;
        if let Some(k) = ami.filter(|&k| k >= 1 && k < acf) {
            choice.delay = k;
            choice.rule = DelayRule::MutualInformationFirstMinimum;
        }
    }
    Ok(choice)
}

/// Which rule chose a Theiler window.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TheilerRule {
    /// Given by the caller.
    Given,
    /// One mean period from the spectral mean frequency (measured series).
    MeanPeriod,
    /// One revolution (model signal).
    OneRevolution,
}

impl fmt::Display for TheilerRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            TheilerRule::Given => "given",
            TheilerRule::MeanPeriod => "one mean period (spectral mean frequency)",
            TheilerRule::OneRevolution => "one revolution",
        })
    }
}

/// A default Theiler window with the rule that chose it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TheilerChoice {
    /// The window (resolved against the series by the estimators).
    pub window: TheilerWindow,
    /// The rule.
    pub rule: TheilerRule,
}

/// The default Theiler window for a series from `origin` (see the module documentation).
pub fn default_theiler(origin: SeriesOrigin) -> TheilerChoice {
    match origin {
        SeriesOrigin::Measured => TheilerChoice {
            window: TheilerWindow::MeanPeriod,
            rule: TheilerRule::MeanPeriod,
        },
        SeriesOrigin::Model {
            samples_per_revolution,
        } => TheilerChoice {
            window: TheilerWindow::Fixed(samples_per_revolution),
            rule: TheilerRule::OneRevolution,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::super::delay::average_mutual_information;
    use super::super::testdata::{henon_x, lorenz_x, sine};
    use super::*;

    /// Oracle: the definition (module documentation): a measured series takes the smaller
    /// of the full-curve AMI minimum and the ACF delay, exactly as computed by
    /// `average_mutual_information` and `delay_from_autocorrelation` over all lags; Lorenz x
    /// takes the AMI minimum (its ACF zero is ~300 samples late), Hénon the ACF delay (1).
    #[test]
    fn measured_delay_is_the_smaller_rule() {
        for (x, want_rule) in [
            (lorenz_x(20_000), DelayRule::MutualInformationFirstMinimum),
            (henon_x(5000), DelayRule::AutocorrelationFirstZero),
        ] {
            let c = default_delay(&x, SeriesOrigin::Measured).unwrap();
            let max_lag = default_max_lag(x.len());
            let full = average_mutual_information(&x, max_lag, HistogramBins::Sturges).unwrap();
            let acf = delay_from_autocorrelation(&x, max_lag).unwrap();
            let acf_delay = acf.first_zero.or(acf.first_one_over_e).unwrap_or(1).max(1);
            let want = match full.first_minimum {
                Some(k) if k >= 1 => k.min(acf_delay),
                _ => acf_delay,
            };
            eprintln!("{c:?}");
            assert_eq!(c.delay, want);
            assert_eq!(c.rule, want_rule);
        }
    }

    /// Oracle: the definition: a model signal takes the ACF's first zero (a sine of period
    /// P: P/4 rounded up, 26 for P = 100.7) whatever the AMI says, and one revolution of
    /// window: ⌈600/1⌉ = 600 and ⌈600/7⌉ = 86 samples.
    #[test]
    fn model_signal_defaults() {
        let origin = SeriesOrigin::model(600, 1);
        assert_eq!(
            origin,
            SeriesOrigin::Model {
                samples_per_revolution: 600
            }
        );
        let c = default_delay(&sine(5000, 100.7), origin).unwrap();
        assert_eq!(
            (c.delay, c.rule, c.mutual_information_first_minimum),
            (26, DelayRule::AutocorrelationFirstZero, None)
        );
        let t = default_theiler(origin);
        assert_eq!(
            (t.window, t.rule),
            (TheilerWindow::Fixed(600), TheilerRule::OneRevolution)
        );
        assert_eq!(
            default_theiler(SeriesOrigin::model(600, 7)).window,
            TheilerWindow::Fixed(86)
        );
        assert_eq!(
            default_theiler(SeriesOrigin::Measured).window,
            TheilerWindow::MeanPeriod
        );
    }
}
