//! Physical models: bearing force laws and the assembled rotor systems.
//!
//! The seed-000 system comes in four state layouts that share [`RotorModel`]: the 9-DOF
//! [`water_gear_rotor::WaterGearRotor`] (default, variants V1 and V4 as options) and, in
//! [`water_gear_rotor_extended`], the 11-DOF [`PinionRotor`] (V2), the 13-DOF
//! [`TwoStationRotor`] (V3) and the 15-DOF [`WaterGearRotorExtended`] (V2 + V3); a study picks
//! one with [`water_gear_rotor_extended::ExtendedVariants::layout`]. All are compositions of
//! the [`rotor_components`]. Their first nine coordinates
//! (`x_b, y_b, x_j, y_j, x_r, y_r, x_g, y_g, q`) have the same indices, so outputs and figures
//! are written once for all.

pub mod backlash_gear_pair;
pub mod bearing;
pub mod rotor_components;
pub mod water_gear_rotor;
pub mod water_gear_rotor_extended;

use crate::error::InputError;
use crate::family::{Body, ModelFamily, SweepableParameter};
use water_gear_rotor::{Groups, Options, Parameters, WaterGearRotor};
use water_gear_rotor_extended::{
    ExtendedVariants, PinionRotor, TwoStationRotor, WaterGearRotorExtended,
};

/// The common face of the seed-000 models, for generic drivers (CLI, sweeps): the family
/// metadata ([`ModelFamily`]) plus how a seed-000 study builds the model.
pub trait RotorModel<const N: usize>: ModelFamily<N> {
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
        Self::eccentricity_ratio(x)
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

/// The [`RotorModel`] of an extended layout (`$model`, `$n` states).
macro_rules! extended_rotor_model {
    ($model:ty, $n:expr) => {
        impl RotorModel<{ $n }> for $model {
            /// Builds the layout; the study's variants must be this layout's (else an error
            /// naming `model.pinion` / `model.stations`).
            fn build(
                p: &Parameters,
                o: &Options,
                v: ExtendedVariants,
                s: f64,
            ) -> Result<Self, InputError> {
                let own = <$model>::new(p, o, s)?;
                if v != own.variants() {
                    return Err(InputError::invalid(
                        "model.pinion / model.stations",
                        format!(
                            "the variants {v:?} need the {:?} layout, not the {} of {:?}",
                            v.layout(),
                            stringify!($model),
                            own.variants().layout()
                        ),
                    ));
                }
                Ok(own)
            }
            fn groups(&self) -> &Groups {
                <$model>::groups(self)
            }
            fn default_initial_state(&self) -> [f64; $n] {
                <$model>::default_initial_state(self)
            }
            fn max_eccentricity(x: &[f64; $n]) -> f64 {
                <$model>::max_eccentricity(x)
            }
            fn equilibrium_guess(&self) -> [f64; $n] {
                let mut x = <$model>::default_initial_state(self);
                x[water_gear_rotor::index::Q] = self.frozen_wind_up();
                x
            }
            fn static_inputs(&self) -> water_gear_rotor::Forcing {
                STATIC_FORCING
            }
        }
    };
}

extended_rotor_model!(PinionRotor, water_gear_rotor_extended::PINION_STATES);
extended_rotor_model!(
    TwoStationRotor,
    water_gear_rotor_extended::TWO_STATION_STATES
);
extended_rotor_model!(
    WaterGearRotorExtended,
    water_gear_rotor_extended::EXTENDED_STATES
);

/// The bodies of the seed-000 models (the first eight coordinates are shared by every layout).
const ROTOR_BODIES: [Body; 4] = [
    Body {
        name: "bearing centre B",
        x: 0,
        y: 1,
        x_label: "x_b / C",
        y_label: "y_b / C",
    },
    Body {
        name: "journal J",
        x: 2,
        y: 3,
        x_label: "x_j / C",
        y_label: "y_j / C",
    },
    Body {
        name: "rotor centre R",
        x: 4,
        y: 5,
        x_label: "x_r / C",
        y_label: "y_r / C",
    },
    Body {
        name: "gear centre G",
        x: 6,
        y: 7,
        x_label: "x_g / C",
        y_label: "y_g / C",
    },
];

/// The six signals of a seed-000 run's `poincare` object.
const ROTOR_SECTION_SIGNALS: [(&str, usize); 6] = [
    ("x_b", 0),
    ("y_b", 1),
    ("x_g", 6),
    ("y_g", 7),
    ("x_r", 4),
    ("y_r", 5),
];

/// Sweep points of the seed-000 models are classified on x_b, x_r, x_g.
const ROTOR_CLASS_COMPONENTS: [usize; 3] = [0, 4, 6];

/// The seed-000 sweep parameters (`crate::config::SweepParameter` parses them; any numeric
/// study key is also accepted by its dotted path).
const ROTOR_SWEEP_PARAMETERS: [SweepableParameter; 3] = [
    SweepableParameter {
        key: "s",
        label: "speed ratio s = ω/ω_n",
        unit: "1",
    },
    SweepableParameter {
        key: "xi",
        label: "rotor damping ratio ξ (xi_b, xi_j, xi_g, xi_m for the other bodies and the mesh)",
        unit: "1",
    },
    SweepableParameter {
        key: "<dotted key>",
        label: "any numeric study key, e.g. parameters.mesh_stiffness_n_per_m",
        unit: "the key's unit",
    },
];

macro_rules! rotor_family {
    ($model:ty, $n:expr, $names:expr) => {
        impl ModelFamily<{ $n }> for $model {
            const PRESET: &'static str = "water-gear-rotor";
            fn state_names() -> &'static [&'static str; $n] {
                &$names
            }
            fn bodies() -> &'static [Body] {
                &ROTOR_BODIES
            }
            fn section_signals() -> &'static [(&'static str, usize)] {
                &ROTOR_SECTION_SIGNALS
            }
            fn classification_components() -> &'static [usize] {
                &ROTOR_CLASS_COMPONENTS
            }
            fn sweep_parameters() -> &'static [SweepableParameter] {
                &ROTOR_SWEEP_PARAMETERS
            }
            fn initial_state(&self) -> [f64; $n] {
                <$model>::default_initial_state(self)
            }
            fn summary(&self, x: &[f64; $n]) -> serde_json::Value {
                let g = <$model>::groups(self);
                serde_json::json!({
                    "speed_ratio": g.speed_ratio,
                    "spin_rad_s": g.spin_rad_s,
                    "reynolds": g.reynolds,
                    "turbulence_factor": g.turbulence_factor,
                    "model_states": $n,
                    "max_eccentricity_ratio": <Self as RotorModel<{ $n }>>::max_eccentricity(x),
                })
            }
        }
    };
}

rotor_family!(
    WaterGearRotor,
    water_gear_rotor::STATES,
    water_gear_rotor::STATE_NAMES
);
rotor_family!(
    PinionRotor,
    water_gear_rotor_extended::PINION_STATES,
    water_gear_rotor_extended::PINION_STATE_NAMES
);
rotor_family!(
    TwoStationRotor,
    water_gear_rotor_extended::TWO_STATION_STATES,
    water_gear_rotor_extended::TWO_STATION_STATE_NAMES
);
rotor_family!(
    WaterGearRotorExtended,
    water_gear_rotor_extended::EXTENDED_STATES,
    water_gear_rotor_extended::EXTENDED_STATE_NAMES
);
