//! Running a validated [`ReferenceStudy`]: the trajectory with its section
//! ([`ReferenceStudy::simulate`]), the Lyapunov exponents next to the system's known answer
//! ([`ReferenceStudy::lyapunov`]), and the recorded series of one state for the time-series
//! estimators.
//!
//! - **Flows** are integrated by plain classical RK4 on the grid `t_n = n·Δt`, the local
//!   error measured by step doubling every 64 steps (reported, never acted upon). The first
//!   `transient` steps are discarded; from there every `output.series_every`-th state is
//!   recorded. Forced flows also sample the state once per forcing period (the stroboscopic
//!   section, exact on the grid because the step divides the period). Autonomous flows get a
//!   hyperplane section from a separate DOPRI5 run over the same transient and duration, with
//!   located crossings ([`crate::analysis::section::hyperplane_section`]); for a chaotic flow
//!   its points lie on the same attractor, not on the written trajectory (the two integrators
//!   part after a few Lyapunov times).
//! - **Maps** are iterated; the same counts and decimation apply.
//! - **Lyapunov exponents** use the tangent dynamics ([`mle_flow`] with one tangent vector, or
//!   [`spectrum_flow`] with `N` and QR re-orthonormalisation): the state alone is advanced
//!   over the transient by the same RK4 arithmetic ([`crate::analysis::lyapunov`]'s state-only
//!   step), then the tangent vectors start (the unit diagonal vector, or the identity) and are
//!   renormalised every `lyapunov.renormalisation_interval` steps over the duration. This is
//!   exactly the W8 workload with its defaults.

use super::preset::{Clock, PresetKind, ReferenceStudy, ReferenceSystem, SectionSpec};
use super::{Duffing, ForcedLinearOscillator, Henon, Logistic, Lorenz, Rossler};
use crate::analysis::lyapunov::{
    advance_flow, mle_flow, mle_map, spectrum_flow, spectrum_map, LyapunovError, LyapunovEstimate,
    LyapunovSpectrum, QrSettings, TimeBase,
};
use crate::analysis::section::hyperplane_section;
use crate::error::InputError;
use crate::integrate::events::Direction;
use crate::integrate::observers::{DivergenceGuard, Recorder, Stroboscopic};
use crate::integrate::rk4::{integrate_grid, Rk4Config, Rk4Mode};
use crate::integrate::{Observer, RunStatus};
use crate::system::{DiscreteMap, DynamicalSystem};
use std::f64::consts::LN_2;

/// Largest number of values (samples × recorded components) a trajectory may hold in
/// memory: 5·10⁷ doubles = 400 MB.
pub const MAX_RECORDED_VALUES: u64 = 50_000_000;

/// The plain-RK4 error probe interval of `simulate` (one step-doubling pair every 64 steps
/// costs 12.5 % more right-hand sides).
const PROBE_INTERVAL: u32 = 64;

/// The convergence record of the Lyapunov runs has about this many entries.
const CONVERGENCE_RECORDS: u64 = 1000;

/// How a section was taken.
#[derive(Debug, Clone, PartialEq)]
pub enum SectionKind {
    /// Once per forcing period on the RK4 grid.
    Stroboscopic {
        /// The forcing period.
        period: f64,
    },
    /// The crossings of a hyperplane, located by DOPRI5.
    Hyperplane {
        /// The crossing state.
        signal: String,
        /// The level.
        value: f64,
        /// The direction.
        direction: Direction,
    },
}

/// The section of a reference flow.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceSection {
    /// Stroboscopic or hyperplane.
    pub kind: SectionKind,
    /// Times of the section points.
    pub times: Vec<f64>,
    /// Full states at the section points, row-major (`N` per point).
    pub points: Vec<f64>,
    /// How the run that produced the section ended (for the hyperplane section, the DOPRI5
    /// run: `stopped` when `section.points` crossings were collected).
    pub status: RunStatus,
    /// Accepted DOPRI5 steps (hyperplane sections).
    pub accepted_steps: Option<u64>,
    /// The exact section point when the system has one: the forced linear oscillator's
    /// steady state at phase 0, `steady_state(0)`.
    pub exact_fixed_point: Option<Vec<f64>>,
}

/// What `simulate` produced.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceTrajectory {
    /// How the run ended (`diverged` beyond `integration.divergence_bound` or non-finite).
    pub status: RunStatus,
    /// Recorded components (state indices).
    pub components: Vec<usize>,
    /// Times (flows) or iteration indices (maps) of the recorded samples.
    pub times: Vec<f64>,
    /// Recorded samples, row-major (`components.len()` per sample).
    pub samples: Vec<f64>,
    /// Time between samples: `Δt·series_every` (flows) or `series_every` iterations (maps).
    pub sample_interval: f64,
    /// Time (or iteration) reached.
    pub final_time: f64,
    /// State reached.
    pub final_state: Vec<f64>,
    /// Steps or iterations taken, transient included.
    pub steps: u64,
    /// Largest step-doubling local-error estimate (max-norm) of the RK4 run; `NaN` for maps.
    pub max_error_estimate: f64,
    /// The section (flows), when asked for and the trajectory ran to its end.
    pub section: Option<ReferenceSection>,
}

impl ReferenceTrajectory {
    /// The recorded series of the `k`-th recorded component.
    pub fn column(&self, k: usize) -> Vec<f64> {
        let w = self.components.len();
        self.samples.iter().skip(k).step_by(w).copied().collect()
    }
}

/// A published value or an exact constraint the Lyapunov exponents must meet.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct KnownAnswer {
    /// The exponents (descending) where they are known for these parameters.
    pub exponents: Option<Vec<f64>>,
    /// Where [`Self::exponents`] come from.
    pub source: Option<&'static str>,
    /// The exact sum of the exponents, where the divergence (or `ln |det J|`) is constant.
    pub sum: Option<f64>,
    /// The rule giving [`Self::sum`].
    pub sum_rule: Option<&'static str>,
}

/// What `lyapunov` produced.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceLyapunov {
    /// The largest exponent: from [`Self::estimate`], or the first of [`Self::spectrum`].
    pub mle: f64,
    /// Unit of every exponent: per unit time (flows) or per iteration (maps).
    pub unit: String,
    /// The tangent-vector estimate (without the spectrum).
    pub estimate: Option<LyapunovEstimate>,
    /// The QR spectrum (when asked for).
    pub spectrum: Option<LyapunovSpectrum>,
    /// Steps (flows) or iterations (maps) of the state-only transient.
    pub transient: u64,
    /// Steps or iterations measured.
    pub measured: u64,
    /// The fixed step (flows).
    pub time_step: Option<f64>,
    /// The system's known answer.
    pub known: KnownAnswer,
}

impl ReferenceLyapunov {
    /// The convergence record of the largest exponent: (measured time or iterations,
    /// running λ₁).
    pub fn convergence(&self) -> Vec<(f64, f64)> {
        match (&self.estimate, &self.spectrum) {
            (Some(e), _) => e.convergence.clone(),
            (None, Some(s)) => s.convergence.iter().map(|(t, l)| (*t, l[0])).collect(),
            (None, None) => Vec::new(),
        }
    }
}

/// Calls `$f::<Type, N>($sys, args…)` for the system of a study.
macro_rules! with_system {
    ($study:expr, flow: $flow:ident, map: $map:ident ( $($arg:expr),* )) => {
        match $study.system {
            ReferenceSystem::Lorenz(s) => $flow::<Lorenz, 3>(&s, $($arg),*),
            ReferenceSystem::Rossler(s) => $flow::<Rossler, 3>(&s, $($arg),*),
            ReferenceSystem::Duffing(s) => $flow::<Duffing, 2>(&s, $($arg),*),
            ReferenceSystem::LinearOscillator(s) => {
                $flow::<ForcedLinearOscillator, 2>(&s, $($arg),*)
            }
            ReferenceSystem::Henon(s) => $map::<Henon, 2>(&s, $($arg),*),
            ReferenceSystem::Logistic(s) => $map::<Logistic, 1>(&s, $($arg),*),
        }
    };
}

fn state<const N: usize>(study: &ReferenceStudy) -> [f64; N] {
    study
        .initial
        .as_slice()
        .try_into()
        .expect("the initial state was validated against the state names")
}

/// The exact stroboscopic point of a system, where one is known.
fn exact_fixed_point(system: &ReferenceSystem) -> Option<Vec<f64>> {
    match system {
        ReferenceSystem::LinearOscillator(o) if o.steady_state_amplitude().is_finite() => {
            Some(o.steady_state(0.0).to_vec())
        }
        _ => None,
    }
}

fn simulate_flow<S: DynamicalSystem<N>, const N: usize>(
    sys: &S,
    study: &ReferenceStudy,
    components: &[usize],
    with_section: bool,
) -> ReferenceTrajectory {
    let Clock::Flow {
        time_step,
        transient_steps,
        steps,
        steps_per_period,
    } = study.clock
    else {
        unreachable!("a flow has a flow clock")
    };
    let x0 = state::<N>(study);
    let every = study.series_every;
    let mut recorder = Recorder::with_capacity(
        transient_steps,
        every,
        components.to_vec(),
        (steps / every + 1) as usize,
    );
    // Autonomous flows: a sampler that never samples.
    let (spp, strobe_start, strobe_cap) = match steps_per_period {
        Some(spp) => (spp, transient_steps + spp, (steps / spp) as usize),
        None => (1, u64::MAX, 0),
    };
    let mut strobe = Stroboscopic::<N>::with_capacity(spp, strobe_start, strobe_cap);
    let mut guard = DivergenceGuard {
        bound: study.divergence_bound,
    };
    let cfg = Rk4Config {
        step: time_step,
        mode: Rk4Mode::Plain {
            probe_interval: PROBE_INTERVAL,
        },
    };
    let report = integrate_grid(
        sys,
        0.0,
        x0,
        transient_steps + steps,
        &cfg,
        &mut (&mut guard, &mut recorder, &mut strobe),
    );
    let ok = report.status.is_ok();
    let section = match (steps_per_period, &study.section) {
        _ if !with_section || !ok => None,
        (Some(_), _) => Some(ReferenceSection {
            kind: SectionKind::Stroboscopic {
                period: time_step * spp as f64,
            },
            times: strobe.times,
            points: strobe.points.iter().flatten().copied().collect(),
            status: report.status.clone(),
            accepted_steps: None,
            exact_fixed_point: exact_fixed_point(&study.system),
        }),
        (None, Some(spec)) => Some(hyperplane(sys, x0, study, spec)),
        (None, None) => None,
    };
    ReferenceTrajectory {
        status: report.status,
        components: components.to_vec(),
        times: recorder.times,
        samples: recorder.data,
        sample_interval: time_step * every as f64,
        final_time: report.t,
        final_state: report.x.to_vec(),
        steps: report.steps,
        max_error_estimate: report.max_error_estimate,
        section,
    }
}

fn hyperplane<S: DynamicalSystem<N>, const N: usize>(
    sys: &S,
    x0: [f64; N],
    study: &ReferenceStudy,
    spec: &SectionSpec,
) -> ReferenceSection {
    let Clock::Flow {
        time_step,
        transient_steps,
        steps,
        ..
    } = study.clock
    else {
        unreachable!("a flow has a flow clock")
    };
    let r = hyperplane_section(
        sys,
        x0,
        transient_steps as f64 * time_step,
        steps as f64 * time_step,
        (spec.index, spec.value, spec.direction),
        spec.points,
        &spec.dopri,
        study.divergence_bound,
    );
    let status = if r.transient.status.is_ok() {
        r.report.status.clone()
    } else {
        r.transient.status.clone()
    };
    let mut points = Vec::with_capacity(r.points.len() * N);
    for p in &r.points {
        points.extend_from_slice(&p.x);
    }
    ReferenceSection {
        kind: SectionKind::Hyperplane {
            signal: spec.signal.clone(),
            value: spec.value,
            direction: spec.direction,
        },
        times: r.points.iter().map(|p| p.t).collect(),
        points,
        status,
        accepted_steps: Some(r.transient.accepted_steps + r.report.accepted_steps),
        exact_fixed_point: None,
    }
}

fn simulate_map<M: DiscreteMap<N>, const N: usize>(
    map: &M,
    study: &ReferenceStudy,
    components: &[usize],
    _with_section: bool,
) -> ReferenceTrajectory {
    let Clock::Map {
        transient_iterations,
        iterations,
    } = study.clock
    else {
        unreachable!("a map has a map clock")
    };
    let every = study.series_every;
    let mut recorder = Recorder::with_capacity(
        transient_iterations,
        every,
        components.to_vec(),
        (iterations / every + 1) as usize,
    );
    let mut guard = DivergenceGuard {
        bound: study.divergence_bound,
    };
    let mut x = state::<N>(study);
    let mut next = [0.0; N];
    let mut status = RunStatus::Completed;
    let mut n = 0u64;
    let total = transient_iterations + iterations;
    loop {
        if let std::ops::ControlFlow::Break(reason) =
            (&mut guard, &mut recorder).observe(n, n as f64, &x)
        {
            status = RunStatus::from_stop(reason, n as f64);
            break;
        }
        if n == total {
            break;
        }
        map.iterate(&x, &mut next);
        x = next;
        n += 1;
    }
    ReferenceTrajectory {
        status,
        components: components.to_vec(),
        times: recorder.times,
        samples: recorder.data,
        sample_interval: every as f64,
        final_time: n as f64,
        final_state: x.to_vec(),
        steps: n,
        max_error_estimate: f64::NAN,
        section: None,
    }
}

fn qr_settings(study: &ReferenceStudy) -> QrSettings {
    let interval = study.lyapunov.renormalisation_interval;
    let measured_intervals = study.clock.measured() / interval as u64;
    QrSettings {
        reorthonormalisation_interval: interval,
        transient_intervals: 0,
        measured_intervals,
        jacobian: study.lyapunov.jacobian,
        record_every: (measured_intervals / CONVERGENCE_RECORDS).max(1),
        time_base: TimeBase::UnitTime,
    }
}

fn lyapunov_flow<S: DynamicalSystem<N>, const N: usize>(
    sys: &S,
    study: &ReferenceStudy,
    spectrum: bool,
) -> Result<ReferenceLyapunov, LyapunovError> {
    let Clock::Flow {
        time_step: h,
        transient_steps,
        steps,
        ..
    } = study.clock
    else {
        unreachable!("a flow has a flow clock")
    };
    let x = advance_flow(sys, 0.0, state::<N>(study), h, transient_steps)?;
    let t = transient_steps as f64 * h;
    let qs = qr_settings(study);
    let (mle, unit, estimate, spec) = if spectrum {
        let s = spectrum_flow(sys, t, x, h, &qs)?;
        (s.exponents[0], s.unit.clone(), None, Some(s))
    } else {
        let e = mle_flow(sys, t, x, h, &qs)?;
        (e.mle, e.unit.clone(), Some(e), None)
    };
    Ok(ReferenceLyapunov {
        mle,
        unit,
        estimate,
        spectrum: spec,
        transient: transient_steps,
        measured: steps,
        time_step: Some(h),
        known: known_answer(&study.system),
    })
}

fn lyapunov_map<M: DiscreteMap<N>, const N: usize>(
    map: &M,
    study: &ReferenceStudy,
    spectrum: bool,
) -> Result<ReferenceLyapunov, LyapunovError> {
    let Clock::Map {
        transient_iterations,
        iterations,
    } = study.clock
    else {
        unreachable!("a map has a map clock")
    };
    let mut x = state::<N>(study);
    let mut next = [0.0; N];
    for _ in 0..transient_iterations {
        map.iterate(&x, &mut next);
        x = next;
    }
    if let Some(index) = x.iter().position(|v| !v.is_finite()) {
        return Err(LyapunovError::NonFiniteState {
            trajectory: "reference",
            index,
            t: transient_iterations as f64,
        });
    }
    let qs = qr_settings(study);
    let (mle, unit, estimate, spec) = if spectrum {
        let s = spectrum_map(map, x, &qs)?;
        (s.exponents[0], s.unit.clone(), None, Some(s))
    } else {
        let e = mle_map(map, x, &qs)?;
        (e.mle, e.unit.clone(), Some(e), None)
    };
    Ok(ReferenceLyapunov {
        mle,
        unit,
        estimate,
        spectrum: spec,
        transient: transient_iterations,
        measured: iterations,
        time_step: None,
        known: known_answer(&study.system),
    })
}

/// Sprott's Lorenz spectrum (σ = 10, ρ = 28, β = 8/3), reference-values §1.
const LORENZ_PUBLISHED: [f64; 3] = [0.9056, 0.0, -14.5723];
/// Sprott's Rössler spectrum (a = b = 0.2, c = 5.7).
const ROSSLER_PUBLISHED: [f64; 3] = [0.0714, 0.0, -5.3943];
/// Sprott's Hénon spectrum (a = 1.4, b = 0.3).
const HENON_PUBLISHED: [f64; 2] = [0.41922, -1.62319];
/// Ueda's Duffing exponents of the 2-D non-autonomous flow (the phase direction's zero of
/// the autonomous 3-D form left out), reference-values §1 \[MEM\].
const UEDA_PUBLISHED: [f64; 2] = [0.1034, -0.1534];

/// The known answer of a reference system at its parameters: published exponents at the
/// standard parameters, exact sums wherever the divergence (or `ln |det J|`) is constant,
/// and the exact exponents of the linear oscillator.
pub fn known_answer(system: &ReferenceSystem) -> KnownAnswer {
    match *system {
        ReferenceSystem::Lorenz(l) => KnownAnswer {
            exponents: (l == Lorenz::default()).then(|| LORENZ_PUBLISHED.to_vec()),
            source: (l == Lorenz::default()).then_some(
                "Sprott, Chaos and Time-Series Analysis (2003), App. A (RK4, dt = 0.001, t > 10^6)",
            ),
            sum: Some(l.divergence()),
            sum_rule: Some("Σλ = −(σ + 1 + β), the constant divergence of the flow"),
        },
        ReferenceSystem::Rossler(r) => {
            let standard = r == Rossler::default();
            KnownAnswer {
                exponents: standard.then(|| ROSSLER_PUBLISHED.to_vec()),
                source: standard.then_some("Sprott, Chaos and Time-Series Analysis (2003)"),
                sum: None,
                sum_rule: None,
            }
        }
        ReferenceSystem::Henon(m) => {
            let standard = m == Henon::default();
            KnownAnswer {
                exponents: standard.then(|| HENON_PUBLISHED.to_vec()),
                source: standard.then_some("Sprott, Chaos and Time-Series Analysis (2003), App. A"),
                sum: Some(m.b.abs().ln()),
                sum_rule: Some("Σλ = ln|b| = ln|det J| at every point"),
            }
        }
        ReferenceSystem::Logistic(m) => KnownAnswer {
            exponents: (m.r == 4.0).then(|| vec![LN_2]),
            source: (m.r == 4.0).then_some("exact: ln 2 at r = 4 (conjugate to the tent map)"),
            sum: None,
            sum_rule: None,
        },
        ReferenceSystem::Duffing(d) => {
            let ueda = d == Duffing::ueda();
            KnownAnswer {
                exponents: ueda.then(|| UEDA_PUBLISHED.to_vec()),
                source: ueda.then_some(
                    "Ueda, J. Stat. Phys. 20 (1979) 181; Sprott (2003), App. A (quoted from memory, \
                     reference-values §1)",
                ),
                sum: Some(-d.delta),
                sum_rule: Some("Σλ = −δ, the constant divergence of the flow"),
            }
        }
        ReferenceSystem::LinearOscillator(o) => {
            let (z, w) = (o.damping_ratio, o.natural_frequency);
            let exponents = if z < 1.0 {
                vec![-z * w, -z * w]
            } else {
                let root = w * (z * z - 1.0).sqrt();
                vec![-z * w + root, -z * w - root]
            };
            KnownAnswer {
                exponents: Some(exponents),
                source: Some(
                    "exact: the real parts of the eigenvalues −ζω_n ± ω_n√(ζ² − 1) (forcing does \
                     not enter a linear flow's tangent dynamics)",
                ),
                sum: Some(-2.0 * z * w),
                sum_rule: Some("Σλ = −2ζω_n, the constant divergence of the flow"),
            }
        }
    }
}

impl ReferenceStudy {
    /// Integrates (or iterates) the transient and the duration, recording `components` every
    /// `output.series_every` steps from the end of the transient, and, with `with_section`,
    /// the section (stroboscopic for forced flows, the `[section]` hyperplane for autonomous
    /// flows; none for maps). A diverging run is a result with `status` `diverged`, not an
    /// error; the error is for a recording that would not fit in memory.
    pub fn simulate(
        &self,
        components: &[usize],
        with_section: bool,
    ) -> Result<ReferenceTrajectory, InputError> {
        let samples = self.clock.measured() / self.series_every + 1;
        if samples.saturating_mul(components.len() as u64) > MAX_RECORDED_VALUES {
            return Err(InputError::invalid(
                self.clock.measured_key(),
                format!(
                    "{} steps would record {samples} samples × {} components, more than the \
                     {MAX_RECORDED_VALUES} values allowed in memory; raise output.series_every \
                     or shorten the run",
                    self.clock.measured(),
                    components.len()
                ),
            ));
        }
        Ok(
            with_system!(self, flow: simulate_flow, map: simulate_map (self, components, with_section)),
        )
    }

    /// The largest exponent by one tangent vector, or with `spectrum` the full spectrum by QR
    /// (whose first exponent is then the `mle`), after a state-only transient, with the
    /// system's known answer.
    pub fn lyapunov(&self, spectrum: bool) -> Result<ReferenceLyapunov, LyapunovError> {
        with_system!(self, flow: lyapunov_flow, map: lyapunov_map (self, spectrum))
    }

    /// The unit of a sample interval: `"unit time"` (flows) or `"iteration"` (maps).
    pub fn time_unit(&self) -> &'static str {
        if self.kind == PresetKind::Map {
            "iteration"
        } else {
            "unit time"
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::preset::ReferenceSource;

    fn study(preset: &str, sets: &[(&str, &str)]) -> ReferenceStudy {
        let sets: Vec<(String, String)> = sets
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        ReferenceStudy::load(ReferenceSource::Preset(preset), &sets).unwrap()
    }

    fn rel(got: f64, want: f64) -> f64 {
        ((got - want) / want).abs()
    }

    /// Oracle: reference-values §1, Lorenz λ = (0.9056, 0, −14.5723) (Sprott) and the exact
    /// Σλ = −(σ + 1 + β). RK4 at Δt = 0.002 (10⁶ steps, T = 2 000, ~0.2 s): λ₁ within 1 % (the
    /// finite-T scatter is ~0.1–0.4 % here), |λ₂| < 0.01, Σλ to 1e-6 relative (RK4's
    /// determinant error at this step is ~1e-8 relative: it falls like Δt⁴ from 7.5e-6 at
    /// Δt = 0.01). Both estimators run on the same trajectory.
    #[test]
    fn lorenz_preset_matches_sprott_and_the_divergence() {
        const LAMBDA1_REL: f64 = 0.01;
        const LAMBDA2_ABS: f64 = 0.01;
        const SUM_REL: f64 = 1e-6;
        let s = study(
            "lorenz",
            &[
                ("integration.time_step", "0.002"),
                ("integration.duration", "2000"),
            ],
        );
        let sp = s.lyapunov(true).unwrap();
        let spec = sp.spectrum.as_ref().unwrap();
        let l = &spec.exponents;
        let known = sp.known.exponents.as_ref().unwrap();
        let sum = sp.known.sum.unwrap();
        eprintln!(
            "lorenz preset: {spec}; sum rel err {:.3e}",
            rel(spec.sum, sum)
        );
        assert!(rel(l[0], known[0]) < LAMBDA1_REL, "{l:?}");
        assert!(l[1].abs() < LAMBDA2_ABS, "{l:?}");
        assert!(rel(spec.sum, sum) < SUM_REL, "{} vs {sum}", spec.sum);
        assert_eq!(sp.mle, l[0]);
        assert_eq!(sp.unit, "1/t (per unit time)");
        let m = s.lyapunov(false).unwrap();
        eprintln!("lorenz preset MLE: {}", m.estimate.as_ref().unwrap());
        assert!(rel(m.mle, known[0]) < LAMBDA1_REL, "{}", m.mle);
        assert_eq!(m.transient, 1000 * 5);
        assert_eq!(m.measured, 1_000_000);
    }

    /// Oracle: the tangent-vector MLE and the QR λ₁ follow the same state trajectory and
    /// differ only by their initial vectors ((1,1,1)/√3 against e₁), whose alignment adds
    /// O(1)/T: W8's settings (Δt = 0.01, T = 10⁴) give 0.905545 and 0.905500; 1e-4.
    #[test]
    fn tangent_vector_mle_equals_qr_lambda1_on_the_same_trajectory() {
        const SAME_TRAJECTORY_ABS: f64 = 1e-4;
        let s = study("lorenz", &[("integration.duration", "10000")]);
        let a = s.lyapunov(false).unwrap().mle;
        let b = s.lyapunov(true).unwrap().mle;
        eprintln!("W8: tangent vector {a:.12}, QR {b:.12}");
        assert!((a - b).abs() < SAME_TRAJECTORY_ABS);
    }

    /// Oracle: reference-values §1, Hénon λ = (0.41922, −1.62319) (Sprott) within 1 % (10⁶
    /// iterations scatter by ~1e-3), and Σλ = ln b exactly: ln|det J| of every factor is
    /// ln 0.3, so only the rounding of the norms and logarithms remains (~1e-13): 1e-10
    /// relative. Per iteration.
    #[test]
    fn henon_preset_spectrum_and_exact_sum() {
        const LAMBDA_REL: f64 = 0.01;
        const SUM_REL: f64 = 1e-10;
        let s = study("henon", &[("integration.iterations", "1000000")]);
        let r = s.lyapunov(true).unwrap();
        let spec = r.spectrum.as_ref().unwrap();
        let known = r.known.exponents.as_ref().unwrap();
        eprintln!("henon preset: {spec}");
        for k in 0..2 {
            assert!(rel(spec.exponents[k], known[k]) < LAMBDA_REL, "{spec}");
        }
        assert!(
            rel(spec.sum, r.known.sum.unwrap()) < SUM_REL,
            "{}",
            spec.sum
        );
        assert_eq!(r.unit, "per iteration");
        let m = s.lyapunov(false).unwrap();
        assert!(rel(m.mle, known[0]) < LAMBDA_REL, "{}", m.mle);
    }

    /// Oracle: reference-values §1, the logistic map at r = 4 has λ = ln 2 (analytic); 10⁶
    /// iterations scatter by ~1e-3 relative: 1 %. Both estimators.
    #[test]
    fn logistic_preset_is_ln2() {
        const LN2_REL: f64 = 0.01;
        let s = study("logistic", &[("integration.iterations", "1000000")]);
        for spectrum in [false, true] {
            let r = s.lyapunov(spectrum).unwrap();
            eprintln!("logistic preset (spectrum {spectrum}): {}", r.mle);
            assert!(rel(r.mle, LN_2) < LN2_REL, "{}", r.mle);
            assert_eq!(r.known.exponents.as_deref(), Some(&[LN_2][..]));
        }
    }

    /// Oracle: reference-values §5, the stroboscopic section of a damped forced linear
    /// oscillator is the single point `steady_state(0)` (closed form). After 100 periods of
    /// transient (decay e^{−ζω_n·100·2π/Ω} ≈ 3e-11) every point is that point up to RK4's
    /// steady-state error, O((ΩΔt)⁴): 3.8e-7 measured at 100 steps per period, so ~1.5e-9 at
    /// 400: 1e-8. Also: exactly one point per period, at t = (T + k)P.
    #[test]
    fn linear_oscillator_section_is_the_steady_state_phasor() {
        const FIXED_POINT_TOL: f64 = 1e-8;
        let s = study(
            "linear-oscillator",
            &[
                ("integration.steps_per_period", "400"),
                ("integration.periods", "20"),
            ],
        );
        let r = s.simulate(&[0, 1], true).unwrap();
        assert!(r.status.is_ok(), "{}", r.status);
        let sec = r.section.unwrap();
        let exact = sec.exact_fixed_point.clone().unwrap();
        let ReferenceSystem::LinearOscillator(o) = s.system else {
            unreachable!()
        };
        assert_eq!(exact, o.steady_state(0.0).to_vec());
        assert_eq!(sec.times.len(), 20);
        let period = std::f64::consts::TAU / o.forcing_frequency;
        for (k, (t, p)) in sec.times.iter().zip(sec.points.chunks(2)).enumerate() {
            assert!((t - (100 + k + 1) as f64 * period).abs() < 1e-9 * t);
            for i in 0..2 {
                assert!(
                    (p[i] - exact[i]).abs() < FIXED_POINT_TOL,
                    "{p:?} vs {exact:?}"
                );
            }
        }
        assert_eq!(r.samples.len(), 2 * (20 * 400 + 1));
    }

    /// Oracle: the exact exponents of the linear oscillator, −ζω_n twice (underdamped), and
    /// their sum −2ζω_n; T ≈ 4 800 measures them to ~1e-5 (the oscillating part of ln|v|
    /// averages out like 1/T): 1e-3, as the module's linear-oscillator test.
    #[test]
    fn linear_oscillator_exponents_are_exact() {
        const EXPONENT_ABS: f64 = 1e-3;
        let s = study("linear-oscillator", &[]);
        let r = s.lyapunov(true).unwrap();
        let known = r.known.exponents.clone().unwrap();
        assert_eq!(known, vec![-0.05, -0.05]);
        let spec = r.spectrum.unwrap();
        for k in 0..2 {
            assert!(
                (spec.exponents[k] - known[k]).abs() < EXPONENT_ABS,
                "{spec}"
            );
        }
        let m = s.lyapunov(false).unwrap();
        assert!((m.mle - known[0]).abs() < EXPONENT_ABS, "{}", m.mle);
    }

    /// Oracle: reference-values §1, Ueda's Duffing Σλ = −δ = −0.05 exactly (constant
    /// divergence of the 2-D forced flow). At 600 steps per period RK4's determinant error is
    /// ≤ 2e-7 per unit time (see the module test `ueda_duffing_sum_is_minus_delta`): 1e-6.
    #[test]
    fn ueda_preset_sum_is_minus_delta() {
        const SUM_ABS: f64 = 1e-6;
        let s = study(
            "duffing",
            &[
                ("integration.steps_per_period", "600"),
                ("integration.periods", "300"),
            ],
        );
        let r = s.lyapunov(true).unwrap();
        let spec = r.spectrum.unwrap();
        eprintln!("ueda preset: {spec}");
        assert!(
            (spec.sum - r.known.sum.unwrap()).abs() < SUM_ABS,
            "{}",
            spec.sum
        );
    }

    /// Oracle: the definitions. The Lorenz hyperplane section lies on its plane z = ρ − 1
    /// (DOPRI5 event location, 1e-9 at rtol 1e-9) and is crossed falling (ż < 0 there);
    /// a too large step diverges and is reported, not returned as numbers.
    #[test]
    fn lorenz_section_lies_on_its_plane_and_divergence_is_reported() {
        const ON_PLANE: f64 = 1e-9;
        let s = study("lorenz", &[("integration.duration", "50")]);
        let r = s.simulate(&[0, 1, 2], true).unwrap();
        let sec = r.section.unwrap();
        assert!(sec.status.is_ok() && !sec.times.is_empty());
        let sys = Lorenz::default();
        for p in sec.points.chunks(3) {
            assert!((p[2] - 27.0).abs() < ON_PLANE, "{p:?}");
            let mut dx = [0.0; 3];
            sys.rhs(0.0, &[p[0], p[1], p[2]], &mut dx);
            assert!(dx[2] < 0.0);
        }
        let bad = study("lorenz", &[("integration.time_step", "0.5")]);
        let r = bad.simulate(&[0, 1, 2], true).unwrap();
        assert_eq!(r.status.label(), "diverged");
        assert!(r.section.is_none());
    }
}
