//! Physical models: fluid-film bearing force laws ([`bearing`]).

pub mod bearing;
