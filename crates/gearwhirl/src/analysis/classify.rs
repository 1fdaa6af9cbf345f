//! Classification of steady responses from their Poincaré points and the largest Lyapunov
//! exponent: period-n, quasi-periodic or chaotic.
//!
//! **Period detection.** Section points x₀, x₁, … (selected components) have period p when
//! `max_k ‖x_{k+p} − x_k‖_∞ ≤ tol` over every available pair, with p the smallest such value
//! and at least `max(min_pairs, p/4)` pairs checked (so `len ≥ p + max(8, p/4)`: periods up to
//! 80 from 100 section points, up to [`ClassifySettings::max_period`] with more). The
//! tolerance follows the integrator's own error estimate ([`period_tolerance`]):
//! `tol = error_multiple · e + relative_floor · size`, with `e` the largest step-doubling
//! local-error estimate of the run (units of the data) and `size` the largest range of the
//! selected components. Two visits of a point of a periodic orbit are computed by the same
//! discrete map and differ only through the integrator's state-dependent choices (sub-step
//! counts), each worth about one local error; the floor covers rounding (a periodic orbit
//! repeats to ~1e-13 of its size in practice). A torus instead returns within
//! `size · 2π‖pρ‖` (ρ its rotation number), which for p ≤ 500 is ≳ 1e-3 of its size — many
//! orders above the tolerance, so a tight tolerance is what lets long periods be accepted
//! without mistaking a torus for one.
//!
//! **The exponent decides the rest** when it is known ([`Exponent`]): its sign counts only
//! when it lies `significance` standard errors (the estimator's own convergence spread, from
//! block means: [`crate::analysis::lyapunov::LyapunovEstimate::standard_error`]) away from
//! zero. λ > significance·SE → chaotic; |λ| ≤ significance·SE → quasi-periodic (a torus: the
//! finite-time exponent of a neutral direction scatters about zero); λ < −significance·SE →
//! a contracting, hence periodic, attractor that the period test did not resolve: if for some
//! p the differences `x_{k+p} − x_k` shrink at the rate the exponent predicts
//! ([`converging_period`]) it is period-p, still converging; otherwise `NonPeriodic` (a period
//! beyond what the section can show). Without an exponent the section's structure decides:
//! points on one closed curve ([`section_is_closed_curve`]) → quasi-periodic, otherwise
//! `NonPeriodic` (a strange attractor and a multi-loop torus are not told apart without it).

use serde::{Deserialize, Serialize};

/// The class of a steady response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "class", rename_all = "kebab-case")]
pub enum ResponseClass {
    /// Period-n at the section (n forcing periods).
    Periodic {
        /// The period n.
        period: usize,
    },
    /// Quasi-periodic: no period, largest exponent zero within its convergence spread.
    QuasiPeriodic,
    /// Chaotic: no period, largest exponent significantly positive.
    Chaotic,
    /// No period found, and either no exponent that decides, or a significantly negative one
    /// (a periodic attractor whose period the section cannot show).
    NonPeriodic,
}

impl ResponseClass {
    /// Short name: `period-n`, `quasi-periodic`, `chaotic`, `non-periodic`.
    pub fn name(&self) -> String {
        match self {
            ResponseClass::Periodic { period } => format!("period-{period}"),
            ResponseClass::QuasiPeriodic => "quasi-periodic".into(),
            ResponseClass::Chaotic => "chaotic".into(),
            ResponseClass::NonPeriodic => "non-periodic".into(),
        }
    }

    /// A small index for colouring: 0 period-1, 1 period-2, 2 period-3…8, 3 period > 8,
    /// 4 quasi-periodic, 5 chaotic, 6 non-periodic.
    pub fn colour_index(&self) -> u8 {
        match self {
            ResponseClass::Periodic { period: 1 } => 0,
            ResponseClass::Periodic { period: 2 } => 1,
            ResponseClass::Periodic { period } if *period <= 8 => 2,
            ResponseClass::Periodic { .. } => 3,
            ResponseClass::QuasiPeriodic => 4,
            ResponseClass::Chaotic => 5,
            ResponseClass::NonPeriodic => 6,
        }
    }

    /// Names of the colour indices, in order.
    pub const COLOUR_NAMES: [&'static str; 7] = [
        "period-1",
        "period-2",
        "period-3…8",
        "period > 8",
        "quasi-periodic",
        "chaotic",
        "non-periodic",
    ];
}

/// A largest Lyapunov exponent with its convergence spread, in any unit of time, and the time
/// between two section points in that unit (2π for a rotor's exponent per unit τ and its
/// once-per-revolution section; 1 for a map).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exponent {
    /// The estimate.
    pub value: f64,
    /// Its standard error (NaN when unknown: the sign is then not trusted).
    pub standard_error: f64,
    /// Time between section points, in the exponent's unit of time.
    pub section_interval: f64,
}

impl Exponent {
    /// `value / standard_error`: ±∞ for an exact non-zero exponent (standard error 0), 0 for
    /// an exact zero, NaN when the error is unknown.
    pub fn significance(&self) -> f64 {
        if self.standard_error == 0.0 {
            if self.value == 0.0 {
                0.0
            } else {
                self.value.signum() * f64::INFINITY
            }
        } else {
            self.value / self.standard_error
        }
    }
}

/// Settings of the classification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassifySettings {
    /// Largest period looked for (limited further by the number of section points).
    pub max_period: usize,
    /// Least number of pairs `(x_k, x_{k+p})` a period must be checked on (also ≥ p/4).
    pub min_pairs: usize,
    /// Multiple of the run's local-error estimate in the period tolerance.
    pub error_multiple: f64,
    /// Part of the attractor's size in the period tolerance (the rounding floor).
    pub relative_floor: f64,
    /// Standard errors an exponent must be away from zero for its sign to count.
    pub significance: f64,
}

impl Default for ClassifySettings {
    /// Periods up to 512; at least 8 pairs; tolerance 10 local errors plus 1e-9 of the size;
    /// a sign counts at 3 standard errors (a zero exponent is called non-zero by chance in
    /// ~0.3 % of runs if its block means scatter normally; tori measured in the seed-000 sweeps
    /// stay within 1.5 standard errors).
    fn default() -> Self {
        ClassifySettings {
            max_period: 512,
            min_pairs: 8,
            error_multiple: 10.0,
            relative_floor: 1e-9,
            significance: 3.0,
        }
    }
}

/// How a response was classified.
#[derive(Debug, Clone, PartialEq)]
pub struct Classification {
    /// The class.
    pub class: ResponseClass,
    /// The period tolerance used (units of the data).
    pub tolerance: f64,
    /// Largest `|x_{k+p} − x_k|` at the detected period (units of the data), if one was found.
    pub period_residual: Option<f64>,
    /// The period was inferred from differences shrinking at the exponent's rate (the orbit
    /// was still converging), not from repetition within the tolerance.
    pub converging: bool,
    /// The reason in words.
    pub reason: String,
}

/// The largest range (max − min) of the selected components over the section.
fn size_of(points: &[Vec<f64>], components: &[usize]) -> f64 {
    let mut size = 0.0f64;
    for &c in components {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p[c]), b.max(p[c]))
            });
        size = size.max(hi - lo);
    }
    size
}

/// The period tolerance `error_multiple · e + relative_floor · size` (module docs), with `e`
/// the run's largest local-error estimate (0 for an exact map; a NaN, "not measured", counts
/// as 0: a fixed-step run without probes is one fixed map and repeats to rounding).
pub fn period_tolerance(
    points: &[Vec<f64>],
    components: &[usize],
    error_estimate: f64,
    settings: &ClassifySettings,
) -> f64 {
    let e = if error_estimate.is_finite() {
        error_estimate.max(0.0)
    } else {
        0.0
    };
    settings.error_multiple * e + settings.relative_floor * size_of(points, components)
}

/// The largest period `p` the section can show: `len ≥ p + max(min_pairs, p/4)`.
fn largest_period(n: usize, settings: &ClassifySettings) -> usize {
    (1..=settings.max_period.min(n))
        .take_while(|&p| n >= p + settings.min_pairs.max(p.div_ceil(4)))
        .last()
        .unwrap_or(0)
}

/// `max_c |x_{k+p,c} − x_{k,c}|` for every pair k.
fn differences<'a>(
    points: &'a [Vec<f64>],
    components: &'a [usize],
    p: usize,
) -> impl Iterator<Item = f64> + 'a {
    (0..points.len() - p).map(move |k| {
        components
            .iter()
            .map(|&c| (points[k + p][c] - points[k][c]).abs())
            .fold(0.0, f64::max)
    })
}

/// The smallest period of section points (rows) on `components` within `tolerance`, and its
/// largest difference; `None` if none is found (module docs).
pub fn detect_period(
    points: &[Vec<f64>],
    components: &[usize],
    tolerance: f64,
    settings: &ClassifySettings,
) -> Option<(usize, f64)> {
    if points.len() < 2 || components.is_empty() || !tolerance.is_finite() {
        return None;
    }
    (1..=largest_period(points.len(), settings)).find_map(|p| {
        let mut worst = 0.0f64;
        for d in differences(points, components, p) {
            if d > tolerance || d.is_nan() {
                return None;
            }
            worst = worst.max(d);
        }
        Some((p, worst))
    })
}

/// A period whose differences `x_{k+p} − x_k` shrink at the rate of a negative exponent: over
/// the pairs of the section split into halves h points apart, the largest difference of the
/// second half over that of the first is at most `exp(½·λ·Δ·h)` (at least half the decay
/// the exponent predicts, λ per unit time, Δ the section interval), and the predicted decay
/// is at least a factor 2 (else the section is too short to tell). The smallest such p.
pub fn converging_period(
    points: &[Vec<f64>],
    components: &[usize],
    exponent: &Exponent,
    settings: &ClassifySettings,
) -> Option<usize> {
    let g = exponent.value * exponent.section_interval;
    if components.is_empty() || g.is_nan() || g >= 0.0 {
        return None;
    }
    (1..=largest_period(points.len(), settings)).find(|&p| {
        let d: Vec<f64> = differences(points, components, p).collect();
        let h = d.len() / 2;
        let predicted = g * h as f64;
        if predicted > -std::f64::consts::LN_2 {
            return false;
        }
        let first = d[..h].iter().copied().fold(0.0, f64::max);
        let second = d[d.len() - h..].iter().copied().fold(0.0, f64::max);
        first > 0.0 && (second / first).ln() <= 0.5 * predicted
    })
}

/// Whether section points projected on the plane of components `(a, b)` lie on one closed
/// curve around their centroid (the section of a torus): sorted by angle about the centroid,
/// the closed polyline through them is at most `1.5×` the perimeter of their convex hull.
/// Points scattered over an area (a strange attractor's section, or noise) give a polyline many
/// times longer. Needs at least 16 points.
pub fn section_is_closed_curve(points: &[Vec<f64>], (a, b): (usize, usize)) -> bool {
    let n = points.len();
    if n < 16 {
        return false;
    }
    let (cx, cy) = points
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p[a], y + p[b]));
    let (cx, cy) = (cx / n as f64, cy / n as f64);
    let mut pts: Vec<(f64, f64)> = points.iter().map(|p| (p[a], p[b])).collect();
    pts.sort_by(|p, q| {
        (p.1 - cy)
            .atan2(p.0 - cx)
            .total_cmp(&(q.1 - cy).atan2(q.0 - cx))
    });
    let closed = |v: &[(f64, f64)]| -> f64 {
        (0..v.len())
            .map(|k| {
                let (p, q) = (v[k], v[(k + 1) % v.len()]);
                (q.0 - p.0).hypot(q.1 - p.1)
            })
            .sum()
    };
    let polyline = closed(&pts);
    // Convex hull (monotone chain) perimeter.
    let mut s = pts.clone();
    s.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1)));
    let cross = |o: (f64, f64), p: (f64, f64), q: (f64, f64)| {
        (p.0 - o.0) * (q.1 - o.1) - (p.1 - o.1) * (q.0 - o.0)
    };
    let mut hull: Vec<(f64, f64)> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 {
            Box::new(s.iter())
        } else {
            Box::new(s.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    let perimeter = closed(&hull);
    perimeter > 0.0 && polyline <= 1.5 * perimeter
}

/// Classifies section points (module docs): `error_estimate` is the run's largest local-error
/// estimate (units of the data; 0 for an exact map), `exponent` the largest Lyapunov exponent
/// with its spread when known.
pub fn classify(
    points: &[Vec<f64>],
    components: &[usize],
    error_estimate: f64,
    exponent: Option<Exponent>,
    settings: &ClassifySettings,
) -> Classification {
    let tolerance = period_tolerance(points, components, error_estimate, settings);
    let done = |class, period_residual, converging, reason: String| Classification {
        class,
        tolerance,
        period_residual,
        converging,
        reason,
    };
    if let Some((period, residual)) = detect_period(points, components, tolerance, settings) {
        return done(
            ResponseClass::Periodic { period },
            Some(residual),
            false,
            format!("the section repeats every {period} points to {residual:.1e} (tolerance {tolerance:.1e})"),
        );
    }
    let k = settings.significance;
    match exponent {
        Some(e) if e.standard_error.is_finite() => {
            let t = e.significance();
            if t > k {
                done(
                    ResponseClass::Chaotic,
                    None,
                    false,
                    format!(
                        "no period; λ = {:.3e} is {t:.1} standard errors above zero",
                        e.value
                    ),
                )
            } else if t >= -k {
                done(
                    ResponseClass::QuasiPeriodic,
                    None,
                    false,
                    format!(
                        "no period; λ = {:.3e} is within {k} standard errors ({:.1e}) of zero",
                        e.value, e.standard_error
                    ),
                )
            } else if let Some(period) = converging_period(points, components, &e, settings) {
                done(
                    ResponseClass::Periodic { period },
                    None,
                    true,
                    format!(
                        "λ = {:.3e} is {:.1} standard errors below zero and the section's \
                         period-{period} differences shrink at its rate (still converging)",
                        e.value, -t
                    ),
                )
            } else {
                done(
                    ResponseClass::NonPeriodic,
                    None,
                    false,
                    format!(
                        "λ = {:.3e} is {:.1} standard errors below zero (a periodic attractor) \
                         but no period ≤ {} shows in the section",
                        e.value,
                        -t,
                        largest_period(points.len(), settings)
                    ),
                )
            }
        }
        Some(e) => done(
            ResponseClass::NonPeriodic,
            None,
            false,
            format!(
                "no period; λ = {:.3e} has no convergence spread to decide its sign",
                e.value
            ),
        ),
        None if components.len() >= 2
            && section_is_closed_curve(points, (components[0], components[1])) =>
        {
            done(
                ResponseClass::QuasiPeriodic,
                None,
                false,
                "no period; the section lies on one closed curve (no exponent)".into(),
            )
        }
        None => done(
            ResponseClass::NonPeriodic,
            None,
            false,
            "no period and no exponent".into(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{Henon, Logistic};
    use crate::system::DiscreteMap;

    fn orbit<M: DiscreteMap<N>, const N: usize>(
        m: &M,
        x0: [f64; N],
        skip: usize,
        n: usize,
    ) -> Vec<Vec<f64>> {
        let mut x = x0;
        let mut out = Vec::new();
        for k in 0..skip + n {
            let mut y = [0.0; N];
            m.iterate(&x, &mut y);
            x = y;
            if k >= skip {
                out.push(x.to_vec());
            }
        }
        out
    }

    /// An exact exponent (standard error 0), per iteration.
    fn exact(value: f64) -> Option<Exponent> {
        Some(Exponent {
            value,
            standard_error: 0.0,
            section_interval: 1.0,
        })
    }

    /// Oracle: the logistic map's period-doubling cascade — r = 2.8 period-1, 3.2 period-2,
    /// 3.5 period-4, 3.56 period-8, 3.83 period-3 (the period-3 window); r = 4 has no period
    /// and a positive exponent (ln 2) → chaotic. An exact map: error estimate 0, so the
    /// tolerance is the rounding floor alone, which the 5 000-iteration transients reach.
    #[test]
    fn logistic_map_periods_and_chaos() {
        let s = ClassifySettings::default();
        for (r, p) in [(2.8, 1), (3.2, 2), (3.5, 4), (3.56, 8), (3.83, 3)] {
            let o = orbit(&Logistic { r }, [0.3], 5000, 200);
            assert_eq!(
                classify(&o, &[0], 0.0, None, &s).class,
                ResponseClass::Periodic { period: p },
                "r = {r}"
            );
        }
        let o = orbit(&Logistic { r: 4.0 }, [0.3], 100, 200);
        assert_eq!(
            classify(&o, &[0], 0.0, exact(std::f64::consts::LN_2), &s).class,
            ResponseClass::Chaotic
        );
        assert_eq!(
            classify(&o, &[0], 0.0, None, &s).class,
            ResponseClass::NonPeriodic
        );
    }

    /// Oracle: a rotation by an irrational angle (golden mean) is quasi-periodic: no period up
    /// to 64 in 200 points, and with λ = 0 it is classified quasi-periodic; the Hénon attractor
    /// (λ = 0.419) is chaotic.
    #[test]
    fn torus_and_henon() {
        let s = ClassifySettings::default();
        let w = std::f64::consts::TAU * (5f64.sqrt() - 1.0) / 2.0;
        let circle: Vec<Vec<f64>> = (0..200)
            .map(|k| vec![(k as f64 * w).cos(), (k as f64 * w).sin()])
            .collect();
        assert_eq!(detect_period(&circle, &[0, 1], 1e-9, &s), None);
        assert_eq!(
            classify(&circle, &[0, 1], 0.0, exact(0.0), &s).class,
            ResponseClass::QuasiPeriodic
        );
        let h = orbit(&Henon::default(), [0.1, 0.1], 1000, 300);
        assert_eq!(
            classify(&h, &[0, 1], 0.0, exact(0.419), &s).class,
            ResponseClass::Chaotic
        );
    }

    /// Section structure: points of an irrational rotation on an ellipse lie on one closed
    /// curve (→ quasi-periodic without an exponent); points scattered uniformly over a disc
    /// do not (→ non-periodic).
    #[test]
    fn closed_curve_structure() {
        let s = ClassifySettings::default();
        let w = std::f64::consts::TAU * (5f64.sqrt() - 1.0) / 2.0;
        let ellipse: Vec<Vec<f64>> = (0..100)
            .map(|k| vec![2.0 * (k as f64 * w).cos(), 0.5 * (k as f64 * w).sin()])
            .collect();
        assert!(section_is_closed_curve(&ellipse, (0, 1)));
        assert_eq!(
            classify(&ellipse, &[0, 1], 0.0, None, &s).class,
            ResponseClass::QuasiPeriodic
        );
        let mut seed = 7u64;
        let mut r = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let disc: Vec<Vec<f64>> = (0..100)
            .map(|_| {
                let (a, t) = (r().sqrt(), r() * std::f64::consts::TAU);
                vec![a * t.cos(), a * t.sin()]
            })
            .collect();
        assert!(!section_is_closed_curve(&disc, (0, 1)));
        assert_eq!(
            classify(&disc, &[0, 1], 0.0, None, &s).class,
            ResponseClass::NonPeriodic
        );
    }

    /// Long periods: period 200 is found from 250 points (50 pairs ≥ 200/4), not from 249;
    /// period 64 needs 80 points (16 pairs). A period-200 sequence.
    #[test]
    fn long_periods_need_a_quarter_period_of_pairs() {
        let s = ClassifySettings::default();
        let seq = |p: usize, n: usize| -> Vec<Vec<f64>> {
            (0..n)
                .map(|k| vec![((k % p) as f64 * 0.37).sin()])
                .collect()
        };
        assert_eq!(
            detect_period(&seq(200, 250), &[0], 1e-12, &s).map(|r| r.0),
            Some(200)
        );
        assert_eq!(detect_period(&seq(200, 249), &[0], 1e-12, &s), None);
        assert_eq!(
            detect_period(&seq(64, 80), &[0], 1e-12, &s).map(|r| r.0),
            Some(64)
        );
        assert_eq!(detect_period(&seq(64, 79), &[0], 1e-12, &s), None);
    }

    /// The tolerance follows the error estimate: points repeating to 1e-7 have period 2 for a
    /// run whose local-error estimate is 1e-7 (tolerance 1e-6 + floor) but not for an exact
    /// map (error estimate 0, tolerance 1e-9 of the size).
    #[test]
    fn period_tolerance_follows_the_error_estimate() {
        let s = ClassifySettings::default();
        let pts: Vec<Vec<f64>> = (0..100)
            .map(|k| {
                vec![if k % 2 == 0 { 0.5 } else { -0.5 } + 1e-7 * ((k * 7 % 11) as f64 / 11.0)]
            })
            .collect();
        assert_eq!(
            classify(&pts, &[0], 1e-7, None, &s).class,
            ResponseClass::Periodic { period: 2 }
        );
        assert_ne!(
            classify(&pts, &[0], 0.0, None, &s).class,
            ResponseClass::Periodic { period: 2 }
        );
        let tol = period_tolerance(&pts, &[0], 1e-7, &s);
        assert!(
            (tol - (1e-6 + 1e-9 * (1.0 + 1e-7 * 10.0 / 11.0))).abs() < 1e-15,
            "{tol}"
        );
        // A NaN ("not measured") error estimate counts as an exact map.
        assert_eq!(
            period_tolerance(&pts, &[0], f64::NAN, &s),
            period_tolerance(&pts, &[0], 0.0, &s)
        );
    }

    /// A zero exponent within its spread is quasi-periodic, the same value with a spread ten
    /// times smaller is not: |λ| = 0.004 with SE 0.002 (2 SE) → quasi-periodic; with SE
    /// 0.0002 (20 SE) → chaotic for +0.004, and for −0.004 a contracting orbit.
    #[test]
    fn zero_is_decided_by_the_convergence_spread() {
        let s = ClassifySettings::default();
        let w = std::f64::consts::TAU * (5f64.sqrt() - 1.0) / 2.0;
        let circle: Vec<Vec<f64>> = (0..100)
            .map(|k| vec![(k as f64 * w).cos(), (k as f64 * w).sin()])
            .collect();
        let e = |value: f64, standard_error: f64| {
            Some(Exponent {
                value,
                standard_error,
                section_interval: std::f64::consts::TAU,
            })
        };
        let c = |x| classify(&circle, &[0, 1], 0.0, x, &s).class;
        assert_eq!(c(e(0.004, 0.002)), ResponseClass::QuasiPeriodic);
        assert_eq!(c(e(-0.004, 0.002)), ResponseClass::QuasiPeriodic);
        assert_eq!(c(e(0.004, 0.0002)), ResponseClass::Chaotic);
        assert_eq!(c(e(-0.004, 0.0002)), ResponseClass::NonPeriodic);
        assert_eq!(c(e(0.004, f64::NAN)), ResponseClass::NonPeriodic);
    }

    /// Oracle: a fixed point approached along a spiral, x_k = c + a·μᵏ with |μ| = e^{2πλ},
    /// λ = −0.003 per unit time, section interval 2π (so the differences shrink by
    /// e^{2πλ·50} = 0.39 over the 50 points between the halves of 100 points), starting 1e-2
    /// away: the differences are far above the tolerance, but with the exponent known to be
    /// negative the section is period-1, still converging. A torus-like rotation with the
    /// same negative exponent does not shrink and stays non-periodic.
    #[test]
    fn converging_orbit_is_periodic_by_its_exponent() {
        let s = ClassifySettings::default();
        let lambda = -0.003;
        let g = lambda * std::f64::consts::TAU;
        let spiral: Vec<Vec<f64>> = (0..100)
            .map(|k| {
                let r = 1e-2 * (g * k as f64).exp();
                let th = 2.1 * k as f64;
                vec![0.3 + r * th.cos(), -0.2 + r * th.sin()]
            })
            .collect();
        let e = Exponent {
            value: lambda,
            standard_error: 1e-4,
            section_interval: std::f64::consts::TAU,
        };
        let c = classify(&spiral, &[0, 1], 1e-6, Some(e), &s);
        assert_eq!(c.class, ResponseClass::Periodic { period: 1 });
        assert!(c.converging);
        let w = std::f64::consts::TAU * (5f64.sqrt() - 1.0) / 2.0;
        let circle: Vec<Vec<f64>> = (0..100)
            .map(|k| vec![(k as f64 * w).cos(), (k as f64 * w).sin()])
            .collect();
        assert_eq!(
            classify(&circle, &[0, 1], 1e-6, Some(e), &s).class,
            ResponseClass::NonPeriodic
        );
    }
}
