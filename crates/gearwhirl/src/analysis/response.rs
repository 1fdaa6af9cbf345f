//! Steady-response runs of a rotor model: transient, then a recorded window with its
//! stroboscopic (once-per-revolution) Poincaré section and, optionally, the time series.

use crate::integrate::observers::{
    DivergenceGuard, Every, ModelGuard, Recorder, StepGuard, Stroboscopic,
};
use crate::integrate::rk4::{integrate_grid, Rk4Config, Rk4Mode, Rk4Report};
use crate::integrate::RunStatus;
use crate::system::DynamicalSystem;
use std::f64::consts::TAU;

/// How a rotor response is integrated and recorded. Defaults follow the seed paper:
/// Δτ = π/300 (600 steps per revolution), 800 revolutions discarded, 60 000 samples (100
/// revolutions) recorded, with automatic sub-steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResponseSettings {
    /// Output steps per revolution (Δτ = 2π / this).
    pub steps_per_revolution: u32,
    /// Revolutions discarded as transient.
    pub transient_revolutions: u32,
    /// Revolutions recorded after the transient.
    pub recorded_revolutions: u32,
    /// Plain or sub-stepped RK4.
    pub mode: Rk4Mode,
    /// Record the full time series (every `record_every` output steps) of the window.
    pub record_series: bool,
    /// Decimation of the recorded series.
    pub record_every: u32,
    /// Divergence bound on |state| (units of C).
    pub divergence_bound: f64,
}

impl Default for ResponseSettings {
    fn default() -> Self {
        ResponseSettings {
            steps_per_revolution: 600,
            transient_revolutions: 800,
            recorded_revolutions: 100,
            mode: Rk4Mode::default(),
            record_series: false,
            record_every: 1,
            divergence_bound: 1.0e3,
        }
    }
}

impl ResponseSettings {
    /// The output step Δτ = 2π / steps_per_revolution.
    pub fn step(&self) -> f64 {
        TAU / self.steps_per_revolution as f64
    }

    /// Total output steps (transient + recorded).
    pub fn total_steps(&self) -> u64 {
        (self.transient_revolutions as u64 + self.recorded_revolutions as u64)
            * self.steps_per_revolution as u64
    }
}

/// What a response run produced.
#[derive(Debug, Clone)]
pub struct Response<const N: usize> {
    /// How the run ended, and the integrator's diagnostics.
    pub report: Rk4Report<N>,
    /// Stroboscopic section points: full states at τ = 2πn for the recorded revolutions
    /// n = transient + 1 … transient + recorded.
    pub section: Stroboscopic<N>,
    /// The recorded time series (all states), when asked for.
    pub series: Option<Recorder>,
    /// Wall time of the integration \[s\].
    pub wall_seconds: f64,
}

impl<const N: usize> Response<N> {
    /// The run's status.
    pub fn status(&self) -> &RunStatus {
        &self.report.status
    }
}

/// Output steps between two checks of the divergence bound in [`run_response`]: a state that
/// crossed `divergence_bound` is reported at most this many steps (16 steps = 0.17 rad at
/// 600 steps per revolution) after the crossing; so are the model's full admissibility check
/// ([`DynamicalSystem::check_state`]) and non-finite states. Its per-step check
/// ([`DynamicalSystem::check_step`], the film-rupture test for the rotor models) runs every
/// step, so film rupture is reported at the step it occurs.
pub const DIVERGENCE_CHECK_STRIDE: u32 = 16;

/// Integrates `sys` from `x0` at τ = 0 with `settings`, recording the section (and series).
pub fn run_response<S, const N: usize>(
    sys: &S,
    x0: [f64; N],
    settings: &ResponseSettings,
) -> Response<N>
where
    S: DynamicalSystem<N>,
{
    let spr = settings.steps_per_revolution as u64;
    let start = settings.transient_revolutions as u64 * spr;
    let rec = settings.recorded_revolutions as usize;
    // Section points at the end of each recorded revolution: n = start + k·spr, k = 1..=rec.
    let mut section = Stroboscopic::with_capacity(spr, start + spr, rec);
    let cfg = Rk4Config {
        step: settings.step(),
        mode: settings.mode,
    };
    let clock = std::time::Instant::now();
    // The model's per-step check (film rupture) runs every step; its full admissibility check
    // and the divergence bound (conditions that persist once reached) every
    // [`DIVERGENCE_CHECK_STRIDE`] steps.
    let mut guard = (
        StepGuard::new(sys),
        Every::new(
            DIVERGENCE_CHECK_STRIDE,
            (
                DivergenceGuard {
                    bound: settings.divergence_bound,
                },
                ModelGuard { system: sys },
            ),
        ),
    );
    let (report, series) = if settings.record_series {
        let every = settings.record_every.max(1) as u64;
        let cap = (rec as u64 * spr / every + 1) as usize;
        let mut recorder = Recorder::with_capacity(start + every, every, (0..N).collect(), cap);
        let r = integrate_grid(
            sys,
            0.0,
            x0,
            settings.total_steps(),
            &cfg,
            &mut (&mut guard, &mut section, &mut recorder),
        );
        (r, Some(recorder))
    } else {
        let r = integrate_grid(
            sys,
            0.0,
            x0,
            settings.total_steps(),
            &cfg,
            &mut (&mut guard, &mut section),
        );
        (r, None)
    };
    Response {
        report,
        section,
        series,
        wall_seconds: clock.elapsed().as_secs_f64(),
    }
}
