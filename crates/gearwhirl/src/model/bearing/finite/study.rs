//! The study file of `gearwhirl bearing` (preset `journal-bearing`): a static design study of
//! one finite-length journal bearing with the Reynolds solver of this module.
//!
//! ```toml
//! preset = "journal-bearing"
//! [bearing]
//! radius_m = 0.05
//! length_to_diameter = 1.0
//! radial_clearance_m = 1e-4
//! speed_rpm = 3000.0            # signed: negative turns the other way
//! eccentricity_ratio = 0.6      # used when load_n = 0
//! displacement_angle_deg = -90  # direction of the journal's displacement (of h_min)
//! load_n = 0.0                  # > 0: find the journal position that carries this load
//! load_angle_deg = -90          # direction of the applied load (gravity: −90°)
//! cavitation = "swift-stieber"  # half-sommerfeld | swift-stieber | raimondi-boyd | jfo
//! [[bearing.grooves]]           # optional axial supply grooves
//! center_deg = 90.0
//! width_deg = 20.0
//! length_fraction = 0.8
//! supply_pressure_pa = 0.0
//! [lubricant]
//! viscosity_pa_s = 1e-3         # or temperature_c (water, Vogel law)
//! density_kg_per_m3 = 998.0     # used by the turbulence factors
//! [film]                        # optional: rough, turbulent film with asperity contact
//! roughness_m = 0.0             # combined rms roughness σ; 0: smooth film
//! peklenik = 1.0                # γ of the rough surface, [1/9, 9]
//! rough_surface = "bush"        # bush | journal | both (equal rms on each)
//! contact_factor = "wu-zheng"   # wu-zheng | mean-gap
//! turbulence = "laminar"        # laminar | ng-pan | constantinescu | hirs (local Re_h)
//! transition_reynolds = 924.0   # optional: laminar below this Re_h
//! asperity = false              # Greenwood–Tripp contact (needs roughness_m > 0)
//! eta_beta_sigma = 0.05         # ηβσ
//! sigma_over_beta = 0.001       # σ/β
//! composite_modulus_pa = 2e7    # E′, 1/E′ = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂
//! [bush]                        # optional: elastic bush (spec 5.6), rigid housing
//! model = "none"                # none | winkler | influence (2-D surface influence operator)
//! modulus_pa = 7.8e6            # E (nitrile, spec 11)
//! poisson = 0.47                # nu, in (-1, 0.5)
//! thickness_m = 0.01            # wall thickness t
//! relaxation_scheme = "aitken"  # aitken (dynamic Aitken omega, started at relaxation) | fixed
//! relaxation = 0.2              # omega of delta <- delta + omega (D p - delta); aitken: first step
//! tolerance = 1e-4              # stop at |dp|/|p| below this
//! max_iterations = 500          # relaxation steps per coupled solve
//! coefficients = "compliant"    # compliant (bush follows each perturbation) | frozen
//! [grid]
//! n_circumferential = 180       # nodes over 360°
//! n_axial = 20                  # intervals over the half length
//! adapt_to_eccentricity = true
//! [solver]
//! tolerance = 1e-8
//! max_iterations = 20000
//! [design]                      # optional design curves
//! eccentricities = [0.1, 0.2, 0.4, 0.6, 0.8, 0.9]
//! length_to_diameter = [0.25, 0.5, 1.0, 2.0]
//! [profiles]                    # optional: mid-plane pressure for several L/D on one sheet
//! length_to_diameter = [0.4, 0.8, 1.2, 1.6, 2.0]
//! ```

use super::elastic::{BushModel, ElasticBush};
use super::film::FilmModel;
use super::{AxialGroove, Cavitation, GridSpec, JournalBearing, SolverSettings};
use crate::config::{lookup, parse_set_value, set_path, toml_error, FigureFormat, RawOutput};
use crate::error::InputError;
use crate::model::bearing::bush::{BushMaterial, CouplingSettings, RelaxationScheme};
use crate::model::bearing::mixed::{AsperityContact, ContactFactor, Roughness};
use crate::model::bearing::turbulence::{Turbulence, TurbulenceModel};
use serde::{Deserialize, Serialize};

/// The preset name.
pub const PRESET: &str = "journal-bearing";

/// Cavitation model names of a study file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum CavitationName {
    /// [`Cavitation::HalfSommerfeld`].
    HalfSommerfeld,
    /// [`Cavitation::SwiftStieber`] (default).
    #[default]
    SwiftStieber,
    /// [`Cavitation::RaimondiBoyd`].
    RaimondiBoyd,
    /// [`Cavitation::Jfo`].
    Jfo,
}

impl CavitationName {
    /// The solver's model.
    pub fn model(self) -> Cavitation {
        match self {
            CavitationName::HalfSommerfeld => Cavitation::HalfSommerfeld,
            CavitationName::SwiftStieber => Cavitation::SwiftStieber,
            CavitationName::RaimondiBoyd => Cavitation::RaimondiBoyd,
            CavitationName::Jfo => Cavitation::Jfo,
        }
    }

    /// The study-file name.
    pub fn name(self) -> &'static str {
        match self {
            CavitationName::HalfSommerfeld => "half-sommerfeld",
            CavitationName::SwiftStieber => "swift-stieber",
            CavitationName::RaimondiBoyd => "raimondi-boyd",
            CavitationName::Jfo => "jfo",
        }
    }
}

/// An axial groove of a study file (angles in degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrooveKeys {
    /// Centre angle in the bearing frame \[deg\] (from +x toward +y).
    pub center_deg: f64,
    /// Angular width \[deg\], in (0, 180).
    pub width_deg: f64,
    /// Length as a fraction of the bearing length, in (0, 1).
    pub length_fraction: f64,
    /// Supply pressure above ambient \[Pa\].
    #[serde(default)]
    pub supply_pressure_pa: f64,
}

/// `[bearing]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BearingKeys {
    /// Journal radius R \[m\].
    pub radius_m: f64,
    /// L/D.
    pub length_to_diameter: f64,
    /// Radial clearance C \[m\].
    pub radial_clearance_m: f64,
    /// Journal speed \[rpm\], signed.
    pub speed_rpm: f64,
    /// Eccentricity ratio ε in [0, 1), used when `load_n` = 0.
    pub eccentricity_ratio: f64,
    /// Direction of the journal displacement (of the minimum film) \[deg\].
    pub displacement_angle_deg: f64,
    /// Applied load \[N\]; > 0 solves for the position, 0 uses `eccentricity_ratio`.
    pub load_n: f64,
    /// Direction of the applied load \[deg\].
    pub load_angle_deg: f64,
    /// Cavitation model.
    pub cavitation: CavitationName,
    /// Axial supply grooves.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub grooves: Vec<GrooveKeys>,
}

impl Default for BearingKeys {
    fn default() -> Self {
        BearingKeys {
            radius_m: 0.05,
            length_to_diameter: 1.0,
            radial_clearance_m: 1e-4,
            speed_rpm: 3000.0,
            eccentricity_ratio: 0.6,
            displacement_angle_deg: -90.0,
            load_n: 0.0,
            load_angle_deg: -90.0,
            cavitation: CavitationName::SwiftStieber,
            grooves: Vec::new(),
        }
    }
}

/// `[lubricant]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LubricantKeys {
    /// Dynamic viscosity μ \[Pa·s\] (ignored when `temperature_c` is given).
    pub viscosity_pa_s: f64,
    /// Water temperature \[°C\]: the viscosity from the Vogel law of water.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub temperature_c: Option<f64>,
    /// Density ρ \[kg/m³\] (the local Reynolds number of the turbulence factors).
    pub density_kg_per_m3: f64,
}

impl Default for LubricantKeys {
    fn default() -> Self {
        LubricantKeys {
            viscosity_pa_s: 1e-3,
            temperature_c: None,
            density_kg_per_m3: super::film::WATER_DENSITY_KG_PER_M3,
        }
    }
}

/// Which surface carries the roughness.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum RoughSurface {
    /// The stationary bush (smooth journal): φ_s = −Φ_s(H, γ) (spec §5.5 \[REC\]).
    #[default]
    Bush,
    /// The moving journal (smooth bush): φ_s = +Φ_s(H, γ).
    Journal,
    /// Both, with equal rms σ/√2 and the same γ: φ_s = 0.
    Both,
}

/// Turbulence model names of a study file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum TurbulenceName {
    /// Laminar flow (k = 12), the default.
    #[default]
    Laminar,
    /// [`TurbulenceModel::NgPan`].
    NgPan,
    /// [`TurbulenceModel::Constantinescu`].
    Constantinescu,
    /// [`TurbulenceModel::Hirs`].
    Hirs,
}

/// `[film]`: the film model of the average Reynolds equation (defaults: smooth, laminar, no
/// contact).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FilmKeys {
    /// Combined rms roughness σ \[m\]; 0: smooth film.
    pub roughness_m: f64,
    /// Peklenik number γ of the rough surface(s), in [1/9, 9].
    pub peklenik: f64,
    /// Which surface is rough.
    pub rough_surface: RoughSurface,
    /// The contact factor φ_c.
    pub contact_factor: ContactFactor,
    /// Local turbulence (factors at Re_h = ρ|ω|R h/μ).
    pub turbulence: TurbulenceName,
    /// Laminar flow below this local Reynolds number (e.g. Taylor's 41.3√(R/C)); absent: the
    /// model at every Re_h.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transition_reynolds: Option<f64>,
    /// Greenwood–Tripp asperity contact (needs `roughness_m` > 0).
    pub asperity: bool,
    /// Roughness parameter ηβσ of the asperity model.
    pub eta_beta_sigma: f64,
    /// Slope parameter σ/β of the asperity model.
    pub sigma_over_beta: f64,
    /// Composite modulus E′ \[Pa\], 1/E′ = (1 − ν₁²)/E₁ + (1 − ν₂²)/E₂ (Greenwood–Tripp's
    /// convention, not doubled).
    pub composite_modulus_pa: f64,
}

impl Default for FilmKeys {
    fn default() -> Self {
        FilmKeys {
            roughness_m: 0.0,
            peklenik: 1.0,
            rough_surface: RoughSurface::Bush,
            contact_factor: ContactFactor::WuZheng,
            turbulence: TurbulenceName::Laminar,
            transition_reynolds: None,
            asperity: false,
            eta_beta_sigma: 0.05,
            sigma_over_beta: 0.001,
            composite_modulus_pa: 2e7,
        }
    }
}

/// Bush model names of a study file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum BushModelName {
    /// Rigid bush (default).
    #[default]
    None,
    /// [`BushModel::Winkler`].
    Winkler,
    /// [`BushModel::Influence`].
    Influence,
}

impl BushModelName {
    /// The solver's model.
    pub fn model(self) -> BushModel {
        match self {
            BushModelName::None => BushModel::Rigid,
            BushModelName::Winkler => BushModel::Winkler,
            BushModelName::Influence => BushModel::Influence,
        }
    }

    /// The study-file name.
    pub fn name(self) -> &'static str {
        match self {
            BushModelName::None => "none",
            BushModelName::Winkler => "winkler",
            BushModelName::Influence => "influence",
        }
    }
}

/// Relaxation scheme names of a study file (`bush.relaxation_scheme`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum RelaxationSchemeName {
    /// [`RelaxationScheme::Aitken`] (default, \[REC\]).
    #[default]
    Aitken,
    /// [`RelaxationScheme::Fixed`] (spec §5.6).
    Fixed,
}

impl RelaxationSchemeName {
    /// The coupling's scheme.
    pub fn scheme(self) -> RelaxationScheme {
        match self {
            RelaxationSchemeName::Aitken => RelaxationScheme::Aitken,
            RelaxationSchemeName::Fixed => RelaxationScheme::Fixed,
        }
    }

    /// The study-file name.
    pub fn name(self) -> &'static str {
        self.scheme().name()
    }
}

/// How the eight coefficients treat an elastic bush (`bush.coefficients`) \[REC\].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum BushCoefficients {
    /// The deformation follows each perturbation (film and bush coupled again in every
    /// perturbed solve, [`super::compliant_coefficients`]): the coefficients of a quasi-static,
    /// massless bush in series with the film (default).
    #[default]
    Compliant,
    /// The converged deformation is held fixed in the perturbed solves
    /// ([`super::dynamic_coefficients`]): the film's own coefficients on the deformed bore.
    Frozen,
}

impl BushCoefficients {
    /// The study-file name.
    pub fn name(self) -> &'static str {
        match self {
            BushCoefficients::Compliant => "compliant",
            BushCoefficients::Frozen => "frozen",
        }
    }
}

/// `[bush]`: the elastic bush of spec §5.6 (defaults: rigid; the material of spec §11,
/// nitrile E = 7.8 MPa, ν = 0.47, t = 10 mm; coupling: Aitken relaxation started at ω = 0.2
/// \[REC\], tolerance 10⁻⁴).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BushKeys {
    /// Deformation model.
    pub model: BushModelName,
    /// Young's modulus E \[Pa\].
    pub modulus_pa: f64,
    /// Poisson ratio ν, in (−1, 0.5).
    pub poisson: f64,
    /// Wall thickness t \[m\].
    pub thickness_m: f64,
    /// How ω is chosen: `aitken` (dynamic Aitken Δ², default \[REC\]) or `fixed` (spec §5.6).
    pub relaxation_scheme: RelaxationSchemeName,
    /// Relaxation ω of the deformation update, in (0, 1] (`aitken`: of the first step).
    pub relaxation: f64,
    /// Stop when ‖Δp‖/‖p‖ is below this, in (0, 0.1).
    pub tolerance: f64,
    /// Relaxation steps per coupled solve (≥ 1; reaching it is an error with the residual).
    pub max_iterations: usize,
    /// How the eight coefficients treat the bush: `compliant` (default) or `frozen`.
    pub coefficients: BushCoefficients,
}

impl Default for BushKeys {
    fn default() -> Self {
        let b = ElasticBush::nitrile(BushModel::Rigid);
        BushKeys {
            model: BushModelName::None,
            modulus_pa: b.material.modulus_pa,
            poisson: b.material.poisson,
            thickness_m: b.material.thickness_m,
            relaxation_scheme: match b.coupling.scheme {
                RelaxationScheme::Aitken => RelaxationSchemeName::Aitken,
                RelaxationScheme::Fixed => RelaxationSchemeName::Fixed,
            },
            relaxation: b.coupling.relaxation,
            tolerance: b.coupling.tolerance,
            max_iterations: b.coupling.max_iterations,
            coefficients: BushCoefficients::default(),
        }
    }
}

/// `[grid]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GridKeys {
    /// Circumferential nodes over 360° (even, ≥ 24).
    pub n_circumferential: usize,
    /// Axial intervals over the half length (≥ 4).
    pub n_axial: usize,
    /// Stretch the circumferential grid toward h_min at high eccentricity.
    pub adapt_to_eccentricity: bool,
}

impl Default for GridKeys {
    fn default() -> Self {
        GridKeys {
            n_circumferential: 180,
            n_axial: 20,
            adapt_to_eccentricity: true,
        }
    }
}

/// `[solver]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SolverKeys {
    /// Relative complementarity residual at which the iteration stops.
    pub tolerance: f64,
    /// Sweep limit (reaching it is an error with the residual).
    pub max_iterations: usize,
}

impl Default for SolverKeys {
    fn default() -> Self {
        let s = SolverSettings::default();
        SolverKeys {
            tolerance: s.tolerance,
            max_iterations: s.max_iterations,
        }
    }
}

/// `[design]`: design curves (empty lists: none).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct DesignKeys {
    /// Eccentricity ratios of the curves.
    pub eccentricities: Vec<f64>,
    /// One curve per L/D.
    pub length_to_diameter: Vec<f64>,
}

/// `[profiles]`: mid-plane pressure profiles for several L/D (empty: none).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct ProfileKeys {
    /// L/D of each profile (same load, or same ε when `bearing.load_n` = 0).
    pub length_to_diameter: Vec<f64>,
}

/// A `journal-bearing` study file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BearingStudy {
    /// `journal-bearing`.
    pub preset: String,
    /// Optional title.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub title: Option<String>,
    /// The bearing and its operating point.
    #[serde(default)]
    pub bearing: BearingKeys,
    /// The lubricant.
    #[serde(default)]
    pub lubricant: LubricantKeys,
    /// The film model (roughness, turbulence, asperity contact).
    #[serde(default)]
    pub film: FilmKeys,
    /// The elastic bush.
    #[serde(default)]
    pub bush: BushKeys,
    /// The grid.
    #[serde(default)]
    pub grid: GridKeys,
    /// The iterative solver.
    #[serde(default)]
    pub solver: SolverKeys,
    /// Design curves.
    #[serde(default)]
    pub design: DesignKeys,
    /// Pressure profiles for several L/D.
    #[serde(default)]
    pub profiles: ProfileKeys,
    /// Output settings (`formats`).
    #[serde(default)]
    pub output: RawOutput,
}

impl Default for BearingStudy {
    fn default() -> Self {
        BearingStudy {
            preset: PRESET.into(),
            title: None,
            bearing: BearingKeys::default(),
            lubricant: LubricantKeys::default(),
            film: FilmKeys::default(),
            bush: BushKeys::default(),
            grid: GridKeys::default(),
            solver: SolverKeys::default(),
            design: DesignKeys::default(),
            profiles: ProfileKeys::default(),
            output: RawOutput::default(),
        }
    }
}

/// Optional keys `--set` may add although the defaults leave them out.
const OPTIONAL_KEYS: [&str; 3] = [
    "title",
    "lubricant.temperature_c",
    "film.transition_reynolds",
];

impl BearingStudy {
    /// Parses (or takes the defaults), applies `--set`s (existing keys only) and validates.
    pub fn load(
        text: Option<&str>,
        source: &str,
        sets: &[(String, String)],
    ) -> Result<Self, InputError> {
        let study: BearingStudy = match text {
            Some(t) => parse(t, source)?,
            None => BearingStudy::default(),
        };
        let mut v = toml::Value::try_from(&study).map_err(|e| toml_error("study", e))?;
        for (key, value) in sets {
            if lookup(&v, key).is_none() && !OPTIONAL_KEYS.contains(&key.as_str()) {
                return Err(InputError::UnknownKey {
                    key: key.clone(),
                    hint: Some("see `gearwhirl keys --preset journal-bearing`".into()),
                });
            }
            set_path(&mut v, key, parse_set_value(value))?;
        }
        let text = toml::to_string(&v).map_err(|e| toml_error("study", e))?;
        let study: BearingStudy = parse(&text, "--set")?;
        study.validate()?;
        Ok(study)
    }

    /// Checks every key, naming the first one out of range.
    pub fn validate(&self) -> Result<(), InputError> {
        use crate::error::{require_non_negative, require_positive};
        if self.preset != PRESET {
            return Err(InputError::range("preset", &self.preset, PRESET));
        }
        let b = &self.bearing;
        require_positive("bearing.radius_m", b.radius_m)?;
        require_positive("bearing.length_to_diameter", b.length_to_diameter)?;
        require_positive("bearing.radial_clearance_m", b.radial_clearance_m)?;
        crate::error::require_finite("bearing.speed_rpm", b.speed_rpm)?;
        if b.speed_rpm == 0.0 {
            return Err(InputError::range("bearing.speed_rpm", 0.0, "!= 0"));
        }
        if !(b.eccentricity_ratio.is_finite() && (0.0..1.0).contains(&b.eccentricity_ratio)) {
            return Err(InputError::range(
                "bearing.eccentricity_ratio",
                b.eccentricity_ratio,
                "[0, 1)",
            ));
        }
        require_non_negative("bearing.load_n", b.load_n)?;
        crate::error::require_finite("bearing.load_angle_deg", b.load_angle_deg)?;
        crate::error::require_finite("bearing.displacement_angle_deg", b.displacement_angle_deg)?;
        if let Some(t) = self.lubricant.temperature_c {
            crate::model::bearing::lubricant::check_water_temperature(
                "lubricant.temperature_c",
                t,
            )?;
        } else {
            require_positive("lubricant.viscosity_pa_s", self.lubricant.viscosity_pa_s)?;
        }
        self.bearing()?
            .validate()
            .map_err(|e| rename(e, "bearing."))?;
        self.film_model()?;
        if (self.film.roughness_m > 0.0 || self.film.asperity)
            && self.bearing.cavitation == CavitationName::Jfo
        {
            return Err(InputError::invalid(
                "bearing.cavitation",
                "jfo supports a smooth film only: use half-sommerfeld, swift-stieber or \
                 raimondi-boyd with film.roughness_m > 0",
            ));
        }
        let bush = self.elastic_bush()?;
        if bush.model != BushModel::Rigid && self.bearing.cavitation == CavitationName::Jfo {
            return Err(InputError::invalid(
                "bush.model",
                "an elastic bush needs half-sommerfeld, swift-stieber or raimondi-boyd \
                 cavitation (jfo supports a rigid film only)",
            ));
        }
        self.grid().validate()?;
        self.settings().validate()?;
        for (k, e) in self.design.eccentricities.iter().enumerate() {
            if !(e.is_finite() && *e > 0.0 && *e < 1.0) {
                return Err(InputError::range(
                    format!("design.eccentricities[{k}]"),
                    e,
                    "(0, 1)",
                ));
            }
        }
        for (field, list) in [
            ("design.length_to_diameter", &self.design.length_to_diameter),
            (
                "profiles.length_to_diameter",
                &self.profiles.length_to_diameter,
            ),
        ] {
            for (k, v) in list.iter().enumerate() {
                require_positive(&format!("{field}[{k}]"), *v)?;
            }
        }
        if self.design.eccentricities.is_empty() != self.design.length_to_diameter.is_empty() {
            return Err(InputError::invalid(
                "design",
                "give both `eccentricities` and `length_to_diameter`, or neither",
            ));
        }
        self.formats()?;
        Ok(())
    }

    /// The viscosity in use \[Pa·s\].
    pub fn viscosity_pa_s(&self) -> f64 {
        match self.lubricant.temperature_c {
            Some(t) => crate::model::bearing::lubricant::vogel_water_viscosity_pa_s(t),
            None => self.lubricant.viscosity_pa_s,
        }
    }

    /// The film model of `[film]` and `lubricant.density_kg_per_m3`, validated (errors name
    /// the key).
    pub fn film_model(&self) -> Result<FilmModel, InputError> {
        use crate::error::{require_non_negative, require_positive};
        let f = &self.film;
        require_non_negative("film.roughness_m", f.roughness_m)?;
        require_positive(
            "lubricant.density_kg_per_m3",
            self.lubricant.density_kg_per_m3,
        )?;
        let roughness = if f.roughness_m > 0.0 {
            let (sj, sb) = match f.rough_surface {
                RoughSurface::Bush => (0.0, f.roughness_m),
                RoughSurface::Journal => (f.roughness_m, 0.0),
                RoughSurface::Both => {
                    let s = f.roughness_m / std::f64::consts::SQRT_2;
                    (s, s)
                }
            };
            Some(
                Roughness::new(sj, sb, f.peklenik, f.peklenik).map_err(|e| match e {
                    InputError::OutOfRange {
                        field,
                        value,
                        allowed,
                    } => InputError::OutOfRange {
                        field: if field.contains("peklenik") {
                            "film.peklenik".into()
                        } else {
                            "film.roughness_m".into()
                        },
                        value,
                        allowed,
                    },
                    other => other,
                })?,
            )
        } else {
            None
        };
        let model = match f.turbulence {
            TurbulenceName::Laminar => None,
            TurbulenceName::NgPan => Some(TurbulenceModel::NgPan),
            TurbulenceName::Constantinescu => Some(TurbulenceModel::Constantinescu),
            TurbulenceName::Hirs => Some(TurbulenceModel::Hirs),
        };
        if let Some(re_c) = f.transition_reynolds {
            require_positive("film.transition_reynolds", re_c)?;
            if model.is_none() {
                return Err(InputError::invalid(
                    "film.transition_reynolds",
                    "needs film.turbulence other than laminar",
                ));
            }
        }
        let turbulence = model.map(|m| Turbulence {
            model: m,
            laminar_below_transition: f.transition_reynolds,
        });
        let asperity = if f.asperity {
            if roughness.is_none() {
                return Err(InputError::invalid(
                    "film.asperity",
                    "asperity contact needs film.roughness_m > 0",
                ));
            }
            let a =
                AsperityContact::new(f.eta_beta_sigma, f.sigma_over_beta, f.composite_modulus_pa)
                    .map_err(|e| match e {
                    InputError::OutOfRange {
                        field,
                        value,
                        allowed,
                    } => InputError::OutOfRange {
                        field: field.replace("roughness.", "film."),
                        value,
                        allowed,
                    },
                    other => other,
                })?;
            Some(a)
        } else {
            None
        };
        let film = FilmModel {
            roughness,
            contact_factor: f.contact_factor,
            turbulence,
            density_kg_per_m3: self.lubricant.density_kg_per_m3,
            asperity,
        };
        film.validate()?;
        Ok(film)
    }

    /// The elastic bush of `[bush]`, validated (errors name the `bush.` key; the material is
    /// checked even when the model is `none`).
    pub fn elastic_bush(&self) -> Result<ElasticBush, InputError> {
        let k = &self.bush;
        let bush = ElasticBush {
            model: k.model.model(),
            material: BushMaterial {
                modulus_pa: k.modulus_pa,
                poisson: k.poisson,
                thickness_m: k.thickness_m,
            },
            coupling: CouplingSettings {
                scheme: k.relaxation_scheme.scheme(),
                relaxation: k.relaxation,
                tolerance: k.tolerance,
                max_iterations: k.max_iterations,
            },
        };
        bush.material.validate()?;
        bush.coupling
            .validate()
            .map_err(|e| e.renamed("bush.coupling.", "bush."))?;
        Ok(bush)
    }

    /// The bearing at L/D = `length_to_diameter`.
    pub fn bearing_with(&self, length_to_diameter: f64) -> JournalBearing {
        let b = &self.bearing;
        JournalBearing {
            radius_m: b.radius_m,
            length_m: 2.0 * b.radius_m * length_to_diameter,
            radial_clearance_m: b.radial_clearance_m,
            viscosity_pa_s: self.viscosity_pa_s(),
            grooves: b
                .grooves
                .iter()
                .map(|g| AxialGroove {
                    center_rad: g.center_deg.to_radians(),
                    width_rad: g.width_deg.to_radians(),
                    length_fraction: g.length_fraction,
                    supply_pressure_pa: g.supply_pressure_pa,
                })
                .collect(),
        }
    }

    /// The bearing of the study.
    pub fn bearing(&self) -> Result<JournalBearing, InputError> {
        Ok(self.bearing_with(self.bearing.length_to_diameter))
    }

    /// The grid.
    pub fn grid(&self) -> GridSpec {
        GridSpec {
            n_circumferential: self.grid.n_circumferential,
            n_axial: self.grid.n_axial,
            adapt_to_eccentricity: self.grid.adapt_to_eccentricity,
        }
    }

    /// The solver settings.
    pub fn settings(&self) -> SolverSettings {
        SolverSettings {
            tolerance: self.solver.tolerance,
            max_iterations: self.solver.max_iterations,
            ..SolverSettings::default()
        }
    }

    /// The signed journal speed \[rad/s\].
    pub fn omega_rad_s(&self) -> f64 {
        self.bearing.speed_rpm * std::f64::consts::TAU / 60.0
    }

    /// The figure formats.
    pub fn formats(&self) -> Result<Vec<FigureFormat>, InputError> {
        self.output.figure_formats()
    }

    /// Every key with its default, as TOML.
    pub fn keys() -> String {
        toml::to_string(&BearingStudy::default()).unwrap_or_default()
    }
}

/// Parses a study, naming the dotted key of a bad value (e.g. an unknown model name) when the
/// parser points at one.
fn parse(text: &str, source: &str) -> Result<BearingStudy, InputError> {
    toml::from_str(text).map_err(|e| match e.span().and_then(|s| key_at(text, s.start)) {
        Some(key) => toml_error(&format!("{source}: {key}"), e.message()),
        None => toml_error(source, e),
    })
}

/// The dotted key whose value starts at byte `offset` of `text`: the last `[table]` header
/// before it and the key of its line (`None` when the line holds no `key = value`).
fn key_at(text: &str, offset: usize) -> Option<String> {
    let head = text.get(..offset)?;
    let line_start = head.rfind('\n').map(|k| k + 1).unwrap_or(0);
    let key = head[line_start..].split_once('=')?.0.trim();
    if key.is_empty() {
        return None;
    }
    let table = head[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    })
}

/// Prefixes the field of a geometry error with the study table.
fn rename(e: InputError, prefix: &str) -> InputError {
    match e {
        InputError::OutOfRange {
            field,
            value,
            allowed,
        } if !field.starts_with(prefix) => InputError::OutOfRange {
            field: format!("{prefix}{field}"),
            value,
            allowed,
        },
        other => other,
    }
}
