//! The seed-000 water-lubricated bearing–gear–rotor system (preset `water-gear-rotor`).
//!
//! Nine degrees of freedom (spec `seed000-water-bearing-gear-rotor.md` §2–§6): the bearing
//! housing centre `(x_b, y_b)` on a linear + cubic suspension, the journal `(x_j, y_j)` carrying
//! the water-film force, the rotor disc with the pinion `(x_r, y_r)` carrying the unbalance and
//! the mesh force, the large gear `(x_g, y_g)` on its own support, and the relative torsional
//! mesh coordinate `q = r_p θ_p − r_g θ_g`. The state is
//! `[x_b, y_b, x_j, y_j, x_r, y_r, x_g, y_g, q, x_b′, …, q′]` in units of the radial clearance
//! `C`, with `τ = ωt` and `( )′ = d/dτ`.
//!
//! Frame: `x` horizontal, `y` vertical up, gravity in `−y`; the journal spins in the `+Θ` sense
//! (from `+x` towards `+y`). The film force acts on the journal and its reaction on the housing.
//! The dimensionless equations are written out in `docs/theory.md` exactly as implemented here;
//! every group is recomputed from the dimensional parameters at each speed ratio `s`.

use super::bearing::average::{
    BushCompliance, CouplingSettings, DeformableShortFilm, FastAverageShortFilm, MixedFilm,
};
use super::bearing::bush::{AnnulusMesh, BushError, BushMaterial, CirculantCompliance};
use super::bearing::film::{self, Film, FilmForceLaw, LongPiFilm};
use super::bearing::finite_film::{FiniteFilmSettings, FiniteFilmTable};
use super::bearing::long::long_to_short_units;
use super::bearing::mixed::{AsperityContact, ContactFactor, Roughness};
use super::bearing::turbulence::{Turbulence, TurbulenceModel};
use super::bearing::FilmLaw;
use super::rotor_components::{
    film_eccentricity_squared, Disc, GearBody, GearMesh, HousingGroups, MeshLine, Planar, Station,
};
use crate::error::{require_in_closed, require_positive, require_positive_at_most, InputError};
use crate::system::{DynamicalSystem, StateFault};
use std::f64::consts::TAU;

/// Number of first-order states (9 DOF).
pub const STATES: usize = 18;

/// Index of each coordinate in the state vector; add [`VELOCITY_OFFSET`] for its τ-derivative.
pub mod index {
    /// Bearing housing (bearing geometric centre), horizontal.
    pub const X_B: usize = 0;
    /// Bearing housing, vertical.
    pub const Y_B: usize = 1;
    /// Journal, horizontal.
    pub const X_J: usize = 2;
    /// Journal, vertical.
    pub const Y_J: usize = 3;
    /// Rotor disc with pinion (rotor geometric centre), horizontal.
    pub const X_R: usize = 4;
    /// Rotor disc, vertical.
    pub const Y_R: usize = 5;
    /// Large gear centre, horizontal.
    pub const X_G: usize = 6;
    /// Large gear centre, vertical.
    pub const Y_G: usize = 7;
    /// Relative torsional mesh coordinate q = r_p θ_p − r_g θ_g.
    pub const Q: usize = 8;
}

/// Offset from a coordinate's index to its velocity's index.
pub const VELOCITY_OFFSET: usize = 9;

/// Names of the 18 states, as used in data files.
pub const STATE_NAMES: [&str; STATES] = [
    "x_b", "y_b", "x_j", "y_j", "x_r", "y_r", "x_g", "y_g", "q", "dx_b", "dy_b", "dx_j", "dy_j",
    "dx_r", "dy_r", "dx_g", "dy_g", "dq",
];

/// Dimensional (SI) parameters of the system. Defaults: spec §11. In a study file they form
/// the `[parameters]` table; every key is optional and an unknown key is an error.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Parameters {
    /// Rotor disc + pinion mass m_r \[kg\].
    pub rotor_mass_kg: f64,
    /// Journal mass m_j (rotor mass lumped at the bearing station) \[kg\].
    pub journal_mass_kg: f64,
    /// Bearing housing mass m_b \[kg\].
    pub housing_mass_kg: f64,
    /// Total lateral shaft stiffness k between disc and journals [N/m] (each journal sees k/2).
    pub shaft_stiffness_n_per_m: f64,
    /// Linear suspension stiffness k_s1 [N/m].
    pub suspension_stiffness_n_per_m: f64,
    /// Cubic suspension stiffness k_s2 [N/m³].
    pub suspension_cubic_stiffness_n_per_m3: f64,
    /// Rotor (disc) damping c_r [N·s/m].
    pub rotor_damping_ns_per_m: f64,
    /// Journal damping c_j [N·s/m].
    pub journal_damping_ns_per_m: f64,
    /// Suspension (housing) damping c_b [N·s/m].
    pub housing_damping_ns_per_m: f64,
    /// Quadratic suspension damping c_q for variant V4, force c_q·Ẋ|Ẋ| [N·s²/m²] (0 = off).
    pub housing_quadratic_damping_ns2_per_m2: f64,
    /// Large-gear mass m_g \[kg\].
    pub gear_mass_kg: f64,
    /// Large-gear support stiffness k_g [N/m].
    pub gear_support_stiffness_n_per_m: f64,
    /// Large-gear support damping c_g [N·s/m].
    pub gear_support_damping_ns_per_m: f64,
    /// Pinion base radius r_p \[m\].
    pub pinion_radius_m: f64,
    /// Gear base radius r_g \[m\].
    pub gear_radius_m: f64,
    /// Pinion polar moment of inertia I_p [kg·m²].
    pub pinion_inertia_kg_m2: f64,
    /// Gear polar moment of inertia I_g [kg·m²].
    pub gear_inertia_kg_m2: f64,
    /// Mean mesh stiffness k_m0 [N/m].
    pub mesh_stiffness_n_per_m: f64,
    /// Relative mesh-stiffness variation ε_m (sinusoidal amplitude, or the rectangular wave's
    /// half-difference) [-].
    pub mesh_stiffness_variation: f64,
    /// Number of pinion teeth z_p (mesh frequency z_p·ω) [-].
    pub pinion_teeth: f64,
    /// Mesh damping ratio ζ_m, c_m = 2 ζ_m √(k_m0 m_e) [-].
    pub mesh_damping_ratio: f64,
    /// Half backlash b (total 2b) \[m\].
    pub half_backlash_m: f64,
    /// Static transmission error amplitude e_a \[m\].
    pub transmission_error_m: f64,
    /// Static mesh preload F_0 (= T_p/r_p at steady load) \[N\].
    pub preload_n: f64,
    /// Mass unbalance eccentricity ρ_u of the rotor disc \[m\].
    pub unbalance_m: f64,
    /// Bearing radius R \[m\].
    pub bearing_radius_m: f64,
    /// Bearing length L \[m\].
    pub bearing_length_m: f64,
    /// Radial clearance C \[m\].
    pub radial_clearance_m: f64,
    /// Water dynamic viscosity μ [Pa·s] (ignored when `water_temperature_c` is given).
    pub viscosity_pa_s: f64,
    /// Water temperature [°C], 0–100: when given, the viscosity is the Vogel law's μ(T)
    /// (spec §5.7, [`super::bearing::lubricant`]) instead of `viscosity_pa_s`. Not set by default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub water_temperature_c: Option<f64>,
    /// Water density ρ_w [kg/m³].
    pub density_kg_per_m3: f64,
    /// Gravitational acceleration g [m/s²].
    pub gravity_m_per_s2: f64,
    /// Variant V2: mass of the separate pinion body m_p \[kg\].
    pub pinion_mass_kg: f64,
    /// Variant V2: lateral stiffness of the joint between rotor disc and pinion k_p [N/m].
    pub pinion_joint_stiffness_n_per_m: f64,
    /// Variant V2: damping of the disc–pinion joint c_p [N·s/m].
    pub pinion_joint_damping_ns_per_m: f64,
    /// Variant V3: mass of the second bearing housing \[kg\].
    pub housing2_mass_kg: f64,
    /// Variant V3: linear suspension stiffness of the second housing [N/m].
    pub suspension2_stiffness_n_per_m: f64,
    /// Variant V3: cubic suspension stiffness of the second housing [N/m³].
    pub suspension2_cubic_stiffness_n_per_m3: f64,
    /// Variant V3: suspension damping of the second housing [N·s/m].
    pub housing2_damping_ns_per_m: f64,
}

impl Default for Parameters {
    /// The recommended default set of spec §11 (\[REC\]).
    fn default() -> Self {
        Parameters {
            rotor_mass_kg: 32.1,
            journal_mass_kg: 4.0,
            housing_mass_kg: 5.0,
            shaft_stiffness_n_per_m: 2.5e7,
            suspension_stiffness_n_per_m: 2.5e7,
            suspension_cubic_stiffness_n_per_m3: 2.5e14,
            rotor_damping_ns_per_m: 2100.0,
            journal_damping_ns_per_m: 1050.0,
            housing_damping_ns_per_m: 2000.0,
            housing_quadratic_damping_ns2_per_m2: 0.0,
            gear_mass_kg: 50.0,
            gear_support_stiffness_n_per_m: 5.0e7,
            gear_support_damping_ns_per_m: 5000.0,
            pinion_radius_m: 0.05,
            gear_radius_m: 0.10,
            pinion_inertia_kg_m2: 0.04,
            gear_inertia_kg_m2: 0.5,
            mesh_stiffness_n_per_m: 1.0e8,
            mesh_stiffness_variation: 0.2,
            pinion_teeth: 20.0,
            mesh_damping_ratio: 0.05,
            half_backlash_m: 5.0e-5,
            transmission_error_m: 1.0e-5,
            preload_n: 500.0,
            unbalance_m: 1.0e-5,
            bearing_radius_m: 0.05,
            bearing_length_m: 0.04,
            radial_clearance_m: 1.0e-4,
            viscosity_pa_s: 1.0e-3,
            water_temperature_c: None,
            density_kg_per_m3: 998.0,
            gravity_m_per_s2: 9.81,
            // V2 [REC]: the pinion of the rotor benchmark (m_p = 4 kg, spec §11 note) on a
            // joint ten times stiffer than the shaft, damped like the journal.
            pinion_mass_kg: 4.0,
            pinion_joint_stiffness_n_per_m: 2.5e8,
            pinion_joint_damping_ns_per_m: 1050.0,
            // V3 [REC]: the second housing equal to the first by default.
            housing2_mass_kg: 5.0,
            suspension2_stiffness_n_per_m: 2.5e7,
            suspension2_cubic_stiffness_n_per_m3: 2.5e14,
            housing2_damping_ns_per_m: 2000.0,
        }
    }
}

impl Parameters {
    /// The water viscosity in use \[Pa·s\]: the Vogel law at `water_temperature_c` when
    /// given, else `viscosity_pa_s`.
    #[inline]
    pub fn viscosity(&self) -> f64 {
        match self.water_temperature_c {
            Some(t) => super::bearing::lubricant::vogel_water_viscosity_pa_s(t),
            None => self.viscosity_pa_s,
        }
    }

    /// Checks every field, naming the first one out of range (prefix e.g. `parameters.`).
    pub fn validate(&self, prefix: &str) -> Result<(), InputError> {
        if let Some(t) = self.water_temperature_c {
            super::bearing::lubricant::check_water_temperature(
                &format!("{prefix}water_temperature_c"),
                t,
            )?;
        }
        let f = |n: &str| format!("{prefix}{n}");
        // Every field has a finite range: (0, max] for quantities that must be positive,
        // [0, max] for those that may vanish (bounds: [`crate::limits`]).
        use crate::limits::*;
        let positive = [
            ("rotor_mass_kg", self.rotor_mass_kg, MAX_MASS_KG),
            ("journal_mass_kg", self.journal_mass_kg, MAX_MASS_KG),
            ("housing_mass_kg", self.housing_mass_kg, MAX_MASS_KG),
            (
                "shaft_stiffness_n_per_m",
                self.shaft_stiffness_n_per_m,
                MAX_STIFFNESS_N_PER_M,
            ),
            (
                "suspension_stiffness_n_per_m",
                self.suspension_stiffness_n_per_m,
                MAX_STIFFNESS_N_PER_M,
            ),
            ("gear_mass_kg", self.gear_mass_kg, MAX_MASS_KG),
            ("pinion_radius_m", self.pinion_radius_m, MAX_LENGTH_M),
            ("gear_radius_m", self.gear_radius_m, MAX_LENGTH_M),
            (
                "pinion_inertia_kg_m2",
                self.pinion_inertia_kg_m2,
                MAX_INERTIA_KG_M2,
            ),
            (
                "gear_inertia_kg_m2",
                self.gear_inertia_kg_m2,
                MAX_INERTIA_KG_M2,
            ),
            (
                "mesh_stiffness_n_per_m",
                self.mesh_stiffness_n_per_m,
                MAX_STIFFNESS_N_PER_M,
            ),
            ("pinion_teeth", self.pinion_teeth, f64::from(MAX_TEETH)),
            ("bearing_radius_m", self.bearing_radius_m, MAX_LENGTH_M),
            ("bearing_length_m", self.bearing_length_m, MAX_LENGTH_M),
            ("viscosity_pa_s", self.viscosity_pa_s, MAX_VISCOSITY_PA_S),
            (
                "density_kg_per_m3",
                self.density_kg_per_m3,
                MAX_DENSITY_KG_PER_M3,
            ),
            ("pinion_mass_kg", self.pinion_mass_kg, MAX_MASS_KG),
            (
                "pinion_joint_stiffness_n_per_m",
                self.pinion_joint_stiffness_n_per_m,
                MAX_STIFFNESS_N_PER_M,
            ),
            ("housing2_mass_kg", self.housing2_mass_kg, MAX_MASS_KG),
            (
                "suspension2_stiffness_n_per_m",
                self.suspension2_stiffness_n_per_m,
                MAX_STIFFNESS_N_PER_M,
            ),
        ];
        for (n, v, max) in positive {
            require_positive_at_most(&f(n), v, max)?;
        }
        let c = self.radial_clearance_m;
        if !(c > 0.0 && c < MAX_CLEARANCE_M) {
            return Err(InputError::range(
                f("radial_clearance_m"),
                crate::error::compact_number(c),
                format!("(0, {MAX_CLEARANCE_M}) m, i.e. > 0 and below 10 cm"),
            ));
        }
        let non_negative = [
            (
                "suspension_cubic_stiffness_n_per_m3",
                self.suspension_cubic_stiffness_n_per_m3,
                MAX_CUBIC_STIFFNESS_N_PER_M3,
            ),
            (
                "rotor_damping_ns_per_m",
                self.rotor_damping_ns_per_m,
                MAX_DAMPING_NS_PER_M,
            ),
            (
                "journal_damping_ns_per_m",
                self.journal_damping_ns_per_m,
                MAX_DAMPING_NS_PER_M,
            ),
            (
                "housing_damping_ns_per_m",
                self.housing_damping_ns_per_m,
                MAX_DAMPING_NS_PER_M,
            ),
            (
                "housing_quadratic_damping_ns2_per_m2",
                self.housing_quadratic_damping_ns2_per_m2,
                MAX_QUADRATIC_DAMPING_NS2_PER_M2,
            ),
            (
                "gear_support_stiffness_n_per_m",
                self.gear_support_stiffness_n_per_m,
                MAX_STIFFNESS_N_PER_M,
            ),
            (
                "gear_support_damping_ns_per_m",
                self.gear_support_damping_ns_per_m,
                MAX_DAMPING_NS_PER_M,
            ),
            (
                "mesh_damping_ratio",
                self.mesh_damping_ratio,
                MAX_DAMPING_RATIO,
            ),
            ("half_backlash_m", self.half_backlash_m, MAX_OFFSET_M),
            (
                "transmission_error_m",
                self.transmission_error_m,
                MAX_OFFSET_M,
            ),
            ("preload_n", self.preload_n, MAX_FORCE_N),
            ("unbalance_m", self.unbalance_m, MAX_OFFSET_M),
            (
                "gravity_m_per_s2",
                self.gravity_m_per_s2,
                MAX_GRAVITY_M_PER_S2,
            ),
            (
                "pinion_joint_damping_ns_per_m",
                self.pinion_joint_damping_ns_per_m,
                MAX_DAMPING_NS_PER_M,
            ),
            (
                "suspension2_cubic_stiffness_n_per_m3",
                self.suspension2_cubic_stiffness_n_per_m3,
                MAX_CUBIC_STIFFNESS_N_PER_M3,
            ),
            (
                "housing2_damping_ns_per_m",
                self.housing2_damping_ns_per_m,
                MAX_DAMPING_NS_PER_M,
            ),
        ];
        for (n, v, max) in non_negative {
            require_in_closed(&f(n), v, 0.0, max)?;
        }
        let em = self.mesh_stiffness_variation;
        if !(em.is_finite() && (0.0..1.0).contains(&em)) {
            return Err(InputError::range(
                f("mesh_stiffness_variation"),
                em,
                "[0, 1)",
            ));
        }
        Ok(())
    }

    /// The reference natural frequency ω_n \[rad/s\] that defines the speed ratio s = ω/ω_n and
    /// the damping ratios: √(k/m_r) of the shaft, or √(k_s/m_b) of the suspension.
    pub fn reference_natural_frequency(&self, which: NaturalFrequency) -> f64 {
        match which {
            NaturalFrequency::Shaft => (self.shaft_stiffness_n_per_m / self.rotor_mass_kg).sqrt(),
            NaturalFrequency::Suspension => {
                (self.suspension_stiffness_n_per_m / self.housing_mass_kg).sqrt()
            }
        }
    }

    /// These parameters with the damping of `body` set to the damping ratio `ratio`, defined
    /// on the rotor: c = 2 ratio m_r ω_n (`'b'` housing, `'j'` journal, `'g'` gear support, `'r'`
    /// or any other the rotor), and for the mesh (`'m'`) ζ_m such that c_m/(2 m_r ω_n) = ratio with
    /// c_m = 2ζ_m√(k_m0 m_e). The damping-ratio sweeps of a study use it.
    pub fn with_damping_ratio(
        &self,
        which: NaturalFrequency,
        body: char,
        ratio: f64,
    ) -> Parameters {
        let wn = self.reference_natural_frequency(which);
        let c = 2.0 * ratio * self.rotor_mass_kg * wn;
        let zeta_m =
            c / (2.0 * (self.mesh_stiffness_n_per_m * self.equivalent_mesh_mass_kg()).sqrt());
        let mut p = self.clone();
        match body {
            'm' => p.mesh_damping_ratio = zeta_m,
            'b' => p.housing_damping_ns_per_m = c,
            'j' => p.journal_damping_ns_per_m = c,
            'g' => p.gear_support_damping_ns_per_m = c,
            _ => p.rotor_damping_ns_per_m = c,
        }
        p
    }

    /// Effective torsional mesh mass m_e = 1/(r_p²/I_p + r_g²/I_g) \[kg\].
    pub fn equivalent_mesh_mass_kg(&self) -> f64 {
        1.0 / (self.pinion_radius_m.powi(2) / self.pinion_inertia_kg_m2
            + self.gear_radius_m.powi(2) / self.gear_inertia_kg_m2)
    }

    /// Mesh damping c_m = 2 ζ_m √(k_m0 m_e) [N·s/m].
    pub fn mesh_damping_ns_per_m(&self) -> f64 {
        2.0 * self.mesh_damping_ratio
            * (self.mesh_stiffness_n_per_m * self.equivalent_mesh_mass_kg()).sqrt()
    }
}

/// The rectangular stiffness wave's low (single-pair) level k_m0[1 − 2ε_m(ε_α − 1)] must stay
/// positive: ε_m < 1/(2(ε_α − 1)). (The sinusoid's 1 − ε_m > 0 is the `[0, 1)` range of
/// `mesh_stiffness_variation` itself.)
fn check_mesh_levels(p: &Parameters, o: &Options) -> Result<(), InputError> {
    if let MeshStiffness::Rectangular { contact_ratio } = o.mesh_stiffness {
        let em = p.mesh_stiffness_variation;
        let limit = 1.0 / (2.0 * (contact_ratio - 1.0));
        if 1.0 - 2.0 * em * (contact_ratio - 1.0) <= 0.0 {
            return Err(InputError::range(
                "parameters.mesh_stiffness_variation",
                em,
                format!(
                    "[0, {limit:.6}) with model.mesh_stiffness = \"rectangular\" and \
                     model.contact_ratio = {contact_ratio} (the single-pair stiffness \
                     k_m0[1 − 2ε_m(ε_α − 1)] must stay positive)"
                ),
            ));
        }
    }
    Ok(())
}

/// Which torsional model the mesh uses (spec §2 variants).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Torsion {
    /// The relative torsional coordinate q is a degree of freedom (default).
    Dynamic,
    /// Variant V1: q frozen at the static wind-up q₀ = β + f̂₀/κ_m (purely lateral mesh).
    Frozen,
}

/// Direction of the mesh line of action n (spec §6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LineOfAction {
    /// n = (1, 0): the seed's "coupling restricted to the horizontal plane" (default).
    Horizontal,
    /// n = (0, 1).
    Vertical,
    /// n = (cos α, sin α) for a pressure angle α in degrees (typically 20°).
    PressureAngle(f64),
}

impl LineOfAction {
    /// The unit vector (n_x, n_y).
    pub fn unit_vector(&self) -> (f64, f64) {
        match *self {
            LineOfAction::Horizontal => (1.0, 0.0),
            LineOfAction::Vertical => (0.0, 1.0),
            LineOfAction::PressureAngle(deg) => {
                let a = deg.to_radians();
                (a.cos(), a.sin())
            }
        }
    }
}

/// Time variation of the mesh stiffness (spec §6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MeshStiffness {
    /// k_m(τ) = k_m0 [1 + ε_m cos(z_p τ)] (default).
    Sinusoidal,
    /// Rectangular single/double-tooth wave with contact ratio ε_α ∈ (1, 2) and d = ε_α − 1:
    /// k_m0[1 + 2ε_m(1 − d)] while frac(z_p τ/2π) < d (two pairs in contact), else
    /// k_m0(1 − 2ε_m d) \[REC\]: mean k_m0 and peak-to-peak 2ε_m k_m0, as the sinusoid.
    Rectangular {
        /// Contact ratio ε_α.
        contact_ratio: f64,
    },
}

/// How the speed ratio s is defined: ω = s·ω_n (spec §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NaturalFrequency {
    /// ω_n = √(k/m_r) (default, \[MEM\]).
    Shaft,
    /// ω_n = √(k_s1/m_b) (variant).
    Suspension,
}

/// Modelling options; every \[REC\] choice of the spec is one of these.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Film force law (default: Capone short bearing).
    pub film_law: FilmLaw,
    /// Settings of the Level-1 film (quadrature, roughness, asperity contact).
    pub film: FilmSettings,
    /// Turbulence multiplier at the mean Reynolds number (Level 0).
    pub turbulence: Turbulence,
    /// Torsional model of the mesh.
    pub torsion: Torsion,
    /// Mesh line of action.
    pub line_of_action: LineOfAction,
    /// Mesh-stiffness form.
    pub mesh_stiffness: MeshStiffness,
    /// Backlash dead zone on (default) or a linear mesh f_b(δ) = δ.
    pub backlash: bool,
    /// Definition of ω_n in ω = s ω_n.
    pub natural_frequency: NaturalFrequency,
    /// Film eccentricity ratio at which the divergence guard stops the run (film closed).
    pub eccentricity_limit: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            film_law: FilmLaw::ShortCapone,
            film: FilmSettings::default(),
            turbulence: Turbulence {
                model: TurbulenceModel::NgPan,
                laminar_below_transition: None,
            },
            torsion: Torsion::Dynamic,
            line_of_action: LineOfAction::Horizontal,
            mesh_stiffness: MeshStiffness::Sinusoidal,
            backlash: true,
            natural_frequency: NaturalFrequency::Shaft,
            eccentricity_limit: 0.9999,
        }
    }
}

impl Options {
    /// Checks option values that have ranges.
    pub fn validate(&self, prefix: &str) -> Result<(), InputError> {
        if let MeshStiffness::Rectangular { contact_ratio } = self.mesh_stiffness {
            if !(contact_ratio.is_finite() && contact_ratio > 1.0 && contact_ratio < 2.0) {
                return Err(InputError::range(
                    format!("{prefix}contact_ratio"),
                    contact_ratio,
                    "(1, 2)",
                ));
            }
        }
        if let LineOfAction::PressureAngle(a) = self.line_of_action {
            if !(a.is_finite() && a.abs() <= 90.0) {
                return Err(InputError::range(
                    format!("{prefix}pressure_angle_deg"),
                    a,
                    "[-90, 90]",
                ));
            }
        }
        let e = self.eccentricity_limit;
        if !(e.is_finite() && e > 0.0 && e < 1.0) {
            return Err(InputError::range(
                format!("{prefix}eccentricity_limit"),
                e,
                "(0, 1)",
            ));
        }
        if let Some(re) = self.turbulence.laminar_below_transition {
            require_positive(&format!("{prefix}transition_reynolds"), re)?;
        }
        Ok(())
    }
}

/// Roughness and asperity contact of a Level-1 film (spec §5.5; defaults spec §11: σ = 2 µm
/// on the bush, γ = 1, journal smooth; Greenwood–Tripp ηβσ = 0.05, σ/β = 0.001,
/// E′ = 20 MPa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoughFilmSettings {
    /// rms roughness of the journal σ₁ \[m\] (≥ 0).
    pub journal_rms_m: f64,
    /// rms roughness of the bush σ₂ \[m\] (≥ 0).
    pub bush_rms_m: f64,
    /// Peklenik number of the journal γ₁, in [1/9, 9].
    pub journal_peklenik: f64,
    /// Peklenik number of the bush γ₂, in [1/9, 9].
    pub bush_peklenik: f64,
    /// Contact factor model.
    pub contact_factor: ContactFactor,
    /// Greenwood–Tripp asperity contact (`None`: off).
    pub asperity: Option<AsperitySettings>,
}

/// Greenwood–Tripp parameters (spec §5.5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AsperitySettings {
    /// ηβσ (asperity density × summit radius × σ), typically 0.03–0.06.
    pub eta_beta_sigma: f64,
    /// σ/β, typically 10⁻⁴–10⁻².
    pub sigma_over_beta: f64,
    /// Composite modulus E′ \[Pa\], 1/E′ = (1−ν₁²)/E₁ + (1−ν₂²)/E₂ (Greenwood–Tripp's own
    /// convention, [`super::bearing::mixed::ModulusConvention::Reduced`]).
    pub composite_modulus_pa: f64,
}

impl Default for RoughFilmSettings {
    fn default() -> Self {
        RoughFilmSettings {
            journal_rms_m: 0.0,
            bush_rms_m: 2e-6,
            journal_peklenik: 1.0,
            bush_peklenik: 1.0,
            contact_factor: ContactFactor::WuZheng,
            asperity: Some(AsperitySettings {
                eta_beta_sigma: 0.05,
                sigma_over_beta: 0.001,
                composite_modulus_pa: 20e6,
            }),
        }
    }
}

/// How the bush compliance of a Level-2 film is computed (spec §5.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BushModel {
    /// Winkler / constrained column δ = t(1+ν)(1−2ν)/((1−ν)E)·p (local).
    #[default]
    Winkler,
    /// Influence coefficients of a plane-strain finite-element annulus in a rigid housing
    /// ([`super::bearing::bush::CirculantCompliance::from_fe`]), applied to the z-mean pressure.
    Influence,
}

/// The elastic bush of a Level-2 film (defaults spec §11: nitrile, E = 7.8 MPa, ν = 0.47,
/// t = 10 mm; the p ↔ δ iteration of each force evaluation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BushSettings {
    /// Compliance model.
    pub model: BushModel,
    /// Young's modulus E \[Pa\].
    pub modulus_pa: f64,
    /// Poisson ratio ν, in (−1, 0.5).
    pub poisson: f64,
    /// Wall thickness t \[m\].
    pub thickness_m: f64,
    /// Relaxation of the Newton-scaled sweep, in (0, 1].
    pub relaxation: f64,
    /// Most sweeps per force evaluation.
    pub max_sweeps: usize,
    /// Relative tolerance on the deformation residual; a force evaluation that does not reach
    /// it is reported as not converged (the run stops, never integrates it).
    pub tolerance: f64,
}

impl Default for BushSettings {
    fn default() -> Self {
        BushSettings {
            model: BushModel::Winkler,
            modulus_pa: 7.8e6,
            poisson: 0.47,
            thickness_m: 0.01,
            relaxation: 0.5,
            max_sweeps: 60,
            tolerance: 1e-6,
        }
    }
}

/// Settings of the Level-1 and Level-2 film laws and of the finite film (`[film]` in a study
/// file); ignored by the Level-0 laws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilmSettings {
    /// Points of the Level-2 circumferential grid (32–256; spec §5.9: 120–180); Level 1 uses
    /// the arc-wise Gauss–Legendre rule and needs none.
    pub quadrature_points: usize,
    /// The rough film (`None`: smooth surfaces, flow factors 1, no contact).
    pub rough: Option<RoughFilmSettings>,
    /// The finite-length film table (`model.film_law = "finite"`).
    pub finite: FiniteFilmSettings,
    /// The elastic bush (`model.film_law = "level-2"`).
    pub bush: BushSettings,
}

impl Default for FilmSettings {
    fn default() -> Self {
        FilmSettings {
            quadrature_points: 144,
            rough: Some(RoughFilmSettings::default()),
            finite: FiniteFilmSettings::default(),
            bush: BushSettings::default(),
        }
    }
}

/// Builds the film law `o.film_law` of a model with parameters `p` at speed ratio `s`: the
/// Level-0 closed forms, or the Level-1 quadrature with its local turbulence at the mean
/// Reynolds number Re = ρωRC/μ and its contact scale at the spin ω = s·ω_n (both fixed for
/// the run). Validates the film settings (fields named under `film.`).
pub fn build_film(p: &Parameters, o: &Options, s: f64) -> Result<Film, InputError> {
    Ok(match o.film_law {
        FilmLaw::ShortCapone => Film::ShortCapone,
        FilmLaw::ShortPiFilm => Film::ShortPiFilm,
        FilmLaw::LongPiFilm => Film::LongPiFilm(LongPiFilm {
            long_to_short: long_to_short_units(p.bearing_radius_m / p.bearing_length_m),
        }),
        FilmLaw::Level1 | FilmLaw::Level2 => {
            let g = Groups::new(p, o, s);
            let mixed = match o.film.rough {
                None => None,
                Some(r) if r.journal_rms_m == 0.0 && r.bush_rms_m == 0.0 => None,
                Some(r) => {
                    let roughness = Roughness::new(
                        r.journal_rms_m,
                        r.bush_rms_m,
                        r.journal_peklenik,
                        r.bush_peklenik,
                    )
                    .map_err(|e| e.renamed("roughness.", "film."))?;
                    let asperity = match r.asperity {
                        None => None,
                        Some(a) => Some(
                            AsperityContact::new(
                                a.eta_beta_sigma,
                                a.sigma_over_beta,
                                a.composite_modulus_pa,
                            )
                            .map_err(|e| e.renamed("roughness.", "film."))?,
                        ),
                    };
                    Some(MixedFilm::new(
                        roughness,
                        p.radial_clearance_m,
                        p.bearing_length_m,
                        p.viscosity(),
                        g.spin_rad_s,
                        r.contact_factor,
                        asperity,
                    )?)
                }
            };
            let level1 = || {
                FastAverageShortFilm::new(o.turbulence, g.reynolds, mixed)
                    .map_err(|e| e.renamed("turbulence.", "model."))
            };
            if o.film_law == FilmLaw::Level1 {
                Film::Level1(std::sync::Arc::new(level1()?))
            } else {
                let b = &o.film.bush;
                let material = BushMaterial {
                    modulus_pa: b.modulus_pa,
                    poisson: b.poisson,
                    thickness_m: b.thickness_m,
                };
                let bush_err = |e: InputError| e.renamed("bush.", "film.bush_");
                material.validate().map_err(bush_err)?;
                let n = o.film.quadrature_points;
                let compliance = match b.model {
                    BushModel::Winkler => BushCompliance::Winkler(material.winkler_compliance()),
                    BushModel::Influence => {
                        let fe = CirculantCompliance::from_fe(
                            &material,
                            p.bearing_radius_m,
                            n,
                            AnnulusMesh::default(),
                        )
                        .map_err(|e| match e {
                            BushError::Input(i) => bush_err(i),
                            other => InputError::invalid("film.bush_model", other.to_string()),
                        })?;
                        BushCompliance::Circulant(fe.column().to_vec())
                    }
                };
                let law = DeformableShortFilm::new(
                    n,
                    o.turbulence,
                    g.reynolds,
                    mixed,
                    compliance,
                    p.radial_clearance_m,
                    p.bearing_length_m,
                    p.viscosity(),
                    g.spin_rad_s,
                    CouplingSettings {
                        relaxation: b.relaxation,
                        max_sweeps: b.max_sweeps,
                        tolerance: b.tolerance,
                    },
                )
                .map_err(|e| {
                    e.renamed("model.bush_grid_points", "film.quadrature_points")
                        .renamed("bush.", "film.bush_")
                })?;
                Film::Level2(std::sync::Arc::new(law))
            }
        }
        FilmLaw::Finite => {
            let ld = p.bearing_length_m / (2.0 * p.bearing_radius_m);
            let table = FiniteFilmTable::shared(ld, o.film.finite).map_err(|e| match e {
                super::bearing::finite::ReynoldsError::Input(i) => i,
                other => InputError::invalid("film", format!("finite film table: {other}")),
            })?;
            Film::Finite(table)
        }
    })
}

/// The dimensionless groups of spec §4 at one speed ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Groups {
    /// Speed ratio s = ω/ω_n.
    pub speed_ratio: f64,
    /// ω_n [rad/s].
    pub natural_frequency_rad_s: f64,
    /// Spin speed ω = s ω_n [rad/s].
    pub spin_rad_s: f64,
    /// Mass ratios α_b, α_j, α_g, α_e.
    pub alpha_b: f64,
    /// α_j = m_j/m_r.
    pub alpha_j: f64,
    /// α_g = m_g/m_r.
    pub alpha_g: f64,
    /// α_e = m_e/m_r.
    pub alpha_e: f64,
    /// Damping ratios ξ_i = c_i/(2 m_r ω_n).
    pub xi_b: f64,
    /// ξ_j.
    pub xi_j: f64,
    /// ξ_r (the default swept damping ratio).
    pub xi_r: f64,
    /// ξ_g.
    pub xi_g: f64,
    /// ξ_m (mesh).
    pub xi_m: f64,
    /// κ_1 = k_s1/k.
    pub kappa_1: f64,
    /// κ_3 = k_s2 C²/k.
    pub kappa_3: f64,
    /// κ_g = k_g/k.
    pub kappa_g: f64,
    /// κ_m = k_m0/k.
    pub kappa_m: f64,
    /// Speed-independent bearing number σ = μRL³/(4 m_r C³ ω_n).
    pub sigma: f64,
    /// Gravity group G = g/(C ω_n²).
    pub gravity: f64,
    /// ρ̂ = ρ_u/C.
    pub unbalance: f64,
    /// β = b/C.
    pub backlash: f64,
    /// ê_a = e_a/C.
    pub transmission_error: f64,
    /// f̂_0 = F_0/(kC).
    pub preload: f64,
    /// Quadratic housing damping group c_q C/m_b (V4).
    pub quadratic_damping: f64,
    /// k/(m_r ω_n²): 1 for ω_n = √(k/m_r); otherwise the factor that turns 1/s² into
    /// k/(m_r ω²) in every stiffness term.
    pub stiffness_scale: f64,
    /// Mean Reynolds number Re = ρ_w ω R C/μ.
    pub reynolds: f64,
    /// Global turbulence multiplier T(Re) applied to the film force (1 for a law that applies
    /// turbulence locally, [`FilmForceLaw::includes_turbulence`]).
    pub turbulence_factor: f64,
    /// Conversion of the long-bearing force unit to F_B: 24 R²/L².
    pub long_to_short: f64,
    /// Pinion teeth z_p.
    pub teeth: f64,
    /// ε_m.
    pub mesh_variation: f64,
}

impl Groups {
    /// Computes every group from dimensional parameters at speed ratio `s` (spec §4, \[REC\]:
    /// recomputed at each s).
    pub fn new(p: &Parameters, o: &Options, s: f64) -> Groups {
        let k = p.shaft_stiffness_n_per_m;
        let m_r = p.rotor_mass_kg;
        let c = p.radial_clearance_m;
        let wn = p.reference_natural_frequency(o.natural_frequency);
        let w = s * wn;
        let two = 2.0 * m_r * wn;
        let m_e = p.equivalent_mesh_mass_kg();
        let re = p.density_kg_per_m3 * w * p.bearing_radius_m * c / p.viscosity();
        // Short bearings scale with k_z/12, long ones with k_x/12 (spec §5.4); a law with
        // local turbulence (Level 1) applies it itself.
        let tf = if o.film_law.local_turbulence() {
            1.0
        } else if o.film_law.is_long() {
            o.turbulence.long_factor(re)
        } else {
            o.turbulence.short_factor(re)
        };
        Groups {
            speed_ratio: s,
            natural_frequency_rad_s: wn,
            spin_rad_s: w,
            alpha_b: p.housing_mass_kg / m_r,
            alpha_j: p.journal_mass_kg / m_r,
            alpha_g: p.gear_mass_kg / m_r,
            alpha_e: m_e / m_r,
            xi_b: p.housing_damping_ns_per_m / two,
            xi_j: p.journal_damping_ns_per_m / two,
            xi_r: p.rotor_damping_ns_per_m / two,
            xi_g: p.gear_support_damping_ns_per_m / two,
            xi_m: p.mesh_damping_ns_per_m() / two,
            kappa_1: p.suspension_stiffness_n_per_m / k,
            kappa_3: p.suspension_cubic_stiffness_n_per_m3 * c * c / k,
            kappa_g: p.gear_support_stiffness_n_per_m / k,
            kappa_m: p.mesh_stiffness_n_per_m / k,
            sigma: p.viscosity() * p.bearing_radius_m * p.bearing_length_m.powi(3)
                / (4.0 * m_r * c.powi(3) * wn),
            gravity: p.gravity_m_per_s2 / (c * wn * wn),
            unbalance: p.unbalance_m / c,
            backlash: p.half_backlash_m / c,
            transmission_error: p.transmission_error_m / c,
            preload: p.preload_n / (k * c),
            quadratic_damping: p.housing_quadratic_damping_ns2_per_m2 * c / p.housing_mass_kg,
            stiffness_scale: match o.natural_frequency {
                NaturalFrequency::Shaft => 1.0,
                NaturalFrequency::Suspension => k / (m_r * wn * wn),
            },
            reynolds: re,
            turbulence_factor: tf,
            long_to_short: long_to_short_units(p.bearing_radius_m / p.bearing_length_m),
            teeth: p.pinion_teeth,
            mesh_variation: p.mesh_stiffness_variation,
        }
    }
}

/// Explicit-time inputs at one τ: the forcing phases and the mesh-stiffness factor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forcing {
    /// cos τ (unbalance).
    pub cos_spin: f64,
    /// sin τ.
    pub sin_spin: f64,
    /// Mesh-stiffness factor k_m(τ)/k_m0.
    pub mesh_factor: f64,
    /// ê(τ) = ê_a sin z_p τ.
    pub error: f64,
    /// ê′(τ) = ê_a z_p cos z_p τ.
    pub error_rate: f64,
}

/// Radial squeeze-film damping coefficient of a Level-0 film law at ε², in units of F_B per
/// unit ε′: short bearing (π-film or Capone) `2π(1+2ε²)/(1−ε²)^{5/2}` (spec §7.2), long
/// π-film `(24R²/L²)·(π − 16/(π(2+ε²)))/(1−ε²)^{3/2}` (spec §5.3 converted to F_B); the
/// Level-1 law's own estimate is [`FilmForceLaw::squeeze_coefficient`].
#[inline]
pub fn squeeze_coefficient(law: FilmLaw, long_to_short: f64, e2: f64) -> f64 {
    match law {
        FilmLaw::LongPiFilm => LongPiFilm { long_to_short }.squeeze_coefficient(e2),
        _ => film::CaponeShort.squeeze_coefficient(e2),
    }
}

/// The seed-000 model at one speed ratio, ready to integrate: a composition of the
/// [`super::rotor_components`] (one station standing for both symmetric ones, the disc
/// carrying the pinion, the gear body, the mesh along its line of action).
///
/// Generic over the film law `F` ([`FilmForceLaw`]); [`WaterGearRotor::new`] builds the
/// run-time [`Film`] the options select, [`WaterGearRotor::with_film`] takes any law.
#[derive(Debug, Clone, PartialEq)]
pub struct WaterGearRotor<F = Film> {
    groups: Groups,
    options: Options,
    station: Station<F>,
    disc: Disc,
    gear: GearBody,
    mesh: GearMesh,
    line: MeshLine,
}

impl WaterGearRotor {
    /// Builds the model at speed ratio `s` from validated parameters and options, with the
    /// film law the options select ([`build_film`]).
    pub fn new(p: &Parameters, o: &Options, s: f64) -> Result<Self, InputError> {
        p.validate("parameters.")?;
        o.validate("model.")?;
        require_positive("speed_ratio", s)?;
        let film = build_film(p, o, s)?;
        Self::with_film(p, o, s, film)
    }
}

impl<F: FilmForceLaw + Clone> WaterGearRotor<F> {
    /// Builds the model at speed ratio `s` with the film law `film` (evaluated at unit positive
    /// spin, in units of F_B, time τ = ωt). When the law applies turbulence itself
    /// ([`FilmForceLaw::includes_turbulence`]) the global factor T(Re) is 1.
    pub fn with_film(p: &Parameters, o: &Options, s: f64, film: F) -> Result<Self, InputError> {
        p.validate("parameters.")?;
        o.validate("model.")?;
        require_positive("speed_ratio", s)?;
        check_mesh_levels(p, o)?;
        let mut g = Groups::new(p, o, s);
        if film.includes_turbulence() {
            g.turbulence_factor = 1.0;
        }
        // Stiffness terms scale with k/(m_r ω²) = stiffness_scale/s²; gravity with G/s².
        let s2 = s * s / g.stiffness_scale;
        Ok(WaterGearRotor {
            station: Station::new(&g, &HousingGroups::of(&g), o, s, s2, film),
            disc: Disc::new(&g, s, s2),
            gear: GearBody::new(&g, s, s2),
            mesh: GearMesh::new(&g, o, s, s2),
            line: MeshLine::new(o.line_of_action),
            groups: g,
            options: *o,
        })
    }

    /// The dimensionless groups in use.
    pub fn groups(&self) -> &Groups {
        &self.groups
    }

    /// The modelling options in use.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// The bearing station (station 1 of the extended layouts).
    pub fn station(&self) -> &Station<F> {
        &self.station
    }

    /// The rotor disc.
    pub fn disc(&self) -> &Disc {
        &self.disc
    }

    /// The large-gear body.
    pub fn gear(&self) -> &GearBody {
        &self.gear
    }

    /// The gear mesh (stiffness waveform, dead zone, damping, torsion).
    pub fn mesh(&self) -> &GearMesh {
        &self.mesh
    }

    /// The mesh line of action.
    pub fn line_of_action(&self) -> &MeshLine {
        &self.line
    }

    /// The spec §11 initial state (y_b = −0.1, y_j = −0.4, y_r = −0.45, all else 0); with
    /// frozen torsion, q starts at its static wind-up.
    pub fn default_initial_state(&self) -> [f64; STATES] {
        let mut x = [0.0; STATES];
        x[index::Y_B] = -0.1;
        x[index::Y_J] = -0.4;
        x[index::Y_R] = -0.45;
        if self.options.torsion == Torsion::Frozen {
            x[index::Q] = self.frozen_wind_up();
        }
        x
    }

    /// Static wind-up q₀ = β + f̂₀/κ_m of variant V1.
    pub fn frozen_wind_up(&self) -> f64 {
        self.mesh.static_wind_up()
    }

    /// Film eccentricity ratio |(x_j − x_b, y_j − y_b)| of a state.
    pub fn eccentricity_ratio(x: &[f64; STATES]) -> f64 {
        (x[index::X_J] - x[index::X_B]).hypot(x[index::Y_J] - x[index::Y_B])
    }

    /// `true` when the forcing is 2π-periodic in τ (integer tooth number), so that a
    /// once-per-revolution sample is an exact stroboscopic Poincaré section.
    pub fn is_stroboscopic(&self) -> bool {
        let z = self.groups.teeth;
        (z - z.round()).abs() < 1e-12
    }

    /// The dimensionless film force (f_x, f_y) on the journal, in units of F_B, for a state.
    #[inline(always)]
    pub fn film_force(&self, z: &[f64; STATES]) -> [f64; 2] {
        let housing = Planar::at(z, index::X_B, VELOCITY_OFFSET);
        let journal = Planar::at(z, index::X_J, VELOCITY_OFFSET);
        self.station.film_force(&housing, &journal)
    }

    /// The explicit-time inputs at τ = `t`: unbalance phases (reduced to [0, 2π) before the
    /// trigonometric calls so that long runs keep full accuracy) and the mesh waveform. The
    /// extended layouts use the same inputs.
    #[inline]
    pub fn forcing(&self, t: f64) -> Forcing {
        let ts = t.rem_euclid(TAU);
        let (sin_spin, cos_spin) = ts.sin_cos();
        let w = self.mesh.waveform(t);
        Forcing {
            cos_spin,
            sin_spin,
            mesh_factor: w.mesh_factor,
            error: w.error,
            error_rate: w.error_rate,
        }
    }
}

impl<F: FilmForceLaw + Clone> DynamicalSystem<STATES> for WaterGearRotor<F> {
    type Inputs = Forcing;

    #[inline]
    fn inputs(&self, t: f64) -> Forcing {
        self.forcing(t)
    }

    /// The composition of the components: film force of the station, mesh deflection along n
    /// (disc against gear, with q), mesh force Φ, then station, disc (shaft k to the one
    /// journal, load Φ n), gear body and torsion.
    #[inline(always)]
    fn rhs_with(&self, _t: f64, u: &Forcing, z: &[f64; STATES], o: &mut [f64; STATES]) {
        use index::*;
        const V: usize = VELOCITY_OFFSET;
        let housing = Planar::at(z, X_B, V);
        let journal = Planar::at(z, X_J, V);
        let disc = Planar::at(z, X_R, V);
        let gear = Planar::at(z, X_G, V);
        let f = self.station.film_force(&housing, &journal);
        let (q, vq) = self.mesh.torsion(z[Q], z[Q + V]);
        let dl = self
            .line
            .deflection(disc.position, gear.position, q, u.error);
        let dld = self
            .line
            .deflection(disc.velocity, gear.velocity, vq, u.error_rate);
        let phi = self.mesh.force(u.mesh_factor, dl, dld);
        let phi_n = self.line.components(phi);
        o[..V].copy_from_slice(&z[V..2 * V]);
        let st = self
            .station
            .accelerations(&housing, &journal, f, disc.position);
        o[X_B + V..X_B + V + 4].copy_from_slice(&st);
        let shaft = Disc::shaft_one_station(disc.position, journal.position);
        let [ax, ay] = self
            .disc
            .accelerations(disc.velocity, shaft, u.cos_spin, u.sin_spin, phi_n);
        o[X_R + V] = ax;
        o[Y_R + V] = ay;
        let [gx, gy] = self.gear.accelerations(&gear, phi_n);
        o[X_G + V] = gx;
        o[Y_G + V] = gy;
        if self.mesh.is_frozen() {
            o[Q] = 0.0;
            o[Q + V] = 0.0;
        } else {
            o[Q + V] = self.mesh.torsional_acceleration(phi);
        }
    }

    fn input_period(&self) -> Option<f64> {
        self.is_stroboscopic().then_some(TAU)
    }

    /// Squeeze-film damping rate per unit τ (spec §7.2):
    /// `(σT/s)(1/α_j + 1/α_b)·2π(1+2ε²)/(1−ε²)^{5/2}`.
    fn stiffness_rate(&self, z: &[f64; STATES]) -> Option<f64> {
        use index::*;
        Some(self.station.film_rate([z[X_B], z[Y_B]], [z[X_J], z[Y_J]]))
    }

    /// With frozen torsion (V1), q and q′ are held (q ≡ q₀ is a constant of the model, not
    /// read from the state).
    fn evolving_states(&self) -> [bool; STATES] {
        let mut m = [true; STATES];
        if self.options.torsion == Torsion::Frozen {
            m[index::Q] = false;
            m[index::Q + VELOCITY_OFFSET] = false;
        }
        m
    }

    /// The film-rupture test alone: ε² ≥ limit², or a non-finite film coordinate (then
    /// reported as non-finite with its index).
    #[inline]
    fn check_step(&self, z: &[f64; STATES]) -> Result<(), StateFault> {
        use index::*;
        let e2 = film_eccentricity_squared([z[X_B], z[Y_B]], [z[X_J], z[Y_J]]);
        if e2 < self.station.eccentricity_limit_squared() {
            return Ok(());
        }
        if e2.is_nan() {
            self.check_state(z)
        } else {
            Err(StateFault::FilmRupture {
                eccentricity_ratio: e2.sqrt(),
            })
        }
    }

    /// Films that may close inside the eccentricity limit (Level 2: the limit is the bush's,
    /// beyond ε = 1) are explained.
    fn explains_faults(&self) -> bool {
        self.station.eccentricity_limit_squared() > 1.0
    }

    /// A non-finite state after an output step from the admissible state `last` is reported
    /// as [`StateFault::FilmClosed`] when the film law reports the film closed at one of the
    /// stage states of classical RK4 over the step, taken in 1, 2, 4, …, 64 sub-steps (the
    /// integrator's own stages for every sub-step count it may have used): the NaN force of a
    /// closed film is what made the state non-finite.
    fn explain_fault(
        &self,
        t: f64,
        last: &[f64; STATES],
        dt: f64,
        fault: StateFault,
    ) -> StateFault {
        use index::*;
        if !matches!(fault, StateFault::NonFinite { .. }) {
            return fault;
        }
        crate::integrate::rk4::find_at_stage_states(self, t, last, dt, |z| {
            self.station
                .closed_film_eccentricity(z, X_B, VELOCITY_OFFSET)
        })
        .map_or(fault, |eccentricity_ratio| StateFault::FilmClosed {
            eccentricity_ratio,
        })
    }

    #[inline]
    fn check_state(&self, z: &[f64; STATES]) -> Result<(), StateFault> {
        use index::*;
        // Branch-free finiteness test; the scan for the index runs only when it fails.
        if !crate::system::finite_and_within(z, f64::INFINITY) {
            let index = z.iter().position(|v| !v.is_finite()).unwrap_or(0);
            return Err(StateFault::NonFinite { index });
        }
        let e2 = film_eccentricity_squared([z[X_B], z[Y_B]], [z[X_J], z[Y_J]]);
        if e2 >= self.station.eccentricity_limit_squared() {
            return Err(StateFault::FilmRupture {
                eccentricity_ratio: e2.sqrt(),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Oracle: the Vogel law (pinned against IAPWS in `bearing::lubricant`). A study giving
    /// `water_temperature_c = 40` builds exactly (bit for bit) the groups of one giving
    /// `viscosity_pa_s = μ_Vogel(40 °C)`; warmer water is thinner, so the mean Reynolds number
    /// rises and the film-force scale σ falls, both by μ(20 °C)/μ(40 °C); a temperature outside
    /// 0–100 °C names its field.
    #[test]
    fn water_temperature_sets_the_viscosity() {
        let o = Options::default();
        let warm = Parameters {
            water_temperature_c: Some(40.0),
            ..Parameters::default()
        };
        let same = Parameters {
            viscosity_pa_s: crate::model::bearing::lubricant::vogel_water_viscosity_pa_s(40.0),
            ..Parameters::default()
        };
        let cold = Parameters {
            water_temperature_c: Some(20.0),
            ..Parameters::default()
        };
        warm.validate("parameters.").unwrap();
        let (gw, gs, gc) = (
            Groups::new(&warm, &o, 0.5),
            Groups::new(&same, &o, 0.5),
            Groups::new(&cold, &o, 0.5),
        );
        assert_eq!(gw, gs);
        let ratio = cold.viscosity() / warm.viscosity();
        assert!((ratio - 1.0 / 0.65).abs() < 0.02, "{ratio}");
        assert!((gw.reynolds / gc.reynolds - ratio).abs() < 1e-12);
        assert!((gc.sigma / gw.sigma - ratio).abs() < 1e-12);
        let bad = Parameters {
            water_temperature_c: Some(150.0),
            ..Parameters::default()
        };
        let e = bad.validate("parameters.").unwrap_err().to_string();
        assert!(e.contains("parameters.water_temperature_c"), "{e}");
    }
    use crate::analysis::response::{run_response, ResponseSettings};
    use crate::model::bearing::short::capone_force;

    /// SplitMix64: a deterministic generator for random test states.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, a: f64, b: f64) -> f64 {
            a + (b - a) * self.next()
        }
    }

    /// The dimensional equations of spec §3 in SI units, written independently of the model
    /// (film force F = F_B·T·f with F_B = μωRL³/(4C²)). Returns the accelerations [m/s²] and
    /// q̈ for positions `xs` [m] and velocities `vs` [m/s] at time `t` [s].
    fn dimensional_accelerations(
        p: &Parameters,
        w: f64,
        t: f64,
        xs: &[f64; 9],
        vs: &[f64; 9],
    ) -> [f64; 9] {
        let k = p.shaft_stiffness_n_per_m;
        let c = p.radial_clearance_m;
        let m_e = p.equivalent_mesh_mass_kg();
        let c_m = 2.0 * p.mesh_damping_ratio * (p.mesh_stiffness_n_per_m * m_e).sqrt();
        let [xb, yb, xj, yj, xr, yr, xg, yg, q] = *xs;
        let [vxb, vyb, vxj, vyj, vxr, vyr, vxg, vyg, vq] = *vs;
        let re = p.density_kg_per_m3 * w * p.bearing_radius_m * c / p.viscosity();
        let t_factor = (12.0 + 0.0043 * re.powf(0.96)) / 12.0; // Ng–Pan k_z/12
        let f_b =
            p.viscosity() * w * p.bearing_radius_m * p.bearing_length_m.powi(3) / (4.0 * c * c);
        let f = capone_force(
            (xj - xb) / c,
            (yj - yb) / c,
            (vxj - vxb) / (c * w),
            (vyj - vyb) / (c * w),
        );
        let (fx, fy) = (f_b * t_factor * f[0], f_b * t_factor * f[1]);
        let z = p.pinion_teeth;
        let km = p.mesh_stiffness_n_per_m * (1.0 + p.mesh_stiffness_variation * (z * w * t).cos());
        let e = p.transmission_error_m * (z * w * t).sin();
        let ed = p.transmission_error_m * z * w * (z * w * t).cos();
        let delta = xr - xg + q - e; // n = (1, 0)
        let delta_d = vxr - vxg + vq - ed;
        let b = p.half_backlash_m;
        let fb = if delta > b {
            delta - b
        } else if delta < -b {
            delta + b
        } else {
            0.0
        };
        let fm = km * fb + c_m * delta_d;
        let g = p.gravity_m_per_s2;
        let (mb, mj, mr, mg) = (
            p.housing_mass_kg,
            p.journal_mass_kg,
            p.rotor_mass_kg,
            p.gear_mass_kg,
        );
        let (ks1, ks2) = (
            p.suspension_stiffness_n_per_m,
            p.suspension_cubic_stiffness_n_per_m3,
        );
        let rho = p.unbalance_m;
        [
            (-p.housing_damping_ns_per_m * vxb - ks1 * xb - ks2 * xb.powi(3) - fx) / mb,
            (-p.housing_damping_ns_per_m * vyb - ks1 * yb - ks2 * yb.powi(3) - fy) / mb - g,
            (-p.journal_damping_ns_per_m * vxj - k / 2.0 * (xj - xr) + fx) / mj,
            (-p.journal_damping_ns_per_m * vyj - k / 2.0 * (yj - yr) + fy) / mj - g,
            (-p.rotor_damping_ns_per_m * vxr - k * (xr - xj) + mr * rho * w * w * (w * t).cos()
                - fm)
                / mr,
            (-p.rotor_damping_ns_per_m * vyr - k * (yr - yj) + mr * rho * w * w * (w * t).sin())
                / mr
                - g,
            (-p.gear_support_damping_ns_per_m * vxg - p.gear_support_stiffness_n_per_m * xg + fm)
                / mg,
            (-p.gear_support_damping_ns_per_m * vyg - p.gear_support_stiffness_n_per_m * yg) / mg
                - g,
            (p.preload_n - fm) / m_e,
        ]
    }

    /// Oracle: spec §4 [DER] — the dimensionless right-hand side must reproduce the
    /// dimensional one of §3, x″ = Ẍ/(Cω²), at random states, times and speed ratios, for
    /// both definitions of ω_n (`natural_frequency = shaft | suspension`).
    /// Tolerance 1e-10 relative to the largest acceleration term: the two forms differ only
    /// by the order of floating-point operations (and the phase reduction mod 2π).
    #[test]
    fn dimensionless_rhs_reproduces_dimensional_equations() {
        const REL_TOL: f64 = 1e-10;
        let p = Parameters::default();
        let mut rng = Rng(7);
        for k in 0..400 {
            let s = rng.range(0.1, 6.1);
            // Both definitions of ω_n (the scaling must not change the physics).
            let o = Options {
                natural_frequency: if k % 2 == 0 {
                    NaturalFrequency::Shaft
                } else {
                    NaturalFrequency::Suspension
                },
                ..Options::default()
            };
            let m = WaterGearRotor::new(&p, &o, s).unwrap();
            let w = m.groups().spin_rad_s;
            let c = p.radial_clearance_m;
            let tau = rng.range(0.0, 50.0);
            let mut z = [0.0; STATES];
            for v in z.iter_mut() {
                *v = rng.range(-0.6, 0.6);
            }
            // Keep the journal inside the clearance.
            z[index::X_J] = z[index::X_B] + rng.range(-0.6, 0.6);
            z[index::Y_J] = z[index::Y_B] + rng.range(-0.6, 0.6);
            let mut dz = [0.0; STATES];
            m.rhs(tau, &z, &mut dz);
            let xs: [f64; 9] = std::array::from_fn(|i| z[i] * c);
            let vs: [f64; 9] = std::array::from_fn(|i| z[i + VELOCITY_OFFSET] * c * w);
            let acc = dimensional_accelerations(&p, w, tau / w, &xs, &vs);
            let scale = acc.iter().fold(0.0f64, |a, v| a.max(v.abs())) / (c * w * w);
            for i in 0..9 {
                let expected = acc[i] / (c * w * w);
                let got = dz[i + VELOCITY_OFFSET];
                assert!(
                    (got - expected).abs() <= REL_TOL * scale.max(1.0),
                    "s={s} i={i}: {got} vs {expected}"
                );
                assert_eq!(dz[i], z[i + VELOCITY_OFFSET]);
            }
        }
    }

    /// Oracle: the plain C yardstick `shared/bench/seed000_c/seed000.c` (tuned mode, the same
    /// equations, RK4 at Δτ = π/300 without sub-steps, 900 revolutions). At s = 0.5 and 1.0
    /// the response is period-1; its printed x_b at revolutions 801 and 900, and x_g, x_r,
    /// y_b at 900 for s = 0.5. Tolerance 1e-12: the implementations differ in floating-point
    /// grouping only; they agreed to 2.2e-14 when this test was written.
    #[test]
    fn matches_the_c_yardstick_at_period_one_points() {
        const C_AGREEMENT: f64 = 1e-12;
        let cases: [(f64, [f64; 2]); 2] = [
            (0.5, [-1.05022507996097497e-01, -1.05022507996097483e-01]),
            (1.0, [-1.02024452283192096e-01, -1.02024452283192207e-01]),
        ];
        for (s, [xb801, xb900]) in cases {
            let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), s).unwrap();
            let st = ResponseSettings {
                mode: crate::integrate::rk4::Rk4Mode::Plain { probe_interval: 0 },
                transient_revolutions: 800,
                recorded_revolutions: 100,
                ..Default::default()
            };
            let r = run_response(&m, m.default_initial_state(), &st);
            assert!(r.report.status.is_ok());
            let first = r.section.points.first().unwrap();
            let last = r.section.points.last().unwrap();
            assert!(
                (first[index::X_B] - xb801).abs() < C_AGREEMENT,
                "s={s}: {}",
                first[0]
            );
            assert!(
                (last[index::X_B] - xb900).abs() < C_AGREEMENT,
                "s={s}: {}",
                last[0]
            );
            if s == 0.5 {
                assert!((last[index::X_G] - 1.07112905997139657e-01).abs() < C_AGREEMENT);
                assert!((last[index::X_R] - -4.29752294022371140e-01).abs() < C_AGREEMENT);
                assert!((last[index::Y_B] - -1.05480287274285822e-01).abs() < C_AGREEMENT);
            }
        }
    }

    /// Oracle: spec §7.2 — at low s the squeeze-film rate exceeds RK4's stability limit at
    /// Δτ = π/300. (a) Plain RK4 must report that (stability ratio > 1, so `unreliable`).
    /// (b) The sub-stepped result must not change when the sub-step count is doubled:
    /// tightening the tolerance 16-fold (which doubles the sub-steps, since the error falls
    /// ~16× per halving) moves the section point by less than 1e-4 C. (c) The plain result
    /// is a different orbit (it differs from the converged one by more than 0.05 C).
    #[test]
    fn low_speed_needs_substeps_and_plain_rk4_is_flagged() {
        const CONVERGED: f64 = 1e-4;
        const WRONG_ORBIT: f64 = 0.05;
        let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), 0.1).unwrap();
        let base = ResponseSettings {
            transient_revolutions: 300,
            recorded_revolutions: 2,
            ..Default::default()
        };
        let plain = run_response(
            &m,
            m.default_initial_state(),
            &ResponseSettings {
                mode: crate::integrate::rk4::Rk4Mode::Plain { probe_interval: 8 },
                ..base
            },
        );
        assert!(
            plain.report.max_stability_ratio > 1.0,
            "{}",
            plain.report.max_stability_ratio
        );
        assert!(plain.report.unreliable(1e-6));
        let run = |tol: f64| {
            run_response(
                &m,
                m.default_initial_state(),
                &ResponseSettings {
                    mode: crate::integrate::rk4::Rk4Mode::SubStepped {
                        tolerance: tol,
                        max_substeps: 1 << 12,
                    },
                    ..base
                },
            )
        };
        let a = run(1.6e-5);
        let b = run(1e-6);
        assert!(
            b.report.max_substeps > a.report.max_substeps,
            "tightening the tolerance must raise the sub-step count: {} vs {}",
            a.report.max_substeps,
            b.report.max_substeps
        );
        let pa = a.section.points.last().unwrap();
        let pb = b.section.points.last().unwrap();
        let pp = plain.section.points.last().unwrap();
        for i in 0..9 {
            assert!(
                (pa[i] - pb[i]).abs() < CONVERGED,
                "state {i}: {} vs {}",
                pa[i],
                pb[i]
            );
        }
        let d = (0..9).map(|i| (pp[i] - pb[i]).abs()).fold(0.0, f64::max);
        assert!(
            d > WRONG_ORBIT,
            "plain RK4 at s = 0.1 unexpectedly close: {d}"
        );
    }

    /// Variant V1 is the dynamic model constrained to q ≡ q₀, q′ ≡ 0. Oracles: (1) at 200
    /// random states (with arbitrary q, q′ in the state vector), every lateral derivative of
    /// the frozen model equals the dynamic model's evaluated at the same state with q = q₀,
    /// q′ = 0 (an independent evaluation: the dynamic code path), and q′, q″ are 0 — equality
    /// of the same arithmetic, so bit for bit; (2) q₀ is the static wind-up: with the lateral
    /// coordinates and all velocities at zero and the time-averaged mesh (k_m = k_m0, no
    /// transmission error), the dynamic model's torsional acceleration vanishes at q = q₀
    /// (q₀ = β + f̂₀/κ_m: the dead-zone spring carries the preload). Tolerance 1e-12 of
    /// f̂₀/(α_e s²) (rounding of q₀ − β).
    #[test]
    fn frozen_torsion_is_the_dynamic_model_held_at_the_static_wind_up() {
        let frozen = Options {
            torsion: Torsion::Frozen,
            ..Options::default()
        };
        let s = 1.0;
        let mf = WaterGearRotor::new(&Parameters::default(), &frozen, s).unwrap();
        let md = WaterGearRotor::new(&Parameters::default(), &Options::default(), s).unwrap();
        let q0 = mf.frozen_wind_up();
        let mut rng = 0x5EED_0001u64;
        let mut uniform = |lo: f64, hi: f64| {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            lo + (hi - lo) * ((rng >> 11) as f64 / (1u64 << 53) as f64)
        };
        for _ in 0..200 {
            let mut z = [0.0; STATES];
            for v in z.iter_mut() {
                *v = uniform(-0.3, 0.3);
            }
            let t = uniform(0.0, TAU);
            let mut held = z;
            held[index::Q] = q0;
            held[index::Q + VELOCITY_OFFSET] = 0.0;
            let (mut of, mut od) = ([0.0; STATES], [0.0; STATES]);
            mf.rhs(t, &z, &mut of);
            md.rhs(t, &held, &mut od);
            for i in 0..STATES {
                if i == index::Q || i == index::Q + VELOCITY_OFFSET {
                    assert_eq!(of[i], 0.0, "held derivative {i}");
                } else {
                    assert_eq!(of[i].to_bits(), od[i].to_bits(), "derivative {i}");
                }
            }
        }
        let mut rest = [0.0; STATES];
        rest[index::Q] = q0;
        let static_mesh = Forcing {
            cos_spin: 0.0,
            sin_spin: 0.0,
            mesh_factor: 1.0,
            error: 0.0,
            error_rate: 0.0,
        };
        let mut o = [0.0; STATES];
        md.rhs_with(0.0, &static_mesh, &rest, &mut o);
        let g = md.groups();
        let scale = g.preload / (g.alpha_e * s * s);
        assert!(
            o[index::Q + VELOCITY_OFFSET].abs() < 1e-12 * scale,
            "q'' = {} at q0 = {q0}",
            o[index::Q + VELOCITY_OFFSET]
        );
    }

    /// The divergence guard stops a run whose film closes, with the eccentricity reported.
    #[test]
    fn film_rupture_is_reported() {
        let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), 1.0).unwrap();
        let mut z = m.default_initial_state();
        z[index::X_J] = 0.99995;
        z[index::Y_J] = 0.0;
        z[index::Y_B] = 0.0;
        assert!(matches!(
            m.check_state(&z),
            Err(StateFault::FilmRupture { .. })
        ));
    }

    /// With integer z_p the forcing is 2π-periodic (stroboscopic section valid); otherwise not.
    #[test]
    fn stroboscopic_only_for_integer_teeth() {
        let mut p = Parameters::default();
        assert!(WaterGearRotor::new(&p, &Options::default(), 1.0)
            .unwrap()
            .is_stroboscopic());
        p.pinion_teeth = 20.5;
        let m = WaterGearRotor::new(&p, &Options::default(), 1.0).unwrap();
        assert!(!m.is_stroboscopic());
        assert_eq!(m.input_period(), None);
    }

    /// Rectangular mesh stiffness: levels k_m0[1 + 2ε_m(1−d)] for the first d = ε_α − 1 of each
    /// mesh period and k_m0(1 − 2ε_m d) after (1.16 and 0.76 for ε_m = 0.2, ε_α = 1.6), so
    /// the mean is k_m0 (checked by midpoint averaging over a mesh period, to the sampling bound).
    #[test]
    fn rectangular_mesh_stiffness_levels() {
        let o = Options {
            mesh_stiffness: MeshStiffness::Rectangular { contact_ratio: 1.6 },
            ..Options::default()
        };
        let m = WaterGearRotor::new(&Parameters::default(), &o, 1.0).unwrap();
        let mesh_period = TAU / 20.0;
        assert!((m.inputs(0.1 * mesh_period).mesh_factor - 1.16).abs() < 1e-14);
        assert!((m.inputs(0.9 * mesh_period).mesh_factor - 0.76).abs() < 1e-14);
        let n = 100_000;
        let mean: f64 = (0..n)
            .map(|k| {
                m.inputs((k as f64 + 0.5) / n as f64 * mesh_period)
                    .mesh_factor
            })
            .sum::<f64>()
            / n as f64;
        // Midpoint sampling places the jump to within one sample: error ≤ 2ε_m/n = 4e-6.
        assert!((mean - 1.0).abs() < 4e-6, "mean {mean}");
    }

    /// The rectangular wave's low level 1 − 2ε_m(ε_α − 1) must stay positive: with ε_α = 1.9
    /// the limit is ε_m < 1/1.8 = 0.5556, so ε_m = 0.6 (low level −0.08, a negative stiffness)
    /// is rejected naming `parameters.mesh_stiffness_variation`, ε_m = 0.55 (low level 0.01)
    /// is accepted, and the sinusoid accepts ε_m = 0.6 (its low level is 1 − ε_m = 0.4).
    #[test]
    fn rectangular_mesh_stiffness_low_level_must_stay_positive() {
        let rect = Options {
            mesh_stiffness: MeshStiffness::Rectangular { contact_ratio: 1.9 },
            ..Options::default()
        };
        let with = |em: f64| Parameters {
            mesh_stiffness_variation: em,
            ..Parameters::default()
        };
        let e = WaterGearRotor::new(&with(0.6), &rect, 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("parameters.mesh_stiffness_variation"), "{e}");
        assert!(e.contains("0.555556"), "{e}");
        let m = WaterGearRotor::new(&with(0.55), &rect, 1.0).unwrap();
        let low = m.inputs(0.95 * TAU / 20.0).mesh_factor;
        assert!((low - 0.01).abs() < 1e-12, "low level {low}");
        assert!(WaterGearRotor::new(&with(0.6), &Options::default(), 1.0).is_ok());
    }

    /// The per-step check is the film test: a non-finite journal coordinate is reported as
    /// non-finite at its index, ε ≥ the limit as rupture; a non-finite gear coordinate passes
    /// it (the film has not seen it yet) but not the full check, which a run applies every
    /// 16 steps — and a run from such a state is reported as diverged, never as ok.
    #[test]
    fn per_step_check_is_the_film_test_and_runs_still_catch_everything() {
        let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), 1.0).unwrap();
        let ok = m.default_initial_state();
        assert_eq!(m.check_step(&ok), Ok(()));
        let mut z = ok;
        z[index::X_J] = f64::NAN;
        assert_eq!(
            m.check_step(&z),
            Err(StateFault::NonFinite { index: index::X_J })
        );
        let mut z = ok;
        z[index::X_J] = 1.0;
        z[index::Y_J] = 0.0;
        z[index::X_B] = 0.0;
        z[index::Y_B] = 0.0;
        assert!(matches!(
            m.check_step(&z),
            Err(StateFault::FilmRupture { .. })
        ));
        let mut z = ok;
        z[index::X_G] = f64::INFINITY;
        assert_eq!(m.check_step(&z), Ok(()));
        assert_eq!(
            m.check_state(&z),
            Err(StateFault::NonFinite { index: index::X_G })
        );
        let r = run_response(
            &m,
            z,
            &ResponseSettings {
                transient_revolutions: 1,
                recorded_revolutions: 1,
                ..Default::default()
            },
        );
        assert!(!r.report.status.is_ok(), "{:?}", r.report.status);
    }
}
