//! The computations behind the gear-pair study analyses, as library functions: the command
//! line (and any later binding) only formats and draws what these return.
//!
//! - [`equilibrium_grid`]: quasistatic equilibria over speed × torque, continuation in speed at
//!   each torque (spec §6);
//! - [`wedging_study`]: the equilibrium (and optionally the dynamic contact fractions) against a
//!   gear-bearing shift along the centre line and the torque (spec §8.1);
//! - [`whirl_onsets`]: the whirl onset at each of several torques ([`super::whirl::whirl_onset`]).

use super::run::{run_point, Start};
use super::study::GearPairStudy;
use super::whirl::{whirl_onset, StabilityError, WhirlOnset};
use crate::error::InputError;
use crate::model::backlash_gear_pair::equilibrium::{
    quasistatic_equilibrium, EquilibriumError, Quasistatic,
};
use crate::model::backlash_gear_pair::{BacklashGearPair, DOF};

/// One equilibrium of a grid or a wedging study: the model there and the solve's outcome.
#[derive(Debug, Clone)]
pub struct EquilibriumPoint {
    /// The model at this point (its operating point and parameters).
    pub model: BacklashGearPair,
    /// The equilibrium, or why the solve failed (the sweep goes on from the last good point).
    pub result: Result<Quasistatic, EquilibriumError>,
}

/// Equilibria over `speeds_rpm` at each of `torques_nm` (outer index: torque), each speed
/// starting from the previous converged one.
///
/// # Errors
/// A speed or torque that makes the model invalid (the error names the field).
pub fn equilibrium_grid(
    study: &GearPairStudy,
    speeds_rpm: &[f64],
    torques_nm: &[f64],
) -> Result<Vec<Vec<EquilibriumPoint>>, InputError> {
    let settings = study.equilibrium_settings();
    torques_nm
        .iter()
        .map(|&t| {
            let mut s = study.clone();
            s.operating.input_torque_nm = t;
            let base = s.model()?;
            let mut guess: Option<[f64; DOF]> = None;
            speeds_rpm
                .iter()
                .map(|&rpm| {
                    let mut op = *base.operating();
                    op.pinion_speed_rpm = rpm;
                    let model = base.with_operating(op)?;
                    let result = quasistatic_equilibrium(&model, guess, &settings);
                    guess = result.as_ref().ok().map(|e| e.q);
                    Ok(EquilibriumPoint { model, result })
                })
                .collect()
        })
        .collect()
}

/// One point of the wedging study.
#[derive(Debug, Clone)]
pub struct WedgingPoint {
    /// The gear-bearing shift s_x^g \[m\].
    pub shift_m: f64,
    /// The equilibrium there (`Err` for an invalid shift: the message names the field).
    pub equilibrium: Result<EquilibriumPoint, InputError>,
    /// The time fraction of wedging in a dynamic run from the equilibrium (when asked and the
    /// run succeeded).
    pub wedging_fraction: Option<f64>,
}

/// The wedging study: at each torque (outer index), the equilibrium over the gear-bearing
/// shifts (continuation in shift), and with `dynamic` a Newmark run from each equilibrium with
/// the study's `[newmark]` settings for the contact fractions.
///
/// # Errors
/// Invalid `[newmark]` settings.
pub fn wedging_study(
    study: &GearPairStudy,
    shifts_m: &[f64],
    torques_nm: &[f64],
    dynamic: bool,
) -> Result<Vec<Vec<WedgingPoint>>, InputError> {
    let settings = study.equilibrium_settings();
    let run = study.run_settings()?;
    Ok(torques_nm
        .iter()
        .map(|&t| {
            let mut guess: Option<[f64; DOF]> = None;
            shifts_m
                .iter()
                .map(|&sx| {
                    let mut s = study.clone();
                    s.operating.input_torque_nm = t;
                    s.parameters.gear_bearing_shift_x_m = sx;
                    let equilibrium = s.model().map(|model| {
                        let result = quasistatic_equilibrium(&model, guess, &settings);
                        guess = result.as_ref().ok().map(|e| e.q);
                        EquilibriumPoint { model, result }
                    });
                    let wedging_fraction = match (&equilibrium, dynamic) {
                        (
                            Ok(EquilibriumPoint {
                                model,
                                result: Ok(e),
                            }),
                            true,
                        ) => run_point(
                            model,
                            Start::State {
                                q: e.q,
                                v: [0.0; DOF],
                            },
                            &run,
                        )
                        .ok()
                        .filter(|r| r.status.is_ok())
                        .map(|r| r.statistics.wedging_fraction),
                        _ => None,
                    };
                    WedgingPoint {
                        shift_m: sx,
                        equilibrium,
                        wedging_fraction,
                    }
                })
                .collect()
        })
        .collect())
}

/// The whirl onset at each torque, searched over the study's `[stability]` range.
///
/// # Errors
/// A torque that makes the model invalid, or a failed equilibrium/eigenvalue computation
/// during the search (named with its speed).
pub fn whirl_onsets(
    study: &GearPairStudy,
    torques_nm: &[f64],
) -> Result<Vec<WhirlOnset>, StabilityError> {
    let st = &study.stability;
    torques_nm
        .iter()
        .map(|&t| {
            let mut s = study.clone();
            s.operating.input_torque_nm = t;
            let m = s.model().map_err(|e| StabilityError::Equilibrium {
                speed_rpm: s.operating.pinion_speed_rpm,
                source: EquilibriumError::Input(e),
            })?;
            whirl_onset(
                &m,
                st.lower_rpm,
                st.upper_rpm,
                st.grid_points,
                st.tolerance_rpm,
                &study.equilibrium_settings(),
            )
        })
        .collect()
}
