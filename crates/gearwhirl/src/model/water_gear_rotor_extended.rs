//! The seed-000 bearing–gear–rotor system with the structural variants V2 and V3 of spec
//! `seed000-water-bearing-gear-rotor.md` §2, one model type per state layout.
//!
//! - **V2** (`separate_pinion`): a pinion body of mass m_p at (X_p, Y_p), joined to the rotor
//!   disc by a lateral spring k_p and damper c_p. The mesh force acts on the pinion (the mesh
//!   deflection uses X_p, Y_p); the unbalance stays on the disc; gravity acts on the pinion.
//!   `rotor_mass_kg` is then the disc without the pinion, and ω_n = √(k/m_r) still uses it,
//!   so every group of the base model keeps its meaning. The rigid-joint limit k_p → ∞ is the
//!   base model with a disc of mass m_r + m_p, i.e. the base model itself as m_p → 0.
//! - **V3** (`two_stations`): two bearing stations, each with its own housing (mass,
//!   linear + cubic suspension, damper; station 2 uses the `housing2_*` / `suspension2_*`
//!   fields) and its own journal (mass m_j each, the same bearing geometry, film law and
//!   turbulence factor). Each journal is joined to the disc by k/2, and the disc sees both.
//!   Without V3 the single station stands for both symmetric ones and the disc sees
//!   k(X_r − X_j1), exactly as in the base model (the symmetric reduction).
//!
//! # Layouts
//!
//! [`ExtendedRotor<L, N>`] is generic over a compile-time [`Layout`] `L`; each layout carries
//! exactly the states its variants use, and every one of them evolves (only q, q′ are held,
//! with V1 frozen torsion, as in the base model):
//!
//! | layout | type | DOF | states `N` | indices | names |
//! |---|---|---|---|---|---|
//! | V2 only | [`PinionRotor`] | 9 + 2 = 11 | [`PINION_STATES`] = 22 | [`pinion_index`] | [`PINION_STATE_NAMES`] |
//! | V3 only | [`TwoStationRotor`] | 9 + 4 = 13 | [`TWO_STATION_STATES`] = 26 | [`two_station_index`] | [`TWO_STATION_STATE_NAMES`] |
//! | V2 + V3 | [`WaterGearRotorExtended`] | 15 | [`EXTENDED_STATES`] = 30 | [`ext_index`] | [`EXTENDED_STATE_NAMES`] |
//!
//! The first nine coordinates (`x_b, y_b, x_j, y_j, x_r, y_r, x_g, y_g, q`) have the base
//! model's indices in every layout; station 2 follows q, then the pinion. With both variants
//! off the study uses the base model [`WaterGearRotor`] itself ([`RotorLayout::Base`]).
//!
//! Every layout's right-hand side is a composition of the [`super::rotor_components`] that
//! the base model uses too: the base model's station, disc, gear body, mesh and line of action
//! (taken from the [`WaterGearRotor`] at the same parameters, so the shared parts are
//! identical by construction), plus the second [`Station`] (V3) and the [`PinionJoint`] (V2).
//! Everything else — torsion q, line of action, mesh-stiffness forms, backlash, transmission
//! error, V1 frozen torsion, V4 quadratic damping (on each housing), gravity, the choice of
//! ω_n, the scaling τ = ωt and lengths in units of C — is exactly the base model
//! [`super::water_gear_rotor`], whose [`Parameters`], [`Options`], [`Groups`], [`Forcing`] and
//! film law this model reuses. With V3 on, identical stations and identical station states,
//! the right-hand side performs the base model's arithmetic operation for operation, so a
//! V3 run reproduces the base model, and a V2 + V3 run the V2-only layout, bit for bit.
//!
//! # Dimensional equations \[REC\]
//!
//! Station i = 1, 2 (station 2 only with V3). F_i = (F_xi, F_yi) is the film force on journal
//! i, F_i = F_B·T·f(x_ji − x_bi, y_ji − y_bi, x_ji′ − x_bi′, y_ji′ − y_bi′) with
//! F_B = μωRL³/(4C²); the housing receives the reaction. Gravity acts in −Y; n = (n_x, n_y)
//! is the mesh line of action.
//!
//! ```text
//! housing i : m_bi Ẍ_bi + c_bi Ẋ_bi + c_q Ẋ_bi|Ẋ_bi| + k_s1,i X_bi + k_s2,i X_bi³ = −F_xi
//!             m_bi Ÿ_bi + c_bi Ẏ_bi + c_q Ẏ_bi|Ẏ_bi| + k_s1,i Y_bi + k_s2,i Y_bi³ = −F_yi − m_bi g
//! journal i : m_j Ẍ_ji + c_j Ẋ_ji + (k/2)(X_ji − X_r) = F_xi
//!             m_j Ÿ_ji + c_j Ẏ_ji + (k/2)(Y_ji − Y_r) = F_yi − m_j g
//! disc      : m_r Ẍ_r + c_r Ẋ_r + S_x + J_x = m_r ρ_u ω² cos ωt − (1 − P) F_m n_x
//!             m_r Ÿ_r + c_r Ẏ_r + S_y + J_y = m_r ρ_u ω² sin ωt − (1 − P) F_m n_y − m_r g
//!             S = (k/2)(X_r − X_j1) + (k/2)(X_r − X_j2)   with V3,   k(X_r − X_j1)   without
//!             J = k_p(X_r − X_p) + c_p(Ẋ_r − Ẋ_p)          with V2,   0               without
//!             P = 1 with V2, 0 without
//! pinion    : m_p Ẍ_p + c_p(Ẋ_p − Ẋ_r) + k_p(X_p − X_r) = −F_m n_x                   (V2)
//!             m_p Ÿ_p + c_p(Ẏ_p − Ẏ_r) + k_p(Y_p − Y_r) = −F_m n_y − m_p g
//! gear      : m_g Ẍ_g + c_g Ẋ_g + k_g X_g = +F_m n_x
//!             m_g Ÿ_g + c_g Ẏ_g + k_g Y_g = +F_m n_y − m_g g
//! torsion   : m_e q̈ + F_m = F_0            (V1: q frozen at the static wind-up q₀C)
//! mesh      : Δ = (X_m − X_g) n_x + (Y_m − Y_g) n_y + q − e(t),   F_m = k_m(t) f_b(Δ) + c_m Δ̇
//!             (X_m, Y_m) = (X_p, Y_p) with V2, (X_r, Y_r) without
//! ```
//!
//! Station 1 uses m_b1 = `housing_mass_kg`, c_b1 = `housing_damping_ns_per_m`,
//! k_s1,1 = `suspension_stiffness_n_per_m`, k_s2,1 = `suspension_cubic_stiffness_n_per_m3`;
//! station 2 the `housing2_mass_kg`, `housing2_damping_ns_per_m`,
//! `suspension2_stiffness_n_per_m` and `suspension2_cubic_stiffness_n_per_m3` fields. The
//! quadratic damping c_q (V4) acts on both housings.
//!
//! # Dimensionless form (τ = ωt, lengths / C, ω = s·ω_n)
//!
//! The base groups of [`Groups`] plus ([`VariantGroups`]) α_b2 = m_b2/m_r,
//! ξ_b2 = c_b2/(2m_rω_n), κ_1,2 = k_s1,2/k, κ_3,2 = k_s2,2C²/k, the quadratic group c_qC/m_b2,
//! α_p = m_p/m_r, ξ_p = c_p/(2m_rω_n) and κ_p = k_p/k:
//!
//! ```text
//! x_bi″ = −(2ξ_bi/(α_bi s)) x_bi′ − (c_qC/m_bi) x_bi′|x_bi′| − (κ_1,i x_bi + κ_3,i x_bi³)/(α_bi s²) − (σT/(α_bi s)) f_xi
//! y_bi″ = (same with y) − G/s²
//! x_ji″ = −(2ξ_j/(α_j s)) x_ji′ − (x_ji − x_r)/(2α_j s²) + (σT/(α_j s)) f_xi
//! y_ji″ = (same with y) − G/s²
//! x_r″  = −(2ξ_r/s) x_r′ − s_x/s² + ρ̂ cos τ − d_x
//! y_r″  = −(2ξ_r/s) y_r′ − s_y/s² + ρ̂ sin τ − d_y − G/s²
//!         s_x = ½(x_r − x_j1) + ½(x_r − x_j2) with V3, x_r − x_j1 without
//!         d_x = (2ξ_p/s)(x_r′ − x_p′) + κ_p(x_r − x_p)/s² with V2, Φ n_x without
//! x_p″  = −(2ξ_p/(α_p s))(x_p′ − x_r′) − κ_p(x_p − x_r)/(α_p s²) − Φ n_x/α_p          (V2)
//! y_p″  = −(2ξ_p/(α_p s))(y_p′ − y_r′) − κ_p(y_p − y_r)/(α_p s²) − Φ n_y/α_p − G/s²
//! x_g″  = −(2ξ_g/(α_g s)) x_g′ − κ_g x_g/(α_g s²) + Φ n_x/α_g
//! y_g″  = (same with y) − G/s²
//! q″    = (f̂_0/s² − Φ)/α_e                          (V1: q ≡ q₀ = β + f̂_0/κ_m, q′ ≡ 0)
//! Φ     = κ_m(τ) f_b(δ)/s² + (2ξ_m/s) δ′,   δ = (x_m − x_g) n_x + (y_m − y_g) n_y + q − ê(τ)
//! ```

use super::bearing::film::{Film, FilmForceLaw};
use super::rotor_components::{
    film_eccentricity_squared, Disc, HousingGroups, PinionJoint, Planar, Station,
};
use super::water_gear_rotor::{
    build_film, Forcing, Groups, Options, Parameters, Torsion, WaterGearRotor,
    STATES as BASE_STATES, STATE_NAMES as BASE_STATE_NAMES,
    VELOCITY_OFFSET as BASE_VELOCITY_OFFSET,
};
use crate::error::{require_positive, InputError};
use crate::system::{DynamicalSystem, StateFault};
use std::marker::PhantomData;

/// Number of first-order states of the V2 + V3 layout (15 DOF).
pub const EXTENDED_STATES: usize = 30;
/// Number of first-order states of the V2-only layout (11 DOF: the base nine and the pinion).
pub const PINION_STATES: usize = 22;
/// Number of first-order states of the V3-only layout (13 DOF: the base nine and station 2).
pub const TWO_STATION_STATES: usize = 26;

/// Which extensions of the base model are active.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ExtendedVariants {
    /// Variant V2: a separate pinion body elastically joined to the rotor disc.
    pub separate_pinion: bool,
    /// Variant V3: two bearing stations with their own housing parameters (no symmetry).
    pub two_stations: bool,
}

impl ExtendedVariants {
    /// The state layout these variants need.
    pub fn layout(&self) -> RotorLayout {
        match (self.separate_pinion, self.two_stations) {
            (false, false) => RotorLayout::Base,
            (true, false) => RotorLayout::SeparatePinion,
            (false, true) => RotorLayout::TwoStations,
            (true, true) => RotorLayout::PinionAndTwoStations,
        }
    }
}

/// The seed-000 state layouts, one model type each; a study picks one from its variants
/// ([`ExtendedVariants::layout`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RotorLayout {
    /// No V2/V3: the 9-DOF [`WaterGearRotor`] (18 states).
    Base,
    /// V2 only: [`PinionRotor`] (26 states).
    SeparatePinion,
    /// V3 only: [`TwoStationRotor`] (26 states).
    TwoStations,
    /// V2 + V3: [`WaterGearRotorExtended`] (30 states).
    PinionAndTwoStations,
}

impl RotorLayout {
    /// Number of first-order states.
    pub fn states(&self) -> usize {
        self.state_names().len()
    }

    /// The state names, as used in data files and `[initial]` tables.
    pub fn state_names(&self) -> &'static [&'static str] {
        match self {
            RotorLayout::Base => &BASE_STATE_NAMES,
            RotorLayout::SeparatePinion => &PINION_STATE_NAMES,
            RotorLayout::TwoStations => &TWO_STATION_STATE_NAMES,
            RotorLayout::PinionAndTwoStations => &EXTENDED_STATE_NAMES,
        }
    }
}

/// Index of each coordinate in the V2 + V3 state vector; add [`EXT_VELOCITY_OFFSET`] for its
/// τ-derivative. Indices 0–8 are those of the base model's [`super::water_gear_rotor::index`].
pub mod ext_index {
    pub use super::super::water_gear_rotor::index::*;
    /// Bearing housing 2 (V3), horizontal.
    pub const X_B2: usize = 9;
    /// Bearing housing 2 (V3), vertical.
    pub const Y_B2: usize = 10;
    /// Journal 2 (V3), horizontal.
    pub const X_J2: usize = 11;
    /// Journal 2 (V3), vertical.
    pub const Y_J2: usize = 12;
    /// Separate pinion body (V2), horizontal.
    pub const X_P: usize = 13;
    /// Separate pinion body (V2), vertical.
    pub const Y_P: usize = 14;
}

/// Index of each coordinate in the V2-only state vector; add [`PINION_VELOCITY_OFFSET`] for
/// its τ-derivative. Indices 0–8 are those of the base model.
pub mod pinion_index {
    pub use super::super::water_gear_rotor::index::*;
    /// Separate pinion body, horizontal.
    pub const X_P: usize = 9;
    /// Separate pinion body, vertical.
    pub const Y_P: usize = 10;
}

/// Index of each coordinate in the V3-only state vector; add [`TWO_STATION_VELOCITY_OFFSET`]
/// for its τ-derivative. Indices 0–8 are those of the base model.
pub mod two_station_index {
    pub use super::super::water_gear_rotor::index::*;
    /// Bearing housing 2, horizontal.
    pub const X_B2: usize = 9;
    /// Bearing housing 2, vertical.
    pub const Y_B2: usize = 10;
    /// Journal 2, horizontal.
    pub const X_J2: usize = 11;
    /// Journal 2, vertical.
    pub const Y_J2: usize = 12;
}

/// Offset from a coordinate's index to its velocity's index (V2 + V3).
pub const EXT_VELOCITY_OFFSET: usize = 15;
/// Offset from a coordinate's index to its velocity's index (V2 only).
pub const PINION_VELOCITY_OFFSET: usize = 11;
/// Offset from a coordinate's index to its velocity's index (V3 only).
pub const TWO_STATION_VELOCITY_OFFSET: usize = 13;

/// Names of the 30 states of the V2 + V3 layout, as used in data files (the base model's
/// names, then station 2 and the pinion; velocities prefixed with `d`).
pub const EXTENDED_STATE_NAMES: [&str; EXTENDED_STATES] = [
    "x_b", "y_b", "x_j", "y_j", "x_r", "y_r", "x_g", "y_g", "q", "x_b2", "y_b2", "x_j2", "y_j2",
    "x_p", "y_p", "dx_b", "dy_b", "dx_j", "dy_j", "dx_r", "dy_r", "dx_g", "dy_g", "dq", "dx_b2",
    "dy_b2", "dx_j2", "dy_j2", "dx_p", "dy_p",
];

/// Names of the 22 states of the V2-only layout (the base names, then the pinion).
pub const PINION_STATE_NAMES: [&str; PINION_STATES] = [
    "x_b", "y_b", "x_j", "y_j", "x_r", "y_r", "x_g", "y_g", "q", "x_p", "y_p", "dx_b", "dy_b",
    "dx_j", "dy_j", "dx_r", "dy_r", "dx_g", "dy_g", "dq", "dx_p", "dy_p",
];

/// Names of the 26 states of the V3-only layout (the base names, then station 2).
pub const TWO_STATION_STATE_NAMES: [&str; TWO_STATION_STATES] = [
    "x_b", "y_b", "x_j", "y_j", "x_r", "y_r", "x_g", "y_g", "q", "x_b2", "y_b2", "x_j2", "y_j2",
    "dx_b", "dy_b", "dx_j", "dy_j", "dx_r", "dy_r", "dx_g", "dy_g", "dq", "dx_b2", "dy_b2",
    "dx_j2", "dy_j2",
];

/// A compile-time state layout of [`ExtendedRotor`]: which variant bodies exist and where
/// their coordinates sit. Implemented by [`SeparatePinion`], [`TwoStations`] and
/// [`PinionAndTwoStations`].
pub trait Layout: Copy + Default + std::fmt::Debug + PartialEq + Send + Sync + 'static {
    /// The variants this layout models.
    const VARIANTS: ExtendedVariants;
    /// Degrees of freedom (the velocity offset); the state has `2·DOF` entries.
    const DOF: usize;
    /// Index of x_b2 (then y_b2, x_j2, y_j2) with V3.
    const STATION2: Option<usize>;
    /// Index of x_p (then y_p) with V2.
    const PINION: Option<usize>;
}

/// Layout of variant V2 alone: [`pinion_index`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SeparatePinion;

impl Layout for SeparatePinion {
    const VARIANTS: ExtendedVariants = ExtendedVariants {
        separate_pinion: true,
        two_stations: false,
    };
    const DOF: usize = PINION_VELOCITY_OFFSET;
    const STATION2: Option<usize> = None;
    const PINION: Option<usize> = Some(pinion_index::X_P);
}

/// Layout of variant V3 alone: [`two_station_index`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct TwoStations;

impl Layout for TwoStations {
    const VARIANTS: ExtendedVariants = ExtendedVariants {
        separate_pinion: false,
        two_stations: true,
    };
    const DOF: usize = TWO_STATION_VELOCITY_OFFSET;
    const STATION2: Option<usize> = Some(two_station_index::X_B2);
    const PINION: Option<usize> = None;
}

/// Layout of variants V2 and V3 together: [`ext_index`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PinionAndTwoStations;

impl Layout for PinionAndTwoStations {
    const VARIANTS: ExtendedVariants = ExtendedVariants {
        separate_pinion: true,
        two_stations: true,
    };
    const DOF: usize = EXT_VELOCITY_OFFSET;
    const STATION2: Option<usize> = Some(ext_index::X_B2);
    const PINION: Option<usize> = Some(ext_index::X_P);
}

/// The dimensionless groups of the variants, beside the base [`Groups`] (all normalised like
/// the base groups: masses by m_r, dampers by 2 m_r ω_n, stiffnesses by k).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VariantGroups {
    /// α_b2 = m_b2/m_r (V3).
    pub alpha_b2: f64,
    /// ξ_b2 = c_b2/(2 m_r ω_n) (V3).
    pub xi_b2: f64,
    /// κ_1,2 = k_s1,2/k (V3).
    pub kappa_1_2: f64,
    /// κ_3,2 = k_s2,2 C²/k (V3).
    pub kappa_3_2: f64,
    /// Quadratic damping group of housing 2, c_q C/m_b2 (V3 with V4).
    pub quadratic_damping_2: f64,
    /// α_p = m_p/m_r (V2).
    pub alpha_p: f64,
    /// ξ_p = c_p/(2 m_r ω_n) (V2).
    pub xi_p: f64,
    /// κ_p = k_p/k (V2).
    pub kappa_p: f64,
}

/// The seed-000 model with the variant bodies of layout `L` (`N = 2·L::DOF` states) at one
/// speed ratio, ready to integrate. Use it through [`PinionRotor`], [`TwoStationRotor`] and
/// [`WaterGearRotorExtended`].
///
/// Generic over the film law `F` like the base model ([`WaterGearRotor`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ExtendedRotor<L, const N: usize, F = Film> {
    /// The base model at the same parameters: it supplies the groups, the forcing inputs,
    /// station 1, the disc, the gear body, the mesh and its line of action.
    base: WaterGearRotor<F>,
    variant_groups: VariantGroups,
    /// Station 2 (used with V3), with the same film law.
    station2: Station<F>,
    /// The pinion joint (used with V2).
    pinion: PinionJoint,
    /// Fastest rate of the pinion body per unit τ (V2), see [`DynamicalSystem::stiffness_rate`].
    pinion_rate: f64,
    layout: PhantomData<L>,
}

/// Variant V2 alone: 11 DOF, [`PINION_STATES`] = 22 states ([`pinion_index`]).
pub type PinionRotor = ExtendedRotor<SeparatePinion, PINION_STATES>;
/// Variant V3 alone: 13 DOF, [`TWO_STATION_STATES`] = 26 states ([`two_station_index`]).
pub type TwoStationRotor = ExtendedRotor<TwoStations, TWO_STATION_STATES>;
/// Variants V2 + V3: 15 DOF, [`EXTENDED_STATES`] = 30 states ([`ext_index`]).
pub type WaterGearRotorExtended = ExtendedRotor<PinionAndTwoStations, EXTENDED_STATES>;

impl<L: Layout, const N: usize> ExtendedRotor<L, N> {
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

impl<L: Layout, const N: usize, F: FilmForceLaw + Clone> ExtendedRotor<L, N, F> {
    /// The layout's size, checked at compile time.
    const SIZE_OK: () = assert!(N == 2 * L::DOF, "ExtendedRotor: N must be 2·L::DOF");

    /// Builds the model at speed ratio `s` with the film law `film` at both stations.
    pub fn with_film(p: &Parameters, o: &Options, s: f64, film: F) -> Result<Self, InputError> {
        let () = Self::SIZE_OK;
        // Validates p, o and s and computes the base groups and components.
        let base = WaterGearRotor::with_film(p, o, s, film.clone())?;
        let g = *base.groups();
        // Stiffness terms scale with stiffness_scale/s² (see the base model).
        let s2 = s * s / g.stiffness_scale;
        // The same expressions as `Groups::new`, so identical stations give identical bits.
        let k = p.shaft_stiffness_n_per_m;
        let m_r = p.rotor_mass_kg;
        let c = p.radial_clearance_m;
        let two = 2.0 * m_r * g.natural_frequency_rad_s;
        let vg = VariantGroups {
            alpha_b2: p.housing2_mass_kg / m_r,
            xi_b2: p.housing2_damping_ns_per_m / two,
            kappa_1_2: p.suspension2_stiffness_n_per_m / k,
            kappa_3_2: p.suspension2_cubic_stiffness_n_per_m3 * c * c / k,
            quadratic_damping_2: p.housing_quadratic_damping_ns2_per_m2 * c / p.housing2_mass_kg,
            alpha_p: p.pinion_mass_kg / m_r,
            xi_p: p.pinion_joint_damping_ns_per_m / two,
            kappa_p: p.pinion_joint_stiffness_n_per_m / k,
        };
        let housing2 = HousingGroups {
            alpha_b: vg.alpha_b2,
            xi_b: vg.xi_b2,
            kappa_1: vg.kappa_1_2,
            kappa_3: vg.kappa_3_2,
            quadratic_damping: vg.quadratic_damping_2,
        };
        // Pinion rate [REC]: the pinion oscillates on the joint (against the disc, reduced
        // mass factor 1 + α_p) and on the mesh at its peak stiffness κ_m(1 + ε_m) (against
        // the gear and the torsional mass, factor 1 + α_p/α_g + α_p/α_e). With stiffness K
        // and damping D per unit τ, |λ| ≤ D/2 + √(D²/4 + K) for λ² + Dλ + K = 0.
        let ap = vg.alpha_p;
        let mesh_share = 1.0 + ap / g.alpha_g + ap / g.alpha_e;
        let kk = (vg.kappa_p * (1.0 + ap) + g.kappa_m * (1.0 + g.mesh_variation) * mesh_share)
            / (ap * s2);
        let dd = (2.0 * vg.xi_p * (1.0 + ap) + 2.0 * g.xi_m * mesh_share) / (ap * s);
        let pinion_rate = 0.5 * dd + (0.25 * dd * dd + kk).sqrt();
        Ok(ExtendedRotor {
            variant_groups: vg,
            station2: Station::new(&g, &housing2, o, s, s2, film),
            pinion: PinionJoint::new(&g, ap, vg.xi_p, vg.kappa_p, s, s2),
            pinion_rate,
            base,
            layout: PhantomData,
        })
    }

    /// The base model at the same parameters (its components are this model's shared ones).
    pub fn base(&self) -> &WaterGearRotor<F> {
        &self.base
    }

    /// The dimensionless groups of the base model in use.
    pub fn groups(&self) -> &Groups {
        self.base.groups()
    }

    /// The dimensionless groups of the variants (station 2 and the pinion).
    pub fn variant_groups(&self) -> &VariantGroups {
        &self.variant_groups
    }

    /// The modelling options in use.
    pub fn options(&self) -> &Options {
        self.base.options()
    }

    /// The variants of this layout.
    pub fn variants(&self) -> ExtendedVariants {
        L::VARIANTS
    }

    /// Static wind-up q₀ = β + f̂₀/κ_m of variant V1.
    pub fn frozen_wind_up(&self) -> f64 {
        self.base.frozen_wind_up()
    }

    /// The fastest rate of the pinion body per unit τ (V2), part of
    /// [`DynamicalSystem::stiffness_rate`].
    pub fn pinion_rate(&self) -> f64 {
        self.pinion_rate
    }

    /// The spec §11 initial state (y_b = −0.1, y_j = −0.4, y_r = −0.45, all else 0). Station 2
    /// (V3) starts where station 1 does; the pinion (V2) at the disc position. With frozen
    /// torsion, q starts at its static wind-up.
    pub fn default_initial_state(&self) -> [f64; N] {
        use super::water_gear_rotor::index::*;
        let mut x = [0.0; N];
        x[Y_B] = -0.1;
        x[Y_J] = -0.4;
        x[Y_R] = -0.45;
        if let Some(b2) = L::STATION2 {
            x.copy_within(X_B..X_B + 4, b2);
        }
        if let Some(p) = L::PINION {
            x.copy_within(X_R..X_R + 2, p);
        }
        if self.base.options().torsion == Torsion::Frozen {
            x[Q] = self.frozen_wind_up();
        }
        x
    }

    /// Film eccentricity ratios |(x_j − x_b, y_j − y_b)| of station 1 and (V3) station 2.
    pub fn eccentricity_ratios(x: &[f64; N]) -> (f64, Option<f64>) {
        use super::water_gear_rotor::index::*;
        (
            (x[X_J] - x[X_B]).hypot(x[Y_J] - x[Y_B]),
            L::STATION2.map(|b| (x[b + 2] - x[b]).hypot(x[b + 3] - x[b + 1])),
        )
    }

    /// The largest film eccentricity ratio of a state.
    pub fn max_eccentricity(x: &[f64; N]) -> f64 {
        let (a, b) = Self::eccentricity_ratios(x);
        b.map_or(a, |b| a.max(b))
    }

    /// `true` when the forcing is 2π-periodic in τ (integer tooth number), so that a
    /// once-per-revolution sample is an exact stroboscopic Poincaré section.
    pub fn is_stroboscopic(&self) -> bool {
        self.base.is_stroboscopic()
    }

    /// Maps the shared states (base indices 0–8 and their velocities) of a state of this
    /// layout to a base-model state.
    pub fn to_base_state(x: &[f64; N]) -> [f64; BASE_STATES] {
        std::array::from_fn(|i| {
            if i < BASE_VELOCITY_OFFSET {
                x[i]
            } else {
                x[i - BASE_VELOCITY_OFFSET + L::DOF]
            }
        })
    }
}

impl<L: Layout, const N: usize, F: FilmForceLaw + Clone> DynamicalSystem<N>
    for ExtendedRotor<L, N, F>
{
    type Inputs = Forcing;

    #[inline]
    fn inputs(&self, t: f64) -> Forcing {
        self.base.forcing(t)
    }

    /// The composition of the components: the base model's with the mesh point on the pinion
    /// (V2) and the shaft split over two stations (V3).
    #[inline(always)]
    fn rhs_with(&self, _t: f64, u: &Forcing, z: &[f64; N], o: &mut [f64; N]) {
        use super::water_gear_rotor::index::*;
        let v = L::DOF;
        let b = &self.base;
        let (station, line, mesh) = (b.station(), b.line_of_action(), b.mesh());
        let housing = Planar::at(z, X_B, v);
        let journal = Planar::at(z, X_J, v);
        let disc = Planar::at(z, X_R, v);
        let gear = Planar::at(z, X_G, v);
        let pinion = L::PINION.map(|p| Planar::at(z, p, v));
        let f = station.film_force(&housing, &journal);
        let (q, vq) = mesh.torsion(z[Q], z[Q + v]);
        // The mesh acts on the pinion with V2, on the disc without.
        let m = pinion.unwrap_or(disc);
        let dl = line.deflection(m.position, gear.position, q, u.error);
        let dld = line.deflection(m.velocity, gear.velocity, vq, u.error_rate);
        let phi = mesh.force(u.mesh_factor, dl, dld);
        let phi_n = line.components(phi);
        o[..v].copy_from_slice(&z[v..]);
        let st = station.accelerations(&housing, &journal, f, disc.position);
        o[X_B + v..X_B + v + 4].copy_from_slice(&st);
        // Shaft force on the disc: k/2 from each journal with V3, k from the one without.
        let shaft = match L::STATION2 {
            Some(b2) => {
                let h2 = Planar::at(z, b2, v);
                let j2 = Planar::at(z, b2 + 2, v);
                let f2 = self.station2.film_force(&h2, &j2);
                let a2 = self.station2.accelerations(&h2, &j2, f2, disc.position);
                o[b2 + v..b2 + v + 4].copy_from_slice(&a2);
                Disc::shaft_two_stations(disc.position, journal.position, j2.position)
            }
            None => Disc::shaft_one_station(disc.position, journal.position),
        };
        // Joint force on the disc with V2 (the mesh is on the pinion), else the mesh force.
        let load = match (L::PINION, pinion) {
            (Some(ip), Some(p)) => {
                let [px, py] = self.pinion.accelerations(&p, &disc, phi_n);
                o[ip + v] = px;
                o[ip + 1 + v] = py;
                self.pinion.load_on_disc(&disc, &p)
            }
            _ => phi_n,
        };
        let [ax, ay] = b
            .disc()
            .accelerations(disc.velocity, shaft, u.cos_spin, u.sin_spin, load);
        o[X_R + v] = ax;
        o[Y_R + v] = ay;
        let [gx, gy] = b.gear().accelerations(&gear, phi_n);
        o[X_G + v] = gx;
        o[Y_G + v] = gy;
        if mesh.is_frozen() {
            o[Q] = 0.0;
            o[Q + v] = 0.0;
        } else {
            o[Q + v] = mesh.torsional_acceleration(phi);
        }
    }

    fn input_period(&self) -> Option<f64> {
        self.base.input_period()
    }

    /// The largest of: the squeeze-film damping rate per unit τ of spec §7.2,
    /// `(σT/s)(1/α_j + 1/α_b)·2π(1+2ε²)/(1−ε²)^{5/2}`, at film 1 and (with V3, with α_b2) at
    /// film 2; and, with V2, the pinion's rate `D/2 + √(D²/4 + K)` with
    /// `K = [κ_p(1+α_p) + κ_m(1+ε_m)(1 + α_p/α_g + α_p/α_e)]/(α_p s²)` (the joint's natural
    /// frequency squared, plus the mesh at peak stiffness) and
    /// `D = [2ξ_p(1+α_p) + 2ξ_m(1 + α_p/α_g + α_p/α_e)]/(α_p s)` \[REC\].
    fn stiffness_rate(&self, z: &[f64; N]) -> Option<f64> {
        use super::water_gear_rotor::index::*;
        let mut rate = self
            .base
            .station()
            .film_rate([z[X_B], z[Y_B]], [z[X_J], z[Y_J]]);
        if let Some(b) = L::STATION2 {
            rate = rate.max(
                self.station2
                    .film_rate([z[b], z[b + 1]], [z[b + 2], z[b + 3]]),
            );
        }
        if L::PINION.is_some() {
            rate = rate.max(self.pinion_rate);
        }
        Some(rate)
    }

    /// Every state evolves, except q and q′ with frozen torsion (V1).
    fn evolving_states(&self) -> [bool; N] {
        let mut m = [true; N];
        if self.base.options().torsion == Torsion::Frozen {
            m[super::water_gear_rotor::index::Q] = false;
            m[super::water_gear_rotor::index::Q + L::DOF] = false;
        }
        m
    }

    /// The film-rupture test of each station alone (a non-finite film coordinate fails it too
    /// and is then reported by [`Self::check_state`] with its index).
    #[inline]
    fn check_step(&self, z: &[f64; N]) -> Result<(), StateFault> {
        use super::water_gear_rotor::index::*;
        let ok1 = self
            .base
            .station()
            .film_intact([z[X_B], z[Y_B]], [z[X_J], z[Y_J]]);
        let ok2 = L::STATION2.is_none_or(|b| {
            self.station2
                .film_intact([z[b], z[b + 1]], [z[b + 2], z[b + 3]])
        });
        if ok1 && ok2 {
            Ok(())
        } else {
            self.check_state(z)
        }
    }

    /// Films that may close inside the eccentricity limit (Level 2) are explained.
    fn explains_faults(&self) -> bool {
        self.base.station().eccentricity_limit_squared() > 1.0
    }

    /// As the base model ([`WaterGearRotor`]'s
    /// `explain_fault`): a non-finite state is [`StateFault::FilmClosed`] when film 1 or (V3)
    /// film 2 is out of range at a stage state of RK4 over the step.
    fn explain_fault(&self, t: f64, last: &[f64; N], dt: f64, fault: StateFault) -> StateFault {
        use super::water_gear_rotor::index::*;
        if !matches!(fault, StateFault::NonFinite { .. }) {
            return fault;
        }
        let v = L::DOF;
        crate::integrate::rk4::find_at_stage_states(self, t, last, dt, |z| {
            let station2 =
                || L::STATION2.and_then(|b| self.station2.closed_film_eccentricity(z, b, v));
            self.base
                .station()
                .closed_film_eccentricity(z, X_B, v)
                .or_else(station2)
        })
        .map_or(fault, |eccentricity_ratio| StateFault::FilmClosed {
            eccentricity_ratio,
        })
    }

    /// Non-finite components, then film rupture at film 1 and (with V3) film 2.
    fn check_state(&self, z: &[f64; N]) -> Result<(), StateFault> {
        use super::water_gear_rotor::index::*;
        if !crate::system::finite_and_within(z, f64::INFINITY) {
            let index = z.iter().position(|v| !v.is_finite()).unwrap_or(0);
            return Err(StateFault::NonFinite { index });
        }
        let limit = self.base.station().eccentricity_limit_squared();
        let films = [Some(X_B), L::STATION2];
        for b in films.into_iter().flatten() {
            let e2 = film_eccentricity_squared([z[b], z[b + 1]], [z[b + 2], z[b + 3]]);
            if e2 >= limit {
                return Err(StateFault::FilmRupture {
                    eccentricity_ratio: e2.sqrt(),
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::response::{run_response, Response, ResponseSettings};
    use crate::integrate::rk4::Rk4Mode;
    use crate::model::bearing::short::capone_force;
    use crate::model::water_gear_rotor::{LineOfAction, VELOCITY_OFFSET};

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

    /// Largest difference between the shared states of a layout's state and a base state.
    fn shared_difference<L: Layout, const N: usize>(x: &[f64; N], b: &[f64; BASE_STATES]) -> f64 {
        let m = ExtendedRotor::<L, N>::to_base_state(x);
        (0..BASE_STATES)
            .map(|i| (m[i] - b[i]).abs())
            .fold(0.0, f64::max)
    }

    /// The state names of every layout follow its index module, velocities prefixed with
    /// `d`, the first nine coincide with the base model's, and the layouts' names agree with
    /// [`RotorLayout::state_names`].
    #[test]
    fn state_names_match_indices() {
        use crate::model::water_gear_rotor::STATE_NAMES;
        fn check(names: &[&str], dof: usize) {
            assert_eq!(names.len(), 2 * dof);
            for i in 0..dof {
                assert_eq!(names[i + dof], format!("d{}", names[i]));
            }
            for i in 0..VELOCITY_OFFSET {
                assert_eq!(names[i], STATE_NAMES[i]);
            }
        }
        check(&EXTENDED_STATE_NAMES, EXT_VELOCITY_OFFSET);
        check(&PINION_STATE_NAMES, PINION_VELOCITY_OFFSET);
        check(&TWO_STATION_STATE_NAMES, TWO_STATION_VELOCITY_OFFSET);
        assert_eq!(EXTENDED_STATE_NAMES[ext_index::X_B2], "x_b2");
        assert_eq!(EXTENDED_STATE_NAMES[ext_index::Y_P], "y_p");
        assert_eq!(PINION_STATE_NAMES[pinion_index::X_P], "x_p");
        assert_eq!(PINION_STATE_NAMES[pinion_index::Y_P], "y_p");
        assert_eq!(TWO_STATION_STATE_NAMES[two_station_index::X_B2], "x_b2");
        assert_eq!(TWO_STATION_STATE_NAMES[two_station_index::Y_J2], "y_j2");
        for (l, n) in [
            (RotorLayout::Base, BASE_STATES),
            (RotorLayout::SeparatePinion, PINION_STATES),
            (RotorLayout::TwoStations, TWO_STATION_STATES),
            (RotorLayout::PinionAndTwoStations, EXTENDED_STATES),
        ] {
            assert_eq!(l.states(), n);
        }
        assert_eq!(
            SeparatePinion::VARIANTS.layout(),
            RotorLayout::SeparatePinion
        );
        assert_eq!(TwoStations::VARIANTS.layout(), RotorLayout::TwoStations);
        assert_eq!(
            PinionAndTwoStations::VARIANTS.layout(),
            RotorLayout::PinionAndTwoStations
        );
    }

    /// Settings of the exact-reduction runs.
    fn reduction_cases() -> [(Parameters, Options); 2] {
        let p_v4 = Parameters {
            housing_quadratic_damping_ns2_per_m2: 5.0e3,
            ..Parameters::default()
        };
        [
            (Parameters::default(), Options::default()),
            (
                p_v4,
                Options {
                    torsion: Torsion::Frozen,
                    line_of_action: LineOfAction::PressureAngle(20.0),
                    ..Options::default()
                },
            ),
        ]
    }

    const REDUCTION_MODES: [Rk4Mode; 2] = [
        Rk4Mode::Plain { probe_interval: 8 },
        Rk4Mode::SubStepped {
            tolerance: 1e-6,
            max_substeps: 4096,
        },
    ];

    /// Oracle: exact reduction of V3 to the base 18-state model. With identical station
    /// parameters (the §11 defaults) and station 2 started at station 1, the symmetric
    /// solution X_j1 = X_j2 is exactly the base model (½a + ½a = a in floating point, and
    /// station 2 repeats station 1's arithmetic). Runs of 30 revolutions, plain RK4 (with the
    /// step-doubling probe) and sub-stepped RK4, at s = 0.5 and 1.0, for the default options
    /// and for frozen torsion + 20° line of action + quadratic damping. Tolerance: none — every
    /// section point and the final state agree bit for bit, station 2 equals station 1 bit
    /// for bit, and the integrator's sub-step and evaluation counts match.
    #[test]
    fn two_stations_reduce_exactly_to_the_base_model() {
        use two_station_index::X_B2;
        const V: usize = TWO_STATION_VELOCITY_OFFSET;
        for (p, o) in &reduction_cases() {
            for s in [0.5, 1.0] {
                let base = WaterGearRotor::new(p, o, s).unwrap();
                let m = TwoStationRotor::new(p, o, s).unwrap();
                let x0 = m.default_initial_state();
                assert_eq!(
                    TwoStationRotor::to_base_state(&x0),
                    base.default_initial_state()
                );
                for mode in REDUCTION_MODES {
                    let st = ResponseSettings {
                        transient_revolutions: 20,
                        recorded_revolutions: 10,
                        mode,
                        ..Default::default()
                    };
                    let rb = run_response(&base, base.default_initial_state(), &st);
                    assert!(rb.report.status.is_ok());
                    let r = run_response(&m, x0, &st);
                    assert!(r.report.status.is_ok());
                    assert_eq!(r.section.points.len(), rb.section.points.len());
                    assert_eq!(r.report.max_substeps, rb.report.max_substeps);
                    assert_eq!(r.report.rhs_evaluations, rb.report.rhs_evaluations);
                    let pairs = r
                        .section
                        .points
                        .iter()
                        .zip(&rb.section.points)
                        .chain(std::iter::once((&r.report.x, &rb.report.x)));
                    for (a, b) in pairs {
                        let mapped = TwoStationRotor::to_base_state(a);
                        for i in 0..BASE_STATES {
                            assert_eq!(mapped[i].to_bits(), b[i].to_bits(), "s={s} {mode:?} {i}");
                        }
                        for i in 0..4 {
                            for off in [0, V] {
                                assert_eq!(a[X_B2 + i + off].to_bits(), a[i + off].to_bits());
                            }
                        }
                    }
                }
            }
        }
    }

    /// Oracle: the same exact reduction one layout up — the V2 + V3 model with identical
    /// stations and station 2 started at station 1 is the V2-only layout (the 30-state model
    /// with V3 made inactive by symmetry), bit for bit on every shared state and the pinion,
    /// with station 2 equal to station 1. Same runs and tolerance (none) as
    /// [`two_stations_reduce_exactly_to_the_base_model`].
    #[test]
    fn pinion_and_two_stations_reduce_exactly_to_the_pinion_layout() {
        const V: usize = EXT_VELOCITY_OFFSET;
        const VP: usize = PINION_VELOCITY_OFFSET;
        for (p, o) in &reduction_cases() {
            for s in [0.5, 1.0] {
                let v2 = PinionRotor::new(p, o, s).unwrap();
                let m = WaterGearRotorExtended::new(p, o, s).unwrap();
                for mode in REDUCTION_MODES {
                    let st = ResponseSettings {
                        transient_revolutions: 20,
                        recorded_revolutions: 10,
                        mode,
                        ..Default::default()
                    };
                    let r2 = run_response(&v2, v2.default_initial_state(), &st);
                    assert!(r2.report.status.is_ok());
                    let r = run_response(&m, m.default_initial_state(), &st);
                    assert!(r.report.status.is_ok());
                    assert_eq!(r.section.points.len(), r2.section.points.len());
                    assert_eq!(r.report.max_substeps, r2.report.max_substeps);
                    assert_eq!(r.report.rhs_evaluations, r2.report.rhs_evaluations);
                    let pairs = r
                        .section
                        .points
                        .iter()
                        .zip(&r2.section.points)
                        .chain(std::iter::once((&r.report.x, &r2.report.x)));
                    for (a, b) in pairs {
                        for off in [(0, 0), (V, VP)] {
                            for i in 0..VELOCITY_OFFSET {
                                assert_eq!(a[i + off.0].to_bits(), b[i + off.1].to_bits());
                            }
                            for i in 0..2 {
                                let (ka, kb) = (ext_index::X_P + i, pinion_index::X_P + i);
                                assert_eq!(a[ka + off.0].to_bits(), b[kb + off.1].to_bits());
                            }
                            for i in 0..4 {
                                let k = ext_index::X_B2 + i + off.0;
                                assert_eq!(a[k].to_bits(), a[i + off.0].to_bits());
                            }
                        }
                    }
                }
            }
        }
    }

    /// The V2 + V3 dimensional equations of the module docs in SI units, written
    /// independently of the model (film force F = F_B·T·f with F_B = μωRL³/(4C²), Ng–Pan
    /// turbulence, Capone film, sinusoidal mesh stiffness, line of action n, quadratic damping
    /// on both housings). Positions `xs` [m] and velocities `vs` [m/s] in the extended index
    /// order; returns the accelerations [m/s²] (and q̈) at time `t` [s].
    fn dimensional_accelerations_v2_v3(
        p: &Parameters,
        n: (f64, f64),
        s: f64,
        t: f64,
        xs: &[f64; 15],
        vs: &[f64; 15],
    ) -> [f64; 15] {
        let k = p.shaft_stiffness_n_per_m;
        let wn = (k / p.rotor_mass_kg).sqrt();
        let w = s * wn;
        let c = p.radial_clearance_m;
        let m_e = p.equivalent_mesh_mass_kg();
        let c_m = 2.0 * p.mesh_damping_ratio * (p.mesh_stiffness_n_per_m * m_e).sqrt();
        let [xb, yb, xj, yj, xr, yr, xg, yg, q, xb2, yb2, xj2, yj2, xp, yp] = *xs;
        let [vxb, vyb, vxj, vyj, vxr, vyr, vxg, vyg, vq, vxb2, vyb2, vxj2, vyj2, vxp, vyp] = *vs;
        let re = p.density_kg_per_m3 * w * p.bearing_radius_m * c / p.viscosity_pa_s;
        let t_factor = (12.0 + 0.0043 * re.powf(0.96)) / 12.0; // Ng–Pan k_z/12
        let f_b =
            p.viscosity_pa_s * w * p.bearing_radius_m * p.bearing_length_m.powi(3) / (4.0 * c * c);
        let film = |xj: f64, xb: f64, yj: f64, yb: f64, vxj: f64, vxb: f64, vyj: f64, vyb: f64| {
            let f = capone_force(
                (xj - xb) / c,
                (yj - yb) / c,
                (vxj - vxb) / (c * w),
                (vyj - vyb) / (c * w),
            );
            (f_b * t_factor * f[0], f_b * t_factor * f[1])
        };
        let (fx1, fy1) = film(xj, xb, yj, yb, vxj, vxb, vyj, vyb);
        let (fx2, fy2) = film(xj2, xb2, yj2, yb2, vxj2, vxb2, vyj2, vyb2);
        let z = p.pinion_teeth;
        let km = p.mesh_stiffness_n_per_m * (1.0 + p.mesh_stiffness_variation * (z * w * t).cos());
        let e = p.transmission_error_m * (z * w * t).sin();
        let ed = p.transmission_error_m * z * w * (z * w * t).cos();
        let (nx, ny) = n;
        // The mesh acts on the pinion.
        let delta = (xp - xg) * nx + (yp - yg) * ny + q - e;
        let delta_d = (vxp - vxg) * nx + (vyp - vyg) * ny + vq - ed;
        let b = p.half_backlash_m;
        let fbl = if delta > b {
            delta - b
        } else if delta < -b {
            delta + b
        } else {
            0.0
        };
        let fm = km * fbl + c_m * delta_d;
        let g = p.gravity_m_per_s2;
        let (mj, mr, mg, mp) = (
            p.journal_mass_kg,
            p.rotor_mass_kg,
            p.gear_mass_kg,
            p.pinion_mass_kg,
        );
        let cq = p.housing_quadratic_damping_ns2_per_m2;
        let housing = |m: f64, cb: f64, k1: f64, k3: f64, x: f64, v: f64, f: f64| {
            (-cb * v - cq * v * v.abs() - k1 * x - k3 * x.powi(3) - f) / m
        };
        let (mb1, cb1, k11, k31) = (
            p.housing_mass_kg,
            p.housing_damping_ns_per_m,
            p.suspension_stiffness_n_per_m,
            p.suspension_cubic_stiffness_n_per_m3,
        );
        let (mb2, cb2, k12, k32) = (
            p.housing2_mass_kg,
            p.housing2_damping_ns_per_m,
            p.suspension2_stiffness_n_per_m,
            p.suspension2_cubic_stiffness_n_per_m3,
        );
        let cj = p.journal_damping_ns_per_m;
        let (kp, cp) = (
            p.pinion_joint_stiffness_n_per_m,
            p.pinion_joint_damping_ns_per_m,
        );
        let rho = p.unbalance_m;
        let (cg, kg) = (
            p.gear_support_damping_ns_per_m,
            p.gear_support_stiffness_n_per_m,
        );
        let cr = p.rotor_damping_ns_per_m;
        [
            housing(mb1, cb1, k11, k31, xb, vxb, fx1),
            housing(mb1, cb1, k11, k31, yb, vyb, fy1) - g,
            (-cj * vxj - k / 2.0 * (xj - xr) + fx1) / mj,
            (-cj * vyj - k / 2.0 * (yj - yr) + fy1) / mj - g,
            (-cr * vxr - k / 2.0 * (xr - xj) - k / 2.0 * (xr - xj2)
                + mr * rho * w * w * (w * t).cos()
                - kp * (xr - xp)
                - cp * (vxr - vxp))
                / mr,
            (-cr * vyr - k / 2.0 * (yr - yj) - k / 2.0 * (yr - yj2)
                + mr * rho * w * w * (w * t).sin()
                - kp * (yr - yp)
                - cp * (vyr - vyp))
                / mr
                - g,
            (-cg * vxg - kg * xg + fm * nx) / mg,
            (-cg * vyg - kg * yg + fm * ny) / mg - g,
            (p.preload_n - fm) / m_e,
            housing(mb2, cb2, k12, k32, xb2, vxb2, fx2),
            housing(mb2, cb2, k12, k32, yb2, vyb2, fy2) - g,
            (-cj * vxj2 - k / 2.0 * (xj2 - xr) + fx2) / mj,
            (-cj * vyj2 - k / 2.0 * (yj2 - yr) + fy2) / mj - g,
            (-cp * (vxp - vxr) - kp * (xp - xr) - fm * nx) / mp,
            (-cp * (vyp - vyr) - kp * (yp - yr) - fm * ny) / mp - g,
        ]
    }

    /// Oracle: the dimensional V2 + V3 equations of the module docs (written independently in
    /// SI above) — the dimensionless right-hand side must reproduce them, x″ = Ẍ/(Cω²), at 200
    /// random states, times and speed ratios, with every station-2 and pinion parameter
    /// different from its station-1 / disc counterpart, quadratic damping on, and a 20° line
    /// of action (so that both mesh components are exercised). Tolerance 1e-10 relative to the
    /// largest acceleration term: the two forms differ only by the order of floating-point
    /// operations (and the phase reduction mod 2π), as in the base model's test.
    #[test]
    fn dimensionless_rhs_reproduces_dimensional_equations_v2_v3() {
        const REL_TOL: f64 = 1e-10;
        let p = Parameters {
            housing2_mass_kg: 7.5,
            suspension2_stiffness_n_per_m: 4.0e7,
            suspension2_cubic_stiffness_n_per_m3: 1.0e14,
            housing2_damping_ns_per_m: 3200.0,
            housing_quadratic_damping_ns2_per_m2: 2.0e4,
            pinion_mass_kg: 3.0,
            pinion_joint_stiffness_n_per_m: 1.5e8,
            pinion_joint_damping_ns_per_m: 800.0,
            ..Parameters::default()
        };
        let o = Options {
            line_of_action: LineOfAction::PressureAngle(20.0),
            ..Options::default()
        };
        let n = (20f64.to_radians().cos(), 20f64.to_radians().sin());
        let mut rng = Rng(11);
        let mut worst = 0.0f64;
        for _ in 0..200 {
            let s = rng.range(0.1, 6.1);
            let m = WaterGearRotorExtended::new(&p, &o, s).unwrap();
            let w = m.groups().spin_rad_s;
            let c = p.radial_clearance_m;
            let tau = rng.range(0.0, 50.0);
            let mut z = [0.0; EXTENDED_STATES];
            for v in z.iter_mut() {
                *v = rng.range(-0.6, 0.6);
            }
            // Keep both journals inside their clearances.
            z[ext_index::X_J] = z[ext_index::X_B] + rng.range(-0.6, 0.6);
            z[ext_index::Y_J] = z[ext_index::Y_B] + rng.range(-0.6, 0.6);
            z[ext_index::X_J2] = z[ext_index::X_B2] + rng.range(-0.6, 0.6);
            z[ext_index::Y_J2] = z[ext_index::Y_B2] + rng.range(-0.6, 0.6);
            let mut dz = [0.0; EXTENDED_STATES];
            m.rhs(tau, &z, &mut dz);
            let xs: [f64; 15] = std::array::from_fn(|i| z[i] * c);
            let vs: [f64; 15] = std::array::from_fn(|i| z[i + EXT_VELOCITY_OFFSET] * c * w);
            let acc = dimensional_accelerations_v2_v3(&p, n, s, tau / w, &xs, &vs);
            let scale = acc.iter().fold(0.0f64, |a, v| a.max(v.abs())) / (c * w * w);
            for i in 0..15 {
                let expected = acc[i] / (c * w * w);
                let got = dz[i + EXT_VELOCITY_OFFSET];
                let err = (got - expected).abs() / scale.max(1.0);
                worst = worst.max(err);
                assert!(err <= REL_TOL, "s={s} i={i}: {got} vs {expected}");
                assert_eq!(dz[i], z[i + EXT_VELOCITY_OFFSET]);
            }
        }
        eprintln!("dimensional V2+V3: worst relative error {worst:e}");
    }

    /// V3 has no hidden symmetry: with the second housing's suspension twice as stiff, the
    /// two film eccentricities differ after 40 revolutions at s = 1 by more than 1e-3 (in
    /// units of C). Threshold 1e-3: well above round-off (identical stations agree exactly,
    /// see `reduces_exactly_to_the_base_model`), well below the O(0.1) film eccentricities.
    #[test]
    fn second_station_asymmetry_matters() {
        const ASYMMETRY_MIN: f64 = 1e-3;
        let d = Parameters::default();
        let p = Parameters {
            suspension2_stiffness_n_per_m: 2.0 * d.suspension_stiffness_n_per_m,
            ..d
        };
        let m = TwoStationRotor::new(&p, &Options::default(), 1.0).unwrap();
        let st = ResponseSettings {
            transient_revolutions: 30,
            recorded_revolutions: 10,
            ..Default::default()
        };
        let r = run_response(&m, m.default_initial_state(), &st);
        assert!(r.report.status.is_ok());
        let (e1, e2) = TwoStationRotor::eccentricity_ratios(&r.report.x);
        let e2 = e2.unwrap();
        eprintln!(
            "V3 asymmetry: e1 = {e1}, e2 = {e2}, |e1 - e2| = {:e}",
            (e1 - e2).abs()
        );
        assert!((e1 - e2).abs() > ASYMMETRY_MIN, "e1 = {e1}, e2 = {e2}");
        let hx = (r.report.x[two_station_index::Y_B] - r.report.x[two_station_index::Y_B2]).abs();
        assert!(hx > ASYMMETRY_MIN, "housing sags should differ: {hx}");
    }

    /// Oracle: the rigid-joint limit. As k_p → ∞ the pinion moves with the disc, and with a
    /// small pinion mass (m_p = 0.01 kg, m_p/m_r = 3e-4) the V2 model tends to the base model.
    /// At s = 1.0 (a period-1 response of the §11 set), the last section point after 40
    /// revolutions of V2 with k_p = 2.5e8, 2.5e9, 2.5e10 N/m (sub-stepped RK4, which handles
    /// the stiff joint) must approach the base model's monotonically, and the stiffest
    /// joint must be within 1e-2 C of it. The residual floor is set by the added pinion mass,
    /// O(m_p/m_r), and by the joint's O(F_m/(k_p C)) static deflection.
    #[test]
    fn stiff_pinion_joint_tends_to_the_base_model() {
        const RIGID_LIMIT_TOL: f64 = 1e-2;
        let s = 1.0;
        let st = ResponseSettings {
            transient_revolutions: 30,
            recorded_revolutions: 10,
            mode: Rk4Mode::SubStepped {
                tolerance: 1e-7,
                max_substeps: 1 << 12,
            },
            ..Default::default()
        };
        let base = WaterGearRotor::new(&Parameters::default(), &Options::default(), s).unwrap();
        let rb = run_response(&base, base.default_initial_state(), &st);
        assert!(rb.report.status.is_ok());
        let pb = rb.section.points.last().unwrap();
        let mut diffs = Vec::new();
        for kp in [2.5e8, 2.5e9, 2.5e10] {
            let p = Parameters {
                pinion_mass_kg: 0.01,
                pinion_joint_stiffness_n_per_m: kp,
                ..Parameters::default()
            };
            let m = PinionRotor::new(&p, &Options::default(), s).unwrap();
            let r: Response<PINION_STATES> = run_response(&m, m.default_initial_state(), &st);
            assert!(r.report.status.is_ok(), "k_p = {kp}: {:?}", r.report.status);
            let d = shared_difference::<SeparatePinion, PINION_STATES>(
                r.section.points.last().unwrap(),
                pb,
            );
            eprintln!(
                "V2 k_p = {kp:e}: difference to base {d:e} (max sub-steps {})",
                r.report.max_substeps
            );
            diffs.push(d);
        }
        assert!(
            diffs[0] > diffs[1] && diffs[1] > diffs[2],
            "not monotone: {diffs:?}"
        );
        assert!(diffs[2] < RIGID_LIMIT_TOL, "{diffs:?}");
    }

    /// The divergence guard reports film rupture at either film (with V3), with the
    /// eccentricity reached, and a non-finite component by its index; the V2-only layout
    /// checks its one film.
    #[test]
    fn check_state_reports_rupture_on_either_film() {
        let m =
            WaterGearRotorExtended::new(&Parameters::default(), &Options::default(), 1.0).unwrap();
        let z0 = m.default_initial_state();
        assert!(m.check_state(&z0).is_ok());
        assert!(m.check_step(&z0).is_ok());
        let mut z1 = z0;
        z1[ext_index::X_J] = 0.99995;
        z1[ext_index::Y_J] = z1[ext_index::Y_B];
        let mut z2 = z0;
        z2[ext_index::X_J2] = 0.99995;
        z2[ext_index::Y_J2] = z2[ext_index::Y_B2];
        for z in [z1, z2] {
            for r in [m.check_state(&z), m.check_step(&z)] {
                match r {
                    Err(StateFault::FilmRupture { eccentricity_ratio }) => {
                        assert!((eccentricity_ratio - 0.99995).abs() < 1e-12)
                    }
                    other => panic!("expected film rupture, got {other:?}"),
                }
            }
        }
        let mut zn = z0;
        zn[ext_index::Y_P + EXT_VELOCITY_OFFSET] = f64::NAN;
        assert_eq!(
            m.check_state(&zn),
            Err(StateFault::NonFinite {
                index: ext_index::Y_P + EXT_VELOCITY_OFFSET
            })
        );
        let single = PinionRotor::new(&Parameters::default(), &Options::default(), 1.0).unwrap();
        let mut zs = single.default_initial_state();
        assert!(single.check_state(&zs).is_ok());
        zs[pinion_index::X_J] = 0.99995;
        zs[pinion_index::Y_J] = zs[pinion_index::Y_B];
        assert!(matches!(
            single.check_step(&zs),
            Err(StateFault::FilmRupture { .. })
        ));
        assert_eq!(PinionRotor::eccentricity_ratios(&zs).1, None);
    }

    /// A closed Level-2 film at either station (V3) is named (`explain_fault`; oracle: the
    /// film law's own status): with the journal of station 1 or of station 2 at ε = 1.5 (a
    /// smooth film, closed there) the non-finite fault becomes `FilmClosed` at ε = 1.5; with
    /// both films open and slow it stays non-finite; the rigid laws never explain.
    #[test]
    fn a_closed_level2_film_at_either_station_is_named() {
        use crate::model::bearing::FilmLaw;
        let mut o = Options {
            film_law: FilmLaw::Level2,
            ..Options::default()
        };
        o.film.rough = None;
        let m = WaterGearRotorExtended::new(&Parameters::default(), &o, 2.3).unwrap();
        assert!(m.explains_faults());
        let rigid =
            WaterGearRotorExtended::new(&Parameters::default(), &Options::default(), 2.3).unwrap();
        assert!(!rigid.explains_faults());
        let nan = StateFault::NonFinite { index: 0 };
        let dt = std::f64::consts::TAU / 600.0;
        let z0 = [0.0; EXTENDED_STATES];
        for y in [ext_index::Y_J, ext_index::Y_J2] {
            let mut z = z0;
            z[y] = -1.5;
            match m.explain_fault(0.0, &z, dt, nan.clone()) {
                StateFault::FilmClosed { eccentricity_ratio } => {
                    assert_eq!(eccentricity_ratio, 1.5)
                }
                other => panic!("expected FilmClosed, got {other:?}"),
            }
        }
        let mut z = z0;
        z[ext_index::Y_J] = -0.4;
        z[ext_index::Y_J2] = -0.4;
        assert_eq!(m.explain_fault(0.0, &z, dt, nan.clone()), nan);
    }

    /// The default start: station 2 at station 1 (V3), the pinion at the disc (V2), q at the
    /// wind-up with frozen torsion; every state evolves except q, q′ with V1. The stiffness
    /// estimate includes the pinion rate only with V2: the V3 layout's, from the symmetric
    /// start, is the base model's rate bit for bit.
    #[test]
    fn default_state_and_stiffness_rate() {
        let o = Options {
            torsion: Torsion::Frozen,
            ..Options::default()
        };
        let p = Parameters::default();
        let both = WaterGearRotorExtended::new(&p, &o, 0.5).unwrap();
        let x = both.default_initial_state();
        assert_eq!(x[ext_index::Y_B2], -0.1);
        assert_eq!(x[ext_index::Y_J2], -0.4);
        assert_eq!(x[ext_index::Y_P], -0.45);
        assert_eq!(x[ext_index::Q], both.frozen_wind_up());
        let held = both.evolving_states().iter().filter(|e| !**e).count();
        assert_eq!(held, 2);
        let v2 = PinionRotor::new(&p, &Options::default(), 0.5).unwrap();
        let x2 = v2.default_initial_state();
        assert_eq!(x2[pinion_index::Y_P], -0.45);
        assert_eq!(x2[pinion_index::X_P], 0.0);
        assert!(v2.evolving_states().iter().all(|e| *e));
        let v3 = TwoStationRotor::new(&p, &o, 0.5).unwrap();
        let x3 = v3.default_initial_state();
        assert_eq!(x3[two_station_index::Y_B2], -0.1);
        assert_eq!(x3[two_station_index::Y_J2], -0.4);
        let base = WaterGearRotor::new(&p, &o, 0.5).unwrap();
        assert_eq!(
            v3.stiffness_rate(&x3),
            base.stiffness_rate(&TwoStationRotor::to_base_state(&x3))
        );
        assert!(both.stiffness_rate(&x).unwrap() >= both.pinion_rate());
        assert!(v2.stiffness_rate(&x2).unwrap() >= v2.pinion_rate());
        assert!(both.pinion_rate() > v3.stiffness_rate(&x3).unwrap());
    }

    /// A study's variants must match the layout it builds: `RotorModel::build` of a layout with
    /// other variants is an error naming the variant keys.
    #[test]
    fn build_rejects_the_wrong_layout() {
        use crate::model::RotorModel;
        let (p, o) = (Parameters::default(), Options::default());
        let e =
            <PinionRotor as RotorModel<PINION_STATES>>::build(&p, &o, TwoStations::VARIANTS, 1.0)
                .unwrap_err()
                .to_string();
        assert!(e.contains("model.pinion / model.stations"), "{e}");
        assert!(<TwoStationRotor as RotorModel<TWO_STATION_STATES>>::build(
            &p,
            &o,
            TwoStations::VARIANTS,
            1.0
        )
        .is_ok());
    }
}
