//! Known answers (reference-values.md §1, §5) and invariants of the Lyapunov estimators.
//!
//! Tests run by default (`cargo test -p gearwhirl --lib lyapunov`), including the long Lorenz
//! (T = 20 000) and Rössler (T = 200 000) runs, about 1 s each in the optimised test profile;
//! the long rotor runs are `#[ignore]`d:
//! `cargo test -p gearwhirl --release --lib lyapunov -- --ignored`.

use super::*;
use crate::integrate::rk4::{Rk4Config, Rk4Mode};
use crate::model::water_gear_rotor::{Options, Parameters, WaterGearRotor};
use crate::reference::testing::{SplitMix64, JACOBIAN_RELATIVE_TOLERANCE};
use crate::reference::{Duffing, ForcedLinearOscillator, Henon, Logistic, Lorenz, Rossler};
use crate::system::{DiscreteMap, DynamicalSystem, StateFault};
use std::f64::consts::{LN_2, TAU};

/// Sprott's Lorenz spectrum (σ = 10, ρ = 28, β = 8/3; RK4 at dt = 0.001 for t > 10⁶).
const LORENZ_SPECTRUM: [f64; 3] = [0.9056, 0.0, -14.5723];
/// Sprott's Rössler λ₁ (a = b = 0.2, c = 5.7).
const ROSSLER_LAMBDA1: f64 = 0.0714;
/// Sprott's Hénon spectrum (a = 1.4, b = 0.3).
const HENON_SPECTRUM: [f64; 2] = [0.41922, -1.62319];

/// Relative error.
fn rel(got: f64, want: f64) -> f64 {
    ((got - want) / want).abs()
}

fn lorenz_qr(measured_time: f64, jacobian: JacobianSource) -> LyapunovSpectrum {
    // Δt = 0.001 as in Sprott's run: RK4's determinant error per unit time is then
    // ≈ Σ(hμ)⁵/(120h) ≈ 5e-9 for the largest local rates |μ| ≈ 23, far below the 1e-6
    // asserted on the sum. Re-orthonormalise every 0.1 time units (growth ratio e^{1.5}).
    let step = 0.001;
    let k = 100;
    let settings = QrSettings {
        reorthonormalisation_interval: k,
        transient_intervals: 100, // 10 time units
        measured_intervals: (measured_time / (k as f64 * step)).round() as u64,
        jacobian,
        record_every: 100,
        time_base: TimeBase::UnitTime,
    };
    spectrum_flow(&Lorenz::default(), 0.0, [1.0, 1.0, 1.0], step, &settings).unwrap()
}

/// Oracle: reference-values §1, Lorenz (Sprott): λ = (0.9056, 0, −14.5723), and the exact
/// constraint Σλ = −(σ + 1 + β) (trace J is constant, so the QR sum is ln|det| of the RK4
/// tangent map, exact up to its O(h⁵) determinant error). Fast run, T = 500.
#[test]
fn lorenz_spectrum_fast() {
    /// λ₁ of a T = 500 run scatters by ~1–2 % (ChaosTools' T = 100 run is 1 % off): 3 %.
    const LAMBDA1_FAST_REL: f64 = 0.03;
    /// λ₃ is dominated by the constant divergence and converges faster: 0.5 %.
    const LAMBDA3_REL: f64 = 0.005;
    /// The zero exponent of a T = 500 run: |λ₂| converges like 1/T; 0.03 leaves a margin.
    const LAMBDA2_FAST_ABS: f64 = 0.03;
    /// Σλ against −(σ + 1 + β) per unit time: RK4's determinant error at Δt = 0.001 is
    /// ≈ 5e-9, rounding in ln R_kk is ~1e-16 per interval: 1e-6 as reference-values asks.
    const SUM_ABS: f64 = 1e-6;
    let s = lorenz_qr(500.0, JacobianSource::Analytic);
    let l = &s.exponents;
    let divergence = Lorenz::default().divergence();
    eprintln!(
        "lorenz fast QR: {s}\n  λ₁ rel err {:.3e}, λ₃ rel err {:.3e}, |λ₂| {:.3e}, sum err {:.3e}",
        rel(l[0], LORENZ_SPECTRUM[0]),
        rel(l[2], LORENZ_SPECTRUM[2]),
        l[1].abs(),
        (s.sum - divergence).abs()
    );
    assert!(rel(l[0], LORENZ_SPECTRUM[0]) < LAMBDA1_FAST_REL, "{l:?}");
    assert!(rel(l[2], LORENZ_SPECTRUM[2]) < LAMBDA3_REL, "{l:?}");
    assert!(l[1].abs() < LAMBDA2_FAST_ABS, "{l:?}");
    assert!(
        (s.sum - divergence).abs() < SUM_ABS,
        "{} vs {divergence}",
        s.sum
    );
    assert_eq!(s.unit, "1/t (per unit time)");
    assert_eq!(s.nonsmooth_handling, NONSMOOTH_ANALYTIC_JACOBIAN);
    assert_eq!(s.jacobian_evaluations.finite_difference, 0);
    assert!(s.per_revolution.is_none());
    // Kaplan–Yorke from the estimated spectrum, against Sprott's 2.062: D_KY − 2 = λ₁/|λ₃|
    // carries λ₁'s relative error (3 % of 0.062 ≈ 0.002), plus λ₂/|λ₃| ≤ 0.002: 0.005.
    const KAPLAN_YORKE_ABS: f64 = 0.005;
    assert!((s.kaplan_yorke_dimension - 2.062).abs() < KAPLAN_YORKE_ABS);
}

/// Oracle: as [`lorenz_spectrum_fast`], with the tolerances of reference-values §1 for
/// T ≥ 10⁴: λ₁ within 1 %, λ₃ within 0.5 %, |λ₂| < 0.01, Σλ = −(σ + 1 + β) to 1e-6.
/// Runs by default (about 1 s in the optimised test profile): the 1 % / 0.5 % check.
#[test]
fn lorenz_spectrum_long() {
    /// Reference-values test design item 3: 1 % on λ₁ for long runs.
    const LAMBDA1_REL: f64 = 0.01;
    /// The task's bound on λ₃: 0.5 %.
    const LAMBDA3_REL: f64 = 0.005;
    /// Reference-values test design item 2: |λ₂| < 0.01.
    const LAMBDA2_ABS: f64 = 0.01;
    /// As in the fast test.
    const SUM_ABS: f64 = 1e-6;
    let s = lorenz_qr(20_000.0, JacobianSource::Analytic);
    let l = &s.exponents;
    let divergence = Lorenz::default().divergence();
    eprintln!(
        "lorenz long QR: {s}\n  λ₁ rel err {:.3e}, λ₃ rel err {:.3e}, |λ₂| {:.3e}, sum err {:.3e}",
        rel(l[0], LORENZ_SPECTRUM[0]),
        rel(l[2], LORENZ_SPECTRUM[2]),
        l[1].abs(),
        (s.sum - divergence).abs()
    );
    assert!(rel(l[0], LORENZ_SPECTRUM[0]) < LAMBDA1_REL, "{l:?}");
    assert!(rel(l[2], LORENZ_SPECTRUM[2]) < LAMBDA3_REL, "{l:?}");
    assert!(l[1].abs() < LAMBDA2_ABS, "{l:?}");
    assert!((s.sum - divergence).abs() < SUM_ABS);
}

fn lorenz_benettin(measured_time: f64) -> LyapunovEstimate {
    let rk4 = Rk4Config {
        step: 0.01,
        mode: Rk4Mode::Plain { probe_interval: 0 },
    };
    // Renormalise every 0.1 time units: d₀e^{λ_loc·0.1} stays ≪ the attractor size.
    let settings = BenettinSettings {
        renormalisation_interval: 10,
        initial_separation: 1e-8,
        transient_intervals: 100,
        measured_intervals: (measured_time / 0.1).round() as u64,
        record_every: 100,
        time_base: TimeBase::UnitTime,
        ..BenettinSettings::default()
    };
    benettin_flow::<_, 3, 6>(&Lorenz::default(), 0.0, [1.0, 1.0, 1.0], &rk4, &settings).unwrap()
}

/// Oracle: reference-values §1 (Lorenz λ₁ = 0.9056, Sprott) and the QR estimator of this
/// module: two independent estimators of λ₁ must agree within the fast tolerance (3 %:
/// each scatters by ~1–2 % at T = 500), and each must be within it of Sprott's value.
#[test]
fn lorenz_benettin_agrees_with_qr() {
    /// As `LAMBDA1_FAST_REL` of [`lorenz_spectrum_fast`].
    const LAMBDA1_FAST_REL: f64 = 0.03;
    let b = lorenz_benettin(500.0);
    let q = lorenz_qr(500.0, JacobianSource::Analytic);
    eprintln!(
        "lorenz Benettin: {b}\n  vs QR λ₁ {:.6}: rel diff {:.3e}; vs Sprott rel err {:.3e}",
        q.exponents[0],
        rel(b.mle, q.exponents[0]),
        rel(b.mle, LORENZ_SPECTRUM[0])
    );
    assert!(rel(b.mle, q.exponents[0]) < LAMBDA1_FAST_REL);
    assert!(rel(b.mle, LORENZ_SPECTRUM[0]) < LAMBDA1_FAST_REL);
    assert_eq!(b.nonsmooth_handling, NONSMOOTH_TWO_TRAJECTORY);
    assert_eq!(b.unit, "1/t (per unit time)");
    assert!(b.per_revolution.is_none());
    // The convergence record ends at the full measured time (5 000 intervals of 10 × 0.01,
    // rounded in the product only: 1e-9) with the final estimate.
    const TIME_ROUNDING: f64 = 1e-9;
    let (t_last, l_last) = *b.convergence.last().unwrap();
    assert!((t_last - 500.0).abs() < TIME_ROUNDING && l_last == b.mle);
}

fn rossler_qr(measured_time: f64) -> LyapunovSpectrum {
    let step = 0.01;
    let k = 100;
    let settings = QrSettings {
        reorthonormalisation_interval: k, // 1 time unit
        transient_intervals: 100,
        measured_intervals: (measured_time / (k as f64 * step)).round() as u64,
        jacobian: JacobianSource::Analytic,
        record_every: 100,
        time_base: TimeBase::UnitTime,
    };
    spectrum_flow(&Rossler::default(), 0.0, [1.0, 1.0, 0.0], step, &settings).unwrap()
}

/// Oracle: reference-values §1, Rössler λ₁ = 0.0714 (Sprott). Rössler converges slowly
/// (its λ₁ is small against the fluctuations of the local stretching), so the fast run
/// (T = 5 000) gets 10 %.
#[test]
fn rossler_lambda1_fast() {
    /// T = 5 000 leaves a scatter of a few per cent on a small λ₁: 10 %.
    const LAMBDA1_FAST_REL: f64 = 0.10;
    let s = rossler_qr(5_000.0);
    eprintln!(
        "rossler fast QR: {s}\n  λ₁ rel err {:.3e}",
        rel(s.exponents[0], ROSSLER_LAMBDA1)
    );
    assert!(rel(s.exponents[0], ROSSLER_LAMBDA1) < LAMBDA1_FAST_REL);
}

/// Oracle: reference-values §1, Rössler λ₁ = 0.0714 within 3 % for T ≥ 10⁵, and the zero
/// exponent |λ₂| < 0.01. Run with
/// Runs by default (about 1 s in the optimised test profile).
#[test]
fn rossler_lambda1_long() {
    /// Reference-values test design item 3: 3 % for Rössler.
    const LAMBDA1_REL: f64 = 0.03;
    /// Reference-values test design item 2.
    const LAMBDA2_ABS: f64 = 0.01;
    let s = rossler_qr(200_000.0);
    eprintln!(
        "rossler long QR: {s}\n  λ₁ rel err {:.3e}",
        rel(s.exponents[0], ROSSLER_LAMBDA1)
    );
    assert!(rel(s.exponents[0], ROSSLER_LAMBDA1) < LAMBDA1_REL);
    assert!(s.exponents[1].abs() < LAMBDA2_ABS);
}

/// Oracle: reference-values §1, Hénon λ = (0.41922, −1.62319) (Sprott), and the exact
/// constraint Σλ = ln|det J| = ln b at every point. Both estimators.
#[test]
fn henon_spectrum_and_exact_sum() {
    /// 10⁶ iterations: the statistical scatter of λ₁ is ~1e-3 relative; 1 % as for Lorenz.
    const LAMBDA_REL: f64 = 0.01;
    /// ln|det| of a product of Jacobians with det = −b exactly: only the rounding of the
    /// Gram–Schmidt norms and of the summed logarithms remains (~1e-13 relative): 1e-10.
    const SUM_REL: f64 = 1e-10;
    let map = Henon::default();
    let settings = QrSettings {
        reorthonormalisation_interval: 1,
        transient_intervals: 1000,
        measured_intervals: 1_000_000,
        jacobian: JacobianSource::Analytic,
        record_every: 10_000,
        time_base: TimeBase::UnitTime,
    };
    let s = spectrum_map(&map, [0.1, 0.1], &settings).unwrap();
    let exact_sum = map.b.ln();
    eprintln!(
        "henon QR: {s}\n  rel errs {:.3e}, {:.3e}; sum rel err {:.3e}",
        rel(s.exponents[0], HENON_SPECTRUM[0]),
        rel(s.exponents[1], HENON_SPECTRUM[1]),
        rel(s.sum, exact_sum)
    );
    assert!(rel(s.exponents[0], HENON_SPECTRUM[0]) < LAMBDA_REL);
    assert!(rel(s.exponents[1], HENON_SPECTRUM[1]) < LAMBDA_REL);
    assert!(rel(s.sum, exact_sum) < SUM_REL, "{} vs {exact_sum}", s.sum);
    assert_eq!(s.unit, PER_ITERATION);

    let b = benettin_map(
        &map,
        [0.1, 0.1],
        &BenettinSettings {
            renormalisation_interval: 1,
            measured_intervals: 1_000_000,
            record_every: 10_000,
            ..BenettinSettings::default()
        },
    )
    .unwrap();
    eprintln!(
        "henon Benettin: {b}\n  rel err {:.3e}",
        rel(b.mle, HENON_SPECTRUM[0])
    );
    assert!(rel(b.mle, HENON_SPECTRUM[0]) < LAMBDA_REL);
    assert_eq!(b.unit, PER_ITERATION);
}

/// Oracle: reference-values §1, the logistic map at r = 4 has λ = ln 2 exactly (conjugate to
/// the tent map). 10⁶ iterations, both estimators.
#[test]
fn logistic_r4_is_ln2() {
    /// The variance of ln|4(1 − 2x)| under the invariant density is O(1), so 10⁶ iterations
    /// scatter by ~1e-3 relative: 1 % as the task allows.
    const LN2_REL: f64 = 0.01;
    let map = Logistic::default();
    let settings = QrSettings {
        reorthonormalisation_interval: 1,
        transient_intervals: 100,
        measured_intervals: 1_000_000,
        jacobian: JacobianSource::Analytic,
        record_every: 100_000,
        time_base: TimeBase::UnitTime,
    };
    let s = spectrum_map(&map, [0.3], &settings).unwrap();
    let b = benettin_map(
        &map,
        [0.3],
        &BenettinSettings {
            renormalisation_interval: 1,
            measured_intervals: 1_000_000,
            record_every: 100_000,
            ..BenettinSettings::default()
        },
    )
    .unwrap();
    eprintln!(
        "logistic r=4: QR {:.6} (rel err {:.3e}), Benettin {:.6} (rel err {:.3e})",
        s.exponents[0],
        rel(s.exponents[0], LN_2),
        b.mle,
        rel(b.mle, LN_2)
    );
    assert!(rel(s.exponents[0], LN_2) < LN2_REL);
    assert!(rel(b.mle, LN_2) < LN2_REL);
    // One exponent > 0 with no negative one after it: D_KY is the dimension, 1.
    assert_eq!(s.kaplan_yorke_dimension, 1.0);
}

fn oscillator(damping_ratio: f64, natural_frequency: f64) -> ForcedLinearOscillator {
    ForcedLinearOscillator {
        damping_ratio,
        natural_frequency,
        force_amplitude: 0.0,
        forcing_frequency: 1.0,
    }
}

/// `ln |P(z)|` of RK4's stability polynomial `P(z) = 1 + z + z²/2 + z³/6 + z⁴/24` at the
/// complex `z = re + i·im`: the RK4 step of `x′ = Ax` is `P(hA)`, so `ln |P(hμ)|/h` are the
/// exact exponents of the discretised linear system and their sum that of its determinant.
fn ln_abs_rk4_polynomial(re: f64, im: f64) -> f64 {
    let (mut pr, mut pi) = (1.0 / 24.0, 0.0);
    for c in [1.0 / 6.0, 0.5, 1.0, 1.0] {
        (pr, pi) = (pr * re - pi * im + c, pr * im + pi * re);
    }
    0.5 * (pr * pr + pi * pi).ln()
}

/// Oracle: the linear damped oscillator x″ + 2ζω x′ + ω² x = 0 (reference
/// `ForcedLinearOscillator` with zero force). Exact exponents: both −ζω when underdamped;
/// −ζω ± ω√(ζ² − 1) when overdamped. The sum is exactly tr J = −2ζω for the flow and
/// exactly `Σ ln|P(hμᵢ)|/h` for its RK4 discretisation (P the RK4 polynomial). Both
/// estimators.
#[test]
fn linear_oscillator_exact_exponents() {
    /// RK4 at Δt = 0.01 changes the rates by ~(hμ)⁴/120 relative (≤ 1e-8 here); what
    /// remains is the O(1)/T term of a T = 2 000 run, bounded by ln(aspect ratio of the
    /// phase-space ellipse)/T ≤ ln 3/2000 = 5.5e-4 for ω ≤ 3: 1e-3 absolute.
    const EXPONENT_ABS: f64 = 1e-3;
    /// Against the discrete oracle only rounding remains (~1e-16 per step in the tangent map
    /// and in ln R_kk, over 2·10⁵ steps, divided by T): 1e-10.
    const DISCRETE_SUM_ABS: f64 = 1e-10;
    /// Against the flow's −2ζω: RK4's determinant error Σ|hμ|⁵/(120h) ≤ 3.3e-7 for the cases
    /// here (|μ| ≤ 5.24): 1e-6.
    const FLOW_SUM_ABS: f64 = 1e-6;
    let step = 0.01;
    let settings = QrSettings {
        reorthonormalisation_interval: 100,
        transient_intervals: 20,
        measured_intervals: 2_000,
        jacobian: JacobianSource::Analytic,
        record_every: 100,
        time_base: TimeBase::UnitTime,
    };
    let bset = BenettinSettings {
        renormalisation_interval: 100,
        transient_intervals: 20,
        measured_intervals: 2_000,
        ..BenettinSettings::default()
    };
    let rk4 = Rk4Config {
        step,
        mode: Rk4Mode::Plain { probe_interval: 0 },
    };
    for (zeta, w) in [(0.1, 1.0), (0.05, 3.0), (2.0, 1.0), (1.5, 2.0)] {
        let osc = oscillator(zeta, w);
        // Eigenvalues μ = re ± i·im (underdamped) or re ± root (overdamped).
        let (exact, discrete_sum) = if zeta < 1.0 {
            let im = w * (1.0 - zeta * zeta).sqrt();
            let l = ln_abs_rk4_polynomial(-zeta * w * step, im * step) / step;
            ([-zeta * w, -zeta * w], 2.0 * l)
        } else {
            let root = w * (zeta * zeta - 1.0).sqrt();
            let mu = [-zeta * w + root, -zeta * w - root];
            let d = mu
                .iter()
                .map(|m| ln_abs_rk4_polynomial(m * step, 0.0) / step)
                .sum::<f64>();
            (mu, d)
        };
        let s = spectrum_flow(&osc, 0.0, [1.0, 0.0], step, &settings).unwrap();
        let b = benettin_flow::<_, 2, 4>(&osc, 0.0, [1.0, 0.0], &rk4, &bset).unwrap();
        eprintln!(
            "oscillator ζ={zeta} ω={w}: QR {:?} exact {exact:?}; Benettin {:.6}; \
             sum − discrete {:.3e}, sum + 2ζω {:.3e}",
            s.exponents,
            b.mle,
            s.sum - discrete_sum,
            s.sum + 2.0 * zeta * w
        );
        for i in 0..2 {
            assert!((s.exponents[i] - exact[i]).abs() < EXPONENT_ABS, "{s}");
        }
        assert!((b.mle - exact[0]).abs() < EXPONENT_ABS, "{b}");
        assert!((s.sum - discrete_sum).abs() < DISCRETE_SUM_ABS, "{}", s.sum);
        assert!((s.sum + 2.0 * zeta * w).abs() < FLOW_SUM_ABS, "{}", s.sum);
        // Both negative: no expanding direction, D_KY = 0.
        assert_eq!(s.kaplan_yorke_dimension, 0.0);
    }
}

/// Oracle: Ueda's forced Duffing x″ + 0.05x′ + x³ = 7.5 cos t (reference-values §1): the sum
/// of the two exponents of the non-autonomous 2-D flow is exactly −δ = −0.05 (constant
/// divergence); λ₁ ≈ 0.1034 [MEM] is checked loosely. Exercises time-dependent inputs.
#[test]
fn ueda_duffing_sum_is_minus_delta() {
    /// RK4 at Δτ = 2π/600: for the oscillatory local eigenvalues ±iy (y = h√(3x²) ≤ 0.07)
    /// the determinant error per step is ≈ y⁶/72 ≤ 2e-9, i.e. ≤ 2e-7 per unit time: 1e-6.
    const SUM_ABS: f64 = 1e-6;
    /// λ₁ is a [MEM] value and this is a short run (T ≈ 6 000): 15 %.
    const LAMBDA1_REL: f64 = 0.15;
    let step = TAU / 600.0;
    let settings = QrSettings {
        reorthonormalisation_interval: 600,
        transient_intervals: 50,
        measured_intervals: 1_000,
        jacobian: JacobianSource::Analytic,
        record_every: 100,
        time_base: TimeBase::UnitTime,
    };
    let s = spectrum_flow(&Duffing::ueda(), 0.0, [2.5, 0.0], step, &settings).unwrap();
    eprintln!(
        "ueda QR: {s}\n  sum err {:.3e}, λ₁ rel err vs 0.1034 {:.3e}",
        (s.sum + 0.05).abs(),
        rel(s.exponents[0], 0.1034)
    );
    assert!((s.sum + 0.05).abs() < SUM_ABS);
    assert!(rel(s.exponents[0], 0.1034) < LAMBDA1_REL);
}

/// Oracle (property): the analytic Jacobians of the reference systems against this module's
/// central differences at random states and times, relative to `max(1, max |J|)`; the
/// tolerance is the reference systems' own `JACOBIAN_RELATIVE_TOLERANCE` (1e-6: a wrong entry
/// is off by O(1), the differences are accurate to ~1e-10).
#[test]
fn analytic_and_finite_difference_jacobians_agree() {
    fn flow_err<S: DynamicalSystem<N>, const N: usize>(sys: &S, t: f64, x: &[f64; N]) -> f64 {
        let mut a = [[0.0; N]; N];
        let mut f = [[0.0; N]; N];
        assert!(sys.jacobian(t, x, &mut a));
        finite_difference_jacobian(sys, t, &sys.inputs(t), x, &mut f);
        let scale = a.iter().flatten().fold(1.0f64, |m, v| m.max(v.abs()));
        let worst = (0..N * N).fold(0.0f64, |m, k| {
            m.max((a[k / N][k % N] - f[k / N][k % N]).abs())
        });
        worst / scale
    }
    fn map_err<Mp: DiscreteMap<N>, const N: usize>(map: &Mp, x: &[f64; N]) -> f64 {
        let mut a = [[0.0; N]; N];
        let mut f = [[0.0; N]; N];
        assert!(map.jacobian(x, &mut a));
        finite_difference_map_jacobian(map, x, &mut f);
        let scale = a.iter().flatten().fold(1.0f64, |m, v| m.max(v.abs()));
        let worst = (0..N * N).fold(0.0f64, |m, k| {
            m.max((a[k / N][k % N] - f[k / N][k % N]).abs())
        });
        worst / scale
    }
    let mut rng = SplitMix64(2024);
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let t = rng.uniform(0.0, 50.0);
        let x3 = [
            rng.uniform(-30.0, 30.0),
            rng.uniform(-30.0, 30.0),
            rng.uniform(0.0, 50.0),
        ];
        let x2 = [rng.uniform(-4.0, 4.0), rng.uniform(-10.0, 10.0)];
        worst = worst.max(flow_err(&Lorenz::default(), t, &x3));
        worst = worst.max(flow_err(&Rossler::default(), t, &x3));
        worst = worst.max(flow_err(&Duffing::ueda(), t, &x2));
        worst = worst.max(flow_err(&oscillator(0.3, 2.0), t, &x2));
        worst = worst.max(map_err(&Henon::default(), &[x2[0] / 3.0, x2[1] / 20.0]));
        worst = worst.max(map_err(&Logistic::default(), &[rng.uniform(0.0, 1.0)]));
    }
    eprintln!("analytic vs finite-difference Jacobians: worst relative difference {worst:.3e}");
    assert!(worst < JACOBIAN_RELATIVE_TOLERANCE);
}

/// Oracle (property): spectra computed with the analytic and with the finite-difference
/// Jacobian. The state trajectory does not depend on the Jacobian, and the exponents are
/// Lipschitz in the tangent dynamics, so the ~1e-10 relative Jacobian difference moves them
/// by far less than 1e-6 (Lorenz, T = 100; Hénon, 10⁵ iterations).
#[test]
fn analytic_and_finite_difference_spectra_agree() {
    /// Jacobian error ~1e-10 relative → exponent differences ~1e-9; 1e-6 leaves room.
    const SPECTRUM_ABS: f64 = 1e-6;
    let a = lorenz_qr(100.0, JacobianSource::Analytic);
    let f = lorenz_qr(100.0, JacobianSource::FiniteDifference);
    let hs = |jacobian| QrSettings {
        reorthonormalisation_interval: 1,
        transient_intervals: 100,
        measured_intervals: 100_000,
        jacobian,
        record_every: 10_000,
        time_base: TimeBase::UnitTime,
    };
    let ha = spectrum_map(&Henon::default(), [0.1, 0.1], &hs(JacobianSource::Analytic)).unwrap();
    let hf = spectrum_map(
        &Henon::default(),
        [0.1, 0.1],
        &hs(JacobianSource::FiniteDifference),
    )
    .unwrap();
    let d_lorenz = (0..3).fold(0.0f64, |m, i| {
        m.max((a.exponents[i] - f.exponents[i]).abs())
    });
    let d_henon = (0..2).fold(0.0f64, |m, i| {
        m.max((ha.exponents[i] - hf.exponents[i]).abs())
    });
    eprintln!("analytic vs FD spectra: Lorenz max diff {d_lorenz:.3e}, Hénon {d_henon:.3e}");
    assert!(d_lorenz < SPECTRUM_ABS && d_henon < SPECTRUM_ABS);
    assert_eq!(f.jacobian_evaluations.analytic, 0);
    assert_eq!(f.nonsmooth_handling, NONSMOOTH_PIECEWISE_JACOBIAN);
    assert_eq!(hf.nonsmooth_handling, NONSMOOTH_PIECEWISE_JACOBIAN);
    assert_eq!(ha.nonsmooth_handling, NONSMOOTH_ANALYTIC_JACOBIAN);
}

/// A system without an analytic Jacobian (Lorenz with `jacobian` left at the default).
struct LorenzNoJacobian(Lorenz);

impl DynamicalSystem<3> for LorenzNoJacobian {
    type Inputs = ();
    fn inputs(&self, _t: f64) {}
    fn rhs_with(&self, t: f64, u: &(), x: &[f64; 3], dx: &mut [f64; 3]) {
        self.0.rhs_with(t, u, x, dx)
    }
}

/// Oracle: the fallback rule. Asking for the analytic Jacobian of a system that has none
/// uses finite differences everywhere (4 per RK4 step), says so, and gives the
/// finite-difference spectrum bit for bit.
#[test]
fn analytic_request_falls_back_to_finite_differences() {
    let settings = QrSettings {
        reorthonormalisation_interval: 100,
        transient_intervals: 10,
        measured_intervals: 100,
        jacobian: JacobianSource::Analytic,
        record_every: 10,
        time_base: TimeBase::UnitTime,
    };
    let sys = LorenzNoJacobian(Lorenz::default());
    let a = spectrum_flow(&sys, 0.0, [1.0, 1.0, 1.0], 0.001, &settings).unwrap();
    let f = spectrum_flow(
        &sys,
        0.0,
        [1.0, 1.0, 1.0],
        0.001,
        &QrSettings {
            jacobian: JacobianSource::FiniteDifference,
            ..settings
        },
    )
    .unwrap();
    assert_eq!(a.jacobian_evaluations.analytic, 0);
    assert_eq!(a.jacobian_evaluations.finite_difference, 4 * 110 * 100);
    assert_eq!(a.exponents, f.exponents);
    assert_eq!(a.nonsmooth_handling, NONSMOOTH_PIECEWISE_JACOBIAN);
    assert!(a.method.contains("fallback"), "{}", a.method);
}

fn rotor_mle(s: f64) -> (LyapunovEstimate, f64) {
    let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), s).unwrap();
    let rk4 = Rk4Config {
        step: TAU / 600.0,
        mode: Rk4Mode::default(),
    };
    // Spec §7.6: renormalise every revolution; short runs (100 + 100 revolutions).
    let settings = BenettinSettings::revolutions(600, 100, 100);
    let clock = std::time::Instant::now();
    let e =
        benettin_flow::<_, 18, 36>(&m, 0.0, m.default_initial_state(), &rk4, &settings).unwrap();
    (e, clock.elapsed().as_secs_f64())
}

/// Oracle: the seed-000 default set at s = 2.0 is a torus (section on one closed curve,
/// `tests/classification.rs`), whose largest exponent is exactly zero: the estimate must lie
/// within 3 of its own standard errors of zero, and that spread must resolve the locked
/// orbits' exponents (−0.002 … −0.011 per τ in the sweeps): standard error below 0.002.
/// (The value of a period-1 orbit's exponent is checked against its linearised period map in
/// `tests/lyapunov_variants.rs`.) Units: per unit τ and per revolution (× 2π).
#[test]
fn rotor_torus_exponent_is_zero_within_its_spread() {
    let (e, secs) = rotor_mle(2.0);
    eprintln!("rotor s = 2.0: {e}\n  ({secs:.2} s wall)");
    assert!(
        e.standard_error.is_finite() && e.standard_error < 2e-3,
        "{e}"
    );
    assert!(e.mle.abs() <= 3.0 * e.standard_error, "{e}");
    assert_eq!(e.blocks, 5);
    assert_eq!(e.unit, "1/τ (per unit dimensionless time)");
    assert_eq!(e.per_revolution_unit.as_deref(), Some(PER_REVOLUTION));
    assert_eq!(e.per_revolution, Some(e.mle * TAU));
    assert_eq!(e.nonsmooth_handling, NONSMOOTH_TWO_TRAJECTORY);
    assert_eq!(e.convergence.len(), 100);
}

/// x′ = x²: blows up at t = 1 from x = 1.
struct BlowUp;
impl DynamicalSystem<1> for BlowUp {
    type Inputs = ();
    fn inputs(&self, _t: f64) {}
    fn rhs_with(&self, _t: f64, _u: &(), x: &[f64; 1], dx: &mut [f64; 1]) {
        dx[0] = x[0] * x[0];
    }
}

/// x′ = −λx with a model bound |x| ≤ 10 (so a start outside is inadmissible).
struct Decay(f64);
impl DynamicalSystem<1> for Decay {
    type Inputs = ();
    fn inputs(&self, _t: f64) {}
    fn rhs_with(&self, _t: f64, _u: &(), x: &[f64; 1], dx: &mut [f64; 1]) {
        dx[0] = -self.0 * x[0];
    }
    fn check_state(&self, x: &[f64; 1]) -> Result<(), StateFault> {
        if x[0].abs() > 10.0 {
            Err(StateFault::BeyondBound {
                index: 0,
                value: x[0],
                bound: 10.0,
            })
        } else {
            Ok(())
        }
    }
}

/// Oracle: the error enum names the field (non-positive interval, separation, step), the
/// non-finite state, the divergence and the lost separation.
#[test]
fn errors_name_the_field() {
    let rk4 = Rk4Config {
        step: 0.01,
        mode: Rk4Mode::Plain { probe_interval: 0 },
    };
    let ok = BenettinSettings::default();
    let err = |s: BenettinSettings| benettin_flow::<_, 1, 2>(&Decay(1.0), 0.0, [1.0], &rk4, &s);
    assert!(matches!(
        err(BenettinSettings {
            renormalisation_interval: 0,
            ..ok
        }),
        Err(LyapunovError::NonPositive {
            field: "renormalisation_interval",
            ..
        })
    ));
    assert!(matches!(
        err(BenettinSettings {
            initial_separation: -1e-8,
            ..ok
        }),
        Err(LyapunovError::NonPositive {
            field: "initial_separation",
            ..
        })
    ));
    assert!(matches!(
        err(BenettinSettings {
            initial_separation: f64::NAN,
            ..ok
        }),
        Err(LyapunovError::NonPositive {
            field: "initial_separation",
            ..
        })
    ));
    let e = benettin_flow::<_, 1, 2>(
        &Decay(1.0),
        0.0,
        [1.0],
        &Rk4Config { step: 0.0, ..rk4 },
        &ok,
    );
    assert!(matches!(
        e,
        Err(LyapunovError::NonPositive { field: "step", .. })
    ));
    let q = QrSettings::default();
    assert!(matches!(
        spectrum_flow(
            &Decay(1.0),
            0.0,
            [1.0],
            0.01,
            &QrSettings {
                reorthonormalisation_interval: 0,
                ..q
            }
        ),
        Err(LyapunovError::NonPositive {
            field: "reorthonormalisation_interval",
            ..
        })
    ));
    assert!(matches!(
        spectrum_flow(&Decay(1.0), 0.0, [1.0], -0.01, &q),
        Err(LyapunovError::NonPositive { field: "step", .. })
    ));
    // NaN initial state.
    assert!(matches!(
        benettin_flow::<_, 1, 2>(&Decay(1.0), 0.0, [f64::NAN], &rk4, &ok),
        Err(LyapunovError::NonFiniteState {
            trajectory: "initial",
            index: 0,
            ..
        })
    ));
    assert!(matches!(
        spectrum_map(&Logistic::default(), [f64::NAN], &q),
        Err(LyapunovError::NonFiniteState {
            trajectory: "initial",
            ..
        })
    ));
    // A blow-up: the state becomes non-finite near t = 1.
    let e = benettin_flow::<_, 1, 2>(&BlowUp, 0.0, [1.0], &rk4, &ok);
    assert!(
        matches!(e, Err(LyapunovError::NonFiniteState { .. })),
        "{e:?}"
    );
    let e = spectrum_flow(&BlowUp, 0.0, [1.0], 0.01, &q);
    assert!(
        matches!(
            e,
            Err(LyapunovError::NonFiniteState { .. })
                | Err(LyapunovError::TangentDegenerate { .. })
        ),
        "{e:?}"
    );
    // The model's admissibility check (divergence) stops both methods.
    let e = benettin_flow::<_, 1, 2>(&Decay(-1.0), 0.0, [1.0], &rk4, &ok);
    assert!(matches!(e, Err(LyapunovError::Diverged { .. })), "{e:?}");
    eprintln!("divergence error: {}", e.unwrap_err());
    let e = spectrum_flow(&Decay(-1.0), 0.0, [1.0], 0.01, &q);
    assert!(matches!(e, Err(LyapunovError::Diverged { .. })), "{e:?}");
    // A non-finite start time and a non-positive sub-step tolerance.
    assert!(matches!(
        spectrum_flow(&Decay(1.0), f64::INFINITY, [1.0], 0.01, &q),
        Err(LyapunovError::NotFinite { field: "t0", .. })
    ));
    let e = benettin_flow::<_, 1, 2>(
        &Decay(1.0),
        0.0,
        [1.0],
        &Rk4Config {
            step: 0.01,
            mode: Rk4Mode::SubStepped {
                tolerance: 0.0,
                max_substeps: 64,
            },
        },
        &ok,
    );
    assert!(matches!(
        e,
        Err(LyapunovError::NonPositive {
            field: "tolerance",
            ..
        })
    ));
    // A contraction by e^{−1000} within one interval underflows the separation.
    let e = benettin_flow::<_, 1, 2>(
        &Decay(1000.0),
        0.0,
        [1.0],
        &Rk4Config { step: 0.001, ..rk4 },
        &BenettinSettings {
            renormalisation_interval: 1000,
            ..ok
        },
    );
    assert!(
        matches!(e, Err(LyapunovError::SeparationLost { .. })),
        "{e:?}"
    );
}

/// Oracle: the definition D_KY = j + Σ_{i≤j} λᵢ/|λ_{j+1}| (reference-values §1) on
/// hand-computed cases, including unsorted input.
#[test]
fn kaplan_yorke_cases() {
    /// The expected values are written to 10 digits; the formula is one division.
    const DIGITS: f64 = 1e-9;
    // 2 + 0.9056/14.5723 (Lorenz: 2.062) and 1 + 0.41922/1.62319 (Hénon: 1.2583).
    assert!((kaplan_yorke_dimension(&[0.9056, 0.0, -14.5723]) - 2.062_145_303).abs() < DIGITS);
    assert!((kaplan_yorke_dimension(&[-1.62319, 0.41922]) - 1.258_269_211).abs() < DIGITS);
    assert_eq!(kaplan_yorke_dimension(&[-0.1, -0.2]), 0.0);
    assert_eq!(kaplan_yorke_dimension(&[0.1, 0.2]), 2.0);
    assert_eq!(kaplan_yorke_dimension(&[0.5, -1.0]), 1.5);
}

/// Oracle: the units rule. With the spin-angle time base the spectrum is also reported per
/// revolution (exactly × 2π) and both units are named.
#[test]
fn spin_angle_results_are_also_per_revolution() {
    let settings = QrSettings {
        reorthonormalisation_interval: 10,
        transient_intervals: 1,
        measured_intervals: 100,
        time_base: TimeBase::SpinAngle,
        ..QrSettings::default()
    };
    let s = spectrum_flow(&oscillator(0.1, 1.0), 0.0, [1.0, 0.0], 0.01, &settings).unwrap();
    let pr = s.per_revolution.as_ref().unwrap();
    for (a, b) in s.exponents.iter().zip(pr) {
        assert_eq!(*b, a * TAU);
    }
    assert_eq!(s.unit, "1/τ (per unit dimensionless time)");
    assert_eq!(s.per_revolution_unit.as_deref(), Some(PER_REVOLUTION));
}

/// QR spectrum of the seed-000 rotor (no analytic Jacobian: finite differences of the
/// piecewise right-hand side) with plain fixed-step RK4 at Δτ = π/300.
fn rotor_qr(s: f64, transient_revolutions: u64, measured_revolutions: u64) -> LyapunovSpectrum {
    let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), s).unwrap();
    let settings = QrSettings {
        reorthonormalisation_interval: 600,
        transient_intervals: transient_revolutions,
        measured_intervals: measured_revolutions,
        jacobian: JacobianSource::Analytic,
        record_every: 10,
        time_base: TimeBase::SpinAngle,
    };
    spectrum_flow(&m, 0.0, m.default_initial_state(), TAU / 600.0, &settings).unwrap()
}

/// Oracle: the two estimators of this module on the rotor at s = 1.0 (period-1): the QR λ₁
/// (finite-difference Jacobian, kinks not located) must agree with the two-trajectory MLE
/// (no Jacobian) and be negative. Short runs (50 + 50 revolutions of QR, 100 + 100 of
/// Benettin), so the tolerance is the O(1)/T start-up term of a 50-revolution run.
#[test]
fn rotor_qr_lambda1_agrees_with_benettin_at_s1() {
    /// Both estimates carry an O(1)/T term; with T = 50·2π ≈ 314 that is ~3e-3 per τ.
    const AGREEMENT_ABS: f64 = 5e-3;
    let clock = std::time::Instant::now();
    let q = rotor_qr(1.0, 50, 50);
    let secs = clock.elapsed().as_secs_f64();
    let (b, _) = rotor_mle(1.0);
    eprintln!(
        "rotor s = 1.0 QR: {q}\n  per revolution {:?}\n  ({secs:.2} s wall); Benettin {:.6}; \
         stability ratio {:.3}",
        q.per_revolution.as_ref().map(|v| v[0]),
        b.mle,
        q.max_stability_ratio
    );
    assert!(q.exponents[0] < 0.0);
    assert!((q.exponents[0] - b.mle).abs() < AGREEMENT_ABS);
    assert_eq!(q.nonsmooth_handling, NONSMOOTH_PIECEWISE_JACOBIAN);
    assert_eq!(q.jacobian_evaluations.analytic, 0);
    assert!(q.max_stability_ratio < 1.0);
}

/// Longer rotor runs, for the record: 800 transient + 1000 measured revolutions (spec §7.3's
/// transient) at s = 1.0 and 2.0, two-trajectory with sub-stepped RK4, plus plain RK4 at
/// s = 1.0. Asserts the sign at s = 1.0 and finiteness at s = 2.0; prints the values. Run
/// with `cargo test -p gearwhirl --release --lib lyapunov -- --ignored --nocapture`.
#[test]
#[ignore = "long rotor runs (1 800 revolutions each): cargo test -p gearwhirl --release --lib lyapunov -- --ignored"]
fn rotor_mle_long_runs() {
    for (s, mode) in [
        (1.0, Rk4Mode::default()),
        (1.0, Rk4Mode::Plain { probe_interval: 64 }),
        (2.0, Rk4Mode::default()),
    ] {
        let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), s).unwrap();
        let rk4 = Rk4Config {
            step: TAU / 600.0,
            mode,
        };
        let settings = BenettinSettings::revolutions(600, 800, 1000);
        let clock = std::time::Instant::now();
        let e = benettin_flow::<_, 18, 36>(&m, 0.0, m.default_initial_state(), &rk4, &settings)
            .unwrap();
        let secs = clock.elapsed().as_secs_f64();
        let tail: Vec<f64> = e
            .convergence
            .iter()
            .rev()
            .step_by(100)
            .map(|c| c.1)
            .collect();
        eprintln!(
            "rotor s = {s} ({mode:?}) long: {e}\n  running estimate every 100 rev from the end: \
             {tail:.5?}\n  integrator {:?} ({secs:.2} s wall)",
            e.integrator
        );
        assert!(e.mle.is_finite());
        if s == 1.0 {
            assert!(e.mle < 0.0);
        }
    }
}
