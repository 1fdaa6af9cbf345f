//! The elastic bush in the static finite solver (spec seed000 §5.6, §5.8): the film pressure
//! deforms the bush, the deformation opens the film, and the two are iterated to a fixed
//! point with [`bush::couple`]; a load-driven Newton ([`solve_elastic_equilibrium`]) runs the
//! coupled solve inside every force evaluation.
//!
//! # Model
//! The housing is rigid; the bush's inner surface moves outward by δ(Θ, z) = D·(p̄ + p_c)
//! (total pressure, film plus asperity contact, Pa; δ in m), so the film is
//! h = C − X cos Θ − Y sin Θ + δ ([`ReynoldsWorkspace::set_deformation`]). Three bush models
//! ([`BushModel`]):
//! - `Rigid`: δ = 0, the plain solver;
//! - `Winkler`: the local constrained column δ = t(1+ν)(1−2ν)/((1−ν)E)·p
//!   ([`bush::WinklerCompliance`]);
//! - `Influence`: the 2-D influence operator of the bush surface ([`bush::SurfaceCompliance`],
//!   the bonded layer with restrained end faces, Fourier solution), which spreads a load over
//!   neighbouring nodes and makes δ vanish more gently toward the edges.
//!
//! # Nodes and reuse
//! The compliance is built once per geometry (R, L) and grid ([`ElasticSolver::new`]) and
//! reused for every state. The solver's circumferential nodes Θᵢ follow the journal position
//! (node 0 on h_min, [`node_angles`]), so the influence operator is re-bound to the nodes of
//! each state ([`bush::SurfaceDeformer::new`], no allocation; its interpolation to the
//! operator's uniform grid does the re-mapping). The converged deformation of one state is
//! the starting deformation of the next (indexed per node, i.e. relative to h_min, which is
//! where the deformation sits), so neighbouring states of a Newton iteration or a sweep
//! converge in a few relaxation steps.
//!
//! # Limits
//! The journal position stays inside the rigid clearance (ε < 1): a soft bush that would let
//! the journal move beyond C is outside this model's range (the Newton caps ε at
//! [`EquilibriumSettings::max_eccentricity`]). The Jacobian of the elastic Newton is a
//! forward difference of the coupled force; the coupling's own tolerance sets the noise floor
//! of the force, so the load balance cannot be tighter than about the coupling tolerance
//! (see [`solve_elastic_equilibrium`]).

use super::equilibrium::{newton_equilibrium, solve_equilibrium, FilmForce};
use super::solver::{ReynoldsWorkspace, StaticSolution};
use super::{
    grid_stretch, Cavitation, Equilibrium, EquilibriumSettings, GridSpec, JournalBearing,
    JournalState, ReynoldsError,
};
use crate::error::InputError;
use crate::model::bearing::bush::{
    self, BushMaterial, Compliance, CouplingError, CouplingSettings, CouplingWorkspace,
    SurfaceCompliance, SurfaceDeformer, WinklerCompliance,
};
use std::f64::consts::TAU;

/// Which bush deformation the static solver includes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BushModel {
    /// Rigid bush (δ = 0).
    #[default]
    Rigid,
    /// Local Winkler (constrained-column) compliance.
    Winkler,
    /// 2-D influence operator of the bush surface (bonded layer, Fourier solution).
    Influence,
}

/// The elastic bush of a static solve: model, material and the relaxation settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElasticBush {
    /// Deformation model.
    pub model: BushModel,
    /// Material and wall thickness.
    pub material: BushMaterial,
    /// Relaxation scheme and ω, tolerance on ‖Δp‖/‖p‖ and step limit of the coupling.
    pub coupling: CouplingSettings,
}

impl ElasticBush {
    /// The spec §11 nitrile bush (E = 7.8 MPa, ν = 0.47, t = 10 mm) with the given model and
    /// the default coupling (Aitken relaxation started at ω = 0.2 \[REC\], tolerance 10⁻⁴,
    /// 500 steps).
    pub fn nitrile(model: BushModel) -> Self {
        Self {
            model,
            material: BushMaterial {
                modulus_pa: 7.8e6,
                poisson: 0.47,
                thickness_m: 0.01,
            },
            coupling: CouplingSettings::default(),
        }
    }

    /// Checks the material (unless rigid) and the coupling settings.
    pub fn validate(&self) -> Result<(), InputError> {
        if self.model != BushModel::Rigid {
            self.material.validate()?;
        }
        self.coupling.validate()
    }
}

/// Outcome of one coupled solve.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElasticReport {
    /// Relaxation steps (film solves after the first); 0 for a rigid bush.
    pub iterations: usize,
    /// Final ‖Δp‖₂/‖p‖₂ between the last two film solves.
    pub residual: f64,
    /// Final ‖D·p − δ‖₂/‖D·p‖₂ of the returned state.
    pub deformation_mismatch: f64,
    /// Largest deformation δ, m.
    pub max_deformation_m: f64,
    /// Smallest film of the deformed bush, min over the nodes of C·H(Θᵢ) + δᵢⱼ, m (the
    /// rigid C(1 − ε) for a rigid bush; [`StaticSolution::min_film_m`] is the rigid value).
    pub min_film_m: f64,
}

/// The compliance operator of one geometry and grid.
#[derive(Debug)]
enum Operator {
    Rigid,
    Winkler(WinklerCompliance),
    Influence(Box<SurfaceCompliance>),
}

/// Reusable elastic static solver for one bearing geometry (R, L) and grid: the compliance
/// operator (built once), the deformation and pressure fields and the coupling scratch.
/// [`ElasticSolver::new`] allocates; [`ElasticSolver::solve`] allocates nothing.
#[derive(Debug)]
pub struct ElasticSolver {
    bush: ElasticBush,
    operator: Operator,
    grid: GridSpec,
    radius_m: f64,
    length_m: f64,
    scratch: CouplingWorkspace,
    /// Deformation δ, m (index i·n_axial + j as [`ReynoldsWorkspace::pressure`]).
    deformation: Vec<f64>,
    /// Total pressure p̄ + p_c of the last solve, Pa (same index).
    pressure: Vec<f64>,
    /// A saved copy of `deformation` (perturbation solves restart from the base state).
    saved: Vec<f64>,
    /// Nodes Θᵢ of the current state, rad.
    theta: Vec<f64>,
}

impl ElasticSolver {
    /// Builds the compliance of `bush` for `bearing` (its radius and length) on `grid` (the
    /// influence operator uses the grid's n_circumferential uniform nodes and n_axial axial
    /// intervals).
    pub fn new(
        bush: &ElasticBush,
        bearing: &JournalBearing,
        grid: GridSpec,
    ) -> Result<Self, InputError> {
        bush.validate()?;
        bearing.validate()?;
        grid.validate()?;
        let (n, m) = (grid.n_circumferential, grid.n_axial);
        let operator = match bush.model {
            BushModel::Rigid => Operator::Rigid,
            BushModel::Winkler => Operator::Winkler(WinklerCompliance::new(&bush.material)?),
            BushModel::Influence => Operator::Influence(Box::new(SurfaceCompliance::new(
                &bush.material,
                bearing.radius_m,
                0.5 * bearing.length_m,
                n,
                m,
            )?)),
        };
        Ok(Self {
            bush: *bush,
            operator,
            grid,
            radius_m: bearing.radius_m,
            length_m: bearing.length_m,
            scratch: CouplingWorkspace::new(n * m),
            deformation: vec![0.0; n * m],
            pressure: vec![0.0; n * m],
            saved: vec![0.0; n * m],
            theta: vec![0.0; n],
        })
    }

    /// The bush.
    pub fn bush(&self) -> &ElasticBush {
        &self.bush
    }

    /// Replaces the coupling settings (validated).
    pub fn set_coupling(&mut self, coupling: CouplingSettings) -> Result<(), InputError> {
        coupling.validate()?;
        self.bush.coupling = coupling;
        Ok(())
    }

    /// Deformation δ of the last solve, m, index i·n_axial + j (j < n_axial) on the nodes
    /// Θᵢ of that solve ([`ReynoldsWorkspace::theta`]).
    pub fn deformation(&self) -> &[f64] {
        &self.deformation
    }

    /// Total pressure p̄ + p_c of the last solve, Pa (same index).
    pub fn total_pressure(&self) -> &[f64] {
        &self.pressure
    }

    /// Forgets the deformation (the next solve starts from the rigid bush).
    pub fn reset(&mut self) {
        self.deformation.fill(0.0);
    }

    pub(crate) fn save(&mut self) {
        self.saved.copy_from_slice(&self.deformation);
    }

    pub(crate) fn restore(&mut self) {
        self.deformation.copy_from_slice(&self.saved);
    }

    /// Solves the film with the bush deformation at `state` (journal position, velocity and
    /// speed), the coupling started from the previous solve's deformation. Returns the
    /// static solution of the converged state (computed with the returned deformation) and
    /// the coupling report. A rigid bush clears the workspace's deformation and solves
    /// once. Leaves the converged deformation set on `ws`. Errors: bad input (a different
    /// grid or geometry than at construction names the field), the film solver's error, or
    /// [`ReynoldsError::BushNotConverged`] with the residual (the deformation is then
    /// reset, so the next solve starts rigid). Allocates nothing.
    pub fn solve(
        &mut self,
        ws: &mut ReynoldsWorkspace,
        bearing: &JournalBearing,
        state: &JournalState,
        cavitation: Cavitation,
    ) -> Result<(StaticSolution, ElasticReport), ReynoldsError> {
        self.check(ws, bearing)?;
        state.validate()?;
        let Self {
            bush,
            operator,
            grid,
            scratch,
            deformation,
            pressure,
            theta,
            ..
        } = self;
        let mut solve_film = |d: &[f64], p: &mut [f64]| -> Result<StaticSolution, ReynoldsError> {
            ws.set_deformation(d)?;
            let s = ws.solve(bearing, state, cavitation)?;
            let scale = ws.pressure_scale_pa();
            for ((o, pd), pc) in p.iter_mut().zip(ws.pressure()).zip(ws.contact_pressure()) {
                *o = pd * scale + pc;
            }
            Ok(s)
        };
        let mut last = None;
        let mut solve = |d: &[f64], p: &mut [f64]| -> Result<(), ReynoldsError> {
            last = Some(solve_film(d, p)?);
            Ok(())
        };
        let result = match operator {
            Operator::Rigid => {
                ws.clear_deformation();
                let s = ws.solve(bearing, state, cavitation)?;
                let report = ElasticReport {
                    min_film_m: s.min_film_m,
                    ..ElasticReport::default()
                };
                return Ok((s, report));
            }
            Operator::Winkler(w) => bush::couple(
                w,
                &bush.coupling,
                scratch,
                deformation,
                pressure,
                &mut solve,
            ),
            Operator::Influence(surface) => {
                node_angles(*grid, state.position, theta);
                let mut deformer = SurfaceDeformer::new(surface, theta)?;
                bush::couple(
                    &mut deformer as &mut dyn Compliance,
                    &bush.coupling,
                    scratch,
                    deformation,
                    pressure,
                    &mut solve,
                )
            }
        };
        match result {
            Ok(r) => {
                let [x, y] = state.position;
                let c = bearing.radial_clearance_m;
                let m = grid.n_axial;
                let mut hmin = f64::INFINITY;
                for (i, t) in ws.theta().iter().enumerate() {
                    let h = c * (1.0 - x * t.cos() - y * t.sin());
                    for d in &deformation[i * m..(i + 1) * m] {
                        hmin = hmin.min(h + d);
                    }
                }
                Ok((
                    last.expect("couple solved the film at least once"),
                    ElasticReport {
                        iterations: r.iterations,
                        residual: r.residual,
                        deformation_mismatch: r.deformation_mismatch,
                        max_deformation_m: r.max_deformation_m,
                        min_film_m: hmin,
                    },
                ))
            }
            Err(e) => {
                deformation.fill(0.0);
                Err(match e {
                    CouplingError::Input(i) => i.into(),
                    CouplingError::Film(f) => f,
                    CouplingError::NotConverged {
                        residual,
                        iterations,
                        tolerance,
                    } => ReynoldsError::BushNotConverged {
                        residual,
                        iterations,
                        tolerance,
                    },
                })
            }
        }
    }

    /// The workspace's grid and the bearing's R and L must be those the compliance was built
    /// for.
    fn check(&self, ws: &ReynoldsWorkspace, bearing: &JournalBearing) -> Result<(), InputError> {
        let g = ws.grid();
        if g.n_circumferential != self.grid.n_circumferential || g.n_axial != self.grid.n_axial {
            return Err(InputError::range(
                "bush.grid",
                format!("{} x {}", g.n_circumferential, g.n_axial),
                format!(
                    "the grid the compliance was built for, {} x {}",
                    self.grid.n_circumferential, self.grid.n_axial
                ),
            ));
        }
        if bearing.radius_m != self.radius_m {
            return Err(InputError::range(
                "bearing.radius_m",
                bearing.radius_m,
                format!("{} (the compliance's radius)", self.radius_m),
            ));
        }
        if bearing.length_m != self.length_m {
            return Err(InputError::range(
                "bearing.length_m",
                bearing.length_m,
                format!("{} (the compliance's length)", self.length_m),
            ));
        }
        Ok(())
    }
}

/// The circumferential nodes Θᵢ (rad) the finite solver uses for a journal at `position`
/// (units of C) on `grid`: Θᵢ = Θ_min + ξᵢ − β sin ξᵢ, ξᵢ = 2πi/n, Θ_min = atan2(y, x),
/// β = [`grid_stretch`]\(ε\) when the grid adapts (else 0) — the same arithmetic as the
/// solver, so the values equal [`ReynoldsWorkspace::theta`] after a solve at that position.
///
/// # Panics
/// If `out.len()` differs from `grid.n_circumferential`.
pub fn node_angles(grid: GridSpec, position: [f64; 2], out: &mut [f64]) {
    let n = grid.n_circumferential;
    assert_eq!(out.len(), n, "node_angles: output length");
    let [x, y] = position;
    let beta = if grid.adapt_to_eccentricity {
        grid_stretch(x.hypot(y))
    } else {
        0.0
    };
    let t0 = y.atan2(x);
    let dxi = TAU / n as f64;
    for (i, t) in out.iter_mut().enumerate() {
        let xi = dxi * i as f64;
        *t = t0 + xi - beta * xi.sin();
    }
}

/// The coupled (film + bush) solver as a [`FilmForce`] (force in N, journal at rest): the
/// total force film + asperity contact of the converged elastic state.
pub struct ElasticFilm<'a> {
    /// Film workspace.
    pub workspace: &'a mut ReynoldsWorkspace,
    /// The elastic solver (its last deformation starts the next coupling).
    pub solver: &'a mut ElasticSolver,
    /// Bearing.
    pub bearing: &'a JournalBearing,
    /// Signed journal speed, rad/s.
    pub omega_rad_s: f64,
    /// Cavitation model.
    pub cavitation: Cavitation,
    /// Forward-difference step of the Jacobian, units of C.
    pub step: f64,
    /// Report of the last force evaluation.
    pub last_report: ElasticReport,
    /// Solution of the last force evaluation (`None` before the first).
    pub last_solution: Option<StaticSolution>,
}

impl FilmForce for ElasticFilm<'_> {
    fn film_force(&mut self, position: [f64; 2]) -> Result<[f64; 2], ReynoldsError> {
        let state = JournalState::at_rest(position[0], position[1], self.omega_rad_s);
        let (s, r) = self
            .solver
            .solve(self.workspace, self.bearing, &state, self.cavitation)?;
        self.last_report = r;
        self.last_solution = Some(s);
        Ok(s.force_n)
    }

    /// Forward differences of the coupled force from the base force; each perturbed
    /// coupling restarts from the base deformation and pressure, and both are restored
    /// afterwards.
    fn jacobian(
        &mut self,
        position: [f64; 2],
        force: [f64; 2],
    ) -> Result<[[f64; 2]; 2], ReynoldsError> {
        self.workspace.save_pressure();
        self.solver.save();
        let (base, base_solution) = (self.last_report, self.last_solution);
        let mut j = [[0.0; 2]; 2];
        for c in 0..2 {
            let mut a = position;
            a[c] += self.step;
            self.workspace.restore_pressure();
            self.solver.restore();
            let fa = self.film_force(a)?;
            for r in 0..2 {
                j[r][c] = (fa[r] - force[r]) / self.step;
            }
        }
        self.workspace.restore_pressure();
        self.solver.restore();
        self.last_report = base;
        self.last_solution = base_solution;
        Ok(j)
    }
}

/// Jacobian step of the elastic Newton, units of C: large enough that the coupling's
/// force noise (≈ its tolerance × |F|) stays a small part of the difference (at the default
/// 10⁻⁴ tolerance and a stiffness ~|W|/0.1C the relative Jacobian error is ~10⁻⁴·0.1/10⁻³ =
/// 1 %), small enough that the curvature error is ~1 %.
pub const ELASTIC_JACOBIAN_STEP: f64 = 1e-3;

/// Equilibrium of the bearing with an elastic bush under `load_n` (N, bearing frame) at
/// `omega_rad_s`: first the rigid equilibrium ([`solve_equilibrium`]), then the Newton of
/// [`newton_equilibrium`] with the coupled solve in every force evaluation
/// ([`ElasticFilm`], Jacobian step [`ELASTIC_JACOBIAN_STEP`]), started from the rigid
/// position. Returns the equilibrium (its `residual` is the load balance |F + W|/|W| of the
/// returned solution), the static solution and coupling report at it (with the converged
/// deformation left in `solver` and on `ws`).
///
/// The force of a coupled solve carries the coupling's truncation error (≈ its tolerance,
/// relative), so `settings.tolerance` should not be below the coupling tolerance: the Newton
/// then stalls and reports [`ReynoldsError::EquilibriumNotConverged`] with the residual it
/// reached.
pub fn solve_elastic_equilibrium(
    ws: &mut ReynoldsWorkspace,
    solver: &mut ElasticSolver,
    bearing: &JournalBearing,
    load_n: [f64; 2],
    omega_rad_s: f64,
    cavitation: Cavitation,
    settings: &EquilibriumSettings,
) -> Result<(Equilibrium, StaticSolution, ElasticReport), ReynoldsError> {
    ws.clear_deformation();
    let (rigid, sol) = solve_equilibrium(ws, bearing, load_n, omega_rad_s, cavitation, settings)?;
    if solver.bush.model == BushModel::Rigid {
        let report = ElasticReport {
            min_film_m: sol.min_film_m,
            ..ElasticReport::default()
        };
        return Ok((rigid, sol, report));
    }
    let mut film = ElasticFilm {
        workspace: ws,
        solver,
        bearing,
        omega_rad_s,
        cavitation,
        step: ELASTIC_JACOBIAN_STEP,
        last_report: ElasticReport::default(),
        last_solution: None,
    };
    let eq = newton_equilibrium(&mut film, load_n, rigid.position, settings)?;
    // The Newton's last force evaluation is at the accepted position (no Jacobian after
    // it), so its solution and deformation are those of the equilibrium.
    let sol = film
        .last_solution
        .expect("the Newton evaluated the force at least once");
    Ok((eq, sol, film.last_report))
}
