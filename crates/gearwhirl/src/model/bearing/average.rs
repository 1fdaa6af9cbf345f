//! The spec's Level-1 film force (seed000 §5.5, §5.9): the short-bearing reduction of the
//! average Reynolds equation with local flow factors, contact factor, shear flow, local
//! turbulence and Greenwood–Tripp asperity contact, by circumferential quadrature.
//!
//! Dropping the circumferential pressure-flow term of the average Reynolds equation leaves, in
//! units of F_B = μωRL³/(4C²) (unit positive spin, frame of [`super`]):
//!
//! ```text
//! f = −4 ∫₀^{2π} [Q(Θ)]⁺ · T(Re·H̃)/(φ_z(H) H̃³) · (cos Θ, sin Θ) dΘ  −  κ_c ∫₀^{2π} F_{5/2}(H) (cos Θ, sin Θ) dΘ
//! Q = A(H)[½(y cos Θ − x sin Θ) + x′ cos Θ + y′ sin Θ] + ½ φ_s′(H)(y cos Θ − x sin Θ)
//! H̃ = 1 − x cos Θ − y sin Θ,   H = H̃·C/σ,   κ_c = R L K′E′/F_B = 4C²K′E′/(μωL²)
//! ```
//!
//! with the pressure flow factor φ_z, the contact-factor derivative A = d(Hφ_c)/dH, the shear
//! flow factor's derivative φ_s′ ([`super::mixed`]), the local turbulence factor T = k_z/12 at
//! the local film Reynolds number Re_h = Re·H̃ ([`super::turbulence`]), and the Gümbel condition
//! (the film carries no negative pressure). A smooth film (no roughness: φ_z = A = 1, φ_s′ = 0)
//! with laminar flow reduces exactly to the Capone closed form ([`super::short::capone_force`]).
//!
//! Quadrature: the midpoint rule on `n` equal intervals (the spec's 120–180 points); the
//! clipped integrand has kinks at the film's rupture and reformation, so the error falls as
//! n⁻² (tested). The cos/sin table is built once; a force evaluation allocates nothing.

pub mod deformable;
pub mod fast;
mod table;

pub use deformable::{
    winkler_compliance, BushCompliance, CouplingSettings, CouplingStatus, DeformableForces,
    DeformableShortFilm, FILM_FLOOR, MAX_DEFORMED_ECCENTRICITY,
};
pub use fast::{FastAverageShortFilm, FastForces};

use super::mixed::{f52_fit, AsperityContact, ContactFactor, Roughness};
use super::turbulence::Turbulence;
use crate::error::InputError;
use std::f64::consts::TAU;

/// The rough-surface part of a Level-1 film.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MixedFilm {
    /// The roughness (σ and orientation).
    pub roughness: Roughness,
    /// σ/C: converts H̃ = h/C to H = h/σ.
    pub sigma_over_clearance: f64,
    /// The contact factor model.
    pub contact_factor: ContactFactor,
    /// κ_c = R L K′E′/F_B, the asperity contact pressure scale in units of the film force
    /// (0: contact off).
    pub contact_scale: f64,
}

impl MixedFilm {
    /// The rough film of a bearing of radial clearance C \[m\], length L \[m\], viscosity μ
    /// \[Pa·s\] and spin ω \[rad/s\]: κ_c = 4C²K′E′/(μωL²) from the asperity model (or no
    /// contact).
    pub fn new(
        roughness: Roughness,
        clearance_m: f64,
        length_m: f64,
        viscosity_pa_s: f64,
        spin_rad_s: f64,
        contact_factor: ContactFactor,
        asperity: Option<AsperityContact>,
    ) -> Result<Self, InputError> {
        crate::error::require_positive("parameters.radial_clearance_m", clearance_m)?;
        crate::error::require_positive("parameters.bearing_length_m", length_m)?;
        crate::error::require_positive("parameters.viscosity_pa_s", viscosity_pa_s)?;
        crate::error::require_positive("spin_rad_s", spin_rad_s.abs())?;
        let contact_scale = asperity
            .map(|a| {
                4.0 * clearance_m * clearance_m * a.k_prime * a.modulus_pa
                    / (viscosity_pa_s * spin_rad_s.abs() * length_m * length_m)
            })
            .unwrap_or(0.0);
        Ok(MixedFilm {
            roughness,
            sigma_over_clearance: roughness.sigma_m / clearance_m,
            contact_factor,
            contact_scale,
        })
    }
}

/// The Level-1 short-bearing film force by quadrature.
#[derive(Debug, Clone, PartialEq)]
pub struct AverageShortFilm {
    cos: Vec<f64>,
    sin: Vec<f64>,
    weight: f64,
    turbulence: Turbulence,
    reynolds: f64,
    mixed: Option<MixedFilm>,
}

/// Fewest quadrature points accepted.
pub const MIN_POINTS: usize = 32;

impl AverageShortFilm {
    /// A film with `n` midpoint-rule points (≥ [`MIN_POINTS`]), the turbulence model evaluated
    /// locally at Re_h = `reynolds`·H̃ (mean Reynolds number Re = ρωRC/μ ≥ 0), and optionally
    /// a rough film.
    pub fn new(
        n: usize,
        turbulence: Turbulence,
        reynolds: f64,
        mixed: Option<MixedFilm>,
    ) -> Result<Self, InputError> {
        if n < MIN_POINTS {
            return Err(InputError::range(
                "model.film_quadrature_points",
                n as f64,
                "≥ 32 (the spec uses 120-180)",
            ));
        }
        crate::error::require_non_negative("reynolds", reynolds)?;
        let (cos, sin) = (0..n)
            .map(|k| {
                let th = TAU * (k as f64 + 0.5) / n as f64;
                let (s, c) = th.sin_cos();
                (c, s)
            })
            .unzip();
        Ok(AverageShortFilm {
            cos,
            sin,
            weight: TAU / n as f64,
            turbulence,
            reynolds,
            mixed,
        })
    }

    /// Number of quadrature points.
    pub fn points(&self) -> usize {
        self.cos.len()
    }

    /// The film force and the asperity contact force on the journal, each \[f_x, f_y\] in units
    /// of F_B, unit positive spin, (x, y), (x′, y′) in units of C (ε < 1).
    #[inline]
    pub fn forces_unit_spin(&self, x: f64, y: f64, xd: f64, yd: f64) -> ([f64; 2], [f64; 2]) {
        let mut film = [0.0; 2];
        let mut contact = [0.0; 2];
        for (&c, &s) in self.cos.iter().zip(&self.sin) {
            let h = 1.0 - x * c - y * s;
            let wedge = 0.5 * (y * c - x * s);
            let squeeze = xd * c + yd * s;
            let t = self.turbulence.short_factor(self.reynolds * h);
            let (q, scale) = match &self.mixed {
                None => (wedge + squeeze, t / (h * h * h)),
                Some(m) => {
                    let hh = h / m.sigma_over_clearance;
                    let a = m.contact_factor.a(hh);
                    let q = a * (wedge + squeeze) + m.roughness.shear_flow_derivative(hh) * wedge;
                    let (_, phi_z) = m.roughness.pressure_flow(hh);
                    if m.contact_scale > 0.0 {
                        let pc = m.contact_scale * f52_fit(hh);
                        contact[0] -= pc * c;
                        contact[1] -= pc * s;
                    }
                    (q, t / (phi_z * h * h * h))
                }
            };
            if q > 0.0 {
                let p = 4.0 * q * scale;
                film[0] -= p * c;
                film[1] -= p * s;
            }
        }
        (
            [film[0] * self.weight, film[1] * self.weight],
            [contact[0] * self.weight, contact[1] * self.weight],
        )
    }

    /// The total force (film + asperity contact) on the journal, units of F_B.
    #[inline]
    pub fn force_unit_spin(&self, x: f64, y: f64, xd: f64, yd: f64) -> [f64; 2] {
        let (f, c) = self.forces_unit_spin(x, y, xd, yd);
        [f[0] + c[0], f[1] + c[1]]
    }
}

impl AverageShortFilm {
    /// The largest factor by which the local flow physics multiplies the smooth laminar
    /// squeeze pressure over the film thicknesses H̃ ∈ [1 − ε, 1 + ε] of a journal at `eps`:
    /// max A(H)·T(Re·H̃)/φ_z(H) over 17 samples (1 for a smooth laminar film). An estimate for
    /// the choice of explicit sub-steps, not a bound used in the force.
    pub fn max_flow_multiplier(&self, eps: f64) -> f64 {
        let eps = eps.clamp(0.0, 0.999);
        (0..=16)
            .map(|k| {
                let h = 1.0 - eps + 2.0 * eps * k as f64 / 16.0;
                let t = self.turbulence.short_factor(self.reynolds * h);
                match &self.mixed {
                    None => t,
                    Some(m) => {
                        let hh = h / m.sigma_over_clearance;
                        let (_, phi_z) = m.roughness.pressure_flow(hh);
                        m.contact_factor.a(hh) * t / phi_z
                    }
                }
            })
            .fold(1.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::super::short::capone_force;
    use super::super::test_support::{random_state, rel_err, SplitMix64};
    use super::super::turbulence::TurbulenceModel;
    use super::*;

    fn smooth(n: usize) -> AverageShortFilm {
        AverageShortFilm::new(n, Turbulence::new(TurbulenceModel::Laminar), 0.0, None).unwrap()
    }

    /// Oracle: with a smooth film (φ_z = A = 1, φ_s′ = 0) and laminar flow (T = 1) the
    /// Level-1 quadrature is the Capone closed form (spec §5.5: "this reduces exactly to
    /// §5.2(a)"). The midpoint rule on the kinked integrand converges as n⁻²: the error at
    /// 4096 points is below 2e-5 relative at 100 random states with ε ≤ 0.9, and doubling n
    /// divides the mean error by 3–5.
    #[test]
    fn smooth_laminar_film_is_the_capone_force() {
        let mut rng = SplitMix64::new(0xA7E0_0001);
        let (coarse, fine) = (smooth(1024), smooth(2048));
        let finest = smooth(4096);
        let (mut e1, mut e2) = (0.0, 0.0);
        for _ in 0..100 {
            let [x, y, xd, yd] = random_state(&mut rng);
            let want = capone_force(x, y, xd, yd);
            e1 += rel_err(coarse.force_unit_spin(x, y, xd, yd), want, 1e-9);
            e2 += rel_err(fine.force_unit_spin(x, y, xd, yd), want, 1e-9);
            let e = rel_err(finest.force_unit_spin(x, y, xd, yd), want, 1e-9);
            assert!(e < 2e-5, "({x}, {y}, {xd}, {yd}): {e}");
        }
        let ratio = e1 / e2;
        assert!((3.0..5.0).contains(&ratio), "convergence ratio {ratio}");
    }

    /// Oracle: local turbulence at a small displacement sees Re_h ≈ Re everywhere, so the
    /// force tends to T(Re) × Capone (Level 0): at ε = 10⁻³ the relative difference is below
    /// 10⁻³ (it is O(ε·d ln T/d ln Re)); at ε = 0.6 local turbulence differs from the global
    /// factor by more than 1 % (the thin film is less turbulent).
    #[test]
    fn local_turbulence_tends_to_the_global_factor() {
        let re = 5000.0;
        let tm = Turbulence::new(TurbulenceModel::NgPan);
        let f = AverageShortFilm::new(2048, tm, re, None).unwrap();
        let t = tm.short_factor(re);
        let (x, y, xd, yd) = (1e-3, 0.0, 0.0, 0.0);
        let want = capone_force(x, y, xd, yd).map(|v| v * t);
        let e = rel_err(f.force_unit_spin(x, y, xd, yd), want, 1e-15);
        assert!(e < 1e-3, "{e}");
        let (x, y) = (0.6, 0.0);
        let want = capone_force(x, y, 0.0, 0.0).map(|v| v * t);
        let e = rel_err(f.force_unit_spin(x, y, 0.0, 0.0), want, 1e-15);
        assert!(e > 0.01, "{e}");
    }

    /// Oracle: a very smooth rough film (σ/C = 10⁻⁵, H ≥ 10⁴·(1 − ε)) has φ_z, A → 1 and
    /// φ_s′ → 0, so it equals the smooth film within 10⁻³; asperity contact there is exactly 0.
    /// With a rough film close to contact, the asperity force is anti-parallel to the
    /// displacement (by the symmetry of H about the displacement direction) to 1e-9. In a short
    /// bearing the load is set by the side leakage, so longitudinal roughness (γ = 6, ridges
    /// along the sliding direction, φ_z < 1) carries more load than isotropic roughness, and
    /// transverse roughness (γ = 1/6, φ_z > 1) less (the opposite of the long bearing, whose
    /// load is set by the circumferential flow φ_x).
    #[test]
    fn rough_film_limits_and_symmetries() {
        let tm = Turbulence::new(TurbulenceModel::Laminar);
        let mixed = |gamma: f64, sigma_over_c: f64, contact: bool| {
            let r = Roughness::new(0.0, sigma_over_c * 1e-4, 1.0, gamma).unwrap();
            let a = contact.then(|| AsperityContact::new(0.055, 0.001, 15e6).unwrap());
            MixedFilm::new(r, 1e-4, 0.05, 1e-3, 100.0, ContactFactor::WuZheng, a).unwrap()
        };
        let (x, y, xd, yd) = (0.5, -0.3, 0.05, 0.02);
        let plain = smooth(360).force_unit_spin(x, y, xd, yd);
        let nearly = AverageShortFilm::new(360, tm, 0.0, Some(mixed(1.0, 1e-5, true))).unwrap();
        let (f, c) = nearly.forces_unit_spin(x, y, xd, yd);
        assert!(rel_err(f, plain, 1e-12) < 1e-3);
        assert_eq!(c, [0.0, 0.0]);
        let rough = AverageShortFilm::new(360, tm, 0.0, Some(mixed(1.0, 0.02, true))).unwrap();
        let (x, y) = (0.95 * 0.6f64.cos(), 0.95 * 0.6f64.sin());
        let (_, c) = rough.forces_unit_spin(x, y, 0.0, 0.0);
        let along = -(c[0] * x + c[1] * y) / 0.95;
        let across = (c[0] * y - c[1] * x) / 0.95;
        assert!(along > 0.0 && across.abs() < 1e-9 * along, "{c:?}");
        let load = |gamma: f64| {
            let f = AverageShortFilm::new(360, tm, 0.0, Some(mixed(gamma, 0.05, false))).unwrap();
            let v = f.force_unit_spin(0.7, 0.0, 0.0, 0.0);
            v[0].hypot(v[1])
        };
        let (transverse, isotropic, longitudinal) = (load(1.0 / 6.0), load(1.0), load(6.0));
        eprintln!(
            "loads: transverse {transverse}, isotropic {isotropic}, longitudinal {longitudinal}"
        );
        assert!(longitudinal > isotropic && isotropic > transverse);
    }

    /// Too few quadrature points names the key.
    #[test]
    fn too_few_points_is_bad_input() {
        let e = AverageShortFilm::new(8, Turbulence::new(TurbulenceModel::Laminar), 0.0, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("model.film_quadrature_points"), "{e}");
    }
}
