//! Forward-mode automatic differentiation with dual numbers, for exact Jacobians of
//! right-hand sides written once for any scalar type.
//!
//! A [`Dual<N>`] carries a value and its gradient with respect to N seeds. A system whose
//! right-hand side is written generically over [`Scalar`] ([`GenericRhs`]) gets its Jacobian by
//! one evaluation on dual numbers seeded with the identity ([`dual_jacobian`]): exact to
//! rounding, no step size to choose (unlike finite differences), no hand-written derivative to
//! get wrong (unlike an analytic Jacobian). [`DualJacobian`] wraps such a system so that its
//! `DynamicalSystem::jacobian` is the dual-number one; the Lyapunov QR method then uses it as
//! an analytic Jacobian. Implemented for the reference flows Lorenz, Rössler and Duffing.

use crate::reference::{Duffing, Lorenz, Rossler};
use crate::system::DynamicalSystem;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A dual number: value `v` and gradient `d` (∂v/∂seedₖ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value.
    pub v: f64,
    /// The gradient with respect to the N seeds.
    pub d: [f64; N],
}

impl<const N: usize> Dual<N> {
    /// A constant (zero gradient).
    pub fn constant(v: f64) -> Self {
        Dual { v, d: [0.0; N] }
    }
    /// The k-th seed variable with value `v` (gradient e_k).
    pub fn variable(v: f64, k: usize) -> Self {
        let mut d = [0.0; N];
        d[k] = 1.0;
        Dual { v, d }
    }
    fn map(self, v: f64, dv: f64) -> Self {
        let mut d = self.d;
        for x in &mut d {
            *x *= dv;
        }
        Dual { v, d }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        let mut d = self.d;
        for k in 0..N {
            d[k] += o.d[k];
        }
        Dual { v: self.v + o.v, d }
    }
}
impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        let mut d = self.d;
        for k in 0..N {
            d[k] -= o.d[k];
        }
        Dual { v: self.v - o.v, d }
    }
}
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let mut d = [0.0; N];
        for k in 0..N {
            d[k] = self.d[k] * o.v + self.v * o.d[k];
        }
        Dual { v: self.v * o.v, d }
    }
}
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let mut d = [0.0; N];
        for k in 0..N {
            d[k] = (self.d[k] - self.v * inv * o.d[k]) * inv;
        }
        Dual { v: self.v * inv, d }
    }
}
impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    fn neg(self) -> Self {
        self.map(-self.v, -1.0)
    }
}

/// The operations a generic right-hand side may use.
pub trait Scalar:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// A constant.
    fn c(v: f64) -> Self;
    /// sin.
    fn sin(self) -> Self;
    /// cos.
    fn cos(self) -> Self;
    /// exp.
    fn exp(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Arctangent.
    fn atan(self) -> Self;
    /// Four-quadrant arctangent of `self / x` (`self` is y).
    fn atan2(self, x: Self) -> Self;
    /// Absolute value (derivative sign(v); 0 at v = 0).
    fn abs(self) -> Self;
    /// `self^p` for a real constant exponent.
    fn powf(self, p: f64) -> Self;
    /// The value (the real part of a dual number), for branches.
    fn value(self) -> f64;
}

impl Scalar for f64 {
    fn c(v: f64) -> Self {
        v
    }
    fn sin(self) -> Self {
        f64::sin(self)
    }
    fn cos(self) -> Self {
        f64::cos(self)
    }
    fn exp(self) -> Self {
        f64::exp(self)
    }
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    fn atan(self) -> Self {
        f64::atan(self)
    }
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
    fn abs(self) -> Self {
        f64::abs(self)
    }
    fn powf(self, p: f64) -> Self {
        f64::powf(self, p)
    }
    fn value(self) -> f64 {
        self
    }
}

impl<const N: usize> Scalar for Dual<N> {
    fn c(v: f64) -> Self {
        Dual::constant(v)
    }
    fn sin(self) -> Self {
        self.map(self.v.sin(), self.v.cos())
    }
    fn cos(self) -> Self {
        self.map(self.v.cos(), -self.v.sin())
    }
    fn exp(self) -> Self {
        let e = self.v.exp();
        self.map(e, e)
    }
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        self.map(r, 0.5 / r)
    }
    fn atan(self) -> Self {
        self.map(self.v.atan(), 1.0 / (1.0 + self.v * self.v))
    }
    fn atan2(self, x: Self) -> Self {
        // d atan2(y, x) = (x dy − y dx) / (x² + y²).
        let r2 = x.v * x.v + self.v * self.v;
        let mut d = [0.0; N];
        for k in 0..N {
            d[k] = (x.v * self.d[k] - self.v * x.d[k]) / r2;
        }
        Dual {
            v: self.v.atan2(x.v),
            d,
        }
    }
    fn abs(self) -> Self {
        let s = if self.v > 0.0 {
            1.0
        } else if self.v < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.map(self.v.abs(), s)
    }
    fn powf(self, p: f64) -> Self {
        self.map(self.v.powf(p), p * self.v.powf(p - 1.0))
    }
    fn value(self) -> f64 {
        self.v
    }
}

/// A right-hand side written once for any [`Scalar`].
pub trait GenericRhs<const N: usize> {
    /// `dx = f(t, x)` for scalars of type `T`.
    fn rhs_generic<T: Scalar>(&self, t: f64, x: &[T; N], dx: &mut [T; N]);
}

/// The Jacobian ∂f/∂x at `(t, x)` by forward-mode dual numbers (row i = ∂f_i/∂x).
pub fn dual_jacobian<S: GenericRhs<N>, const N: usize>(
    sys: &S,
    t: f64,
    x: &[f64; N],
) -> [[f64; N]; N] {
    let xd: [Dual<N>; N] = std::array::from_fn(|k| Dual::variable(x[k], k));
    let mut dx = [Dual::constant(0.0); N];
    sys.rhs_generic(t, &xd, &mut dx);
    std::array::from_fn(|i| dx[i].d)
}

/// A system whose `jacobian` is computed by dual numbers from its generic right-hand side.
pub struct DualJacobian<S>(pub S);

impl<S: DynamicalSystem<N> + GenericRhs<N>, const N: usize> DynamicalSystem<N> for DualJacobian<S> {
    type Inputs = S::Inputs;
    fn inputs(&self, t: f64) -> S::Inputs {
        self.0.inputs(t)
    }
    fn rhs_with(&self, t: f64, u: &S::Inputs, x: &[f64; N], dx: &mut [f64; N]) {
        self.0.rhs_with(t, u, x, dx)
    }
    fn input_period(&self) -> Option<f64> {
        self.0.input_period()
    }
    fn jacobian(&self, t: f64, x: &[f64; N], jac: &mut [[f64; N]; N]) -> bool {
        *jac = dual_jacobian(&self.0, t, x);
        true
    }
}

impl GenericRhs<3> for Lorenz {
    fn rhs_generic<T: Scalar>(&self, _t: f64, x: &[T; 3], dx: &mut [T; 3]) {
        dx[0] = T::c(self.sigma) * (x[1] - x[0]);
        dx[1] = x[0] * (T::c(self.rho) - x[2]) - x[1];
        dx[2] = x[0] * x[1] - T::c(self.beta) * x[2];
    }
}

impl GenericRhs<3> for Rossler {
    fn rhs_generic<T: Scalar>(&self, _t: f64, x: &[T; 3], dx: &mut [T; 3]) {
        dx[0] = -x[1] - x[2];
        dx[1] = x[0] + T::c(self.a) * x[1];
        dx[2] = T::c(self.b) + x[2] * (x[0] - T::c(self.c));
    }
}

impl GenericRhs<2> for Duffing {
    fn rhs_generic<T: Scalar>(&self, t: f64, x: &[T; 2], dx: &mut [T; 2]) {
        let q = x[0];
        dx[0] = x[1];
        dx[1] = -T::c(self.delta) * x[1] - T::c(self.alpha) * q - T::c(self.beta) * q * q * q
            + T::c(self.gamma * (self.omega * t).cos());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Oracle: the hand-written analytic Jacobians of the reference systems; dual numbers are
    /// exact up to rounding, so they agree to 1e-12 (relative to the entries' size) at random
    /// states. The generic rhs on f64 equals the system's rhs exactly.
    #[test]
    fn dual_jacobians_equal_analytic_ones() {
        const ROUNDING: f64 = 1e-12;
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 20.0 - 10.0
        };
        for _ in 0..100 {
            let x = [rnd(), rnd(), rnd()];
            for sys in [Lorenz::default()] {
                let mut a = [[0.0; 3]; 3];
                assert!(sys.jacobian(0.0, &x, &mut a));
                let d = dual_jacobian(&sys, 0.0, &x);
                for i in 0..3 {
                    for j in 0..3 {
                        assert!((a[i][j] - d[i][j]).abs() <= ROUNDING * (1.0 + a[i][j].abs()));
                    }
                }
                let (mut f1, mut f2) = ([0.0; 3], [0.0; 3]);
                sys.rhs(0.0, &x, &mut f1);
                sys.rhs_generic(0.0, &x, &mut f2);
                assert_eq!(f1, f2);
            }
            let r = Rossler::default();
            let mut a = [[0.0; 3]; 3];
            assert!(r.jacobian(0.0, &x, &mut a));
            let d = dual_jacobian(&r, 0.0, &x);
            assert!((0..3)
                .all(|i| (0..3)
                    .all(|j| (a[i][j] - d[i][j]).abs() <= ROUNDING * (1.0 + a[i][j].abs()))));
            let u = Duffing::ueda();
            let y = [x[0], x[1]];
            let mut a = [[0.0; 2]; 2];
            assert!(u.jacobian(x[2], &y, &mut a));
            let d = dual_jacobian(&u, x[2], &y);
            assert!((0..2)
                .all(|i| (0..2)
                    .all(|j| (a[i][j] - d[i][j]).abs() <= ROUNDING * (1.0 + a[i][j].abs()))));
        }
    }

    /// Oracle: the Lorenz QR spectrum with the dual-number Jacobian equals the one with the
    /// analytic Jacobian (same steps, Jacobians equal to rounding): 1e-10.
    #[test]
    fn dual_jacobian_spectrum_equals_analytic_spectrum() {
        use crate::analysis::lyapunov::{spectrum_flow, JacobianSource, QrSettings};
        const SAME: f64 = 1e-10;
        let qs = QrSettings {
            reorthonormalisation_interval: 10,
            transient_intervals: 100,
            measured_intervals: 2000,
            jacobian: JacobianSource::Analytic,
            record_every: 100,
            ..QrSettings::default()
        };
        let x0 = [1.0, 1.0, 1.0];
        let a = spectrum_flow(&Lorenz::default(), 0.0, x0, 0.01, &qs).unwrap();
        let d = spectrum_flow(&DualJacobian(Lorenz::default()), 0.0, x0, 0.01, &qs).unwrap();
        for k in 0..3 {
            assert!(
                (a.exponents[k] - d.exponents[k]).abs() < SAME,
                "{:?} vs {:?}",
                a.exponents,
                d.exponents
            );
        }
    }

    /// Quotient and elementary-function rules against closed forms at a point.
    #[test]
    fn dual_arithmetic_rules() {
        let x = Dual::<1>::variable(0.7, 0);
        let f = (x * x + Dual::c(1.0)) / x.sqrt() - x.sin() * x.exp() + x.cos();
        // f(x) = (x² + 1)/√x − sin x·eˣ + cos x.
        let v = 0.7f64;
        let df = (2.0 * v * v.sqrt() - (v * v + 1.0) * 0.5 / v.sqrt()) / v
            - (v.cos() * v.exp() + v.sin() * v.exp())
            - v.sin();
        assert!((f.d[0] - df).abs() < 1e-14, "{} vs {df}", f.d[0]);
    }

    /// Oracle: the derivatives of atan, atan2, abs and powf against central differences of the
    /// f64 functions (step 1e-6, tolerance 1e-8), at points in all four quadrants for atan2.
    #[test]
    fn new_elementary_functions_differentiate_correctly() {
        let fd = |f: &dyn Fn(f64) -> f64, x: f64| (f(x + 1e-6) - f(x - 1e-6)) / 2e-6;
        for &x in &[-2.0, -0.3, 0.4, 1.7] {
            let d = Dual::<1>::variable(x, 0);
            assert!((d.atan().d[0] - fd(&f64::atan, x)).abs() < 1e-8);
            assert!((d.abs().d[0] - fd(&f64::abs, x)).abs() < 1e-8);
            if x > 0.0 {
                assert!((d.powf(2.5).d[0] - fd(&|v: f64| v.powf(2.5), x)).abs() < 1e-7);
            }
            for &y in &[-1.3, 0.8] {
                let dy = Dual::<2>::variable(y, 0);
                let dx = Dual::<2>::variable(x, 1);
                let a = dy.atan2(dx);
                assert!((a.v - y.atan2(x)).abs() < 1e-15);
                assert!((a.d[0] - fd(&|v: f64| v.atan2(x), y)).abs() < 1e-8);
                assert!((a.d[1] - fd(&|v: f64| y.atan2(v), x)).abs() < 1e-8);
            }
        }
    }
}
