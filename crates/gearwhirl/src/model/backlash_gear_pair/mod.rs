//! The seed-001 spur gear pair with backlash on short journal bearings (spec
//! `seed001-backlash-gear-pair.md` §2–§6).
//!
//! Six degrees of freedom q = [x_p, y_p, θ_p, x_g, y_g, θ_g] in SI units (m, rad), written as a
//! [`SecondOrderSystem<6>`]: M q̈ = f(t, q, q̇) with M = diag(m_p, m_p, J_p, m_g, m_g, J_g) and
//! f = F_m + F_bc + F_u + F_s − C q̇ − K q (spec §5).
//!
//! - Frame (spec §2.2): origin at the design pinion bearing centre, e₁ towards the design gear
//!   bearing centre, e₂ = e₃ × e₁; x_i, y_i are journal displacements from their own (shifted)
//!   bearing centres, θ_i vibratory rotations positive in each wheel's running sense.
//! - The pinion spins at ω_p = s|ω_p| about +e₃ (s = +1 for "ccw"), the gear at
//!   ω_g = −s|ω_p| z_p/z_g (spec §2.3). These signed speeds enter the bearings.
//! - F_m: the two-flank mesh of [`mesh`] (spec §3). F_bc: n_b identical short bearings per
//!   shaft, the signed Capone law [`crate::model::bearing::short::capone_force_signed`] (default; any
//!   [`crate::model::bearing::film::FilmForceLaw`] by `bearing_film_law`) in units of μRL³/(4C²) times n_b
//!   (spec §4). F_u: unbalance m_i ε_i ω_i² (cos, sin)(ω_i t + ψ_i) with signed ω_i. F_s:
//!   gravity m_i g (cos γ, sin γ) (γ = `gravity_direction_deg`, default −90°) and the static
//!   torques: pinion driving f_torq^p = T, f_torq^g = −T r_g^b/r_p^b; gear driving
//!   f_torq^g = T, f_torq^p = −T r_p^b/r_g^b. K = diag(0, 0, κ_p, 0, 0, κ_g) acts on the
//!   vibratory rotations about zero (the static torques are external loads, not a preload of
//!   the shaft springs), C = diag(c_l, c_l, ς_p, c_l, c_l, ς_g).
//! - Mesh damping c_m = 2 ζ_m √(k̄ m_e), m_e = J_p J_g/(J_p (r_g^b)² + J_g (r_p^b)²).
//!
//! The tangent is analytic for the mesh and the linear terms and uses central differences
//! with the spec §4.2 steps (10⁻⁶C, 10⁻⁶C·max(|ω|, 1)) for the bearings.

pub mod equilibrium;
pub mod mesh;
pub mod parameters;
#[cfg(test)]
mod tests;

use crate::error::InputError;
use crate::model::bearing::film::{Film, FilmForceLaw, JournalKinematics};
use crate::second_order::SecondOrderSystem;
use crate::system::StateFault;
use mesh::{GearGeometry, Mesh, MeshState, StiffnessWave};
use parameters::{BearingFilmLaw, DrivingWheel, GearPairParameters, OperatingPoint};
use std::f64::consts::TAU;

/// Degrees of freedom.
pub const DOF: usize = 6;
/// First-order states (positions and velocities).
pub const STATES: usize = 12;
/// Index of x_p (pinion journal, along e₁) in q.
pub const XP: usize = 0;
/// Index of y_p (pinion journal, along e₂).
pub const YP: usize = 1;
/// Index of θ_p (pinion vibratory rotation, in its running sense).
pub const TP: usize = 2;
/// Index of x_g (gear journal, along e₁).
pub const XG: usize = 3;
/// Index of y_g (gear journal, along e₂).
pub const YG: usize = 4;
/// Index of θ_g (gear vibratory rotation, in its running sense).
pub const TG: usize = 5;

/// A 6 × 6 matrix (row-major nested arrays).
pub type Matrix = crate::second_order::Matrix<DOF>;

/// Names of the 12 first-order states (data-file column names).
pub fn state_names() -> &'static [&'static str; STATES] {
    &[
        "x_p", "y_p", "theta_p", "x_g", "y_g", "theta_g", "xd_p", "yd_p", "thetad_p", "xd_g",
        "yd_g", "thetad_g",
    ]
}

/// Film-rupture limit of [`BacklashGearPair::check_state`]: an eccentricity ratio at which
/// the closed-form film force is already ~10⁴ times its value at ε = 0.5 and its conditioning
/// is lost as d = 1 − ε² → 0.
pub const FILM_RUPTURE_ECCENTRICITY: f64 = 0.99;

/// Explicit-time inputs at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearPairInputs {
    /// Drive-side stiffness k(t) \[N/m\].
    pub drive_stiffness: f64,
    /// Back-side stiffness k_b(t) = k(t + γ_b T_m) \[N/m\].
    pub back_stiffness: f64,
    /// Static transmission error e(t) \[m\].
    pub transmission_error: f64,
    /// Its rate ė(t) \[m/s\].
    pub transmission_error_rate: f64,
    /// Unbalance forces [F_x^p, F_y^p, F_x^g, F_y^g] \[N\].
    pub unbalance: [f64; 4],
}

/// The seed-001 backlash gear pair on journal bearings (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct BacklashGearPair {
    parameters: GearPairParameters,
    operating: OperatingPoint,
    geometry: GearGeometry,
    wave: StiffnessWave,
    mesh: Mesh,
    omega_p: f64,
    omega_g: f64,
    omega_m: f64,
    clearance: f64,
    /// n_b μ R L³/(4C²) \[N·s\].
    bearing_scale: f64,
    /// Film laws of the pinion and the gear journal (each built for its shaft speed).
    films: [Film; 2],
    mass: [f64; DOF],
    static_force: [f64; DOF],
    stiffness: [f64; DOF],
    damping: [f64; DOF],
    /// m_i ε_i ω_i² \[N\].
    unbalance_amplitude: [f64; 2],
    /// ψ_i \[rad\].
    unbalance_phase: [f64; 2],
    /// (e_n, φ_n \[rad\]) of the transmission-error harmonics.
    ste: Vec<(f64, f64)>,
}

impl BacklashGearPair {
    /// Builds the model, validating parameters and operating point first.
    pub fn new(p: &GearPairParameters, op: &OperatingPoint) -> Result<Self, InputError> {
        p.validate(op)?;
        let geometry = GearGeometry::new(p);
        let wave = StiffnessWave::new(p, geometry.contact_ratio);
        let s = p.pinion_rotation.sign();
        let speed = op.pinion_speed_rpm * TAU / 60.0;
        let omega_p = s * speed;
        let omega_g = -s * speed * f64::from(p.pinion_teeth) / f64::from(p.gear_teeth);
        let omega_m = f64::from(p.pinion_teeth) * speed;
        let (rp, rg) = (geometry.pinion_base_radius, geometry.gear_base_radius);
        let (jp, jg) = (p.pinion_inertia_kg_m2, p.gear_inertia_kg_m2);
        let m_e = jp * jg / (jp * rg * rg + jg * rp * rp);
        let c_m = 2.0 * p.mesh_damping_ratio * (p.mesh_stiffness_n_per_m * m_e).sqrt();
        let mesh = Mesh::new(p, &geometry, c_m);
        let c = p.bearing_clearance_m;
        let bearing_scale = f64::from(p.bearings_per_shaft)
            * p.viscosity_pa_s
            * p.bearing_radius_m
            * p.bearing_length_m.powi(3)
            / (4.0 * c * c);
        let films = [
            bearing_film(p, omega_p.abs())?,
            bearing_film(p, omega_g.abs())?,
        ];
        let t = op.input_torque_nm;
        let (tp, tg) = match p.driving_wheel {
            DrivingWheel::Pinion => (t, -t * rg / rp),
            DrivingWheel::Gear => (-t * rp / rg, t),
        };
        let (gs, gc) = p.gravity_direction_deg.to_radians().sin_cos();
        let g = p.gravity_m_s2;
        let (mp, mg) = (p.pinion_mass_kg, p.gear_mass_kg);
        Ok(BacklashGearPair {
            parameters: p.clone(),
            operating: *op,
            geometry,
            wave,
            mesh,
            omega_p,
            omega_g,
            omega_m,
            clearance: c,
            bearing_scale,
            films,
            mass: [mp, mp, jp, mg, mg, jg],
            static_force: [mp * g * gc, mp * g * gs, tp, mg * g * gc, mg * g * gs, tg],
            stiffness: [
                0.0,
                0.0,
                p.pinion_torsional_stiffness_nm_per_rad,
                0.0,
                0.0,
                p.gear_torsional_stiffness_nm_per_rad,
            ],
            damping: [
                p.lateral_damping_ns_per_m,
                p.lateral_damping_ns_per_m,
                p.pinion_torsional_damping_nms_per_rad,
                p.lateral_damping_ns_per_m,
                p.lateral_damping_ns_per_m,
                p.gear_torsional_damping_nms_per_rad,
            ],
            unbalance_amplitude: [
                mp * p.pinion_unbalance_m * omega_p * omega_p,
                mg * p.gear_unbalance_m * omega_g * omega_g,
            ],
            unbalance_phase: [
                p.pinion_unbalance_phase_deg.to_radians(),
                p.gear_unbalance_phase_deg.to_radians(),
            ],
            ste: p
                .ste_m
                .iter()
                .map(|h| (h.amplitude_m, h.phase_deg.to_radians()))
                .collect(),
        })
    }

    /// The same parameters at another operating point (validated; for sweeps).
    pub fn with_operating(&self, op: OperatingPoint) -> Result<Self, InputError> {
        Self::new(&self.parameters, &op)
    }

    /// The parameters.
    pub fn parameters(&self) -> &GearPairParameters {
        &self.parameters
    }

    /// The operating point.
    pub fn operating(&self) -> &OperatingPoint {
        &self.operating
    }

    /// The gear geometry.
    pub fn geometry(&self) -> &GearGeometry {
        &self.geometry
    }

    /// The stiffness waveform.
    pub fn stiffness_wave(&self) -> &StiffnessWave {
        &self.wave
    }

    /// The mesh kernel.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Signed pinion speed ω_p = s|ω_p| \[rad/s\].
    pub fn pinion_speed_rad_s(&self) -> f64 {
        self.omega_p
    }

    /// Signed gear speed ω_g = −s|ω_p| z_p/z_g \[rad/s\].
    pub fn gear_speed_rad_s(&self) -> f64 {
        self.omega_g
    }

    /// Mesh frequency ω_m/2π = z_p|ω_p|/2π \[Hz\].
    pub fn mesh_frequency_hz(&self) -> f64 {
        self.omega_m / TAU
    }

    /// Mesh period T_m = 2π/ω_m \[s\].
    pub fn mesh_period(&self) -> f64 {
        TAU / self.omega_m
    }

    /// Signed static mesh force F_st \[N\]: T/r_p^b (pinion driving) or −T/r_g^b (gear driving).
    pub fn static_mesh_force(&self) -> f64 {
        self.geometry
            .static_mesh_force(&self.parameters, self.operating.input_torque_nm)
    }

    /// Mesh damping c_m \[N·s/m\].
    pub fn mesh_damping(&self) -> f64 {
        self.mesh.damping()
    }

    /// Radial clearance C \[m\].
    pub fn clearance(&self) -> f64 {
        self.clearance
    }

    /// Static loads F_s = [m_p g cos γ, m_p g sin γ, f_torq^p, m_g g cos γ, m_g g sin γ,
    /// f_torq^g] \[N, N·m\].
    pub fn static_loads(&self) -> [f64; DOF] {
        self.static_force
    }

    /// The time-averaged inputs of a quasistatic solve: k_d = k_b = k̄, e = e₀, ė = 0, no
    /// unbalance.
    pub fn static_inputs(&self) -> GearPairInputs {
        GearPairInputs {
            drive_stiffness: self.wave.mean,
            back_stiffness: self.wave.mean,
            transmission_error: self.parameters.ste_mean_m,
            transmission_error_rate: 0.0,
            unbalance: [0.0; 4],
        }
    }

    /// Mesh phase at `t` in mesh periods (φ₀ + ω_m t/2π, not reduced).
    pub fn mesh_phase(&self, t: f64) -> f64 {
        self.parameters.mesh_phase + self.omega_m * t / TAU
    }

    /// The mesh state at `(t, q, q̇)` for post-processing.
    pub fn mesh_state(&self, t: f64, q: &[f64; DOF], v: &[f64; DOF]) -> MeshState {
        let u = self.inputs(t);
        self.mesh_state_with(&u, q, v)
    }

    /// The mesh state with given inputs.
    pub fn mesh_state_with(&self, u: &GearPairInputs, q: &[f64; DOF], v: &[f64; DOF]) -> MeshState {
        self.mesh.state(
            u.drive_stiffness,
            u.back_stiffness,
            u.transmission_error,
            u.transmission_error_rate,
            q,
            v,
        )
    }

    /// Effective backlash b_eff at `q` \[m\] (the selected form).
    pub fn effective_backlash(&self, q: &[f64; DOF]) -> f64 {
        self.mesh.effective_backlash(q)
    }

    /// Assembled backlash b₀ (journals centred) \[m\].
    pub fn assembled_backlash(&self) -> f64 {
        self.mesh.effective_backlash(&[0.0; DOF])
    }

    /// Journal eccentricity ratios (ε_p, ε_g) = |(x_i, y_i)|/C.
    pub fn eccentricities(&self, q: &[f64; DOF]) -> (f64, f64) {
        (
            q[XP].hypot(q[YP]) / self.clearance,
            q[XG].hypot(q[YG]) / self.clearance,
        )
    }

    /// Film force on journal `k` (0: pinion, 1: gear) \[N\]: n_b μRL³/(4C²) · f(x/C, y/C,
    /// ẋ/C, ẏ/C, ω) with the shaft's film law f ([`FilmForceLaw`], Capone by default).
    #[inline]
    fn journal_force(&self, k: usize, x: f64, y: f64, xd: f64, yd: f64, omega: f64) -> [f64; 2] {
        let ic = 1.0 / self.clearance;
        let f = self.films[k].force(&JournalKinematics {
            position: [x * ic, y * ic],
            velocity: [xd * ic, yd * ic],
            omega,
        });
        [self.bearing_scale * f[0], self.bearing_scale * f[1]]
    }

    /// The film laws of the pinion and the gear journal.
    pub fn films(&self) -> &[Film; 2] {
        &self.films
    }

    /// Bearing forces on the journals, `[[F_x^p, F_y^p], [F_x^g, F_y^g]]` \[N\] (all n_b
    /// bearings of each shaft).
    pub fn bearing_forces(&self, q: &[f64; DOF], v: &[f64; DOF]) -> [[f64; 2]; 2] {
        [
            self.journal_force(0, q[XP], q[YP], v[XP], v[YP], self.omega_p),
            self.journal_force(1, q[XG], q[YG], v[XG], v[YG], self.omega_g),
        ]
    }

    /// Bearing force scale n_b μRL³/(4C²) \[N·s\].
    pub fn bearing_scale(&self) -> f64 {
        self.bearing_scale
    }

    /// Adds the bearing tangent of journal `which` at translation indices `(ix, iy)` to `k`,
    /// `c`: the film law's Jacobian ([`FilmForceLaw::jacobian`]; exact for Capone, by
    /// forward-mode dual numbers, one evaluation instead of the eight of central differences,
    /// spec §4.2 allows either).
    fn add_bearing_tangent(
        &self,
        which: usize,
        ix: usize,
        iy: usize,
        omega: f64,
        q: &[f64; DOF],
        v: &[f64; DOF],
        k: &mut Matrix,
        c: &mut Matrix,
    ) {
        let ic = 1.0 / self.clearance;
        let j = self.films[which].jacobian(&JournalKinematics {
            position: [q[ix] * ic, q[iy] * ic],
            velocity: [v[ix] * ic, v[iy] * ic],
            omega,
        });
        // F = scale·f(q/C, v/C): ∂F/∂q = scale/C · ∂f/∂q̄.
        let s = self.bearing_scale * ic;
        for (row, i) in [(0usize, ix), (1, iy)] {
            k[i][ix] -= s * j.d_position[row][0];
            k[i][iy] -= s * j.d_position[row][1];
            c[i][ix] -= s * j.d_velocity[row][0];
            c[i][iy] -= s * j.d_velocity[row][1];
        }
    }

    /// Everything but the mesh: F_bc + F_u + F_s − C q̇ − K q, written into `f`.
    #[inline]
    fn non_mesh_force(
        &self,
        u: &GearPairInputs,
        q: &[f64; DOF],
        v: &[f64; DOF],
        f: &mut [f64; DOF],
    ) {
        let [bp, bg] = self.bearing_forces(q, v);
        for i in 0..DOF {
            f[i] = self.static_force[i] - self.damping[i] * v[i] - self.stiffness[i] * q[i];
        }
        f[XP] += bp[0] + u.unbalance[0];
        f[YP] += bp[1] + u.unbalance[1];
        f[XG] += bg[0] + u.unbalance[2];
        f[YG] += bg[1] + u.unbalance[3];
    }
}

/// The film law of one journal at shaft speed `speed_rad_s` (> 0): Capone, the Level-1
/// quadrature of [`crate::model::bearing::average`] (the fast arc-wise rule, the bush roughness, the
/// Wu–Zheng contact factor, local turbulence at Re = ρωRC/μ, Greenwood–Tripp contact with
/// ηβσ = 0.05 and σ/β = 0.001 when a modulus is given), or the tabulated finite film of
/// [`crate::model::bearing::finite_film`] at the bearing's L/D.
pub fn bearing_film(p: &GearPairParameters, speed_rad_s: f64) -> Result<Film, InputError> {
    use crate::model::bearing::average::{FastAverageShortFilm, MixedFilm};
    use crate::model::bearing::finite_film::{FiniteFilmSettings, FiniteFilmTable};
    use crate::model::bearing::mixed::{AsperityContact, ContactFactor, Roughness};
    use std::sync::Arc;
    Ok(match p.bearing_film_law {
        BearingFilmLaw::ShortCapone => Film::ShortCapone,
        BearingFilmLaw::Level1 | BearingFilmLaw::Level2 => {
            let c = p.bearing_clearance_m;
            let mixed = if p.bearing_roughness_m > 0.0 {
                let r = Roughness::new(0.0, p.bearing_roughness_m, 1.0, 1.0).map_err(|e| {
                    e.renamed("roughness.bush_rms_m", "parameters.bearing_roughness_m")
                })?;
                let a = if p.bearing_asperity_modulus_pa > 0.0 {
                    Some(
                        AsperityContact::new(0.05, 0.001, p.bearing_asperity_modulus_pa).map_err(
                            |e| {
                                e.renamed(
                                    "roughness.composite_modulus_pa",
                                    "parameters.bearing_asperity_modulus_pa",
                                )
                            },
                        )?,
                    )
                } else {
                    None
                };
                Some(MixedFilm::new(
                    r,
                    c,
                    p.bearing_length_m,
                    p.viscosity_pa_s,
                    speed_rad_s,
                    ContactFactor::WuZheng,
                    a,
                )?)
            } else {
                None
            };
            let re = p.oil_density_kg_m3 * speed_rad_s * p.bearing_radius_m * c / p.viscosity_pa_s;
            let turbulence = crate::config::turbulence_model(p.bearing_turbulence);
            if p.bearing_film_law == BearingFilmLaw::Level1 {
                Film::Level1(Arc::new(
                    FastAverageShortFilm::new(turbulence, re, mixed)
                        .map_err(|e| e.renamed("turbulence.", "parameters.bearing_"))?,
                ))
            } else {
                use crate::model::bearing::average::deformable::{
                    BushCompliance, CouplingSettings, DeformableShortFilm,
                };
                let material = crate::model::bearing::bush::BushMaterial {
                    modulus_pa: p.bearing_bush_modulus_pa,
                    poisson: p.bearing_bush_poisson,
                    thickness_m: p.bearing_bush_thickness_m,
                };
                material
                    .validate()
                    .map_err(|e| e.renamed("bush.", "parameters.bearing_bush_"))?;
                Film::Level2(Arc::new(
                    DeformableShortFilm::new(
                        144,
                        turbulence,
                        re,
                        mixed,
                        BushCompliance::Winkler(material.winkler_compliance()),
                        c,
                        p.bearing_length_m,
                        p.viscosity_pa_s,
                        speed_rad_s,
                        CouplingSettings {
                            relaxation: 1.0,
                            max_sweeps: 60,
                            tolerance: 1e-6,
                        },
                    )
                    .map_err(|e| {
                        e.renamed("turbulence.", "parameters.bearing_")
                            .renamed("bush.", "parameters.bearing_bush_")
                    })?,
                ))
            }
        }
        BearingFilmLaw::Finite => {
            let settings = FiniteFilmSettings {
                cavitation: p.bearing_finite_cavitation.model(),
                ..FiniteFilmSettings::default()
            };
            let ld = p.bearing_length_m / (2.0 * p.bearing_radius_m);
            let table = FiniteFilmTable::shared(ld, settings).map_err(|e| match e {
                crate::model::bearing::finite::ReynoldsError::Input(i) => i.renamed(
                    "film.finite_cavitation",
                    "parameters.bearing_finite_cavitation",
                ),
                other => InputError::invalid(
                    "parameters.bearing_film_law",
                    format!("finite film table: {other}"),
                ),
            })?;
            Film::Finite(table)
        }
    })
}

/// Greatest common divisor (for the common period of the unbalances).
fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

impl SecondOrderSystem<DOF> for BacklashGearPair {
    type Inputs = GearPairInputs;

    fn inputs(&self, t: f64) -> GearPairInputs {
        let phase = self.mesh_phase(t);
        let mut e = self.parameters.ste_mean_m;
        let mut e_dot = 0.0;
        for (n, &(amp, phi)) in self.ste.iter().enumerate() {
            let nw = (n + 1) as f64 * self.omega_m;
            let (s, c) = (nw * t + phi).sin_cos();
            e += amp * s;
            e_dot += amp * nw * c;
        }
        let (sp, cp) = (self.omega_p * t + self.unbalance_phase[0]).sin_cos();
        let (sg, cg) = (self.omega_g * t + self.unbalance_phase[1]).sin_cos();
        let [ap, ag] = self.unbalance_amplitude;
        GearPairInputs {
            drive_stiffness: self.wave.at_phase(phase),
            back_stiffness: self.wave.at_phase(phase + self.parameters.backside_phase),
            transmission_error: e,
            transmission_error_rate: e_dot,
            unbalance: [ap * cp, ap * sp, ag * cg, ag * sg],
        }
    }

    fn mass(&self) -> Matrix {
        let mut m = [[0.0; DOF]; DOF];
        for i in 0..DOF {
            m[i][i] = self.mass[i];
        }
        m
    }

    #[inline]
    fn force_with(
        &self,
        _t: f64,
        u: &GearPairInputs,
        q: &[f64; DOF],
        v: &[f64; DOF],
        f: &mut [f64; DOF],
    ) {
        self.non_mesh_force(u, q, v, f);
        self.mesh.add_force(
            u.drive_stiffness,
            u.back_stiffness,
            u.transmission_error,
            u.transmission_error_rate,
            q,
            v,
            f,
        );
    }

    fn tangent_with(
        &self,
        _t: f64,
        u: &GearPairInputs,
        q: &[f64; DOF],
        v: &[f64; DOF],
        f: &mut [f64; DOF],
        k: &mut Matrix,
        c: &mut Matrix,
    ) {
        self.non_mesh_force(u, q, v, f);
        for i in 0..DOF {
            k[i] = [0.0; DOF];
            c[i] = [0.0; DOF];
            k[i][i] = self.stiffness[i];
            c[i][i] = self.damping[i];
        }
        self.mesh.add_tangent(
            u.drive_stiffness,
            u.back_stiffness,
            u.transmission_error,
            u.transmission_error_rate,
            q,
            v,
            f,
            k,
            c,
        );
        self.add_bearing_tangent(0, XP, YP, self.omega_p, q, v, k, c);
        self.add_bearing_tangent(1, XG, YG, self.omega_g, q, v, k, c);
    }

    fn difference_scales(&self) -> ([f64; DOF], [f64; DOF]) {
        let c = self.clearance;
        let (rp, rg) = (
            self.geometry.pinion_base_radius,
            self.geometry.gear_base_radius,
        );
        let w = self.omega_p.abs();
        (
            [c, c, c / rp, c, c, c / rg],
            [c * w, c * w, c * w / rp, c * w, c * w, c * w / rg],
        )
    }

    /// The mesh period when there is no unbalance; with unbalance the common period of the
    /// mesh and the unbalanced shafts: z_p T_m (pinion only), z_g T_m (gear only) or
    /// lcm(z_p, z_g) T_m (both). Transmission-error harmonics have periods T_m/n.
    fn input_period(&self) -> Option<f64> {
        let zp = u64::from(self.parameters.pinion_teeth);
        let zg = u64::from(self.parameters.gear_teeth);
        let multiple = match (
            self.parameters.pinion_unbalance_m > 0.0,
            self.parameters.gear_unbalance_m > 0.0,
        ) {
            (false, false) => 1,
            (true, false) => zp,
            (false, true) => zg,
            (true, true) => zp / gcd(zp, zg) * zg,
        };
        Some(multiple as f64 * self.mesh_period())
    }

    fn check_state(&self, q: &[f64; DOF], v: &[f64; DOF]) -> Result<(), StateFault> {
        if let Some(index) = q.iter().chain(v.iter()).position(|x| !x.is_finite()) {
            return Err(StateFault::NonFinite { index });
        }
        let (ep, eg) = self.eccentricities(q);
        let e = ep.max(eg);
        if e >= FILM_RUPTURE_ECCENTRICITY {
            return Err(StateFault::FilmRupture {
                eccentricity_ratio: e,
            });
        }
        Ok(())
    }

    /// The tooth-contact switches as bits: 1 = drive flanks in contact (h_d), 2 = back flanks
    /// in contact (h_b). They depend on the positions and on the transmission error e(t) only,
    /// so Newmark can locate a contact change inside a step by bisection.
    fn switch_signature(&self, t: f64, q: &[f64; DOF]) -> u64 {
        self.switch_signature_with(t, &self.inputs(t), q)
    }

    /// [`Self::switch_signature`] with the inputs at `t` given (Newmark has them from its
    /// step).
    fn switch_signature_with(&self, _t: f64, u: &GearPairInputs, q: &[f64; DOF]) -> u64 {
        let m = self.mesh_state_with(u, q, &[0.0; DOF]);
        u64::from(m.drive_contact) | (u64::from(m.back_contact) << 1)
    }
}

/// The gear pair as a first-order system (`x = [q, q̇]`, 12 states) for the drivers that work on
/// [`crate::system::DynamicalSystem`] (RK4, DOPRI5, Lyapunov estimators).
pub type FirstOrderGearPair = crate::second_order::FirstOrder<BacklashGearPair, DOF, STATES>;

/// The bodies whose orbits a gear-pair run draws: the two journals, in units of C.
const GEAR_PAIR_BODIES: [crate::family::Body; 2] = [
    crate::family::Body {
        name: "pinion journal",
        x: XP,
        y: YP,
        x_label: "x_p / C",
        y_label: "y_p / C",
    },
    crate::family::Body {
        name: "gear journal",
        x: XG,
        y: YG,
        x_label: "x_g / C",
        y_label: "y_g / C",
    },
];

/// The signals a gear-pair run samples once per mesh period.
const GEAR_PAIR_SECTION_SIGNALS: [(&str, usize); 6] = [
    ("x_p", XP),
    ("y_p", YP),
    ("x_g", XG),
    ("y_g", YG),
    ("theta_p", TP),
    ("theta_g", TG),
];

/// Sweep points of the gear pair are classified on the journal coordinates x_p, x_g.
const GEAR_PAIR_CLASS_COMPONENTS: [usize; 2] = [XP, XG];

const GEAR_PAIR_SWEEP_PARAMETERS: [crate::family::SweepableParameter; 2] = [
    crate::family::SweepableParameter {
        key: "pinion_speed_rpm",
        label: "pinion speed",
        unit: "rpm",
    },
    crate::family::SweepableParameter {
        key: "input_torque_nm",
        label: "input torque",
        unit: "N·m",
    },
];

impl crate::family::ModelFamily<STATES> for FirstOrderGearPair {
    const PRESET: &'static str = "backlash-gear-pair";
    fn state_names() -> &'static [&'static str; STATES] {
        state_names()
    }
    fn bodies() -> &'static [crate::family::Body] {
        &GEAR_PAIR_BODIES
    }
    fn section_signals() -> &'static [(&'static str, usize)] {
        &GEAR_PAIR_SECTION_SIGNALS
    }
    fn classification_components() -> &'static [usize] {
        &GEAR_PAIR_CLASS_COMPONENTS
    }
    fn sweep_parameters() -> &'static [crate::family::SweepableParameter] {
        &GEAR_PAIR_SWEEP_PARAMETERS
    }
    /// The quasistatic equilibrium with zero velocities (centred journals with the first-guess
    /// wind-up when it has none).
    fn initial_state(&self) -> [f64; STATES] {
        let m = self.inner();
        let q = equilibrium::quasistatic_equilibrium(m, None, &Default::default())
            .map(|e| e.q)
            .unwrap_or_else(|_| equilibrium::first_guess(m));
        Self::stack(&q, &[0.0; DOF])
    }
    fn summary(&self, x: &[f64; STATES]) -> serde_json::Value {
        let m = self.inner();
        let (q, v) = Self::split(x);
        let (ep, eg) = m.eccentricities(&q);
        let ms = m.mesh_state(0.0, &q, &v);
        serde_json::json!({
            "pinion_speed_rpm": m.operating().pinion_speed_rpm,
            "input_torque_nm": m.operating().input_torque_nm,
            "mesh_frequency_hz": m.mesh_frequency_hz(),
            "pinion_eccentricity": ep,
            "gear_eccentricity": eg,
            "effective_backlash_m": ms.effective_backlash_m,
            "contact_state": ms.state,
        })
    }
}
