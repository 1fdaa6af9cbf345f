//! The largest exponent by two-trajectory renormalisation (Benettin, Galgani & Strelcyn,
//! Phys. Rev. A 14 (1976) 2338; Benettin et al., Meccanica 15 (1980) 9).

use super::{
    require_finite_state, BenettinSettings, EarlyStop, IntegratorDiagnostics, LyapunovError,
    LyapunovEstimate, NONSMOOTH_TWO_TRAJECTORY, NONSMOOTH_TWO_TRAJECTORY_MAP, PER_ITERATION,
    PER_REVOLUTION,
};
use crate::integrate::observers::{DivergenceGuard, ModelGuard};
use crate::integrate::rk4::{integrate_grid, Rk4Config, Rk4Mode};
use crate::integrate::RunStatus;
use crate::system::{DiscreteMap, DynamicalSystem, StateFault};

/// The reference trajectory `a` and the perturbed one `b` stacked into one state `[a, b]` of
/// dimension `M = 2N`, so that one RK4 run advances both with the same steps, sub-steps and
/// inputs.
struct Pair<'a, S, const N: usize> {
    sys: &'a S,
}

/// The two halves of a stacked state (`M = 2N` is checked at compile time by the caller).
#[inline(always)]
fn halves<const N: usize, const M: usize>(x: &[f64; M]) -> (&[f64; N], &[f64; N]) {
    let (a, b) = x.split_at(N);
    (a.try_into().expect("M = 2N"), b.try_into().expect("M = 2N"))
}

#[inline(always)]
fn halves_mut<const N: usize, const M: usize>(x: &mut [f64; M]) -> (&mut [f64; N], &mut [f64; N]) {
    let (a, b) = x.split_at_mut(N);
    (a.try_into().expect("M = 2N"), b.try_into().expect("M = 2N"))
}

impl<S: DynamicalSystem<N>, const N: usize, const M: usize> DynamicalSystem<M> for Pair<'_, S, N> {
    type Inputs = S::Inputs;

    #[inline(always)]
    fn inputs(&self, t: f64) -> S::Inputs {
        self.sys.inputs(t)
    }

    #[inline(always)]
    fn rhs_with(&self, t: f64, u: &S::Inputs, x: &[f64; M], dx: &mut [f64; M]) {
        let (xa, xb) = halves::<N, M>(x);
        let (da, db) = halves_mut::<N, M>(dx);
        self.sys.rhs_with(t, u, xa, da);
        self.sys.rhs_with(t, u, xb, db);
    }

    // `input_period` is deliberately left at `None`: with a period, `integrate_grid` would
    // tabulate the inputs (an allocation and one period of input evaluations) at every
    // renormalisation interval. On demand, the inputs cost the same and allocate nothing.

    fn stiffness_rate(&self, x: &[f64; M]) -> Option<f64> {
        let (a, b) = halves::<N, M>(x);
        match (self.sys.stiffness_rate(a), self.sys.stiffness_rate(b)) {
            (Some(p), Some(q)) => Some(p.max(q)),
            (p, q) => p.or(q),
        }
    }

    fn check_state(&self, x: &[f64; M]) -> Result<(), StateFault> {
        let (a, b) = halves::<N, M>(x);
        self.sys.check_state(a)?;
        self.sys.check_state(b).map_err(|f| match f {
            StateFault::NonFinite { index } => StateFault::NonFinite { index: index + N },
            StateFault::BeyondBound {
                index,
                value,
                bound,
            } => StateFault::BeyondBound {
                index: index + N,
                value,
                bound,
            },
            other => other,
        })
    }
}

/// Maps an integrator status that is not ok to an error, naming the trajectory of a
/// non-finite component (indices `≥ N` belong to the perturbed one).
fn status_error<const N: usize>(status: RunStatus, t: f64) -> LyapunovError {
    match status {
        RunStatus::Diverged {
            t,
            fault: StateFault::NonFinite { index },
        } => LyapunovError::NonFiniteState {
            trajectory: if index < N { "reference" } else { "perturbed" },
            index: index % N,
            t,
        },
        status => LyapunovError::Diverged { t, status },
    }
}

/// Euclidean distance of the two halves over the evolving states (`mask[i]`).
#[inline]
fn distance<const N: usize>(a: &[f64; N], b: &[f64; N], mask: &[bool; N]) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        if mask[i] {
            let d = b[i] - a[i];
            s += d * d;
        }
    }
    s.sqrt()
}

/// The evolving states of `sys` and their number; an error when none evolves.
fn evolving<const N: usize>(mask: [bool; N]) -> Result<([bool; N], usize), LyapunovError> {
    let n = mask.iter().filter(|&&m| m).count();
    if n == 0 {
        return Err(LyapunovError::NoEvolvingState);
    }
    Ok((mask, n))
}

fn mode_words(mode: &Rk4Mode) -> String {
    match mode {
        Rk4Mode::Plain { probe_interval: 0 } => {
            "plain RK4 (one step per output step, local error not measured)".to_string()
        }
        Rk4Mode::Plain { probe_interval } => format!(
            "plain RK4 (one step per output step, step-doubling error probe every \
             {probe_interval} steps of each interval)"
        ),
        Rk4Mode::SubStepped {
            tolerance,
            max_substeps,
        } => format!(
            "sub-stepped RK4 (step-doubling tolerance {tolerance:e}, at most {max_substeps} sub-steps)"
        ),
    }
}

/// Accumulates `ln(d/d₀)`, the convergence record and the block sums of the convergence
/// spread over the measured intervals.
struct Accumulator {
    sum_log: f64,
    /// Intervals measured so far.
    measured: u64,
    /// Intervals asked for (the last one is always recorded).
    requested: u64,
    record_every: u64,
    /// Time (or iterations) per interval.
    interval_time: f64,
    convergence: Vec<(f64, f64)>,
    block_intervals: u64,
    block_sum: f64,
    /// Exponent of each complete block (capacity reserved up front: no allocation later).
    block_means: Vec<f64>,
}

impl Accumulator {
    fn new(settings: &BenettinSettings, interval_time: f64) -> Self {
        let cap = (settings.measured_intervals / settings.record_every + 1).min(1 << 20) as usize;
        let blocks = (settings.measured_intervals / settings.block_intervals + 1).min(1 << 20);
        Accumulator {
            sum_log: 0.0,
            measured: 0,
            requested: settings.measured_intervals,
            record_every: settings.record_every,
            interval_time,
            convergence: Vec::with_capacity(cap),
            block_intervals: settings.block_intervals,
            block_sum: 0.0,
            block_means: Vec::with_capacity(blocks as usize),
        }
    }

    /// Adds the next measured interval with growth factor `d/d₀`.
    #[inline]
    fn add(&mut self, growth: f64) {
        let l = growth.ln();
        self.sum_log += l;
        self.block_sum += l;
        self.measured += 1;
        let m = self.measured;
        if m.is_multiple_of(self.block_intervals) {
            self.block_means
                .push(self.block_sum / (self.block_intervals as f64 * self.interval_time));
            self.block_sum = 0.0;
        }
        if m.is_multiple_of(self.record_every) || m == self.requested {
            let time = m as f64 * self.interval_time;
            self.convergence.push((time, self.sum_log / time));
        }
    }

    fn estimate(&self) -> f64 {
        self.sum_log / (self.measured as f64 * self.interval_time)
    }

    /// After the loop: make sure the final estimate is the last record (an early stop ends
    /// between regular records).
    fn close(&mut self) {
        let time = self.measured as f64 * self.interval_time;
        if self.convergence.last().map(|&(t, _)| t) != Some(time) && self.measured > 0 {
            self.convergence.push((time, self.sum_log / time));
        }
    }

    /// Standard deviation of the block exponents over √(blocks); NaN below two blocks.
    fn standard_error(&self) -> f64 {
        let b = self.block_means.len();
        if b < 2 {
            return f64::NAN;
        }
        let mean = self.block_means.iter().sum::<f64>() / b as f64;
        let var = self
            .block_means
            .iter()
            .map(|v| (v - mean) * (v - mean))
            .sum::<f64>()
            / (b - 1) as f64;
        (var / b as f64).sqrt()
    }

    /// Whether the early-stop rule decides the sign now (checked at block boundaries).
    fn decided(&self, rule: Option<EarlyStop>) -> bool {
        match rule {
            Some(es)
                if self.measured >= es.min_intervals
                    && self.measured.is_multiple_of(self.block_intervals) =>
            {
                let se = self.standard_error();
                se.is_finite() && self.estimate().abs() >= es.significance * se
            }
            _ => false,
        }
    }
}

/// Largest Lyapunov exponent of a flow by two-trajectory renormalisation.
///
/// The reference starts at `x0` (time `t0`), the perturbed trajectory at `x0 + d₀·e/√n`, with
/// `e` the indicator of the `n` evolving states ([`DynamicalSystem::evolving_states`]); the
/// separation is measured and renormalised over those states only (held states stay equal in
/// both trajectories). Both are advanced together by
/// [`integrate_grid`] with `integrator` (plain or sub-stepped RK4; the sub-step count and
/// the step-doubling decisions are shared because the two trajectories are one stacked state
/// of dimension `M = 2N`), one call per renormalisation interval of
/// `settings.renormalisation_interval` output steps, so the renormalisation falls on the
/// output grid. A divergence guard (non-finite components) and the model's
/// [`DynamicalSystem::check_state`] stop a bad run with an error. In plain mode the probe
/// counter of the error estimate restarts at every interval. Nothing is allocated per step
/// (only the convergence record grows, once per recorded interval).
///
/// `M` must be `2N` (checked at compile time): stable Rust cannot write `2N` in a type, so
/// the caller spells it, e.g. `benettin_flow::<_, 3, 6>(&lorenz, …)`.
///
/// ```
/// use gearwhirl::analysis::lyapunov::{benettin_flow, BenettinSettings};
/// use gearwhirl::integrate::rk4::{Rk4Config, Rk4Mode};
/// use gearwhirl::reference::ForcedLinearOscillator;
/// // x'' + 2ζω x' + ω² x = 0 (underdamped): both exponents are −ζω.
/// let osc = ForcedLinearOscillator {
///     damping_ratio: 0.1,
///     natural_frequency: 2.0,
///     force_amplitude: 0.0,
///     forcing_frequency: 1.0,
/// };
/// let rk4 = Rk4Config { step: 0.01, mode: Rk4Mode::Plain { probe_interval: 0 } };
/// let settings = BenettinSettings {
///     renormalisation_interval: 100,
///     transient_intervals: 10,
///     measured_intervals: 1000,
///     ..BenettinSettings::default()
/// };
/// let e = benettin_flow::<_, 2, 4>(&osc, 0.0, [1.0, 0.0], &rk4, &settings).unwrap();
/// assert!((e.mle - (-0.2)).abs() < 2e-3, "{e}");
/// assert_eq!(e.unit, "1/t (per unit time)");
/// ```
pub fn benettin_flow<S, const N: usize, const M: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    integrator: &Rk4Config,
    settings: &BenettinSettings,
) -> Result<LyapunovEstimate, LyapunovError>
where
    S: DynamicalSystem<N>,
{
    const { assert!(M == 2 * N, "benettin_flow: M must be 2N (the stacked pair)") };
    settings.validate()?;
    super::validate_integrator(integrator)?;
    super::require_finite("t0", t0)?;
    require_finite_state("initial", t0, &x0)?;

    let pair = Pair::<S, N> { sys };
    // Only the evolving states are offset and measured: a separation along a held state
    // never shrinks and would pin the exponent of a contracting response at zero.
    let (mask, active) = evolving(sys.evolving_states())?;
    let d0 = settings.initial_separation;
    let offset = d0 / (active as f64).sqrt();
    let mut z = [0.0; M];
    for i in 0..N {
        z[i] = x0[i];
        z[N + i] = if mask[i] { x0[i] + offset } else { x0[i] };
    }
    let h = integrator.step;
    let k = settings.renormalisation_interval as u64;
    let total = settings.transient_intervals + settings.measured_intervals;
    let mut acc = Accumulator::new(settings, k as f64 * h);
    let mut diag = IntegratorDiagnostics {
        step: h,
        mode: integrator.mode,
        max_error_estimate: f64::NAN,
        max_substeps: 1,
        max_stability_ratio: f64::NAN,
    };
    // `f64::max` ignores NaN, which is what "not measured" should do here.
    for n in 0..total {
        // An exact clock: the interval starts at t0 + n·k·h, never an accumulated sum.
        let t_start = t0 + (n * k) as f64 * h;
        let mut guard = (
            DivergenceGuard {
                bound: f64::INFINITY,
            },
            ModelGuard { system: &pair },
        );
        let r = integrate_grid(&pair, t_start, z, k, integrator, &mut guard);
        diag.max_error_estimate = diag.max_error_estimate.max(r.max_error_estimate);
        diag.max_stability_ratio = diag.max_stability_ratio.max(r.max_stability_ratio);
        diag.max_substeps = diag.max_substeps.max(r.max_substeps);
        if !matches!(r.status, RunStatus::Completed) {
            return Err(status_error::<N>(r.status, r.t));
        }
        z = r.x;
        let t_end = t0 + ((n + 1) * k) as f64 * h;
        let (a, b) = halves_mut::<N, M>(&mut z);
        let d = distance(a, b, &mask);
        if !(d.is_finite() && d > 0.0) {
            return Err(LyapunovError::SeparationLost {
                t: t_end,
                separation: d,
            });
        }
        if n >= settings.transient_intervals {
            acc.add(d / d0);
            if acc.decided(settings.early_stop) {
                break;
            }
        }
        let scale = d0 / d;
        for i in 0..N {
            if mask[i] {
                b[i] = a[i] + (b[i] - a[i]) * scale;
            }
        }
    }
    acc.close();
    let mle = acc.estimate();
    let time_base = settings.time_base;
    let per_revolution = time_base.per_revolution(mle);
    Ok(LyapunovEstimate {
        mle,
        unit: time_base.unit().to_string(),
        per_revolution,
        per_revolution_unit: per_revolution.map(|_| PER_REVOLUTION.to_string()),
        standard_error: acc.standard_error(),
        blocks: acc.block_means.len() as u64,
        measured_intervals: acc.measured,
        convergence: acc.convergence,
        method: format!(
            "Benettin two-trajectory renormalisation of a flow: {}, Δt = {h}, d₀ = {d0:e}, \
             renormalised every {k} steps ({} time units), {} transient + {} measured intervals",
            mode_words(&integrator.mode),
            k as f64 * h,
            settings.transient_intervals,
            acc.measured
        ),
        settings: *settings,
        integrator: Some(diag),
        nonsmooth_handling: NONSMOOTH_TWO_TRAJECTORY.to_string(),
    })
}

/// Largest Lyapunov exponent of a map by two-trajectory renormalisation (per iteration).
///
/// As [`benettin_flow`], with `renormalisation_interval` iterations between
/// renormalisations; `settings.time_base` is ignored (maps are per iteration).
pub fn benettin_map<Mp, const N: usize>(
    map: &Mp,
    x0: [f64; N],
    settings: &BenettinSettings,
) -> Result<LyapunovEstimate, LyapunovError>
where
    Mp: DiscreteMap<N>,
{
    settings.validate()?;
    require_finite_state("initial", 0.0, &x0)?;
    let mask = [true; N];
    let d0 = settings.initial_separation;
    let offset = d0 / (N as f64).sqrt();
    let mut a = x0;
    let mut b = x0.map(|v| v + offset);
    let mut na = [0.0; N];
    let mut nb = [0.0; N];
    let k = settings.renormalisation_interval as u64;
    let total = settings.transient_intervals + settings.measured_intervals;
    let mut acc = Accumulator::new(settings, k as f64);
    for n in 0..total {
        for _ in 0..k {
            map.iterate(&a, &mut na);
            map.iterate(&b, &mut nb);
            a = na;
            b = nb;
        }
        let t_end = ((n + 1) * k) as f64;
        require_finite_state("reference", t_end, &a)?;
        require_finite_state("perturbed", t_end, &b)?;
        let d = distance(&a, &b, &mask);
        if !(d.is_finite() && d > 0.0) {
            return Err(LyapunovError::SeparationLost {
                t: t_end,
                separation: d,
            });
        }
        if n >= settings.transient_intervals {
            acc.add(d / d0);
            if acc.decided(settings.early_stop) {
                break;
            }
        }
        let scale = d0 / d;
        for i in 0..N {
            b[i] = a[i] + (b[i] - a[i]) * scale;
        }
    }
    acc.close();
    Ok(LyapunovEstimate {
        mle: acc.estimate(),
        unit: PER_ITERATION.to_string(),
        per_revolution: None,
        per_revolution_unit: None,
        standard_error: acc.standard_error(),
        blocks: acc.block_means.len() as u64,
        measured_intervals: acc.measured,
        convergence: acc.convergence,
        method: format!(
            "Benettin two-trajectory renormalisation of a map: d₀ = {d0:e}, renormalised every \
             {k} iterations, {} transient + {} measured intervals",
            settings.transient_intervals, acc.measured
        ),
        settings: *settings,
        integrator: None,
        nonsmooth_handling: NONSMOOTH_TWO_TRAJECTORY_MAP.to_string(),
    })
}

#[cfg(test)]
mod spread_tests {
    use super::*;
    use crate::reference::Logistic;

    /// The period-2 orbit of the logistic map at r = 3.2: x± = (r + 1 ± √((r+1)(r−3)))/(2r).
    fn period_two_logs(r: f64) -> (f64, f64) {
        let d = ((r + 1.0) * (r - 3.0)).sqrt();
        let (xp, xm) = ((r + 1.0 + d) / (2.0 * r), (r + 1.0 - d) / (2.0 * r));
        (
            (r * (1.0 - 2.0 * xp)).abs().ln(),
            (r * (1.0 - 2.0 * xm)).abs().ln(),
        )
    }

    /// Oracle: on the logistic map's period-2 orbit (r = 3.2) the growth per iteration
    /// alternates exactly between |f′(x₊)| and |f′(x₋)|, so with blocks of 3 iterations the
    /// block exponents alternate between (2a + b)/3 and (a + 2b)/3 (a, b = ln|f′(x±)|); over
    /// 20 blocks the standard error is their sample standard deviation over √20, and the
    /// exponent is (a + b)/2. Tolerance: the two trajectories are d₀ = 1e-8 apart, so each
    /// growth factor is a secant slope, off the derivative by at most d₀·|f″|/|f′| = 2r·d₀/|f′|
    /// in relative terms (the transient of 5 000 iterations at the multiplier
    /// |f′(x₊)f′(x₋)| = 0.16 has converged to rounding); twice that bound on each logarithm.
    #[test]
    fn standard_error_of_alternating_block_exponents() {
        let r = 3.2;
        let (a, b) = period_two_logs(r);
        let d0 = BenettinSettings::default().initial_separation;
        let tolerance = 2.0 * 2.0 * r * d0 / a.min(b).exp();
        let settings = BenettinSettings {
            renormalisation_interval: 1,
            transient_intervals: 5_000,
            measured_intervals: 60,
            block_intervals: 3,
            ..BenettinSettings::default()
        };
        let e = benettin_map(&Logistic { r }, [0.3], &settings).unwrap();
        assert_eq!(e.blocks, 20);
        assert_eq!(e.measured_intervals, 60);
        let (hi, lo) = ((2.0 * a + b) / 3.0, (a + 2.0 * b) / 3.0);
        let mean = (hi + lo) / 2.0;
        let sd = ((10.0 * ((hi - mean).powi(2) + (lo - mean).powi(2))) / 19.0).sqrt();
        let want = sd / 20f64.sqrt();
        assert!(
            (e.standard_error - want).abs() < tolerance,
            "{} vs {want} (tolerance {tolerance:e})",
            e.standard_error
        );
        assert!(
            (e.mle - (a + b) / 2.0).abs() < tolerance,
            "{} vs {}",
            e.mle,
            (a + b) / 2.0
        );
    }

    /// Oracle: a strictly contracting response (the same period-2 orbit, λ = (a + b)/2 < 0)
    /// decides its sign at the first check: with `min_intervals` = 12 and blocks of 3, the
    /// estimator stops after 12 of the 6 000 requested intervals, and the last convergence
    /// record is the estimate. Without the rule it runs all 6 000.
    #[test]
    fn early_stop_ends_a_decided_run() {
        let mut settings = BenettinSettings {
            renormalisation_interval: 1,
            transient_intervals: 5_000,
            measured_intervals: 6_000,
            block_intervals: 3,
            record_every: 5,
            early_stop: Some(EarlyStop {
                min_intervals: 12,
                significance: 3.0,
            }),
            ..BenettinSettings::default()
        };
        let e = benettin_map(&Logistic { r: 3.2 }, [0.3], &settings).unwrap();
        assert_eq!(e.measured_intervals, 12);
        assert_eq!(e.convergence.last().unwrap(), &(12.0, e.mle));
        assert!(e.mle < 0.0);
        settings.early_stop = None;
        let full = benettin_map(&Logistic { r: 3.2 }, [0.3], &settings).unwrap();
        assert_eq!(full.measured_intervals, 6_000);
    }
}
