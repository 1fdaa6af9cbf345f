//! Film ↔ bush relaxation iteration (spec §5.6), generic over the film solver and the
//! compliance operator.

use super::Compliance;
use crate::error::{require_count_at_least, InputError};

/// Settings of [`couple`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingSettings {
    /// Relaxation ω of the deformation update δ ← δ + ω(D·p − δ), in (0, 1]; spec §5.6:
    /// 0.1–0.3.
    pub relaxation: f64,
    /// Stop when ‖p_new − p_old‖₂/‖p_new‖₂ < tolerance between two successive film solves
    /// (spec: 10⁻⁴), in (0, 0.1).
    pub tolerance: f64,
    /// Largest number of relaxation steps (film solves after the first), ≥ 1.
    pub max_iterations: usize,
}

impl Default for CouplingSettings {
    /// ω = 0.2, tolerance 10⁻⁴ (spec §5.6), 500 steps.
    fn default() -> Self {
        Self {
            relaxation: 0.2,
            tolerance: 1e-4,
            max_iterations: 500,
        }
    }
}

impl CouplingSettings {
    /// Checks the ranges above.
    pub fn validate(&self) -> Result<(), InputError> {
        if !(self.relaxation > 0.0 && self.relaxation <= 1.0) {
            return Err(InputError::range(
                "bush.coupling.relaxation",
                self.relaxation,
                "(0, 1] (spec 5.6: 0.1-0.3)",
            ));
        }
        if !(self.tolerance > 0.0 && self.tolerance < 0.1) {
            return Err(InputError::range(
                "bush.coupling.tolerance",
                self.tolerance,
                "(0, 0.1)",
            ));
        }
        require_count_at_least("bush.coupling.max_iterations", self.max_iterations, 1)
    }
}

/// Scratch space of [`couple`] for fields of one length (allocate once, reuse).
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingWorkspace {
    previous: Vec<f64>,
    target: Vec<f64>,
}

impl CouplingWorkspace {
    /// Scratch for fields of `len` nodes.
    pub fn new(len: usize) -> Self {
        Self {
            previous: vec![0.0; len],
            target: vec![0.0; len],
        }
    }

    /// Field length this workspace serves.
    pub fn len(&self) -> usize {
        self.previous.len()
    }

    /// Whether the length is 0.
    pub fn is_empty(&self) -> bool {
        self.previous.is_empty()
    }
}

/// Outcome of a converged [`couple`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingReport {
    /// Relaxation steps done (film solves after the first).
    pub iterations: usize,
    /// Final ‖Δp‖₂/‖p‖₂ between the last two film solves.
    pub residual: f64,
    /// Final deformation mismatch ‖D·p − δ‖₂/‖D·p‖₂ (0 when D·p = 0): how far the
    /// returned (δ, p) pair is from the exact fixed point δ = D·p.
    pub deformation_mismatch: f64,
    /// Largest |δ|, m.
    pub max_deformation_m: f64,
}

/// Errors of [`couple`]; `E` is the film solver's error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CouplingError<E> {
    /// Bad settings or field lengths.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The film solver failed.
    #[error("film solver failed inside the bush coupling: {0}")]
    Film(E),
    /// No convergence within `max_iterations`.
    #[error("bush coupling did not converge: residual |dp|/|p| = {residual:e} > tolerance {tolerance:e} after {iterations} steps")]
    NotConverged {
        /// Last ‖Δp‖/‖p‖.
        residual: f64,
        /// Steps done.
        iterations: usize,
        /// Requested tolerance.
        tolerance: f64,
    },
}

/// Iterates film pressure ↔ bush deformation to a fixed point δ = D·p (spec §5.6).
///
/// `solve(deformation_m, pressure_pa)` must solve the film for the given bush deformation
/// (h = h_rigid + δ, the layout of the nodes being the solver's) and write the **total**
/// pressure it produces, film plus asperity contact (p̄ + p_c), into `pressure_pa`.
/// `deformation_m` holds the starting deformation (zeros for a rigid start) and on return
/// the converged one; `pressure_pa` the matching pressure. Each step: δ* = D·p,
/// δ ← δ + ω(δ* − δ), re-solve; stop when ‖Δp‖/‖p‖ < tolerance (a zero pressure twice is
/// converged). Allocates nothing; the film solver's error is returned as
/// [`CouplingError::Film`], non-convergence as [`CouplingError::NotConverged`] with the
/// residual.
pub fn couple<C, F, E>(
    bush: &mut C,
    settings: &CouplingSettings,
    workspace: &mut CouplingWorkspace,
    deformation_m: &mut [f64],
    pressure_pa: &mut [f64],
    mut solve: F,
) -> Result<CouplingReport, CouplingError<E>>
where
    C: Compliance + ?Sized,
    F: FnMut(&[f64], &mut [f64]) -> Result<(), E>,
{
    settings.validate()?;
    let n = deformation_m.len();
    if pressure_pa.len() != n || workspace.len() != n {
        return Err(InputError::range(
            "bush.coupling field lengths",
            format!(
                "deformation {n}, pressure {}, workspace {}",
                pressure_pa.len(),
                workspace.len()
            ),
            "all equal",
        )
        .into());
    }
    let omega = settings.relaxation;
    solve(deformation_m, pressure_pa).map_err(CouplingError::Film)?;
    let mut residual = f64::INFINITY;
    let mut done = 0;
    for it in 1..=settings.max_iterations {
        done = it;
        bush.deform(pressure_pa, &mut workspace.target);
        for (d, t) in deformation_m.iter_mut().zip(&workspace.target) {
            *d += omega * (t - *d);
        }
        workspace.previous.copy_from_slice(pressure_pa);
        solve(deformation_m, pressure_pa).map_err(CouplingError::Film)?;
        let (mut dp2, mut p2) = (0.0, 0.0);
        for (p, q) in pressure_pa.iter().zip(&workspace.previous) {
            dp2 += (p - q) * (p - q);
            p2 += p * p;
        }
        residual = if p2 > 0.0 {
            (dp2 / p2).sqrt()
        } else if dp2 == 0.0 {
            0.0
        } else {
            f64::INFINITY
        };
        if residual.is_nan() {
            break; // NaN from the film: reported below with its step
        }
        if residual < settings.tolerance {
            bush.deform(pressure_pa, &mut workspace.target);
            let (mut e2, mut t2, mut dmax) = (0.0, 0.0, 0.0f64);
            for (d, t) in deformation_m.iter().zip(&workspace.target) {
                e2 += (t - d) * (t - d);
                t2 += t * t;
                dmax = dmax.max(d.abs());
            }
            return Ok(CouplingReport {
                iterations: it,
                residual,
                deformation_mismatch: if t2 > 0.0 {
                    (e2 / t2).sqrt()
                } else {
                    e2.sqrt()
                },
                max_deformation_m: dmax,
            });
        }
    }
    Err(CouplingError::NotConverged {
        residual,
        iterations: done,
        tolerance: settings.tolerance,
    })
}
