//! The full spectrum by QR re-orthonormalisation of the tangent dynamics (Shimada &
//! Nagashima, Prog. Theor. Phys. 61 (1979) 1605; Benettin et al., Meccanica 15 (1980) 9).

use super::jacobian::{flow_jacobian, map_jacobian};
use super::{
    descending, kaplan_yorke_dimension, require_finite_state, JacobianCounts, JacobianSource,
    LyapunovError, LyapunovSpectrum, QrSettings, NONSMOOTH_ANALYTIC_JACOBIAN,
    NONSMOOTH_PIECEWISE_JACOBIAN, PER_ITERATION, PER_REVOLUTION,
};
use crate::integrate::rk4::RK4_REAL_STABILITY_LIMIT;
use crate::integrate::RunStatus;
use crate::system::{DiscreteMap, DynamicalSystem};

/// Tangent vectors stored as rows: `y[k]` is the `k`-th vector.
type Frame<const N: usize> = [[f64; N]; N];

fn identity<const N: usize>() -> Frame<N> {
    let mut y = [[0.0; N]; N];
    for (k, row) in y.iter_mut().enumerate() {
        row[k] = 1.0;
    }
    y
}

/// `out[k] = J · y[k]` for every tangent vector.
#[inline(always)]
fn apply<const N: usize>(jac: &[[f64; N]; N], y: &Frame<N>, out: &mut Frame<N>) {
    for k in 0..N {
        for i in 0..N {
            let mut s = 0.0;
            for j in 0..N {
                s += jac[i][j] * y[k][j];
            }
            out[k][i] = s;
        }
    }
}

/// One stage of the combined step: `kx = f(t, x)`, `ky = J(t, x)·y`.
#[inline(always)]
fn stage<S: DynamicalSystem<N>, const N: usize>(
    sys: &S,
    source: JacobianSource,
    t: f64,
    u: &S::Inputs,
    x: &[f64; N],
    y: &Frame<N>,
    kx: &mut [f64; N],
    ky: &mut Frame<N>,
    jac: &mut [[f64; N]; N],
    counts: &mut JacobianCounts,
) {
    sys.rhs_with(t, u, x, kx);
    flow_jacobian(sys, source, t, u, x, jac, counts);
    apply(jac, y, ky);
}

/// One classical RK4 step of the state together with the variational equations
/// `Y′ = J(t, x) Y`, the inputs at `t`, `t + h/2`, `t + h` given. The tangent part is the
/// exact derivative of the RK4 map of the state (the Jacobian is taken at the stage states).
#[inline(always)]
fn tangent_rk4_step<S: DynamicalSystem<N>, const N: usize>(
    sys: &S,
    source: JacobianSource,
    t: f64,
    h: f64,
    u: [&S::Inputs; 3],
    x: &mut [f64; N],
    y: &mut Frame<N>,
    counts: &mut JacobianCounts,
) {
    let hh = 0.5 * h;
    let mut jac = [[0.0; N]; N];
    let mut kx = [0.0; N];
    let mut ky = [[0.0; N]; N];
    let mut xt = [0.0; N];
    let mut yt = [[0.0; N]; N];
    stage(
        sys, source, t, u[0], x, y, &mut kx, &mut ky, &mut jac, counts,
    );
    let mut ax = kx;
    let mut ay = ky;
    // Stages 2 and 3 at the midpoint (weights 2), stage 4 at the end (weight 1).
    for (c, tc, uc, w) in [
        (hh, t + hh, u[1], 2.0),
        (hh, t + hh, u[1], 2.0),
        (h, t + h, u[2], 1.0),
    ] {
        for i in 0..N {
            xt[i] = x[i] + c * kx[i];
        }
        for k in 0..N {
            for i in 0..N {
                yt[k][i] = y[k][i] + c * ky[k][i];
            }
        }
        stage(
            sys, source, tc, uc, &xt, &yt, &mut kx, &mut ky, &mut jac, counts,
        );
        for i in 0..N {
            ax[i] += w * kx[i];
        }
        for k in 0..N {
            for i in 0..N {
                ay[k][i] += w * ky[k][i];
            }
        }
    }
    let h6 = h / 6.0;
    for i in 0..N {
        x[i] += h6 * ax[i];
    }
    for k in 0..N {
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

/// Modified Gram–Schmidt with one re-orthogonalisation pass ("twice is enough", Giraud et
/// al. 2005), so the frame stays orthonormal to rounding even when the vectors have grown
/// apart by many orders of magnitude. Writes the diagonal of R into `r`; fails with the
/// column and its norm when a vector is zero or not finite.
fn orthonormalise<const N: usize>(y: &mut Frame<N>, r: &mut [f64; N]) -> Result<(), (usize, f64)> {
    for k in 0..N {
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

/// Accumulates `ln Rₖₖ` and the convergence record over the measured intervals.
struct Accumulator<const N: usize> {
    sum_log: [f64; N],
    measured: u64,
    record_every: u64,
    interval_time: f64,
    convergence: Vec<(f64, Vec<f64>)>,
}

impl<const N: usize> Accumulator<N> {
    fn new(settings: &QrSettings, interval_time: f64) -> Self {
        let cap = (settings.measured_intervals / settings.record_every + 1).min(1 << 16) as usize;
        Accumulator {
            sum_log: [0.0; N],
            measured: settings.measured_intervals,
            record_every: settings.record_every,
            interval_time,
            convergence: Vec::with_capacity(cap),
        }
    }

    /// Adds the `m`-th measured interval (1-based).
    #[inline]
    fn add(&mut self, m: u64, r: &[f64; N]) {
        for i in 0..N {
            self.sum_log[i] += r[i].ln();
        }
        if m.is_multiple_of(self.record_every) || m == self.measured {
            let time = m as f64 * self.interval_time;
            self.convergence
                .push((time, self.sum_log.iter().map(|s| s / time).collect()));
        }
    }

    /// Exponents in Gram–Schmidt order and their sum.
    fn finish(&self) -> (Vec<f64>, f64) {
        let time = self.measured as f64 * self.interval_time;
        let raw: Vec<f64> = self.sum_log.iter().map(|s| s / time).collect();
        // The sum from the summed logarithms, so that it is ln|det| / T to rounding.
        let sum = self.sum_log.iter().sum::<f64>() / time;
        (raw, sum)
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

/// Lyapunov spectrum of a flow by QR re-orthonormalisation of the tangent dynamics.
///
/// The state starts at `x0` (time `t0`) and the tangent frame at the identity. Both are
/// advanced by a combined fixed-step classical RK4 step of size `step` (the inputs are
/// evaluated at `t`, `t + h/2`, `t + h` of every step, on an exact clock `t0 + n·h`; there is
/// no sub-stepping, so for a stiff model choose `step` below RK4's stability limit — the
/// result reports the largest stiffness ratio seen). Every
/// `settings.reorthonormalisation_interval` steps the state is checked (finite,
/// [`DynamicalSystem::check_state`]) and the frame re-orthonormalised. Nothing is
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
    settings.validate()?;
    super::require_positive("step", step)?;
    super::require_finite("t0", t0)?;
    require_finite_state("initial", t0, &x0)?;
    let h = step;
    let k = settings.reorthonormalisation_interval as u64;
    let total = settings.transient_intervals + settings.measured_intervals;
    let mut x = x0;
    let mut y = identity::<N>();
    let mut r = [0.0; N];
    let mut counts = JacobianCounts::default();
    let mut acc = Accumulator::<N>::new(settings, k as f64 * h);
    let mut max_ratio = f64::NAN;
    let mut u0 = sys.inputs(t0);
    for n in 0..total {
        for s in 0..k {
            let idx = n * k + s;
            let t = t0 + idx as f64 * h;
            let t1 = t0 + (idx + 1) as f64 * h;
            let hs = t1 - t;
            let u1 = sys.inputs(t + 0.5 * hs);
            let u2 = sys.inputs(t1);
            tangent_rk4_step(
                sys,
                settings.jacobian,
                t,
                hs,
                [&u0, &u1, &u2],
                &mut x,
                &mut y,
                &mut counts,
            );
            u0 = u2;
        }
        let t_end = t0 + ((n + 1) * k) as f64 * h;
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
    let (raw, sum) = acc.finish();
    let exponents = descending(&raw);
    let time_base = settings.time_base;
    // All `Some` for the spin-angle time base, all `None` otherwise.
    let per_revolution: Option<Vec<f64>> = exponents
        .iter()
        .map(|&l| time_base.per_revolution(l))
        .collect();
    let (jac_words, nonsmooth) = jacobian_words(&counts, settings.jacobian);
    Ok(LyapunovSpectrum {
        kaplan_yorke_dimension: kaplan_yorke_dimension(&exponents),
        exponents,
        unit: time_base.unit().to_string(),
        per_revolution_unit: per_revolution.as_ref().map(|_| PER_REVOLUTION.to_string()),
        per_revolution,
        sum,
        convergence: acc.convergence,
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
        jacobian_evaluations: counts,
        max_stability_ratio: max_ratio,
        nonsmooth_handling: nonsmooth,
    })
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
    settings.validate()?;
    require_finite_state("initial", 0.0, &x0)?;
    let k = settings.reorthonormalisation_interval as u64;
    let total = settings.transient_intervals + settings.measured_intervals;
    let mut x = x0;
    let mut nx = [0.0; N];
    let mut y = identity::<N>();
    let mut ny = [[0.0; N]; N];
    let mut jac = [[0.0; N]; N];
    let mut r = [0.0; N];
    let mut counts = JacobianCounts::default();
    let mut acc = Accumulator::<N>::new(settings, k as f64);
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
        convergence: acc.convergence,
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
