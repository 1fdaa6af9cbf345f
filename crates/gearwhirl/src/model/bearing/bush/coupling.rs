//! Film ↔ bush relaxation iteration (spec §5.6), generic over the film solver and the
//! compliance operator.
//!
//! Two relaxation schemes ([`RelaxationScheme`]) of the deformation residual
//! r_k = D·p_k − δ_k, both updating δ_{k+1} = δ_k + ω_k r_k:
//! - `Fixed`: ω_k = ω (spec §5.6: 0.1–0.3). It contracts at the rate |1 − ω(1 + g)| on a
//!   mode of gain g (of −D·∂p/∂δ), so it diverges once ω(1 + g) > 2: a soft bush on a short,
//!   highly loaded bearing (L/D = 0.4, ε ≈ 0.88 with the nitrile bush) fails at ω = 0.2.
//! - `Aitken` (default, \[REC\]: the spec names only a fixed ω): the dynamic Aitken Δ²
//!   relaxation of Irons & Tuck (1969) in the form of Küttler & Wall (2008),
//!   ω_{k+1} = −ω_k (r_k · (r_{k+1} − r_k)) / ‖r_{k+1} − r_k‖², the first step with
//!   `relaxation`, ω clamped to the interval from [`AITKEN_MIN_RELAXATION`] to
//!   [`AITKEN_MAX_RELAXATION`]. On a single mode of gain g it gives ω = 1/(1 + g) after one
//!   step (the secant of the residual), i.e. the exact step; on many modes it tracks the
//!   dominant one, so a wide spread of gains still converges slowly (see
//!   docs/theory-bush.md §5).

use super::Compliance;
use crate::error::{require_count_at_least, InputError};

/// Smallest Aitken relaxation factor \[REC\]: keeps every step a (small) move along the
/// residual when the secant estimate is negative or tiny (a noisy or non-monotone residual),
/// so the iteration cannot stall at ω = 0.
pub const AITKEN_MIN_RELAXATION: f64 = 1e-3;

/// Largest Aitken relaxation factor \[REC\]: the plain fixed-point step. The film ↔ bush map
/// has negative gain (more deformation, a thicker film, less pressure), so the optimum
/// 1/(1 + g) is ≤ 1; over-relaxation is never needed and would risk a negative film.
pub const AITKEN_MAX_RELAXATION: f64 = 1.0;

/// How the relaxation factor ω of [`couple`] is chosen at each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RelaxationScheme {
    /// ω = [`CouplingSettings::relaxation`] at every step (spec §5.6).
    Fixed,
    /// Dynamic Aitken Δ² relaxation (Irons–Tuck, Küttler–Wall), started at
    /// [`CouplingSettings::relaxation`] and clamped to
    /// \[[`AITKEN_MIN_RELAXATION`], [`AITKEN_MAX_RELAXATION`]\] (default, \[REC\]).
    #[default]
    Aitken,
}

impl RelaxationScheme {
    /// The study-file name (`"fixed"`, `"aitken"`).
    pub fn name(self) -> &'static str {
        match self {
            RelaxationScheme::Fixed => "fixed",
            RelaxationScheme::Aitken => "aitken",
        }
    }
}

/// Settings of [`couple`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CouplingSettings {
    /// How ω is chosen: fixed, or dynamic Aitken (default, \[REC\]).
    pub scheme: RelaxationScheme,
    /// Relaxation ω of the deformation update δ ← δ + ω(D·p − δ), in (0, 1]; spec §5.6:
    /// 0.1–0.3. With [`RelaxationScheme::Aitken`] the ω of the first step only.
    pub relaxation: f64,
    /// Stop when ‖p_new − p_old‖₂/‖p_new‖₂ < tolerance between two successive film solves
    /// (spec: 10⁻⁴), in (0, 0.1).
    pub tolerance: f64,
    /// Largest number of relaxation steps (film solves after the first), ≥ 1.
    pub max_iterations: usize,
}

impl Default for CouplingSettings {
    /// Aitken started at ω = 0.2, tolerance 10⁻⁴ (spec §5.6), 500 steps.
    fn default() -> Self {
        Self {
            scheme: RelaxationScheme::Aitken,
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
    /// Deformation residual r = D·p − δ of the previous step (Aitken).
    residual: Vec<f64>,
}

impl CouplingWorkspace {
    /// Scratch for fields of `len` nodes.
    pub fn new(len: usize) -> Self {
        Self {
            previous: vec![0.0; len],
            target: vec![0.0; len],
            residual: vec![0.0; len],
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
/// converged). ω is [`CouplingSettings::relaxation`] at every step ([`RelaxationScheme::Fixed`])
/// or, after the first step, the clamped Aitken update of the module docs
/// ([`RelaxationScheme::Aitken`]; when ‖r_{k+1} − r_k‖ = 0 or the update is not finite the
/// previous ω is kept). With Aitken a step the film solver rejects (e.g. a deformation that
/// closes the film, which a large first step from a rigid start can produce) is retried from
/// the same δ with ω halved, as long as ω/2 ≥ [`AITKEN_MIN_RELAXATION`]; every film solve
/// after the first, rejected ones included, counts as a step. `Fixed` returns the film
/// error at once (the behaviour before the scheme existed). Allocates nothing; the film
/// solver's error is returned as [`CouplingError::Film`], non-convergence as
/// [`CouplingError::NotConverged`] with the residual.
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
    let mut omega = settings.relaxation;
    solve(deformation_m, pressure_pa).map_err(CouplingError::Film)?;
    let mut residual = f64::INFINITY;
    let mut done = 0;
    // Aitken only: the last step made the film solver fail, so it is retried from the same
    // δ_k with half the step.
    let mut retry = false;
    for it in 1..=settings.max_iterations {
        done = it;
        if retry {
            omega *= 0.5;
            for (d, r) in deformation_m.iter_mut().zip(&workspace.residual) {
                *d -= omega * r;
            }
            pressure_pa.copy_from_slice(&workspace.previous);
        } else {
            bush.deform(pressure_pa, &mut workspace.target);
            match settings.scheme {
                RelaxationScheme::Fixed => {
                    for (d, t) in deformation_m.iter_mut().zip(&workspace.target) {
                        *d += omega * (t - *d);
                    }
                }
                RelaxationScheme::Aitken => {
                    if it > 1 {
                        omega = aitken_relaxation(
                            omega,
                            deformation_m,
                            &workspace.target,
                            &workspace.residual,
                        );
                    }
                    for ((d, t), r) in deformation_m
                        .iter_mut()
                        .zip(&workspace.target)
                        .zip(workspace.residual.iter_mut())
                    {
                        *r = t - *d;
                        *d += omega * *r;
                    }
                }
            }
            workspace.previous.copy_from_slice(pressure_pa);
        }
        if let Err(e) = solve(deformation_m, pressure_pa) {
            if settings.scheme == RelaxationScheme::Aitken && 0.5 * omega >= AITKEN_MIN_RELAXATION {
                retry = true;
                continue;
            }
            return Err(CouplingError::Film(e));
        }
        retry = false;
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

/// The Aitken Δ² update of ω (Küttler–Wall form): with the new residual r₁ = target − δ
/// and the previous one r₀, ω₁ = −ω₀ r₀·(r₁ − r₀)/‖r₁ − r₀‖², clamped to
/// \[[`AITKEN_MIN_RELAXATION`], [`AITKEN_MAX_RELAXATION`]\]; ω₀ is kept when ‖r₁ − r₀‖ = 0 or
/// the quotient is not finite.
fn aitken_relaxation(omega: f64, deformation: &[f64], target: &[f64], previous: &[f64]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for ((d, t), r0) in deformation.iter().zip(target).zip(previous) {
        let dr = (t - d) - r0;
        num += r0 * dr;
        den += dr * dr;
    }
    let next = -omega * num / den;
    if den > 0.0 && next.is_finite() {
        next.clamp(AITKEN_MIN_RELAXATION, AITKEN_MAX_RELAXATION)
    } else {
        omega
    }
}
