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

mod systems;
mod tables;
#[cfg(test)]
mod tests;

pub use systems::{Preset, SectionDefaults};
pub use tables::{
    FlowIntegration, ForcedIntegration, IntegrationTable, JacobianName, MapIntegration,
    RawLyapunov, RawSection, RawSeriesAnalysis,
};

use super::{Duffing, ForcedLinearOscillator, Henon, Logistic, Lorenz, Rossler};
use crate::analysis::lyapunov::JacobianSource;
use crate::config::{parse_set_value, FigureFormat, RawOutput};
use crate::error::{require_finite, InputError};
use crate::integrate::dopri::DopriConfig;
use crate::integrate::events::Direction;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use tables::{validate_section, COMMON_DOCS};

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
