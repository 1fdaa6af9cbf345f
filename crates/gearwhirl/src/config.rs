//! Study files: serde structs 1:1 with the TOML, then validated into [`Study`].
//!
//! A study file names a preset and overrides what it needs:
//!
//! ```toml
//! preset = "water-gear-rotor"
//! [parameters]            # dimensional, SI units in the key names (all optional)
//! radial_clearance_m = 1.0e-4
//! [model]
//! speed_ratio = 1.0       # s = ω/ω_n
//! [integration]
//! transient_revolutions = 800
//! [[analysis]]
//! kind = "bifurcation"
//! param = "s"
//! from = 0.1
//! to = 6.1
//! steps = 601
//! ```
//!
//! Every table denies unknown keys. Validation happens once, here, with an error that names
//! the field, the value and the allowed range ([`InputError`]); kernels carry no checks.

use crate::analysis::bifurcation::Continuation;
use crate::analysis::equilibrium::{static_equilibrium, NewtonSettings};
use crate::analysis::lyapunov::{BenettinSettings, EarlyStop};
use crate::analysis::response::ResponseSettings;
use crate::error::{
    require_count_in, require_finite, require_in_closed, require_positive_at_most, InputError,
};
use crate::integrate::rk4::Rk4Mode;
use crate::limits::*;
use crate::model::bearing::finite_film::FiniteFilmSettings;
use crate::model::bearing::turbulence::{Turbulence, TurbulenceModel};
use crate::model::bearing::FilmLaw;
use crate::model::water_gear_rotor::{
    AsperitySettings, BushModel, BushSettings, FilmSettings, LineOfAction, MeshStiffness,
    NaturalFrequency, Options, Parameters, RoughFilmSettings, Torsion, WaterGearRotor, STATES,
};
use crate::model::water_gear_rotor_extended::{
    ExtendedVariants, PinionRotor, RotorLayout, TwoStationRotor, WaterGearRotorExtended,
    EXTENDED_STATES, EXTENDED_STATE_NAMES, PINION_STATES, TWO_STATION_STATES,
};
use crate::model::RotorModel;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Names of the presets this version knows.
pub const PRESETS: [&str; 1] = ["water-gear-rotor"];

/// A study file as written (before validation).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawStudy {
    /// Model preset: `water-gear-rotor` (seed 000).
    pub preset: String,
    /// Optional title used in figures and the manifest.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub title: Option<String>,
    /// Dimensional parameters (SI).
    #[serde(default)]
    pub parameters: Parameters,
    /// Model options and the operating point.
    #[serde(default)]
    pub model: RawModel,
    /// Level-1 film settings.
    #[serde(default)]
    pub film: RawFilm,
    /// Initial state overrides, by state name (`x_b`, `y_j`, `dq`, …), in units of C.
    #[serde(default)]
    pub initial: BTreeMap<String, f64>,
    /// Integration settings.
    #[serde(default)]
    pub integration: RawIntegration,
    /// Output settings.
    #[serde(default)]
    pub output: RawOutput,
    /// Analyses run by `gearwhirl run`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub analysis: Vec<RawAnalysis>,
}

/// Film law names in study files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FilmLawName {
    /// Capone short-bearing closed form (default).
    ShortCapone,
    /// Polar π-film short bearing.
    ShortPiFilm,
    /// Long bearing, π-film.
    LongPiFilm,
    /// Level 1: short-bearing average Reynolds quadrature (flow factors, contact factor,
    /// shear flow, local turbulence, asperity contact), settings in `[film]`.
    #[serde(rename = "level-1")]
    Level1,
    /// Level 2: Level 1 plus the quasi-static elastic bush (`film.bush_*`).
    #[serde(rename = "level-2")]
    Level2,
    /// The finite-length Reynolds solver, tabulated over (ε, α); settings in `[film]`.
    Finite,
}

/// The `[film]` table: settings of the Level-1 film law (`model.film_law = "level-1"`),
/// ignored by the Level-0 closed forms. Defaults: spec §11.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawFilm {
    /// Midpoint-rule points of the circumferential quadrature (≥ 32; spec: 120–180).
    pub quadrature_points: usize,
    /// rms roughness of the journal σ₁ \[m\]; 0 with `bush_rms_m = 0` gives a smooth film.
    pub journal_rms_m: f64,
    /// rms roughness of the bush σ₂ \[m\] (the stationary surface).
    pub bush_rms_m: f64,
    /// Peklenik number of the journal roughness γ₁, in [1/9, 9] (1: isotropic).
    pub journal_peklenik: f64,
    /// Peklenik number of the bush roughness γ₂, in [1/9, 9].
    pub bush_peklenik: f64,
    /// Contact factor: `wu-zheng` (default) or `mean-gap` (Patir–Cheng).
    pub contact_factor: crate::model::bearing::mixed::ContactFactor,
    /// Greenwood–Tripp asperity contact on (default) or off.
    pub asperity: bool,
    /// ηβσ of the asperity model (0.03–0.06 typical).
    pub eta_beta_sigma: f64,
    /// σ/β of the asperity model (10⁻⁴–10⁻² typical).
    pub sigma_over_beta: f64,
    /// Composite modulus E′ \[Pa\], 1/E′ = (1−ν₁²)/E₁ + (1−ν₂²)/E₂.
    pub composite_modulus_pa: f64,
    /// Cavitation model of the finite film (`model.film_law = "finite"`):
    /// `half-sommerfeld`, `swift-stieber` (default) or `raimondi-boyd`.
    pub finite_cavitation: crate::model::bearing::finite::study::CavitationName,
    /// Circumferential nodes of each static solve of the finite-film table.
    pub finite_n_circumferential: usize,
    /// Axial intervals (half length) of each static solve of the table.
    pub finite_n_axial: usize,
    /// Eccentricity nodes of the table (≥ 8).
    pub table_eccentricities: usize,
    /// Film-action direction nodes of the table (≥ 16).
    pub table_directions: usize,
    /// Largest tabulated eccentricity (a run beyond it stops, reported as out of range).
    pub table_max_eccentricity: f64,
    /// Level-2 bush compliance: `winkler` (default) or `influence` (finite-element annulus).
    pub bush_model: BushModelName,
    /// Bush Young's modulus E \[Pa\].
    pub bush_modulus_pa: f64,
    /// Bush Poisson ratio ν, in (−1, 0.5).
    pub bush_poisson: f64,
    /// Bush wall thickness t \[m\].
    pub bush_thickness_m: f64,
    /// Relaxation of the p ↔ δ sweeps, in (0, 1].
    pub bush_relaxation: f64,
    /// Most p ↔ δ sweeps per force evaluation.
    pub bush_max_sweeps: usize,
    /// Relative tolerance of the p ↔ δ iteration (not reached: the run stops).
    pub bush_tolerance: f64,
}

/// Bush compliance model names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BushModelName {
    /// Winkler / constrained column.
    Winkler,
    /// Finite-element influence coefficients.
    Influence,
}

impl Default for RawFilm {
    fn default() -> Self {
        let f = FilmSettings::default();
        let r = f.rough.unwrap_or_default();
        let a = r.asperity.expect("default asperity settings");
        RawFilm {
            quadrature_points: f.quadrature_points,
            journal_rms_m: r.journal_rms_m,
            bush_rms_m: r.bush_rms_m,
            journal_peklenik: r.journal_peklenik,
            bush_peklenik: r.bush_peklenik,
            contact_factor: r.contact_factor,
            asperity: true,
            eta_beta_sigma: a.eta_beta_sigma,
            sigma_over_beta: a.sigma_over_beta,
            composite_modulus_pa: a.composite_modulus_pa,
            finite_cavitation: crate::model::bearing::finite::study::CavitationName::SwiftStieber,
            finite_n_circumferential: f.finite.n_circumferential,
            finite_n_axial: f.finite.n_axial,
            table_eccentricities: f.finite.table_eccentricities,
            table_directions: f.finite.table_directions,
            table_max_eccentricity: f.finite.max_eccentricity,
            bush_model: BushModelName::Winkler,
            bush_modulus_pa: f.bush.modulus_pa,
            bush_poisson: f.bush.poisson,
            bush_thickness_m: f.bush.thickness_m,
            bush_relaxation: f.bush.relaxation,
            bush_max_sweeps: f.bush.max_sweeps,
            bush_tolerance: f.bush.tolerance,
        }
    }
}

impl RawFilm {
    /// The model's film settings.
    pub fn settings(&self) -> FilmSettings {
        let smooth = self.journal_rms_m == 0.0 && self.bush_rms_m == 0.0;
        FilmSettings {
            quadrature_points: self.quadrature_points,
            rough: (!smooth).then_some(RoughFilmSettings {
                journal_rms_m: self.journal_rms_m,
                bush_rms_m: self.bush_rms_m,
                journal_peklenik: self.journal_peklenik,
                bush_peklenik: self.bush_peklenik,
                contact_factor: self.contact_factor,
                asperity: self.asperity.then_some(AsperitySettings {
                    eta_beta_sigma: self.eta_beta_sigma,
                    sigma_over_beta: self.sigma_over_beta,
                    composite_modulus_pa: self.composite_modulus_pa,
                }),
            }),
            finite: FiniteFilmSettings {
                cavitation: self.finite_cavitation.model(),
                n_circumferential: self.finite_n_circumferential,
                n_axial: self.finite_n_axial,
                table_eccentricities: self.table_eccentricities,
                table_directions: self.table_directions,
                max_eccentricity: self.table_max_eccentricity,
            },
            bush: BushSettings {
                model: match self.bush_model {
                    BushModelName::Winkler => BushModel::Winkler,
                    BushModelName::Influence => BushModel::Influence,
                },
                modulus_pa: self.bush_modulus_pa,
                poisson: self.bush_poisson,
                thickness_m: self.bush_thickness_m,
                relaxation: self.bush_relaxation,
                max_sweeps: self.bush_max_sweeps,
                tolerance: self.bush_tolerance,
            },
        }
    }
}

/// Turbulence model names in study files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TurbulenceName {
    /// No turbulence correction (k = 12).
    Laminar,
    /// Ng–Pan (Taylor–Dowson fit), default.
    NgPan,
    /// Constantinescu.
    Constantinescu,
    /// Hirs bulk flow.
    Hirs,
}

/// The turbulence model a name selects (at every Reynolds number).
pub fn turbulence_model(name: TurbulenceName) -> Turbulence {
    Turbulence::new(match name {
        TurbulenceName::Laminar => TurbulenceModel::Laminar,
        TurbulenceName::NgPan => TurbulenceModel::NgPan,
        TurbulenceName::Constantinescu => TurbulenceModel::Constantinescu,
        TurbulenceName::Hirs => TurbulenceModel::Hirs,
    })
}

/// Torsion variant names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TorsionName {
    /// q is a degree of freedom (default).
    Dynamic,
    /// Variant V1: q frozen at the static wind-up.
    Frozen,
}

/// Line-of-action names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LineOfActionName {
    /// n = (1, 0) (default).
    Horizontal,
    /// n = (0, 1).
    Vertical,
    /// n = (cos α, sin α), α = `pressure_angle_deg`.
    PressureAngle,
}

/// Mesh-stiffness form names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MeshStiffnessName {
    /// k_m0 [1 + ε_m cos z_p τ] (default).
    Sinusoidal,
    /// Rectangular single/double-tooth wave with `contact_ratio`.
    Rectangular,
}

/// Natural-frequency definitions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NaturalFrequencyName {
    /// ω_n = √(k/m_r) (default).
    Shaft,
    /// ω_n = √(k_s1/m_b).
    Suspension,
}

/// Integration method names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MethodName {
    /// RK4 with automatic sub-steps by step doubling (default).
    Rk4Substep,
    /// Plain fixed-step RK4 (the paper's method) with a sparse error probe.
    Rk4Plain,
}

/// The `[model]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawModel {
    /// Speed ratio s = ω/ω_n [-].
    pub speed_ratio: f64,
    /// Film force law.
    pub film_law: FilmLawName,
    /// Turbulence model.
    pub turbulence: TurbulenceName,
    /// If set, the flow is laminar below this mean Reynolds number (e.g. Taylor's
    /// 41.3√(R/C) ≈ 924 for R/C = 500).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transition_reynolds: Option<f64>,
    /// Torsion variant.
    pub torsion: TorsionName,
    /// Mesh line of action.
    pub line_of_action: LineOfActionName,
    /// Pressure angle for `line_of_action = "pressure-angle"` \[deg\].
    pub pressure_angle_deg: f64,
    /// Mesh-stiffness form.
    pub mesh_stiffness: MeshStiffnessName,
    /// Contact ratio for the rectangular mesh-stiffness form, in (1, 2).
    pub contact_ratio: f64,
    /// Backlash dead zone on (default) or off (linear mesh).
    pub backlash: bool,
    /// Definition of ω_n.
    pub natural_frequency: NaturalFrequencyName,
    /// Film eccentricity ratio at which a run is stopped as diverged (film closed); not used by
    /// `film_law = "level-2"`, whose soft bush may let the journal pass ε = 1 (the film reports
    /// where it closes).
    pub eccentricity_limit: f64,
    /// Variant V2: `on-disc` (default, the pinion is the rotor disc) or `separate` (a pinion
    /// body joined to the disc by `pinion_joint_*`).
    pub pinion: PinionName,
    /// Variant V3: `symmetric` (default, one bearing station simulated) or `two` (two housings,
    /// the second with the `housing2_*` / `suspension2_*` parameters).
    pub stations: StationsName,
    /// Initial state: `spec` (spec §11: y_b = −0.1, y_j = −0.4, y_r = −0.45, all else 0) or
    /// `static-equilibrium` (Newton on the gravity + preload balance with the spinning film).
    /// `[initial]` overrides apply on top of either.
    pub start: StartName,
}

/// Initial-state choices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StartName {
    /// The spec §11 state (default).
    Spec,
    /// The static equilibrium (Newton iteration).
    StaticEquilibrium,
}

/// Pinion variants (V2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PinionName {
    /// The pinion is part of the rotor disc (default).
    OnDisc,
    /// Variant V2: a separate pinion body.
    Separate,
}

/// Bearing-station variants (V3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StationsName {
    /// Symmetric rotor, one station simulated (default).
    Symmetric,
    /// Variant V3: two housings with their own suspensions.
    Two,
}

impl Default for RawModel {
    fn default() -> Self {
        RawModel {
            speed_ratio: 1.0,
            film_law: FilmLawName::ShortCapone,
            turbulence: TurbulenceName::NgPan,
            transition_reynolds: None,
            torsion: TorsionName::Dynamic,
            line_of_action: LineOfActionName::Horizontal,
            pressure_angle_deg: 20.0,
            mesh_stiffness: MeshStiffnessName::Sinusoidal,
            contact_ratio: 1.6,
            backlash: true,
            natural_frequency: NaturalFrequencyName::Shaft,
            eccentricity_limit: 0.9999,
            pinion: PinionName::OnDisc,
            stations: StationsName::Symmetric,
            start: StartName::Spec,
        }
    }
}

/// The `[integration]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawIntegration {
    /// `rk4-substep` (default) or `rk4-plain`.
    pub method: MethodName,
    /// Output steps per revolution; 600 gives the paper's Δτ = π/300.
    pub steps_per_revolution: u32,
    /// Revolutions discarded as transient (paper: 800).
    pub transient_revolutions: u32,
    /// Revolutions recorded (paper: 100, i.e. 60 000 samples).
    pub recorded_revolutions: u32,
    /// Local-error tolerance of the step-doubling estimate (units of C), also the level above
    /// which a plain-RK4 run is flagged unreliable.
    pub tolerance: f64,
    /// Largest number of sub-steps per output step.
    pub max_substeps: u32,
    /// Plain RK4: measure the local error every this many steps (0 = never).
    pub probe_interval: u32,
    /// Stop as diverged when any |state| exceeds this (units of C).
    pub divergence_bound: f64,
    /// Per-point largest exponent of sweeps and maps (`--mle`): revolutions from the end of
    /// the run, renormalised once per revolution, before measuring (aligns the separation).
    pub lyapunov_transient_revolutions: u32,
    /// Per-point exponent: revolutions measured at most. A torus (exponent zero) uses all of
    /// them; the run stops earlier once the sign is 3 standard errors clear of zero.
    pub lyapunov_revolutions: u32,
    /// Per-point exponent: revolutions measured before the first sign check.
    pub lyapunov_min_revolutions: u32,
}

impl Default for RawIntegration {
    fn default() -> Self {
        RawIntegration {
            method: MethodName::Rk4Substep,
            steps_per_revolution: 600,
            transient_revolutions: 800,
            recorded_revolutions: 100,
            tolerance: 1e-6,
            max_substeps: 4096,
            probe_interval: 64,
            divergence_bound: 1.0e3,
            lyapunov_transient_revolutions: 10,
            lyapunov_revolutions: 400,
            lyapunov_min_revolutions: 100,
        }
    }
}

/// The `[output]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RawOutput {
    /// Figure formats: any of `png`, `svg`.
    pub formats: Vec<String>,
    /// Decimation of recorded time series (1 = every output step).
    pub series_every: u32,
}

impl RawOutput {
    /// The figure formats, or bad input naming `output.formats`.
    pub fn figure_formats(&self) -> Result<Vec<FigureFormat>, InputError> {
        self.formats
            .iter()
            .map(|f| match f.as_str() {
                "png" => Ok(FigureFormat::Png),
                "svg" => Ok(FigureFormat::Svg),
                other => Err(InputError::range("output.formats", other, "png or svg")),
            })
            .collect()
    }
}

impl Default for RawOutput {
    fn default() -> Self {
        RawOutput {
            formats: vec!["png".into(), "svg".into()],
            series_every: 1,
        }
    }
}

/// One `[[analysis]]` entry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum RawAnalysis {
    /// A bifurcation diagram over one parameter.
    Bifurcation {
        /// File-name stem (default `bifurcation-<param>`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// Swept parameter (see [`sweep_parameter_help`]).
        param: String,
        /// First value.
        from: f64,
        /// Last value.
        to: f64,
        /// Number of values (≥ 1).
        steps: usize,
        /// `none` (default), `forward`, `backward` or `both`.
        #[serde(default = "default_continuation")]
        continuation: Continuation,
        /// Plotted section signals (default x_b, x_g, x_r).
        #[serde(default = "default_signals")]
        signals: Vec<String>,
        /// Also compute the largest Lyapunov exponent of every point (doubles the cost),
        /// which separates quasi-periodic from chaotic points in the classification.
        #[serde(default)]
        mle: bool,
        /// Also the spectrum cascade (waterfall) of this state over the sweep: each point is run
        /// once more from its final state, recording the signal (adds one run per point).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        waterfall: Option<String>,
    },
    /// Orbit and Poincaré panels at a list of parameter values.
    Orbits {
        /// File-name stem (default `orbits-<param>`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// Parameter (default `s`).
        #[serde(default = "default_param")]
        param: String,
        /// Values.
        values: Vec<f64>,
        /// Revolutions of orbit drawn (the last ones recorded; default 20).
        #[serde(default = "default_orbit_revs")]
        revolutions_shown: u32,
    },
    /// A two-parameter map: the response class (and largest Lyapunov exponent) on a grid over
    /// two parameters, e.g. the speed ratio and the damping ratio.
    Map {
        /// File-name stem (default `map-<x>-<y>`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// First (horizontal) parameter.
        x: String,
        /// Its first value.
        x_from: f64,
        /// Its last value.
        x_to: f64,
        /// Its number of values.
        x_steps: usize,
        /// Second (vertical) parameter.
        y: String,
        /// Its first value.
        y_from: f64,
        /// Its last value.
        y_to: f64,
        /// Its number of values.
        y_steps: usize,
        /// Compute the MLE per cell (default true: it separates quasi-periodic from chaotic).
        #[serde(default = "default_true")]
        mle: bool,
    },
    /// A hyperplane Poincaré section (`signal = value`, crossed in `direction`) by DOPRI5 at the
    /// study's operating point, after `integration.transient_revolutions`, for up to
    /// `integration.recorded_revolutions` or `points` crossings.
    Section {
        /// File-name stem (default `section-<signal>`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// The state whose level defines the plane.
        signal: String,
        /// The level (units of C, or C per unit τ for velocities).
        value: f64,
        /// `rising` (default), `falling` or `either`.
        #[serde(default = "default_direction")]
        direction: String,
        /// Two state names plotted against each other at the crossings (default x_b, dx_b).
        #[serde(default = "default_section_plot")]
        plot: Vec<String>,
        /// Largest number of crossings recorded (default 500).
        #[serde(default = "default_section_points")]
        points: usize,
        /// DOPRI5 relative tolerance (default 1e-9).
        #[serde(default = "default_rtol")]
        rtol: f64,
        /// DOPRI5 absolute tolerance (default 1e-11).
        #[serde(default = "default_atol")]
        atol: f64,
    },
    /// The chaos diagnostics at the study's operating point (seed-000 Figs. 7–9 analogue):
    /// orbits, Poincaré points, spectra, and for each signal the correlation dimension D₂ (with
    /// its log C–log r curve and local slopes) and the largest Lyapunov exponent from the series
    /// (Rosenstein), plus the model's exponent from the equations (Benettin).
    Diagnostics {
        /// File-name stem (default `diagnostics`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// Signals (default x_b, x_g, x_r: the bearing, gear and rotor centres).
        #[serde(default = "default_signals")]
        signals: Vec<String>,
        /// Embedding dimension of D₂ and Rosenstein (default 4).
        #[serde(default = "default_embedding")]
        embedding: usize,
        /// Delay in samples (default: automatic, per signal).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        delay: Option<usize>,
        /// Optionally repeat the diagnostics at several values of a parameter (e.g.
        /// `param = "xi_r"`, `values = [0.02, 0.1, 0.3]`: the chosen damping ratios).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        param: Option<String>,
        /// The values of `param`.
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        values: Vec<f64>,
    },
    /// Time series, section and spectra at the study's operating point.
    Simulate {
        /// File-name stem (default `simulate`).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        name: Option<String>,
        /// Signals of the spectra (default x_b, x_g, x_r).
        #[serde(default = "default_signals")]
        signals: Vec<String>,
    },
}

fn default_continuation() -> Continuation {
    Continuation::None
}
fn default_signals() -> Vec<String> {
    vec!["x_b".into(), "x_g".into(), "x_r".into()]
}
fn default_true() -> bool {
    true
}
fn default_embedding() -> usize {
    4
}
fn default_direction() -> String {
    "rising".into()
}
fn default_section_plot() -> Vec<String> {
    vec!["x_b".into(), "dx_b".into()]
}
fn default_section_points() -> usize {
    500
}
fn default_rtol() -> f64 {
    1e-9
}
fn default_atol() -> f64 {
    1e-11
}
fn default_param() -> String {
    "s".into()
}
fn default_orbit_revs() -> u32 {
    20
}

/// Figure formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureFormat {
    /// PNG raster.
    Png,
    /// SVG vector.
    Svg,
}

/// A validated analysis.
#[derive(Debug, Clone, PartialEq)]
pub enum Analysis {
    /// Bifurcation diagram.
    Bifurcation {
        /// File stem.
        name: String,
        /// Canonical parameter.
        param: SweepParameter,
        /// Sweep values.
        values: Vec<f64>,
        /// Continuation.
        continuation: Continuation,
        /// Section signals (state names).
        signals: Vec<String>,
        /// Compute the MLE per point.
        mle: bool,
        /// The state whose spectrum cascade is drawn, if any.
        waterfall: Option<String>,
    },
    /// Orbit/Poincaré panels.
    Orbits {
        /// File stem.
        name: String,
        /// Canonical parameter.
        param: SweepParameter,
        /// Values.
        values: Vec<f64>,
        /// Revolutions of orbit drawn.
        revolutions_shown: u32,
    },
    /// Hyperplane section by DOPRI5.
    Section {
        /// File stem.
        name: String,
        /// Plane signal (state name).
        signal: String,
        /// Plane level.
        value: f64,
        /// Crossing direction.
        direction: crate::integrate::events::Direction,
        /// Plotted pair (state names).
        plot: [String; 2],
        /// Largest number of crossings.
        points: usize,
        /// DOPRI5 settings.
        dopri: crate::integrate::dopri::DopriConfig,
    },
    /// Two-parameter map.
    Map {
        /// File stem.
        name: String,
        /// Horizontal parameter and its values.
        x: (SweepParameter, Vec<f64>),
        /// Vertical parameter and its values.
        y: (SweepParameter, Vec<f64>),
        /// Compute the MLE per cell.
        mle: bool,
    },
    /// Chaos diagnostics.
    Diagnostics {
        /// File stem.
        name: String,
        /// Signals (state names).
        signals: Vec<String>,
        /// Embedding dimension.
        embedding: usize,
        /// Fixed delay, or automatic.
        delay: Option<usize>,
        /// Parameter values to repeat the diagnostics at (empty: the study's point only).
        at: Option<(SweepParameter, Vec<f64>)>,
    },
    /// Time series + section + spectra.
    Simulate {
        /// File stem.
        name: String,
        /// Spectrum signals (state names).
        signals: Vec<String>,
    },
}

/// A validated study: everything needed to build models and run analyses.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// The raw form (echoed into manifests; used to derive sweep points).
    pub raw: RawStudy,
    /// Dimensional parameters.
    pub parameters: Parameters,
    /// Model options.
    pub options: Options,
    /// Speed ratio of the operating point.
    pub speed_ratio: f64,
    /// Variants V2/V3 (they select the state layout, [`Study::layout`]).
    pub variants: ExtendedVariants,
    /// Initial-state overrides by state name.
    pub initial: Vec<(String, f64)>,
    /// Integration and recording settings.
    pub response: ResponseSettings,
    /// Local-error tolerance (also the reliability level of plain runs).
    pub tolerance: f64,
    /// Figure formats.
    pub formats: Vec<FigureFormat>,
    /// Analyses for `gearwhirl run`.
    pub analyses: Vec<Analysis>,
    /// Settings of the per-point largest exponent of sweeps and maps (`--mle`).
    pub point_lyapunov: BenettinSettings,
}

/// Standard errors that decide the sign of a sweep point's exponent, both for the sequential
/// stop of its estimate and for the classification
/// ([`crate::analysis::classify::ClassifySettings::significance`]).
pub const POINT_LYAPUNOV_SIGNIFICANCE: f64 = 3.0;

/// A sweepable parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum SweepParameter {
    /// Speed ratio s.
    SpeedRatio,
    /// A damping ratio ξ_i = c_i/(2 m_r ω_n) of body `r`, `b`, `j` or `g`.
    DampingRatio(char),
    /// Any numeric key of the study, as a dotted path (`parameters.unbalance_m`).
    Path(String),
}

impl SweepParameter {
    /// Parses a parameter name: `s`/`speed_ratio`, `xi_r`/`damping_ratio`, `xi_b`, `xi_j`,
    /// `xi_g`, a `[parameters]` key, or a dotted path.
    pub fn parse(name: &str) -> Result<SweepParameter, InputError> {
        let p = match name {
            "s" | "speed_ratio" | "model.speed_ratio" => SweepParameter::SpeedRatio,
            "xi" | "xi_r" | "damping_ratio" => SweepParameter::DampingRatio('r'),
            "xi_b" => SweepParameter::DampingRatio('b'),
            "xi_j" => SweepParameter::DampingRatio('j'),
            "xi_g" => SweepParameter::DampingRatio('g'),
            "xi_m" => SweepParameter::DampingRatio('m'),
            other => {
                let path = if other.contains('.') {
                    other.to_string()
                } else {
                    format!("parameters.{other}")
                };
                // Check that the path names an existing numeric key.
                let v = toml::Value::try_from(RawStudy::minimal()).expect("serialisable");
                match lookup(&v, &path) {
                    Some(toml::Value::Float(_)) | Some(toml::Value::Integer(_)) => {}
                    _ => {
                        return Err(InputError::UnknownKey {
                            key: name.to_string(),
                            hint: Some(sweep_parameter_help().into()),
                        })
                    }
                }
                SweepParameter::Path(path)
            }
        };
        Ok(p)
    }

    /// Axis label with symbol and unit.
    pub fn label(&self) -> String {
        match self {
            SweepParameter::SpeedRatio => "speed ratio s = ω/ω_n".into(),
            SweepParameter::DampingRatio(c) => format!("damping ratio ξ_{c}"),
            SweepParameter::Path(p) => p.rsplit('.').next().unwrap_or(p).to_string(),
        }
    }

    /// Short name for file names.
    pub fn short(&self) -> String {
        match self {
            SweepParameter::SpeedRatio => "s".into(),
            SweepParameter::DampingRatio(c) => format!("xi_{c}"),
            SweepParameter::Path(p) => p.rsplit('.').next().unwrap_or(p).to_string(),
        }
    }
}

/// What a sweep parameter may be.
pub fn sweep_parameter_help() -> &'static str {
    "a parameter is `s` (speed ratio), `xi_r` (= damping_ratio), `xi_b`, `xi_j`, `xi_g`, `xi_m`, a \
     [parameters] key such as `unbalance_m`, or a dotted path such as `model.contact_ratio`"
}

pub(crate) fn lookup<'a>(v: &'a toml::Value, path: &str) -> Option<&'a toml::Value> {
    let mut cur = v;
    for part in path.split('.') {
        cur = cur.as_table()?.get(part)?;
    }
    Some(cur)
}

pub(crate) fn set_path(
    v: &mut toml::Value,
    path: &str,
    value: toml::Value,
) -> Result<(), InputError> {
    let parts: Vec<&str> = path.split('.').collect();
    let mut cur = v;
    for (k, part) in parts.iter().enumerate() {
        let table = cur.as_table_mut().ok_or_else(|| InputError::UnknownKey {
            key: path.to_string(),
            hint: Some(format!("`{}` is not a table", parts[..k].join("."))),
        })?;
        if k + 1 == parts.len() {
            table.insert(part.to_string(), value);
            return Ok(());
        }
        cur = table
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(Default::default()));
    }
    Ok(())
}

/// Parses the value of a `--set key=value`: a TOML value if it parses as one, else a string.
pub fn parse_set_value(text: &str) -> toml::Value {
    let doc = format!("v = {text}");
    match doc.parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(text.into())),
        Err(_) => toml::Value::String(text.to_string()),
    }
}

pub(crate) fn toml_error(context: &str, e: impl std::fmt::Display) -> InputError {
    InputError::invalid(context, e.to_string().trim().replace('\n', " "))
}

impl RawStudy {
    /// The smallest valid study: the default preset with every default.
    pub fn minimal() -> RawStudy {
        RawStudy {
            preset: PRESETS[0].into(),
            title: None,
            parameters: Parameters::default(),
            model: RawModel::default(),
            film: RawFilm::default(),
            initial: BTreeMap::new(),
            integration: RawIntegration::default(),
            output: RawOutput::default(),
            analysis: Vec::new(),
        }
    }

    /// Parses a study from TOML text.
    pub fn from_toml(text: &str, source: &str) -> Result<RawStudy, InputError> {
        toml::from_str(text).map_err(|e| toml_error(source, e))
    }

    /// Applies `--set key=value` overrides (dotted keys; unknown keys are errors).
    pub fn with_sets(&self, sets: &[(String, String)]) -> Result<RawStudy, InputError> {
        if sets.is_empty() {
            return Ok(self.clone());
        }
        let mut v = toml::Value::try_from(self).map_err(|e| toml_error("study", e))?;
        for (key, text) in sets {
            if key.is_empty() {
                return Err(InputError::invalid("--set", "empty key"));
            }
            // Only existing keys may be set, except for optional ones and initial-state names.
            let exists = lookup(&v, key).is_some();
            let optional = matches!(
                key.as_str(),
                "title" | "model.transition_reynolds" | "parameters.water_temperature_c"
            ) || key
                .strip_prefix("initial.")
                .is_some_and(|n| EXTENDED_STATE_NAMES.contains(&n));
            if !exists && !optional {
                return Err(InputError::UnknownKey {
                    key: key.clone(),
                    hint: Some(
                        "see `gearwhirl keys` or the study-file reference in the README".into(),
                    ),
                });
            }
            set_path(&mut v, key, parse_set_value(text))?;
        }
        let text = toml::to_string(&v).map_err(|e| toml_error("study", e))?;
        toml::from_str(&text).map_err(|e| toml_error("--set", e))
    }

    /// The study with a sweep parameter set to `value`.
    pub fn with_parameter(
        &self,
        param: &SweepParameter,
        value: f64,
    ) -> Result<RawStudy, InputError> {
        let mut r = self.clone();
        match param {
            SweepParameter::SpeedRatio => r.model.speed_ratio = value,
            SweepParameter::DampingRatio(body) => {
                require_in_closed(
                    format_args!("xi_{body} (damping ratio)"),
                    value,
                    0.0,
                    MAX_DAMPING_RATIO,
                )?;
                let which = match r.model.natural_frequency {
                    NaturalFrequencyName::Shaft => NaturalFrequency::Shaft,
                    NaturalFrequencyName::Suspension => NaturalFrequency::Suspension,
                };
                r.parameters = r.parameters.with_damping_ratio(which, *body, value);
            }
            SweepParameter::Path(path) => {
                let mut v = toml::Value::try_from(&r).map_err(|e| toml_error("study", e))?;
                let current = lookup(&v, path).cloned();
                let new = match current {
                    Some(toml::Value::Integer(_)) if value.fract() == 0.0 => {
                        toml::Value::Integer(value as i64)
                    }
                    _ => toml::Value::Float(value),
                };
                set_path(&mut v, path, new)?;
                let text = toml::to_string(&v).map_err(|e| toml_error("study", e))?;
                r = toml::from_str(&text).map_err(|e| toml_error(path, e))?;
            }
        }
        Ok(r)
    }

    /// Validates into a [`Study`].
    pub fn validate(&self) -> Result<Study, InputError> {
        if !PRESETS.contains(&self.preset.as_str()) {
            return Err(InputError::invalid(
                "preset",
                format!(
                    "unknown preset `{}`; known presets: {}",
                    self.preset,
                    PRESETS.join(", ")
                ),
            ));
        }
        self.parameters.validate("parameters.")?;
        let m = &self.model;
        require_positive_at_most("model.speed_ratio", m.speed_ratio, MAX_SPEED_RATIO)?;
        require_finite("model.pressure_angle_deg", m.pressure_angle_deg)?;
        let options = Options {
            film_law: match m.film_law {
                FilmLawName::ShortCapone => FilmLaw::ShortCapone,
                FilmLawName::ShortPiFilm => FilmLaw::ShortPiFilm,
                FilmLawName::LongPiFilm => FilmLaw::LongPiFilm,
                FilmLawName::Level1 => FilmLaw::Level1,
                FilmLawName::Level2 => FilmLaw::Level2,
                FilmLawName::Finite => FilmLaw::Finite,
            },
            film: self.film.settings(),
            turbulence: Turbulence {
                model: match m.turbulence {
                    TurbulenceName::Laminar => TurbulenceModel::Laminar,
                    TurbulenceName::NgPan => TurbulenceModel::NgPan,
                    TurbulenceName::Constantinescu => TurbulenceModel::Constantinescu,
                    TurbulenceName::Hirs => TurbulenceModel::Hirs,
                },
                laminar_below_transition: m.transition_reynolds,
            },
            torsion: match m.torsion {
                TorsionName::Dynamic => Torsion::Dynamic,
                TorsionName::Frozen => Torsion::Frozen,
            },
            line_of_action: match m.line_of_action {
                LineOfActionName::Horizontal => LineOfAction::Horizontal,
                LineOfActionName::Vertical => LineOfAction::Vertical,
                LineOfActionName::PressureAngle => {
                    LineOfAction::PressureAngle(m.pressure_angle_deg)
                }
            },
            mesh_stiffness: match m.mesh_stiffness {
                MeshStiffnessName::Sinusoidal => MeshStiffness::Sinusoidal,
                MeshStiffnessName::Rectangular => MeshStiffness::Rectangular {
                    contact_ratio: m.contact_ratio,
                },
            },
            backlash: m.backlash,
            natural_frequency: match m.natural_frequency {
                NaturalFrequencyName::Shaft => NaturalFrequency::Shaft,
                NaturalFrequencyName::Suspension => NaturalFrequency::Suspension,
            },
            eccentricity_limit: m.eccentricity_limit,
        };
        options.validate("model.")?;
        // The film settings are checked at load (not when the first sweep point builds it).
        crate::model::water_gear_rotor::build_film(&self.parameters, &options, m.speed_ratio)?;

        let variants = ExtendedVariants {
            separate_pinion: m.pinion == PinionName::Separate,
            two_stations: m.stations == StationsName::Two,
        };
        let names = variants.layout().state_names();
        let mut initial = Vec::new();
        for (name, &v) in &self.initial {
            if !names.contains(&name.as_str()) {
                return Err(InputError::UnknownKey {
                    key: format!("initial.{name}"),
                    hint: Some(format!(
                        "state names of this model are {}",
                        names.join(", ")
                    )),
                });
            }
            // A start beyond the divergence guard would stop at once.
            let bound = self.integration.divergence_bound;
            if !(v.is_finite() && v.abs() <= bound) {
                return Err(InputError::range(
                    format!("initial.{name}"),
                    crate::error::compact_number(v),
                    format!(
                        "finite and within ±integration.divergence_bound = {}",
                        crate::error::compact_number(bound)
                    ),
                ));
            }
            initial.push((name.clone(), v));
        }

        let it = &self.integration;
        let positive_int = |field: &str, v: u32| {
            if v == 0 {
                Err(InputError::range(field, v, ">= 1"))
            } else {
                Ok(())
            }
        };
        // Counts are bounded so that time and memory stay bounded ([`crate::limits`]).
        require_count_in(
            "integration.steps_per_revolution",
            it.steps_per_revolution,
            1,
            MAX_STEPS_PER_REVOLUTION,
        )?;
        require_count_in(
            "integration.transient_revolutions",
            it.transient_revolutions,
            0,
            MAX_REVOLUTIONS,
        )?;
        require_count_in(
            "integration.recorded_revolutions",
            it.recorded_revolutions,
            1,
            MAX_REVOLUTIONS,
        )?;
        let recorded_steps =
            u64::from(it.steps_per_revolution) * u64::from(it.recorded_revolutions);
        if recorded_steps > MAX_RECORDED_STEPS {
            return Err(InputError::range(
                "integration.recorded_revolutions",
                it.recorded_revolutions,
                format!(
                    "[1, {}]: integration.steps_per_revolution × recorded_revolutions = \
                     {recorded_steps} recorded steps, at most {MAX_RECORDED_STEPS}",
                    MAX_RECORDED_STEPS / u64::from(it.steps_per_revolution)
                ),
            ));
        }
        require_count_in("integration.max_substeps", it.max_substeps, 1, MAX_SUBSTEPS)?;
        require_positive_at_most("integration.tolerance", it.tolerance, 1.0)?;
        require_positive_at_most(
            "integration.divergence_bound",
            it.divergence_bound,
            MAX_DIVERGENCE_BOUND,
        )?;
        let mode = match it.method {
            MethodName::Rk4Plain => Rk4Mode::Plain {
                probe_interval: it.probe_interval,
            },
            MethodName::Rk4Substep => Rk4Mode::SubStepped {
                tolerance: it.tolerance,
                max_substeps: it.max_substeps,
            },
        };
        require_count_in(
            "integration.lyapunov_transient_revolutions",
            it.lyapunov_transient_revolutions,
            0,
            MAX_REVOLUTIONS,
        )?;
        require_count_in(
            "integration.lyapunov_revolutions",
            it.lyapunov_revolutions,
            1,
            MAX_REVOLUTIONS,
        )?;
        positive_int(
            "integration.lyapunov_min_revolutions",
            it.lyapunov_min_revolutions,
        )?;
        if it.lyapunov_min_revolutions > it.lyapunov_revolutions {
            return Err(InputError::range(
                "integration.lyapunov_min_revolutions",
                it.lyapunov_min_revolutions,
                format!(
                    "[1, integration.lyapunov_revolutions = {}]",
                    it.lyapunov_revolutions
                ),
            ));
        }
        let mut point_lyapunov = BenettinSettings::revolutions(
            it.steps_per_revolution,
            it.lyapunov_transient_revolutions as u64,
            it.lyapunov_revolutions as u64,
        );
        point_lyapunov.early_stop = Some(EarlyStop {
            min_intervals: it.lyapunov_min_revolutions as u64,
            significance: POINT_LYAPUNOV_SIGNIFICANCE,
        });
        positive_int("output.series_every", self.output.series_every)?;
        let response = ResponseSettings {
            steps_per_revolution: it.steps_per_revolution,
            transient_revolutions: it.transient_revolutions,
            recorded_revolutions: it.recorded_revolutions,
            mode,
            record_series: false,
            record_every: self.output.series_every,
            divergence_bound: it.divergence_bound,
        };
        let mut formats = Vec::new();
        for f in &self.output.formats {
            formats.push(match f.as_str() {
                "png" => FigureFormat::Png,
                "svg" => FigureFormat::Svg,
                other => {
                    return Err(InputError::invalid(
                        "output.formats",
                        format!("unknown format `{other}`; allowed: png, svg"),
                    ))
                }
            });
        }

        let signal_indices = |field: &str, list: &[String]| -> Result<Vec<String>, InputError> {
            if list.is_empty() {
                return Err(InputError::invalid(field, "at least one signal is needed"));
            }
            for n in list {
                if !names.contains(&n.as_str()) {
                    return Err(InputError::UnknownKey {
                        key: format!("{field}: {n}"),
                        hint: Some(format!("signals are state names: {}", names.join(", "))),
                    });
                }
            }
            Ok(list.to_vec())
        };
        let mut analyses = Vec::new();
        for (k, a) in self.analysis.iter().enumerate() {
            let at = |f: &str| format!("analysis[{k}].{f}");
            analyses.push(match a {
                RawAnalysis::Bifurcation {
                    name,
                    param,
                    from,
                    to,
                    steps,
                    continuation,
                    signals,
                    mle,
                    waterfall,
                } => {
                    let param = SweepParameter::parse(param)?;
                    let values = sweep_values(&at(""), *from, *to, *steps)?;
                    if let Some(w) = waterfall {
                        signal_indices(&at("waterfall"), std::slice::from_ref(w))?;
                    }
                    Analysis::Bifurcation {
                        name: name
                            .clone()
                            .unwrap_or_else(|| format!("bifurcation-{}", param.short())),
                        param,
                        values,
                        continuation: *continuation,
                        signals: signal_indices(&at("signals"), signals)?,
                        mle: *mle,
                        waterfall: waterfall.clone(),
                    }
                }
                RawAnalysis::Orbits {
                    name,
                    param,
                    values,
                    revolutions_shown,
                } => {
                    let param = SweepParameter::parse(param)?;
                    if values.is_empty() {
                        return Err(InputError::invalid(
                            at("values"),
                            "at least one value is needed",
                        ));
                    }
                    for v in values {
                        require_finite(&at("values"), *v)?;
                    }
                    positive_int(&at("revolutions_shown"), *revolutions_shown)?;
                    Analysis::Orbits {
                        name: name
                            .clone()
                            .unwrap_or_else(|| format!("orbits-{}", param.short())),
                        param,
                        values: values.clone(),
                        revolutions_shown: *revolutions_shown,
                    }
                }
                RawAnalysis::Section {
                    name,
                    signal,
                    value,
                    direction,
                    plot,
                    points,
                    rtol,
                    atol,
                } => {
                    use crate::integrate::events::Direction;
                    signal_indices(&at("signal"), std::slice::from_ref(signal))?;
                    require_finite(&at("value"), *value)?;
                    let direction = match direction.as_str() {
                        "rising" => Direction::Rising,
                        "falling" => Direction::Falling,
                        "either" => Direction::Either,
                        other => {
                            return Err(InputError::invalid(
                                at("direction"),
                                format!(
                                    "unknown direction `{other}`; allowed: rising, falling, either"
                                ),
                            ))
                        }
                    };
                    if plot.len() != 2 {
                        return Err(InputError::invalid(
                            at("plot"),
                            "give exactly two state names",
                        ));
                    }
                    signal_indices(&at("plot"), plot)?;
                    require_count_in(&at("points"), *points, 1, MAX_RECORDED_STEPS as usize)?;
                    let dopri = crate::integrate::dopri::DopriConfig {
                        rtol: *rtol,
                        atol: *atol,
                        ..Default::default()
                    };
                    dopri
                        .validate()
                        .map_err(|e| InputError::invalid(at("rtol/atol"), e.to_string()))?;
                    Analysis::Section {
                        name: name.clone().unwrap_or_else(|| format!("section-{signal}")),
                        signal: signal.clone(),
                        value: *value,
                        direction,
                        plot: [plot[0].clone(), plot[1].clone()],
                        points: *points,
                        dopri,
                    }
                }
                RawAnalysis::Map {
                    name,
                    x,
                    x_from,
                    x_to,
                    x_steps,
                    y,
                    y_from,
                    y_to,
                    y_steps,
                    mle,
                } => {
                    let px = SweepParameter::parse(x)?;
                    let py = SweepParameter::parse(y)?;
                    let vx = sweep_values(&at("x_"), *x_from, *x_to, *x_steps)?;
                    let vy = sweep_values(&at("y_"), *y_from, *y_to, *y_steps)?;
                    if x_steps * y_steps > MAX_MAP_CELLS {
                        return Err(InputError::range(
                            at("y_steps"),
                            y_steps,
                            format!(
                                "[1, {}]: x_steps × y_steps at most {MAX_MAP_CELLS} cells",
                                MAX_MAP_CELLS / x_steps
                            ),
                        ));
                    }
                    Analysis::Map {
                        name: name
                            .clone()
                            .unwrap_or_else(|| format!("map-{}-{}", px.short(), py.short())),
                        x: (px, vx),
                        y: (py, vy),
                        mle: *mle,
                    }
                }
                RawAnalysis::Diagnostics {
                    name,
                    signals,
                    embedding,
                    delay,
                    param,
                    values,
                } => {
                    let at_values = match (param, values.is_empty()) {
                        (None, true) => None,
                        (Some(p), false) => {
                            for v in values {
                                require_finite(&at("values"), *v)?;
                            }
                            Some((SweepParameter::parse(p)?, values.clone()))
                        }
                        _ => {
                            return Err(InputError::invalid(
                                at("param"),
                                "give both `param` and a non-empty `values`, or neither",
                            ))
                        }
                    };
                    if *embedding == 0 {
                        return Err(InputError::range(at("embedding"), embedding, ">= 1"));
                    }
                    if *delay == Some(0) {
                        return Err(InputError::range(at("delay"), 0, ">= 1"));
                    }
                    Analysis::Diagnostics {
                        name: name.clone().unwrap_or_else(|| "diagnostics".into()),
                        signals: signal_indices(&at("signals"), signals)?,
                        embedding: *embedding,
                        delay: *delay,
                        at: at_values,
                    }
                }
                RawAnalysis::Simulate { name, signals } => Analysis::Simulate {
                    name: name.clone().unwrap_or_else(|| "simulate".into()),
                    signals: signal_indices(&at("signals"), signals)?,
                },
            });
        }
        let study = Study {
            raw: self.clone(),
            parameters: self.parameters.clone(),
            options,
            speed_ratio: m.speed_ratio,
            variants,
            initial,
            response,
            tolerance: it.tolerance,
            formats,
            analyses,
            point_lyapunov,
        };
        // The initial state must be inside the clearance (every film of the chosen model).
        fn initial_eccentricity<M: RotorModel<N>, const N: usize>(
            study: &Study,
        ) -> Result<f64, InputError> {
            let m: M = study.build()?;
            Ok(M::max_eccentricity(&study.initial_state_of(&m)?))
        }
        let e = match study.layout() {
            RotorLayout::Base => initial_eccentricity::<WaterGearRotor, STATES>(&study)?,
            RotorLayout::SeparatePinion => {
                initial_eccentricity::<PinionRotor, PINION_STATES>(&study)?
            }
            RotorLayout::TwoStations => {
                initial_eccentricity::<TwoStationRotor, TWO_STATION_STATES>(&study)?
            }
            RotorLayout::PinionAndTwoStations => {
                initial_eccentricity::<WaterGearRotorExtended, EXTENDED_STATES>(&study)?
            }
        };
        if e >= 1.0 {
            return Err(InputError::range(
                "initial (film eccentricity |(x_j - x_b, y_j - y_b)|)",
                e,
                "[0, 1)",
            ));
        }
        Ok(study)
    }
}

/// Validated sweep values from `from`, `to`, `steps` (field names prefixed by `at`).
pub fn sweep_values(at: &str, from: f64, to: f64, steps: usize) -> Result<Vec<f64>, InputError> {
    require_finite(&format!("{at}from"), from)?;
    require_finite(&format!("{at}to"), to)?;
    if steps == 0 {
        return Err(InputError::range(format!("{at}steps"), steps, ">= 1"));
    }
    require_count_in(format!("{at}steps").as_str(), steps, 1, MAX_SWEEP_STEPS)?;
    if steps > 1 && to <= from {
        return Err(InputError::range(
            format!("{at}to"),
            to,
            format!("> from = {from} (an increasing range; use continuation = \"backward\" to sweep downwards)"),
        ));
    }
    Ok(crate::analysis::bifurcation::linspace(from, to, steps))
}

impl Study {
    /// Parses and validates TOML text with `--set` overrides.
    pub fn from_toml(
        text: &str,
        source: &str,
        sets: &[(String, String)],
    ) -> Result<Study, InputError> {
        RawStudy::from_toml(text, source)?
            .with_sets(sets)?
            .validate()
    }

    /// `true` when a V2/V3 variant is on, so an extended layout is used ([`Study::layout`]).
    pub fn is_extended(&self) -> bool {
        self.variants.separate_pinion || self.variants.two_stations
    }

    /// The state layout (model type) the study's variants need: the 9-DOF base model,
    /// V2 only (22 states), V3 only (26) or V2 + V3 (30).
    pub fn layout(&self) -> RotorLayout {
        self.variants.layout()
    }

    /// The 9-DOF model at the study's operating point (ignores V2/V3; see [`Study::build`]).
    pub fn model(&self) -> Result<WaterGearRotor, InputError> {
        WaterGearRotor::new(&self.parameters, &self.options, self.speed_ratio)
    }

    /// The model of type `M` at the study's operating point.
    pub fn build<M: RotorModel<N>, const N: usize>(&self) -> Result<M, InputError> {
        M::build(
            &self.parameters,
            &self.options,
            self.variants,
            self.speed_ratio,
        )
    }

    /// The initial state of the 9-DOF model.
    pub fn initial_state(&self, model: &WaterGearRotor) -> Result<[f64; STATES], InputError> {
        self.initial_state_of(model)
    }

    /// The initial state: the spec state or the static equilibrium (`model.start`), with the
    /// study's `[initial]` overrides (by name).
    pub fn initial_state_of<M: RotorModel<N>, const N: usize>(
        &self,
        model: &M,
    ) -> Result<[f64; N], InputError> {
        let mut x = match self.raw.model.start {
            StartName::Spec => model.default_initial_state(),
            StartName::StaticEquilibrium => {
                let e = static_equilibrium(
                    model,
                    &model.static_inputs(),
                    &model.equilibrium_guess(),
                    &NewtonSettings::default(),
                );
                if !e.converged {
                    return Err(InputError::invalid(
                        "model.start",
                        format!(
                            "the static-equilibrium Newton iteration did not converge at s = {} \
                             (residual {:.3e} after {} iterations); use start = \"spec\"",
                            self.speed_ratio, e.residual, e.iterations
                        ),
                    ));
                }
                e.state
            }
        };
        for (name, v) in &self.initial {
            if let Some(i) = M::state_names().iter().position(|n| n == name) {
                x[i] = *v;
            }
        }
        Ok(x)
    }

    /// The study with a sweep parameter set to `value`, validated.
    pub fn at(&self, param: &SweepParameter, value: f64) -> Result<Study, InputError> {
        self.raw.with_parameter(param, value)?.validate()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err_of(text: &str) -> String {
        Study::from_toml(text, "test.toml", &[])
            .unwrap_err()
            .to_string()
    }

    /// The minimal study validates and reproduces the default groups of spec §11.
    #[test]
    fn minimal_study_validates() {
        let s = Study::from_toml("preset = \"water-gear-rotor\"", "t", &[]).unwrap();
        let g = *s.model().unwrap().groups();
        // Spec §11 "derived" column, quoted to 3–4 significant digits.
        assert!((g.alpha_j - 0.1246).abs() < 1e-4);
        assert!((g.natural_frequency_rad_s - 882.5).abs() < 0.1);
        assert!((g.sigma - 0.02824).abs() < 1e-5);
        assert!((g.gravity - 0.1260).abs() < 1e-4);
        assert!((g.xi_r - 0.0371).abs() < 1e-4);
        assert!((g.reynolds / 1.0 - 4404.0).abs() < 1.0);
    }

    /// The variants pick the layout, and `[initial]` takes that layout's state names: with V2
    /// alone `x_p` is accepted and set, `x_b2` (a V3 state, absent from the 22-state layout) is
    /// an error naming `initial.x_b2`; with V2 + V3 both are states of the 30-state layout.
    #[test]
    fn initial_names_follow_the_layout() {
        use crate::model::water_gear_rotor_extended::{pinion_index, PinionRotor};
        let v2 = "preset = \"water-gear-rotor\"\n[model]\npinion = \"separate\"\n";
        let s = Study::from_toml(&format!("{v2}[initial]\nx_p = 0.01"), "t", &[]).unwrap();
        assert_eq!(s.layout(), RotorLayout::SeparatePinion);
        let m: PinionRotor = s.build().unwrap();
        assert_eq!(s.initial_state_of(&m).unwrap()[pinion_index::X_P], 0.01);
        let e = err_of(&format!("{v2}[initial]\nx_b2 = 0.01"));
        assert!(e.contains("initial.x_b2") && e.contains("x_p"), "{e}");
        let both = format!("{v2}stations = \"two\"\n[initial]\nx_b2 = 0.01\nx_p = 0.01");
        let s = Study::from_toml(&both, "t", &[]).unwrap();
        assert_eq!(s.layout(), RotorLayout::PinionAndTwoStations);
        let s = Study::from_toml("preset = \"water-gear-rotor\"", "t", &[]).unwrap();
        assert_eq!(s.layout(), RotorLayout::Base);
    }

    /// Bad inputs name the field, the value and the range.
    #[test]
    fn bad_inputs_name_the_field() {
        let e = err_of("preset = \"water-gear-rotor\"\n[parameters]\nradial_clearance_m = -1e-4");
        assert!(
            e.contains("parameters.radial_clearance_m")
                && e.contains("-0.0001")
                && e.contains("> 0"),
            "{e}"
        );
        let e = err_of("preset = \"water-gear-rotor\"\n[parameters]\nclearance = 1");
        assert!(e.contains("unknown field `clearance`"), "{e}");
        let e = err_of("preset = \"water-gear-rotor\"\n[initial]\ny_j = 1.2");
        assert!(e.contains("initial") && e.contains("[0, 1)"), "{e}");
        let e = err_of("preset = \"water-gear-rotor\"\n[model]\nspeed_ratio = nan");
        assert!(e.contains("model.speed_ratio") && e.contains("NaN"), "{e}");
        let e = err_of("preset = \"water-gear-rotor\"\n[integration]\nsteps_per_revolution = 0");
        assert!(e.contains("integration.steps_per_revolution"), "{e}");
        let e = err_of(
            "preset = \"water-gear-rotor\"\n[[analysis]]\nkind = \"bifurcation\"\nparam = \"s\"\nfrom = 2\nto = 1\nsteps = 5",
        );
        assert!(e.contains("analysis[0].to") && e.contains("> from"), "{e}");
        let e = err_of("preset = \"water-gear-rotor\"\n[parameters]\nrotor_mass_kg = 0");
        assert!(e.contains("parameters.rotor_mass_kg"), "{e}");
        let e = err_of("preset = \"pump\"");
        assert!(e.contains("unknown preset"), "{e}");
    }

    /// Every bundled example in `examples/` still loads under the plausibility bounds of
    /// [`crate::limits`]: the seed-000 studies with every sweep, orbit, diagnostics and map
    /// value they list (as `gearwhirl run` checks them before any work), the seed-001 studies
    /// through their loader. (The journal-bearing and reference examples are validated by
    /// code these bounds do not touch.)
    #[test]
    fn bundled_examples_validate_within_the_bounds() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
        let mut checked = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().and_then(|e| e.to_str()) != Some("toml") {
                continue;
            }
            let name = path.display().to_string();
            let text = std::fs::read_to_string(&path).unwrap();
            match crate::family::preset_of_toml(&text).as_deref() {
                None | Some("water-gear-rotor") => {
                    let study = Study::from_toml(&text, &name, &[])
                        .unwrap_or_else(|e| panic!("{name}: {e}"));
                    for a in &study.analyses {
                        let lists: Vec<(&SweepParameter, &Vec<f64>)> = match a {
                            Analysis::Bifurcation { param, values, .. }
                            | Analysis::Orbits { param, values, .. }
                            | Analysis::Diagnostics {
                                at: Some((param, values)),
                                ..
                            } => vec![(param, values)],
                            Analysis::Map { x, y, .. } => vec![(&x.0, &x.1), (&y.0, &y.1)],
                            _ => vec![],
                        };
                        for (param, values) in lists {
                            for &v in values {
                                study
                                    .at(param, v)
                                    .unwrap_or_else(|e| panic!("{name}: {param:?} = {v}: {e}"));
                            }
                        }
                    }
                    checked += 1;
                }
                Some("backlash-gear-pair") => {
                    crate::gear_pair::study::GearPairStudy::load(Some(&text), &name, &[])
                        .unwrap_or_else(|e| panic!("{name}: {e}"));
                    checked += 1;
                }
                Some(_) => {}
            }
        }
        assert!(checked >= 12, "{checked} examples checked");
    }

    /// `--set` overrides existing keys and rejects unknown ones.
    #[test]
    fn sets_apply_and_reject_unknown_keys() {
        let raw = RawStudy::minimal();
        let r = raw
            .with_sets(&[
                ("model.speed_ratio".into(), "2.5".into()),
                ("model.film_law".into(), "long-pi-film".into()),
                ("initial.x_b".into(), "0.01".into()),
            ])
            .unwrap();
        assert_eq!(r.model.speed_ratio, 2.5);
        assert_eq!(r.model.film_law, FilmLawName::LongPiFilm);
        assert_eq!(r.initial["x_b"], 0.01);
        let e = raw
            .with_sets(&[("model.speed".into(), "1".into())])
            .unwrap_err();
        assert!(e.to_string().contains("model.speed"));
        let e = raw
            .with_sets(&[("model.film_law".into(), "finite-element".into())])
            .unwrap_err();
        assert!(e.to_string().contains("unknown variant"), "{e}");
    }

    /// Sweep parameters map to the right fields; ξ_r = c_r/(2 m_r ω_n) round-trips.
    #[test]
    fn sweep_parameters_apply() {
        let raw = RawStudy::minimal();
        let s = raw
            .with_parameter(&SweepParameter::parse("s").unwrap(), 3.0)
            .unwrap();
        assert_eq!(s.model.speed_ratio, 3.0);
        let d = raw
            .with_parameter(&SweepParameter::parse("damping_ratio").unwrap(), 0.2)
            .unwrap()
            .validate()
            .unwrap();
        let xi = d.model().unwrap().groups().xi_r;
        assert!((xi - 0.2).abs() < 1e-14, "{xi}");
        let m = raw
            .with_parameter(&SweepParameter::parse("xi_m").unwrap(), 0.08)
            .unwrap()
            .validate()
            .unwrap();
        let xi_m = m.model().unwrap().groups().xi_m;
        assert!((xi_m - 0.08).abs() < 1e-14, "{xi_m}");
        let u = raw
            .with_parameter(&SweepParameter::parse("unbalance_m").unwrap(), 2e-5)
            .unwrap();
        assert_eq!(u.parameters.unbalance_m, 2e-5);
        assert!(SweepParameter::parse("nonsense").is_err());
    }
}
