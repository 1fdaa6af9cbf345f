//! Level 2 (spec seed000 §5.6 last bullet, §5.9): the Level-1 film on a quasi-static,
//! massless elastic bush (docs/theory-film-levels.md §4).
//!
//! On a grid of n points Θ_k = φ + 2π(k + ½)/n that turns with the journal attitude φ (so the
//! nodes keep their place relative to the film minimum) the film is H̃_k + Δ_k with Δ = δ/C and
//! δ_k = Σ_l D_kl (p̄_l + p_c,l), D circulant, D_kl = `row`\[(l − k) mod n\] \[m/Pa\]. The
//! z-mean film pressure of the short-bearing parabola is ⅔ of the mid-plane value:
//!
//! ```text
//! p_mid = (3/2)(μωL²/C²)·Π,   p̄ = ⅔ p_mid = (μωL²/C²)·Π = 4Π · F_B/(RL),
//! Π = [Q]⁺ T/(φ_z H̃³),   p_c = κ_c F_{5/2}(H) · F_B/(RL),   F_B/(RL) = μωL²/(4C²)
//! ```
//!
//! so in units of C and F_B/(RL): Δ_k = Σ_l d_{(l−k) mod n} P_l, P = 4Π + κ_c F_{5/2},
//! d = D·μωL²/(4C³). The deformation enters the film thickness of Π and of every factor
//! (A, φ_s′, φ_z, T, F_{5/2}); the wedge and squeeze terms of Q keep the rigid kinematics
//! (the brief's "local film H̃ + δ/C"; ∂δ/∂Θ and ∂δ/∂t are neglected \[REC\], which makes
//! the Winkler case a set of independent scalar equations).
//!
//! **Iteration, Winkler bush** (D diagonal): n independent scalar equations
//! F(Δ) = Δ − d₀P(H̃₀ + Δ) = 0, each by Newton's method inside a bracket (F(0) ≤ 0 < F(b)),
//! which encloses a root whatever the sign of ∂P/∂H̃, started from the root of the film's
//! power law P ≈ P₀(H₁/H)³ and safeguarded as in rtsafe (bisection when a Newton step leaves
//! the bracket or fails to halve the step before last). Each node starts from its
//! neighbour's solution (a few Newton steps; the bracket where they fail). Where the bracket closes without F → 0
//! (F so steep that it is numerically a jump across 0) the point is *pinned*: its film is the
//! bracket's, its pressure the consistent Δ/d₀; [`CouplingStatus::pinned`] counts them.
//! `max_sweeps` caps the iterations per point; `relaxation` is not used.
//!
//! **Iteration, circulant bush** (per force evaluation, from Δ = 0): a relaxed Jacobi–Newton sweep
//! Δ_k ← Δ_k + ω_r r_k/(1 − d₀ ∂P_k/∂H̃), r = D P(Δ) − Δ, with the exact derivative of the
//! tabulated factors (the Newton scaling only where 1 − d₀ ∂P/∂H̃ ≥ 1). It stops when max|r| ≤ tol·max(max|DP|, 10⁻¹²) or after
//! `max_sweeps` sweeps, and says which in [`CouplingStatus`].
//!
//! **Grid factors.** The fits jump at some films (Wu–Zheng A at H = 3, the Φ_s branch at
//! H = 5, the clamps at H = 0.5). A sum or low-order rule of point values jumps whenever a
//! point's film crosses one, and with the sharp rigid peak of a high eccentricity that moved
//! the force by several F_B in one step of 4·10⁻⁵ in ε (found by the continuity test). So the
//! Level-2 pressures take the factors from a table of the same exact functions *without*
//! breakpoints: each jump or kink is bridged by the C¹ Hermite cubic of the table piece that
//! holds it (relative width ≤ 1/64 in H̃) \[REC\]. With zero compliance the Level-2 force
//! differs from Level 1 (which keeps the exact fits) by this bridging and the cell rule:
//! ≤ 1e-3 relative up to ε = 0.92 (tested).
//!
//! **Force.** F = −∫ P(Θ) (cos Θ, sin Θ) dΘ of the *deformed* film, by [`CELL_GAUSS`]
//! Gauss–Legendre points in every cell between neighbouring grid nodes. In a cell where Q
//! changes sign the film part is integrated only over the pressure side, cut at the zero of Q
//! (Illinois regula falsi; for a Winkler bush Q is taken with the contact-only deformation,
//! since the film carries no pressure there), so the kink of \[Q\]⁺ never lies inside a rule.
//! Between the nodes the deformation is the Catmull–Rom cubic of the grid values (C¹); a
//! Winkler bush is then solved exactly at each quadrature point, from that cubic (Newton,
//! usually one step with P linearised; the bracketed solve where that fails), so the rule
//! integrates the true pointwise pressure (tested against a 2¹⁴-point reference with the
//! exact factors: ≤ 7e-5 relative at ε = 0.95). An earlier form, the Level-1 force of the
//! rigid film plus the grid sum's change S(Δ) − S(0), cancelled catastrophically on a soft bush
//! (a rigid force of 10³–10⁵ F_B against a deformed one of ~5 F_B near ε = 1): its jumps
//! stopped every Level-2 run.
//!
//! **Closed film.** A soft bush lets the journal reach and pass the rigid clearance circle
//! (H̃₀ = 1 − ε cos ψ ≤ 0): the deformation keeps the film at least [`FILM_FLOOR`] thick
//! (Δ ≥ `FILM_FLOOR` − H̃₀), and a point where no pressure can hold it open (Δ = d₀P has no
//! root above that, e.g. in the cavitated zone, where only the bounded asperity pressure
//! acts) is *closed*: [`CouplingStatus::closed`] counts such points and the evaluation fails
//! (the film law reports it as out of range, and the run stops). The law is evaluated up to
//! ε < [`MAX_DEFORMED_ECCENTRICITY`].
//!
//! Scratch lives in fixed stack arrays of [`MAX_GRID_POINTS`]: nothing is allocated.

use super::fast::{exact_factors, FastAverageShortFilm};
use super::table::{FactorTable, FACTORS, TABLE_MAX_FILM};
use super::MixedFilm;
use crate::error::InputError;
use crate::model::bearing::turbulence::Turbulence;
use std::f64::consts::TAU;

/// (cos φ, sin φ) of the journal's attitude (x, y) = ε(cos φ, sin φ); (1, 0) at the centre.
#[inline]
fn attitude(x: f64, y: f64) -> (f64, f64) {
    let e = x.hypot(y);
    if e > 0.0 {
        (x / e, y / e)
    } else {
        (1.0, 0.0)
    }
}

/// Largest Level-2 grid (the size of the stack scratch arrays).
pub const MAX_GRID_POINTS: usize = 256;

/// Largest journal eccentricity (units of the rigid clearance C) a Level-2 film is evaluated
/// at: a soft bush lets the journal pass the rigid clearance circle ε = 1.
pub const MAX_DEFORMED_ECCENTRICITY: f64 = 2.0;

/// Gauss–Legendre points per grid cell of the force quadrature (exact for degree 5; the
/// integrand is analytic within a cell but for the zero of Q, where the cell is cut).
pub const CELL_GAUSS: usize = 3;

/// The thinnest film the coupling accepts (units of C): the deformation never closes the
/// film below it, and a point whose film cannot be held open above it is *closed*
/// ([`CouplingStatus::closed`]). Twice the factor table's lower end, so no factor is clamped.
pub const FILM_FLOOR: f64 = 2.0 * super::table::TABLE_MIN_FILM;

/// The least deformation Δ that keeps a rigid film H̃₀ open: −H̃₀/2 (the film may at most
/// halve) where H̃₀ > 2·[`FILM_FLOOR`], else [`FILM_FLOOR`] − H̃₀ (the journal is inside the
/// rigid clearance circle; continuous at the switch).
#[inline(always)]
fn lowest_deformation(h0: f64) -> f64 {
    if h0 > 2.0 * FILM_FLOOR {
        -0.5 * h0
    } else {
        FILM_FLOOR - h0
    }
}

/// The [`CELL_GAUSS`]-point Gauss–Legendre rule on \[0, 1\] (nodes, weights).
fn gauss_unit() -> ([f64; CELL_GAUSS], [f64; CELL_GAUSS]) {
    let a = (0.6f64).sqrt();
    (
        [0.5 * (1.0 - a), 0.5, 0.5 * (1.0 + a)],
        [5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0],
    )
}

/// Newton steps from a warm start before the bracketed solve takes over.
const WARM_NEWTON_STEPS: usize = 4;

/// The outcome of one Winkler point ([`DeformableShortFilm::winkler_point`]).
#[derive(Clone, Copy)]
struct WinklerPoint {
    deformation: f64,
    film: f64,
    contact: f64,
    iterations: usize,
    converged: bool,
    pinned: bool,
    closed: bool,
}

/// The Catmull–Rom cubic through (−1, p₀), (0, p₁), (1, p₂), (2, p₃), on t ∈ \[0, 1\]:
/// C¹ across cells, exact for quadratics.
#[derive(Clone, Copy)]
struct CatmullRom([f64; 4]);

impl CatmullRom {
    #[inline(always)]
    fn new(p0: f64, p1: f64, p2: f64, p3: f64) -> Self {
        CatmullRom([
            p1,
            0.5 * (p2 - p0),
            0.5 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3),
            0.5 * (3.0 * (p1 - p2) + p3 - p0),
        ])
    }

    #[inline(always)]
    fn at(&self, t: f64) -> f64 {
        let c = &self.0;
        c[0] + t * (c[1] + t * (c[2] + t * c[3]))
    }
}

/// The zero in (0, 1) of a continuous `f` with f(0) = `f0` and f(1) = `f1` of opposite signs,
/// by the Illinois variant of regula falsi to 1e-12 in t (at most 40 steps).
#[inline]
fn illinois_zero(f: impl Fn(f64) -> f64, f0: f64, f1: f64) -> f64 {
    let (mut a, mut b, mut fa, mut fb) = (0.0, 1.0, f0, f1);
    let mut side = 0i8;
    for _ in 0..40 {
        let t = (a * fb - b * fa) / (fb - fa);
        if !(t > a && t < b) || b - a < 1e-12 {
            break;
        }
        let ft = f(t);
        if ft == 0.0 {
            return t;
        }
        if (ft > 0.0) == (fa > 0.0) {
            a = t;
            fa = ft;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        } else {
            b = t;
            fb = ft;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        }
    }
    (a * fb - b * fa) / (fb - fa)
}

/// Winkler (constrained-column) compliance t(1+ν)(1−2ν)/((1−ν)E) \[m/Pa\] of a bush of
/// thickness t \[m\], Young's modulus E \[Pa\] and Poisson ratio ν ∈ [0, 0.5) (spec §5.6).
pub fn winkler_compliance(
    thickness_m: f64,
    modulus_pa: f64,
    poisson: f64,
) -> Result<f64, InputError> {
    crate::error::require_positive("bush.thickness_m", thickness_m)?;
    crate::error::require_positive("bush.modulus_pa", modulus_pa)?;
    if !(poisson.is_finite() && (0.0..0.5).contains(&poisson)) {
        return Err(InputError::range("bush.poisson_ratio", poisson, "[0, 0.5)"));
    }
    Ok(thickness_m * (1.0 + poisson) * (1.0 - 2.0 * poisson) / ((1.0 - poisson) * modulus_pa))
}

/// The bush compliance on the Level-2 grid \[m/Pa\].
#[derive(Debug, Clone, PartialEq)]
pub enum BushCompliance {
    /// Local (diagonal) compliance, e.g. [`winkler_compliance`].
    Winkler(f64),
    /// First row of a circulant n × n influence matrix, D_kl = row\[(l − k) mod n\]
    /// (deformation at node k per unit pressure on cell l); its length sets n.
    Circulant(Vec<f64>),
}

/// The p ↔ δ iteration settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingSettings {
    /// Relaxation ω_r ∈ (0, 1] of the Newton-scaled sweep (1: Newton for a Winkler bush).
    pub relaxation: f64,
    /// Most sweeps per force evaluation (≥ 1).
    pub max_sweeps: usize,
    /// Relative tolerance on the deformation residual (> 0).
    pub tolerance: f64,
}

impl Default for CouplingSettings {
    /// ω_r = 1, at most 12 sweeps, tolerance 1e-8 (a Winkler bush converges in 3–6 sweeps).
    fn default() -> Self {
        CouplingSettings {
            relaxation: 1.0,
            max_sweeps: 12,
            tolerance: 1e-8,
        }
    }
}

/// How the p ↔ δ iteration of one evaluation ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingStatus {
    /// Sweeps made.
    pub sweeps: usize,
    /// Final max|r|/max(max|DP|, 1e-12).
    pub residual: f64,
    /// Whether the tolerance was reached.
    pub converged: bool,
    /// Grid points pinned where F(Δ) is numerically a jump across 0 (Winkler coupling only;
    /// module docs, "Iteration").
    pub pinned: usize,
    /// Grid or quadrature points where no open film was found (H̃ ≤ [`FILM_FLOOR`]: the
    /// journal pressed through the film into the bush with no pressure to hold it back, e.g. a
    /// smooth film without asperity contact). Any such point makes the evaluation fail
    /// (`converged` is false).
    pub closed: usize,
}

/// A Level-2 evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeformableForces {
    /// Film force on the journal \[f_x, f_y\], units of F_B.
    pub film: [f64; 2],
    /// Asperity contact force on the journal \[f_x, f_y\], units of F_B.
    pub contact: [f64; 2],
    /// The coupling iteration's outcome.
    pub status: CouplingStatus,
}

/// The Level-2 film: fast Level 1 plus a quasi-static elastic bush (module docs).
#[derive(Debug, Clone)]
pub struct DeformableShortFilm {
    level1: FastAverageShortFilm,
    /// The factors of the grid pressures: the Level-1 table without breakpoints, so each
    /// jump or kink of the fits is bridged C¹ over one table piece (module docs, "Grid
    /// factors").
    grid_factors: FactorTable,
    cos: Vec<f64>,
    sin: Vec<f64>,
    /// Directions of the [`CELL_GAUSS`] quadrature points of every grid cell, relative to
    /// the attitude (n·[`CELL_GAUSS`] entries, cell-major).
    cell_cos: Vec<f64>,
    cell_sin: Vec<f64>,
    /// Gauss–Legendre nodes and weights on \[0, 1\].
    gauss_t: [f64; CELL_GAUSS],
    gauss_w: [f64; CELL_GAUSS],
    /// Dimensionless compliance row d = D·μωL²/(4C³) (length n, or 1 for Winkler).
    row: Vec<f64>,
    settings: CouplingSettings,
    pressure_unit_pa: f64,
}

impl DeformableShortFilm {
    /// Level 2 on `points` grid points (32 ≤ n ≤ [`MAX_GRID_POINTS`]; a circulant row must
    /// have this length) over the fast Level-1 film of `turbulence`, `reynolds` and `mixed`,
    /// for a bearing of radial clearance C \[m\], length L \[m\], viscosity μ \[Pa·s\] and
    /// spin ω \[rad/s\] (which set the pressure unit F_B/(RL) = μ|ω|L²/(4C²)).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        points: usize,
        turbulence: Turbulence,
        reynolds: f64,
        mixed: Option<MixedFilm>,
        compliance: BushCompliance,
        clearance_m: f64,
        length_m: f64,
        viscosity_pa_s: f64,
        spin_rad_s: f64,
        settings: CouplingSettings,
    ) -> Result<Self, InputError> {
        if !(super::MIN_POINTS..=MAX_GRID_POINTS).contains(&points) {
            return Err(InputError::range(
                "model.bush_grid_points",
                points as f64,
                "32 to 256",
            ));
        }
        crate::error::require_positive("parameters.radial_clearance_m", clearance_m)?;
        crate::error::require_positive("parameters.bearing_length_m", length_m)?;
        crate::error::require_positive("parameters.viscosity_pa_s", viscosity_pa_s)?;
        crate::error::require_positive("spin_rad_s", spin_rad_s.abs())?;
        if !(settings.relaxation > 0.0 && settings.relaxation <= 1.0) {
            return Err(InputError::range(
                "bush.relaxation",
                settings.relaxation,
                "(0, 1]",
            ));
        }
        crate::error::require_positive("bush.tolerance", settings.tolerance)?;
        if settings.max_sweeps == 0 {
            return Err(InputError::range("bush.max_sweeps", 0.0, ">= 1"));
        }
        let pressure_unit_pa =
            viscosity_pa_s * spin_rad_s.abs() * length_m * length_m / (4.0 * clearance_m.powi(2));
        let to_dimensionless = pressure_unit_pa / clearance_m;
        let row = match compliance {
            BushCompliance::Winkler(c) => {
                crate::error::require_non_negative("bush.compliance_m_per_pa", c)?;
                vec![c * to_dimensionless]
            }
            BushCompliance::Circulant(r) => {
                if r.len() != points {
                    return Err(InputError::range(
                        "bush.compliance_row",
                        r.len() as f64,
                        "a row as long as the grid (model.bush_grid_points)",
                    ));
                }
                for &v in &r {
                    crate::error::require_finite("bush.compliance_row", v)?;
                }
                if r[0] < 0.0 {
                    return Err(InputError::range(
                        "bush.compliance_row",
                        r[0],
                        "a diagonal entry >= 0",
                    ));
                }
                r.iter().map(|v| v * to_dimensionless).collect()
            }
        };
        let (cos, sin) = (0..points)
            .map(|k| {
                let th = TAU * (k as f64 + 0.5) / points as f64;
                let (s, c) = th.sin_cos();
                (c, s)
            })
            .unzip();
        let (gauss_t, gauss_w) = gauss_unit();
        let mut cell_cos = Vec::with_capacity(points * CELL_GAUSS);
        let mut cell_sin = Vec::with_capacity(points * CELL_GAUSS);
        for k in 0..points {
            for t in gauss_t {
                let th = TAU * (k as f64 + 0.5 + t) / points as f64;
                let (s, c) = th.sin_cos();
                cell_cos.push(c);
                cell_sin.push(s);
            }
        }
        Ok(DeformableShortFilm {
            level1: FastAverageShortFilm::new(turbulence, reynolds, mixed)?,
            cell_cos,
            cell_sin,
            gauss_t,
            gauss_w,
            grid_factors: FactorTable::new(
                |h| exact_factors(h, &turbulence, reynolds, mixed.as_ref()),
                &[],
            ),
            cos,
            sin,
            row,
            settings,
            pressure_unit_pa,
        })
    }

    /// The pressure unit F_B/(RL) = μ|ω|L²/(4C²) \[Pa\] of the profiles.
    pub fn pressure_unit_pa(&self) -> f64 {
        self.pressure_unit_pa
    }

    /// Grid points n.
    pub fn points(&self) -> usize {
        self.cos.len()
    }

    /// The rigid-bush Level-1 film underneath.
    pub fn level1(&self) -> &FastAverageShortFilm {
        &self.level1
    }

    /// The direction (cos Θ_k, sin Θ_k) of grid node k, Θ_k = φ + 2π(k + ½)/n: the grid
    /// turns with the journal's attitude φ (`rot` = (cos φ, sin φ)), so the nodes keep their
    /// place relative to the film minimum, and the grid sums are smooth functions of the
    /// state (a fixed grid aliases the sharp rigid pressure peak of a high eccentricity as it
    /// passes the nodes).
    #[inline(always)]
    fn node(&self, k: usize, rot: (f64, f64)) -> (f64, f64) {
        let (c, s) = (self.cos[k], self.sin[k]);
        (rot.0 * c - rot.1 * s, rot.1 * c + rot.0 * s)
    }

    /// The grid angle Θ_k \[rad\] of node k of [`Self::profile`] at journal position (x, y).
    pub fn node_angle(&self, k: usize, x: f64, y: f64) -> f64 {
        let (c, s) = self.node(k, attitude(x, y));
        s.atan2(c)
    }

    /// The grid factors and their derivatives at film H̃. The table ends at
    /// `TABLE_MAX_FILM` (2: the thickest rigid film); a deformed film may be thicker (the
    /// bracket of a Winkler point probes far), and there the factors are held at their value at
    /// the end, with zero slope \[REC\], never the table's cubic extrapolated (which a run at
    /// s = 2.3 found: P ~ 10⁷² at H̃ ~ 10²⁴).
    #[inline(always)]
    fn factors_with_derivative(&self, h: f64) -> ([f64; FACTORS], [f64; FACTORS]) {
        if h > TABLE_MAX_FILM {
            (self.grid_factors.eval(TABLE_MAX_FILM), [0.0; FACTORS])
        } else {
            self.grid_factors.eval_with_derivative(h)
        }
    }

    /// P = 4Π + κ_c F_{5/2} (film part, contact part) and dP/dH̃ at grid point k, film H̃.
    #[inline(always)]
    fn pressure(&self, h: f64, g: f64, w: f64) -> (f64, f64, f64) {
        let (pf, pc, dpf, dpc) = self.pressure_split(h, g, w);
        (pf, pc, dpf + dpc)
    }

    /// P (film part, contact part) and the derivatives of both parts d/dH̃.
    #[inline(always)]
    fn pressure_split(&self, h: f64, g: f64, w: f64) -> (f64, f64, f64, f64) {
        let (f, d) = self.factors_with_derivative(h);
        let q = f[0] * g + f[1] * w;
        let ih3 = 1.0 / (h * h * h);
        let (film, dfilm) = if q > 0.0 {
            let dq = d[0] * g + d[1] * w;
            (
                4.0 * q * f[2] * ih3,
                4.0 * ih3 * (dq * f[2] + q * (d[2] - 3.0 * f[2] / h)),
            )
        } else {
            (0.0, 0.0)
        };
        (film, f[3], dfilm, d[3])
    }

    /// Solves the coupling at the state and writes the deformation Δ_k = δ_k/C and the z-mean
    /// pressure P_k (film + contact, units of F_B/(RL); × [`Self::pressure_unit_pa`] for Pa)
    /// into the first n entries of `deformation` and `pressure` (each at least n long).
    pub fn profile(
        &self,
        x: f64,
        y: f64,
        xd: f64,
        yd: f64,
        deformation: &mut [f64],
        pressure: &mut [f64],
    ) -> CouplingStatus {
        let n = self.points();
        let mut film = [0.0; MAX_GRID_POINTS];
        let mut contact = [0.0; MAX_GRID_POINTS];
        let status = self.solve(x, y, xd, yd, &mut deformation[..n], &mut film, &mut contact);
        for k in 0..n {
            pressure[k] = film[k] + contact[k];
        }
        status
    }

    /// The coupling; leaves Δ in `delta` and P (film, contact) at that Δ in `film`,
    /// `contact`.
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &self,
        x: f64,
        y: f64,
        xd: f64,
        yd: f64,
        delta: &mut [f64],
        film: &mut [f64; MAX_GRID_POINTS],
        contact: &mut [f64; MAX_GRID_POINTS],
    ) -> CouplingStatus {
        if self.row.len() == 1 {
            return self.solve_winkler(x, y, xd, yd, delta, film, contact);
        }
        let n = self.points();
        let rot = attitude(x, y);
        let (bx, by) = (x - 2.0 * yd, y + 2.0 * xd);
        let mut h0 = [0.0; MAX_GRID_POINTS];
        let mut g = [0.0; MAX_GRID_POINTS];
        let mut w = [0.0; MAX_GRID_POINTS];
        for k in 0..n {
            let (c, s) = self.node(k, rot);
            h0[k] = 1.0 - x * c - y * s;
            g[k] = 0.5 * (by * c - bx * s);
            w[k] = 0.5 * (y * c - x * s);
            delta[k] = lowest_deformation(h0[k]).max(0.0);
        }
        let mut slope = [0.0; MAX_GRID_POINTS];
        let mut total = [0.0; MAX_GRID_POINTS];
        let d0 = self.row[0];
        let mut status = CouplingStatus {
            sweeps: 0,
            residual: f64::INFINITY,
            converged: false,
            pinned: 0,
            closed: 0,
        };
        loop {
            for k in 0..n {
                let (pf, pc, dp) = self.pressure(h0[k] + delta[k], g[k], w[k]);
                film[k] = pf;
                contact[k] = pc;
                total[k] = pf + pc;
                slope[k] = dp;
            }
            if status.sweeps == self.settings.max_sweeps {
                break;
            }
            // r = D P − Δ (D P written into `slope`'s partner below).
            let (mut rmax, mut tmax) = (0.0f64, 0.0f64);
            let mut target = [0.0; MAX_GRID_POINTS];
            // (A Winkler row, length 1, is solved by `solve_winkler`.)
            for (k, t) in target.iter_mut().enumerate().take(n) {
                // D_kl = row[(l − k) mod n].
                let (tail, head) = self.row.split_at(n - k);
                let mut acc = 0.0;
                for (r, p) in head.iter().zip(&total[..k]) {
                    acc += r * p;
                }
                for (r, p) in tail.iter().zip(&total[k..n]) {
                    acc += r * p;
                }
                *t = acc;
            }
            for k in 0..n {
                rmax = rmax.max((target[k] - delta[k]).abs());
                tmax = tmax.max(target[k].abs());
            }
            status.residual = rmax / tmax.max(1e-12);
            if status.residual <= self.settings.tolerance {
                status.converged = true;
                break;
            }
            for k in 0..n {
                let r = target[k] - delta[k];
                // Newton on the local Winkler part where the pressure falls with the film
                // (dP/dH̃ < 0, the physical branch: jac > 1); a plain relaxed fixed-point step
                // where it does not (a rising contact factor can make 1 − d₀ dP/dH̃ ≤ 0, and a
                // Newton step there would throw the film open without bound).
                let jac = (1.0 - d0 * slope[k]).max(1.0);
                // Keep the film open whatever the signs of the row (module docs, "Closed film").
                delta[k] =
                    (delta[k] + self.settings.relaxation * r / jac).max(lowest_deformation(h0[k]));
            }
            status.sweeps += 1;
        }
        status
    }

    /// The Winkler coupling: n independent scalar equations F(Δ) = Δ − d₀P(H̃₀ + Δ) = 0
    /// (module docs), each solved by Newton's method safeguarded by a bracket: F(0) =
    /// −d₀P(H̃₀) ≤ 0, and the upper end b = d₀P(H̃₀), doubled until F(b) > 0 (P ~ H̃⁻³ falls
    /// for large films), so a root is always enclosed, whatever the sign of ∂P/∂H̃ (a rising
    /// contact factor can make F′ < 0, where an unbracketed Newton or fixed-point step would
    /// run away). Iterations per point ≤ `max_sweeps`; `sweeps` reports the largest count.
    /// Stops a point when |F| ≤ 0.1·tol·d₀P (its own target; a small Newton correction is no
    /// test where P is steep), or pins it when the bracket has closed to 10⁻³·tol·b without
    /// F → 0 (Δ is then known to that width; P is taken as the consistent Δ/d₀, so Δ = d₀P
    /// holds exactly). `relaxation` is not used here.
    #[allow(clippy::too_many_arguments)]
    fn solve_winkler(
        &self,
        x: f64,
        y: f64,
        xd: f64,
        yd: f64,
        delta: &mut [f64],
        film: &mut [f64; MAX_GRID_POINTS],
        contact: &mut [f64; MAX_GRID_POINTS],
    ) -> CouplingStatus {
        let n = self.points();
        let rot = attitude(x, y);
        let (bx, by) = (x - 2.0 * yd, y + 2.0 * xd);
        let d0 = self.row[0];
        let mut status = CouplingStatus {
            sweeps: 0,
            residual: 0.0,
            converged: true,
            pinned: 0,
            closed: 0,
        };
        let (mut rmax, mut tmax) = (0.0f64, 0.0f64);
        // Each node starts from its neighbour's solution (Δ is smooth along the film but at
        // the ends of the pressure arc, where the warm start fails and the bracket takes over).
        let mut guess = None;
        for k in 0..n {
            let (c, s) = self.node(k, rot);
            let h0 = 1.0 - x * c - y * s;
            let g = 0.5 * (by * c - bx * s);
            let w = 0.5 * (y * c - x * s);
            let pt = self.winkler_point(h0, g, w, guess);
            guess = (pt.converged && !pt.pinned && pt.deformation > 0.0).then_some(pt.deformation);
            delta[k] = pt.deformation;
            film[k] = pt.film;
            contact[k] = pt.contact;
            let target = d0 * (pt.film + pt.contact);
            rmax = rmax.max((target - pt.deformation).abs());
            tmax = tmax.max(target.abs());
            status.sweeps = status.sweeps.max(pt.iterations);
            status.converged &= pt.converged;
            status.pinned += usize::from(pt.pinned);
            status.closed += usize::from(pt.closed);
        }
        status.residual = rmax / tmax.max(1e-12);
        status.converged &= status.residual <= self.settings.tolerance;
        status
    }

    /// One Winkler point: F(Δ) = Δ − d₀P(H̃₀ + Δ) = 0 (see [`Self::solve_winkler`]). With a
    /// `guess` Δ₀ (a neighbour's solution, or the interpolated grid deformation at a
    /// quadrature point), Newton steps s = −F(Δ₀)/F′(Δ₀) are taken (at most
    /// `WARM_NEWTON_STEPS`), and the first whose quadratic error (≈ 1.5 s²/H̃ for P ~ H̃⁻³) is
    /// below the point's tolerance, s² ≤ 0.05·tol·Δ₀·H̃ \[REC\], is kept with P linearised to
    /// Δ₀ + s. Otherwise, and without a guess, the bracketed solve from the film-opening end.
    #[inline]
    fn winkler_point(&self, h0: f64, g: f64, w: f64, guess: Option<f64>) -> WinklerPoint {
        let d0 = self.row[0];
        let cap = self.settings.max_sweeps;
        let ftol = 0.1 * self.settings.tolerance;
        // The smallest deformation that leaves the film open (0 unless the rigid film is
        // closed: module docs, "Closed film").
        let a0 = lowest_deformation(h0).max(0.0);
        if let Some(z0) = guess {
            if d0 > 0.0 {
                let mut z0 = z0.max(a0);
                for it in 1..=WARM_NEWTON_STEPS {
                    let (pf, pc, dpf, dpc) = self.pressure_split(h0 + z0, g, w);
                    let df = 1.0 - d0 * (dpf + dpc);
                    if df.is_nan() || df < 1.0 || z0 <= 0.0 {
                        break;
                    }
                    let step = -(z0 - d0 * (pf + pc)) / df;
                    let h = h0 + z0;
                    if step * step <= 0.5 * ftol * z0 * h && h + step > FILM_FLOOR {
                        return WinklerPoint {
                            deformation: z0 + step,
                            film: pf + dpf * step,
                            contact: pc + dpc * step,
                            iterations: it,
                            converged: true,
                            pinned: false,
                            closed: false,
                        };
                    }
                    z0 = (z0 + step).max(a0);
                }
            }
        }
        let (pf0, pc0, dp0) = self.pressure(h0 + a0, g, w);
        let p0 = pf0 + pc0;
        let mut out = WinklerPoint {
            deformation: 0.0,
            film: pf0,
            contact: pc0,
            iterations: 0,
            converged: true,
            pinned: false,
            closed: false,
        };
        if a0 > 0.0 && (d0 == 0.0 || a0 >= d0 * p0) {
            // No pressure holds the journal out of the bush: the film is closed.
            out.deformation = a0;
            out.converged = false;
            out.closed = true;
            return out;
        }
        if d0 == 0.0 || p0 <= 0.0 {
            return out;
        }
        // Bracket [a, b] with F(a) ≤ 0 < F(b).
        let mut iterations = 0;
        let (mut a, mut b) = (a0, a0 + d0 * p0);
        // Tighten it with the root of the power law P ≈ P₀(H₁/H)³ (H₁ = H̃₀ + a₀), the film's
        // leading behaviour: H⁴ − H̃₀H³ = d₀P₀H₁³, two Newton steps in H from the larger of
        // H₁ and the quartic root. Newton from a₀ alone needs ~log(H/H₁)/log(4/3) steps on a
        // thin film (22 from H₁ = 10⁻³).
        let h1 = h0 + a0;
        let c = d0 * p0 * h1 * h1 * h1;
        let mut hp = h1.max(c.powf(0.25));
        for _ in 0..2 {
            let r = hp * hp * hp * (hp - h0) - c;
            let dr = hp * hp * (4.0 * hp - 3.0 * h0);
            if dr > 0.0 {
                hp = (hp - r / dr).max(h1);
            }
        }
        let zp = hp - h0;
        let mut at_zp = None;
        if zp > a && zp < b {
            let q = self.pressure(h0 + zp, g, w);
            iterations += 1;
            if zp - d0 * (q.0 + q.1) <= 0.0 {
                a = zp;
                at_zp = Some(q);
            } else {
                b = zp;
            }
        }
        let mut last = self.pressure(h0 + b, g, w);
        let mut fb = b - d0 * (last.0 + last.1);
        while fb <= 0.0 && iterations < cap {
            a = b;
            b *= 2.0;
            last = self.pressure(h0 + b, g, w);
            fb = b - d0 * (last.0 + last.1);
            iterations += 1;
        }
        let width_tol = 1e-3 * self.settings.tolerance * b;
        let bracketed = fb > 0.0;
        let mut done = false;
        let mut on_jump = false;
        let mut z = a0;
        // Newton from the F ≤ 0 end (P ~ H̃⁻³ is convex, so F is concave and increasing on
        // the physical branch, and Newton from below approaches the root monotonically).
        let (mut f, mut df) = if a == a0 {
            (a0 - d0 * p0, 1.0 - d0 * dp0)
        } else if let (Some(q), true) = (at_zp, a == zp) {
            z = a;
            last = q;
            (z - d0 * (q.0 + q.1), 1.0 - d0 * q.2)
        } else {
            z = a;
            last = self.pressure(h0 + z, g, w);
            iterations += 1;
            (z - d0 * (last.0 + last.1), 1.0 - d0 * last.2)
        };
        // rtsafe's safeguard: bisect when Newton leaves the bracket or does not halve the
        // step before last (a creeping Newton sequence on a kinked F, found in a run).
        let (mut step_old, mut step) = (b - a, b - a);
        while bracketed && !done && iterations < cap {
            let mut zn = z - f / df;
            if zn <= a
                || zn >= b
                || zn.is_nan()
                || !df.is_finite()
                || df <= 0.0
                || 2.0 * (zn - z).abs() > step_old
            {
                zn = 0.5 * (a + b);
            }
            step_old = step;
            step = (zn - z).abs();
            z = zn;
            last = self.pressure(h0 + z, g, w);
            f = z - d0 * (last.0 + last.1);
            df = 1.0 - d0 * last.2;
            if f > 0.0 {
                b = z;
            } else {
                a = z;
            }
            iterations += 1;
            // |F| small against this point's own target d₀P (a Newton correction alone can
            // be tiny where P is steep while F is not).
            done = f.abs() <= ftol * (d0 * (last.0 + last.1)).max(1e-12);
            if !done && b - a < width_tol {
                // The bracket closed without F → 0: F is numerically a jump here.
                done = true;
                on_jump = true;
            }
        }
        out.deformation = z;
        out.iterations = iterations;
        out.converged = done;
        out.pinned = on_jump;
        if on_jump {
            // The consistent pressure Δ/d₀ (between the values at the bracket's ends).
            out.film = z / d0 - last.1;
        } else {
            out.film = last.0;
        }
        out.contact = last.1;
        out
    }

    /// Film and contact forces on the journal (units of F_B, unit positive spin, state in
    /// units of C) with the coupling status: the coupling on the grid, then the quadrature of
    /// the deformed film (module docs, "Force").
    pub fn evaluate(&self, x: f64, y: f64, xd: f64, yd: f64) -> DeformableForces {
        let n = self.points();
        let mut delta = [0.0; MAX_GRID_POINTS];
        let mut film = [0.0; MAX_GRID_POINTS];
        let mut contact = [0.0; MAX_GRID_POINTS];
        let mut status = self.solve(x, y, xd, yd, &mut delta[..n], &mut film, &mut contact);
        let (film, contact, closed, failed) = self.integrate(x, y, xd, yd, &delta[..n]);
        if closed > 0 || failed > 0 {
            status.closed += closed;
            status.converged = false;
        }
        DeformableForces {
            film,
            contact,
            status,
        }
    }

    /// −∫ P (cos Θ, sin Θ) dΘ of the deformed film H̃₀(Θ) + Δ(Θ), Δ the Catmull–Rom
    /// interpolant of the grid deformation: [`CELL_GAUSS`] Gauss–Legendre points per grid cell,
    /// and in a cell where Q changes sign the film part only over the cell's pressure side,
    /// cut at the zero of Q (module docs, "Force"). A Winkler bush is solved exactly at every
    /// quadrature point, from the interpolant. Returns (film, contact, closed points, points
    /// whose Winkler solve failed).
    fn integrate(
        &self,
        x: f64,
        y: f64,
        xd: f64,
        yd: f64,
        delta: &[f64],
    ) -> ([f64; 2], [f64; 2], usize, usize) {
        let winkler = self.row.len() == 1;
        let d0 = self.row[0];
        let n = self.points();
        let rot = attitude(x, y);
        let (bx, by) = (x - 2.0 * yd, y + 2.0 * xd);
        let cell = TAU / n as f64;
        // Q at the nodes, from the grid's own films.
        let mut q = [0.0; MAX_GRID_POINTS];
        for k in 0..n {
            let (c, s) = self.node(k, rot);
            let h = (1.0 - x * c - y * s + delta[k]).max(FILM_FLOOR);
            let f = self.grid_factors.eval_film(h.min(TABLE_MAX_FILM));
            q[k] = f[0] * 0.5 * (by * c - bx * s) + f[1] * 0.5 * (y * c - x * s);
        }
        let (mut fx, mut fy, mut cx, mut cy) = (0.0, 0.0, 0.0, 0.0);
        let mut closed = 0;
        let mut failed = 0;
        // The integrand at direction (c, s) with the interpolated deformation d: (film P,
        // contact P); a Winkler bush is solved at the point, from d.
        let at = |c: f64, s: f64, d: f64, closed: &mut usize, failed: &mut usize| -> (f64, f64) {
            if winkler {
                let g = 0.5 * (by * c - bx * s);
                let w = 0.5 * (y * c - x * s);
                let pt = self.winkler_point(1.0 - x * c - y * s, g, w, Some(d));
                *closed += usize::from(pt.closed);
                *failed += usize::from(!pt.converged && !pt.closed);
                return (pt.film, pt.contact);
            }
            let h = 1.0 - x * c - y * s + d;
            if h.is_nan() || h <= FILM_FLOOR {
                *closed += 1;
            }
            let h = h.max(FILM_FLOOR);
            let f = self.grid_factors.eval(h.min(TABLE_MAX_FILM));
            let qq = f[0] * 0.5 * (by * c - bx * s) + f[1] * 0.5 * (y * c - x * s);
            let pf = if qq > 0.0 {
                4.0 * qq * f[2] / (h * h * h)
            } else {
                0.0
            };
            (pf, f[3])
        };
        for k in 0..n {
            let k1 = if k + 1 == n { 0 } else { k + 1 };
            let km = if k == 0 { n - 1 } else { k - 1 };
            let k2 = if k1 + 1 == n { 0 } else { k1 + 1 };
            let cr = CatmullRom::new(delta[km], delta[k], delta[k1], delta[k2]);
            let whole = q[k] > 0.0 && q[k1] > 0.0;
            let base = k * CELL_GAUSS;
            for j in 0..CELL_GAUSS {
                let (c0, s0) = (self.cell_cos[base + j], self.cell_sin[base + j]);
                let (c, s) = (rot.0 * c0 - rot.1 * s0, rot.1 * c0 + rot.0 * s0);
                let (pf, pc) = at(c, s, cr.at(self.gauss_t[j]), &mut closed, &mut failed);
                let wj = self.gauss_w[j];
                cx += wj * pc * c;
                cy += wj * pc * s;
                if whole {
                    fx += wj * pf * c;
                    fy += wj * pf * s;
                }
            }
            if (q[k] > 0.0) != (q[k1] > 0.0) {
                // The film part over the pressure side of the zero of Q in this cell.
                let (ck, sk) = self.node(k, rot);
                let dir = |t: f64| {
                    let (st, ct) = (t * cell).sin_cos();
                    (ck * ct - sk * st, sk * ct + ck * st)
                };
                let q_at = |t: f64| {
                    let (c, s) = dir(t);
                    let h0 = 1.0 - x * c - y * s;
                    // Where Q = 0 the film carries no pressure: a Winkler bush is deformed
                    // there by the contact pressure alone.
                    let d = if winkler {
                        self.contact_deformation(h0, d0)
                    } else {
                        cr.at(t)
                    };
                    let h = (h0 + d).max(FILM_FLOOR);
                    let f = self.grid_factors.eval_film(h.min(TABLE_MAX_FILM));
                    f[0] * 0.5 * (by * c - bx * s) + f[1] * 0.5 * (y * c - x * s)
                };
                let t0 = illinois_zero(q_at, q[k], q[k1]);
                let (lo, hi) = if q[k] > 0.0 { (0.0, t0) } else { (t0, 1.0) };
                for j in 0..CELL_GAUSS {
                    let t = lo + (hi - lo) * self.gauss_t[j];
                    let (c, s) = dir(t);
                    let (pf, _) = at(c, s, cr.at(t), &mut closed, &mut failed);
                    let wj = self.gauss_w[j] * (hi - lo);
                    fx += wj * pf * c;
                    fy += wj * pf * s;
                }
            }
        }
        (
            [-fx * cell, -fy * cell],
            [-cx * cell, -cy * cell],
            closed,
            failed,
        )
    }

    /// The Winkler deformation Δ = d₀ κ_c F_{5/2}(H̃₀ + Δ) under the contact pressure alone
    /// (where Q = 0): Newton from the film-opening end, on an increasing concave function, so
    /// the iterates rise monotonically (at most 30 steps, to 1e-12 relative).
    #[inline]
    fn contact_deformation(&self, h0: f64, d0: f64) -> f64 {
        let mut z = lowest_deformation(h0).max(0.0);
        if d0 == 0.0 {
            return z;
        }
        for _ in 0..30 {
            let (f, d) = self.factors_with_derivative(h0 + z);
            let r = z - d0 * f[3];
            let dr = 1.0 - d0 * d[3];
            if dr.is_nan() || dr <= 0.0 || r >= 0.0 {
                break;
            }
            let step = -r / dr;
            z += step;
            if step <= 1e-12 * z.abs().max(1e-12) {
                break;
            }
        }
        z
    }

    /// The total force (film + contact), units of F_B.
    pub fn force_unit_spin(&self, x: f64, y: f64, xd: f64, yd: f64) -> [f64; 2] {
        let r = self.evaluate(x, y, xd, yd);
        [r.film[0] + r.contact[0], r.film[1] + r.contact[1]]
    }
}

#[cfg(test)]
mod tests {
    use super::super::super::mixed::{AsperityContact, ContactFactor, Roughness};
    use super::super::super::turbulence::TurbulenceModel;
    use super::super::fast::exact_factors;
    use super::*;

    const C: f64 = 1e-4;
    const L: f64 = 0.05;
    const MU: f64 = 1e-3;
    const OMEGA: f64 = 100.0;

    fn rough() -> MixedFilm {
        let r = Roughness::new(0.0, 0.03 * C, 1.0, 1.0).unwrap();
        let a = AsperityContact::new(0.055, 0.001, 15e6).unwrap();
        MixedFilm::new(r, C, L, MU, OMEGA, ContactFactor::WuZheng, Some(a)).unwrap()
    }

    fn film(compliance: BushCompliance, settings: CouplingSettings) -> DeformableShortFilm {
        let t = Turbulence::new(TurbulenceModel::NgPan);
        DeformableShortFilm::new(
            144,
            t,
            2000.0,
            Some(rough()),
            compliance,
            C,
            L,
            MU,
            OMEGA,
            settings,
        )
        .unwrap()
    }

    /// Oracle: with zero compliance (Winkler 0 and an all-zero circulant row) the deformation
    /// is identically 0 and the Level-2 quadrature integrates the rigid Level-1 film: it
    /// agrees with the fast Level-1 force within [`ZERO_COMPLIANCE_TOL`] relative (the grid
    /// rule's factors bridge the fits' jumps over one table piece; module docs, "Grid
    /// factors"), converged in 0 sweeps, at ε up to 0.92.
    #[test]
    fn zero_compliance_is_level_one() {
        let states = [
            [0.6, -0.3, 0.05, 0.1],
            [-0.85, 0.1, 0.0, 0.0],
            [0.2, 0.9, -0.1, 0.02],
            [0.1, 0.05, 0.01, -0.01],
        ];
        for c in [
            BushCompliance::Winkler(0.0),
            BushCompliance::Circulant(vec![0.0; 144]),
        ] {
            let f = film(c, CouplingSettings::default());
            for [x, y, xd, yd] in states {
                let r = f.evaluate(x, y, xd, yd);
                let (lf, lc) = f.level1().forces_unit_spin(x, y, xd, yd);
                let total = [lf[0] + lc[0], lf[1] + lc[1]];
                let mine = [r.film[0] + r.contact[0], r.film[1] + r.contact[1]];
                let err = (mine[0] - total[0]).hypot(mine[1] - total[1]) / total[0].hypot(total[1]);
                eprintln!("({x}, {y}): relative difference {err:.2e}");
                assert!(
                    err < ZERO_COMPLIANCE_TOL,
                    "({x}, {y}): {mine:?} vs {total:?}"
                );
                assert!(r.status.converged && r.status.sweeps == 0, "{:?}", r.status);
            }
        }
    }

    /// Tolerance of [`zero_compliance_is_level_one`].
    const ZERO_COMPLIANCE_TOL: f64 = 1e-3;

    /// Oracle: the force is the integral of the pointwise Winkler pressure. The scalar equation
    /// Δ = d₀ P(H̃₀ + Δ) is solved at 2¹⁴ equally spaced angles with the exact factor functions
    /// (Newton with a central-difference slope, to 1e-13) and summed by the midpoint rule
    /// (error ~1e-7 for this smooth deformed film: the rule is spectrally accurate but for the
    /// kinks at the ends of the pressure arc, O(n⁻²)); the Level-2 force agrees within
    /// [`QUADRATURE_TOL`] relative (the table's interpolation error and the 144-cell rule),
    /// at ε = 0.8, 0.95 and a moving state.
    #[test]
    fn winkler_force_is_the_integral_of_the_pointwise_pressure() {
        let compliance = 1.0e-10;
        let f = film(
            BushCompliance::Winkler(compliance),
            CouplingSettings::default(),
        );
        let d0 = compliance * MU * OMEGA * L * L / (4.0 * C.powi(3));
        let t = Turbulence::new(TurbulenceModel::NgPan);
        let m = rough();
        let p_exact = |h: f64, g: f64, w: f64| {
            let [a, b, c, k] = exact_factors(h, &t, 2000.0, Some(&m));
            (4.0 * (a * g + b * w).max(0.0) * c / (h * h * h), k)
        };
        for [x, y, xd, yd] in [
            [0.8, 0.0, 0.0, 0.0],
            [0.0, -0.95, 0.0, 0.0],
            [0.5, -0.6, 0.05, -0.08],
        ] {
            let (bx, by) = (x - 2.0 * yd, y + 2.0 * xd);
            let n = 1 << 14;
            let mut sum = [0.0f64; 2];
            for i in 0..n {
                let th = TAU * (i as f64 + 0.5) / n as f64;
                let (s, c) = th.sin_cos();
                let (h0, g, w) = (
                    1.0 - x * c - y * s,
                    0.5 * (by * c - bx * s),
                    0.5 * (y * c - x * s),
                );
                let total = |z: f64| {
                    let (a, b) = p_exact(h0 + z, g, w);
                    a + b
                };
                let mut z = 0.0;
                for _ in 0..200 {
                    let r = z - d0 * total(z);
                    let e = 1e-7;
                    let dr = 1.0 - d0 * (total(z + e) - total(z - e)) / (2.0 * e);
                    let step = r / dr;
                    z -= step;
                    if step.abs() < 1e-13 {
                        break;
                    }
                }
                let p = total(z);
                sum[0] -= p * c;
                sum[1] -= p * s;
            }
            let reference = [sum[0] * TAU / n as f64, sum[1] * TAU / n as f64];
            let r = f.evaluate(x, y, xd, yd);
            assert!(r.status.converged, "{:?}", r.status);
            let mine = [r.film[0] + r.contact[0], r.film[1] + r.contact[1]];
            let err = (mine[0] - reference[0]).hypot(mine[1] - reference[1])
                / reference[0].hypot(reference[1]);
            eprintln!("({x}, {y}): {mine:?} vs {reference:?}, relative {err:.2e}");
            assert!(
                err < QUADRATURE_TOL,
                "({x}, {y}): {mine:?} vs {reference:?}"
            );
        }
    }

    /// Tolerance of [`winkler_force_is_the_integral_of_the_pointwise_pressure`].
    const QUADRATURE_TOL: f64 = 1e-3;

    /// A soft bush lets the journal reach the rigid clearance circle: at ε = 0.9995 the film
    /// is open (the deformation holds it), the evaluation converges and the force is finite
    /// and continuous with ε = 0.999 (Lipschitz bound: the change is below 10 F_B per 0.001,
    /// while the rigid Level-1 force there is ~10⁵ F_B); far inside the bush
    /// (ε = 1.5, a smooth film without asperity contact to hold it) the film is *closed*,
    /// a status and no number.
    #[test]
    fn a_soft_bush_holds_the_film_open_at_the_clearance_circle() {
        let f = film(BushCompliance::Winkler(2e-10), CouplingSettings::default());
        let a = f.evaluate(0.999, 0.0, 0.0, 0.0);
        let b = f.evaluate(0.9995, 0.0, 0.0, 0.0);
        assert!(
            a.status.converged && b.status.converged,
            "{:?} {:?}",
            a.status,
            b.status
        );
        let fa = [a.film[0] + a.contact[0], a.film[1] + a.contact[1]];
        let fb = [b.film[0] + b.contact[0], b.film[1] + b.contact[1]];
        assert!(fa.iter().chain(&fb).all(|v| v.is_finite()));
        assert!(
            (fa[0] - fb[0]).hypot(fa[1] - fb[1]) < 10.0 * 0.5,
            "{fa:?} {fb:?}"
        );
        let t = Turbulence::new(TurbulenceModel::Laminar);
        let smooth = DeformableShortFilm::new(
            144,
            t,
            0.0,
            None,
            BushCompliance::Winkler(2e-10),
            C,
            L,
            MU,
            OMEGA,
            CouplingSettings::default(),
        )
        .unwrap();
        let r = smooth.evaluate(1.5, 0.0, 0.0, 0.0);
        assert!(r.status.closed > 0 && !r.status.converged, "{:?}", r.status);
    }

    /// Oracle: in the Winkler case each grid point is an independent scalar equation
    /// Δ = d₀ P(H̃₀ + Δ) with P = 4[Q]⁺T/(φ_z H³) + κ_c F_{5/2} from the exact factor functions
    /// (not the table), solved here by Newton with a central-difference slope to 1e-14.
    /// The Level-2 deformation agrees within 1e-6 of max Δ (the table's interpolation error,
    /// ~1e-8 relative, amplified by the coupling's condition), at ε = 0.8 static and at a
    /// moving state, converged in at most 8 sweeps.
    #[test]
    fn winkler_deformation_matches_the_pointwise_scalar_fixed_point() {
        let compliance = 1.0e-10; // m/Pa, softer than half the nitrile bush of spec §5.6
        let f = film(
            BushCompliance::Winkler(compliance),
            CouplingSettings::default(),
        );
        let d0 = compliance * MU * OMEGA * L * L / (4.0 * C.powi(3));
        let t = Turbulence::new(TurbulenceModel::NgPan);
        let m = rough();
        let p_exact = |h: f64, g: f64, w: f64| {
            let [a, b, c, k] = exact_factors(h, &t, 2000.0, Some(&m));
            4.0 * (a * g + b * w).max(0.0) * c / (h * h * h) + k
        };
        for [x, y, xd, yd] in [[0.8, 0.0, 0.0, 0.0], [0.5, -0.6, 0.05, -0.08]] {
            let mut delta = [0.0; 144];
            let mut pres = [0.0; 144];
            let st = f.profile(x, y, xd, yd, &mut delta, &mut pres);
            assert!(st.converged && st.sweeps <= 8, "{st:?}");
            let (bx, by) = (x - 2.0 * yd, y + 2.0 * xd);
            let dmax = delta.iter().fold(0.0f64, |a, &b| a.max(b.abs()));
            assert!(dmax > 0.05, "the test needs a visible deformation: {dmax}");
            for k in 0..144 {
                let th = y.atan2(x) + TAU * (k as f64 + 0.5) / 144.0;
                assert!((f.node_angle(k, x, y) - th).sin().abs() < 1e-12);
                let (s, c) = th.sin_cos();
                let (h0, g, w) = (
                    1.0 - x * c - y * s,
                    0.5 * (by * c - bx * s),
                    0.5 * (y * c - x * s),
                );
                let mut z = 0.0;
                for _ in 0..100 {
                    let r = z - d0 * p_exact(h0 + z, g, w);
                    let e = 1e-7;
                    let dr = 1.0
                        - d0 * (p_exact(h0 + z + e, g, w) - p_exact(h0 + z - e, g, w)) / (2.0 * e);
                    let step = r / dr;
                    z -= step;
                    if step.abs() < 1e-14 {
                        break;
                    }
                }
                assert!(
                    (delta[k] - z).abs() < 1e-6 * dmax,
                    "k = {k}: {} vs oracle {z}",
                    delta[k]
                );
            }
        }
    }

    /// Oracle: monotonicity of the physics. At fixed position (ε = 0.8, at rest) a softer
    /// Winkler bush (compliance 0, 2e-11, 1e-10 m/Pa) opens the film where the pressure is
    /// high, so the peak pressure and the load both fall strictly; a dense circulant row whose
    /// diagonal is the Winkler value and whose neighbours share half of it behaves the same
    /// way (its load lies below the rigid bush's).
    #[test]
    fn a_softer_bush_lowers_the_peak_pressure_and_the_force() {
        let (x, y) = (0.8, 0.0);
        let mut last = (f64::INFINITY, f64::INFINITY);
        for c in [0.0, 2e-11, 1e-10] {
            let f = film(BushCompliance::Winkler(c), CouplingSettings::default());
            let mut d = [0.0; 144];
            let mut p = [0.0; 144];
            let st = f.profile(x, y, 0.0, 0.0, &mut d, &mut p);
            assert!(st.converged);
            let peak = p.iter().fold(0.0f64, |a, &b| a.max(b));
            let v = f.force_unit_spin(x, y, 0.0, 0.0);
            let load = v[0].hypot(v[1]);
            eprintln!("compliance {c:e}: peak {peak:.4} F_B/(RL), load {load:.4} F_B");
            assert!(
                peak < last.0 && load < last.1,
                "{c}: {peak} {load} vs {last:?}"
            );
            last = (peak, load);
        }
        let mut row = vec![0.0; 144];
        row[0] = 5e-11;
        row[1] = 1.25e-11;
        row[143] = 1.25e-11;
        let dense = film(BushCompliance::Circulant(row), CouplingSettings::default());
        let r = dense.evaluate(x, y, 0.0, 0.0);
        assert!(r.status.converged, "{:?}", r.status);
        let rigid = dense.level1().force_unit_spin(x, y, 0.0, 0.0);
        let (a, b) = (r.film[0] + r.contact[0], r.film[1] + r.contact[1]);
        assert!(a.hypot(b) < rigid[0].hypot(rigid[1]));
    }

    /// Oracle: Lipschitz continuity, by refinement. The factor fits jump (Wu–Zheng A at
    /// H = 3, the Φ_s branch at H = 5; σ/C = 0.03 here), and a grid sum of point pressures with
    /// those jumps moved the force by several F_B in one step of 4·10⁻⁵ in ε. Along a path
    /// (ε from 0.80 to 0.96, attitude 0 to 0.3 rad, a slow whirl on top, soft Winkler bush
    /// 1e-10 m/Pa) every evaluation converges, and the largest change of the force between
    /// neighbouring states falls at least 2.5× when the path is sampled 4× finer (a jump would
    /// keep it; a Lipschitz force divides it by 4).
    #[test]
    fn winkler_force_is_continuous_along_a_path() {
        let f = film(
            BushCompliance::Winkler(1.0e-10),
            CouplingSettings {
                max_sweeps: 60,
                tolerance: 1e-6,
                ..CouplingSettings::default()
            },
        );
        let worst_step = |n: usize| {
            let mut last: Option<[f64; 2]> = None;
            let mut worst = 0.0f64;
            for i in 0..n {
                let u = i as f64 / (n - 1) as f64;
                let e = 0.80 + 0.16 * u;
                let a = 0.3 * u;
                let (x, y) = (e * a.cos(), e * a.sin());
                let r = f.evaluate(x, y, -0.02 * y, 0.02 * x);
                assert!(r.status.converged, "at {u}: {:?}", r.status);
                let v = [r.film[0] + r.contact[0], r.film[1] + r.contact[1]];
                if let Some(l) = last {
                    worst = worst.max((v[0] - l[0]).hypot(v[1] - l[1]));
                }
                last = Some(v);
            }
            worst
        };
        let (coarse, fine) = (worst_step(1000), worst_step(4000));
        eprintln!("worst step: {coarse:e} (1000 states), {fine:e} (4000 states)");
        assert!(fine < coarse / 2.5, "{fine:e} vs {coarse:e}");
    }

    /// A single sweep on a soft bush cannot reach 1e-8: the status says so (not converged,
    /// one sweep, the residual above the tolerance). Bad inputs name their fields.
    #[test]
    fn status_and_bad_input() {
        let s = CouplingSettings {
            max_sweeps: 1,
            ..CouplingSettings::default()
        };
        let f = film(BushCompliance::Winkler(1e-10), s);
        let r = f.evaluate(0.8, 0.0, 0.0, 0.0);
        assert!(
            !r.status.converged && r.status.sweeps == 1 && r.status.residual > 1e-8,
            "{:?}",
            r.status
        );
        let t = Turbulence::new(TurbulenceModel::Laminar);
        let bad = |pts: usize, c: BushCompliance, s: CouplingSettings| {
            DeformableShortFilm::new(pts, t, 0.0, None, c, C, L, MU, OMEGA, s)
                .unwrap_err()
                .to_string()
        };
        let d = CouplingSettings::default();
        assert!(bad(300, BushCompliance::Winkler(0.0), d).contains("model.bush_grid_points"));
        assert!(
            bad(64, BushCompliance::Circulant(vec![0.0; 60]), d).contains("bush.compliance_row")
        );
        assert!(bad(64, BushCompliance::Winkler(-1.0), d).contains("bush.compliance_m_per_pa"));
        let s = CouplingSettings {
            relaxation: 1.5,
            ..d
        };
        assert!(bad(64, BushCompliance::Winkler(0.0), s).contains("bush.relaxation"));
        assert!(winkler_compliance(0.01, 7.8e6, 0.5)
            .unwrap_err()
            .to_string()
            .contains("bush.poisson_ratio"));
        // Spec §5.6: a 10 mm nitrile bush (E = 7.8 MPa, ν = 0.47) has ≈ 2e-10 m/Pa.
        let w = winkler_compliance(0.01, 7.8e6, 0.47).unwrap();
        assert!((1.5e-10..2.5e-10).contains(&w), "{w}");
    }
}
