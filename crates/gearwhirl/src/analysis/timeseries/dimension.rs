//! The correlation dimension D₂ from a correlation sum, with automatic detection of the
//! scaling region.
//!
//! **Local slopes.** Only radii whose count is at least [`ScalingRegionConfig::min_count`]
//! pairs (so the relative statistical error of C is at most ~1/√count) and whose `C < 1`
//! are used; they form one contiguous run, because the counts are cumulative. The local
//! slope `s_k = d ln C / d ln r` is the central difference over the neighbouring usable
//! radii (one-sided at the ends of the run). [`CorrelationDimension::local_slopes`] returns
//! them with their radii: this is the scaling plot that reference-values §6 asks to
//! report with every D₂.
//!
//! **Scaling region.** Every window of at least three consecutive usable radii spanning at
//! least [`ScalingRegionConfig::min_decades`] is a candidate. A candidate is a *plateau*
//! when every local slope inside it lies within `±plateau_tolerance · D` of the
//! least-squares slope `D` of `ln C` against `ln r` over the window. The widest plateau (in
//! decades of r) wins; ties go to the one whose slopes deviate least. D₂ is its
//! least-squares slope, and the fit range is its first and last radius.
//!
//! **Warnings, not numbers.** No plateau gives [`DimensionWarning::NoPlateau`] and no D₂. A
//! slope within [`ScalingRegionConfig::fill_margin`] of the embedding dimension m means the
//! points fill the embedding space (noise, or m too small for the attractor):
//! [`DimensionWarning::FillsEmbeddingSpace`] carries the slope, and D₂ is withheld. A
//! plateau narrower than [`ScalingRegionConfig::recommended_decades`] and a record
//! shorter than Smith's `42^⌊D₂⌋` are reported but keep the number.
//!
//! **Saturation.** [`correlation_dimension_scan`] repeats the estimate for a list of
//! embedding dimensions and reports the saturated D₂: the estimate at the first m whose D₂
//! agrees with the previous m's within [`ScalingRegionConfig::saturation_tolerance`]
//! ("raise m until the slope saturates", seed 000 §7.5). Noise never saturates.

use super::correlation::{correlation_sum, CorrelationSum, CorrelationSumConfig};
use super::embedding::{smith_criterion, SmithCriterion};
use super::{least_squares, TimeSeriesError};
use std::fmt;

/// How the scaling region is detected.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScalingRegionConfig {
    /// Radii with fewer pairs are not used: 1000 (a relative error of C of about 3 %).
    pub min_count: u64,
    /// Local slopes within `±plateau_tolerance · D` of the window's fitted slope D: 0.1.
    pub plateau_tolerance: f64,
    /// The narrowest acceptable plateau, in decades of r: 0.5.
    pub min_decades: f64,
    /// Plateaus narrower than this (decades) are reported as short: 1.0.
    pub recommended_decades: f64,
    /// A slope `≥ m − fill_margin` means the points fill the embedding space: 0.5.
    pub fill_margin: f64,
    /// Saturation across embedding dimensions: successive D₂ within this: 0.1.
    pub saturation_tolerance: f64,
}

impl Default for ScalingRegionConfig {
    fn default() -> Self {
        ScalingRegionConfig {
            min_count: 1000,
            plateau_tolerance: 0.1,
            min_decades: 0.5,
            recommended_decades: 1.0,
            fill_margin: 0.5,
            saturation_tolerance: 0.1,
        }
    }
}

impl ScalingRegionConfig {
    fn validate(&self) -> Result<(), TimeSeriesError> {
        for (name, v) in [
            ("plateau_tolerance", self.plateau_tolerance),
            ("min_decades", self.min_decades),
            ("recommended_decades", self.recommended_decades),
            ("fill_margin", self.fill_margin),
            ("saturation_tolerance", self.saturation_tolerance),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(TimeSeriesError::invalid(name, v, "finite and >= 0"));
            }
        }
        Ok(())
    }
}

/// Caveats attached to a correlation-dimension estimate.
#[derive(Debug, Clone, PartialEq)]
pub enum DimensionWarning {
    /// Fewer than three usable radii (counts below `min_count`, or C = 1).
    TooFewUsableRadii {
        /// Usable radii.
        usable: usize,
    },
    /// No window of at least `min_decades` has flat local slopes: no D₂ is given.
    NoPlateau {
        /// The narrowest span required (decades).
        min_decades: f64,
    },
    /// The plateau spans fewer decades than recommended.
    ShortScalingRegion {
        /// Its span in decades.
        decades: f64,
    },
    /// The fitted slope is within `fill_margin` of the embedding dimension: the points fill
    /// the embedding space, so this is not the dimension of a low-dimensional attractor
    /// and no D₂ is given.
    FillsEmbeddingSpace {
        /// The fitted slope.
        slope: f64,
        /// The embedding dimension.
        embedding: usize,
    },
    /// The record is shorter than Smith's `42^⌊D₂⌋`.
    SmithCriterionNotMet(SmithCriterion),
    /// D₂ did not saturate over the scanned embedding dimensions.
    NoSaturation {
        /// The D₂ (or `None`) per scanned dimension.
        estimates: Vec<(usize, Option<f64>)>,
    },
}

impl fmt::Display for DimensionWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DimensionWarning::TooFewUsableRadii { usable } => {
                write!(f, "only {usable} radii have enough pairs for local slopes")
            }
            DimensionWarning::NoPlateau { min_decades } => write!(
                f,
                "no scaling region: the local slopes are not flat over {min_decades} decades"
            ),
            DimensionWarning::ShortScalingRegion { decades } => {
                write!(f, "the scaling region spans only {decades:.2} decades of r")
            }
            DimensionWarning::FillsEmbeddingSpace { slope, embedding } => write!(
                f,
                "slope {slope:.3} is close to the embedding dimension {embedding}: the points \
                 fill the space (noise, or the embedding is too small)"
            ),
            DimensionWarning::SmithCriterionNotMet(s) => write!(
                f,
                "Smith's criterion: {} samples < 42^{} = {:.0}",
                s.samples, s.integer_dimension, s.required_samples
            ),
            DimensionWarning::NoSaturation { estimates } => {
                write!(
                    f,
                    "D2 does not saturate with the embedding dimension: {estimates:?}"
                )
            }
        }
    }
}

/// A correlation-dimension estimate, with the curve and the scaling plot it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct CorrelationDimension {
    /// D₂, or `None` when there is no plateau or the points fill the embedding space.
    pub d2: Option<f64>,
    /// `(r_lo, r_hi)` of the scaling region.
    pub fit_range: Option<(f64, f64)>,
    /// Indices into `sum.radii` of the fit range (inclusive).
    pub fit_indices: Option<(usize, usize)>,
    /// Least-squares slope over the detected region, also when D₂ is withheld because the
    /// points fill the embedding space.
    pub fit_slope: Option<f64>,
    /// `(r_k, s_k)`: the local slopes over the usable radii.
    pub local_slopes: Vec<(f64, f64)>,
    /// Least-squares slope of ln C against ln r over every radius with C > 0 (the D₂ of
    /// `gp.c`), for comparison; not a dimension estimate by itself.
    pub global_slope: Option<f64>,
    /// Caveats.
    pub warnings: Vec<DimensionWarning>,
    /// The correlation sum.
    pub sum: CorrelationSum,
    /// The detection settings.
    pub region: ScalingRegionConfig,
}

/// Computes the correlation sum of `series` and fits D₂ (see the module documentation).
pub fn correlation_dimension(
    series: &[f64],
    sum: &CorrelationSumConfig,
    region: &ScalingRegionConfig,
) -> Result<CorrelationDimension, TimeSeriesError> {
    region.validate()?;
    let s = correlation_sum(series, sum)?;
    fit_correlation_dimension(&s, region)
}

/// Fits D₂ to an existing correlation sum (see the module documentation).
pub fn fit_correlation_dimension(
    sum: &CorrelationSum,
    region: &ScalingRegionConfig,
) -> Result<CorrelationDimension, TimeSeriesError> {
    region.validate()?;
    let mut out = CorrelationDimension {
        d2: None,
        fit_range: None,
        fit_indices: None,
        fit_slope: None,
        local_slopes: Vec::new(),
        global_slope: None,
        warnings: Vec::new(),
        sum: sum.clone(),
        region: *region,
    };
    let lr: Vec<f64> = sum.radii.iter().map(|r| r.ln()).collect();
    let positive: Vec<usize> = (0..sum.radii.len())
        .filter(|&k| sum.counts[k] > 0)
        .collect();
    let (gx, gy): (Vec<f64>, Vec<f64>) = positive.iter().map(|&k| (lr[k], sum.c[k].ln())).unzip();
    out.global_slope = least_squares(&gx, &gy).map(|(s, _)| s);

    let usable: Vec<usize> = (0..sum.radii.len())
        .filter(|&k| sum.counts[k] >= region.min_count.max(1) && sum.counts[k] < sum.pairs)
        .collect();
    if usable.len() < 3 {
        out.warnings.push(DimensionWarning::TooFewUsableRadii {
            usable: usable.len(),
        });
        return Ok(out);
    }
    let (a, b) = (usable[0], usable[usable.len() - 1]);
    let lc: Vec<f64> = sum.c.iter().map(|c| c.ln()).collect();
    let slopes: Vec<f64> = (a..=b)
        .map(|k| {
            let (p, q) = (k.saturating_sub(1).max(a), (k + 1).min(b));
            (lc[q] - lc[p]) / (lr[q] - lr[p])
        })
        .collect();
    out.local_slopes = (a..=b)
        .map(|k| sum.radii[k])
        .zip(slopes.iter().copied())
        .collect();

    // Widest plateau; ties to the smallest worst deviation.
    let mut best: Option<(f64, f64, usize, usize, f64)> = None;
    for i in a..=b {
        for j in i + 2..=b {
            let decades = (sum.radii[j] / sum.radii[i]).log10();
            if decades < region.min_decades {
                continue;
            }
            let Some((d, _)) = least_squares(&lr[i..=j], &lc[i..=j]) else {
                continue;
            };
            let worst = slopes[i - a..=j - a]
                .iter()
                .map(|s| (s - d).abs())
                .fold(0.0, f64::max);
            if !(d > 0.0 && worst <= region.plateau_tolerance * d) {
                continue;
            }
            let better = match best {
                None => true,
                Some((bd, bw, ..)) => decades > bd || (decades == bd && worst < bw),
            };
            if better {
                best = Some((decades, worst, i, j, d));
            }
        }
    }
    let Some((decades, _, i, j, d)) = best else {
        out.warnings.push(DimensionWarning::NoPlateau {
            min_decades: region.min_decades,
        });
        return Ok(out);
    };
    out.fit_range = Some((sum.radii[i], sum.radii[j]));
    out.fit_indices = Some((i, j));
    out.fit_slope = Some(d);
    if decades < region.recommended_decades {
        out.warnings
            .push(DimensionWarning::ShortScalingRegion { decades });
    }
    if d >= sum.embedding as f64 - region.fill_margin {
        out.warnings.push(DimensionWarning::FillsEmbeddingSpace {
            slope: d,
            embedding: sum.embedding,
        });
        return Ok(out);
    }
    out.d2 = Some(d);
    let smith = smith_criterion(sum.samples, d);
    if !smith.met {
        out.warnings
            .push(DimensionWarning::SmithCriterionNotMet(smith));
    }
    Ok(out)
}

/// D₂ over several embedding dimensions, and the saturated value.
#[derive(Debug, Clone, PartialEq)]
pub struct DimensionScan {
    /// One estimate per scanned dimension, in the order given.
    pub per_dimension: Vec<CorrelationDimension>,
    /// The saturated D₂ (see the module documentation).
    pub saturated_d2: Option<f64>,
    /// The dimension at which it saturated.
    pub saturation_dimension: Option<usize>,
    /// Caveats of the scan as a whole ([`DimensionWarning::NoSaturation`]).
    pub warnings: Vec<DimensionWarning>,
}

/// [`correlation_dimension`] for every m in `dimensions` (the other settings from `sum`),
/// and the saturated D₂.
pub fn correlation_dimension_scan(
    series: &[f64],
    sum: &CorrelationSumConfig,
    dimensions: &[usize],
    region: &ScalingRegionConfig,
) -> Result<DimensionScan, TimeSeriesError> {
    if dimensions.is_empty() {
        return Err(TimeSeriesError::invalid(
            "dimensions",
            "[]",
            "at least one embedding dimension",
        ));
    }
    let per_dimension = dimensions
        .iter()
        .map(|&m| {
            let cfg = CorrelationSumConfig {
                dimension: m,
                ..sum.clone()
            };
            correlation_dimension(series, &cfg, region)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut saturated = None;
    for k in 1..per_dimension.len() {
        if let (Some(p), Some(q)) = (per_dimension[k - 1].d2, per_dimension[k].d2) {
            if (q - p).abs() <= region.saturation_tolerance {
                saturated = Some((q, dimensions[k]));
                break;
            }
        }
    }
    let mut warnings = Vec::new();
    if saturated.is_none() {
        warnings.push(DimensionWarning::NoSaturation {
            estimates: dimensions
                .iter()
                .zip(&per_dimension)
                .map(|(&m, e)| (m, e.d2))
                .collect(),
        });
    }
    Ok(DimensionScan {
        saturated_d2: saturated.map(|s| s.0),
        saturation_dimension: saturated.map(|s| s.1),
        per_dimension,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::super::correlation::tests::w7_config;
    use super::super::correlation::Radii;
    use super::super::testdata::{henon_x, lorenz_x, sine, white_noise};
    use super::super::{Metric, TheilerWindow};
    use super::*;

    /// Tolerance on the W7 global slope against `gp.c`'s printed `D2 2.008911`: the C
    /// program prints six decimals (rounding ≤ 5e-7); our least-squares sums differ in
    /// order from its single-pass sums by rounding only.
    const GP_C_D2_TOLERANCE: f64 = 1e-6;

    /// Oracle: GP 1983 give D₂ = 2.05 ± 0.01 for Lorenz (reference-values §1), within
    /// `D2_BAND`. On the W7 data (60 000 samples, m = 4, τ = 19, w = 100) the radii span
    /// 0.1–0.5 sd only (0.7 decade), so the plateau covers the whole range; the same data also
    /// reproduce `gp.c`'s slope (2.008911) within `GP_C_D2_TOLERANCE`.
    #[test]
    fn lorenz_w7_dimension() {
        let x = lorenz_x(60_000);
        let d = correlation_dimension(&x, &w7_config(), &ScalingRegionConfig::default()).unwrap();
        eprintln!(
            "W7: D2 {:?} over {:?}, global {:?}, warnings {:?}",
            d.d2, d.fit_range, d.global_slope, d.warnings
        );
        assert!((d.global_slope.unwrap() - 2.008911).abs() < GP_C_D2_TOLERANCE);
        assert!((d.d2.unwrap() - LORENZ_D2).abs() < D2_BAND);
    }

    /// Published Lorenz D₂ (Grassberger & Procaccia 1983).
    const LORENZ_D2: f64 = 2.05;
    /// The project's band on every D₂ estimate against a published value: reference-values
    /// §1, test design 4 ("assert D₂ within ±0.05, fitted over at least 1.5 decades of r").
    /// The published uncertainties (±0.01 for Lorenz and Hénon) are for longer records and
    /// hand-picked scaling regions; ±0.05 is the stated allowance for an automatic fit.
    const D2_BAND: f64 = 0.05;

    /// Oracle: as `lorenz_w7_dimension`, with radii over 1.7 decades (0.01–0.5 sd: the
    /// 1.5 decades of reference-values §1), automatic scaling-region detection, m = 3 … 5 and
    /// the data-driven Theiler window; the saturated D₂ is within `D2_BAND` of `LORENZ_D2`. (The default radii reach 1 sd, where the
    /// correlation sum costs about four times as much; the plateau ends near 0.3 sd anyway.)
    #[test]
    fn lorenz_dimension_automatic() {
        let x = lorenz_x(60_000);
        let cfg = CorrelationSumConfig {
            radii: Radii::RelativeToSd {
                lo: 0.01,
                hi: 0.5,
                count: 28,
            },
            ..CorrelationSumConfig::new(3, 19)
        };
        let scan =
            correlation_dimension_scan(&x, &cfg, &[3, 4, 5], &ScalingRegionConfig::default())
                .unwrap();
        for e in &scan.per_dimension {
            eprintln!(
                "lorenz m = {}: D2 {:?} over {:?} (w = {}), warnings {:?}",
                e.sum.embedding, e.d2, e.fit_range, e.sum.theiler, e.warnings
            );
            eprintln!("  local slopes {:?}", e.local_slopes);
        }
        let d2 = scan.saturated_d2.unwrap();
        assert!((d2 - LORENZ_D2).abs() < D2_BAND, "{d2}");
    }

    /// Published Hénon D₂ (Grassberger & Procaccia 1983, 1.21 ± 0.01 from 15 000 points).
    const HENON_D2: f64 = 1.21;

    /// Oracle: Hénon x series, 15 000 points as GP 1983, m = 2, τ = 1, w = 0 (a map: no
    /// temporal correlation to exclude), radii 10⁻³ … 1 sd (three decades: the local slopes
    /// oscillate with the lacunarity, reference-values §1); D₂ within `D2_BAND` of
    /// `HENON_D2`.
    #[test]
    fn henon_dimension() {
        let x = henon_x(15_000);
        let cfg = CorrelationSumConfig {
            theiler: TheilerWindow::Fixed(0),
            radii: Radii::RelativeToSd {
                lo: 1e-3,
                hi: 1.0,
                count: 40,
            },
            ..CorrelationSumConfig::new(2, 1)
        };
        let d = correlation_dimension(&x, &cfg, &ScalingRegionConfig::default()).unwrap();
        eprintln!(
            "henon: D2 {:?} over {:?}, warnings {:?}\n  local slopes {:?}",
            d.d2, d.fit_range, d.warnings, d.local_slopes
        );
        let d2 = d.d2.unwrap();
        assert!((d2 - HENON_D2).abs() < D2_BAND, "{d2}");
    }

    /// Tolerance on the D₂ of a sine (a closed curve, D₂ = 1): the project's D₂ band
    /// (`D2_BAND`, reference-values §1). The deterministic error is far smaller: on a circle of
    /// radius R the arc within a chord r has length 2R·asin(r/2R) = r(1 + r²/24R² + …), so the
    /// slope of ln C against ln r exceeds 1 by about r²/12R², below 2 % at the largest fitted
    /// radius (0.5 sd = 0.35 R).
    const SINE_D2_TOLERANCE: f64 = D2_BAND;

    /// Oracle: a sine embedded with a quarter-period delay is a circle, D₂ = 1.
    #[test]
    fn sine_dimension_is_one() {
        let p = 100.7;
        let x = sine(6000, p);
        let cfg = CorrelationSumConfig {
            radii: Radii::RelativeToSd {
                lo: 0.01,
                hi: 0.5,
                count: 24,
            },
            ..CorrelationSumConfig::new(2, 25)
        };
        let d = correlation_dimension(&x, &cfg, &ScalingRegionConfig::default()).unwrap();
        eprintln!(
            "sine: D2 {:?} over {:?} (w = {}), warnings {:?}",
            d.d2, d.fit_range, d.sum.theiler, d.warnings
        );
        assert!((d.d2.unwrap() - 1.0).abs() < SINE_D2_TOLERANCE);
    }

    /// Oracle: independent noise fills every embedding space (D₂ = m): in a single
    /// embedding the points fill the space (a warning, no number), and over m = 1 … 5 the
    /// estimate never saturates.
    #[test]
    fn white_noise_has_no_dimension() {
        let x = white_noise(5000, 9);
        let cfg = CorrelationSumConfig {
            radii: Radii::RelativeToSd {
                lo: 0.05,
                hi: 1.0,
                count: 20,
            },
            metric: Metric::Maximum,
            ..CorrelationSumConfig::new(4, 1)
        };
        let region = ScalingRegionConfig::default();
        let d = correlation_dimension(&x, &cfg, &region).unwrap();
        eprintln!("noise m = 4: {:?} {:?}", d.fit_slope, d.warnings);
        assert_eq!(d.d2, None);
        assert!(d.warnings.iter().any(|w| matches!(
            w,
            DimensionWarning::FillsEmbeddingSpace { .. } | DimensionWarning::NoPlateau { .. }
        )));
        let scan = correlation_dimension_scan(&x, &cfg, &[1, 2, 3, 4, 5], &region).unwrap();
        assert_eq!(scan.saturated_d2, None);
        assert!(matches!(
            scan.warnings[0],
            DimensionWarning::NoSaturation { .. }
        ));
    }

    /// A 1500-point record estimates the Lorenz D₂ only roughly; the test needs ⌊D₂⌋ = 2.
    const SHORT_RECORD_D2_RANGE: std::ops::Range<f64> = 2.0..3.0;

    /// Oracle: Smith's rule for D₂ ≈ 2 needs 42² = 1764 samples; a 1500-sample Lorenz
    /// record keeps its D₂ but carries the warning.
    #[test]
    fn smith_warning_on_a_short_record() {
        let x = lorenz_x(1500);
        let cfg = CorrelationSumConfig {
            radii: Radii::RelativeToSd {
                lo: 0.05,
                hi: 0.5,
                count: 16,
            },
            ..CorrelationSumConfig::new(3, 19)
        };
        let d = correlation_dimension(&x, &cfg, &ScalingRegionConfig::default()).unwrap();
        eprintln!("lorenz 1500: D2 {:?}, {:?}", d.d2, d.warnings);
        assert!(d.d2.is_some_and(|v| SHORT_RECORD_D2_RANGE.contains(&v)));
        assert!(d
            .warnings
            .iter()
            .any(|w| matches!(w, DimensionWarning::SmithCriterionNotMet(s) if !s.met)));
    }

    /// Oracle: a sum with no usable radius gives a warning, not a NaN.
    #[test]
    fn too_few_pairs_is_a_warning() {
        let x = lorenz_x(400);
        let cfg = CorrelationSumConfig {
            theiler: TheilerWindow::Fixed(10),
            radii: Radii::RelativeToSd {
                lo: 1e-4,
                hi: 1e-3,
                count: 5,
            },
            ..CorrelationSumConfig::new(3, 5)
        };
        let d = correlation_dimension(&x, &cfg, &ScalingRegionConfig::default()).unwrap();
        assert_eq!(d.d2, None);
        assert!(matches!(
            d.warnings[0],
            DimensionWarning::TooFewUsableRadii { .. }
        ));
    }
}
