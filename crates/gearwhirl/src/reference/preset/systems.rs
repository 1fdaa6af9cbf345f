//! The six reference systems as presets: names, kinds, state names, initial states,
//! default sections and the validation of their `[parameters]`.

use super::{
    FlowIntegration, ForcedIntegration, IntegrationTable, MapIntegration, PresetKind,
    ReferenceSystem,
};
use crate::error::{require_finite, require_non_negative, require_positive, InputError};
use crate::reference::{Duffing, ForcedLinearOscillator, Henon, Logistic, Lorenz, Rossler};
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::f64::consts::TAU;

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
