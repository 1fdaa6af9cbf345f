//! The forced Duffing oscillator.
//!
//! ```text
//! x'' + δ x' + α x + β x³ = γ cos ω t
//! ```
//!
//! as the first-order system `x' = v`, `v' = −δ v − α x − β x³ + γ cos ω t` with state
//! `[x, v]`. The forcing `cos ω t` is the system's [`DynamicalSystem::Inputs`] and its period
//! `2π/ω` is [`DynamicalSystem::input_period`], so fixed-step integrators tabulate it and the
//! stroboscopic (period-`2π/ω`) Poincaré map is the natural section.
//!
//! Presets: [`Duffing::ueda`] (also [`Default`]) is Ueda's `x'' + 0.05 x' + x³ = 7.5 cos t`
//! (δ = 0.05, α = 0, β = 1, γ = 7.5, ω = 1), whose stroboscopic section shows the chaotic
//! "Japanese attractor" (Y. Ueda, "Randomly transitional phenomena in the system governed by
//! Duffing's equation", J. Stat. Phys. 20, 181–196, 1979).
//!
//! Known answers (for later tests): for β = 0 the system is the linear forced oscillator
//! (see [`super::ForcedLinearOscillator`]); the unforced undamped system conserves
//! `E = v²/2 + α x²/2 + β x⁴/4`.

use crate::system::DynamicalSystem;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// The Duffing oscillator's parameters; the type is the system.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Duffing {
    /// Linear damping δ.
    pub delta: f64,
    /// Linear stiffness α.
    pub alpha: f64,
    /// Cubic stiffness β.
    pub beta: f64,
    /// Forcing amplitude γ.
    pub gamma: f64,
    /// Forcing angular frequency ω (> 0 for a periodic forcing).
    pub omega: f64,
}

impl Duffing {
    /// Ueda's chaotic case: δ = 0.05, α = 0, β = 1, γ = 7.5, ω = 1.
    pub fn ueda() -> Self {
        Duffing {
            delta: 0.05,
            alpha: 0.0,
            beta: 1.0,
            gamma: 7.5,
            omega: 1.0,
        }
    }

    /// The energy `v²/2 + α x²/2 + β x⁴/4` (conserved when δ = γ = 0).
    pub fn energy(&self, x: &[f64; 2]) -> f64 {
        0.5 * x[1] * x[1] + 0.5 * self.alpha * x[0] * x[0] + 0.25 * self.beta * x[0].powi(4)
    }
}

impl Default for Duffing {
    /// [`Duffing::ueda`].
    fn default() -> Self {
        Duffing::ueda()
    }
}

impl DynamicalSystem<2> for Duffing {
    /// `cos ω t`.
    type Inputs = f64;

    #[inline]
    fn inputs(&self, t: f64) -> f64 {
        (self.omega * t).cos()
    }

    #[inline]
    fn rhs_with(&self, _t: f64, cos_wt: &f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        let q = x[0];
        dx[0] = x[1];
        dx[1] = -self.delta * x[1] - self.alpha * q - self.beta * q * q * q + self.gamma * cos_wt;
    }

    fn input_period(&self) -> Option<f64> {
        (self.omega > 0.0).then(|| TAU / self.omega)
    }

    fn jacobian(&self, _t: f64, x: &[f64; 2], jac: &mut [[f64; 2]; 2]) -> bool {
        *jac = [
            [0.0, 1.0],
            [-self.alpha - 3.0 * self.beta * x[0] * x[0], -self.delta],
        ];
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::testing::{flow_jacobian_error, SplitMix64, JACOBIAN_RELATIVE_TOLERANCE};

    /// Oracle: central finite differences of `rhs` at 100 random states and times, for the
    /// Ueda preset and a double-well variant (α = −1).
    #[test]
    fn jacobian_matches_finite_differences() {
        let mut rng = SplitMix64(5);
        let mut worst: f64 = 0.0;
        for sys in [
            Duffing::ueda(),
            Duffing {
                delta: 0.3,
                alpha: -1.0,
                beta: 1.0,
                gamma: 0.5,
                omega: 1.2,
            },
        ] {
            for _ in 0..100 {
                let x = [rng.uniform(-4.0, 4.0), rng.uniform(-10.0, 10.0)];
                let t = rng.uniform(0.0, 100.0);
                worst = worst.max(flow_jacobian_error(&sys, t, &x));
            }
        }
        eprintln!("duffing jacobian: worst relative error {worst:.3e}");
        assert!(worst < JACOBIAN_RELATIVE_TOLERANCE);
    }

    /// Oracle: the definitions. Period `2π/ω`; inputs are `cos ω t`; the rhs of the unforced
    /// undamped system is orthogonal to the energy gradient (dE/dt = 0, to rounding).
    #[test]
    fn period_inputs_and_energy() {
        let sys = Duffing::ueda();
        assert_eq!(sys.input_period(), Some(TAU));
        assert_eq!(sys.inputs(0.0), 1.0);
        let free = Duffing {
            delta: 0.0,
            gamma: 0.0,
            alpha: -1.0,
            ..sys
        };
        let x = [1.3, -0.7];
        let mut dx = [0.0; 2];
        free.rhs(0.0, &x, &mut dx);
        let grad = [free.alpha * x[0] + free.beta * x[0].powi(3), x[1]];
        assert!((grad[0] * dx[0] + grad[1] * dx[1]).abs() < 1e-14);
    }
}
