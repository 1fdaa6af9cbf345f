//! The finite-length solver against published dynamic coefficients of the two-axial-groove
//! journal bearing (issue 8: "published dynamic coefficients of two-axial-groove bearings
//! (Lund & Thomsen 1978 or Someya 1989)").
//!
//! # Source of the numbers
//! Lund, J. W. & Thomsen, K. K. (1978), "A calculation method and data for the dynamic
//! coefficients of oil-lubricated journal bearings", in *Topics in Fluid Film Bearing and
//! Rotor Bearing System Design and Optimization*, ASME, pp. 1–28: the two-axial-groove
//! bearing tables for L/D = 0.5 and 1. The original scan was not available here; the rows
//! are the transcription in ROSS (repository `petrobras/ross`, file
//! `ross/tests/test_fluid_film_literature.py`, constant `LT_TWO_AXIAL_GROOVE`, added in commit
//! 4cee6b17, unchanged at e9a8c5170c1471ab0f2970a3daa27b8529c0cbeb and at the snapshot
//! 631a249adbae414d5f5f986479b58f1a4c47935e), copied digit for digit. ROSS describes them as
//! isoviscous finite-length solutions with the Swift–Stieber (free-boundary) condition, two
//! 20° axial grooves at the horizontal split (two 160° pads), load vertical between the
//! grooves, in the load frame (x along the load, y 90° ahead in the rotation sense),
//! S = μNLD(R/C)²/W (N in rev/s), K = kC/W, B = cCω/W; the table prints one off-diagonal
//! damping B_xy. ROSS left out the L/D = 1, S = 0.358 row (its printed K_yy breaks the
//! column's trend; the row's other values are not in ROSS either), so it is not here. No
//! machine-readable copy of Someya's (1989) *Journal-Bearing Databook* tables was found.
//!
//! # Model of the table's bearing
//! Two [`AxialGroove`]s at Θ = 0 and π (±90° from the load, which points to −y), supply
//! pressure 0 (ambient), length fraction 0.999 (every interior axial node: a full-length
//! pad boundary, as in the table's pads), [`Cavitation::SwiftStieber`]. The load is set from
//! the table's S and the Newton ([`solve_equilibrium`]) finds ε and φ; the eight
//! coefficients come from [`dynamic_coefficients`] in the load frame.
//!
//! A groove holds the grid nodes within half its width of its centre, and the grid follows
//! the film (node 0 on h_min), so a groove edge is placed to the node spacing Δθ = 2π/n and
//! moves by whole nodes as the journal turns: the film force is a staircase in the journal's
//! angular position (steps of ~10⁻³ W at n = 720). Two consequences, both handled here and
//! reported as a finding (docs/validation.md §2b):
//! - the nodes held by a groove of width w span on average w − Δθ, so the pads are on
//!   average 180° − w + Δθ long; the grooves are given w = 20° + Δθ so that the pads are
//!   160° on average, as in the table (with w = 20° the attitude angles are up to 0.47°
//!   higher at n = 720);
//! - the Newton cannot reach the default 10⁻⁶ residual across a step (at n = 360 it stops at
//!   2.2·10⁻³), so the equilibrium tolerance is [`EQUILIBRIUM_TOLERANCE`], and the position
//!   perturbation of the stiffness is [`POSITION_STEP`] = 0.02 C, which spans several node
//!   crossings (the stiffness of a ±0.001 C step is dominated by one crossing: K_xx = 1.01
//!   against 1.69 at L/D = 0.5, S = 1.656). The velocity step stays 10⁻³ (it moves no node).

use super::*;
use std::f64::consts::PI;

/// One table row: S, ε, φ (deg), K_xx, K_xy, K_yx, K_yy, B_xx, B_xy (= B_yx), B_yy.
type Row = (f64, f64, f64, f64, f64, f64, f64, f64, f64, f64);

/// Lund & Thomsen (1978), two axial grooves, L/D = 0.5 (source: module docs).
const LT_LD_HALF: [Row; 5] = [
    (
        1.656, 0.244, 65.85, 1.69, 5.06, -2.20, 1.95, 9.93, 2.15, 4.80,
    ),
    (
        0.917, 0.372, 57.45, 2.12, 4.01, -1.30, 1.85, 7.70, 2.06, 3.23,
    ),
    (
        0.580, 0.477, 51.01, 2.67, 3.70, -0.78, 1.75, 6.96, 1.94, 2.40,
    ),
    (
        0.379, 0.570, 45.43, 3.33, 3.64, -0.43, 1.68, 6.76, 1.87, 1.89,
    ),
    (
        0.244, 0.655, 40.25, 4.21, 3.74, -0.13, 1.64, 6.87, 1.82, 1.54,
    ),
];

/// Lund & Thomsen (1978), two axial grooves, L/D = 1 (source: module docs).
const LT_LD_ONE: [Row; 5] = [
    (
        0.991, 0.150, 70.58, 1.56, 7.29, -2.16, 1.52, 14.66, 1.58, 4.49,
    ),
    (
        0.635, 0.224, 63.54, 1.62, 5.33, -1.57, 1.56, 10.80, 1.70, 3.41,
    ),
    (
        0.235, 0.460, 49.27, 2.19, 3.57, -0.80, 1.55, 7.36, 1.89, 2.19,
    ),
    (
        0.159, 0.559, 44.33, 2.73, 3.36, -0.48, 1.48, 6.94, 1.78, 1.74,
    ),
    (
        0.108, 0.650, 39.72, 3.45, 3.34, -0.23, 1.44, 6.89, 1.72, 1.43,
    ),
];

/// Bearing of the comparison (all results are dimensionless, so only their ratios matter):
/// D = 0.1 m, C = 100 µm, μ = 0.02 Pa·s, 3000 rpm.
const DIAMETER: f64 = 0.1;
const CLEARANCE: f64 = 100e-6;
const VISCOSITY: f64 = 0.02;
const OMEGA: f64 = 3000.0 * PI / 30.0;
/// Table groove width, degrees (pads of 160°).
const GROOVE_WIDTH_DEG: f64 = 20.0;
/// Grid: 720 nodes (Δθ = 0.5°) × 20 axial intervals over the half length. Measured: 20 → 40
/// axial intervals change ε by ≤ 0.001, φ by ≤ 0.02°, the coefficients by ≤ 0.06 (the
/// staircase noise below); 720 → 1440 nodes (w = 20°) move φ toward the table by ≤ 0.26°.
const GRID: (usize, usize) = (720, 20);
/// Newton tolerance |F + W|/|W|: above the force staircase (~10⁻³ at n = 720, see the module
/// docs), so S is matched to 0.3 %.
const EQUILIBRIUM_TOLERANCE: f64 = 3e-3;
/// Position step of the stiffness, units of C (see the module docs). Truncation O(δ²) is
/// ~10⁻³ relative; the staircase contributes ≤ ~0.05 (measured spread of K over steps 0.01,
/// 0.02, 0.04 C and n = 720, 1440).
const POSITION_STEP: f64 = 0.02;

/// ε: the table's 3 decimals (±0.0005) plus the S tolerance (0.3 % in S moves ε by ≤ 0.001)
/// and the pad-edge placement; measured worst 0.001.
const TOL_ECCENTRICITY: f64 = 0.005;
/// φ, degrees: the pad-edge placement (±Δθ/2 = ±0.25° per edge, first order in Δθ), the
/// table's rounding (0.005°); measured worst 0.28° (L/D = 1, S = 0.991).
const TOL_ATTITUDE_DEG: f64 = 0.5;
/// Coefficients, absolute part: the table's 2 decimals (±0.005), the stiffness staircase
/// (≤ ~0.05), and the difference of a node-held groove from the table's pad model;
/// measured worst 0.06 on a stiffness (K_yx at L/D = 1, S = 0.635).
const TOL_COEFF_ABS: f64 = 0.08;
/// Coefficients, relative part (for the large damping terms, B_xx up to 14.7: the grid and
/// S errors scale with the value); measured worst 0.075 = 2.4 % (B_yy, L/D = 0.5,
/// S = 0.917: B_yy is up to ~3 % above the table in 9 of 10 rows, docs/validation.md §2b).
const TOL_COEFF_REL: f64 = 0.01;

fn two_groove_bearing(l_over_d: f64, n_circumferential: usize) -> JournalBearing {
    let width = GROOVE_WIDTH_DEG.to_radians() + std::f64::consts::TAU / n_circumferential as f64;
    let groove = |c: f64| AxialGroove {
        center_rad: c,
        width_rad: width,
        length_fraction: 0.999,
        supply_pressure_pa: 0.0,
    };
    let mut b = JournalBearing::plain(0.5 * DIAMETER, l_over_d * DIAMETER, CLEARANCE, VISCOSITY);
    b.grooves = vec![groove(0.0), groove(PI)];
    b
}

/// Oracle: Lund & Thomsen (1978) two-axial-groove tables (L/D = 0.5 and 1, five rows each;
/// source and model in the module docs). Per row, at the table's S: S matched to
/// [`EQUILIBRIUM_TOLERANCE`], ε within [`TOL_ECCENTRICITY`], φ within [`TOL_ATTITUDE_DEG`],
/// and each of K_xx, K_xy, K_yx, K_yy, B_xx, B_xy, B_yx (against the table's B_xy), B_yy
/// within [`TOL_COEFF_ABS`] + [`TOL_COEFF_REL`]·|table| (each tolerance's budget is at its
/// constant). Prints ours against the table per row.
#[test]
fn two_axial_groove_coefficients_match_lund_thomsen() {
    let (n, m) = GRID;
    let mut ws = ReynoldsWorkspace::new(GridSpec::new(n, m), SolverSettings::default()).unwrap();
    let eq_settings = EquilibriumSettings {
        tolerance: EQUILIBRIUM_TOLERANCE,
        ..EquilibriumSettings::default()
    };
    let names = ["Kxx", "Kxy", "Kyx", "Kyy", "Bxx", "Bxy", "Byx", "Byy"];
    let mut failures = Vec::new();
    let mut worst = [0.0f64; 3]; // ε, φ, coefficient (absolute)
    eprintln!(
        "Lund & Thomsen (1978) two-axial-groove bearing: ours / table, load frame, {n} x {m}"
    );
    for (ld, rows) in [(0.5, &LT_LD_HALF), (1.0, &LT_LD_ONE)] {
        let b = two_groove_bearing(ld, n);
        for r in rows.iter() {
            let n_rev = OMEGA / (2.0 * PI);
            let w =
                VISCOSITY * n_rev * b.length_m * DIAMETER * (0.5 * DIAMETER / CLEARANCE).powi(2)
                    / r.0;
            let (eq, sol) = solve_equilibrium(
                &mut ws,
                &b,
                [0.0, -w],
                OMEGA,
                Cavitation::SwiftStieber,
                &eq_settings,
            )
            .unwrap_or_else(|e| panic!("L/D {ld}, S {}: {e}", r.0));
            let st = JournalState::at_rest(eq.position[0], eq.position[1], OMEGA);
            let co = dynamic_coefficients(
                &mut ws,
                &b,
                &st,
                Cavitation::SwiftStieber,
                PerturbationSteps {
                    position: POSITION_STEP,
                    velocity: 1e-3,
                },
            )
            .unwrap();
            let k = co.stiffness_dimensionless_load_frame;
            let c = co.damping_dimensionless_load_frame;
            let ours = [
                k[0][0], k[0][1], k[1][0], k[1][1], c[0][0], c[0][1], c[1][0], c[1][1],
            ];
            let table = [r.3, r.4, r.5, r.6, r.7, r.8, r.8, r.9];
            let phi = sol.attitude_rad.to_degrees();
            eprintln!(
                "L/D {ld} S {:.3}/{:.3} eps {:.3}/{:.3} phi {:.2}/{:.2}",
                sol.sommerfeld, r.0, eq.eccentricity, r.1, phi, r.2
            );
            let line: Vec<String> = names
                .iter()
                .zip(ours.iter().zip(table.iter()))
                .map(|(nm, (o, t))| format!("{nm} {o:.2}/{t:.2}"))
                .collect();
            eprintln!("    {}", line.join("  "));
            let tag = format!("L/D {ld} S {}", r.0);
            if (sol.sommerfeld / r.0 - 1.0).abs() > 1.01 * EQUILIBRIUM_TOLERANCE {
                failures.push(format!("{tag}: S {}", sol.sommerfeld));
            }
            let de = (eq.eccentricity - r.1).abs();
            let dp = (phi - r.2).abs();
            worst[0] = worst[0].max(de);
            worst[1] = worst[1].max(dp);
            if de > TOL_ECCENTRICITY {
                failures.push(format!("{tag}: eps {} vs {}", eq.eccentricity, r.1));
            }
            if dp > TOL_ATTITUDE_DEG {
                failures.push(format!("{tag}: phi {phi} vs {}", r.2));
            }
            for ((nm, o), t) in names.iter().zip(ours).zip(table) {
                let d = (o - t).abs();
                worst[2] = worst[2].max(d);
                if d > TOL_COEFF_ABS + TOL_COEFF_REL * t.abs() {
                    failures.push(format!("{tag}: {nm} {o:.4} vs {t}"));
                }
            }
        }
    }
    eprintln!(
        "worst |Δε| {:.4}, |Δφ| {:.3}°, |Δcoefficient| {:.3}",
        worst[0], worst[1], worst[2]
    );
    assert!(failures.is_empty(), "{failures:#?}");
}
