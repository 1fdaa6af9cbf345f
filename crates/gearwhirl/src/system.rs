//! The *system* role: what evolves.
//!
//! A continuous-time system `x' = f(t, x)` implements [`DynamicalSystem`] with a
//! fixed-size state `[f64; N]`; a map `x_{n+1} = g(x_n)` implements [`DiscreteMap`].
//! Integrators, observers and analyses are generic over these traits and are
//! monomorphised, so a hot loop over a concrete model has no dynamic dispatch.
//!
//! Explicit time dependence (forcing) is split off through [`DynamicalSystem::Inputs`]:
//! a fixed-step integrator evaluates the inputs once per distinct stage time and, when the
//! system declares a period ([`DynamicalSystem::input_period`]) that the step divides,
//! tabulates them once per period. This is what lets a rotor model driven by
//! `cos τ`, `sin τ`, `cos z_p τ` run without a transcendental call per stage.

use std::fmt;

/// Why a state is not admissible (reported by [`DynamicalSystem::check_state`]).
#[derive(Debug, Clone, PartialEq)]
pub enum StateFault {
    /// A component is NaN or infinite.
    NonFinite {
        /// Index of the offending component.
        index: usize,
    },
    /// The fluid film closed: eccentricity ratio reached the limit.
    FilmRupture {
        /// Eccentricity ratio reached (in units of the radial clearance).
        eccentricity_ratio: f64,
    },
    /// The film closed inside the model's eccentricity limit: a deformable (Level-2) film whose
    /// journal pressed the bush until the film thickness reached zero, a state the film law
    /// cannot carry (it has no contact load). Found by [`DynamicalSystem::explain_fault`]
    /// from the last admissible state, where otherwise the run would stop on the non-finite
    /// force it caused.
    FilmClosed {
        /// Eccentricity ratio (rigid clearance C = 1) of the first extrapolated state between
        /// the last admissible one and the failed step at which the film law reported the
        /// film closed.
        eccentricity_ratio: f64,
    },
    /// A component exceeded the divergence bound.
    BeyondBound {
        /// Index of the offending component.
        index: usize,
        /// Its value.
        value: f64,
        /// The bound.
        bound: f64,
    },
}

impl fmt::Display for StateFault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StateFault::NonFinite { index } => write!(f, "state component {index} is not finite"),
            StateFault::FilmRupture { eccentricity_ratio } => write!(
                f,
                "film thickness reached zero (eccentricity ratio {eccentricity_ratio:.6} >= limit)"
            ),
            StateFault::FilmClosed { eccentricity_ratio } => write!(
                f,
                "the film closed (the journal reached the bush at eccentricity ratio \
                 {eccentricity_ratio:.4}, film thickness zero; the film law carries no contact \
                 load there)"
            ),
            StateFault::BeyondBound {
                index,
                value,
                bound,
            } => write!(
                f,
                "state component {index} = {value:.6e} is beyond the bound {bound:.3e}"
            ),
        }
    }
}

/// Whether every component of `x` is finite and at most `bound` in absolute value (`bound`
/// may be ∞). The hot-loop form of the state guards, in integer arithmetic: for a
/// non-negative double the IEEE-754 bit pattern orders like the value, +∞ and every NaN lie
/// above the largest finite one, so the largest `|v|` bit pattern (sign bit cleared) is compared
/// once with that of `min(bound, f64::MAX)`. No branch per component; callers scan for the
/// offending index only when it returns `false`.
#[inline(always)]
pub fn finite_and_within<const N: usize>(x: &[f64; N], bound: f64) -> bool {
    const ABS: u64 = 0x7FFF_FFFF_FFFF_FFFF;
    let limit = if bound < f64::MAX { bound } else { f64::MAX };
    let mut largest = 0u64;
    for &v in x {
        largest = largest.max(v.to_bits() & ABS);
    }
    largest <= limit.to_bits()
}

/// A system of first-order ODEs `x' = f(t, x)` with `N` states.
pub trait DynamicalSystem<const N: usize> {
    /// Explicit-time inputs precomputed for one time instant (forcing phases, for example).
    /// Autonomous systems use `()`.
    type Inputs: Copy;

    /// The inputs at time `t`.
    fn inputs(&self, t: f64) -> Self::Inputs;

    /// The right-hand side at time `t`, given the inputs for that time.
    fn rhs_with(&self, t: f64, inputs: &Self::Inputs, x: &[f64; N], dx: &mut [f64; N]);

    /// The right-hand side at time `t` (computes the inputs, then calls [`Self::rhs_with`]).
    #[inline]
    fn rhs(&self, t: f64, x: &[f64; N], dx: &mut [f64; N]) {
        let u = self.inputs(t);
        self.rhs_with(t, &u, x, dx);
    }

    /// The period of the explicit time dependence, if it is periodic. Fixed-step
    /// integrators whose step divides it tabulate [`Self::inputs`] over one period.
    fn input_period(&self) -> Option<f64> {
        None
    }

    /// An estimate of the fastest decay rate (per unit time) of the linearised dynamics at
    /// `x`, used to choose sub-steps of explicit integrators. `None` when unknown.
    fn stiffness_rate(&self, _x: &[f64; N]) -> Option<f64> {
        None
    }

    /// Checks that `x` is admissible for the model (for example a positive film thickness).
    /// The divergence guard calls it after every output step.
    fn check_state(&self, _x: &[f64; N]) -> Result<(), StateFault> {
        Ok(())
    }

    /// The part of [`Self::check_state`] a run checks after *every* output step; the full check
    /// runs every few steps ([`crate::analysis::response::DIVERGENCE_CHECK_STRIDE`]). For the
    /// rotor models this is the film-rupture test alone, which a non-finite journal or housing
    /// coordinate also fails (reported as non-finite, with its index): a non-finite value
    /// anywhere else reaches the film within one RK4 step, since every body couples to it.
    /// Default: the full check.
    fn check_step(&self, x: &[f64; N]) -> Result<(), StateFault> {
        self.check_state(x)
    }

    /// Whether [`Self::explain_fault`] may refine a fault, so that the per-step guard keeps the
    /// last admissible state (a copy per step; default `false`: no copy).
    fn explains_faults(&self) -> bool {
        false
    }

    /// Refines `fault`, found by [`Self::check_step`] at the end of an output step from time
    /// `t` to `t + dt` whose start state `last` was admissible; called once, when a run stops,
    /// and only when [`Self::explains_faults`]. A model whose force law can fail inside its
    /// state bounds (a closed film) names that cause here instead of the non-finite state it
    /// left. Default: `fault` unchanged.
    fn explain_fault(&self, _t: f64, _last: &[f64; N], _dt: f64, fault: StateFault) -> StateFault {
        fault
    }

    /// Which states evolve: `false` marks a state the model holds fixed (its derivative is
    /// identically zero and it enters no other equation as a variable), such as the torsion of
    /// a frozen-torsion variant or the states of an inactive structural variant. Analyses that
    /// perturb the state (Lyapunov exponents) perturb and measure only the evolving states: a
    /// separation along a held state would never shrink and would pin the largest exponent at
    /// zero. Default: every state evolves.
    fn evolving_states(&self) -> [bool; N] {
        [true; N]
    }

    /// The Jacobian `∂f/∂x` at `(t, x)` written into `jac` (row `i` = `∂f_i/∂x`), when the
    /// system provides one analytically. Returns `false` when it does not.
    fn jacobian(&self, _t: f64, _x: &[f64; N], _jac: &mut [[f64; N]; N]) -> bool {
        false
    }
}

/// A discrete-time map `x_{n+1} = g(x_n)` with `N` states.
pub trait DiscreteMap<const N: usize> {
    /// One iteration: writes `g(x)` into `out`.
    fn iterate(&self, x: &[f64; N], out: &mut [f64; N]);

    /// The Jacobian `∂g/∂x` at `x`, when provided analytically. Returns `false` otherwise.
    fn jacobian(&self, _x: &[f64; N], _jac: &mut [[f64; N]; N]) -> bool {
        false
    }
}
