//! Short (Ocvirk) journal-bearing force laws, smooth film and laminar flow.
//!
//! # Frame and signs (spec seed000 §5.1)
//! Fixed bearing frame; Θ is measured from +x toward +y and the journal spins in the +Θ
//! sense (for the signed law, in the sense of sign ω). (x, y) = journal centre − bearing
//! centre in units of the radial clearance C, and (x′, y′) is its derivative with respect
//! to the time scale of the law (τ = ωt for the unit-spin laws). The film is
//! H(Θ) = h/C = 1 − x cos Θ − y sin Θ (minimum film in the direction of the displacement).
//! The pressure is p = (6μ/h³)(L²/4 − z²)(−S) with S = (ω/2) ∂h/∂Θ + ∂h/∂t, and the force
//! **on the journal** is F = −∫∫ p (cos Θ, sin Θ) R dΘ dz. Cartesian results are
//! [f_x, f_y] in the same frame; polar results are (F_r, F_t) with F_r positive from the
//! bearing centre toward the journal centre (outward) and F_t positive in the direction of
//! rotation.
//!
//! Integrating z analytically (∫(L²/4 − z²) dz = L³/6) gives, in units of
//! F_B = μωRL³/(4C²),
//!
//! ```text
//! f = −4 ∫_{g>0} g(Θ)/H(Θ)³ (cos Θ, sin Θ) dΘ,   g = ½ (Y cos Θ − X sin Θ),
//! X = x − 2y′,  Y = y + 2x′        (X = ωx − 2y′, Y = ωy + 2x′ for a signed speed ω)
//! ```
//!
//! where g = −S/(Cω) is the film's squeeze-plus-wedge action and g > 0 is the Gümbel
//! (p ≥ 0) condition. Because g is a sinusoid of amplitude |(X, Y)|/2, the full-pressure
//! arc is always a half circle whose position moves with the velocities.
//!
//! # Sources
//! - [`capone_force`], [`capone_force_signed`]: spec §5.2 (a), the Capone (1991) closed form
//!   as used by Adiletta, Guido & Rossi (Nonlinear Dynamics 10, 1996) and as coded in the
//!   MATLAB `RotFE` bearing functions (spec source \[S9\]; bibliographic details from the
//!   spec, not re-checked), rewritten algebraically as the reference C kernel `film_tuned`
//!   (`bench/seed000_c/seed000.c`): 2 square roots, 1 arctangent, no explicit start angle.
//!   Verified here against quadrature, so the law rests on its derivation, not on the
//!   citation.
//! - [`pi_film_short_polar`], [`pi_film_short_force`]: spec §5.2 (b), the dynamic short
//!   bearing with a fixed π film (the textbook form of Vance, *Rotordynamics of
//!   Turbomachinery*, and Childs, *Turbomachinery Rotordynamics* \[STD\]/\[MEM\]).
//! - [`short_bearing_quadrature`], [`pi_film_short_quadrature`]: direct quadrature of the
//!   pressure field above, the test oracles (DESIGN §5: every law against its pressure field).

use super::quadrature::GaussLegendre;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// Capone kernel for a given film-action vector (X, Y) (see the module docs), in units of
/// μRL³/(4C²) per unit of the velocities' time scale.
///
/// This is `film_tuned` of the reference C code. The literal form uses the start angle
/// α = atan2(Y, X) − π only through cos α = −X/ρ and sin α = −Y/ρ (ρ = |(X, Y)|), so it is
/// substituted algebraically: the atan2 branch is built in, with no trigonometric call and
/// no sign() pitfall (spec §5.2, *Pitfall*). With W = ρ(y cos α − x sin α) = xY − yX and
/// U = ρ(x cos α + y sin α) = −(xX + yY) the literal G, V, S become `gq`, `a = 3ρV` and
/// `b = 2S`.
///
/// The only branch is ρ = 0, where g ≡ 0, so the pressure and the force vanish identically.
/// This is also the continuous limit: f is positively homogeneous of degree 1 in (X, Y) and
/// bounded for |(X, Y)| = 1 when ε < 1, so f → 0 as (X, Y) → 0. (The C code tests
/// `!(rn > 0)`, which also maps NaN input to 0; here NaN propagates so divergence guards see
/// it.) ρ² − U² ≥ ρ²(1 − ε²) > 0 by Cauchy–Schwarz, so `b` is finite for ε < 1. For ε ≥ 1
/// the film has closed and the result is NaN (checking that is the caller's job, see
/// `StateFault::FilmRupture`).
#[inline(always)]
fn capone_kernel(x: f64, y: f64, qx: f64, qy: f64) -> [f64; 2] {
    let rho2 = qx * qx + qy * qy;
    if rho2 == 0.0 {
        return [0.0, 0.0];
    }
    let r2 = 1.0 - x * x - y * y;
    let rn = rho2.sqrt();
    let sr = r2.sqrt();
    let w = x * qy - y * qx;
    let u = -(x * qx + y * qy);
    let ir2 = 1.0 / r2;
    let gq = 2.0 / sr * (FRAC_PI_2 + (w / (rn * sr)).atan());
    let a = 3.0 * (2.0 * rn + w * gq) * ir2;
    let b = 2.0 * u * rn / (rho2 - u * u);
    [
        -(x * a + qy * gq + qx * b) * ir2,
        -(y * a - qx * gq + qy * b) * ir2,
    ]
}

/// The Capone kernel (as in [`capone_force_signed`]) for any [`Scalar`](crate::autodiff::Scalar): the same operations in the same
/// order, so the `f64` instance equals [`capone_force_signed`] bit for bit (tested), and a dual
/// number instance gives the exact Jacobian of the force with respect to positions, velocities
/// and speed (no step size). The branch at ρ = 0 is taken on the value.
#[inline]
pub fn capone_force_signed_generic<T: crate::autodiff::Scalar>(
    x: T,
    y: T,
    xd: T,
    yd: T,
    omega: T,
) -> [T; 2] {
    let two = T::c(2.0);
    let qx = omega * x - two * yd;
    let qy = omega * y + two * xd;
    let rho2 = qx * qx + qy * qy;
    if rho2.value() == 0.0 {
        return [T::c(0.0), T::c(0.0)];
    }
    let r2 = T::c(1.0) - x * x - y * y;
    let rn = rho2.sqrt();
    let sr = r2.sqrt();
    let w = x * qy - y * qx;
    let u = -(x * qx + y * qy);
    let ir2 = T::c(1.0) / r2;
    let gq = two / sr * (T::c(FRAC_PI_2) + (w / (rn * sr)).atan());
    let a = T::c(3.0) * (two * rn + w * gq) * ir2;
    let b = two * u * rn / (rho2 - u * u);
    [
        -(x * a + qy * gq + qx * b) * ir2,
        -(y * a - qx * gq + qy * b) * ir2,
    ]
}

/// Capone/Adiletta short-bearing force with unit positive spin, cavitated film (p ≥ 0).
///
/// `(x, y)`: journal − bearing centre in units of C (ε = |(x, y)| < 1); `(xd, yd)`: its
/// derivative with respect to τ = ωt. Returns [f_x, f_y], the force on the journal in units
/// of F_B = μωRL³/(4C²). Hot-path kernel: inlined, no allocation, 2 `sqrt` + 1 `atan`, one
/// branch for the degenerate film-action vector X = x − 2y′ = 0, Y = y + 2x′ = 0 (force 0,
/// the exact value and the continuous limit). See the module docs for the frame.
#[inline]
pub fn capone_force(x: f64, y: f64, xd: f64, yd: f64) -> [f64; 2] {
    capone_kernel(x, y, x - 2.0 * yd, y + 2.0 * xd)
}

/// Capone short-bearing force for a signed journal speed `omega` (either rotation sense;
/// `omega = 0` is pure squeeze), cavitated film (p ≥ 0).
///
/// `(xd, yd)` are derivatives with respect to some time scale t_v and `omega` is the journal
/// speed in units of 1/t_v. Returns [f_x, f_y] in units of μRL³/(4C²) per unit of 1/t_v, so
/// `capone_force_signed(x, y, xd, yd, 1.0) == capone_force(x, y, xd, yd)` bit for bit.
///
/// Derivation: S/C = (ω/2)(x sin Θ − y cos Θ) − x′ cos Θ − y′ sin Θ, so −S/C =
/// ½(Y cos Θ − X sin Θ) with X = ωx − 2y′, Y = ωy + 2x′: the unit-spin law with this (X, Y).
/// The force is continuous in ω (through ω = 0) wherever (X, Y) ≠ 0. Reversing the spin is
/// a mirror image: f(x, −y, x′, −y′, −ω) = (f_x, −f_y)(x, y, x′, y′, ω). It is *not* odd
/// under (ω, x′, y′) → −(ω, x′, y′): the cavitated arc moves to its complement, and the
/// difference is the full-film force (tested).
#[inline]
pub fn capone_force_signed(x: f64, y: f64, xd: f64, yd: f64, omega: f64) -> [f64; 2] {
    capone_kernel(x, y, omega * x - 2.0 * yd, omega * y + 2.0 * xd)
}

/// Polar π-film short bearing (spec §5.2 (b)) in its **native units μRL³ω/(2C²) = 2 F_B**.
///
/// `eps` = ε ∈ [0, 1), `eps_dot` = ε′, `phi_dot` = φ′ (derivatives per τ = ωt, unit positive
/// spin). The positive-pressure arc is fixed at θ ∈ (0, π) measured from the maximum film in
/// the rotation direction, whatever the velocities. Returns (F_r, F_t): F_r outward
/// positive, F_t positive in the rotation direction.
///
/// ```text
/// F_r = −[ 2ε²(1 − 2φ′)/(1−ε²)² + π ε′ (1+2ε²)/(1−ε²)^{5/2} ]
/// F_t =    π ε (1 − 2φ′)/(2(1−ε²)^{3/2}) + 4 ε ε′/(1−ε²)²
/// ```
#[inline]
pub fn pi_film_short_polar(eps: f64, eps_dot: f64, phi_dot: f64) -> (f64, f64) {
    pi_film_short_polar_kernel(eps, eps_dot, eps * phi_dot)
}

/// Form (b) written with εφ′ instead of φ′, which stays finite at ε = 0 (εφ′ = x̂ × v).
#[inline(always)]
fn pi_film_short_polar_kernel(eps: f64, eps_dot: f64, eps_phi_dot: f64) -> (f64, f64) {
    let e2 = eps * eps;
    let r = 1.0 - e2;
    let sr = r.sqrt();
    let wedge = eps - 2.0 * eps_phi_dot; // ε(1 − 2φ′)
    let f_r = -(2.0 * eps * wedge / (r * r) + PI * eps_dot * (1.0 + 2.0 * e2) / (r * r * sr));
    let f_t = PI * wedge / (2.0 * r * sr) + 4.0 * eps * eps_dot / (r * r);
    (f_r, f_t)
}

/// Polar state of a Cartesian displacement/velocity: (ε, cos φ, sin φ, ε′, εφ′).
///
/// At ε = 0 the attitude is undefined; φ = 0 is taken (cos φ = 1, sin φ = 0), with ε′ and εφ′
/// the components of the velocity along and across that direction.
#[inline(always)]
pub(crate) fn polar_state(x: f64, y: f64, xd: f64, yd: f64) -> (f64, f64, f64, f64, f64) {
    let eps = x.hypot(y);
    let (c, s) = if eps > 0.0 {
        (x / eps, y / eps)
    } else {
        (1.0, 0.0)
    };
    (eps, c, s, xd * c + yd * s, yd * c - xd * s)
}

/// Polar π-film short bearing (spec §5.2 (b)) converted to Cartesian and to **units of F_B**
/// (twice the native value of [`pi_film_short_polar`]), unit positive spin, same arguments
/// and frame as [`capone_force`].
///
/// F_x = F_r cos φ − F_t sin φ, F_y = F_r sin φ + F_t cos φ. At ε = 0, φ = 0 is used; the
/// Cartesian result is continuous there anyway: it tends to −2π(x′, y′) from every direction
/// (the concentric squeeze film, the same as [`capone_force`] at the centre).
#[inline]
pub fn pi_film_short_force(x: f64, y: f64, xd: f64, yd: f64) -> [f64; 2] {
    let (eps, c, s, eps_dot, eps_phi_dot) = polar_state(x, y, xd, yd);
    let (f_r, f_t) = pi_film_short_polar_kernel(eps, eps_dot, eps_phi_dot);
    [2.0 * (f_r * c - f_t * s), 2.0 * (f_r * s + f_t * c)]
}

/// Gauss–Legendre order per panel in the oracles. The integrand g/H³·(cos, sin) is analytic
/// on every positive arc; with panels of width ≤ 2π/n_theta this order reaches round-off
/// for ε ≤ 0.9 with n_theta ≥ 64 (H³ peak width ≈ 0.47 rad at ε = 0.9).
const ORACLE_GL_ORDER: usize = 12;

/// Fewest sign-detection intervals the oracle accepts: g is a sinusoid with two roots π
/// apart, so any grid finer than π/2 sees every sign change; 8 keeps a margin.
const ORACLE_MIN_GRID: usize = 8;

/// Bisection steps on a cavitation boundary: halving 2π/n ≤ 0.8 rad 64 times reaches the
/// spacing of adjacent doubles. The force error from a boundary error δ is O(δ²) because
/// the integrand vanishes linearly there.
const ORACLE_BISECTION_STEPS: usize = 64;

/// The film action −S/(C) of the short-bearing pressure (any units of ω and velocities),
/// written from the definition S = (ω/2) ∂h/∂Θ + ∂h/∂t with h/C = 1 − x cos Θ − y sin Θ.
#[inline]
fn film_action(theta: f64, x: f64, y: f64, xd: f64, yd: f64, omega: f64) -> f64 {
    let (s, c) = theta.sin_cos();
    let dh_dtheta = x * s - y * c;
    let dh_dt = -xd * c - yd * s;
    -(0.5 * omega * dh_dtheta + dh_dt)
}

/// Bisection for the root of `f` in [lo, hi] where `f(lo) > 0` is `lo_pos`.
fn bisect_sign(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, lo_pos: bool) -> f64 {
    for _ in 0..ORACLE_BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if (f(mid) > 0.0) == lo_pos {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// −4 ∫ₐᵇ (−S/C)/H³ (cos Θ, sin Θ) dΘ on `panels` Gauss–Legendre panels.
fn integrate_arc(
    gl: &GaussLegendre,
    a: f64,
    b: f64,
    panels: usize,
    state: [f64; 4],
    omega: f64,
) -> [f64; 2] {
    let [x, y, xd, yd] = state;
    gl.integrate_composite(a, b, panels, |th| {
        let (s, c) = th.sin_cos();
        let h = 1.0 - x * c - y * s;
        let p = film_action(th, x, y, xd, yd, omega) / (h * h * h);
        [-4.0 * p * c, -4.0 * p * s]
    })
}

/// Panels for an arc of length `len` when the full circle gets `n` panels.
fn panels_for(len: f64, n: usize) -> usize {
    ((n as f64 * len / TAU).ceil() as usize).max(1)
}

/// Test oracle: the cavitated (p ≥ 0) short-bearing force by direct quadrature of the
/// pressure field over Θ.
///
/// Same arguments, frame and units as [`capone_force_signed`] (for `omega = 1`, units of
/// F_B). The z integral is done analytically (L³/6); over Θ the film action −S is sampled
/// on `n_theta` equal intervals (at least 8), each sign change (a
/// cavitation boundary) is located by bisection, and every positive arc is integrated with
/// composite 12-point Gauss–Legendre on ⌈n_theta·length/2π⌉ panels. The boundary search
/// does not assume that −S is a sinusoid. Accuracy ~1e-13 relative for ε ≤ 0.9 and
/// n_theta ≥ 64. Allocates; not for hot paths. Requires ε < 1.
pub fn short_bearing_quadrature(
    x: f64,
    y: f64,
    xd: f64,
    yd: f64,
    omega: f64,
    n_theta: usize,
) -> [f64; 2] {
    let n = n_theta.max(ORACLE_MIN_GRID);
    let gl = GaussLegendre::new(ORACLE_GL_ORDER);
    let act = |th: f64| film_action(th, x, y, xd, yd, omega);
    let dth = TAU / n as f64;
    let mut arcs: Vec<(f64, f64)> = Vec::new();
    let mut prev_pos = act(0.0) > 0.0;
    let mut start = if prev_pos { Some(0.0) } else { None };
    for i in 0..n {
        let a = dth * i as f64;
        let b = if i + 1 == n { TAU } else { a + dth };
        let pos = act(b) > 0.0;
        if pos != prev_pos {
            let root = bisect_sign(act, a, b, prev_pos);
            match start.take() {
                Some(s0) => arcs.push((s0, root)),
                None => start = Some(root),
            }
            prev_pos = pos;
        }
    }
    if let Some(s0) = start {
        arcs.push((s0, TAU));
    }
    let mut f = [0.0; 2];
    for (a, b) in arcs {
        let v = integrate_arc(&gl, a, b, panels_for(b - a, n), [x, y, xd, yd], omega);
        f[0] += v[0];
        f[1] += v[1];
    }
    f
}

/// Test oracle for the π-film form: the short-bearing pressure integrated, *without*
/// clipping, over the fixed arc Θ ∈ (φ + π, φ + 2π) (θ ∈ (0, π) from the maximum film),
/// unit positive spin, result [f_x, f_y] in units of F_B. At ε = 0, φ = 0. Composite
/// 12-point Gauss–Legendre on ⌈n_theta/2⌉ panels. Requires ε < 1.
pub fn pi_film_short_quadrature(x: f64, y: f64, xd: f64, yd: f64, n_theta: usize) -> [f64; 2] {
    let n = n_theta.max(ORACLE_MIN_GRID);
    let gl = GaussLegendre::new(ORACLE_GL_ORDER);
    let phi = if x == 0.0 && y == 0.0 {
        0.0
    } else {
        y.atan2(x)
    };
    integrate_arc(
        &gl,
        phi + PI,
        phi + TAU,
        panels_for(PI, n),
        [x, y, xd, yd],
        1.0,
    )
}

#[cfg(test)]
mod tests {
    use super::super::test_support::{random_state, rel_err, SplitMix64};
    use super::*;

    /// Acceptance level for a closed form against its quadrature oracle (the brief's
    /// "agreement to < 1e-5 relative"); the oracle itself is good to ~1e-13, so the measured
    /// error (printed with `--nocapture`) is far below this.
    const QUADRATURE_REL_TOL: f64 = 1e-5;

    /// Absolute floor (units of F_B) added to |f| in relative errors. Forces of the sampled
    /// states are O(0.01 … 1e3); the floor only matters where (X, Y) → 0 and f → 0.
    const FORCE_FLOOR: f64 = 1e-9;

    /// Two algebraically identical evaluations differ by round-off only: a few ulps times the
    /// largest term, which is ≤ ~30× |f| for ε ≤ 0.9 (1/(1−ε²)² ≈ 28), so 1e-12 relative.
    const ALGEBRAIC_REL_TOL: f64 = 1e-12;

    /// Sign-detection intervals for the oracles in these tests (≥ 64 gives round-off, see
    /// [`short_bearing_quadrature`]).
    const N_THETA: usize = 128;

    /// Number of random states per randomised test (the brief asks for ≥ 200).
    const N_STATES: usize = 400;

    /// Literal transcription of spec §5.2 (a) with the atan2 start angle and explicit
    /// cos/sin, signed speed (X = ωx − 2y′, Y = ωy + 2x′).
    fn capone_literal(x: f64, y: f64, xd: f64, yd: f64, omega: f64) -> [f64; 2] {
        let (bx, by) = (omega * x - 2.0 * yd, omega * y + 2.0 * xd);
        let alpha = by.atan2(bx) - PI;
        capone_literal_at(x, y, bx, by, alpha)
    }

    /// Spec §5.2 (a) for a given start angle α.
    fn capone_literal_at(x: f64, y: f64, bx: f64, by: f64, alpha: f64) -> [f64; 2] {
        let (sa, ca) = alpha.sin_cos();
        let r2 = 1.0 - x * x - y * y;
        let g = 2.0 / r2.sqrt() * (FRAC_PI_2 + ((y * ca - x * sa) / r2.sqrt()).atan());
        let v = (2.0 + (y * ca - x * sa) * g) / r2;
        let u = x * ca + y * sa;
        let s = u / (1.0 - u * u);
        let pre = -(bx * bx + by * by).sqrt() / r2;
        [
            pre * (3.0 * x * v - sa * g - 2.0 * ca * s),
            pre * (3.0 * y * v + ca * g - 2.0 * sa * s),
        ]
    }

    /// MATLAB's sign(): 0 at 0 (unlike `f64::signum`, which gives ±1 there).
    fn matlab_sign(t: f64) -> f64 {
        if t > 0.0 {
            1.0
        } else if t < 0.0 {
            -1.0
        } else {
            0.0
        }
    }

    /// The literal MATLAB start angle atan(t) − π/2·sign(t) − π/2·sign(Y), t = Y/X, that the
    /// spec's pitfall warns about, unit spin.
    fn capone_matlab_start_angle(x: f64, y: f64, xd: f64, yd: f64) -> [f64; 2] {
        let (bx, by) = (x - 2.0 * yd, y + 2.0 * xd);
        let t = by / bx;
        let alpha = t.atan() - FRAC_PI_2 * matlab_sign(t) - FRAC_PI_2 * matlab_sign(by);
        capone_literal_at(x, y, bx, by, alpha)
    }

    /// Ocvirk static force in polar form, units of F_B, unit positive spin:
    /// F_r = −4ε²/(1−ε²)², F_t = πε/(1−ε²)^{3/2} (reference-values §2 with σ* = F_B/ω).
    fn ocvirk_static(eps: f64) -> (f64, f64) {
        let r = 1.0 - eps * eps;
        (-4.0 * eps * eps / (r * r), PI * eps / r.powf(1.5))
    }

    /// Radial and tangential components of a Cartesian force at attitude φ.
    fn to_polar(f: [f64; 2], phi: f64) -> (f64, f64) {
        let (s, c) = phi.sin_cos();
        (f[0] * c + f[1] * s, -f[0] * s + f[1] * c)
    }

    /// Oracle: [`short_bearing_quadrature`] (bisection-located cavitation boundaries,
    /// Gauss–Legendre on each positive arc) at 400 random states, |(x, y)| ≤ 0.9,
    /// velocities in [−1, 1], plus hand-picked edge states (static at ε = 0.9, Y = 0 exactly,
    /// the centre, X = Y = 0). Tolerance [`QUADRATURE_REL_TOL`] relative to |f| +
    /// [`FORCE_FLOOR`].
    #[test]
    fn capone_matches_cavitated_quadrature() {
        let mut rng = SplitMix64::new(0x5107_0001);
        let mut states: Vec<[f64; 4]> = (0..N_STATES).map(|_| random_state(&mut rng)).collect();
        states.extend([
            [0.9, 0.0, 0.0, 0.0],
            [0.0, -0.9, 0.0, 0.0],
            [0.5, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.3, -0.7],
            [0.3, 0.4, 0.0, 0.15],  // X = 0
            [0.3, 0.4, -0.2, 0.0],  // Y = 0
            [0.3, 0.4, -0.2, 0.15], // X = Y = 0
        ]);
        let mut worst: f64 = 0.0;
        for s in &states {
            let f = capone_force(s[0], s[1], s[2], s[3]);
            let q = short_bearing_quadrature(s[0], s[1], s[2], s[3], 1.0, N_THETA);
            let e = rel_err(f, q, FORCE_FLOOR);
            assert!(
                e < QUADRATURE_REL_TOL,
                "state {s:?}: {f:?} vs {q:?} (rel {e:e})"
            );
            worst = worst.max(e);
        }
        eprintln!("capone_force vs quadrature: max rel err {worst:.3e}");
    }

    /// Beyond the brief's range: ε ∈ [0.9, 0.99], where the film peak narrows to ~0.14 rad and
    /// the rotor dynamics approach film rupture. Oracle: [`short_bearing_quadrature`] with
    /// 512 intervals (panels ≤ 0.013 rad), random velocities and ω ∈ {1, −1}, for the unit and
    /// signed Capone laws and the π-film form. Tolerance [`QUADRATURE_REL_TOL`].
    #[test]
    fn closed_forms_match_quadrature_at_high_eccentricity() {
        let mut rng = SplitMix64::new(0x5107_000B);
        let mut worst: f64 = 0.0;
        for i in 0..N_STATES / 2 {
            let eps = rng.uniform(0.9, 0.99);
            let a = rng.uniform(-PI, PI);
            let s = [
                eps * a.cos(),
                eps * a.sin(),
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
            ];
            let omega = if i % 2 == 0 { 1.0 } else { -1.0 };
            let f = capone_force_signed(s[0], s[1], s[2], s[3], omega);
            let q = short_bearing_quadrature(s[0], s[1], s[2], s[3], omega, 512);
            let e = rel_err(f, q, FORCE_FLOOR);
            let p = pi_film_short_force(s[0], s[1], s[2], s[3]);
            let pq = pi_film_short_quadrature(s[0], s[1], s[2], s[3], 512);
            let ep = rel_err(p, pq, FORCE_FLOOR);
            worst = worst.max(e).max(ep);
            assert!(
                e < QUADRATURE_REL_TOL,
                "ω={omega} {s:?}: {f:?} vs {q:?} ({e:e})"
            );
            assert!(ep < QUADRATURE_REL_TOL, "{s:?}: {p:?} vs {pq:?} ({ep:e})");
        }
        eprintln!("short laws at 0.9 ≤ ε ≤ 0.99 vs quadrature: max rel err {worst:.3e}");
    }

    /// Oracle: [`short_bearing_quadrature`] with the same ω, for ω = +1, −1 (both rotation
    /// senses), ω = 0 (pure squeeze) and random ω ∈ [−3, 3], at random states. Tolerance
    /// [`QUADRATURE_REL_TOL`] relative to |f| + [`FORCE_FLOOR`].
    #[test]
    fn signed_capone_matches_quadrature_both_senses() {
        let mut rng = SplitMix64::new(0x5107_0002);
        let mut worst: f64 = 0.0;
        for i in 0..N_STATES {
            let s = random_state(&mut rng);
            let omega = match i % 4 {
                0 => 1.0,
                1 => -1.0,
                2 => 0.0,
                _ => rng.uniform(-3.0, 3.0),
            };
            let f = capone_force_signed(s[0], s[1], s[2], s[3], omega);
            let q = short_bearing_quadrature(s[0], s[1], s[2], s[3], omega, N_THETA);
            let e = rel_err(f, q, FORCE_FLOOR);
            assert!(
                e < QUADRATURE_REL_TOL,
                "ω={omega} {s:?}: {f:?} vs {q:?} ({e:e})"
            );
            worst = worst.max(e);
        }
        eprintln!("capone_force_signed vs quadrature: max rel err {worst:.3e}");
    }

    /// Oracles: (1) `capone_force_signed(…, 1.0)` must equal `capone_force` bit for bit
    /// (same kernel, ω·x = x exactly); (2) the literal atan2/cos/sin transcription of spec
    /// §5.2 (a), for ω = 1 and for random signed ω. Tolerance [`ALGEBRAIC_REL_TOL`].
    #[test]
    fn tuned_form_equals_literal_spec_form() {
        let mut rng = SplitMix64::new(0x5107_0003);
        let mut worst: f64 = 0.0;
        for _ in 0..N_STATES {
            let s = random_state(&mut rng);
            let f = capone_force(s[0], s[1], s[2], s[3]);
            assert_eq!(f, capone_force_signed(s[0], s[1], s[2], s[3], 1.0));
            let lit = capone_literal(s[0], s[1], s[2], s[3], 1.0);
            let e = rel_err(f, lit, FORCE_FLOOR);
            worst = worst.max(e);
            assert!(e < ALGEBRAIC_REL_TOL, "{s:?}: {f:?} vs {lit:?} ({e:e})");
            let omega = rng.uniform(-3.0, 3.0);
            let fs = capone_force_signed(s[0], s[1], s[2], s[3], omega);
            let ls = capone_literal(s[0], s[1], s[2], s[3], omega);
            let es = rel_err(fs, ls, FORCE_FLOOR);
            worst = worst.max(es);
            assert!(
                es < ALGEBRAIC_REL_TOL,
                "ω={omega} {s:?}: {fs:?} vs {ls:?} ({es:e})"
            );
        }
        eprintln!("tuned vs literal Capone: max rel err {worst:.3e}");
    }

    /// Oracle: Ocvirk's static closed forms (reference-values §2): |F| =
    /// ε√(π²(1−ε²)+16ε²)/(1−ε²)² in units of F_B, tan φ_att = F_t/|F_r| = π√(1−ε²)/(4ε),
    /// F_r < 0 (restoring), F_t > 0 (in the rotation direction), at random attitudes and
    /// ε ∈ (0, 0.9]; for ω = −1 the tangential force reverses and the radial one is unchanged.
    /// Tolerance [`ALGEBRAIC_REL_TOL`] (closed form against closed form).
    #[test]
    fn static_ocvirk_identities() {
        let mut rng = SplitMix64::new(0x5107_0004);
        for _ in 0..N_STATES {
            let eps = rng.uniform(1e-3, 0.9);
            let phi = rng.uniform(-PI, PI);
            let (x, y) = (eps * phi.cos(), eps * phi.sin());
            let f = capone_force(x, y, 0.0, 0.0);
            let r = 1.0 - eps * eps;
            let mag = eps * (PI * PI * r + 16.0 * eps * eps).sqrt() / (r * r);
            let fm = f[0].hypot(f[1]);
            assert!(
                ((fm - mag) / mag).abs() < ALGEBRAIC_REL_TOL,
                "|F| {fm} vs {mag}"
            );
            let (fr, ft) = to_polar(f, phi);
            assert!(fr < 0.0 && ft > 0.0, "ε={eps} φ={phi}: F_r={fr}, F_t={ft}");
            let tan_att = PI * r.sqrt() / (4.0 * eps);
            assert!(((ft / fr.abs() - tan_att) / tan_att).abs() < ALGEBRAIC_REL_TOL);
            let (er, et) = ocvirk_static(eps);
            assert!(((fr - er) / er).abs() < ALGEBRAIC_REL_TOL);
            assert!(((ft - et) / et).abs() < ALGEBRAIC_REL_TOL);
            let (rr, rt) = to_polar(capone_force_signed(x, y, 0.0, 0.0, -1.0), phi);
            assert!(((rr - fr) / fr).abs() < ALGEBRAIC_REL_TOL);
            assert!(((rt + ft) / ft).abs() < ALGEBRAIC_REL_TOL);
        }
    }

    /// Sign regression (spec §5.2 pitfall). Oracle: Ocvirk's static forms at ε = 0.5, φ = 0,
    /// f = (F_r, F_t) = (−16/9, π/2/0.75^{3/2}); f_y must be positive (tangential force in
    /// +Θ at attitude 0 is +y). The literal MATLAB start angle (sign(0) = 0 gives α = 0
    /// instead of −π) flips f_y exactly and leaves f_x alone; away from Y = 0 it agrees with
    /// atan2, so only that branch matters. Tolerance [`ALGEBRAIC_REL_TOL`].
    #[test]
    fn atan2_start_angle_sign_regression() {
        let (er, et) = ocvirk_static(0.5);
        let f = capone_force(0.5, 0.0, 0.0, 0.0);
        assert!(f[1] > 0.0, "f_y = {} must be positive", f[1]);
        assert!(
            rel_err(f, [er, et], 0.0) < ALGEBRAIC_REL_TOL,
            "{f:?} vs {:?}",
            [er, et]
        );
        let lit = capone_literal(0.5, 0.0, 0.0, 0.0, 1.0);
        assert!(rel_err(lit, [er, et], 0.0) < ALGEBRAIC_REL_TOL);
        let matlab = capone_matlab_start_angle(0.5, 0.0, 0.0, 0.0);
        assert!(
            matlab[1] < 0.0,
            "the MATLAB branch should have flipped f_y: {matlab:?}"
        );
        assert!(
            rel_err(matlab, [er, -et], 0.0) < ALGEBRAIC_REL_TOL,
            "{matlab:?}"
        );
        // Off the line Y = 0 both start angles are the same branch.
        let mut rng = SplitMix64::new(0x5107_0005);
        for _ in 0..N_STATES {
            let s = random_state(&mut rng);
            let a = capone_matlab_start_angle(s[0], s[1], s[2], s[3]);
            let b = capone_force(s[0], s[1], s[2], s[3]);
            assert!(
                rel_err(a, b, FORCE_FLOOR) < ALGEBRAIC_REL_TOL,
                "{s:?}: {a:?} vs {b:?}"
            );
        }
    }

    /// Relative size of the ω = ±1e-9 perturbation allowed by the brief ("differ by < 1e-6
    /// relative"): ∂f/∂ω · 1e-9 / |f| stays below ~1e-7 for velocity norms ≥ 0.05.
    const CONTINUITY_REL_TOL: f64 = 1e-6;

    /// Continuity of the signed law through ω = 0: ω = ±1e-9 against ω = 0 at random states
    /// with velocity norm ≥ 0.05 (so that f(ω = 0) ≠ 0). Oracle: the ω = 0 value of the same
    /// function (pure squeeze), itself checked by quadrature above. Tolerance
    /// [`CONTINUITY_REL_TOL`].
    #[test]
    fn signed_capone_continuous_through_zero_speed() {
        let mut rng = SplitMix64::new(0x5107_0006);
        let mut worst: f64 = 0.0;
        for _ in 0..N_STATES {
            let s = random_state(&mut rng);
            if s[2].hypot(s[3]) < 0.05 {
                continue;
            }
            let f0 = capone_force_signed(s[0], s[1], s[2], s[3], 0.0);
            for w in [1e-9, -1e-9] {
                let fw = capone_force_signed(s[0], s[1], s[2], s[3], w);
                let e = rel_err(fw, f0, FORCE_FLOOR);
                worst = worst.max(e);
                assert!(e < CONTINUITY_REL_TOL, "{s:?} ω={w}: {fw:?} vs {f0:?}");
            }
        }
        eprintln!("signed Capone ω=±1e-9 vs 0: max rel diff {worst:.3e}");
    }

    /// Behaviour under reversal, two oracles: (1) mirror symmetry y → −y, which reverses the
    /// spin: f(x, −y, x′, −y′, −ω) = (f_x, −f_y) (exact up to round-off,
    /// [`ALGEBRAIC_REL_TOL`]); (2) reversing (ω, x′, y′) moves the cavitated arc to its
    /// complement, so f(−v, −ω) = f(v, ω) − f_full(v, ω), where f_full is the uncavitated film
    /// integrated over the whole circle by the trapezoidal rule (spectrally accurate for this
    /// periodic analytic integrand; 1024 points give round-off at ε ≤ 0.9). Tolerance
    /// [`QUADRATURE_REL_TOL`] relative to |f_full| + [`FORCE_FLOOR`].
    #[test]
    fn signed_capone_reversal() {
        let mut rng = SplitMix64::new(0x5107_0007);
        let n = 1024;
        for _ in 0..N_STATES {
            let s = random_state(&mut rng);
            let omega = rng.uniform(-3.0, 3.0);
            let f = capone_force_signed(s[0], s[1], s[2], s[3], omega);
            let m = capone_force_signed(s[0], -s[1], s[2], -s[3], -omega);
            assert!(rel_err(m, [f[0], -f[1]], FORCE_FLOOR) < ALGEBRAIC_REL_TOL);
            let r = capone_force_signed(s[0], s[1], -s[2], -s[3], -omega);
            let mut full = [0.0; 2];
            for k in 0..n {
                let th = TAU * k as f64 / n as f64;
                let (sn, cs) = th.sin_cos();
                let h = 1.0 - s[0] * cs - s[1] * sn;
                let p = film_action(th, s[0], s[1], s[2], s[3], omega) / (h * h * h);
                full[0] += -4.0 * p * cs * TAU / n as f64;
                full[1] += -4.0 * p * sn * TAU / n as f64;
            }
            let lhs = [r[0] - f[0], r[1] - f[1]];
            let e = rel_err(lhs, [-full[0], -full[1]], FORCE_FLOOR);
            assert!(
                e < QUADRATURE_REL_TOL,
                "{s:?} ω={omega}: {lhs:?} vs {full:?}"
            );
        }
    }

    /// Oracle: [`pi_film_short_quadrature`] (the unclipped pressure on the fixed arc
    /// θ ∈ (0, π) from the maximum film) at random states, for [`pi_film_short_force`]
    /// (Cartesian, units of F_B). Tolerance [`QUADRATURE_REL_TOL`] relative to |f| +
    /// [`FORCE_FLOOR`].
    #[test]
    fn pi_film_matches_fixed_arc_quadrature() {
        let mut rng = SplitMix64::new(0x5107_0008);
        let mut worst: f64 = 0.0;
        for _ in 0..N_STATES {
            let s = random_state(&mut rng);
            let f = pi_film_short_force(s[0], s[1], s[2], s[3]);
            let q = pi_film_short_quadrature(s[0], s[1], s[2], s[3], N_THETA);
            let e = rel_err(f, q, FORCE_FLOOR);
            worst = worst.max(e);
            assert!(e < QUADRATURE_REL_TOL, "{s:?}: {f:?} vs {q:?} ({e:e})");
        }
        eprintln!("pi_film_short_force vs quadrature: max rel err {worst:.3e}");
    }

    /// Oracles: spec §5.2 "(a) and (b) coincide when ε′ = φ′ = 0" — Capone against the π-film
    /// form at random static states, and the polar form (b) against Ocvirk's static forms
    /// (native units 2F_B, so half of [`ocvirk_static`]). Also the Cartesian π-film at ε → 0
    /// tends to −2π(x′, y′) from any direction, the value of Capone at the centre. Tolerance
    /// [`ALGEBRAIC_REL_TOL`].
    #[test]
    fn capone_equals_pi_film_when_static() {
        let mut rng = SplitMix64::new(0x5107_0009);
        for _ in 0..N_STATES {
            let eps = rng.uniform(0.0, 0.9);
            let phi = rng.uniform(-PI, PI);
            let (x, y) = (eps * phi.cos(), eps * phi.sin());
            let a = capone_force(x, y, 0.0, 0.0);
            let b = pi_film_short_force(x, y, 0.0, 0.0);
            assert!(
                rel_err(b, a, FORCE_FLOOR) < ALGEBRAIC_REL_TOL,
                "{a:?} vs {b:?}"
            );
            let (pr, pt) = pi_film_short_polar(eps, 0.0, 0.0);
            let (er, et) = ocvirk_static(eps);
            assert!((2.0 * pr - er).abs() <= ALGEBRAIC_REL_TOL * (er.abs() + FORCE_FLOOR));
            assert!((2.0 * pt - et).abs() <= ALGEBRAIC_REL_TOL * (et.abs() + FORCE_FLOOR));
            let (xd, yd) = (rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
            let centre = [-TAU * xd, -TAU * yd];
            assert!(rel_err(capone_force(0.0, 0.0, xd, yd), centre, FORCE_FLOOR) < 1e-14);
            assert!(rel_err(pi_film_short_force(0.0, 0.0, xd, yd), centre, FORCE_FLOOR) < 1e-14);
            let near = pi_film_short_force(1e-12 * phi.cos(), 1e-12 * phi.sin(), xd, yd);
            assert!(
                rel_err(near, centre, FORCE_FLOOR) < 1e-10,
                "{near:?} vs {centre:?}"
            );
        }
    }

    /// Degenerate film action X = Y = 0 (here x = 2y′, y = −2x′): the pressure vanishes, so
    /// the force is exactly 0, and nearby states tend to 0 linearly (homogeneity of degree 1
    /// in (X, Y)). Oracles: the quadrature oracle (which sees g ≡ 0 up to round-off and
    /// returns < 1e-14), homogeneity f(δX, δY) = δ f(X, Y) of the kernel down to δ = 1e-150
    /// ([`ALGEBRAIC_REL_TOL`]), and the bound |f(δ)| ≤ 1.001 δ |f(1)| through the public
    /// function. NaN input propagates (no silent zero).
    #[test]
    fn degenerate_film_action_is_zero_and_continuous() {
        let (x, y) = (0.3, -0.6);
        let (xd, yd) = (-y / 2.0, x / 2.0);
        assert_eq!(capone_force(x, y, xd, yd), [0.0, 0.0]);
        // The oracle evaluates −S from its definition, so round-off leaves ~1e-17 of action.
        let q = short_bearing_quadrature(x, y, xd, yd, 1.0, N_THETA);
        assert!(q[0].hypot(q[1]) < 1e-14, "{q:?}");
        // Homogeneity of the kernel in (X, Y), and hence f → 0 linearly.
        let mut rng = SplitMix64::new(0x5107_000A);
        for _ in 0..N_STATES {
            let a = rng.uniform(-PI, PI);
            let (ux, uy) = (a.cos(), a.sin());
            let unit = capone_kernel(x, y, ux, uy);
            for d in [1e-3, 1e-9, 1e-150] {
                let f = capone_kernel(x, y, d * ux, d * uy);
                assert!(rel_err(f, [unit[0] * d, unit[1] * d], 0.0) < ALGEBRAIC_REL_TOL);
            }
        }
        // Through the public function the perturbation is rounded into Y = y + 2x′
        // (relative error ~1e-16/δ), so only the linear bound is asserted there.
        let unit = capone_force(x, y, xd + 0.5, yd);
        for d in [1e-3, 1e-6, 1e-9] {
            let f = capone_force(x, y, xd + 0.5 * d, yd);
            assert!(
                f[0].hypot(f[1]) <= 1.001 * d * unit[0].hypot(unit[1]),
                "{f:?}"
            );
        }
        assert!(capone_force(f64::NAN, 0.0, 0.0, 0.0)[0].is_nan());
        assert!(capone_force(0.1, 0.0, f64::NAN, 0.0)[1].is_nan());
    }

    /// Oracle: the `f64` instance of the generic kernel is the same arithmetic as
    /// [`capone_force_signed`] (equality bit for bit), and its dual-number instance gives the
    /// Jacobian that central differences of the closed form approximate (step 1e-6, tolerance
    /// 1e-6 relative to the largest entry of each row), at random states in both rotation senses.
    #[test]
    fn generic_kernel_is_the_closed_form_and_differentiates_it() {
        use crate::autodiff::Dual;
        let mut rng = SplitMix64::new(0x5eed_0001);
        for n in 0..200 {
            let [x, y, xd, yd] = random_state(&mut rng);
            let omega = if n % 2 == 0 { 1.3 } else { -0.7 };
            let f = capone_force_signed(x, y, xd, yd, omega);
            let g = capone_force_signed_generic(x, y, xd, yd, omega);
            assert_eq!(f[0].to_bits(), g[0].to_bits());
            assert_eq!(f[1].to_bits(), g[1].to_bits());
            let d = capone_force_signed_generic(
                Dual::<4>::variable(x, 0),
                Dual::<4>::variable(y, 1),
                Dual::<4>::variable(xd, 2),
                Dual::<4>::variable(yd, 3),
                Dual::<4>::constant(omega),
            );
            let base = [x, y, xd, yd];
            for row in 0..2 {
                let scale = d[row]
                    .d
                    .iter()
                    .fold(0.0f64, |m, v| m.max(v.abs()))
                    .max(1e-12);
                for col in 0..4 {
                    let h = 1e-6;
                    let (mut p, mut m) = (base, base);
                    p[col] += h;
                    m[col] -= h;
                    let fp = capone_force_signed(p[0], p[1], p[2], p[3], omega);
                    let fm = capone_force_signed(m[0], m[1], m[2], m[3], omega);
                    let fd = (fp[row] - fm[row]) / (2.0 * h);
                    assert!(
                        (d[row].d[col] - fd).abs() < 1e-6 * scale,
                        "state {n}, ∂f{row}/∂s{col}: dual {} vs fd {fd}",
                        d[row].d[col]
                    );
                }
            }
        }
    }
}
