//! The Hénon (1976) map.
//!
//! ```text
//! x_{n+1} = 1 − a x_n² + y_n
//! y_{n+1} = b x_n
//! ```
//!
//! Standard parameters a = 1.4, b = 0.3 ([`Henon::default`]).
//!
//! Known answers (for later tests):
//!
//! - Lyapunov exponents λ = 0.41922, −1.62319 (base e, per iteration; J. C. Sprott,
//!   *Chaos and Time-Series Analysis*, Oxford 2003, Appendix A); their sum is
//!   `ln |det J| = ln b = −1.20397` at every point.
//! - Kaplan–Yorke dimension 1.2583; correlation dimension D₂ ≈ 1.21 (Grassberger &
//!   Procaccia 1983: 1.21 ± 0.01).
//! - Fixed points `x* = (−(1 − b) ± √((1 − b)² + 4a)) / (2a)`, `y* = b x*`.

use crate::system::DiscreteMap;
use serde::{Deserialize, Serialize};

/// The Hénon map's parameters; the type is the map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Henon {
    /// Parameter a (strength of the fold).
    pub a: f64,
    /// Parameter b (contraction; `det J = −b`).
    pub b: f64,
}

impl Default for Henon {
    /// a = 1.4, b = 0.3.
    fn default() -> Self {
        Henon { a: 1.4, b: 0.3 }
    }
}

impl Henon {
    /// The two fixed points `(x*, b x*)`, the attractor's one first.
    pub fn fixed_points(&self) -> [[f64; 2]; 2] {
        let p = 1.0 - self.b;
        let root = (p * p + 4.0 * self.a).sqrt();
        let x1 = (-p + root) / (2.0 * self.a);
        let x2 = (-p - root) / (2.0 * self.a);
        [[x1, self.b * x1], [x2, self.b * x2]]
    }
}

impl DiscreteMap<2> for Henon {
    #[inline]
    fn iterate(&self, x: &[f64; 2], out: &mut [f64; 2]) {
        out[0] = 1.0 - self.a * x[0] * x[0] + x[1];
        out[1] = self.b * x[0];
    }

    fn jacobian(&self, x: &[f64; 2], jac: &mut [[f64; 2]; 2]) -> bool {
        *jac = [[-2.0 * self.a * x[0], 1.0], [self.b, 0.0]];
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::testing::{map_jacobian_error, SplitMix64, JACOBIAN_RELATIVE_TOLERANCE};

    /// Oracle: central finite differences of `iterate` at 100 random states in the
    /// attractor's box (|x| < 1.5, |y| < 0.45).
    #[test]
    fn jacobian_matches_finite_differences() {
        let map = Henon::default();
        let mut rng = SplitMix64(3);
        let mut worst: f64 = 0.0;
        for _ in 0..100 {
            let x = [rng.uniform(-1.5, 1.5), rng.uniform(-0.45, 0.45)];
            worst = worst.max(map_jacobian_error(&map, &x));
        }
        eprintln!("henon jacobian: worst relative error {worst:.3e}");
        assert!(worst < JACOBIAN_RELATIVE_TOLERANCE);
    }

    /// Oracle: the fixed-point formula (rounding, 1e-14) and `det J = −b`.
    #[test]
    fn fixed_points_are_fixed() {
        let map = Henon::default();
        for p in map.fixed_points() {
            let mut out = [0.0; 2];
            map.iterate(&p, &mut out);
            assert!((out[0] - p[0]).abs() < 1e-14 && (out[1] - p[1]).abs() < 1e-14);
            let mut jac = [[0.0; 2]; 2];
            map.jacobian(&p, &mut jac);
            let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
            assert!((det + map.b).abs() < 1e-15);
        }
    }
}
