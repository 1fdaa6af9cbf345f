//! Load-driven equilibrium: Newton on the journal position q (units of C) for
//! F(q) + W = 0, with F the film force on the journal and W the applied load (both in the
//! bearing frame, same unit). The Jacobian ∂F/∂q is the negative stiffness (in units of
//! force per C). Steps are limited in length and kept inside the clearance
//! (|q| ≤ `max_eccentricity`), and a step that does not reduce |F + W| is halved
//! (backtracking).
//!
//! [`FilmForce`] makes the Newton generic: [`FiniteFilm`] wraps the Reynolds solver,
//! [`ClosedFormFilm`] any closed-form law (used to reproduce the Ocvirk quartic,
//! reference-values §2 and §5).

use super::solver::{ReynoldsWorkspace, StaticSolution};
use super::{Cavitation, JournalBearing, JournalState, ReynoldsError};
use crate::error::InputError;
use nalgebra::{Matrix2, Vector2};
use std::f64::consts::PI;

/// A film force as a function of the journal position (units of C).
pub trait FilmForce {
    /// Film force on the journal at `position`, in the caller's force unit.
    fn film_force(&mut self, position: [f64; 2]) -> Result<[f64; 2], ReynoldsError>;

    /// ∂F_i/∂q_j at `position`, where `force` = F(position). Default: central differences
    /// with step 10⁻⁶ (units of C), accurate to ~10⁻¹⁰ relative for smooth laws.
    fn jacobian(
        &mut self,
        position: [f64; 2],
        force: [f64; 2],
    ) -> Result<[[f64; 2]; 2], ReynoldsError> {
        let _ = force;
        let h = 1e-6;
        let mut j = [[0.0; 2]; 2];
        for c in 0..2 {
            let (mut a, mut b) = (position, position);
            a[c] += h;
            b[c] -= h;
            let fa = self.film_force(a)?;
            let fb = self.film_force(b)?;
            for r in 0..2 {
                j[r][c] = (fa[r] - fb[r]) / (2.0 * h);
            }
        }
        Ok(j)
    }
}

/// A closed-form law `f(position) -> force` as a [`FilmForce`].
pub struct ClosedFormFilm<F: FnMut([f64; 2]) -> [f64; 2]>(pub F);

impl<F: FnMut([f64; 2]) -> [f64; 2]> FilmForce for ClosedFormFilm<F> {
    fn film_force(&mut self, position: [f64; 2]) -> Result<[f64; 2], ReynoldsError> {
        Ok((self.0)(position))
    }
}

/// The finite-length Reynolds solver as a [`FilmForce`] (force in N, journal at rest): the
/// total force [`StaticSolution::force_n`], film + asperity contact when the workspace's
/// [`super::FilmModel`] has contact, so the Newton balances ∫(p̄ + p_c) against W (spec §5.8).
pub struct FiniteFilm<'a> {
    /// Workspace (its last solution warm-starts the next solve).
    pub workspace: &'a mut ReynoldsWorkspace,
    /// Bearing.
    pub bearing: &'a JournalBearing,
    /// Signed journal speed, rad/s.
    pub omega_rad_s: f64,
    /// Cavitation model.
    pub cavitation: Cavitation,
    /// Forward-difference step of the Jacobian, units of C.
    pub step: f64,
}

impl FilmForce for FiniteFilm<'_> {
    fn film_force(&mut self, position: [f64; 2]) -> Result<[f64; 2], ReynoldsError> {
        let state = JournalState::at_rest(position[0], position[1], self.omega_rad_s);
        Ok(self
            .workspace
            .solve(self.bearing, &state, self.cavitation)?
            .force_n)
    }

    /// Forward differences from the base force (two warm-started solves, each restarted
    /// from the base field).
    fn jacobian(
        &mut self,
        position: [f64; 2],
        force: [f64; 2],
    ) -> Result<[[f64; 2]; 2], ReynoldsError> {
        self.workspace.save_pressure();
        let mut j = [[0.0; 2]; 2];
        for c in 0..2 {
            let mut a = position;
            a[c] += self.step;
            self.workspace.restore_pressure();
            let fa = self.film_force(a)?;
            for r in 0..2 {
                j[r][c] = (fa[r] - force[r]) / self.step;
            }
        }
        self.workspace.restore_pressure();
        Ok(j)
    }
}

/// Newton settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquilibriumSettings {
    /// Stop when |F + W| ≤ tolerance·|W|.
    pub tolerance: f64,
    /// Newton step limit.
    pub max_iterations: usize,
    /// Iterates are kept at |q| ≤ this (units of C), in (0, 1).
    pub max_eccentricity: f64,
    /// Longest Newton step, units of C.
    pub max_step: f64,
}

impl Default for EquilibriumSettings {
    fn default() -> Self {
        Self {
            tolerance: 1e-6,
            max_iterations: 40,
            max_eccentricity: 0.995,
            max_step: 0.25,
        }
    }
}

/// A converged equilibrium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    /// Journal position (units of C).
    pub position: [f64; 2],
    /// Eccentricity ratio.
    pub eccentricity: f64,
    /// |F + W| / |W| at the solution.
    pub residual: f64,
    /// |F + W| at the solution, in the force unit.
    pub residual_force: f64,
    /// Newton steps taken.
    pub iterations: usize,
}

/// Newton on the position for F(q) + W = 0 from `initial` (see the module docs). Errors if
/// the tolerance is not reached, naming the residual.
pub fn newton_equilibrium<F: FilmForce>(
    film: &mut F,
    load: [f64; 2],
    initial: [f64; 2],
    settings: &EquilibriumSettings,
) -> Result<Equilibrium, ReynoldsError> {
    let w = load[0].hypot(load[1]);
    if !(w.is_finite() && w > 0.0) {
        return Err(InputError::range("load", w, "finite and > 0 (|W|)").into());
    }
    if !(settings.max_eccentricity > 0.0 && settings.max_eccentricity < 1.0) {
        return Err(InputError::range(
            "equilibrium.max_eccentricity",
            settings.max_eccentricity,
            "(0, 1)",
        )
        .into());
    }
    let mut q = initial;
    let e0 = q[0].hypot(q[1]);
    if e0 > settings.max_eccentricity {
        let s = 0.5 * settings.max_eccentricity / e0;
        q = [q[0] * s, q[1] * s];
    }
    let mut f = film.film_force(q)?;
    let mut r = [f[0] + load[0], f[1] + load[1]];
    let mut rn = r[0].hypot(r[1]);
    let mut it = 0;
    while rn > settings.tolerance * w {
        if it >= settings.max_iterations {
            break;
        }
        it += 1;
        let j = film.jacobian(q, f)?;
        let m = Matrix2::new(j[0][0], j[0][1], j[1][0], j[1][1]);
        let Some(dq) = m.lu().solve(&Vector2::new(-r[0], -r[1])) else {
            break;
        };
        let mut step = [dq[0], dq[1]];
        let len = step[0].hypot(step[1]);
        if len > settings.max_step {
            step = [
                step[0] * settings.max_step / len,
                step[1] * settings.max_step / len,
            ];
        }
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..12 {
            let t = [q[0] + lambda * step[0], q[1] + lambda * step[1]];
            if t[0].hypot(t[1]) > settings.max_eccentricity {
                lambda *= 0.5;
                continue;
            }
            let ft = film.film_force(t)?;
            let rt = [ft[0] + load[0], ft[1] + load[1]];
            let rtn = rt[0].hypot(rt[1]);
            if rtn < rn {
                q = t;
                f = ft;
                r = rt;
                rn = rtn;
                accepted = true;
                break;
            }
            lambda *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    if rn <= settings.tolerance * w {
        Ok(Equilibrium {
            position: q,
            eccentricity: q[0].hypot(q[1]),
            residual: rn / w,
            residual_force: rn,
            iterations: it,
        })
    } else {
        Err(ReynoldsError::EquilibriumNotConverged {
            residual: rn / w,
            iterations: it,
            position: q,
        })
    }
}

/// Ocvirk equilibrium: ε² is the root in (0, 1) of
/// x⁴ − 4x³ + (6 − Sₛ²(16 − π²))x² − (4 + π²Sₛ²)x + 1 = 0 with the modified Sommerfeld
/// number Sₛ = DωμL³/(8C²W) (reference-values §2). Returns ε. The quartic is +1 at x = 0
/// and −16Sₛ² at x = 1; bisection brackets the root and Newton polishes it to round-off.
pub fn ocvirk_equilibrium_eccentricity(modified_sommerfeld: f64) -> f64 {
    let s2 = modified_sommerfeld * modified_sommerfeld;
    let q = |x: f64| {
        let p = x * x * x * x - 4.0 * x * x * x + (6.0 - s2 * (16.0 - PI * PI)) * x * x
            - (4.0 + PI * PI * s2) * x
            + 1.0;
        let dp = 4.0 * x * x * x - 12.0 * x * x + 2.0 * (6.0 - s2 * (16.0 - PI * PI)) * x
            - (4.0 + PI * PI * s2);
        (p, dp)
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if q(mid).0 > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mut x = 0.5 * (lo + hi);
    for _ in 0..4 {
        let (p, dp) = q(x);
        if dp != 0.0 {
            x -= p / dp;
        }
    }
    x.clamp(0.0, 1.0).sqrt()
}

/// Equilibrium of the finite bearing under the applied load `load_n` (N, bearing frame)
/// at signed speed `omega_rad_s`: Newton from the Ocvirk (short-bearing) estimate, ε
/// clamped to [0.05, 0.9]. Returns the equilibrium and the static solution there.
pub fn solve_equilibrium(
    ws: &mut ReynoldsWorkspace,
    bearing: &JournalBearing,
    load_n: [f64; 2],
    omega_rad_s: f64,
    cavitation: Cavitation,
    settings: &EquilibriumSettings,
) -> Result<(Equilibrium, StaticSolution), ReynoldsError> {
    bearing.validate()?;
    if !(omega_rad_s.is_finite() && omega_rad_s != 0.0) {
        return Err(InputError::range("omega_rad_s", omega_rad_s, "finite and != 0").into());
    }
    let w = load_n[0].hypot(load_n[1]);
    if !(w.is_finite() && w > 0.0) {
        return Err(InputError::range("load_n", w, "finite and > 0 (|W|)").into());
    }
    let (r, l, c, mu) = (
        bearing.radius_m,
        bearing.length_m,
        bearing.radial_clearance_m,
        bearing.viscosity_pa_s,
    );
    let ss = 2.0 * r * omega_rad_s.abs() * mu * l * l * l / (8.0 * c * c * w);
    let eps = ocvirk_equilibrium_eccentricity(ss).clamp(0.05, 0.9);
    let att = (PI * (1.0 - eps * eps).sqrt() / (4.0 * eps)).atan();
    let dir = load_n[1].atan2(load_n[0]) + omega_rad_s.signum() * att;
    let initial = [eps * dir.cos(), eps * dir.sin()];
    let mut film = FiniteFilm {
        workspace: ws,
        bearing,
        omega_rad_s,
        cavitation,
        step: 1e-4,
    };
    let eq = newton_equilibrium(&mut film, load_n, initial, settings)?;
    let state = JournalState::at_rest(eq.position[0], eq.position[1], omega_rad_s);
    let sol = ws.solve(bearing, &state, cavitation)?;
    Ok((eq, sol))
}
