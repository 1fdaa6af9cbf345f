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
//! - [`film`]: the film-force trait [`film::FilmForceLaw`] (signed speed, status,
//!   derivatives), its closed-form and Level-1 implementations, and the run-time [`film::Film`].
//! - [`finite_film`]: the finite solver as a film force for the dynamics (a C¹ force table
//!   over the eccentricity and the direction of the film-action vector).
//! - [`FilmLaw`]: the study's choice of law.

pub mod average;
pub mod bush;
pub mod film;
pub mod finite;
pub mod finite_film;
pub mod long;
pub mod lubricant;
pub mod mixed;
mod quadrature;
pub mod short;
#[cfg(test)]
mod test_support;
pub mod turbulence;

/// The film law a study selects (`model.film_law`), a plain `Copy` choice; the law itself is
/// built from it by [`crate::model::water_gear_rotor::build_film`] as a [`film::Film`] and
/// evaluated through the [`film::FilmForceLaw`] trait. Default: Capone (spec §5.2,
/// "Default: (a)").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FilmLaw {
    /// Level 0, short bearing, cavitated film with moving boundaries: [`film::CaponeShort`].
    #[default]
    ShortCapone,
    /// Level 0, short bearing, fixed π film: [`film::PiFilmShort`].
    ShortPiFilm,
    /// Level 0, long bearing, fixed π film (half-Sommerfeld): [`film::LongPiFilm`].
    LongPiFilm,
    /// Level 1 (spec §5.9): the short-bearing average Reynolds quadrature with flow factors,
    /// contact factor, shear flow, local turbulence and Greenwood–Tripp contact
    /// ([`average::FastAverageShortFilm`]).
    Level1,
    /// Level 2 (spec §5.9): Level 1 plus the quasi-static elastic bush of spec §5.6
    /// ([`average::DeformableShortFilm`], Winkler or finite-element influence coefficients).
    Level2,
    /// The finite-length Reynolds solver (plain bearing, half-Sommerfeld, Swift–Stieber or
    /// Raimondi–Boyd cavitation), tabulated ([`finite_film::FiniteFilmTable`]); turbulence
    /// as the global short-bearing factor of Level 0.
    Finite,
}

impl FilmLaw {
    /// The study-file name of the law.
    pub fn name(self) -> &'static str {
        match self {
            FilmLaw::ShortCapone => "short-capone",
            FilmLaw::ShortPiFilm => "short-pi-film",
            FilmLaw::LongPiFilm => "long-pi-film",
            FilmLaw::Level1 => "level-1",
            FilmLaw::Level2 => "level-2",
            FilmLaw::Finite => "finite",
        }
    }

    /// `true` for the laws that apply turbulence locally (no global factor T(Re)).
    pub fn local_turbulence(self) -> bool {
        matches!(self, FilmLaw::Level1 | FilmLaw::Level2)
    }

    /// `true` for the long-bearing law (the global turbulence factor is k_x/12, not k_z/12).
    pub fn is_long(self) -> bool {
        matches!(self, FilmLaw::LongPiFilm)
    }
}
