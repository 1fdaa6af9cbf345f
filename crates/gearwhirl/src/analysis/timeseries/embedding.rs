//! Choosing the embedding dimension m: false nearest neighbours (Kennel), Cao's E1/E2,
//! and Smith's record-length criterion.
//!
//! - **False nearest neighbours** (Kennel, Brown & Abarbanel, *Phys. Rev. A* 45 (1992)
//!   3403). In dimension d, each delay vector `X_i` (those with `i + dτ < N`, so the next
//!   coordinate exists) gets its nearest neighbour `X_j` outside the Theiler window
//!   (Euclidean distance `R_d`, k-d tree). The neighbour is false when either
//!   1. `|u_{i+dτ} − u_{j+dτ}| > R_tol · R_d` ([`FnnConfig::distance_ratio`], Kennel's
//!      `R_tol = 10`), or
//!   2. `√(R_d² + (u_{i+dτ} − u_{j+dτ})²) > A_tol · R_A` with `R_A` the standard deviation
//!      of the series ([`FnnConfig::attractor_ratio`], Kennel's `A_tol = 2`).
//!
//!   The suggested dimension is the smallest d whose fraction of false neighbours is at most
//!   [`FnnConfig::fraction_threshold`] (1 %).
//! - **Cao** (*Physica D* 110 (1997) 43), maximum norm. With `n(i, d)` the nearest
//!   neighbour of `X_i` in dimension d, `a(i, d) = ‖X_i − X_n‖_{d+1} / ‖X_i − X_n‖_d`,
//!   `E(d)` its mean and `E1(d) = E(d+1)/E(d)`; `E*(d)` is the mean of
//!   `|u_{i+dτ} − u_{n+dτ}|` and `E2(d) = E*(d+1)/E*(d)`. E1 stops changing once d is large
//!   enough; the suggested dimension is the smallest d with `E1(d) ≥`
//!   [`CaoConfig::e1_saturation`] (0.9). For a stochastic series `E2(d) ≈ 1` for every d,
//!   reported as [`EmbeddingWarning::LooksStochastic`].
//!
//! Both skip exact repeats: the neighbour is the nearest *distinct* delay vector.
//! - **Smith's criterion** (L. A. Smith, *Phys. Lett. A* 133 (1988) 283; seed 000 §7.5):
//!   estimating a dimension D needs about `N ≥ 42^M` points, with M the integer part of D.
//!   [`smith_criterion`] evaluates it for a dimension estimate D (the correlation dimension
//!   reports it with `M = ⌊D₂⌋`). For a suggested embedding dimension m,
//!   [`smith_criterion_for_embedding`] is the one place that decides M: `M = m − 1` (a delay
//!   embedding of an attractor of dimension D needs m > D, so `⌊D⌋ ≤ m − 1` and `42^{m−1}`
//!   points always suffice). The embedding results carry it
//!   ([`FalseNearestNeighbours::smith`], [`CaoEmbedding::smith`]) and warn when it is not
//!   met; callers report those, they do not recompute M.

use super::neighbours::KdTree;
use super::{
    check_embedding, delay_vectors, validate_series, Metric, TheilerWindow, TimeSeriesError,
};
use rayon::prelude::*;
use std::fmt;

/// The base of Smith's criterion `N ≥ 42^M`.
pub const SMITH_BASE: f64 = 42.0;

/// Smith's record-length criterion for a dimension estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmithCriterion {
    /// M, the integer part of the dimension.
    pub integer_dimension: usize,
    /// `42^M` (as a float: it overflows integers quickly).
    pub required_samples: f64,
    /// The record length `N`.
    pub samples: usize,
    /// `N ≥ 42^M`.
    pub met: bool,
}

/// Smith's criterion for estimating a dimension `dimension` from `samples` points
/// (`dimension` is clamped to ≥ 0).
pub fn smith_criterion(samples: usize, dimension: f64) -> SmithCriterion {
    let m = if dimension.is_finite() && dimension > 0.0 {
        dimension.floor() as usize
    } else {
        0
    };
    let required = SMITH_BASE.powi(m as i32);
    SmithCriterion {
        integer_dimension: m,
        required_samples: required,
        samples,
        met: samples as f64 >= required,
    }
}

/// Smith's criterion for a suggested embedding dimension `embedding` (m ≥ 1) from
/// `samples` points: `M = m − 1` (see the module documentation). This is the only rule
/// for M used with an embedding dimension; m = 0 is treated as m = 1 (M = 0).
pub fn smith_criterion_for_embedding(samples: usize, embedding: usize) -> SmithCriterion {
    smith_criterion(samples, embedding.saturating_sub(1) as f64)
}

/// Caveats attached to an embedding-dimension result.
#[derive(Debug, Clone, PartialEq)]
pub enum EmbeddingWarning {
    /// No dimension up to the maximum met the criterion.
    NoDimensionFound {
        /// The largest dimension tried.
        max_dimension: usize,
    },
    /// The record is shorter than Smith's `42^{m−1}` for the suggested m
    /// ([`smith_criterion_for_embedding`]).
    SmithCriterionNotMet(SmithCriterion),
    /// Cao's `E2(d)` stays within [`CaoConfig::e2_stochastic_band`] of 1 for every d: the
    /// series looks stochastic rather than deterministic.
    LooksStochastic,
}

impl fmt::Display for EmbeddingWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EmbeddingWarning::NoDimensionFound { max_dimension } => write!(
                f,
                "no embedding dimension up to {max_dimension} met the criterion"
            ),
            EmbeddingWarning::SmithCriterionNotMet(s) => write!(
                f,
                "Smith's criterion: {} samples < 42^{} = {:.0}",
                s.samples, s.integer_dimension, s.required_samples
            ),
            EmbeddingWarning::LooksStochastic => {
                write!(
                    f,
                    "Cao's E2 ≈ 1 at every dimension: the series looks stochastic"
                )
            }
        }
    }
}

/// Settings of the false-nearest-neighbour test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FnnConfig {
    /// Largest dimension tested (≥ 1).
    pub max_dimension: usize,
    /// Delay τ (≥ 1).
    pub delay: usize,
    /// Theiler window for the neighbour search.
    pub theiler: TheilerWindow,
    /// Kennel's `R_tol` (criterion 1): 10.
    pub distance_ratio: f64,
    /// Kennel's `A_tol` (criterion 2): 2.
    pub attractor_ratio: f64,
    /// The suggested dimension is the first with a false fraction at most this: 0.01.
    pub fraction_threshold: f64,
}

impl FnnConfig {
    /// Dimensions 1 … `max_dimension` at delay `delay`, Kennel's thresholds, one mean
    /// period of Theiler window.
    pub fn new(max_dimension: usize, delay: usize) -> Self {
        FnnConfig {
            max_dimension,
            delay,
            theiler: TheilerWindow::default(),
            distance_ratio: 10.0,
            attractor_ratio: 2.0,
            fraction_threshold: 0.01,
        }
    }
}

/// The false-nearest-neighbour fractions per dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct FalseNearestNeighbours {
    /// The dimensions d = 1 … max.
    pub dimensions: Vec<usize>,
    /// Fraction of false neighbours by either criterion.
    pub fraction: Vec<f64>,
    /// Fraction false by criterion 1 (distance ratio) alone.
    pub fraction_distance: Vec<f64>,
    /// Fraction false by criterion 2 (attractor size) alone.
    pub fraction_attractor: Vec<f64>,
    /// The smallest d with `fraction ≤ fraction_threshold`.
    pub suggested: Option<usize>,
    /// Smith's criterion for the suggested dimension ([`smith_criterion_for_embedding`]).
    pub smith: Option<SmithCriterion>,
    /// Theiler window used.
    pub theiler: usize,
    /// Settings.
    pub config: FnnConfig,
    /// Caveats.
    pub warnings: Vec<EmbeddingWarning>,
}

/// Common checks: returns the resolved Theiler window and the series' sd.
fn prepare(
    series: &[f64],
    max_dimension: usize,
    delay: usize,
    theiler: TheilerWindow,
    what: &str,
) -> Result<(usize, f64), TimeSeriesError> {
    let stats = validate_series(series)?;
    check_embedding(max_dimension, delay)?;
    let w = theiler.resolve(series)?;
    // Dimension max_dimension needs its next coordinate: N − max·τ vectors, each with an
    // admissible neighbour (at least w + 2 of them).
    let n = series
        .len()
        .saturating_sub(max_dimension.saturating_mul(delay));
    if n < w.saturating_add(2) {
        let required = max_dimension
            .saturating_mul(delay)
            .saturating_add(w)
            .saturating_add(2);
        return Err(TimeSeriesError::too_short(
            format!("{what} up to m = {max_dimension} with τ = {delay} and Theiler window {w}"),
            series.len(),
            required,
        ));
    }
    Ok((w, stats.sd))
}

fn no_neighbours(what: &'static str) -> TimeSeriesError {
    TimeSeriesError::NoNeighbours {
        what,
        reason: "every other vector is inside the Theiler window or a repeat",
    }
}

/// Nearest admissible neighbours in dimension `d` of the first `n` delay vectors, with
/// their squared distance (in parallel; collected by index). Exact repeats (distance 0)
/// are skipped: the neighbour is the nearest distinct vector, as Cao (1997) prescribes.
fn nearest_neighbours(
    series: &[f64],
    d: usize,
    delay: usize,
    n: usize,
    w: usize,
    metric: Metric,
) -> Vec<Option<(usize, f64)>> {
    let pts = delay_vectors(series, d, delay, n);
    let tree = KdTree::new(&pts, d, metric);
    (0..n)
        .into_par_iter()
        .map(|i| tree.nearest(&pts[i * d..(i + 1) * d], 0.0, |j| j.abs_diff(i) <= w))
        .collect()
}

/// The false-nearest-neighbour test (see the module documentation).
///
/// Errors: the series checks; invalid dimension, delay or thresholds; a series shorter
/// than `max·τ + w + 2`.
pub fn false_nearest_neighbours(
    series: &[f64],
    config: &FnnConfig,
) -> Result<FalseNearestNeighbours, TimeSeriesError> {
    for (name, v) in [
        ("distance_ratio", config.distance_ratio),
        ("attractor_ratio", config.attractor_ratio),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(TimeSeriesError::invalid(name, v, "finite and > 0"));
        }
    }
    if !(0.0..=1.0).contains(&config.fraction_threshold) {
        return Err(TimeSeriesError::invalid(
            "fraction_threshold",
            config.fraction_threshold,
            "in [0, 1]",
        ));
    }
    let (w, sd) = prepare(
        series,
        config.max_dimension,
        config.delay,
        config.theiler,
        "false nearest neighbours",
    )?;
    let tau = config.delay;
    let mut out = FalseNearestNeighbours {
        dimensions: Vec::new(),
        fraction: Vec::new(),
        fraction_distance: Vec::new(),
        fraction_attractor: Vec::new(),
        suggested: None,
        smith: None,
        theiler: w,
        config: *config,
        warnings: Vec::new(),
    };
    for d in 1..=config.max_dimension {
        let n = series.len() - d * tau;
        let nn = nearest_neighbours(series, d, tau, n, w, Metric::Euclidean);
        let (mut f_any, mut f_dist, mut f_att, mut total) = (0usize, 0usize, 0usize, 0usize);
        for (i, r) in nn.iter().enumerate() {
            let Some((j, r2)) = *r else { continue };
            total += 1;
            let extra = (series[i + d * tau] - series[j + d * tau]).abs();
            let rd = r2.sqrt();
            let c1 = extra > config.distance_ratio * rd;
            let c2 = (r2 + extra * extra).sqrt() > config.attractor_ratio * sd;
            f_dist += c1 as usize;
            f_att += c2 as usize;
            f_any += (c1 || c2) as usize;
        }
        if total == 0 {
            return Err(no_neighbours("false nearest neighbours"));
        }
        let t = total as f64;
        out.dimensions.push(d);
        out.fraction.push(f_any as f64 / t);
        out.fraction_distance.push(f_dist as f64 / t);
        out.fraction_attractor.push(f_att as f64 / t);
    }
    out.suggested = out
        .dimensions
        .iter()
        .zip(&out.fraction)
        .find(|(_, &f)| f <= config.fraction_threshold)
        .map(|(&d, _)| d);
    out.smith = finish_warnings(
        &mut out.warnings,
        out.suggested,
        config.max_dimension,
        series.len(),
    );
    Ok(out)
}

/// The warnings of a suggested dimension, and its Smith criterion.
fn finish_warnings(
    warnings: &mut Vec<EmbeddingWarning>,
    suggested: Option<usize>,
    max_dimension: usize,
    samples: usize,
) -> Option<SmithCriterion> {
    match suggested {
        None => {
            warnings.push(EmbeddingWarning::NoDimensionFound { max_dimension });
            None
        }
        Some(m) => {
            let s = smith_criterion_for_embedding(samples, m);
            if !s.met {
                warnings.push(EmbeddingWarning::SmithCriterionNotMet(s));
            }
            Some(s)
        }
    }
}

/// Settings of Cao's method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaoConfig {
    /// Largest dimension d for which E1(d), E2(d) are computed (≥ 1; E(d+1) is needed).
    pub max_dimension: usize,
    /// Delay τ (≥ 1).
    pub delay: usize,
    /// Theiler window for the neighbour search.
    pub theiler: TheilerWindow,
    /// The suggested dimension is the first d with `E1(d) ≥` this: 0.9 (E1 → 1 once the
    /// embedding unfolds the attractor).
    pub e1_saturation: f64,
    /// The series is flagged stochastic when `|E2(d) − 1| ≤` this for every d: 0.05.
    pub e2_stochastic_band: f64,
}

impl CaoConfig {
    /// Dimensions 1 … `max_dimension` at delay `delay`, thresholds 0.9 and 0.05, one mean
    /// period of Theiler window.
    pub fn new(max_dimension: usize, delay: usize) -> Self {
        CaoConfig {
            max_dimension,
            delay,
            theiler: TheilerWindow::default(),
            e1_saturation: 0.9,
            e2_stochastic_band: 0.05,
        }
    }
}

/// Cao's E1 and E2 per dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct CaoEmbedding {
    /// The dimensions d = 1 … max.
    pub dimensions: Vec<usize>,
    /// `E1(d) = E(d+1)/E(d)`.
    pub e1: Vec<f64>,
    /// `E2(d) = E*(d+1)/E*(d)`.
    pub e2: Vec<f64>,
    /// The smallest d with `E1(d) ≥ e1_saturation`.
    pub suggested: Option<usize>,
    /// Smith's criterion for the suggested dimension ([`smith_criterion_for_embedding`]).
    pub smith: Option<SmithCriterion>,
    /// Theiler window used.
    pub theiler: usize,
    /// Settings.
    pub config: CaoConfig,
    /// Caveats.
    pub warnings: Vec<EmbeddingWarning>,
}

/// Cao's method (see the module documentation).
///
/// Errors: the series checks; invalid dimension, delay or thresholds; a series shorter
/// than `(max + 1)·τ + w + 2`.
pub fn cao_embedding(series: &[f64], config: &CaoConfig) -> Result<CaoEmbedding, TimeSeriesError> {
    for (name, v) in [
        ("e1_saturation", config.e1_saturation),
        ("e2_stochastic_band", config.e2_stochastic_band),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(TimeSeriesError::invalid(name, v, "finite and > 0"));
        }
    }
    let top = config.max_dimension.saturating_add(1);
    let (w, _) = prepare(series, top, config.delay, config.theiler, "Cao's method")?;
    let tau = config.delay;
    // E(d) and E*(d) for d = 1 … max + 1.
    let mut e = Vec::with_capacity(top);
    let mut e_star = Vec::with_capacity(top);
    for d in 1..=top {
        let n = series.len() - d * tau;
        let nn = nearest_neighbours(series, d, tau, n, w, Metric::Maximum);
        let (mut sa, mut sb, mut count) = (0.0, 0.0, 0usize);
        for (i, r) in nn.iter().enumerate() {
            let Some((j, r2)) = *r else { continue };
            let rd = r2.sqrt();
            let extra = (series[i + d * tau] - series[j + d * tau]).abs();
            sa += rd.max(extra) / rd;
            sb += extra;
            count += 1;
        }
        if count == 0 {
            return Err(no_neighbours("Cao's method"));
        }
        let c = count as f64;
        e.push(sa / c);
        e_star.push(sb / c);
    }
    let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { 1.0 };
    let e1: Vec<f64> = (0..config.max_dimension)
        .map(|k| ratio(e[k + 1], e[k]))
        .collect();
    let e2: Vec<f64> = (0..config.max_dimension)
        .map(|k| ratio(e_star[k + 1], e_star[k]))
        .collect();
    let dimensions: Vec<usize> = (1..=config.max_dimension).collect();
    let suggested = dimensions
        .iter()
        .zip(&e1)
        .find(|(_, &v)| v >= config.e1_saturation)
        .map(|(&d, _)| d);
    let mut warnings = Vec::new();
    let smith = finish_warnings(&mut warnings, suggested, config.max_dimension, series.len());
    if e2
        .iter()
        .all(|v| (v - 1.0).abs() <= config.e2_stochastic_band)
    {
        warnings.push(EmbeddingWarning::LooksStochastic);
    }
    Ok(CaoEmbedding {
        dimensions,
        e1,
        e2,
        suggested,
        smith,
        theiler: w,
        config: *config,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::super::testdata::{henon_x, lorenz_x, white_noise};
    use super::*;

    /// Oracle: Kennel et al. (1992) and Cao (1997) both find m = 2 for the Hénon map's x
    /// series (delay 1): its attractor (D ≈ 1.2) is unfolded in the plane (x_n, x_{n+1})
    /// because y_n = b·x_{n−1}. Exact: the suggested dimension is an integer.
    #[test]
    fn henon_needs_two_dimensions() {
        let x = henon_x(5000);
        let cfg = FnnConfig {
            theiler: TheilerWindow::Fixed(0),
            ..FnnConfig::new(5, 1)
        };
        let fnn = false_nearest_neighbours(&x, &cfg).unwrap();
        eprintln!("henon FNN fractions {:?}", fnn.fraction);
        assert_eq!(fnn.suggested, Some(2));
        let cao = cao_embedding(
            &x,
            &CaoConfig {
                theiler: TheilerWindow::Fixed(0),
                ..CaoConfig::new(5, 1)
            },
        )
        .unwrap();
        eprintln!("henon Cao E1 {:?} E2 {:?}", cao.e1, cao.e2);
        assert_eq!(cao.suggested, Some(2));
        assert!(!cao.warnings.contains(&EmbeddingWarning::LooksStochastic));
    }

    /// Oracle: the Lorenz attractor (D ≈ 2.06) is unfolded by m = 3 delay coordinates
    /// (Kennel et al. 1992, Fig. 3: the false fraction drops to ~0 at d = 3).
    #[test]
    fn lorenz_needs_three_dimensions() {
        let x = lorenz_x(10_000);
        let fnn = false_nearest_neighbours(&x, &FnnConfig::new(5, 10)).unwrap();
        eprintln!(
            "lorenz FNN fractions {:?} (w = {})",
            fnn.fraction, fnn.theiler
        );
        assert_eq!(fnn.suggested, Some(3));
    }

    /// Oracle: for independent noise the next coordinate is unpredictable at every d, so
    /// Cao's E2 stays near 1 (Cao 1997, §3) and the series is flagged stochastic.
    #[test]
    fn noise_looks_stochastic_to_cao() {
        let x = white_noise(4000, 5);
        let cao = cao_embedding(&x, &CaoConfig::new(5, 1)).unwrap();
        eprintln!("noise Cao E1 {:?} E2 {:?}", cao.e1, cao.e2);
        assert!(cao.warnings.contains(&EmbeddingWarning::LooksStochastic));
    }

    /// Oracle: Smith's rule with M = m − 1 for a suggested m: a 1500-sample Lorenz record
    /// suggests m = 3 and 1500 < 42² = 1764, so the warning is raised; 60 000 samples meet
    /// it.
    #[test]
    fn smith_warning_on_a_short_record() {
        let x = lorenz_x(1500);
        let fnn = false_nearest_neighbours(&x, &FnnConfig::new(4, 10)).unwrap();
        eprintln!("lorenz 1500: FNN {:?}, {:?}", fnn.fraction, fnn.warnings);
        assert_eq!(fnn.suggested, Some(3));
        assert!(fnn
            .warnings
            .iter()
            .any(|w| matches!(w, EmbeddingWarning::SmithCriterionNotMet(s) if s.required_samples == 1764.0)));
        assert_eq!(fnn.smith, Some(smith_criterion_for_embedding(1500, 3)));
    }

    /// Oracle: Smith's rule N ≥ 42^M, M = ⌊D⌋ for a dimension D and M = m − 1 for an
    /// embedding dimension m (exact arithmetic).
    #[test]
    fn smith_rule() {
        let s = smith_criterion(60_000, 2.05);
        assert_eq!(
            (s.integer_dimension, s.required_samples, s.met),
            (2, 1764.0, true)
        );
        let s = smith_criterion(60_000, 3.5);
        assert_eq!((s.integer_dimension, s.met), (3, false));
        assert!(smith_criterion(10, -1.0).met);
        // For an embedding dimension m the rule is M = m − 1: m = 3 needs 42² = 1764
        // samples (met by 60 000, not by 1500), m = 4 needs 42³ = 74 088.
        let s = smith_criterion_for_embedding(60_000, 3);
        assert_eq!(
            (s.integer_dimension, s.required_samples, s.met),
            (2, 1764.0, true)
        );
        assert!(!smith_criterion_for_embedding(1500, 3).met);
        let s = smith_criterion_for_embedding(60_000, 4);
        assert_eq!(
            (s.integer_dimension, s.required_samples, s.met),
            (3, 74_088.0, false)
        );
        assert_eq!(smith_criterion_for_embedding(5, 1).required_samples, 1.0);
    }

    /// Oracle: the error rules (the required length is max·τ + w + 2).
    #[test]
    fn short_series_names_the_required_length() {
        let x = henon_x(30);
        let cfg = FnnConfig {
            theiler: TheilerWindow::Fixed(5),
            ..FnnConfig::new(5, 5)
        };
        match false_nearest_neighbours(&x, &cfg) {
            Err(TimeSeriesError::TooShort { required, .. }) => assert_eq!(required, 32),
            other => panic!("{other:?}"),
        }
        let bad = FnnConfig {
            distance_ratio: f64::NAN,
            ..FnnConfig::new(3, 1)
        };
        assert!(matches!(
            false_nearest_neighbours(&henon_x(100), &bad),
            Err(TimeSeriesError::InvalidParameter { .. })
        ));
    }
}
