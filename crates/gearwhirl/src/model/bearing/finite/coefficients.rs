//! Linearised film coefficients: the eight stiffness and damping coefficients by central
//! differences of the static solver in position and velocity.
//!
//! k_ij = −∂F_i/∂q_j and c_ij = −∂F_i/∂q̇_j (F: film force on the journal, q: journal
//! displacement in m), in the bearing frame and in the load frame (x along the load the film
//! carries, W = −F, y at +90° from it in the rotation sense), dimensional and dimensionless:
//! K = kC/W, B = cC|ω|/W. Each perturbed solve restarts from the base pressure field (warm
//! start), so the eight solves cost a fraction of a cold one each.

use super::elastic::ElasticSolver;
use super::solver::{ReynoldsWorkspace, StaticSolution};
use super::{Cavitation, JournalBearing, JournalState, ReynoldsError};
use crate::error::InputError;

/// Central-difference steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerturbationSteps {
    /// Position step, units of C.
    pub position: f64,
    /// Velocity step, units of C|ω|.
    pub velocity: f64,
}

impl Default for PerturbationSteps {
    /// 10⁻³ C and 10⁻³ C|ω|: the O(δ²) truncation (~10⁻⁶ relative) sits above the solver
    /// noise (tolerance 10⁻⁸ relative, amplified by 1/δ) and below any use of the result.
    fn default() -> Self {
        Self {
            position: 1e-3,
            velocity: 1e-3,
        }
    }
}

/// The eight coefficients at one operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BearingCoefficients {
    /// The unperturbed static solution.
    pub base: StaticSolution,
    /// k_ij = −∂F_i/∂q_j in the bearing frame, N/m ([[k_xx, k_xy], [k_yx, k_yy]]).
    pub stiffness_n_per_m: [[f64; 2]; 2],
    /// c_ij = −∂F_i/∂q̇_j in the bearing frame, N·s/m.
    pub damping_n_s_per_m: [[f64; 2]; 2],
    /// Stiffness in the load frame, N/m.
    pub stiffness_load_frame_n_per_m: [[f64; 2]; 2],
    /// Damping in the load frame, N·s/m.
    pub damping_load_frame_n_s_per_m: [[f64; 2]; 2],
    /// K = kC/W, bearing frame.
    pub stiffness_dimensionless: [[f64; 2]; 2],
    /// B = cC|ω|/W, bearing frame.
    pub damping_dimensionless: [[f64; 2]; 2],
    /// K = kC/W, load frame.
    pub stiffness_dimensionless_load_frame: [[f64; 2]; 2],
    /// B = cC|ω|/W, load frame.
    pub damping_dimensionless_load_frame: [[f64; 2]; 2],
}

/// Qᵀ A Q for the rotation Q = [u v] (columns u, v).
pub(crate) fn rotate(a: [[f64; 2]; 2], u: [f64; 2], v: [f64; 2]) -> [[f64; 2]; 2] {
    let e = [u, v];
    let mut out = [[0.0; 2]; 2];
    for (p, ep) in e.iter().enumerate() {
        for (q, eq) in e.iter().enumerate() {
            let mut s = 0.0;
            for i in 0..2 {
                for j in 0..2 {
                    s += ep[i] * a[i][j] * eq[j];
                }
            }
            out[p][q] = s;
        }
    }
    out
}

/// Checks the speed and the steps of a coefficient computation.
fn check_request(state: &JournalState, steps: PerturbationSteps) -> Result<(), ReynoldsError> {
    if !(state.omega_rad_s.is_finite() && state.omega_rad_s != 0.0) {
        return Err(InputError::range(
            "state.omega_rad_s",
            state.omega_rad_s,
            "finite and != 0 for dynamic coefficients",
        )
        .into());
    }
    for (name, v) in [
        ("steps.position", steps.position),
        ("steps.velocity", steps.velocity),
    ] {
        if !(v > 0.0 && v < 0.1) {
            return Err(InputError::range(name, v, "(0, 0.1)").into());
        }
    }
    Ok(())
}

/// A 2 × 2 coefficient matrix, rows and columns x then y.
type Matrix2 = [[f64; 2]; 2];

/// Central differences k_ij = −∂F_i/∂q_j, c_ij = −∂F_i/∂q̇_j of `force` (N) around `state`,
/// in N/m and N·s/m: the position in units of C (`c` m), the velocity in m/s.
fn central_differences(
    state: &JournalState,
    steps: PerturbationSteps,
    c: f64,
    mut force: impl FnMut(&JournalState) -> Result<[f64; 2], ReynoldsError>,
) -> Result<(Matrix2, Matrix2), ReynoldsError> {
    let dq = steps.position * c;
    let dv = steps.velocity * c * state.omega_rad_s.abs();
    let mut k = [[0.0; 2]; 2];
    let mut d = [[0.0; 2]; 2];
    for j in 0..2 {
        let mut plus = *state;
        let mut minus = *state;
        plus.position[j] += steps.position;
        minus.position[j] -= steps.position;
        let (fp, fm) = (force(&plus)?, force(&minus)?);
        for i in 0..2 {
            k[i][j] = -(fp[i] - fm[i]) / (2.0 * dq);
        }
        let mut plus = *state;
        let mut minus = *state;
        plus.velocity_m_s[j] += dv;
        minus.velocity_m_s[j] -= dv;
        let (fp, fm) = (force(&plus)?, force(&minus)?);
        for i in 0..2 {
            d[i][j] = -(fp[i] - fm[i]) / (2.0 * dv);
        }
    }
    Ok((k, d))
}

/// The coefficients in both frames, dimensional and dimensionless, from the bearing-frame
/// `k` and `d` at the static solution `base`.
fn assemble(
    base: StaticSolution,
    k: [[f64; 2]; 2],
    d: [[f64; 2]; 2],
    state: &JournalState,
    c: f64,
) -> BearingCoefficients {
    let w_abs = state.omega_rad_s.abs();
    let sgn = state.omega_rad_s.signum();
    let (sa, ca) = base.load_angle_rad.sin_cos();
    let u = [ca, sa];
    let v = [-sgn * sa, sgn * ca];
    let kl = rotate(k, u, v);
    let dl = rotate(d, u, v);
    let w = base.load_n;
    let scale = |a: [[f64; 2]; 2], f: f64| a.map(|row| row.map(|x| x * f));
    BearingCoefficients {
        base,
        stiffness_n_per_m: k,
        damping_n_s_per_m: d,
        stiffness_load_frame_n_per_m: kl,
        damping_load_frame_n_s_per_m: dl,
        stiffness_dimensionless: scale(k, c / w),
        damping_dimensionless: scale(d, c * w_abs / w),
        stiffness_dimensionless_load_frame: scale(kl, c / w),
        damping_dimensionless_load_frame: scale(dl, c * w_abs / w),
    }
}

/// The eight stiffness and damping coefficients at `state` (its velocity is the base of the
/// velocity perturbation, normally zero). Nine solves: base, ±x, ±y, ±ẋ, ±ẏ. Requires
/// ω ≠ 0 (the dimensionless damping uses |ω|). A deformation set on `ws` (an elastic bush)
/// is held *frozen* in every perturbed solve; [`compliant_coefficients`] lets it follow.
pub fn dynamic_coefficients(
    ws: &mut ReynoldsWorkspace,
    bearing: &JournalBearing,
    state: &JournalState,
    cavitation: Cavitation,
    steps: PerturbationSteps,
) -> Result<BearingCoefficients, ReynoldsError> {
    check_request(state, steps)?;
    let base = ws.solve(bearing, state, cavitation)?;
    ws.save_pressure();
    let c = bearing.radial_clearance_m;
    let (k, d) = central_differences(state, steps, c, |s| {
        ws.restore_pressure();
        Ok(ws.solve(bearing, s, cavitation)?.force_n)
    })?;
    ws.restore_pressure();
    Ok(assemble(base, k, d, state, c))
}

/// Coupling tolerance of the solves of [`compliant_coefficients`] (the relative pressure
/// change between two coupling steps; the default study tolerance is 10⁻⁴). A central
/// difference over ±10⁻³ C amplifies the coupling's force error by ~1/(2·10⁻³), so 10⁻⁴ would
/// leave ~5 % noise in the coefficients; 10⁻⁷ leaves ~5·10⁻⁵, above the film solver's 10⁻⁸.
pub const COMPLIANT_COUPLING_TOLERANCE: f64 = 1e-7;

/// The eight coefficients with the elastic bush *compliant* \[REC\]: every perturbed solve
/// couples film and bush again ([`ElasticSolver::solve`], started from the base deformation),
/// so the deformation follows the perturbation — the coefficients of a quasi-static, massless
/// bush (its own inertia and damping neglected), which the rotor feels in series with the
/// film. The solves use the coupling tolerance min(study tolerance,
/// [`COMPLIANT_COUPLING_TOLERANCE`]) with at least 2 000 steps; the solver's settings are
/// restored afterwards. Leaves the base deformation on `ws` and in `solver`. A rigid bush gives
/// [`dynamic_coefficients`] of the rigid film.
pub fn compliant_coefficients(
    ws: &mut ReynoldsWorkspace,
    solver: &mut ElasticSolver,
    bearing: &JournalBearing,
    state: &JournalState,
    cavitation: Cavitation,
    steps: PerturbationSteps,
) -> Result<BearingCoefficients, ReynoldsError> {
    check_request(state, steps)?;
    let saved = solver.bush().coupling;
    let mut tight = saved;
    tight.tolerance = saved.tolerance.min(COMPLIANT_COUPLING_TOLERANCE);
    tight.max_iterations = saved.max_iterations.max(2000);
    solver.set_coupling(tight)?;
    let result = (|| {
        let (base, _) = solver.solve(ws, bearing, state, cavitation)?;
        ws.save_pressure();
        solver.save();
        let c = bearing.radial_clearance_m;
        let (k, d) = central_differences(state, steps, c, |s| {
            ws.restore_pressure();
            solver.restore();
            Ok(solver.solve(ws, bearing, s, cavitation)?.0.force_n)
        })?;
        ws.restore_pressure();
        solver.restore();
        if solver.bush().model != super::elastic::BushModel::Rigid {
            ws.set_deformation(solver.deformation())?;
        }
        Ok(assemble(base, k, d, state, c))
    })();
    solver.set_coupling(saved)?;
    result
}
