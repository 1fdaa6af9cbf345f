//! The *result* role: analyses of trajectories and of families of trajectories.
pub mod bifurcation;
pub mod equilibrium;
pub mod response;
pub mod spectrum;
pub mod timeseries;
