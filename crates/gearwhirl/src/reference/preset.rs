//! The reference systems as presets of study files and the command line.
//!
//! A reference study names one of [`REFERENCE_PRESETS`] and overrides what it needs; every
//! table denies unknown keys, and `--set key=value` may only name keys the preset has
//! (`gearwhirl keys --preset lorenz` lists them with their defaults):
//!
//! ```toml
//! preset = "lorenz"
//! [parameters]          # the system's own fields: sigma, rho, beta
//! rho = 28.0
//! [initial]             # state overrides by name: x, y, z
//! x = 1.0
//! [integration]         # flows: fixed RK4 step and times in the system's time unit
//! time_step = 0.01
//! transient_time = 10.0 # state alone, discarded (a whole number of steps)
//! duration = 10000.0    # recorded / measured (a whole number of steps)
//! [lyapunov]
//! renormalisation_interval = 1   # steps between tangent renormalisations
//! [section]             # autonomous flows: a hyperplane section (default z = rho − 1)
//! signal = "z"
//! [analysis]
//! signal = "x"          # the component `dimension` and `embed` analyse
//! ```
//!
//! The three kinds of preset differ only in their `[integration]` table:
//!
//! | kind | presets | `[integration]` keys | exponents |
//! |---|---|---|---|
//! | autonomous flow | `lorenz`, `rossler` | `time_step`, `transient_time`, `duration` (time units) | per unit time |
//! | forced flow | `duffing`, `linear-oscillator` | `steps_per_period`, `transient_periods`, `periods` (forcing periods) | per unit time |
//! | map | `henon`, `logistic` | `transient_iterations`, `iterations` | per iteration |
//!
//! Forced flows count in forcing periods `P = 2π/ω` so that the fixed step `P/steps_per_period`
//! always divides the period: the stroboscopic section (one point per period) is then exact on
//! the RK4 grid whatever ω is set to. Only autonomous flows have a `[section]` table.
//!
//! Input is checked once, here ([`ReferenceStudy::load`]), with an [`InputError`] naming the
//! key, the value and the allowed range.

use super::{Duffing, ForcedLinearOscillator, Henon, Logistic, Lorenz, Rossler};
use crate::analysis::lyapunov::JacobianSource;
use crate::config::{parse_set_value, FigureFormat, RawOutput};
use crate::error::{require_finite, require_non_negative, require_positive, InputError};
use crate::integrate::dopri::DopriConfig;
use crate::integrate::events::Direction;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::f64::consts::TAU;
use std::fmt::Write as _;

/// Names of the reference presets, in the order of the documentation.
pub const REFERENCE_PRESETS: [&str; 6] = [
    "lorenz",
    "rossler",
    "henon",
    "logistic",
    "duffing",
    "linear-oscillator",
];

/// `true` when `name` is one of [`REFERENCE_PRESETS`].
pub fn is_reference_preset(name: &str) -> bool {
    REFERENCE_PRESETS.contains(&name)
}

/// The `preset` key of a study file's text, if the text is TOML and has one.
pub fn preset_of_toml(text: &str) -> Option<String> {
    let table: toml::Table = text.parse().ok()?;
    table.get("preset")?.as_str().map(str::to_string)
}

/// Largest number of steps (or iterations) of one run: beyond 2⁵³ the step counter and the
/// clock `n·Δt` stop being exact.
const MAX_STEPS: f64 = 9_007_199_254_740_992.0;

/// Relative tolerance with which a time must be a whole number of time steps (rounding of
/// the quotient; a user's `duration = 10.005` with `time_step = 0.01` is off by 0.5).
const WHOLE_STEPS_TOLERANCE: f64 = 1e-9;

/// Largest number of crossings a hyperplane section records.
const MAX_SECTION_POINTS: i64 = 10_000_000;

/// What kind of system a preset is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PresetKind {
    /// An autonomous flow (Lorenz, Rössler): hyperplane sections.
    AutonomousFlow,
    /// A periodically forced flow (Duffing, forced linear oscillator): stroboscopic sections.
    ForcedFlow,
    /// A map (Hénon, logistic).
    Map,
}

/// `[integration]` of an autonomous flow: a fixed RK4 step and times in time units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FlowIntegration {
    /// Fixed classical-RK4 step Δt (time units, > 0).
    pub time_step: f64,
    /// Time integrated (state alone) and discarded before anything is recorded or measured
    /// (time units, ≥ 0, a whole number of steps).
    pub transient_time: f64,
    /// Time recorded by `simulate` and measured by `lyapunov` after the transient (time
    /// units, > 0, a whole number of steps).
    pub duration: f64,
    /// `simulate` stops as diverged when any |state| exceeds this (> 0).
    pub divergence_bound: f64,
}

impl Default for FlowIntegration {
    /// Δt = 0.01, 10 time units of transient (the W8 workload's 1 000 steps), 1 000 recorded.
    fn default() -> Self {
        FlowIntegration {
            time_step: 0.01,
            transient_time: 10.0,
            duration: 1000.0,
            divergence_bound: 1e6,
        }
    }
}

/// `[integration]` of a forced flow: counts in forcing periods `P = 2π/ω`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ForcedIntegration {
    /// RK4 steps per forcing period (≥ 1); the fixed step is `P / steps_per_period`.
    pub steps_per_period: i64,
    /// Forcing periods integrated (state alone) and discarded (≥ 0).
    pub transient_periods: i64,
    /// Forcing periods recorded or measured after the transient (≥ 1); one stroboscopic
    /// point per period.
    pub periods: i64,
    /// `simulate` stops as diverged when any |state| exceeds this (> 0).
    pub divergence_bound: f64,
}

impl Default for ForcedIntegration {
    /// 100 steps per period, 100 periods of transient, 1 000 recorded.
    fn default() -> Self {
        ForcedIntegration {
            steps_per_period: 100,
            transient_periods: 100,
            periods: 1000,
            divergence_bound: 1e6,
        }
    }
}

/// `[integration]` of a map: iteration counts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MapIntegration {
    /// Iterations discarded before anything is recorded or measured (≥ 0).
    pub transient_iterations: i64,
    /// Iterations recorded or measured after the transient (≥ 1).
    pub iterations: i64,
    /// `simulate` stops as diverged when any |state| exceeds this (> 0).
    pub divergence_bound: f64,
}

impl Default for MapIntegration {
    /// 1 000 transient and 20 000 recorded iterations.
    fn default() -> Self {
        MapIntegration {
            transient_iterations: 1000,
            iterations: 20_000,
            divergence_bound: 1e6,
        }
    }
}

/// `[section]` of an autonomous flow: the hyperplane `signal = value` crossed in `direction`,
/// located by DOPRI5 on its dense output. Missing entries take the preset's defaults.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawSection {
    /// The state whose level defines the plane.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub signal: Option<String>,
    /// The level (default: Lorenz `rho − 1`, Rössler 0).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// `rising`, `falling` or `either`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction: Option<String>,
    /// Two state names plotted against each other at the crossings.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plot: Option<Vec<String>>,
    /// Largest number of crossings recorded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub points: Option<i64>,
    /// DOPRI5 relative tolerance.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    /// DOPRI5 absolute tolerance.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub atol: Option<f64>,
}

/// Jacobian names in study files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum JacobianName {
    /// The system's analytic Jacobian (default).
    Analytic,
    /// Central finite differences of the right-hand side (or the map).
    FiniteDifference,
}

/// `[lyapunov]`: the tangent-vector estimators.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawLyapunov {
    /// Steps (flows) or iterations (maps) between renormalisations of the tangent vectors
    /// (≥ 1; it must divide the measured count).
    pub renormalisation_interval: i64,
    /// `analytic` (default) or `finite-difference`.
    pub jacobian: JacobianName,
}

impl Default for RawLyapunov {
    /// Renormalised every step, analytic Jacobian.
    fn default() -> Self {
        RawLyapunov {
            renormalisation_interval: 1,
            jacobian: JacobianName::Analytic,
        }
    }
}

/// `[analysis]`: what `dimension` and `embed` analyse.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawSeriesAnalysis {
    /// The state component whose recorded series is analysed (a state name).
    pub signal: String,
}

impl Default for RawSeriesAnalysis {
    /// `x` (every reference system has one).
    fn default() -> Self {
        RawSeriesAnalysis { signal: "x".into() }
    }
}

/// A reference study file as written, for the preset whose parameters are `P` (one of the
/// reference systems, whose fields are the `[parameters]` keys).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(bound(
    serialize = "P: Serialize, P::Integration: Serialize",
    deserialize = "P: Preset, P::Integration: DeserializeOwned"
))]
pub struct RawReferenceStudy<P: Preset> {
    /// The preset name.
    pub preset: String,
    /// Optional title (figures and the manifest).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub title: Option<String>,
    /// The system's parameters.
    #[serde(default)]
    pub parameters: P,
    /// Initial state by state name (missing names take the preset's initial state).
    #[serde(default)]
    pub initial: BTreeMap<String, f64>,
    /// Time step and durations, or iteration counts.
    #[serde(default)]
    pub integration: P::Integration,
    /// The hyperplane section (autonomous flows only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub section: Option<RawSection>,
    /// The Lyapunov estimators.
    #[serde(default)]
    pub lyapunov: RawLyapunov,
    /// The series analysed by `dimension` and `embed`.
    #[serde(default)]
    pub analysis: RawSeriesAnalysis,
    /// Figure formats and the decimation of the written trajectory.
    #[serde(default)]
    pub output: RawOutput,
}

/// Defaults of a hyperplane section.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionDefaults {
    /// The state crossing the plane.
    pub signal: &'static str,
    /// The crossing direction.
    pub direction: &'static str,
    /// The plotted pair.
    pub plot: [&'static str; 2],
}

/// A reference system usable as a preset. Implemented by the six reference systems.
pub trait Preset: Serialize + DeserializeOwned + Default + Clone {
    /// The preset name.
    const NAME: &'static str;
    /// Flow, forced flow or map.
    const KIND: PresetKind;
    /// State names, in state order.
    const STATES: &'static [&'static str];
    /// Its `[integration]` table.
    type Integration: Serialize + DeserializeOwned + Default + Clone + PartialEq + IntegrationTable;
    /// The preset's initial state.
    fn default_initial() -> &'static [f64];
    /// The default hyperplane section (autonomous flows).
    fn default_section() -> Option<SectionDefaults> {
        None
    }
    /// The default level of the hyperplane section at these parameters.
    fn default_section_level(&self) -> f64 {
        0.0
    }
    /// Checks the `[parameters]` (fields named `parameters.<name>`).
    fn validate(&self) -> Result<(), InputError>;
    /// Checks the initial state (beyond finiteness, which is always checked).
    fn validate_initial(&self, _x: &[f64]) -> Result<(), InputError> {
        Ok(())
    }
    /// The forcing period (forced flows).
    fn forcing_period(&self) -> Option<f64> {
        None
    }
    /// The validated system.
    fn into_system(self) -> ReferenceSystem;
    /// One-line documentation of each parameter key, with its allowed range.
    fn parameter_docs() -> &'static [(&'static str, &'static str)];
}

/// Converts an `[integration]` table into the run's clock.
pub trait IntegrationTable {
    /// The validated clock; `forcing_period` is the system's period (forced flows).
    fn clock(&self, forcing_period: Option<f64>) -> Result<Clock, InputError>;
    /// The divergence bound of `simulate`.
    fn divergence_bound(&self) -> f64;
    /// One-line documentation of each key.
    fn docs() -> &'static [(&'static str, &'static str)];
}

/// How a validated reference study advances: a fixed RK4 grid, or map iterations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Clock {
    /// A flow on the grid `t_n = n·time_step`.
    Flow {
        /// The fixed step.
        time_step: f64,
        /// Steps of the discarded transient (state alone).
        transient_steps: u64,
        /// Steps recorded or measured after it.
        steps: u64,
        /// Steps per forcing period (forced flows: one stroboscopic point per period).
        steps_per_period: Option<u64>,
    },
    /// A map.
    Map {
        /// Discarded iterations.
        transient_iterations: u64,
        /// Recorded or measured iterations.
        iterations: u64,
    },
}

impl Clock {
    /// The recorded or measured count (steps or iterations).
    pub fn measured(&self) -> u64 {
        match *self {
            Clock::Flow { steps, .. } => steps,
            Clock::Map { iterations, .. } => iterations,
        }
    }

    /// The field that sets [`Self::measured`], for messages.
    pub fn measured_key(&self) -> &'static str {
        match *self {
            Clock::Flow {
                steps_per_period: Some(_),
                ..
            } => "integration.periods",
            Clock::Flow { .. } => "integration.duration",
            Clock::Map { .. } => "integration.iterations",
        }
    }
}

/// `time / step` as a whole number of steps, or an error naming `field`.
fn whole_steps(field: &str, time: f64, step: f64, min: u64) -> Result<u64, InputError> {
    let allowed = || {
        format!(
            "a whole multiple of integration.time_step = {step}{}",
            if min > 0 { ", > 0" } else { ", >= 0" }
        )
    };
    if !time.is_finite() || time < 0.0 {
        return Err(InputError::range(field, time, allowed()));
    }
    let n = time / step;
    let r = n.round();
    if (n - r).abs() > WHOLE_STEPS_TOLERANCE * r.max(1.0) || r < min as f64 {
        return Err(InputError::range(field, time, allowed()));
    }
    if r > MAX_STEPS {
        return Err(InputError::range(
            field,
            time,
            format!("at most 2^53 time steps of {step}"),
        ));
    }
    Ok(r as u64)
}

/// An integer count in `[min, MAX_STEPS]`.
fn count(field: &str, value: i64, min: i64) -> Result<u64, InputError> {
    if value < min || value as f64 > MAX_STEPS {
        return Err(InputError::range(
            field,
            value,
            format!("an integer >= {min} (and <= 2^53)"),
        ));
    }
    Ok(value as u64)
}

impl IntegrationTable for FlowIntegration {
    fn clock(&self, _period: Option<f64>) -> Result<Clock, InputError> {
        require_positive("integration.time_step", self.time_step)?;
        let transient_steps = whole_steps(
            "integration.transient_time",
            self.transient_time,
            self.time_step,
            0,
        )?;
        let steps = whole_steps("integration.duration", self.duration, self.time_step, 1)?;
        if (transient_steps + steps) as f64 > MAX_STEPS {
            return Err(InputError::range(
                "integration.duration",
                self.duration,
                "transient and duration together at most 2^53 time steps",
            ));
        }
        require_positive("integration.divergence_bound", self.divergence_bound)?;
        Ok(Clock::Flow {
            time_step: self.time_step,
            transient_steps,
            steps,
            steps_per_period: None,
        })
    }

    fn divergence_bound(&self) -> f64 {
        self.divergence_bound
    }

    fn docs() -> &'static [(&'static str, &'static str)] {
        &[
            ("time_step", "fixed classical-RK4 step, time units, > 0"),
            (
                "transient_time",
                "state alone, discarded; time units, >= 0, a whole number of steps",
            ),
            (
                "duration",
                "recorded (simulate) / measured (lyapunov) after the transient; time units, > 0, a whole number of steps",
            ),
            ("divergence_bound", "simulate stops as diverged beyond this |state|, > 0"),
        ]
    }
}

impl IntegrationTable for ForcedIntegration {
    fn clock(&self, period: Option<f64>) -> Result<Clock, InputError> {
        let spp = count("integration.steps_per_period", self.steps_per_period, 1)?;
        let transient = count("integration.transient_periods", self.transient_periods, 0)?;
        let periods = count("integration.periods", self.periods, 1)?;
        let (transient_steps, steps) = match (transient.checked_mul(spp), periods.checked_mul(spp))
        {
            (Some(a), Some(b)) if (a as f64 + b as f64) <= MAX_STEPS => (a, b),
            _ => {
                return Err(InputError::range(
                    "integration.periods",
                    self.periods,
                    "(transient_periods + periods) × steps_per_period at most 2^53",
                ))
            }
        };
        require_positive("integration.divergence_bound", self.divergence_bound)?;
        let period = period.expect("a forced flow has a forcing period");
        Ok(Clock::Flow {
            time_step: period / spp as f64,
            transient_steps,
            steps,
            steps_per_period: Some(spp),
        })
    }

    fn divergence_bound(&self) -> f64 {
        self.divergence_bound
    }

    fn docs() -> &'static [(&'static str, &'static str)] {
        &[
            (
                "steps_per_period",
                "RK4 steps per forcing period P = 2π/ω (fixed step P/steps_per_period), integer >= 1",
            ),
            ("transient_periods", "forcing periods discarded, integer >= 0"),
            (
                "periods",
                "forcing periods recorded / measured, one stroboscopic point each, integer >= 1",
            ),
            ("divergence_bound", "simulate stops as diverged beyond this |state|, > 0"),
        ]
    }
}

impl IntegrationTable for MapIntegration {
    fn clock(&self, _period: Option<f64>) -> Result<Clock, InputError> {
        let transient_iterations = count(
            "integration.transient_iterations",
            self.transient_iterations,
            0,
        )?;
        let iterations = count("integration.iterations", self.iterations, 1)?;
        if (transient_iterations + iterations) as f64 > MAX_STEPS {
            return Err(InputError::range(
                "integration.iterations",
                self.iterations,
                "transient and recorded iterations together at most 2^53",
            ));
        }
        require_positive("integration.divergence_bound", self.divergence_bound)?;
        Ok(Clock::Map {
            transient_iterations,
            iterations,
        })
    }

    fn divergence_bound(&self) -> f64 {
        self.divergence_bound
    }

    fn docs() -> &'static [(&'static str, &'static str)] {
        &[
            ("transient_iterations", "iterations discarded, integer >= 0"),
            (
                "iterations",
                "iterations recorded (simulate) / measured (lyapunov), integer >= 1",
            ),
            (
                "divergence_bound",
                "simulate stops as diverged beyond this |state|, > 0",
            ),
        ]
    }
}

fn finite_params(fields: &[(&str, f64)]) -> Result<(), InputError> {
    for (name, v) in fields {
        require_finite(&format!("parameters.{name}"), *v)?;
    }
    Ok(())
}

impl Preset for Lorenz {
    const NAME: &'static str = "lorenz";
    const KIND: PresetKind = PresetKind::AutonomousFlow;
    const STATES: &'static [&'static str] = &["x", "y", "z"];
    type Integration = FlowIntegration;
    fn default_initial() -> &'static [f64] {
        &[1.0, 1.0, 1.0]
    }
    fn default_section() -> Option<SectionDefaults> {
        Some(SectionDefaults {
            signal: "z",
            direction: "falling",
            plot: ["x", "y"],
        })
    }
    /// The plane `z = ρ − 1` through the equilibria C±.
    fn default_section_level(&self) -> f64 {
        self.rho - 1.0
    }
    fn validate(&self) -> Result<(), InputError> {
        finite_params(&[
            ("sigma", self.sigma),
            ("rho", self.rho),
            ("beta", self.beta),
        ])
    }
    fn into_system(self) -> ReferenceSystem {
        ReferenceSystem::Lorenz(self)
    }
    fn parameter_docs() -> &'static [(&'static str, &'static str)] {
        &[
            ("sigma", "Prandtl number σ, finite"),
            ("rho", "Rayleigh-number ratio ρ, finite"),
            ("beta", "geometric factor β, finite"),
        ]
    }
}

impl Preset for Rossler {
    const NAME: &'static str = "rossler";
    const KIND: PresetKind = PresetKind::AutonomousFlow;
    const STATES: &'static [&'static str] = &["x", "y", "z"];
    type Integration = FlowIntegration;
    fn default_initial() -> &'static [f64] {
        &[1.0, 1.0, 0.0]
    }
    /// The half-plane `y = 0` crossed falling (at x < 0), once per turn.
    fn default_section() -> Option<SectionDefaults> {
        Some(SectionDefaults {
            signal: "y",
            direction: "falling",
            plot: ["x", "z"],
        })
    }
    fn validate(&self) -> Result<(), InputError> {
        finite_params(&[("a", self.a), ("b", self.b), ("c", self.c)])
    }
    fn into_system(self) -> ReferenceSystem {
        ReferenceSystem::Rossler(self)
    }
    fn parameter_docs() -> &'static [(&'static str, &'static str)] {
        &[
            ("a", "growth in y, finite"),
            ("b", "constant injection in z, finite"),
            ("c", "threshold of the z-relaxation, finite"),
        ]
    }
}

impl Preset for Henon {
    const NAME: &'static str = "henon";
    const KIND: PresetKind = PresetKind::Map;
    const STATES: &'static [&'static str] = &["x", "y"];
    type Integration = MapIntegration;
    fn default_initial() -> &'static [f64] {
        &[0.1, 0.1]
    }
    fn validate(&self) -> Result<(), InputError> {
        require_finite("parameters.a", self.a)?;
        if !(self.b.is_finite() && self.b != 0.0) {
            return Err(InputError::range(
                "parameters.b",
                self.b,
                "finite and != 0 (det J = −b)",
            ));
        }
        Ok(())
    }
    fn into_system(self) -> ReferenceSystem {
        ReferenceSystem::Henon(self)
    }
    fn parameter_docs() -> &'static [(&'static str, &'static str)] {
        &[
            ("a", "strength of the fold, finite"),
            ("b", "contraction (det J = −b), finite and != 0"),
        ]
    }
}

impl Preset for Logistic {
    const NAME: &'static str = "logistic";
    const KIND: PresetKind = PresetKind::Map;
    const STATES: &'static [&'static str] = &["x"];
    type Integration = MapIntegration;
    fn default_initial() -> &'static [f64] {
        &[0.3]
    }
    fn validate(&self) -> Result<(), InputError> {
        if !(self.r > 0.0 && self.r <= 4.0) {
            return Err(InputError::range(
                "parameters.r",
                self.r,
                "(0, 4] (keeps [0, 1] invariant)",
            ));
        }
        Ok(())
    }
    fn validate_initial(&self, x: &[f64]) -> Result<(), InputError> {
        if !(0.0..=1.0).contains(&x[0]) {
            return Err(InputError::range("initial.x", x[0], "[0, 1]"));
        }
        Ok(())
    }
    fn into_system(self) -> ReferenceSystem {
        ReferenceSystem::Logistic(self)
    }
    fn parameter_docs() -> &'static [(&'static str, &'static str)] {
        &[("r", "growth rate, (0, 4]")]
    }
}

impl Preset for Duffing {
    const NAME: &'static str = "duffing";
    const KIND: PresetKind = PresetKind::ForcedFlow;
    const STATES: &'static [&'static str] = &["x", "v"];
    type Integration = ForcedIntegration;
    fn default_initial() -> &'static [f64] {
        &[2.5, 0.0]
    }
    fn validate(&self) -> Result<(), InputError> {
        finite_params(&[
            ("delta", self.delta),
            ("alpha", self.alpha),
            ("beta", self.beta),
            ("gamma", self.gamma),
        ])?;
        require_positive("parameters.omega", self.omega)
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU / self.omega)
    }
    fn into_system(self) -> ReferenceSystem {
        ReferenceSystem::Duffing(self)
    }
    fn parameter_docs() -> &'static [(&'static str, &'static str)] {
        &[
            ("delta", "linear damping δ, finite"),
            ("alpha", "linear stiffness α, finite"),
            ("beta", "cubic stiffness β, finite"),
            ("gamma", "forcing amplitude γ, finite"),
            ("omega", "forcing angular frequency ω, > 0"),
        ]
    }
}

impl Preset for ForcedLinearOscillator {
    const NAME: &'static str = "linear-oscillator";
    const KIND: PresetKind = PresetKind::ForcedFlow;
    const STATES: &'static [&'static str] = &["x", "v"];
    type Integration = ForcedIntegration;
    fn default_initial() -> &'static [f64] {
        &[1.0, 0.0]
    }
    fn validate(&self) -> Result<(), InputError> {
        require_non_negative("parameters.damping_ratio", self.damping_ratio)?;
        require_positive("parameters.natural_frequency", self.natural_frequency)?;
        require_finite("parameters.force_amplitude", self.force_amplitude)?;
        require_positive("parameters.forcing_frequency", self.forcing_frequency)
    }
    fn forcing_period(&self) -> Option<f64> {
        Some(TAU / self.forcing_frequency)
    }
    fn into_system(self) -> ReferenceSystem {
        ReferenceSystem::LinearOscillator(self)
    }
    fn parameter_docs() -> &'static [(&'static str, &'static str)] {
        &[
            ("damping_ratio", "damping ratio ζ, >= 0"),
            ("natural_frequency", "natural angular frequency ω_n, > 0"),
            (
                "force_amplitude",
                "forcing amplitude F per unit mass, finite",
            ),
            ("forcing_frequency", "forcing angular frequency Ω, > 0"),
        ]
    }
}

/// A validated reference system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ReferenceSystem {
    /// Lorenz (1963).
    Lorenz(Lorenz),
    /// Rössler (1976).
    Rossler(Rossler),
    /// Hénon (1976).
    Henon(Henon),
    /// The logistic map.
    Logistic(Logistic),
    /// The forced Duffing oscillator.
    Duffing(Duffing),
    /// The forced linear oscillator.
    LinearOscillator(ForcedLinearOscillator),
}

/// A validated hyperplane section.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionSpec {
    /// Name of the crossing state.
    pub signal: String,
    /// Its index.
    pub index: usize,
    /// The level.
    pub value: f64,
    /// The crossing direction.
    pub direction: Direction,
    /// The plotted pair (indices).
    pub plot: [usize; 2],
    /// Largest number of crossings.
    pub points: usize,
    /// DOPRI5 settings.
    pub dopri: DopriConfig,
}

/// Validated settings of the tangent-vector estimators.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LyapunovSpec {
    /// Steps or iterations between renormalisations.
    pub renormalisation_interval: u32,
    /// The Jacobian.
    pub jacobian: JacobianSource,
}

/// A validated reference study: everything the runners need.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceStudy {
    /// The preset name.
    pub preset: &'static str,
    /// Flow, forced flow or map.
    pub kind: PresetKind,
    /// Optional title.
    pub title: Option<String>,
    /// The system with its parameters.
    pub system: ReferenceSystem,
    /// State names.
    pub state_names: &'static [&'static str],
    /// The initial state (preset defaults with the `[initial]` overrides).
    pub initial: Vec<f64>,
    /// Step and counts.
    pub clock: Clock,
    /// The hyperplane section (autonomous flows).
    pub section: Option<SectionSpec>,
    /// The Lyapunov settings.
    pub lyapunov: LyapunovSpec,
    /// Index of the state analysed by `dimension` and `embed`.
    pub signal: usize,
    /// Figure formats.
    pub formats: Vec<FigureFormat>,
    /// Decimation of the recorded trajectory (≥ 1).
    pub series_every: u64,
    /// `simulate`'s divergence bound.
    pub divergence_bound: f64,
    /// The effective study (file, defaults and `--set`s) as TOML, echoed in manifests.
    pub toml: String,
}

/// Where a reference study comes from.
#[derive(Debug, Clone, Copy)]
pub enum ReferenceSource<'a> {
    /// A preset with every default.
    Preset(&'a str),
    /// A study file's text and its name (for messages).
    File {
        /// The TOML text.
        text: &'a str,
        /// Its name, e.g. the path.
        source: &'a str,
    },
}

fn toml_error(context: &str, e: impl std::fmt::Display) -> InputError {
    InputError::invalid(context, e.to_string().trim().replace('\n', " "))
}

fn lookup<'a>(v: &'a toml::Value, path: &str) -> Option<&'a toml::Value> {
    let mut cur = v;
    for part in path.split('.') {
        cur = cur.as_table()?.get(part)?;
    }
    Some(cur)
}

fn set_path(v: &mut toml::Value, path: &str, value: toml::Value) -> Result<(), InputError> {
    let parts: Vec<&str> = path.split('.').collect();
    let mut cur = v;
    for (k, part) in parts.iter().enumerate() {
        let table = cur.as_table_mut().ok_or_else(|| InputError::UnknownKey {
            key: path.to_string(),
            hint: Some(format!("`{}` is not a table", parts[..k].join("."))),
        })?;
        if k + 1 == parts.len() {
            table.insert(part.to_string(), value);
            return Ok(());
        }
        cur = table
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(Default::default()));
    }
    Ok(())
}

impl<P: Preset> RawReferenceStudy<P> {
    /// The preset with every default (initial state and section filled in).
    pub fn defaults() -> Self {
        let mut raw = RawReferenceStudy {
            preset: P::NAME.to_string(),
            title: None,
            parameters: P::default(),
            initial: BTreeMap::new(),
            integration: P::Integration::default(),
            section: None,
            lyapunov: RawLyapunov::default(),
            analysis: RawSeriesAnalysis::default(),
            output: RawOutput::default(),
        };
        raw.complete();
        raw
    }

    /// Fills in the preset's initial state for missing names and, for autonomous flows, the
    /// section's defaults (all but the level, which follows the parameters), so that every
    /// key exists for `--set`.
    fn complete(&mut self) {
        for (name, v) in P::STATES.iter().zip(P::default_initial()) {
            self.initial.entry(name.to_string()).or_insert(*v);
        }
        if let Some(d) = P::default_section() {
            let s = self.section.get_or_insert_with(RawSection::default);
            s.signal.get_or_insert_with(|| d.signal.to_string());
            s.direction.get_or_insert_with(|| d.direction.to_string());
            s.plot
                .get_or_insert_with(|| d.plot.iter().map(|n| n.to_string()).collect());
            s.points.get_or_insert(1000);
            s.rtol.get_or_insert(1e-9);
            s.atol.get_or_insert(1e-11);
        }
    }

    /// Parses a study file, fills in the defaults and applies the `--set`s.
    fn load(text: Option<(&str, &str)>, sets: &[(String, String)]) -> Result<Self, InputError> {
        let mut raw: Self = match text {
            Some((text, source)) => {
                let mut r: Self = toml::from_str(text).map_err(|e| toml_error(source, e))?;
                if r.section.is_some() && P::default_section().is_none() {
                    return Err(InputError::invalid(
                        "section",
                        format!(
                            "only the autonomous flows (lorenz, rossler) have a [section] table; \
                             {} {}",
                            P::NAME,
                            if P::KIND == PresetKind::Map {
                                "is a map"
                            } else {
                                "is sampled stroboscopically, once per forcing period"
                            }
                        ),
                    ));
                }
                r.complete();
                r
            }
            None => Self::defaults(),
        };
        for (key, text) in sets {
            raw = raw.with_set(key, text)?;
        }
        Ok(raw)
    }

    /// Applies one `--set key=value`: the key must exist (or be one of the optional keys
    /// `title`, `section.value`), and the value must have the key's type.
    fn with_set(&self, key: &str, text: &str) -> Result<Self, InputError> {
        if key.is_empty() {
            return Err(InputError::invalid("--set", "empty key"));
        }
        let mut v = toml::Value::try_from(self).map_err(|e| toml_error("study", e))?;
        let optional = key == "title" || (key == "section.value" && P::default_section().is_some());
        if key == "preset" || (lookup(&v, key).is_none() && !optional) {
            return Err(InputError::UnknownKey {
                key: key.to_string(),
                hint: Some(format!(
                    "see `gearwhirl keys --preset {}` for the keys of this preset",
                    P::NAME
                )),
            });
        }
        set_path(&mut v, key, parse_set_value(text))?;
        let doc = toml::to_string(&v).map_err(|e| toml_error("study", e))?;
        toml::from_str(&doc).map_err(|e| toml_error(&format!("--set {key}={text}"), e))
    }

    /// Validates into a [`ReferenceStudy`].
    fn validate(&self) -> Result<ReferenceStudy, InputError> {
        let p = &self.parameters;
        p.validate()?;
        let names = P::STATES;
        let mut initial = P::default_initial().to_vec();
        for (name, &v) in &self.initial {
            let Some(i) = names.iter().position(|n| n == name) else {
                return Err(InputError::UnknownKey {
                    key: format!("initial.{name}"),
                    hint: Some(format!(
                        "state names of {} are {}",
                        P::NAME,
                        names.join(", ")
                    )),
                });
            };
            require_finite(&format!("initial.{name}"), v)?;
            initial[i] = v;
        }
        p.validate_initial(&initial)?;
        let clock = self.integration.clock(p.forcing_period())?;
        let state_index = |field: &str, name: &str| {
            names
                .iter()
                .position(|n| *n == name)
                .ok_or_else(|| InputError::UnknownKey {
                    key: format!("{field} = \"{name}\""),
                    hint: Some(format!(
                        "state names of {} are {}",
                        P::NAME,
                        names.join(", ")
                    )),
                })
        };
        let section = match (&self.section, P::default_section()) {
            (Some(s), Some(d)) => Some(validate_section(
                s,
                &d,
                p.default_section_level(),
                &state_index,
            )?),
            _ => None,
        };
        let l = &self.lyapunov;
        if l.renormalisation_interval < 1 || l.renormalisation_interval > u32::MAX as i64 {
            return Err(InputError::range(
                "lyapunov.renormalisation_interval",
                l.renormalisation_interval,
                "an integer in [1, 2^32 − 1]",
            ));
        }
        let interval = l.renormalisation_interval as u64;
        if clock.measured() % interval != 0 {
            return Err(InputError::range(
                "lyapunov.renormalisation_interval",
                interval,
                format!(
                    "a divisor of the {} measured steps or iterations ({})",
                    clock.measured(),
                    clock.measured_key()
                ),
            ));
        }
        let signal = state_index("analysis.signal", &self.analysis.signal)?;
        let mut formats = Vec::new();
        for f in &self.output.formats {
            formats.push(match f.as_str() {
                "png" => FigureFormat::Png,
                "svg" => FigureFormat::Svg,
                other => {
                    return Err(InputError::invalid(
                        "output.formats",
                        format!("unknown format `{other}`; allowed: png, svg"),
                    ))
                }
            });
        }
        if self.output.series_every == 0 {
            return Err(InputError::range("output.series_every", 0, ">= 1"));
        }
        Ok(ReferenceStudy {
            preset: P::NAME,
            kind: P::KIND,
            title: self.title.clone(),
            system: p.clone().into_system(),
            state_names: P::STATES,
            initial,
            clock,
            section,
            lyapunov: LyapunovSpec {
                renormalisation_interval: interval as u32,
                jacobian: match l.jacobian {
                    JacobianName::Analytic => JacobianSource::Analytic,
                    JacobianName::FiniteDifference => JacobianSource::FiniteDifference,
                },
            },
            signal,
            formats,
            series_every: self.output.series_every as u64,
            divergence_bound: self.integration.divergence_bound(),
            toml: toml::to_string(self).map_err(|e| toml_error("study", e))?,
        })
    }

    /// The keys with their defaults as commented TOML.
    fn keys_text() -> Result<String, InputError> {
        let raw = Self::defaults();
        let text = toml::to_string(&raw).map_err(|e| toml_error("study", e))?;
        let mut docs: BTreeMap<String, &str> = BTreeMap::new();
        for (k, d) in P::parameter_docs() {
            docs.insert(format!("parameters.{k}"), d);
        }
        for (k, d) in P::Integration::docs() {
            docs.insert(format!("integration.{k}"), d);
        }
        for (k, d) in COMMON_DOCS {
            docs.insert(k.to_string(), d);
        }
        for name in P::STATES {
            docs.insert(
                format!("initial.{name}"),
                "initial value of this state, finite",
            );
        }
        let mut out = String::new();
        let _ = writeln!(
            out,
            "# Keys of the `{}` preset with their defaults (`--set table.key=value`, or a study \
             file with preset = \"{}\").",
            P::NAME,
            P::NAME
        );
        let _ = writeln!(
            out,
            "# [initial] takes the state names {} (a missing name keeps its default).",
            P::STATES.join(", ")
        );
        if let Some(d) = P::default_section() {
            let _ = writeln!(
                out,
                "# section.value (the plane level) is optional: default {} at these parameters \
                 (plane {} = level, crossed {}).",
                raw.parameters.default_section_level(),
                d.signal,
                d.direction
            );
        }
        let mut table = String::new();
        for line in text.lines() {
            let trimmed = line.trim();
            if let Some(name) = trimmed.strip_prefix('[').and_then(|t| t.strip_suffix(']')) {
                table = name.to_string();
                let _ = writeln!(out, "{line}");
                continue;
            }
            let key = trimmed.split('=').next().unwrap_or("").trim();
            let path = if table.is_empty() {
                key.to_string()
            } else {
                format!("{table}.{key}")
            };
            match docs.get(&path) {
                Some(d) if !key.is_empty() => {
                    let _ = writeln!(out, "{line}    # {d}");
                }
                _ => {
                    let _ = writeln!(out, "{line}");
                }
            }
        }
        Ok(out)
    }
}

/// Documentation of the keys every preset shares.
const COMMON_DOCS: [(&str, &str); 12] = [
    ("preset", "the reference system"),
    (
        "lyapunov.renormalisation_interval",
        "steps (flows) or iterations (maps) between tangent renormalisations, integer >= 1 dividing the measured count",
    ),
    ("lyapunov.jacobian", "\"analytic\" or \"finite-difference\""),
    (
        "analysis.signal",
        "state analysed by `dimension` and `embed` (a state name)",
    ),
    ("output.formats", "figure formats: png, svg"),
    (
        "output.series_every",
        "write (and analyse) every n-th recorded step, integer >= 1",
    ),
    ("section.signal", "state whose level defines the plane"),
    ("section.direction", "\"rising\", \"falling\" or \"either\""),
    ("section.plot", "two state names plotted at the crossings"),
    ("section.points", "largest number of crossings recorded, integer >= 1"),
    ("section.rtol", "DOPRI5 relative tolerance of the section run"),
    ("section.atol", "DOPRI5 absolute tolerance of the section run"),
];

fn validate_section(
    s: &RawSection,
    d: &SectionDefaults,
    default_level: f64,
    state_index: &dyn Fn(&str, &str) -> Result<usize, InputError>,
) -> Result<SectionSpec, InputError> {
    let signal = s.signal.clone().unwrap_or_else(|| d.signal.to_string());
    let index = state_index("section.signal", &signal)?;
    let value = s.value.unwrap_or(default_level);
    require_finite("section.value", value)?;
    let direction = match s.direction.as_deref().unwrap_or(d.direction) {
        "rising" => Direction::Rising,
        "falling" => Direction::Falling,
        "either" => Direction::Either,
        other => {
            return Err(InputError::invalid(
                "section.direction",
                format!("unknown direction `{other}`; allowed: rising, falling, either"),
            ))
        }
    };
    let plot_names: Vec<String> = s
        .plot
        .clone()
        .unwrap_or_else(|| d.plot.iter().map(|n| n.to_string()).collect());
    if plot_names.len() != 2 {
        return Err(InputError::invalid(
            "section.plot",
            "give exactly two state names",
        ));
    }
    let plot = [
        state_index("section.plot", &plot_names[0])?,
        state_index("section.plot", &plot_names[1])?,
    ];
    let points = s.points.unwrap_or(1000);
    if !(1..=MAX_SECTION_POINTS).contains(&points) {
        return Err(InputError::range(
            "section.points",
            points,
            format!("an integer in [1, {MAX_SECTION_POINTS}]"),
        ));
    }
    let dopri = DopriConfig {
        rtol: s.rtol.unwrap_or(1e-9),
        atol: s.atol.unwrap_or(1e-11),
        // The duration decides the end; the cap only guards against a stalled step size.
        max_steps: 1_000_000_000,
        ..DopriConfig::default()
    };
    dopri
        .validate()
        .map_err(|e| InputError::invalid(format!("section.{}", e.field), e.to_string()))?;
    Ok(SectionSpec {
        signal,
        index,
        value,
        direction,
        plot,
        points: points as usize,
        dopri,
    })
}

/// Calls `$body` with the type `$P` of the named preset bound (`$name` must be a reference
/// preset; the fallback arm is unreachable for checked names).
macro_rules! with_preset {
    ($name:expr, $P:ident => $body:expr, $unknown:expr) => {
        match $name {
            "lorenz" => {
                type $P = Lorenz;
                $body
            }
            "rossler" => {
                type $P = Rossler;
                $body
            }
            "henon" => {
                type $P = Henon;
                $body
            }
            "logistic" => {
                type $P = Logistic;
                $body
            }
            "duffing" => {
                type $P = Duffing;
                $body
            }
            "linear-oscillator" => {
                type $P = ForcedLinearOscillator;
                $body
            }
            _ => $unknown,
        }
    };
}

fn unknown_preset(name: &str) -> InputError {
    InputError::invalid(
        "preset",
        format!(
            "unknown reference preset `{name}`; reference presets: {}",
            REFERENCE_PRESETS.join(", ")
        ),
    )
}

impl ReferenceStudy {
    /// Parses (a file) or builds (a preset), applies `--set key=value` overrides in order and
    /// validates. Every error names the key, the value and the allowed range.
    pub fn load(
        source: ReferenceSource<'_>,
        sets: &[(String, String)],
    ) -> Result<ReferenceStudy, InputError> {
        let (name, text) = match source {
            ReferenceSource::Preset(name) => (name.to_string(), None),
            ReferenceSource::File { text, source } => {
                let name = preset_of_toml(text).ok_or_else(|| {
                    InputError::invalid(
                        format!("{source}: preset"),
                        "missing or not a string (e.g. preset = \"lorenz\")",
                    )
                })?;
                (name, Some((text, source)))
            }
        };
        with_preset!(
            name.as_str(),
            P => RawReferenceStudy::<P>::load(text, sets)?.validate(),
            Err(unknown_preset(&name))
        )
    }

    /// The keys of a reference preset with their defaults and allowed ranges, as commented
    /// TOML (what `gearwhirl keys --preset NAME` prints).
    pub fn keys(preset: &str) -> Result<String, InputError> {
        with_preset!(preset, P => RawReferenceStudy::<P>::keys_text(), Err(unknown_preset(preset)))
    }

    /// The number of state components.
    pub fn dimension(&self) -> usize {
        self.state_names.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(preset: &str, sets: &[(&str, &str)]) -> Result<ReferenceStudy, InputError> {
        let sets: Vec<(String, String)> = sets
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        ReferenceStudy::load(ReferenceSource::Preset(preset), &sets)
    }

    fn err(preset: &str, sets: &[(&str, &str)]) -> String {
        load(preset, sets).unwrap_err().to_string()
    }

    /// Oracle: the standard parameters of reference-values §1 and the reference modules
    /// (Lorenz 10, 28, 8/3; Rössler 0.2, 0.2, 5.7; Hénon 1.4, 0.3; logistic 4; Ueda Duffing),
    /// and the documented clocks: W8's Δt = 0.01 with 1 000 transient steps; forced flows at
    /// P/100; maps 1 000 + 20 000.
    #[test]
    fn every_preset_loads_with_its_standard_parameters() {
        for name in REFERENCE_PRESETS {
            let s = load(name, &[]).unwrap();
            assert_eq!(s.preset, name);
            assert_eq!(s.initial.len(), s.state_names.len());
        }
        let l = load("lorenz", &[]).unwrap();
        assert_eq!(l.system, ReferenceSystem::Lorenz(Lorenz::default()));
        assert_eq!(
            l.clock,
            Clock::Flow {
                time_step: 0.01,
                transient_steps: 1000,
                steps: 100_000,
                steps_per_period: None
            }
        );
        let sec = l.section.as_ref().unwrap();
        assert_eq!((sec.index, sec.value), (2, 27.0));
        assert_eq!(
            load("rossler", &[]).unwrap().system,
            ReferenceSystem::Rossler(Rossler {
                a: 0.2,
                b: 0.2,
                c: 5.7
            })
        );
        assert_eq!(
            load("henon", &[]).unwrap().system,
            ReferenceSystem::Henon(Henon { a: 1.4, b: 0.3 })
        );
        assert_eq!(
            load("logistic", &[]).unwrap().system,
            ReferenceSystem::Logistic(Logistic { r: 4.0 })
        );
        let d = load("duffing", &[]).unwrap();
        assert_eq!(d.system, ReferenceSystem::Duffing(Duffing::ueda()));
        assert!(d.section.is_none());
        match d.clock {
            Clock::Flow {
                time_step,
                steps_per_period: Some(100),
                transient_steps: 10_000,
                steps: 100_000,
            } => assert_eq!(time_step, TAU / 100.0),
            other => panic!("{other:?}"),
        }
        assert_eq!(
            load("henon", &[]).unwrap().clock,
            Clock::Map {
                transient_iterations: 1000,
                iterations: 20_000
            }
        );
    }

    /// `--set` reaches parameters, initial states, integration and section keys; the section
    /// level follows ρ unless set.
    #[test]
    fn sets_apply() {
        let s = load(
            "lorenz",
            &[
                ("parameters.rho", "20"),
                ("initial.z", "5"),
                ("integration.duration", "10000"),
                ("lyapunov.renormalisation_interval", "10"),
                ("analysis.signal", "z"),
            ],
        )
        .unwrap();
        assert_eq!(
            s.system,
            ReferenceSystem::Lorenz(Lorenz {
                rho: 20.0,
                ..Lorenz::default()
            })
        );
        assert_eq!(s.initial, vec![1.0, 1.0, 5.0]);
        assert_eq!(s.clock.measured(), 1_000_000);
        assert_eq!(s.lyapunov.renormalisation_interval, 10);
        assert_eq!(s.signal, 2);
        assert_eq!(s.section.as_ref().unwrap().value, 19.0);
        let s = load("lorenz", &[("section.value", "3.5")]).unwrap();
        assert_eq!(s.section.unwrap().value, 3.5);
        let s = load("duffing", &[("parameters.omega", "1.2")]).unwrap();
        match s.clock {
            Clock::Flow { time_step, .. } => assert_eq!(time_step, TAU / 1.2 / 100.0),
            other => panic!("{other:?}"),
        }
    }

    /// Bad input names the key, the value and the allowed range.
    #[test]
    fn bad_inputs_name_the_key_and_the_range() {
        type Case<'a> = (&'a str, &'a [(&'a str, &'a str)], &'a [&'a str]);
        let cases: [Case; 14] = [
            (
                "lorenz",
                &[("parameters.sigmaa", "1")],
                &["parameters.sigmaa", "keys --preset lorenz"],
            ),
            (
                "lorenz",
                &[("parameters.sigma", "nan")],
                &["parameters.sigma", "NaN", "finite"],
            ),
            (
                "lorenz",
                &[("integration.time_step", "0")],
                &["integration.time_step", "> 0"],
            ),
            (
                "lorenz",
                &[("integration.time_step", "-0.01")],
                &["integration.time_step", "> 0"],
            ),
            (
                "lorenz",
                &[("integration.duration", "10.005")],
                &["integration.duration", "whole multiple"],
            ),
            (
                "lorenz",
                &[("integration.transient_time", "-1")],
                &["integration.transient_time", ">= 0"],
            ),
            ("lorenz", &[("initial.w", "1")], &["initial.w"]),
            (
                "lorenz",
                &[("section.direction", "up")],
                &["section.direction", "rising"],
            ),
            (
                "lorenz",
                &[("lyapunov.renormalisation_interval", "0")],
                &["lyapunov.renormalisation_interval", "[1,"],
            ),
            (
                "lorenz",
                &[("lyapunov.renormalisation_interval", "3")],
                &["lyapunov.renormalisation_interval", "divisor"],
            ),
            (
                "logistic",
                &[("parameters.r", "4.5")],
                &["parameters.r", "(0, 4]"],
            ),
            (
                "henon",
                &[("integration.iterations", "0")],
                &["integration.iterations", ">= 1"],
            ),
            ("duffing", &[("section.value", "1")], &["section.value"]),
            (
                "linear-oscillator",
                &[("parameters.natural_frequency", "0")],
                &["parameters.natural_frequency", "> 0"],
            ),
        ];
        for (preset, sets, needles) in cases {
            let e = err(preset, sets);
            for n in needles {
                assert!(e.contains(n), "{preset} {sets:?}: `{e}` lacks `{n}`");
            }
        }
        let e = err("lorenz", &[("integration.duration", "\"long\"")]);
        assert!(e.contains("--set integration.duration"), "{e}");
        assert!(err("pendulum", &[]).contains("unknown reference preset"));
    }

    /// Study files use the same schema: unknown keys are rejected by serde with their name,
    /// missing tables take the defaults, `[section]` is refused for a forced flow.
    #[test]
    fn study_files_use_the_same_schema() {
        let file = |text: &str| {
            ReferenceStudy::load(
                ReferenceSource::File {
                    text,
                    source: "s.toml",
                },
                &[],
            )
        };
        let s = file("preset = \"lorenz\"\n[parameters]\nrho = 24.0\n[initial]\nx = 2.0\n[section]\ndirection = \"rising\"\n")
            .unwrap();
        assert_eq!(s.initial, vec![2.0, 1.0, 1.0]);
        let sec = s.section.unwrap();
        assert_eq!((sec.value, sec.direction), (23.0, Direction::Rising));
        let e = file("preset = \"lorenz\"\n[integration]\nstep = 0.01\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `step`"), "{e}");
        let e = file("preset = \"duffing\"\n[section]\nsignal = \"x\"\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("section") && e.contains("stroboscopic"), "{e}");
        let e = file("[parameters]\nrho = 1\n").unwrap_err().to_string();
        assert!(e.contains("preset"), "{e}");
    }

    /// The keys listing is valid TOML that loads back to exactly the defaults, and every key
    /// carries a comment with its meaning and range.
    #[test]
    fn keys_listing_round_trips() {
        for name in REFERENCE_PRESETS {
            let text = ReferenceStudy::keys(name).unwrap();
            let s = ReferenceStudy::load(
                ReferenceSource::File {
                    text: &text,
                    source: "keys",
                },
                &[],
            )
            .unwrap();
            assert_eq!(s, load(name, &[]).unwrap(), "{name}");
            for line in text.lines() {
                let t = line.trim();
                if t.is_empty() || t.starts_with('#') || t.starts_with('[') {
                    continue;
                }
                assert!(line.contains("    # "), "{name}: undocumented key `{line}`");
            }
        }
    }
}
