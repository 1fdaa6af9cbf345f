//! The *result* role: analyses of trajectories and of families of trajectories.
pub mod bifurcation;
pub mod classify;
pub mod equilibrium;
pub mod lyapunov;
pub mod response;
pub mod section;
pub mod spectrum;
pub mod stability;
pub mod timeseries;
