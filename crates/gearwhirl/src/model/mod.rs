//! Physical models: bearing force laws and the assembled rotor systems.
//!
//! The seed-000 system comes in two sizes that share [`RotorModel`]: the 9-DOF
//! [`water_gear_rotor::WaterGearRotor`] (default, variants V1 and V4 as options) and the
//! 15-DOF [`water_gear_rotor_extended::WaterGearRotorExtended`] (variants V2 and V3). Their
//! first nine coordinates (`x_b, y_b, x_j, y_j, x_r, y_r, x_g, y_g, q`) have the same indices,
//! so outputs and figures are written once for both.

pub mod bearing;
pub mod water_gear_rotor;
pub mod water_gear_rotor_extended;

use crate::error::InputError;
use crate::system::DynamicalSystem;
use water_gear_rotor::{Groups, Options, Parameters, WaterGearRotor};
use water_gear_rotor_extended::{ExtendedVariants, WaterGearRotorExtended};

/// The common face of the seed-000 models, for generic drivers (CLI, sweeps).
pub trait RotorModel<const N: usize>: DynamicalSystem<N> + Sync + Sized {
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
}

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
}
