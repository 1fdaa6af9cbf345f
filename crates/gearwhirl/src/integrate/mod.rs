//! The *method* role: how a system is advanced in time.
//!
//! - [`rk4`]: classical fourth-order Runge–Kutta on a fixed output grid, either plain (the
//!   seed paper's method, with a sparse step-doubling error probe) or with automatic internal
//!   sub-steps chosen by step doubling and the system's stiffness estimate.
//! - [`dopri`]: adaptive Dormand–Prince 5(4) with dense output and event location.
//! - [`observers`]: recorders, stroboscopic samplers, section detectors, divergence guards,
//!   passed to the integration loop rather than built into a model.

pub mod dopri;
pub mod events;
pub mod newmark;
pub mod observers;
pub mod rk4;

use crate::system::StateFault;
use std::ops::ControlFlow;

/// Why an observer asked the integration to stop.
#[derive(Debug, Clone, PartialEq)]
pub enum StopReason {
    /// The state became inadmissible (divergence guard).
    Fault(StateFault),
    /// The observer has collected everything it needs.
    Done,
}

/// A watcher called by an integration loop after every accepted output step.
///
/// Observers never change the state. Returning `ControlFlow::Break` ends the run with
/// [`RunStatus::Stopped`] (or [`RunStatus::Diverged`] for a [`StopReason::Fault`]).
pub trait Observer<const N: usize> {
    /// Called with the output-step index `n` (0 is the initial state), the time and the state.
    fn observe(&mut self, n: u64, t: f64, x: &[f64; N]) -> ControlFlow<StopReason>;
}

impl<const N: usize> Observer<N> for () {
    #[inline]
    fn observe(&mut self, _n: u64, _t: f64, _x: &[f64; N]) -> ControlFlow<StopReason> {
        ControlFlow::Continue(())
    }
}

impl<const N: usize, A: Observer<N>, B: Observer<N>> Observer<N> for (A, B) {
    #[inline]
    fn observe(&mut self, n: u64, t: f64, x: &[f64; N]) -> ControlFlow<StopReason> {
        self.0.observe(n, t, x)?;
        self.1.observe(n, t, x)
    }
}

impl<const N: usize, A: Observer<N>, B: Observer<N>, C: Observer<N>> Observer<N> for (A, B, C) {
    #[inline]
    fn observe(&mut self, n: u64, t: f64, x: &[f64; N]) -> ControlFlow<StopReason> {
        self.0.observe(n, t, x)?;
        self.1.observe(n, t, x)?;
        self.2.observe(n, t, x)
    }
}

impl<const N: usize, O: Observer<N> + ?Sized> Observer<N> for &mut O {
    #[inline]
    fn observe(&mut self, n: u64, t: f64, x: &[f64; N]) -> ControlFlow<StopReason> {
        (**self).observe(n, t, x)
    }
}

/// How an integration run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum RunStatus {
    /// All requested steps were taken.
    Completed,
    /// The state became inadmissible at time `t`.
    Diverged {
        /// Time of the fault.
        t: f64,
        /// What went wrong.
        fault: StateFault,
    },
    /// The local-error estimate stayed above tolerance at the largest allowed sub-step count.
    ErrorTooLarge {
        /// Time of the failing step.
        t: f64,
        /// The error estimate seen.
        estimate: f64,
    },
    /// An adaptive integrator hit its step limit or a step below the minimum.
    StepLimit {
        /// Time reached.
        t: f64,
    },
    /// An observer ended the run early (it had what it needed).
    Stopped {
        /// Time of the stop.
        t: f64,
    },
}

impl RunStatus {
    /// `true` for [`RunStatus::Completed`] and [`RunStatus::Stopped`].
    pub fn is_ok(&self) -> bool {
        matches!(self, RunStatus::Completed | RunStatus::Stopped { .. })
    }

    /// A short machine-readable label: `ok`, `diverged`, `error_too_large`, `step_limit`, `stopped`.
    pub fn label(&self) -> &'static str {
        match self {
            RunStatus::Completed => "ok",
            RunStatus::Stopped { .. } => "stopped",
            RunStatus::Diverged { .. } => "diverged",
            RunStatus::ErrorTooLarge { .. } => "error_too_large",
            RunStatus::StepLimit { .. } => "step_limit",
        }
    }

    /// Maps an observer's break reason at time `t` to a status.
    pub fn from_stop(reason: StopReason, t: f64) -> RunStatus {
        match reason {
            StopReason::Fault(fault) => RunStatus::Diverged { t, fault },
            StopReason::Done => RunStatus::Stopped { t },
        }
    }
}

impl std::fmt::Display for RunStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunStatus::Completed => write!(f, "ok"),
            RunStatus::Stopped { t } => write!(f, "stopped by an observer at t = {t:.6}"),
            RunStatus::Diverged { t, fault } => write!(f, "diverged at t = {t:.6}: {fault}"),
            RunStatus::ErrorTooLarge { t, estimate } => write!(
                f,
                "local error estimate {estimate:.3e} above tolerance at t = {t:.6}"
            ),
            RunStatus::StepLimit { t } => write!(f, "step limit reached at t = {t:.6}"),
        }
    }
}
