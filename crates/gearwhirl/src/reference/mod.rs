//! Reference systems with known answers.
//!
//! Every analysis is proven on these before it is used on a rotor (`DESIGN.md` §2, §6):
//! each file states the equations, the standard parameters and the published values
//! (Lyapunov spectra, dimensions, bifurcation points) that tests compare against.
//!
//! | system | kind | state | known answers |
//! |---|---|---|---|
//! | [`Lorenz`] | flow | 3 | λ = 0.9056, 0, −14.5723 |
//! | [`Rossler`] | flow | 3 | λ = 0.0714, 0, −5.3943 |
//! | [`Duffing`] | forced flow | 2 | Ueda's chaotic attractor |
//! | [`ForcedLinearOscillator`] | forced flow | 2 | exact solution, steady-state phasor |
//! | [`Henon`] | map | 2 | λ = 0.41922, −1.62319; D₂ ≈ 1.21 |
//! | [`Logistic`] | map | 1 | λ(r = 4) = ln 2; period doublings |
//!
//! All of them provide analytic Jacobians.
//!
//! They are also presets of study files and the command line ([`preset`]: keys, parsing,
//! validation; [`run`]: trajectories with sections, Lyapunov exponents next to the known
//! answer, and the series the time-series estimators analyse):
//!
//! ```
//! use gearwhirl::reference::{ReferenceSource, ReferenceStudy};
//!
//! let sets = [("integration.iterations".to_string(), "100000".to_string())];
//! let study = ReferenceStudy::load(ReferenceSource::Preset("henon"), &sets).unwrap();
//! let l = study.lyapunov(true).unwrap();
//! let spectrum = l.spectrum.as_ref().unwrap();
//! assert!((spectrum.exponents[0] - 0.41922).abs() < 0.01);
//! // The exact constraint: Σλ = ln b.
//! assert!((spectrum.sum - l.known.sum.unwrap()).abs() < 1e-10);
//! assert_eq!(l.unit, "per iteration");
//! ```

pub mod duffing;
pub mod henon;
pub mod kahraman_singh;
pub mod kahraman_singh_study;
pub mod linear_oscillator;
pub mod logistic;
pub mod lorenz;
pub mod preset;
pub mod rossler;
pub mod run;

pub use duffing::Duffing;
pub use henon::Henon;
pub use kahraman_singh::KahramanSingh;
pub use linear_oscillator::ForcedLinearOscillator;
pub use logistic::Logistic;
pub use lorenz::Lorenz;
pub use preset::{ReferenceSource, ReferenceStudy, REFERENCE_PRESETS};
pub use rossler::Rossler;

/// Helpers shared by the reference systems' tests.
#[cfg(test)]
pub(crate) mod testing {
    use crate::system::{DiscreteMap, DynamicalSystem};

    /// Agreement of an analytic Jacobian with central differences, relative to
    /// `max(1, max |J|)`. Central differences with step 1e-6·max(1,|x_i|) have truncation
    /// error ~ h²·|f'''|/6 ≈ 1e-12·|f'''| and rounding ~ ε·|f|/h ≈ 1e-10·|f|; 1e-6 leaves a
    /// wide margin while still catching any wrong entry (which is off by O(1)).
    pub(crate) const JACOBIAN_RELATIVE_TOLERANCE: f64 = 1e-6;

    /// Relative finite-difference step.
    const FD_STEP: f64 = 1e-6;

    /// SplitMix64: a tiny deterministic generator, so tests need no `rand` dependency.
    pub(crate) struct SplitMix64(pub(crate) u64);

    impl SplitMix64 {
        pub(crate) fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }

        /// Uniform in `[lo, hi)`.
        pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
            let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            lo + (hi - lo) * u
        }
    }

    /// Largest difference between the analytic and the central-difference Jacobian of a
    /// flow at `(t, x)`, relative to `max(1, max |J|)`.
    pub(crate) fn flow_jacobian_error<S: DynamicalSystem<N>, const N: usize>(
        sys: &S,
        t: f64,
        x: &[f64; N],
    ) -> f64 {
        let mut jac = [[0.0; N]; N];
        assert!(sys.jacobian(t, x, &mut jac), "no analytic Jacobian");
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 1.0;
        for j in 0..N {
            let h = FD_STEP * x[j].abs().max(1.0);
            let (mut xp, mut xm) = (*x, *x);
            xp[j] += h;
            xm[j] -= h;
            let (mut fp, mut fm) = ([0.0; N], [0.0; N]);
            sys.rhs(t, &xp, &mut fp);
            sys.rhs(t, &xm, &mut fm);
            for i in 0..N {
                let fd = (fp[i] - fm[i]) / (xp[j] - xm[j]);
                worst = worst.max((fd - jac[i][j]).abs());
                scale = scale.max(jac[i][j].abs());
            }
        }
        worst / scale
    }

    /// As [`flow_jacobian_error`], for a map.
    pub(crate) fn map_jacobian_error<M: DiscreteMap<N>, const N: usize>(
        map: &M,
        x: &[f64; N],
    ) -> f64 {
        let mut jac = [[0.0; N]; N];
        assert!(map.jacobian(x, &mut jac), "no analytic Jacobian");
        let mut worst: f64 = 0.0;
        let mut scale: f64 = 1.0;
        for j in 0..N {
            let h = FD_STEP * x[j].abs().max(1.0);
            let (mut xp, mut xm) = (*x, *x);
            xp[j] += h;
            xm[j] -= h;
            let (mut fp, mut fm) = ([0.0; N], [0.0; N]);
            map.iterate(&xp, &mut fp);
            map.iterate(&xm, &mut fm);
            for i in 0..N {
                let fd = (fp[i] - fm[i]) / (xp[j] - xm[j]);
                worst = worst.max((fd - jac[i][j]).abs());
                scale = scale.max(jac[i][j].abs());
            }
        }
        worst / scale
    }
}
