//! Classification of steady responses from their Poincaré points (and the largest Lyapunov
//! exponent): period-n, quasi-periodic or chaotic.
//!
//! **Period detection.** The section points x₀, x₁, … (selected components) have period p when
//! `max_k ‖x_{k+p} − x_k‖_∞ ≤ tol` over all available k, with p the smallest such value and at
//! least two full repetitions present (len ≥ 2p). The tolerance is relative to the attractor's
//! size: `tol = relative_tolerance · size + absolute_tolerance`, where `size` is the largest
//! range (max − min) of the selected components over the section. With 100 section points
//! periods up to 50 can be seen; 128 or more points are needed for period 64.
//!
//! **Non-periodic responses** are split by the sign of the largest Lyapunov exponent when it is
//! known: λ > `chaos_threshold` → chaotic; |λ| ≤ threshold → quasi-periodic (a torus: one zero
//! exponent, the section fills closed curves); λ < −threshold with no period found → a
//! long-period or still-converging periodic response (`NonPeriodic`). Without an exponent the
//! section's structure decides: points on one closed curve ([`section_is_closed_curve`]) →
//! quasi-periodic, otherwise `NonPeriodic` (a strange attractor and a multi-loop torus are
//! not told apart without the exponent).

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
    /// Quasi-periodic: no period up to the detectable limit, largest exponent ≈ 0.
    QuasiPeriodic,
    /// Chaotic: no period, largest exponent > threshold.
    Chaotic,
    /// No period found, and no exponent to decide (or a negative one: long period/transient).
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

/// Settings of the classification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassifySettings {
    /// Largest period looked for (limited further by len/2).
    pub max_period: usize,
    /// Tolerance relative to the attractor's size.
    pub relative_tolerance: f64,
    /// Absolute tolerance floor (units of the data, e.g. C).
    pub absolute_tolerance: f64,
    /// |λ| at or below this is taken as zero (units of the exponent given).
    pub chaos_threshold: f64,
}

impl Default for ClassifySettings {
    /// Periods up to 64; tolerance 10⁻³ of the attractor's size plus 10⁻⁸; |λ| ≤ 0.01 is zero
    /// (per unit τ for the rotor: 0.063 per revolution — well above the ±0.0013 per unit τ
    /// wander of a torus's exponent over 100 revolutions, well below chaotic values).
    fn default() -> Self {
        ClassifySettings {
            max_period: 64,
            relative_tolerance: 1e-3,
            absolute_tolerance: 1e-8,
            chaos_threshold: 0.01,
        }
    }
}

/// The period of section points (rows), looking at `components`; `None` if none is found.
pub fn detect_period(
    points: &[Vec<f64>],
    components: &[usize],
    settings: &ClassifySettings,
) -> Option<usize> {
    let n = points.len();
    if n < 2 || components.is_empty() {
        return None;
    }
    let mut size = 0.0f64;
    for &c in components {
        let (lo, hi) = points
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p[c]), b.max(p[c]))
            });
        size = size.max(hi - lo);
    }
    if !size.is_finite() {
        return None;
    }
    let tol = settings.relative_tolerance * size + settings.absolute_tolerance;
    let max_p = settings.max_period.min(n / 2);
    (1..=max_p).find(|&p| {
        (0..n - p).all(|k| {
            components
                .iter()
                .all(|&c| (points[k + p][c] - points[k][c]).abs() <= tol)
        })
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

/// Classifies section points, with the largest Lyapunov exponent when known. Without an
/// exponent, the section's structure decides between quasi-periodic (points on one closed
/// curve, [`section_is_closed_curve`] on the first two components) and non-periodic.
pub fn classify(
    points: &[Vec<f64>],
    components: &[usize],
    mle: Option<f64>,
    settings: &ClassifySettings,
) -> ResponseClass {
    if let Some(period) = detect_period(points, components, settings) {
        return ResponseClass::Periodic { period };
    }
    match mle {
        Some(l) if l > settings.chaos_threshold => ResponseClass::Chaotic,
        Some(l) if l.abs() <= settings.chaos_threshold => ResponseClass::QuasiPeriodic,
        None if components.len() >= 2
            && section_is_closed_curve(points, (components[0], components[1])) =>
        {
            ResponseClass::QuasiPeriodic
        }
        _ => ResponseClass::NonPeriodic,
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

    /// Oracle: the logistic map's period-doubling cascade — r = 2.8 period-1, 3.2 period-2,
    /// 3.5 period-4, 3.56 period-8, 3.83 period-3 (the period-3 window); r = 4 has no period
    /// and a positive exponent (ln 2) → chaotic.
    #[test]
    fn logistic_map_periods_and_chaos() {
        let s = ClassifySettings::default();
        for (r, p) in [(2.8, 1), (3.2, 2), (3.5, 4), (3.56, 8), (3.83, 3)] {
            let o = orbit(&Logistic { r }, [0.3], 5000, 200);
            assert_eq!(
                classify(&o, &[0], None, &s),
                ResponseClass::Periodic { period: p },
                "r = {r}"
            );
        }
        let o = orbit(&Logistic { r: 4.0 }, [0.3], 100, 200);
        assert_eq!(
            classify(&o, &[0], Some(std::f64::consts::LN_2), &s),
            ResponseClass::Chaotic
        );
        assert_eq!(classify(&o, &[0], None, &s), ResponseClass::NonPeriodic);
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
        assert_eq!(detect_period(&circle, &[0, 1], &s), None);
        assert_eq!(
            classify(&circle, &[0, 1], Some(0.0), &s),
            ResponseClass::QuasiPeriodic
        );
        let h = orbit(&Henon::default(), [0.1, 0.1], 1000, 300);
        assert_eq!(
            classify(&h, &[0, 1], Some(0.419), &s),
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
            classify(&ellipse, &[0, 1], None, &s),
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
            classify(&disc, &[0, 1], None, &s),
            ResponseClass::NonPeriodic
        );
    }

    /// Period 64 is found when 128 points are present, not with fewer (len ≥ 2p rule).
    #[test]
    fn period_64_needs_128_points() {
        let s = ClassifySettings::default();
        let pts: Vec<Vec<f64>> = (0..128)
            .map(|k| vec![((k % 64) as f64 * 0.37).sin()])
            .collect();
        assert_eq!(detect_period(&pts, &[0], &s), Some(64));
        assert_eq!(detect_period(&pts[..127], &[0], &s), None);
    }
}
