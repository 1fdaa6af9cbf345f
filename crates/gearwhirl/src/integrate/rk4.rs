//! Classical fourth-order Runge–Kutta on a fixed output grid.
//!
//! The output grid is `t_n = t_0 + n·Δt` (an exact clock, never an accumulated sum), and an
//! observer sees the state at every grid point. Two modes ([`Rk4Mode`]):
//!
//! - **Plain** — one RK4 step per output step, the seed paper's method. Every
//!   `probe_interval` steps (at most every second step) the pair of steps starting there is
//!   compared with one step of twice the size from the same state (step doubling in reverse:
//!   the inputs of the double step fall on the tabulated half-step grid, so a probe costs one
//!   extra RK4 step and no transcendental call). `|y_{h,h} − y_{2h}|/15` is Richardson's
//!   estimate of the error of the pair, so `|y_{h,h} − y_{2h}|/30` *measures* the local error
//!   of each step actually taken; the measurement never changes the solution, and the run
//!   reports the largest estimate it saw together with the largest ratio of the system's
//!   stiffness estimate to RK4's real-axis stability limit.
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
    /// One RK4 step per output step (the seed paper's method). The local error of the steps
    /// taken is measured by (reverse) step doubling every `probe_interval` steps and reported,
    /// never acted upon.
    Plain {
        /// Measure the local error every this many steps (0 = never).
        probe_interval: u32,
    },
    /// Automatic internal sub-steps chosen by step doubling (and the stiffness estimate).
    SubStepped {
        /// Absolute tolerance on the max-norm step-doubling estimate `|y_n − y_2n|/15`.
        tolerance: f64,
        /// Largest number of sub-steps per output step (in the fine pass of the step-doubling
        /// pair) before the run fails with `ErrorTooLarge`.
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
    /// `true` if the results should not be trusted: the stiffness estimate exceeded the
    /// stability limit, the measured local error exceeded `tolerance`, or (plain mode with
    /// `probe_interval = 0`) the error was never measured, so nothing vouches for it.
    pub fn unreliable(&self, tolerance: f64) -> bool {
        self.max_stability_ratio > 1.0
            || self.max_error_estimate > tolerance
            || self.max_error_estimate.is_nan()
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

/// The first of two plain steps whose result is compared with one double step (the probe).
struct ProbedPair<I, const N: usize> {
    /// State at the start of the pair.
    start: [f64; N],
    /// Inputs at the start of the pair.
    inputs_start: I,
    /// Inputs at the end of the first step: the middle of the double step.
    inputs_middle: I,
    /// Time at the start of the pair.
    t: f64,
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
    // The table serves the plain mode's fixed grid; sub-steps evaluate inputs on demand.
    let inputs = if matches!(cfg.mode, Rk4Mode::Plain { .. }) {
        InputSource::new(sys, t0, h)
    } else {
        InputSource {
            table: Vec::new(),
            offset: 0,
        }
    };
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
            let mut until_probe: u32 = 0;
            // A probed pair in progress.
            let mut pending: Option<ProbedPair<S::Inputs, N>> = None;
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
                // Probe at n ≡ 0 (mod probe_interval), counted down instead of a 64-bit
                // division per step.
                let probe = probe_interval > 0 && until_probe == 0;
                until_probe = if until_probe == 0 {
                    probe_interval.saturating_sub(1)
                } else {
                    until_probe - 1
                };
                // The pair's start is kept only when a probe starts here.
                let start = if probe && pending.is_none() {
                    Some(x)
                } else {
                    None
                };
                rk4_step(sys, t, t1 - t, &u0, &u1, &u2, &mut x);
                if let Some(ProbedPair {
                    start: xs,
                    inputs_start: ua,
                    inputs_middle: ub,
                    t: ts,
                }) = pending.take()
                {
                    // Second step of a probed pair: one step of twice the size from the pair's
                    // start, with the tabulated inputs at its start, middle and end.
                    let mut doubled = xs;
                    rk4_step(sys, ts, t1 - ts, &ua, &ub, &u2, &mut doubled);
                    evals += 4;
                    // |y_{h,h} − y_{2h}|/15 is the error of the pair; per step taken, half.
                    let e = 0.5 * doubling_estimate(&doubled, &x);
                    max_err = if max_err.is_nan() { e } else { max_err.max(e) };
                } else if let Some(start) = start {
                    pending = Some(ProbedPair {
                        start,
                        inputs_start: u0,
                        inputs_middle: u2,
                        t,
                    });
                    if let Some(rate) = sys.stiffness_rate(&start) {
                        let r = rate * h / RK4_REAL_STABILITY_LIMIT;
                        max_ratio = if max_ratio.is_nan() {
                            r
                        } else {
                            max_ratio.max(r)
                        };
                    }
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
                    // The fine pass uses 2n sub-steps, so n is capped at max_substeps/2.
                    let cap = (max_substeps / 2).max(1);
                    let need = if need.is_finite() {
                        need.clamp(1.0, cap as f64) as u32
                    } else {
                        cap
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
                        let mut fault = StateFault::NonFinite { index };
                        if sys.explains_faults() {
                            fault = sys.explain_fault(t, &x, t1 - t, fault);
                        }
                        report.status = RunStatus::Diverged { t, fault };
                        break 'steps;
                    }
                    if 4 * n_sub > max_substeps {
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

/// Replays classical RK4 over `[t, t + dt]` from `last` in 1, 2, 4, …, 64 equal sub-steps and
/// returns the first value `probe` gives at a stage state (in that order: each sub-step count,
/// each step, the four stage states), or `None`. The stage states are those the integrators of
/// this module evaluate for each sub-step count they may have used, so a fault a model can only
/// see inside a step (a closed film at a stage state that left a NaN) is found where it
/// happened. A replay stops at a non-finite state. For [`DynamicalSystem::explain_fault`]: called
/// once, when a run has failed; it allocates nothing.
pub fn find_at_stage_states<S, const N: usize, T>(
    sys: &S,
    t: f64,
    last: &[f64; N],
    dt: f64,
    mut probe: impl FnMut(&[f64; N]) -> Option<T>,
) -> Option<T>
where
    S: DynamicalSystem<N> + ?Sized,
{
    let axpy = |z: &[f64; N], a: f64, k: &[f64; N]| {
        let mut o = *z;
        for i in 0..N {
            o[i] += a * k[i];
        }
        o
    };
    for m in [1u32, 2, 4, 8, 16, 32, 64] {
        let h = dt / m as f64;
        let mut z = *last;
        for j in 0..m {
            let tj = t + h * j as f64;
            let (mut k1, mut k2, mut k3, mut k4) = ([0.0; N], [0.0; N], [0.0; N], [0.0; N]);
            if let Some(v) = probe(&z) {
                return Some(v);
            }
            sys.rhs(tj, &z, &mut k1);
            let z2 = axpy(&z, 0.5 * h, &k1);
            if let Some(v) = probe(&z2) {
                return Some(v);
            }
            sys.rhs(tj + 0.5 * h, &z2, &mut k2);
            let z3 = axpy(&z, 0.5 * h, &k2);
            if let Some(v) = probe(&z3) {
                return Some(v);
            }
            sys.rhs(tj + 0.5 * h, &z3, &mut k3);
            let z4 = axpy(&z, h, &k3);
            if let Some(v) = probe(&z4) {
                return Some(v);
            }
            sys.rhs(tj + h, &z4, &mut k4);
            for i in 0..N {
                z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            if !z.iter().all(|v| v.is_finite()) {
                break;
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::observers::Stroboscopic;
    use std::f64::consts::TAU;

    /// x'' + 2ζx' + x = F cos(Ωt): smooth, periodically forced, with a closed-form solution.
    struct Forced {
        zeta: f64,
        force: f64,
        omega: f64,
    }

    impl Forced {
        /// Steady-state phasor: x = A cos(Ωt − ψ).
        fn steady(&self, t: f64) -> [f64; 2] {
            let (w, z) = (self.omega, self.zeta);
            let re = 1.0 - w * w;
            let im = 2.0 * z * w;
            let a = self.force / (re * re + im * im).sqrt();
            let psi = im.atan2(re);
            [a * (w * t - psi).cos(), -a * w * (w * t - psi).sin()]
        }
    }

    impl DynamicalSystem<2> for Forced {
        type Inputs = f64;
        fn inputs(&self, t: f64) -> f64 {
            (self.omega * t).cos()
        }
        fn rhs_with(&self, _t: f64, u: &f64, x: &[f64; 2], dx: &mut [f64; 2]) {
            dx[0] = x[1];
            dx[1] = -2.0 * self.zeta * x[1] - x[0] + self.force * u;
        }
        fn input_period(&self) -> Option<f64> {
            Some(TAU / self.omega)
        }
    }

    /// Starting on the steady state, the exact solution is the steady state itself.
    fn error_at_end(h_per_period: u32, mode: Rk4Mode) -> f64 {
        let sys = Forced {
            zeta: 0.05,
            force: 1.0,
            omega: 1.3,
        };
        let period = TAU / sys.omega;
        let cfg = Rk4Config {
            step: period / h_per_period as f64,
            mode,
        };
        let n = 10 * h_per_period as u64;
        let r = integrate_grid(&sys, 0.0, sys.steady(0.0), n, &cfg, &mut ());
        let exact = sys.steady(r.t);
        (r.x[0] - exact[0]).abs().max((r.x[1] - exact[1]).abs())
    }

    /// Oracle: classical RK4 is fourth order, so halving the step divides the global error by
    /// 2⁴ = 16 on a smooth problem. Tolerance: the observed ratio within [14, 18] (the
    /// asymptotic regime is reached from 32 steps per period on).
    #[test]
    fn rk4_error_falls_sixteen_fold_per_halving() {
        const RATIO_BAND: (f64, f64) = (14.0, 18.0);
        let plain = Rk4Mode::Plain { probe_interval: 0 };
        let errs: Vec<f64> = [32, 64, 128, 256]
            .iter()
            .map(|&m| error_at_end(m, plain))
            .collect();
        for w in errs.windows(2) {
            let ratio = w[0] / w[1];
            assert!(
                ratio > RATIO_BAND.0 && ratio < RATIO_BAND.1,
                "ratio {ratio}, errors {errs:?}"
            );
        }
    }

    /// Oracle: the tabulated inputs are the same function values at the same times, so a run
    /// with the table must agree with a run computing inputs on demand to rounding (1e-13;
    /// the table's times are k·P/(2M) instead of t0 + n·h + h/2, a few ulps apart).
    #[test]
    fn tabulated_inputs_match_direct_evaluation() {
        const ROUNDING: f64 = 1e-13;
        struct NoTable(Forced);
        impl DynamicalSystem<2> for NoTable {
            type Inputs = f64;
            fn inputs(&self, t: f64) -> f64 {
                self.0.inputs(t)
            }
            fn rhs_with(&self, t: f64, u: &f64, x: &[f64; 2], dx: &mut [f64; 2]) {
                self.0.rhs_with(t, u, x, dx)
            }
        }
        let f = Forced {
            zeta: 0.05,
            force: 1.0,
            omega: 1.3,
        };
        let cfg = Rk4Config {
            step: TAU / 1.3 / 100.0,
            mode: Rk4Mode::Plain { probe_interval: 0 },
        };
        let a = integrate_grid(&f, 0.0, [0.3, 0.0], 5000, &cfg, &mut ());
        assert!(a.tabulated_inputs);
        let b = integrate_grid(&NoTable(f), 0.0, [0.3, 0.0], 5000, &cfg, &mut ());
        assert!(!b.tabulated_inputs);
        assert!((a.x[0] - b.x[0]).abs() < ROUNDING && (a.x[1] - b.x[1]).abs() < ROUNDING);
    }

    /// Oracle: reference-values §5, a stroboscopic section of a linear forced oscillator is a
    /// single fixed point equal to the steady-state phasor. After 120 forcing periods of
    /// transient (decay e^{−ζω_n·120T} ≈ 2e-13 with ζ = 0.05, ω_n = 1, T = 2π/1.3), every
    /// section point matches the phasor to 1e-7 (the sub-stepped RK4 error bound).
    #[test]
    fn stroboscopic_section_of_linear_oscillator_is_the_phasor() {
        const FIXED_POINT_TOL: f64 = 1e-7;
        let sys = Forced {
            zeta: 0.05,
            force: 0.7,
            omega: 1.3,
        };
        let period = TAU / sys.omega;
        let spp = 200u64;
        let cfg = Rk4Config {
            step: period / spp as f64,
            mode: Rk4Mode::default(),
        };
        let mut strobe = Stroboscopic::<2>::with_capacity(spp, 120 * spp, 20);
        let r = integrate_grid(&sys, 0.0, [1.0, 0.0], 140 * spp, &cfg, &mut strobe);
        assert!(r.status.is_ok());
        assert_eq!(strobe.points.len(), 21);
        let p = sys.steady(0.0);
        for q in &strobe.points {
            assert!(
                (q[0] - p[0]).abs() < FIXED_POINT_TOL && (q[1] - p[1]).abs() < FIXED_POINT_TOL,
                "{q:?} vs {p:?}"
            );
        }
    }

    /// A stiff linear decay x' = −λx with λh = 10 (beyond RK4's 2.785 limit):
    /// plain RK4 blows up, the sub-stepped mode meets its tolerance and the exact answer.
    struct Stiff {
        lambda: f64,
    }
    impl DynamicalSystem<1> for Stiff {
        type Inputs = ();
        fn inputs(&self, _t: f64) {}
        fn rhs_with(&self, _t: f64, _u: &(), x: &[f64; 1], dx: &mut [f64; 1]) {
            dx[0] = -self.lambda * x[0] + 1.0;
        }
        fn stiffness_rate(&self, _x: &[f64; 1]) -> Option<f64> {
            Some(self.lambda)
        }
    }

    /// Oracle: the exact solution 1/λ + (x0 − 1/λ)e^{−λt}; sub-steps keep λh_sub ≤ 2 and the
    /// step-doubling estimate below 1e-8, so the state matches to 1e-7 (accumulated over
    /// 100 steps, dominated by the transient's first steps).
    #[test]
    fn substeps_tame_a_stiff_decay_and_plain_mode_flags_it() {
        const SUBSTEP_TOL: f64 = 1e-8;
        const SOLUTION_TOL: f64 = 1e-7;
        let sys = Stiff { lambda: 1000.0 };
        let h = 0.01;
        let cfg = Rk4Config {
            step: h,
            mode: Rk4Mode::SubStepped {
                tolerance: SUBSTEP_TOL,
                max_substeps: 1 << 14,
            },
        };
        let r = integrate_grid(&sys, 0.0, [1.0], 100, &cfg, &mut ());
        assert!(r.status.is_ok(), "{:?}", r.status);
        let exact = 1.0 / sys.lambda + (1.0 - 1.0 / sys.lambda) * (-sys.lambda * r.t).exp();
        assert!(
            (r.x[0] - exact).abs() < SOLUTION_TOL,
            "{} vs {exact}",
            r.x[0]
        );
        assert!(
            r.max_substeps >= 5,
            "λh = 10 needs ≥ 5 sub-steps, got {}",
            r.max_substeps
        );
        assert!(r.max_stability_ratio <= 1.0);

        let plain = Rk4Config {
            step: h,
            mode: Rk4Mode::Plain { probe_interval: 1 },
        };
        let p = integrate_grid(&sys, 0.0, [1.0], 10, &plain, &mut ());
        assert!(p.max_stability_ratio > 1.0);
        assert!(p.unreliable(SUBSTEP_TOL));
    }

    /// With a sub-step cap too small for the tolerance, the run ends with `ErrorTooLarge`.
    #[test]
    fn substep_cap_reports_error_too_large() {
        let sys = Stiff { lambda: 1000.0 };
        let cfg = Rk4Config {
            step: 0.01,
            mode: Rk4Mode::SubStepped {
                tolerance: 1e-12,
                max_substeps: 2,
            },
        };
        let r = integrate_grid(&sys, 0.0, [1.0], 10, &cfg, &mut ());
        assert!(
            matches!(r.status, RunStatus::ErrorTooLarge { .. }),
            "{:?}",
            r.status
        );
    }

    /// x′ = −x: one RK4 step multiplies by R(h) = 1 − h + h²/2 − h³/6 + h⁴/24, so the probe's
    /// estimate at the first pair (x₀ = 1, where |x| and hence the error is largest) is exactly
    /// |R(h)² − R(2h)|/30, and the true local error of a step taken is |R(h) − e^{−h}|.
    /// Oracles: the closed form (to the rounding of a difference of O(1) states) and
    /// Richardson's asymptotics: the estimate/true ratio is 1 − O(h), 0.989 at h = 0.1, within
    /// 2 %. The probe changes nothing: the solution equals a run without probes bit for bit.
    #[test]
    fn plain_probe_measures_the_local_error_of_the_steps_taken() {
        struct Decay;
        impl DynamicalSystem<1> for Decay {
            type Inputs = ();
            fn inputs(&self, _t: f64) {}
            fn rhs_with(&self, _t: f64, _u: &(), x: &[f64; 1], dx: &mut [f64; 1]) {
                dx[0] = -x[0];
            }
        }
        let h = 0.1;
        let r = |h: f64| 1.0 - h + h * h / 2.0 - h * h * h / 6.0 + h.powi(4) / 24.0;
        let run = |probe_interval| {
            let cfg = Rk4Config {
                step: h,
                mode: Rk4Mode::Plain { probe_interval },
            };
            integrate_grid(&Decay, 0.0, [1.0], 20, &cfg, &mut ())
        };
        let probed = run(10);
        let want = (r(h) * r(h) - r(2.0 * h)).abs() / 30.0;
        // The difference of two O(1) states carries a few ulps of rounding: 4ε/30 absolute.
        assert!(
            (probed.max_error_estimate - want).abs() < 4.0 * f64::EPSILON / 30.0,
            "{} vs {want}",
            probed.max_error_estimate
        );
        let truth = (r(h) - (-h).exp()).abs();
        let ratio = probed.max_error_estimate / truth;
        assert!(
            (ratio - 1.0).abs() < 0.02,
            "estimate/true local error = {ratio}"
        );
        let unprobed = run(0);
        assert_eq!(probed.x[0].to_bits(), unprobed.x[0].to_bits());
        assert!(unprobed.max_error_estimate.is_nan());
        // Two probes (steps 0–1 and 10–11), one extra step each.
        assert_eq!(probed.rhs_evaluations, 4 * 20 + 2 * 4);
    }
}
