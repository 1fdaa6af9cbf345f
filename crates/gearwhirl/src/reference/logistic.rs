//! The logistic map.
//!
//! ```text
//! x_{n+1} = r x_n (1 − x_n)
//! ```
//!
//! [`Logistic::default`] is r = 4, the fully chaotic case.
//!
//! Known answers (for later tests):
//!
//! - r = 4: Lyapunov exponent λ = ln 2 = 0.693147… per iteration (conjugate to the tent
//!   map; invariant density `1/(π√(x(1 − x)))`).
//! - Period doublings at r₁ = 3, r₂ = 1 + √6 = 3.449490…, accumulating at
//!   r∞ = 3.5699456… (Feigenbaum δ = 4.6692016…); period-3 window opens at
//!   r = 1 + √8 = 3.828427….
//! - Fixed point `x* = 1 − 1/r` with multiplier `2 − r`.

use crate::system::DiscreteMap;
use serde::{Deserialize, Serialize};

/// The logistic map's parameter; the type is the map.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Logistic {
    /// Growth rate r (0 ≤ r ≤ 4 keeps [0, 1] invariant).
    pub r: f64,
}

impl Default for Logistic {
    /// r = 4.
    fn default() -> Self {
        Logistic { r: 4.0 }
    }
}

impl DiscreteMap<1> for Logistic {
    #[inline]
    fn iterate(&self, x: &[f64; 1], out: &mut [f64; 1]) {
        out[0] = self.r * x[0] * (1.0 - x[0]);
    }

    fn jacobian(&self, x: &[f64; 1], jac: &mut [[f64; 1]; 1]) -> bool {
        jac[0][0] = self.r * (1.0 - 2.0 * x[0]);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::testing::{map_jacobian_error, SplitMix64, JACOBIAN_RELATIVE_TOLERANCE};

    /// Oracle: central finite differences of `iterate` at 100 random (x, r) in [0,1]×[2.5,4].
    #[test]
    fn jacobian_matches_finite_differences() {
        let mut rng = SplitMix64(4);
        let mut worst: f64 = 0.0;
        for _ in 0..100 {
            let map = Logistic {
                r: rng.uniform(2.5, 4.0),
            };
            let x = [rng.uniform(0.0, 1.0)];
            worst = worst.max(map_jacobian_error(&map, &x));
        }
        eprintln!("logistic jacobian: worst relative error {worst:.3e}");
        assert!(worst < JACOBIAN_RELATIVE_TOLERANCE);
    }

    /// Oracle: the fixed point `1 − 1/r` and its multiplier `2 − r` (rounding, 1e-14).
    #[test]
    fn fixed_point_and_multiplier() {
        let map = Logistic { r: 2.8 };
        let p = [1.0 - 1.0 / map.r];
        let mut out = [0.0];
        map.iterate(&p, &mut out);
        assert!((out[0] - p[0]).abs() < 1e-14);
        let mut jac = [[0.0]];
        map.jacobian(&p, &mut jac);
        assert!((jac[0][0] - (2.0 - map.r)).abs() < 1e-14);
    }
}
