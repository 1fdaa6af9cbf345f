//! Gear geometry and the two-flank backlash mesh of seed 001 (spec §2.1, §3).
//!
//! # Frame and signs
//! One global frame (spec §2.2): origin at the design pinion bearing centre, e₁ towards the
//! design gear bearing centre, e₃ along the shafts, e₂ = e₃ × e₁. The coordinates are
//! q = [x_p, y_p, θ_p, x_g, y_g, θ_g] (m, rad): journal displacements from their own bearing
//! centres and vibratory rotations positive in each wheel's running sense (spec §2.3). The
//! pinion spins in the sense s = ±1 about +e₃.
//!
//! # Mesh law (spec §3.1–§3.2)
//! Gradient vectors g_d = [sin α, s cos α, r_p^b, −sin α, −s cos α, −r_g^b] and
//! g_b = [−sin α, s cos α, r_p^b, sin α, −s cos α, −r_g^b]. The drive deflection is
//! δ_d = g_d·q + (s_x^p − s_x^g) sin α + s (s_y^p − s_y^g) cos α − e(t) (> 0: drive flanks
//! compressed). The **back gap** β = δ_b + b′ (< 0: back flanks compressed) is
//! - linear form: β = g_b·q − (s_x^p − s_x^g) sin α + s (s_y^p − s_y^g) cos α − e(t) + b′,
//!   so that β = δ_d + b_eff with b_eff = b′ + 2 sin α ((s_x^g + x_g) − (s_x^p + x_p));
//! - involute form \[REC\]: β = δ_d + b(l) with b(l) = b′ + 2 (r_p^b + r_g^b)(inv α_w − inv α),
//!   α_w = arccos((r_p^b + r_g^b)/l), l the actual centre distance of the journals. This
//!   *replaces* the linear b_eff; nothing is added on top of the projections. Its gradient is
//!   ∇β = g_d + b′(l) ∇l with b′(l) = 2 sin α_w.
//!
//! Switches h_d = 1 if δ_d > 0 (else 0), h_b = 1 if β < 0; forces f_d = h_d (k_d δ_d + c_m δ̇_d) and
//! f_b = h_b (k_b β + c_m β̇) (optionally clipped to f_d ≥ 0, f_b ≤ 0); generalised force
//! F_m = −f_d g_d − f_b ∇β. The elastic part derives from V_m = ½ k_d h_d δ_d² + ½ k_b h_b β²
//! (tested). Tangents (exact, away from the switching surfaces):
//! K_T,m = k_d h_d g_d g_dᵀ + h_b ∇β (k_b ∇β + c_m H v)ᵀ + f_b H and
//! C_T,m = c_m (h_d g_d g_dᵀ + h_b ∇β ∇βᵀ), with H = ∇²β (zero in the linear form).

use super::parameters::{BacklashForm, DrivingWheel, GearPairParameters, StiffnessWaveform};
use super::{Matrix, DOF, TG, TP, XG, XP, YG, YP};
use std::f64::consts::PI;

/// Gear data derived from module, teeth and pressure angle (spec §2.1, standard addenda).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearGeometry {
    /// Pressure angle α \[rad\].
    pub pressure_angle: f64,
    /// Pinion reference (pitch) radius r_p^c = m z_p/2 \[m\].
    pub pinion_pitch_radius: f64,
    /// Gear reference radius r_g^c \[m\].
    pub gear_pitch_radius: f64,
    /// Pinion base radius r_p^b = r_p^c cos α \[m\].
    pub pinion_base_radius: f64,
    /// Gear base radius r_g^b \[m\].
    pub gear_base_radius: f64,
    /// Pinion tip radius r_p^c + m \[m\].
    pub pinion_tip_radius: f64,
    /// Gear tip radius r_g^c + m \[m\].
    pub gear_tip_radius: f64,
    /// Base pitch p_b = π m cos α \[m\].
    pub base_pitch: f64,
    /// Design centre distance l₀′ = r_p^c + r_g^c \[m\].
    pub design_centre_distance: f64,
    /// Contact ratio ε_c \[-\].
    pub contact_ratio: f64,
}

/// inv φ = tan φ − φ (involute function).
fn involute(phi: f64) -> f64 {
    phi.tan() - phi
}

impl GearGeometry {
    /// The geometry of a parameter set (no validation: call `validate` first for sane input).
    pub fn new(p: &GearPairParameters) -> Self {
        let m = p.module_m;
        let alpha = p.pressure_angle_deg.to_radians();
        let rpc = 0.5 * m * f64::from(p.pinion_teeth);
        let rgc = 0.5 * m * f64::from(p.gear_teeth);
        let (rpb, rgb) = (rpc * alpha.cos(), rgc * alpha.cos());
        let (rpa, rga) = (rpc + m, rgc + m);
        let l0 = rpc + rgc;
        let pb = PI * m * alpha.cos();
        let eps_c = ((rpa * rpa - rpb * rpb).sqrt() + (rga * rga - rgb * rgb).sqrt()
            - l0 * alpha.sin())
            / pb;
        GearGeometry {
            pressure_angle: alpha,
            pinion_pitch_radius: rpc,
            gear_pitch_radius: rgc,
            pinion_base_radius: rpb,
            gear_base_radius: rgb,
            pinion_tip_radius: rpa,
            gear_tip_radius: rga,
            base_pitch: pb,
            design_centre_distance: l0,
            contact_ratio: eps_c,
        }
    }

    /// Assembled bearing centre distance l₀ = |(l₀′ + s_x^g − s_x^p, s_y^g − s_y^p)| \[m\].
    pub fn assembled_centre_distance(&self, p: &GearPairParameters) -> f64 {
        (self.design_centre_distance + p.gear_bearing_shift_x_m - p.pinion_bearing_shift_x_m)
            .hypot(p.gear_bearing_shift_y_m - p.pinion_bearing_shift_y_m)
    }

    /// The signed static mesh force F_st \[N\] for input torque `torque` \[N·m\]: T/r_p^b when
    /// the pinion drives (drive flanks, > 0 for T > 0), −T/r_g^b when the gear drives (back
    /// flanks).
    pub fn static_mesh_force(&self, p: &GearPairParameters, torque: f64) -> f64 {
        match p.driving_wheel {
            DrivingWheel::Pinion => torque / self.pinion_base_radius,
            DrivingWheel::Gear => -torque / self.gear_base_radius,
        }
    }

    /// Linear backlash b′ + 2 sin α (l − l₀′) at centre distance `l` \[m\].
    pub fn linear_backlash(&self, design_backlash: f64, l: f64) -> f64 {
        design_backlash + 2.0 * self.pressure_angle.sin() * (l - self.design_centre_distance)
    }

    /// Exact involute backlash b′ + 2 (r_p^b + r_g^b)(inv α_w(l) − inv α) at centre distance
    /// `l` \[m\] (spec §3.3; NaN if l < r_p^b + r_g^b).
    pub fn involute_backlash(&self, design_backlash: f64, l: f64) -> f64 {
        let rb = self.pinion_base_radius + self.gear_base_radius;
        let alpha_w = (rb / l).acos();
        design_backlash + 2.0 * rb * (involute(alpha_w) - involute(self.pressure_angle))
    }

    /// The backlash at centre distance `l` in the form the parameters select \[m\].
    pub fn backlash_at(&self, p: &GearPairParameters, l: f64) -> f64 {
        match p.backlash_form {
            BacklashForm::Linear => self.linear_backlash(p.backlash_m, l),
            BacklashForm::Involute => self.involute_backlash(p.backlash_m, l),
        }
    }
}

/// The time-varying mesh stiffness k(t) (spec §3.5), as a function of the mesh phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffnessWave {
    /// Mean stiffness k̄ \[N/m\].
    pub mean: f64,
    /// Single-contact stiffness k_sgl = k̄/[(2 − ε_c) + r_k (ε_c − 1)] \[N/m\].
    pub single: f64,
    /// Double-contact stiffness k_dbl = r_k k_sgl \[N/m\].
    pub double: f64,
    /// Double-contact fraction of the period, ε_c − 1 \[-\].
    pub double_fraction: f64,
    /// Waveform.
    pub waveform: StiffnessWaveform,
    /// Harmonics kept by the Fourier form.
    pub harmonics: u32,
}

impl StiffnessWave {
    /// The wave of a parameter set with contact ratio `contact_ratio`.
    pub fn new(p: &GearPairParameters, contact_ratio: f64) -> Self {
        let d = contact_ratio - 1.0;
        let single = p.mesh_stiffness_n_per_m / ((1.0 - d) + p.stiffness_ratio * d);
        StiffnessWave {
            mean: p.mesh_stiffness_n_per_m,
            single,
            double: p.stiffness_ratio * single,
            double_fraction: d,
            waveform: p.mesh_stiffness_waveform,
            harmonics: p.mesh_stiffness_harmonics,
        }
    }

    /// k at mesh phase `phase` (in mesh periods, any real; only its fractional part counts)
    /// \[N/m\]. Rectangular: k_dbl on [0, ε_c − 1), k_sgl elsewhere. Fourier:
    /// k̄ + Σ_{n=1}^{N} 2(k_dbl − k_sgl)/(nπ) sin(nπd) cos(2πn·phase − nπd), d = ε_c − 1.
    #[inline]
    pub fn at_phase(&self, phase: f64) -> f64 {
        let phi = phase - phase.floor();
        match self.waveform {
            StiffnessWaveform::Rectangular => {
                if phi < self.double_fraction {
                    self.double
                } else {
                    self.single
                }
            }
            StiffnessWaveform::Fourier => {
                let dk = self.double - self.single;
                let mut k = self.mean;
                for n in 1..=self.harmonics {
                    let nf = f64::from(n);
                    let a = nf * PI * self.double_fraction;
                    k += 2.0 * dk / (nf * PI) * a.sin() * (2.0 * PI * nf * phi - a).cos();
                }
                k
            }
        }
    }
}

/// Tooth-contact state from the switches (h_d, h_b) (spec §3.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactState {
    /// (1, 0): drive-side contact.
    Drive,
    /// (0, 0): tooth separation, free flight inside the backlash.
    Separated,
    /// (0, 1): back-side contact.
    Back,
    /// (1, 1): tooth wedging (both flanks compressed; needs b_eff < 0).
    Wedged,
}

impl ContactState {
    /// The state of the switches (h_d, h_b).
    pub fn from_switches(drive: bool, back: bool) -> Self {
        match (drive, back) {
            (true, false) => ContactState::Drive,
            (false, false) => ContactState::Separated,
            (false, true) => ContactState::Back,
            (true, true) => ContactState::Wedged,
        }
    }
}

/// Mesh quantities at one state, for post-processing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshState {
    /// Drive-line deflection δ_d \[m\] (> 0: drive flanks compressed).
    pub drive_deflection_m: f64,
    /// Back-line deflection δ_b \[m\]; the back flanks touch when δ_b + b′ < 0. In both
    /// backlash forms δ_b + b′ = δ_d + b_eff.
    pub back_deflection_m: f64,
    /// Drive switch h_d.
    pub drive_contact: bool,
    /// Back switch h_b.
    pub back_contact: bool,
    /// Drive-flank force f_d \[N\] (≥ 0 in elastic contact).
    pub drive_force_n: f64,
    /// Back-flank force f_b \[N\] (≤ 0 in elastic contact).
    pub back_force_n: f64,
    /// Dynamic mesh force F_dyn = f_d + f_b \[N\].
    pub dynamic_force_n: f64,
    /// Effective (operating) normal backlash b_eff \[m\].
    pub effective_backlash_m: f64,
    /// Contact state from (h_d, h_b).
    pub state: ContactState,
}

/// The mesh kernel: constant vectors and coefficients of one parameter set.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Drive gradient g_d.
    pub(crate) g_d: [f64; DOF],
    /// Back gradient g_b (linear form).
    pub(crate) g_b: [f64; DOF],
    shift_d: f64,
    shift_b: f64,
    design_backlash: f64,
    damping: f64,
    clip: bool,
    form: BacklashForm,
    geometry: GearGeometry,
    /// Gear bearing centre minus pinion bearing centre (actual, after the shifts) \[m\].
    centre_offset: [f64; 2],
}

/// Involute-form centre-distance terms at one state.
#[derive(Debug, Clone, Copy)]
struct CentreLine {
    l: f64,
    u: [f64; 2],
    db_dl: f64,
    d2b_dl2: f64,
}

/// Index of the four translations and their sign in d = (x_g − x_p, y_g − y_p).
const TRANSLATIONS: [(usize, usize, f64); 4] =
    [(XP, 0, -1.0), (YP, 1, -1.0), (XG, 0, 1.0), (YG, 1, 1.0)];

impl Mesh {
    /// The mesh of a parameter set, with geometry `geometry` and mesh damping `damping`
    /// \[N·s/m\].
    pub fn new(p: &GearPairParameters, geometry: &GearGeometry, damping: f64) -> Self {
        let s = p.pinion_rotation.sign();
        let (sa, ca) = geometry.pressure_angle.sin_cos();
        let (rp, rg) = (geometry.pinion_base_radius, geometry.gear_base_radius);
        let mut g_d = [0.0; DOF];
        let mut g_b = [0.0; DOF];
        g_d[XP] = sa;
        g_d[YP] = s * ca;
        g_d[TP] = rp;
        g_d[XG] = -sa;
        g_d[YG] = -s * ca;
        g_d[TG] = -rg;
        g_b[XP] = -sa;
        g_b[YP] = s * ca;
        g_b[TP] = rp;
        g_b[XG] = sa;
        g_b[YG] = -s * ca;
        g_b[TG] = -rg;
        let dsx = p.pinion_bearing_shift_x_m - p.gear_bearing_shift_x_m;
        let dsy = p.pinion_bearing_shift_y_m - p.gear_bearing_shift_y_m;
        Mesh {
            g_d,
            g_b,
            shift_d: dsx * sa + s * dsy * ca,
            shift_b: -dsx * sa + s * dsy * ca,
            design_backlash: p.backlash_m,
            damping,
            clip: p.clip_viscous_mesh_force,
            form: p.backlash_form,
            geometry: *geometry,
            centre_offset: [
                geometry.design_centre_distance + p.gear_bearing_shift_x_m
                    - p.pinion_bearing_shift_x_m,
                p.gear_bearing_shift_y_m - p.pinion_bearing_shift_y_m,
            ],
        }
    }

    /// The mesh damping c_m \[N·s/m\].
    pub fn damping(&self) -> f64 {
        self.damping
    }

    /// Actual centre distance l of the journals at `q` \[m\].
    pub fn centre_distance(&self, q: &[f64; DOF]) -> f64 {
        (self.centre_offset[0] + q[XG] - q[XP]).hypot(self.centre_offset[1] + q[YG] - q[YP])
    }

    fn centre_line(&self, q: &[f64; DOF]) -> CentreLine {
        let dx = self.centre_offset[0] + q[XG] - q[XP];
        let dy = self.centre_offset[1] + q[YG] - q[YP];
        let l = dx.hypot(dy);
        let rb = self.geometry.pinion_base_radius + self.geometry.gear_base_radius;
        let cos_w = rb / l;
        let sin_w = (1.0 - cos_w * cos_w).sqrt();
        CentreLine {
            l,
            u: [dx / l, dy / l],
            db_dl: 2.0 * sin_w,
            d2b_dl2: 2.0 * cos_w * cos_w / (l * sin_w),
        }
    }

    /// Drive deflection δ_d at `q` for transmission error `e` \[m\].
    #[inline]
    fn drive_deflection(&self, q: &[f64; DOF], e: f64) -> f64 {
        dot(&self.g_d, q) + self.shift_d - e
    }

    /// The effective backlash b_eff at `q` \[m\] (linear or involute form).
    pub fn effective_backlash(&self, q: &[f64; DOF]) -> f64 {
        match self.form {
            BacklashForm::Linear => {
                self.design_backlash + dot(&self.g_b, q) - dot(&self.g_d, q) + self.shift_b
                    - self.shift_d
            }
            BacklashForm::Involute => self
                .geometry
                .involute_backlash(self.design_backlash, self.centre_distance(q)),
        }
    }

    /// Back gap β = δ_b + b′ and its gradient ∇β at `q`.
    #[inline]
    fn back_gap(&self, q: &[f64; DOF], e: f64) -> (f64, [f64; DOF], Option<CentreLine>) {
        match self.form {
            BacklashForm::Linear => (
                dot(&self.g_b, q) + self.shift_b - e + self.design_backlash,
                self.g_b,
                None,
            ),
            BacklashForm::Involute => {
                let cl = self.centre_line(q);
                let b = self.geometry.involute_backlash(self.design_backlash, cl.l);
                let mut grad = self.g_d;
                for (i, c, sign) in TRANSLATIONS {
                    grad[i] += cl.db_dl * sign * cl.u[c];
                }
                (self.drive_deflection(q, e) + b, grad, Some(cl))
            }
        }
    }

    /// Mesh state, back gradient and centre-line data at `(q, v)` with stiffnesses `k_d`,
    /// `k_b` \[N/m\] and transmission error `e` \[m\], `e_dot` \[m/s\].
    #[inline]
    fn evaluate(
        &self,
        k_d: f64,
        k_b: f64,
        e: f64,
        e_dot: f64,
        q: &[f64; DOF],
        v: &[f64; DOF],
    ) -> (MeshState, [f64; DOF], Option<CentreLine>, bool, bool) {
        let dd = self.drive_deflection(q, e);
        let (beta, grad_b, cl) = self.back_gap(q, e);
        let h_d = dd > 0.0;
        let h_b = beta < 0.0;
        let (mut f_d, mut f_b) = (0.0, 0.0);
        let (mut active_d, mut active_b) = (h_d, h_b);
        if h_d {
            f_d = k_d * dd + self.damping * (dot(&self.g_d, v) - e_dot);
            if self.clip && f_d < 0.0 {
                f_d = 0.0;
                active_d = false;
            }
        }
        if h_b {
            f_b = k_b * beta + self.damping * (dot(&grad_b, v) - e_dot);
            if self.clip && f_b > 0.0 {
                f_b = 0.0;
                active_b = false;
            }
        }
        let state = MeshState {
            drive_deflection_m: dd,
            back_deflection_m: beta - self.design_backlash,
            drive_contact: h_d,
            back_contact: h_b,
            drive_force_n: f_d,
            back_force_n: f_b,
            dynamic_force_n: f_d + f_b,
            effective_backlash_m: beta - dd,
            state: ContactState::from_switches(h_d, h_b),
        };
        (state, grad_b, cl, active_d, active_b)
    }

    /// The mesh state at `(q, v)` with stiffnesses `k_d`, `k_b` \[N/m\] and transmission
    /// error `e` \[m\], `e_dot` \[m/s\].
    pub fn state(
        &self,
        k_d: f64,
        k_b: f64,
        e: f64,
        e_dot: f64,
        q: &[f64; DOF],
        v: &[f64; DOF],
    ) -> MeshState {
        self.evaluate(k_d, k_b, e, e_dot, q, v).0
    }

    /// Adds the generalised mesh force F_m = −f_d g_d − f_b ∇β to `f` \[N, N·m\].
    #[inline]
    pub fn add_force(
        &self,
        k_d: f64,
        k_b: f64,
        e: f64,
        e_dot: f64,
        q: &[f64; DOF],
        v: &[f64; DOF],
        f: &mut [f64; DOF],
    ) {
        let (s, grad_b, _, _, _) = self.evaluate(k_d, k_b, e, e_dot, q, v);
        for i in 0..DOF {
            f[i] -= s.drive_force_n * self.g_d[i] + s.back_force_n * grad_b[i];
        }
    }

    /// Adds F_m to `f` and the exact tangents K_T,m = −∂F_m/∂q to `k`, C_T,m = −∂F_m/∂q̇ to
    /// `c` (one-sided at the switching surfaces).
    pub fn add_tangent(
        &self,
        k_d: f64,
        k_b: f64,
        e: f64,
        e_dot: f64,
        q: &[f64; DOF],
        v: &[f64; DOF],
        f: &mut [f64; DOF],
        k: &mut Matrix,
        c: &mut Matrix,
    ) {
        let (s, gb, cl, active_d, active_b) = self.evaluate(k_d, k_b, e, e_dot, q, v);
        let gd = &self.g_d;
        for i in 0..DOF {
            f[i] -= s.drive_force_n * gd[i] + s.back_force_n * gb[i];
        }
        if active_d {
            for i in 0..DOF {
                for j in 0..DOF {
                    k[i][j] += k_d * gd[i] * gd[j];
                    c[i][j] += self.damping * gd[i] * gd[j];
                }
            }
        }
        // H = ∇²β (involute form only), over the four translations.
        let mut hess = [[0.0; DOF]; DOF];
        if let Some(cl) = cl {
            let (ux, uy) = (cl.u[0], cl.u[1]);
            let proj = [[1.0 - ux * ux, -ux * uy], [-ux * uy, 1.0 - uy * uy]];
            for (a, ca, sa) in TRANSLATIONS {
                for (b, cb, sb) in TRANSLATIONS {
                    hess[a][b] = sa
                        * sb
                        * (cl.d2b_dl2 * cl.u[ca] * cl.u[cb] + cl.db_dl / cl.l * proj[ca][cb]);
                }
            }
        }
        if active_b {
            let mut hv = [0.0; DOF];
            for i in 0..DOF {
                hv[i] = dot(&hess[i], v);
            }
            for i in 0..DOF {
                for j in 0..DOF {
                    k[i][j] +=
                        gb[i] * (k_b * gb[j] + self.damping * hv[j]) + s.back_force_n * hess[i][j];
                    c[i][j] += self.damping * gb[i] * gb[j];
                }
            }
        }
    }

    /// The elastic mesh potential V_m = ½ k_d h_d δ_d² + ½ k_b h_b β² \[J\].
    pub fn potential(&self, k_d: f64, k_b: f64, e: f64, q: &[f64; DOF]) -> f64 {
        let dd = self.drive_deflection(q, e);
        let (beta, _, _) = self.back_gap(q, e);
        let mut v = 0.0;
        if dd > 0.0 {
            v += 0.5 * k_d * dd * dd;
        }
        if beta < 0.0 {
            v += 0.5 * k_b * beta * beta;
        }
        v
    }
}

#[inline(always)]
fn dot(a: &[f64; DOF], b: &[f64; DOF]) -> f64 {
    let mut s = 0.0;
    for i in 0..DOF {
        s += a[i] * b[i];
    }
    s
}
