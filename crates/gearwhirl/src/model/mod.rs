//! Physical models: bearing force laws and the assembled rotor systems.
pub mod bearing;
pub mod water_gear_rotor;
pub mod water_gear_rotor_extended;
