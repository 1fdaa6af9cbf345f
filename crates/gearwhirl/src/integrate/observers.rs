//! Observers passed to integration loops: recorders, stroboscopic samplers and guards.
//!
//! Observers are composable: a tuple `(A, B)` or `(A, B, C)` of observers is an observer that
//! calls each in turn and stops at the first `Break`. They allocate only when they store a
//! sample (and [`Recorder::with_capacity`] / [`Stroboscopic::with_capacity`] reserve up front).

use super::{Observer, StopReason};
use crate::system::{DynamicalSystem, StateFault};
use std::ops::ControlFlow;

/// Records selected state components at every `every`-th output step from `start` on.
#[derive(Debug, Clone)]
pub struct Recorder {
    /// First output-step index recorded.
    pub start: u64,
    /// Decimation: record every this many steps (≥ 1).
    pub every: u64,
    /// Recorded component indices.
    pub components: Vec<usize>,
    /// Times of the recorded samples.
    pub times: Vec<f64>,
    /// Row-major samples: `components.len()` values per recorded time.
    pub data: Vec<f64>,
}

impl Recorder {
    /// A recorder of `components` from step `start`, every `every` steps, with room for
    /// `capacity` samples.
    pub fn with_capacity(start: u64, every: u64, components: Vec<usize>, capacity: usize) -> Self {
        let width = components.len();
        Recorder {
            start,
            every: every.max(1),
            components,
            times: Vec::with_capacity(capacity),
            data: Vec::with_capacity(capacity * width),
        }
    }

    /// Number of recorded samples.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// `true` when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// The recorded series of the `k`-th selected component.
    pub fn column(&self, k: usize) -> Vec<f64> {
        let w = self.components.len();
        self.data.iter().skip(k).step_by(w).copied().collect()
    }
}

impl<const N: usize> Observer<N> for Recorder {
    #[inline]
    fn observe(&mut self, n: u64, t: f64, x: &[f64; N]) -> ControlFlow<StopReason> {
        if n >= self.start && (n - self.start).is_multiple_of(self.every) {
            self.times.push(t);
            for &c in &self.components {
                self.data.push(x[c]);
            }
        }
        ControlFlow::Continue(())
    }
}

/// Samples the state once per forcing period: at output steps `start + k·steps_per_period`.
///
/// With a fixed output grid whose step divides the forcing period this is an exact
/// stroboscopic (once-per-revolution) Poincaré section.
#[derive(Debug, Clone)]
pub struct Stroboscopic<const N: usize> {
    /// Output steps per forcing period.
    pub steps_per_period: u64,
    /// First output step sampled.
    pub start: u64,
    /// Times of the section points.
    pub times: Vec<f64>,
    /// Full states at the section.
    pub points: Vec<[f64; N]>,
}

impl<const N: usize> Stroboscopic<N> {
    /// A sampler with room for `capacity` points.
    pub fn with_capacity(steps_per_period: u64, start: u64, capacity: usize) -> Self {
        Stroboscopic {
            steps_per_period: steps_per_period.max(1),
            start,
            times: Vec::with_capacity(capacity),
            points: Vec::with_capacity(capacity),
        }
    }

    /// Component `i` of every section point.
    pub fn component(&self, i: usize) -> Vec<f64> {
        self.points.iter().map(|p| p[i]).collect()
    }
}

impl<const N: usize> Observer<N> for Stroboscopic<N> {
    #[inline]
    fn observe(&mut self, n: u64, t: f64, x: &[f64; N]) -> ControlFlow<StopReason> {
        if n >= self.start && (n - self.start).is_multiple_of(self.steps_per_period) {
            self.times.push(t);
            self.points.push(*x);
        }
        ControlFlow::Continue(())
    }
}

/// Stops the run when a component is NaN or infinite, or beyond `bound` in absolute value.
#[derive(Debug, Clone, Copy)]
pub struct DivergenceGuard {
    /// Largest admissible |x_i|.
    pub bound: f64,
}

impl<const N: usize> Observer<N> for DivergenceGuard {
    #[inline]
    fn observe(&mut self, _n: u64, _t: f64, x: &[f64; N]) -> ControlFlow<StopReason> {
        // Fast path: admits exactly the states the scan below admits.
        if crate::system::finite_and_within(x, self.bound) {
            return ControlFlow::Continue(());
        }
        for (index, &v) in x.iter().enumerate() {
            if !v.is_finite() {
                return ControlFlow::Break(StopReason::Fault(StateFault::NonFinite { index }));
            }
            if v.abs() > self.bound {
                return ControlFlow::Break(StopReason::Fault(StateFault::BeyondBound {
                    index,
                    value: v,
                    bound: self.bound,
                }));
            }
        }
        ControlFlow::Continue(())
    }
}

/// Runs `inner` at the first output step and then every `stride` steps only: for checks whose
/// condition, once true, stays true (a state beyond the divergence bound), so checking less
/// often only delays the report by fewer than `stride` steps. The per-step work is a counter.
#[derive(Debug, Clone, Copy)]
pub struct Every<O> {
    /// Steps between checks (≥ 1).
    pub stride: u32,
    /// Steps left before the next check.
    countdown: u32,
    /// The observer run at the checked steps.
    pub inner: O,
}

impl<O> Every<O> {
    /// `inner` at the first step and every `stride` steps after it.
    pub fn new(stride: u32, inner: O) -> Self {
        Every {
            stride: stride.max(1),
            countdown: 0,
            inner,
        }
    }
}

impl<const N: usize, O: Observer<N>> Observer<N> for Every<O> {
    #[inline(always)]
    fn observe(&mut self, n: u64, t: f64, x: &[f64; N]) -> ControlFlow<StopReason> {
        if self.countdown == 0 {
            self.countdown = self.stride - 1;
            self.inner.observe(n, t, x)
        } else {
            self.countdown -= 1;
            ControlFlow::Continue(())
        }
    }
}

/// Stops the run when the model's per-step check fails ([`DynamicalSystem::check_step`], for
/// example a film thickness ≤ 0); pair it with a [`ModelGuard`] run less often. When the model
/// [explains faults](DynamicalSystem::explains_faults) the guard keeps the last admissible state
/// and hands it to [`DynamicalSystem::explain_fault`] at a failure.
pub struct StepGuard<'a, S, const N: usize> {
    system: &'a S,
    keep: bool,
    last: Option<(f64, [f64; N])>,
}

impl<'a, S: DynamicalSystem<N>, const N: usize> StepGuard<'a, S, N> {
    /// The guard of `system`.
    pub fn new(system: &'a S) -> Self {
        StepGuard {
            system,
            keep: system.explains_faults(),
            last: None,
        }
    }
}

impl<S: DynamicalSystem<N>, const N: usize> Observer<N> for StepGuard<'_, S, N> {
    #[inline]
    fn observe(&mut self, _n: u64, t: f64, x: &[f64; N]) -> ControlFlow<StopReason> {
        match self.system.check_step(x) {
            Ok(()) => {
                if self.keep {
                    self.last = Some((t, *x));
                }
                ControlFlow::Continue(())
            }
            Err(f) => {
                let f = match &self.last {
                    Some((t0, x0)) => self.system.explain_fault(*t0, x0, t - t0, f),
                    None => f,
                };
                ControlFlow::Break(StopReason::Fault(f))
            }
        }
    }
}

/// Stops the run when the model reports an inadmissible state
/// ([`DynamicalSystem::check_state`], for example a film thickness ≤ 0).
pub struct ModelGuard<'a, S> {
    /// The model whose admissibility check is applied.
    pub system: &'a S,
}

impl<S: DynamicalSystem<N>, const N: usize> Observer<N> for ModelGuard<'_, S> {
    #[inline]
    fn observe(&mut self, _n: u64, _t: f64, x: &[f64; N]) -> ControlFlow<StopReason> {
        match self.system.check_state(x) {
            Ok(()) => ControlFlow::Continue(()),
            Err(f) => ControlFlow::Break(StopReason::Fault(f)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The guard's fast path admits exactly what its scan admits: with a finite bound and with
    /// an infinite one (the Lyapunov estimators' choice), NaN, +∞ and −∞ are non-finite faults
    /// at their index, a value beyond a finite bound is a bound fault, and a state with every
    /// |v| ≤ bound passes.
    #[test]
    fn divergence_guard_catches_non_finite_and_out_of_bound_components() {
        for bound in [10.0, f64::INFINITY] {
            let mut g = DivergenceGuard { bound };
            assert_eq!(
                g.observe(0, 0.0, &[1.0, -10.0, 0.0]),
                ControlFlow::Continue(())
            );
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert_eq!(
                    g.observe(0, 0.0, &[1.0, bad, 0.0]),
                    ControlFlow::Break(StopReason::Fault(StateFault::NonFinite { index: 1 })),
                    "{bad} with bound {bound}"
                );
            }
        }
        let mut g = DivergenceGuard { bound: 10.0 };
        assert_eq!(
            g.observe(0, 0.0, &[1.0, 0.0, -10.5]),
            ControlFlow::Break(StopReason::Fault(StateFault::BeyondBound {
                index: 2,
                value: -10.5,
                bound: 10.0
            }))
        );
    }
}
