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

/// With no torsional support the torsion row has no stiffness while the teeth float in the
/// backlash (a continuation guess taken from a neighbouring point, wedged or with other journal
/// positions, can land there). Then the pinion wind-up θ_p is re-seated so that the loaded
/// flank carries the static mesh force at the mean stiffness, `δ = F_st/k̄` (drive flank for
/// F_st > 0, back flank δ_b + b′ for F_st < 0), with the journals where they are: both
/// deflections have ∂δ/∂θ_p = r_p^b.
fn reseat_loaded_flank(
    model: &BacklashGearPair,
    inputs: &super::GearPairInputs,
    q: &mut [f64; DOF],
) {
    let m = model.mesh_state_with(inputs, q, &[0.0; DOF]);
    if m.state != ContactState::Separated {
        return;
    }
    let fst = model.static_mesh_force();
    let target = fst / model.stiffness_wave().mean;
    let current = if fst >= 0.0 {
        m.drive_deflection_m
    } else {
        m.back_deflection_m + model.parameters().backlash_m
    };
    q[TP] += (target - current) / model.geometry().pinion_base_radius;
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
        if !full {
            reseat_loaded_flank(model, &inputs, &mut q);
        }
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
    use crate::model::backlash_gear_pair::parameters::{
        BacklashForm, GearPairParameters, OperatingPoint, RotationSense,
    };
    use std::f64::consts::PI;

    fn at(p: &GearPairParameters, rpm: f64, torque: f64) -> BacklashGearPair {
        BacklashGearPair::new(
            p,
            &OperatingPoint {
                pinion_speed_rpm: rpm,
                input_torque_nm: torque,
            },
        )
        .unwrap()
    }

    /// Bound on the residual implied by the stopping rule: the stiffest row (k̄ = 4e8 N/m)
    /// times the step tolerance 1e-9 C = 1e-13 m gives 4e-5 N; quadratic convergence puts
    /// the measured residual (~4e-14 N at the default point) far below it.
    const RESIDUAL_BOUND: f64 = 4e-5;

    /// Default point (10 000 rpm, 10 N·m), both backlash forms. Oracles: (1) the residual of
    /// all six rows (the dropped θ_g row included, which the balanced torques satisfy) is
    /// below [`RESIDUAL_BOUND`]; (2) quadratic convergence: in ≤ 8 iterations, and for
    /// consecutive steps in the asymptotic range (1e-13 < e_{k+1}, e_k < 1e-2, units of C)
    /// ln e_{k+1}/ln e_k ≥ 1.8; (3) torque balance of the pinion with κ = 0 and drive
    /// contact: δ_d = F_st/k̄ (1e-9 relative); (4) each journal's attitude angle satisfies
    /// Ocvirk's tan φ = π√(1−ε²)/(4ε) (spec §4.2; the static film force is exactly Ocvirk's;
    /// 1e-9 relative on tan φ).
    #[test]
    fn default_equilibrium_converges_quadratically() {
        for form in [BacklashForm::Linear, BacklashForm::Involute] {
            let p = GearPairParameters {
                backlash_form: form,
                ..GearPairParameters::default()
            };
            let m = at(&p, 10_000.0, 10.0);
            let r = quasistatic_equilibrium(&m, None, &EquilibriumSettings::default()).unwrap();
            eprintln!(
                "{form:?}: {} iterations, residual {:.2e}, steps {:?}",
                r.iterations,
                r.residual_norm,
                &r.step_history[..r.iterations]
            );
            assert!(r.residual_norm < RESIDUAL_BOUND);
            assert!(r.iterations <= 8);
            let h = &r.step_history[..r.iterations];
            let mut checked = 0;
            for w in h.windows(2) {
                if w[0] < 1e-2 && w[1] > 1e-13 {
                    assert!(w[1].ln() / w[0].ln() >= 1.8, "{h:?}");
                    checked += 1;
                }
            }
            assert!(checked >= 1, "{h:?}");
            assert_eq!(r.mesh.state, ContactState::Drive);
            assert!(!r.wedged);
            let st = m.static_mesh_force() / 4e8;
            assert!((r.static_transmission_error_m / st - 1.0).abs() < 1e-9);
            for j in [r.pinion, r.gear] {
                let e = j.eccentricity_ratio;
                let ocvirk = PI * (1.0 - e * e).sqrt() / (4.0 * e);
                let tan = j.attitude_angle_deg.to_radians().tan();
                assert!((tan / ocvirk - 1.0).abs() < 1e-9, "{j:?}");
                assert!(j.attitude_angle_deg > 0.0 && j.attitude_angle_deg < 90.0);
            }
            assert!((r.assembled_backlash_m - 50e-6).abs() < 1e-18);
            let dx = r.q[XG] - r.q[XP];
            assert_eq!(r.centre_distance_change_m, dx);
        }
    }

    /// Spec §6/§10 test 8: up- and down-continuation over 1 000 … 30 000 rpm give the same
    /// equilibrium where it is unique. Tolerance: 1e-8 C on translations and 1e-10 relative
    /// on θ_p (10× the Newton step tolerance; the final quadratic step leaves far less).
    /// Every point converges within 8 iterations from its neighbour (the first, from the
    /// centred default guess at ε ≈ 0.6, within 15: its first steps are step-limited).
    #[test]
    fn up_and_down_speed_continuation_agree() {
        let p = GearPairParameters::default();
        let speeds: Vec<f64> = (1..=30).map(|k| 1000.0 * k as f64).collect();
        let c = p.bearing_clearance_m;
        let sweep = continuation(
            |rpm| {
                BacklashGearPair::new(
                    &p,
                    &OperatingPoint {
                        pinion_speed_rpm: rpm,
                        input_torque_nm: 10.0,
                    },
                )
            },
            &speeds,
            &EquilibriumSettings::default(),
        );
        assert_eq!(sweep.up.len(), speeds.len());
        for (u, d) in sweep.up.iter().zip(sweep.down.iter().rev()) {
            assert_eq!(u.value, d.value);
            let (a, b) = (u.result.as_ref().unwrap(), d.result.as_ref().unwrap());
            eprintln!(
                "{} rpm: eps {:.4} {:.4}, iterations up {} down {}",
                u.value,
                a.pinion.eccentricity_ratio,
                a.gear.eccentricity_ratio,
                a.iterations,
                b.iterations
            );
            let first = u.value == speeds[0];
            assert!((a.iterations <= 8 || first) && a.iterations <= 15 && b.iterations <= 8);
            for i in [XP, YP, XG, YG] {
                assert!((a.q[i] - b.q[i]).abs() < 1e-8 * c, "{} rpm", u.value);
            }
            assert!((a.q[TP] / b.q[TP] - 1.0).abs() < 1e-10);
        }
        // The film stiffens with speed: the pinion eccentricity falls monotonically.
        let eps: Vec<f64> = sweep
            .up
            .iter()
            .map(|p| p.result.as_ref().unwrap().pinion.eccentricity_ratio)
            .collect();
        assert!(eps.windows(2).all(|w| w[1] < w[0]), "{eps:?}");
    }

    /// The mirror relation of spec §4.2 for the whole layout: the CW model with gravity along
    /// +e₂ is the reflection y → −y of the CCW model with gravity along −e₂, so its
    /// equilibrium is (x_p, −y_p, θ_p, x_g, −y_g, θ_g) of the CCW one, with equal
    /// eccentricities and attitude angles (each measured in its own journal's rotation
    /// sense). Tolerance 1e-9 C and 1e-10 relative (Newton tolerance; both runs take the same
    /// mirrored iterates, so the measured difference is round-off).
    #[test]
    fn cw_equilibrium_mirrors_ccw() {
        let ccw = GearPairParameters::default();
        let cw = GearPairParameters {
            pinion_rotation: RotationSense::Cw,
            gravity_direction_deg: 90.0,
            ..ccw.clone()
        };
        let s = EquilibriumSettings::default();
        let a = quasistatic_equilibrium(&at(&ccw, 8000.0, 20.0), None, &s).unwrap();
        let b = quasistatic_equilibrium(&at(&cw, 8000.0, 20.0), None, &s).unwrap();
        let c = ccw.bearing_clearance_m;
        let mirror = [1.0, -1.0, 1.0, 1.0, -1.0, 1.0];
        for i in [XP, YP, XG, YG] {
            assert!((b.q[i] - mirror[i] * a.q[i]).abs() < 1e-9 * c);
        }
        assert!((b.q[TP] / a.q[TP] - 1.0).abs() < 1e-10);
        assert!((a.pinion.attitude_angle_deg - b.pinion.attitude_angle_deg).abs() < 1e-6);
        assert!((a.gear.attitude_angle_deg - b.gear.attitude_angle_deg).abs() < 1e-6);
        // With gravity kept along −e₂ the CW layout is not a mirror image: the equilibria
        // differ (the journals' y displacements are not opposite).
        let cw_down = GearPairParameters {
            pinion_rotation: RotationSense::Cw,
            ..ccw.clone()
        };
        let d = quasistatic_equilibrium(&at(&cw_down, 8000.0, 20.0), None, &s).unwrap();
        assert!((d.q[YP] + a.q[YP]).abs() > 1e-3 * c);
    }

    /// Spec §8.1 self-adaptation: with the gear bearing 150 µm towards the pinion the
    /// assembled backlash is b₀ = b′ − 2 sin α·150 µm = −52.6 µm (exact to 1e-12 m); the
    /// journals slide apart at equilibrium, so b_eff > b₀, and a stiffer film at higher speed
    /// allows less adaptation (b_eff at 30 000 rpm below b_eff at 3 000 rpm). The solver
    /// reports `wedged` consistently with the contact state.
    #[test]
    fn journals_adapt_to_a_tight_assembly() {
        let p = GearPairParameters {
            gear_bearing_shift_x_m: -150e-6,
            ..GearPairParameters::default()
        };
        let b0 = 50e-6 - 2.0 * 20f64.to_radians().sin() * 150e-6;
        let s = EquilibriumSettings::default();
        let slow = quasistatic_equilibrium(&at(&p, 3000.0, 10.0), None, &s).unwrap();
        let fast = quasistatic_equilibrium(&at(&p, 30_000.0, 10.0), None, &s).unwrap();
        eprintln!(
            "b0 {:.3e}: b_eff {:.3e} (3000 rpm, {:?}), {:.3e} (30000 rpm, {:?})",
            b0,
            slow.effective_backlash_m,
            slow.mesh.state,
            fast.effective_backlash_m,
            fast.mesh.state
        );
        for r in [&slow, &fast] {
            assert!((r.assembled_backlash_m - b0).abs() < 1e-12);
            assert!(r.effective_backlash_m > b0);
            assert!(r.residual_norm < RESIDUAL_BOUND);
            assert_eq!(r.wedged, r.mesh.state == ContactState::Wedged);
        }
        assert!(fast.effective_backlash_m < slow.effective_backlash_m);
    }

    /// With both torsional supports stiff all six coordinates are solved, and zero torque is
    /// admissible (the journals' sag may still bring the drive flanks into light contact:
    /// the torque balance κ_p θ_p = −r_p^b F_dyn holds to [`RESIDUAL_BOUND`]). With torque, the gear
    /// row is solved too: κ_g θ_g balances the mesh and load torques (residual bound).
    #[test]
    fn six_unknowns_with_torsional_supports() {
        let p = GearPairParameters {
            pinion_torsional_stiffness_nm_per_rad: 1e4,
            gear_torsional_stiffness_nm_per_rad: 3e4,
            ..GearPairParameters::default()
        };
        let s = EquilibriumSettings::default();
        let free = quasistatic_equilibrium(&at(&p, 10_000.0, 0.0), None, &s).unwrap();
        assert!(free.residual_norm < RESIDUAL_BOUND);
        // Torque balance about each shaft: κ_p θ_p = −r_p^b F_dyn, κ_g θ_g = r_g^b F_dyn.
        let g = at(&p, 10_000.0, 0.0);
        let f = free.mesh.dynamic_force_n;
        let rp = g.geometry().pinion_base_radius;
        assert!((1e4 * free.q[TP] + rp * f).abs() < RESIDUAL_BOUND);
        let loaded = quasistatic_equilibrium(&at(&p, 10_000.0, 10.0), None, &s).unwrap();
        assert!(loaded.residual_norm < RESIDUAL_BOUND);
        assert!(loaded.q[TG] != 0.0);
    }

    /// A guess with the teeth separated and no torsional support (the torsion rows of K_T
    /// vanish there) is re-seated onto the loaded flank and converges to the equilibrium found
    /// from the default guess (oracle: that solution, tolerance 1e-9 C and 1e-10 relative on
    /// θ_p). Errors name the quantity: too few iterations give
    /// `NotConverged` with the iteration count and a positive residual; an invalid operating
    /// point in a sweep becomes that point's `Input` error naming the field, and the sweep
    /// goes on.
    #[test]
    fn failures_are_named() {
        let p = GearPairParameters::default();
        let m = at(&p, 10_000.0, 10.0);
        let mut guess = [0.0; DOF];
        guess[TP] = -20e-6 / m.geometry().pinion_base_radius;
        let reseated =
            quasistatic_equilibrium(&m, Some(guess), &EquilibriumSettings::default()).unwrap();
        let reference = quasistatic_equilibrium(&m, None, &EquilibriumSettings::default()).unwrap();
        let c = m.clearance();
        for i in [XP, YP, XG, YG] {
            assert!((reseated.q[i] - reference.q[i]).abs() < 1e-9 * c, "q[{i}]");
        }
        assert!((reseated.q[TP] - reference.q[TP]).abs() < 1e-10 * reference.q[TP].abs());
        let few = EquilibriumSettings {
            max_iterations: 2,
            ..EquilibriumSettings::default()
        };
        match quasistatic_equilibrium(&m, None, &few) {
            Err(EquilibriumError::NotConverged {
                iterations,
                residual,
                ..
            }) => assert!(iterations == 2 && residual > 0.0),
            other => panic!("{other:?}"),
        }
        let sweep = continuation(
            |t| {
                BacklashGearPair::new(
                    &p,
                    &OperatingPoint {
                        pinion_speed_rpm: 10_000.0,
                        input_torque_nm: t,
                    },
                )
            },
            &[5.0, 0.0, 20.0],
            &EquilibriumSettings::default(),
        );
        match &sweep.up[1].result {
            Err(EquilibriumError::Input(InputError::OutOfRange { field, .. })) => {
                assert_eq!(field, "operating.input_torque_nm")
            }
            other => panic!("{other:?}"),
        }
        assert!(sweep.up[2].result.is_ok() && sweep.down[0].result.is_ok());
    }
}
