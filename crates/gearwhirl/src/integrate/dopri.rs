//! Adaptive Dormand–Prince 5(4) with dense output.
//!
//! This is the explicit Runge–Kutta pair of Dormand & Prince (1980) as implemented in
//! Hairer's `DOPRI5` (Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed., Springer 1993, §II.4–II.6 and the Fortran code `dopri5.f`):
//!
//! - seven stages with FSAL (the last stage of an accepted step is the first of the next, so
//!   an accepted step costs six evaluations of the right-hand side);
//! - local error `err = ‖h Σ eᵢ kᵢ / sk‖_RMS` with `sk = atol + rtol·max(|x₀|, |x₁|)`, the
//!   step being accepted when `err ≤ 1`;
//! - Hairer's step-size controller `h_new = h · clamp(safety · err^(-(1/5 − 0.75β)) ·
//!   err_prev^β, fac_min, fac_max)` (β = 0.04 is Hairer's default Lund stabilisation; β = 0
//!   gives the classical controller), no step growth immediately after a rejection, and
//!   Hairer's `HINIT` starting step when none is given;
//! - Hairer's stiffness test (`h·‖k₇ − k₆‖/‖x₁ − x_stage6‖ > 3.25` on 15 checks), reported in
//!   [`DopriReport::stiffness_detected_at`] rather than aborting the run;
//! - the fourth-order continuous extension (`CONTD5`, Hairer's `d` coefficients), exposed per
//!   accepted step as a [`DenseStep`] that can be evaluated anywhere in the step.
//!
//! Three entry points share one loop:
//!
//! - [`integrate`]: calls an [`Observer`] at every accepted step;
//! - [`integrate_dense`]: additionally hands each accepted step's [`DenseStep`] to a
//!   [`StepObserver`] (event detectors and Poincaré sections in [`super::events`], the
//!   [`TimeSampler`]), which may end the run inside the step;
//! - [`integrate_to_times`]: output at requested times through the dense output.
//!
//! The loop holds the stages in fixed-size arrays on the stack: no allocation per step.
//! Observers that keep data allocate only when they record.
//!
//! Integration backwards in time (`t_end < t0`) is supported.
//!
//! ```
//! use gearwhirl::integrate::dopri::{integrate_dense, integrate_to_times, DopriConfig};
//! use gearwhirl::integrate::events::{Direction, HyperplaneSection};
//! use gearwhirl::reference::Lorenz;
//!
//! let cfg = DopriConfig::with_tolerances(1e-10, 1e-10);
//! // States at t = 0, 0.5, 1.
//! let out = integrate_to_times(&Lorenz::default(), 0.0, [1.0, 1.0, 20.0], &[0.0, 0.5, 1.0], &cfg);
//! assert_eq!(out.x.len(), 3);
//!
//! // A Poincaré section z = 27 (rising) over 20 time units.
//! let mut section = HyperplaneSection::coordinate(2, 27.0, Direction::Rising);
//! let report = integrate_dense(
//!     &Lorenz::default(), 0.0, [1.0, 1.0, 20.0], 20.0, &cfg, &mut (), &mut section,
//! );
//! assert!(report.status.is_ok());
//! let section = section.into_section();
//! assert!(section.points.iter().all(|p| (p.x[2] - 27.0).abs() < 1e-9));
//! ```

use super::{Observer, RunStatus, StopReason};
use crate::system::{DynamicalSystem, StateFault};
use std::ops::ControlFlow;

// ---------------------------------------------------------------------------------------
// Dormand–Prince 5(4) tableau (Hairer, Nørsett & Wanner 1993, Table II.5.2; dopri5.f).
// ---------------------------------------------------------------------------------------
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
// Fifth-order weights (row 7 of A, FSAL).
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error coefficients e = b₅ − b₄.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Dense output (Hairer's CONTD5 coefficients).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Order of the embedded error estimator plus one, used by the step-size controller
/// (`err ~ h⁵`).
const CONTROLLER_EXPONENT: f64 = 0.2;
/// Hairer's stiffness test runs every this many accepted steps (`NSTIFF` in dopri5.f).
const STIFFNESS_CHECK_INTERVAL: u64 = 1000;
/// `h·|λ|` above which a step is counted as stability-limited (boundary of DOPRI5's
/// stability region on the negative real axis is ≈ 3.3).
const STIFFNESS_HLAMBDA: f64 = 3.25;
/// Consecutive stability-limited checks that make the problem "stiff" (dopri5.f).
const STIFFNESS_COUNT: u32 = 15;
/// Consecutive non-stiff checks that reset the stiffness counter (dopri5.f).
const NONSTIFF_RESET: u32 = 6;
/// Lower bound of the previous error in the Lund-stabilised controller (dopri5.f).
const FACOLD_MIN: f64 = 1e-4;

/// Settings of the adaptive Dormand–Prince integrator.
///
/// Check a configuration read from a study file with [`DopriConfig::validate`]; the
/// integration functions panic on an invalid one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DopriConfig {
    /// Relative tolerance of the local error (≥ 0).
    pub rtol: f64,
    /// Absolute tolerance of the local error (> 0; it also guards components that vanish).
    pub atol: f64,
    /// First trial step size (magnitude). `None`: Hairer's `HINIT` estimate (one extra
    /// right-hand-side evaluation).
    pub h_init: Option<f64>,
    /// Smallest step size allowed (magnitude); a smaller proposed step ends the run with
    /// [`RunStatus::StepLimit`]. The final step that lands on `t_end` may be shorter.
    pub h_min: f64,
    /// Largest step size allowed (magnitude); `f64::INFINITY` for no limit.
    pub h_max: f64,
    /// Largest number of attempted (accepted + rejected) steps.
    pub max_steps: u64,
    /// Safety factor of the step-size controller (Hairer: 0.9).
    pub safety: f64,
    /// Smallest ratio `h_new / h` (Hairer: 0.2).
    pub fac_min: f64,
    /// Largest ratio `h_new / h` (Hairer: 10).
    pub fac_max: f64,
    /// Lund stabilisation exponent β of the controller (Hairer: 0.04; 0 = classical).
    pub beta: f64,
}

impl Default for DopriConfig {
    /// `rtol = 1e-6`, `atol = 1e-9`, automatic first step, no `h_min`/`h_max`,
    /// `max_steps = 1_000_000` (Hairer's 100 000 is too few for long rotor runs), and
    /// Hairer's controller constants (safety 0.9, factors 0.2…10, β = 0.04).
    fn default() -> Self {
        DopriConfig {
            rtol: 1e-6,
            atol: 1e-9,
            h_init: None,
            h_min: 0.0,
            h_max: f64::INFINITY,
            max_steps: 1_000_000,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            beta: 0.04,
        }
    }
}

/// An invalid [`DopriConfig`] field: its name, its value and the allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("DopriConfig.{field} = {value} is outside the allowed range {allowed}")]
pub struct DopriConfigError {
    /// The field name.
    pub field: &'static str,
    /// The offending value.
    pub value: f64,
    /// The allowed range, in words.
    pub allowed: &'static str,
}

impl DopriConfig {
    /// The default configuration with `rtol` and `atol` set.
    pub fn with_tolerances(rtol: f64, atol: f64) -> Self {
        DopriConfig {
            rtol,
            atol,
            ..DopriConfig::default()
        }
    }

    /// Checks every field; the error names the first offending one.
    pub fn validate(&self) -> Result<(), DopriConfigError> {
        let check = |ok: bool, field, value, allowed| {
            if ok {
                Ok(())
            } else {
                Err(DopriConfigError {
                    field,
                    value,
                    allowed,
                })
            }
        };
        check(
            self.rtol.is_finite() && self.rtol >= 0.0,
            "rtol",
            self.rtol,
            "finite and >= 0",
        )?;
        check(
            self.atol.is_finite() && self.atol > 0.0,
            "atol",
            self.atol,
            "finite and > 0",
        )?;
        if let Some(h) = self.h_init {
            check(
                h.is_finite() && h != 0.0,
                "h_init",
                h,
                "finite and non-zero",
            )?;
        }
        check(
            self.h_min.is_finite() && self.h_min >= 0.0,
            "h_min",
            self.h_min,
            "finite and >= 0",
        )?;
        check(
            self.h_max > 0.0 && self.h_max >= self.h_min,
            "h_max",
            self.h_max,
            "> 0 and >= h_min",
        )?;
        check(
            self.max_steps >= 1,
            "max_steps",
            self.max_steps as f64,
            ">= 1",
        )?;
        check(
            self.safety > 0.0 && self.safety < 1.0,
            "safety",
            self.safety,
            "(0, 1)",
        )?;
        check(
            self.fac_min > 0.0 && self.fac_min <= 1.0,
            "fac_min",
            self.fac_min,
            "(0, 1]",
        )?;
        check(
            self.fac_max.is_finite() && self.fac_max >= 1.0,
            "fac_max",
            self.fac_max,
            "[1, inf)",
        )?;
        check(
            (0.0..=0.2).contains(&self.beta),
            "beta",
            self.beta,
            "[0, 0.2]",
        )?;
        Ok(())
    }
}

/// How a Dormand–Prince run ended, with its cost.
#[derive(Debug, Clone, PartialEq)]
pub struct DopriReport<const N: usize> {
    /// How the run ended.
    pub status: RunStatus,
    /// The time reached (`t_end` when completed, the stop time otherwise).
    pub t: f64,
    /// The state at [`Self::t`].
    pub x: [f64; N],
    /// Accepted steps.
    pub accepted_steps: u64,
    /// Rejected steps.
    pub rejected_steps: u64,
    /// Right-hand-side evaluations (6 per attempted step, 1 for the first stage, 1 more when
    /// the first step is estimated).
    pub rhs_evaluations: u64,
    /// The step size the controller proposes for continuing from [`Self::t`] (signed).
    pub next_step: f64,
    /// The time at which Hairer's stiffness test first flagged the problem as stiff
    /// (explicit steps limited by stability, not accuracy), if it did.
    pub stiffness_detected_at: Option<f64>,
}

/// The dense output of one accepted step: the fourth-order continuous extension of DOPRI5.
///
/// With `s = (t − t0)/h` and `s₁ = 1 − s` the interpolant is (Hairer's `CONTD5`)
/// `x(t) = x₀ + s·(c₁ + s₁·(c₂ + s·(c₃ + s₁·c₄)))`, where `c₁ = x₁ − x₀`,
/// `c₂ = h·k₁ − c₁`, `c₃ = c₁ − h·k₇ − c₂`, `c₄ = h·Σ dᵢkᵢ`. It matches the states and the
/// derivatives at both ends of the step, so the interpolated trajectory is C¹.
///
/// A step may be *truncated* ([`DenseStep::truncated`]): its polynomial is unchanged but its
/// interval of validity ends at [`DenseStep::t1`] before `t0 + h`. Event detectors that run
/// after a detector which stopped the run see the truncated step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseStep<const N: usize> {
    t0: f64,
    h: f64,
    t1: f64,
    x0: [f64; N],
    x1: [f64; N],
    coefficients: [[f64; N]; 4],
}

impl<const N: usize> DenseStep<N> {
    /// A dense step from its raw parts: the step start `t0`, the (signed) step size `h`, the
    /// states at both ends and the coefficients `[c₁, c₂, c₃, c₄]` of the interpolant above.
    /// `x1` should equal the interpolant at `s = 1`; [`DenseStep::t1`] is `t0 + h`.
    pub fn from_parts(
        t0: f64,
        h: f64,
        x0: [f64; N],
        x1: [f64; N],
        coefficients: [[f64; N]; 4],
    ) -> Self {
        DenseStep {
            t0,
            h,
            t1: t0 + h,
            x0,
            x1,
            coefficients,
        }
    }

    /// Start of the step.
    #[inline]
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// End of the interval of validity (`t0 + h`, or earlier for a truncated step).
    #[inline]
    pub fn t1(&self) -> f64 {
        self.t1
    }

    /// The signed step size the polynomial was built with (`s = (t − t0)/h`).
    #[inline]
    pub fn h(&self) -> f64 {
        self.h
    }

    /// State at [`Self::t0`].
    #[inline]
    pub fn x0(&self) -> &[f64; N] {
        &self.x0
    }

    /// State at [`Self::t1`].
    #[inline]
    pub fn x1(&self) -> &[f64; N] {
        &self.x1
    }

    /// The coefficients `[c₁, c₂, c₃, c₄]` of the interpolant (see the type's documentation).
    #[inline]
    pub fn coefficients(&self) -> &[[f64; N]; 4] {
        &self.coefficients
    }

    /// `true` when `t` lies in the closed interval between [`Self::t0`] and [`Self::t1`].
    #[inline]
    pub fn contains(&self, t: f64) -> bool {
        let (lo, hi) = if self.t1 >= self.t0 {
            (self.t0, self.t1)
        } else {
            (self.t1, self.t0)
        };
        (lo..=hi).contains(&t)
    }

    /// The normalised position `s = (t − t0)/h` of time `t` in the step.
    #[inline]
    pub fn theta(&self, t: f64) -> f64 {
        (t - self.t0) / self.h
    }

    /// The interpolant at normalised position `s` (0 at `t0`, 1 at `t0 + h`).
    #[inline]
    pub fn eval_theta(&self, s: f64) -> [f64; N] {
        let s1 = 1.0 - s;
        let [c1, c2, c3, c4] = &self.coefficients;
        let mut out = [0.0; N];
        for i in 0..N {
            out[i] = self.x0[i] + s * (c1[i] + s1 * (c2[i] + s * (c3[i] + s1 * c4[i])));
        }
        out
    }

    /// One component of the interpolant at time `t` (cheaper than [`Self::eval`] when an
    /// event function reads a single coordinate).
    #[inline]
    pub fn eval_component(&self, t: f64, i: usize) -> f64 {
        if t == self.t1 {
            return self.x1[i];
        }
        let s = self.theta(t);
        let s1 = 1.0 - s;
        let [c1, c2, c3, c4] = &self.coefficients;
        self.x0[i] + s * (c1[i] + s1 * (c2[i] + s * (c3[i] + s1 * c4[i])))
    }

    /// The interpolated state at time `t`. Exactly [`Self::x0`] at `t0` and [`Self::x1`] at
    /// [`Self::t1`]; meaningful inside the step (extrapolation is not accurate).
    #[inline]
    pub fn eval(&self, t: f64) -> [f64; N] {
        if t == self.t1 {
            self.x1
        } else if t == self.t0 {
            self.x0
        } else {
            self.eval_theta(self.theta(t))
        }
    }

    /// The time derivative of the interpolant at `t` (equals `f(t0, x0)` and `f(t0+h, x1)` at
    /// the ends of a full step).
    pub fn derivative(&self, t: f64) -> [f64; N] {
        // p(s) = x0 + s·C, C = c1 + s1·B, B = c2 + s·A, A = c3 + s1·c4; dp/ds by the chain rule.
        let s = self.theta(t);
        let s1 = 1.0 - s;
        let [c1, c2, c3, c4] = &self.coefficients;
        let mut out = [0.0; N];
        for i in 0..N {
            let a = c3[i] + s1 * c4[i];
            let da = -c4[i];
            let b = c2[i] + s * a;
            let db = a + s * da;
            let c = c1[i] + s1 * b;
            let dc = -b + s1 * db;
            out[i] = (c + s * dc) / self.h;
        }
        out
    }

    /// The same polynomial with its interval of validity ending at `t_end` (clamped into the
    /// step); [`Self::x1`] becomes the interpolated state there.
    pub fn truncated(&self, t_end: f64) -> Self {
        let t_end = clamp_into(t_end, self.t0, self.t1);
        DenseStep {
            t1: t_end,
            x1: self.eval(t_end),
            ..*self
        }
    }
}

/// Clamps `t` into the closed interval between `a` and `b` (either order).
#[inline]
fn clamp_into(t: f64, a: f64, b: f64) -> f64 {
    let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
    t.max(lo).min(hi)
}

/// A request from a [`StepObserver`] to end the run at time `t` inside the current step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepStop {
    /// Where to stop (clamped into the step by the integrator).
    pub t: f64,
    /// Why.
    pub reason: StopReason,
}

/// A watcher that receives the dense output of every accepted step: event detectors,
/// Poincaré sections, samplers at given times.
///
/// Returning `ControlFlow::Break(StepStop { t, .. })` ends the run at time `t` inside the
/// step: the integrator's final state is the interpolated state at `t`, and the plain
/// [`Observer`] is called once more with that state (so a recorder ends on it).
///
/// In a tuple `(A, B)`, `A` runs first; when it stops at `t`, `B` sees the step truncated at
/// `t` and may only stop earlier. Put stopping detectors first so that recording detectors
/// never record past the end of the run.
pub trait StepObserver<const N: usize> {
    /// Whether the integrator needs to build dense output for this observer (`()` says no,
    /// which saves the interpolation coefficients on runs without step observers).
    const NEEDS_DENSE: bool = true;

    /// Called once before the first step with the initial state.
    fn start(&mut self, _t0: f64, _x0: &[f64; N]) {}

    /// Called after the accepted step `n` (1 for the first step) with its dense output.
    fn step(&mut self, n: u64, step: &DenseStep<N>) -> ControlFlow<StepStop>;
}

impl<const N: usize> StepObserver<N> for () {
    const NEEDS_DENSE: bool = false;

    #[inline]
    fn step(&mut self, _n: u64, _step: &DenseStep<N>) -> ControlFlow<StepStop> {
        ControlFlow::Continue(())
    }
}

impl<const N: usize, O: StepObserver<N> + ?Sized> StepObserver<N> for &mut O {
    const NEEDS_DENSE: bool = O::NEEDS_DENSE;

    #[inline]
    fn start(&mut self, t0: f64, x0: &[f64; N]) {
        (**self).start(t0, x0)
    }

    #[inline]
    fn step(&mut self, n: u64, step: &DenseStep<N>) -> ControlFlow<StepStop> {
        (**self).step(n, step)
    }
}

impl<const N: usize, A: StepObserver<N>, B: StepObserver<N>> StepObserver<N> for (A, B) {
    const NEEDS_DENSE: bool = A::NEEDS_DENSE || B::NEEDS_DENSE;

    fn start(&mut self, t0: f64, x0: &[f64; N]) {
        self.0.start(t0, x0);
        self.1.start(t0, x0);
    }

    fn step(&mut self, n: u64, step: &DenseStep<N>) -> ControlFlow<StepStop> {
        match self.0.step(n, step) {
            ControlFlow::Continue(()) => self.1.step(n, step),
            ControlFlow::Break(stop) => {
                let truncated = step.truncated(stop.t);
                match self.1.step(n, &truncated) {
                    ControlFlow::Break(earlier) => ControlFlow::Break(earlier),
                    ControlFlow::Continue(()) => ControlFlow::Break(stop),
                }
            }
        }
    }
}

impl<const N: usize, A: StepObserver<N>, B: StepObserver<N>, C: StepObserver<N>> StepObserver<N>
    for (A, B, C)
{
    const NEEDS_DENSE: bool = A::NEEDS_DENSE || B::NEEDS_DENSE || C::NEEDS_DENSE;

    fn start(&mut self, t0: f64, x0: &[f64; N]) {
        self.0.start(t0, x0);
        self.1.start(t0, x0);
        self.2.start(t0, x0);
    }

    fn step(&mut self, n: u64, step: &DenseStep<N>) -> ControlFlow<StepStop> {
        let mut pair = (&mut self.0, &mut self.1);
        match pair.step(n, step) {
            ControlFlow::Continue(()) => self.2.step(n, step),
            ControlFlow::Break(stop) => {
                let truncated = step.truncated(stop.t);
                match self.2.step(n, &truncated) {
                    ControlFlow::Break(earlier) => ControlFlow::Break(earlier),
                    ControlFlow::Continue(()) => ControlFlow::Break(stop),
                }
            }
        }
    }
}

/// Samples the dense output at given times (monotone in the direction of integration).
///
/// Times equal to the initial time take the initial state; the others are interpolated in
/// the step that contains them. The output vector is reserved once, at construction.
#[derive(Debug, Clone)]
pub struct TimeSampler<'a, const N: usize> {
    times: &'a [f64],
    states: Vec<[f64; N]>,
}

impl<'a, const N: usize> TimeSampler<'a, N> {
    /// A sampler for `times` (sorted in the direction of integration, within the run).
    pub fn new(times: &'a [f64]) -> Self {
        TimeSampler {
            times,
            states: Vec::with_capacity(times.len()),
        }
    }

    /// The times sampled so far.
    pub fn times(&self) -> &'a [f64] {
        &self.times[..self.states.len()]
    }

    /// The states sampled so far (one per entry of [`Self::times`]).
    pub fn states(&self) -> &[[f64; N]] {
        &self.states
    }

    /// The sampled states.
    pub fn into_states(self) -> Vec<[f64; N]> {
        self.states
    }
}

impl<const N: usize> StepObserver<N> for TimeSampler<'_, N> {
    fn start(&mut self, t0: f64, x0: &[f64; N]) {
        while self.states.len() < self.times.len() && self.times[self.states.len()] == t0 {
            self.states.push(*x0);
        }
    }

    fn step(&mut self, _n: u64, step: &DenseStep<N>) -> ControlFlow<StepStop> {
        while let Some(&t) = self.times.get(self.states.len()) {
            if !step.contains(t) {
                break;
            }
            self.states.push(step.eval(t));
        }
        ControlFlow::Continue(())
    }
}

/// States at requested times, with the report of the run that produced them.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries<const N: usize> {
    /// The times reached (a prefix of the requested times; all of them when the run
    /// completed).
    pub t: Vec<f64>,
    /// The state at each time.
    pub x: Vec<[f64; N]>,
    /// How the run ended.
    pub report: DopriReport<N>,
}

/// Integrates `x' = f(t, x)` from `(t0, x0)` to `t_end`, calling `observer` with the
/// initial state (`n = 0`) and after every accepted step.
///
/// # Panics
///
/// When `cfg` fails [`DopriConfig::validate`] or `t0`, `t_end` are not finite.
pub fn integrate<S, O, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    t_end: f64,
    cfg: &DopriConfig,
    observer: &mut O,
) -> DopriReport<N>
where
    S: DynamicalSystem<N>,
    O: Observer<N> + ?Sized,
{
    run(sys, t0, x0, t_end, cfg, observer, &mut ())
}

/// Like [`integrate`], and also hands each accepted step's [`DenseStep`] to
/// `step_observer` (before `observer` sees the step's end). A step observer that stops the
/// run truncates the last step at its stop time.
///
/// # Panics
///
/// When `cfg` fails [`DopriConfig::validate`] or `t0`, `t_end` are not finite.
pub fn integrate_dense<S, O, E, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    t_end: f64,
    cfg: &DopriConfig,
    observer: &mut O,
    step_observer: &mut E,
) -> DopriReport<N>
where
    S: DynamicalSystem<N>,
    O: Observer<N> + ?Sized,
    E: StepObserver<N> + ?Sized,
{
    run(sys, t0, x0, t_end, cfg, observer, step_observer)
}

/// Integrates from `(t0, x0)` to the last of `t_eval` and returns the states at the times
/// `t_eval` (interpolated by the dense output; the step sizes are those of the tolerance, not
/// of the output grid). An empty `t_eval` returns no states and a completed run at `t0`.
///
/// # Panics
///
/// When `cfg` is invalid, or `t_eval` is not sorted in one direction starting at or after
/// `t0` in that direction, or contains non-finite times.
pub fn integrate_to_times<S, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    t_eval: &[f64],
    cfg: &DopriConfig,
) -> TimeSeries<N>
where
    S: DynamicalSystem<N>,
{
    let Some(&t_end) = t_eval.last() else {
        return TimeSeries {
            t: Vec::new(),
            x: Vec::new(),
            report: DopriReport {
                status: RunStatus::Completed,
                t: t0,
                x: x0,
                accepted_steps: 0,
                rejected_steps: 0,
                rhs_evaluations: 0,
                next_step: 0.0,
                stiffness_detected_at: None,
            },
        };
    };
    let direction = if t_end >= t0 { 1.0 } else { -1.0 };
    let mut previous = t0;
    for (i, &t) in t_eval.iter().enumerate() {
        assert!(
            t.is_finite() && (t - previous) * direction >= 0.0,
            "t_eval[{i}] = {t} is not finite or not sorted from t0 = {t0} towards t_end = {t_end}"
        );
        previous = t;
    }
    let mut sampler = TimeSampler::new(t_eval);
    let report = run(sys, t0, x0, t_end, cfg, &mut (), &mut sampler);
    let t = sampler.times().to_vec();
    TimeSeries {
        t,
        x: sampler.into_states(),
        report,
    }
}

/// Weighted RMS norm `sqrt(mean((v/sk)²))`.
#[inline]
fn rms_norm<const N: usize>(v: &[f64; N], sk: &[f64; N]) -> f64 {
    let mut sum = 0.0;
    for i in 0..N {
        let r = v[i] / sk[i];
        sum += r * r;
    }
    (sum / N.max(1) as f64).sqrt()
}

/// Hairer's `HINIT`: a first step from the sizes of `x0`, `f0` and a difference quotient of
/// `f` (one evaluation). Returns the signed step.
fn initial_step<S: DynamicalSystem<N>, const N: usize>(
    sys: &S,
    t0: f64,
    x0: &[f64; N],
    f0: &[f64; N],
    direction: f64,
    cfg: &DopriConfig,
    h_max: f64,
) -> f64 {
    let mut dnf = 0.0;
    let mut dny = 0.0;
    let mut sk = [0.0; N];
    for i in 0..N {
        sk[i] = cfg.atol + cfg.rtol * x0[i].abs();
        dnf += (f0[i] / sk[i]).powi(2);
        dny += (x0[i] / sk[i]).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(h_max);
    let mut x1 = [0.0; N];
    for i in 0..N {
        x1[i] = x0[i] + direction * h * f0[i];
    }
    let mut f1 = [0.0; N];
    sys.rhs(t0 + direction * h, &x1, &mut f1);
    let mut der2 = 0.0;
    for i in 0..N {
        der2 += ((f1[i] - f0[i]) / sk[i]).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 || !der12.is_finite() {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(CONTROLLER_EXPONENT)
    };
    direction * (100.0 * h).min(h1).min(h_max)
}

/// The shared integration loop.
fn run<S, O, E, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    t_end: f64,
    cfg: &DopriConfig,
    observer: &mut O,
    step_observer: &mut E,
) -> DopriReport<N>
where
    S: DynamicalSystem<N>,
    O: Observer<N> + ?Sized,
    E: StepObserver<N> + ?Sized,
{
    if let Err(e) = cfg.validate() {
        panic!("invalid Dormand–Prince configuration: {e}");
    }
    assert!(
        t0.is_finite() && t_end.is_finite(),
        "integration interval [{t0}, {t_end}] is not finite"
    );

    let mut report = DopriReport {
        status: RunStatus::Completed,
        t: t0,
        x: x0,
        accepted_steps: 0,
        rejected_steps: 0,
        rhs_evaluations: 0,
        next_step: 0.0,
        stiffness_detected_at: None,
    };

    if let Some(index) = x0.iter().position(|v| !v.is_finite()) {
        report.status = RunStatus::Diverged {
            t: t0,
            fault: StateFault::NonFinite { index },
        };
        return report;
    }
    if let ControlFlow::Break(reason) = observer.observe(0, t0, &x0) {
        report.status = RunStatus::from_stop(reason, t0);
        return report;
    }
    step_observer.start(t0, &x0);
    if t_end == t0 {
        return report;
    }

    let direction = if t_end > t0 { 1.0 } else { -1.0 };
    let span = (t_end - t0).abs();
    let h_max = cfg.h_max.min(span);
    let expo1 = CONTROLLER_EXPONENT - 0.75 * cfg.beta;
    // Hairer's controller works with the inverse ratio h/h_new.
    let inv_fac_max = 1.0 / cfg.fac_max;
    let inv_fac_min = 1.0 / cfg.fac_min;

    let mut t = t0;
    let mut x = x0;
    let mut k1 = [0.0; N];
    sys.rhs(t, &x, &mut k1);
    report.rhs_evaluations = 1;

    let mut h = match cfg.h_init {
        Some(h) => direction * h.abs().min(h_max),
        None => {
            report.rhs_evaluations += 1;
            initial_step(sys, t, &x, &k1, direction, cfg, h_max)
        }
    };
    report.next_step = h;

    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut k5 = [0.0; N];
    let mut k6 = [0.0; N];
    let mut k7 = [0.0; N];
    let mut y = [0.0; N];
    let mut y_stage6 = [0.0; N];
    let mut y1 = [0.0; N];
    let mut err_vec = [0.0; N];
    let mut sk = [0.0; N];

    let mut facold = FACOLD_MIN;
    let mut reject = false;
    let mut attempts: u64 = 0;
    let mut stiff_hits: u32 = 0;
    let mut nonstiff_hits: u32 = 0;

    loop {
        if attempts >= cfg.max_steps {
            report.status = RunStatus::StepLimit { t };
            break;
        }
        // A NaN step (a model returning NaN at the start) also ends the run.
        let remaining = (t_end - t).abs();
        if h.is_nan()
            || h.abs() < cfg.h_min.min(remaining)
            || 0.1 * h.abs() <= t.abs() * f64::EPSILON
        {
            report.status = RunStatus::StepLimit { t };
            break;
        }
        // Hairer: stretch the step to the end when within 1 % of it, so no sliver remains.
        let last = (t + 1.01 * h - t_end) * direction >= 0.0;
        if last {
            h = t_end - t;
        }
        let t_new = if last { t_end } else { t + h };
        attempts += 1;

        for i in 0..N {
            y[i] = x[i] + h * (A21 * k1[i]);
        }
        sys.rhs(t + C2 * h, &y, &mut k2);
        for i in 0..N {
            y[i] = x[i] + h * (A31 * k1[i] + A32 * k2[i]);
        }
        sys.rhs(t + C3 * h, &y, &mut k3);
        for i in 0..N {
            y[i] = x[i] + h * (A41 * k1[i] + A42 * k2[i] + A43 * k3[i]);
        }
        sys.rhs(t + C4 * h, &y, &mut k4);
        for i in 0..N {
            y[i] = x[i] + h * (A51 * k1[i] + A52 * k2[i] + A53 * k3[i] + A54 * k4[i]);
        }
        sys.rhs(t + C5 * h, &y, &mut k5);
        for i in 0..N {
            y_stage6[i] =
                x[i] + h * (A61 * k1[i] + A62 * k2[i] + A63 * k3[i] + A64 * k4[i] + A65 * k5[i]);
        }
        // Stages 6 and 7 are both at t + h: one evaluation of the inputs serves both.
        let inputs = sys.inputs(t_new);
        sys.rhs_with(t_new, &inputs, &y_stage6, &mut k6);
        for i in 0..N {
            y1[i] =
                x[i] + h * (A71 * k1[i] + A73 * k3[i] + A74 * k4[i] + A75 * k5[i] + A76 * k6[i]);
        }
        sys.rhs_with(t_new, &inputs, &y1, &mut k7);
        report.rhs_evaluations += 6;

        for i in 0..N {
            err_vec[i] =
                h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i]);
            sk[i] = cfg.atol + cfg.rtol * x[i].abs().max(y1[i].abs());
        }
        let mut err = rms_norm(&err_vec, &sk);
        if !err.is_finite() {
            err = f64::INFINITY;
        }

        let fac11 = err.powf(expo1);
        if err <= 1.0 {
            // Accepted.
            let fac = (fac11 / facold.powf(cfg.beta) / cfg.safety).clamp(inv_fac_max, inv_fac_min);
            let mut h_new = h / fac;
            facold = err.max(FACOLD_MIN);
            report.accepted_steps += 1;
            let n = report.accepted_steps;

            // Hairer's stiffness test.
            if report.stiffness_detected_at.is_none()
                && (n % STIFFNESS_CHECK_INTERVAL == 0 || stiff_hits > 0)
            {
                let mut num = 0.0;
                let mut den = 0.0;
                for i in 0..N {
                    num += (k7[i] - k6[i]).powi(2);
                    den += (y1[i] - y_stage6[i]).powi(2);
                }
                let hlamb = if den > 0.0 {
                    h.abs() * (num / den).sqrt()
                } else {
                    0.0
                };
                if hlamb > STIFFNESS_HLAMBDA {
                    nonstiff_hits = 0;
                    stiff_hits += 1;
                    if stiff_hits == STIFFNESS_COUNT {
                        report.stiffness_detected_at = Some(t);
                    }
                } else {
                    nonstiff_hits += 1;
                    if nonstiff_hits == NONSTIFF_RESET {
                        stiff_hits = 0;
                    }
                }
            }

            if E::NEEDS_DENSE {
                let mut coefficients = [[0.0; N]; 4];
                for i in 0..N {
                    let ydiff = y1[i] - x[i];
                    let bspl = h * k1[i] - ydiff;
                    coefficients[0][i] = ydiff;
                    coefficients[1][i] = bspl;
                    coefficients[2][i] = ydiff - h * k7[i] - bspl;
                    coefficients[3][i] = h
                        * (D1 * k1[i]
                            + D3 * k3[i]
                            + D4 * k4[i]
                            + D5 * k5[i]
                            + D6 * k6[i]
                            + D7 * k7[i]);
                }
                let dense = DenseStep {
                    t0: t,
                    h,
                    t1: t_new,
                    x0: x,
                    x1: y1,
                    coefficients,
                };
                if let ControlFlow::Break(stop) = step_observer.step(n, &dense) {
                    let t_stop = clamp_into(stop.t, t, t_new);
                    let x_stop = dense.eval(t_stop);
                    // The step is truncated at the stop; the plain observer sees its end.
                    let _ = observer.observe(n, t_stop, &x_stop);
                    report.status = RunStatus::from_stop(stop.reason, t_stop);
                    report.t = t_stop;
                    report.x = x_stop;
                    report.next_step = h;
                    return report;
                }
            }

            if h_new.abs() > h_max {
                h_new = direction * h_max;
            }
            if reject {
                h_new = direction * h_new.abs().min(h.abs());
            }
            reject = false;
            t = t_new;
            x = y1;
            k1 = k7;
            report.next_step = h_new;
            if let ControlFlow::Break(reason) = observer.observe(n, t, &x) {
                report.status = RunStatus::from_stop(reason, t);
                break;
            }
            if last {
                report.status = RunStatus::Completed;
                break;
            }
            h = h_new;
        } else {
            // Rejected: shrink, at most by fac_min.
            h /= inv_fac_min.min(fac11 / cfg.safety);
            reject = true;
            report.rejected_steps += 1;
            report.next_step = h;
        }
    }
    report.t = t;
    report.x = x;
    report
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::ForcedLinearOscillator;

    /// `x' = −λx`: exact solution `x0·e^{−λ(t−t0)}`.
    struct Decay {
        rate: f64,
    }

    impl DynamicalSystem<1> for Decay {
        type Inputs = ();
        fn inputs(&self, _t: f64) {}
        fn rhs_with(&self, _t: f64, _u: &(), x: &[f64; 1], dx: &mut [f64; 1]) {
            dx[0] = -self.rate * x[0];
        }
    }

    /// `x' = p'(t)` for a polynomial `p`: quadrature problems, solved exactly by a method of
    /// sufficient order.
    struct Quadrature {
        degree: i32,
    }

    impl DynamicalSystem<1> for Quadrature {
        type Inputs = ();
        fn inputs(&self, _t: f64) {}
        fn rhs_with(&self, t: f64, _u: &(), _x: &[f64; 1], dx: &mut [f64; 1]) {
            dx[0] = self.degree as f64 * t.powi(self.degree - 1);
        }
    }

    /// `x' = −λ(x − cos t)`: stiff for large λ (explicit steps limited by stability).
    struct StiffRelaxation {
        rate: f64,
    }

    impl DynamicalSystem<1> for StiffRelaxation {
        type Inputs = ();
        fn inputs(&self, _t: f64) {}
        fn rhs_with(&self, t: f64, _u: &(), x: &[f64; 1], dx: &mut [f64; 1]) {
            dx[0] = -self.rate * (x[0] - t.cos());
        }
    }

    fn damped_forced() -> ForcedLinearOscillator {
        ForcedLinearOscillator {
            damping_ratio: 0.05,
            natural_frequency: 1.3,
            force_amplitude: 0.7,
            forcing_frequency: 1.1,
        }
    }

    /// Tolerances swept in the convergence tests.
    const TOLERANCES: [f64; 4] = [1e-4, 1e-6, 1e-8, 1e-10];

    /// Global error allowed at `t_end`, in units of the tolerance. DOPRI5 controls the local
    /// error per step; over a few periods of a lightly damped oscillator the accumulated
    /// error stays within a small multiple of it (measured: ≤ 5.8·tol over 1e-4…1e-10 for
    /// the oscillator, ≤ 0.15·tol for the decay). 10 leaves room without hiding a broken
    /// controller, which would miss by orders of magnitude.
    const GLOBAL_ERROR_FACTOR: f64 = 10.0;

    /// Mid-step dense output against a reference integrated from the same step start with a
    /// much tighter tolerance, in units of the local tolerance `atol + rtol·|x|`: the
    /// continuous extension is one order lower than the step (error O(h⁵) like the local
    /// error of the 4th-order embedded solution the controller bounds), so a few units.
    /// Measured ≤ 0.49.
    const DENSE_LOCAL_FACTOR: f64 = 3.0;

    /// Rounding-level agreement (a few ulps of quantities of order 1–100).
    const ROUNDING: f64 = 1e-12;

    fn max_abs_diff<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max)
    }

    /// Oracle: exact order conditions of the Dormand–Prince 5(4) pair up to order 5 and row
    /// sums `Σ_j a_ij = c_i`, so a mistyped coefficient is caught before any integration.
    #[test]
    fn tableau_satisfies_order_conditions() {
        let c = [0.0, C2, C3, C4, C5, 1.0, 1.0];
        let a: [[f64; 7]; 7] = [
            [0.0; 7],
            [A21, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [A31, A32, 0.0, 0.0, 0.0, 0.0, 0.0],
            [A41, A42, A43, 0.0, 0.0, 0.0, 0.0],
            [A51, A52, A53, A54, 0.0, 0.0, 0.0],
            [A61, A62, A63, A64, A65, 0.0, 0.0],
            [A71, 0.0, A73, A74, A75, A76, 0.0],
        ];
        let b = a[6];
        let e = [E1, 0.0, E3, E4, E5, E6, E7];
        for i in 1..7 {
            let row: f64 = a[i].iter().sum();
            assert!((row - c[i]).abs() < ROUNDING, "row {i}");
        }
        // Quadrature conditions Σ b c^{q-1} = 1/q, q = 1..5.
        for q in 1..=5 {
            let s: f64 = (0..7).map(|i| b[i] * c[i].powi(q - 1)).sum();
            assert!((s - 1.0 / q as f64).abs() < ROUNDING, "order {q}");
        }
        // The embedded 4th-order weights b - e also integrate up to degree 3, and e sums to 0.
        assert!(e.iter().sum::<f64>().abs() < ROUNDING);
        for q in 1..=4 {
            let s: f64 = (0..7).map(|i| (b[i] - e[i]) * c[i].powi(q - 1)).sum();
            assert!((s - 1.0 / q as f64).abs() < ROUNDING, "embedded order {q}");
        }
        // A 3rd-order tree condition: Σ b_i a_ij c_j = 1/6; 4th: Σ b_i c_i a_ij c_j = 1/8.
        let mut s3 = 0.0;
        let mut s4 = 0.0;
        for i in 0..7 {
            for j in 0..7 {
                s3 += b[i] * a[i][j] * c[j];
                s4 += b[i] * c[i] * a[i][j] * c[j];
            }
        }
        assert!((s3 - 1.0 / 6.0).abs() < ROUNDING);
        assert!((s4 - 1.0 / 8.0).abs() < ROUNDING);
    }

    /// Oracle: a method of order 5 with a continuous extension of order 4 integrates
    /// `x' = 5t⁴` exactly at step ends and `x' = 4t³` exactly everywhere in a step (the
    /// solutions are polynomials of the method's degrees). Tolerance: rounding.
    #[test]
    fn exact_on_polynomials_of_the_method_orders() {
        let cfg = DopriConfig {
            h_init: Some(0.5),
            ..DopriConfig::with_tolerances(1e-3, 1e-3)
        };
        let r = integrate(&Quadrature { degree: 5 }, 0.0, [0.0], 2.0, &cfg, &mut ());
        assert!((r.x[0] - 32.0).abs() < ROUNDING * 32.0, "x(2) = {}", r.x[0]);

        struct Check {
            worst: f64,
        }
        impl StepObserver<1> for Check {
            fn step(&mut self, _n: u64, s: &DenseStep<1>) -> ControlFlow<StepStop> {
                for j in 0..=10 {
                    let t = s.t0() + s.h() * j as f64 / 10.0;
                    let err = (s.eval(t)[0] - t.powi(4)).abs();
                    self.worst = self.worst.max(err);
                }
                ControlFlow::Continue(())
            }
        }
        let mut check = Check { worst: 0.0 };
        integrate_dense(
            &Quadrature { degree: 4 },
            0.0,
            [0.0],
            2.0,
            &cfg,
            &mut (),
            &mut check,
        );
        assert!(check.worst < ROUNDING * 16.0, "dense error {}", check.worst);
    }

    /// Oracle: exact solution `e^{−t}`. Global error at `t_end = 5` below
    /// `GLOBAL_ERROR_FACTOR·tol` for every tolerance, and falling as the tolerance falls.
    #[test]
    fn decay_meets_tolerance() {
        let sys = Decay { rate: 1.0 };
        let mut previous = f64::INFINITY;
        for tol in TOLERANCES {
            let cfg = DopriConfig::with_tolerances(tol, tol);
            let r = integrate(&sys, 0.0, [1.0], 5.0, &cfg, &mut ());
            assert_eq!(r.status, RunStatus::Completed);
            assert_eq!(r.t, 5.0);
            let err = (r.x[0] - (-5.0f64).exp()).abs();
            eprintln!(
                "decay tol {tol:e}: error {err:.3e} = {:.3}·tol, {} steps",
                err / tol,
                r.accepted_steps
            );
            assert!(err < GLOBAL_ERROR_FACTOR * tol, "tol {tol}: error {err}");
            assert!(err < previous, "error did not decrease at tol {tol}");
            previous = err;
        }
    }

    /// Oracle: exact general solution of the damped forced linear oscillator
    /// ([`ForcedLinearOscillator::solution`]). Global error at `t_end = 20` (about four
    /// forcing periods, transient still present) below `GLOBAL_ERROR_FACTOR·tol`, falling
    /// with tol.
    #[test]
    fn linear_oscillator_meets_tolerance() {
        let sys = damped_forced();
        let x0 = [0.4, -0.3];
        let t_end = 20.0;
        let exact = sys.solution(0.0, x0, t_end);
        let mut previous = f64::INFINITY;
        for tol in TOLERANCES {
            let cfg = DopriConfig::with_tolerances(tol, tol);
            let r = integrate(&sys, 0.0, x0, t_end, &cfg, &mut ());
            assert_eq!(r.status, RunStatus::Completed);
            let err = max_abs_diff(&r.x, &exact);
            eprintln!(
                "oscillator tol {tol:e}: error {err:.3e} = {:.3}·tol, {} accepted, {} rejected",
                err / tol,
                r.accepted_steps,
                r.rejected_steps
            );
            assert!(err < GLOBAL_ERROR_FACTOR * tol, "tol {tol}: error {err}");
            assert!(err < previous, "error did not decrease at tol {tol}");
            previous = err;
        }
    }

    /// Oracle: the exact solution (global check) and a tight-tolerance re-integration from
    /// each step's start (local check). The dense output at mid-step is within
    /// `GLOBAL_ERROR_FACTOR·tol` of the exact solution and within
    /// `DENSE_LOCAL_FACTOR·(atol + rtol|x|)` of the local reference.
    #[test]
    fn dense_output_mid_step_matches() {
        let sys = damped_forced();
        let x0 = [0.4, -0.3];
        for tol in [1e-5, 1e-7, 1e-9] {
            struct Mid<'a> {
                sys: &'a ForcedLinearOscillator,
                x0: [f64; 2],
                tol: f64,
                worst_global: f64,
                worst_local: f64,
            }
            impl StepObserver<2> for Mid<'_> {
                fn step(&mut self, _n: u64, s: &DenseStep<2>) -> ControlFlow<StepStop> {
                    let tm = s.t0() + 0.5 * s.h();
                    let xm = s.eval(tm);
                    let exact = self.sys.solution(0.0, self.x0, tm);
                    self.worst_global = self.worst_global.max(max_abs_diff(&xm, &exact));
                    let tight = DopriConfig::with_tolerances(1e-14, 1e-14);
                    let r = integrate(self.sys, s.t0(), *s.x0(), tm, &tight, &mut ());
                    for i in 0..2 {
                        let scale = self.tol + self.tol * r.x[i].abs();
                        self.worst_local = self.worst_local.max((xm[i] - r.x[i]).abs() / scale);
                    }
                    ControlFlow::Continue(())
                }
            }
            let mut mid = Mid {
                sys: &sys,
                x0,
                tol,
                worst_global: 0.0,
                worst_local: 0.0,
            };
            let cfg = DopriConfig::with_tolerances(tol, tol);
            integrate_dense(&sys, 0.0, x0, 20.0, &cfg, &mut (), &mut mid);
            eprintln!(
                "dense tol {tol:e}: global {:.3e} = {:.3}·tol, local {:.3} units",
                mid.worst_global,
                mid.worst_global / tol,
                mid.worst_local
            );
            assert!(mid.worst_global < GLOBAL_ERROR_FACTOR * tol);
            assert!(mid.worst_local < DENSE_LOCAL_FACTOR);
        }
    }

    /// Oracle: the interpolant's defining properties: it reproduces the step's end states
    /// exactly and has derivative `f(t0, x0)` and `f(t1, x1)` at the ends (C¹ continuity).
    #[test]
    fn dense_step_end_conditions() {
        let sys = damped_forced();
        struct Ends<'a> {
            sys: &'a ForcedLinearOscillator,
            worst: f64,
        }
        impl StepObserver<2> for Ends<'_> {
            fn step(&mut self, _n: u64, s: &DenseStep<2>) -> ControlFlow<StepStop> {
                assert_eq!(s.eval(s.t0()), *s.x0());
                assert_eq!(s.eval(s.t1()), *s.x1());
                let x1_poly = s.eval_theta(1.0);
                let mut f0 = [0.0; 2];
                let mut f1 = [0.0; 2];
                self.sys.rhs(s.t0(), s.x0(), &mut f0);
                self.sys.rhs(s.t1(), s.x1(), &mut f1);
                let d0 = s.derivative(s.t0());
                let d1 = s.derivative(s.t1());
                self.worst = self
                    .worst
                    .max(max_abs_diff(&x1_poly, s.x1()))
                    .max(max_abs_diff(&d0, &f0))
                    .max(max_abs_diff(&d1, &f1));
                ControlFlow::Continue(())
            }
        }
        let mut ends = Ends {
            sys: &sys,
            worst: 0.0,
        };
        let cfg = DopriConfig::with_tolerances(1e-6, 1e-6);
        integrate_dense(&sys, 0.0, [0.4, -0.3], 10.0, &cfg, &mut (), &mut ends);
        assert!(ends.worst < ROUNDING, "worst {}", ends.worst);
    }

    /// Oracle: bookkeeping identities. The observer sees the initial state and each accepted
    /// step once, in order; FSAL gives 6 evaluations per attempt + 1 (+1 for HINIT).
    #[test]
    fn observer_sees_every_accepted_step_and_counts_add_up() {
        struct Count {
            calls: u64,
            last_n: Option<u64>,
            last_t: f64,
        }
        impl Observer<2> for Count {
            fn observe(&mut self, n: u64, t: f64, _x: &[f64; 2]) -> ControlFlow<StopReason> {
                assert_eq!(n, self.last_n.map_or(0, |m| m + 1));
                assert!(t >= self.last_t);
                self.last_n = Some(n);
                self.last_t = t;
                self.calls += 1;
                ControlFlow::Continue(())
            }
        }
        let sys = damped_forced();
        for h_init in [None, Some(0.1)] {
            let mut obs = Count {
                calls: 0,
                last_n: None,
                last_t: f64::NEG_INFINITY,
            };
            let cfg = DopriConfig {
                h_init,
                ..DopriConfig::with_tolerances(1e-8, 1e-8)
            };
            let r = integrate(&sys, 0.0, [1.0, 0.0], 10.0, &cfg, &mut obs);
            assert_eq!(r.status, RunStatus::Completed);
            assert_eq!(obs.calls, r.accepted_steps + 1);
            assert_eq!(obs.last_t, 10.0);
            let extra = if h_init.is_none() { 2 } else { 1 };
            assert_eq!(
                r.rhs_evaluations,
                6 * (r.accepted_steps + r.rejected_steps) + extra
            );
        }
    }

    /// Oracle: the observer protocol. `Break(Done)` at step 5 ends the run `Stopped` at that
    /// step's time with that state; `Break(Fault)` gives `Diverged`; a break on the initial
    /// state stops at `t0` without stepping.
    #[test]
    fn observer_break_stops_the_run() {
        struct StopAt {
            n: u64,
            seen: Option<(f64, [f64; 2])>,
            fault: bool,
        }
        impl Observer<2> for StopAt {
            fn observe(&mut self, n: u64, t: f64, x: &[f64; 2]) -> ControlFlow<StopReason> {
                if n == self.n {
                    self.seen = Some((t, *x));
                    if self.fault {
                        return ControlFlow::Break(StopReason::Fault(StateFault::NonFinite {
                            index: 1,
                        }));
                    }
                    return ControlFlow::Break(StopReason::Done);
                }
                ControlFlow::Continue(())
            }
        }
        let sys = damped_forced();
        let cfg = DopriConfig::default();
        let mut obs = StopAt {
            n: 5,
            seen: None,
            fault: false,
        };
        let r = integrate(&sys, 0.0, [1.0, 0.0], 100.0, &cfg, &mut obs);
        let (t, x) = obs.seen.unwrap();
        assert_eq!(r.status, RunStatus::Stopped { t });
        assert!(r.status.is_ok());
        assert_eq!(r.t, t);
        assert_eq!(r.x, x);
        assert_eq!(r.accepted_steps, 5);

        let mut obs = StopAt {
            n: 3,
            seen: None,
            fault: true,
        };
        let r = integrate(&sys, 0.0, [1.0, 0.0], 100.0, &cfg, &mut obs);
        assert!(matches!(r.status, RunStatus::Diverged { .. }));
        assert_eq!(r.status.label(), "diverged");

        let mut obs = StopAt {
            n: 0,
            seen: None,
            fault: false,
        };
        let r = integrate(&sys, 0.0, [1.0, 0.0], 100.0, &cfg, &mut obs);
        assert_eq!(r.status, RunStatus::Stopped { t: 0.0 });
        assert_eq!(r.rhs_evaluations, 0);
    }

    /// Oracle: the limits in the configuration. Too few steps or a too-large `h_min` end
    /// with `StepLimit`; a non-finite initial state is reported as `Diverged` at `t0`.
    #[test]
    fn limits_end_the_run_with_a_status() {
        let sys = damped_forced();
        let cfg = DopriConfig {
            max_steps: 10,
            ..DopriConfig::with_tolerances(1e-10, 1e-10)
        };
        let r = integrate(&sys, 0.0, [1.0, 0.0], 100.0, &cfg, &mut ());
        assert!(matches!(r.status, RunStatus::StepLimit { .. }));
        assert_eq!(r.accepted_steps + r.rejected_steps, 10);

        let cfg = DopriConfig {
            h_min: 1.0,
            ..DopriConfig::with_tolerances(1e-10, 1e-10)
        };
        let r = integrate(&sys, 0.0, [1.0, 0.0], 100.0, &cfg, &mut ());
        assert!(matches!(r.status, RunStatus::StepLimit { t } if t < 100.0));

        let r = integrate(&sys, 0.0, [f64::NAN, 0.0], 1.0, &cfg, &mut ());
        assert_eq!(
            r.status,
            RunStatus::Diverged {
                t: 0.0,
                fault: StateFault::NonFinite { index: 0 }
            }
        );

        // h_max is honoured.
        struct MaxStep {
            last_t: f64,
            worst: f64,
        }
        impl Observer<2> for MaxStep {
            fn observe(&mut self, _n: u64, t: f64, _x: &[f64; 2]) -> ControlFlow<StopReason> {
                self.worst = self.worst.max(t - self.last_t);
                self.last_t = t;
                ControlFlow::Continue(())
            }
        }
        let cfg = DopriConfig {
            h_max: 0.01,
            ..DopriConfig::with_tolerances(1e-3, 1e-3)
        };
        let mut obs = MaxStep {
            last_t: 0.0,
            worst: 0.0,
        };
        integrate(&sys, 0.0, [1.0, 0.0], 1.0, &cfg, &mut obs);
        assert!(obs.worst <= 0.01 * (1.0 + ROUNDING));
    }

    /// Oracle: termination. A model that returns NaN beyond t = 1 makes every step fail;
    /// the run must end with `StepLimit` near t = 1 after a bounded number of attempts
    /// (the step shrinks by `fac_min` per rejection until it is below rounding of t), and a
    /// model that is NaN from the start must end too (no NaN step size loop).
    #[test]
    fn non_finite_rhs_ends_the_run() {
        struct Breaks(f64);
        impl DynamicalSystem<1> for Breaks {
            type Inputs = ();
            fn inputs(&self, _t: f64) {}
            fn rhs_with(&self, t: f64, _u: &(), _x: &[f64; 1], dx: &mut [f64; 1]) {
                dx[0] = if t > self.0 { f64::NAN } else { 1.0 };
            }
        }
        let cfg = DopriConfig::default();
        let r = integrate(&Breaks(1.0), 0.0, [0.0], 10.0, &cfg, &mut ());
        assert!(matches!(r.status, RunStatus::StepLimit { t } if (t - 1.0).abs() < 1e-6));
        assert!(r.rejected_steps < 100, "{} rejections", r.rejected_steps);
        let r = integrate(&Breaks(-1.0), 0.0, [0.0], 10.0, &cfg, &mut ());
        assert!(matches!(r.status, RunStatus::StepLimit { t: 0.0 }));
        assert!(r.rejected_steps < 1000);
    }

    /// Oracle: each field's documented range.
    #[test]
    fn config_validation_names_the_field() {
        assert!(DopriConfig::default().validate().is_ok());
        let bad = DopriConfig {
            atol: 0.0,
            ..DopriConfig::default()
        };
        let e = bad.validate().unwrap_err();
        assert_eq!(e.field, "atol");
        assert!(e.to_string().contains("atol = 0"));
        let bad = DopriConfig {
            h_init: Some(f64::NAN),
            ..DopriConfig::default()
        };
        assert_eq!(bad.validate().unwrap_err().field, "h_init");
        let bad = DopriConfig {
            safety: 1.5,
            ..DopriConfig::default()
        };
        assert_eq!(bad.validate().unwrap_err().field, "safety");
    }

    /// Oracle: exact solution `e^{−(t−1)}` integrated backwards from `t0 = 1` to 0
    /// (`x(0) = e`), to `GLOBAL_ERROR_FACTOR·tol` relative.
    #[test]
    fn integrates_backwards_in_time() {
        let tol = 1e-9;
        let cfg = DopriConfig::with_tolerances(tol, tol);
        let r = integrate(&Decay { rate: 1.0 }, 1.0, [1.0], 0.0, &cfg, &mut ());
        assert_eq!(r.status, RunStatus::Completed);
        assert_eq!(r.t, 0.0);
        let e = std::f64::consts::E;
        assert!((r.x[0] - e).abs() < GLOBAL_ERROR_FACTOR * tol * e);
    }

    /// Oracle: the exact oscillator solution at the requested times (including `t0` and
    /// repeated times), to `GLOBAL_ERROR_FACTOR·tol`.
    #[test]
    fn output_at_requested_times() {
        let sys = damped_forced();
        let x0 = [0.4, -0.3];
        let tol = 1e-9;
        let cfg = DopriConfig::with_tolerances(tol, tol);
        let times: Vec<f64> = [0.0, 0.0, 0.013, 1.0, 1.0, 2.5, 7.77, 9.999, 10.0].to_vec();
        let out = integrate_to_times(&sys, 0.0, x0, &times, &cfg);
        assert_eq!(out.report.status, RunStatus::Completed);
        assert_eq!(out.t, times);
        assert_eq!(out.x.len(), times.len());
        assert_eq!(out.x[0], x0);
        let mut worst: f64 = 0.0;
        for (t, x) in out.t.iter().zip(&out.x) {
            worst = worst.max(max_abs_diff(x, &sys.solution(0.0, x0, *t)));
        }
        eprintln!("integrate_to_times: worst error {worst:.3e}");
        assert!(worst < GLOBAL_ERROR_FACTOR * tol);
        assert_eq!(*out.x.last().unwrap(), out.report.x);

        // Backwards, and empty.
        let back = integrate_to_times(&sys, 10.0, out.report.x, &[9.0, 5.0, 0.0], &cfg);
        assert_eq!(back.x.len(), 3);
        assert!(max_abs_diff(&back.x[2], &x0) < 100.0 * GLOBAL_ERROR_FACTOR * tol);
        let empty = integrate_to_times(&sys, 0.0, x0, &[], &cfg);
        assert!(empty.x.is_empty());
    }

    /// Oracle: Hairer's stiffness test on `x' = −10⁴(x − cos t)`, whose explicit steps are
    /// limited by stability (h·λ ≈ 3.3) once the transient has decayed. It must be flagged;
    /// the non-stiff oscillator must not be.
    #[test]
    fn stiffness_is_detected() {
        let cfg = DopriConfig::with_tolerances(1e-6, 1e-6);
        let r = integrate(
            &StiffRelaxation { rate: 1e4 },
            0.0,
            [0.0],
            5.0,
            &cfg,
            &mut (),
        );
        eprintln!(
            "stiff: {:?} after {} steps",
            r.stiffness_detected_at, r.accepted_steps
        );
        assert!(r.stiffness_detected_at.is_some());
        let r = integrate(&damped_forced(), 0.0, [1.0, 0.0], 2000.0, &cfg, &mut ());
        assert!(r.accepted_steps > STIFFNESS_CHECK_INTERVAL);
        assert_eq!(r.stiffness_detected_at, None);
    }

    /// Oracle: the tuple protocol. A first step observer that stops at a given time makes the
    /// second one see the truncated step; the run ends at the earlier stop time with the
    /// interpolated state.
    #[test]
    fn step_observer_stop_truncates_the_step() {
        struct StopAfterTime(f64);
        impl StepObserver<2> for StopAfterTime {
            fn step(&mut self, _n: u64, s: &DenseStep<2>) -> ControlFlow<StepStop> {
                if s.contains(self.0) {
                    ControlFlow::Break(StepStop {
                        t: self.0,
                        reason: StopReason::Done,
                    })
                } else {
                    ControlFlow::Continue(())
                }
            }
        }
        struct LastEnd(f64);
        impl StepObserver<2> for LastEnd {
            fn step(&mut self, _n: u64, s: &DenseStep<2>) -> ControlFlow<StepStop> {
                self.0 = s.t1();
                ControlFlow::Continue(())
            }
        }
        let sys = damped_forced();
        let x0 = [0.4, -0.3];
        let tol = 1e-10;
        let cfg = DopriConfig::with_tolerances(tol, tol);
        let mut pair = (StopAfterTime(3.21), LastEnd(0.0));
        let r = integrate_dense(&sys, 0.0, x0, 10.0, &cfg, &mut (), &mut pair);
        assert_eq!(r.status, RunStatus::Stopped { t: 3.21 });
        assert_eq!(r.t, 3.21);
        assert_eq!(pair.1 .0, 3.21);
        assert!(max_abs_diff(&r.x, &sys.solution(0.0, x0, 3.21)) < GLOBAL_ERROR_FACTOR * tol);

        // The later of two stops loses.
        let mut triple = (StopAfterTime(5.0), StopAfterTime(4.9), LastEnd(0.0));
        let r = integrate_dense(
            &sys,
            0.0,
            x0,
            10.0,
            &DopriConfig { h_max: 1.0, ..cfg },
            &mut (),
            &mut triple,
        );
        assert_eq!(r.t, 4.9);
        assert_eq!(triple.2 .0, 4.9);
    }
}
