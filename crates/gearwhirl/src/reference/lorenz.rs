//! The Lorenz (1963) system.
//!
//! ```text
//! x' = σ (y − x)
//! y' = x (ρ − z) − y
//! z' = x y − β z
//! ```
//!
//! Standard parameters σ = 10, ρ = 28, β = 8/3 ([`Lorenz::default`]).
//!
//! Known answers (for later tests):
//!
//! - Lyapunov spectrum λ = 0.9056, 0, −14.5723 (base e, per unit time; J. C. Sprott,
//!   *Chaos and Time-Series Analysis*, Oxford 2003, Appendix A, and his note "Lyapunov
//!   exponent and dimension of the Lorenz attractor"); their sum is the constant divergence
//!   `−(σ + 1 + β) = −13.6667`.
//! - Kaplan–Yorke dimension 2.0621 (from the spectrum: 2 + 0.9056/14.5723).
//! - Equilibria: the origin and `C± = (±√(β(ρ−1)), ±√(β(ρ−1)), ρ − 1)`.

use crate::system::DynamicalSystem;
use serde::{Deserialize, Serialize};

/// The Lorenz system's parameters; the type is the system.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Lorenz {
    /// Prandtl number σ.
    pub sigma: f64,
    /// Rayleigh-number ratio ρ.
    pub rho: f64,
    /// Geometric factor β.
    pub beta: f64,
}

impl Default for Lorenz {
    /// σ = 10, ρ = 28, β = 8/3.
    fn default() -> Self {
        Lorenz {
            sigma: 10.0,
            rho: 28.0,
            beta: 8.0 / 3.0,
        }
    }
}

impl Lorenz {
    /// The divergence of the flow, `−(σ + 1 + β)` (constant): the sum of the Lyapunov
    /// exponents.
    pub fn divergence(&self) -> f64 {
        -(self.sigma + 1.0 + self.beta)
    }
}

impl DynamicalSystem<3> for Lorenz {
    type Inputs = ();

    #[inline]
    fn inputs(&self, _t: f64) {}

    #[inline]
    fn rhs_with(&self, _t: f64, _u: &(), x: &[f64; 3], dx: &mut [f64; 3]) {
        dx[0] = self.sigma * (x[1] - x[0]);
        dx[1] = x[0] * (self.rho - x[2]) - x[1];
        dx[2] = x[0] * x[1] - self.beta * x[2];
    }

    fn jacobian(&self, _t: f64, x: &[f64; 3], jac: &mut [[f64; 3]; 3]) -> bool {
        *jac = [
            [-self.sigma, self.sigma, 0.0],
            [self.rho - x[2], -1.0, -x[0]],
            [x[1], x[0], -self.beta],
        ];
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::testing::{flow_jacobian_error, SplitMix64, JACOBIAN_RELATIVE_TOLERANCE};

    /// Oracle: central finite differences of `rhs` at 100 random states on and around the
    /// attractor (|x|, |y| < 30, 0 < z < 50).
    #[test]
    fn jacobian_matches_finite_differences() {
        let sys = Lorenz::default();
        let mut rng = SplitMix64(1);
        let mut worst: f64 = 0.0;
        for _ in 0..100 {
            let x = [
                rng.uniform(-30.0, 30.0),
                rng.uniform(-30.0, 30.0),
                rng.uniform(0.0, 50.0),
            ];
            worst = worst.max(flow_jacobian_error(&sys, 0.0, &x));
        }
        eprintln!("lorenz jacobian: worst relative error {worst:.3e}");
        assert!(worst < JACOBIAN_RELATIVE_TOLERANCE);
    }

    /// Oracle: the trace of the Jacobian is the divergence `−(σ + 1 + β)`, and the
    /// equilibria `C±` have zero velocity (to rounding, 1e-12).
    #[test]
    fn divergence_and_equilibria() {
        let sys = Lorenz::default();
        let mut jac = [[0.0; 3]; 3];
        sys.jacobian(0.0, &[3.0, -2.0, 17.0], &mut jac);
        let trace = jac[0][0] + jac[1][1] + jac[2][2];
        assert!((trace - sys.divergence()).abs() < 1e-12);
        let q = (sys.beta * (sys.rho - 1.0)).sqrt();
        for s in [1.0, -1.0] {
            let mut dx = [0.0; 3];
            sys.rhs(0.0, &[s * q, s * q, sys.rho - 1.0], &mut dx);
            assert!(dx.iter().all(|v| v.abs() < 1e-12), "{dx:?}");
        }
    }
}
