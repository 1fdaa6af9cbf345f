//! Parameters of the seed-001 backlash gear pair (spec §9.2) and its operating point.
//!
//! Every key carries its unit in its name. In a study file the parameters form the
//! `[parameters]` table and the operating point the `[operating]` table; every key is
//! optional (the default is the §9.2 set) and an unknown key is an error. [`GearPairParameters::validate`]
//! checks everything once, at the edge, naming the field (`parameters.<key>`,
//! `operating.<key>`); the model kernels carry no validation branches.

use super::mesh::GearGeometry;
use crate::error::{
    require_at_least, require_count_at_least, require_count_in, require_finite, require_in_open,
    require_non_negative, require_positive, InputError,
};

/// Rotation sense of the pinion about +e₃ (spec §2.3). The gear turns the other way.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RotationSense {
    /// Counter-clockwise about +e₃ (s = +1, default).
    #[default]
    Ccw,
    /// Clockwise about +e₃ (s = −1).
    Cw,
}

impl RotationSense {
    /// The sign s = ±1 of spec §2.3.
    pub fn sign(self) -> f64 {
        match self {
            RotationSense::Ccw => 1.0,
            RotationSense::Cw => -1.0,
        }
    }
}

/// Film force law of the gear pair's journal bearings (issue 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BearingFilmLaw {
    /// The Capone short-bearing closed form (spec §4.2, default).
    #[default]
    ShortCapone,
    /// Level 1: the short-bearing average Reynolds quadrature (roughness
    /// `bearing_roughness_m` on the bush, Wu–Zheng contact factor, local turbulence
    /// `bearing_turbulence`, no asperity contact unless `bearing_asperity_modulus_pa` > 0).
    #[serde(rename = "level-1")]
    Level1,
    /// Level 2: Level 1 on a Winkler elastic liner (`bearing_bush_modulus_pa`,
    /// `bearing_bush_poisson`, `bearing_bush_thickness_m`), 144 grid points, the per-point
    /// bracketed Newton of `average::DeformableShortFilm`.
    #[serde(rename = "level-2")]
    Level2,
    /// The finite-length Reynolds solver, tabulated over (ε, α), cavitation
    /// `bearing_finite_cavitation`.
    Finite,
}

/// Which wheel receives the input torque (the other carries the balanced load torque).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DrivingWheel {
    /// The pinion is driven: f_torq^p = T, f_torq^g = −T r_g^b/r_p^b (default; drive flanks
    /// loaded).
    #[default]
    Pinion,
    /// The gear is driven: f_torq^g = T, f_torq^p = −T r_p^b/r_g^b (back flanks loaded, in the
    /// pinion's running sense).
    Gear,
}

/// Shape of the time-varying mesh stiffness k(t) (spec §3.5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StiffnessWaveform {
    /// Rectangular wave: k_dbl on the double-contact part [0, ε_c − 1) of each mesh period,
    /// k_sgl elsewhere, with the mean k̄ preserved (default).
    #[default]
    Rectangular,
    /// The rectangular wave's Fourier series truncated after `mesh_stiffness_harmonics` terms.
    Fourier,
}

/// How the effective backlash depends on the operating centre distance (spec §3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BacklashForm {
    /// b_eff = b′ + 2 sin α · Δ_x, i.e. the back gap follows from the projections g_b·q
    /// (default).
    #[default]
    Linear,
    /// The exact involute b(l) = b′ + 2(r_p^b + r_g^b)(inv α_w(l) − inv α) with l the actual
    /// centre distance: the back gap is δ_d + b(l) (it *replaces* the projection, it is not
    /// added to it) \[REC\].
    Involute,
}

/// One harmonic of the static transmission error, e_n sin(n ω_m t + φ_n) (spec §3.5).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteHarmonic {
    /// Amplitude e_n \[m\].
    pub amplitude_m: f64,
    /// Phase φ_n \[deg\].
    pub phase_deg: f64,
}

/// Dimensional (SI) parameters of the gear pair. Defaults: the spec §9.2 set.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GearPairParameters {
    /// Module m \[m\].
    pub module_m: f64,
    /// Pinion tooth number z_p (≥ 5).
    pub pinion_teeth: u32,
    /// Gear tooth number z_g (≥ 5).
    pub gear_teeth: u32,
    /// Pressure angle α \[deg\], in (0, 45).
    pub pressure_angle_deg: f64,
    /// Face width \[m\] (documents k̄; not used by the equations).
    pub face_width_m: f64,
    /// Rotation sense of the pinion ("ccw" = s = +1, default, or "cw").
    pub pinion_rotation: RotationSense,
    /// Pinion mass m_p (wheel and share of shaft) \[kg\].
    pub pinion_mass_kg: f64,
    /// Gear mass m_g \[kg\].
    pub gear_mass_kg: f64,
    /// Pinion polar moment of inertia J_p \[kg·m²\].
    pub pinion_inertia_kg_m2: f64,
    /// Gear polar moment of inertia J_g \[kg·m²\].
    pub gear_inertia_kg_m2: f64,
    /// Mean mesh stiffness k̄ \[N/m\].
    pub mesh_stiffness_n_per_m: f64,
    /// Ratio k_dbl/k_sgl of double- to single-contact stiffness (≥ 1) \[-\].
    pub stiffness_ratio: f64,
    /// Waveform of k(t) ("rectangular", default, or "fourier").
    pub mesh_stiffness_waveform: StiffnessWaveform,
    /// Harmonics kept by the "fourier" waveform (≥ 1).
    pub mesh_stiffness_harmonics: u32,
    /// Mesh phase φ₀ at t = 0, in mesh periods \[-\].
    pub mesh_phase: f64,
    /// Back-side phase γ_b: k_b(t) = k(t + γ_b T_m), in mesh periods \[-\].
    pub backside_phase: f64,
    /// Mesh damping ratio ζ_m, c_m = 2 ζ_m √(k̄ m_e) \[-\].
    pub mesh_damping_ratio: f64,
    /// Clip the viscous mesh force so that f_d ≥ 0 and f_b ≤ 0 (no adhesive pull, spec §3.2
    /// option; default false).
    pub clip_viscous_mesh_force: bool,
    /// Design normal backlash b′ \[m\].
    pub backlash_m: f64,
    /// Backlash form ("linear", default, or "involute").
    pub backlash_form: BacklashForm,
    /// Harmonics e_n sin(n ω_m t + φ_n) of the static transmission error (default none).
    pub ste_m: Vec<SteHarmonic>,
    /// Mean static transmission error e₀ \[m\].
    pub ste_mean_m: f64,
    /// Journal bearing radius R \[m\] (both shafts).
    pub bearing_radius_m: f64,
    /// Journal bearing length L \[m\].
    pub bearing_length_m: f64,
    /// Radial clearance C \[m\].
    pub bearing_clearance_m: f64,
    /// Oil dynamic viscosity μ \[Pa·s\].
    pub viscosity_pa_s: f64,
    /// Identical bearings per shaft n_b (≥ 1), multiplying the film force.
    pub bearings_per_shaft: u32,
    /// Film force law of the journal bearings (default `short-capone`).
    pub bearing_film_law: BearingFilmLaw,
    /// rms roughness of the bearing bush \[m\] (Level 1; 0: smooth).
    pub bearing_roughness_m: f64,
    /// Turbulence model of the film (Level 1; default laminar: `laminar`, `ng-pan`,
    /// `constantinescu`, `hirs`).
    pub bearing_turbulence: crate::config::TurbulenceName,
    /// Oil density ρ \[kg/m³\] (Level 1: film Reynolds number ρωRh/μ).
    pub oil_density_kg_m3: f64,
    /// Composite modulus E′ of the asperity contact \[Pa\] (Level 1; 0: no contact; with
    /// ηβσ = 0.05, σ/β = 0.001).
    pub bearing_asperity_modulus_pa: f64,
    /// Young's modulus of the bearing liner \[Pa\] (Level 2; default 52 GPa, a tin-based white
    /// metal \[REC\]).
    pub bearing_bush_modulus_pa: f64,
    /// Poisson ratio of the liner, in [0, 0.5) (Level 2; default 0.33).
    pub bearing_bush_poisson: f64,
    /// Thickness of the liner \[m\] on a rigid housing (Level 2; default 1 mm).
    pub bearing_bush_thickness_m: f64,
    /// Cavitation model of the finite film: `half-sommerfeld`, `swift-stieber` (default)
    /// or `raimondi-boyd`.
    pub bearing_finite_cavitation: crate::model::bearing::finite::study::CavitationName,
    /// Pinion bearing position shift s_x^p along e₁ \[m\].
    pub pinion_bearing_shift_x_m: f64,
    /// Pinion bearing position shift s_y^p along e₂ \[m\].
    pub pinion_bearing_shift_y_m: f64,
    /// Gear bearing position shift s_x^g along e₁ \[m\] (negative shortens the centre distance).
    pub gear_bearing_shift_x_m: f64,
    /// Gear bearing position shift s_y^g along e₂ \[m\].
    pub gear_bearing_shift_y_m: f64,
    /// Gravitational acceleration g \[m/s²\] (0 = none).
    pub gravity_m_s2: f64,
    /// Angle of the gravity vector from e₁ towards e₂ \[deg\] (default −90: along −e₂).
    pub gravity_direction_deg: f64,
    /// Which wheel receives the input torque ("pinion", default, or "gear").
    pub driving_wheel: DrivingWheel,
    /// Pinion mass-centre eccentricity ε_p (unbalance) \[m\].
    pub pinion_unbalance_m: f64,
    /// Gear mass-centre eccentricity ε_g \[m\].
    pub gear_unbalance_m: f64,
    /// Pinion unbalance phase ψ_p \[deg\].
    pub pinion_unbalance_phase_deg: f64,
    /// Gear unbalance phase ψ_g \[deg\].
    pub gear_unbalance_phase_deg: f64,
    /// Pinion torsional support stiffness κ_p \[N·m/rad\].
    pub pinion_torsional_stiffness_nm_per_rad: f64,
    /// Gear torsional support stiffness κ_g \[N·m/rad\].
    pub gear_torsional_stiffness_nm_per_rad: f64,
    /// Pinion torsional support damping ς_p \[N·m·s/rad\].
    pub pinion_torsional_damping_nms_per_rad: f64,
    /// Gear torsional support damping ς_g \[N·m·s/rad\].
    pub gear_torsional_damping_nms_per_rad: f64,
    /// Structural lateral damping c_l on all four translations \[N·s/m\].
    pub lateral_damping_ns_per_m: f64,
}

impl Default for GearPairParameters {
    /// The recommended default set of spec §9.2 (\[REC\]).
    fn default() -> Self {
        GearPairParameters {
            module_m: 3.0e-3,
            pinion_teeth: 25,
            gear_teeth: 39,
            pressure_angle_deg: 20.0,
            face_width_m: 25.0e-3,
            pinion_rotation: RotationSense::Ccw,
            pinion_mass_kg: 1.5,
            gear_mass_kg: 3.0,
            pinion_inertia_kg_m2: 6.1e-4,
            gear_inertia_kg_m2: 3.7e-3,
            mesh_stiffness_n_per_m: 4.0e8,
            stiffness_ratio: 1.8,
            mesh_stiffness_waveform: StiffnessWaveform::Rectangular,
            mesh_stiffness_harmonics: 5,
            mesh_phase: 0.0,
            backside_phase: 0.0,
            mesh_damping_ratio: 0.07,
            clip_viscous_mesh_force: false,
            backlash_m: 50.0e-6,
            backlash_form: BacklashForm::Linear,
            ste_m: Vec::new(),
            ste_mean_m: 0.0,
            bearing_radius_m: 25.0e-3,
            bearing_length_m: 25.0e-3,
            bearing_clearance_m: 100.0e-6,
            viscosity_pa_s: 0.03,
            bearings_per_shaft: 2,
            bearing_film_law: BearingFilmLaw::ShortCapone,
            bearing_roughness_m: 0.0,
            bearing_turbulence: crate::config::TurbulenceName::Laminar,
            oil_density_kg_m3: 870.0,
            bearing_asperity_modulus_pa: 0.0,
            bearing_bush_modulus_pa: 52.0e9,
            bearing_bush_poisson: 0.33,
            bearing_bush_thickness_m: 1.0e-3,
            bearing_finite_cavitation:
                crate::model::bearing::finite::study::CavitationName::SwiftStieber,
            pinion_bearing_shift_x_m: 0.0,
            pinion_bearing_shift_y_m: 0.0,
            gear_bearing_shift_x_m: 0.0,
            gear_bearing_shift_y_m: 0.0,
            gravity_m_s2: 9.81,
            gravity_direction_deg: -90.0,
            driving_wheel: DrivingWheel::Pinion,
            pinion_unbalance_m: 0.0,
            gear_unbalance_m: 0.0,
            pinion_unbalance_phase_deg: 0.0,
            gear_unbalance_phase_deg: 0.0,
            pinion_torsional_stiffness_nm_per_rad: 0.0,
            gear_torsional_stiffness_nm_per_rad: 0.0,
            pinion_torsional_damping_nms_per_rad: 0.0,
            gear_torsional_damping_nms_per_rad: 0.0,
            lateral_damping_ns_per_m: 0.0,
        }
    }
}

/// The operating point: pinion speed and input torque.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OperatingPoint {
    /// Pinion speed |ω_p| \[rpm\] (> 0; the sense is `pinion_rotation`).
    pub pinion_speed_rpm: f64,
    /// Input torque T on the driving wheel, in its running sense \[N·m\].
    pub input_torque_nm: f64,
}

impl Default for OperatingPoint {
    /// 10 000 rpm and 10 N·m (spec §9.2, §7 accuracy check).
    fn default() -> Self {
        OperatingPoint {
            pinion_speed_rpm: 10_000.0,
            input_torque_nm: 10.0,
        }
    }
}

/// Largest journal eccentricity ratio counted as admissible when judging whether an
/// assembled interference can be relieved (the equilibrium solver's projection bound, spec
/// §6).
pub const ADMISSIBLE_ECCENTRICITY: f64 = 0.98;

/// Smallest allowed ratio of (assembled centre distance − 2C) to the sum of base radii: the
/// working pressure angle arccos((r_p^b + r_g^b)/l) must exist for every journal position.
const BASE_CIRCLE_MARGIN: f64 = 1.0 + 1e-9;

impl GearPairParameters {
    /// Checks every field, naming the first one out of range (`parameters.<key>`), together
    /// with the operating point (`operating.<key>`).
    ///
    /// Beyond the per-field ranges:
    /// - the contact ratio ε_c derived from module, teeth and pressure angle must lie in
    ///   [1, 2) (the rectangular wave has one double-contact zone per period);
    /// - the assembled centre distance must keep l₀ − 2C above r_p^b + r_g^b;
    /// - **backlash limit** (spec §3.4): let b_relief be the backlash of the assembly with
    ///   both journals moved apart along the centre line to the admissible eccentricity
    ///   [`ADMISSIBLE_ECCENTRICITY`] (linear form b₀ + 2 sin α · 2·0.98 C with
    ///   b₀ = b′ + 2 sin α (s_x^g − s_x^p); involute form b(l₀ + 1.96 C)). Quasistatic
    ///   wedging needs b_eff < −|F_st|/k̄ (spec §3.4), so b_relief < −|F_st|/k̄ means the mesh
    ///   is wedged at *every* admissible journal position: a press fit that the lumped tooth
    ///   spring cannot represent. Such a backlash is refused, naming `parameters.backlash_m`;
    /// - zero input torque is refused when the torsion equations are singular, i.e. unless
    ///   both torsional supports are stiff (κ_p > 0 and κ_g > 0): otherwise the teeth float
    ///   in the backlash (spec §6).
    pub fn validate(&self, operating: &OperatingPoint) -> Result<(), InputError> {
        let f = |n: &str| format!("parameters.{n}");
        for (n, z) in [
            ("pinion_teeth", self.pinion_teeth),
            ("gear_teeth", self.gear_teeth),
        ] {
            require_count_at_least(&f(n), z, 5)?;
        }
        require_in_open(&f("pressure_angle_deg"), self.pressure_angle_deg, 0.0, 45.0)?;
        for (n, v) in [
            ("module_m", self.module_m),
            ("face_width_m", self.face_width_m),
            ("pinion_mass_kg", self.pinion_mass_kg),
            ("gear_mass_kg", self.gear_mass_kg),
            ("pinion_inertia_kg_m2", self.pinion_inertia_kg_m2),
            ("gear_inertia_kg_m2", self.gear_inertia_kg_m2),
            ("mesh_stiffness_n_per_m", self.mesh_stiffness_n_per_m),
            ("bearing_radius_m", self.bearing_radius_m),
            ("bearing_length_m", self.bearing_length_m),
            ("bearing_clearance_m", self.bearing_clearance_m),
            ("viscosity_pa_s", self.viscosity_pa_s),
        ] {
            require_positive(&f(n), v)?;
        }
        require_at_least(&f("stiffness_ratio"), self.stiffness_ratio, 1.0)?;
        if self.mesh_stiffness_waveform == StiffnessWaveform::Fourier {
            require_count_at_least(
                &f("mesh_stiffness_harmonics"),
                self.mesh_stiffness_harmonics,
                1,
            )?;
        }
        require_count_at_least(&f("bearings_per_shaft"), self.bearings_per_shaft, 1)?;
        require_non_negative(&f("bearing_roughness_m"), self.bearing_roughness_m)?;
        require_positive(&f("oil_density_kg_m3"), self.oil_density_kg_m3)?;
        require_non_negative(
            &f("bearing_asperity_modulus_pa"),
            self.bearing_asperity_modulus_pa,
        )?;
        if self.bearing_film_law == BearingFilmLaw::Level2 {
            crate::model::bearing::bush::BushMaterial {
                modulus_pa: self.bearing_bush_modulus_pa,
                poisson: self.bearing_bush_poisson,
                thickness_m: self.bearing_bush_thickness_m,
            }
            .validate()
            .map_err(|e| e.renamed("bush.", &f("bearing_bush_")))?;
        }
        if self.bearing_film_law == BearingFilmLaw::Finite
            && self.bearing_finite_cavitation
                == crate::model::bearing::finite::study::CavitationName::Jfo
        {
            return Err(InputError::invalid(
                f("bearing_finite_cavitation"),
                "`jfo` cannot be tabulated for the dynamics; use half-sommerfeld, \
                 swift-stieber or raimondi-boyd",
            ));
        }
        for (n, v) in [
            ("mesh_damping_ratio", self.mesh_damping_ratio),
            ("gravity_m_s2", self.gravity_m_s2),
            ("pinion_unbalance_m", self.pinion_unbalance_m),
            ("gear_unbalance_m", self.gear_unbalance_m),
            (
                "pinion_torsional_stiffness_nm_per_rad",
                self.pinion_torsional_stiffness_nm_per_rad,
            ),
            (
                "gear_torsional_stiffness_nm_per_rad",
                self.gear_torsional_stiffness_nm_per_rad,
            ),
            (
                "pinion_torsional_damping_nms_per_rad",
                self.pinion_torsional_damping_nms_per_rad,
            ),
            (
                "gear_torsional_damping_nms_per_rad",
                self.gear_torsional_damping_nms_per_rad,
            ),
            ("lateral_damping_ns_per_m", self.lateral_damping_ns_per_m),
        ] {
            require_non_negative(&f(n), v)?;
        }
        for (n, v) in [
            ("mesh_phase", self.mesh_phase),
            ("backside_phase", self.backside_phase),
            ("backlash_m", self.backlash_m),
            ("ste_mean_m", self.ste_mean_m),
            ("pinion_bearing_shift_x_m", self.pinion_bearing_shift_x_m),
            ("pinion_bearing_shift_y_m", self.pinion_bearing_shift_y_m),
            ("gear_bearing_shift_x_m", self.gear_bearing_shift_x_m),
            ("gear_bearing_shift_y_m", self.gear_bearing_shift_y_m),
            ("gravity_direction_deg", self.gravity_direction_deg),
            (
                "pinion_unbalance_phase_deg",
                self.pinion_unbalance_phase_deg,
            ),
            ("gear_unbalance_phase_deg", self.gear_unbalance_phase_deg),
        ] {
            require_finite(&f(n), v)?;
        }
        for (i, h) in self.ste_m.iter().enumerate() {
            require_finite(&format!("parameters.ste_m[{i}].amplitude_m"), h.amplitude_m)?;
            require_finite(&format!("parameters.ste_m[{i}].phase_deg"), h.phase_deg)?;
        }
        // Upper bounds beyond which an input is absurd ([`crate::limits`]); the signs and
        // finiteness are checked above, with their own messages.
        {
            use crate::error::{require_in_closed, require_positive_at_most};
            use crate::limits::*;
            for (n, z) in [
                ("pinion_teeth", self.pinion_teeth),
                ("gear_teeth", self.gear_teeth),
            ] {
                require_count_in(&f(n), z, 5, MAX_TEETH)?;
            }
            for (n, v, max) in [
                ("module_m", self.module_m, MAX_MODULE_M),
                ("face_width_m", self.face_width_m, MAX_LENGTH_M),
                ("pinion_mass_kg", self.pinion_mass_kg, MAX_MASS_KG),
                ("gear_mass_kg", self.gear_mass_kg, MAX_MASS_KG),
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
                ("bearing_radius_m", self.bearing_radius_m, MAX_LENGTH_M),
                ("bearing_length_m", self.bearing_length_m, MAX_LENGTH_M),
                ("viscosity_pa_s", self.viscosity_pa_s, MAX_VISCOSITY_PA_S),
                (
                    "oil_density_kg_m3",
                    self.oil_density_kg_m3,
                    MAX_DENSITY_KG_PER_M3,
                ),
            ] {
                require_positive_at_most(&f(n), v, max)?;
            }
            let c = self.bearing_clearance_m;
            if c >= MAX_CLEARANCE_M {
                return Err(InputError::range(
                    f("bearing_clearance_m"),
                    crate::error::compact_number(c),
                    format!("(0, {MAX_CLEARANCE_M}) m, i.e. > 0 and below 10 cm"),
                ));
            }
            for (n, v, max) in [
                (
                    "mesh_damping_ratio",
                    self.mesh_damping_ratio,
                    MAX_DAMPING_RATIO,
                ),
                ("gravity_m_s2", self.gravity_m_s2, MAX_GRAVITY_M_PER_S2),
                ("pinion_unbalance_m", self.pinion_unbalance_m, MAX_OFFSET_M),
                ("gear_unbalance_m", self.gear_unbalance_m, MAX_OFFSET_M),
                (
                    "bearing_roughness_m",
                    self.bearing_roughness_m,
                    MAX_OFFSET_M,
                ),
                (
                    "pinion_torsional_stiffness_nm_per_rad",
                    self.pinion_torsional_stiffness_nm_per_rad,
                    MAX_TORSIONAL_STIFFNESS_NM_PER_RAD,
                ),
                (
                    "gear_torsional_stiffness_nm_per_rad",
                    self.gear_torsional_stiffness_nm_per_rad,
                    MAX_TORSIONAL_STIFFNESS_NM_PER_RAD,
                ),
                (
                    "pinion_torsional_damping_nms_per_rad",
                    self.pinion_torsional_damping_nms_per_rad,
                    MAX_DAMPING_NS_PER_M,
                ),
                (
                    "gear_torsional_damping_nms_per_rad",
                    self.gear_torsional_damping_nms_per_rad,
                    MAX_DAMPING_NS_PER_M,
                ),
                (
                    "lateral_damping_ns_per_m",
                    self.lateral_damping_ns_per_m,
                    MAX_DAMPING_NS_PER_M,
                ),
            ] {
                require_in_closed(&f(n), v, 0.0, max)?;
            }
            for (n, v) in [
                ("backlash_m", self.backlash_m),
                ("ste_mean_m", self.ste_mean_m),
                ("pinion_bearing_shift_x_m", self.pinion_bearing_shift_x_m),
                ("pinion_bearing_shift_y_m", self.pinion_bearing_shift_y_m),
                ("gear_bearing_shift_x_m", self.gear_bearing_shift_x_m),
                ("gear_bearing_shift_y_m", self.gear_bearing_shift_y_m),
            ] {
                require_in_closed(&f(n), v, -MAX_OFFSET_M, MAX_OFFSET_M)?;
            }
            for (i, h) in self.ste_m.iter().enumerate() {
                require_in_closed(
                    format_args!("parameters.ste_m[{i}].amplitude_m"),
                    h.amplitude_m,
                    -MAX_OFFSET_M,
                    MAX_OFFSET_M,
                )?;
            }
            require_positive_at_most(
                "operating.pinion_speed_rpm",
                operating.pinion_speed_rpm,
                MAX_SPEED_RPM,
            )?;
            require_in_closed(
                "operating.input_torque_nm",
                operating.input_torque_nm,
                -MAX_TORQUE_NM,
                MAX_TORQUE_NM,
            )?;
        }

        let geometry = GearGeometry::new(self);
        let eps_c = geometry.contact_ratio;
        if !(eps_c.is_finite() && (1.0..2.0).contains(&eps_c)) {
            return Err(InputError::range(
                "parameters.contact_ratio (derived from module_m, pinion_teeth, gear_teeth, \
                 pressure_angle_deg)",
                eps_c,
                "[1, 2)",
            ));
        }
        let c = self.bearing_clearance_m;
        let l0 = geometry.assembled_centre_distance(self);
        let rb = geometry.pinion_base_radius + geometry.gear_base_radius;
        let margin = l0 - 2.0 * c - BASE_CIRCLE_MARGIN * rb;
        if !(margin.is_finite() && margin > 0.0) {
            return Err(InputError::range(
                "parameters.gear_bearing_shift_x_m",
                self.gear_bearing_shift_x_m,
                format!(
                    "an assembled centre distance l0 = {l0:.6e} m with l0 - 2C above the sum \
                     of base radii {rb:.6e} m"
                ),
            ));
        }
        let torsion_held = self.pinion_torsional_stiffness_nm_per_rad > 0.0
            && self.gear_torsional_stiffness_nm_per_rad > 0.0;
        if operating.input_torque_nm == 0.0 && !torsion_held {
            return Err(InputError::range(
                "operating.input_torque_nm",
                operating.input_torque_nm,
                "!= 0 (the torsion equations are singular at zero torque unless both \
                 torsional supports are stiff: the teeth float in the backlash)",
            ));
        }
        let f_st = geometry.static_mesh_force(self, operating.input_torque_nm);
        let relief = 2.0 * ADMISSIBLE_ECCENTRICITY * c;
        let b_relief = geometry.backlash_at(self, l0 + relief);
        let limit = -f_st.abs() / self.mesh_stiffness_n_per_m;
        let excess = b_relief - limit;
        if !(excess.is_finite() && excess >= 0.0) {
            return Err(InputError::range(
                "parameters.backlash_m",
                self.backlash_m,
                format!(
                    "a backlash that the journals can relieve: with both journals moved \
                     apart to eccentricity {ADMISSIBLE_ECCENTRICITY} the backlash would be \
                     {b_relief:.4e} m, below -|F_st|/k_mean = {limit:.4e} m (permanently wedged)"
                ),
            ));
        }
        Ok(())
    }
}

/// (key, unit, description) of every parameter and operating key, for documentation and
/// `--set` help.
pub fn parameter_keys() -> &'static [(&'static str, &'static str, &'static str)] {
    &[
        ("module_m", "m", "module m"),
        ("pinion_teeth", "-", "pinion tooth number z_p (>= 5)"),
        ("gear_teeth", "-", "gear tooth number z_g (>= 5)"),
        (
            "pressure_angle_deg",
            "deg",
            "pressure angle alpha, in (0, 45)",
        ),
        ("face_width_m", "m", "face width (documents k_mean only)"),
        (
            "pinion_rotation",
            "ccw|cw",
            "pinion rotation sense about +e3 (gear opposite)",
        ),
        ("pinion_mass_kg", "kg", "pinion mass m_p"),
        ("gear_mass_kg", "kg", "gear mass m_g"),
        ("pinion_inertia_kg_m2", "kg m^2", "pinion polar inertia J_p"),
        ("gear_inertia_kg_m2", "kg m^2", "gear polar inertia J_g"),
        (
            "mesh_stiffness_n_per_m",
            "N/m",
            "mean mesh stiffness k_mean",
        ),
        ("stiffness_ratio", "-", "k_double / k_single (>= 1)"),
        (
            "mesh_stiffness_waveform",
            "rectangular|fourier",
            "shape of k(t)",
        ),
        (
            "mesh_stiffness_harmonics",
            "-",
            "harmonics of the fourier waveform (>= 1)",
        ),
        ("mesh_phase", "mesh periods", "mesh phase phi_0 at t = 0"),
        (
            "backside_phase",
            "mesh periods",
            "k_b(t) = k(t + phase T_m)",
        ),
        (
            "mesh_damping_ratio",
            "-",
            "zeta_m, c_m = 2 zeta_m sqrt(k_mean m_e)",
        ),
        (
            "clip_viscous_mesh_force",
            "bool",
            "no adhesive pull: f_d >= 0, f_b <= 0",
        ),
        ("backlash_m", "m", "design normal backlash b'"),
        (
            "backlash_form",
            "linear|involute",
            "b_eff linear in the centre distance or exact involute",
        ),
        (
            "ste_m",
            "m, deg",
            "static transmission error harmonics {amplitude_m, phase_deg}",
        ),
        ("ste_mean_m", "m", "mean static transmission error e_0"),
        ("bearing_radius_m", "m", "journal bearing radius R"),
        ("bearing_length_m", "m", "journal bearing length L"),
        ("bearing_clearance_m", "m", "radial clearance C"),
        ("viscosity_pa_s", "Pa s", "oil dynamic viscosity mu"),
        (
            "bearings_per_shaft",
            "-",
            "identical bearings per shaft n_b (>= 1)",
        ),
        (
            "bearing_film_law",
            "short-capone|level-1|level-2|finite",
            "film force law of the journal bearings",
        ),
        (
            "bearing_roughness_m",
            "m",
            "rms roughness of the bush (level-1; 0 = smooth)",
        ),
        (
            "bearing_turbulence",
            "laminar|ng-pan|constantinescu|hirs",
            "local turbulence of the film (level-1)",
        ),
        (
            "oil_density_kg_m3",
            "kg/m^3",
            "oil density (level-1 Reynolds number)",
        ),
        (
            "bearing_asperity_modulus_pa",
            "Pa",
            "Greenwood-Tripp composite modulus (level-1; 0 = no contact)",
        ),
        (
            "bearing_bush_modulus_pa",
            "Pa",
            "Young's modulus of the liner (level-2; 52e9)",
        ),
        (
            "bearing_bush_poisson",
            "-",
            "Poisson ratio of the liner (level-2; 0.33)",
        ),
        (
            "bearing_bush_thickness_m",
            "m",
            "liner thickness on a rigid housing (level-2; 1e-3)",
        ),
        (
            "bearing_finite_cavitation",
            "half-sommerfeld|swift-stieber|raimondi-boyd",
            "cavitation of the finite film",
        ),
        (
            "pinion_bearing_shift_x_m",
            "m",
            "pinion bearing shift s_x^p along e1",
        ),
        (
            "pinion_bearing_shift_y_m",
            "m",
            "pinion bearing shift s_y^p along e2",
        ),
        (
            "gear_bearing_shift_x_m",
            "m",
            "gear bearing shift s_x^g along e1",
        ),
        (
            "gear_bearing_shift_y_m",
            "m",
            "gear bearing shift s_y^g along e2",
        ),
        ("gravity_m_s2", "m/s^2", "gravitational acceleration g"),
        (
            "gravity_direction_deg",
            "deg",
            "angle of gravity from e1 (-90 = -e2)",
        ),
        (
            "driving_wheel",
            "pinion|gear",
            "wheel receiving the input torque",
        ),
        ("pinion_unbalance_m", "m", "pinion mass-centre eccentricity"),
        ("gear_unbalance_m", "m", "gear mass-centre eccentricity"),
        (
            "pinion_unbalance_phase_deg",
            "deg",
            "pinion unbalance phase",
        ),
        ("gear_unbalance_phase_deg", "deg", "gear unbalance phase"),
        (
            "pinion_torsional_stiffness_nm_per_rad",
            "N m/rad",
            "pinion torsional support kappa_p",
        ),
        (
            "gear_torsional_stiffness_nm_per_rad",
            "N m/rad",
            "gear torsional support kappa_g",
        ),
        (
            "pinion_torsional_damping_nms_per_rad",
            "N m s/rad",
            "pinion torsional damping",
        ),
        (
            "gear_torsional_damping_nms_per_rad",
            "N m s/rad",
            "gear torsional damping",
        ),
        (
            "lateral_damping_ns_per_m",
            "N s/m",
            "structural lateral damping c_l",
        ),
        ("operating.pinion_speed_rpm", "rpm", "pinion speed (> 0)"),
        (
            "operating.input_torque_nm",
            "N m",
            "input torque on the driving wheel",
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn field_of(p: &GearPairParameters, o: &OperatingPoint) -> String {
        match p.validate(o) {
            Err(InputError::OutOfRange { field, .. }) => field,
            other => panic!("expected a range error, got {other:?}"),
        }
    }

    /// The §9.2 default set is valid and survives a TOML round trip; enum keys take their
    /// lower-case spellings; an unknown key is refused (deny_unknown_fields) and an omitted
    /// key takes its default.
    #[test]
    fn defaults_round_trip_and_keys_parse() {
        let p = GearPairParameters::default();
        let o = OperatingPoint::default();
        p.validate(&o).unwrap();
        let text = toml::to_string(&p).unwrap();
        assert_eq!(toml::from_str::<GearPairParameters>(&text).unwrap(), p);
        let q: GearPairParameters = toml::from_str(
            "pinion_rotation = \"cw\"\nmesh_stiffness_waveform = \"fourier\"\n\
             backlash_form = \"involute\"\ndriving_wheel = \"gear\"\n\
             ste_m = [{ amplitude_m = 1e-6, phase_deg = 30.0 }]\n",
        )
        .unwrap();
        assert_eq!(q.pinion_rotation, RotationSense::Cw);
        assert_eq!(q.mesh_stiffness_waveform, StiffnessWaveform::Fourier);
        assert_eq!(q.backlash_form, BacklashForm::Involute);
        assert_eq!(q.driving_wheel, DrivingWheel::Gear);
        assert_eq!(q.ste_m.len(), 1);
        assert_eq!(q.module_m, 3e-3);
        assert!(toml::from_str::<GearPairParameters>("module = 3e-3").is_err());
        let op: OperatingPoint = toml::from_str("pinion_speed_rpm = 5000.0").unwrap();
        assert_eq!(op.input_torque_nm, 10.0);
        let keys = parameter_keys();
        assert!(keys.iter().any(|k| k.0 == "gear_bearing_shift_x_m"));
        // Every serialised key is documented.
        for line in text.lines() {
            if let Some((k, _)) = line.split_once(" = ") {
                assert!(keys.iter().any(|d| d.0 == k.trim()), "undocumented key {k}");
            }
        }
    }

    /// Oracle: the messages of the hand-written checks that the `crate::error` helpers
    /// replaced, character for character (teeth, pressure angle, stiffness ratio, Fourier
    /// harmonics, bearings per shaft).
    #[test]
    fn range_messages_are_unchanged() {
        let o = OperatingPoint::default();
        let d = GearPairParameters::default;
        let message = |p: GearPairParameters| p.validate(&o).unwrap_err().to_string();
        assert_eq!(
            message(GearPairParameters {
                gear_teeth: 4,
                ..d()
            }),
            "`parameters.gear_teeth` = 4 is out of range: allowed >= 5"
        );
        assert_eq!(
            message(GearPairParameters {
                pressure_angle_deg: 45.0,
                ..d()
            }),
            "`parameters.pressure_angle_deg` = 45 is out of range: allowed (0, 45)"
        );
        assert_eq!(
            message(GearPairParameters {
                stiffness_ratio: 0.5,
                ..d()
            }),
            "`parameters.stiffness_ratio` = 0.5 is out of range: allowed finite and >= 1"
        );
        assert_eq!(
            message(GearPairParameters {
                mesh_stiffness_waveform: StiffnessWaveform::Fourier,
                mesh_stiffness_harmonics: 0,
                ..d()
            }),
            "`parameters.mesh_stiffness_harmonics` = 0 is out of range: allowed >= 1"
        );
        assert!(GearPairParameters {
            mesh_stiffness_harmonics: 0,
            ..d()
        }
        .validate(&o)
        .is_ok());
        assert_eq!(
            message(GearPairParameters {
                bearings_per_shaft: 0,
                ..d()
            }),
            "`parameters.bearings_per_shaft` = 0 is out of range: allowed >= 1"
        );
    }

    /// Each bad input gives a range error naming its field (brief: teeth < 5, pressure angle
    /// outside (0°, 45°), clearance ≤ 0, non-finite values, masses ≤ 0, no bearings, speed ≤
    /// 0, zero torque with κ = 0, an impossible contact ratio, overlapping base circles).
    #[test]
    fn bad_inputs_name_their_field() {
        let o = OperatingPoint::default();
        let d = GearPairParameters::default;
        let cases: Vec<(GearPairParameters, &str)> = vec![
            (
                GearPairParameters {
                    pinion_teeth: 4,
                    ..d()
                },
                "parameters.pinion_teeth",
            ),
            (
                GearPairParameters {
                    gear_teeth: 0,
                    ..d()
                },
                "parameters.gear_teeth",
            ),
            (
                GearPairParameters {
                    pressure_angle_deg: 0.0,
                    ..d()
                },
                "parameters.pressure_angle_deg",
            ),
            (
                GearPairParameters {
                    pressure_angle_deg: 45.0,
                    ..d()
                },
                "parameters.pressure_angle_deg",
            ),
            (
                GearPairParameters {
                    bearing_clearance_m: 0.0,
                    ..d()
                },
                "parameters.bearing_clearance_m",
            ),
            (
                GearPairParameters {
                    bearing_clearance_m: -1e-6,
                    ..d()
                },
                "parameters.bearing_clearance_m",
            ),
            (
                GearPairParameters {
                    pinion_mass_kg: 0.0,
                    ..d()
                },
                "parameters.pinion_mass_kg",
            ),
            (
                GearPairParameters {
                    gear_mass_kg: -3.0,
                    ..d()
                },
                "parameters.gear_mass_kg",
            ),
            (
                GearPairParameters {
                    gear_inertia_kg_m2: f64::NAN,
                    ..d()
                },
                "parameters.gear_inertia_kg_m2",
            ),
            (
                GearPairParameters {
                    mesh_phase: f64::INFINITY,
                    ..d()
                },
                "parameters.mesh_phase",
            ),
            (
                GearPairParameters {
                    backlash_m: f64::NAN,
                    ..d()
                },
                "parameters.backlash_m",
            ),
            (
                GearPairParameters {
                    viscosity_pa_s: 0.0,
                    ..d()
                },
                "parameters.viscosity_pa_s",
            ),
            (
                GearPairParameters {
                    bearings_per_shaft: 0,
                    ..d()
                },
                "parameters.bearings_per_shaft",
            ),
            (
                GearPairParameters {
                    stiffness_ratio: 0.5,
                    ..d()
                },
                "parameters.stiffness_ratio",
            ),
            (
                GearPairParameters {
                    mesh_damping_ratio: -0.1,
                    ..d()
                },
                "parameters.mesh_damping_ratio",
            ),
            (
                GearPairParameters {
                    mesh_stiffness_waveform: StiffnessWaveform::Fourier,
                    mesh_stiffness_harmonics: 0,
                    ..d()
                },
                "parameters.mesh_stiffness_harmonics",
            ),
            (
                GearPairParameters {
                    ste_m: vec![SteHarmonic {
                        amplitude_m: f64::NAN,
                        phase_deg: 0.0,
                    }],
                    ..d()
                },
                "parameters.ste_m[0].amplitude_m",
            ),
            (
                GearPairParameters {
                    gravity_m_s2: -9.81,
                    ..d()
                },
                "parameters.gravity_m_s2",
            ),
            (
                GearPairParameters {
                    gear_bearing_shift_x_m: -6e-3,
                    ..d()
                },
                "parameters.gear_bearing_shift_x_m",
            ),
        ];
        for (p, field) in cases {
            assert_eq!(field_of(&p, &o), field);
        }
        // A small pressure angle (5°) raises the derived contact ratio past 2.
        let p = GearPairParameters {
            pressure_angle_deg: 5.0,
            ..d()
        };
        assert!(field_of(&p, &o).starts_with("parameters.contact_ratio"));
        for (op, field) in [
            (
                OperatingPoint {
                    pinion_speed_rpm: 0.0,
                    ..o
                },
                "operating.pinion_speed_rpm",
            ),
            (
                OperatingPoint {
                    pinion_speed_rpm: -5.0,
                    ..o
                },
                "operating.pinion_speed_rpm",
            ),
            (
                OperatingPoint {
                    input_torque_nm: f64::NAN,
                    ..o
                },
                "operating.input_torque_nm",
            ),
            (
                OperatingPoint {
                    input_torque_nm: 0.0,
                    ..o
                },
                "operating.input_torque_nm",
            ),
        ] {
            assert_eq!(field_of(&d(), &op), field);
        }
        // Zero torque is fine when both torsional supports hold the wheels.
        let held = GearPairParameters {
            pinion_torsional_stiffness_nm_per_rad: 1e4,
            gear_torsional_stiffness_nm_per_rad: 1e4,
            ..d()
        };
        held.validate(&OperatingPoint {
            input_torque_nm: 0.0,
            ..o
        })
        .unwrap();
    }

    /// The backlash limit of [`GearPairParameters::validate`]: with the linear form the limit
    /// is b′ + 2 sin α (s_x^g + 2·0.98 C) = −|F_st|/k̄, i.e. for the default set
    /// b′_min = −2 sin α·1.96·C − F_st/k̄. A design backlash 1 nm above it is accepted, 1 nm
    /// below refused naming `parameters.backlash_m` (oracle: the closed form; margin 1 nm ≫
    /// round-off 1e-19 m). The involute limit is slightly looser (b(l) is convex, so the
    /// relieved backlash is larger); checked by bisection-free bracketing at the linear
    /// threshold.
    #[test]
    fn backlash_limit_is_the_relieved_interference() {
        let o = OperatingPoint::default();
        let p = GearPairParameters::default();
        let g = GearGeometry::new(&p);
        let f_st = o.input_torque_nm / g.pinion_base_radius;
        let b_min =
            -2.0 * g.pressure_angle.sin() * 2.0 * ADMISSIBLE_ECCENTRICITY * p.bearing_clearance_m
                - f_st / p.mesh_stiffness_n_per_m;
        let ok = GearPairParameters {
            backlash_m: b_min + 1e-9,
            ..p.clone()
        };
        ok.validate(&o).unwrap();
        let bad = GearPairParameters {
            backlash_m: b_min - 1e-9,
            ..p.clone()
        };
        assert_eq!(field_of(&bad, &o), "parameters.backlash_m");
        // The same interference made by a gear shift instead of a negative b′.
        let shifted = GearPairParameters {
            gear_bearing_shift_x_m: -(p.backlash_m - b_min + 1e-9) / (2.0 * g.pressure_angle.sin()),
            ..p.clone()
        };
        assert_eq!(field_of(&shifted, &o), "parameters.backlash_m");
        let involute = GearPairParameters {
            backlash_form: BacklashForm::Involute,
            ..bad
        };
        involute.validate(&o).unwrap();
    }
}
