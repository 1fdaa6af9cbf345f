//! The largest exponent by two-trajectory renormalisation (Benettin, Galgani & Strelcyn,
//! Phys. Rev. A 14 (1976) 2338; Benettin et al., Meccanica 15 (1980) 9).

use super::{
    require_finite_state, BenettinSettings, IntegratorDiagnostics, LyapunovError, LyapunovEstimate,
    NONSMOOTH_TWO_TRAJECTORY, NONSMOOTH_TWO_TRAJECTORY_MAP, PER_ITERATION, PER_REVOLUTION,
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

/// Euclidean distance of the two halves.
#[inline]
fn distance<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        let d = b[i] - a[i];
        s += d * d;
    }
    s.sqrt()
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

/// Accumulates `ln(d/d₀)` and the convergence record over the measured intervals.
struct Accumulator {
    sum_log: f64,
    measured: u64,
    record_every: u64,
    /// Time (or iterations) per interval.
    interval_time: f64,
    convergence: Vec<(f64, f64)>,
}

impl Accumulator {
    fn new(settings: &BenettinSettings, interval_time: f64) -> Self {
        let cap = (settings.measured_intervals / settings.record_every + 1).min(1 << 20) as usize;
        Accumulator {
            sum_log: 0.0,
            measured: settings.measured_intervals,
            record_every: settings.record_every,
            interval_time,
            convergence: Vec::with_capacity(cap),
        }
    }

    /// Adds the `m`-th measured interval (1-based) with growth factor `d/d₀`.
    #[inline]
    fn add(&mut self, m: u64, growth: f64) {
        self.sum_log += growth.ln();
        if m.is_multiple_of(self.record_every) || m == self.measured {
            let time = m as f64 * self.interval_time;
            self.convergence.push((time, self.sum_log / time));
        }
    }

    fn estimate(&self) -> f64 {
        self.sum_log / (self.measured as f64 * self.interval_time)
    }
}

/// Largest Lyapunov exponent of a flow by two-trajectory renormalisation.
///
/// The reference starts at `x0` (time `t0`), the perturbed trajectory at
/// `x0 + d₀·(1, …, 1)/√N`. Both are advanced together by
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
    let d0 = settings.initial_separation;
    let offset = d0 / (N as f64).sqrt();
    let mut z = [0.0; M];
    for i in 0..N {
        z[i] = x0[i];
        z[N + i] = x0[i] + offset;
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
        let d = distance(a, b);
        if !(d.is_finite() && d > 0.0) {
            return Err(LyapunovError::SeparationLost {
                t: t_end,
                separation: d,
            });
        }
        if n >= settings.transient_intervals {
            acc.add(n - settings.transient_intervals + 1, d / d0);
        }
        let scale = d0 / d;
        for i in 0..N {
            b[i] = a[i] + (b[i] - a[i]) * scale;
        }
    }
    let mle = acc.estimate();
    let time_base = settings.time_base;
    let per_revolution = time_base.per_revolution(mle);
    Ok(LyapunovEstimate {
        mle,
        unit: time_base.unit().to_string(),
        per_revolution,
        per_revolution_unit: per_revolution.map(|_| PER_REVOLUTION.to_string()),
        convergence: acc.convergence,
        method: format!(
            "Benettin two-trajectory renormalisation of a flow: {}, Δt = {h}, d₀ = {d0:e}, \
             renormalised every {k} steps ({} time units), {} transient + {} measured intervals",
            mode_words(&integrator.mode),
            k as f64 * h,
            settings.transient_intervals,
            settings.measured_intervals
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
        let d = distance(&a, &b);
        if !(d.is_finite() && d > 0.0) {
            return Err(LyapunovError::SeparationLost {
                t: t_end,
                separation: d,
            });
        }
        if n >= settings.transient_intervals {
            acc.add(n - settings.transient_intervals + 1, d / d0);
        }
        let scale = d0 / d;
        for i in 0..N {
            b[i] = a[i] + (b[i] - a[i]) * scale;
        }
    }
    Ok(LyapunovEstimate {
        mle: acc.estimate(),
        unit: PER_ITERATION.to_string(),
        per_revolution: None,
        per_revolution_unit: None,
        convergence: acc.convergence,
        method: format!(
            "Benettin two-trajectory renormalisation of a map: d₀ = {d0:e}, renormalised every \
             {k} iterations, {} transient + {} measured intervals",
            settings.transient_intervals, settings.measured_intervals
        ),
        settings: *settings,
        integrator: None,
        nonsmooth_handling: NONSMOOTH_TWO_TRAJECTORY_MAP.to_string(),
    })
}
