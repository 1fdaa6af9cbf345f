//! The film-force interface (issue 8): one trait, [`FilmForceLaw`], for every journal-bearing
//! film law the dynamics can use, and [`Film`], the run-time selection of one of them.
//!
//! # Contract
//! - Input: the journal kinematics relative to the bearing ([`JournalKinematics`]): position
//!   (x, y) in units of the radial clearance C (ε = |(x, y)| < 1), velocity (ẋ, ẏ) in units
//!   of C per time unit, and the **signed** journal speed ω in rad per the same time unit
//!   (ω > 0: rotation in the +Θ sense of [`super`]; the frame is the one of the module docs).
//! - Output: the film force **on the journal**, [f_x, f_y], in units of μRL³/(4C²) per time
//!   unit — so with the seed-000 time τ = ωt and ω = 1 it is in units of the short-bearing
//!   F_B = μωRL³/(4C²), and with t in seconds and ω in rad/s it is F/(μRL³/(4C²)) in 1/s —
//!   and a [`FilmStatus`]: a law that iterates (a deformable bush, a table lookup outside its
//!   range) reports non-convergence there instead of returning a silent number.
//! - Optionally the Jacobian ∂f/∂(x, y, ẋ, ẏ) ([`FilmForceLaw::jacobian`]): central
//!   differences by default, exact where a law provides it (Capone, by dual numbers).
//! - A law holds its precomputed data (quadrature tables, force tables) and is evaluated
//!   through `&self`; every law is `Send + Sync`, so one law serves every thread of a sweep.
//!   Models are generic over the law ([`crate::model::rotor_components::Station`],
//!   [`crate::model::water_gear_rotor::WaterGearRotor`]), so a law fixed at compile time is
//!   monomorphised into the right-hand side. [`Film`] is the enum the study runner uses: it
//!   dispatches with one `match`, a perfectly predicted branch for a law fixed for a whole
//!   run, and keeps the number of compiled model instances at one per layout.
//!
//! # Speed scaling of the laws built at one speed
//! The laminar closed forms are positively homogeneous of degree 1 in (ω, ẋ, ẏ), so they
//! take any ω. Laws with local turbulence, roughness or asperity contact depend on |ω|
//! through the film Reynolds number and the ratio of the contact pressure to the viscous
//! pressure scale; they are built for one speed |ω| (in the caller's time unit) and evaluate
//! f = |ω|·M·f₁(x, s·y, ẋ/|ω|, s·ẏ/|ω|) with f₁ the unit-positive-spin force, s = sign ω and
//! M = diag(1, s): reversing the rotation is the mirror image y → −y of the problem (the
//! geometry and the film physics are symmetric about the line Θ = 0). Calling such a law
//! with another |ω| than the one it was built for rescales the viscous force but not the
//! Reynolds number: the models always pass the speed they built the law for.

use super::average::{AverageShortFilm, DeformableShortFilm, FastAverageShortFilm};
use super::finite_film::FiniteFilmTable;
use super::long::long_pi_film_force;
use super::short::{capone_force_signed, capone_force_signed_generic, pi_film_short_force};
use std::f64::consts::PI;
use std::fmt::Debug;
use std::sync::Arc;

/// Journal kinematics relative to the bearing centre (frame of [`super`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JournalKinematics {
    /// (x, y): journal centre − bearing centre, units of C.
    pub position: [f64; 2],
    /// (ẋ, ẏ): velocity of the journal centre relative to the bearing, units of C per time
    /// unit.
    pub velocity: [f64; 2],
    /// Signed journal speed ω, rad per time unit (positive in the +Θ sense).
    pub omega: f64,
}

impl JournalKinematics {
    /// Unit positive spin (the seed-000 time τ = ωt): velocities are d/dτ.
    #[inline(always)]
    pub fn unit_spin(x: f64, y: f64, xd: f64, yd: f64) -> Self {
        JournalKinematics {
            position: [x, y],
            velocity: [xd, yd],
            omega: 1.0,
        }
    }

    /// Squared eccentricity ε².
    #[inline(always)]
    pub fn eccentricity_squared(&self) -> f64 {
        self.position[0] * self.position[0] + self.position[1] * self.position[1]
    }
}

/// How a film-force evaluation ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FilmStatus {
    /// The force is the law's answer (closed forms always).
    Converged,
    /// An iterating law stopped before its tolerance; the force is the last iterate.
    NotConverged {
        /// Relative residual reached.
        residual: f64,
        /// Iterations done.
        iterations: u32,
    },
    /// The state lies outside the law's domain (ε ≥ 1, outside a table, or ω = 0 for a law
    /// that needs a rotation); the force is NaN.
    OutOfRange,
}

impl FilmStatus {
    /// `true` for [`FilmStatus::Converged`].
    #[inline(always)]
    pub fn is_converged(&self) -> bool {
        matches!(self, FilmStatus::Converged)
    }
}

/// A force and how it was obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmEvaluation {
    /// Force on the journal [f_x, f_y], units of μRL³/(4C²) per time unit.
    pub force: [f64; 2],
    /// Status of the evaluation.
    pub status: FilmStatus,
}

impl FilmEvaluation {
    /// A converged force.
    #[inline(always)]
    pub fn converged(force: [f64; 2]) -> Self {
        FilmEvaluation {
            force,
            status: FilmStatus::Converged,
        }
    }

    /// An out-of-range evaluation (force NaN).
    #[inline(always)]
    pub fn out_of_range() -> Self {
        FilmEvaluation {
            force: [f64::NAN; 2],
            status: FilmStatus::OutOfRange,
        }
    }
}

/// A force and its derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmJacobian {
    /// The force and status at the state.
    pub value: FilmEvaluation,
    /// ∂f_i/∂(x, y): `d_position[i][j]` = ∂f_i/∂x_j (units of the force per C).
    pub d_position: [[f64; 2]; 2],
    /// ∂f_i/∂(ẋ, ẏ): `d_velocity[i][j]` = ∂f_i/∂ẋ_j (units of the force per C/time).
    pub d_velocity: [[f64; 2]; 2],
}

/// Relative central-difference step of the default [`FilmForceLaw::jacobian`] (a position step
/// of 10⁻⁶ C; a velocity step of 10⁻⁶ max(|ω|, |v|, 1) C per time unit).
pub const JACOBIAN_STEP: f64 = 1e-6;

/// A journal-bearing film force law (contract in the [module docs](self)).
pub trait FilmForceLaw: Debug + Send + Sync {
    /// Short name, for messages and manifests.
    fn name(&self) -> &'static str;

    /// The force on the journal and the status.
    fn evaluate(&self, k: &JournalKinematics) -> FilmEvaluation;

    /// The force alone (the hot path of explicit integrators; a non-converged evaluation gives
    /// NaN so that the divergence guard stops the run instead of integrating a wrong force).
    #[inline(always)]
    fn force(&self, k: &JournalKinematics) -> [f64; 2] {
        let e = self.evaluate(k);
        match e.status {
            FilmStatus::Converged => e.force,
            _ => [f64::NAN; 2],
        }
    }

    /// The force and its derivatives with respect to position and velocity. Default: central
    /// differences with [`JACOBIAN_STEP`]; a step that leaves the law's domain falls back to a
    /// one-sided difference.
    fn jacobian(&self, k: &JournalKinematics) -> FilmJacobian {
        let value = self.evaluate(k);
        let vscale = k
            .omega
            .abs()
            .max(k.velocity[0].abs())
            .max(k.velocity[1].abs())
            .max(1.0);
        let mut d_position = [[0.0; 2]; 2];
        let mut d_velocity = [[0.0; 2]; 2];
        for j in 0..4 {
            let h = if j < 2 {
                JACOBIAN_STEP
            } else {
                JACOBIAN_STEP * vscale
            };
            let shifted = |d: f64| {
                let mut s = *k;
                if j < 2 {
                    s.position[j] += d;
                } else {
                    s.velocity[j - 2] += d;
                }
                self.evaluate(&s)
            };
            let (p, m) = (shifted(h), shifted(-h));
            let (fp, fm, span) = match (p.status.is_converged(), m.status.is_converged()) {
                (true, true) => (p.force, m.force, 2.0 * h),
                (true, false) => (p.force, value.force, h),
                (false, true) => (value.force, m.force, h),
                (false, false) => ([f64::NAN; 2], [f64::NAN; 2], 1.0),
            };
            for i in 0..2 {
                let d = (fp[i] - fm[i]) / span;
                if j < 2 {
                    d_position[i][j] = d;
                } else {
                    d_velocity[i][j - 2] = d;
                }
            }
        }
        FilmJacobian {
            value,
            d_position,
            d_velocity,
        }
    }

    /// Radial squeeze-film damping coefficient ∂f_r/∂ε′ at ε² (units of the force per unit ε′
    /// at unit spin), an upper estimate used only to choose explicit sub-steps. Default: the
    /// short bearing's 2π(1 + 2ε²)/(1 − ε²)^{5/2} (spec §7.2).
    #[inline]
    fn squeeze_coefficient(&self, e2: f64) -> f64 {
        let one = 1.0 - e2;
        2.0 * PI * (1.0 + 2.0 * e2) / (one * one * one.sqrt())
    }

    /// `true` when the law applies turbulence itself (local film Reynolds number), so the
    /// model must not multiply it by the global Level-0 factor T(Re).
    fn includes_turbulence(&self) -> bool {
        false
    }
}

/// A law built for one speed (see the [module docs](self)): f = |ω|·M·f₁(x, s·y, ẋ/|ω|,
/// s·ẏ/|ω|). At ω = 1 this is `unit(x, y, ẋ, ẏ)` bit for bit. ω = 0 is out of range.
#[inline(always)]
fn from_unit_spin(
    k: &JournalKinematics,
    mut unit: impl FnMut(f64, f64, f64, f64) -> [f64; 2],
) -> [f64; 2] {
    let [x, y] = k.position;
    let [xd, yd] = k.velocity;
    let w = k.omega;
    if w == 1.0 {
        return unit(x, y, xd, yd);
    }
    if w == 0.0 || !w.is_finite() {
        return [f64::NAN; 2];
    }
    let a = w.abs();
    let s = w.signum();
    let f = unit(x, s * y, xd / a, s * yd / a);
    [a * f[0], a * s * f[1]]
}

/// Capone/Adiletta short bearing, cavitated film ([`super::short::capone_force_signed`]):
/// the Level-0 default. Takes any signed ω (ω = 0 is pure squeeze); exact Jacobian by dual
/// numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CaponeShort;

impl FilmForceLaw for CaponeShort {
    fn name(&self) -> &'static str {
        "short-capone"
    }

    #[inline(always)]
    fn evaluate(&self, k: &JournalKinematics) -> FilmEvaluation {
        FilmEvaluation::converged(self.force(k))
    }

    #[inline(always)]
    fn force(&self, k: &JournalKinematics) -> [f64; 2] {
        let [x, y] = k.position;
        let [xd, yd] = k.velocity;
        capone_force_signed(x, y, xd, yd, k.omega)
    }

    fn jacobian(&self, k: &JournalKinematics) -> FilmJacobian {
        use crate::autodiff::Dual;
        let [mut x, y] = k.position;
        let [xd, yd] = k.velocity;
        let w = k.omega;
        let value = FilmEvaluation::converged(self.force(k));
        // At the film-action zero (ωx − 2ẏ = 0 = ωy + 2ẋ) the closed form is 0/0 although
        // the force is differentiable there; the derivative is taken 1e-9 C away.
        if w * x - 2.0 * yd == 0.0 && w * y + 2.0 * xd == 0.0 {
            x += 1e-9;
        }
        let f = capone_force_signed_generic(
            Dual::<4>::variable(x, 0),
            Dual::<4>::variable(y, 1),
            Dual::<4>::variable(xd, 2),
            Dual::<4>::variable(yd, 3),
            Dual::<4>::constant(w),
        );
        FilmJacobian {
            value,
            d_position: [[f[0].d[0], f[0].d[1]], [f[1].d[0], f[1].d[1]]],
            d_velocity: [[f[0].d[2], f[0].d[3]], [f[1].d[2], f[1].d[3]]],
        }
    }
}

/// Short bearing with a fixed π film ([`super::short::pi_film_short_force`]); ω ≠ 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PiFilmShort;

impl FilmForceLaw for PiFilmShort {
    fn name(&self) -> &'static str {
        "short-pi-film"
    }

    #[inline(always)]
    fn evaluate(&self, k: &JournalKinematics) -> FilmEvaluation {
        if k.omega == 0.0 {
            return FilmEvaluation::out_of_range();
        }
        FilmEvaluation::converged(from_unit_spin(k, pi_film_short_force))
    }
}

/// Long bearing with a fixed π film (half-Sommerfeld, [`super::long::long_pi_film_force`]),
/// converted to units of μRL³/(4C²) by `long_to_short` = 24R²/L²; ω ≠ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongPiFilm {
    /// 24R²/L² ([`super::long::long_to_short_units`]).
    pub long_to_short: f64,
}

impl FilmForceLaw for LongPiFilm {
    fn name(&self) -> &'static str {
        "long-pi-film"
    }

    #[inline(always)]
    fn evaluate(&self, k: &JournalKinematics) -> FilmEvaluation {
        if k.omega == 0.0 {
            return FilmEvaluation::out_of_range();
        }
        let c = self.long_to_short;
        FilmEvaluation::converged(from_unit_spin(k, |x, y, xd, yd| {
            let f = long_pi_film_force(x, y, xd, yd);
            [f[0] * c, f[1] * c]
        }))
    }

    /// (24R²/L²)·(π − 16/(π(2 + ε²)))/(1 − ε²)^{3/2} (spec §5.3 converted to F_B).
    #[inline]
    fn squeeze_coefficient(&self, e2: f64) -> f64 {
        let one = 1.0 - e2;
        self.long_to_short * (PI - 16.0 / (PI * (2.0 + e2))) / (one * one.sqrt())
    }
}

impl FilmForceLaw for AverageShortFilm {
    fn name(&self) -> &'static str {
        "level-1"
    }

    #[inline]
    fn evaluate(&self, k: &JournalKinematics) -> FilmEvaluation {
        if k.eccentricity_squared() >= 1.0 || k.omega == 0.0 {
            return FilmEvaluation::out_of_range();
        }
        FilmEvaluation::converged(from_unit_spin(k, |x, y, xd, yd| {
            self.force_unit_spin(x, y, xd, yd)
        }))
    }

    /// The short-bearing coefficient times the largest local turbulence factor
    /// T(Re·(1 + ε)) (the film is thickest there) and 1/φ_z ≤ 2 for a rough film.
    fn squeeze_coefficient(&self, e2: f64) -> f64 {
        let one = 1.0 - e2;
        let base = 2.0 * PI * (1.0 + 2.0 * e2) / (one * one * one.sqrt());
        base * self.max_flow_multiplier(e2.sqrt())
    }

    fn includes_turbulence(&self) -> bool {
        true
    }
}

/// max A·T/φ_z of a fast Level-1 film over H̃ ∈ [1 − ε, 1 + ε] (17 samples; 1 when smooth
/// and laminar): the factor by which the local physics raises the squeeze pressure.
fn fast_flow_multiplier(f: &FastAverageShortFilm, eps: f64) -> f64 {
    let eps = eps.clamp(0.0, 0.999);
    (0..=16)
        .map(|k| {
            let h = 1.0 - eps + 2.0 * eps * k as f64 / 16.0;
            let (v, _) = f.factors_with_derivative(h);
            v[0] * v[2]
        })
        .fold(1.0, f64::max)
}

impl FilmForceLaw for FastAverageShortFilm {
    fn name(&self) -> &'static str {
        "level-1"
    }

    #[inline]
    fn evaluate(&self, k: &JournalKinematics) -> FilmEvaluation {
        if k.eccentricity_squared() >= 1.0 || k.omega == 0.0 {
            return FilmEvaluation::out_of_range();
        }
        FilmEvaluation::converged(from_unit_spin(k, |x, y, xd, yd| {
            self.force_unit_spin(x, y, xd, yd)
        }))
    }

    /// The short-bearing coefficient times max A·T/φ_z over the film.
    fn squeeze_coefficient(&self, e2: f64) -> f64 {
        let one = 1.0 - e2;
        2.0 * PI * (1.0 + 2.0 * e2) / (one * one * one.sqrt())
            * fast_flow_multiplier(self, e2.sqrt())
    }

    fn includes_turbulence(&self) -> bool {
        true
    }
}

impl FilmForceLaw for DeformableShortFilm {
    fn name(&self) -> &'static str {
        "level-2"
    }

    /// The Level-2 force; a p ↔ δ iteration that stops before its tolerance is
    /// [`FilmStatus::NotConverged`] with its residual, and a film that closes
    /// ([`super::average::CouplingStatus::closed`]) is [`FilmStatus::OutOfRange`]. The journal
    /// may pass the rigid clearance circle (ε ≥ 1) as far as the bush gives way, up to
    /// [`super::average::MAX_DEFORMED_ECCENTRICITY`].
    #[inline]
    fn evaluate(&self, k: &JournalKinematics) -> FilmEvaluation {
        let e_max = super::average::MAX_DEFORMED_ECCENTRICITY;
        let e2 = k.eccentricity_squared();
        if e2.is_nan() || e2 >= e_max * e_max || k.omega == 0.0 {
            return FilmEvaluation::out_of_range();
        }
        let mut status = FilmStatus::Converged;
        let force = from_unit_spin(k, |x, y, xd, yd| {
            let r = DeformableShortFilm::evaluate(self, x, y, xd, yd);
            if r.status.closed > 0 {
                status = FilmStatus::OutOfRange;
            } else if !r.status.converged {
                status = FilmStatus::NotConverged {
                    residual: r.status.residual,
                    iterations: r.status.sweeps as u32,
                };
            }
            [r.film[0] + r.contact[0], r.film[1] + r.contact[1]]
        });
        FilmEvaluation { force, status }
    }

    /// The rigid Level-1 estimate (a softer bush only lowers the squeeze pressure).
    fn squeeze_coefficient(&self, e2: f64) -> f64 {
        self.level1().squeeze_coefficient(e2)
    }

    fn includes_turbulence(&self) -> bool {
        true
    }
}

/// The film law of a run, chosen at run time (the study runner's law; see the
/// [module docs](self)).
#[derive(Debug, Clone, Default)]
pub enum Film {
    /// [`CaponeShort`] (Level 0 default).
    #[default]
    ShortCapone,
    /// [`PiFilmShort`].
    ShortPiFilm,
    /// [`LongPiFilm`].
    LongPiFilm(LongPiFilm),
    /// Level 1: [`FastAverageShortFilm`] (arc-wise Gauss–Legendre; the midpoint
    /// [`AverageShortFilm`] is its reference).
    Level1(Arc<FastAverageShortFilm>),
    /// Level 2: [`DeformableShortFilm`] (Level 1 plus a quasi-static elastic bush).
    Level2(Arc<DeformableShortFilm>),
    /// The finite-length Reynolds solver, tabulated: [`FiniteFilmTable`].
    Finite(Arc<FiniteFilmTable>),
}

/// Two films are equal when they are the same closed form, or share the same built law
/// (`Arc::ptr_eq`) — a model's law is built once and shared by its stations.
impl PartialEq for Film {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Film::ShortCapone, Film::ShortCapone) | (Film::ShortPiFilm, Film::ShortPiFilm) => true,
            (Film::LongPiFilm(a), Film::LongPiFilm(b)) => a == b,
            (Film::Level1(a), Film::Level1(b)) => Arc::ptr_eq(a, b),
            (Film::Level2(a), Film::Level2(b)) => Arc::ptr_eq(a, b),
            (Film::Finite(a), Film::Finite(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

macro_rules! dispatch {
    ($self:ident, $law:ident => $e:expr) => {
        match $self {
            Film::ShortCapone => {
                let $law = &CaponeShort;
                $e
            }
            Film::ShortPiFilm => {
                let $law = &PiFilmShort;
                $e
            }
            Film::LongPiFilm($law) => $e,
            Film::Level1(a) => {
                let $law = &**a;
                $e
            }
            Film::Level2(d) => {
                let $law = &**d;
                $e
            }
            Film::Finite(t) => {
                let $law = &**t;
                $e
            }
        }
    };
}

impl FilmForceLaw for Film {
    fn name(&self) -> &'static str {
        dispatch!(self, law => FilmForceLaw::name(law))
    }

    #[inline(always)]
    fn evaluate(&self, k: &JournalKinematics) -> FilmEvaluation {
        dispatch!(self, law => FilmForceLaw::evaluate(law, k))
    }

    #[inline(always)]
    fn force(&self, k: &JournalKinematics) -> [f64; 2] {
        dispatch!(self, law => FilmForceLaw::force(law, k))
    }

    fn jacobian(&self, k: &JournalKinematics) -> FilmJacobian {
        dispatch!(self, law => FilmForceLaw::jacobian(law, k))
    }

    #[inline]
    fn squeeze_coefficient(&self, e2: f64) -> f64 {
        dispatch!(self, law => FilmForceLaw::squeeze_coefficient(law, e2))
    }

    fn includes_turbulence(&self) -> bool {
        dispatch!(self, law => FilmForceLaw::includes_turbulence(law))
    }
}

#[cfg(test)]
mod tests {
    use super::super::long::{long_bearing_quadrature, long_to_short_units};
    use super::super::short::{capone_force, pi_film_short_quadrature, short_bearing_quadrature};
    use super::super::test_support::{random_state, rel_err, SplitMix64};
    use super::super::turbulence::{Turbulence, TurbulenceModel};
    use super::*;

    /// The quadrature oracles are good to ~1e-13; the laws are accepted at 1e-5 relative
    /// (the same acceptance level as their own tests in `short` and `long`).
    const QUADRATURE_REL_TOL: f64 = 1e-5;
    /// Absolute floor (units of F_B) in the relative error, for forces near zero.
    const FORCE_FLOOR: f64 = 1e-9;

    /// Oracle: for every closed-form law, the trait's `evaluate` at unit spin — the entry
    /// point the models call, in units of F_B — equals direct quadrature of the pressure field
    /// that law names, at 200 random states with ε ≤ 0.9: the cavitated short-bearing film
    /// (Capone), the short bearing over the fixed π arc, and the long-bearing boundary-value
    /// problem over the π arc (rotated to Cartesian, times the unit conversion 24R²/L² at
    /// R/L = 0.5). A law wired to the wrong field or a wrong unit factor fails by orders of
    /// magnitude. Tolerance [`QUADRATURE_REL_TOL`]. The run-time [`Film`] gives the same bits
    /// as the law it wraps, and the default is Capone (spec §5.2, "Default: (a)").
    #[test]
    fn each_closed_form_law_matches_the_quadrature_of_its_field() {
        assert_eq!(Film::default(), Film::ShortCapone);
        let k = long_to_short_units(0.5);
        assert!((k - 6.0).abs() < 1e-15, "24 (R/L)² at R/L = 0.5");
        let long = LongPiFilm { long_to_short: k };
        let mut rng = SplitMix64::new(0xF11A_0001);
        let mut worst = 0.0f64;
        for _ in 0..200 {
            let [x, y, xd, yd] = random_state(&mut rng);
            let kin = JournalKinematics::unit_spin(x, y, xd, yd);
            let capone = short_bearing_quadrature(x, y, xd, yd, 1.0, 128);
            let pi_short = pi_film_short_quadrature(x, y, xd, yd, 128);
            let (eps, phi) = (x.hypot(y), y.atan2(x));
            let (eps_dot, phi_dot) = ((x * xd + y * yd) / eps, (x * yd - y * xd) / (eps * eps));
            let (qr, qt) = long_bearing_quadrature(eps, eps_dot, phi_dot, 48);
            let (sn, cs) = phi.sin_cos();
            let long_q = [(qr * cs - qt * sn) * k, (qr * sn + qt * cs) * k];
            let laws: [(&dyn FilmForceLaw, Film, [f64; 2]); 3] = [
                (&CaponeShort, Film::ShortCapone, capone),
                (&PiFilmShort, Film::ShortPiFilm, pi_short),
                (&long, Film::LongPiFilm(long), long_q),
            ];
            for (law, film, want) in laws {
                let got = law.evaluate(&kin);
                assert!(got.status.is_converged());
                let e = rel_err(got.force, want, FORCE_FLOOR);
                worst = worst.max(e);
                assert!(
                    e < QUADRATURE_REL_TOL,
                    "{} at ({x}, {y}, {xd}, {yd}): {:?} vs {want:?}",
                    law.name(),
                    got.force
                );
                let f = film.force(&kin);
                assert_eq!(f[0].to_bits(), got.force[0].to_bits());
                assert_eq!(f[1].to_bits(), got.force[1].to_bits());
            }
            // The seed-000 hot path (unit spin) is the unit-spin Capone kernel, bit for bit.
            let c = CaponeShort.force(&kin);
            let u = capone_force(x, y, xd, yd);
            assert_eq!(
                (c[0].to_bits(), c[1].to_bits()),
                (u[0].to_bits(), u[1].to_bits())
            );
        }
        eprintln!("closed-form laws vs quadrature: max rel err {worst:.3e}");
    }

    /// Oracle: the signed-speed contract. Every law is homogeneous of degree 1 in (ω, ẋ, ẏ)
    /// (for the laminar closed forms, exactly — the pressure equation is linear in them): at
    /// ω = 2.5 the force equals 2.5 × the unit-spin force at velocities/2.5, to 1e-12
    /// relative; and reversing the spin is the mirror image f(x, −y, ẋ, −ẏ, −ω) =
    /// (f_x, −f_y)(x, y, ẋ, ẏ, ω), to 1e-12 relative (Capone: from its signed kernel, an
    /// independent formula from the mirror construction of the other laws). The Level-1
    /// law, built for one speed, obeys the same mirror rule.
    #[test]
    fn signed_speed_scaling_and_mirror_symmetry() {
        let long = LongPiFilm {
            long_to_short: long_to_short_units(0.5),
        };
        let level1 =
            AverageShortFilm::new(180, Turbulence::new(TurbulenceModel::NgPan), 3000.0, None)
                .unwrap();
        let laws: [&dyn FilmForceLaw; 4] = [&CaponeShort, &PiFilmShort, &long, &level1];
        let mut rng = SplitMix64::new(0xF11A_0002);
        for _ in 0..100 {
            let [x, y, xd, yd] = random_state(&mut rng);
            for law in laws {
                let w = 2.5;
                let fast = law.force(&JournalKinematics {
                    position: [x, y],
                    velocity: [xd, yd],
                    omega: w,
                });
                let unit = law.force(&JournalKinematics::unit_spin(x, y, xd / w, yd / w));
                assert!(
                    rel_err(fast, [w * unit[0], w * unit[1]], 1e-12) < 1e-12,
                    "{}: scaling",
                    law.name()
                );
                let back = law.force(&JournalKinematics {
                    position: [x, -y],
                    velocity: [xd, -yd],
                    omega: -w,
                });
                assert!(
                    rel_err(back, [fast[0], -fast[1]], 1e-12) < 1e-12,
                    "{}: mirror {back:?} vs {fast:?}",
                    law.name()
                );
            }
        }
    }

    /// Oracle: the exact Capone Jacobian (dual numbers) agrees with the default central
    /// differences of the trait to 1e-6 of the largest derivative at 100 random states and
    /// both spin senses (the O(h²) truncation at h = 10⁻⁶ is ~1e-10; round-off ~1e-10/h).
    /// A law whose default Jacobian steps out of its domain (ε → 1) keeps a one-sided
    /// difference instead of NaN.
    #[test]
    fn capone_jacobian_matches_central_differences() {
        #[derive(Debug)]
        struct ByDifferences;
        impl FilmForceLaw for ByDifferences {
            fn name(&self) -> &'static str {
                "capone-by-differences"
            }
            fn evaluate(&self, k: &JournalKinematics) -> FilmEvaluation {
                if k.eccentricity_squared() >= 1.0 {
                    return FilmEvaluation::out_of_range();
                }
                CaponeShort.evaluate(k)
            }
        }
        let mut rng = SplitMix64::new(0xF11A_0003);
        for n in 0..100 {
            let [x, y, xd, yd] = random_state(&mut rng);
            let k = JournalKinematics {
                position: [x, y],
                velocity: [xd, yd],
                omega: if n % 2 == 0 { 1.0 } else { -0.8 },
            };
            let a = CaponeShort.jacobian(&k);
            let b = ByDifferences.jacobian(&k);
            let scale = a
                .d_position
                .iter()
                .chain(&a.d_velocity)
                .flatten()
                .fold(1e-12f64, |m, v| m.max(v.abs()));
            for i in 0..2 {
                for j in 0..2 {
                    assert!((a.d_position[i][j] - b.d_position[i][j]).abs() < 1e-6 * scale);
                    assert!((a.d_velocity[i][j] - b.d_velocity[i][j]).abs() < 1e-6 * scale);
                }
            }
        }
        let edge = JournalKinematics::unit_spin(1.0 - 5e-7, 0.0, 0.0, 0.0);
        let j = ByDifferences.jacobian(&edge);
        assert!(
            j.d_position.iter().flatten().all(|v| v.is_finite()),
            "{j:?}"
        );
    }

    /// Out-of-range evaluations are reported, never silent numbers: the π-film laws need a
    /// rotation (ω = 0 has no π arc), the Level-1 law needs ε < 1, and `force` turns a
    /// non-converged status into NaN for the divergence guard.
    #[test]
    fn out_of_range_is_a_status() {
        let still = JournalKinematics {
            position: [0.3, 0.1],
            velocity: [0.01, 0.0],
            omega: 0.0,
        };
        assert_eq!(PiFilmShort.evaluate(&still).status, FilmStatus::OutOfRange);
        assert!(PiFilmShort.force(&still)[0].is_nan());
        assert!(CaponeShort.evaluate(&still).status.is_converged());
        let level1 =
            AverageShortFilm::new(64, Turbulence::new(TurbulenceModel::Laminar), 0.0, None)
                .unwrap();
        let closed = JournalKinematics::unit_spin(0.8, 0.7, 0.0, 0.0);
        assert_eq!(level1.evaluate(&closed).status, FilmStatus::OutOfRange);
        assert!(level1.force(&closed)[1].is_nan());
        let fast = FastAverageShortFilm::new(Turbulence::new(TurbulenceModel::Laminar), 0.0, None)
            .unwrap();
        assert_eq!(
            FilmForceLaw::evaluate(&fast, &closed).status,
            FilmStatus::OutOfRange
        );
        assert!(Film::Level1(Arc::new(fast)).force(&closed)[1].is_nan());
    }
}
