//! Quasistatic equilibrium of the backlash gear pair by Newton iteration (spec §6).
//!
//! Unknowns z = [x_p, y_p, θ_p, x_g, y_g] with θ_g ≡ 0 (this removes the rigid torsional mode
//! when both wheels are torque driven, κ_p = κ_g = 0), or all six coordinates when a torsional
//! support is stiff (κ_p > 0 or κ_g > 0). Velocities are zero. The residual is the model
//! force R(z) = F_bc(q, 0) + F_m(q, 0) + F_s − K q on those rows; with balanced torques the
//! dropped gear torsion row is then satisfied automatically (tested). By default the mesh
//! uses the mean stiffness k_d = k_b = k̄ and the mean transmission error e₀
//! ([`BacklashGearPair::static_inputs`]; the rectangular wave never takes the value k̄, so no
//! time instant would do); with `mean_stiffness = false` it uses the stiffness at
//! `time_s` instead (a chosen mesh phase; unbalance and ė still off).
//!
//! Newton step Δz = K_T⁻¹ R (the Jacobian of R is −K_T, from the model's tangent), solved by
//! nalgebra LU on a fixed 6 × 6 matrix (the fixed θ_g row is the identity when only five
//! unknowns are solved). The step is scaled so that no journal moves more than 0.2C, then
//! each journal is projected back to ε ≤ 0.98. Converged when |Δx| < 10⁻⁹C for every
//! translation and |Δθ| < 10⁻¹² rad for every rotation of the last full step.

use super::mesh::{ContactState, MeshState};
use super::{BacklashGearPair, DOF, TG, TP, XG, XP, YG, YP};
use crate::error::InputError;
use crate::second_order::SecondOrderSystem;
use nalgebra::{SMatrix, SVector};

/// Settings of the quasistatic Newton solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquilibriumSettings {
    /// Largest number of Newton iterations.
    pub max_iterations: usize,
    /// Convergence on translations: |Δx| < this × C \[-\] (spec §6: 10⁻⁹).
    pub position_tolerance_c: f64,
    /// Convergence on rotations: |Δθ| < this \[rad\] (spec §6: 10⁻¹²).
    pub rotation_tolerance_rad: f64,
    /// Largest journal step per iteration, in units of C (spec §6: 0.2).
    pub max_journal_step_c: f64,
    /// Journals are projected back to ε ≤ this after each step (spec §6: 0.98).
    pub max_eccentricity: f64,
    /// Use the mean stiffness k̄ on both flanks (default true); else the stiffness at
    /// `time_s`.
    pub mean_stiffness: bool,
    /// Time whose mesh phase sets the stiffness when `mean_stiffness` is false \[s\].
    pub time_s: f64,
}

impl Default for EquilibriumSettings {
    fn default() -> Self {
        EquilibriumSettings {
            max_iterations: 50,
            position_tolerance_c: 1e-9,
            rotation_tolerance_rad: 1e-12,
            max_journal_step_c: 0.2,
            max_eccentricity: 0.98,
            mean_stiffness: true,
            time_s: 0.0,
        }
    }
}

/// Most Newton step sizes kept in [`Quasistatic::step_history`].
pub const STEP_HISTORY: usize = 16;

/// The equilibrium of one journal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JournalEquilibrium {
    /// Eccentricity ratio ε = |(x, y)|/C.
    pub eccentricity_ratio: f64,
    /// Attitude angle \[deg\]: from the load the film carries (W = −F_bc) to the
    /// eccentricity vector, positive in the journal's sense of rotation, in (−180, 180].
    /// Ocvirk: tan φ = π√(1 − ε²)/(4ε).
    pub attitude_angle_deg: f64,
    /// Journal displacement x along e₁ \[m\].
    pub x_m: f64,
    /// Journal displacement y along e₂ \[m\].
    pub y_m: f64,
}

/// A converged quasistatic equilibrium.
#[derive(Debug, Clone, PartialEq)]
pub struct Quasistatic {
    /// The coordinates q \[m, rad\] (velocities are zero).
    pub q: [f64; DOF],
    /// Newton iterations used.
    pub iterations: usize,
    /// Max-norm of the residual rows at `q` \[N or N·m\] (the dropped θ_g row included).
    pub residual_norm: f64,
    /// Max-norm of each Newton step in units of C (translations) for the first
    /// [`STEP_HISTORY`] iterations (0 beyond `iterations`).
    pub step_history: [f64; STEP_HISTORY],
    /// Pinion journal.
    pub pinion: JournalEquilibrium,
    /// Gear journal.
    pub gear: JournalEquilibrium,
    /// Operating centre-distance change Δ_x = (s_x^g + x_g) − (s_x^p + x_p) \[m\].
    pub centre_distance_change_m: f64,
    /// Assembled backlash b₀ (journals centred) \[m\].
    pub assembled_backlash_m: f64,
    /// Effective backlash b_eff at the equilibrium \[m\].
    pub effective_backlash_m: f64,
    /// Both flanks in contact (spec §3.4).
    pub wedged: bool,
    /// Static transmission error: the drive-line deflection δ_d at the equilibrium \[m\]
    /// (F_st/k̄ when only the drive flanks carry the load).
    pub static_transmission_error_m: f64,
    /// The mesh state at the equilibrium.
    pub mesh: MeshState,
}

/// Why a quasistatic solve failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EquilibriumError {
    /// Newton did not meet the step tolerances.
    #[error(
        "quasistatic equilibrium not converged after {iterations} iterations: residual \
         {residual:.3e} (N or N m), last journal step {last_step_c:.3e} C"
    )]
    NotConverged {
        /// Iterations used.
        iterations: usize,
        /// Max-norm of the residual at the last iterate.
        residual: f64,
        /// Last journal step in units of C.
        last_step_c: f64,
    },
    /// The torsion rows are singular: the teeth float in the backlash (no flank in contact)
    /// with no torsional support, e.g. at zero torque.
    #[error(
        "singular torsion equation at iteration {iteration}: no flank in contact (torque \
         {torque_nm} N m) and no torsional support"
    )]
    SingularTorsion {
        /// Iteration at which it happened.
        iteration: usize,
        /// Input torque \[N·m\].
        torque_nm: f64,
    },
    /// The Newton matrix is singular for another reason.
    #[error("singular Newton matrix at iteration {iteration}")]
    SingularJacobian {
        /// Iteration at which it happened.
        iteration: usize,
    },
    /// A non-finite residual or step.
    #[error("non-finite residual or step at iteration {iteration}")]
    NonFinite {
        /// Iteration at which it happened.
        iteration: usize,
    },
    /// The model could not be built at this point of a sweep.
    #[error("invalid input: {0}")]
    Input(#[from] InputError),
}

/// Whether the θ_g row is solved (some torsional support is stiff).
fn solves_gear_rotation(model: &BacklashGearPair) -> bool {
    let p = model.parameters();
    p.pinion_torsional_stiffness_nm_per_rad > 0.0 || p.gear_torsional_stiffness_nm_per_rad > 0.0
}

/// The default first guess: centred journals, θ_p = F_st/(k̄ r_p^b) (spec §6: T/(k̄ (r_p^b)²)
/// for a driving pinion), θ_g = 0.
pub fn first_guess(model: &BacklashGearPair) -> [f64; DOF] {
    let mut q = [0.0; DOF];
    q[TP] = model.static_mesh_force()
        / (model.stiffness_wave().mean * model.geometry().pinion_base_radius);
    q
}

fn journal(
    model: &BacklashGearPair,
    x: f64,
    y: f64,
    force: [f64; 2],
    omega: f64,
) -> JournalEquilibrium {
    let c = model.clearance();
    let eps = x.hypot(y) / c;
    let load = (-force[1]).atan2(-force[0]);
    let mut phi = (y.atan2(x) - load) * omega.signum();
    while phi > std::f64::consts::PI {
        phi -= std::f64::consts::TAU;
    }
    while phi <= -std::f64::consts::PI {
        phi += std::f64::consts::TAU;
    }
    JournalEquilibrium {
        eccentricity_ratio: eps,
        attitude_angle_deg: phi.to_degrees(),
        x_m: x,
        y_m: y,
    }
}

/// Projects journal `(ix, iy)` of `q` back to eccentricity ≤ `limit`.
fn project(q: &mut [f64; DOF], ix: usize, iy: usize, c: f64, limit: f64) {
    let e = q[ix].hypot(q[iy]) / c;
    if e > limit {
        q[ix] *= limit / e;
        q[iy] *= limit / e;
    }
}

/// Newton solve of the quasistatic equilibrium of `model` from `guess` (default
/// [`first_guess`]).
pub fn quasistatic_equilibrium(
    model: &BacklashGearPair,
    guess: Option<[f64; DOF]>,
    settings: &EquilibriumSettings,
) -> Result<Quasistatic, EquilibriumError> {
    let inputs = if settings.mean_stiffness {
        model.static_inputs()
    } else {
        let mut u = model.inputs(settings.time_s);
        u.transmission_error_rate = 0.0;
        u.unbalance = [0.0; 4];
        u
    };
    let c = model.clearance();
    let full = solves_gear_rotation(model);
    let mut q = guess.unwrap_or_else(|| first_guess(model));
    if !full {
        q[TG] = 0.0;
    }
    let v = [0.0; DOF];
    let mut f = [0.0; DOF];
    let mut k = [[0.0; DOF]; DOF];
    let mut cm = [[0.0; DOF]; DOF];
    let mut history = [0.0; STEP_HISTORY];
    let mut last_step = f64::INFINITY;
    let residual = |f: &[f64; DOF]| f.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    for iteration in 1..=settings.max_iterations {
        model.tangent_with(settings.time_s, &inputs, &q, &v, &mut f, &mut k, &mut cm);
        let a = SMatrix::<f64, DOF, DOF>::from_fn(|i, j| {
            if !full && (i == TG || j == TG) {
                if i == j {
                    1.0
                } else {
                    0.0
                }
            } else {
                k[i][j]
            }
        });
        let mut r = SVector::<f64, DOF>::from_fn(|i, _| f[i]);
        if !full {
            r[TG] = 0.0;
        }
        if !r.iter().all(|x| x.is_finite()) {
            return Err(EquilibriumError::NonFinite { iteration });
        }
        let step = match a.lu().solve(&r) {
            Some(s) if s.iter().all(|x| x.is_finite()) => s,
            Some(_) | None => {
                let state = model.mesh_state_with(&inputs, &q, &v).state;
                return Err(if state == ContactState::Separated && !full {
                    EquilibriumError::SingularTorsion {
                        iteration,
                        torque_nm: model.operating().input_torque_nm,
                    }
                } else {
                    EquilibriumError::SingularJacobian { iteration }
                });
            }
        };
        let jp = step[XP].hypot(step[YP]);
        let jg = step[XG].hypot(step[YG]);
        let journal_step = jp.max(jg);
        let limit = settings.max_journal_step_c * c;
        let scale = if journal_step > limit {
            limit / journal_step
        } else {
            1.0
        };
        for i in 0..DOF {
            q[i] += scale * step[i];
        }
        project(&mut q, XP, YP, c, settings.max_eccentricity);
        project(&mut q, XG, YG, c, settings.max_eccentricity);
        let dx = [step[XP], step[YP], step[XG], step[YG]]
            .iter()
            .fold(0.0_f64, |a, v| a.max(v.abs()));
        let dth = step[TP].abs().max(step[TG].abs());
        last_step = dx / c;
        if iteration <= STEP_HISTORY {
            history[iteration - 1] = last_step;
        }
        if scale == 1.0
            && dx < settings.position_tolerance_c * c
            && dth < settings.rotation_tolerance_rad
        {
            model.force_with(settings.time_s, &inputs, &q, &v, &mut f);
            return Ok(finish(model, &inputs, q, iteration, residual(&f), history));
        }
    }
    model.force_with(settings.time_s, &inputs, &q, &v, &mut f);
    Err(EquilibriumError::NotConverged {
        iterations: settings.max_iterations,
        residual: residual(&f),
        last_step_c: last_step,
    })
}

fn finish(
    model: &BacklashGearPair,
    inputs: &super::GearPairInputs,
    q: [f64; DOF],
    iterations: usize,
    residual_norm: f64,
    step_history: [f64; STEP_HISTORY],
) -> Quasistatic {
    let v = [0.0; DOF];
    let [bp, bg] = model.bearing_forces(&q, &v);
    let mesh = model.mesh_state_with(inputs, &q, &v);
    let p = model.parameters();
    Quasistatic {
        q,
        iterations,
        residual_norm,
        step_history,
        pinion: journal(model, q[XP], q[YP], bp, model.pinion_speed_rad_s()),
        gear: journal(model, q[XG], q[YG], bg, model.gear_speed_rad_s()),
        centre_distance_change_m: (p.gear_bearing_shift_x_m + q[XG])
            - (p.pinion_bearing_shift_x_m + q[XP]),
        assembled_backlash_m: model.assembled_backlash(),
        effective_backlash_m: mesh.effective_backlash_m,
        wedged: mesh.state == ContactState::Wedged,
        static_transmission_error_m: mesh.drive_deflection_m,
        mesh,
    }
}

/// One point of a continuation sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuationPoint {
    /// The swept value (speed in rpm, torque in N·m, … as `model_at` reads it).
    pub value: f64,
    /// The equilibrium there, or why there is none (the sweep goes on).
    pub result: Result<Quasistatic, EquilibriumError>,
}

/// An up- and a down-sweep over the same values.
#[derive(Debug, Clone, PartialEq)]
pub struct Continuation {
    /// In the order of `values`, starting from the default first guess.
    pub up: Vec<ContinuationPoint>,
    /// In reverse order, starting from the last converged point of the up-sweep.
    pub down: Vec<ContinuationPoint>,
}

/// Sweeps a parameter (pinion speed, input torque, a shift, …) with `model_at(value)`
/// building the model at each value, each solve starting from the previous converged
/// solution; first up through `values`, then back down. A point that fails gets its error
/// and the sweep continues from the last good solution.
pub fn continuation(
    model_at: impl Fn(f64) -> Result<BacklashGearPair, InputError>,
    values: &[f64],
    settings: &EquilibriumSettings,
) -> Continuation {
    let mut guess: Option<[f64; DOF]> = None;
    let sweep = |order: &mut dyn Iterator<Item = &f64>, guess: &mut Option<[f64; DOF]>| {
        let mut out = Vec::with_capacity(values.len());
        for &value in order {
            let result = model_at(value)
                .map_err(EquilibriumError::from)
                .and_then(|m| quasistatic_equilibrium(&m, *guess, settings));
            if let Ok(r) = &result {
                *guess = Some(r.q);
            }
            out.push(ContinuationPoint { value, result });
        }
        out
    };
    let up = sweep(&mut values.iter(), &mut guess);
    let down = sweep(&mut values.iter().rev(), &mut guess);
    Continuation { up, down }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::backlash_gear_pair::parameters::{GearPairParameters, OperatingPoint};

    #[test]
    fn scratch() {
        let m = BacklashGearPair::new(&GearPairParameters::default(), &OperatingPoint::default())
            .unwrap();
        let r = quasistatic_equilibrium(&m, None, &EquilibriumSettings::default()).unwrap();
        eprintln!("{r:#?}");
        eprintln!("fst/k {}", m.static_mesh_force() / 4e8);
    }
}
