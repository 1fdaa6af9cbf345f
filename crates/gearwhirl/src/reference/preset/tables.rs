//! The `[integration]`, `[section]`, `[lyapunov]` and `[analysis]` tables of reference
//! studies, and their validation into the run's [`Clock`] and [`SectionSpec`].

use super::{Clock, SectionDefaults, SectionSpec};
use crate::error::{require_finite, require_positive, InputError};
use crate::integrate::dopri::DopriConfig;
use crate::integrate::events::Direction;
use serde::{Deserialize, Serialize};

/// Largest number of steps (or iterations) of one run: beyond 2⁵³ the step counter and the
/// clock `n·Δt` stop being exact.
const MAX_STEPS: f64 = 9_007_199_254_740_992.0;

/// Relative tolerance with which a time must be a whole number of time steps (rounding of
/// the quotient; a user's `duration = 10.005` with `time_step = 0.01` is off by 0.5).
const WHOLE_STEPS_TOLERANCE: f64 = 1e-9;

/// Largest number of crossings a hyperplane section records.
const MAX_SECTION_POINTS: i64 = 10_000_000;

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

/// Converts an `[integration]` table into the run's clock.
pub trait IntegrationTable {
    /// The validated clock; `forcing_period` is the system's period (forced flows).
    fn clock(&self, forcing_period: Option<f64>) -> Result<Clock, InputError>;
    /// The divergence bound of `simulate`.
    fn divergence_bound(&self) -> f64;
    /// One-line documentation of each key.
    fn docs() -> &'static [(&'static str, &'static str)];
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

/// Documentation of the keys every preset shares.
pub(super) const COMMON_DOCS: [(&str, &str); 12] = [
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

pub(super) fn validate_section(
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
