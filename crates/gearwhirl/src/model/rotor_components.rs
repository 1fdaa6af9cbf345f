//! The building blocks of the seed-000 rotor models: gear mesh, line of action, bearing
//! station, rotor disc, gear body and (variant V2) the separate pinion on its joint.
//!
//! Both [`super::water_gear_rotor::WaterGearRotor`] (9 DOF) and the layouts of
//! [`super::water_gear_rotor_extended`] (V2, V3, V2 + V3) write their right-hand sides as
//! compositions of these components, so each equation of `docs/theory.md` §4/§7 lives in one
//! place. Every component is a small `Copy` struct of precomputed dimensionless coefficients
//! (lengths in units of the radial clearance C, time τ = ωt, accelerations d²/dτ²) with
//! `#[inline]` methods on fixed-size arrays: nothing allocates, nothing validates (the models
//! validate their [`Parameters`](super::water_gear_rotor::Parameters) once, at construction).
//!
//! Frame: `x` horizontal, `y` vertical up, gravity in `−y`. Each method evaluates its terms in
//! the order the models always used, so that refactoring into components did not change a
//! single bit of any result (the golden outputs of `gearwhirl-cli/tests/golden.rs`).
//!
//! | component | equation (theory §4, §7) | coefficients |
//! |---|---|---|
//! | [`GearMesh`] | Φ = κ_m(τ) f_b(δ)/s² + (2ξ_m/s) δ′, q″ = (f̂_0/s² − Φ)/α_e | `cm1`, `cm2`, `f0s`, `inv_ae` |
//! | [`MeshLine`] | δ = (x_m − x_g) n_x + (y_m − y_g) n_y + q − ê | `nx`, `ny` |
//! | [`Station`] | housing x_b″, y_b″ and journal x_j″, y_j″ with the film force | `cb1`, `cb2`, `cbf`, `cbq`, `cj1`, `cj2`, `cjf` |
//! | [`Disc`] | x_r″ = −(2ξ_r/s) x_r′ − s_x/s² + ρ̂ cos τ − d_x | `cr1`, `cr2` |
//! | [`GearBody`] | x_g″ = −(2ξ_g/(α_g s)) x_g′ − κ_g x_g/(α_g s²) + Φ n_x/α_g | `cg1`, `cg2`, `cgf` |
//! | [`PinionJoint`] | x_p″ = −(2ξ_p/(α_p s))(x_p′ − x_r′) − κ_p(x_p − x_r)/(α_p s²) − Φ n_x/α_p | `cp1`, `cp2`, `cpp1`, `cpp2`, `inv_ap` |

use super::bearing::film::{Film, FilmForceLaw, JournalKinematics};
use super::water_gear_rotor::{Groups, LineOfAction, MeshStiffness, Options, Torsion};
use std::f64::consts::TAU;

/// Positions and τ-velocities of one planar body, in units of C (and C per unit τ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planar {
    /// (x, y) / C.
    pub position: [f64; 2],
    /// (x′, y′) / C.
    pub velocity: [f64; 2],
}

impl Planar {
    /// The body whose x coordinate sits at index `x` of a state with velocity offset `v`
    /// (its y coordinate at `x + 1`, the velocities at `x + v`, `x + 1 + v`).
    #[inline(always)]
    pub fn at<const N: usize>(z: &[f64; N], x: usize, v: usize) -> Planar {
        Planar {
            position: [z[x], z[x + 1]],
            velocity: [z[x + v], z[x + 1 + v]],
        }
    }
}

/// The mesh-stiffness waveform and transmission error at one τ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshWaveform {
    /// k_m(τ)/k_m0.
    pub mesh_factor: f64,
    /// ê(τ) = ê_a sin z_p τ.
    pub error: f64,
    /// ê′(τ) = ê_a z_p cos z_p τ.
    pub error_rate: f64,
}

/// The spur-gear mesh (spec §6): stiffness waveform, backlash dead zone f_b, mesh damping,
/// static transmission error, and the relative torsional coordinate q it acts on (dynamic,
/// or frozen at the static wind-up with variant V1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearMesh {
    /// Stiffness waveform form.
    form: MeshStiffness,
    /// ε_m.
    variation: f64,
    /// z_p.
    teeth: f64,
    /// ê_a = e_a/C.
    error_amplitude: f64,
    /// β = b/C, or `None` without backlash (f_b(δ) = δ).
    backlash: Option<f64>,
    /// κ_m/s² (stiffness term, times stiffness_scale).
    cm1: f64,
    /// 2ξ_m/s.
    cm2: f64,
    /// f̂_0/s² (preload).
    f0s: f64,
    /// 1/α_e.
    inv_ae: f64,
    /// V1: q held at `q_frozen`.
    frozen: bool,
    /// Static wind-up q₀ = β + f̂_0/κ_m (β only with backlash).
    q_frozen: f64,
}

impl GearMesh {
    /// The mesh of groups `g` at speed ratio `s`, with `s2 = s²/stiffness_scale`.
    pub fn new(g: &Groups, o: &Options, s: f64, s2: f64) -> GearMesh {
        GearMesh {
            form: o.mesh_stiffness,
            variation: g.mesh_variation,
            teeth: g.teeth,
            error_amplitude: g.transmission_error,
            backlash: o.backlash.then_some(g.backlash),
            cm1: g.kappa_m / s2,
            cm2: 2.0 * g.xi_m / s,
            f0s: g.preload / s2,
            inv_ae: 1.0 / g.alpha_e,
            frozen: o.torsion == Torsion::Frozen,
            // Without backlash the dead zone is gone, so only the preload deflection remains.
            q_frozen: if o.backlash { g.backlash } else { 0.0 } + g.preload / g.kappa_m,
        }
    }

    /// Stiffness waveform k_m(τ)/k_m0 and transmission error at τ = `t`: the sinusoid
    /// 1 + ε_m cos z_pτ or the rectangular single/double-pair wave, ê = ê_a sin z_pτ. The phase
    /// z_pτ is reduced to [0, 2π) before the trigonometric calls so long runs keep accuracy.
    #[inline(always)]
    pub fn waveform(&self, t: f64) -> MeshWaveform {
        let zm = (self.teeth * t).rem_euclid(TAU);
        let (sm, cm) = zm.sin_cos();
        let mesh_factor = match self.form {
            MeshStiffness::Sinusoidal => 1.0 + self.variation * cm,
            MeshStiffness::Rectangular { contact_ratio } => {
                let frac = zm / TAU;
                let d = contact_ratio - 1.0;
                if frac < d {
                    1.0 + 2.0 * self.variation * (1.0 - d)
                } else {
                    1.0 - 2.0 * self.variation * d
                }
            }
        };
        MeshWaveform {
            mesh_factor,
            error: self.error_amplitude * sm,
            error_rate: self.error_amplitude * self.teeth * cm,
        }
    }

    /// Backlash dead-zone function f_b(δ) (spec §6), or δ when backlash is off.
    #[inline(always)]
    pub fn dead_zone(&self, d: f64) -> f64 {
        match self.backlash {
            None => d,
            Some(b) => {
                if d > b {
                    d - b
                } else if d < -b {
                    d + b
                } else {
                    0.0
                }
            }
        }
    }

    /// Dimensionless mesh force Φ = (κ_m/s²)(k_m/k_m0) f_b(δ) + (2ξ_m/s) δ′ for the deflection
    /// `delta`, its rate `delta_rate` and the stiffness factor `mesh_factor` of
    /// [`Self::waveform`].
    #[inline(always)]
    pub fn force(&self, mesh_factor: f64, delta: f64, delta_rate: f64) -> f64 {
        self.cm1 * mesh_factor * self.dead_zone(delta) + self.cm2 * delta_rate
    }

    /// `true` with variant V1 (q frozen).
    #[inline(always)]
    pub fn is_frozen(&self) -> bool {
        self.frozen
    }

    /// The (q, q′) the mesh sees given the state's: the state's, or (q₀, 0) with V1.
    #[inline(always)]
    pub fn torsion(&self, q: f64, q_rate: f64) -> (f64, f64) {
        if self.frozen {
            (self.q_frozen, 0.0)
        } else {
            (q, q_rate)
        }
    }

    /// Torsional acceleration q″ = (f̂_0/s² − Φ)/α_e.
    #[inline(always)]
    pub fn torsional_acceleration(&self, phi: f64) -> f64 {
        (self.f0s - phi) * self.inv_ae
    }

    /// Static wind-up q₀ = β + f̂_0/κ_m (variant V1; β only with backlash).
    pub fn static_wind_up(&self) -> f64 {
        self.q_frozen
    }
}

/// The mesh line of action n = (n_x, n_y) (the [`LineOfAction`] option as a unit vector) and
/// the mesh deflection along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshLine {
    /// n_x.
    pub nx: f64,
    /// n_y.
    pub ny: f64,
}

impl MeshLine {
    /// The unit vector of a line-of-action option.
    pub fn new(line: LineOfAction) -> MeshLine {
        let (nx, ny) = line.unit_vector();
        MeshLine { nx, ny }
    }

    /// δ = (x_m − x_g) n_x + (y_m − y_g) n_y + q − ê for the mesh point `m` (the disc, or the
    /// pinion with V2) and the gear centre `g`; called with velocities, q′ and ê′ it gives δ′.
    #[inline(always)]
    pub fn deflection(&self, m: [f64; 2], g: [f64; 2], q: f64, error: f64) -> f64 {
        (m[0] - g[0]) * self.nx + (m[1] - g[1]) * self.ny + q - error
    }

    /// The components (Φ n_x, Φ n_y) of a force Φ along n.
    #[inline(always)]
    pub fn components(&self, phi: f64) -> [f64; 2] {
        [phi * self.nx, phi * self.ny]
    }
}

/// The dimensionless groups of one bearing housing (mass, suspension, dampers), normalised
/// like [`Groups`]: masses by m_r, dampers by 2 m_r ω_n, stiffnesses by k.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HousingGroups {
    /// α_b = m_b/m_r.
    pub alpha_b: f64,
    /// ξ_b = c_b/(2 m_r ω_n).
    pub xi_b: f64,
    /// κ_1 = k_s1/k.
    pub kappa_1: f64,
    /// κ_3 = k_s2 C²/k.
    pub kappa_3: f64,
    /// Quadratic damping group c_q C/m_b (variant V4).
    pub quadratic_damping: f64,
}

impl HousingGroups {
    /// The first (or only) housing of the base groups.
    pub fn of(g: &Groups) -> HousingGroups {
        HousingGroups {
            alpha_b: g.alpha_b,
            xi_b: g.xi_b,
            kappa_1: g.kappa_1,
            kappa_3: g.kappa_3,
            quadratic_damping: g.quadratic_damping,
        }
    }
}

/// Squared film eccentricity ε² = |(x_j − x_b, y_j − y_b)|² of a housing and a journal
/// position (units of C).
#[inline(always)]
pub fn film_eccentricity_squared(housing: [f64; 2], journal: [f64; 2]) -> f64 {
    let dx = journal[0] - housing[0];
    let dy = journal[1] - housing[1];
    dx * dx + dy * dy
}

/// One bearing station: the housing on its linear + cubic suspension (damper, V4 quadratic
/// damper) and the journal, coupled by the water film (the film law `F`, any
/// [`FilmForceLaw`], and the model's global turbulence factor), the journal tied to the disc
/// by k/2.
#[derive(Debug, Clone, PartialEq)]
pub struct Station<F = Film> {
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
    /// 2ξ_j/(α_j s).
    cj1: f64,
    /// 1/(2α_j s²) (the journal sees k/2).
    cj2: f64,
    /// σT/(α_j s).
    cjf: f64,
    /// G/s².
    gs: f64,
    /// (σT/s)(1/α_j + 1/α_b), the ε- and law-independent part of the spec §7.2 rate.
    rate: f64,
    /// Film force law.
    law: F,
    /// Squared film eccentricity at which the divergence guard stops a run
    /// (`model.eccentricity_limit`; for the Level-2 film, which may pass ε = 1, its
    /// `MAX_DEFORMED_ECCENTRICITY`).
    e_limit2: f64,
}

impl<F: FilmForceLaw> Station<F> {
    /// The station with housing `h`, the journal and film of groups `g`, at speed ratio `s`
    /// (`s2 = s²/stiffness_scale`), with film law `law` (unit positive spin: the station
    /// evaluates it with ω = 1 in the time τ = ωt).
    pub fn new(g: &Groups, h: &HousingGroups, o: &Options, s: f64, s2: f64, law: F) -> Self {
        let fb = g.sigma / s;
        Station {
            cb1: 2.0 * h.xi_b / (h.alpha_b * s),
            cb2: 1.0 / (h.alpha_b * s2),
            cbf: fb * g.turbulence_factor / h.alpha_b,
            cbq: h.quadratic_damping,
            k1: h.kappa_1,
            k3: h.kappa_3,
            cj1: 2.0 * g.xi_j / (g.alpha_j * s),
            cj2: 1.0 / (2.0 * g.alpha_j * s2),
            cjf: fb * g.turbulence_factor / g.alpha_j,
            gs: g.gravity / (s * s),
            rate: g.sigma * g.turbulence_factor / g.speed_ratio
                * (1.0 / g.alpha_j + 1.0 / h.alpha_b),
            e_limit2: if law.name() == "level-2" {
                // A soft bush lets the journal pass the rigid clearance circle; the film
                // itself reports where it closes (`CouplingStatus::closed`).
                let e = crate::model::bearing::average::MAX_DEFORMED_ECCENTRICITY;
                e * e
            } else {
                o.eccentricity_limit * o.eccentricity_limit
            },
            law,
        }
    }

    /// Dimensionless film force (f_x, f_y) on the journal, in units of F_B.
    #[inline(always)]
    pub fn film_force(&self, housing: &Planar, journal: &Planar) -> [f64; 2] {
        self.law.force(&JournalKinematics::unit_spin(
            journal.position[0] - housing.position[0],
            journal.position[1] - housing.position[1],
            journal.velocity[0] - housing.velocity[0],
            journal.velocity[1] - housing.velocity[1],
        ))
    }

    /// The eccentricity ratio of this station's film in state `z` when the film law reports it
    /// closed or outside its domain ([`FilmStatus::OutOfRange`](super::bearing::film::FilmStatus)),
    /// else `None`: `z[b], z[b + 1]` are the housing, `z[b + 2], z[b + 3]` the journal
    /// coordinates, and their τ-derivatives sit `v` places later. The cause a closed Level-2
    /// film leaves behind a non-finite state ([`crate::system::StateFault::FilmClosed`]).
    pub fn closed_film_eccentricity(&self, z: &[f64], b: usize, v: usize) -> Option<f64> {
        let (x, y) = (z[b + 2] - z[b], z[b + 3] - z[b + 1]);
        let (vx, vy) = (z[b + 2 + v] - z[b + v], z[b + 3 + v] - z[b + 1 + v]);
        let status = self
            .law
            .evaluate(&JournalKinematics::unit_spin(x, y, vx, vy))
            .status;
        matches!(status, super::bearing::film::FilmStatus::OutOfRange).then(|| x.hypot(y))
    }

    /// Housing acceleration along one axis, without gravity:
    /// −(2ξ_b/(α_b s)) v − (c_qC/m_b) v|v| − (κ_1 x + κ_3 x³)/(α_b s²) − (σT/(α_b s)) f.
    #[inline(always)]
    fn housing_axis(&self, v: f64, x: f64, f: f64) -> f64 {
        -self.cb1 * v
            - self.cbq * v * v.abs()
            - (self.k1 * x + self.k3 * x * x * x) * self.cb2
            - self.cbf * f
    }

    /// Accelerations `[x_b″, y_b″, x_j″, y_j″]` of the housing and the journal, with gravity,
    /// given the film force `f` of [`Self::film_force`] and the disc position `disc`.
    #[inline(always)]
    pub fn accelerations(
        &self,
        housing: &Planar,
        journal: &Planar,
        f: [f64; 2],
        disc: [f64; 2],
    ) -> [f64; 4] {
        let (hv, hx) = (housing.velocity, housing.position);
        let (jv, jx) = (journal.velocity, journal.position);
        [
            self.housing_axis(hv[0], hx[0], f[0]),
            self.housing_axis(hv[1], hx[1], f[1]) - self.gs,
            -self.cj1 * jv[0] - (jx[0] - disc[0]) * self.cj2 + self.cjf * f[0],
            -self.cj1 * jv[1] - (jx[1] - disc[1]) * self.cj2 + self.cjf * f[1] - self.gs,
        ]
    }

    /// Squared film eccentricity ε² = |(x_j − x_b, y_j − y_b)|² ([`film_eccentricity_squared`]).
    #[inline(always)]
    pub fn eccentricity_squared(housing: [f64; 2], journal: [f64; 2]) -> f64 {
        film_eccentricity_squared(housing, journal)
    }

    /// `true` while ε² is below the guard's limit (`false` for NaN too).
    #[inline(always)]
    pub fn film_intact(&self, housing: [f64; 2], journal: [f64; 2]) -> bool {
        Self::eccentricity_squared(housing, journal) < self.e_limit2
    }

    /// The guard's squared eccentricity limit.
    pub fn eccentricity_limit_squared(&self) -> f64 {
        self.e_limit2
    }

    /// The film law.
    pub fn law(&self) -> &F {
        &self.law
    }

    /// Squeeze-film damping rate per unit τ (spec §7.2) at this film:
    /// `(σT/s)(1/α_j + 1/α_b)·c(ε²)` with the film law's squeeze coefficient c.
    #[inline]
    pub fn film_rate(&self, housing: [f64; 2], journal: [f64; 2]) -> f64 {
        let e2 = Self::eccentricity_squared(housing, journal).min(0.999_999);
        self.rate * self.law.squeeze_coefficient(e2)
    }
}

/// The rotor disc: damping, the shaft spring to the journal(s), the unbalance and gravity;
/// the load on it (mesh force, or the pinion joint with V2) comes from outside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    /// 2ξ_r/s.
    cr1: f64,
    /// 1/s² (times stiffness_scale): the shaft spring k per m_r.
    cr2: f64,
    /// ρ̂ = ρ_u/C.
    unbalance: f64,
    /// G/s².
    gs: f64,
}

impl Disc {
    /// The disc of groups `g` at speed ratio `s` (`s2 = s²/stiffness_scale`).
    pub fn new(g: &Groups, s: f64, s2: f64) -> Disc {
        Disc {
            cr1: 2.0 * g.xi_r / s,
            cr2: 1.0 / s2,
            unbalance: g.unbalance,
            gs: g.gravity / (s * s),
        }
    }

    /// Shaft deflection (in units of the full stiffness k) with one station standing for both
    /// symmetric ones: x_r − x_j.
    #[inline(always)]
    pub fn shaft_one_station(disc: [f64; 2], journal: [f64; 2]) -> [f64; 2] {
        [disc[0] - journal[0], disc[1] - journal[1]]
    }

    /// Shaft deflection with two stations, k/2 to each journal: ½(x_r − x_j1) + ½(x_r − x_j2)
    /// (½a + ½a = a exactly, so identical stations give the one-station bits).
    #[inline(always)]
    pub fn shaft_two_stations(disc: [f64; 2], j1: [f64; 2], j2: [f64; 2]) -> [f64; 2] {
        [
            0.5 * (disc[0] - j1[0]) + 0.5 * (disc[0] - j2[0]),
            0.5 * (disc[1] - j1[1]) + 0.5 * (disc[1] - j2[1]),
        ]
    }

    /// Accelerations `[x_r″, y_r″]` = −(2ξ_r/s) v − shaft/s² + ρ̂ (cos τ, sin τ) − load − (0, G/s²)
    /// for the disc velocity `v`, the shaft deflection `shaft`, the unbalance phases and the
    /// `load` (force per m_r in the dimensionless units: Φ n, or the pinion joint force).
    #[inline(always)]
    pub fn accelerations(
        &self,
        v: [f64; 2],
        shaft: [f64; 2],
        cos_spin: f64,
        sin_spin: f64,
        load: [f64; 2],
    ) -> [f64; 2] {
        let rho = self.unbalance;
        [
            -self.cr1 * v[0] - shaft[0] * self.cr2 + rho * cos_spin - load[0],
            -self.cr1 * v[1] - shaft[1] * self.cr2 + rho * sin_spin - load[1] - self.gs,
        ]
    }
}

/// The large gear centre on its own support (spring k_g, damper c_g), loaded by the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearBody {
    /// 2ξ_g/(α_g s).
    cg1: f64,
    /// κ_g/(α_g s²).
    cg2: f64,
    /// 1/α_g.
    cgf: f64,
    /// G/s².
    gs: f64,
}

impl GearBody {
    /// The gear body of groups `g` at speed ratio `s` (`s2 = s²/stiffness_scale`).
    pub fn new(g: &Groups, s: f64, s2: f64) -> GearBody {
        GearBody {
            cg1: 2.0 * g.xi_g / (g.alpha_g * s),
            cg2: g.kappa_g / (g.alpha_g * s2),
            cgf: 1.0 / g.alpha_g,
            gs: g.gravity / (s * s),
        }
    }

    /// Accelerations `[x_g″, y_g″]` under the mesh force components `mesh` = (Φ n_x, Φ n_y).
    #[inline(always)]
    pub fn accelerations(&self, body: &Planar, mesh: [f64; 2]) -> [f64; 2] {
        let (x, v) = (body.position, body.velocity);
        [
            -self.cg1 * v[0] - self.cg2 * x[0] + mesh[0] * self.cgf,
            -self.cg1 * v[1] - self.cg2 * x[1] + mesh[1] * self.cgf - self.gs,
        ]
    }
}

/// Variant V2: the pinion as a body of its own (mass m_p), joined to the disc by a lateral
/// spring k_p and damper c_p; the mesh force acts on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PinionJoint {
    /// 2ξ_p/s (joint damping on the disc).
    cp1: f64,
    /// κ_p/s² (joint stiffness on the disc).
    cp2: f64,
    /// 2ξ_p/(α_p s).
    cpp1: f64,
    /// κ_p/(α_p s²).
    cpp2: f64,
    /// 1/α_p.
    inv_ap: f64,
    /// G/s².
    gs: f64,
}

impl PinionJoint {
    /// The joint of α_p = m_p/m_r, ξ_p = c_p/(2m_rω_n), κ_p = k_p/k at speed ratio `s`
    /// (`s2 = s²/stiffness_scale`, `g` for gravity).
    pub fn new(g: &Groups, alpha_p: f64, xi_p: f64, kappa_p: f64, s: f64, s2: f64) -> Self {
        PinionJoint {
            cp1: 2.0 * xi_p / s,
            cp2: kappa_p / s2,
            cpp1: 2.0 * xi_p / (alpha_p * s),
            cpp2: kappa_p / (alpha_p * s2),
            inv_ap: 1.0 / alpha_p,
            gs: g.gravity / (s * s),
        }
    }

    /// The joint force on the disc (per m_r): (2ξ_p/s)(x_r′ − x_p′) + (κ_p/s²)(x_r − x_p).
    #[inline(always)]
    pub fn load_on_disc(&self, disc: &Planar, pinion: &Planar) -> [f64; 2] {
        let (r, p) = (disc, pinion);
        [
            self.cp1 * (r.velocity[0] - p.velocity[0]) + self.cp2 * (r.position[0] - p.position[0]),
            self.cp1 * (r.velocity[1] - p.velocity[1]) + self.cp2 * (r.position[1] - p.position[1]),
        ]
    }

    /// Pinion accelerations `[x_p″, y_p″]` under the joint and the mesh force components
    /// `mesh` = (Φ n_x, Φ n_y), with gravity.
    #[inline(always)]
    pub fn accelerations(&self, pinion: &Planar, disc: &Planar, mesh: [f64; 2]) -> [f64; 2] {
        let (p, r) = (pinion, disc);
        [
            -self.cpp1 * (p.velocity[0] - r.velocity[0])
                - self.cpp2 * (p.position[0] - r.position[0])
                - mesh[0] * self.inv_ap,
            -self.cpp1 * (p.velocity[1] - r.velocity[1])
                - self.cpp2 * (p.position[1] - r.position[1])
                - mesh[1] * self.inv_ap
                - self.gs,
        ]
    }
}
