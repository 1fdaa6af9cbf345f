//! Model-level tests of the backlash gear pair: geometry, stiffness waveform, mesh law and
//! its tangent, bearings in newtons, the full tangent and the mirror rule (spec §10).

use super::mesh::ContactState;
use super::parameters::{
    BacklashForm, GearPairParameters, OperatingPoint, RotationSense, SteHarmonic, StiffnessWaveform,
};
use super::*;
use crate::model::bearing::short::short_bearing_quadrature;
use std::f64::consts::PI;

/// SplitMix64 (Steele, Lea & Flood 2014): deterministic test states, no dependency.
pub(super) struct Rng(u64);

impl Rng {
    pub(super) fn new(seed: u64) -> Self {
        Rng(seed)
    }
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [lo, hi).
    pub(super) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn model(p: &GearPairParameters) -> BacklashGearPair {
    BacklashGearPair::new(p, &OperatingPoint::default()).unwrap()
}

/// A parameter set whose assembly is tight (gear bearing moved 150 µm towards the pinion:
/// b₀ = 50 − 102.6 = −52.6 µm), so that wedged states exist.
fn tight(form: BacklashForm) -> GearPairParameters {
    GearPairParameters {
        gear_bearing_shift_x_m: -150e-6,
        backlash_form: form,
        ..GearPairParameters::default()
    }
}

/// The four meshes used by the randomised mesh tests: default and tight, linear and
/// involute.
fn mesh_models() -> Vec<BacklashGearPair> {
    let mut out = Vec::new();
    for form in [BacklashForm::Linear, BacklashForm::Involute] {
        out.push(model(&GearPairParameters {
            backlash_form: form,
            ..GearPairParameters::default()
        }));
        out.push(model(&tight(form)));
    }
    out
}

/// A random coordinate vector: journals uniform in ±0.5C, θ_g in ±1e-4 rad, and θ_p chosen
/// so that the drive deflection (with e = 0) is uniform in [−110, 60] µm, which visits all
/// four contact states across [`mesh_models`].
fn random_q(m: &BacklashGearPair, rng: &mut Rng) -> [f64; DOF] {
    let c = m.clearance();
    let mut q = [0.0; DOF];
    for i in [XP, YP, XG, YG] {
        q[i] = rng.uniform(-0.5, 0.5) * c;
    }
    q[TG] = rng.uniform(-1e-4, 1e-4);
    let target = rng.uniform(-110e-6, 60e-6);
    let now = m
        .mesh()
        .state(1.0, 1.0, 0.0, 0.0, &q, &[0.0; DOF])
        .drive_deflection_m;
    q[TP] = (target - now) / m.geometry().pinion_base_radius;
    q
}

/// Finite-difference steps of the mesh tests: 1e-10 m on translations and on the contact
/// lines (1e-10/r rad on rotations). The mesh law is piecewise quadratic (linear form) or
/// smooth on the scale of l ≈ 0.1 m (involute), so central differences are exact up to
/// round-off, ~1e-16·4e3 N / 1e-10 m ≈ 4e-3 N/m against entries of 1e5–4e8.
fn mesh_steps(m: &BacklashGearPair) -> [f64; DOF] {
    let g = m.geometry();
    [
        1e-10,
        1e-10,
        1e-10 / g.pinion_base_radius,
        1e-10,
        1e-10,
        1e-10 / g.gear_base_radius,
    ]
}

/// States this close to a switching surface (|δ_d| or |δ_b + b′| in metres) are skipped by
/// the finite-difference tests: a step of 1e-10 m moves each deflection by < 1e-9 m.
const SWITCH_MARGIN: f64 = 1e-8;

fn near_switch(m: &BacklashGearPair, q: &[f64; DOF]) -> bool {
    near_switch_by(m, q, SWITCH_MARGIN)
}

fn near_switch_by(m: &BacklashGearPair, q: &[f64; DOF], margin: f64) -> bool {
    let s = m.mesh().state(1.0, 1.0, 0.0, 0.0, q, &[0.0; DOF]);
    s.drive_deflection_m.abs() < margin
        || (s.back_deflection_m + m.parameters().backlash_m).abs() < margin
}

/// Oracle: spec §9.2 derived values, rounded there to 0.001 mm (radii, l₀′) and 0.001 (ε_c);
/// tolerance half a unit of that last digit. Pitch radii and l₀′ are exact products
/// (1e-15 m). Mesh frequency: z_p·10 000 rpm/60 = 4166.67 Hz (1e-9 relative).
#[test]
fn geometry_matches_the_default_set() {
    let m = model(&GearPairParameters::default());
    let g = m.geometry();
    assert!((g.pinion_pitch_radius - 37.5e-3).abs() < 1e-15);
    assert!((g.gear_pitch_radius - 58.5e-3).abs() < 1e-15);
    assert!((g.design_centre_distance - 96.0e-3).abs() < 1e-15);
    assert!(
        (g.pinion_base_radius - 35.238e-3).abs() < 0.5e-6,
        "{}",
        g.pinion_base_radius
    );
    assert!(
        (g.gear_base_radius - 54.972e-3).abs() < 0.5e-6,
        "{}",
        g.gear_base_radius
    );
    assert!(
        (g.contact_ratio - 1.660).abs() < 0.5e-3,
        "{}",
        g.contact_ratio
    );
    assert!((g.base_pitch - PI * 3e-3 * 20f64.to_radians().cos()).abs() < 1e-15);
    let f_m = 25.0 * 10_000.0 / 60.0;
    assert!((m.mesh_frequency_hz() / f_m - 1.0).abs() < 1e-9);
    assert!((m.mesh_period() * f_m - 1.0).abs() < 1e-9);
    // Spec §2.3: ω_g = −s|ω_p| z_p/z_g.
    assert!((m.gear_speed_rad_s() / m.pinion_speed_rad_s() + 25.0 / 39.0).abs() < 1e-15);
    assert_eq!(m.input_period(), Some(m.mesh_period()));
}

/// Oracle: the mean of the rectangular wave over one period by the midpoint rule with
/// N = 10⁵ nodes; at most two cells straddle a jump, so the quadrature error is at most
/// 2(k_dbl − k_sgl)/N ≈ 4e3 N/m (1e-5 relative; tolerance 2e-5 relative). Also the two
/// levels: k_dbl/k_sgl = r_k and k̄ = k_sgl[(2 − ε_c) + r_k(ε_c − 1)] (1e-14 relative).
#[test]
fn rectangular_stiffness_has_the_mean_stiffness() {
    let m = model(&GearPairParameters::default());
    let w = m.stiffness_wave();
    assert!((w.double / w.single - 1.8).abs() < 1e-14);
    let d = m.geometry().contact_ratio - 1.0;
    assert!((w.single * ((1.0 - d) + 1.8 * d) / 4e8 - 1.0).abs() < 1e-14);
    let n = 100_000;
    let mean: f64 = (0..n)
        .map(|i| w.at_phase((i as f64 + 0.5) / n as f64))
        .sum::<f64>()
        / n as f64;
    assert!((mean / 4e8 - 1.0).abs() < 2e-5, "{mean}");
    // Through the model's inputs: k at t = 0 (phase 0) is the double-contact value, and
    // half a period later the single one (ε_c − 1 = 0.66 > 0.5 so phase 0.7 is single).
    let u = m.inputs(0.0);
    assert_eq!(u.drive_stiffness, w.double);
    assert_eq!(m.inputs(0.7 * m.mesh_period()).drive_stiffness, w.single);
}

/// Oracles: (1) the Fourier form's period mean is k̄ exactly (midpoint rule with more nodes
/// than twice the harmonics integrates a trigonometric polynomial exactly; 1e-12 relative);
/// (2) its mean-square distance to the rectangular wave equals the Parseval tail
/// Σ_{n>N} c_n²/2, c_n = 2Δk sin(nπd)/(nπ) (tail summed to n = 10⁶, remainder < 2Δk²/(π²10⁶));
/// quadrature of the discontinuous squared difference with 2¹⁸ midpoints is good to ~1e-3
/// relative, tolerance 2 %; (3) the distance decreases for N = 5, 20, 80.
#[test]
fn fourier_stiffness_converges_to_the_rectangular_wave() {
    let rect = *model(&GearPairParameters::default()).stiffness_wave();
    let dk = rect.double - rect.single;
    let d = rect.double_fraction;
    let mut last = f64::INFINITY;
    for harmonics in [5u32, 20, 80] {
        let mut w = rect;
        w.waveform = StiffnessWaveform::Fourier;
        w.harmonics = harmonics;
        let nq = 1usize << 18;
        let (mut mean, mut ms) = (0.0, 0.0);
        for i in 0..nq {
            let ph = (i as f64 + 0.5) / nq as f64;
            let k = w.at_phase(ph);
            mean += k;
            ms += (k - rect.at_phase(ph)).powi(2);
        }
        mean /= nq as f64;
        ms /= nq as f64;
        assert!((mean / rect.mean - 1.0).abs() < 1e-12, "{mean}");
        let tail: f64 = ((harmonics + 1)..1_000_000)
            .map(|n| {
                let nf = f64::from(n);
                let c = 2.0 * dk * (nf * PI * d).sin() / (nf * PI);
                0.5 * c * c
            })
            .sum();
        assert!(
            (ms / tail - 1.0).abs() < 0.02,
            "N={harmonics}: {ms} vs {tail}"
        );
        assert!(ms < last);
        last = ms;
    }
}

/// Oracle: F_m = −∇V_m (spec §3.2, energy consistency), V_m by central differences with
/// 100× [`mesh_steps`] (1e-8 m: the involute b(l) carries ~1e-17 m of round-off from acos,
/// which a 1e-10 m step would amplify to ~1e-3 N; V is piecewise quadratic or smooth on the
/// 0.1 m scale, so truncation is negligible) at zero velocity, skipping states within
/// 1e-6 m of a switch, for the four meshes of [`mesh_models`] (linear and
/// involute, loose and tight) at 400 random states each; every contact state occurs.
/// Tolerance 1e-7 relative to max(|F|, k̄·1 µm).
#[test]
fn mesh_force_is_minus_the_gradient_of_its_potential() {
    let mut rng = Rng::new(0x5eed_0001);
    let mut seen = std::collections::HashSet::new();
    let (kd, kb) = (4.3e8, 3.1e8);
    for m in mesh_models() {
        let h = mesh_steps(&m).map(|x| 100.0 * x);
        for _ in 0..400 {
            let q = random_q(&m, &mut rng);
            if near_switch_by(&m, &q, 1e-6) {
                continue;
            }
            seen.insert(m.mesh().state(kd, kb, 0.0, 0.0, &q, &[0.0; DOF]).state);
            let mut f = [0.0; DOF];
            m.mesh()
                .add_force(kd, kb, 0.0, 0.0, &q, &[0.0; DOF], &mut f);
            let scale = f.iter().fold(4e8 * 1e-6, |a: f64, v| a.max(v.abs()));
            for j in 0..DOF {
                let (mut qp, mut qm) = (q, q);
                qp[j] += h[j];
                qm[j] -= h[j];
                let grad = (m.mesh().potential(kd, kb, 0.0, &qp)
                    - m.mesh().potential(kd, kb, 0.0, &qm))
                    / (2.0 * h[j]);
                assert!(
                    (f[j] + grad).abs() < 1e-7 * scale,
                    "j={j}: F={} −∇V={}",
                    f[j],
                    -grad
                );
            }
        }
    }
    for s in [
        ContactState::Drive,
        ContactState::Separated,
        ContactState::Back,
        ContactState::Wedged,
    ] {
        assert!(seen.contains(&s), "{s:?} never visited");
    }
}

/// Oracle: the finite-difference Jacobians −∂F_m/∂q and −∂F_m/∂q̇ ([`mesh_steps`]; velocity
/// steps 1e-6 m/s, exact for the linear velocity dependence) at random states with random
/// velocities (±0.1 m/s, ±3 rad/s) and ė, both backlash forms. Tolerance per entry
/// 1e-6·(|K_ij| + k̄ s_i s_j) with s = (1, 1, r_p^b, 1, 1, r_g^b) (for C: c_m instead of k̄).
#[test]
fn mesh_tangent_matches_finite_differences() {
    let mut rng = Rng::new(0x5eed_0002);
    let (kd, kb, e, e_dot) = (4.3e8, 3.1e8, 1e-6, 0.02);
    for m in mesh_models() {
        let h = mesh_steps(&m);
        let g = m.geometry();
        let s = [1.0, 1.0, g.pinion_base_radius, 1.0, 1.0, g.gear_base_radius];
        for _ in 0..200 {
            let q = random_q(&m, &mut rng);
            if near_switch(&m, &q) {
                continue;
            }
            let mut v = [0.0; DOF];
            for i in 0..DOF {
                v[i] = rng.uniform(-0.1, 0.1) / s[i];
            }
            let (mut f, mut k, mut c) = ([0.0; DOF], [[0.0; DOF]; DOF], [[0.0; DOF]; DOF]);
            m.mesh()
                .add_tangent(kd, kb, e, e_dot, &q, &v, &mut f, &mut k, &mut c);
            let mut f0 = [0.0; DOF];
            m.mesh().add_force(kd, kb, e, e_dot, &q, &v, &mut f0);
            assert_eq!(f, f0);
            for j in 0..DOF {
                let diff = |qp: [f64; DOF], qm: [f64; DOF], vp, vm, step: f64| {
                    let (mut fp, mut fm) = ([0.0; DOF], [0.0; DOF]);
                    m.mesh().add_force(kd, kb, e, e_dot, &qp, &vp, &mut fp);
                    m.mesh().add_force(kd, kb, e, e_dot, &qm, &vm, &mut fm);
                    let mut col = [0.0; DOF];
                    for i in 0..DOF {
                        col[i] = -(fp[i] - fm[i]) / (2.0 * step);
                    }
                    col
                };
                let (mut qp, mut qm) = (q, q);
                qp[j] += h[j];
                qm[j] -= h[j];
                let kc = diff(qp, qm, v, v, h[j]);
                let (mut vp, mut vm) = (v, v);
                vp[j] += 1e-6;
                vm[j] -= 1e-6;
                let cc = diff(q, q, vp, vm, 1e-6);
                for i in 0..DOF {
                    let tk = 1e-6 * (k[i][j].abs() + 4e8 * s[i] * s[j]);
                    assert!(
                        (k[i][j] - kc[i]).abs() < tk,
                        "K[{i}][{j}] {} vs {}",
                        k[i][j],
                        kc[i]
                    );
                    let tc = 1e-6 * (c[i][j].abs() + m.mesh_damping() * s[i] * s[j]);
                    assert!(
                        (c[i][j] - cc[i]).abs() < tc,
                        "C[{i}][{j}] {} vs {}",
                        c[i][j],
                        cc[i]
                    );
                }
            }
        }
    }
}

/// With `clip_viscous_mesh_force` the flank forces never pull (f_d ≥ 0, f_b ≤ 0) even at
/// large separating velocities; without it they can (oracle: the sign definitions of spec
/// §3.2). 400 random states with velocities ±1 m/s.
#[test]
fn clipped_viscous_force_never_pulls() {
    let mut rng = Rng::new(0x5eed_0003);
    let mut pulled = false;
    for clip in [false, true] {
        let m = model(&GearPairParameters {
            clip_viscous_mesh_force: clip,
            ..tight(BacklashForm::Linear)
        });
        for _ in 0..400 {
            let q = random_q(&m, &mut rng);
            let mut v = [0.0; DOF];
            v[TP] = rng.uniform(-1.0, 1.0) / m.geometry().pinion_base_radius;
            let s = m.mesh().state(4e8, 4e8, 0.0, 0.0, &q, &v);
            if clip {
                assert!(s.drive_force_n >= 0.0 && s.back_force_n <= 0.0, "{s:?}");
            } else if s.drive_force_n < 0.0 || s.back_force_n > 0.0 {
                pulled = true;
            }
        }
    }
    assert!(
        pulled,
        "the unclipped law should pull at large separating speed"
    );
}

/// Oracle: spec §3.1/§3.3, a gear translation +Δ along e₁ raises b_eff by 2Δ sin α — exactly
/// (1e-18 m) in the linear form, to first order in the involute form (relative deviation
/// ½b″Δ/(2 sin α) ≈ 4e-5 at Δ = 1 µm; tolerance 1e-4). Both as a bearing shift and as a
/// journal displacement. A translation along e₂ leaves the linear b_eff unchanged (1e-18 m)
/// and changes the involute one by the second-order Taylor value 2 sin α Δ²/(2 l₀′)
/// (tolerance 1e-3 relative; Δ = 10 and 20 µm, so the change scales 4× for 2× Δ).
#[test]
fn backlash_change_under_centre_shifts() {
    let dl = 1e-6;
    let sa = 20f64.to_radians().sin();
    for form in [BacklashForm::Linear, BacklashForm::Involute] {
        let base = GearPairParameters {
            backlash_form: form,
            ..GearPairParameters::default()
        };
        let b0 = model(&base).effective_backlash(&[0.0; DOF]);
        let shifted = model(&GearPairParameters {
            gear_bearing_shift_x_m: dl,
            ..base.clone()
        });
        let mut q = [0.0; DOF];
        q[XG] = dl;
        for b in [
            shifted.effective_backlash(&[0.0; DOF]),
            model(&base).effective_backlash(&q),
        ] {
            let rel = (b - b0) / (2.0 * dl * sa) - 1.0;
            match form {
                BacklashForm::Linear => assert!((b - b0 - 2.0 * dl * sa).abs() < 1e-18),
                BacklashForm::Involute => assert!(rel.abs() < 1e-4 && rel > 0.0, "{rel}"),
            }
        }
        let mut changes = Vec::new();
        for dy in [10e-6, 20e-6] {
            let mut q = [0.0; DOF];
            q[YG] = dy;
            let db = model(&base).effective_backlash(&q) - b0;
            match form {
                BacklashForm::Linear => assert!(db.abs() < 1e-18, "{db}"),
                BacklashForm::Involute => {
                    let taylor = 2.0 * sa * dy * dy / (2.0 * 96e-3);
                    assert!((db / taylor - 1.0).abs() < 1e-3, "{db} vs {taylor}");
                }
            }
            changes.push(db);
        }
        if form == BacklashForm::Involute {
            assert!((changes[1] / changes[0] - 4.0).abs() < 4e-3);
        }
    }
}

/// Oracle: spec §3.3 (§10 test 10), b_involute − b_linear = ½ b″ Δl² + O(Δl³) with
/// b″ = 2cos²α/(l₀′ sin α) ≈ 53.8 m⁻¹: ≈ 1.08 µm at Δl = 200 µm. The third-order term is
/// ~Δl/l₀′ ≈ 0.2 % of the second, so tolerance 1 %; the ratio of the differences at 2Δl and
/// Δl is 4 within 1 %, for shortened and lengthened centre distances.
#[test]
fn involute_backlash_is_second_order_away_from_linear() {
    let g = *model(&GearPairParameters::default()).geometry();
    let a = g.pressure_angle;
    let b2 = 2.0 * a.cos().powi(2) / (g.design_centre_distance * a.sin());
    for sign in [1.0, -1.0] {
        let mut d = Vec::new();
        for dl in [100e-6, 200e-6] {
            let l = g.design_centre_distance + sign * dl;
            let diff = g.involute_backlash(50e-6, l) - g.linear_backlash(50e-6, l);
            assert!((diff / (0.5 * b2 * dl * dl) - 1.0).abs() < 0.01, "{diff}");
            d.push(diff);
        }
        assert!((d[1] / d[0] - 4.0).abs() < 0.04);
        if sign > 0.0 {
            assert!((d[1] - 1.08e-6).abs() < 0.02e-6, "{}", d[1]);
        }
    }
}

/// Bearing force of the model in newtons against direct quadrature of the pressure field
/// (`short_bearing_quadrature`, 128 sign intervals, ~1e-13 accurate) times the same
/// n_b μRL³/(4C²), at 300 random states per journal (ε ≤ 0.9, velocities ±C|ω|) for CCW and
/// CW pinions. Tolerance 1e-5 relative (spec §10 test 1).
#[test]
fn bearing_force_matches_quadrature_in_both_senses() {
    let mut rng = Rng::new(0x5eed_0004);
    for sense in [RotationSense::Ccw, RotationSense::Cw] {
        let m = model(&GearPairParameters {
            pinion_rotation: sense,
            ..GearPairParameters::default()
        });
        let c = m.clearance();
        for _ in 0..300 {
            let mut q = [0.0; DOF];
            let mut v = [0.0; DOF];
            for (ix, iy, w) in [
                (XP, YP, m.pinion_speed_rad_s()),
                (XG, YG, m.gear_speed_rad_s()),
            ] {
                let r = 0.9 * rng.uniform(0.0, 1.0).sqrt() * c;
                let a = rng.uniform(-PI, PI);
                q[ix] = r * a.cos();
                q[iy] = r * a.sin();
                v[ix] = rng.uniform(-1.0, 1.0) * c * w.abs();
                v[iy] = rng.uniform(-1.0, 1.0) * c * w.abs();
            }
            let f = m.bearing_forces(&q, &v);
            for (j, (ix, iy, w)) in [
                (XP, YP, m.pinion_speed_rad_s()),
                (XG, YG, m.gear_speed_rad_s()),
            ]
            .into_iter()
            .enumerate()
            {
                let o =
                    short_bearing_quadrature(q[ix] / c, q[iy] / c, v[ix] / c, v[iy] / c, w, 128);
                let o = [m.bearing_scale() * o[0], m.bearing_scale() * o[1]];
                let err = (f[j][0] - o[0]).hypot(f[j][1] - o[1]) / o[0].hypot(o[1]);
                assert!(err < 1e-5, "{sense:?} journal {j}: {:?} vs {o:?}", f[j]);
            }
        }
    }
}

/// Oracle: the static Ocvirk identities of spec §4.2 for a journal at rest at eccentricity ε
/// (ε = 0.1, 0.5, 0.8, eight attitude directions, both journals, both senses): radial force
/// −4σε²/(1−ε²)² and tangential σπε/(1−ε²)^{3/2} in the journal's sense of rotation, with
/// σ = n_b μRL³|ω|/(4C²). Also the sign(0) regression (§10 test 4): at (0.5C, 0) the y force
/// has the sign of the journal's own ω. Tolerance 1e-12 relative (closed forms, round-off).
#[test]
fn bearing_static_ocvirk_identities_and_sign_regression() {
    for sense in [RotationSense::Ccw, RotationSense::Cw] {
        let m = model(&GearPairParameters {
            pinion_rotation: sense,
            ..GearPairParameters::default()
        });
        let c = m.clearance();
        for (j, (ix, iy, w)) in [
            (XP, YP, m.pinion_speed_rad_s()),
            (XG, YG, m.gear_speed_rad_s()),
        ]
        .into_iter()
        .enumerate()
        {
            let sigma = m.bearing_scale() * w.abs();
            for eps in [0.1, 0.5, 0.8] {
                let r2 = 1.0 - eps * eps;
                let f_r = -4.0 * sigma * eps * eps / (r2 * r2);
                let f_t = sigma * PI * eps / r2.powf(1.5);
                for k in 0..8 {
                    let a = PI * k as f64 / 4.0;
                    let mut q = [0.0; DOF];
                    q[ix] = eps * c * a.cos();
                    q[iy] = eps * c * a.sin();
                    let f = m.bearing_forces(&q, &[0.0; DOF])[j];
                    let radial = f[0] * a.cos() + f[1] * a.sin();
                    let tangential = (-f[0] * a.sin() + f[1] * a.cos()) * w.signum();
                    assert!((radial / f_r - 1.0).abs() < 1e-12, "{radial} vs {f_r}");
                    assert!(
                        (tangential / f_t - 1.0).abs() < 1e-12,
                        "{tangential} vs {f_t}"
                    );
                }
            }
            let mut q = [0.0; DOF];
            q[ix] = 0.5 * c;
            let fy = m.bearing_forces(&q, &[0.0; DOF])[j][1];
            assert_eq!(fy.signum(), w.signum(), "{sense:?} journal {j}: F_y = {fy}");
        }
    }
}

/// A model with every term switched on: unbalance, STE harmonics, torsional supports,
/// lateral damping, Fourier stiffness, involute backlash.
fn busy(form: BacklashForm, sense: RotationSense) -> GearPairParameters {
    GearPairParameters {
        pinion_rotation: sense,
        backlash_form: form,
        mesh_stiffness_waveform: StiffnessWaveform::Fourier,
        pinion_unbalance_m: 5e-6,
        gear_unbalance_m: 3e-6,
        pinion_unbalance_phase_deg: 30.0,
        gear_unbalance_phase_deg: -70.0,
        ste_m: vec![
            SteHarmonic {
                amplitude_m: 2e-6,
                phase_deg: 10.0,
            },
            SteHarmonic {
                amplitude_m: 0.5e-6,
                phase_deg: -40.0,
            },
        ],
        ste_mean_m: 1e-6,
        pinion_torsional_stiffness_nm_per_rad: 1e4,
        gear_torsional_stiffness_nm_per_rad: 2e4,
        pinion_torsional_damping_nms_per_rad: 0.5,
        gear_torsional_damping_nms_per_rad: 0.8,
        lateral_damping_ns_per_m: 100.0,
        ..tight(form)
    }
}

/// Oracle: central differences of `force_with` (steps 1e-5 C on translations, 1e-5 C/r on
/// rotations, 1e-5 C|ω_p| on velocities; the truncation error of the film force is
/// ~(1e-5)² relative) against the model's `tangent_with` (analytic mesh and linear terms,
/// bearings by the §4.2 steps), at 100 random states per model. Tolerance per entry
/// 1e-5·(|K_ij| + k̄ s_i s_j) (C: c_m instead of k̄), s = (1, 1, r_p^b, 1, 1, r_g^b).
#[test]
fn model_tangent_matches_finite_differences() {
    let mut rng = Rng::new(0x5eed_0005);
    for form in [BacklashForm::Linear, BacklashForm::Involute] {
        let m = model(&busy(form, RotationSense::Ccw));
        let g = m.geometry();
        let s = [1.0, 1.0, g.pinion_base_radius, 1.0, 1.0, g.gear_base_radius];
        let c = m.clearance();
        let w = m.pinion_speed_rad_s().abs();
        for _ in 0..100 {
            let q = random_q(&m, &mut rng);
            if near_switch(&m, &q) {
                continue;
            }
            let mut v = [0.0; DOF];
            for i in 0..DOF {
                v[i] = rng.uniform(-0.3, 0.3) * c * w / s[i];
            }
            let t = rng.uniform(0.0, 1e-3);
            let u = m.inputs(t);
            let (mut f, mut k, mut cm) = ([0.0; DOF], [[0.0; DOF]; DOF], [[0.0; DOF]; DOF]);
            m.tangent_with(t, &u, &q, &v, &mut f, &mut k, &mut cm);
            let mut f0 = [0.0; DOF];
            m.force_with(t, &u, &q, &v, &mut f0);
            assert_eq!(f, f0);
            for j in 0..DOF {
                let col = |qp: [f64; DOF], qm: [f64; DOF], vp, vm, h: f64| {
                    let (mut fp, mut fm) = ([0.0; DOF], [0.0; DOF]);
                    m.force_with(t, &u, &qp, &vp, &mut fp);
                    m.force_with(t, &u, &qm, &vm, &mut fm);
                    let mut out = [0.0; DOF];
                    for i in 0..DOF {
                        out[i] = -(fp[i] - fm[i]) / (2.0 * h);
                    }
                    out
                };
                let hq = 1e-5 * c / s[j];
                let (mut qp, mut qm) = (q, q);
                qp[j] += hq;
                qm[j] -= hq;
                let kc = col(qp, qm, v, v, hq);
                let hv = 1e-5 * c * w / s[j];
                let (mut vp, mut vm) = (v, v);
                vp[j] += hv;
                vm[j] -= hv;
                let cc = col(q, q, vp, vm, hv);
                for i in 0..DOF {
                    let tk = 1e-5 * (k[i][j].abs() + 4e8 * s[i] * s[j]);
                    assert!(
                        (k[i][j] - kc[i]).abs() < tk,
                        "{form:?} K[{i}][{j}] {} vs {}",
                        k[i][j],
                        kc[i]
                    );
                    let tc = 1e-5 * (cm[i][j].abs() + m.mesh_damping() * s[i] * s[j]);
                    assert!(
                        (cm[i][j] - cc[i]).abs() < tc,
                        "{form:?} C[{i}][{j}] {} vs {}",
                        cm[i][j],
                        cc[i]
                    );
                }
            }
        }
    }
}

/// The mirror rule of spec §4.2 applied to the whole layout: reflecting e₂ (y → −y for both
/// journals and all y shifts, gravity angle γ → −γ, unbalance phases ψ → −ψ) and reversing
/// the rotation sense leaves the rotations and the mesh unchanged, so
/// f_CW(t, Mq, Mq̇) = M f_CCW(t, q, q̇) with M = diag(1, −1, 1, 1, −1, 1). Oracle: exact
/// symmetry; tolerance 1e-12 relative to max|f| (round-off), 200 random states, both
/// backlash forms, with every term switched on.
#[test]
fn cw_model_mirrors_ccw() {
    let mut rng = Rng::new(0x5eed_0006);
    let mirror = [1.0, -1.0, 1.0, 1.0, -1.0, 1.0];
    for form in [BacklashForm::Linear, BacklashForm::Involute] {
        let base = GearPairParameters {
            pinion_bearing_shift_y_m: 7e-6,
            gear_bearing_shift_y_m: -11e-6,
            ..busy(form, RotationSense::Ccw)
        };
        let ccw = model(&base);
        let cw = model(&GearPairParameters {
            pinion_rotation: RotationSense::Cw,
            pinion_bearing_shift_y_m: -7e-6,
            gear_bearing_shift_y_m: 11e-6,
            gravity_direction_deg: 90.0,
            pinion_unbalance_phase_deg: -base.pinion_unbalance_phase_deg,
            gear_unbalance_phase_deg: -base.gear_unbalance_phase_deg,
            ..base.clone()
        });
        for _ in 0..200 {
            let q = random_q(&ccw, &mut rng);
            let mut v = [0.0; DOF];
            for i in 0..DOF {
                v[i] = rng.uniform(-0.01, 0.01);
            }
            let t = rng.uniform(0.0, 1e-2);
            let (mq, mv): ([f64; DOF], [f64; DOF]) = (
                std::array::from_fn(|i| mirror[i] * q[i]),
                std::array::from_fn(|i| mirror[i] * v[i]),
            );
            let (mut a, mut b) = ([0.0; DOF], [0.0; DOF]);
            ccw.force_with(t, &ccw.inputs(t), &q, &v, &mut a);
            cw.force_with(t, &cw.inputs(t), &mq, &mv, &mut b);
            let scale = a.iter().fold(1.0_f64, |s, x| s.max(x.abs()));
            for i in 0..DOF {
                assert!(
                    (b[i] - mirror[i] * a[i]).abs() < 1e-12 * scale,
                    "{i}: {b:?} vs {a:?}"
                );
            }
        }
    }
}

/// The static loads, inputs and state check: F_s from spec §5 (gravity −e₂ by default,
/// balanced torques for either driving wheel; exact to 1e-12), unbalance m ε ω² at t = 0
/// along the phase, the common period lcm(25, 39) T_m with both unbalances, film rupture at
/// ε ≥ 0.99 and non-finite states refused.
#[test]
fn loads_inputs_and_state_check() {
    let p = GearPairParameters::default();
    let m = model(&p);
    let s = m.static_loads();
    let (rp, rg) = (
        m.geometry().pinion_base_radius,
        m.geometry().gear_base_radius,
    );
    assert!(s[XP].abs() < 1e-12 && (s[YP] + 1.5 * 9.81).abs() < 1e-12);
    assert!((s[YG] + 3.0 * 9.81).abs() < 1e-12);
    assert_eq!(s[TP], 10.0);
    assert!((s[TG] + 10.0 * rg / rp).abs() < 1e-12);
    assert!((m.static_mesh_force() - 10.0 / rp).abs() < 1e-12);
    let g = model(&GearPairParameters {
        driving_wheel: parameters::DrivingWheel::Gear,
        ..p.clone()
    });
    assert_eq!(g.static_loads()[TG], 10.0);
    assert!((g.static_loads()[TP] + 10.0 * rp / rg).abs() < 1e-12);
    assert!((g.static_mesh_force() + 10.0 / rg).abs() < 1e-12);
    let b = model(&busy(BacklashForm::Linear, RotationSense::Ccw));
    let u = b.inputs(0.0);
    let w = b.pinion_speed_rad_s();
    let amp = 1.5 * 5e-6 * w * w;
    let a = 30f64.to_radians();
    assert!((u.unbalance[0] - amp * a.cos()).abs() < 1e-12 * amp);
    assert!((u.unbalance[1] - amp * a.sin()).abs() < 1e-12 * amp);
    assert!((b.input_period().unwrap() / b.mesh_period() - 975.0).abs() < 1e-9);
    let c = m.clearance();
    let mut q = [0.0; DOF];
    q[XG] = 0.995 * c;
    assert!(matches!(
        m.check_state(&q, &[0.0; DOF]),
        Err(crate::system::StateFault::FilmRupture { .. })
    ));
    q[XG] = 0.5 * c;
    assert!(m.check_state(&q, &[0.0; DOF]).is_ok());
    q[TP] = f64::NAN;
    assert_eq!(
        m.check_state(&q, &[0.0; DOF]),
        Err(crate::system::StateFault::NonFinite { index: TP })
    );
    assert_eq!(state_names()[8], "thetad_p");
    let (ep, eg) = m.eccentricities(&[0.3 * c, 0.4 * c, 0.0, 0.0, -0.2 * c, 0.0]);
    assert!((ep - 0.5).abs() < 1e-15 && (eg - 0.2).abs() < 1e-15);
}
