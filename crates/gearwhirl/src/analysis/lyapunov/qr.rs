//! Exponents from the tangent dynamics: the full spectrum by QR re-orthonormalisation
//! (Shimada & Nagashima, Prog. Theor. Phys. 61 (1979) 1605; Benettin et al., Meccanica 15
//! (1980) 9), and the largest exponent by one renormalised tangent vector.
//!
//! One kernel serves both: the state and `K` tangent vectors (`K = N` for the spectrum,
//! `K = 1` for the largest exponent, `K = 0` for a state-only transient) are advanced by the
//! same combined classical RK4 step, so a run split into a state-only transient and a tangent
//! run follows the same trajectory as one run, and the largest exponent of [`mle_flow`] is
//! computed on exactly the state trajectory of [`spectrum_flow`]. Everything in the loop is a
//! fixed-size array (`[f64; N]`, `[[f64; N]; K]`); the convergence record is a `Vec` of
//! `[f64; K]` reserved up front and pushed only every `record_every` intervals.
//!
//! The step is the constant `h` (never `t_{n+1} − t_n`, which jitters by the rounding of the
//! clock, ~1e-12 at t = 10⁴); the inputs are evaluated on the exact clock `t0 + n·h`.
//! The logarithms of the Gram–Schmidt norms are summed as logarithms of running products,
//! taken only when a product leaves [1e-150, 1e150] or a value is recorded: one `ln` per
//! ~10³ steps instead of one per step and exponent, at the same accuracy (the product's
//! relative rounding grows like √n·ε, the sum of logs' like n·ε·|Σ|).

use super::jacobian::{flow_jacobian, map_jacobian};
use super::{
    descending, kaplan_yorke_dimension, require_finite_state, BenettinSettings,
    IntegratorDiagnostics, JacobianCounts, JacobianSource, LyapunovError, LyapunovEstimate,
    LyapunovSpectrum, QrSettings, NONSMOOTH_ANALYTIC_JACOBIAN, NONSMOOTH_PIECEWISE_JACOBIAN,
    PER_ITERATION, PER_REVOLUTION,
};
use crate::integrate::rk4::{Rk4Mode, RK4_REAL_STABILITY_LIMIT};
use crate::integrate::RunStatus;
use crate::system::{DiscreteMap, DynamicalSystem};

/// `K` tangent vectors of an `N`-state system, stored as rows: `y[k]` is the `k`-th vector.
type Vectors<const N: usize, const K: usize> = [[f64; N]; K];

/// Products of norms are folded into the sum of logarithms when they leave
/// `[PRODUCT_LOW, PRODUCT_HIGH]`; a norm outside that range is folded at once. Both ends keep
/// every product of two in-range numbers a normal double (|ln| < 2·345 < 708).
const PRODUCT_LOW: f64 = 1e-150;
/// See [`PRODUCT_LOW`].
const PRODUCT_HIGH: f64 = 1e150;

fn identity<const N: usize>() -> Vectors<N, N> {
    let mut y = [[0.0; N]; N];
    for (k, row) in y.iter_mut().enumerate() {
        row[k] = 1.0;
    }
    y
}

/// The single tangent vector `(1, …, 1)/√N` of the largest-exponent estimators (the W8
/// yardstick's choice: it has a component along every direction).
fn diagonal_vector<const N: usize>() -> Vectors<N, 1> {
    [[1.0 / (N as f64).sqrt(); N]]
}

/// `out[k] = J · y[k]` for every tangent vector.
#[inline(always)]
fn apply<const N: usize, const K: usize>(
    jac: &[[f64; N]; N],
    y: &Vectors<N, K>,
    out: &mut Vectors<N, K>,
) {
    for k in 0..K {
        for i in 0..N {
            let mut s = jac[i][0] * y[k][0];
            for j in 1..N {
                s += jac[i][j] * y[k][j];
            }
            out[k][i] = s;
        }
    }
}

/// One stage of the combined step: `kx = f(t, x)`, `ky = J(t, x)·y` (no Jacobian for `K = 0`).
#[inline(always)]
fn stage<S: DynamicalSystem<N>, const N: usize, const K: usize>(
    sys: &S,
    source: JacobianSource,
    t: f64,
    u: &S::Inputs,
    x: &[f64; N],
    y: &Vectors<N, K>,
    kx: &mut [f64; N],
    ky: &mut Vectors<N, K>,
    counts: &mut JacobianCounts,
) {
    sys.rhs_with(t, u, x, kx);
    if K > 0 {
        let mut jac = [[0.0; N]; N];
        flow_jacobian(sys, source, t, u, x, &mut jac, counts);
        apply(&jac, y, ky);
    }
}

/// One classical RK4 step of size `h` of the state together with the variational equations
/// `Y′ = J(t, x) Y`, at the times `[t, t + h/2, t + h]` with their inputs. The tangent part is
/// the exact derivative of the RK4 map of the state (the Jacobian is taken at the stage
/// states). The state arithmetic is that of the plain RK4 step (`x + (h/2)·k₁`, …,
/// `x + (h/6)·(k₁ + 2k₂ + 2k₃ + k₄)`), whatever `K`.
#[inline(always)]
fn tangent_rk4_step<S: DynamicalSystem<N>, const N: usize, const K: usize>(
    sys: &S,
    source: JacobianSource,
    times: [f64; 3],
    h: f64,
    u: [&S::Inputs; 3],
    x: &mut [f64; N],
    y: &mut Vectors<N, K>,
    counts: &mut JacobianCounts,
) {
    let hh = 0.5 * h;
    let mut kx = [0.0; N];
    let mut ky = [[0.0; N]; K];
    let mut xt = [0.0; N];
    let mut yt = [[0.0; N]; K];
    stage(sys, source, times[0], u[0], x, y, &mut kx, &mut ky, counts);
    let mut ax = kx;
    let mut ay = ky;
    // Stages 2 and 3 at the midpoint (weights 2), stage 4 at the end (weight 1).
    for (c, tc, uc, w) in [
        (hh, times[1], u[1], 2.0),
        (hh, times[1], u[1], 2.0),
        (h, times[2], u[2], 1.0),
    ] {
        for i in 0..N {
            xt[i] = x[i] + c * kx[i];
        }
        for k in 0..K {
            for i in 0..N {
                yt[k][i] = y[k][i] + c * ky[k][i];
            }
        }
        stage(sys, source, tc, uc, &xt, &yt, &mut kx, &mut ky, counts);
        for i in 0..N {
            ax[i] += w * kx[i];
        }
        for k in 0..K {
            for i in 0..N {
                ay[k][i] += w * ky[k][i];
            }
        }
    }
    let h6 = h / 6.0;
    for i in 0..N {
        x[i] += h6 * ax[i];
    }
    for k in 0..K {
        for i in 0..N {
            y[k][i] += h6 * ay[k][i];
        }
    }
}

#[inline(always)]
fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut s = 0.0;
    for i in 0..N {
        s += a[i] * b[i];
    }
    s
}

/// Modified Gram–Schmidt in place, with one re-orthogonalisation pass ("twice is enough",
/// Giraud et al. 2005), so the frame stays orthonormal to rounding even when the vectors have
/// grown apart by many orders of magnitude between re-orthonormalisations. Writes the
/// diagonal of R into `r`; fails with the column and its norm when a vector is zero or not
/// finite.
#[inline(always)]
fn orthonormalise<const N: usize, const K: usize>(
    y: &mut Vectors<N, K>,
    r: &mut [f64; K],
) -> Result<(), (usize, f64)> {
    for k in 0..K {
        let (done, rest) = y.split_at_mut(k);
        let v = &mut rest[0];
        for _pass in 0..2 {
            for q in done.iter() {
                let c = dot(q, v);
                for i in 0..N {
                    v[i] -= c * q[i];
                }
            }
        }
        let norm = dot(v, v).sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return Err((k, norm));
        }
        r[k] = norm;
        let inv = 1.0 / norm;
        for vi in v.iter_mut() {
            *vi *= inv;
        }
    }
    Ok(())
}

/// Accumulates `ln Rₖₖ` (as logarithms of running products) and the convergence record over
/// the measured intervals.
struct Accumulator<const K: usize> {
    sum_log: [f64; K],
    product: [f64; K],
    measured: u64,
    record_every: u64,
    interval_time: f64,
    convergence: Vec<(f64, [f64; K])>,
}

impl<const K: usize> Accumulator<K> {
    fn new(settings: &QrSettings, interval_time: f64) -> Self {
        let cap = (settings.measured_intervals / settings.record_every + 1).min(1 << 16) as usize;
        Accumulator {
            sum_log: [0.0; K],
            product: [1.0; K],
            measured: settings.measured_intervals,
            record_every: settings.record_every,
            interval_time,
            convergence: Vec::with_capacity(cap),
        }
    }

    /// Adds the `m`-th measured interval (1-based).
    #[inline(always)]
    fn add(&mut self, m: u64, r: &[f64; K]) {
        for i in 0..K {
            let ri = r[i];
            if ri > PRODUCT_LOW && ri < PRODUCT_HIGH {
                let p = self.product[i] * ri;
                if p > PRODUCT_LOW && p < PRODUCT_HIGH {
                    self.product[i] = p;
                } else {
                    self.sum_log[i] += p.ln();
                    self.product[i] = 1.0;
                }
            } else {
                self.sum_log[i] += self.product[i].ln() + ri.ln();
                self.product[i] = 1.0;
            }
        }
        if m.is_multiple_of(self.record_every) || m == self.measured {
            self.record(m);
        }
    }

    #[cold]
    fn record(&mut self, m: u64) {
        for i in 0..K {
            self.sum_log[i] += self.product[i].ln();
            self.product[i] = 1.0;
        }
        let time = m as f64 * self.interval_time;
        let mut l = [0.0; K];
        for i in 0..K {
            l[i] = self.sum_log[i] / time;
        }
        self.convergence.push((time, l));
    }

    /// Exponents in Gram–Schmidt order and their sum (the last interval is always recorded,
    /// so every product has been folded in).
    fn finish(&self) -> (Vec<f64>, f64) {
        let time = self.measured as f64 * self.interval_time;
        let raw: Vec<f64> = self.sum_log.iter().map(|s| s / time).collect();
        // The sum from the summed logarithms, so that it is ln|det| / T to rounding.
        let sum = self.sum_log.iter().sum::<f64>() / time;
        (raw, sum)
    }

    fn convergence_vectors(&self) -> Vec<(f64, Vec<f64>)> {
        self.convergence
            .iter()
            .map(|(t, l)| (*t, l.to_vec()))
            .collect()
    }
}

fn jacobian_words(counts: &JacobianCounts, requested: JacobianSource) -> (String, String) {
    let total = counts.analytic + counts.finite_difference;
    if counts.finite_difference == 0 {
        (
            "analytic".to_string(),
            NONSMOOTH_ANALYTIC_JACOBIAN.to_string(),
        )
    } else if requested == JacobianSource::FiniteDifference {
        (
            "central finite differences".to_string(),
            NONSMOOTH_PIECEWISE_JACOBIAN.to_string(),
        )
    } else {
        (
            format!(
                "analytic requested; central finite differences as the fallback at {} of {total} \
                 evaluations (the system gave no analytic Jacobian there)",
                counts.finite_difference
            ),
            NONSMOOTH_PIECEWISE_JACOBIAN.to_string(),
        )
    }
}

/// What the tangent kernel of a flow produced.
struct FlowRun<const K: usize> {
    acc: Accumulator<K>,
    counts: JacobianCounts,
    max_ratio: f64,
}

/// The kernel: advances the state and the `K` tangent vectors `y` by `transient_intervals +
/// measured_intervals` intervals of `reorthonormalisation_interval` RK4 steps, checks the
/// state and re-orthonormalises after every interval, and accumulates the measured ones.
/// Monomorphised on the Jacobian source, so that the choice is not a branch in the loop.
fn tangent_flow<S, const N: usize, const K: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    step: f64,
    settings: &QrSettings,
    y: Vectors<N, K>,
) -> Result<FlowRun<K>, LyapunovError>
where
    S: DynamicalSystem<N>,
{
    match settings.jacobian {
        JacobianSource::Analytic => {
            tangent_flow_with::<S, N, K, true>(sys, t0, x0, step, settings, y)
        }
        JacobianSource::FiniteDifference => {
            tangent_flow_with::<S, N, K, false>(sys, t0, x0, step, settings, y)
        }
    }
}

fn tangent_flow_with<S, const N: usize, const K: usize, const ANALYTIC: bool>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    step: f64,
    settings: &QrSettings,
    mut y: Vectors<N, K>,
) -> Result<FlowRun<K>, LyapunovError>
where
    S: DynamicalSystem<N>,
{
    settings.validate()?;
    super::require_positive("step", step)?;
    super::require_finite("t0", t0)?;
    require_finite_state("initial", t0, &x0)?;
    let h = step;
    let k = settings.reorthonormalisation_interval as u64;
    let total = settings.transient_intervals + settings.measured_intervals;
    let source = if ANALYTIC {
        JacobianSource::Analytic
    } else {
        JacobianSource::FiniteDifference
    };
    let mut x = x0;
    let mut r = [0.0; K];
    let mut counts = JacobianCounts::default();
    let mut acc = Accumulator::<K>::new(settings, k as f64 * h);
    let mut max_ratio = f64::NAN;
    let mut u0 = sys.inputs(t0);
    let mut idx: u64 = 0;
    for n in 0..total {
        for _ in 0..k {
            let t = t0 + idx as f64 * h;
            let t1 = t0 + (idx + 1) as f64 * h;
            let tm = t + 0.5 * h;
            let u1 = sys.inputs(tm);
            let u2 = sys.inputs(t1);
            tangent_rk4_step(
                sys,
                source,
                [t, tm, t1],
                h,
                [&u0, &u1, &u2],
                &mut x,
                &mut y,
                &mut counts,
            );
            u0 = u2;
            idx += 1;
        }
        let t_end = t0 + idx as f64 * h;
        require_finite_state("reference", t_end, &x)?;
        sys.check_state(&x)
            .map_err(|fault| LyapunovError::Diverged {
                t: t_end,
                status: RunStatus::Diverged { t: t_end, fault },
            })?;
        if let Some(rate) = sys.stiffness_rate(&x) {
            max_ratio = max_ratio.max(rate * h / RK4_REAL_STABILITY_LIMIT);
        }
        orthonormalise(&mut y, &mut r).map_err(|(column, norm)| {
            LyapunovError::TangentDegenerate {
                t: t_end,
                column,
                norm,
            }
        })?;
        if n >= settings.transient_intervals {
            acc.add(n - settings.transient_intervals + 1, &r);
        }
    }
    Ok(FlowRun {
        acc,
        counts,
        max_ratio,
    })
}

/// Advances the state of a flow alone by `steps` classical RK4 steps of the constant size
/// `step` from `(t0, x0)` (inputs on the clock `t0 + n·step`), with exactly the state
/// arithmetic of [`spectrum_flow`] and [`mle_flow`]: a state-only transient followed by a
/// tangent run from the end state is the same trajectory as one longer run. Fails when the
/// end state is not finite or not admissible ([`DynamicalSystem::check_state`]).
pub(crate) fn advance_flow<S, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    step: f64,
    steps: u64,
) -> Result<[f64; N], LyapunovError>
where
    S: DynamicalSystem<N>,
{
    super::require_positive("step", step)?;
    super::require_finite("t0", t0)?;
    require_finite_state("initial", t0, &x0)?;
    let h = step;
    let mut x = x0;
    let mut y: Vectors<N, 0> = [];
    let mut counts = JacobianCounts::default();
    let mut u0 = sys.inputs(t0);
    for idx in 0..steps {
        let t = t0 + idx as f64 * h;
        let t1 = t0 + (idx + 1) as f64 * h;
        let tm = t + 0.5 * h;
        let u1 = sys.inputs(tm);
        let u2 = sys.inputs(t1);
        tangent_rk4_step(
            sys,
            JacobianSource::Analytic,
            [t, tm, t1],
            h,
            [&u0, &u1, &u2],
            &mut x,
            &mut y,
            &mut counts,
        );
        u0 = u2;
    }
    let t_end = t0 + steps as f64 * h;
    require_finite_state("reference", t_end, &x)?;
    sys.check_state(&x)
        .map_err(|fault| LyapunovError::Diverged {
            t: t_end,
            status: RunStatus::Diverged { t: t_end, fault },
        })?;
    Ok(x)
}

/// Lyapunov spectrum of a flow by QR re-orthonormalisation of the tangent dynamics.
///
/// The state starts at `x0` (time `t0`) and the tangent frame at the identity. Both are
/// advanced by a combined fixed-step classical RK4 step of the constant size `step` (the
/// inputs are evaluated at `t`, `t + h/2`, `t + h` of every step, on an exact clock
/// `t0 + n·h`; there is no sub-stepping, so for a stiff model choose `step` below RK4's
/// stability limit — the result reports the largest stiffness ratio seen). Every
/// `settings.reorthonormalisation_interval` steps the state is checked (finite,
/// [`DynamicalSystem::check_state`]) and the frame re-orthonormalised in place. Nothing is
/// allocated per step.
///
/// The exponents are reported in descending order. Their sum is the mean of `ln |det DΦ_h|`
/// of the RK4 tangent map; for a constant divergence `tr J` it equals `tr J` up to RK4's
/// `O(h⁵)` determinant error per step (≈ `Σ(hμ)⁵/120` for local eigenvalues `μ`).
pub fn spectrum_flow<S, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    step: f64,
    settings: &QrSettings,
) -> Result<LyapunovSpectrum, LyapunovError>
where
    S: DynamicalSystem<N>,
{
    // The frame starts with the unit vectors of the evolving states, then those of the held
    // ones ([`DynamicalSystem::evolving_states`]). Held rows of the Jacobian are zero, so the
    // span of the first vectors (the evolving subspace) is invariant and Gram–Schmidt never
    // mixes the held vectors into it: the first `active` exponents are the spectrum of the
    // evolving states, and the held directions (exactly neutral) are not reported.
    let mask = sys.evolving_states();
    let active = mask.iter().filter(|&&m| m).count();
    if active == 0 {
        return Err(LyapunovError::NoEvolvingState);
    }
    let mut frame = [[0.0; N]; N];
    for (k, i) in (0..N)
        .filter(|&i| mask[i])
        .chain((0..N).filter(|&i| !mask[i]))
        .enumerate()
    {
        frame[k][i] = 1.0;
    }
    let run = tangent_flow::<S, N, N>(sys, t0, x0, step, settings, frame)?;
    let h = step;
    let k = settings.reorthonormalisation_interval as u64;
    let (raw, sum) = run.acc.finish();
    let exponents = descending(&raw[..active]);
    let time_base = settings.time_base;
    // All `Some` for the spin-angle time base, all `None` otherwise.
    let per_revolution: Option<Vec<f64>> = exponents
        .iter()
        .map(|&l| time_base.per_revolution(l))
        .collect();
    let (jac_words, nonsmooth) = jacobian_words(&run.counts, settings.jacobian);
    Ok(LyapunovSpectrum {
        kaplan_yorke_dimension: kaplan_yorke_dimension(&exponents),
        exponents,
        unit: time_base.unit().to_string(),
        per_revolution_unit: per_revolution.as_ref().map(|_| PER_REVOLUTION.to_string()),
        per_revolution,
        sum,
        convergence: run
            .acc
            .convergence_vectors()
            .into_iter()
            .map(|(t, mut l)| {
                l.truncate(active);
                (t, l)
            })
            .collect(),
        method: format!(
            "QR re-orthonormalisation (modified Gram–Schmidt, two passes) of the RK4 tangent \
             map of a flow: fixed step Δt = {h}, re-orthonormalised every {k} steps ({} time \
             units), {} transient + {} measured intervals; Jacobian: {jac_words}",
            k as f64 * h,
            settings.transient_intervals,
            settings.measured_intervals
        ),
        settings: *settings,
        step: Some(h),
        jacobian_evaluations: run.counts,
        max_stability_ratio: run.max_ratio,
        nonsmooth_handling: nonsmooth,
    })
}

/// The settings of a tangent-vector estimate in the form of [`LyapunovEstimate::settings`]:
/// the interval, counts and time base of `settings`, and an `initial_separation` of 1 (the
/// tangent vector is renormalised to unit length: the limit d₀ → 0 of the two-trajectory
/// method, in units of d₀).
fn tangent_vector_settings(settings: &QrSettings) -> BenettinSettings {
    BenettinSettings {
        renormalisation_interval: settings.reorthonormalisation_interval,
        initial_separation: 1.0,
        transient_intervals: settings.transient_intervals,
        measured_intervals: settings.measured_intervals,
        record_every: settings.record_every,
        time_base: settings.time_base,
        block_intervals: BenettinSettings::default().block_intervals,
        early_stop: None,
    }
}

/// The largest Lyapunov exponent of a smooth flow by one tangent vector (Benettin et al.
/// 1980): the variational equation `v′ = J(t, x) v` is integrated with the state by the
/// combined RK4 step of [`spectrum_flow`] (same state trajectory, same settings), from
/// `v = (1, …, 1)/√N`, and every `settings.reorthonormalisation_interval` steps `ln |v|` is
/// accumulated and `v` renormalised to unit length. `λ_max = Σ ln |v_k| / T`.
///
/// This is the `K = 1` case of the QR method: it needs a Jacobian (analytic, or the central
/// finite-difference fallback of [`JacobianSource`]) and assumes a smooth right-hand side, so
/// for the non-smooth rotor models use [`super::benettin_flow`]. It costs about half
/// the spectrum of a 3-state system. In the result, `settings.initial_separation` is 1 (the
/// unit tangent vector) and `integrator` reports the plain fixed step.
pub fn mle_flow<S, const N: usize>(
    sys: &S,
    t0: f64,
    x0: [f64; N],
    step: f64,
    settings: &QrSettings,
) -> Result<LyapunovEstimate, LyapunovError>
where
    S: DynamicalSystem<N>,
{
    let run = tangent_flow::<S, N, 1>(sys, t0, x0, step, settings, diagonal_vector::<N>())?;
    let h = step;
    let k = settings.reorthonormalisation_interval as u64;
    let (raw, _) = run.acc.finish();
    let time_base = settings.time_base;
    let (jac_words, nonsmooth) = jacobian_words(&run.counts, settings.jacobian);
    Ok(LyapunovEstimate {
        mle: raw[0],
        unit: time_base.unit().to_string(),
        per_revolution: time_base.per_revolution(raw[0]),
        per_revolution_unit: time_base
            .per_revolution(raw[0])
            .map(|_| PER_REVOLUTION.to_string()),
        convergence: run
            .acc
            .convergence
            .iter()
            .map(|(t, l)| (*t, l[0]))
            .collect(),
        // The block spread is a property of the two-trajectory estimator (used to classify
        // rotor responses); the tangent-vector estimate of a smooth reference system has none.
        standard_error: f64::NAN,
        blocks: 0,
        measured_intervals: settings.measured_intervals,
        method: format!(
            "tangent vector (variational equation integrated with the state by the combined \
             RK4 step): fixed step Δt = {h}, renormalised every {k} steps ({} time units), {} \
             transient + {} measured intervals; Jacobian: {jac_words}",
            k as f64 * h,
            settings.transient_intervals,
            settings.measured_intervals
        ),
        settings: tangent_vector_settings(settings),
        integrator: Some(IntegratorDiagnostics {
            step: h,
            mode: Rk4Mode::Plain { probe_interval: 0 },
            max_error_estimate: f64::NAN,
            max_substeps: 1,
            max_stability_ratio: run.max_ratio,
        }),
        nonsmooth_handling: nonsmooth,
    })
}

/// The kernel for maps: `K` tangent vectors multiplied by the map Jacobian at every iterate.
fn tangent_map<Mp, const N: usize, const K: usize>(
    map: &Mp,
    x0: [f64; N],
    settings: &QrSettings,
    mut y: Vectors<N, K>,
) -> Result<(Accumulator<K>, JacobianCounts), LyapunovError>
where
    Mp: DiscreteMap<N>,
{
    settings.validate()?;
    require_finite_state("initial", 0.0, &x0)?;
    let k = settings.reorthonormalisation_interval as u64;
    let total = settings.transient_intervals + settings.measured_intervals;
    let mut x = x0;
    let mut nx = [0.0; N];
    let mut ny = [[0.0; N]; K];
    let mut jac = [[0.0; N]; N];
    let mut r = [0.0; K];
    let mut counts = JacobianCounts::default();
    let mut acc = Accumulator::<K>::new(settings, k as f64);
    for n in 0..total {
        for _ in 0..k {
            map_jacobian(map, settings.jacobian, &x, &mut jac, &mut counts);
            apply(&jac, &y, &mut ny);
            y = ny;
            map.iterate(&x, &mut nx);
            x = nx;
        }
        let t_end = ((n + 1) * k) as f64;
        require_finite_state("reference", t_end, &x)?;
        orthonormalise(&mut y, &mut r).map_err(|(column, norm)| {
            LyapunovError::TangentDegenerate {
                t: t_end,
                column,
                norm,
            }
        })?;
        if n >= settings.transient_intervals {
            acc.add(n - settings.transient_intervals + 1, &r);
        }
    }
    Ok((acc, counts))
}

/// Lyapunov spectrum of a map by QR re-orthonormalisation of products of the map Jacobian
/// (per iteration; `settings.time_base` is ignored).
///
/// The Jacobian is evaluated at every iterate before the iteration; every
/// `settings.reorthonormalisation_interval` iterations the frame is re-orthonormalised.
pub fn spectrum_map<Mp, const N: usize>(
    map: &Mp,
    x0: [f64; N],
    settings: &QrSettings,
) -> Result<LyapunovSpectrum, LyapunovError>
where
    Mp: DiscreteMap<N>,
{
    let (acc, counts) = tangent_map::<Mp, N, N>(map, x0, settings, identity::<N>())?;
    let k = settings.reorthonormalisation_interval as u64;
    let (raw, sum) = acc.finish();
    let exponents = descending(&raw);
    let (jac_words, nonsmooth) = jacobian_words(&counts, settings.jacobian);
    Ok(LyapunovSpectrum {
        kaplan_yorke_dimension: kaplan_yorke_dimension(&exponents),
        exponents,
        unit: PER_ITERATION.to_string(),
        per_revolution: None,
        per_revolution_unit: None,
        sum,
        convergence: acc.convergence_vectors(),
        method: format!(
            "QR re-orthonormalisation (modified Gram–Schmidt, two passes) of products of the map \
             Jacobian: re-orthonormalised every {k} iterations, {} transient + {} measured \
             intervals; Jacobian: {jac_words}",
            settings.transient_intervals, settings.measured_intervals
        ),
        settings: *settings,
        step: None,
        jacobian_evaluations: counts,
        max_stability_ratio: f64::NAN,
        nonsmooth_handling: nonsmooth,
    })
}

/// The largest Lyapunov exponent of a map by one tangent vector multiplied by the map
/// Jacobian (per iteration; the `K = 1` case of [`spectrum_map`], from `v = (1, …, 1)/√N`,
/// renormalised every `settings.reorthonormalisation_interval` iterations).
/// `settings.initial_separation` of the result is 1 (the unit tangent vector).
pub fn mle_map<Mp, const N: usize>(
    map: &Mp,
    x0: [f64; N],
    settings: &QrSettings,
) -> Result<LyapunovEstimate, LyapunovError>
where
    Mp: DiscreteMap<N>,
{
    let (acc, counts) = tangent_map::<Mp, N, 1>(map, x0, settings, diagonal_vector::<N>())?;
    let k = settings.reorthonormalisation_interval as u64;
    let (raw, _) = acc.finish();
    let (jac_words, nonsmooth) = jacobian_words(&counts, settings.jacobian);
    Ok(LyapunovEstimate {
        mle: raw[0],
        unit: PER_ITERATION.to_string(),
        per_revolution: None,
        per_revolution_unit: None,
        convergence: acc.convergence.iter().map(|(t, l)| (*t, l[0])).collect(),
        standard_error: f64::NAN,
        blocks: 0,
        measured_intervals: settings.measured_intervals,
        method: format!(
            "tangent vector multiplied by the map Jacobian: renormalised every {k} iterations, \
             {} transient + {} measured intervals; Jacobian: {jac_words}",
            settings.transient_intervals, settings.measured_intervals
        ),
        settings: tangent_vector_settings(settings),
        integrator: None,
        nonsmooth_handling: nonsmooth,
    })
}
