//! Lyapunov exponents from the equations of motion.
//!
//! Three estimators, each for flows ([`DynamicalSystem`](crate::system::DynamicalSystem)) and
//! maps ([`DiscreteMap`](crate::system::DiscreteMap)):
//!
//! - **Largest exponent by two-trajectory renormalisation** (Benettin et al. 1980):
//!   [`benettin_flow`], [`benettin_map`]. A reference and a perturbed trajectory, `d₀` apart,
//!   are advanced by the *same* integrator; every `renormalisation_interval` output steps
//!   (flows) or iterations (maps) the separation `d` is measured, `ln(d/d₀)` accumulated and
//!   the perturbed state pulled back to distance `d₀` along the current separation.
//!   `λ_max = Σ ln(dₖ/d₀) / T`. Flows are integrated with the fixed-grid RK4 of
//!   [`crate::integrate::rk4`] (plain or sub-stepped, so a rotor model runs with its usual
//!   step), with both trajectories stacked into one state of dimension `M = 2N`: the
//!   sub-step count, the step-doubling decisions and the forcing are shared, so the
//!   separation is never polluted by the two trajectories taking different steps. No
//!   Jacobian is needed, which is why this is the estimator for non-smooth models (the
//!   backlash dead zone of the gear mesh): the separation follows the secant across a kink,
//!   which is exact at the resolution of the step.
//! - **Full spectrum by QR re-orthonormalisation of the tangent dynamics** (Benettin et al.
//!   1980; Shimada & Nagashima 1979): [`spectrum_flow`], [`spectrum_map`]. For flows the
//!   variational equations `X′ = J(t, x) X` are integrated alongside the state by a combined
//!   classical RK4 step on a fixed step (fixed-size `[f64; N]` and `[[f64; N]; N]`, nothing
//!   allocated per step); this is exactly the tangent map of the RK4 discretisation, so the
//!   sum of the exponents is the time average of `ln |det DΦ_h|`, which differs from the
//!   divergence `tr J` only by RK4's `O(h⁵)` determinant error per step. For maps the
//!   tangent vectors are multiplied by the map Jacobian. Every `reorthonormalisation_interval`
//!   steps the tangent vectors are re-orthonormalised by modified Gram–Schmidt (two passes,
//!   "twice is enough") and `ln Rₖₖ` accumulated.
//! - **Largest exponent by one tangent vector**: [`mle_flow`], [`mle_map`]. The same kernel
//!   with a single tangent vector, renormalised to unit length (the `d₀ → 0` limit of the
//!   two-trajectory method): about half the cost of a 3-state spectrum (W8), for smooth
//!   systems with a Jacobian (the reference systems; the W8 workload's method).
//!
//! The tangent kernel is generic over the number of vectors and monomorphised on the Jacobian
//! source; it takes the constant step `h` (the inputs on the clock `t₀ + n·h`), so its state
//! arithmetic is that of the plain-C W8 yardstick bit for bit, and it folds the norms into
//! running products, taking one logarithm per ~10³ steps.
//!
//! The Jacobian is chosen by [`JacobianSource`]: [`JacobianSource::Analytic`] uses the
//! system's own `jacobian` wherever it returns `true` and falls back to central finite
//! differences of `rhs_with` (or `iterate`) where it returns `false`;
//! [`JacobianSource::FiniteDifference`] always differences. The spectrum reports how many
//! Jacobians of each kind it evaluated. **Forward-mode dual numbers**: a system whose
//! right-hand side is also written generically ([`crate::autodiff::GenericRhs`]) gets an exact
//! Jacobian by wrapping it in [`crate::autodiff::DualJacobian`], which the QR method then uses
//! as its analytic Jacobian (a test compares the spectra); finite differences remain the
//! fallback for the rest.
//!
//! **Units.** Exponents use the natural logarithm. Flows report them per unit of the system's
//! time ([`TimeBase::UnitTime`], unit `"1/t (per unit time)"`), or, for the rotor models in
//! the dimensionless time `τ = ωt` ([`TimeBase::SpinAngle`]), per unit τ
//! (`"1/τ (per unit dimensionless time)"`) *and* per revolution (× 2π, unit
//! `"per revolution"`). Maps report them per iteration. The unit is always a field of the
//! result.
//!
//! **Non-smooth right-hand sides** are handled deliberately and the result says how, in its
//! `nonsmooth_handling` field: the two-trajectory method needs no Jacobian and is valid
//! across the backlash kinks at the resolution of the step; the QR method with a
//! finite-difference Jacobian uses a piecewise Jacobian and does not locate kink crossings
//! (no saltation matrices), so it is exact only for smooth systems.
//!
//! **Transients.** The first `transient_intervals` intervals evolve *and renormalise* the
//! trajectories (or the tangent vectors) without accumulating anything, so that the
//! measurement starts on the attractor with the separation (or the tangent frame) already
//! aligned with the most unstable directions.
//!
//! **Held states.** A state component with no dynamics (`q` of the rotor model with frozen
//! torsion, the unused pinion or station states of the extended model) would be a neutral
//! direction: a separation along it never shrinks, so the two-trajectory estimate of a
//! contracting response would tend to 0. Systems mark such states in
//! [`DynamicalSystem::evolving_states`](crate::system::DynamicalSystem::evolving_states), and
//! the two-trajectory method perturbs, measures and renormalises only the evolving states.
//!
//! ```
//! use gearwhirl::analysis::lyapunov::{spectrum_map, JacobianSource, QrSettings};
//! use gearwhirl::reference::Henon;
//!
//! let settings = QrSettings {
//!     reorthonormalisation_interval: 1,
//!     transient_intervals: 100,
//!     measured_intervals: 20_000,
//!     jacobian: JacobianSource::Analytic,
//!     ..QrSettings::default()
//! };
//! let s = spectrum_map(&Henon::default(), [0.1, 0.1], &settings).unwrap();
//! assert_eq!(s.unit, "per iteration");
//! assert!((s.exponents[0] - 0.41922).abs() < 0.01);
//! // The sum is ln|det J| = ln b at every point.
//! assert!((s.sum - 0.3f64.ln()).abs() < 1e-10);
//! ```

mod benettin;
mod jacobian;
mod qr;
#[cfg(test)]
mod tests;

pub use benettin::{benettin_flow, benettin_map};
pub use jacobian::{finite_difference_jacobian, finite_difference_map_jacobian};
pub(crate) use qr::advance_flow;
pub use qr::{mle_flow, mle_map, spectrum_flow, spectrum_map};

use crate::integrate::rk4::{Rk4Config, Rk4Mode};
use crate::integrate::RunStatus;
use std::f64::consts::TAU;
use std::fmt;
use thiserror::Error;

/// Unit of map exponents.
pub const PER_ITERATION: &str = "per iteration";
/// Unit of the per-revolution exponents of rotor models.
pub const PER_REVOLUTION: &str = "per revolution";
/// `nonsmooth_handling` of the two-trajectory method on a flow.
pub const NONSMOOTH_TWO_TRAJECTORY: &str =
    "two-trajectory, no Jacobian: valid across the backlash kinks at the resolution of the step";
/// `nonsmooth_handling` of the two-trajectory method on a map.
pub const NONSMOOTH_TWO_TRAJECTORY_MAP: &str =
    "two-trajectory, no Jacobian: exact iterates of the map, kinks included";
/// `nonsmooth_handling` of the QR method when any finite-difference Jacobian was used.
pub const NONSMOOTH_PIECEWISE_JACOBIAN: &str = "piecewise Jacobian, kink crossings not located";
/// `nonsmooth_handling` of the QR method with the system's analytic Jacobian throughout.
pub const NONSMOOTH_ANALYTIC_JACOBIAN: &str =
    "analytic Jacobian: assumes a smooth right-hand side, kink crossings not located (no saltation matrices)";

/// What the independent variable of a flow is; it decides the units of the result.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TimeBase {
    /// Plain time `t`: exponents per unit time.
    #[default]
    UnitTime,
    /// The rotor models' dimensionless time `τ = ωt` (one revolution is 2π): exponents per
    /// unit τ, and also per revolution (× 2π).
    SpinAngle,
}

impl TimeBase {
    /// The unit of exponents in this time base.
    pub fn unit(&self) -> &'static str {
        match self {
            TimeBase::UnitTime => "1/t (per unit time)",
            TimeBase::SpinAngle => "1/τ (per unit dimensionless time)",
        }
    }

    /// The per-revolution value of a rate per unit τ (`× 2π`), for [`TimeBase::SpinAngle`].
    pub fn per_revolution(&self, rate: f64) -> Option<f64> {
        match self {
            TimeBase::UnitTime => None,
            TimeBase::SpinAngle => Some(rate * TAU),
        }
    }
}

/// Which Jacobian the QR method multiplies the tangent vectors by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JacobianSource {
    /// The system's analytic `jacobian` where it returns `true`; central finite differences
    /// where it returns `false` (the counts in the result say which was used).
    #[default]
    Analytic,
    /// Central finite differences of `rhs_with` (flows) or `iterate` (maps) everywhere.
    FiniteDifference,
}

/// Revolutions per block of the convergence spread for rotor models
/// ([`BenettinSettings::revolutions`]): 20 revolutions are many periods of the slowest
/// oscillation of a torus's finite-time exponent at the speeds of interest, and a 100-revolution
/// run still has five blocks.
pub const REVOLUTIONS_PER_BLOCK: u64 = 20;

/// Settings of the two-trajectory (Benettin) estimator of the largest exponent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenettinSettings {
    /// Output steps (flows) or iterations (maps) between renormalisations (≥ 1). For a rotor
    /// model, one revolution (600 steps at Δτ = π/300) is the spec's choice (§7.6).
    pub renormalisation_interval: u32,
    /// Euclidean distance `d₀` (all state components) of the perturbed trajectory from the
    /// reference after every renormalisation (> 0). Small enough that the separation stays
    /// linear over an interval, large enough (≫ the rounding of the state) to be resolved.
    pub initial_separation: f64,
    /// Intervals evolved and renormalised but not measured (aligns the separation with the
    /// most unstable direction and lets the reference settle on the attractor).
    pub transient_intervals: u64,
    /// Intervals measured (≥ 1).
    pub measured_intervals: u64,
    /// Record the running estimate every this many measured intervals (≥ 1); the last one is
    /// always recorded.
    pub record_every: u64,
    /// Units of a flow's time (ignored by maps, whose exponents are per iteration).
    pub time_base: TimeBase,
    /// Measured intervals per block of the convergence spread (≥ 1): the estimate's standard
    /// error is the standard deviation of the block means over √(number of blocks)
    /// ([`LyapunovEstimate::standard_error`]).
    pub block_intervals: u64,
    /// Stop before `measured_intervals` once the exponent's sign is decided
    /// ([`EarlyStop`]), or always run the full length (`None`).
    pub early_stop: Option<EarlyStop>,
}

/// A sequential stopping rule for the two-trajectory estimator: at every block boundary from
/// `min_intervals` measured intervals on, stop when `|λ| ≥ significance · standard error`
/// (the sign is decided: chaotic, or a contracting periodic response). A response whose
/// exponent is zero (a torus) never meets it and runs the full `measured_intervals`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EarlyStop {
    /// Measured intervals before the first check (≥ 2 blocks).
    pub min_intervals: u64,
    /// Number of standard errors that decides the sign (> 0).
    pub significance: f64,
}

impl Default for BenettinSettings {
    /// Renormalise every 10 steps, d₀ = 1e-8, 100 transient and 10 000 measured intervals,
    /// every interval recorded, blocks of 500 intervals, no early stop, per unit time.
    fn default() -> Self {
        BenettinSettings {
            renormalisation_interval: 10,
            initial_separation: 1e-8,
            transient_intervals: 100,
            measured_intervals: 10_000,
            record_every: 1,
            time_base: TimeBase::UnitTime,
            block_intervals: 500,
            early_stop: None,
        }
    }
}

impl BenettinSettings {
    /// Settings for a rotor model in `τ = ωt`: renormalise once per revolution of
    /// `steps_per_revolution` output steps, discard `transient_revolutions`, measure
    /// `measured_revolutions`, d₀ = 1e-8 (in units of the clearance), results per unit τ and
    /// per revolution.
    pub fn revolutions(
        steps_per_revolution: u32,
        transient_revolutions: u64,
        measured_revolutions: u64,
    ) -> Self {
        BenettinSettings {
            renormalisation_interval: steps_per_revolution,
            initial_separation: 1e-8,
            transient_intervals: transient_revolutions,
            measured_intervals: measured_revolutions,
            record_every: 1,
            time_base: TimeBase::SpinAngle,
            block_intervals: REVOLUTIONS_PER_BLOCK,
            early_stop: None,
        }
    }

    fn validate(&self) -> Result<(), LyapunovError> {
        require_count(
            "renormalisation_interval",
            self.renormalisation_interval as u64,
        )?;
        require_positive("initial_separation", self.initial_separation)?;
        require_count("measured_intervals", self.measured_intervals)?;
        require_count("block_intervals", self.block_intervals)?;
        if let Some(es) = self.early_stop {
            require_count("early_stop.min_intervals", es.min_intervals)?;
            require_positive("early_stop.significance", es.significance)?;
        }
        require_count("record_every", self.record_every)
    }
}

/// Settings of the QR (tangent-space) estimator of the full spectrum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QrSettings {
    /// Steps (flows) or iterations (maps) between re-orthonormalisations (≥ 1). The tangent
    /// vectors separate by `exp((λ₁ − λ_N)·interval)` in between, which must stay well
    /// below `1/ε ≈ 10¹⁶` (and the vectors below overflow).
    pub reorthonormalisation_interval: u32,
    /// Intervals evolved and re-orthonormalised but not measured (aligns the tangent frame).
    pub transient_intervals: u64,
    /// Intervals measured (≥ 1).
    pub measured_intervals: u64,
    /// Analytic (with finite-difference fallback) or finite-difference Jacobian.
    pub jacobian: JacobianSource,
    /// Record the running spectrum every this many measured intervals (≥ 1); the last one is
    /// always recorded.
    pub record_every: u64,
    /// Units of a flow's time (ignored by maps, whose exponents are per iteration).
    pub time_base: TimeBase,
}

impl Default for QrSettings {
    /// Re-orthonormalise every 10 steps, 100 transient and 10 000 measured intervals,
    /// analytic Jacobian, every 100th interval recorded, per unit time.
    fn default() -> Self {
        QrSettings {
            reorthonormalisation_interval: 10,
            transient_intervals: 100,
            measured_intervals: 10_000,
            jacobian: JacobianSource::Analytic,
            record_every: 100,
            time_base: TimeBase::UnitTime,
        }
    }
}

impl QrSettings {
    fn validate(&self) -> Result<(), LyapunovError> {
        require_count(
            "reorthonormalisation_interval",
            self.reorthonormalisation_interval as u64,
        )?;
        require_count("measured_intervals", self.measured_intervals)?;
        require_count("record_every", self.record_every)
    }
}

/// What the fixed-grid RK4 reported over a two-trajectory run (worst values over all
/// intervals).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegratorDiagnostics {
    /// Output step Δt.
    pub step: f64,
    /// Plain or sub-stepped.
    pub mode: Rk4Mode,
    /// Largest step-doubling local-error estimate seen (max-norm over both trajectories);
    /// `NaN` if never measured (plain mode without probes).
    pub max_error_estimate: f64,
    /// Largest number of sub-steps per output step (1 in plain mode).
    pub max_substeps: u32,
    /// Largest stiffness-rate × sub-step / 2.785 seen (`NaN` without a stiffness estimate);
    /// above 1 the explicit step is beyond RK4's stability limit and results are unreliable.
    pub max_stability_ratio: f64,
}

/// The largest Lyapunov exponent and how it was obtained.
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovEstimate {
    /// The largest exponent, in [`Self::unit`].
    pub mle: f64,
    /// Unit of [`Self::mle`] and of the convergence record.
    pub unit: String,
    /// The largest exponent per revolution (`mle × 2π`), for [`TimeBase::SpinAngle`].
    pub per_revolution: Option<f64>,
    /// Unit of [`Self::per_revolution`] (`"per revolution"`) when it is present.
    pub per_revolution_unit: Option<String>,
    /// Running estimate (in [`Self::unit`]) against the measured time since the end of the
    /// transient (flows: in the system's time; maps: in iterations).
    pub convergence: Vec<(f64, f64)>,
    /// The convergence spread: the standard deviation of the exponents of the complete
    /// blocks of [`BenettinSettings::block_intervals`] measured intervals, over the square
    /// root of their number (in [`Self::unit`]); NaN with fewer than two complete blocks. For
    /// a torus the block exponents scatter about zero, so `|mle|` stays within a few standard
    /// errors; a contracting periodic or a chaotic response leaves that band as the run grows.
    pub standard_error: f64,
    /// Complete blocks behind [`Self::standard_error`].
    pub blocks: u64,
    /// Intervals actually measured (fewer than `settings.measured_intervals` when
    /// [`BenettinSettings::early_stop`] decided the sign first).
    pub measured_intervals: u64,
    /// The method in words, with its numerical settings.
    pub method: String,
    /// The settings that produced the estimate.
    pub settings: BenettinSettings,
    /// The integrator's diagnostics (flows only).
    pub integrator: Option<IntegratorDiagnostics>,
    /// How non-smooth right-hand sides were handled.
    pub nonsmooth_handling: String,
}

impl fmt::Display for LyapunovEstimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "λ_max = {:.6} {}", self.mle, self.unit)?;
        if let (Some(v), Some(u)) = (self.per_revolution, &self.per_revolution_unit) {
            write!(f, " = {v:.6} {u}")?;
        }
        if self.standard_error.is_finite() {
            write!(
                f,
                " (standard error {:.2e} from {} blocks)",
                self.standard_error, self.blocks
            )?;
        }
        write!(f, " [{}; {}]", self.method, self.nonsmooth_handling)
    }
}

/// Number of Jacobian evaluations of each kind made by the QR method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct JacobianCounts {
    /// Analytic Jacobians (the system's `jacobian` returned `true`).
    pub analytic: u64,
    /// Central finite-difference Jacobians.
    pub finite_difference: u64,
}

/// The Lyapunov spectrum and how it was obtained.
#[derive(Debug, Clone, PartialEq)]
pub struct LyapunovSpectrum {
    /// The exponents in descending order, in [`Self::unit`].
    pub exponents: Vec<f64>,
    /// Unit of the exponents, of their sum and of the convergence record.
    pub unit: String,
    /// The exponents per revolution (× 2π), for [`TimeBase::SpinAngle`].
    pub per_revolution: Option<Vec<f64>>,
    /// Unit of [`Self::per_revolution`] (`"per revolution"`) when it is present.
    pub per_revolution_unit: Option<String>,
    /// Sum of the exponents: the mean of `ln |det|` of the tangent map per unit time (flows)
    /// or per iteration (maps).
    pub sum: f64,
    /// Running exponents against the measured time since the end of the transient, in the
    /// order of the Gram–Schmidt columns (which is descending once converged).
    pub convergence: Vec<(f64, Vec<f64>)>,
    /// Kaplan–Yorke dimension of the spectrum ([`kaplan_yorke_dimension`]).
    pub kaplan_yorke_dimension: f64,
    /// The method in words, with its numerical settings.
    pub method: String,
    /// The settings that produced the spectrum.
    pub settings: QrSettings,
    /// Integration step (flows only).
    pub step: Option<f64>,
    /// Jacobian evaluations by kind.
    pub jacobian_evaluations: JacobianCounts,
    /// Largest stiffness-rate × step / 2.785 seen at the re-orthonormalisation points (flows
    /// with a stiffness estimate; `NaN` otherwise). Above 1 the fixed step is unstable.
    pub max_stability_ratio: f64,
    /// How non-smooth right-hand sides were handled.
    pub nonsmooth_handling: String,
}

impl fmt::Display for LyapunovSpectrum {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "λ = (")?;
        for (i, l) in self.exponents.iter().enumerate() {
            if i > 0 {
                write!(f, ", ")?;
            }
            write!(f, "{l:.6}")?;
        }
        write!(
            f,
            ") {}, Σ = {:.6}, D_KY = {:.4} [{}; {}]",
            self.unit, self.sum, self.kaplan_yorke_dimension, self.method, self.nonsmooth_handling
        )
    }
}

/// Why an estimate could not be made. Every variant names the offending field or the time.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LyapunovError {
    /// A setting that must be finite and positive is not (an interval, a count, the
    /// separation or the step).
    #[error("`{field}` = {value} must be finite and > 0")]
    NonPositive {
        /// Name of the setting.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A setting that must be finite is not (the start time).
    #[error("`{field}` = {value} must be finite")]
    NotFinite {
        /// Name of the setting.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A state component became NaN or infinite.
    #[error("component {index} of the {trajectory} state is not finite at t = {t}")]
    NonFiniteState {
        /// `"initial"`, `"reference"`, `"perturbed"` or `"tangent"`.
        trajectory: &'static str,
        /// Index of the component.
        index: usize,
        /// Time (or iteration) at which it was seen.
        t: f64,
    },
    /// The integrator or the model's admissibility check stopped the run (film rupture,
    /// local error above tolerance at the sub-step cap, …).
    #[error("the run diverged at t = {t}: {status}")]
    Diverged {
        /// Time (or iteration) at which the run stopped.
        t: f64,
        /// The integrator's status.
        status: RunStatus,
    },
    /// The separation of the two trajectories became zero or not finite (the renormalisation
    /// interval is too long for the contraction or the expansion of the system).
    #[error("the separation became {separation:e} at t = {t}: shorten `renormalisation_interval`")]
    SeparationLost {
        /// Time (or iteration).
        t: f64,
        /// The separation seen.
        separation: f64,
    },
    /// The system holds every state fixed ([`crate::system::DynamicalSystem::evolving_states`]
    /// is all `false`): there is nothing to perturb.
    #[error("the system has no evolving state to perturb")]
    NoEvolvingState,
    /// A tangent vector collapsed or overflowed before re-orthonormalisation.
    #[error("tangent vector {column} has norm {norm:e} at t = {t}: shorten `reorthonormalisation_interval`")]
    TangentDegenerate {
        /// Time (or iteration).
        t: f64,
        /// Gram–Schmidt column.
        column: usize,
        /// Its norm.
        norm: f64,
    },
}

fn require_positive(field: &'static str, value: f64) -> Result<(), LyapunovError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(LyapunovError::NonPositive { field, value })
    }
}

fn require_finite(field: &'static str, value: f64) -> Result<(), LyapunovError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(LyapunovError::NotFinite { field, value })
    }
}

/// Checks the flow integrator's settings: a positive step and, when sub-stepped, a positive
/// tolerance.
fn validate_integrator(integrator: &Rk4Config) -> Result<(), LyapunovError> {
    require_positive("step", integrator.step)?;
    if let Rk4Mode::SubStepped { tolerance, .. } = integrator.mode {
        require_positive("tolerance", tolerance)?;
    }
    Ok(())
}

fn require_count(field: &'static str, value: u64) -> Result<(), LyapunovError> {
    if value > 0 {
        Ok(())
    } else {
        Err(LyapunovError::NonPositive { field, value: 0.0 })
    }
}

/// Fails with [`LyapunovError::NonFiniteState`] at the first non-finite component.
fn require_finite_state(trajectory: &'static str, t: f64, x: &[f64]) -> Result<(), LyapunovError> {
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(LyapunovError::NonFiniteState {
            trajectory,
            index,
            t,
        }),
    }
}

/// Kaplan–Yorke (Lyapunov) dimension `D_KY = j + Σ_{i≤j} λᵢ / |λ_{j+1}|`, with `j` the
/// largest index for which the partial sum of the exponents sorted in descending order is
/// `≥ 0` (reference-values §1). It is 0 when the largest exponent is negative and the number
/// of exponents when every partial sum is non-negative.
///
/// ```
/// use gearwhirl::analysis::lyapunov::kaplan_yorke_dimension;
/// let d = kaplan_yorke_dimension(&[0.9056, 0.0, -14.5723]);
/// assert!((d - 2.0621).abs() < 1e-4);
/// ```
pub fn kaplan_yorke_dimension(exponents: &[f64]) -> f64 {
    let mut l = exponents.to_vec();
    l.sort_by(|a, b| b.total_cmp(a));
    let mut partial = 0.0;
    for (j, &lj) in l.iter().enumerate() {
        if partial + lj < 0.0 {
            // j exponents have a non-negative partial sum; λ_{j+1} = lj < 0.
            return j as f64 + partial / lj.abs();
        }
        partial += lj;
    }
    l.len() as f64
}

/// Sorts a copy of the exponents in descending order.
fn descending(exponents: &[f64]) -> Vec<f64> {
    let mut l = exponents.to_vec();
    l.sort_by(|a, b| b.total_cmp(a));
    l
}
