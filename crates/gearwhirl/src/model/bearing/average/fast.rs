//! The fast Level-1 film force: the same integral as [`super::AverageShortFilm`] (same physics,
//! units F_B = μωRL³/(4C²), frame of [`crate::model::bearing`], unit positive spin), by
//! Gauss–Legendre quadrature between the film's rupture/reformation angles, in the
//! Sommerfeld variable, with the per-point factors from a piecewise cubic table in H̃
//! (docs/theory-film-levels.md).
//!
//! - **Variable.** With ψ = Θ − φ (φ the attitude), the Sommerfeld substitution
//!   cos ψ = (cos γ + ε)/(1 + ε cos γ), sin ψ = √(1−ε²) sin γ/(1 + ε cos γ) gives
//!   H̃ = (1−ε²)/(1 + ε cos γ) and dΘ/H̃³ = (1 + ε cos γ)²/(1−ε²)^{5/2} dγ: the smooth laminar
//!   integrand becomes a trigonometric polynomial of degree 2 in γ, with no peak at the film
//!   minimum however large ε is. The quadrature runs in u = tan(γ/4) ∈ [−1, 1], where
//!   cos γ, sin γ and dγ/du are rational (one division per node, no trigonometric call).
//! - **Arcs.** The Gümbel condition integrates \[Q\]⁺, which has kinks where Q = 0. A smooth
//!   film (no shear flow, b ≡ 0) has Q = A(H)·g, A > 0, g = ½(Y cos Θ − X sin Θ), so the
//!   pressure arc is Θ ∈ (β − π, β) with β = atan2(Y, X), in closed form. With shear flow
//!   (b = φ_s′ ≢ 0) Q = A g + φ_s′ w, w = ½(y cos Θ − x sin Θ) = ½ε sin(φ − Θ), and with
//!   g = ½ρ sin(β − Θ), ρ = |(X, Y)|, and a bound K ≥ |b/a| over the films of this state
//!   (a tail maximum of the table, `ShearBound`, taken at H̃_min = 1 − ε: φ_s′ decays fast
//!   with H), Q/A = ½(ρ sin(β − Θ) + (b/a) ε sin(φ − Θ)) has the sign of sin(β − Θ) wherever
//!   |sin(β − Θ)| > s₀ = Kε/ρ. So all zeros lie in two windows of half-width asin s₀ around
//!   Θ = β and β − π, at whose edges Q has known opposite signs: each window is sampled with
//!   sub-intervals no wider than 2π/[`ROOT_SAMPLES`] (one, in the common case of a thin
//!   window). When s₀ ≥ [`MAX_WINDOW_SINE`] (a film near contact, or ρ small: a whirl near
//!   half frequency), or the crossings found do not alternate, Q is instead sampled at
//!   [`ROOT_SAMPLES`] equally spaced γ over the whole circle. Each sign change is refined by
//!   safeguarded Newton (bisection when a step leaves the bracket) to [`ROOT_STEP_TOL`]. Any
//!   number of arcs is integrated exactly; evaluations that do not have exactly one arc are
//!   counted ([`FastAverageShortFilm::irregular_evaluations`]).
//! - **Splits.** Each arc is split at γ = 0 and ±π (u = 0, ±1: the film minimum and maximum,
//!   where the turbulence factor's nearest complex singularity lies) and at the angles where H̃ crosses a
//!   breakpoint of the factor table (clamps and branch changes of the fits), so every
//!   sub-interval sees an analytic integrand; [`GAUSS_POINTS`] Gauss–Legendre points each.
//! - **Contact.** κ_c ∫ F_{5/2}(H)(cos Θ, sin Θ) dΘ over its support H < 4 only,
//!   |γ| < γ₄, split in the same way.
//!
//! Everything is a smooth function of the state within an arc structure, and the pieces
//! that appear or vanish when a breakpoint or a zero crosses a split do so with zero width,
//! so the force is continuous and C¹ wherever the reference integral is (tested by central
//! differences). A force evaluation allocates nothing and uses only `&self`.

use super::super::mixed::{f52_fit, ContactFactor};
use super::super::quadrature::GaussLegendre;
use super::super::turbulence::{Turbulence, TurbulenceModel, HIRS_M0, HIRS_N0, LAMINAR_K};
use super::table::{FactorTable, FACTORS, TABLE_MAX_FILM, TABLE_MIN_FILM};
use super::MixedFilm;
use crate::error::InputError;
use std::f64::consts::{PI, TAU};
use std::sync::atomic::{AtomicU64, Ordering};

/// Gauss–Legendre points per sub-interval with tabulated factors (turbulence, roughness).
/// Against a 2²⁰-point midpoint reference on a smooth turbulent film (no jumps, so the
/// reference is good to ~1e-12): 10 points left errors up to 1.4e-6 at ε ≈ 0.9 (the
/// turbulence factor's branch point near the film maximum), 16 ~1e-9; 12 is the cost/accuracy
/// choice, tested to [`GAUSS_REFERENCE_TOL`].
pub const GAUSS_POINTS: usize = 12;

/// Tolerance of the 12-point rule against the 2²⁰-point reference on smooth turbulent films
/// (`fast_rule_error_against_a_fine_reference`): far below any modelling error of the fits.
pub const GAUSS_REFERENCE_TOL: f64 = 1e-6;

/// Gauss–Legendre points per sub-interval of a smooth laminar film, whose integrand is a
/// trigonometric polynomial of degree 2 in γ: error ~1e-13 against Capone (tested).
pub const GAUSS_POINTS_TRIG: usize = 12;

/// Equally spaced γ samples used to bracket the zeros of Q when the film has shear flow.
pub const ROOT_SAMPLES: usize = 32;

/// Newton/bisection stops when a correction of a zero (or the bracket) is below this (in u):
/// Newton converges quadratically, so the zero returned after a correction δ is within
/// ~δ² ≈ 1e-16, and even a bisection-limited zero error δ changes the force by only O(δ²)
/// (the integrand vanishes there). (1e-12 cost one more evaluation per zero for nothing.)
pub const ROOT_STEP_TOL: f64 = 1e-8;

/// Iteration cap of one zero's refinement (bisection alone needs ~38 steps from a bracket of
/// 2π/32 to 1e-12).
const ROOT_MAX_ITER: usize = 60;

/// Most split points: ±u for each table breakpoint (at most 7) and the film minimum.
const MAX_SPLITS: usize = 24;

/// Mantissa bits of the bins of [`ShearBound`]: 8 bins per octave of H̃.
const BOUND_BITS: u32 = 3;

/// Window half-width sin a₀ above which the windowed bracketing gives way to the
/// [`ROOT_SAMPLES`] scan of the whole circle (the windows would cover most of it).
pub const MAX_WINDOW_SINE: f64 = 0.7;

/// Safety factor on the sampled maximum of |b/a| (the table is sampled 32 times per piece;
/// a cubic's maximum between samples exceeds the sampled one by far less than 1 %).
const BOUND_MARGIN: f64 = 1.02;

/// Tail bounds K(H̃) ≥ sup_{H̃′ ≥ H̃} |b(H̃′)/a(H̃′)| of the tabulated shear-flow and
/// contact factors, on bins of H̃ (module docs, "Arcs"): over a film whose minimum is H̃_min,
/// |φ_s′/A| ≤ K(H̃_min).
#[derive(Debug, Clone, PartialEq)]
struct ShearBound {
    /// `TABLE_MIN_FILM.to_bits() >> (52 − BOUND_BITS)`.
    bits_base: u64,
    /// `tail[j]`: the bound for every H̃ ≥ the start of bin j.
    tail: Vec<f64>,
}

impl ShearBound {
    /// Samples the table's own interpolant (what [`FastAverageShortFilm`] evaluates), 32 times
    /// per table piece and at both sides of each breakpoint; `None` when a(H̃) is not positive
    /// everywhere (the sign argument needs a > 0).
    fn new(table: &FactorTable) -> Option<Self> {
        let shift = 52 - BOUND_BITS;
        let bits_base = TABLE_MIN_FILM.to_bits() >> shift;
        let bits_top = TABLE_MAX_FILM.to_bits() >> shift;
        let nbins = (bits_top - bits_base + 1) as usize;
        let mut bin_max = vec![0.0f64; nbins];
        let mut record = |h: f64| -> bool {
            let f = table.eval(h);
            if f[0].is_nan() || f[0] <= 0.0 {
                return false;
            }
            let j = ((h.to_bits() >> shift) - bits_base) as usize;
            bin_max[j.min(nbins - 1)] = bin_max[j.min(nbins - 1)].max((f[1] / f[0]).abs());
            true
        };
        for (lo, hi) in table.piece_bounds() {
            for i in 0..=32 {
                let h = lo + (hi - lo) * i as f64 / 32.0;
                if !record(h.clamp(TABLE_MIN_FILM, TABLE_MAX_FILM)) {
                    return None;
                }
            }
            if !(record(hi * (1.0 - 1e-15)) && record(lo * (1.0 + 1e-15))) {
                return None;
            }
        }
        let mut tail = vec![0.0; nbins];
        let mut m = 0.0f64;
        for j in (0..nbins).rev() {
            m = m.max(bin_max[j]);
            tail[j] = BOUND_MARGIN * m + 1e-12;
        }
        Some(ShearBound { bits_base, tail })
    }

    /// K(H̃): the bound for every film ≥ `h` (`h` ≥ [`TABLE_MIN_FILM`]).
    #[inline]
    fn at(&self, h: f64) -> f64 {
        let j = ((h.to_bits() >> (52 - BOUND_BITS)).saturating_sub(self.bits_base)) as usize;
        self.tail[j.min(self.tail.len() - 1)]
    }
}

/// The factors at one film thickness H̃: A(H), φ_s′(H), T(Re·H̃)/φ_z(H), κ_c F_{5/2}(H).
pub(crate) fn exact_factors(
    h: f64,
    turbulence: &Turbulence,
    reynolds: f64,
    mixed: Option<&MixedFilm>,
) -> [f64; FACTORS] {
    let t = turbulence.short_factor(reynolds * h);
    match mixed {
        None => [1.0, 0.0, t, 0.0],
        Some(m) => {
            let hh = h / m.sigma_over_clearance;
            let (_, phi_z) = m.roughness.pressure_flow(hh);
            let k = if m.contact_scale > 0.0 {
                m.contact_scale * f52_fit(hh)
            } else {
                0.0
            };
            [
                m.contact_factor.a(hh),
                m.roughness.shear_flow_derivative(hh),
                t / phi_z,
                k,
            ]
        }
    }
}

/// The films H̃ at which some factor has a kink or a jump.
fn breakpoints(turbulence: &Turbulence, reynolds: f64, mixed: Option<&MixedFilm>) -> Vec<f64> {
    let mut b = Vec::new();
    if let Some(m) = mixed {
        let s = m.sigma_over_clearance;
        // Clamps of the fits (H = 0.5; H = 1 for transverse nodes) and the Φ_s branch (H = 5).
        b.extend([0.5 * s, 1.0 * s, 5.0 * s]);
        if m.contact_factor == ContactFactor::WuZheng {
            b.push(3.0 * s);
        }
        if m.contact_scale > 0.0 {
            b.push(4.0 * s);
        }
    }
    if reynolds > 0.0 {
        if let Some(re_c) = turbulence.laminar_below_transition {
            b.push(re_c / reynolds);
        }
        if turbulence.model == TurbulenceModel::Hirs {
            // k_z = n₀ 2^{−(1+m₀)} Re_h^{1+m₀} reaches 12 at this Re_h.
            let coef = HIRS_N0 * 2f64.powf(-(1.0 + HIRS_M0));
            b.push((LAMINAR_K / coef).powf(1.0 / (1.0 + HIRS_M0)) / reynolds);
        }
    }
    b
}

/// The result of one fast Level-1 evaluation with its diagnostics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastForces {
    /// Film force on the journal \[f_x, f_y\], units of F_B.
    pub film: [f64; 2],
    /// Asperity contact force on the journal \[f_x, f_y\], units of F_B.
    pub contact: [f64; 2],
    /// Number of positive-pressure arcs integrated (1 for a regular film; 0 when Q ≤ 0
    /// everywhere).
    pub arcs: usize,
}

/// The Level-1 short-bearing film force by arc-wise Gauss–Legendre quadrature with tabulated
/// factors (module docs). `Sync`: the only mutable state is an atomic counter.
#[derive(Debug)]
pub struct FastAverageShortFilm {
    /// `None`: smooth laminar film (all factors constant: a = c = 1, b = k = 0).
    table: Option<FactorTable>,
    nodes: [f64; GAUSS_POINTS],
    weights: [f64; GAUSS_POINTS],
    nodes_trig: [f64; GAUSS_POINTS_TRIG],
    weights_trig: [f64; GAUSS_POINTS_TRIG],
    shear_flow: bool,
    /// Bounds of |b/a| for the windowed bracketing of the zeros of Q (`None`: scan always).
    shear_bound: Option<ShearBound>,
    /// 4σ/C when asperity contact is on (the support of F_{5/2}), else 0.
    contact_edge: f64,
    /// u = tan(γ/4) at γ = −π + 2πj/[`ROOT_SAMPLES`], j = 0..=ROOT_SAMPLES.
    sample_u: [f64; ROOT_SAMPLES + 1],
    irregular: AtomicU64,
    turbulence: Turbulence,
    reynolds: f64,
    mixed: Option<MixedFilm>,
}

impl Clone for FastAverageShortFilm {
    fn clone(&self) -> Self {
        FastAverageShortFilm {
            table: self.table.clone(),
            nodes: self.nodes,
            weights: self.weights,
            nodes_trig: self.nodes_trig,
            weights_trig: self.weights_trig,
            shear_flow: self.shear_flow,
            shear_bound: self.shear_bound.clone(),
            contact_edge: self.contact_edge,
            sample_u: self.sample_u,
            irregular: AtomicU64::new(0),
            turbulence: self.turbulence,
            reynolds: self.reynolds,
            mixed: self.mixed,
        }
    }
}

/// Journal position, fixed for one evaluation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Geometry {
    pub(crate) eps: f64,
    /// 1 − ε².
    pub(crate) e2c: f64,
    /// √(1 − ε²).
    pub(crate) sq: f64,
    pub(crate) cphi: f64,
    pub(crate) sphi: f64,
}

/// One point of the film at u = tan(γ/4): H̃, cos Θ, sin Θ and the weights of the film and
/// contact integrands.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FilmPoint {
    pub(crate) h: f64,
    pub(crate) ct: f64,
    pub(crate) st: f64,
    /// (1 + ε cos γ)² dγ/du = 4E²/p⁵ (film integrand weight, before (1−ε²)^{−5/2}).
    pub(crate) film_weight: f64,
    /// dγ/du/(1 + ε cos γ) = 4p/E (contact integrand weight, before √(1−ε²)).
    pub(crate) contact_weight: f64,
    /// dγ/du = 4/p.
    pub(crate) dgamma_du: f64,
    /// sin γ.
    pub(crate) sg: f64,
    /// 1/(1 + ε cos γ).
    pub(crate) inv: f64,
}

impl Geometry {
    pub(crate) fn new(x: f64, y: f64) -> Self {
        let eps = x.hypot(y);
        let (cphi, sphi) = if eps > 0.0 {
            (x / eps, y / eps)
        } else {
            (1.0, 0.0)
        };
        let e2c = (1.0 - eps) * (1.0 + eps);
        Geometry {
            eps,
            e2c,
            sq: e2c.sqrt(),
            cphi,
            sphi,
        }
    }

    /// The film at u = tan(γ/4) ∈ [−1, 1]: with p = 1 + u², cos γ = (1 − 6u² + u⁴)/p²,
    /// sin γ = 4u(1 − u²)/p², dγ/du = 4/p; E = p²(1 + ε cos γ). One division, no
    /// trigonometric call.
    #[inline(always)]
    pub(crate) fn point(&self, u: f64) -> FilmPoint {
        let u2 = u * u;
        let p = 1.0 + u2;
        let d2 = p * p;
        let nc = 1.0 - 6.0 * u2 + u2 * u2;
        let ns = 4.0 * u * (1.0 - u2);
        let e = d2 + self.eps * nc;
        let r = 1.0 / (e * p);
        let inv_e = p * r;
        let inv_p = e * r;
        let cpsi = (nc + self.eps * d2) * inv_e;
        let spsi = self.sq * ns * inv_e;
        let inv_p2 = inv_p * inv_p;
        FilmPoint {
            h: self.e2c * d2 * inv_e,
            ct: cpsi * self.cphi - spsi * self.sphi,
            st: spsi * self.cphi + cpsi * self.sphi,
            film_weight: 4.0 * e * e * inv_p2 * inv_p2 * inv_p,
            contact_weight: 4.0 * p * inv_e,
            dgamma_du: 4.0 * inv_p,
            sg: ns * inv_p2,
            inv: d2 * inv_e,
        }
    }

    /// u = tan(γ/4) of the fixed-frame direction (cos Θ, sin Θ), by half angles (γ ∈ [−π, π]).
    #[inline]
    fn u_of(&self, ct: f64, st: f64) -> f64 {
        let cpsi = ct * self.cphi + st * self.sphi;
        let spsi = st * self.cphi - ct * self.sphi;
        let d = 1.0 - self.eps * cpsi;
        let cg = ((cpsi - self.eps) / d).clamp(-1.0, 1.0);
        let sg = self.sq * spsi / d;
        u_of_cos(cg, sg)
    }
}

/// tan(γ/4) from cos γ and the sign of sin γ (γ ∈ [−π, π]; sin γ = ±0 at γ = ±π picks the
/// side).
#[inline]
fn u_of_cos(cg: f64, sg: f64) -> f64 {
    let ch = (0.5 * (1.0 + cg)).max(0.0).sqrt();
    let sh = (0.5 * (1.0 - cg)).max(0.0).sqrt().copysign(sg);
    sh / (1.0 + ch)
}

/// A small sorted set of split points (in u) on the stack.
struct Splits {
    v: [f64; MAX_SPLITS],
    n: usize,
}

impl Splits {
    fn new() -> Self {
        Splits {
            v: [0.0; MAX_SPLITS],
            n: 0,
        }
    }
    /// Inserts `g` if it lies strictly inside (a, b).
    #[inline]
    fn insert_inside(&mut self, g: f64, a: f64, b: f64) {
        if g > a && g < b && self.n < MAX_SPLITS {
            let mut i = self.n;
            while i > 0 && self.v[i - 1] > g {
                self.v[i] = self.v[i - 1];
                i -= 1;
            }
            self.v[i] = g;
            self.n += 1;
        }
    }
}

impl FastAverageShortFilm {
    /// The fast Level-1 film with the inputs of [`super::AverageShortFilm::new`] (less the
    /// point count): the turbulence model evaluated locally at Re_h = `reynolds`·H̃ (mean
    /// Reynolds number Re = ρωRC/μ ≥ 0) and optionally a rough film. Builds the factor table
    /// (≈ 1 000 pieces) once.
    pub fn new(
        turbulence: Turbulence,
        reynolds: f64,
        mixed: Option<MixedFilm>,
    ) -> Result<Self, InputError> {
        crate::error::require_non_negative("reynolds", reynolds)?;
        if let Some(re_c) = turbulence.laminar_below_transition {
            crate::error::require_non_negative("turbulence.transition_reynolds", re_c)?;
        }
        if let Some(m) = &mixed {
            crate::error::require_positive(
                "roughness.sigma_over_clearance",
                m.sigma_over_clearance,
            )?;
            crate::error::require_non_negative("roughness.contact_scale", m.contact_scale)?;
        }
        let laminar_smooth = mixed.is_none() && turbulence.model == TurbulenceModel::Laminar;
        let table = (!laminar_smooth).then(|| {
            FactorTable::new(
                |h| exact_factors(h, &turbulence, reynolds, mixed.as_ref()),
                &breakpoints(&turbulence, reynolds, mixed.as_ref()),
            )
        });
        let shear_flow = mixed.is_some_and(|m| {
            // φ_s′ ≡ 0 only for identical surfaces (equal shares and orientations).
            (1..=400).any(|i| m.roughness.shear_flow_derivative(0.025 * i as f64) != 0.0)
        });
        let shear_bound = if shear_flow {
            table.as_ref().and_then(ShearBound::new)
        } else {
            None
        };
        let contact_edge = mixed
            .filter(|m| m.contact_scale > 0.0)
            .map(|m| 4.0 * m.sigma_over_clearance)
            .unwrap_or(0.0);
        let gl = GaussLegendre::new(GAUSS_POINTS);
        let mut nodes = [0.0; GAUSS_POINTS];
        let mut weights = [0.0; GAUSS_POINTS];
        nodes.copy_from_slice(gl.nodes());
        weights.copy_from_slice(gl.weights());
        let gl = GaussLegendre::new(GAUSS_POINTS_TRIG);
        let mut nodes_trig = [0.0; GAUSS_POINTS_TRIG];
        let mut weights_trig = [0.0; GAUSS_POINTS_TRIG];
        nodes_trig.copy_from_slice(gl.nodes());
        weights_trig.copy_from_slice(gl.weights());
        let mut sample_u = [0.0; ROOT_SAMPLES + 1];
        for (j, u) in sample_u.iter_mut().enumerate() {
            let g = -PI + TAU * j as f64 / ROOT_SAMPLES as f64;
            *u = (0.25 * g).tan();
        }
        sample_u[0] = -1.0;
        sample_u[ROOT_SAMPLES] = 1.0;
        Ok(FastAverageShortFilm {
            table,
            nodes,
            weights,
            nodes_trig,
            weights_trig,
            shear_flow,
            shear_bound,
            contact_edge,
            sample_u,
            irregular: AtomicU64::new(0),
            turbulence,
            reynolds,
            mixed,
        })
    }

    /// The turbulence model.
    pub fn turbulence(&self) -> Turbulence {
        self.turbulence
    }

    /// The mean Reynolds number Re = ρωRC/μ.
    pub fn reynolds(&self) -> f64 {
        self.reynolds
    }

    /// The rough film, if any.
    pub fn mixed(&self) -> Option<&MixedFilm> {
        self.mixed.as_ref()
    }

    /// Evaluations (since construction, all threads) whose film had other than one
    /// positive-pressure arc (0 or ≥ 2; integrated exactly all the same).
    pub fn irregular_evaluations(&self) -> u64 {
        self.irregular.load(Ordering::Relaxed)
    }

    /// The tabulated factors (A, φ_s′, T/φ_z, κ_c F_{5/2}) at film H̃ and their derivatives
    /// d/dH̃ (for the Level-2 coupling).
    #[inline(always)]
    pub(crate) fn factors_with_derivative(&self, h: f64) -> ([f64; FACTORS], [f64; FACTORS]) {
        match &self.table {
            Some(t) => t.eval_with_derivative(h),
            None => ([1.0, 0.0, 1.0, 0.0], [0.0; FACTORS]),
        }
    }

    /// The film force and the asperity contact force on the journal, each \[f_x, f_y\] in units
    /// of F_B, unit positive spin, (x, y), (x′, y′) in units of C (ε < 1; NaN for ε ≥ 1).
    #[inline]
    pub fn forces_unit_spin(&self, x: f64, y: f64, xd: f64, yd: f64) -> ([f64; 2], [f64; 2]) {
        let r = self.evaluate(x, y, xd, yd);
        (r.film, r.contact)
    }

    /// The total force (film + asperity contact) on the journal, units of F_B.
    #[inline]
    pub fn force_unit_spin(&self, x: f64, y: f64, xd: f64, yd: f64) -> [f64; 2] {
        let (f, c) = self.forces_unit_spin(x, y, xd, yd);
        [f[0] + c[0], f[1] + c[1]]
    }

    /// Film and contact forces with the number of pressure arcs.
    pub fn evaluate(&self, x: f64, y: f64, xd: f64, yd: f64) -> FastForces {
        let geo = Geometry::new(x, y);
        if geo.eps.is_nan() || geo.eps >= 1.0 {
            return FastForces {
                film: [f64::NAN; 2],
                contact: [f64::NAN; 2],
                arcs: 0,
            };
        }
        let (bx, by) = (x - 2.0 * yd, y + 2.0 * xd);
        // Split points in u ∈ (−1, 1): the film minimum u = 0 and the breakpoint crossings.
        let mut base = Splits::new();
        base.insert_inside(0.0, -1.0, 1.0);
        if let Some(t) = &self.table {
            if geo.eps > 0.0 {
                for &hb in t.breakpoints() {
                    let c = (geo.e2c / hb - 1.0) / geo.eps;
                    if c > -1.0 && c < 1.0 {
                        let u = u_of_cos(c, 1.0);
                        base.insert_inside(u, -1.0, 1.0);
                        base.insert_inside(-u, -1.0, 1.0);
                    }
                }
            }
        }
        let ctx = Ctx { geo, bx, by, x, y };
        let mut film = [0.0; 2];
        let mut arcs = 0;
        if self.shear_flow {
            let mut starts = [0.0; ROOT_SAMPLES];
            let mut ends = [0.0; ROOT_SAMPLES];
            let n = match self.window_arcs(&ctx, &mut starts, &mut ends) {
                Some(n) => n,
                None => self.rough_arcs(&ctx, &mut starts, &mut ends),
            };
            for k in 0..n {
                let f = self.film_arc(&ctx, &base, starts[k], ends[k]);
                film[0] += f[0];
                film[1] += f[1];
            }
            arcs = n;
            if n != 1 {
                self.irregular.fetch_add(1, Ordering::Relaxed);
            }
        } else if bx != 0.0 || by != 0.0 {
            let rho = bx.hypot(by);
            let (cb, sb) = (bx / rho, by / rho);
            // g = ½ρ sin(β − Θ) > 0 for Θ ∈ (β − π, β).
            let start = geo.u_of(-cb, -sb);
            let end = geo.u_of(cb, sb);
            film = self.film_arc(&ctx, &base, start, end);
            arcs = 1;
        }
        let k5 = 4.0 / (geo.e2c * geo.e2c * geo.sq);
        let film = [-film[0] * k5, -film[1] * k5];
        let mut contact = [0.0; 2];
        if self.contact_edge > 0.0 && 1.0 - geo.eps < self.contact_edge {
            let c = (geo.e2c / self.contact_edge - 1.0) / geo.eps;
            let u4 = if geo.eps == 0.0 || c <= -1.0 {
                1.0
            } else {
                u_of_cos(c, 1.0)
            };
            let f = self.contact_arc(&ctx, &base, -u4, u4);
            contact = [-f[0] * geo.sq, -f[1] * geo.sq];
        }
        FastForces {
            film,
            contact,
            arcs,
        }
    }

    /// ∫ of [Q]⁺·c·(1 + ε cos γ)²·(cos Θ, sin Θ) dγ over the arc from u = `a` to u = `b`
    /// (through u = ±1 when b ≤ a), split at `base`.
    fn film_arc(&self, ctx: &Ctx, base: &Splits, a: f64, b: f64) -> [f64; 2] {
        if b > a {
            self.film_span(ctx, base, a, b)
        } else {
            let f1 = self.film_span(ctx, base, a, 1.0);
            let f2 = self.film_span(ctx, base, -1.0, b);
            [f1[0] + f2[0], f1[1] + f2[1]]
        }
    }

    /// [`Self::film_arc`] on a u-interval a < b inside [−1, 1].
    fn film_span(&self, ctx: &Ctx, base: &Splits, a: f64, b: f64) -> [f64; 2] {
        let mut acc = [0.0; 2];
        let mut lo = a;
        let mut i = 0;
        loop {
            while i < base.n && base.v[i] <= lo {
                i += 1;
            }
            let hi = if i < base.n && base.v[i] < b {
                base.v[i]
            } else {
                b
            };
            let part = match &self.table {
                None => self.film_piece::<GAUSS_POINTS_TRIG>(
                    ctx,
                    None,
                    lo,
                    hi,
                    &self.nodes_trig,
                    &self.weights_trig,
                ),
                Some(t) => self.film_piece::<GAUSS_POINTS>(
                    ctx,
                    Some(t),
                    lo,
                    hi,
                    &self.nodes,
                    &self.weights,
                ),
            };
            acc[0] += part[0];
            acc[1] += part[1];
            if hi >= b {
                break;
            }
            lo = hi;
        }
        acc
    }

    /// Gauss–Legendre on one piece (lo, hi) of u.
    #[inline(always)]
    fn film_piece<const N: usize>(
        &self,
        ctx: &Ctx,
        table: Option<&FactorTable>,
        lo: f64,
        hi: f64,
        nodes: &[f64; N],
        weights: &[f64; N],
    ) -> [f64; 2] {
        let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
        let mut part = [0.0; 2];
        for k in 0..N {
            let p = ctx.geo.point(mid + half * nodes[k]);
            let g = 0.5 * (ctx.by * p.ct - ctx.bx * p.st);
            let q = match table {
                None => g.max(0.0),
                Some(t) => {
                    let f = t.eval_film(p.h);
                    let w = 0.5 * (ctx.y * p.ct - ctx.x * p.st);
                    (f[0] * g + f[1] * w).max(0.0) * f[2]
                }
            };
            let v = q * p.film_weight * weights[k];
            part[0] += v * p.ct;
            part[1] += v * p.st;
        }
        [part[0] * half, part[1] * half]
    }

    /// ∫ of κ_c F_{5/2}(H)·(cos Θ, sin Θ)/(1 + ε cos γ) dγ over u ∈ (a, b), split at `base`.
    fn contact_arc(&self, ctx: &Ctx, base: &Splits, a: f64, b: f64) -> [f64; 2] {
        let Some(t) = &self.table else {
            return [0.0; 2];
        };
        let mut acc = [0.0; 2];
        let mut lo = a;
        let mut i = 0;
        loop {
            while i < base.n && base.v[i] <= lo {
                i += 1;
            }
            let hi = if i < base.n && base.v[i] < b {
                base.v[i]
            } else {
                b
            };
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            for k in 0..GAUSS_POINTS {
                let p = ctx.geo.point(mid + half * self.nodes[k]);
                let v = t.eval(p.h)[3] * p.contact_weight * self.weights[k] * half;
                acc[0] += v * p.ct;
                acc[1] += v * p.st;
            }
            if hi >= b {
                break;
            }
            lo = hi;
        }
        acc
    }

    /// Q and dQ/du at u (shear-flow films only).
    #[inline]
    fn q_and_slope(&self, ctx: &Ctx, u: f64) -> (f64, f64) {
        let p = ctx.geo.point(u);
        let (f, d) = self.factors_with_derivative(p.h);
        let g = 0.5 * (ctx.by * p.ct - ctx.bx * p.st);
        let w = 0.5 * (ctx.y * p.ct - ctx.x * p.st);
        let g_t = -0.5 * (ctx.by * p.st + ctx.bx * p.ct);
        let w_t = -0.5 * (ctx.y * p.st + ctx.x * p.ct);
        // dH̃/dγ = (1−ε²) ε sin γ/(1 + ε cos γ)², dΘ/dγ = √(1−ε²)/(1 + ε cos γ).
        let dh = ctx.geo.e2c * ctx.geo.eps * p.sg * p.inv * p.inv;
        let dtheta = ctx.geo.sq * p.inv;
        (
            f[0] * g + f[1] * w,
            ((d[0] * g + d[1] * w) * dh + (f[0] * g_t + f[1] * w_t) * dtheta) * p.dgamma_du,
        )
    }

    /// Q at u (shear-flow films only).
    #[inline]
    fn q_at(&self, ctx: &Ctx, u: f64) -> f64 {
        let p = ctx.geo.point(u);
        let f = match &self.table {
            Some(t) => t.eval_film(p.h),
            None => [1.0, 0.0, 1.0],
        };
        let g = 0.5 * (ctx.by * p.ct - ctx.bx * p.st);
        let w = 0.5 * (ctx.y * p.ct - ctx.x * p.st);
        f[0] * g + f[1] * w
    }

    /// The zero of Q in (a, b), where Q(a) and Q(b) differ in sign: Newton from the secant
    /// point, bisection whenever a step leaves the current bracket.
    fn refine_zero(&self, ctx: &Ctx, mut a: f64, mut b: f64, mut fa: f64, fb: f64) -> f64 {
        let mut x = if fb != fa {
            a - fa * (b - a) / (fb - fa)
        } else {
            0.5 * (a + b)
        };
        if !(x > a && x < b) {
            x = 0.5 * (a + b);
        }
        for _ in 0..ROOT_MAX_ITER {
            let (f, df) = self.q_and_slope(ctx, x);
            if f == 0.0 {
                return x;
            }
            if (f > 0.0) == (fa > 0.0) {
                a = x;
                fa = f;
            } else {
                b = x;
            }
            let mut xn = x - f / df;
            if !(xn > a && xn < b) {
                xn = 0.5 * (a + b);
            }
            let step = (xn - x).abs();
            x = xn;
            if step < ROOT_STEP_TOL || b - a < ROOT_STEP_TOL {
                break;
            }
        }
        x
    }

    /// The positive arcs of Q like [`Self::rough_arcs`], bracketing the zeros only inside the
    /// two windows |sin(β − Θ)| ≤ s₀ = K(1 − ε)·ε/ρ around Θ = β and β − π, where they must lie
    /// (module docs, "Arcs"); sub-intervals no wider than the scan's 2π/[`ROOT_SAMPLES`].
    /// `None` (use the scan) when there is no bound, the windows are wide (s₀ ≥
    /// [`MAX_WINDOW_SINE`]), or the crossings found do not alternate in sign around the circle.
    fn window_arcs(
        &self,
        ctx: &Ctx,
        starts: &mut [f64; ROOT_SAMPLES],
        ends: &mut [f64; ROOT_SAMPLES],
    ) -> Option<usize> {
        let bound = self.shear_bound.as_ref()?;
        let geo = &ctx.geo;
        let hmin = 1.0 - geo.eps;
        if hmin.is_nan() || hmin < TABLE_MIN_FILM {
            return None;
        }
        let rho = ctx.bx.hypot(ctx.by);
        let s0 = bound.at(hmin) * geo.eps / rho;
        if s0.is_nan() || s0 >= MAX_WINDOW_SINE {
            return None;
        }
        let c0 = ((1.0 - s0) * (1.0 + s0)).sqrt();
        let (cb, sb) = (ctx.bx / rho, ctx.by / rho);
        let width = 2.0 * s0.asin();
        let m = ((width / (TAU / ROOT_SAMPLES as f64)).ceil() as usize).max(1);
        let (sd, cd) = if m == 1 {
            (2.0 * s0 * c0, (1.0 - s0) * (1.0 + s0) - s0 * s0)
        } else {
            (width / m as f64).sin_cos()
        };
        let mut cross = [(0.0, false); ROOT_SAMPLES];
        let mut nc = 0;
        for (cc, sc) in [(cb, sb), (-cb, -sb)] {
            // From Θ = centre − a₀ to centre + a₀ in m rotations.
            let (mut c, mut s) = (cc * c0 + sc * s0, sc * c0 - cc * s0);
            let mut u_prev = geo.u_of(c, s);
            let mut q_prev = self.q_at(ctx, u_prev);
            for _ in 0..m {
                (c, s) = (c * cd - s * sd, s * cd + c * sd);
                let u = geo.u_of(c, s);
                let q = self.q_at(ctx, u);
                if (q_prev > 0.0) != (q > 0.0) {
                    let z = if u > u_prev {
                        self.refine_zero(ctx, u_prev, u, q_prev, q)
                    } else {
                        // Through the film maximum u = ±1 (one point of the film).
                        let q1 = self.q_at(ctx, 1.0);
                        if (q_prev > 0.0) != (q1 > 0.0) {
                            self.refine_zero(ctx, u_prev, 1.0, q_prev, q1)
                        } else {
                            self.refine_zero(ctx, -1.0, u, q1, q)
                        }
                    };
                    cross[nc] = (z, q > 0.0);
                    nc += 1;
                }
                u_prev = u;
                q_prev = q;
            }
        }
        if nc == 0 || nc % 2 == 1 {
            return None;
        }
        let cross = &mut cross[..nc];
        cross.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        arcs_from_crossings(cross, starts, ends)
    }

    /// The positive arcs of Q (shear-flow films) as (start, end) in u, through u = ±1 when
    /// end ≤ start; returns their number.
    fn rough_arcs(
        &self,
        ctx: &Ctx,
        starts: &mut [f64; ROOT_SAMPLES],
        ends: &mut [f64; ROOT_SAMPLES],
    ) -> usize {
        let mut q = [0.0; ROOT_SAMPLES + 1];
        for j in 0..ROOT_SAMPLES {
            q[j] = self.q_at(ctx, self.sample_u[j]);
        }
        q[ROOT_SAMPLES] = q[0];
        // Crossings in increasing u: (u, upward).
        let mut cross = [(0.0, false); ROOT_SAMPLES];
        let mut nc = 0;
        for j in 0..ROOT_SAMPLES {
            let (qa, qb) = (q[j], q[j + 1]);
            if (qa > 0.0) != (qb > 0.0) {
                let (a, b) = (self.sample_u[j], self.sample_u[j + 1]);
                cross[nc] = (self.refine_zero(ctx, a, b, qa, qb), qb > 0.0);
                nc += 1;
            }
        }
        if nc == 0 {
            if q[0] > 0.0 {
                starts[0] = -1.0;
                ends[0] = 1.0;
                return 1;
            }
            return 0;
        }
        // Consecutive sign changes of a sampled function alternate, so this always succeeds.
        arcs_from_crossings(&cross[..nc], starts, ends).unwrap_or(0)
    }
}

/// The positive arcs from the zeros of Q sorted by u, each `(u, upward)`: every upward crossing
/// starts an arc that ends at the next (cyclic) crossing; returns their number, or `None` when
/// two neighbours cross in the same direction (a zero was missed).
fn arcs_from_crossings(
    cross: &[(f64, bool)],
    starts: &mut [f64; ROOT_SAMPLES],
    ends: &mut [f64; ROOT_SAMPLES],
) -> Option<usize> {
    let nc = cross.len();
    let mut n = 0;
    for i in 0..nc {
        let next = cross[(i + 1) % nc];
        if cross[i].1 == next.1 {
            return None;
        }
        if cross[i].1 {
            starts[n] = cross[i].0;
            ends[n] = next.0;
            n += 1;
        }
    }
    Some(n)
}

/// Per-evaluation constants.
struct Ctx {
    geo: Geometry,
    bx: f64,
    by: f64,
    x: f64,
    y: f64,
}

#[cfg(test)]
mod tests {
    use super::super::super::mixed::{AsperityContact, Roughness};
    use super::super::super::short::capone_force;
    use super::super::super::test_support::{rel_err, SplitMix64};
    use super::super::AverageShortFilm;
    use super::*;

    /// Largest eccentricity ratio of the random states here (the brief's ε ≤ 0.95).
    const MAX_EPS: f64 = 0.95;
    /// Points of the midpoint reference (the brief's 65 536).
    const REFERENCE_POINTS: usize = 65_536;
    /// Fast Level 1 vs the 65 536-point midpoint reference. The reference's own error is
    /// O(n⁻²) ≈ 1e-7 from the rupture kinks and O(n⁻¹·jump) ≈ 1e-6 where a factor jumps
    /// (Wu–Zheng A at H = 3, φ_s′ at H = 0.5); the fast rule is ≤ 1e-7 (measured), so 1e-5
    /// bounds their difference with margin.
    const REFERENCE_REL_TOL: f64 = 1e-5;
    /// Fast smooth laminar vs Capone: 10-point Gauss–Legendre on sub-arcs ≤ π of a degree-2
    /// trigonometric polynomial, error ~1e-13; the brief asks 1e-9.
    const CAPONE_REL_TOL: f64 = 1e-9;
    /// Absolute floor of the relative errors (units of F_B).
    const FLOOR: f64 = 1e-9;

    fn state(rng: &mut SplitMix64) -> [f64; 4] {
        let r = MAX_EPS * rng.uniform(0.0, 1.0).sqrt();
        let a = rng.uniform(0.0, TAU);
        [
            r * a.cos(),
            r * a.sin(),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ]
    }

    fn laminar() -> Turbulence {
        Turbulence::new(TurbulenceModel::Laminar)
    }

    /// A rubber-like rough film: σ/C, bush Peklenik γ, optional contact, contact-factor model.
    fn mixed(sigma_over_c: f64, gamma: f64, contact: bool, cf: ContactFactor) -> MixedFilm {
        let c = 1e-4;
        let r = Roughness::new(0.0, sigma_over_c * c, 1.0, gamma).unwrap();
        let a = contact.then(|| AsperityContact::new(0.055, 0.001, 15e6).unwrap());
        MixedFilm::new(r, c, 0.05, 1e-3, 100.0, cf, a).unwrap()
    }

    /// The settings of the comparisons: (name, turbulence, Re, rough film).
    fn settings() -> Vec<(&'static str, Turbulence, f64, Option<MixedFilm>)> {
        let ng = Turbulence::new(TurbulenceModel::NgPan);
        vec![
            ("smooth Ng-Pan Re 5000", ng, 5000.0, None),
            (
                "smooth Hirs with transition",
                Turbulence::with_transition(TurbulenceModel::Hirs, 900.0),
                4000.0,
                None,
            ),
            (
                "rough isotropic, laminar",
                laminar(),
                0.0,
                Some(mixed(0.02, 1.0, false, ContactFactor::WuZheng)),
            ),
            (
                "rough transverse + contact + Ng-Pan",
                ng,
                3000.0,
                Some(mixed(0.04, 1.0 / 6.0, true, ContactFactor::WuZheng)),
            ),
            (
                "rough longitudinal mean gap + contact + Constantinescu",
                Turbulence::new(TurbulenceModel::Constantinescu),
                8000.0,
                Some(mixed(0.03, 6.0, true, ContactFactor::MeanGap)),
            ),
        ]
    }

    /// Oracle: the Capone closed form (spec §5.5: the smooth laminar Level-1 integral is
    /// exactly §5.2(a)), at 300 random states with ε ≤ 0.95 and |x′|, |y′| ≤ 1, and at rest on
    /// the x axis (the sign pitfall of spec §5.2). Tolerance [`CAPONE_REL_TOL`].
    #[test]
    fn smooth_laminar_fast_film_is_the_capone_force() {
        let f = FastAverageShortFilm::new(laminar(), 0.0, None).unwrap();
        let mut rng = SplitMix64::new(0xFA57_0001);
        let mut worst = 0.0f64;
        for _ in 0..300 {
            let [x, y, xd, yd] = state(&mut rng);
            let e = rel_err(
                f.force_unit_spin(x, y, xd, yd),
                capone_force(x, y, xd, yd),
                FLOOR,
            );
            worst = worst.max(e);
            assert!(e < CAPONE_REL_TOL, "({x}, {y}, {xd}, {yd}): {e}");
        }
        let e = rel_err(
            f.force_unit_spin(0.5, 0.0, 0.0, 0.0),
            capone_force(0.5, 0.0, 0.0, 0.0),
            0.0,
        );
        assert!(e < CAPONE_REL_TOL);
        assert_eq!(
            f.force_unit_spin(0.3, 0.2, -0.1, 0.15),
            [0.0, 0.0],
            "X = Y = 0: no film action"
        );
        eprintln!("fast smooth laminar vs Capone: worst {worst:.2e}");
    }

    /// Oracle: the midpoint-rule reference [`AverageShortFilm`] at [`REFERENCE_POINTS`] (same
    /// inputs, exact factor functions), film and contact forces separately, at 10 random
    /// states with ε ≤ 0.95 for each of the five settings of [`settings`] (smooth turbulent
    /// Ng–Pan, Hirs with a laminar transition, rough isotropic, rough transverse with contact
    /// and turbulence, rough longitudinal with the mean-gap contact factor, contact and
    /// Constantinescu turbulence), plus two states of each setting close to contact
    /// (ε = 0.93, 0.95 at rest). Tolerance [`REFERENCE_REL_TOL`] of the total force for each
    /// component.
    #[test]
    fn fast_film_matches_the_fine_midpoint_reference() {
        let mut rng = SplitMix64::new(0xFA57_0002);
        for (name, t, re, m) in settings() {
            let fast = FastAverageShortFilm::new(t, re, m).unwrap();
            let reference = AverageShortFilm::new(REFERENCE_POINTS, t, re, m).unwrap();
            let mut states: Vec<[f64; 4]> = (0..10).map(|_| state(&mut rng)).collect();
            states.push([0.93 * 0.3f64.cos(), 0.93 * 0.3f64.sin(), 0.0, 0.0]);
            states.push([-0.95, 0.0, 0.01, -0.02]);
            let mut worst = 0.0f64;
            for [x, y, xd, yd] in states {
                let (ff, fc) = fast.forces_unit_spin(x, y, xd, yd);
                let (rf, rc) = reference.forces_unit_spin(x, y, xd, yd);
                let scale = (rf[0] + rc[0]).hypot(rf[1] + rc[1]) + FLOOR;
                let ef = (ff[0] - rf[0]).hypot(ff[1] - rf[1]) / scale;
                let ec = (fc[0] - rc[0]).hypot(fc[1] - rc[1]) / scale;
                worst = worst.max(ef).max(ec);
                assert!(
                    ef < REFERENCE_REL_TOL && ec < REFERENCE_REL_TOL,
                    "{name} at ({x}, {y}, {xd}, {yd}): film {ff:?} vs {rf:?}, contact {fc:?} vs {rc:?}"
                );
            }
            eprintln!("{name}: worst {worst:.2e}");
        }
    }

    /// Oracle: smoothness (the brief's C¹ requirement). Central differences of the force with
    /// steps 1e-4 and 1e-5 in each of x, y, x′, y′ agree within 1e-5 of the derivative's
    /// size plus the force's (truncation O(h²f‴) ≈ 1e-8·f‴, measured ≤ 2e-6 at ε = 0.9,
    /// round-off ~1e-11/h) — a kink inside the stencil (as the
    /// midpoint rule has wherever a node crosses the rupture) would make them differ by the
    /// jump of the slope. States: at rest (the rupture and reformation angles sit at the film
    /// extrema, where the arcs are split, so x′ and y′ move them across splits), a state whose
    /// film minimum is just above the Φ_s branch H = 5 (σ/C = 0.02, ε = 0.899) and random
    /// states, for a rough film with contact and turbulence and for a smooth turbulent film.
    #[test]
    fn fast_film_is_smooth_across_the_rupture_and_the_splits() {
        let settings = settings();
        let mut rng = SplitMix64::new(0xFA57_0003);
        let mut states = vec![
            [0.8, 0.0, 0.0, 0.0],
            [0.6 * 0.7f64.cos(), 0.6 * 0.7f64.sin(), 0.0, 0.0],
            [0.899, 0.0, 0.01, 0.02],
        ];
        states.extend((0..6).map(|_| state(&mut rng)));
        for idx in [0usize, 3, 2] {
            let (name, t, re, m) = settings[idx];
            let f = FastAverageShortFilm::new(t, re, m).unwrap();
            for s in &states {
                let scale = {
                    let v = f.force_unit_spin(s[0], s[1], s[2], s[3]);
                    v[0].hypot(v[1]) + 1.0
                };
                for var in 0..4 {
                    let d = |h: f64| {
                        let (mut a, mut b) = (*s, *s);
                        a[var] += h;
                        b[var] -= h;
                        let (fa, fb) = (
                            f.force_unit_spin(a[0], a[1], a[2], a[3]),
                            f.force_unit_spin(b[0], b[1], b[2], b[3]),
                        );
                        [(fa[0] - fb[0]) / (2.0 * h), (fa[1] - fb[1]) / (2.0 * h)]
                    };
                    let (d1, d2) = (d(1e-4), d(1e-5));
                    let e = (d1[0] - d2[0]).hypot(d1[1] - d2[1]) / (d2[0].hypot(d2[1]) + scale);
                    assert!(
                        e < 1e-5,
                        "{name} at {s:?}, variable {var}: {d1:?} vs {d2:?}"
                    );
                }
            }
        }
    }

    /// Oracle: the 65 536-point midpoint reference, which handles any sign pattern of Q. At a
    /// half-frequency whirl (x′ = −y/2, y′ = x/2, so X = Y = 0 and g ≡ 0) on a rough film with
    /// σ/C = 0.2 and ε = 0.9, Q = φ_s′(H)·w changes sign four times (φ_s′ changes sign at the
    /// maximum of Φ_s, H ≈ 1.1): two pressure arcs, integrated within [`REFERENCE_REL_TOL`],
    /// and the evaluation is counted as irregular. A smooth film there carries no force.
    #[test]
    fn films_with_two_pressure_arcs_are_integrated_and_counted() {
        let m = mixed(0.2, 1.0, false, ContactFactor::WuZheng);
        let f = FastAverageShortFilm::new(laminar(), 0.0, Some(m)).unwrap();
        let reference = AverageShortFilm::new(REFERENCE_POINTS, laminar(), 0.0, Some(m)).unwrap();
        let (x, y) = (0.9 * 0.4f64.cos(), 0.9 * 0.4f64.sin());
        let (xd, yd) = (-0.5 * y, 0.5 * x);
        let r = f.evaluate(x, y, xd, yd);
        let want = reference.force_unit_spin(x, y, xd, yd);
        assert_eq!(r.arcs, 2);
        assert_eq!(f.irregular_evaluations(), 1);
        let e = rel_err(
            [r.film[0] + r.contact[0], r.film[1] + r.contact[1]],
            want,
            FLOOR,
        );
        assert!(e < REFERENCE_REL_TOL, "{r:?} vs {want:?}: {e}");
        let smooth = FastAverageShortFilm::new(laminar(), 0.0, None).unwrap();
        assert_eq!(smooth.force_unit_spin(x, y, xd, yd), [0.0, 0.0]);
    }

    /// Oracle: the whole-circle scan ([`FastAverageShortFilm::rough_arcs`], 32 samples),
    /// which does not rely on the |b/a| bound. For the three rough settings at 3 000 random
    /// states each (ε ≤ 0.95, |x′|, |y′| ≤ 1, and half of them at rest), wherever the windowed
    /// bracketing answers it finds the same number of arcs with the same ends in u (each refines its zeros to within [`ROOT_STEP_TOL`], so they may differ by twice
    /// that); and it answers for most states (else
    /// the test would be vacuous: at least half of them here).
    #[test]
    fn windowed_bracketing_finds_the_scans_arcs() {
        let mut rng = SplitMix64::new(0xFA57_0005);
        for (name, t, re, m) in settings().into_iter().filter(|s| s.3.is_some()) {
            let f = FastAverageShortFilm::new(t, re, m).unwrap();
            let mut answered = 0;
            let total = 3000;
            for i in 0..total {
                let mut s = state(&mut rng);
                if i % 2 == 0 {
                    s[2] *= 0.05;
                    s[3] *= 0.05;
                }
                let ctx = Ctx {
                    geo: Geometry::new(s[0], s[1]),
                    bx: s[0] - 2.0 * s[3],
                    by: s[1] + 2.0 * s[2],
                    x: s[0],
                    y: s[1],
                };
                let (mut ws, mut we) = ([0.0; ROOT_SAMPLES], [0.0; ROOT_SAMPLES]);
                let (mut ss, mut se) = ([0.0; ROOT_SAMPLES], [0.0; ROOT_SAMPLES]);
                let ns = f.rough_arcs(&ctx, &mut ss, &mut se);
                if let Some(nw) = f.window_arcs(&ctx, &mut ws, &mut we) {
                    answered += 1;
                    assert_eq!(nw, ns, "{name} at {s:?}");
                    for k in 0..nw {
                        assert!(
                            (ws[k] - ss[k]).abs() < 2.0 * ROOT_STEP_TOL
                                && (we[k] - se[k]).abs() < 2.0 * ROOT_STEP_TOL,
                            "{name} at {s:?}: ({}, {}) vs ({}, {})",
                            ws[k],
                            we[k],
                            ss[k],
                            se[k]
                        );
                    }
                }
            }
            eprintln!("{name}: windows answered {answered} of {total}");
            assert!(2 * answered >= total, "{name}: only {answered} of {total}");
        }
    }

    /// Oracle: the midpoint rule with 2²⁰ points on the two smooth turbulent settings (no
    /// factor jumps: the reference's error is O(n⁻²) ≈ 1e-12 from the rupture kinks), at 12
    /// random states with ε ≤ 0.95 and one at ε = 0.9; the fast 12-point rule is within
    /// [`GAUSS_REFERENCE_TOL`] relative.
    #[test]
    fn fast_rule_error_against_a_fine_reference() {
        let mut rng = SplitMix64::new(0xFA57_0006);
        let mut states: Vec<[f64; 4]> = (0..12).map(|_| state(&mut rng)).collect();
        states.push([0.9, 0.0, 0.02, -0.03]);
        for (name, t, re, m) in settings().into_iter().filter(|s| s.3.is_none()) {
            let f = FastAverageShortFilm::new(t, re, m).unwrap();
            let reference = AverageShortFilm::new(1 << 20, t, re, m).unwrap();
            let mut worst = 0.0f64;
            for s in &states {
                let got = f.force_unit_spin(s[0], s[1], s[2], s[3]);
                let want = reference.force_unit_spin(s[0], s[1], s[2], s[3]);
                worst = worst.max(rel_err(got, want, FLOOR));
            }
            eprintln!("{name}: worst {worst:.2e}");
            assert!(worst < GAUSS_REFERENCE_TOL, "{name}: {worst:e}");
        }
    }

    /// Bad input names its field: a negative Reynolds number, a hand-built rough film with a
    /// non-positive σ/C or a negative contact scale.
    #[test]
    fn bad_input_names_the_field() {
        let e = FastAverageShortFilm::new(laminar(), -1.0, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("reynolds"), "{e}");
        let mut m = mixed(0.02, 1.0, true, ContactFactor::WuZheng);
        m.sigma_over_clearance = 0.0;
        let e = FastAverageShortFilm::new(laminar(), 0.0, Some(m))
            .unwrap_err()
            .to_string();
        assert!(e.contains("roughness.sigma_over_clearance"), "{e}");
        let mut m = mixed(0.02, 1.0, true, ContactFactor::WuZheng);
        m.contact_scale = -1.0;
        let e = FastAverageShortFilm::new(laminar(), 0.0, Some(m))
            .unwrap_err()
            .to_string();
        assert!(e.contains("roughness.contact_scale"), "{e}");
    }
}
