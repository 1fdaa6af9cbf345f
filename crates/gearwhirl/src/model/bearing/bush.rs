//! Elastic bush: radial deformation of a linearly elastic bush bonded in a rigid housing
//! under a film pressure field, and the film–deformation relaxation iteration (spec seed000
//! §5.6). Theory, element, boundary conditions and oracles: `docs/theory-bush.md`.
//!
//! # Frame and signs
//! Θ is the bearing-frame angle of the module docs of [`super`]; z is the axial position
//! from the mid-plane. The bush (thickness t, modulus E, Poisson ratio ν) occupies
//! R ≤ r ≤ R + t; its outer surface is bonded to a rigid housing. A film pressure p ≥ 0 on
//! the inner surface pushes the bush **outward**; the deformation δ is the outward radial
//! displacement of the inner surface (m), so that the film becomes
//! h = C − X cos Θ − Y sin Θ + δ(Θ, z) (spec §5.6). All pressures in Pa, deformations in m,
//! compliances in m/Pa.
//!
//! # Three compliance models
//! - [`BushMaterial::winkler_compliance`]: the constrained column, δ = t(1+ν)(1−2ν)/((1−ν)E)·p
//!   (local; spec §5.6, tagged \[STD\]).
//! - [`CirculantCompliance`]: the 1-D influence coefficients D(Θ, Θ′) of the plane-strain
//!   annulus, from a finite-element model ([`AnnulusModel`]: bilinear quadrilaterals in
//!   (r, Θ), polar displacement components, selective reduced integration, periodic in Θ,
//!   outer surface fixed), factorised by a sparse Cholesky decomposition (`faer`). By
//!   rotational symmetry D is circulant, so one column is computed and stored; applying it
//!   costs O(n²) and allocates nothing. For the dynamics (z-mean pressure, spec §5.6).
//! - [`SurfaceCompliance`]: the 2-D influence operator of the bush surface (Θ, z) for the
//!   static finite solver: the flattened elastic layer on a rigid base (t ≪ R), periodic in Θ,
//!   with the axial end faces **restrained** (no axial displacement, no shear: sliding on
//!   rigid end plates), solved exactly by the Fourier (layer) solution
//!   [`layer_compliance`]; the fluid nodes (stretched Θᵢ, zⱼ = j·Δz from the mid-plane)
//!   are mapped to and from its uniform grid by periodic linear interpolation.
//!
//! [`couple`] iterates pressure ↔ deformation with relaxation for any film solver and any
//! [`Compliance`].

mod annulus;
mod coupling;
mod surface;
#[cfg(test)]
mod tests;

pub use annulus::{AnnulusMesh, AnnulusModel, CirculantCompliance};
pub use coupling::{
    couple, CouplingError, CouplingReport, CouplingSettings, CouplingWorkspace, RelaxationScheme,
    AITKEN_MAX_RELAXATION, AITKEN_MIN_RELAXATION,
};
pub use surface::{SurfaceCompliance, SurfaceDeformer};

use crate::error::{require_positive, InputError};

/// Largest Poisson ratio accepted (exclusive): ν = 0.5 is incompressible, where the
/// constrained-column compliance vanishes and the displacement FE needs a mixed formulation.
pub const POISSON_LIMIT: f64 = 0.5;

/// Linear-elastic bush material and thickness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BushMaterial {
    /// Young's modulus E, Pa (> 0).
    pub modulus_pa: f64,
    /// Poisson ratio ν, in (−1, 0.5).
    pub poisson: f64,
    /// Bush wall thickness t (housing bore radius minus bush bore radius), m (> 0).
    pub thickness_m: f64,
}

impl BushMaterial {
    /// Checks E > 0, t > 0 (finite) and −1 < ν < 0.5. An incompressible rubber (ν ≥ 0.5) is
    /// rejected with a message: its constrained-column compliance is zero, so use the FE
    /// influence coefficients with an effective ν just below ½ (e.g. 0.45–0.49), as spec §5.6
    /// recommends.
    pub fn validate(&self) -> Result<(), InputError> {
        require_positive("bush.modulus_pa", self.modulus_pa)?;
        require_positive("bush.thickness_m", self.thickness_m)?;
        let nu = self.poisson;
        if !(nu > -1.0 && nu < POISSON_LIMIT) {
            return Err(InputError::range(
                "bush.poisson",
                nu,
                "(-1, 0.5); an incompressible bush (nu >= 0.5) has zero constrained-column \
                 compliance: use the finite-element influence coefficients with an effective \
                 nu just below 0.5 (e.g. 0.45, spec 5.6)",
            ));
        }
        Ok(())
    }

    /// Lamé's first parameter λ = Eν/((1+ν)(1−2ν)), Pa.
    pub fn lame_lambda_pa(&self) -> f64 {
        let nu = self.poisson;
        self.modulus_pa * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))
    }

    /// Shear modulus μ = E/(2(1+ν)), Pa.
    pub fn shear_modulus_pa(&self) -> f64 {
        self.modulus_pa / (2.0 * (1.0 + self.poisson))
    }

    /// Constrained (oedometric, P-wave) modulus λ + 2μ = (1−ν)E/((1+ν)(1−2ν)), Pa.
    pub fn constrained_modulus_pa(&self) -> f64 {
        let nu = self.poisson;
        (1.0 - nu) * self.modulus_pa / ((1.0 + nu) * (1.0 - 2.0 * nu))
    }

    /// Winkler / constrained-column compliance t(1+ν)(1−2ν)/((1−ν)E), m/Pa (spec §5.6): the
    /// deformation per unit pressure of a thin layer under a slowly varying load.
    pub fn winkler_compliance(&self) -> f64 {
        self.thickness_m / self.constrained_modulus_pa()
    }
}

/// Surface compliance of an elastic layer of thickness t bonded to a rigid base, under a
/// normal surface pressure p₀ cos(ξx) (plane strain; for a 3-D layer under
/// p₀ cos(ξ_x x) cos(ξ_z z) the same formula holds with ξ = |(ξ_x, ξ_z)|). Returns
/// δ/p₀ in m/Pa, the normal surface displacement (into the layer) per unit pressure
/// amplitude:
///
/// ```text
/// δ/p₀ = 2(1−ν²)/(Eξ) · [κ sinh 2ξt − 2ξt] / [κ cosh 2ξt + 2(ξt)² + (1+κ²)/2],  κ = 3 − 4ν
/// ```
///
/// derived from the Navier equations with the bonded base (u = v = 0 at the base) and a
/// shear-free loaded surface (the plane-strain layer of Johnson, *Contact Mechanics* §2.9,
/// worked out in `docs/theory-bush.md`). Limits: ξt → 0 gives the Winkler value
/// t(1+ν)(1−2ν)/((1−ν)E); ξt → ∞ the half-space 2(1−ν²)/(Eξ). Evaluated in a form that
/// neither overflows (large ξt) nor cancels (ξt → 0, where the Winkler limit is used
/// below ξt = 10⁻⁴, error O((ξt)²) ≈ 10⁻⁸). `material` is assumed valid.
pub fn layer_compliance(material: &BushMaterial, wavenumber_per_m: f64) -> f64 {
    let t = material.thickness_m;
    let a = wavenumber_per_m.abs() * t;
    if a < 1e-4 {
        return material.winkler_compliance();
    }
    let nu = material.poisson;
    let kappa = 3.0 - 4.0 * nu;
    let c2 = (2.0 * a).cosh();
    // Divide numerator and denominator by cosh 2a: no overflow for large a (1/∞ = 0).
    let inv = 1.0 / c2;
    let num = kappa * (2.0 * a).tanh() - 2.0 * a * inv;
    let den = kappa + (2.0 * a * a + 0.5 * (1.0 + kappa * kappa)) * inv;
    2.0 * (1.0 - nu * nu) * t / (material.modulus_pa * a) * num / den
}

/// A compliance operator: the deformation (m) produced by a pressure field (Pa) on its
/// nodes. `&mut self` lets an operator keep its scratch space (allocation-free use).
pub trait Compliance {
    /// Writes δ = D·p into `deformation_m` (same length as `pressure_pa`). Allocates
    /// nothing.
    fn deform(&mut self, pressure_pa: &[f64], deformation_m: &mut [f64]);
}

/// The local Winkler (constrained-column) compliance as an operator: δ_k = c·p_k.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WinklerCompliance {
    /// Compliance c, m/Pa.
    pub compliance_m_per_pa: f64,
}

impl WinklerCompliance {
    /// The Winkler compliance of a validated material.
    pub fn new(material: &BushMaterial) -> Result<Self, InputError> {
        material.validate()?;
        Ok(Self {
            compliance_m_per_pa: material.winkler_compliance(),
        })
    }
}

impl Compliance for WinklerCompliance {
    fn deform(&mut self, pressure_pa: &[f64], deformation_m: &mut [f64]) {
        assert_eq!(pressure_pa.len(), deformation_m.len(), "Winkler: lengths");
        for (d, p) in deformation_m.iter_mut().zip(pressure_pa) {
            *d = self.compliance_m_per_pa * p;
        }
    }
}

/// Errors of the bush models.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BushError {
    /// Invalid material, geometry, mesh or node layout.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The stiffness matrix could not be factorised (not positive definite).
    #[error("bush finite-element model: {0}")]
    Factorisation(String),
}
