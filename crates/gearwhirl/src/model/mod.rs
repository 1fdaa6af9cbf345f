//! Physical models: bearing force laws and the assembled rotor systems.
//!
//! The seed-000 system comes in two sizes that share [`RotorModel`]: the 9-DOF
//! [`water_gear_rotor::WaterGearRotor`] (default, variants V1 and V4 as options) and the
//! 15-DOF [`water_gear_rotor_extended::WaterGearRotorExtended`] (variants V2 and V3). Their
//! first nine coordinates (`x_b, y_b, x_j, y_j, x_r, y_r, x_g, y_g, q`) have the same indices,
//! so outputs and figures are written once for both.

pub mod backlash_gear_pair;
pub mod bearing;
pub mod water_gear_rotor;
pub mod water_gear_rotor_extended;

use crate::error::InputError;
use crate::system::DynamicalSystem;
use water_gear_rotor::{Groups, Options, Parameters, WaterGearRotor};
use water_gear_rotor_extended::{ExtendedVariants, WaterGearRotorExtended};

/// The common face of the seed-000 models, for generic drivers (CLI, sweeps).
pub trait RotorModel<const N: usize>: DynamicalSystem<N> + Send + Sync + Sized {
    /// Names of the `N` states (data-file column names).
    fn state_names() -> &'static [&'static str; N];
    /// Builds the model at speed ratio `s`.
    fn build(p: &Parameters, o: &Options, v: ExtendedVariants, s: f64) -> Result<Self, InputError>;
    /// The dimensionless groups in use.
    fn groups(&self) -> &Groups;
    /// The spec §11 initial state.
    fn default_initial_state(&self) -> [f64; N];
    /// The largest film eccentricity ratio of a state (must stay < 1).
    fn max_eccentricity(x: &[f64; N]) -> f64;
    /// The time-averaged inputs for a static equilibrium: no unbalance, mean mesh stiffness,
    /// no transmission error.
    fn static_inputs(&self) -> Self::Inputs;
    /// A starting point for the static-equilibrium Newton iteration: the default state with
    /// the mesh wound up to carry the preload (q = β + f̂₀/κ_m), outside the backlash dead zone
    /// where the mesh Jacobian vanishes.
    fn equilibrium_guess(&self) -> [f64; N];
}

/// The static inputs of the seed-000 models.
const STATIC_FORCING: water_gear_rotor::Forcing = water_gear_rotor::Forcing {
    cos_spin: 0.0,
    sin_spin: 0.0,
    mesh_factor: 1.0,
    error: 0.0,
    error_rate: 0.0,
};

impl RotorModel<{ water_gear_rotor::STATES }> for WaterGearRotor {
    fn state_names() -> &'static [&'static str; water_gear_rotor::STATES] {
        &water_gear_rotor::STATE_NAMES
    }
    fn build(
        p: &Parameters,
        o: &Options,
        _v: ExtendedVariants,
        s: f64,
    ) -> Result<Self, InputError> {
        WaterGearRotor::new(p, o, s)
    }
    fn groups(&self) -> &Groups {
        WaterGearRotor::groups(self)
    }
    fn default_initial_state(&self) -> [f64; water_gear_rotor::STATES] {
        WaterGearRotor::default_initial_state(self)
    }
    fn max_eccentricity(x: &[f64; water_gear_rotor::STATES]) -> f64 {
        WaterGearRotor::eccentricity_ratio(x)
    }
    fn equilibrium_guess(&self) -> [f64; water_gear_rotor::STATES] {
        let mut x = WaterGearRotor::default_initial_state(self);
        x[water_gear_rotor::index::Q] = self.frozen_wind_up();
        x
    }
    fn static_inputs(&self) -> water_gear_rotor::Forcing {
        STATIC_FORCING
    }
}

impl RotorModel<{ water_gear_rotor_extended::EXTENDED_STATES }> for WaterGearRotorExtended {
    fn state_names() -> &'static [&'static str; water_gear_rotor_extended::EXTENDED_STATES] {
        &water_gear_rotor_extended::EXTENDED_STATE_NAMES
    }
    fn build(p: &Parameters, o: &Options, v: ExtendedVariants, s: f64) -> Result<Self, InputError> {
        WaterGearRotorExtended::new(p, o, v, s)
    }
    fn groups(&self) -> &Groups {
        WaterGearRotorExtended::groups(self)
    }
    fn default_initial_state(&self) -> [f64; water_gear_rotor_extended::EXTENDED_STATES] {
        WaterGearRotorExtended::default_initial_state(self)
    }
    fn max_eccentricity(x: &[f64; water_gear_rotor_extended::EXTENDED_STATES]) -> f64 {
        let (a, b) = WaterGearRotorExtended::eccentricity_ratios(x);
        a.max(b)
    }
    fn equilibrium_guess(&self) -> [f64; water_gear_rotor_extended::EXTENDED_STATES] {
        let mut x = WaterGearRotorExtended::default_initial_state(self);
        x[water_gear_rotor_extended::ext_index::Q] = self.frozen_wind_up();
        x
    }
    fn static_inputs(&self) -> water_gear_rotor::Forcing {
        STATIC_FORCING
    }
}
