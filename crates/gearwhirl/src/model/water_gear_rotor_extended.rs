//! The seed-000 bearing–gear–rotor system with the structural variants V2 and V3 of spec
//! `seed000-water-bearing-gear-rotor.md` §2, as flags ([`ExtendedVariants`]).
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
//! A state that an inactive variant does not use (station 2 without V3, the pinion without
//! V2) is held where it is (zero in [`WaterGearRotorExtended::default_initial_state`]) with
//! zero derivatives. Everything else — torsion q, line of action, mesh-stiffness forms,
//! backlash, transmission error, V1 frozen torsion, V4 quadratic damping (on each housing),
//! gravity, the choice of ω_n, the scaling τ = ωt and lengths in units of C — is exactly the
//! base model [`super::water_gear_rotor`], whose [`Parameters`], [`Options`], [`Groups`],
//! [`Forcing`] and film law this model reuses. With both flags off, or with V3 on, identical
//! stations and identical station states, the right-hand side performs the base model's
//! arithmetic operation for operation, so a run reproduces the base model bit for bit.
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

use super::bearing::FilmLaw;
use super::water_gear_rotor::{
    squeeze_coefficient, Forcing, Groups, Options, Parameters, Torsion, WaterGearRotor,
    STATES as BASE_STATES,
};
use crate::error::InputError;
use crate::system::{DynamicalSystem, StateFault};

/// Number of first-order states (15 DOF).
pub const EXTENDED_STATES: usize = 30;

/// Which extensions of the base model are active.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ExtendedVariants {
    /// Variant V2: a separate pinion body elastically joined to the rotor disc.
    pub separate_pinion: bool,
    /// Variant V3: two bearing stations with their own housing parameters (no symmetry).
    pub two_stations: bool,
}

/// Index of each coordinate in the state vector; add [`EXT_VELOCITY_OFFSET`] for its
/// τ-derivative. Indices 0–8 are those of the base model's [`super::water_gear_rotor::index`].
pub mod ext_index {
    /// Bearing housing 1 (bearing geometric centre), horizontal.
    pub const X_B: usize = 0;
    /// Bearing housing 1, vertical.
    pub const Y_B: usize = 1;
    /// Journal 1, horizontal.
    pub const X_J: usize = 2;
    /// Journal 1, vertical.
    pub const Y_J: usize = 3;
    /// Rotor disc (rotor geometric centre), horizontal.
    pub const X_R: usize = 4;
    /// Rotor disc, vertical.
    pub const Y_R: usize = 5;
    /// Large gear centre, horizontal.
    pub const X_G: usize = 6;
    /// Large gear centre, vertical.
    pub const Y_G: usize = 7;
    /// Relative torsional mesh coordinate q = r_p θ_p − r_g θ_g.
    pub const Q: usize = 8;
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

/// Offset from a coordinate's index to its velocity's index.
pub const EXT_VELOCITY_OFFSET: usize = 15;

/// Names of the 30 states, as used in data files (the base model's names, then station 2 and
/// the pinion; velocities prefixed with `d`).
pub const EXTENDED_STATE_NAMES: [&str; EXTENDED_STATES] = [
    "x_b", "y_b", "x_j", "y_j", "x_r", "y_r", "x_g", "y_g", "q", "x_b2", "y_b2", "x_j2", "y_j2",
    "x_p", "y_p", "dx_b", "dy_b", "dx_j", "dy_j", "dx_r", "dy_r", "dx_g", "dy_g", "dq", "dx_b2",
    "dy_b2", "dx_j2", "dy_j2", "dx_p", "dy_p",
];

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

/// Precomputed right-hand-side coefficients of one bearing station.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Station {
    /// 2ξ_b/(α_b s).
    cb1: f64,
    /// 1/(α_b s²).
    cb2: f64,
    /// σT/(α_b s).
    cbf: f64,
    /// c_q C/m_b.
    cbq: f64,
    /// κ_1.
    k1: f64,
    /// κ_3.
    k3: f64,
    /// (σT/s)(1/α_j + 1/α_b), the ε- and law-independent part of the spec §7.2 rate.
    rate: f64,
    /// Film law (for the squeeze coefficient).
    law: FilmLaw,
    /// 24R²/L² (long-bearing unit conversion).
    long_to_short: f64,
}

impl Station {
    /// Housing acceleration (one axis, without gravity), written in the base model's order of
    /// operations.
    #[inline(always)]
    fn housing(&self, v: f64, x: f64, f: f64) -> f64 {
        -self.cb1 * v
            - self.cbq * v * v.abs()
            - (self.k1 * x + self.k3 * x * x * x) * self.cb2
            - self.cbf * f
    }

    /// Squeeze-film damping rate per unit τ (spec §7.2) at the film of this station.
    #[inline]
    fn film_rate(&self, dx: f64, dy: f64) -> f64 {
        let e2 = (dx * dx + dy * dy).min(0.999_999);
        self.rate * squeeze_coefficient(self.law, self.long_to_short, e2)
    }
}

/// The seed-000 model with the V2 and/or V3 extensions at one speed ratio, ready to integrate.
#[derive(Debug, Clone, PartialEq)]
pub struct WaterGearRotorExtended {
    /// The base model at the same parameters: it supplies the groups, the forcing inputs and
    /// the static wind-up, so the shared parts stay identical by construction.
    base: WaterGearRotor,
    variants: ExtendedVariants,
    variant_groups: VariantGroups,
    station1: Station,
    station2: Station,
    // Coefficients shared with the base model (names as in the base file).
    cj1: f64,
    cj2: f64,
    cjf: f64,
    cr1: f64,
    cr2: f64,
    cg1: f64,
    cg2: f64,
    cgf: f64,
    cm1: f64,
    cm2: f64,
    gs: f64,
    f0s: f64,
    inv_ae: f64,
    nx: f64,
    ny: f64,
    q_frozen: f64,
    e_limit2: f64,
    // V2: joint on the disc (2ξ_p/s, κ_p/s²), on the pinion (÷ α_p), and 1/α_p for the mesh.
    cp1: f64,
    cp2: f64,
    cpp1: f64,
    cpp2: f64,
    inv_ap: f64,
    /// Fastest rate of the pinion body per unit τ (V2), see [`DynamicalSystem::stiffness_rate`].
    pinion_rate: f64,
}

impl WaterGearRotorExtended {
    /// Builds the model at speed ratio `s` from validated parameters and options, with the
    /// variants `v` active.
    pub fn new(
        p: &Parameters,
        o: &Options,
        v: ExtendedVariants,
        s: f64,
    ) -> Result<Self, InputError> {
        // Validates p, o and s and computes the base groups.
        let base = WaterGearRotor::new(p, o, s)?;
        let g = *base.groups();
        // Stiffness terms scale with stiffness_scale/s² (see the base model); gravity with G/s².
        let s2 = s * s / g.stiffness_scale;
        let fb = g.sigma / s;
        let (nx, ny) = o.line_of_action.unit_vector();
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
        let station = |alpha_b: f64, xi_b: f64, k1: f64, k3: f64, q: f64| Station {
            cb1: 2.0 * xi_b / (alpha_b * s),
            cb2: 1.0 / (alpha_b * s2),
            cbf: fb * g.turbulence_factor / alpha_b,
            cbq: q,
            k1,
            k3,
            rate: g.sigma * g.turbulence_factor / g.speed_ratio * (1.0 / g.alpha_j + 1.0 / alpha_b),
            law: o.film_law,
            long_to_short: g.long_to_short,
        };
        let station1 = station(g.alpha_b, g.xi_b, g.kappa_1, g.kappa_3, g.quadratic_damping);
        let station2 = station(
            vg.alpha_b2,
            vg.xi_b2,
            vg.kappa_1_2,
            vg.kappa_3_2,
            vg.quadratic_damping_2,
        );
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
        Ok(WaterGearRotorExtended {
            variants: v,
            variant_groups: vg,
            station1,
            station2,
            cj1: 2.0 * g.xi_j / (g.alpha_j * s),
            cj2: 1.0 / (2.0 * g.alpha_j * s2),
            cjf: fb * g.turbulence_factor / g.alpha_j,
            cr1: 2.0 * g.xi_r / s,
            cr2: 1.0 / s2,
            cg1: 2.0 * g.xi_g / (g.alpha_g * s),
            cg2: g.kappa_g / (g.alpha_g * s2),
            cgf: 1.0 / g.alpha_g,
            cm1: g.kappa_m / s2,
            cm2: 2.0 * g.xi_m / s,
            gs: g.gravity / (s * s),
            f0s: g.preload / s2,
            inv_ae: 1.0 / g.alpha_e,
            nx,
            ny,
            q_frozen: base.frozen_wind_up(),
            e_limit2: o.eccentricity_limit * o.eccentricity_limit,
            cp1: 2.0 * vg.xi_p / s,
            cp2: vg.kappa_p / s2,
            cpp1: 2.0 * vg.xi_p / (ap * s),
            cpp2: vg.kappa_p / (ap * s2),
            inv_ap: 1.0 / ap,
            pinion_rate,
            base,
        })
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

    /// The active variants.
    pub fn variants(&self) -> ExtendedVariants {
        self.variants
    }

    /// Static wind-up q₀ = β + f̂₀/κ_m of variant V1.
    pub fn frozen_wind_up(&self) -> f64 {
        self.q_frozen
    }

    /// The spec §11 initial state (y_b = −0.1, y_j = −0.4, y_r = −0.45, all else 0). With V3
    /// station 2 starts where station 1 does; with V2 the pinion starts at the disc position;
    /// inactive states are 0. With frozen torsion, q starts at its static wind-up.
    pub fn default_initial_state(&self) -> [f64; EXTENDED_STATES] {
        use ext_index::*;
        let mut x = [0.0; EXTENDED_STATES];
        x[Y_B] = -0.1;
        x[Y_J] = -0.4;
        x[Y_R] = -0.45;
        if self.variants.two_stations {
            x[X_B2] = x[X_B];
            x[Y_B2] = x[Y_B];
            x[X_J2] = x[X_J];
            x[Y_J2] = x[Y_J];
        }
        if self.variants.separate_pinion {
            x[X_P] = x[X_R];
            x[Y_P] = x[Y_R];
        }
        if self.base.options().torsion == Torsion::Frozen {
            x[Q] = self.q_frozen;
        }
        x
    }

    /// Film eccentricity ratios |(x_j − x_b, y_j − y_b)| of station 1 and station 2 (the
    /// second is that of the held states when V3 is off, 0 from the default start).
    pub fn eccentricity_ratios(x: &[f64; EXTENDED_STATES]) -> (f64, f64) {
        use ext_index::*;
        (
            (x[X_J] - x[X_B]).hypot(x[Y_J] - x[Y_B]),
            (x[X_J2] - x[X_B2]).hypot(x[Y_J2] - x[Y_B2]),
        )
    }

    /// `true` when the forcing is 2π-periodic in τ (integer tooth number), so that a
    /// once-per-revolution sample is an exact stroboscopic Poincaré section.
    pub fn is_stroboscopic(&self) -> bool {
        self.base.is_stroboscopic()
    }

    /// Maps the shared states (base indices 0–8 and their velocities) of an extended state to
    /// a base-model state.
    pub fn to_base_state(x: &[f64; EXTENDED_STATES]) -> [f64; BASE_STATES] {
        use super::water_gear_rotor::VELOCITY_OFFSET as V;
        std::array::from_fn(|i| {
            if i < V {
                x[i]
            } else {
                x[i - V + EXT_VELOCITY_OFFSET]
            }
        })
    }

    /// Film force (f_x, f_y) in units of F_B of the station whose housing and journal sit at
    /// indices `b` and `j`.
    #[inline(always)]
    fn film(&self, z: &[f64; EXTENDED_STATES], b: usize, j: usize) -> [f64; 2] {
        const V: usize = EXT_VELOCITY_OFFSET;
        self.base.options().film_law.force_unit_spin(
            z[j] - z[b],
            z[j + 1] - z[b + 1],
            z[j + V] - z[b + V],
            z[j + 1 + V] - z[b + 1 + V],
            self.base.groups().long_to_short,
        )
    }

    /// Backlash dead-zone function f_b(δ) (spec §6), or δ when backlash is off.
    #[inline(always)]
    fn dead_zone(&self, d: f64) -> f64 {
        if !self.base.options().backlash {
            return d;
        }
        let b = self.base.groups().backlash;
        if d > b {
            d - b
        } else if d < -b {
            d + b
        } else {
            0.0
        }
    }
}

impl DynamicalSystem<EXTENDED_STATES> for WaterGearRotorExtended {
    type Inputs = Forcing;

    #[inline]
    fn inputs(&self, t: f64) -> Forcing {
        self.base.inputs(t)
    }

    #[inline(always)]
    fn rhs_with(
        &self,
        _t: f64,
        u: &Forcing,
        z: &[f64; EXTENDED_STATES],
        o: &mut [f64; EXTENDED_STATES],
    ) {
        use ext_index::*;
        const V: usize = EXT_VELOCITY_OFFSET;
        let two = self.variants.two_stations;
        let pin = self.variants.separate_pinion;
        let [fx, fy] = self.film(z, X_B, X_J);
        let frozen = self.base.options().torsion == Torsion::Frozen;
        let (q, vq) = if frozen {
            (self.q_frozen, 0.0)
        } else {
            (z[Q], z[Q + V])
        };
        // The mesh acts on the pinion with V2, on the disc without.
        let (mx, my) = if pin { (X_P, Y_P) } else { (X_R, Y_R) };
        let dl = (z[mx] - z[X_G]) * self.nx + (z[my] - z[Y_G]) * self.ny + q - u.error;
        let dld = (z[mx + V] - z[X_G + V]) * self.nx + (z[my + V] - z[Y_G + V]) * self.ny + vq
            - u.error_rate;
        let fm = self.cm1 * u.mesh_factor * self.dead_zone(dl) + self.cm2 * dld;
        o[..V].copy_from_slice(&z[V..]);
        // Station 1 (housing and journal), in the base model's order of operations.
        let s1 = &self.station1;
        o[X_B + V] = s1.housing(z[X_B + V], z[X_B], fx);
        o[Y_B + V] = s1.housing(z[Y_B + V], z[Y_B], fy) - self.gs;
        o[X_J + V] = -self.cj1 * z[X_J + V] - (z[X_J] - z[X_R]) * self.cj2 + self.cjf * fx;
        o[Y_J + V] =
            -self.cj1 * z[Y_J + V] - (z[Y_J] - z[Y_R]) * self.cj2 + self.cjf * fy - self.gs;
        // Shaft force on the disc: k/2 from each journal with V3, k from the one without
        // (½a + ½a = a exactly, so identical stations reproduce the base bits).
        let (shx, shy) = if two {
            let [fx2, fy2] = self.film(z, X_B2, X_J2);
            let s2 = &self.station2;
            o[X_B2 + V] = s2.housing(z[X_B2 + V], z[X_B2], fx2);
            o[Y_B2 + V] = s2.housing(z[Y_B2 + V], z[Y_B2], fy2) - self.gs;
            o[X_J2 + V] = -self.cj1 * z[X_J2 + V] - (z[X_J2] - z[X_R]) * self.cj2 + self.cjf * fx2;
            o[Y_J2 + V] =
                -self.cj1 * z[Y_J2 + V] - (z[Y_J2] - z[Y_R]) * self.cj2 + self.cjf * fy2 - self.gs;
            (
                0.5 * (z[X_R] - z[X_J]) + 0.5 * (z[X_R] - z[X_J2]),
                0.5 * (z[Y_R] - z[Y_J]) + 0.5 * (z[Y_R] - z[Y_J2]),
            )
        } else {
            for i in [X_B2, Y_B2, X_J2, Y_J2] {
                o[i] = 0.0;
                o[i + V] = 0.0;
            }
            (z[X_R] - z[X_J], z[Y_R] - z[Y_J])
        };
        // Joint force on the disc with V2 (the mesh is on the pinion), else the mesh force.
        let (dx, dy) = if pin {
            let jx = self.cp1 * (z[X_R + V] - z[X_P + V]) + self.cp2 * (z[X_R] - z[X_P]);
            let jy = self.cp1 * (z[Y_R + V] - z[Y_P + V]) + self.cp2 * (z[Y_R] - z[Y_P]);
            o[X_P + V] = -self.cpp1 * (z[X_P + V] - z[X_R + V])
                - self.cpp2 * (z[X_P] - z[X_R])
                - fm * self.nx * self.inv_ap;
            o[Y_P + V] = -self.cpp1 * (z[Y_P + V] - z[Y_R + V])
                - self.cpp2 * (z[Y_P] - z[Y_R])
                - fm * self.ny * self.inv_ap
                - self.gs;
            (jx, jy)
        } else {
            for i in [X_P, Y_P] {
                o[i] = 0.0;
                o[i + V] = 0.0;
            }
            (fm * self.nx, fm * self.ny)
        };
        let rho = self.base.groups().unbalance;
        o[X_R + V] = -self.cr1 * z[X_R + V] - shx * self.cr2 + rho * u.cos_spin - dx;
        o[Y_R + V] = -self.cr1 * z[Y_R + V] - shy * self.cr2 + rho * u.sin_spin - dy - self.gs;
        o[X_G + V] = -self.cg1 * z[X_G + V] - self.cg2 * z[X_G] + fm * self.nx * self.cgf;
        o[Y_G + V] = -self.cg1 * z[Y_G + V] - self.cg2 * z[Y_G] + fm * self.ny * self.cgf - self.gs;
        if frozen {
            o[Q] = 0.0;
            o[Q + V] = 0.0;
        } else {
            o[Q + V] = (self.f0s - fm) * self.inv_ae;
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
    fn stiffness_rate(&self, z: &[f64; EXTENDED_STATES]) -> Option<f64> {
        use ext_index::*;
        let mut rate = self.station1.film_rate(z[X_J] - z[X_B], z[Y_J] - z[Y_B]);
        if self.variants.two_stations {
            rate = rate.max(
                self.station2
                    .film_rate(z[X_J2] - z[X_B2], z[Y_J2] - z[Y_B2]),
            );
        }
        if self.variants.separate_pinion {
            rate = rate.max(self.pinion_rate);
        }
        Some(rate)
    }

    /// Held states: station 2 without V3, the pinion without V2, q and q′ with frozen torsion
    /// (V1). Their derivatives are zero and the right-hand side reads none of them.
    fn evolving_states(&self) -> [bool; EXTENDED_STATES] {
        use ext_index::*;
        const V: usize = EXT_VELOCITY_OFFSET;
        let mut m = [true; EXTENDED_STATES];
        let mut hold = |i: usize| {
            m[i] = false;
            m[i + V] = false;
        };
        if !self.variants.two_stations {
            for i in [X_B2, Y_B2, X_J2, Y_J2] {
                hold(i);
            }
        }
        if !self.variants.separate_pinion {
            for i in [X_P, Y_P] {
                hold(i);
            }
        }
        if self.base.options().torsion == Torsion::Frozen {
            hold(Q);
        }
        m
    }

    /// The film-rupture test of each active station alone (a non-finite film coordinate fails
    /// it too and is then reported by [`Self::check_state`] with its index).
    #[inline]
    fn check_step(&self, z: &[f64; EXTENDED_STATES]) -> Result<(), StateFault> {
        use ext_index::*;
        let e2 = |b: usize, j: usize| {
            let dx = z[j] - z[b];
            let dy = z[j + 1] - z[b + 1];
            dx * dx + dy * dy
        };
        let ok1 = e2(X_B, X_J) < self.e_limit2;
        let ok2 = !self.variants.two_stations || e2(X_B2, X_J2) < self.e_limit2;
        if ok1 && ok2 {
            Ok(())
        } else {
            self.check_state(z)
        }
    }

    /// Non-finite components, then film rupture at film 1 and (with V3) film 2.
    fn check_state(&self, z: &[f64; EXTENDED_STATES]) -> Result<(), StateFault> {
        use ext_index::*;
        if !crate::system::finite_and_within(z, f64::INFINITY) {
            let index = z.iter().position(|v| !v.is_finite()).unwrap_or(0);
            return Err(StateFault::NonFinite { index });
        }
        let stations: &[(usize, usize)] = if self.variants.two_stations {
            &[(X_B, X_J), (X_B2, X_J2)]
        } else {
            &[(X_B, X_J)]
        };
        for &(b, j) in stations {
            let dx = z[j] - z[b];
            let dy = z[j + 1] - z[b + 1];
            let e2 = dx * dx + dy * dy;
            if e2 >= self.e_limit2 {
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

    const BOTH_OFF: ExtendedVariants = ExtendedVariants {
        separate_pinion: false,
        two_stations: false,
    };
    const V3_ONLY: ExtendedVariants = ExtendedVariants {
        separate_pinion: false,
        two_stations: true,
    };
    const V2_ONLY: ExtendedVariants = ExtendedVariants {
        separate_pinion: true,
        two_stations: false,
    };
    const BOTH_ON: ExtendedVariants = ExtendedVariants {
        separate_pinion: true,
        two_stations: true,
    };

    /// Largest difference between the shared states of an extended and a base state.
    fn shared_difference(x: &[f64; EXTENDED_STATES], b: &[f64; BASE_STATES]) -> f64 {
        let m = WaterGearRotorExtended::to_base_state(x);
        (0..BASE_STATES)
            .map(|i| (m[i] - b[i]).abs())
            .fold(0.0, f64::max)
    }

    /// The state names follow the index module, velocities prefixed with `d`, and the first
    /// nine coincide with the base model's.
    #[test]
    fn state_names_match_indices() {
        use crate::model::water_gear_rotor::STATE_NAMES;
        for i in 0..EXT_VELOCITY_OFFSET {
            assert_eq!(
                EXTENDED_STATE_NAMES[i + EXT_VELOCITY_OFFSET],
                format!("d{}", EXTENDED_STATE_NAMES[i])
            );
        }
        for i in 0..VELOCITY_OFFSET {
            assert_eq!(EXTENDED_STATE_NAMES[i], STATE_NAMES[i]);
        }
        assert_eq!(EXTENDED_STATE_NAMES[ext_index::X_B2], "x_b2");
        assert_eq!(EXTENDED_STATE_NAMES[ext_index::Y_P], "y_p");
    }

    /// Oracle: exact reduction to the base 18-state model. (a) With both flags off the
    /// extended right-hand side is the base one plus held zero states. (b) With V3 on,
    /// identical station parameters (the §11 defaults) and station 2 started at station 1,
    /// the symmetric solution X_j1 = X_j2 is exactly the base model (½a + ½a = a in floating
    /// point, and station 2 repeats station 1's arithmetic). Runs of 30 revolutions, plain RK4
    /// (with the step-doubling probe) and sub-stepped RK4, at s = 0.5 and 1.0, for the
    /// default options and for frozen torsion + 20° line of action + quadratic damping.
    /// Tolerance 1e-12 on every section point and the final state, state by state: the
    /// arithmetic is the base model's up to the order of independent operations (in fact
    /// the runs agree bit for bit, and the integrator's sub-step and evaluation counts match).
    #[test]
    fn reduces_exactly_to_the_base_model() {
        const REDUCTION_TOL: f64 = 1e-12;
        let p_v4 = Parameters {
            housing_quadratic_damping_ns2_per_m2: 5.0e3,
            ..Parameters::default()
        };
        let cases = [
            (Parameters::default(), Options::default()),
            (
                p_v4,
                Options {
                    torsion: Torsion::Frozen,
                    line_of_action: LineOfAction::PressureAngle(20.0),
                    ..Options::default()
                },
            ),
        ];
        let modes = [
            Rk4Mode::Plain { probe_interval: 8 },
            Rk4Mode::SubStepped {
                tolerance: 1e-6,
                max_substeps: 4096,
            },
        ];
        let mut worst = 0.0f64;
        for (p, o) in &cases {
            for s in [0.5, 1.0] {
                let base = WaterGearRotor::new(p, o, s).unwrap();
                for mode in modes {
                    let st = ResponseSettings {
                        transient_revolutions: 20,
                        recorded_revolutions: 10,
                        mode,
                        ..Default::default()
                    };
                    let rb = run_response(&base, base.default_initial_state(), &st);
                    assert!(rb.report.status.is_ok());
                    for v in [BOTH_OFF, V3_ONLY] {
                        let m = WaterGearRotorExtended::new(p, o, v, s).unwrap();
                        let x0 = m.default_initial_state();
                        assert_eq!(
                            WaterGearRotorExtended::to_base_state(&x0),
                            base.default_initial_state()
                        );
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
                            let d = shared_difference(a, b);
                            worst = worst.max(d);
                            assert!(d <= REDUCTION_TOL, "s={s} {v:?} {mode:?}: {d:e}");
                            for i in 0..EXT_VELOCITY_OFFSET - VELOCITY_OFFSET {
                                for off in [0, EXT_VELOCITY_OFFSET] {
                                    let k = ext_index::X_B2 + i + off;
                                    if v.two_stations && i < 4 {
                                        // Station 2 equals station 1.
                                        assert_eq!(a[k], a[i + off], "state {k}");
                                    } else {
                                        // Held states stay exactly zero.
                                        assert_eq!(a[k], 0.0, "state {k}");
                                    }
                                }
                            }
                        }
                    }
                }
            }
        }
        eprintln!("reduction: worst shared-state difference {worst:e}");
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
            let m = WaterGearRotorExtended::new(&p, &o, BOTH_ON, s).unwrap();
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
        let m = WaterGearRotorExtended::new(&p, &Options::default(), V3_ONLY, 1.0).unwrap();
        let st = ResponseSettings {
            transient_revolutions: 30,
            recorded_revolutions: 10,
            ..Default::default()
        };
        let r = run_response(&m, m.default_initial_state(), &st);
        assert!(r.report.status.is_ok());
        let (e1, e2) = WaterGearRotorExtended::eccentricity_ratios(&r.report.x);
        eprintln!(
            "V3 asymmetry: e1 = {e1}, e2 = {e2}, |e1 - e2| = {:e}",
            (e1 - e2).abs()
        );
        assert!((e1 - e2).abs() > ASYMMETRY_MIN, "e1 = {e1}, e2 = {e2}");
        let hx = (r.report.x[ext_index::Y_B] - r.report.x[ext_index::Y_B2]).abs();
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
            let m = WaterGearRotorExtended::new(&p, &Options::default(), V2_ONLY, s).unwrap();
            let r: Response<EXTENDED_STATES> = run_response(&m, m.default_initial_state(), &st);
            assert!(r.report.status.is_ok(), "k_p = {kp}: {:?}", r.report.status);
            let d = shared_difference(r.section.points.last().unwrap(), pb);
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
    /// eccentricity reached, and a non-finite component by its index; without V3 the held
    /// station-2 states are not checked.
    #[test]
    fn check_state_reports_rupture_on_either_film() {
        let m =
            WaterGearRotorExtended::new(&Parameters::default(), &Options::default(), BOTH_ON, 1.0)
                .unwrap();
        let z0 = m.default_initial_state();
        assert!(m.check_state(&z0).is_ok());
        let mut z1 = z0;
        z1[ext_index::X_J] = 0.99995;
        z1[ext_index::Y_J] = z1[ext_index::Y_B];
        let mut z2 = z0;
        z2[ext_index::X_J2] = 0.99995;
        z2[ext_index::Y_J2] = z2[ext_index::Y_B2];
        for z in [z1, z2] {
            match m.check_state(&z) {
                Err(StateFault::FilmRupture { eccentricity_ratio }) => {
                    assert!((eccentricity_ratio - 0.99995).abs() < 1e-12)
                }
                other => panic!("expected film rupture, got {other:?}"),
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
        let single =
            WaterGearRotorExtended::new(&Parameters::default(), &Options::default(), V2_ONLY, 1.0)
                .unwrap();
        assert!(single.check_state(&z2).is_ok());
        assert!(single.check_state(&z1).is_err());
    }

    /// The default start: station 2 at station 1 (V3), the pinion at the disc (V2), inactive
    /// states 0, q at the wind-up with frozen torsion; and the stiffness estimate includes the
    /// pinion rate only with V2 (it is the base model's rate without).
    #[test]
    fn default_state_and_stiffness_rate() {
        let o = Options {
            torsion: Torsion::Frozen,
            ..Options::default()
        };
        let p = Parameters::default();
        let both = WaterGearRotorExtended::new(&p, &o, BOTH_ON, 0.5).unwrap();
        let x = both.default_initial_state();
        assert_eq!(x[ext_index::Y_B2], -0.1);
        assert_eq!(x[ext_index::Y_J2], -0.4);
        assert_eq!(x[ext_index::Y_P], -0.45);
        assert_eq!(x[ext_index::Q], both.frozen_wind_up());
        let off = WaterGearRotorExtended::new(&p, &o, BOTH_OFF, 0.5).unwrap();
        let x0 = off.default_initial_state();
        assert!(x0[ext_index::X_B2..=ext_index::Y_P]
            .iter()
            .all(|&v| v == 0.0));
        let base = WaterGearRotor::new(&p, &o, 0.5).unwrap();
        assert_eq!(
            off.stiffness_rate(&x0),
            base.stiffness_rate(&WaterGearRotorExtended::to_base_state(&x0))
        );
        assert!(both.stiffness_rate(&x).unwrap() >= both.pinion_rate);
        assert!(both.pinion_rate > off.stiffness_rate(&x0).unwrap());
    }
}
