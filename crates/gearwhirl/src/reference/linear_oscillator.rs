//! The harmonically forced linear oscillator, with its exact solution.
//!
//! ```text
//! x'' + 2 ζ ω_n x' + ω_n² x = F cos Ω t
//! ```
//!
//! as the first-order system `x' = v`, `v' = −2ζω_n v − ω_n² x + F cos Ω t`, state `[x, v]`.
//!
//! Exact answers (used as test oracles for integrators and sections):
//!
//! - **Steady state** (the periodic particular solution, when `D > 0`):
//!   `x_p(t) = A cos Ωt + B sin Ωt` with `D = (ω_n² − Ω²)² + (2ζω_nΩ)²`,
//!   `A = F (ω_n² − Ω²)/D`, `B = F·2ζω_nΩ/D`; amplitude `F/√D`, phase lag
//!   `φ = atan2(2ζω_nΩ, ω_n² − Ω²)`, i.e. `x_p = (F/√D) cos(Ωt − φ)`.
//! - **Undamped resonance** (`ζ = 0`, `Ω = ω_n`, `D = 0`): no steady state; the particular
//!   solution is the secular `x_p = F t sin(Ωt) / (2Ω)`.
//! - **General solution** from `(x₀, v₀)` at `t₀`: `x = x_p + x_h`, with the homogeneous
//!   part (τ = t − t₀, `x_h0 = x₀ − x_p(t₀)`, `v_h0 = v₀ − v_p(t₀)`, `λ = ω_n²(1 − ζ²)`)
//!   `x_h = e^{−ζω_nτ} [x_h0 C(τ) + (v_h0 + ζω_n x_h0) S(τ)]`, where `C = cos(√λ τ)`,
//!   `S = sin(√λ τ)/√λ` when underdamped, `C = cosh(√−λ τ)`, `S = sinh(√−λ τ)/√−λ` when
//!   overdamped and `C = 1`, `S = τ` when critically damped. This form is continuous
//!   through ζ = 1 and has no cancellation near it.
//! - The stroboscopic map at the forcing period is affine with fixed point `x_p(t₀)`.

use crate::system::DynamicalSystem;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// The forced linear oscillator's parameters; the type is the system.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ForcedLinearOscillator {
    /// Damping ratio ζ (≥ 0 for a stable oscillator).
    pub damping_ratio: f64,
    /// Natural angular frequency ω_n (> 0).
    pub natural_frequency: f64,
    /// Forcing amplitude F (per unit mass).
    pub force_amplitude: f64,
    /// Forcing angular frequency Ω.
    pub forcing_frequency: f64,
}

impl Default for ForcedLinearOscillator {
    /// ζ = 0.05, ω_n = 1, F = 1, Ω = 1.3: lightly damped, forced above resonance (the
    /// preset's default; the stroboscopic section is the single point `steady_state(0)`).
    fn default() -> Self {
        ForcedLinearOscillator {
            damping_ratio: 0.05,
            natural_frequency: 1.0,
            force_amplitude: 1.0,
            forcing_frequency: 1.3,
        }
    }
}

impl ForcedLinearOscillator {
    /// `D = (ω_n² − Ω²)² + (2ζω_nΩ)²`; zero only at undamped resonance.
    fn denominator(&self) -> f64 {
        let detuning = self.natural_frequency.powi(2) - self.forcing_frequency.powi(2);
        let damping = 2.0 * self.damping_ratio * self.natural_frequency * self.forcing_frequency;
        detuning * detuning + damping * damping
    }

    /// Cosine and sine coefficients `(A, B)` of the steady state.
    fn phasor(&self) -> (f64, f64) {
        let d = self.denominator();
        let detuning = self.natural_frequency.powi(2) - self.forcing_frequency.powi(2);
        let damping = 2.0 * self.damping_ratio * self.natural_frequency * self.forcing_frequency;
        (
            self.force_amplitude * detuning / d,
            self.force_amplitude * damping / d,
        )
    }

    /// Steady-state amplitude `|F|/√D` (infinite at undamped resonance).
    pub fn steady_state_amplitude(&self) -> f64 {
        self.force_amplitude.abs() / self.denominator().sqrt()
    }

    /// Steady-state phase lag `φ = atan2(2ζω_nΩ, ω_n² − Ω²)` behind the forcing (radians).
    pub fn steady_state_phase(&self) -> f64 {
        (2.0 * self.damping_ratio * self.natural_frequency * self.forcing_frequency)
            .atan2(self.natural_frequency.powi(2) - self.forcing_frequency.powi(2))
    }

    /// The periodic steady state `[x_p(t), v_p(t)]`. Not finite at undamped resonance
    /// (`ζ = 0`, `Ω = ω_n`), where no steady state exists.
    pub fn steady_state(&self, t: f64) -> [f64; 2] {
        let (a, b) = self.phasor();
        let w = self.forcing_frequency;
        let (s, c) = (w * t).sin_cos();
        [a * c + b * s, w * (b * c - a * s)]
    }

    /// A particular solution `[x_p, v_p]`: the steady state, or the secular
    /// `F t sin(Ωt)/(2Ω)` at undamped resonance.
    pub fn particular_solution(&self, t: f64) -> [f64; 2] {
        if self.denominator() > 0.0 {
            self.steady_state(t)
        } else {
            let w = self.forcing_frequency;
            let k = self.force_amplitude / (2.0 * w);
            let (s, c) = (w * t).sin_cos();
            [k * t * s, k * (s + w * t * c)]
        }
    }

    /// The exact state at time `t` of the trajectory through `x0 = [x, v]` at `t0`.
    pub fn solution(&self, t0: f64, x0: [f64; 2], t: f64) -> [f64; 2] {
        let p0 = self.particular_solution(t0);
        let pt = self.particular_solution(t);
        let xh0 = x0[0] - p0[0];
        let vh0 = x0[1] - p0[1];
        let wn = self.natural_frequency;
        let zeta = self.damping_ratio;
        let tau = t - t0;
        let lambda = wn * wn * (1.0 - zeta * zeta);
        let (c, s) = if lambda > 0.0 {
            let wd = lambda.sqrt();
            ((wd * tau).cos(), (wd * tau).sin() / wd)
        } else if lambda < 0.0 {
            let ws = (-lambda).sqrt();
            ((ws * tau).cosh(), (ws * tau).sinh() / ws)
        } else {
            (1.0, tau)
        };
        let decay = (-zeta * wn * tau).exp();
        let b = vh0 + zeta * wn * xh0;
        let xh = decay * (xh0 * c + b * s);
        let vh = decay * (b * c - lambda * xh0 * s) - zeta * wn * xh;
        [pt[0] + xh, pt[1] + vh]
    }
}

impl DynamicalSystem<2> for ForcedLinearOscillator {
    /// `cos Ω t`.
    type Inputs = f64;

    #[inline]
    fn inputs(&self, t: f64) -> f64 {
        (self.forcing_frequency * t).cos()
    }

    #[inline]
    fn rhs_with(&self, _t: f64, cos_wt: &f64, x: &[f64; 2], dx: &mut [f64; 2]) {
        let wn = self.natural_frequency;
        dx[0] = x[1];
        dx[1] =
            -2.0 * self.damping_ratio * wn * x[1] - wn * wn * x[0] + self.force_amplitude * cos_wt;
    }

    fn input_period(&self) -> Option<f64> {
        (self.forcing_frequency > 0.0).then(|| TAU / self.forcing_frequency)
    }

    fn jacobian(&self, _t: f64, _x: &[f64; 2], jac: &mut [[f64; 2]; 2]) -> bool {
        let wn = self.natural_frequency;
        *jac = [[0.0, 1.0], [-wn * wn, -2.0 * self.damping_ratio * wn]];
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::testing::{flow_jacobian_error, SplitMix64, JACOBIAN_RELATIVE_TOLERANCE};

    /// ODE residual allowed, relative to the size of the terms (`|F| + ω_n²|x| + …`): the
    /// analytic residual is pure rounding (~1e-16 per term); the finite-difference one uses
    /// an 8th-order central stencil with step 1e-2, truncation ~h⁸Ω⁹|x|/630 ≈ 1e-19 and
    /// rounding ~ε|x|/h ≈ 2e-14. 1e-12 covers both.
    const RESIDUAL_TOLERANCE: f64 = 1e-12;

    fn cases() -> Vec<ForcedLinearOscillator> {
        let mk = |z, wn, f, w| ForcedLinearOscillator {
            damping_ratio: z,
            natural_frequency: wn,
            force_amplitude: f,
            forcing_frequency: w,
        };
        vec![
            mk(0.05, 1.3, 0.7, 1.1),
            mk(0.0, 1.0, 1.0, 0.5),
            mk(0.0, 1.0, 1.0, 1.0), // undamped resonance: secular particular solution
            mk(0.3, 2.0, -2.0, 2.0),
            mk(1.0, 1.5, 1.0, 0.8),      // critical
            mk(2.5, 1.0, 0.3, 3.0),      // overdamped
            mk(0.999999, 1.0, 1.0, 1.0), // just below critical
        ]
    }

    /// `dx/dt` of a trajectory by an 8th-order central difference with step `h`.
    fn derivative(f: impl Fn(f64) -> [f64; 2], t: f64, h: f64) -> [f64; 2] {
        const W: [f64; 4] = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];
        let mut d = [0.0; 2];
        for (k, w) in W.iter().enumerate() {
            let s = (k + 1) as f64 * h;
            let (p, m) = (f(t + s), f(t - s));
            for i in 0..2 {
                d[i] += w * (p[i] - m[i]) / h;
            }
        }
        d
    }

    fn scale(sys: &ForcedLinearOscillator, x: &[f64; 2]) -> f64 {
        let wn = sys.natural_frequency;
        sys.force_amplitude.abs()
            + wn * wn * x[0].abs()
            + (1.0 + 2.0 * sys.damping_ratio * wn) * x[1].abs()
            + 1e-300
    }

    /// Oracle: the ODE itself. (1) Analytic: with `v_p` the derivative of `x_p` and
    /// `a_p = −Ω² x_p`, `a_p + 2ζω_n v_p + ω_n² x_p − F cos Ωt = 0`; (2) numerical: an
    /// 8th-order finite-difference derivative of `steady_state` equals `rhs`. Both to
    /// `RESIDUAL_TOLERANCE` relative.
    #[test]
    fn steady_state_satisfies_the_ode() {
        let mut worst: f64 = 0.0;
        for sys in cases().into_iter().filter(|s| s.denominator() > 0.0) {
            let w = sys.forcing_frequency;
            let wn = sys.natural_frequency;
            for k in 0..50 {
                let t = -3.0 + 0.37 * k as f64;
                let [x, v] = sys.steady_state(t);
                let a = -w * w * x;
                let residual = a + 2.0 * sys.damping_ratio * wn * v + wn * wn * x
                    - sys.force_amplitude * (w * t).cos();
                let sc = scale(&sys, &[x, v]);
                worst = worst.max(residual.abs() / sc);

                let d = derivative(|s| sys.steady_state(s), t, 1e-2);
                let mut f = [0.0; 2];
                sys.rhs(t, &[x, v], &mut f);
                worst = worst.max((d[0] - f[0]).abs().max((d[1] - f[1]).abs()) / sc);
            }
            // Amplitude and phase agree with the phasor.
            let [x0, _] = sys.steady_state(0.0);
            let expected = sys.steady_state_amplitude() * sys.steady_state_phase().cos();
            assert!((x0 - expected).abs() < 1e-14 * (1.0 + x0.abs()));
        }
        eprintln!("steady state: worst relative ODE residual {worst:.3e}");
        assert!(worst < RESIDUAL_TOLERANCE);
    }

    /// Oracle: the ODE and the initial condition. `solution` reproduces `(x₀, v₀)` at `t₀`
    /// and its finite-difference derivative equals `rhs`, for under-, critically, over- and
    /// nearly critically damped cases and undamped resonance; to `RESIDUAL_TOLERANCE`.
    #[test]
    fn general_solution_satisfies_ode_and_initial_condition() {
        let mut worst: f64 = 0.0;
        let x0 = [0.4, -0.3];
        let t0 = 0.7;
        for sys in cases() {
            let at0 = sys.solution(t0, x0, t0);
            assert!((at0[0] - x0[0]).abs() < 1e-15 && (at0[1] - x0[1]).abs() < 1e-15);
            for k in 1..40 {
                let t = t0 + 0.23 * k as f64;
                let x = sys.solution(t0, x0, t);
                let d = derivative(|s| sys.solution(t0, x0, s), t, 1e-2);
                let mut f = [0.0; 2];
                sys.rhs(t, &x, &mut f);
                worst = worst.max((d[0] - f[0]).abs().max((d[1] - f[1]).abs()) / scale(&sys, &x));
            }
        }
        eprintln!("general solution: worst relative ODE residual {worst:.3e}");
        assert!(worst < RESIDUAL_TOLERANCE);
    }

    /// Oracle: a damped trajectory forgets its initial condition: after 200 natural periods
    /// at ζ = 0.05 the transient has decayed by e^{−0.05·2π·200} ≈ 1e-27.
    #[test]
    fn solution_tends_to_steady_state() {
        let sys = cases()[0];
        let t = 200.0 * TAU / sys.natural_frequency;
        let x = sys.solution(0.0, [3.0, 1.0], t);
        let p = sys.steady_state(t);
        assert!((x[0] - p[0]).abs() < 1e-12 && (x[1] - p[1]).abs() < 1e-12);
    }

    /// Oracle: central finite differences of `rhs` at random states.
    #[test]
    fn jacobian_matches_finite_differences() {
        let mut rng = SplitMix64(6);
        let mut worst: f64 = 0.0;
        for sys in cases() {
            for _ in 0..20 {
                let x = [rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)];
                worst = worst.max(flow_jacobian_error(&sys, rng.uniform(0.0, 10.0), &x));
            }
        }
        eprintln!("linear oscillator jacobian: worst relative error {worst:.3e}");
        assert!(worst < JACOBIAN_RELATIVE_TOLERANCE);
    }
}
