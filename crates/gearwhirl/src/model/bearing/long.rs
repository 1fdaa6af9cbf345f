//! Long (Sommerfeld) journal bearing with a π film (half-Sommerfeld), smooth and laminar.
//!
//! # Frame and signs (spec seed000 §5.1, §5.3)
//! Same fixed frame as the short bearing: Θ from +x toward +y, journal spinning in +Θ with
//! unit speed (velocities per τ = ωt), (x, y) = journal − bearing centre in units of C,
//! ε = |(x, y)|, φ = atan2(y, x), ε′ = (x x′ + y y′)/ε, φ′ = (x y′ − y x′)/ε². With θ
//! measured from the **maximum** film in the rotation direction (θ = Θ − φ − π),
//! H = 1 + ε cos θ and the dimensionless pressure P (scaled by 6μR²ω/C²) solves
//!
//! ```text
//! d/dθ (H³ dP/dθ) = −(1 − 2φ′) ε sin θ + 2 ε′ cos θ,   P(0) = P(π) = 0,
//! ```
//!
//! on the fixed arc θ ∈ (0, π) (the π film: the arc does not move with the velocities).
//! The force on the journal, F = −∫∫ p (cos Θ, sin Θ) R dΘ dz, in units of
//! **6μR³Lω/C²** is F_r = ∫₀^π P cos θ dθ (outward positive), F_t = ∫₀^π P sin θ dθ
//! (positive in the rotation direction); F_x = F_r cos φ − F_t sin φ,
//! F_y = F_r sin φ + F_t cos φ.
//!
//! # Sources
//! The closed form is spec §5.3 \[STD\]: the static part is the classical half-Sommerfeld
//! solution (Sommerfeld 1904; standard in textbooks, e.g. Hamrock, *Fundamentals of Fluid
//! Film Lubrication*), the squeeze part the π-film solution of the same boundary-value
//! problem (the constant of integration fixed by P(π) = 0, which gives the
//! π − 16/(π(2+ε²)) term). It is verified against [`long_bearing_quadrature`], which solves
//! the boundary-value problem by two nested quadratures.

use super::quadrature::GaussLegendre;
use super::short::polar_state;
use std::f64::consts::PI;

/// Long-bearing π film (spec §5.3), polar, **native units 6μR³Lω/C²**, unit positive spin.
///
/// `eps` = ε ∈ [0, 1), `eps_dot` = ε′, `phi_dot` = φ′ (per τ = ωt). Returns (F_r, F_t),
/// F_r outward positive, F_t positive in the rotation direction:
///
/// ```text
/// F_r = −[ 2ε²(1−2φ′)/((2+ε²)(1−ε²)) + ε′ (π − 16/(π(2+ε²)))/(1−ε²)^{3/2} ]
/// F_t =    π ε (1−2φ′)/((2+ε²)(1−ε²)^{1/2}) + 4 ε ε′/((2+ε²)(1−ε²))
/// ```
#[inline]
pub fn long_pi_film_polar(eps: f64, eps_dot: f64, phi_dot: f64) -> (f64, f64) {
    long_pi_film_polar_kernel(eps, eps_dot, eps * phi_dot)
}

/// The closed form with εφ′ in place of φ′ (finite at ε = 0).
#[inline(always)]
fn long_pi_film_polar_kernel(eps: f64, eps_dot: f64, eps_phi_dot: f64) -> (f64, f64) {
    let e2 = eps * eps;
    let r = 1.0 - e2;
    let sr = r.sqrt();
    let d = 2.0 + e2;
    let wedge = eps - 2.0 * eps_phi_dot; // ε(1 − 2φ′)
    let f_r = -(2.0 * eps * wedge / (d * r) + eps_dot * (PI - 16.0 / (PI * d)) / (r * sr));
    let f_t = PI * wedge / (d * sr) + 4.0 * eps * eps_dot / (d * r);
    (f_r, f_t)
}

/// Long-bearing π film (spec §5.3) in Cartesian form, **native units 6μR³Lω/C²**, unit
/// positive spin; arguments and frame as `short::capone_force`. Multiply by
/// [`long_to_short_units`] to express it in units of the short-bearing F_B.
///
/// At ε = 0 the fixed arc needs an attitude and φ = 0 is taken. Unlike the short π film the
/// Cartesian long law is *not* continuous there under squeeze: the radial and tangential
/// squeeze coefficients differ (π − 8/π against π), so the limit depends on the direction of
/// approach. The static part and the wedge part are continuous.
#[inline]
pub fn long_pi_film_force(x: f64, y: f64, xd: f64, yd: f64) -> [f64; 2] {
    let (eps, c, s, eps_dot, eps_phi_dot) = polar_state(x, y, xd, yd);
    let (f_r, f_t) = long_pi_film_polar_kernel(eps, eps_dot, eps_phi_dot);
    [f_r * c - f_t * s, f_r * s + f_t * c]
}

/// Factor converting a force in the long-bearing unit 6μR³Lω/C² into the short-bearing
/// unit F_B = μωRL³/(4C²): 6μR³Lω/C² ÷ μωRL³/(4C²) = 24 R²/L².
///
/// `radius_over_length` = R/L (journal radius over bearing length). Pass the result as the
/// `long_to_short` argument of `FilmLaw::force_unit_spin`.
#[inline]
pub fn long_to_short_units(radius_over_length: f64) -> f64 {
    24.0 * radius_over_length * radius_over_length
}

/// Gauss–Legendre order of every level of [`long_bearing_quadrature`]: the integrands
/// (P cos θ, Q/H³, 1/H³) are analytic on [0, π], so 12 points on panels of width π/48
/// reach round-off for ε ≤ 0.9.
const ORACLE_GL_ORDER: usize = 12;

/// Order of the single-panel rule for Q(θ) = ∫₀^θ rhs: rhs is a trigonometric polynomial of
/// degree 1 on an interval of length ≤ π, whose Gauss–Legendre error with 16 points is
/// below 1e-20.
const ORACLE_Q_ORDER: usize = 16;

/// Fewest panels over [0, π] the oracle accepts.
const ORACLE_MIN_PANELS: usize = 8;

/// Test oracle: solves d/dθ(H³ dP/dθ) = −(1 − 2φ′)ε sin θ + 2ε′ cos θ, P(0) = P(π) = 0, by
/// quadrature and integrates the force (units 6μR³Lω/C²). Returns (F_r, F_t).
///
/// Integrating once, H³P′ = Q(θ) + c with Q(θ) = ∫₀^θ rhs (Gauss–Legendre, not its
/// antiderivative); integrating again, P(θ) = A(θ) + c B(θ) with A = ∫₀^θ Q/H³ and
/// B = ∫₀^θ 1/H³ (cumulative composite Gauss–Legendre on `n_panels` panels, the partial
/// panel up to each node by its own rule). P(π) = 0 fixes c = −A(π)/B(π), and
/// F_r = ∫₀^π P cos θ, F_t = ∫₀^π P sin θ on the same panels. The pressure is not clipped
/// (π film). Allocates; not for hot paths. Requires 0 ≤ ε < 1.
pub fn long_bearing_quadrature(
    eps: f64,
    eps_dot: f64,
    phi_dot: f64,
    n_panels: usize,
) -> (f64, f64) {
    let n = n_panels.max(ORACLE_MIN_PANELS);
    let gl = GaussLegendre::new(ORACLE_GL_ORDER);
    let gq = GaussLegendre::new(ORACLE_Q_ORDER);
    let wedge = (1.0 - 2.0 * phi_dot) * eps;
    let q = |t: f64| -> f64 {
        let [v] = gq.integrate(0.0, t, |s| [-wedge * s.sin() + 2.0 * eps_dot * s.cos()]);
        v
    };
    let inv_h3 = |t: f64| (1.0 + eps * t.cos()).powi(-3);
    let ab = |lo: f64, hi: f64| {
        gl.integrate(lo, hi, |t| {
            let w = inv_h3(t);
            [q(t) * w, w]
        })
    };
    let width = PI / n as f64;
    let edge = |k: usize| if k == n { PI } else { width * k as f64 };
    // Cumulative A and B at the panel edges.
    let mut cum = vec![[0.0; 2]; n + 1];
    for k in 0..n {
        let v = ab(edge(k), edge(k + 1));
        cum[k + 1] = [cum[k][0] + v[0], cum[k][1] + v[1]];
    }
    let c = -cum[n][0] / cum[n][1];
    let mut f = [0.0; 2];
    for k in 0..n {
        let lo = edge(k);
        let v = gl.integrate(lo, edge(k + 1), |t| {
            let part = ab(lo, t);
            let p = (cum[k][0] + part[0]) + c * (cum[k][1] + part[1]);
            [p * t.cos(), p * t.sin()]
        });
        f[0] += v[0];
        f[1] += v[1];
    }
    (f[0], f[1])
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{random_state, rel_err, SplitMix64};
    use super::*;

    /// Acceptance level against the quadrature oracle (the brief's < 1e-5 relative); the
    /// oracle is good to ~1e-12, so the measured error is far below this.
    const QUADRATURE_REL_TOL: f64 = 1e-5;

    /// Absolute floor (units 6μR³Lω/C²) added to |F| in relative errors; sampled forces are
    /// O(0.01 … 10), the floor only matters for states with F → 0.
    const FORCE_FLOOR: f64 = 1e-9;

    /// Closed form against closed form: round-off only (terms ≤ ~10× |F| for ε ≤ 0.9).
    const ALGEBRAIC_REL_TOL: f64 = 1e-12;

    /// Panels of the oracle over [0, π].
    const N_PANELS: usize = 48;

    /// Random states per randomised test (≥ 200).
    const N_STATES: usize = 250;

    /// Oracle: [`long_bearing_quadrature`] (the boundary-value problem solved by nested
    /// quadrature) at random states, |(x, y)| ≤ 0.9, velocities in [−1, 1], compared in polar
    /// form with [`long_pi_film_polar`] and, rotated to Cartesian by the definitions of
    /// §5.1, with [`long_pi_film_force`]. Tolerance [`QUADRATURE_REL_TOL`] relative to |F| +
    /// [`FORCE_FLOOR`].
    #[test]
    fn long_pi_film_matches_boundary_value_quadrature() {
        let mut rng = SplitMix64::new(0x1096_0001);
        let mut worst: f64 = 0.0;
        for _ in 0..N_STATES {
            let [x, y, xd, yd] = random_state(&mut rng);
            let eps = x.hypot(y);
            let phi = y.atan2(x);
            let eps_dot = (x * xd + y * yd) / eps;
            let phi_dot = (x * yd - y * xd) / (eps * eps);
            let (qr, qt) = long_bearing_quadrature(eps, eps_dot, phi_dot, N_PANELS);
            let (fr, ft) = long_pi_film_polar(eps, eps_dot, phi_dot);
            let e = rel_err([fr, ft], [qr, qt], FORCE_FLOOR);
            worst = worst.max(e);
            assert!(
                e < QUADRATURE_REL_TOL,
                "ε={eps}: ({fr},{ft}) vs ({qr},{qt}) ({e:e})"
            );
            let (s, c) = phi.sin_cos();
            let q_cart = [qr * c - qt * s, qr * s + qt * c];
            let f = long_pi_film_force(x, y, xd, yd);
            let ec = rel_err(f, q_cart, FORCE_FLOOR);
            worst = worst.max(ec);
            assert!(ec < QUADRATURE_REL_TOL, "{f:?} vs {q_cart:?} ({ec:e})");
        }
        eprintln!("long_pi_film vs BVP quadrature: max rel err {worst:.3e}");
    }

    /// Beyond the brief's range: ε ∈ [0.9, 0.99]. Oracle: [`long_bearing_quadrature`] with
    /// 256 panels (the 1/H³ peak narrows to ~0.14 rad). Tolerance [`QUADRATURE_REL_TOL`].
    #[test]
    fn long_pi_film_matches_quadrature_at_high_eccentricity() {
        let mut rng = SplitMix64::new(0x1096_0003);
        let mut worst: f64 = 0.0;
        for _ in 0..50 {
            let eps = rng.uniform(0.9, 0.99);
            let (eps_dot, phi_dot) = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
            let q = long_bearing_quadrature(eps, eps_dot, phi_dot, 256);
            let f = long_pi_film_polar(eps, eps_dot, phi_dot);
            let e = rel_err([f.0, f.1], [q.0, q.1], FORCE_FLOOR);
            worst = worst.max(e);
            assert!(e < QUADRATURE_REL_TOL, "ε={eps}: {f:?} vs {q:?} ({e:e})");
        }
        eprintln!("long_pi_film at 0.9 ≤ ε ≤ 0.99 vs quadrature: max rel err {worst:.3e}");
    }

    /// Static limit (ε′ = φ′ = 0). Oracles: (1) the classical half-Sommerfeld pressure
    /// P = ε(2 + ε cos θ) sin θ/((2+ε²)(1+ε cos θ)²) integrated on (0, π) by Gauss–Legendre
    /// (independent of the boundary-value oracle); (2) the textbook load
    /// |F| = ε√(π²(1−ε²) + 4ε²)/((2+ε²)(1−ε²)) and attitude tan φ_att = π√(1−ε²)/(2ε);
    /// (3) signs F_r < 0, F_t > 0. Tolerances: [`ALGEBRAIC_REL_TOL`] for (2), 1e-12 for (1)
    /// (48 panels of 12 points resolve the pressure to round-off).
    #[test]
    fn long_pi_film_static_limit() {
        let gl = GaussLegendre::new(12);
        let mut rng = SplitMix64::new(0x1096_0002);
        for _ in 0..N_STATES {
            let eps = rng.uniform(1e-3, 0.9);
            let (fr, ft) = long_pi_film_polar(eps, 0.0, 0.0);
            assert!(fr < 0.0 && ft > 0.0);
            let d = 2.0 + eps * eps;
            let q = gl.integrate_composite(0.0, PI, 48, |t| {
                let h = 1.0 + eps * t.cos();
                let p = eps * (2.0 + eps * t.cos()) * t.sin() / (d * h * h);
                [p * t.cos(), p * t.sin()]
            });
            assert!(rel_err([fr, ft], q, 0.0) < 1e-12, "({fr},{ft}) vs {q:?}");
            let r = 1.0 - eps * eps;
            let mag = eps * (PI * PI * r + 4.0 * eps * eps).sqrt() / (d * r);
            assert!(((fr.hypot(ft) - mag) / mag).abs() < ALGEBRAIC_REL_TOL);
            let tan_att = PI * r.sqrt() / (2.0 * eps);
            assert!(((ft / fr.abs() - tan_att) / tan_att).abs() < ALGEBRAIC_REL_TOL);
            // Cartesian at a random attitude is the rotated polar force.
            let phi = rng.uniform(-PI, PI);
            let f = long_pi_film_force(eps * phi.cos(), eps * phi.sin(), 0.0, 0.0);
            let (s, c) = phi.sin_cos();
            let expect = [fr * c - ft * s, fr * s + ft * c];
            assert!(rel_err(f, expect, 0.0) < ALGEBRAIC_REL_TOL);
        }
    }

    /// Oracle: the unit conversion from its definition, 6μR³Lω/C² ÷ μωRL³/(4C²), evaluated
    /// with arbitrary dimensional values, and the spec's 24R²/L². Tolerance 1e-14 relative
    /// (a handful of multiplications).
    #[test]
    fn long_to_short_conversion() {
        let (mu, omega, r, l, c) = (1.0e-3, 314.0, 0.05, 0.04, 1.0e-4);
        let long_unit = 6.0 * mu * r * r * r * l * omega / (c * c);
        let short_unit = mu * omega * r * l * l * l / (4.0 * c * c);
        let k = long_to_short_units(r / l);
        assert!(((k - long_unit / short_unit) / k).abs() < 1e-14);
        assert!((long_to_short_units(1.0) - 24.0).abs() < 1e-15);
    }

    /// The ε = 0 convention (φ = 0, so ε′ = x′ and εφ′ = y′): the force is
    /// (−(π − 8/π)x′, −πy′), the squeeze film on the arc below the x axis. Oracles: the
    /// closed form evaluated by hand ([`ALGEBRAIC_REL_TOL`]); [`long_bearing_quadrature`] at
    /// ε = 0 with ε′ = x′ for the radial part, and at ε = 1e-7 with εφ′ = y′ for the
    /// tangential part ([`QUADRATURE_REL_TOL`]; the O(ε) remainder is 1e-7).
    #[test]
    fn long_pi_film_at_centre_uses_zero_attitude() {
        let f = long_pi_film_force(0.0, 0.0, 0.7, -0.4);
        let expect = [-(PI - 8.0 / PI) * 0.7, -PI * -0.4];
        assert!(
            rel_err(f, expect, 0.0) < ALGEBRAIC_REL_TOL,
            "{f:?} vs {expect:?}"
        );
        let (qr, _) = long_bearing_quadrature(0.0, 0.7, 0.0, N_PANELS);
        assert!(((qr - expect[0]) / expect[0]).abs() < QUADRATURE_REL_TOL);
        let e = 1e-7;
        let (_, qt) = long_bearing_quadrature(e, 0.0, -0.4 / e, N_PANELS);
        assert!(
            ((qt - expect[1]) / expect[1]).abs() < QUADRATURE_REL_TOL,
            "{qt}"
        );
    }
}
