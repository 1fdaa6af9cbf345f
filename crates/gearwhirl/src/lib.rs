//! # gearwhirl
//!
//! Nonlinear dynamics of geared rotor–journal-bearing systems: fluid-film bearing force
//! laws, gear meshes with backlash, rotor models, integrators with error control, and the
//! analyses (Poincaré sections, bifurcation diagrams, spectra) that characterise them.
//!
//! The library keeps three roles apart (see `DESIGN.md`): a *system* says what evolves
//! ([`system::DynamicalSystem`]), a *method* says how it is advanced ([`integrate`]), and a
//! *result* says what came out (in [`analysis`]).

/// The *result* role: analyses of trajectories, sections and signals (spectra so far).
pub mod analysis;
pub mod integrate;
pub mod reference;
pub mod system;
