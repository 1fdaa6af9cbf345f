//! The finite-length Reynolds solver as a film force for the dynamics: a force table over
//! (ε, α) built once per bearing from [`super::finite`] static solves, interpolated by
//! bicubic Hermite patches (C¹), evaluated through [`FilmForceLaw`].
//!
//! # Reduction to two variables
//! In the frame of [`super::finite`], the Reynolds equation's right-hand side is
//! ω ∂H/∂Θ + 2 ∂H/∂t = X sin Θ − Y cos Θ with the film-action vector X = ωx − 2ẏ,
//! Y = ωy + 2ẋ (positions in C, velocities in C per time unit). So the pressure depends on
//! the position and on (X, Y) alone, for either rotation sense and for ω = 0. For the
//! half-Sommerfeld, Swift–Stieber and Raimondi–Boyd conditions the problem is positively
//! homogeneous of degree 1 in (X, Y) (scaling the right-hand side by λ > 0 scales the
//! solution of the complementarity problem by λ; the Raimondi–Boyd line p = 0 at h_max
//! depends on the position only), and a plain full bearing is invariant under rotation
//! about its axis. Rotating the position to (ε, 0) by −φ (φ = atan2(y, x)) and (X, Y) with
//! it to V(cos α, sin α) leaves
//!
//! ```text
//! f = V · R(φ) · G(ε, α)
//! ```
//!
//! with G tabulated once. The mass-conserving JFO model is not homogeneous in this way (its
//! Couette transport of the film content involves ω alone) and grooved bearings are not
//! rotation invariant, so both are refused.
//!
//! # Table
//! ε_i = ε_max sin(πi/(2(n_ε − 1))) (nodes cluster toward ε_max, where the force grows like
//! (1 − ε²)⁻²), α_j = 2πj/n_α (periodic). The tabulated quantity is
//! W = (1 − ε²)² G, which stays bounded; node derivatives ∂W/∂ε, ∂W/∂α and ∂²W/∂ε∂α are
//! finite differences of the table (three-point on the non-uniform ε grid, central and
//! periodic in α), so the bicubic Hermite interpolant is C¹ everywhere inside the table and
//! exact at the nodes. States with ε > ε_max are [`FilmStatus::OutOfRange`].
//!
//! # Units
//! The table is built on a reference bearing with the study's L/D at ω = 1 rad/s and returns
//! f in units of μRL³/(4C²) per time unit, like every [`FilmForceLaw`]. The turbulence of a
//! finite film is the model's global factor (Level 0 convention).

use super::film::{FilmEvaluation, FilmForceLaw, FilmStatus, JournalKinematics};
use super::finite::{
    Cavitation, GridSpec, JournalBearing, JournalState, ReynoldsError, ReynoldsWorkspace,
    SolverSettings,
};
use crate::error::InputError;
use rayon::prelude::*;
use std::f64::consts::{FRAC_PI_2, TAU};
use std::sync::{Arc, Mutex, OnceLock};

/// Settings of a finite-film table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FiniteFilmSettings {
    /// Cavitation model (half-Sommerfeld, Swift–Stieber or Raimondi–Boyd).
    pub cavitation: Cavitation,
    /// Circumferential nodes of each static solve.
    pub n_circumferential: usize,
    /// Axial intervals over the half length of each static solve.
    pub n_axial: usize,
    /// Eccentricity nodes n_ε (≥ 8).
    pub table_eccentricities: usize,
    /// Direction nodes n_α over 2π (≥ 16).
    pub table_directions: usize,
    /// Largest tabulated eccentricity ε_max, in (0, 0.995].
    pub max_eccentricity: f64,
}

impl Default for FiniteFilmSettings {
    fn default() -> Self {
        FiniteFilmSettings {
            cavitation: Cavitation::SwiftStieber,
            n_circumferential: 96,
            n_axial: 16,
            table_eccentricities: 40,
            table_directions: 72,
            max_eccentricity: 0.97,
        }
    }
}

impl FiniteFilmSettings {
    /// Checks the fields (names under `film.`).
    pub fn validate(&self) -> Result<(), InputError> {
        if matches!(self.cavitation, Cavitation::Jfo) {
            return Err(InputError::invalid(
                "film.finite_cavitation",
                "the mass-conserving `jfo` model cannot be tabulated for the dynamics (its \
                 cavitated-film transport is not homogeneous in the film-action vector); use \
                 half-sommerfeld, swift-stieber or raimondi-boyd",
            ));
        }
        GridSpec::new(self.n_circumferential, self.n_axial)
            .validate()
            .map_err(|e| {
                e.renamed("grid.n_circumferential", "film.finite_n_circumferential")
                    .renamed("grid.n_axial", "film.finite_n_axial")
            })?;
        if self.table_eccentricities < 8 {
            return Err(InputError::range(
                "film.table_eccentricities",
                self.table_eccentricities,
                ">= 8",
            ));
        }
        if self.table_directions < 16 {
            return Err(InputError::range(
                "film.table_directions",
                self.table_directions,
                ">= 16",
            ));
        }
        let e = self.max_eccentricity;
        if !(e > 0.0 && e <= 0.995) {
            return Err(InputError::range(
                "film.table_max_eccentricity",
                e,
                "(0, 0.995]",
            ));
        }
        Ok(())
    }
}

/// The tabulated finite-length film (see the [module docs](self)).
#[derive(Debug, Clone, PartialEq)]
pub struct FiniteFilmTable {
    settings: FiniteFilmSettings,
    length_to_diameter: f64,
    /// ε nodes.
    eps: Vec<f64>,
    /// Per node (i·n_α + j), per component: [W, ∂εW, ∂αW, ∂ε∂αW].
    nodes: Vec<[[f64; 4]; 2]>,
    /// Static solves used and the largest relative residual among them.
    solves: usize,
    worst_residual: f64,
}

/// The force on the reference bearing in units of μRL³/(4C²) at ω = 1 rad/s, for the
/// position (ε, 0) and the film-action direction α (V = 1).
fn reference_force(
    ws: &mut ReynoldsWorkspace,
    bearing: &JournalBearing,
    cavitation: Cavitation,
    eps: f64,
    alpha: f64,
) -> Result<([f64; 2], f64), ReynoldsError> {
    let c = bearing.radial_clearance_m;
    let (xa, ya) = (alpha.cos(), alpha.sin());
    // X = ωx − 2ẏ, Y = ωy + 2ẋ at (ε, 0) with ω = 1: ẋ = Y/2, ẏ = (ε − X)/2.
    let state = JournalState {
        position: [eps, 0.0],
        velocity_m_s: [0.5 * ya * c, 0.5 * (eps - xa) * c],
        omega_rad_s: 1.0,
    };
    let sol = ws.solve(bearing, &state, cavitation)?;
    let unit = bearing.viscosity_pa_s * bearing.radius_m * bearing.length_m.powi(3) / (4.0 * c * c);
    Ok(([sol.force_n[0] / unit, sol.force_n[1] / unit], sol.residual))
}

impl FiniteFilmTable {
    /// Builds the table for a plain bearing of length-to-diameter ratio `length_to_diameter`
    /// (rows in parallel, one workspace per row, so the result does not depend on the
    /// number of threads). Solver failures are errors with their residual.
    pub fn build(
        length_to_diameter: f64,
        settings: FiniteFilmSettings,
    ) -> Result<FiniteFilmTable, ReynoldsError> {
        settings.validate()?;
        crate::error::require_positive("parameters.bearing_length_m / (2 R)", length_to_diameter)?;
        let (ne, na) = (settings.table_eccentricities, settings.table_directions);
        let radius = 0.05;
        let bearing = JournalBearing::plain(radius, 2.0 * radius * length_to_diameter, 1e-4, 0.01);
        let eps: Vec<f64> = (0..ne)
            .map(|i| settings.max_eccentricity * (FRAC_PI_2 * i as f64 / (ne - 1) as f64).sin())
            .collect();
        let grid = GridSpec::new(settings.n_circumferential, settings.n_axial);
        type Row = Result<(Vec<[f64; 2]>, f64), ReynoldsError>;
        let rows: Vec<Row> = eps
            .par_iter()
            .map(|&e| {
                let mut ws = ReynoldsWorkspace::new(grid, SolverSettings::default())?;
                let scale = (1.0 - e * e).powi(2);
                let mut worst = 0.0f64;
                let row = (0..na)
                    .map(|j| {
                        let alpha = TAU * j as f64 / na as f64;
                        let (g, r) =
                            reference_force(&mut ws, &bearing, settings.cavitation, e, alpha)?;
                        worst = worst.max(r);
                        Ok([g[0] * scale, g[1] * scale])
                    })
                    .collect::<Result<Vec<_>, ReynoldsError>>()?;
                Ok((row, worst))
            })
            .collect();
        let mut w = Vec::with_capacity(ne * na);
        let mut worst_residual = 0.0f64;
        for r in rows {
            let (row, worst) = r?;
            worst_residual = worst_residual.max(worst);
            w.extend(row);
        }
        let at = |i: usize, j: usize| w[i * na + j];
        let da = TAU / na as f64;
        // d/dε on the non-uniform grid: three-point formula inside, one-sided at the ends.
        let d_eps = |f: &dyn Fn(usize) -> f64, i: usize| -> f64 {
            if i == 0 {
                let (h1, h2) = (eps[1] - eps[0], eps[2] - eps[0]);
                // Quadratic through nodes 0, 1, 2.
                let (f0, f1, f2) = (f(0), f(1), f(2));
                f0 * (-(h1 + h2) / (h1 * h2)) + f1 * (h2 / (h1 * (h2 - h1)))
                    - f2 * (h1 / (h2 * (h2 - h1)))
            } else if i == ne - 1 {
                let (h1, h2) = (eps[i] - eps[i - 1], eps[i] - eps[i - 2]);
                let (f0, f1, f2) = (f(i), f(i - 1), f(i - 2));
                f0 * ((h1 + h2) / (h1 * h2)) - f1 * (h2 / (h1 * (h2 - h1)))
                    + f2 * (h1 / (h2 * (h2 - h1)))
            } else {
                let (hm, hp) = (eps[i] - eps[i - 1], eps[i + 1] - eps[i]);
                let (fm, f0, fp) = (f(i - 1), f(i), f(i + 1));
                (fp * hm * hm - fm * hp * hp + f0 * (hp * hp - hm * hm)) / (hm * hp * (hm + hp))
            }
        };
        let mut nodes = vec![[[0.0; 4]; 2]; ne * na];
        for c in 0..2 {
            let d_alpha = |i: usize, j: usize| {
                (at(i, (j + 1) % na)[c] - at(i, (j + na - 1) % na)[c]) / (2.0 * da)
            };
            for i in 0..ne {
                for j in 0..na {
                    let n = &mut nodes[i * na + j][c];
                    n[0] = at(i, j)[c];
                    n[1] = d_eps(&|k| at(k, j)[c], i);
                    n[2] = d_alpha(i, j);
                    n[3] = d_eps(&|k| d_alpha(k, j), i);
                }
            }
        }
        Ok(FiniteFilmTable {
            settings,
            length_to_diameter,
            eps,
            nodes,
            solves: ne * na,
            worst_residual,
        })
    }

    /// The table for `length_to_diameter` and `settings`, built once per process and shared
    /// (sweeps build a model per point; the table depends on neither the speed nor the
    /// dimensional scale).
    pub fn shared(
        length_to_diameter: f64,
        settings: FiniteFilmSettings,
    ) -> Result<Arc<FiniteFilmTable>, ReynoldsError> {
        type Cache = Mutex<Vec<Arc<FiniteFilmTable>>>;
        static CACHE: OnceLock<Cache> = OnceLock::new();
        let cache = CACHE.get_or_init(|| Mutex::new(Vec::new()));
        let find = |c: &Vec<Arc<FiniteFilmTable>>| {
            c.iter()
                .find(|t| {
                    t.settings == settings
                        && t.length_to_diameter.to_bits() == length_to_diameter.to_bits()
                })
                .cloned()
        };
        if let Some(t) = find(&cache.lock().expect("table cache")) {
            return Ok(t);
        }
        let table = Arc::new(Self::build(length_to_diameter, settings)?);
        let mut c = cache.lock().expect("table cache");
        if let Some(t) = find(&c) {
            return Ok(t);
        }
        c.push(table.clone());
        Ok(table)
    }

    /// The settings it was built with.
    pub fn settings(&self) -> &FiniteFilmSettings {
        &self.settings
    }

    /// L/D of the table.
    pub fn length_to_diameter(&self) -> f64 {
        self.length_to_diameter
    }

    /// Static solves used to build it and the largest relative residual among them.
    pub fn build_report(&self) -> (usize, f64) {
        (self.solves, self.worst_residual)
    }

    /// G(ε, α) (units of μRL³/(4C²) at V = 1), or `None` outside [0, ε_max].
    #[inline]
    pub fn unit_action_force(&self, eps: f64, alpha: f64) -> Option<[f64; 2]> {
        let ne = self.eps.len();
        let na = self.settings.table_directions;
        let emax = self.settings.max_eccentricity;
        if !(eps >= 0.0 && eps <= emax) {
            return None;
        }
        // Cell in ε: invert ε_i = ε_max sin(πi/(2(n−1))).
        let u = (eps / emax).min(1.0).asin() / FRAC_PI_2 * (ne - 1) as f64;
        let mut i = (u as usize).min(ne - 2);
        while i > 0 && self.eps[i] > eps {
            i -= 1;
        }
        while i < ne - 2 && self.eps[i + 1] < eps {
            i += 1;
        }
        let (e0, e1) = (self.eps[i], self.eps[i + 1]);
        let he = e1 - e0;
        let te = (eps - e0) / he;
        let da = TAU / na as f64;
        let a = alpha.rem_euclid(TAU) / da;
        let j = (a as usize).min(na - 1);
        let ta = a - j as f64;
        let j1 = (j + 1) % na;
        // Cubic Hermite basis.
        let h = |t: f64| {
            let t2 = t * t;
            let t3 = t2 * t;
            [
                2.0 * t3 - 3.0 * t2 + 1.0,
                t3 - 2.0 * t2 + t,
                -2.0 * t3 + 3.0 * t2,
                t3 - t2,
            ]
        };
        let (be, ba) = (h(te), h(ta));
        let corners = [
            (i * na + j, be[0], be[1], ba[0], ba[1]),
            (i * na + j1, be[0], be[1], ba[2], ba[3]),
            ((i + 1) * na + j, be[2], be[3], ba[0], ba[1]),
            ((i + 1) * na + j1, be[2], be[3], ba[2], ba[3]),
        ];
        let mut w = [0.0; 2];
        for (n, pe, qe, pa, qa) in corners {
            let node = &self.nodes[n];
            for c in 0..2 {
                let [f, fe, fa, fea] = node[c];
                w[c] +=
                    pe * pa * f + qe * he * pa * fe + pe * qa * da * fa + qe * he * qa * da * fea;
            }
        }
        let scale = 1.0 / (1.0 - eps * eps).powi(2);
        Some([w[0] * scale, w[1] * scale])
    }
}

impl FilmForceLaw for FiniteFilmTable {
    fn name(&self) -> &'static str {
        "finite"
    }

    #[inline]
    fn evaluate(&self, k: &JournalKinematics) -> FilmEvaluation {
        let [x, y] = k.position;
        let [xd, yd] = k.velocity;
        let w = k.omega;
        let big_x = w * x - 2.0 * yd;
        let big_y = w * y + 2.0 * xd;
        let eps = x.hypot(y);
        let (s, c) = if eps > 0.0 {
            (y / eps, x / eps)
        } else {
            (0.0, 1.0)
        };
        // Rotate the action vector into the frame of the line of centres.
        let xr = big_x * c + big_y * s;
        let yr = -big_x * s + big_y * c;
        let v = xr.hypot(yr);
        if v == 0.0 {
            return if eps.is_finite() && eps <= self.settings.max_eccentricity {
                FilmEvaluation::converged([0.0, 0.0])
            } else {
                FilmEvaluation::out_of_range()
            };
        }
        match self.unit_action_force(eps, yr.atan2(xr)) {
            None => FilmEvaluation::out_of_range(),
            Some(g) => {
                let (gx, gy) = (v * g[0], v * g[1]);
                FilmEvaluation {
                    force: [gx * c - gy * s, gx * s + gy * c],
                    status: FilmStatus::Converged,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::short::capone_force_signed;
    use super::super::test_support::{random_state, rel_err, SplitMix64};
    use super::*;

    fn small(cavitation: Cavitation, ld: f64) -> FiniteFilmTable {
        FiniteFilmTable::build(
            ld,
            FiniteFilmSettings {
                cavitation,
                n_circumferential: 72,
                n_axial: 12,
                table_eccentricities: 24,
                table_directions: 48,
                max_eccentricity: 0.9,
            },
        )
        .unwrap()
    }

    /// Direct static solve at a general state, in units of μRL³/(4C²) per time unit.
    fn direct(ld: f64, cavitation: Cavitation, k: &JournalKinematics) -> [f64; 2] {
        let radius = 0.05;
        let c = 1e-4;
        let b = JournalBearing::plain(radius, 2.0 * radius * ld, c, 0.01);
        let mut ws =
            ReynoldsWorkspace::new(GridSpec::new(72, 12), SolverSettings::default()).unwrap();
        let s = ws
            .solve(
                &b,
                &JournalState {
                    position: k.position,
                    velocity_m_s: [k.velocity[0] * c, k.velocity[1] * c],
                    omega_rad_s: k.omega,
                },
                cavitation,
            )
            .unwrap();
        let unit = 0.01 * radius * b.length_m.powi(3) / (4.0 * c * c);
        [s.force_n[0] / unit, s.force_n[1] / unit]
    }

    /// Oracle: the reduction (position and film-action vector only, homogeneity, rotation
    /// invariance) and the interpolation together, against direct static solves on the same
    /// grid at 40 random states with ε ≤ 0.85 in general position, both rotation senses and
    /// a non-unit speed (ω = 1.7 and −0.6). Tolerance 2 % of |f| for the 24 × 48 table (the
    /// bicubic interpolation error; at the nodes the table is exact to the solver tolerance,
    /// checked at 1e-6 relative at a node state).
    #[test]
    fn table_matches_direct_solves() {
        let cav = Cavitation::SwiftStieber;
        let t = small(cav, 0.5);
        let mut rng = SplitMix64::new(0xF1_7AB1);
        let mut worst = 0.0f64;
        for n in 0..40 {
            let [x, y, xd, yd] = random_state(&mut rng);
            let r = x.hypot(y);
            let f = if r > 0.85 { 0.85 / r } else { 1.0 };
            let k = JournalKinematics {
                position: [x * f, y * f],
                velocity: [xd, yd],
                omega: if n % 2 == 0 { 1.7 } else { -0.6 },
            };
            let got = t.evaluate(&k);
            assert!(got.status.is_converged());
            let want = direct(0.5, cav, &k);
            let e = rel_err(got.force, want, 1e-9 * want[0].hypot(want[1]).max(1.0));
            worst = worst.max(e);
            assert!(
                e < 0.02,
                "state {n} {k:?}: {:?} vs {want:?} ({e})",
                got.force
            );
        }
        eprintln!("finite table vs direct solves: worst rel err {worst:.3e}");
        // At a node: (ε_5, 0) with α = 0, i.e. X = 1, Y = 0 at ω = 1 (ẋ = 0, ẏ = (ε − 1)/2).
        let e5 = t.eps[5];
        let node = JournalKinematics {
            position: [e5, 0.0],
            velocity: [0.0, 0.5 * (e5 - 1.0)],
            omega: 1.0,
        };
        let want = direct(0.5, cav, &node);
        let e = rel_err(t.evaluate(&node).force, want, 1e-12);
        assert!(e < 1e-6, "node: {e}");
    }

    /// Oracle: the short-bearing limit. At L/D = 1/8 the tabulated Swift–Stieber film tends
    /// to the Capone closed form (the cavitated short bearing), within 5 % at 20 random
    /// states with ε ≤ 0.7 (the finite-length correction at L/D = 1/8 is a few per cent;
    /// reference-values §2).
    #[test]
    fn short_bearing_limit_is_capone() {
        let t = small(Cavitation::SwiftStieber, 0.125);
        let mut rng = SplitMix64::new(0xF1_7AB2);
        for _ in 0..20 {
            let [x, y, xd, yd] = random_state(&mut rng);
            let r = x.hypot(y);
            let f = if r > 0.7 { 0.7 / r } else { 1.0 };
            let k = JournalKinematics {
                position: [x * f, y * f],
                velocity: [xd, yd],
                omega: 1.0,
            };
            let want = capone_force_signed(x * f, y * f, xd, yd, 1.0);
            let got = t.evaluate(&k).force;
            let e = rel_err(got, want, 1e-9);
            assert!(e < 0.05, "{k:?}: {got:?} vs Capone {want:?} ({e})");
        }
    }

    /// Bad settings name their field; a state beyond ε_max is out of range, not a number;
    /// the shared cache returns the same table for the same key.
    #[test]
    fn settings_errors_and_out_of_range() {
        let bad = FiniteFilmSettings {
            cavitation: Cavitation::Jfo,
            ..FiniteFilmSettings::default()
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(e.contains("film.finite_cavitation"), "{e}");
        let bad = FiniteFilmSettings {
            max_eccentricity: 1.0,
            ..FiniteFilmSettings::default()
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("film.table_max_eccentricity"));
        let bad = FiniteFilmSettings {
            n_circumferential: 10,
            ..FiniteFilmSettings::default()
        };
        assert!(bad
            .validate()
            .unwrap_err()
            .to_string()
            .contains("film.finite_n_circumferential"));
        let t = small(Cavitation::HalfSommerfeld, 0.5);
        let far = JournalKinematics::unit_spin(0.95, 0.0, 0.0, 0.0);
        assert_eq!(t.evaluate(&far).status, FilmStatus::OutOfRange);
        let s = FiniteFilmSettings {
            n_circumferential: 48,
            n_axial: 6,
            table_eccentricities: 8,
            table_directions: 16,
            ..FiniteFilmSettings::default()
        };
        let a = FiniteFilmTable::shared(0.75, s).unwrap();
        let b = FiniteFilmTable::shared(0.75, s).unwrap();
        assert!(Arc::ptr_eq(&a, &b));
    }
}
