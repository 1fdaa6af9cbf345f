//! Fluid-film journal-bearing force laws (spec seed000 §5.1–§5.4).
//!
//! # Frame and sign conventions (spec §5.1), shared by every law here
//! - Fixed bearing frame (x, y). Θ is the angle measured from +x toward +y; the journal
//!   spins in the +Θ sense (the unit-spin laws; `short::capone_force_signed` takes a signed
//!   speed ω).
//! - (x, y) = (x_j − x_b, y_j − y_b), journal centre relative to the bearing centre, in units
//!   of the radial clearance C; ε = √(x² + y²) < 1. Velocities (x′, y′) are derivatives with
//!   respect to τ = ωt for the unit-spin laws.
//! - Film thickness H(Θ) = h/C = 1 − x cos Θ − y sin Θ: the minimum film lies in the
//!   direction of the displacement.
//! - The force is the force **on the journal**, F = −∫∫ p (cos Θ, sin Θ) R dΘ dz, with the
//!   Gümbel condition p ≥ 0 (Capone) or a fixed π film (π-film forms).
//! - Polar forms: attitude φ = atan2(y, x), ε′ = (x x′ + y y′)/ε, φ′ = (x y′ − y x′)/ε²;
//!   F_r is positive outward (from the bearing centre toward the journal centre), F_t is
//!   positive in the direction of rotation; F_x = F_r cos φ − F_t sin φ,
//!   F_y = F_r sin φ + F_t cos φ.
//!
//! # Units
//! - Short bearing: F_B = μωRL³/(4C²) (`short`; the native form (b) uses 2F_B).
//! - Long bearing: 6μR³Lω/C² (`long`); `long::long_to_short_units` = 24R²/L² converts to F_B.
//! - Turbulence multiplies a laminar force by k/12 (`turbulence`).
//!
//! # Contents
//! - [`short`]: Capone/Adiletta closed form (default, hot path), its signed-speed version,
//!   the polar π-film short bearing, and the quadrature oracles.
//! - [`long`]: the long π-film (half-Sommerfeld) bearing and its boundary-value oracle.
//! - [`turbulence`]: Ng–Pan, Constantinescu and Hirs flow factors, laminar transition.
//! - [`mixed`]: Patir–Cheng flow factors, contact factor, Greenwood–Tripp asperity contact.
//! - [`lubricant`]: viscosity against temperature (Vogel law of water, exponential oil law).
//! - [`average`]: the Level-1 film force (short-bearing average Reynolds quadrature).
//! - [`bush`]: the elastic bush (Winkler and finite-element influence coefficients, film coupling).
//! - [`finite`]: the finite-length Reynolds solver (static solutions, cavitation models,
//!   coefficients, load-driven equilibria, design tables).
//! - [`FilmLaw`]: selects one of the smooth laminar laws, in units of F_B.

pub mod average;
pub mod bush;
pub mod finite;
pub mod long;
pub mod lubricant;
pub mod mixed;
mod quadrature;
pub mod short;
#[cfg(test)]
mod test_support;
pub mod turbulence;

/// Choice of smooth, laminar film force law (spec §5.2–§5.3). Default: Capone (spec §5.2,
/// "Default: (a)").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FilmLaw {
    /// Short bearing, cavitated film with moving boundaries: [`short::capone_force`].
    #[default]
    ShortCapone,
    /// Short bearing, fixed π film: [`short::pi_film_short_force`].
    ShortPiFilm,
    /// Long bearing, fixed π film (half-Sommerfeld): [`long::long_pi_film_force`].
    LongPiFilm,
}

impl FilmLaw {
    /// Force on the journal, [f_x, f_y], in units of the short-bearing F_B = μωRL³/(4C²),
    /// unit positive spin, (x, y) and (x′, y′) = d(x, y)/dτ in units of C (frame in the module
    /// docs).
    ///
    /// `long_to_short` converts the long law's native unit 6μR³Lω/C² to F_B; pass
    /// [`long::long_to_short_units`]`(R/L)` = 24R²/L². The short laws ignore it.
    ///
    /// Always inlined: it is called four times per RK4 step, and inlined into a model's
    /// right-hand side the `match` on a law fixed for the whole run is a perfectly predicted
    /// branch (a call per stage cost ~15 % of the W1 workload's instructions).
    #[inline(always)]
    pub fn force_unit_spin(
        &self,
        x: f64,
        y: f64,
        xd: f64,
        yd: f64,
        long_to_short: f64,
    ) -> [f64; 2] {
        match self {
            FilmLaw::ShortCapone => short::capone_force(x, y, xd, yd),
            FilmLaw::ShortPiFilm => short::pi_film_short_force(x, y, xd, yd),
            FilmLaw::LongPiFilm => {
                let f = long::long_pi_film_force(x, y, xd, yd);
                [f[0] * long_to_short, f[1] * long_to_short]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::test_support::{random_state, rel_err, SplitMix64};
    use super::*;

    /// The quadrature oracles are good to ~1e-13; the laws are accepted at 1e-5 relative
    /// (the same acceptance level as their own tests in `short` and `long`).
    const QUADRATURE_REL_TOL: f64 = 1e-5;
    /// Absolute floor (units of F_B) in the relative error, for forces near zero.
    const FORCE_FLOOR: f64 = 1e-9;

    /// Oracle: for every selectable law, `force_unit_spin` — the entry point the models call,
    /// in units of F_B — equals direct quadrature of the pressure field that law names, at 200
    /// random states with ε ≤ 0.9: the cavitated short-bearing film (Capone), the short
    /// bearing over the fixed π arc, and the long-bearing boundary-value problem over the π arc
    /// (rotated to Cartesian, times the unit conversion 24R²/L² at R/L = 0.5). A law wired to
    /// the wrong field or a wrong unit factor fails by orders of magnitude. Tolerance
    /// [`QUADRATURE_REL_TOL`]. The default law is Capone (spec §5.2, "Default: (a)").
    #[test]
    fn each_selectable_law_matches_the_quadrature_of_its_field() {
        assert_eq!(FilmLaw::default(), FilmLaw::ShortCapone);
        let k = long::long_to_short_units(0.5);
        assert!((k - 6.0).abs() < 1e-15, "24 (R/L)² at R/L = 0.5");
        let mut rng = SplitMix64::new(0xF11A_0001);
        let mut worst = 0.0f64;
        for _ in 0..200 {
            let [x, y, xd, yd] = random_state(&mut rng);
            let capone = short::short_bearing_quadrature(x, y, xd, yd, 1.0, 128);
            let pi_short = short::pi_film_short_quadrature(x, y, xd, yd, 128);
            let (eps, phi) = (x.hypot(y), y.atan2(x));
            let (eps_dot, phi_dot) = ((x * xd + y * yd) / eps, (x * yd - y * xd) / (eps * eps));
            let (qr, qt) = long::long_bearing_quadrature(eps, eps_dot, phi_dot, 48);
            let (sn, cs) = phi.sin_cos();
            let long_q = [(qr * cs - qt * sn) * k, (qr * sn + qt * cs) * k];
            for (law, want) in [
                (FilmLaw::ShortCapone, capone),
                (FilmLaw::ShortPiFilm, pi_short),
                (FilmLaw::LongPiFilm, long_q),
            ] {
                let got = law.force_unit_spin(x, y, xd, yd, k);
                let e = rel_err(got, want, FORCE_FLOOR);
                worst = worst.max(e);
                assert!(
                    e < QUADRATURE_REL_TOL,
                    "{law:?} at ({x}, {y}, {xd}, {yd}): {got:?} vs {want:?}"
                );
            }
        }
        eprintln!("FilmLaw entry points vs quadrature: max rel err {worst:.3e}");
    }
}
