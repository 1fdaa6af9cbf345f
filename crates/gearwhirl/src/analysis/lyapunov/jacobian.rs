//! Jacobians for the tangent dynamics: the system's analytic one, or central finite
//! differences of the right-hand side (flows) or of the map (maps).

use super::{JacobianCounts, JacobianSource};
use crate::system::{DiscreteMap, DynamicalSystem};

/// Relative step of the central differences: `ε^{1/3} ≈ 6.06e-6` balances the truncation
/// error `h²|f‴|/6` against the rounding error `ε|f|/h`, so the derivative is accurate to
/// about `ε^{2/3} ≈ 4e-11` relative for a smooth right-hand side of unit scale.
const FD_RELATIVE_STEP: f64 = 6.055_454_452_393_343e-6;

/// The difference step for component value `v`: relative for large values, absolute
/// (`FD_RELATIVE_STEP`) below 1.
#[inline(always)]
fn fd_step(v: f64) -> f64 {
    FD_RELATIVE_STEP * v.abs().max(1.0)
}

/// Central finite-difference Jacobian `∂f/∂x` of a flow at `(t, x)` with the inputs `u` for
/// time `t`: column `j` is `(f(x + hⱼeⱼ) − f(x − hⱼeⱼ)) / (2hⱼ)`, with
/// `hⱼ = 6.06e-6·max(1, |xⱼ|)` (the actually representable difference is used). Costs `2N`
/// evaluations of `rhs_with`. Across a kink of the right-hand side (closer than `hⱼ`) it
/// returns the secant slope.
pub fn finite_difference_jacobian<S, const N: usize>(
    sys: &S,
    t: f64,
    u: &S::Inputs,
    x: &[f64; N],
    jac: &mut [[f64; N]; N],
) where
    S: DynamicalSystem<N>,
{
    let mut fp = [0.0; N];
    let mut fm = [0.0; N];
    let mut xs = *x;
    for j in 0..N {
        let h = fd_step(x[j]);
        let xp = x[j] + h;
        let xm = x[j] - h;
        xs[j] = xp;
        sys.rhs_with(t, u, &xs, &mut fp);
        xs[j] = xm;
        sys.rhs_with(t, u, &xs, &mut fm);
        xs[j] = x[j];
        let inv = 1.0 / (xp - xm);
        for i in 0..N {
            jac[i][j] = (fp[i] - fm[i]) * inv;
        }
    }
}

/// Central finite-difference Jacobian `∂g/∂x` of a map at `x` (as
/// [`finite_difference_jacobian`], with `iterate` in place of `rhs_with`).
pub fn finite_difference_map_jacobian<M, const N: usize>(
    map: &M,
    x: &[f64; N],
    jac: &mut [[f64; N]; N],
) where
    M: DiscreteMap<N>,
{
    let mut fp = [0.0; N];
    let mut fm = [0.0; N];
    let mut xs = *x;
    for j in 0..N {
        let h = fd_step(x[j]);
        let xp = x[j] + h;
        let xm = x[j] - h;
        xs[j] = xp;
        map.iterate(&xs, &mut fp);
        xs[j] = xm;
        map.iterate(&xs, &mut fm);
        xs[j] = x[j];
        let inv = 1.0 / (xp - xm);
        for i in 0..N {
            jac[i][j] = (fp[i] - fm[i]) * inv;
        }
    }
}

/// The flow Jacobian at `(t, x)` from `source`, counting which kind was used.
#[inline(always)]
pub(super) fn flow_jacobian<S, const N: usize>(
    sys: &S,
    source: JacobianSource,
    t: f64,
    u: &S::Inputs,
    x: &[f64; N],
    jac: &mut [[f64; N]; N],
    counts: &mut JacobianCounts,
) where
    S: DynamicalSystem<N>,
{
    if source == JacobianSource::Analytic && sys.jacobian(t, x, jac) {
        counts.analytic += 1;
    } else {
        finite_difference_jacobian(sys, t, u, x, jac);
        counts.finite_difference += 1;
    }
}

/// The map Jacobian at `x` from `source`, counting which kind was used.
#[inline(always)]
pub(super) fn map_jacobian<M, const N: usize>(
    map: &M,
    source: JacobianSource,
    x: &[f64; N],
    jac: &mut [[f64; N]; N],
    counts: &mut JacobianCounts,
) where
    M: DiscreteMap<N>,
{
    if source == JacobianSource::Analytic && map.jacobian(x, jac) {
        counts.analytic += 1;
    } else {
        finite_difference_map_jacobian(map, x, jac);
        counts.finite_difference += 1;
    }
}
