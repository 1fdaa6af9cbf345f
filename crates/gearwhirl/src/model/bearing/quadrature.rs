//! Gauss–Legendre quadrature for the bearing test oracles.
//!
//! The oracles (`short_bearing_quadrature`, `long_bearing_quadrature`, …) integrate smooth
//! pressure fields over arcs whose end points are located separately (cavitation
//! boundaries), so a fixed-order Gauss–Legendre rule on a few panels per arc converges
//! exponentially. This module is crate-private: it is not a general integration library,
//! and nothing in a hot path uses it (it allocates its node table once per oracle call).

/// Newton iteration for the Legendre roots stops when a correction is below this. The roots
/// lie in (−1, 1), so an absolute step of 1e-15 is a few ulps: the nodes are then accurate to
/// round-off and the rule integrates polynomials of degree 2n − 1 to ~1e-15.
const NEWTON_STEP_TOL: f64 = 1e-15;

/// Upper bound on Newton iterations per root. From the Tricomi-type starting guess the
/// iteration converges quadratically in 3–6 steps for any order used here (≤ 64).
const NEWTON_MAX_ITER: usize = 100;

/// An n-point Gauss–Legendre rule on the reference interval [−1, 1].
#[derive(Debug, Clone)]
pub(crate) struct GaussLegendre {
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl GaussLegendre {
    /// Builds the `order`-point rule (order ≥ 1) by Newton iteration on P_n.
    pub(crate) fn new(order: usize) -> Self {
        let n = order.max(1);
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        let nf = n as f64;
        for i in 0..n.div_ceil(2) {
            let mut z = (std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..NEWTON_MAX_ITER {
                // Three-term recurrence for P_n(z) and P_{n−1}(z).
                let (mut p1, mut p2) = (1.0, 0.0);
                for j in 1..=n {
                    let jf = j as f64;
                    let p3 = p2;
                    p2 = p1;
                    p1 = ((2.0 * jf - 1.0) * z * p2 - (jf - 1.0) * p3) / jf;
                }
                dp = nf * (z * p1 - p2) / (z * z - 1.0);
                let step = p1 / dp;
                z -= step;
                if step.abs() < NEWTON_STEP_TOL {
                    break;
                }
            }
            nodes[i] = -z;
            nodes[n - 1 - i] = z;
            let w = 2.0 / ((1.0 - z * z) * dp * dp);
            weights[i] = w;
            weights[n - 1 - i] = w;
        }
        Self { nodes, weights }
    }

    /// The nodes on [−1, 1], ascending (copied once into the fixed-size rules of
    /// `average::fast`).
    pub(crate) fn nodes(&self) -> &[f64] {
        &self.nodes
    }

    /// The weights matching [`Self::nodes`].
    pub(crate) fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// ∫ₐᵇ f on one panel; `f` returns `M` integrands evaluated together.
    pub(crate) fn integrate<const M: usize>(
        &self,
        a: f64,
        b: f64,
        mut f: impl FnMut(f64) -> [f64; M],
    ) -> [f64; M] {
        let half = 0.5 * (b - a);
        let mid = 0.5 * (a + b);
        let mut acc = [0.0; M];
        for (&t, &w) in self.nodes.iter().zip(&self.weights) {
            let v = f(mid + half * t);
            for k in 0..M {
                acc[k] += w * v[k];
            }
        }
        for v in &mut acc {
            *v *= half;
        }
        acc
    }

    /// ∫ₐᵇ f on `panels` equal panels (at least one).
    pub(crate) fn integrate_composite<const M: usize>(
        &self,
        a: f64,
        b: f64,
        panels: usize,
        mut f: impl FnMut(f64) -> [f64; M],
    ) -> [f64; M] {
        let n = panels.max(1);
        let width = (b - a) / n as f64;
        let mut acc = [0.0; M];
        for k in 0..n {
            let lo = a + width * k as f64;
            let hi = if k + 1 == n { b } else { lo + width };
            let v = self.integrate(lo, hi, &mut f);
            for m in 0..M {
                acc[m] += v[m];
            }
        }
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off level for sums of O(1) weights and nodes: the rule is exact for these
    /// integrands, so only round-off (a few ulps times the order) separates it from the truth.
    const EXACT_TOL: f64 = 1e-13;

    /// Oracle: exact integrals of monomials, ∫₋₁¹ tᵏ dt = 2/(k+1) for even k, 0 for odd k,
    /// which an n-point rule reproduces for k ≤ 2n − 1. Tolerance [`EXACT_TOL`].
    #[test]
    fn integrates_polynomials_exactly() {
        for n in [1usize, 2, 5, 8, 12, 16, 33] {
            let gl = GaussLegendre::new(n);
            for k in 0..(2 * n) {
                let [v] = gl.integrate(-1.0, 1.0, |t| [t.powi(k as i32)]);
                let exact = if k % 2 == 0 {
                    2.0 / (k as f64 + 1.0)
                } else {
                    0.0
                };
                assert!((v - exact).abs() < EXACT_TOL, "n={n} k={k}: {v} vs {exact}");
            }
        }
    }

    /// Oracle: ∫₀^π sin = 2 and ∫₀^π 1/(1 + 0.9 cos θ)³ dθ = π(2 + ε²)/(2(1 − ε²)^{5/2})
    /// (Booker's integral, ε = 0.9, a sharply peaked integrand). Tolerance 1e-12 relative:
    /// 32 panels of 12 points resolve the peak of width ~√(2(1−ε)/ε) ≈ 0.47 to round-off.
    #[test]
    fn composite_rule_on_peaked_integrand() {
        let gl = GaussLegendre::new(12);
        let [s] = gl.integrate_composite(0.0, std::f64::consts::PI, 4, |t| [t.sin()]);
        assert!((s - 2.0).abs() < 1e-14);
        let e: f64 = 0.9;
        let [b] = gl.integrate_composite(0.0, std::f64::consts::PI, 32, |t| {
            [(1.0 + e * t.cos()).powi(-3)]
        });
        let exact = std::f64::consts::PI * (2.0 + e * e) / (2.0 * (1.0 - e * e).powf(2.5));
        assert!(((b - exact) / exact).abs() < 1e-12, "{b} vs {exact}");
    }
}
