//! Journal-bearing film force laws (temporary stand-in; replaced by the verified module).
pub mod short;
pub mod turbulence;

/// Which closed-form film law gives the bearing force.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FilmLaw {
    /// Capone short bearing.
    ShortCapone,
    /// Short pi-film.
    ShortPiFilm,
    /// Long pi-film.
    LongPiFilm,
}

impl FilmLaw {
    /// Force in units of F_B.
    #[inline(always)]
    pub fn force_unit_spin(
        &self,
        x: f64,
        y: f64,
        xd: f64,
        yd: f64,
        _long_to_short: f64,
    ) -> [f64; 2] {
        short::capone_force(x, y, xd, yd)
    }
}
