//! The V2-only and V3-only layouts (22 and 26 states, every state evolving) against the model
//! they replace: the 30-state V2 + V3 model with the inactive variant's states held at zero.
//!
//! The oracle [`HeldStateModel`] is that model's right-hand side as it stood before the
//! models were rebuilt from shared components (commit `da5df31`,
//! `model/water_gear_rotor_extended.rs`), transcribed with its own coefficients computed from
//! the public [`Groups`] and [`Parameters`], and with the variants as run-time flags. It shares
//! no right-hand-side code with the layouts (only the film-force law, the forcing inputs of
//! [`WaterGearRotor`] and the integrator). On the states that evolve the two perform the same
//! arithmetic, so their trajectories must agree bit for bit.

use gearwhirl::integrate::rk4::{integrate_grid, Rk4Config, Rk4Mode};
use gearwhirl::model::bearing::film::{FilmForceLaw, JournalKinematics};
use gearwhirl::model::water_gear_rotor::{
    squeeze_coefficient, Forcing, Groups, LineOfAction, Options, Parameters, Torsion,
    WaterGearRotor,
};
use gearwhirl::model::water_gear_rotor_extended::{
    ext_index, ExtendedVariants, Layout, PinionRotor, SeparatePinion, TwoStationRotor, TwoStations,
    EXTENDED_STATES, EXT_VELOCITY_OFFSET, PINION_STATES, TWO_STATION_STATES,
};
use gearwhirl::system::DynamicalSystem;
use std::f64::consts::TAU;

/// One station's coefficients in the former model.
#[derive(Clone, Copy)]
struct OldStation {
    cb1: f64,
    cb2: f64,
    cbf: f64,
    cbq: f64,
    k1: f64,
    k3: f64,
    rate: f64,
}

impl OldStation {
    fn housing(&self, v: f64, x: f64, f: f64) -> f64 {
        -self.cb1 * v
            - self.cbq * v * v.abs()
            - (self.k1 * x + self.k3 * x * x * x) * self.cb2
            - self.cbf * f
    }
}

/// The former 30-state model (V2 + V3 layout, variants as flags, inactive states held).
struct HeldStateModel {
    base: WaterGearRotor,
    variants: ExtendedVariants,
    station1: OldStation,
    station2: OldStation,
    c: [f64; 17],
    q_frozen: f64,
    nx: f64,
    ny: f64,
    pinion: [f64; 5],
    pinion_rate: f64,
}

impl HeldStateModel {
    fn new(p: &Parameters, o: &Options, v: ExtendedVariants, s: f64) -> Self {
        let base = WaterGearRotor::new(p, o, s).unwrap();
        let g: Groups = *base.groups();
        let s2 = s * s / g.stiffness_scale;
        let fb = g.sigma / s;
        let (nx, ny) = o.line_of_action.unit_vector();
        let k = p.shaft_stiffness_n_per_m;
        let m_r = p.rotor_mass_kg;
        let c = p.radial_clearance_m;
        let two = 2.0 * m_r * g.natural_frequency_rad_s;
        let station = |alpha_b: f64, xi_b: f64, k1: f64, k3: f64, q: f64| OldStation {
            cb1: 2.0 * xi_b / (alpha_b * s),
            cb2: 1.0 / (alpha_b * s2),
            cbf: fb * g.turbulence_factor / alpha_b,
            cbq: q,
            k1,
            k3,
            rate: g.sigma * g.turbulence_factor / g.speed_ratio * (1.0 / g.alpha_j + 1.0 / alpha_b),
        };
        let station1 = station(g.alpha_b, g.xi_b, g.kappa_1, g.kappa_3, g.quadratic_damping);
        let station2 = station(
            p.housing2_mass_kg / m_r,
            p.housing2_damping_ns_per_m / two,
            p.suspension2_stiffness_n_per_m / k,
            p.suspension2_cubic_stiffness_n_per_m3 * c * c / k,
            p.housing_quadratic_damping_ns2_per_m2 * c / p.housing2_mass_kg,
        );
        let ap = p.pinion_mass_kg / m_r;
        let xi_p = p.pinion_joint_damping_ns_per_m / two;
        let kappa_p = p.pinion_joint_stiffness_n_per_m / k;
        let mesh_share = 1.0 + ap / g.alpha_g + ap / g.alpha_e;
        let kk =
            (kappa_p * (1.0 + ap) + g.kappa_m * (1.0 + g.mesh_variation) * mesh_share) / (ap * s2);
        let dd = (2.0 * xi_p * (1.0 + ap) + 2.0 * g.xi_m * mesh_share) / (ap * s);
        HeldStateModel {
            variants: v,
            station1,
            station2,
            c: [
                2.0 * g.xi_j / (g.alpha_j * s),       // 0 cj1
                1.0 / (2.0 * g.alpha_j * s2),         // 1 cj2
                fb * g.turbulence_factor / g.alpha_j, // 2 cjf
                2.0 * g.xi_r / s,                     // 3 cr1
                1.0 / s2,                             // 4 cr2
                2.0 * g.xi_g / (g.alpha_g * s),       // 5 cg1
                g.kappa_g / (g.alpha_g * s2),         // 6 cg2
                1.0 / g.alpha_g,                      // 7 cgf
                g.kappa_m / s2,                       // 8 cm1
                2.0 * g.xi_m / s,                     // 9 cm2
                g.gravity / (s * s),                  // 10 gs
                g.preload / s2,                       // 11 f0s
                1.0 / g.alpha_e,                      // 12 inv_ae
                g.unbalance,                          // 13 rho
                g.backlash,                           // 14 beta
                if o.backlash { 1.0 } else { 0.0 },   // 15 backlash on
                g.long_to_short,                      // 16
            ],
            q_frozen: base.frozen_wind_up(),
            nx,
            ny,
            pinion: [
                2.0 * xi_p / s,
                kappa_p / s2,
                2.0 * xi_p / (ap * s),
                kappa_p / (ap * s2),
                1.0 / ap,
            ],
            pinion_rate: 0.5 * dd + (0.25 * dd * dd + kk).sqrt(),
            base,
        }
    }

    fn film(&self, z: &[f64; EXTENDED_STATES], b: usize, j: usize) -> [f64; 2] {
        const V: usize = EXT_VELOCITY_OFFSET;
        self.base
            .station()
            .law()
            .force(&JournalKinematics::unit_spin(
                z[j] - z[b],
                z[j + 1] - z[b + 1],
                z[j + V] - z[b + V],
                z[j + 1 + V] - z[b + 1 + V],
            ))
    }

    fn dead_zone(&self, d: f64) -> f64 {
        if self.c[15] == 0.0 {
            return d;
        }
        let b = self.c[14];
        if d > b {
            d - b
        } else if d < -b {
            d + b
        } else {
            0.0
        }
    }
}

impl DynamicalSystem<EXTENDED_STATES> for HeldStateModel {
    type Inputs = Forcing;

    fn inputs(&self, t: f64) -> Forcing {
        self.base.inputs(t)
    }

    fn rhs_with(
        &self,
        _t: f64,
        u: &Forcing,
        z: &[f64; EXTENDED_STATES],
        o: &mut [f64; EXTENDED_STATES],
    ) {
        use ext_index::*;
        const V: usize = EXT_VELOCITY_OFFSET;
        let [cj1, cj2, cjf, cr1, cr2, cg1, cg2, cgf, cm1, cm2, gs, f0s, inv_ae, rho, ..] = self.c;
        let [cp1, cp2, cpp1, cpp2, inv_ap] = self.pinion;
        let two = self.variants.two_stations;
        let pin = self.variants.separate_pinion;
        let [fx, fy] = self.film(z, X_B, X_J);
        let frozen = self.base.options().torsion == Torsion::Frozen;
        let (q, vq) = if frozen {
            (self.q_frozen, 0.0)
        } else {
            (z[Q], z[Q + V])
        };
        let (mx, my) = if pin { (X_P, Y_P) } else { (X_R, Y_R) };
        let dl = (z[mx] - z[X_G]) * self.nx + (z[my] - z[Y_G]) * self.ny + q - u.error;
        let dld = (z[mx + V] - z[X_G + V]) * self.nx + (z[my + V] - z[Y_G + V]) * self.ny + vq
            - u.error_rate;
        let fm = cm1 * u.mesh_factor * self.dead_zone(dl) + cm2 * dld;
        o[..V].copy_from_slice(&z[V..]);
        let s1 = &self.station1;
        o[X_B + V] = s1.housing(z[X_B + V], z[X_B], fx);
        o[Y_B + V] = s1.housing(z[Y_B + V], z[Y_B], fy) - gs;
        o[X_J + V] = -cj1 * z[X_J + V] - (z[X_J] - z[X_R]) * cj2 + cjf * fx;
        o[Y_J + V] = -cj1 * z[Y_J + V] - (z[Y_J] - z[Y_R]) * cj2 + cjf * fy - gs;
        let (shx, shy) = if two {
            let [fx2, fy2] = self.film(z, X_B2, X_J2);
            let s2 = &self.station2;
            o[X_B2 + V] = s2.housing(z[X_B2 + V], z[X_B2], fx2);
            o[Y_B2 + V] = s2.housing(z[Y_B2 + V], z[Y_B2], fy2) - gs;
            o[X_J2 + V] = -cj1 * z[X_J2 + V] - (z[X_J2] - z[X_R]) * cj2 + cjf * fx2;
            o[Y_J2 + V] = -cj1 * z[Y_J2 + V] - (z[Y_J2] - z[Y_R]) * cj2 + cjf * fy2 - gs;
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
        let (dx, dy) = if pin {
            let jx = cp1 * (z[X_R + V] - z[X_P + V]) + cp2 * (z[X_R] - z[X_P]);
            let jy = cp1 * (z[Y_R + V] - z[Y_P + V]) + cp2 * (z[Y_R] - z[Y_P]);
            o[X_P + V] = -cpp1 * (z[X_P + V] - z[X_R + V])
                - cpp2 * (z[X_P] - z[X_R])
                - fm * self.nx * inv_ap;
            o[Y_P + V] = -cpp1 * (z[Y_P + V] - z[Y_R + V])
                - cpp2 * (z[Y_P] - z[Y_R])
                - fm * self.ny * inv_ap
                - gs;
            (jx, jy)
        } else {
            for i in [X_P, Y_P] {
                o[i] = 0.0;
                o[i + V] = 0.0;
            }
            (fm * self.nx, fm * self.ny)
        };
        o[X_R + V] = -cr1 * z[X_R + V] - shx * cr2 + rho * u.cos_spin - dx;
        o[Y_R + V] = -cr1 * z[Y_R + V] - shy * cr2 + rho * u.sin_spin - dy - gs;
        o[X_G + V] = -cg1 * z[X_G + V] - cg2 * z[X_G] + fm * self.nx * cgf;
        o[Y_G + V] = -cg1 * z[Y_G + V] - cg2 * z[Y_G] + fm * self.ny * cgf - gs;
        if frozen {
            o[Q] = 0.0;
            o[Q + V] = 0.0;
        } else {
            o[Q + V] = (f0s - fm) * inv_ae;
        }
    }

    fn input_period(&self) -> Option<f64> {
        self.base.input_period()
    }

    fn stiffness_rate(&self, z: &[f64; EXTENDED_STATES]) -> Option<f64> {
        use ext_index::*;
        let law = self.base.options().film_law;
        let film = |st: &OldStation, b: usize, j: usize| {
            let (dx, dy) = (z[j] - z[b], z[j + 1] - z[b + 1]);
            let e2 = (dx * dx + dy * dy).min(0.999_999);
            st.rate * squeeze_coefficient(law, self.c[16], e2)
        };
        let mut rate = film(&self.station1, X_B, X_J);
        if self.variants.two_stations {
            rate = rate.max(film(&self.station2, X_B2, X_J2));
        }
        if self.variants.separate_pinion {
            rate = rate.max(self.pinion_rate);
        }
        Some(rate)
    }
}

/// Index in the 30-state vector of each state of a layout `L` with `N` states: the base nine,
/// then station 2 (V3) and the pinion (V2), and the same for the velocities.
fn embedding<L: Layout, const N: usize>() -> [usize; N] {
    let mut coords: Vec<usize> = (0..9).collect();
    if L::STATION2.is_some() {
        coords.extend(ext_index::X_B2..=ext_index::Y_J2);
    }
    if L::PINION.is_some() {
        coords.extend([ext_index::X_P, ext_index::Y_P]);
    }
    assert_eq!(2 * coords.len(), N);
    let velocities = coords.iter().map(|i| i + EXT_VELOCITY_OFFSET);
    let all: Vec<usize> = coords.iter().copied().chain(velocities).collect();
    all.try_into().unwrap()
}

/// Runs the layout and the held-state model from the layout's default start embedded in 30
/// states, and compares every recorded state bit for bit; the held states must stay zero.
fn compare<L: Layout, const N: usize, M: DynamicalSystem<N>>(
    layout: &M,
    x0: [f64; N],
    held: &HeldStateModel,
    mode: Rk4Mode,
) -> usize {
    let map = embedding::<L, N>();
    let mut y0 = [0.0; EXTENDED_STATES];
    for (i, &k) in map.iter().enumerate() {
        y0[k] = x0[i];
    }
    let cfg = Rk4Config {
        step: TAU / 600.0,
        mode,
    };
    let (mut x, mut y) = (x0, y0);
    let mut compared = 0;
    // Five revolutions in chunks of 60 steps, comparing after each chunk.
    for chunk in 0..50u64 {
        let t = chunk as f64 * 60.0 * cfg.step;
        let a = integrate_grid(layout, t, x, 60, &cfg, &mut ());
        let b = integrate_grid(held, t, y, 60, &cfg, &mut ());
        assert_eq!(a.max_substeps, b.max_substeps, "chunk {chunk}: sub-steps");
        (x, y) = (a.x, b.x);
        for (i, &k) in map.iter().enumerate() {
            assert_eq!(x[i].to_bits(), y[k].to_bits(), "chunk {chunk}: state {i}");
            compared += 1;
        }
        for (k, v) in y.iter().enumerate() {
            if !map.contains(&k) {
                assert_eq!(*v, 0.0, "held state {k}");
            }
        }
    }
    compared
}

/// Oracle: the former 30-state model with the other variant held (module docs). The V2-only
/// layout against it with V2 on, the V3-only layout with V3 on, at s = 0.5 and 2.0 (period-1
/// and torus responses), for the default options and for frozen torsion + a 20° line of
/// action + quadratic damping with a stiffer second housing; plain RK4 and sub-stepped RK4
/// (whose sub-step counts come from `stiffness_rate` and the step-doubling estimate), over
/// five revolutions. Tolerance: none — bit for bit, and the held states of the old model stay
/// exactly zero.
#[test]
fn layouts_reproduce_the_held_state_model_bit_for_bit() {
    let p_alt = Parameters {
        housing_quadratic_damping_ns2_per_m2: 5.0e3,
        suspension2_stiffness_n_per_m: 4.0e7,
        ..Parameters::default()
    };
    let o_alt = Options {
        torsion: Torsion::Frozen,
        line_of_action: LineOfAction::PressureAngle(20.0),
        ..Options::default()
    };
    let cases = [(Parameters::default(), Options::default()), (p_alt, o_alt)];
    let modes = [
        Rk4Mode::Plain { probe_interval: 8 },
        Rk4Mode::SubStepped {
            tolerance: 1e-6,
            max_substeps: 4096,
        },
    ];
    let mut compared = 0;
    for (p, o) in &cases {
        for s in [0.5, 2.0] {
            for mode in modes {
                let v2 = PinionRotor::new(p, o, s).unwrap();
                let held = HeldStateModel::new(p, o, SeparatePinion::VARIANTS, s);
                compared += compare::<SeparatePinion, PINION_STATES, _>(
                    &v2,
                    v2.default_initial_state(),
                    &held,
                    mode,
                );
                let v3 = TwoStationRotor::new(p, o, s).unwrap();
                let held = HeldStateModel::new(p, o, TwoStations::VARIANTS, s);
                compared += compare::<TwoStations, TWO_STATION_STATES, _>(
                    &v3,
                    v3.default_initial_state(),
                    &held,
                    mode,
                );
            }
        }
    }
    eprintln!("layouts against the held-state model: {compared} values identical");
}
