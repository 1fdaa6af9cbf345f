//! The Grassberger–Procaccia correlation sum with a Theiler window.
//!
//! ```text
//! C(r) = #{(i, j) : i < j, j − i > w, ‖X_i − X_j‖ ≤ r} / P,    P = (n − w − 1)(n − w)/2
//! ```
//!
//! over the `n = N − (m−1)τ` delay vectors `X_i` (seed 000 §7.5; Grassberger & Procaccia,
//! *Physica D* 9 (1983) 189). This is exactly the pair set, distance and normalisation of
//! the C yardstick `bench/gp_c/gp.c`: squared Euclidean distances are summed in coordinate
//! order `((d₀² + d₁²) + d₂²) + …` and compared with `r_k·r_k`, so the counts agree with the
//! C program's exactly on the same data (see the `w7_counts_equal_the_c_program` test).
//!
//! **Radii** ([`Radii`]): log-spaced `r_k = 10^(log₁₀ lo + k·(log₁₀ hi − log₁₀ lo)/(K−1))`
//! with `r_0 = lo` and `r_{K−1} = hi` set exactly (`np.geomspace`, the formula of `gp.c`),
//! given absolutely or as multiples of the sample standard deviation of the series, or an
//! explicit increasing list.
//!
//! **Method.** Only pairs closer than `r_max` contribute (`pair_count.rs`):
//! - *Pruning coordinates.* With the Euclidean distance the delay vectors are projected on
//!   the first `g = min(m, 4)` principal directions of their covariance (a unit vector u has
//!   `|u·(X_i − X_j)| ≤ ‖X_i − X_j‖`, so a pair within `r_max` is within `r_max` in every
//!   projection); with the maximum norm the first g coordinates are used as they are. The
//!   projections only prune: every distance is computed from the coordinates.
//! - *Columns and windows.* Projections 1 … g−1 cut the vectors into columns of a grid
//!   (cell side `≥ r_max/2` on the first of these axes and `≥ r_max` on the others, enlarged
//!   when needed so the grid has at most [`MAX_CELLS_PER_VECTOR`]·n cells: memory stays
//!   linear in `n`); inside a column the vectors are sorted by projection 0. A vector is
//!   paired with the later vectors of its own column and with the forward half of the
//!   neighbouring columns (every unordered pair once), each restricted to the window
//!   `|Δp₀| ≤ r_max` found by two pointers that only move forward. Rounding of the
//!   projections and of the window bounds is covered by a margin, so no pair within
//!   `r_max` is missed.
//! - *Distances.* Consecutive queries of a column are processed in tiles of 8 against the
//!   union of their windows, so each candidate is read once per tile; squared distances are
//!   summed in coordinate order from zero, 8 at a time, monomorphised for m ≤ 6 (AVX-512F
//!   at run time when the CPU has it, identical results; `pair_count/avx512.rs`). The pairs
//!   within `r_max` are queued without a branch (a compress of the lanes within `r_max`).
//! - *Binning.* The queue is binned by a table indexed by the leading bits of the squared
//!   distance, which gives the radii below the bucket and the next radius: one load and one
//!   comparison per pair.
//! - *Theiler window.* Up to 256 samples it is applied by subtraction: all pairs are counted,
//!   then the pairs `0 < j − i ≤ w` are counted directly (`n·w` distances, the same loop) and
//!   subtracted; larger windows are masked in the distance loop by the original indices.
//!
//! On the W7 workload (Lorenz x, m = 4, radii to 0.5 sd) 7 % of the pairs are examined, 2.8 %
//! are within `r_max`.
//!
//! **Parallel and deterministic.** The vectors (in column order) are split into fixed blocks
//! of 512 vectors; rayon processes the blocks, each returns an integer histogram, and
//! the histograms are summed in block order. Integer counts make the result identical bit
//! for bit with any number of threads (tested with 1 and 2) and with either distance loop
//! (tested against brute force with both).

use super::pair_count::pair_histogram;
use super::{
    check_embedding, delay_vector_count, validate_series, Metric, TheilerWindow, TimeSeriesError,
};

/// The grid has at most this many cells per delay vector (plus a small constant): with a
/// tiny `r_max` the cell side is enlarged rather than the grid grown beyond linear memory.
pub const MAX_CELLS_PER_VECTOR: usize = 4;

/// Most radii a correlation sum accepts.
pub const MAX_RADII: usize = 4096;

/// The radii at which the correlation sum is evaluated.
#[derive(Debug, Clone, PartialEq)]
pub enum Radii {
    /// `count` log-spaced radii from `lo` to `hi` (absolute, in the units of the series).
    LogSpaced {
        /// Smallest radius (> 0).
        lo: f64,
        /// Largest radius (> `lo`).
        hi: f64,
        /// Number of radii (≥ 2).
        count: usize,
    },
    /// `count` log-spaced radii from `lo·sd` to `hi·sd`, with `sd` the sample standard
    /// deviation (divisor `N − 1`) of the series: the W7 rule is `lo = 0.1, hi = 0.5,
    /// count = 32`.
    RelativeToSd {
        /// Smallest radius in standard deviations (> 0).
        lo: f64,
        /// Largest radius in standard deviations (> `lo`).
        hi: f64,
        /// Number of radii (≥ 2).
        count: usize,
    },
    /// Explicit radii, strictly increasing and positive.
    Explicit(Vec<f64>),
}

impl Default for Radii {
    /// 32 radii from 0.01 to 1 standard deviation (two decades).
    fn default() -> Self {
        Radii::RelativeToSd {
            lo: 0.01,
            hi: 1.0,
            count: 32,
        }
    }
}

impl Radii {
    /// The radii for a series of sample standard deviation `sd` (at most [`MAX_RADII`]).
    pub fn resolve(&self, sd: f64) -> Result<Vec<f64>, TimeSeriesError> {
        let count = match self {
            Radii::LogSpaced { count, .. } | Radii::RelativeToSd { count, .. } => *count,
            Radii::Explicit(r) => r.len(),
        };
        if count > MAX_RADII {
            return Err(TimeSeriesError::invalid(
                "radii.count",
                count,
                "at most 4096",
            ));
        }
        match self {
            Radii::LogSpaced { lo, hi, count } => log_spaced_radii(*lo, *hi, *count),
            Radii::RelativeToSd { lo, hi, count } => {
                if !(lo.is_finite() && *lo > 0.0) {
                    return Err(TimeSeriesError::invalid("radii.lo", lo, "finite and > 0"));
                }
                log_spaced_radii(lo * sd, hi * sd, *count)
            }
            Radii::Explicit(r) => {
                if r.is_empty() {
                    return Err(TimeSeriesError::invalid(
                        "radii",
                        "[]",
                        "at least one radius",
                    ));
                }
                let ok = r.iter().all(|v| v.is_finite() && *v > 0.0)
                    && r.windows(2).all(|w| w[0] < w[1]);
                if !ok {
                    return Err(TimeSeriesError::invalid(
                        "radii",
                        format!("{r:?}"),
                        "finite, positive and strictly increasing",
                    ));
                }
                Ok(r.clone())
            }
        }
    }
}

/// `count` log-spaced radii from `lo` to `hi`, by the formula of `gp.c`
/// (`r_k = 10^(log₁₀ lo + k·step)`, `r_0 = lo`, `r_{count−1} = hi`).
pub fn log_spaced_radii(lo: f64, hi: f64, count: usize) -> Result<Vec<f64>, TimeSeriesError> {
    if !(lo.is_finite() && lo > 0.0) {
        return Err(TimeSeriesError::invalid("radii.lo", lo, "finite and > 0"));
    }
    if !(hi.is_finite() && hi > lo) {
        return Err(TimeSeriesError::invalid("radii.hi", hi, "finite and > lo"));
    }
    if count < 2 {
        return Err(TimeSeriesError::invalid("radii.count", count, ">= 2"));
    }
    let (llo, lhi) = (lo.log10(), hi.log10());
    let step = (lhi - llo) / (count - 1) as f64;
    let mut r: Vec<f64> = (0..count)
        .map(|k| 10f64.powf(llo + k as f64 * step))
        .collect();
    r[0] = lo;
    r[count - 1] = hi;
    if r.windows(2).any(|w| w[0] >= w[1]) {
        return Err(TimeSeriesError::invalid(
            "radii.count",
            count,
            "few enough that the log-spaced radii are distinct",
        ));
    }
    Ok(r)
}

/// Settings of a correlation sum.
#[derive(Debug, Clone, PartialEq)]
pub struct CorrelationSumConfig {
    /// Embedding dimension m (≥ 1).
    pub dimension: usize,
    /// Delay τ in samples (≥ 1).
    pub delay: usize,
    /// Theiler window: pairs with `|i − j| ≤ w` are excluded.
    pub theiler: TheilerWindow,
    /// The radii.
    pub radii: Radii,
    /// The distance between delay vectors.
    pub metric: Metric,
}

impl CorrelationSumConfig {
    /// Dimension `dimension` and delay `delay`, with the data-driven Theiler window (one
    /// mean period), the default radii (32 from 0.01 to 1 sd) and the Euclidean distance.
    pub fn new(dimension: usize, delay: usize) -> Self {
        CorrelationSumConfig {
            dimension,
            delay,
            theiler: TheilerWindow::default(),
            radii: Radii::default(),
            metric: Metric::Euclidean,
        }
    }
}

/// A correlation sum and the settings that produced it.
#[derive(Debug, Clone, PartialEq)]
pub struct CorrelationSum {
    /// The radii `r_k`, increasing.
    pub radii: Vec<f64>,
    /// `C(r_k) = counts[k] / pairs`.
    pub c: Vec<f64>,
    /// Number of admissible pairs with distance `≤ r_k`.
    pub counts: Vec<u64>,
    /// Number of admissible pairs `P = (n − w − 1)(n − w)/2`.
    pub pairs: u64,
    /// Theiler window `w` used (samples).
    pub theiler: usize,
    /// Embedding dimension m.
    pub embedding: usize,
    /// Delay τ (samples).
    pub delay: usize,
    /// Number of delay vectors `n`.
    pub vectors: usize,
    /// Number of samples `N` of the series.
    pub samples: usize,
    /// The distance used.
    pub metric: Metric,
}

/// The correlation sum of `series` (see the module documentation).
///
/// ```
/// use gearwhirl::analysis::timeseries::{correlation_sum, CorrelationSumConfig, Radii, TheilerWindow};
/// // Two one-dimensional points 0.707 apart.
/// let cfg = CorrelationSumConfig {
///     theiler: TheilerWindow::Fixed(0),
///     radii: Radii::Explicit(vec![0.1, 1.0]),
///     ..CorrelationSumConfig::new(1, 1)
/// };
/// let s = correlation_sum(&[0.0, 0.707], &cfg).unwrap();
/// assert_eq!(s.c, vec![0.0, 1.0]);
/// ```
///
/// Errors: the series checks, invalid radii or embedding, and
/// [`TimeSeriesError::TooShort`] when there is no admissible pair
/// (`N < (m−1)τ + w + 2`).
pub fn correlation_sum(
    series: &[f64],
    config: &CorrelationSumConfig,
) -> Result<CorrelationSum, TimeSeriesError> {
    let stats = validate_series(series)?;
    check_embedding(config.dimension, config.delay)?;
    let (m, tau) = (config.dimension, config.delay);
    let radii = config.radii.resolve(stats.sd)?;
    let w = config.theiler.resolve(series)?;
    let n = delay_vector_count(series.len(), m, tau);
    let required = (m - 1)
        .saturating_mul(tau)
        .saturating_add(w)
        .saturating_add(2);
    if n < w.saturating_add(2) {
        return Err(TimeSeriesError::too_short(
            format!("a correlation sum with m = {m}, τ = {tau} and Theiler window {w}"),
            series.len(),
            required,
        ));
    }
    if n > u32::MAX as usize {
        return Err(TimeSeriesError::invalid(
            "series length",
            series.len(),
            "at most 2^32 − 1 delay vectors",
        ));
    }
    let hist = match config.metric {
        Metric::Euclidean => pair_histogram::<false>(series, m, tau, n, w, &radii),
        Metric::Maximum => pair_histogram::<true>(series, m, tau, n, w, &radii),
    };
    let pairs = ((n - w - 1) as u64) * ((n - w) as u64) / 2;
    let mut counts = Vec::with_capacity(radii.len());
    let mut cum = 0u64;
    for h in hist {
        cum += h;
        counts.push(cum);
    }
    let c = counts.iter().map(|&k| k as f64 / pairs as f64).collect();
    Ok(CorrelationSum {
        radii,
        c,
        counts,
        pairs,
        theiler: w,
        embedding: m,
        delay: tau,
        vectors: n,
        samples: series.len(),
        metric: config.metric,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::super::pair_count::THEILER_SUBTRACT_MAX;
    use super::super::testdata::{lorenz_x, white_noise};
    use super::*;

    /// Brute-force reference: every pair `i < j` with `j − i > w`, the same distance.
    pub(crate) fn brute_force_counts(
        series: &[f64],
        m: usize,
        tau: usize,
        w: usize,
        radii: &[f64],
        metric: Metric,
    ) -> Vec<u64> {
        let n = delay_vector_count(series.len(), m, tau);
        let mut counts = vec![0u64; radii.len()];
        for i in 0..n {
            for j in i + w + 1..n {
                let mut d = 0.0f64;
                for a in 0..m {
                    let e = series[j + a * tau] - series[i + a * tau];
                    match metric {
                        Metric::Euclidean => d += e * e,
                        Metric::Maximum => d = d.max(e * e),
                    }
                }
                for (k, r) in radii.iter().enumerate() {
                    if d <= r * r {
                        counts[k] += 1;
                    }
                }
            }
        }
        counts
    }

    /// Oracle: FractalDimensions.jl's analytic case (reference-values §5): two points at
    /// distance 0.707 give C(0.1) = 0 and C(1) = 1 exactly (one pair).
    #[test]
    fn two_points() {
        for metric in [Metric::Euclidean, Metric::Maximum] {
            let cfg = CorrelationSumConfig {
                theiler: TheilerWindow::Fixed(0),
                radii: Radii::Explicit(vec![0.1, 1.0]),
                metric,
                ..CorrelationSumConfig::new(2, 1)
            };
            // Two samples in m = 1, and three samples whose two delay vectors (m = 2, τ = 1)
            // are 0.707 apart.
            let s1 = correlation_sum(
                &[0.0, 0.707],
                &CorrelationSumConfig {
                    dimension: 1,
                    ..cfg.clone()
                },
            )
            .unwrap();
            assert_eq!((s1.c.clone(), s1.pairs), (vec![0.0, 1.0], 1));
            let h = 0.707 / std::f64::consts::SQRT_2;
            let s2 = correlation_sum(&[0.0, h, 2.0 * h], &cfg).unwrap();
            assert_eq!((s2.c.clone(), s2.pairs), (vec![0.0, 1.0], 1));
        }
    }

    /// Oracle: reference-values §5. N = 100 equally spaced points on a unit circle: the delay
    /// vectors (m = 2, τ = 25) of u_i = cos(2πi/100), i < 125, are
    /// (cos θ_i, cos(θ_i + π/2)) = (cos θ_i, −sin θ_i). Neighbour spacing 2 sin(π/100) =
    /// 0.0628, second neighbour 0.1256: C(0.07) = 2N/(N(N−1)) and C(0.13) = 4N/(N(N−1)),
    /// exactly.
    #[test]
    fn points_on_a_circle() {
        let n = 100;
        let series: Vec<f64> = (0..n + 25)
            .map(|i| (std::f64::consts::TAU * i as f64 / n as f64).cos())
            .collect();
        let cfg = CorrelationSumConfig {
            theiler: TheilerWindow::Fixed(0),
            radii: Radii::Explicit(vec![0.07, 0.13]),
            ..CorrelationSumConfig::new(2, 25)
        };
        let s = correlation_sum(&series, &cfg).unwrap();
        assert_eq!(s.vectors, n);
        let nf = n as f64;
        assert_eq!(s.pairs, (n * (n - 1) / 2) as u64);
        assert_eq!(s.c[0], 2.0 * nf / (nf * (nf - 1.0)));
        assert_eq!(s.c[1], 4.0 * nf / (nf * (nf - 1.0)));
    }

    /// The cumulative counts of both distance loops (the portable one and the best the CPU
    /// has, e.g. AVX-512), for the settings `cfg` and the radii of `sum`.
    fn counts_of_both_loops(
        series: &[f64],
        cfg: &CorrelationSumConfig,
        sum: &CorrelationSum,
    ) -> [Vec<u64>; 2] {
        use super::super::pair_count::{pair_histogram_with, Isa};
        [Isa::Best, Isa::Portable].map(|isa| {
            let (m, tau, n, w) = (cfg.dimension, cfg.delay, sum.vectors, sum.theiler);
            let h = match cfg.metric {
                Metric::Euclidean => {
                    pair_histogram_with::<false>(series, m, tau, n, w, &sum.radii, isa)
                }
                Metric::Maximum => {
                    pair_histogram_with::<true>(series, m, tau, n, w, &sum.radii, isa)
                }
            };
            h.iter()
                .scan(0u64, |c, &x| {
                    *c += x;
                    Some(*c)
                })
                .collect()
        })
    }

    /// Oracle: brute force over all pairs (exact integer agreement), for several
    /// dimensions (0 to 3 column axes; m = 8 and 10 take the general, not monomorphised,
    /// kernel, and m = 10 the vector loop's path beyond eight coordinates), both metrics,
    /// radii that make the grid both fine and coarse, Theiler windows of both treatments
    /// (subtracted up to `THEILER_SUBTRACT_MAX`, masked above), and both distance loops
    /// (portable, and the CPU's vector loop when it has one).
    #[test]
    fn grid_counts_equal_brute_force() {
        let lorenz = lorenz_x(3000);
        let noise = white_noise(1500, 3);
        for (series, m, tau, w, lo, hi) in [
            (&lorenz, 1, 1, 0, 0.001, 0.5),
            (&lorenz, 2, 10, 30, 0.01, 0.3),
            (&lorenz, 4, 19, 100, 0.1, 0.5),
            (&lorenz, 4, 19, 100, 0.01, 1.0),
            (&lorenz, 5, 7, 3, 0.05, 2.0),
            (&noise, 3, 1, 0, 1e-4, 1e-2),
            (&noise, 6, 2, 5, 0.1, 3.0),
            (&noise, 8, 1, 2, 0.5, 4.0),
            (&noise, 10, 1, 2, 0.8, 5.0),
            // Theiler windows above THEILER_SUBTRACT_MAX: masked inside the distance loop.
            (&lorenz, 4, 19, THEILER_SUBTRACT_MAX + 1, 0.01, 1.0),
            (&lorenz, 1, 1, 700, 0.001, 0.5),
            (&noise, 8, 1, 400, 0.5, 4.0),
            // The longest window with an admissible pair: one pair, (0, n − 1).
            (&noise, 2, 1, 1497, 0.1, 100.0),
        ] {
            for metric in [Metric::Euclidean, Metric::Maximum] {
                let cfg = CorrelationSumConfig {
                    dimension: m,
                    delay: tau,
                    theiler: TheilerWindow::Fixed(w),
                    radii: Radii::RelativeToSd { lo, hi, count: 9 },
                    metric,
                };
                let s = correlation_sum(series, &cfg).unwrap();
                let want = brute_force_counts(series, m, tau, w, &s.radii, metric);
                assert_eq!(s.counts, want, "m = {m}, tau = {tau}, w = {w}, {metric:?}");
                for got in counts_of_both_loops(series, &cfg, &s) {
                    assert_eq!(got, want, "m = {m}, tau = {tau}, w = {w}, {metric:?}");
                }
            }
        }
    }

    /// Oracle: brute force, for radii that stress the binning table: radii closer together
    /// than the table's finest buckets (several radii per bucket), a range of 200 decades,
    /// and a single radius.
    #[test]
    fn binning_edge_cases_equal_brute_force() {
        let x = lorenz_x(1200);
        let sd = validate_series(&x).unwrap().sd;
        for radii in [
            vec![
                0.3 * sd,
                0.3 * sd * (1.0 + 1e-13),
                0.3 * sd * (1.0 + 2e-13),
                0.5 * sd,
            ],
            vec![1e-100, 1e-3, 0.2 * sd, 1e100],
            vec![0.25 * sd],
        ] {
            let cfg = CorrelationSumConfig {
                theiler: TheilerWindow::Fixed(7),
                radii: Radii::Explicit(radii.clone()),
                ..CorrelationSumConfig::new(3, 9)
            };
            let s = correlation_sum(&x, &cfg).unwrap();
            let want = brute_force_counts(&x, 3, 9, 7, &radii, Metric::Euclidean);
            assert_eq!(s.counts, want, "{radii:?}");
            for got in counts_of_both_loops(&x, &cfg, &s) {
                assert_eq!(got, want, "{radii:?}");
            }
        }
    }

    /// Oracle: the C yardstick. `gcc -O3 -march=native -o /tmp/gp bench/gp_c/gp.c -lm;
    /// python3 bench/lorenz_data.py /tmp/lorenz_x.txt; /tmp/gp /tmp/lorenz_x.txt 60000 100 19`
    /// printed these cumulative counts (pairs = 1790562403, sd = 7.9221033419326954,
    /// D2 = 2.008911). Exact equality: same series bit for bit, same radii formula, same
    /// pair set and the same summation order of the squared distance; for both distance
    /// loops (portable and vector).
    #[test]
    fn w7_counts_equal_the_c_program() {
        const C_COUNTS: [u64; 32] = [
            1993174, 2217108, 2466628, 2744803, 3055032, 3399926, 3783821, 4210766, 4684617,
            5211243, 5794591, 6442371, 7162732, 7964859, 8851439, 9833539, 10921320, 12124436,
            13459965, 14935903, 16567018, 18364240, 20351860, 22542184, 24955441, 27609282,
            30527539, 33725060, 37234775, 41078684, 45280957, 49874387,
        ];
        let x = lorenz_x(60_000);
        let s = correlation_sum(&x, &w7_config()).unwrap();
        for got in counts_of_both_loops(&x, &w7_config(), &s) {
            assert_eq!(got, C_COUNTS.to_vec());
        }
        assert_eq!(s.pairs, 1_790_562_403);
        assert_eq!(validate_series(&x).unwrap().sd, 7.9221033419326954);
        assert_eq!(s.radii[0], 7.92210334193269583e-01);
        assert_eq!(s.radii[31], 3.96105167096634769e+00);
        assert_eq!(s.counts, C_COUNTS.to_vec());
    }

    /// Timing of the W7 pair count with both distance loops, best and median of 7 runs, and
    /// the work counters of the portable loop (manual: `RAYON_NUM_THREADS=1 cargo test
    /// --release -p gearwhirl --lib w7_timing -- --ignored --nocapture`).
    #[test]
    #[ignore = "timing, not a check"]
    fn w7_timing() {
        use super::super::pair_count::stats::{CANDIDATES, KEPT};
        use super::super::pair_count::{pair_histogram_with, Isa};
        use std::sync::atomic::Ordering::Relaxed;
        let x = lorenz_x(60_000);
        let sd = validate_series(&x).unwrap().sd;
        let n = delay_vector_count(x.len(), 4, 19);
        for (lo, hi) in [(0.1, 0.5), (0.01, 1.0)] {
            let radii = Radii::RelativeToSd { lo, hi, count: 32 }
                .resolve(sd)
                .unwrap();
            for isa in [Isa::Best, Isa::Portable] {
                CANDIDATES.store(0, Relaxed);
                KEPT.store(0, Relaxed);
                let mut times: Vec<f64> = (0..7)
                    .map(|_| {
                        let t = std::time::Instant::now();
                        let h = pair_histogram_with::<false>(&x, 4, 19, n, 100, &radii, isa);
                        assert!(h[31] > 0);
                        t.elapsed().as_secs_f64()
                    })
                    .collect();
                times.sort_by(f64::total_cmp);
                eprintln!(
                    "radii {lo}..{hi} sd, {isa:?}: best {:.3} s, median {:.3} s; per run {} \
                     candidates (portable loop only), {} binned",
                    times[0],
                    times[3],
                    CANDIDATES.load(Relaxed) / 7,
                    KEPT.load(Relaxed) / 7
                );
            }
        }
    }

    /// The W7 settings: m = 4, τ = 19, w = 100, 32 radii from 0.1 to 0.5 sd, Euclidean.
    pub(crate) fn w7_config() -> CorrelationSumConfig {
        CorrelationSumConfig {
            dimension: 4,
            delay: 19,
            theiler: TheilerWindow::Fixed(100),
            radii: Radii::RelativeToSd {
                lo: 0.1,
                hi: 0.5,
                count: 32,
            },
            metric: Metric::Euclidean,
        }
    }

    /// Oracle: integer histograms reduced in block order are independent of the thread
    /// count: the counts with 1 and 2 rayon threads are identical (exact).
    #[test]
    fn identical_with_one_and_two_threads() {
        let x = lorenz_x(20_000);
        for cfg in [
            w7_config(),
            // The default radii and a masked (large) Theiler window.
            CorrelationSumConfig {
                theiler: TheilerWindow::Fixed(600),
                ..CorrelationSumConfig::new(4, 19)
            },
        ] {
            let run = |threads: usize| {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap()
                    .install(|| correlation_sum(&x, &cfg).unwrap())
            };
            let (one, two) = (run(1), run(2));
            assert_eq!(one, two);
            assert!(one.counts[31] > 0);
        }
    }

    /// Oracle: the error rules of the module documentation.
    #[test]
    fn invalid_inputs_are_errors() {
        let x = lorenz_x(500);
        let cfg = CorrelationSumConfig {
            theiler: TheilerWindow::Fixed(10),
            ..CorrelationSumConfig::new(3, 5)
        };
        assert_eq!(correlation_sum(&[], &cfg), Err(TimeSeriesError::Empty));
        assert!(matches!(
            correlation_sum(&[1.0; 50], &cfg),
            Err(TimeSeriesError::Constant { .. })
        ));
        // (m−1)τ + w + 2 = 10 + 10 + 2 = 22 samples needed.
        match correlation_sum(&x[..21], &cfg) {
            Err(TimeSeriesError::TooShort { required, len, .. }) => {
                assert_eq!((required, len), (22, 21))
            }
            other => panic!("{other:?}"),
        }
        assert!(correlation_sum(&x[..22], &cfg).is_ok());
        for bad in [
            CorrelationSumConfig {
                dimension: 0,
                ..cfg.clone()
            },
            CorrelationSumConfig {
                delay: 0,
                ..cfg.clone()
            },
            CorrelationSumConfig {
                radii: Radii::LogSpaced {
                    lo: 0.0,
                    hi: 1.0,
                    count: 4,
                },
                ..cfg.clone()
            },
            CorrelationSumConfig {
                radii: Radii::LogSpaced {
                    lo: 1.0,
                    hi: 0.5,
                    count: 4,
                },
                ..cfg.clone()
            },
            CorrelationSumConfig {
                radii: Radii::LogSpaced {
                    lo: 0.1,
                    hi: 1.0,
                    count: 1,
                },
                ..cfg.clone()
            },
            CorrelationSumConfig {
                radii: Radii::Explicit(vec![0.2, 0.1]),
                ..cfg.clone()
            },
            CorrelationSumConfig {
                radii: Radii::Explicit(vec![f64::NAN]),
                ..cfg.clone()
            },
        ] {
            assert!(
                matches!(
                    correlation_sum(&x, &bad),
                    Err(TimeSeriesError::InvalidParameter { .. })
                ),
                "{bad:?}"
            );
        }
    }
}
