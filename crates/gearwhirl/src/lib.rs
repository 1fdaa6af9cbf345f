//! # gearwhirl
//!
//! Nonlinear dynamics of geared rotor–journal-bearing systems: fluid-film bearing force
//! laws, gear meshes with backlash, rotor models, integrators with error control, and the
//! analyses (Poincaré sections, bifurcation diagrams, spectra) that characterise them.
//!
//! The library keeps three roles apart (see `DESIGN.md`): a *system* says what evolves
//! ([`system::DynamicalSystem`]), a *method* says how it is advanced ([`integrate`]), and a
//! *result* says what came out (in [`analysis`]).

pub mod analysis;
pub mod autodiff;
pub mod config;
pub mod error;
pub mod family;
pub mod gear_pair;
pub mod integrate;
pub mod io;
pub mod limits;
pub mod model;
pub mod reference;
pub mod runner;
pub mod second_order;
pub mod system;
