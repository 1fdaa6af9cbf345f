//! The Reynolds workspace: grid, coefficients, the separable direct solver, projected SOR and
//! the static outputs. Equations and conventions are in the [module docs](super).

use super::film::{FilmKernel, FilmModel};
use super::{
    grid_stretch, Cavitation, GridSpec, JournalBearing, JournalState, ReynoldsError, SolverSettings,
};
use crate::error::InputError;
use std::f64::consts::{PI, TAU};

/// Sweeps between two evaluations of the (full) residual.
const RESIDUAL_EVERY: usize = 4;

/// Node kinds in [`ReynoldsWorkspace`].
const FREE: u8 = 0;
const FIXED: u8 = 1;

/// Output of one static solve (all SI; angles in rad). The pressure field itself stays in
/// the workspace ([`ReynoldsWorkspace::pressure`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticSolution {
    /// Cavitation model used.
    pub cavitation: Cavitation,
    /// Total force on the journal, film + asperity contact, [F_x, F_y], N (bearing frame):
    /// the force the load balance (Newton equilibrium), the coefficients and the Sommerfeld
    /// number use. Equal to [`StaticSolution::film_force_n`] without asperity contact.
    pub force_n: [f64; 2],
    /// Load carried, W = |F| of the total force, N.
    pub load_n: f64,
    /// Film (hydrodynamic) force on the journal, N (bearing frame).
    pub film_force_n: [f64; 2],
    /// Load carried by the film, |film force|, N.
    pub film_load_n: f64,
    /// Asperity contact force on the journal, −∫∫ p_c (cos Θ, sin Θ) R dΘ dz, N (bearing
    /// frame); zero without asperity contact.
    pub contact_force_n: [f64; 2],
    /// Load carried by asperity contact, |contact force|, N.
    pub contact_load_n: f64,
    /// Largest nodal asperity contact pressure, Pa (0 without contact).
    pub max_contact_pressure_pa: f64,
    /// Direction of the load the film carries (W = −F), rad in the bearing frame.
    pub load_angle_rad: f64,
    /// Attitude angle between the load line and the line of centres, rad, measured in the
    /// rotation sense from the load to the displacement (positive for a plain bearing, for
    /// either sign of ω).
    pub attitude_rad: f64,
    /// Sommerfeld number S = (μN/P)(R/C)², N = |ω|/(2π) rev/s, P = W/(LD). +∞ when W = 0;
    /// 0 when ω = 0.
    pub sommerfeld: f64,
    /// Eccentricity ratio ε.
    pub eccentricity: f64,
    /// Minimum film thickness C(1 − ε), m.
    pub min_film_m: f64,
    /// Angle of the minimum film in the bearing frame, rad.
    pub min_film_angle_rad: f64,
    /// Peak pressure, Pa: the parabola through the largest nodal pressure and its two
    /// circumferential neighbours (the nodal value on a groove plateau).
    pub max_pressure_pa: f64,
    /// Angle of the peak pressure in the bearing frame, rad.
    pub max_pressure_angle_rad: f64,
    /// Angle of the peak pressure measured from h_max in the rotation sense, rad,
    /// in [0, 2π).
    pub max_pressure_from_hmax_rad: f64,
    /// Unit-load over peak pressure, (W/(LD))/p_max (the Raimondi–Boyd P/p_max).
    pub load_over_max_pressure: f64,
    /// Friction force on the journal surface, opposing its motion, N (≥ 0 for ω ≠ 0):
    /// Couette shear μ|U|/h over the **whole** film (cavitated region counted as full film,
    /// the Petroff convention of the Raimondi–Boyd and Ocvirk friction variables) plus the
    /// Poiseuille part (h/2)∂p/∂x of the pressurised film. With a rough or turbulent
    /// [`FilmModel`] the Couette shear is (μ|U|/h)(φ_f + φ_fs)(1 + 0.0012 Re_h^0.94 when
    /// turbulent) and the Poiseuille part φ_fp(h/2)∂p/∂x (Patir–Cheng 1979,
    /// [`super::film::couette_shear_factor`]); the asperity (boundary) friction is not
    /// included.
    pub friction_force_n: f64,
    /// Friction torque on the journal, N·m (sign opposite to ω).
    pub friction_torque_n_m: f64,
    /// Friction coefficient f = friction force / W.
    pub friction_coefficient: f64,
    /// Friction variable (R/C)·f (Raimondi–Boyd).
    pub friction_variable: f64,
    /// Circumferential flow through the line of maximum film thickness, in the rotation
    /// sense (the inlet flow of the Raimondi–Boyd film), m³/s.
    pub inlet_flow_m3_s: f64,
    /// Side leakage out of both edges, m³/s.
    pub side_flow_m3_s: f64,
    /// Flow variable Q/(R C N L) with Q the inlet flow.
    pub flow_variable: f64,
    /// Side-flow ratio Q_s/Q.
    pub side_flow_ratio: f64,
    /// Film force per unit length in the mid-plane z = 0, N/m.
    pub midplane_force_n_per_m: [f64; 2],
    /// Pressure unit p* = 6μω_ref R²/C², Pa.
    pub pressure_scale_pa: f64,
    /// Iterative sweeps used (0 for the direct solver).
    pub iterations: usize,
    /// Final relative residual (0 for the direct solver, round-off only).
    pub residual: f64,
}

/// A groove edge between a free node and its neighbour ([`ReynoldsWorkspace::groove_cuts`]):
/// the edge is a Dirichlet boundary at the fraction δ/h of the node spacing h from the node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrooveCut {
    /// δ/h ∈ (0, 1]: distance from the node to the edge over the node spacing (1: the edge
    /// on the neighbour, the node-held groove).
    pub fraction: f64,
    /// Axial rows j < rows (from the mid-plane) the edge applies to: the groove's length.
    pub rows: usize,
}

/// The groove edges next to one column (see `ReynoldsWorkspace::cut_fe`).
#[derive(Debug, Clone, Copy)]
struct Cut {
    fe: f64,
    pe: f64,
    re: usize,
    fw: f64,
    pw: f64,
    rw: usize,
}

impl Cut {
    /// Stencil of a free node in row j next to a groove edge: the east and west
    /// coefficients and neighbour values with the ghost treatment (Gibou et al. 2002) of a
    /// cut side — the neighbour across the edge replaced by the linear extrapolation through
    /// the edge value P_s at the distance δ, i.e. the coefficient a·h/δ on the value P_s —
    /// and 1/diagonal, with `other` the sum of the axial coefficients.
    #[inline]
    fn stencil(
        &self,
        j: usize,
        (ae, ve): (f64, f64),
        (aw, vw): (f64, f64),
        other: f64,
    ) -> (f64, f64, f64, f64, f64) {
        let (ae, ve) = if j < self.re {
            (ae * self.fe, self.pe)
        } else {
            (ae, ve)
        };
        let (aw, vw) = if j < self.rw {
            (aw * self.fw, self.pw)
        } else {
            (aw, vw)
        };
        (ae, ve, aw, vw, 1.0 / (ae + aw + other))
    }
}

/// Reusable solver workspace for one grid. `new` allocates; [`ReynoldsWorkspace::solve`]
/// allocates nothing.
///
/// Relaxation (when [`SolverSettings::relaxation`] is `None`): the optimal SOR factor
/// 2/(1 + √(1 − ρ²)) for the Jacobi radius ρ of the constant-film model problem on a
/// pressurised arc of length π and the half length with a Neumann mid-plane, nudged down
/// slightly (projected SOR is less forgiving of over-relaxation than linear SOR).
#[derive(Debug, Clone)]
pub struct ReynoldsWorkspace {
    grid: GridSpec,
    settings: SolverSettings,
    /// Nodes (Θᵢ), film (Hᵢ), film slope ∂H/∂Θ, integration weights.
    theta: Vec<f64>,
    h: Vec<f64>,
    dh: Vec<f64>,
    weight: Vec<f64>,
    /// Per-i coefficients: east, west, axial, rhs, 1/diag.
    ce: Vec<f64>,
    cw: Vec<f64>,
    ca: Vec<f64>,
    rhs: Vec<f64>,
    inv_d: Vec<f64>,
    /// Per-node coefficients (east, west, north, south, rhs, 1/diag; index as `p`), used
    /// when the film depends on (Θ, z) (a deformation field is set).
    nce: Vec<f64>,
    ncw: Vec<f64>,
    ncn: Vec<f64>,
    ncs: Vec<f64>,
    nrhs: Vec<f64>,
    ninv_d: Vec<f64>,
    /// Whether the last setup used the per-node coefficients.
    per_node: bool,
    /// The film model and its kernel of the last solve.
    film: FilmModel,
    kernel: FilmKernel,
    /// Additive film deformation δ, m (index as `p`), and whether it is in use.
    deform: Vec<f64>,
    has_deform: bool,
    /// Asperity contact pressure of the last solve, Pa (index as `p`).
    pc: Vec<f64>,
    /// Mass-conserving (JFO) terms per i: H_e/ΔΘc, H_w/ΔΘc, 2∂H/∂τ; and ω/ω_ref.
    he_dc: Vec<f64>,
    hw_dc: Vec<f64>,
    hdot2: Vec<f64>,
    spin: f64,
    /// Film content θ (1: full film), index as `p`; used by [`Cavitation::Jfo`].
    fill: Vec<f64>,
    /// Pressure (dimensionless), index i·m + j, j = 0 (mid-plane) … m − 1; the edge j = m is 0.
    p: Vec<f64>,
    /// A saved copy of `p` (perturbation solves restart from the base state).
    p_saved: Vec<f64>,
    kind: Vec<u8>,
    /// Whether column i holds a fixed node.
    col_fixed: Vec<bool>,
    any_fixed: bool,
    /// Cut-cell groove edges (see [`ReynoldsWorkspace::groove_cuts`]): per column, for the
    /// east and the west neighbour, the ghost factor h/δ (≥ 1) of the edge at the fractional
    /// distance δ from the node (h the node spacing), the dimensionless edge pressure, and
    /// the number of rows j < rows it applies to (0: no cut).
    cut_fe: Vec<f64>,
    cut_pe: Vec<f64>,
    cut_re: Vec<usize>,
    cut_fw: Vec<f64>,
    cut_pw: Vec<f64>,
    cut_rw: Vec<usize>,
    /// Rows of column i with a cut (max of the east and west rows; 0: none).
    cut_rows: Vec<usize>,
    any_cut: bool,
    /// Direct solver: cos(κ_k j) (k·m + j), λ_k, mode weights a_k, scratch.
    cos_kj: Vec<f64>,
    lambda: Vec<f64>,
    mode_a: Vec<f64>,
    s_b: Vec<f64>,
    s_x: Vec<f64>,
    s_z: Vec<f64>,
    s_c: Vec<f64>,
    /// Last solve's conditions.
    valid: bool,
    pressure_scale: f64,
    dzeta: f64,
    beta: f64,
    theta_min: f64,
    /// 1/C of the last solve, 1/m.
    inv_c: f64,
}

impl ReynoldsWorkspace {
    /// Allocates the workspace for `grid`.
    pub fn new(grid: GridSpec, settings: SolverSettings) -> Result<Self, InputError> {
        grid.validate()?;
        settings.validate()?;
        let (n, m) = (grid.n_circumferential, grid.n_axial);
        let mut cos_kj = vec![0.0; m * m];
        let mut lambda = vec![0.0; m];
        let mut mode_a = vec![0.0; m];
        for k in 0..m {
            let kappa = (2 * k + 1) as f64 * PI / (2 * m) as f64;
            lambda[k] = 2.0 - 2.0 * kappa.cos();
            // Weighted inner product (½ at the mid-plane node) of the constant vector with
            // the mode, over the mode's norm m/2.
            let mut dot = 0.0;
            let mut norm = 0.0;
            for j in 0..m {
                let c = (kappa * j as f64).cos();
                cos_kj[k * m + j] = c;
                let w = if j == 0 { 0.5 } else { 1.0 };
                dot += w * c;
                norm += w * c * c;
            }
            mode_a[k] = dot / norm;
        }
        Ok(Self {
            grid,
            settings,
            theta: vec![0.0; n],
            h: vec![0.0; n],
            dh: vec![0.0; n],
            weight: vec![0.0; n],
            ce: vec![0.0; n],
            cw: vec![0.0; n],
            ca: vec![0.0; n],
            rhs: vec![0.0; n],
            inv_d: vec![0.0; n],
            he_dc: vec![0.0; n],
            hw_dc: vec![0.0; n],
            hdot2: vec![0.0; n],
            nce: vec![0.0; n * m],
            ncw: vec![0.0; n * m],
            ncn: vec![0.0; n * m],
            ncs: vec![0.0; n * m],
            nrhs: vec![0.0; n * m],
            ninv_d: vec![0.0; n * m],
            per_node: false,
            film: FilmModel::smooth(),
            kernel: FilmKernel::new(&FilmModel::smooth(), 1.0, 1.0, 1.0, 0.0),
            deform: vec![0.0; n * m],
            has_deform: false,
            pc: vec![0.0; n * m],
            spin: 0.0,
            fill: vec![1.0; n * m],
            p: vec![0.0; n * m],
            p_saved: vec![0.0; n * m],
            kind: vec![FREE; n * m],
            col_fixed: vec![false; n],
            any_fixed: false,
            cut_fe: vec![1.0; n],
            cut_pe: vec![0.0; n],
            cut_re: vec![0; n],
            cut_fw: vec![1.0; n],
            cut_pw: vec![0.0; n],
            cut_rw: vec![0; n],
            cut_rows: vec![0; n],
            any_cut: false,
            cos_kj,
            lambda,
            mode_a,
            s_b: vec![0.0; n],
            s_x: vec![0.0; n],
            s_z: vec![0.0; n],
            s_c: vec![0.0; n],
            valid: false,
            pressure_scale: 0.0,
            dzeta: 0.0,
            beta: 0.0,
            theta_min: 0.0,
            inv_c: 0.0,
        })
    }

    /// The grid.
    pub fn grid(&self) -> GridSpec {
        self.grid
    }

    /// The solver settings.
    pub fn settings(&self) -> SolverSettings {
        self.settings
    }

    /// Replaces the solver settings (validated).
    pub fn set_settings(&mut self, settings: SolverSettings) -> Result<(), InputError> {
        settings.validate()?;
        self.settings = settings;
        Ok(())
    }

    /// The film model.
    pub fn film(&self) -> FilmModel {
        self.film
    }

    /// Replaces the film model (validated); the next solve uses it.
    pub fn set_film(&mut self, film: FilmModel) -> Result<(), InputError> {
        film.validate()?;
        self.film = film;
        self.valid = false;
        Ok(())
    }

    /// Sets an additive film deformation δ(Θᵢ, ζⱼ) \[m\] (the elastic-bush hook:
    /// h = C·H_rigid + δ, positive opening the film), indexed like
    /// [`ReynoldsWorkspace::pressure`] (i·n_axial + j for j < n_axial; the edge node takes
    /// the value of j = n_axial − 1). The nodes are those of the solve, so Θᵢ follows the
    /// journal position ([`ReynoldsWorkspace::theta`]). Every value must be finite; the
    /// length must be n_circumferential·n_axial. No allocation.
    pub fn set_deformation(&mut self, delta_m: &[f64]) -> Result<(), InputError> {
        let len = self.grid.n_circumferential * self.grid.n_axial;
        if delta_m.len() != len {
            return Err(InputError::range(
                "deformation.len",
                delta_m.len(),
                format!("= n_circumferential · n_axial = {len}"),
            ));
        }
        if let Some(k) = delta_m.iter().position(|v| !v.is_finite()) {
            return Err(InputError::range(
                format!("deformation[{k}]"),
                delta_m[k],
                "a finite number (m)",
            ));
        }
        self.deform.copy_from_slice(delta_m);
        self.has_deform = true;
        self.valid = false;
        Ok(())
    }

    /// Removes the deformation field (a rigid bush again).
    pub fn clear_deformation(&mut self) {
        self.has_deform = false;
        self.deform.fill(0.0);
        self.valid = false;
    }

    /// The deformation field in use, m (index as [`ReynoldsWorkspace::pressure`]).
    pub fn deformation(&self) -> Option<&[f64]> {
        self.has_deform.then_some(&self.deform[..])
    }

    /// Asperity contact pressure p_c of the last solve, Pa, index i·n_axial + j (j <
    /// n_axial) as [`ReynoldsWorkspace::pressure`]; all 0 without asperity contact.
    pub fn contact_pressure(&self) -> &[f64] {
        &self.pc
    }

    /// Contact pressure at node (i, j) of the last solve, Pa (j = n_axial: the edge node).
    pub fn contact_pressure_pa(&self, i: usize, j: usize) -> f64 {
        let m = self.grid.n_axial;
        if j >= m {
            self.kernel
                .contact_pressure_pa(self.h[i] + self.delta_c(i, m - 1))
        } else {
            self.pc[i * m + j]
        }
    }

    /// δ/C at node (i, j < n_axial) of the last solve (0 without deformation).
    #[inline]
    fn delta_c(&self, i: usize, j: usize) -> f64 {
        if self.has_deform {
            self.deform[i * self.grid.n_axial + j] * self.inv_c
        } else {
            0.0
        }
    }

    /// Forgets the last solution (the next iterative solve starts cold).
    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    /// Saves the current pressure field (no allocation).
    pub(crate) fn save_pressure(&mut self) {
        self.p_saved.copy_from_slice(&self.p);
    }

    /// Restores the field saved by `save_pressure` as the warm start of the next solve.
    pub(crate) fn restore_pressure(&mut self) {
        self.p.copy_from_slice(&self.p_saved);
        self.valid = true;
    }

    /// Circumferential node angles Θᵢ of the last solve, rad (bearing frame, not wrapped).
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }

    /// Axial node positions ζⱼ = z_j/R of the last solve, j = 0 (mid-plane) … n_axial
    /// (edge): ζⱼ = j·Δζ.
    pub fn zeta(&self, j: usize) -> f64 {
        j as f64 * self.dzeta
    }

    /// Dimensionless pressure P = p/p* of the last solve, index i·n_axial + j for
    /// j < n_axial (the edge j = n_axial is 0 and not stored).
    pub fn pressure(&self) -> &[f64] {
        &self.p
    }

    /// Pressure unit p* of the last solve, Pa.
    pub fn pressure_scale_pa(&self) -> f64 {
        self.pressure_scale
    }

    /// Pressure at node (i, j) of the last solve, Pa (0 on the edge j = n_axial).
    pub fn pressure_pa(&self, i: usize, j: usize) -> f64 {
        if j >= self.grid.n_axial {
            0.0
        } else {
            self.p[i * self.grid.n_axial + j] * self.pressure_scale
        }
    }

    /// Circumferential stretch β of the last solve.
    pub fn stretch(&self) -> f64 {
        self.beta
    }

    /// Solves the static film for `state` and returns its outputs. Validates the inputs
    /// (a clear error naming the field), allocates nothing. Iterative solves that do not
    /// converge return [`ReynoldsError::NotConverged`].
    pub fn solve(
        &mut self,
        bearing: &JournalBearing,
        state: &JournalState,
        cavitation: Cavitation,
    ) -> Result<StaticSolution, ReynoldsError> {
        bearing.validate()?;
        state.validate()?;
        if cavitation == Cavitation::Jfo && (self.film.roughness.is_some() || self.has_deform) {
            return Err(InputError::invalid(
                "bearing.cavitation",
                "the mass-conserving (jfo) model supports a smooth, rigid film only (turbulence \
                 allowed): use half-sommerfeld, swift-stieber or raimondi-boyd with roughness \
                 or a deformation field",
            )
            .into());
        }
        self.setup(bearing, state, cavitation)?;
        let (iterations, residual) = match cavitation {
            Cavitation::HalfSommerfeld => {
                if self.any_fixed || self.per_node {
                    self.init_guess(false);
                    self.impose_fixed(bearing, cavitation);
                    let r = self.sor(false);
                    self.clip();
                    r?
                } else {
                    self.direct();
                    self.clip();
                    (0, 0.0)
                }
            }
            Cavitation::SwiftStieber | Cavitation::RaimondiBoyd => {
                let warm = self.settings.warm_start && self.valid;
                self.init_guess(warm);
                self.impose_fixed(bearing, cavitation);
                self.sor(true)?
            }
            Cavitation::Jfo => {
                if state.omega_rad_s == 0.0 {
                    return Err(InputError::range(
                        "state.omega_rad_s",
                        0.0,
                        "!= 0 for the mass-conserving (Jfo) model",
                    )
                    .into());
                }
                let warm = self.settings.warm_start && self.valid;
                self.init_guess(warm);
                if !warm {
                    self.fill.fill(1.0);
                }
                self.impose_fixed(bearing, cavitation);
                self.jfo_sweeps()?
            }
        };
        self.valid = true;
        self.contact_field();
        Ok(self.outputs(bearing, state, cavitation, iterations, residual))
    }

    /// Grid, film, coefficients and node kinds for one solve. Errors if a deformation field
    /// closes the film (h ≤ 0 at a node or face).
    fn setup(
        &mut self,
        bearing: &JournalBearing,
        state: &JournalState,
        cavitation: Cavitation,
    ) -> Result<(), InputError> {
        let (n, m) = (self.grid.n_circumferential, self.grid.n_axial);
        let [x, y] = state.position;
        let eps = x.hypot(y);
        let c = bearing.radial_clearance_m;
        let omega = state.omega_rad_s;
        let [vx, vy] = state.velocity_m_s;
        let speed = vx.hypot(vy) / c;
        let omega_ref = if omega != 0.0 {
            omega.abs()
        } else if speed > 0.0 {
            speed
        } else {
            1.0
        };
        let s = omega / omega_ref;
        let (hx, hy) = (vx / (c * omega_ref), vy / (c * omega_ref));
        self.pressure_scale = 6.0
            * bearing.viscosity_pa_s
            * omega_ref
            * (bearing.radius_m / c)
            * (bearing.radius_m / c);
        let half_len = 0.5 * bearing.length_m / bearing.radius_m;
        self.dzeta = half_len / m as f64;
        self.beta = if self.grid.adapt_to_eccentricity {
            grid_stretch(eps)
        } else {
            0.0
        };
        self.theta_min = y.atan2(x);
        let beta = self.beta;
        let t0 = self.theta_min;
        let dxi = TAU / n as f64;
        let map = |xi: f64| t0 + xi - beta * xi.sin();
        let film = |t: f64| 1.0 - x * t.cos() - y * t.sin();
        let inv_dz2 = 1.0 / (self.dzeta * self.dzeta);
        self.inv_c = 1.0 / c;
        self.kernel = FilmKernel::new(
            &self.film,
            bearing.radius_m,
            c,
            bearing.viscosity_pa_s,
            omega,
        );
        let kern = self.kernel;
        self.per_node = self.has_deform;
        let mut hmin_def = f64::INFINITY;
        for i in 0..n {
            let xi = dxi * i as f64;
            let t = map(xi);
            self.theta[i] = t;
            let (sn, cs) = t.sin_cos();
            let hi = 1.0 - x * cs - y * sn;
            self.h[i] = hi;
            self.dh[i] = x * sn - y * cs;
            self.weight[i] = (1.0 - beta * xi.cos()) * dxi;
            let (tw, te) = (map(xi - 0.5 * dxi), map(xi + 0.5 * dxi));
            let (tm, tp) = (map(xi - dxi), map(xi + dxi));
            let (hw, he) = (film(tw), film(te));
            let dc = te - tw;
            let hdot = -(hx * cs + hy * sn);
            let (ce, cw, ca);
            if kern.smooth {
                ce = he * he * he / ((tp - t) * dc);
                cw = hw * hw * hw / ((t - tm) * dc);
                ca = hi * hi * hi * inv_dz2;
                self.rhs[i] = s * (he - hw) / dc + 2.0 * hdot;
            } else {
                ce = kern.kx(he) / ((tp - t) * dc);
                cw = kern.kx(hw) / ((t - tm) * dc);
                ca = kern.kz(hi) * inv_dz2;
                self.rhs[i] =
                    s * (kern.content(he) - kern.content(hw)) / dc + 2.0 * kern.squeeze(hi) * hdot;
            }
            self.ce[i] = ce;
            self.cw[i] = cw;
            self.ca[i] = ca;
            self.inv_d[i] = 1.0 / (ce + cw + 2.0 * ca);
            if self.per_node {
                // Film at (i, j) and at its faces: rigid film + δ/C, the face value of δ the
                // mean of the two nodes (the edge node repeats j = m − 1).
                let inv_c = self.inv_c;
                let ie = if i + 1 == n { 0 } else { i + 1 };
                let iw = if i == 0 { n - 1 } else { i - 1 };
                let (ae, aw) = (1.0 / ((tp - t) * dc), 1.0 / ((t - tm) * dc));
                for j in 0..m {
                    let k = i * m + j;
                    let d = self.deform[k] * inv_c;
                    let dn = self.deform[i * m + (j + 1).min(m - 1)] * inv_c;
                    let ds = if j == 0 {
                        dn
                    } else {
                        self.deform[k - 1] * inv_c
                    };
                    let de = self.deform[ie * m + j] * inv_c;
                    let dw = self.deform[iw * m + j] * inv_c;
                    let h0 = hi + d;
                    let hfe = he + 0.5 * (d + de);
                    let hfw = hw + 0.5 * (d + dw);
                    let hfn = hi + 0.5 * (d + dn);
                    let hfs = hi + 0.5 * (d + ds);
                    hmin_def = hmin_def.min(h0.min(hfe).min(hfw).min(hfn).min(hfs));
                    let (nce, ncw) = (kern.kx(hfe) * ae, kern.kx(hfw) * aw);
                    let (ncn, ncs) = (kern.kz(hfn) * inv_dz2, kern.kz(hfs) * inv_dz2);
                    self.nce[k] = nce;
                    self.ncw[k] = ncw;
                    self.ncn[k] = ncn;
                    self.ncs[k] = ncs;
                    self.ninv_d[k] = 1.0 / (nce + ncw + ncn + ncs);
                    self.nrhs[k] = s * (kern.content(hfe) - kern.content(hfw)) / dc
                        + 2.0 * kern.squeeze(h0) * hdot;
                }
            }
            self.he_dc[i] = he / dc;
            self.hw_dc[i] = hw / dc;
            self.hdot2[i] = 2.0 * hdot;
        }
        self.spin = s;
        // Node kinds: free, or fixed at the current value of p (set in init_guess).
        self.kind.fill(FREE);
        self.col_fixed.fill(false);
        self.any_fixed = false;
        if self.any_cut {
            self.cut_re.fill(0);
            self.cut_rw.fill(0);
            self.cut_rows.fill(0);
            self.any_cut = false;
        }
        if cavitation == Cavitation::RaimondiBoyd
            || (cavitation == Cavitation::Jfo && bearing.grooves.is_empty())
        {
            let ih = n / 2;
            for j in 0..m {
                self.kind[ih * m + j] = FIXED;
            }
            self.col_fixed[ih] = true;
            self.any_fixed = true;
        }
        if !bearing.grooves.is_empty() {
            self.any_fixed = true;
        }
        if self.per_node && hmin_def.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err(InputError::range(
                "deformation",
                hmin_def * c,
                "a film h = C·H + δ > 0 everywhere (the deformation closes the film)",
            ));
        }
        Ok(())
    }

    /// Writes the groove and Raimondi–Boyd values into `p` for the fixed nodes, and marks
    /// groove nodes. Called after `p` holds the initial guess.
    fn impose_fixed(&mut self, bearing: &JournalBearing, cavitation: Cavitation) {
        let (n, m) = (self.grid.n_circumferential, self.grid.n_axial);
        if cavitation == Cavitation::RaimondiBoyd
            || (cavitation == Cavitation::Jfo && bearing.grooves.is_empty())
        {
            let ih = n / 2;
            for j in 0..m {
                self.p[ih * m + j] = 0.0;
                self.fill[ih * m + j] = 1.0;
            }
        }
        // Signed angle from the groove centre, in (−π, π].
        let signed = |t: f64, c: f64| PI - (PI - (t - c)).rem_euclid(TAU);
        for g in &bearing.grooves {
            let ps = g.supply_pressure_pa / self.pressure_scale;
            let zmax = g.length_fraction * m as f64; // in units of Δζ
            let rows = ((zmax.floor() as usize) + 1).min(m);
            let half = 0.5 * g.width_rad;
            for i in 0..n {
                let d = signed(self.theta[i], g.center_rad);
                if d.abs() <= half {
                    self.fix_column(i, zmax, ps);
                    continue;
                }
                // A free node whose east (west) interval holds the groove's first (last)
                // edge: the edge is a Dirichlet boundary at the fractional distance δ. The
                // intervals next to the edges are far from the wrap at ±π (half < π/2).
                if d < -half {
                    let de = signed(self.theta[(i + 1) % n], g.center_rad);
                    if de >= -half {
                        let f = (de - d) / (-half - d);
                        if self.cut_re[i] == 0 || f > self.cut_fe[i] {
                            self.cut_fe[i] = f;
                            self.cut_pe[i] = ps;
                            self.cut_re[i] = rows;
                        }
                    }
                } else {
                    let dw = signed(self.theta[(i + n - 1) % n], g.center_rad);
                    if dw <= half {
                        let f = (d - dw) / (d - half);
                        if self.cut_rw[i] == 0 || f > self.cut_fw[i] {
                            self.cut_fw[i] = f;
                            self.cut_pw[i] = ps;
                            self.cut_rw[i] = rows;
                        }
                    }
                }
                let r = self.cut_re[i].max(self.cut_rw[i]);
                if r > 0 {
                    self.cut_rows[i] = r;
                    self.any_cut = true;
                }
            }
        }
    }

    /// The cut-cell data of column i.
    #[inline]
    fn cut(&self, i: usize) -> Cut {
        Cut {
            fe: self.cut_fe[i],
            pe: self.cut_pe[i],
            re: self.cut_re[i],
            fw: self.cut_fw[i],
            pw: self.cut_pw[i],
            rw: self.cut_rw[i],
        }
    }

    /// The cut-cell groove edges next to circumferential node i in the last solve:
    /// `[east, west]`, each `Some` when node i is free and a groove edge lies in its east
    /// (west) interval. `[None, None]` without grooves.
    pub fn groove_cuts(&self, i: usize) -> [Option<GrooveCut>; 2] {
        let e = (self.cut_re[i] > 0).then(|| GrooveCut {
            fraction: 1.0 / self.cut_fe[i],
            rows: self.cut_re[i],
        });
        let w = (self.cut_rw[i] > 0).then(|| GrooveCut {
            fraction: 1.0 / self.cut_fw[i],
            rows: self.cut_rw[i],
        });
        [e, w]
    }

    fn fix_column(&mut self, i: usize, zmax: f64, value: f64) {
        let m = self.grid.n_axial;
        for j in 0..m {
            if (j as f64) <= zmax {
                self.col_fixed[i] = true;
                self.kind[i * m + j] = FIXED;
                self.p[i * m + j] = value;
                self.fill[i * m + j] = 1.0;
            }
        }
    }

    /// Initial guess for the iterative solvers: the previous solution, or the clipped direct
    /// half-Sommerfeld solution when no node is fixed by a groove, or zero.
    fn init_guess(&mut self, warm: bool) {
        if !warm {
            // The direct solver ignores fixed nodes; it is a guess only.
            self.direct();
            self.clip();
        }
    }

    /// Clips negative pressures.
    fn clip(&mut self) {
        for v in &mut self.p {
            if *v < 0.0 {
                *v = 0.0;
            }
        }
    }

    /// Exact solution of the linear (periodic, unconstrained) problem: axial cosine modes,
    /// one cyclic tridiagonal system per mode (Thomas algorithm with the Sherman–Morrison
    /// correction for the periodic corners).
    fn direct(&mut self) {
        let (n, m) = (self.grid.n_circumferential, self.grid.n_axial);
        self.p.fill(0.0);
        for k in 0..m {
            let (lam, a_k) = (self.lambda[k], self.mode_a[k]);
            // System: cw_i q_{i-1} + b_i q_i + ce_i q_{i+1} = a_k rhs_i (periodic).
            for i in 0..n {
                self.s_b[i] = -(self.ce[i] + self.cw[i] + self.ca[i] * lam);
                self.s_x[i] = a_k * self.rhs[i];
            }
            let alpha = self.ce[n - 1]; // row n−1, column 0
            let beta = self.cw[0]; // row 0, column n−1
            let gamma = -self.s_b[0];
            self.s_b[0] -= gamma;
            self.s_b[n - 1] -= alpha * beta / gamma;
            for i in 0..n {
                self.s_z[i] = 0.0;
            }
            self.s_z[0] = gamma;
            self.s_z[n - 1] = alpha;
            // Two tridiagonal solves sharing the factorisation.
            let c = &mut self.s_c;
            let (b, x, z, cw, ce) = (&self.s_b, &mut self.s_x, &mut self.s_z, &self.cw, &self.ce);
            let mut piv = b[0];
            c[0] = ce[0] / piv;
            x[0] /= piv;
            z[0] /= piv;
            for i in 1..n {
                piv = b[i] - cw[i] * c[i - 1];
                c[i] = ce[i] / piv;
                x[i] = (x[i] - cw[i] * x[i - 1]) / piv;
                z[i] = (z[i] - cw[i] * z[i - 1]) / piv;
            }
            for i in (0..n - 1).rev() {
                x[i] -= c[i] * x[i + 1];
                z[i] -= c[i] * z[i + 1];
            }
            let fact = (x[0] + beta * x[n - 1] / gamma) / (1.0 + z[0] + beta * z[n - 1] / gamma);
            let modes = &self.cos_kj[k * m..(k + 1) * m];
            for i in 0..n {
                let q = x[i] - fact * z[i];
                let row = &mut self.p[i * m..(i + 1) * m];
                for (pv, cv) in row.iter_mut().zip(modes) {
                    *pv += q * cv;
                }
            }
        }
    }

    /// The SOR factor (see the type docs).
    pub(crate) fn relaxation(&self) -> f64 {
        if let Some(w) = self.settings.relaxation {
            return w;
        }
        let n = self.grid.n_circumferential as f64;
        let dt = TAU / n;
        let dz = self.dzeta;
        let half_len = dz * self.grid.n_axial as f64;
        let (a, b) = (1.0 / (dt * dt), 1.0 / (dz * dz));
        let rho = (a * (PI * dt / PI).cos() + b * (0.5 * PI * dz / half_len).cos()) / (a + b);
        let w = 2.0 / (1.0 + (1.0 - rho * rho).max(0.0).sqrt());
        w.min(1.98)
    }

    /// (Projected) red–black SOR with a residual-based stop. Returns (sweeps, relative
    /// residual). Red–black ordering ((i + j) even, then odd) has the convergence rate of
    /// lexicographic SOR for this five-point stencil, and no update depends on another of
    /// the same colour, so the inner loop carries no dependency chain.
    fn sor(&mut self, project: bool) -> Result<(usize, f64), ReynoldsError> {
        let omega = self.relaxation();
        let tol = self.settings.tolerance;
        let max_it = self.settings.max_iterations;
        let mut residual = f64::INFINITY;
        let mut it = 0;
        while it < max_it {
            let check = (it + 1) % RESIDUAL_EVERY == 0 || it + 1 == max_it;
            let mut acc = (0.0f64, 0.0f64);
            for colour in 0..2 {
                let r = match (project, check, self.per_node) {
                    (true, true, false) => self.half_sweep::<true, true>(colour, omega),
                    (true, false, false) => self.half_sweep::<true, false>(colour, omega),
                    (false, true, false) => self.half_sweep::<false, true>(colour, omega),
                    (false, false, false) => self.half_sweep::<false, false>(colour, omega),
                    (true, true, true) => self.half_sweep_node::<true, true>(colour, omega),
                    (true, false, true) => self.half_sweep_node::<true, false>(colour, omega),
                    (false, true, true) => self.half_sweep_node::<false, true>(colour, omega),
                    (false, false, true) => self.half_sweep_node::<false, false>(colour, omega),
                };
                acc = (acc.0.max(r.0), acc.1.max(r.1));
            }
            it += 1;
            if check {
                let (rmax, pmax) = acc;
                residual = if pmax > 0.0 { rmax / pmax } else { rmax };
                if residual < tol {
                    return Ok((it, residual));
                }
                if !residual.is_finite() {
                    break;
                }
            }
        }
        self.valid = false;
        Err(ReynoldsError::NotConverged {
            residual,
            iterations: it,
            tolerance: tol,
        })
    }

    /// One colour of a red–black sweep. Returns (max |target − old|, max |old|) when
    /// `CHECK`, where target is the (projected) Gauss–Seidel value.
    #[inline(never)]
    fn half_sweep<const PROJECT: bool, const CHECK: bool>(
        &mut self,
        colour: usize,
        omega: f64,
    ) -> (f64, f64) {
        let (n, m) = (self.grid.n_circumferential, self.grid.n_axial);
        let (mut rmax, mut pmax) = (0.0f64, 0.0f64);
        for i in 0..n {
            let (ce, cw, ca, f, inv_d) = (
                self.ce[i],
                self.cw[i],
                self.ca[i],
                self.rhs[i],
                self.inv_d[i],
            );
            let cut = self.cut(i);
            let (before, rest) = self.p.split_at_mut(i * m);
            let (cur, after) = rest.split_at_mut(m);
            let east: &[f64] = if i + 1 < n { &after[..m] } else { &before[..m] };
            let west: &[f64] = if i > 0 {
                &before[(i - 1) * m..i * m]
            } else {
                &after[(n - 2) * m..(n - 1) * m]
            };
            let kind = &self.kind[i * m..(i + 1) * m];
            let fixed_col = self.col_fixed[i];
            let cut_rows = self.cut_rows[i];
            let mut j = (colour + i) % 2;
            while j < m {
                if fixed_col && kind[j] != FREE {
                    j += 2;
                    continue;
                }
                let pn = if j + 1 < m { cur[j + 1] } else { 0.0 };
                let ps = if j > 0 { cur[j - 1] } else { cur[1] };
                let g = if j < cut_rows {
                    let (ae, ve, aw, vw, id) =
                        cut.stencil(j, (ce, east[j]), (cw, west[j]), 2.0 * ca);
                    (ae * ve + aw * vw + ca * (pn + ps) - f) * id
                } else {
                    (ce * east[j] + cw * west[j] + ca * (pn + ps) - f) * inv_d
                };
                let old = cur[j];
                if CHECK {
                    let target = if PROJECT { g.max(0.0) } else { g };
                    rmax = rmax.max((target - old).abs());
                    pmax = pmax.max(old.abs());
                }
                let mut new = old + omega * (g - old);
                if PROJECT {
                    new = new.max(0.0);
                }
                cur[j] = new;
                j += 2;
            }
        }
        (rmax, pmax)
    }

    /// [`Self::half_sweep`] with per-node coefficients (a film that depends on (Θ, z)): the
    /// north and south faces have their own conductances (at j = 0 the south face is the
    /// mirror of the north one, so its coefficient is stored equal to it).
    #[inline(never)]
    fn half_sweep_node<const PROJECT: bool, const CHECK: bool>(
        &mut self,
        colour: usize,
        omega: f64,
    ) -> (f64, f64) {
        let (n, m) = (self.grid.n_circumferential, self.grid.n_axial);
        let (mut rmax, mut pmax) = (0.0f64, 0.0f64);
        for i in 0..n {
            let cut = self.cut(i);
            let (before, rest) = self.p.split_at_mut(i * m);
            let (cur, after) = rest.split_at_mut(m);
            let east: &[f64] = if i + 1 < n { &after[..m] } else { &before[..m] };
            let west: &[f64] = if i > 0 {
                &before[(i - 1) * m..i * m]
            } else {
                &after[(n - 2) * m..(n - 1) * m]
            };
            let r = i * m..(i + 1) * m;
            let kind = &self.kind[r.clone()];
            let (ce, cw, cn, cs) = (
                &self.nce[r.clone()],
                &self.ncw[r.clone()],
                &self.ncn[r.clone()],
                &self.ncs[r.clone()],
            );
            let (f, inv_d) = (&self.nrhs[r.clone()], &self.ninv_d[r]);
            let fixed_col = self.col_fixed[i];
            let cut_rows = self.cut_rows[i];
            let mut j = (colour + i) % 2;
            while j < m {
                if fixed_col && kind[j] != FREE {
                    j += 2;
                    continue;
                }
                let pn = if j + 1 < m { cur[j + 1] } else { 0.0 };
                let ps = if j > 0 { cur[j - 1] } else { cur[1] };
                let g = if j < cut_rows {
                    let (ae, ve, aw, vw, id) =
                        cut.stencil(j, (ce[j], east[j]), (cw[j], west[j]), cn[j] + cs[j]);
                    (ae * ve + aw * vw + cn[j] * pn + cs[j] * ps - f[j]) * id
                } else {
                    (ce[j] * east[j] + cw[j] * west[j] + cn[j] * pn + cs[j] * ps - f[j]) * inv_d[j]
                };
                let old = cur[j];
                if CHECK {
                    let target = if PROJECT { g.max(0.0) } else { g };
                    rmax = rmax.max((target - old).abs());
                    pmax = pmax.max(old.abs());
                }
                let mut new = old + omega * (g - old);
                if PROJECT {
                    new = new.max(0.0);
                }
                cur[j] = new;
                j += 2;
            }
        }
        (rmax, pmax)
    }

    /// Mass-conserving cavitation (Elrod–Adams / JFO) by Gauss–Seidel on (P, θ): the
    /// Couette flux is upwinded, s·H_face·θ_upstream, so the film content θ is transported
    /// with the journal surface; at each node the full-film value of P is tried first
    /// (θ = 1, over-relaxed); if it is negative the node is cavitated, P = 0, and θ follows
    /// from the same flux balance with P = 0 (clamped to [0, 1]). Sweeps run in the rotation
    /// sense starting after the supply line so θ is carried around in one sweep. Stops when
    /// the pressure residual (relative to max P) and the largest θ change are both below the
    /// tolerance. Squeeze is quasi-static: 2θ ∂H/∂τ (θ frozen during the solve).
    fn jfo_sweeps(&mut self) -> Result<(usize, f64), ReynoldsError> {
        let (n, m) = (self.grid.n_circumferential, self.grid.n_axial);
        let omega = self.relaxation();
        let tol = self.settings.tolerance;
        let max_it = self.settings.max_iterations;
        let forward = self.spin > 0.0;
        let a = self.spin.abs();
        let start = n / 2 + 1;
        let mut residual = f64::INFINITY;
        let mut it = 0;
        while it < max_it {
            let (mut rmax, mut pmax, mut tmax) = (0.0f64, 0.0f64, 0.0f64);
            for step in 0..n {
                let i = if forward {
                    (start + step) % n
                } else {
                    (n / 2 + 2 * n - 1 - step) % n
                };
                let ie = if i + 1 == n { 0 } else { i + 1 };
                let iw = if i == 0 { n - 1 } else { i - 1 };
                let iu = if forward { iw } else { ie };
                // Own (outflow-face) and inflow-face coefficients of the Couette flux.
                let (own, inflow) = if forward {
                    (a * self.he_dc[i], a * self.hw_dc[i])
                } else {
                    (a * self.hw_dc[i], a * self.he_dc[i])
                };
                let (ce, cw, ca, inv_d, hd2) = (
                    self.ce[i],
                    self.cw[i],
                    self.ca[i],
                    self.inv_d[i],
                    self.hdot2[i],
                );
                for j in 0..m {
                    let k = i * m + j;
                    if self.kind[k] != FREE {
                        continue;
                    }
                    let pn = if j + 1 < m { self.p[k + 1] } else { 0.0 };
                    let ps = if j > 0 { self.p[k - 1] } else { self.p[k + 1] };
                    let (nb, up, inv_d) = if j < self.cut_rows[i] {
                        // A groove edge across the upstream face supplies a full film.
                        let (ae, ve, aw, vw, id) = self.cut(i).stencil(
                            j,
                            (ce, self.p[ie * m + j]),
                            (cw, self.p[iw * m + j]),
                            2.0 * ca,
                        );
                        let up_cut = if forward {
                            j < self.cut_rw[i]
                        } else {
                            j < self.cut_re[i]
                        };
                        let t_up = if up_cut { 1.0 } else { self.fill[iu * m + j] };
                        (ae * ve + aw * vw + ca * (pn + ps), inflow * t_up, id)
                    } else {
                        let nb = ce * self.p[ie * m + j] + cw * self.p[iw * m + j] + ca * (pn + ps);
                        (nb, inflow * self.fill[iu * m + j], inv_d)
                    };
                    // Full film: d P − nb = −(own − up + hd2) … i.e. D(P) = own·1 − up + hd2.
                    let g = (nb - (own - up + hd2)) * inv_d;
                    let old = self.p[k];
                    let old_t = self.fill[k];
                    let (new_p, new_t) = if g >= 0.0 {
                        let v = (old + omega * (g - old)).max(0.0);
                        (v, 1.0)
                    } else {
                        let den = own + hd2;
                        let t = if den > 0.0 {
                            ((nb + up) / den).clamp(0.0, 1.0)
                        } else {
                            1.0
                        };
                        (0.0, t)
                    };
                    rmax = rmax.max((g.max(0.0) - old).abs());
                    pmax = pmax.max(old);
                    tmax = tmax.max((new_t - old_t).abs());
                    self.p[k] = new_p;
                    self.fill[k] = new_t;
                }
            }
            it += 1;
            residual = (if pmax > 0.0 { rmax / pmax } else { rmax }).max(tmax);
            if residual < tol {
                return Ok((it, residual));
            }
            if !residual.is_finite() {
                break;
            }
        }
        self.valid = false;
        Err(ReynoldsError::NotConverged {
            residual,
            iterations: it,
            tolerance: tol,
        })
    }

    /// Film content θ of the last [`Cavitation::Jfo`] solve (1: full film), index as
    /// [`ReynoldsWorkspace::pressure`]; meaningless for the other models.
    pub fn film_content(&self) -> &[f64] {
        &self.fill
    }

    /// The asperity contact pressure p_c at every stored node (Pa), from the local film.
    fn contact_field(&mut self) {
        let m = self.grid.n_axial;
        if !self.kernel.has_contact() {
            self.pc.fill(0.0);
            return;
        }
        for i in 0..self.grid.n_circumferential {
            for j in 0..m {
                let h = self.h[i] + self.delta_c(i, j);
                self.pc[i * m + j] = self.kernel.contact_pressure_pa(h);
            }
        }
    }

    /// Static outputs from the current pressure field.
    fn outputs(
        &self,
        bearing: &JournalBearing,
        state: &JournalState,
        cavitation: Cavitation,
        iterations: usize,
        residual: f64,
    ) -> StaticSolution {
        let (n, m) = (self.grid.n_circumferential, self.grid.n_axial);
        let (r, l, c, mu) = (
            bearing.radius_m,
            bearing.length_m,
            bearing.radial_clearance_m,
            bearing.viscosity_pa_s,
        );
        let ps = self.pressure_scale;
        let omega = state.omega_rad_s;
        let sgn = if omega < 0.0 { -1.0 } else { 1.0 };
        let omega_ref = ps * c * c / (6.0 * mu * r * r);
        let dz = self.dzeta;
        let wz = |j: usize| if j == 0 { 0.5 * dz } else { dz };
        let [x, y] = state.position;
        let eps = x.hypot(y);
        // Force and pressure-friction integrals.
        let (mut fx, mut fy, mut fp) = (0.0, 0.0, 0.0);
        let (mut mx, mut my) = (0.0, 0.0);
        let (mut pmax, mut imax, mut jmax) = (0.0f64, 0usize, 0usize);
        let mut side = 0.0;
        let mut couette = 0.0;
        let kern = self.kernel;
        let general = !kern.smooth || self.per_node;
        let contact = kern.has_contact();
        let (mut cfx, mut cfy, mut cmax) = (0.0, 0.0, 0.0f64);
        for i in 0..n {
            let (sn, cs) = self.theta[i].sin_cos();
            let row = &self.p[i * m..(i + 1) * m];
            let mut pz = 0.0;
            for (j, &pv) in row.iter().enumerate() {
                pz += pv * wz(j);
                if pv > pmax {
                    pmax = pv;
                    imax = i;
                    jmax = j;
                }
            }
            let w = self.weight[i];
            fx += pz * cs * w;
            fy += pz * sn * w;
            mx += row[0] * cs * w;
            my += row[0] * sn * w;
            let dpdz = (row[m - 2] - 4.0 * row[m - 1]) / (2.0 * dz);
            if general {
                // Node films (edge node: δ of j = m − 1), factors of the film model.
                let hj = |j: usize| self.h[i] + self.delta_c(i, j.min(m - 1));
                let mut pzf = 0.0;
                let mut tz = 0.0;
                let mut cz = [0.0; 2];
                for j in 0..=m {
                    let h = hj(j);
                    let wt = if j == 0 || j == m { 0.5 * dz } else { dz };
                    if j < m {
                        pzf += row[j] * wz(j) * kern.poiseuille_shear(h);
                    }
                    let theta = if cavitation == Cavitation::Jfo && j < m {
                        self.fill[i * m + j]
                    } else {
                        1.0
                    };
                    tz += wt * theta * kern.couette_shear(h) / h;
                    if contact {
                        let pc = if j < m {
                            self.pc[i * m + j]
                        } else {
                            kern.contact_pressure_pa(h)
                        };
                        cmax = cmax.max(pc);
                        cz[0] += wt * pc * cs;
                        cz[1] += wt * pc * sn;
                    }
                }
                fp += pzf * self.dh[i] * w;
                side += w * kern.kz(hj(m)) * dpdz;
                couette += w * tz / (dz * m as f64);
                cfx += cz[0] * w;
                cfy += cz[1] * w;
                continue;
            }
            fp += pz * self.dh[i] * w;
            let h3 = self.h[i] * self.h[i] * self.h[i];
            side += w * h3 * dpdz;
            if cavitation == Cavitation::Jfo {
                // Striated film: shear ∝ θ; axial mean with the edge (θ = 1) included.
                let fl = &self.fill[i * m..(i + 1) * m];
                let mut tz = 0.5 * dz; // edge node, flooded
                for (j, &t) in fl.iter().enumerate() {
                    tz += t * wz(j);
                }
                couette += w / self.h[i] * tz / (dz * m as f64);
            } else {
                couette += w / self.h[i];
            }
        }
        if self.any_cut {
            // Cut cells: the trapezoid weight of a node next to a groove edge assumes a
            // linear pressure over its whole interval; the ghost solution is linear from the
            // node to the edge at δ and equal to the edge value beyond. Replace the node's
            // half-interval share (w/2)(P − P_s) by (w/2)(δ/h)(P − P_s): continuous as the
            // edge crosses a node (δ → 0: P → P_s; δ = h: no change).
            for i in 0..n {
                if self.cut_rows[i] == 0 {
                    continue;
                }
                let (sn, cs) = self.theta[i].sin_cos();
                let half_w = 0.5 * self.weight[i];
                for (fac, pe, rows) in [
                    (self.cut_fe[i], self.cut_pe[i], self.cut_re[i]),
                    (self.cut_fw[i], self.cut_pw[i], self.cut_rw[i]),
                ] {
                    for j in 0..rows {
                        let k = i * m + j;
                        if self.kind[k] != FREE {
                            continue;
                        }
                        let corr = -half_w * (1.0 - 1.0 / fac) * (self.p[k] - pe);
                        let shear = if general {
                            kern.poiseuille_shear(self.h[i] + self.delta_c(i, j))
                        } else {
                            1.0
                        };
                        fx += corr * wz(j) * cs;
                        fy += corr * wz(j) * sn;
                        fp += corr * wz(j) * shear * self.dh[i];
                        if j == 0 {
                            mx += corr * cs;
                            my += corr * sn;
                        }
                    }
                }
            }
        }
        let area = 2.0 * ps * r * r;
        let film_force = [-area * fx, -area * fy];
        let contact_force = [-2.0 * r * r * cfx, -2.0 * r * r * cfy];
        let force = if contact {
            [
                film_force[0] + contact_force[0],
                film_force[1] + contact_force[1],
            ]
        } else {
            film_force
        };
        let load = force[0].hypot(force[1]);
        let load_angle = (-force[1]).atan2(-force[0]);
        // Attitude: angle from the load to the displacement in the rotation sense.
        let pos_angle = self.theta_min;
        let attitude = if eps > 0.0 && load > 0.0 {
            let d = sgn * (pos_angle - load_angle);
            (d + PI).rem_euclid(TAU) - PI
        } else {
            0.0
        };
        let n_rps = omega.abs() / TAU;
        let unit_load = load / (l * 2.0 * r);
        let sommerfeld = if load > 0.0 {
            mu * n_rps / unit_load * (r / c) * (r / c)
        } else {
            f64::INFINITY
        };
        // Friction: Couette over the full film, Poiseuille by parts, −½∫p ∂h/∂x.
        let f_couette = mu * omega.abs() * r * r * l / c * couette;
        let f_pressure = -sgn * (c / (2.0 * r)) * area * fp;
        let friction = f_couette + f_pressure;
        let friction_coefficient = if load > 0.0 {
            friction / load
        } else {
            f64::INFINITY
        };
        let unwrap = |a: f64, b: f64| {
            // b − a as a signed angle in (−π, π]
            let d = (b - a).rem_euclid(TAU);
            if d > PI {
                d - TAU
            } else {
                d
            }
        };
        // Inlet flow through h_max (node n/2), one-sided downstream derivative.
        let ih = n / 2;
        let step = |k: isize| -> usize { (ih as isize + k).rem_euclid(n as isize) as usize };
        let (i1, i2) = if sgn > 0.0 {
            (step(1), step(2))
        } else {
            (step(-1), step(-2))
        };
        let h1 = unwrap(self.theta[ih], self.theta[i1]);
        let h2 = unwrap(self.theta[i1], self.theta[i2]);
        let c0 = -(2.0 * h1 + h2) / (h1 * (h1 + h2));
        let c1 = (h1 + h2) / (h1 * h2);
        let c2 = -h1 / (h2 * (h1 + h2));
        let mut grad_int = 0.0;
        // General film: Σ wz·(φ_x g_x H̃³)·∂P/∂Θ and Σ (trapezoid, edge included)·content.
        let (mut grad_gen, mut content_gen) = (0.0, 0.0);
        for j in 0..m {
            let g = c0 * self.p[ih * m + j] + c1 * self.p[i1 * m + j] + c2 * self.p[i2 * m + j];
            grad_int += g * wz(j);
            if general {
                let h = self.h[ih] + self.delta_c(ih, j);
                let theta = if cavitation == Cavitation::Jfo {
                    self.fill[ih * m + j]
                } else {
                    1.0
                };
                grad_gen += g * wz(j) * kern.kx(h);
                content_gen += wz(j) * theta * kern.content(h);
            }
        }
        if general {
            content_gen += 0.5 * dz * kern.content(self.h[ih] + self.delta_c(ih, m - 1));
        }
        let hh = self.h[ih];
        // Couette part carries the film content (θ = 1 except for Jfo in a cavitated zone).
        let content = if cavitation == Cavitation::Jfo {
            let mut tz = 0.5 * dz;
            for j in 0..m {
                tz += self.fill[ih * m + j] * wz(j);
            }
            tz / (dz * m as f64)
        } else {
            1.0
        };
        let q_inlet = if general {
            sgn * 0.5 * r * c * 2.0 * r * (omega * content_gen - omega_ref * grad_gen)
        } else {
            sgn * 0.5
                * r
                * c
                * (omega * hh * content * l - omega_ref * hh * hh * hh * 2.0 * r * grad_int)
        };
        let q_side = -c * r * r * omega_ref * side;
        let flow_variable = if n_rps > 0.0 {
            q_inlet / (r * c * n_rps * l)
        } else {
            0.0
        };
        // Peak: parabola through the nodal maximum and its circumferential neighbours.
        let (pmax, theta_pmax) = {
            let (ia, ib) = ((imax + n - 1) % n, (imax + 1) % n);
            let t0 = self.theta[imax];
            let ha = unwrap(t0, self.theta[ia]);
            let hb = unwrap(t0, self.theta[ib]);
            let (pa, pb) = (self.p[ia * m + jmax], self.p[ib * m + jmax]);
            // p(t) = pmax + b t + c t², through (ha, pa) and (hb, pb).
            let c = ((pa - pmax) / ha - (pb - pmax) / hb) / (ha - hb);
            let b = (pa - pmax) / ha - c * ha;
            // Not on a groove plateau (fixed nodes) or a flat top.
            let interior = self.kind[imax * m + jmax] == FREE && pa < pmax && pb < pmax;
            if interior && pmax > 0.0 && c < 0.0 {
                let t = (-b / (2.0 * c)).clamp(ha.min(hb), ha.max(hb));
                (pmax + b * t + c * t * t, t0 + t)
            } else {
                (pmax, t0)
            }
        };
        let from_hmax = (sgn * (theta_pmax - self.theta[ih])).rem_euclid(TAU);
        StaticSolution {
            cavitation,
            force_n: force,
            load_n: load,
            film_force_n: film_force,
            film_load_n: film_force[0].hypot(film_force[1]),
            contact_force_n: contact_force,
            contact_load_n: contact_force[0].hypot(contact_force[1]),
            max_contact_pressure_pa: cmax,
            load_angle_rad: load_angle,
            attitude_rad: attitude,
            sommerfeld,
            eccentricity: eps,
            min_film_m: c * (1.0 - eps),
            min_film_angle_rad: pos_angle,
            max_pressure_pa: pmax * ps,
            max_pressure_angle_rad: theta_pmax.rem_euclid(TAU),
            max_pressure_from_hmax_rad: from_hmax,
            load_over_max_pressure: if pmax > 0.0 {
                unit_load / (pmax * ps)
            } else {
                0.0
            },
            friction_force_n: friction,
            friction_torque_n_m: -sgn * r * friction,
            friction_coefficient,
            friction_variable: friction_coefficient * r / c,
            inlet_flow_m3_s: q_inlet,
            side_flow_m3_s: q_side,
            flow_variable,
            side_flow_ratio: if q_inlet != 0.0 {
                q_side / q_inlet
            } else {
                0.0
            },
            midplane_force_n_per_m: [-ps * r * mx, -ps * r * my],
            pressure_scale_pa: ps,
            iterations,
            residual,
        }
    }
}
