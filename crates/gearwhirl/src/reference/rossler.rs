//! The Rössler (1976) system.
//!
//! ```text
//! x' = −y − z
//! y' = x + a y
//! z' = b + z (x − c)
//! ```
//!
//! Standard parameters a = 0.2, b = 0.2, c = 5.7 ([`Rossler::default`]).
//!
//! Known answers (for later tests):
//!
//! - Lyapunov spectrum λ = 0.0714, 0, −5.3943 (base e, per unit time; J. C. Sprott,
//!   *Chaos and Time-Series Analysis*, Oxford 2003, Appendix A).
//! - Kaplan–Yorke dimension 2.0132.
//! - The divergence `a + x − c` is not constant: the sum of the exponents is its time
//!   average along the attractor.

use crate::system::DynamicalSystem;
use serde::{Deserialize, Serialize};

/// The Rössler system's parameters; the type is the system.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Rossler {
    /// Parameter a (growth in y).
    pub a: f64,
    /// Parameter b (constant injection in z).
    pub b: f64,
    /// Parameter c (threshold of the z-relaxation).
    pub c: f64,
}

impl Default for Rossler {
    /// a = 0.2, b = 0.2, c = 5.7.
    fn default() -> Self {
        Rossler {
            a: 0.2,
            b: 0.2,
            c: 5.7,
        }
    }
}

impl Rossler {
    /// The divergence of the flow at `x`, `a + x − c`.
    pub fn divergence(&self, x: &[f64; 3]) -> f64 {
        self.a + x[0] - self.c
    }
}

impl DynamicalSystem<3> for Rossler {
    type Inputs = ();

    #[inline]
    fn inputs(&self, _t: f64) {}

    #[inline]
    fn rhs_with(&self, _t: f64, _u: &(), x: &[f64; 3], dx: &mut [f64; 3]) {
        dx[0] = -x[1] - x[2];
        dx[1] = x[0] + self.a * x[1];
        dx[2] = self.b + x[2] * (x[0] - self.c);
    }

    fn jacobian(&self, _t: f64, x: &[f64; 3], jac: &mut [[f64; 3]; 3]) -> bool {
        *jac = [
            [0.0, -1.0, -1.0],
            [1.0, self.a, 0.0],
            [x[2], 0.0, x[0] - self.c],
        ];
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::testing::{flow_jacobian_error, SplitMix64, JACOBIAN_RELATIVE_TOLERANCE};

    /// Oracle: central finite differences of `rhs` at 100 random states covering the
    /// attractor (|x|, |y| < 12, 0 < z < 25).
    #[test]
    fn jacobian_matches_finite_differences() {
        let sys = Rossler::default();
        let mut rng = SplitMix64(2);
        let mut worst: f64 = 0.0;
        for _ in 0..100 {
            let x = [
                rng.uniform(-12.0, 12.0),
                rng.uniform(-12.0, 12.0),
                rng.uniform(0.0, 25.0),
            ];
            worst = worst.max(flow_jacobian_error(&sys, 0.0, &x));
            let mut jac = [[0.0; 3]; 3];
            sys.jacobian(0.0, &x, &mut jac);
            assert!((jac[0][0] + jac[1][1] + jac[2][2] - sys.divergence(&x)).abs() < 1e-12);
        }
        eprintln!("rossler jacobian: worst relative error {worst:.3e}");
        assert!(worst < JACOBIAN_RELATIVE_TOLERANCE);
    }
}
