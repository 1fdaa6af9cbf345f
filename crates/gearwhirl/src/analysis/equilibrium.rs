//! Static equilibria of second-order systems by damped Newton iteration.
//!
//! A system in first-order form `x = [q, q′]` (positions first, `N/2` velocities after) is at a
//! static equilibrium when `q′ = 0` and the accelerations vanish for the *static* inputs (the
//! time-averaged forcing: no unbalance, mean mesh stiffness, no transmission error). The
//! Newton iteration solves `a(q) = 0` for the positions with a central-difference Jacobian.
//! Coordinates whose acceleration is identically zero and that no other acceleration depends
//! on (frozen or unused degrees of freedom) are held at their starting values.
//!
//! For the seed-000 rotor this is the load balance of gravity, suspension, shaft and mesh
//! preload against the film force of the spinning journal: spec §7.3's "fresh start from
//! static equilibrium".

use crate::system::DynamicalSystem;

/// Settings of the Newton iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonSettings {
    /// Converged when the max-norm of the accelerations is below this.
    pub residual_tolerance: f64,
    /// Largest number of iterations.
    pub max_iterations: usize,
    /// Central-difference step of the Jacobian (absolute, units of the state).
    pub jacobian_step: f64,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        NewtonSettings {
            residual_tolerance: 1e-12,
            max_iterations: 100,
            jacobian_step: 1e-7,
        }
    }
}

/// The outcome of a Newton solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Equilibrium<const N: usize> {
    /// The state (positions solved, velocities zero).
    pub state: [f64; N],
    /// Max-norm of the accelerations at `state`.
    pub residual: f64,
    /// Iterations used.
    pub iterations: usize,
    /// Whether the residual tolerance was met.
    pub converged: bool,
}

/// Solves the linear system `a·x = b` by LU with partial pivoting (nalgebra), writing `x`
/// into `b`; `false` if `a` is singular.
fn solve_dense(a: &[Vec<f64>], b: &mut [f64]) -> bool {
    let n = b.len();
    let lu = nalgebra::DMatrix::from_fn(n, n, |i, j| a[i][j]).lu();
    match lu.solve(&nalgebra::DVector::from_column_slice(b)) {
        Some(x) if x.iter().all(|v| v.is_finite()) => {
            b.copy_from_slice(x.as_slice());
            true
        }
        _ => false,
    }
}

/// Finds a static equilibrium of `sys` with inputs `inputs`, starting from the positions of
/// `start` (its velocities are ignored and set to zero).
pub fn static_equilibrium<S: DynamicalSystem<N>, const N: usize>(
    sys: &S,
    inputs: &S::Inputs,
    start: &[f64; N],
    settings: &NewtonSettings,
) -> Equilibrium<N> {
    let m = N / 2;
    let mut x = *start;
    for v in &mut x[m..] {
        *v = 0.0;
    }
    let accel = |x: &[f64; N]| -> Vec<f64> {
        let mut dx = [0.0; N];
        sys.rhs_with(0.0, inputs, x, &mut dx);
        dx[m..].to_vec()
    };
    let norm = |a: &[f64]| a.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let h = settings.jacobian_step;
    let mut r = accel(&x);
    let mut iterations = 0;
    while norm(&r) > settings.residual_tolerance && iterations < settings.max_iterations {
        iterations += 1;
        // Central-difference Jacobian ∂a_i/∂q_j.
        let mut jac = vec![vec![0.0; m]; m];
        for j in 0..m {
            let mut xp = x;
            let mut xm = x;
            xp[j] += h;
            xm[j] -= h;
            let (ap, am) = (accel(&xp), accel(&xm));
            for i in 0..m {
                jac[i][j] = (ap[i] - am[i]) / (2.0 * h);
            }
        }
        // Free coordinates: those with a non-zero row or column.
        let free: Vec<usize> = (0..m)
            .filter(|&k| jac[k].iter().any(|v| *v != 0.0) || (0..m).any(|i| jac[i][k] != 0.0))
            .collect();
        let a: Vec<Vec<f64>> = free
            .iter()
            .map(|&i| free.iter().map(|&j| jac[i][j]).collect())
            .collect();
        let mut b: Vec<f64> = free.iter().map(|&i| -r[i]).collect();
        if !solve_dense(&a, &mut b) {
            break;
        }
        // Damped update: halve the step until the residual decreases (at most 30 halvings).
        let r0 = norm(&r);
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let mut xt = x;
            for (k, &i) in free.iter().enumerate() {
                xt[i] += lambda * b[k];
            }
            let rt = accel(&xt);
            if rt.iter().all(|v| v.is_finite()) && norm(&rt) < r0 {
                x = xt;
                r = rt;
                accepted = true;
                break;
            }
            lambda *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    let residual = norm(&r);
    Equilibrium {
        state: x,
        residual,
        iterations,
        converged: residual <= settings.residual_tolerance,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::water_gear_rotor::{index, Options, Parameters, WaterGearRotor};
    use crate::model::RotorModel;

    /// Oracle: a linear spring chain under gravity, k(q₁) − k(q₂ − q₁) = −g, k(q₂ − q₁) = −g,
    /// has the closed-form solution q₁ = −2g/k, q₂ = −3g/k. Newton meets it to 1e-12.
    #[test]
    fn newton_solves_a_linear_chain_exactly() {
        struct Chain;
        impl DynamicalSystem<4> for Chain {
            type Inputs = ();
            fn inputs(&self, _t: f64) {}
            fn rhs_with(&self, _t: f64, _u: &(), x: &[f64; 4], dx: &mut [f64; 4]) {
                let k = 3.0;
                dx[0] = x[2];
                dx[1] = x[3];
                dx[2] = -k * x[0] + k * (x[1] - x[0]) - 1.0;
                dx[3] = -k * (x[1] - x[0]) - 1.0;
            }
        }
        let e = static_equilibrium(&Chain, &(), &[0.0; 4], &NewtonSettings::default());
        assert!(e.converged);
        assert!((e.state[0] + 2.0 / 3.0).abs() < 1e-12 && (e.state[1] + 1.0).abs() < 1e-12);
    }

    /// Oracle: at the rotor's static equilibrium the accelerations vanish (residual < 1e-12),
    /// and an integration started there with the forcing switched off (no unbalance, ε_m = 0,
    /// no STE) stays there to 1e-9 over 20 revolutions at a speed where it is stable.
    #[test]
    fn rotor_static_equilibrium_is_a_rest_point() {
        let p = Parameters {
            unbalance_m: 0.0,
            mesh_stiffness_variation: 0.0,
            transmission_error_m: 0.0,
            ..Parameters::default()
        };
        let m = WaterGearRotor::new(&p, &Options::default(), 0.5).unwrap();
        let e = static_equilibrium(
            &m,
            &m.static_inputs(),
            &m.equilibrium_guess(),
            &NewtonSettings::default(),
        );
        assert!(e.converged, "residual {}", e.residual);
        let ecc = WaterGearRotor::max_eccentricity(&e.state);
        assert!(ecc > 0.0 && ecc < 1.0);
        // The journal hangs below the housing (gravity) and leads in the rotation sense.
        assert!(e.state[index::Y_J] < e.state[index::Y_B]);
        let st = crate::analysis::response::ResponseSettings {
            transient_revolutions: 20,
            recorded_revolutions: 1,
            ..Default::default()
        };
        let r = crate::analysis::response::run_response(&m, e.state, &st);
        for i in 0..9 {
            assert!(
                (r.report.x[i] - e.state[i]).abs() < 1e-9,
                "state {i} drifted"
            );
        }
    }
}
