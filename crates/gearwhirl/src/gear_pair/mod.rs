//! Analyses of the seed-001 backlash gear pair (`preset = "backlash-gear-pair"`): dynamic runs
//! under Newmark with tooth-contact statistics, frequency–amplitude sweeps with continuation
//! ([`run`]), linear stability and the oil-whirl onset ([`whirl`]), and the family's study file
//! ([`study`]). The model itself is [`crate::model::backlash_gear_pair`].

pub mod chaos;
pub mod run;
pub mod studies;
pub mod study;
pub mod whirl;
