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
//! The grooves are the table's true 20° and every setting is the default: Newton tolerance
//! 10⁻⁶ ([`EquilibriumSettings::default`]), stiffness by ±10⁻³ C and damping by ±10⁻³ C|ω|
//! ([`PerturbationSteps::default`]). That needs the groove edges to move continuously with
//! the journal: the circumferential grid follows the film (node 0 on h_min), so a groove
//! held on whole nodes would make the force a staircase in the journal position (steps of
//! ~10⁻³ W at n = 720; the Newton then stalled at ~2·10⁻³ and a ±10⁻³ C stiffness saw one
//! node crossing: K_xx 1.01 against 1.69). The solver imposes each groove edge at its exact
//! angle (cut cells, [`ReynoldsWorkspace::groove_cuts`], docs/theory-bearing.md);
//! [`grooved_force_is_continuous_in_the_journal_angle`] checks the continuity.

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
/// Grid: 720 nodes (Δθ = 0.5°) × 20 axial intervals over the half length. Measured with
/// the cut-cell grooves: 720 → 1440 nodes and 20 → 40 axial intervals change ε by ≤ 0.001,
/// φ by ≤ 0.01°, the coefficients by ≤ 0.01 (so the differences below are the model's or
/// the table's, not the grid's).
const GRID: (usize, usize) = (720, 20);

/// ε: the table's 3 decimals (±0.0005) plus the grid (≤ 0.001); measured worst 0.0006.
const TOL_ECCENTRICITY: f64 = 0.002;
/// φ, degrees: ours is 0.01–0.10° above the table in every row (grid-converged to 0.01°,
/// so a difference of the table's own solution, e.g. its pad discretisation); the table's
/// rounding is 0.005°; measured worst 0.10° (L/D = 1, S ≤ 0.235).
const TOL_ATTITUDE_DEG: f64 = 0.2;
/// Coefficients, absolute part: the table's 2 decimals (±0.005), the grid (≤ 0.01), the
/// ±10⁻³ C difference truncation (O(δ²), ~10⁻⁶ relative) and the remaining offsets (K_yx
/// 0.01–0.03 more negative than the table); measured worst on a stiffness 0.03.
const TOL_COEFF_ABS: f64 = 0.05;
/// Coefficients, relative part (for the large damping terms, B_xx up to 14.7); the
/// systematic one: B_yy 0.4–3 % above the table in every row (measured worst 0.073 =
/// 2.3 %, L/D = 0.5, S = 0.917, 89 % of this row's budget 0.05 + 0.01·3.23).
const TOL_COEFF_REL: f64 = 0.01;

fn two_groove_bearing(l_over_d: f64) -> JournalBearing {
    let width = GROOVE_WIDTH_DEG.to_radians();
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
/// source and model in the module docs). Per row, at the table's S: S matched to the default
/// Newton tolerance (10⁻⁶), ε within [`TOL_ECCENTRICITY`], φ within [`TOL_ATTITUDE_DEG`],
/// and each of K_xx, K_xy, K_yx, K_yy, B_xx, B_xy, B_yx (against the table's B_xy), B_yy
/// within [`TOL_COEFF_ABS`] + [`TOL_COEFF_REL`]·|table| (each tolerance's budget is at its
/// constant). Prints ours against the table per row.
#[test]
fn two_axial_groove_coefficients_match_lund_thomsen() {
    let (n, m) = GRID;
    let mut ws = ReynoldsWorkspace::new(GridSpec::new(n, m), SolverSettings::default()).unwrap();
    let eq_settings = EquilibriumSettings::default();
    let names = ["Kxx", "Kxy", "Kyx", "Kyy", "Bxx", "Bxy", "Byx", "Byy"];
    let mut failures = Vec::new();
    let mut worst = [0.0f64; 3]; // ε, φ, coefficient (absolute)
    eprintln!(
        "Lund & Thomsen (1978) two-axial-groove bearing: ours / table, load frame, {n} x {m}"
    );
    for (ld, rows) in [(0.5, &LT_LD_HALF), (1.0, &LT_LD_ONE)] {
        let b = two_groove_bearing(ld);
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
                PerturbationSteps::default(),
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
            if (sol.sommerfeld / r.0 - 1.0).abs() > 1.01 * eq_settings.tolerance {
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

/// Maximum over consecutive samples of |F(φ_{k+1}) − F(φ_k)| and its median, for the
/// grooved film force at `samples` + 1 journal angles φ_k = φ₀ + k·(2π/n)/samples (ε fixed):
/// the grid moves with the journal, so over the sweep every groove edge crosses exactly one
/// node. Also returns the load at φ₀.
fn force_increments(n: usize, samples: usize, cavitation: Cavitation) -> (f64, f64, f64) {
    let settings = SolverSettings {
        tolerance: 1e-13,
        warm_start: false,
        ..SolverSettings::default()
    };
    let mut ws = ReynoldsWorkspace::new(GridSpec::new(n, 10), settings).unwrap();
    let b = two_groove_bearing(1.0);
    let (eps, phi0) = (0.4, -1.0);
    let span = std::f64::consts::TAU / n as f64;
    let mut prev: Option<[f64; 2]> = None;
    let mut steps = Vec::with_capacity(samples);
    let mut load = 0.0;
    for k in 0..=samples {
        let phi = phi0 + span * k as f64 / samples as f64;
        let st = JournalState::from_polar(eps, phi, OMEGA);
        let s = ws.solve(&b, &st, cavitation).unwrap();
        if k == 0 {
            load = s.load_n;
        }
        if let Some(p) = prev {
            steps.push((s.force_n[0] - p[0]).hypot(s.force_n[1] - p[1]));
        }
        prev = Some(s.force_n);
    }
    let max = steps.iter().cloned().fold(0.0f64, f64::max);
    steps.sort_by(|a, b| a.partial_cmp(b).unwrap());
    (max, steps[steps.len() / 2], load)
}

/// Oracle: the grooved film force is a continuous function of the journal position with
/// bounded difference quotients. Two 20° grooves (the Lund–Thomsen bearing, L/D = 1),
/// ε = 0.4, 200 journal angles over one node spacing (180 × 10 grid, solver tolerance 10⁻¹³,
/// cold starts): each groove edge crosses one node. A smooth force changes by about
/// W·Δφ per sample, all increments alike (the force turns with the journal); a staircase
/// step (nodes entering or leaving the grooves) is one increment far above the others.
/// Tolerance: every increment within 1.1× the median (the smooth variation of the
/// increment over one node spacing is well under 1 %; a kink of the derivative at a node
/// crossing, which the cut cells leave at O(Δθ), shows as a few %) plus 10⁻⁹ W (solver
/// round-off: 10⁻¹³ relative residual amplified by the iteration's conditioning). Both
/// Swift–Stieber (projected SOR) and half-Sommerfeld (linear SOR, clipped). Measured:
/// largest / median 1.0036 (Swift–Stieber) and 1.009 (half-Sommerfeld); the node-held
/// grooves this replaced failed it with a largest increment of 2.2·10⁻² W against a median
/// of 1.7·10⁻⁴ W (Swift–Stieber: both grooves' edges cross a node at the same sample).
#[test]
fn grooved_force_is_continuous_in_the_journal_angle() {
    for cav in [Cavitation::SwiftStieber, Cavitation::HalfSommerfeld] {
        let (max, median, load) = force_increments(180, 200, cav);
        eprintln!(
            "{cav:?}: largest increment {:.3e} W, median {:.3e} W (W = {load:.1} N)",
            max / load,
            median / load
        );
        assert!(
            max <= 1.1 * median + 1e-9 * load,
            "{cav:?}: jump {max} N against median {median} N (W = {load} N)"
        );
    }
}
