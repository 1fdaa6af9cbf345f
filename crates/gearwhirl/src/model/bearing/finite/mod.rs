//! Finite-length journal bearing: the isoviscous, incompressible Reynolds equation on a
//! circumferential × axial grid (issue 8, first piece; spec seed000 §5.1, §5.8).
//!
//! # Frame and signs (spec §5.1, the same as the closed forms in [`super::short`])
//! Fixed bearing frame (x, y); Θ is measured from +x toward +y. The journal spins with the
//! **signed** speed ω (ω > 0: in the +Θ sense). The journal centre relative to the bearing
//! centre is (x, y) in units of the radial clearance C (ε = |(x, y)| < 1) and moves with
//! (ẋ, ẏ) in m/s. The film is H = h/C = 1 − x cos Θ − y sin Θ (minimum film in the direction
//! of the displacement). The force is the film force **on the journal**,
//! F = −∫∫ p (cos Θ, sin Θ) R dΘ dz; the load the film carries is W = −F.
//!
//! # Equation (dimensionless)
//! With z = Rζ, P = p/p* and the pressure unit p* = 6μω_ref R²/C² (ω_ref = |ω|, or |v|/C
//! for a journal that does not spin),
//!
//! ```text
//! ∂Θ(H³ ∂Θ P) + ∂ζ(H³ ∂ζ P) = (ω/ω_ref) ∂Θ H + 2 ∂H/∂(ω_ref t)
//! ```
//!
//! on Θ ∈ [0, 2π) (periodic, full 360° bearing) and ζ ∈ [0, L/(2R)] (mid-plane symmetry:
//! ∂ζP = 0 at ζ = 0, P = 0 at the edge ζ = L/(2R)). Axial supply grooves ([`AxialGroove`])
//! hold P at their supply pressure.
//!
//! # Discretisation
//! Finite volumes, second order: `n_circumferential` nodes Θᵢ (periodic) and `n_axial`
//! uniform intervals over the half length (so `n_axial + 1` axial nodes, the last on the
//! edge). Circumferentially the nodes follow the film: Θᵢ = Θ_min + ξᵢ − β sin ξᵢ with ξᵢ
//! uniform, Θ_min the angle of the minimum film, so node 0 sits on h_min and node n/2 on
//! h_max (the Raimondi–Boyd line). β = 0 for ε ≤ 0.6 and grows linearly to
//! [`MAX_GRID_STRETCH`] at ε = 0.99 ([`grid_stretch`]): the spacing near h_min shrinks to
//! (1 − β)·2π/n (4× finer at ε ≥ 0.99) and widens to (1 + β)·2π/n at h_max, where the
//! pressure is smooth. The mapping is smooth, so the scheme stays second order, and it is a
//! smooth function of (x, y), so finite-difference derivatives of the force (stiffness,
//! Newton) see no grid jumps. Cell faces are the mapped half-integer points; the film at
//! faces is the exact H; force and flow integrals use the exact Jacobian 1 − β cos ξ
//! (spectral for smooth integrands) and the trapezoidal rule axially.
//!
//! # Cavitation ([`Cavitation`])
//! - `HalfSommerfeld`: the linear (full-Sommerfeld, periodic) problem is solved exactly by a
//!   separable direct solver — discrete cosine modes axially, one cyclic tridiagonal system
//!   per mode circumferentially — and negative pressures are then dropped. With grooves the
//!   linear problem is solved by SOR instead.
//! - `SwiftStieber`: p ≥ 0 as a linear complementarity problem (P ≥ 0, the Reynolds residual
//!   ≥ 0 where P = 0, their product 0), solved by projected SOR (Christopherson) with a
//!   residual-based stop.
//! - `RaimondiBoyd`: Swift–Stieber with P = 0 imposed along the line of maximum film
//!   thickness (the film starts at h_max), the convention of the Raimondi & Boyd (1958)
//!   design tables.
//! - `Jfo`: mass-conserving (Elrod–Adams film content θ), Gauss–Seidel with an upwinded
//!   Couette flux.
//!
//! # Rough, turbulent and deformable film ([`film`])
//! A [`FilmModel`] set on the workspace ([`ReynoldsWorkspace::set_film`]) turns the equation
//! into the average Reynolds equation of spec §5.5 with local turbulence (§5.4): pressure flow
//! factors φ_x g_x, φ_z g_z multiply H³, the Couette term becomes s∂Θ(φ_c H + (σ/C)φ_s) and the
//! squeeze term 2A(H)∂H/∂τ, all evaluated at the cell faces from the face film (flux form,
//! conservative). Greenwood–Tripp asperity contact p_c(Θ, z) adds to the film force
//! ([`StaticSolution::contact_force_n`]); the total is [`StaticSolution::force_n`]. An additive
//! deformation δ(Θᵢ, ζⱼ) ([`ReynoldsWorkspace::set_deformation`], the elastic-bush hook) makes
//! h = C·H + δ depend on (Θ, z): the coefficients are then per node (SOR only); otherwise they
//! stay per column and the direct half-Sommerfeld solver is kept. The smooth default is the
//! original solver bit for bit.
//!
//! # Contents
//! - [`solver`] — [`ReynoldsWorkspace`] (allocated once per grid; a solve allocates nothing)
//!   and [`StaticSolution`].
//! - [`film`] — [`FilmModel`]: roughness, contact factor, turbulence, asperity contact.
//! - [`coefficients`] — the eight stiffness and damping coefficients.
//! - [`elastic`] — the elastic bush: the coupled film–bush solve and its equilibrium.
//! - [`equilibrium`] — load-driven Newton equilibrium ([`equilibrium::FilmForce`] is generic,
//!   so the same Newton runs on closed-form laws).
//! - [`table`] — Raimondi–Boyd-style dimensionless design points.

pub mod coefficients;
pub mod elastic;
#[cfg(test)]
mod elastic_tests;
pub mod equilibrium;
pub mod film;
#[cfg(test)]
mod published_tests;
#[cfg(test)]
mod rough_tests;
pub mod solver;
pub mod study;
pub mod table;
#[cfg(test)]
mod tests;

pub use coefficients::{
    compliant_coefficients, dynamic_coefficients, BearingCoefficients, PerturbationSteps,
    COMPLIANT_COUPLING_TOLERANCE,
};
pub use elastic::{
    solve_elastic_equilibrium, BushModel, ElasticBush, ElasticFilm, ElasticReport, ElasticSolver,
};
pub use equilibrium::{
    newton_equilibrium, solve_equilibrium, ClosedFormFilm, Equilibrium, EquilibriumSettings,
    FilmForce, FiniteFilm,
};
pub use film::FilmModel;
pub use solver::{GrooveCut, ReynoldsWorkspace, StaticSolution};
pub use table::{design_point, DesignPoint};

use crate::error::InputError;
use std::f64::consts::TAU;

/// Largest circumferential grid stretch β (spacing near h_min = (1 − β)·2π/n).
pub const MAX_GRID_STRETCH: f64 = 0.75;

/// Eccentricity below which the circumferential grid is uniform.
pub const STRETCH_START_ECCENTRICITY: f64 = 0.6;

/// Eccentricity at which the stretch reaches [`MAX_GRID_STRETCH`].
pub const STRETCH_FULL_ECCENTRICITY: f64 = 0.99;

/// Circumferential grid stretch β(ε) used when [`GridSpec::adapt_to_eccentricity`] is set:
/// 0 for ε ≤ 0.6, then linear up to [`MAX_GRID_STRETCH`] at ε = 0.99 and constant above.
pub fn grid_stretch(eps: f64) -> f64 {
    let t = (eps - STRETCH_START_ECCENTRICITY)
        / (STRETCH_FULL_ECCENTRICITY - STRETCH_START_ECCENTRICITY);
    MAX_GRID_STRETCH * t.clamp(0.0, 1.0)
}

/// Cavitation (film rupture) model. Every result names the one it used; the boundary
/// convention shifts the attitude angle and the flows even where the load barely changes
/// (reference-values §7, item 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cavitation {
    /// Gümbel / half-Sommerfeld: solve the full (periodic, sub-ambient allowed) Reynolds
    /// problem, then drop negative pressures. Assumes the film ruptures wherever the full
    /// solution is sub-ambient and that dropping it does not change the rest; violates
    /// flow continuity at the rupture boundary. The convention of the Ocvirk short-bearing
    /// and Sommerfeld long-bearing closed forms (reference-values §2, spec §5.2–5.3).
    HalfSommerfeld,
    /// Swift–Stieber (Reynolds) condition: p ≥ 0 everywhere, and p = ∂p/∂n = 0 on the
    /// rupture boundary, posed as a complementarity problem. Assumes a film that may rupture
    /// but carries no sub-ambient pressure; conserves flow at rupture, not at reformation.
    /// Used by most design charts for grooved bearings.
    SwiftStieber,
    /// Swift–Stieber with the film starting at the line of maximum film thickness (p = 0
    /// there, lubricant supplied along that line): the convention of the Raimondi & Boyd
    /// (1958) full-journal-bearing tables reproduced in Shigley's *Mechanical Engineering
    /// Design*, ch. 12 (reference-values §5, §7).
    RaimondiBoyd,
    /// Mass-conserving cavitation (Jakobsson–Floberg–Olsson, in the Elrod–Adams
    /// film-content form): in the full film P ≥ 0 and θ = 1, in the cavitated region P = 0
    /// and the film content θ ∈ [0, 1) is carried by the Couette flow, so flow is conserved
    /// at rupture **and** reformation. Supply: the grooves if any, otherwise a flooded line
    /// (P = 0, θ = 1) at h_max as for `RaimondiBoyd` — with that supply and no reformation
    /// inside the film it reproduces the Raimondi–Boyd pressure field (tested). Friction in
    /// the cavitated region is the Couette shear times θ (striated film). Squeeze is
    /// quasi-static (2θ ∂H/∂t with θ frozen). Requires ω ≠ 0.
    Jfo,
}

/// An axial supply groove, fixed in the bearing frame, held at its supply pressure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxialGroove {
    /// Angular position of the groove centre in the bearing frame, rad (from +x toward +y).
    pub center_rad: f64,
    /// Angular width, rad, in (0, π).
    pub width_rad: f64,
    /// Groove length as a fraction of the bearing length, in (0, 1): the groove spans
    /// |z| ≤ fraction·L/2 (it must not reach the ambient edges).
    pub length_fraction: f64,
    /// Supply pressure above ambient, Pa (≥ 0).
    pub supply_pressure_pa: f64,
}

/// Geometry and lubricant of a plain full (360°) journal bearing, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct JournalBearing {
    /// Journal radius R, m.
    pub radius_m: f64,
    /// Bearing length L, m.
    pub length_m: f64,
    /// Radial clearance C, m.
    pub radial_clearance_m: f64,
    /// Dynamic viscosity μ, Pa·s (isoviscous).
    pub viscosity_pa_s: f64,
    /// Axial supply grooves (none: a plain bearing).
    pub grooves: Vec<AxialGroove>,
}

impl JournalBearing {
    /// A plain bearing without grooves.
    pub fn plain(
        radius_m: f64,
        length_m: f64,
        radial_clearance_m: f64,
        viscosity_pa_s: f64,
    ) -> Self {
        Self {
            radius_m,
            length_m,
            radial_clearance_m,
            viscosity_pa_s,
            grooves: Vec::new(),
        }
    }

    /// L/D, the length over the journal diameter.
    pub fn length_over_diameter(&self) -> f64 {
        self.length_m / (2.0 * self.radius_m)
    }

    /// Checks every field: R, L, C, μ finite and > 0, C < R, and each groove's position
    /// finite, width in (0, π), length fraction in (0, 1), supply pressure finite and ≥ 0,
    /// with no two grooves overlapping.
    pub fn validate(&self) -> Result<(), InputError> {
        use crate::error::require_positive;
        require_positive("bearing.radius_m", self.radius_m)?;
        require_positive("bearing.length_m", self.length_m)?;
        require_positive("bearing.radial_clearance_m", self.radial_clearance_m)?;
        require_positive("bearing.viscosity_pa_s", self.viscosity_pa_s)?;
        if self.radial_clearance_m >= self.radius_m {
            return Err(InputError::range(
                "bearing.radial_clearance_m",
                self.radial_clearance_m,
                format!("< radius_m = {}", self.radius_m),
            ));
        }
        for (k, g) in self.grooves.iter().enumerate() {
            let f = |name: &str| format!("bearing.grooves[{k}].{name}");
            if !g.center_rad.is_finite() {
                return Err(InputError::range(f("center_rad"), g.center_rad, "finite"));
            }
            if !(g.width_rad > 0.0 && g.width_rad < std::f64::consts::PI) {
                return Err(InputError::range(f("width_rad"), g.width_rad, "(0, π)"));
            }
            if !(g.length_fraction > 0.0 && g.length_fraction < 1.0) {
                return Err(InputError::range(
                    f("length_fraction"),
                    g.length_fraction,
                    "(0, 1)",
                ));
            }
            if !(g.supply_pressure_pa.is_finite() && g.supply_pressure_pa >= 0.0) {
                return Err(InputError::range(
                    f("supply_pressure_pa"),
                    g.supply_pressure_pa,
                    "finite and >= 0",
                ));
            }
        }
        for a in 0..self.grooves.len() {
            for b in (a + 1)..self.grooves.len() {
                let (ga, gb) = (&self.grooves[a], &self.grooves[b]);
                let d = angle_distance(ga.center_rad, gb.center_rad);
                if d < 0.5 * (ga.width_rad + gb.width_rad) {
                    return Err(InputError::range(
                        format!("bearing.grooves[{b}].center_rad"),
                        gb.center_rad,
                        format!(
                            "at least {} rad from groove {a} (grooves must not overlap)",
                            0.5 * (ga.width_rad + gb.width_rad)
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

/// |a − b| wrapped to [0, π].
pub(crate) fn angle_distance(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

/// Grid resolution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridSpec {
    /// Circumferential nodes over 360° (even, ≥ 24).
    pub n_circumferential: usize,
    /// Uniform axial intervals over the **half** length, mid-plane to edge (≥ 4); the
    /// equivalent full-length grid has 2·n_axial intervals.
    pub n_axial: usize,
    /// Stretch the circumferential grid toward h_min as ε grows ([`grid_stretch`]).
    pub adapt_to_eccentricity: bool,
}

impl GridSpec {
    /// A grid with eccentricity adaptation on.
    pub fn new(n_circumferential: usize, n_axial: usize) -> Self {
        Self {
            n_circumferential,
            n_axial,
            adapt_to_eccentricity: true,
        }
    }

    /// Checks the resolution: `n_circumferential` even and ≥ 24 (node n/2 must sit on
    /// h_max), `n_axial` ≥ 4.
    pub fn validate(&self) -> Result<(), InputError> {
        if self.n_circumferential < 24 || !self.n_circumferential.is_multiple_of(2) {
            return Err(InputError::range(
                "grid.n_circumferential",
                self.n_circumferential,
                "even and >= 24 (grid too coarse otherwise)",
            ));
        }
        if self.n_axial < 4 {
            return Err(InputError::range(
                "grid.n_axial",
                self.n_axial,
                ">= 4 intervals over the half length (grid too coarse otherwise)",
            ));
        }
        Ok(())
    }
}

/// Journal kinematics: position, velocity and signed spin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JournalState {
    /// (x, y): journal centre − bearing centre, in units of the radial clearance C.
    pub position: [f64; 2],
    /// (ẋ, ẏ): velocity of the journal centre, m/s.
    pub velocity_m_s: [f64; 2],
    /// Signed journal speed ω, rad/s (positive: rotation in the +Θ sense).
    pub omega_rad_s: f64,
}

impl JournalState {
    /// A journal at rest at (x, y) (units of C), spinning at `omega_rad_s`.
    pub fn at_rest(x: f64, y: f64, omega_rad_s: f64) -> Self {
        Self {
            position: [x, y],
            velocity_m_s: [0.0, 0.0],
            omega_rad_s,
        }
    }

    /// A journal at rest at eccentricity ratio `eps` and position angle `angle_rad`
    /// (direction of the displacement, i.e. of h_min, in the bearing frame).
    pub fn from_polar(eps: f64, angle_rad: f64, omega_rad_s: f64) -> Self {
        Self::at_rest(eps * angle_rad.cos(), eps * angle_rad.sin(), omega_rad_s)
    }

    /// Eccentricity ratio ε = |(x, y)|.
    pub fn eccentricity(&self) -> f64 {
        self.position[0].hypot(self.position[1])
    }

    /// Checks ε < 1 (the film must not close), every component finite.
    pub fn validate(&self) -> Result<(), InputError> {
        // No allocation on the success path (the solve must allocate nothing).
        for (k, v) in self.position.iter().enumerate() {
            if !v.is_finite() {
                return Err(InputError::range(
                    format!("state.position[{k}]"),
                    v,
                    "a finite number",
                ));
            }
        }
        for (k, v) in self.velocity_m_s.iter().enumerate() {
            if !v.is_finite() {
                return Err(InputError::range(
                    format!("state.velocity_m_s[{k}]"),
                    v,
                    "a finite number",
                ));
            }
        }
        crate::error::require_finite("state.omega_rad_s", self.omega_rad_s)?;
        let e = self.eccentricity();
        if e >= 1.0 {
            return Err(InputError::range("state.eccentricity", e, "[0, 1)"));
        }
        Ok(())
    }
}

/// Iterative-solver settings (projected SOR).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings {
    /// Stop when the natural complementarity residual max |P − max(0, G(P))| (G: the
    /// Gauss–Seidel update from the current neighbours) is below `tolerance · max P`.
    pub tolerance: f64,
    /// Sweep limit; reaching it is an error ([`ReynoldsError::NotConverged`]).
    pub max_iterations: usize,
    /// Over-relaxation factor in (0, 2); `None`: estimated from the grid (see
    /// [`solver::ReynoldsWorkspace`]).
    pub relaxation: Option<f64>,
    /// Start each iterative solve from the previous solution on this workspace (when it
    /// succeeded); otherwise from the clipped half-Sommerfeld solution.
    pub warm_start: bool,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-8,
            max_iterations: 20_000,
            relaxation: None,
            warm_start: true,
        }
    }
}

impl SolverSettings {
    /// Checks tolerance in (0, 0.1), max_iterations ≥ 1, relaxation in (0, 2).
    pub fn validate(&self) -> Result<(), InputError> {
        if !(self.tolerance > 0.0 && self.tolerance < 0.1) {
            return Err(InputError::range(
                "solver.tolerance",
                self.tolerance,
                "(0, 0.1)",
            ));
        }
        if self.max_iterations == 0 {
            return Err(InputError::range("solver.max_iterations", 0, ">= 1"));
        }
        if let Some(w) = self.relaxation {
            if !(w > 0.0 && w < 2.0) {
                return Err(InputError::range("solver.relaxation", w, "(0, 2)"));
            }
        }
        Ok(())
    }
}

/// Errors of the finite-bearing solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReynoldsError {
    /// Invalid geometry, grid, state or settings.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The projected SOR did not reach its tolerance.
    #[error("Reynolds solver did not converge: residual {residual:e} > tolerance {tolerance:e} after {iterations} sweeps")]
    NotConverged {
        /// Relative residual reached.
        residual: f64,
        /// Sweeps done.
        iterations: usize,
        /// Requested tolerance.
        tolerance: f64,
    },
    /// The film ↔ bush relaxation ([`elastic::ElasticSolver`]) did not reach its tolerance.
    #[error("bush coupling did not converge: residual |dp|/|p| = {residual:e} > tolerance {tolerance:e} after {iterations} relaxation steps (raise bush.max_iterations or lower bush.relaxation)")]
    BushNotConverged {
        /// Last ‖Δp‖/‖p‖.
        residual: f64,
        /// Relaxation steps done.
        iterations: usize,
        /// Requested tolerance.
        tolerance: f64,
    },
    /// Newton on the journal position did not reach its tolerance.
    #[error("equilibrium not found: relative force residual {residual:e} after {iterations} Newton steps (position {position:?})")]
    EquilibriumNotConverged {
        /// |F + W| / |W| reached.
        residual: f64,
        /// Newton steps done.
        iterations: usize,
        /// Last position (units of C).
        position: [f64; 2],
    },
}
