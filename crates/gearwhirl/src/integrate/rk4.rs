//! Classical fourth-order Runge–Kutta on a fixed output grid.
//!
//! The output grid is `t_n = t_0 + n·Δt` (an exact clock, never an accumulated sum), and an
//! observer sees the state at every grid point. Two modes ([`Rk4Mode`]):
//!
//! - **Plain** — one RK4 step per output step, the seed paper's method. Every
//!   `probe_interval` steps the step is repeated as two half steps (step doubling) to
//!   *measure* the local error `|y_h − y_{h/2,h/2}|/15`; the measurement never changes the
//!   solution, and the run reports the largest estimate it saw together with the largest
//!   ratio of the system's stiffness estimate to RK4's real-axis stability limit.
//! - **Sub-stepped** — every output step is split into `n` equal internal sub-steps. `n` is
//!   at least `⌈rate·Δt/2⌉` from the system's [`DynamicalSystem::stiffness_rate`] and is
//!   doubled until the step-doubling estimate (the same step taken with `n` and `2n`
//!   sub-steps) is below the tolerance; the `2n` result is kept. When the estimate falls far
//!   below the tolerance, `n` is halved for the next step.
//!
//! When the system's forcing is periodic ([`DynamicalSystem::input_period`]) and the step
//! divides the period, the inputs are tabulated once on the half-step grid, so the hot loop
//! evaluates no transcendental function of time. Nothing is allocated per step.

use super::{Observer, RunStatus};
use crate::system::{DynamicalSystem, StateFault};
use std::ops::ControlFlow;

/// Real-axis stability limit of classical RK4: `|λ|·h ≤ 2.785` for a real negative `λ`.
pub const RK4_REAL_STABILITY_LIMIT: f64 = 2.785_293_563_405_282;

/// Step-doubling error estimate divisor for a fourth-order method: `(2^4 − 1)`.
const RICHARDSON_DIVISOR: f64 = 15.0;

/// How the fixed-grid RK4 advances each output step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rk4Mode {
    /// One RK4 step per output step (the seed paper's method). The local error is measured by
    /// step doubling every `probe_interval` steps and reported, never acted upon.
    Plain {
        /// Measure the local error every this many steps (0 = never).
        probe_interval: u32,
    },
    /// Automatic internal sub-steps chosen by step doubling (and the stiffness estimate).
    SubStepped {
        /// Absolute tolerance on the max-norm step-doubling estimate `|y_n − y_2n|/15`.
        tolerance: f64,
        /// Largest number of sub-steps per output step before the run fails.
        max_substeps: u32,
    },
}

impl Default for Rk4Mode {
    fn default() -> Self {
        Rk4Mode::SubStepped {
            tolerance: 1e-6,
            max_substeps: 4096,
        }
    }
}

/// Settings of a fixed-grid RK4 run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4Config {
    /// Output step Δt (in the system's time unit).
    pub step: f64,
    /// Plain or sub-stepped.
    pub mode: Rk4Mode,
}

/// What a fixed-grid RK4 run did.
#[derive(Debug, Clone, PartialEq)]
pub struct Rk4Report<const N: usize> {
    /// How the run ended.
    pub status: RunStatus,
    /// Output steps completed.
    pub steps: u64,
    /// Time reached.
    pub t: f64,
    /// State reached.
    pub x: [f64; N],
    /// Largest step-doubling local-error estimate seen (max-norm, absolute). `NaN` if never
    /// measured.
    pub max_error_estimate: f64,
    /// Largest number of sub-steps used for one output step (1 in plain mode).
    pub max_substeps: u32,
    /// Largest `rate·h_sub / 2.785` seen, where `rate` is the system's stiffness estimate
    /// (`NaN` when the system gives none). Above 1 the explicit step is beyond RK4's
    /// real-axis stability limit and plain-mode results are unreliable.
    pub max_stability_ratio: f64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Whether the periodic input table was used.
    pub tabulated_inputs: bool,
}

impl<const N: usize> Rk4Report<N> {
    /// `true` if plain-mode results should not be trusted: the stiffness estimate exceeded the
    /// stability limit or the measured local error exceeded `tolerance`.
    pub fn unreliable(&self, tolerance: f64) -> bool {
        self.max_stability_ratio > 1.0 || self.max_error_estimate > tolerance
    }
}

/// The inputs of a system over one period on the half-step grid, or computed on demand.
struct InputSource<I> {
    table: Vec<I>,
    /// Half-step index of `t_0` modulo the table length.
    offset: usize,
}

impl<I: Copy> InputSource<I> {
    fn new<S, const N: usize>(sys: &S, t0: f64, h: f64) -> Self
    where
        S: DynamicalSystem<N, Inputs = I>,
    {
        let empty = InputSource {
            table: Vec::new(),
            offset: 0,
        };
        let Some(period) = sys.input_period() else {
            return empty;
        };
        let m = period / h;
        let m_round = m.round();
        // Tabulate only when the step divides the period to rounding accuracy, the table is a
        // sensible size, and t0 sits on the half-step grid of the period.
        if !(m_round >= 1.0 && (m - m_round).abs() <= 1e-9 * m_round && m_round <= 1.0e6) {
            return empty;
        }
        let k0 = 2.0 * t0 / h;
        if (k0 - k0.round()).abs() > 1e-9 * k0.abs().max(1.0) {
            return empty;
        }
        let len = 2 * m_round as usize;
        let dt = period / len as f64;
        let table = (0..len).map(|k| sys.inputs(k as f64 * dt)).collect();
        let offset = (k0.round() as i64).rem_euclid(len as i64) as usize;
        InputSource { table, offset }
    }

    #[inline(always)]
    fn tabulated(&self) -> bool {
        !self.table.is_empty()
    }

    /// Inputs at half-step index `k` from `t_0` (only when tabulated).
    #[inline(always)]
    fn at(&self, k: u64) -> I {
        let len = self.table.len() as u64;
        self.table[((k + self.offset as u64) % len) as usize]
    }

    /// The table position of half-step index `k` from `t_0`.
    #[inline(always)]
    fn position(&self, k: u64) -> usize {
        ((k + self.offset as u64) % self.table.len() as u64) as usize
    }

    /// Inputs at table position `pos + 1` and `pos + 2` (wrapping), i.e. the midpoint and end
    /// of the step starting at table position `pos`.
    #[inline(always)]
    fn step_pair(&self, pos: usize) -> (I, I) {
        let len = self.table.len();
        let a = if pos + 1 >= len {
            pos + 1 - len
        } else {
            pos + 1
        };
        let b = if a + 1 >= len { a + 1 - len } else { a + 1 };
        (self.table[a], self.table[b])
    }
}

/// One classical RK4 step with the inputs at `t`, `t + h/2` and `t + h` given.
#[inline(always)]
fn rk4_step<S: DynamicalSystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    h: f64,
    u0: &S::Inputs,
    u1: &S::Inputs,
    u2: &S::Inputs,
    x: &mut [f64; N],
) {
    let mut k1 = [0.0; N];
    let mut k2 = [0.0; N];
    let mut k3 = [0.0; N];
    let mut k4 = [0.0; N];
    let mut tmp = [0.0; N];
    let hh = 0.5 * h;
    sys.rhs_with(t, u0, x, &mut k1);
    for i in 0..N {
        tmp[i] = x[i] + hh * k1[i];
    }
    sys.rhs_with(t + hh, u1, &tmp, &mut k2);
    for i in 0..N {
        tmp[i] = x[i] + hh * k2[i];
    }
    sys.rhs_with(t + hh, u1, &tmp, &mut k3);
    for i in 0..N {
        tmp[i] = x[i] + h * k3[i];
    }
    sys.rhs_with(t + h, u2, &tmp, &mut k4);
    let h6 = h / 6.0;
    for i in 0..N {
        x[i] += h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

/// Advances `x` from `t` over `h` in `n` equal RK4 sub-steps, computing inputs on demand.
#[inline]
fn advance_substeps<S: DynamicalSystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    h: f64,
    n: u32,
    x: &mut [f64; N],
) {
    let hs = h / n as f64;
    let mut u0 = sys.inputs(t);
    for j in 0..n {
        let tj = t + j as f64 * hs;
        let tn = if j + 1 == n {
            t + h
        } else {
            t + (j + 1) as f64 * hs
        };
        let u1 = sys.inputs(tj + 0.5 * hs);
        let u2 = sys.inputs(tn);
        rk4_step(sys, tj, tn - tj, &u0, &u1, &u2, x);
        u0 = u2;
    }
}

/// Max-norm of the difference of two states divided by 15 (the step-doubling estimate).
#[inline]
fn doubling_estimate<const N: usize>(coarse: &[f64; N], fine: &[f64; N]) -> f64 {
    let mut e = 0.0f64;
    for i in 0..N {
        let d = (fine[i] - coarse[i]).abs();
        // NaN must propagate into the estimate: `max` would drop it.
        if d.is_nan() {
            return f64::NAN;
        }
        e = e.max(d);
    }
    e / RICHARDSON_DIVISOR
}

/// Integrates `sys` from `(t0, x0)` over `n_steps` output steps of `cfg.step`, calling the
/// observer at `n = 0` (the initial state) and after every output step.
///
/// ```
/// use gearwhirl::integrate::rk4::{integrate_grid, Rk4Config, Rk4Mode};
/// use gearwhirl::system::DynamicalSystem;
/// struct Decay;
/// impl DynamicalSystem<1> for Decay {
///     type Inputs = ();
///     fn inputs(&self, _t: f64) {}
///     fn rhs_with(&self, _t: f64, _u: &(), x: &[f64; 1], dx: &mut [f64; 1]) { dx[0] = -x[0]; }
/// }
/// let cfg = Rk4Config { step: 0.01, mode: Rk4Mode::Plain { probe_interval: 0 } };
/// let r = integrate_grid(&Decay, 0.0, [1.0], 100, &cfg, &mut ());
/// assert!((r.x[0] - (-1.0f64).exp()).abs() < 1e-9);
/// ```
pub fn integrate_grid<S, O, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    n_steps: u64,
    cfg: &Rk4Config,
    observer: &mut O,
) -> Rk4Report<N>
where
    S: DynamicalSystem<N>,
    O: Observer<N>,
{
    let h = cfg.step;
    let mut x = x0;
    let mut report = Rk4Report {
        status: RunStatus::Completed,
        steps: 0,
        t: t0,
        x,
        max_error_estimate: f64::NAN,
        max_substeps: 1,
        max_stability_ratio: f64::NAN,
        rhs_evaluations: 0,
        tabulated_inputs: false,
    };
    if let ControlFlow::Break(reason) = observer.observe(0, t0, &x) {
        report.status = RunStatus::from_stop(reason, t0);
        return report;
    }
    let inputs = InputSource::new(sys, t0, h);
    report.tabulated_inputs = inputs.tabulated();
    let grid = |n: u64| t0 + n as f64 * h;

    match cfg.mode {
        Rk4Mode::Plain { probe_interval } => {
            let mut max_err = f64::NAN;
            let mut max_ratio = f64::NAN;
            let mut evals = 0u64;
            let mut u0 = if inputs.tabulated() {
                inputs.at(0)
            } else {
                sys.inputs(t0)
            };
            let mut pos = if inputs.tabulated() {
                inputs.position(0)
            } else {
                0
            };
            for n in 0..n_steps {
                let t = grid(n);
                let t1 = grid(n + 1);
                let (u1, u2) = if inputs.tabulated() {
                    let pair = inputs.step_pair(pos);
                    pos += 2;
                    if pos >= inputs.table.len() {
                        pos -= inputs.table.len();
                    }
                    pair
                } else {
                    (sys.inputs(t + 0.5 * h), sys.inputs(t1))
                };
                let probe = probe_interval > 0 && n % probe_interval as u64 == 0;
                if probe {
                    let mut fine = x;
                    advance_substeps(sys, t, t1 - t, 2, &mut fine);
                    let mut coarse = x;
                    rk4_step(sys, t, t1 - t, &u0, &u1, &u2, &mut coarse);
                    let e = doubling_estimate(&coarse, &fine);
                    max_err = if max_err.is_nan() { e } else { max_err.max(e) };
                    if let Some(rate) = sys.stiffness_rate(&x) {
                        let r = rate * h / RK4_REAL_STABILITY_LIMIT;
                        max_ratio = if max_ratio.is_nan() {
                            r
                        } else {
                            max_ratio.max(r)
                        };
                    }
                    evals += 8;
                    x = coarse;
                } else {
                    rk4_step(sys, t, t1 - t, &u0, &u1, &u2, &mut x);
                }
                evals += 4;
                u0 = u2;
                if let ControlFlow::Break(reason) = observer.observe(n + 1, t1, &x) {
                    report.status = RunStatus::from_stop(reason, t1);
                    report.steps = n + 1;
                    report.t = t1;
                    break;
                }
                report.steps = n + 1;
                report.t = t1;
            }
            report.max_error_estimate = max_err;
            report.max_stability_ratio = max_ratio;
            report.rhs_evaluations = evals;
        }
        Rk4Mode::SubStepped {
            tolerance,
            max_substeps,
        } => {
            let max_substeps = max_substeps.max(1);
            let mut n_sub: u32 = 1;
            let mut max_err = 0.0f64;
            let mut max_ratio = f64::NAN;
            let mut max_used = 1u32;
            let mut evals = 0u64;
            'steps: for n in 0..n_steps {
                let t = grid(n);
                let t1 = grid(n + 1);
                if let Some(rate) = sys.stiffness_rate(&x) {
                    // Keep rate·h_sub ≤ 2, safely inside the 2.785 limit (spec §7.2).
                    let need = (rate * h / 2.0).ceil();
                    let need = if need.is_finite() {
                        need.clamp(1.0, max_substeps as f64) as u32
                    } else {
                        max_substeps
                    };
                    n_sub = n_sub.max(need);
                }
                loop {
                    let mut coarse = x;
                    advance_substeps(sys, t, t1 - t, n_sub, &mut coarse);
                    let mut fine = x;
                    advance_substeps(sys, t, t1 - t, 2 * n_sub, &mut fine);
                    evals += 12 * n_sub as u64;
                    let e = doubling_estimate(&coarse, &fine);
                    if e <= tolerance {
                        x = fine;
                        max_err = max_err.max(e);
                        max_used = max_used.max(2 * n_sub);
                        if let Some(rate) = sys.stiffness_rate(&x) {
                            let r = rate * (t1 - t) / (2 * n_sub) as f64 / RK4_REAL_STABILITY_LIMIT;
                            max_ratio = if max_ratio.is_nan() {
                                r
                            } else {
                                max_ratio.max(r)
                            };
                        }
                        // Halving n multiplies the estimate by ~16 for a smooth problem:
                        // relax only with a margin of 4 below the tolerance after that.
                        if n_sub > 1 && e * 16.0 * 4.0 < tolerance {
                            n_sub /= 2;
                        }
                        break;
                    }
                    if e.is_nan() {
                        let index = fine.iter().position(|v| !v.is_finite()).unwrap_or(0);
                        report.status = RunStatus::Diverged {
                            t,
                            fault: StateFault::NonFinite { index },
                        };
                        break 'steps;
                    }
                    if 2 * n_sub > max_substeps {
                        report.status = RunStatus::ErrorTooLarge { t, estimate: e };
                        max_err = max_err.max(e);
                        break 'steps;
                    }
                    n_sub *= 2;
                }
                report.steps = n + 1;
                report.t = t1;
                if let ControlFlow::Break(reason) = observer.observe(n + 1, t1, &x) {
                    report.status = RunStatus::from_stop(reason, t1);
                    break;
                }
            }
            report.max_error_estimate = max_err;
            report.max_stability_ratio = max_ratio;
            report.max_substeps = max_used;
            report.rhs_evaluations = evals;
        }
    }
    report.x = x;
    report
}
