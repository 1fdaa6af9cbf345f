//! Verification of the seed-001 backlash gear pair (spec `seed001-backlash-gear-pair.md`
//! §10, tests 6 and 9): Newmark against DOPRI5 on the same model through [`FirstOrder`], the
//! linear whirl onset of `whirl_onset`/`linearise` against direct Newmark simulation, and the
//! quasistatic equilibrium as a fixed point of the dynamics.
//!
//! Run with `cargo test -p gearwhirl --test gear_pair_verification -- --nocapture` (the
//! measured numbers are printed). Every test is deterministic (no timing in any assertion).

use gearwhirl::analysis::spectrum::{amplitude_spectrum, dominant_peaks, Window};
use gearwhirl::gear_pair::whirl::{linearise, whirl_onset, Journal};
use gearwhirl::integrate::dopri::{integrate_to_times, DopriConfig};
use gearwhirl::integrate::newmark::{newmark_run, NewmarkConfig, NewmarkStatus, ObserveFn};
use gearwhirl::integrate::RunStatus;
use gearwhirl::model::backlash_gear_pair::equilibrium::{
    quasistatic_equilibrium, EquilibriumSettings, Quasistatic,
};
use gearwhirl::model::backlash_gear_pair::parameters::{
    GearPairParameters, OperatingPoint, StiffnessWaveform,
};
use gearwhirl::model::backlash_gear_pair::{
    BacklashGearPair, GearPairInputs, DOF, STATES, TG, TP, XG, XP, YG, YP,
};
use gearwhirl::second_order::{FirstOrder, SecondOrderSystem};
use gearwhirl::system::DynamicalSystem;
use std::f64::consts::TAU;
use std::ops::ControlFlow;

/// The journal translations of q.
const JOURNAL: [usize; 4] = [XP, YP, XG, YG];

/// The first-order adapter of the gear pair (12 states).
type Adapted = FirstOrder<BacklashGearPair, DOF, STATES>;

fn model(p: &GearPairParameters, speed_rpm: f64, torque_nm: f64) -> BacklashGearPair {
    BacklashGearPair::new(
        p,
        &OperatingPoint {
            pinion_speed_rpm: speed_rpm,
            input_torque_nm: torque_nm,
        },
    )
    .expect("valid parameters")
}

fn equilibrium(m: &BacklashGearPair) -> Quasistatic {
    quasistatic_equilibrium(m, None, &EquilibriumSettings::default()).expect("equilibrium")
}

/// Moves journal `ix` (XP or XG) by `dx` along e₁ and turns its wheel so that the drive-line
/// deflection δ_d = g_d·q is unchanged (g_d = [sin α, s cos α, r_p^b, −sin α, −s cos α,
/// −r_g^b]): the perturbation then starts the lateral (film) motion without a torsional kick
/// through the mesh, which would otherwise open the teeth (the static deflection at 10 N·m is
/// 0.7 µm, a 5 µm kick projects 1.7 µm onto the line of action).
fn perturb_keeping_mesh_deflection(m: &BacklashGearPair, q: &mut [f64; DOF], ix: usize, dx: f64) {
    let g = m.geometry();
    let sa = g.pressure_angle.sin();
    q[ix] += dx;
    match ix {
        XP => q[TP] -= sa * dx / g.pinion_base_radius,
        XG => q[TG] -= sa * dx / g.gear_base_radius,
        _ => unreachable!("only x_p and x_g are perturbed"),
    }
}

// ---------------------------------------------------------------------------------------
// 1. Newmark against DOPRI5 (spec §10 test 6, §7 "accuracy check").
// ---------------------------------------------------------------------------------------

/// Spec §10 test 6: final journal positions of Newmark and of the high-accuracy ODE solution
/// agree within 10 nm.
const SPEC_POSITION_TOLERANCE_M: f64 = 10e-9;

/// Window of the comparison (spec §7) \[s\].
const COMPARISON_WINDOW_S: f64 = 0.02;

/// DOPRI5 relative tolerance (brief: 1e-10) and the tighter one of its self-check.
const DOPRI_RTOL: f64 = 1e-10;
const DOPRI_RTOL_CHECK: f64 = 1e-11;

/// DOPRI5 absolute tolerance. The integrator has one scalar atol; 1e-12 is the asked 1e-12 m
/// on translations and 1e-12 rad on rotations, and on the velocities it is stricter than the
/// per-component scaling 1e-12 × ω (≈ 1e-9 m/s at ω_p ≈ 1047 rad/s) would be.
const DOPRI_ATOL: f64 = 1e-12;

/// Newmark increment tolerances: 1e-14 m and 1e-12 rad, three orders below the Newmark
/// truncation error at 200 steps per mesh period (~8e-12 m measured), so the iteration error
/// does not spoil the convergence-order estimate.
const NEWMARK_TOLERANCES: [f64; DOF] = [1e-14, 1e-14, 1e-12, 1e-14, 1e-14, 1e-12];

/// Average acceleration is second order: the error ratio for a halved step is 4. The band
/// [3.5, 4.5] allows the O(Δt³) remainder at 100/200 steps per mesh period (the measured ratio
/// is 4.0) while a first-order error source (ratio 2) fails it.
const SECOND_ORDER_RATIO: (f64, f64) = (3.5, 4.5);

/// The order estimate is only meaningful when the Newmark error at the finer step exceeds the
/// DOPRI5 reference error (estimated by its rtol self-check) by this factor.
const MEASURABLE_FACTOR: f64 = 100.0;

/// The operating point of the comparison: default parameters, 10 000 rpm, 10 N·m, with the
/// Fourier mesh-stiffness waveform (5 harmonics of the rectangular wave): DOPRI5 controls its
/// error through derivatives, and the rectangular k(t) would make it step across the jumps
/// blindly. Start: quasistatic equilibrium with x_p += 0.05 C (θ_p turned to keep δ_d), v = 0.
fn comparison_case() -> (BacklashGearPair, [f64; DOF]) {
    let p = GearPairParameters {
        mesh_stiffness_waveform: StiffnessWaveform::Fourier,
        ..GearPairParameters::default()
    };
    let m = model(&p, 10_000.0, 10.0);
    let eq = equilibrium(&m);
    let mut q0 = eq.q;
    perturb_keeping_mesh_deflection(&m, &mut q0, XP, 0.05 * m.clearance());
    (m, q0)
}

/// DOPRI5 through the first-order adapter from `(0, q0, 0)` to `t_end`; the final coordinates.
fn dopri_final(m: &BacklashGearPair, q0: &[f64; DOF], t_end: f64, rtol: f64) -> [f64; DOF] {
    let sys = Adapted::new(m.clone()).expect("diagonal positive mass");
    let x0 = Adapted::stack(q0, &[0.0; DOF]);
    let out = integrate_to_times(
        &sys,
        0.0,
        x0,
        &[t_end],
        &DopriConfig::with_tolerances(rtol, DOPRI_ATOL),
    );
    assert_eq!(out.report.status, RunStatus::Completed, "DOPRI5 run");
    println!(
        "DOPRI5 rtol {rtol:e}: {} accepted, {} rejected steps",
        out.report.accepted_steps, out.report.rejected_steps
    );
    Adapted::split(&out.report.x).0
}

/// Newmark (average acceleration, full Newton, switch location on) with `steps` equal steps
/// over `[0, t_end]`; the final coordinates and the number of located contact switches.
fn newmark_final(
    m: &BacklashGearPair,
    q0: &[f64; DOF],
    t_end: f64,
    steps: u64,
) -> ([f64; DOF], u64) {
    let cfg = NewmarkConfig::average_acceleration(t_end / steps as f64, NEWMARK_TOLERANCES);
    let r = newmark_run(m, 0.0, *q0, [0.0; DOF], &cfg, steps, &mut ()).expect("valid run");
    assert_eq!(
        r.status,
        NewmarkStatus::Ok,
        "Newmark run with {steps} steps"
    );
    (r.q, r.switches_located)
}

fn max_journal_difference(a: &[f64; DOF], b: &[f64; DOF]) -> f64 {
    JOURNAL
        .iter()
        .map(|&i| (a[i] - b[i]).abs())
        .fold(0.0, f64::max)
}

/// Spec §10 test 6. Oracle: DOPRI5 (rtol 1e-10, atol 1e-12) on the same model through
/// `FirstOrder`, whose own error is bounded by the change of its result at rtol 1e-11
/// (measured ≲ 1e-17 m on the journals). Tolerances: final journal positions (x_p, y_p, x_g,
/// y_g at 0.02 s) within the spec's 10 nm at 100 and 200 steps per mesh period (measured
/// 3.1e-11 m and 7.7e-12 m, on y_p); the Newmark error ratio between 100 and 200 steps per period
/// within [3.5, 4.5] (second order; measured 4.0), checked because the finer error exceeds
/// 100 × the DOPRI5 self-check. The teeth stay in drive contact (no switch located), so the
/// smooth DOPRI5 solution is a valid oracle.
#[test]
fn newmark_matches_dopri5_and_is_second_order() {
    let (m, q0) = comparison_case();
    let t_end = COMPARISON_WINDOW_S;
    let reference = dopri_final(&m, &q0, t_end, DOPRI_RTOL);
    let check = dopri_final(&m, &q0, t_end, DOPRI_RTOL_CHECK);
    let reference_error = max_journal_difference(&reference, &check);
    println!("DOPRI5 self-check (rtol 1e-10 vs 1e-11): {reference_error:.3e} m");
    let moved = max_journal_difference(&reference, &q0);
    println!("largest journal motion over the window: {moved:.3e} m");
    assert!(
        moved > 1e-7,
        "the journals must move for the comparison to mean something ({moved:e} m)"
    );

    // Steps per mesh period N = 100 and 200, rounded to a whole number of steps in 0.02 s
    // (the Fourier waveform is smooth, so the steps need not align with mesh periods).
    let coarse = (t_end * 100.0 / m.mesh_period()).round() as u64;
    let mut errors = [0.0; 2];
    for (e, steps) in errors.iter_mut().zip([coarse, 2 * coarse]) {
        let (q, switches) = newmark_final(&m, &q0, t_end, steps);
        assert_eq!(switches, 0, "the teeth must stay in drive contact");
        *e = max_journal_difference(&q, &reference);
        println!(
            "Newmark {steps} steps ({:.1} per mesh period): journal error {e:.3e} m",
            steps as f64 * m.mesh_period() / t_end
        );
        assert!(
            *e < SPEC_POSITION_TOLERANCE_M,
            "Newmark vs DOPRI5 at {steps} steps: {e:e} m"
        );
    }
    assert!(
        errors[1] > MEASURABLE_FACTOR * reference_error,
        "Newmark error {:e} not measurable above DOPRI5's {reference_error:e}",
        errors[1]
    );
    let ratio = errors[0] / errors[1];
    println!("error ratio for a halved step: {ratio:.3}");
    assert!(
        (SECOND_ORDER_RATIO.0..=SECOND_ORDER_RATIO.1).contains(&ratio),
        "second order: ratio {ratio}"
    );
}

/// The gear pair with the mesh stiffness frozen at the values of one interval between two
/// jumps of the rectangular wave, as a first-order system: DOPRI5 integrates each interval
/// of constant k separately (restarted at every jump), so it never steps across a jump and
/// never evaluates k on the wrong side of one through rounding of the mesh phase.
struct FrozenStiffness<'a> {
    system: &'a Adapted,
    drive_stiffness: f64,
    back_stiffness: f64,
}

impl DynamicalSystem<STATES> for FrozenStiffness<'_> {
    type Inputs = GearPairInputs;

    fn inputs(&self, t: f64) -> GearPairInputs {
        GearPairInputs {
            drive_stiffness: self.drive_stiffness,
            back_stiffness: self.back_stiffness,
            ..self.system.inputs(t)
        }
    }

    fn rhs_with(&self, t: f64, u: &GearPairInputs, x: &[f64; STATES], dx: &mut [f64; STATES]) {
        self.system.rhs_with(t, u, x, dx);
    }
}

/// DOPRI5 (atol 1e-12, relative tolerance `rtol`) from `(0, q0, 0)`, restarted at every time
/// in `breaks` (sorted, from 0 to the end time) with k frozen at its value inside each
/// interval; the final coordinates.
fn dopri_restarted(m: &BacklashGearPair, q0: &[f64; DOF], breaks: &[f64], rtol: f64) -> [f64; DOF] {
    let sys = Adapted::new(m.clone()).expect("diagonal positive mass");
    let cfg = DopriConfig::with_tolerances(rtol, DOPRI_ATOL);
    let mut x = Adapted::stack(q0, &[0.0; DOF]);
    let mut steps = 0;
    for w in breaks.windows(2) {
        let (a, b) = (w[0], w[1]);
        let mid = m.inputs(0.5 * (a + b));
        let frozen = FrozenStiffness {
            system: &sys,
            drive_stiffness: mid.drive_stiffness,
            back_stiffness: mid.back_stiffness,
        };
        let out = integrate_to_times(&frozen, a, x, &[b], &cfg);
        assert_eq!(
            out.report.status,
            RunStatus::Completed,
            "DOPRI5 on [{a}, {b}]"
        );
        steps += out.report.accepted_steps;
        x = out.report.x;
    }
    println!(
        "DOPRI5 rtol {rtol:e} over {} constant-k intervals: {steps} accepted steps",
        breaks.len() - 1
    );
    Adapted::split(&x).0
}

/// Lower bound of the Newmark error ratio for a halved step with the rectangular k(t): a
/// jump inside a step is a first-order error source (spec §7), so the ratio is 2 (measured
/// 1.9), not 4; 1.6 still fails a scheme that does not converge.
const FIRST_ORDER_RATIO_MIN: f64 = 1.6;

/// Spec §10 test 6 with the default **rectangular** k(t) (ratio 1.8, double-contact fraction
/// ε_c − 1 = 0.66 of each period): the same case as
/// [`newmark_matches_dopri5_and_is_second_order`] over 83 whole mesh periods (0.0199 s).
/// Oracle: DOPRI5 (rtol 1e-10, atol 1e-12) restarted at every jump instant t = (j + {0,
/// ε_c − 1}) T_m, with k frozen on each interval ([`FrozenStiffness`]). Tolerance: final journal
/// positions within the spec's 10 nm at 100 and 200 steps per mesh period (measured 7.7e-10 m
/// and 4.0e-10 m); the DOPRI5 self-check (rtol 1e-11) below 1e-3 of that. The Newmark grid
/// hits the jumps at whole periods but not at phase 0.66, so the jump inside a step is a
/// first-order error source (spec §7): the error ratio for a halved step is only held above
/// 1.6 (measured 1.9), not to 4.
#[test]
fn newmark_matches_dopri5_restarted_at_stiffness_jumps() {
    let p = GearPairParameters::default();
    assert_eq!(p.mesh_stiffness_waveform, StiffnessWaveform::Rectangular);
    let m = model(&p, 10_000.0, 10.0);
    let eq = equilibrium(&m);
    let mut q0 = eq.q;
    perturb_keeping_mesh_deflection(&m, &mut q0, XP, 0.05 * m.clearance());
    let tm = m.mesh_period();
    let periods = (COMPARISON_WINDOW_S / tm).round() as u64;
    let t_end = periods as f64 * tm;
    let d = m.stiffness_wave().double_fraction;
    assert!(d > 0.0 && d < 1.0);
    assert_eq!(p.mesh_phase, 0.0, "jumps at t = (j + {{0, d}}) T_m");

    let mut breaks: Vec<f64> = (0..periods)
        .flat_map(|j| [j as f64 * tm, (j as f64 + d) * tm])
        .collect();
    breaks.push(t_end);
    let reference = dopri_restarted(&m, &q0, &breaks, DOPRI_RTOL);
    let check = dopri_restarted(&m, &q0, &breaks, DOPRI_RTOL_CHECK);
    let reference_error = max_journal_difference(&reference, &check);
    println!("rectangular k(t): DOPRI5 self-check (rtol 1e-10 vs 1e-11): {reference_error:.3e} m");
    assert!(reference_error < 1e-3 * SPEC_POSITION_TOLERANCE_M);

    let mut errors = [0.0; 2];
    for (e, n) in errors.iter_mut().zip([100u64, 200]) {
        let (q, switches) = newmark_final(&m, &q0, t_end, periods * n);
        assert_eq!(switches, 0, "the teeth must stay in drive contact");
        *e = max_journal_difference(&q, &reference);
        println!("rectangular k(t): Newmark {n} steps per mesh period: journal error {e:.3e} m");
        assert!(
            *e < SPEC_POSITION_TOLERANCE_M,
            "Newmark vs restarted DOPRI5 at {n} steps per period: {e:e} m"
        );
    }
    let ratio = errors[0] / errors[1];
    println!("rectangular k(t): error ratio for a halved step {ratio:.3}");
    assert!(
        ratio > FIRST_ORDER_RATIO_MIN,
        "Newmark must converge at least at first order: ratio {ratio}"
    );
}

// ---------------------------------------------------------------------------------------
// 2. Whirl onset against direct simulation (spec §10 test 9).
// ---------------------------------------------------------------------------------------

/// Torque of the whirl test \[N·m\]: `whirl_onset` finds ≈ 12 800 rpm there, the gear journal
/// going unstable with whirl ratio 0.5.
const WHIRL_TORQUE_NM: f64 = 2.0;

/// Speed factors below and above the onset (brief: 0.9 and 1.15).
const BELOW_ONSET: f64 = 0.9;
const ABOVE_ONSET: f64 = 1.15;

/// Initial lateral perturbation of the unstable journal, in units of C.
const PERTURBATION_C: f64 = 1e-3;

/// Newmark step of the whirl runs \[s\]: > 600 steps per whirl period (≈ 60–80 Hz) and ≈ 8 per
/// (constant-stiffness) mesh period; the torsional mesh mode (6 kHz, ζ ≈ 0.14) is not excited
/// since the perturbation keeps δ_d.
const WHIRL_STEP_S: f64 = 2e-5;

/// Newmark increment tolerances of the whirl runs (1e-13 m, 1e-11 rad): below 1e-6 of the
/// initial perturbation (1e-7 m).
const WHIRL_TOLERANCES: [f64; DOF] = [1e-13, 1e-13, 1e-11, 1e-13, 1e-13, 1e-11];

/// Length of the windows over which the lateral excursion envelope is taken \[s\] (three to
/// four whirl periods).
const ENVELOPE_WINDOW_S: f64 = 0.05;

/// Relative tolerance of the measured exponential rate against Re λ of the leading
/// eigenvalue: the envelope of one decaying/growing mode over a window of whole-ish periods
/// follows e^{Re λ t} up to the slow drift of the orbit's shape within the window; measured
/// deviations are below 2 %, and 10 % still fails a wrong eigenvalue (the next one has a
/// real part 3–7 times larger).
const RATE_TOLERANCE: f64 = 0.10;

/// Frequency tolerance of the whirl peak around half the unstable journal's rotation
/// frequency: the FFT resolution plus this fraction (brief: "a few %"; the short-bearing
/// whirl ratio is 0.5 at onset, the saturated orbit's is measured).
const WHIRL_FREQUENCY_FRACTION: f64 = 0.05;

/// Max lateral excursion |(x, y) − (x*, y*)| of `journal` from the equilibrium `eq` over
/// windows of `ENVELOPE_WINDOW_S`, and (optionally) samples of x every `sample_every` steps
/// from `sample_from` s on, for a Newmark run of `duration_s` from `q0`.
struct WhirlRun {
    envelope: Vec<f64>,
    samples: Vec<f64>,
    sample_interval: f64,
}

fn whirl_run(
    m: &BacklashGearPair,
    eq: &Quasistatic,
    q0: [f64; DOF],
    journal: Journal,
    duration_s: f64,
    sample_from: f64,
    sample_every: u64,
) -> WhirlRun {
    let (ix, iy) = match journal {
        Journal::Pinion => (XP, YP),
        Journal::Gear => (XG, YG),
    };
    let steps = (duration_s / WHIRL_STEP_S).round() as u64;
    let per_window = (ENVELOPE_WINDOW_S / WHIRL_STEP_S).round() as u64;
    let mut envelope = vec![0.0; (steps / per_window + 1) as usize];
    let first_sample = (sample_from / WHIRL_STEP_S).round() as u64;
    let mut samples = Vec::with_capacity(((steps - first_sample) / sample_every + 1) as usize);
    let (x0, y0) = (eq.q[ix], eq.q[iy]);
    let mut observer = ObserveFn(
        |n: u64, _t: f64, q: &[f64; DOF], _v: &[f64; DOF], _a: &[f64; DOF]| {
            let w = (n / per_window) as usize;
            envelope[w] = f64::max(envelope[w], (q[ix] - x0).hypot(q[iy] - y0));
            if n >= first_sample && (n - first_sample).is_multiple_of(sample_every) {
                samples.push(q[ix]);
            }
            ControlFlow::Continue(())
        },
    );
    let cfg = NewmarkConfig::average_acceleration(WHIRL_STEP_S, WHIRL_TOLERANCES);
    let r = newmark_run(m, 0.0, q0, [0.0; DOF], &cfg, steps, &mut observer).expect("valid run");
    assert_eq!(
        r.status,
        NewmarkStatus::Ok,
        "whirl run at {} rpm",
        m.operating().pinion_speed_rpm
    );
    // The last window may be a partial one (a single step): drop it.
    if steps % per_window < per_window / 2 {
        envelope.pop();
    }
    WhirlRun {
        envelope,
        samples,
        sample_interval: WHIRL_STEP_S * sample_every as f64,
    }
}

/// The exponential rate between envelope windows `a` and `b` \[1/s\].
fn envelope_rate(envelope: &[f64], a: usize, b: usize) -> f64 {
    (envelope[b] / envelope[a]).ln() / ((b - a) as f64 * ENVELOPE_WINDOW_S)
}

/// Spec §10 test 9, with the mesh excitation switched off (`stiffness_ratio = 1.0`, so
/// k(t) = k̄ and the only dynamics are the film's and the mesh's free response), 2 N·m,
/// default parameters otherwise. Oracle: `whirl_onset` (onset speed, unstable journal) and
/// `linearise` (Re λ and Im λ of the leading eigenvalue at each speed). Newmark from the
/// equilibrium with the unstable journal moved by 1e-3 C along e₁ (its wheel turned to keep
/// δ_d):
/// - at 0.9 × onset the excursion decays: the last 0.05 s window is below 1/100 of the first
///   over 2 s (≈ 6/|Re λ|), and the decay rate between 0.2 s and 1.2 s equals Re λ
///   within 10 %;
/// - at 1.15 × onset it grows: the rate over the linear phase (excursion ≲ 0.05 C, 0.1 s to
///   0.5 s) equals Re λ within 10 %; the orbit saturates in a limit cycle (the envelope of
///   the last 1 s is constant within 1 % and at least 100 × the perturbation), and the
///   dominant peak of the Hann-windowed spectrum of x over the last 1 s lies at half the
///   journal's rotation frequency within the FFT resolution plus 5 %, below the rotation
///   frequency (sub-synchronous).
#[test]
fn whirl_onset_matches_direct_simulation() {
    let p = GearPairParameters {
        stiffness_ratio: 1.0,
        ..GearPairParameters::default()
    };
    let base = model(&p, 10_000.0, WHIRL_TORQUE_NM);
    let w = whirl_onset(
        &base,
        3_000.0,
        30_000.0,
        28,
        1.0,
        &EquilibriumSettings::default(),
    )
    .expect("stability scan");
    let onset = w.whirl_onset_rpm.expect("an onset in 3000..30000 rpm");
    let journal = w.unstable_journal.expect("an unstable journal");
    println!(
        "whirl onset at {WHIRL_TORQUE_NM} N·m: {onset:.1} rpm, {journal:?} journal, ratio {:.4}",
        w.whirl_frequency_ratio.unwrap_or(f64::NAN)
    );
    let ix = match journal {
        Journal::Pinion => XP,
        Journal::Gear => XG,
    };

    for factor in [BELOW_ONSET, ABOVE_ONSET] {
        let m = model(&p, factor * onset, WHIRL_TORQUE_NM);
        let eq = equilibrium(&m);
        let lead = *linearise(&m, &eq)
            .expect("eigenvalues")
            .leading()
            .expect("a mode");
        assert_eq!(
            lead.journal, journal,
            "the same journal leads at {factor} × onset"
        );
        let c = m.clearance();
        let mut q0 = eq.q;
        perturb_keeping_mesh_deflection(&m, &mut q0, ix, PERTURBATION_C * c);
        let journal_speed_hz = match journal {
            Journal::Pinion => m.pinion_speed_rad_s().abs(),
            Journal::Gear => m.gear_speed_rad_s().abs(),
        } / TAU;
        println!(
            "{factor} × onset ({:.0} rpm): leading λ = {:.4} ± {:.2}i 1/s ({:.3} Hz = {:.4} × journal speed)",
            factor * onset,
            lead.re,
            lead.im,
            lead.frequency_hz,
            lead.frequency_hz / journal_speed_hz
        );
        if factor < 1.0 {
            assert!(lead.re < 0.0, "stable below the onset");
            let run = whirl_run(&m, &eq, q0, journal, 2.0, 2.0, 1);
            let env = &run.envelope;
            let shrink = env[env.len() - 1] / env[0];
            let rate = envelope_rate(env, 4, 24);
            println!("  excursion first/last window {:.3e} C / {:.3e} C (×{shrink:.2e}); decay rate {rate:.4} 1/s", env[0] / c, env[env.len() - 1] / c);
            assert!(shrink < 1e-2, "perturbation decays: ×{shrink}");
            assert!(
                (rate - lead.re).abs() < RATE_TOLERANCE * lead.re.abs(),
                "decay rate {rate} vs Re λ {}",
                lead.re
            );
        } else {
            assert!(lead.re > 0.0, "unstable above the onset");
            let duration = 3.0;
            let sample_every = 10;
            let run = whirl_run(&m, &eq, q0, journal, duration, duration - 1.0, sample_every);
            let env = &run.envelope;
            let rate = envelope_rate(env, 2, 10);
            let last = &env[env.len() - 20..];
            let (lo, hi) = last.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
            println!(
                "  growth rate {rate:.4} 1/s (excursion {:.3e} C → {:.3e} C); limit cycle excursion {:.4} … {:.4} C",
                env[2] / c,
                env[10] / c,
                lo / c,
                hi / c
            );
            assert!(
                env[10] < 0.1 * c,
                "the rate window must stay in the linear regime ({} C)",
                env[10] / c
            );
            assert!(
                (rate - lead.re).abs() < RATE_TOLERANCE * lead.re,
                "growth rate {rate} vs Re λ {}",
                lead.re
            );
            assert!(hi - lo < 0.01 * hi, "saturated limit cycle: {lo} … {hi}");
            assert!(lo > 100.0 * PERTURBATION_C * c, "the orbit grew: {lo}");

            let s = amplitude_spectrum(&run.samples, run.sample_interval, Window::Hann, 1.0, "Hz")
                .expect("spectrum");
            let peak = dominant_peaks(&s, 1, 0.0)[0];
            let half = 0.5 * journal_speed_hz;
            println!(
                "  dominant peak {:.3} Hz (resolution {:.3} Hz) = {:.4} × journal speed {:.3} Hz; amplitude {:.3e} C",
                peak.frequency,
                s.resolution(),
                peak.frequency / journal_speed_hz,
                journal_speed_hz,
                peak.amplitude / c
            );
            assert!(
                (peak.frequency - half).abs() <= s.resolution() + WHIRL_FREQUENCY_FRACTION * half,
                "whirl peak {} Hz vs half the journal speed {half} Hz",
                peak.frequency
            );
            assert!(peak.frequency < journal_speed_hz, "sub-synchronous");
        }
    }
}

// ---------------------------------------------------------------------------------------
// 3. The equilibrium is a fixed point of the dynamics.
// ---------------------------------------------------------------------------------------

/// Brief: drift < 1e-9 C over 0.01 s (1e-13 m for C = 100 µm), on every translation; the
/// rotations are held to the same length on the base circles (|Δθ| r_b < 1e-9 C).
const FIXED_POINT_DRIFT_C: f64 = 1e-9;

/// Oracle: a state with zero velocity at which the force vanishes (the quasistatic
/// equilibrium, solved to |Δx| < 1e-9 C) is a solution of the constant-coefficient dynamics
/// for all time. Constant stiffness (`stiffness_ratio = 1.0`), no unbalance (default), default
/// 10 000 rpm and 10 N·m; Newmark (average acceleration, full Newton, 100 steps per mesh
/// period) from the equilibrium with v = 0 for 0.01 s. Tolerance: the largest drift of any
/// coordinate over the whole run (not only at its end) below 1e-9 C (rotations times their
/// base radius). The Newmark increment tolerance (1e-14 m) is below it, so a drift cannot
/// hide inside the iteration's slack.
#[test]
fn equilibrium_is_a_fixed_point() {
    let p = GearPairParameters {
        stiffness_ratio: 1.0,
        ..GearPairParameters::default()
    };
    let m = model(&p, 10_000.0, 10.0);
    let eq = equilibrium(&m);
    let g = m.geometry();
    let lengths = [1.0, 1.0, g.pinion_base_radius, 1.0, 1.0, g.gear_base_radius];
    let dt = m.mesh_period() / 100.0;
    let steps = (0.01 / dt).ceil() as u64;
    let mut drift = [0.0_f64; DOF];
    let mut observer = ObserveFn(
        |_n: u64, _t: f64, q: &[f64; DOF], _v: &[f64; DOF], _a: &[f64; DOF]| {
            for i in 0..DOF {
                drift[i] = drift[i].max((q[i] - eq.q[i]).abs() * lengths[i]);
            }
            ControlFlow::Continue(())
        },
    );
    let cfg = NewmarkConfig::average_acceleration(dt, NEWMARK_TOLERANCES);
    let r = newmark_run(&m, 0.0, eq.q, [0.0; DOF], &cfg, steps, &mut observer).expect("valid run");
    assert_eq!(r.status, NewmarkStatus::Ok);
    let c = m.clearance();
    println!(
        "equilibrium residual {:.3e} N after {} iterations; drift over {:.4} s: {:?} C",
        eq.residual_norm,
        eq.iterations,
        r.t,
        drift.map(|d| format!("{:.2e}", d / c))
    );
    assert!(r.t >= 0.01);
    for (i, d) in drift.iter().enumerate() {
        assert!(
            *d < FIXED_POINT_DRIFT_C * c,
            "coordinate {i} drifted {:e} C",
            d / c
        );
    }
}
