//! The film model of the finite solver: roughness (Patir–Cheng flow factors, contact factor,
//! shear flow), local turbulence and Greenwood–Tripp asperity contact (spec seed000 §5.4,
//! §5.5, §5.8). Equations and the discretisation are in the [module docs](super) and in
//! docs/theory-bearing.md, "Rough, turbulent and deformable film in the 2-D solver".
//!
//! With h the local film \[m\], H̃ = h/C and H = h/σ, the dimensionless average Reynolds
//! equation solved is
//!
//! ```text
//! ∂Θ(φ_x g_x H̃³ ∂Θ P) + ∂ζ(φ_z g_z H̃³ ∂ζ P) = s ∂Θ(φ_c H̃ + (σ/C) φ_s) + 2 A(H) ∂H̃/∂τ
//! ```
//!
//! with g = 12/k (k_x, k_z of [`Turbulence`] at the local Re_h = ρ|ω|R h/μ), φ_x, φ_z the
//! pressure flow factors with the bush's Peklenik number, φ_c the contact factor, A =
//! d(Hφ_c)/dH, φ_s = V_r1 Φ_s(H, γ₁) − V_r2 Φ_s(H, γ₂) the shear flow factor ([`Roughness`],
//! surface 1 the moving journal) and s = ω/ω_ref the signed spin, so the shear-flow term
//! changes sign with ω. A smooth laminar film has every factor 1 (φ_s = 0): the equation of
//! [`super`].

use crate::error::InputError;
use crate::model::bearing::mixed::{
    f52_fit, pressure_flow_x, pressure_flow_z, shear_stress_pressure_factor, AsperityContact,
    ContactFactor, Roughness, H_MIN, PEKLENIK_NODES,
};
use crate::model::bearing::turbulence::{Turbulence, TurbulenceModel, LAMINAR_K};

/// Water at 20 °C, kg/m³ (spec §5.7), the default density of a [`FilmModel`].
pub const WATER_DENSITY_KG_PER_M3: f64 = 998.0;

/// The physics of the film in the finite solver. [`FilmModel::smooth`] (the default) is the
/// smooth, laminar, contact-free film of the original solver and reproduces it bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmModel {
    /// Surface roughness: `None` for a smooth film. The pressure-flow factors use the bush's
    /// Peklenik number ([`Roughness::pressure_flow`]); a smooth journal on a rough bush gives
    /// φ_s = −Φ_s(H, γ_bush) (spec §5.5 \[REC\]).
    pub roughness: Option<Roughness>,
    /// The contact factor φ_c (used only with roughness).
    pub contact_factor: ContactFactor,
    /// Local turbulence, G_x = 12/k_x and G_z = 12/k_z at Re_h = ρ|ω|R h/μ; `None`: laminar.
    pub turbulence: Option<Turbulence>,
    /// Lubricant density ρ, kg/m³ (used only with turbulence).
    pub density_kg_per_m3: f64,
    /// Greenwood–Tripp asperity contact p_c = K′E′F_{5/2}(h/σ) (requires roughness); E′ is
    /// the composite modulus of [`AsperityContact::modulus_pa`], whose convention
    /// ([`crate::model::bearing::mixed::ModulusConvention`]) the caller chooses.
    pub asperity: Option<AsperityContact>,
}

impl Default for FilmModel {
    fn default() -> Self {
        Self::smooth()
    }
}

impl FilmModel {
    /// The smooth, laminar film without contact (water density, unused).
    pub fn smooth() -> Self {
        FilmModel {
            roughness: None,
            contact_factor: ContactFactor::WuZheng,
            turbulence: None,
            density_kg_per_m3: WATER_DENSITY_KG_PER_M3,
            asperity: None,
        }
    }

    /// Whether every factor is 1 (the original solver's film).
    pub fn is_smooth(&self) -> bool {
        self.roughness.is_none() && self.turbulence.is_none() && self.asperity.is_none()
    }

    /// Checks every field, naming it: roughness σ finite and > 0, Peklenik numbers in
    /// [1/9, 9], journal share in [0, 1]; density finite and > 0 when turbulence is on; a
    /// transition Reynolds number finite and > 0; asperity contact only with roughness, K′ and
    /// E′ finite and > 0.
    pub fn validate(&self) -> Result<(), InputError> {
        use crate::error::require_positive;
        if let Some(r) = &self.roughness {
            require_positive("film.roughness_m", r.sigma_m)?;
            for (field, g) in [
                ("film.peklenik", r.gamma_bush),
                ("film.peklenik (journal)", r.gamma_journal),
            ] {
                if !(g.is_finite() && (PEKLENIK_NODES[0]..=PEKLENIK_NODES[6]).contains(&g)) {
                    return Err(InputError::range(
                        field,
                        g,
                        "[1/9, 9] (the Patir-Cheng tables)",
                    ));
                }
            }
            if !(r.journal_share.is_finite() && (0.0..=1.0).contains(&r.journal_share)) {
                return Err(InputError::range(
                    "film.rough_surface (journal share)",
                    r.journal_share,
                    "[0, 1]",
                ));
            }
        }
        if let Some(t) = &self.turbulence {
            require_positive("lubricant.density_kg_per_m3", self.density_kg_per_m3)?;
            if let Some(re_c) = t.laminar_below_transition {
                require_positive("film.transition_reynolds", re_c)?;
            }
        }
        if let Some(a) = &self.asperity {
            if self.roughness.is_none() {
                return Err(InputError::invalid(
                    "film.asperity",
                    "asperity contact needs a rough film (film.roughness_m > 0)",
                ));
            }
            require_positive("film.asperity_k_prime", a.k_prime)?;
            require_positive("film.composite_modulus_pa", a.modulus_pa)?;
        }
        Ok(())
    }
}

/// The Patir–Cheng (1979) Couette shear-stress factor φ_f(H) of a Gaussian rough film, with
/// z = H/3 and ε* = 1/300: for z ≤ 1,
/// φ_f = (35/32) z [(1 − z²)³ ln(300(z + 1)) + (−55 + z(132 + z(345 + z(−160 + z(−405 +
/// z(60 + 147z))))))/60]; for z > 1,
/// φ_f = (35/32) z [(1 − z²)³ ln((z + 1)/(z − 1)) + (z/15)(66 + z²(30z² − 80))]; both give
/// 16/15·35/32 at z = 1, and φ_f → 1 for large H (1 beyond H = 30, where the second form
/// loses digits to cancellation). H is clamped at 0.5 like the other fits.
pub fn couette_shear_factor(h: f64) -> f64 {
    let z = h.max(H_MIN) / 3.0;
    if z >= 10.0 {
        return 1.0;
    }
    let a = 1.0 - z * z;
    let a3 = a * a * a;
    if z <= 1.0 {
        let poly = -55.0
            + z * (132.0 + z * (345.0 + z * (-160.0 + z * (-405.0 + z * (60.0 + 147.0 * z)))));
        35.0 / 32.0 * z * (a3 * (300.0 * (z + 1.0)).ln() + poly / 60.0)
    } else {
        let z2 = z * z;
        35.0 / 32.0
            * z
            * (a3 * ((z + 1.0) / (z - 1.0)).ln() + z / 15.0 * (66.0 + z2 * (30.0 * z2 - 80.0)))
    }
}

/// Couette shear factor of turbulent flow, τ = (μU/h)(1 + 0.0012 Re_h^0.94) (spec §5.4).
#[inline]
fn turbulent_couette(re_h: f64) -> f64 {
    1.0 + 0.0012 * re_h.powf(0.94)
}

/// The per-solve evaluation of a [`FilmModel`] at a dimensionless film H̃ = h/C (private to
/// the solver; no allocation, no checks).
#[derive(Debug, Clone, Copy)]
pub(crate) struct FilmKernel {
    rough: Option<Roughness>,
    cf: ContactFactor,
    /// C/σ: H = H̃·C/σ.
    c_over_sigma: f64,
    /// σ/C.
    sigma_over_c: f64,
    turb: Option<Turbulence>,
    /// ρ|ω|RC/μ: Re_h = re·H̃.
    re: f64,
    /// K′E′ \[Pa\] (0: no contact).
    contact_pa: f64,
    /// No factor at all.
    pub smooth: bool,
}

impl FilmKernel {
    /// The kernel of `film` for a bearing of radius R, clearance C, viscosity μ at spin ω.
    pub fn new(film: &FilmModel, radius_m: f64, clearance_m: f64, mu: f64, omega: f64) -> Self {
        let sigma = film.roughness.map(|r| r.sigma_m).unwrap_or(clearance_m);
        FilmKernel {
            rough: film.roughness,
            cf: film.contact_factor,
            c_over_sigma: clearance_m / sigma,
            sigma_over_c: sigma / clearance_m,
            turb: film.turbulence,
            re: film.density_kg_per_m3 * omega.abs() * radius_m * clearance_m / mu,
            contact_pa: film
                .asperity
                .filter(|_| film.roughness.is_some())
                .map(|a| a.k_prime * a.modulus_pa)
                .unwrap_or(0.0),
            smooth: film.is_smooth(),
        }
    }

    /// Whether asperity contact is on.
    #[inline]
    pub fn has_contact(&self) -> bool {
        self.contact_pa > 0.0
    }

    /// Circumferential conductance φ_x g_x H̃³.
    #[inline]
    pub fn kx(&self, h: f64) -> f64 {
        let mut k = h * h * h;
        if let Some(r) = &self.rough {
            k *= pressure_flow_x(h * self.c_over_sigma, r.gamma_bush);
        }
        if let Some(t) = &self.turb {
            k *= LAMINAR_K / t.kx(self.re * h);
        }
        k
    }

    /// Axial conductance φ_z g_z H̃³.
    #[inline]
    pub fn kz(&self, h: f64) -> f64 {
        let mut k = h * h * h;
        if let Some(r) = &self.rough {
            k *= pressure_flow_z(h * self.c_over_sigma, r.gamma_bush);
        }
        if let Some(t) = &self.turb {
            k *= LAMINAR_K / t.kz(self.re * h);
        }
        k
    }

    /// The Couette content φ_c H̃ + (σ/C) φ_s (H̃ for a smooth film).
    #[inline]
    pub fn content(&self, h: f64) -> f64 {
        match &self.rough {
            None => h,
            Some(r) => {
                let hh = h * self.c_over_sigma;
                self.cf.phi(hh) * h + self.sigma_over_c * r.shear_flow(hh)
            }
        }
    }

    /// The squeeze factor A = d(Hφ_c)/dH (1 for a smooth film).
    #[inline]
    pub fn squeeze(&self, h: f64) -> f64 {
        match &self.rough {
            None => 1.0,
            Some(_) => self.cf.a(h * self.c_over_sigma),
        }
    }

    /// Asperity contact pressure K′E′F_{5/2}(H) \[Pa\].
    #[inline]
    pub fn contact_pressure_pa(&self, h: f64) -> f64 {
        if self.contact_pa > 0.0 {
            self.contact_pa * f52_fit(h * self.c_over_sigma)
        } else {
            0.0
        }
    }

    /// Couette shear factor of the friction on the journal: (φ_f(H) + φ_fs(H))·(turbulent
    /// Couette factor), with [`couette_shear_factor`] φ_f and φ_fs = (V_r1 − V_r2)·(Patir–Cheng
    /// fit) ([`Roughness::shear_stress`]); 1·(turbulent factor) for a smooth film.
    #[inline]
    pub fn couette_shear(&self, h: f64) -> f64 {
        let mut f = 1.0;
        if let Some(r) = &self.rough {
            let hh = h * self.c_over_sigma;
            f = couette_shear_factor(hh) + r.shear_stress(hh);
        }
        if let Some(t) = &self.turb {
            if t.effective_model(self.re * h) != TurbulenceModel::Laminar {
                f *= turbulent_couette(self.re * h);
            }
        }
        f
    }

    /// d(φ_fp H)/dH, the factor of −½∫p ∂h/∂x in the Poiseuille friction (φ_fp = 1 − 1.40
    /// e^{−0.66H}, clamped at H = 0.5; 1 for a smooth film).
    #[inline]
    pub fn poiseuille_shear(&self, h: f64) -> f64 {
        match &self.rough {
            None => 1.0,
            Some(_) => {
                let hh = h * self.c_over_sigma;
                let d = if hh > H_MIN {
                    1.40 * 0.66 * (-0.66 * hh).exp()
                } else {
                    0.0
                };
                shear_stress_pressure_factor(hh) + hh * d
            }
        }
    }
}
