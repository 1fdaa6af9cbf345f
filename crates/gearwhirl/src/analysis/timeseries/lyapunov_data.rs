//! The largest Lyapunov exponent from a time series: Rosenstein's and Kantz's methods.
//!
//! Both follow pairs of initially close delay vectors for `k = 0 … K` steps and average
//! the logarithm of their separation; the slope of that divergence curve in its linear
//! region is λ₁ per sample, and `λ₁ / Δt` per unit time for a sample interval `Δt`.
//!
//! - **Rosenstein** (Rosenstein, Collins & De Luca, *Physica D* 65 (1993) 117): every
//!   delay vector `X_i`, `i < n − K`, is paired with its nearest neighbour `X_j`,
//!   `|i − j| > w`, `j < n − K` (k-d tree, `O(N log N)`), and
//!   `y(k) = ⟨ln ‖X_{i+k} − X_{j+k}‖⟩` over the pairs with a non-zero separation.
//!   Neighbours closer than [`REPEAT_RELATIVE_DISTANCE`] times the standard deviation are
//!   exact repeats of the state (a periodic signal sampled commensurately, up to rounding)
//!   and are skipped in both methods: their separation is rounding noise.
//! - **Kantz** (*Phys. Lett. A* 185 (1994) 77): for reference vectors `X_i` (at most
//!   [`KantzConfig::reference_points`], evenly spaced), all vectors within ε outside the
//!   Theiler window form the neighbourhood `U_i`, and
//!   `S(k) = ⟨ln( (1/|U_i|) Σ_{j∈U_i} ‖X_{i+k} − X_{j+k}‖ )⟩_i` over the references with at
//!   least [`KantzConfig::min_neighbours`] neighbours. The separation is the distance of
//!   the whole delay vectors in the chosen metric (as ChaosTools' `lyapunov_from_data`).
//!   The default ε ([`KantzRadius::Auto`]) is the median, over the references, of the
//!   distance to their 10th admissible nearest neighbour.
//!
//! **Theiler window.** The default is one mean period from the mean frequency of the power
//! spectrum ([`TheilerWindow::MeanPeriod`], nolds' rule): neighbours on the same stretch of
//! trajectory separate linearly, not exponentially, and would bias λ₁ low.
//!
//! **Linear region** ([`DivergenceFit::Auto`]). The curve first rises faster than λ₁
//! (the separation turns onto the unstable direction, with transient non-normal growth),
//! then rises linearly with slope λ₁, then saturates at the size of the attractor. The
//! linear part is found as a plateau of local slopes, the same idea as the scaling region
//! of the correlation dimension:
//! 1. the local slope `s(k)` is the least-squares slope of the curve over the window
//!    `k − h … k + h` (cut at the ends), with the half-width `h` = half the Theiler window
//!    (one mean period smooths out the oscillation of a flow's divergence curve around its
//!    trend), at least 2 and at most K/8, or [`DivergenceFit::Auto::smoothing`];
//! 2. among all ranges `a … b` before the maximum of the curve, at least `2h` steps and 3
//!    points long, a range is linear when its least-squares slope S is positive and every
//!    `s(k)` inside lies within `±tolerance · S` of it (default tolerance 0.1);
//! 3. the longest linear range wins (ties to the smallest deviation), and λ is its S.
//!
//! **Warnings, not numbers.** If no range qualifies, the curve has no linear region and no
//! exponent is published: [`LyapunovFromData::lambda_per_sample`] and
//! [`LyapunovFromData::lambda_per_time`] are `None`, with
//! [`LyapunovWarning::NoLinearRegion`] — the rule that withholds D₂ without a plateau. For
//! diagnosis only, the part of the curve between 10 % and 50 % of its total rise is still
//! fitted ([`LyapunovFromData::fit_range`], [`LyapunovFromData::fit_slope`]). A total
//! rise below `min_growth` (natural-log units; default 1, a factor e) means no exponential
//! divergence was seen: the whole curve is fitted and its slope is the estimate (λ ≈ 0 for a
//! periodic signal, a valid answer: no divergence), with
//! [`LyapunovWarning::NoExponentialGrowth`]. A curve still rising at its last step gets
//! [`LyapunovWarning::NotSaturated`] (the exponent of its linear region is kept). A fixed
//! range ([`DivergenceFit::Steps`]) is the caller's choice and always gives a number.
//!
//! **Determinism.** The references are split into fixed blocks of 1024; each block's
//! sums are computed serially and the blocks are reduced in order, so the result does not
//! depend on the number of threads.

use super::divergence_fit::linear_region;
use super::neighbours::KdTree;
use super::{
    check_embedding, delay_vector_count, delay_vectors, least_squares, validate_series, Metric,
    TheilerWindow, TimeSeriesError,
};
use rayon::prelude::*;
use std::fmt;

/// References per parallel work unit (fixed: the reduction order never depends on the
/// thread count).
const BLOCK: usize = 1024;

/// Separations below this fraction of the series' standard deviation are treated as
/// exact repeats of a state (rounding of a periodic or repeated signal), not as initial
/// separations: such neighbours are skipped, since their "divergence" is rounding noise.
pub const REPEAT_RELATIVE_DISTANCE: f64 = 1e-9;

/// The neighbour rank of the automatic Kantz radius.
pub const KANTZ_AUTO_NEIGHBOURS: usize = 10;

/// How the linear region of the divergence curve is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DivergenceFit {
    /// Automatic detection (see the module documentation).
    Auto {
        /// Local slopes within `±tolerance · S` of the range's slope S: 0.1.
        tolerance: f64,
        /// Smallest total rise (ln units) counted as exponential divergence: 1.0.
        min_growth: f64,
        /// Half-width h of the local-slope window in steps; `None`: half the Theiler
        /// window, clamped to `2 … K/8`.
        smoothing: Option<usize>,
    },
    /// A fixed range of steps `first ..= last`.
    Steps {
        /// First step of the fit.
        first: usize,
        /// Last step of the fit (> `first`).
        last: usize,
    },
}

impl Default for DivergenceFit {
    fn default() -> Self {
        DivergenceFit::Auto {
            tolerance: 0.1,
            min_growth: 1.0,
            smoothing: None,
        }
    }
}

/// Settings of Rosenstein's method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RosensteinConfig {
    /// Embedding dimension m (≥ 1).
    pub dimension: usize,
    /// Delay τ (≥ 1).
    pub delay: usize,
    /// Theiler window for the neighbour search.
    pub theiler: TheilerWindow,
    /// Steps K the pairs are followed (≥ 2).
    pub max_steps: usize,
    /// Sample interval Δt (> 0) for the exponent per unit time.
    pub sample_interval: f64,
    /// Distance between delay vectors.
    pub metric: Metric,
    /// Linear-region selection.
    pub fit: DivergenceFit,
}

impl RosensteinConfig {
    /// m, τ and K, with Δt = 1, the mean-period Theiler window, the Euclidean distance and
    /// the automatic fit.
    pub fn new(dimension: usize, delay: usize, max_steps: usize) -> Self {
        RosensteinConfig {
            dimension,
            delay,
            theiler: TheilerWindow::default(),
            max_steps,
            sample_interval: 1.0,
            metric: Metric::Euclidean,
            fit: DivergenceFit::default(),
        }
    }
}

/// The neighbourhood radius of Kantz's method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KantzRadius {
    /// A fixed radius (> 0).
    Fixed(f64),
    /// The median distance of the references to their `neighbours`-th admissible nearest
    /// neighbour.
    Auto {
        /// The neighbour rank (≥ 1): [`KANTZ_AUTO_NEIGHBOURS`].
        neighbours: usize,
    },
}

/// Settings of Kantz's method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KantzConfig {
    /// Embedding dimension m (≥ 1).
    pub dimension: usize,
    /// Delay τ (≥ 1).
    pub delay: usize,
    /// Theiler window for the neighbourhoods.
    pub theiler: TheilerWindow,
    /// Steps K the neighbourhoods are followed (≥ 2).
    pub max_steps: usize,
    /// Sample interval Δt (> 0).
    pub sample_interval: f64,
    /// Distance between delay vectors.
    pub metric: Metric,
    /// Neighbourhood radius ε.
    pub radius: KantzRadius,
    /// At most this many reference vectors, evenly spaced (≥ 1): 2000.
    pub reference_points: usize,
    /// References with fewer neighbours are skipped (≥ 1): 5.
    pub min_neighbours: usize,
    /// Linear-region selection.
    pub fit: DivergenceFit,
}

impl KantzConfig {
    /// m, τ and K, with Δt = 1, the mean-period Theiler window, the Euclidean distance, the
    /// automatic radius, 2000 references with at least 5 neighbours, and the automatic fit.
    pub fn new(dimension: usize, delay: usize, max_steps: usize) -> Self {
        KantzConfig {
            dimension,
            delay,
            theiler: TheilerWindow::default(),
            max_steps,
            sample_interval: 1.0,
            metric: Metric::Euclidean,
            radius: KantzRadius::Auto {
                neighbours: KANTZ_AUTO_NEIGHBOURS,
            },
            reference_points: 2000,
            min_neighbours: 5,
            fit: DivergenceFit::default(),
        }
    }
}

/// Which method produced a [`LyapunovFromData`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LyapunovMethod {
    /// Rosenstein et al. (1993).
    Rosenstein,
    /// Kantz (1994).
    Kantz,
}

/// Caveats attached to a Lyapunov estimate.
#[derive(Debug, Clone, PartialEq)]
pub enum LyapunovWarning {
    /// The curve rose by less than `min_growth`: no exponential divergence; the whole curve
    /// was fitted.
    NoExponentialGrowth {
        /// The total rise (ln units).
        growth: f64,
    },
    /// The curve is still rising at its last step: the fit range may end early; raise
    /// `max_steps`.
    NotSaturated,
    /// No range of the curve had flat local slopes: no exponent is given (the fallback
    /// range, 10–50 % of the rise, is fitted for diagnosis only).
    NoLinearRegion,
    /// From this step on no pair had a non-zero separation; the curve was cut there.
    Truncated {
        /// The first missing step.
        at_step: usize,
    },
    /// Kantz: references skipped for having fewer than `min_neighbours` neighbours.
    SparseNeighbourhoods {
        /// References used.
        used: usize,
        /// References skipped.
        skipped: usize,
    },
}

impl fmt::Display for LyapunovWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LyapunovWarning::NoExponentialGrowth { growth } => write!(
                f,
                "the divergence curve rises by only {growth:.3} (ln units): no exponential \
                 divergence"
            ),
            LyapunovWarning::NoLinearRegion => write!(
                f,
                "no linear region in the divergence curve: no exponent is given"
            ),
            LyapunovWarning::NotSaturated => {
                write!(f, "the divergence curve has not saturated; raise max_steps")
            }
            LyapunovWarning::Truncated { at_step } => {
                write!(f, "no separated pair beyond step {at_step}")
            }
            LyapunovWarning::SparseNeighbourhoods { used, skipped } => write!(
                f,
                "{skipped} references had too few neighbours ({used} used)"
            ),
        }
    }
}

/// A largest-Lyapunov-exponent estimate with its divergence curve.
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovFromData {
    /// The method.
    pub method: LyapunovMethod,
    /// Steps k = 0, 1, … of the curve.
    pub steps: Vec<usize>,
    /// The divergence curve (mean log separation) at each step.
    pub divergence: Vec<f64>,
    /// Pairs (Rosenstein) or references (Kantz) averaged at each step.
    pub samples_per_step: Vec<usize>,
    /// λ₁ per sample (the fitted slope), or `None` when the curve has no linear region
    /// ([`LyapunovWarning::NoLinearRegion`]).
    pub lambda_per_sample: Option<f64>,
    /// λ₁ per unit time, `lambda_per_sample / sample_interval` (`None` with it).
    pub lambda_per_time: Option<f64>,
    /// Least-squares slope per sample over `fit_range`, also when λ₁ is withheld (for
    /// diagnosis; not an estimate of λ₁ then).
    pub fit_slope: f64,
    /// Fit range in steps (inclusive): the linear region, or the fallback range fitted for
    /// diagnosis when there is none.
    pub fit_range: (usize, usize),
    /// Fit range in units of time.
    pub fit_range_time: (f64, f64),
    /// Sample interval Δt.
    pub sample_interval: f64,
    /// Theiler window used (samples).
    pub theiler: usize,
    /// Embedding dimension.
    pub embedding: usize,
    /// Delay (samples).
    pub delay: usize,
    /// Kantz's neighbourhood radius ε (`None` for Rosenstein).
    pub radius: Option<f64>,
    /// Caveats.
    pub warnings: Vec<LyapunovWarning>,
}

/// Shared checks; returns `(w, n_ref, floor²)` with `n_ref = n − K` the
/// references/candidates and `floor = REPEAT_RELATIVE_DISTANCE · sd`.
fn prepare(
    series: &[f64],
    m: usize,
    tau: usize,
    theiler: TheilerWindow,
    max_steps: usize,
    sample_interval: f64,
    fit: DivergenceFit,
    what: &str,
) -> Result<(usize, usize, f64), TimeSeriesError> {
    let stats = validate_series(series)?;
    check_embedding(m, tau)?;
    if max_steps < 2 {
        return Err(TimeSeriesError::invalid("max_steps", max_steps, ">= 2"));
    }
    if !(sample_interval.is_finite() && sample_interval > 0.0) {
        return Err(TimeSeriesError::invalid(
            "sample_interval",
            sample_interval,
            "finite and > 0",
        ));
    }
    match fit {
        DivergenceFit::Auto {
            tolerance,
            min_growth,
            ..
        } => {
            if !(tolerance.is_finite() && tolerance > 0.0) {
                return Err(TimeSeriesError::invalid(
                    "fit.tolerance",
                    tolerance,
                    "finite and > 0",
                ));
            }
            if !(min_growth.is_finite() && min_growth >= 0.0) {
                return Err(TimeSeriesError::invalid(
                    "fit.min_growth",
                    min_growth,
                    "finite and >= 0",
                ));
            }
        }
        DivergenceFit::Steps { first, last } => {
            if !(first < last && last <= max_steps) {
                return Err(TimeSeriesError::invalid(
                    "fit.steps",
                    format!("{first}..={last}"),
                    "first < last <= max_steps",
                ));
            }
        }
    }
    let w = theiler.resolve(series)?;
    let n = delay_vector_count(series.len(), m, tau);
    let n_ref = n.saturating_sub(max_steps);
    if n_ref < w.saturating_add(2) {
        let required = (m - 1)
            .saturating_mul(tau)
            .saturating_add(max_steps)
            .saturating_add(w)
            .saturating_add(2);
        return Err(TimeSeriesError::too_short(
            format!("{what} with m = {m}, τ = {tau}, {max_steps} steps and Theiler window {w}"),
            series.len(),
            required,
        ));
    }
    let floor = REPEAT_RELATIVE_DISTANCE * stats.sd;
    Ok((w, n_ref, floor * floor))
}

#[inline]
fn distance(a: &[f64], b: &[f64], metric: Metric) -> f64 {
    match metric {
        Metric::Euclidean => a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt(),
        Metric::Maximum => a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max),
    }
}

/// Sums per step over fixed blocks of references, reduced in block order.
fn blocked_sums(
    n_ref: usize,
    steps: usize,
    per_reference: impl Fn(usize, &mut [f64], &mut [usize]) + Sync,
) -> (Vec<f64>, Vec<usize>) {
    let blocks = n_ref.div_ceil(BLOCK);
    let partial: Vec<(Vec<f64>, Vec<usize>)> = (0..blocks)
        .into_par_iter()
        .map(|b| {
            let mut sum = vec![0.0; steps + 1];
            let mut count = vec![0usize; steps + 1];
            for r in b * BLOCK..((b + 1) * BLOCK).min(n_ref) {
                per_reference(r, &mut sum, &mut count);
            }
            (sum, count)
        })
        .collect();
    let mut sum = vec![0.0; steps + 1];
    let mut count = vec![0usize; steps + 1];
    for (s, c) in &partial {
        for k in 0..=steps {
            sum[k] += s[k];
            count[k] += c[k];
        }
    }
    (sum, count)
}

/// Largest Lyapunov exponent by Rosenstein's method (see the module documentation).
///
/// Errors: the series checks; invalid embedding, steps, sample interval or fit; a series
/// shorter than `(m−1)τ + K + w + 2`.
pub fn rosenstein(
    series: &[f64],
    config: &RosensteinConfig,
) -> Result<LyapunovFromData, TimeSeriesError> {
    let (m, tau, k_max) = (config.dimension, config.delay, config.max_steps);
    let (w, n_ref, floor2) = prepare(
        series,
        m,
        tau,
        config.theiler,
        k_max,
        config.sample_interval,
        config.fit,
        "Rosenstein's method",
    )?;
    let n = n_ref + k_max;
    let pts = delay_vectors(series, m, tau, n);
    let tree = KdTree::new(&pts[..n_ref * m], m, config.metric);
    let v = |i: usize| &pts[i * m..(i + 1) * m];
    let (sum, count) = blocked_sums(n_ref, k_max, |i, sum, count| {
        let Some((j, _)) = tree.nearest(v(i), floor2, |j| j.abs_diff(i) <= w) else {
            return;
        };
        for k in 0..=k_max {
            let d = distance(v(i + k), v(j + k), config.metric);
            if d > 0.0 {
                sum[k] += d.ln();
                count[k] += 1;
            }
        }
    });
    finish(
        LyapunovMethod::Rosenstein,
        sum,
        count,
        config.fit,
        config.sample_interval,
        w,
        m,
        tau,
        None,
        Vec::new(),
    )
}

/// Largest Lyapunov exponent by Kantz's method (see the module documentation).
///
/// Errors: as [`rosenstein`], and an invalid radius, reference count or neighbour count.
pub fn kantz(series: &[f64], config: &KantzConfig) -> Result<LyapunovFromData, TimeSeriesError> {
    let (m, tau, k_max) = (config.dimension, config.delay, config.max_steps);
    if config.reference_points == 0 {
        return Err(TimeSeriesError::invalid("reference_points", 0, ">= 1"));
    }
    if config.min_neighbours == 0 {
        return Err(TimeSeriesError::invalid("min_neighbours", 0, ">= 1"));
    }
    match config.radius {
        KantzRadius::Fixed(r) if !(r.is_finite() && r > 0.0) => {
            return Err(TimeSeriesError::invalid("radius", r, "finite and > 0"))
        }
        KantzRadius::Auto { neighbours: 0 } => {
            return Err(TimeSeriesError::invalid("radius.neighbours", 0, ">= 1"))
        }
        _ => {}
    }
    let (w, n_ref, floor2) = prepare(
        series,
        m,
        tau,
        config.theiler,
        k_max,
        config.sample_interval,
        config.fit,
        "Kantz's method",
    )?;
    let n = n_ref + k_max;
    let pts = delay_vectors(series, m, tau, n);
    let tree = KdTree::new(&pts[..n_ref * m], m, config.metric);
    let v = |i: usize| &pts[i * m..(i + 1) * m];
    let refs = config.reference_points.min(n_ref);
    let reference = |s: usize| s * n_ref / refs;
    let eps = match config.radius {
        KantzRadius::Fixed(r) => r,
        KantzRadius::Auto { neighbours } => {
            let mut d: Vec<f64> = (0..refs)
                .into_par_iter()
                .map_init(Vec::new, |buf, s| {
                    let i = reference(s);
                    tree.k_nearest(v(i), neighbours, |j| j.abs_diff(i) <= w, buf);
                    buf.retain(|e| e.1 > floor2);
                    buf.last().map_or(f64::INFINITY, |e| e.1)
                })
                .collect();
            d.sort_by(f64::total_cmp);
            let med = d[d.len() / 2];
            if !(med.is_finite() && med > 0.0) {
                return Err(TimeSeriesError::NoNeighbours {
                    what: "Kantz's automatic radius",
                    reason: "most references have fewer admissible neighbours than the rank",
                });
            }
            med.sqrt()
        }
    };
    let eps2 = eps * eps;
    let (sum, count) = blocked_sums(refs, k_max, |s, sum, count| {
        let i = reference(s);
        let mut nb = Vec::new();
        tree.within(v(i), eps2, |j| j.abs_diff(i) <= w, &mut nb);
        nb.retain(|&j| distance(v(i), v(j), config.metric).powi(2) > floor2);
        if nb.len() < config.min_neighbours {
            return;
        }
        for k in 0..=k_max {
            let mean = nb
                .iter()
                .map(|&j| distance(v(i + k), v(j + k), config.metric))
                .sum::<f64>()
                / nb.len() as f64;
            if mean > 0.0 {
                sum[k] += mean.ln();
                count[k] += 1;
            }
        }
    });
    let used = count[0];
    let mut warnings = Vec::new();
    if used < refs {
        warnings.push(LyapunovWarning::SparseNeighbourhoods {
            used,
            skipped: refs - used,
        });
    }
    if used == 0 {
        return Err(TimeSeriesError::NoNeighbours {
            what: "Kantz's method",
            reason: "no reference has min_neighbours neighbours within the radius",
        });
    }
    finish(
        LyapunovMethod::Kantz,
        sum,
        count,
        config.fit,
        config.sample_interval,
        w,
        m,
        tau,
        Some(eps),
        warnings,
    )
}

/// Builds the curve, fits it and assembles the result.
fn finish(
    method: LyapunovMethod,
    sum: Vec<f64>,
    count: Vec<usize>,
    fit: DivergenceFit,
    dt: f64,
    w: usize,
    m: usize,
    tau: usize,
    radius: Option<f64>,
    mut warnings: Vec<LyapunovWarning>,
) -> Result<LyapunovFromData, TimeSeriesError> {
    let len = count.iter().position(|&c| c == 0).unwrap_or(count.len());
    if len < count.len() {
        warnings.push(LyapunovWarning::Truncated { at_step: len });
    }
    if len < 3 {
        return Err(TimeSeriesError::NoNeighbours {
            what: match method {
                LyapunovMethod::Rosenstein => "Rosenstein's method",
                LyapunovMethod::Kantz => "Kantz's method",
            },
            reason: "fewer than 3 steps of the curve have a separated pair",
        });
    }
    let divergence: Vec<f64> = (0..len).map(|k| sum[k] / count[k] as f64).collect();
    let (first, last) = match fit {
        DivergenceFit::Steps { first, last } => (first.min(len - 2), last.min(len - 1)),
        DivergenceFit::Auto {
            tolerance,
            min_growth,
            smoothing,
        } => {
            let h = smoothing.unwrap_or(w / 2).clamp(2, (len / 8).max(2));
            linear_region(&divergence, tolerance, min_growth, h, &mut warnings)
        }
    };
    let steps: Vec<usize> = (0..len).collect();
    let xs: Vec<f64> = (first..=last).map(|k| k as f64).collect();
    let slope = least_squares(&xs, &divergence[first..=last]).map_or(0.0, |(s, _)| s);
    let valid = !warnings.contains(&LyapunovWarning::NoLinearRegion);
    let lambda = valid.then_some(slope);
    Ok(LyapunovFromData {
        method,
        steps,
        divergence,
        samples_per_step: count[..len].to_vec(),
        lambda_per_sample: lambda,
        lambda_per_time: lambda.map(|l| l / dt),
        fit_slope: slope,
        fit_range: (first, last),
        fit_range_time: (first as f64 * dt, last as f64 * dt),
        sample_interval: dt,
        theiler: w,
        embedding: m,
        delay: tau,
        radius,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::super::testdata::{henon_x, lorenz_x, sine, white_noise, LORENZ_DT};
    use super::*;

    /// Published Lorenz λ₁ per unit time (Sprott; reference-values §1).
    const LORENZ_LAMBDA: f64 = 0.9056;
    /// The band: 10 % relative. Methods from data on 20 000–60 000 samples have
    /// a few per cent of statistical scatter and a bias from the choice of the fit range
    /// (the divergence curve of the Lorenz flow oscillates with the rotation around the
    /// foci).
    const LORENZ_LAMBDA_RELATIVE_BAND: f64 = 0.10;

    /// Oracle: Lorenz λ₁ = 0.9056 per unit time (dt = 0.01), Rosenstein with m = 5, τ = 10.
    #[test]
    fn lorenz_rosenstein() {
        let x = lorenz_x(60_000);
        let cfg = RosensteinConfig {
            sample_interval: LORENZ_DT,
            ..RosensteinConfig::new(5, 10, 600)
        };
        let l = rosenstein(&x, &cfg).unwrap();
        eprintln!(
            "lorenz Rosenstein: λ = {:?}/time over steps {:?} (w = {}), warnings {:?}",
            l.lambda_per_time, l.fit_range, l.theiler, l.warnings
        );
        let (per_sample, per_time) = (l.lambda_per_sample.unwrap(), l.lambda_per_time.unwrap());
        let rel = (per_time - LORENZ_LAMBDA).abs() / LORENZ_LAMBDA;
        assert!(rel < LORENZ_LAMBDA_RELATIVE_BAND, "{per_time}");
        // Per unit time = per sample / Δt, Δt = 0.01 (rounding of one division).
        assert!((per_sample / LORENZ_DT - per_time).abs() <= f64::EPSILON * per_time.abs());
    }

    /// Oracle: as `lorenz_rosenstein`, with Kantz's method.
    #[test]
    fn lorenz_kantz() {
        let x = lorenz_x(60_000);
        let cfg = KantzConfig {
            sample_interval: LORENZ_DT,
            ..KantzConfig::new(5, 10, 600)
        };
        let l = kantz(&x, &cfg).unwrap();
        eprintln!(
            "lorenz Kantz: λ = {:?}/time over steps {:?} (ε = {:?}, w = {}), warnings {:?}",
            l.lambda_per_time, l.fit_range, l.radius, l.theiler, l.warnings
        );
        let per_time = l.lambda_per_time.unwrap();
        let rel = (per_time - LORENZ_LAMBDA).abs() / LORENZ_LAMBDA;
        assert!(rel < LORENZ_LAMBDA_RELATIVE_BAND, "{per_time}");
    }

    /// Published Hénon λ₁ per iteration (Sprott 2003).
    const HENON_LAMBDA: f64 = 0.41922;
    /// 10 %: the curve of a map rises to saturation within ~15 steps, so only a handful of
    /// points are fitted.
    const HENON_LAMBDA_RELATIVE_BAND: f64 = 0.10;

    /// Oracle: Hénon λ₁ = 0.41922 per iteration, Rosenstein with m = 2, τ = 1, w = 0.
    #[test]
    fn henon_rosenstein() {
        let x = henon_x(20_000);
        let cfg = RosensteinConfig {
            theiler: TheilerWindow::Fixed(0),
            ..RosensteinConfig::new(2, 1, 30)
        };
        let l = rosenstein(&x, &cfg).unwrap();
        eprintln!(
            "henon Rosenstein: λ = {:?} over {:?}: {:?}",
            l.lambda_per_sample, l.fit_range, l.divergence
        );
        let per_sample = l.lambda_per_sample.unwrap();
        let rel = (per_sample - HENON_LAMBDA).abs() / HENON_LAMBDA;
        assert!(rel < HENON_LAMBDA_RELATIVE_BAND, "{per_sample}");
    }

    /// Bound on λ₁ of the sine of `sine_has_zero_exponent` per unit time. Embedded with m = 2
    /// and τ = 25 samples (phase φ = 2π·25/100.7), the sine traces the ellipse
    /// (sin θ, sin(θ + φ)), with axes in the ratio ρ = √((1 + |cos φ|)/(1 − |cos φ|)) = 1.011.
    /// Two points of it at a phase difference δ keep the separation 2 sin(δ/2)·|r′| with
    /// |r′| between the axes, so every log separation (and every log mean separation of a
    /// Kantz neighbourhood) stays within ln ρ of its start: the curve's range is at most
    /// ln ρ, and the least-squares slope of a curve of range R over K steps is at most 1.5R/K
    /// (a step at K/2). Per unit time, with K = 300 and Δt = 0.01: 1.5·ln ρ/(K·Δt) = 0.0055.
    fn sine_lambda_bound() -> f64 {
        let c = (std::f64::consts::TAU * 25.0 / 100.7).cos().abs();
        let rho = ((1.0 + c) / (1.0 - c)).sqrt();
        1.5 * rho.ln() / (300.0 * 0.01)
    }

    /// Oracle: a periodic signal has λ₁ = 0; the estimator reports no exponential growth and
    /// an estimate within `sine_lambda_bound()` of 0.
    #[test]
    fn sine_has_zero_exponent() {
        let x = sine(10_000, 100.7);
        for est in [
            rosenstein(
                &x,
                &RosensteinConfig {
                    sample_interval: 0.01,
                    ..RosensteinConfig::new(2, 25, 300)
                },
            )
            .unwrap(),
            kantz(
                &x,
                &KantzConfig {
                    sample_interval: 0.01,
                    ..KantzConfig::new(2, 25, 300)
                },
            )
            .unwrap(),
        ] {
            eprintln!(
                "sine {:?}: λ = {:?}/time over {:?}, warnings {:?}",
                est.method, est.lambda_per_time, est.fit_range, est.warnings
            );
            assert!(est.lambda_per_time.unwrap().abs() < sine_lambda_bound());
            assert!(est
                .warnings
                .iter()
                .any(|w| matches!(w, LyapunovWarning::NoExponentialGrowth { .. })));
        }
    }

    /// Oracle: independent noise has no deterministic divergence: the separation of
    /// nearest neighbours jumps to the attractor size within the first step or two (the
    /// next sample is unrelated to the neighbour's), so the curve has no linear region and
    /// the rule of the module documentation withholds the exponent (`None` with
    /// `NoLinearRegion`, as D₂ is withheld without a plateau); the diagnostic slope is kept.
    #[test]
    fn noise_has_no_exponent() {
        let x = white_noise(5000, 3);
        for est in [
            rosenstein(&x, &RosensteinConfig::new(3, 1, 30)).unwrap(),
            kantz(&x, &KantzConfig::new(3, 1, 30)).unwrap(),
        ] {
            eprintln!(
                "noise {:?}: λ = {:?}, diagnostic slope {} over {:?}, warnings {:?}",
                est.method, est.lambda_per_sample, est.fit_slope, est.fit_range, est.warnings
            );
            assert_eq!((est.lambda_per_sample, est.lambda_per_time), (None, None));
            assert!(est.warnings.contains(&LyapunovWarning::NoLinearRegion));
            assert!(est.fit_slope.is_finite());
        }
    }

    /// Oracle: identical results (bit for bit) with 1 and 2 threads: fixed blocks reduced
    /// in order.
    #[test]
    fn identical_with_one_and_two_threads() {
        let x = lorenz_x(8000);
        let cfg = RosensteinConfig::new(3, 10, 100);
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| rosenstein(&x, &cfg).unwrap())
        };
        assert_eq!(run(1), run(2));
    }

    /// Oracle: the error rules; the required length is (m−1)τ + K + w + 2.
    #[test]
    fn invalid_inputs_are_errors() {
        let x = lorenz_x(200);
        let cfg = RosensteinConfig {
            theiler: TheilerWindow::Fixed(20),
            ..RosensteinConfig::new(3, 10, 100)
        };
        match rosenstein(&x[..141], &cfg) {
            Err(TimeSeriesError::TooShort { required, .. }) => assert_eq!(required, 142),
            other => panic!("{other:?}"),
        }
        assert!(rosenstein(&x[..142], &cfg).is_ok());
        let bad = RosensteinConfig {
            sample_interval: 0.0,
            ..cfg
        };
        assert!(matches!(
            rosenstein(&x, &bad),
            Err(TimeSeriesError::InvalidParameter { .. })
        ));
        let bad = KantzConfig {
            radius: KantzRadius::Fixed(-1.0),
            ..KantzConfig::new(3, 10, 50)
        };
        assert!(matches!(
            kantz(&x, &bad),
            Err(TimeSeriesError::InvalidParameter { .. })
        ));
        assert!(matches!(
            rosenstein(&[f64::NAN; 300], &cfg),
            Err(TimeSeriesError::NonFinite { index: 0, .. })
        ));
    }
}
