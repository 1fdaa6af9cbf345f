//! One operating point of the backlash gear pair under Newmark, with the tooth-contact and
//! response statistics of spec §8, and frequency–amplitude sweeps with continuation.

use crate::error::{require_count_at_least, require_in_left_open, require_positive, InputError};
use crate::integrate::newmark::{newmark_run, NewmarkConfig, NewmarkObserver, NewmarkStatus};
use crate::model::backlash_gear_pair::equilibrium::{quasistatic_equilibrium, EquilibriumSettings};
use crate::model::backlash_gear_pair::mesh::ContactState;
use crate::model::backlash_gear_pair::{BacklashGearPair, GearPairInputs, DOF, XG, XP, YG, YP};
use crate::second_order::SecondOrderSystem;
use serde::Serialize;
use std::ops::ControlFlow;

/// Settings of one dynamic run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    /// Newmark steps per mesh period (Δt = T_m / this).
    pub steps_per_mesh_period: u32,
    /// Simulated time per point \[s\] (rounded up to whole mesh periods).
    pub duration_s: f64,
    /// Fraction of the run (its end) over which statistics are taken, in (0, 1].
    pub statistics_fraction: f64,
    /// The Newmark settings; `step` is overwritten from the mesh period.
    pub newmark: NewmarkConfig<DOF>,
    /// Keep one section sample per mesh period over the statistics window.
    pub keep_section: bool,
    /// Keep the time series over the statistics window every `series_every` steps (0: none).
    pub series_every: u32,
}

impl RunSettings {
    /// The spec's defaults: 100 steps per mesh period, 0.03 s, statistics over the last 40 %,
    /// average acceleration with full Newton, tolerances 1e-11 m and 2e-10 rad (spec §7).
    pub fn spec_default() -> Self {
        RunSettings {
            steps_per_mesh_period: 100,
            duration_s: 0.03,
            statistics_fraction: 0.4,
            newmark: NewmarkConfig::average_acceleration(1.0, newmark_tolerances(1e-11, 2e-10)),
            keep_section: true,
            series_every: 0,
        }
    }

    /// Checks the settings (`field` prefix for the error, e.g. `newmark`).
    pub fn validate(&self, prefix: &str) -> Result<(), InputError> {
        require_count_at_least(
            format_args!("{prefix}.steps_per_mesh_period"),
            self.steps_per_mesh_period,
            4,
        )?;
        // Upper bounds keep one run's time and memory bounded ([`crate::limits`]).
        crate::error::require_count_in(
            format_args!("{prefix}.steps_per_mesh_period"),
            self.steps_per_mesh_period,
            4,
            crate::limits::MAX_STEPS_PER_MESH_PERIOD,
        )?;
        require_positive(format_args!("{prefix}.duration_s"), self.duration_s)?;
        crate::error::require_positive_at_most(
            format_args!("{prefix}.duration_s"),
            self.duration_s,
            crate::limits::MAX_DURATION_S,
        )?;
        require_in_left_open(
            format_args!("{prefix}.statistics_fraction"),
            self.statistics_fraction,
            0.0,
            1.0,
        )
    }
}

/// Per-DOF Newmark increment tolerances: `tol_m` on translations, `tol_rad` on rotations.
pub fn newmark_tolerances(tol_m: f64, tol_rad: f64) -> [f64; DOF] {
    [tol_m, tol_m, tol_rad, tol_m, tol_m, tol_rad]
}

/// Where a run starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// The quasistatic equilibrium (velocities zero), spec §7.
    Equilibrium,
    /// A given state (continuation from a previous point's end).
    State {
        /// Coordinates \[m, rad\].
        q: [f64; DOF],
        /// Velocities \[m/s, rad/s\].
        v: [f64; DOF],
    },
}

/// Statistics of one run over its statistics window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunStatistics {
    /// Samples (Newmark steps) in the window.
    pub samples: u64,
    /// Peak-to-peak of the dynamic transmission error δ_d (drive-line deflection) \[m\].
    pub dte_pp_m: f64,
    /// RMS of δ_d about its mean \[m\].
    pub dte_rms_m: f64,
    /// Mean of δ_d \[m\].
    pub dte_mean_m: f64,
    /// Peak-to-peak of x_p, y_p, x_g, y_g \[m\].
    pub journal_pp_m: [f64; 4],
    /// Largest eccentricity ratio of the pinion and the gear journal.
    pub max_eccentricity: [f64; 2],
    /// Time fractions of drive contact, separation, back contact and wedging.
    pub drive_fraction: f64,
    /// Separation (0, 0).
    pub separation_fraction: f64,
    /// Back-side contact (0, 1).
    pub back_contact_fraction: f64,
    /// Wedging (1, 1).
    pub wedging_fraction: f64,
    /// Smallest effective backlash b_eff \[m\].
    pub min_effective_backlash_m: f64,
    /// Largest effective backlash \[m\].
    pub max_effective_backlash_m: f64,
    /// Largest and smallest dynamic mesh force F_dyn = f_d + f_b \[N\].
    pub max_mesh_force_n: f64,
    /// Smallest dynamic mesh force \[N\].
    pub min_mesh_force_n: f64,
    /// Dynamic factor max|F_dyn| / F_st.
    pub dynamic_factor: f64,
}

/// The outcome of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct PointRun {
    /// How the Newmark run ended.
    pub status: NewmarkStatus,
    /// Statistics over the window (meaningful only when `status.is_ok()`).
    pub statistics: RunStatistics,
    /// The final coordinates and velocities.
    pub end: ([f64; DOF], [f64; DOF]),
    /// The start time and state (after the equilibrium solve, if asked).
    pub start: ([f64; DOF], [f64; DOF]),
    /// One sample per mesh period over the window: [q, q̇] (empty unless asked).
    pub section: Vec<[f64; 2 * DOF]>,
    /// Times and [q, q̇] over the window every `series_every` steps (empty unless asked).
    pub series: Vec<(f64, [f64; 2 * DOF])>,
    /// Newmark steps and Newton iterations.
    pub steps: u64,
    /// Total Newton iterations.
    pub newton_iterations: u64,
    /// The step Δt \[s\].
    pub step_s: f64,
}

struct Stats<'a> {
    model: &'a BacklashGearPair,
    first: u64,
    section_every: u64,
    keep_section: bool,
    series_every: u64,
    n: u64,
    sum: f64,
    sum2: f64,
    dte: (f64, f64),
    journal: [(f64, f64); 4],
    ecc: [f64; 2],
    counts: [u64; 4],
    beff: (f64, f64),
    force: (f64, f64),
    section: Vec<[f64; 2 * DOF]>,
    series: Vec<(f64, [f64; 2 * DOF])>,
}

fn stack(q: &[f64; DOF], v: &[f64; DOF]) -> [f64; 2 * DOF] {
    let mut x = [0.0; 2 * DOF];
    x[..DOF].copy_from_slice(q);
    x[DOF..].copy_from_slice(v);
    x
}

impl NewmarkObserver<DOF, GearPairInputs> for Stats<'_> {
    fn observe(
        &mut self,
        n: u64,
        t: f64,
        q: &[f64; DOF],
        v: &[f64; DOF],
        a: &[f64; DOF],
    ) -> ControlFlow<()> {
        let inputs = self.model.inputs(t);
        self.observe_with(n, t, &inputs, q, v, a)
    }

    /// The mesh state from the step's inputs (stiffnesses, transmission error), which Newmark
    /// already has, rather than recomputing them at `t`.
    fn observe_with(
        &mut self,
        n: u64,
        t: f64,
        inputs: &GearPairInputs,
        q: &[f64; DOF],
        v: &[f64; DOF],
        _a: &[f64; DOF],
    ) -> ControlFlow<()> {
        if n < self.first {
            return ControlFlow::Continue(());
        }
        let k = n - self.first;
        if self.keep_section && k.is_multiple_of(self.section_every) {
            self.section.push(stack(q, v));
        }
        if self.series_every > 0 && k.is_multiple_of(self.series_every) {
            self.series.push((t, stack(q, v)));
        }
        let m = self.model.mesh_state_with(inputs, q, v);
        let d = m.drive_deflection_m;
        self.n += 1;
        self.sum += d;
        self.sum2 += d * d;
        self.dte = (self.dte.0.min(d), self.dte.1.max(d));
        for (j, &i) in [XP, YP, XG, YG].iter().enumerate() {
            self.journal[j] = (self.journal[j].0.min(q[i]), self.journal[j].1.max(q[i]));
        }
        let (ep, eg) = self.model.eccentricities(q);
        self.ecc = [self.ecc[0].max(ep), self.ecc[1].max(eg)];
        let s = match m.state {
            ContactState::Drive => 0,
            ContactState::Separated => 1,
            ContactState::Back => 2,
            ContactState::Wedged => 3,
        };
        self.counts[s] += 1;
        let b = m.effective_backlash_m;
        self.beff = (self.beff.0.min(b), self.beff.1.max(b));
        let f = m.dynamic_force_n;
        self.force = (self.force.0.min(f), self.force.1.max(f));
        ControlFlow::Continue(())
    }
}

/// Runs `model` from `start` for `settings.duration_s` (whole mesh periods) and collects the
/// statistics over the last `statistics_fraction` of it.
///
/// # Errors
/// Invalid settings, or an equilibrium start that has no quasistatic solution (the message
/// names the reason).
pub fn run_point(
    model: &BacklashGearPair,
    start: Start,
    settings: &RunSettings,
) -> Result<PointRun, InputError> {
    settings.validate("newmark")?;
    let tm = model.mesh_period();
    let dt = tm / settings.steps_per_mesh_period as f64;
    let periods = (settings.duration_s / tm).ceil().max(1.0) as u64;
    let steps = periods * settings.steps_per_mesh_period as u64;
    let stat_periods =
        ((periods as f64 * settings.statistics_fraction).round() as u64).clamp(1, periods);
    let first = (periods - stat_periods) * settings.steps_per_mesh_period as u64;
    let (q0, v0) = match start {
        Start::Equilibrium => {
            let e = quasistatic_equilibrium(model, None, &EquilibriumSettings::default())
                .map_err(|e| InputError::invalid("equilibrium", e.to_string()))?;
            (e.q, [0.0; DOF])
        }
        Start::State { q, v } => (q, v),
    };
    let mut cfg = settings.newmark;
    cfg.step = dt;
    let window = (steps - first + 1) as usize;
    let mut obs = Stats {
        model,
        first,
        section_every: settings.steps_per_mesh_period as u64,
        keep_section: settings.keep_section,
        series_every: settings.series_every as u64,
        n: 0,
        sum: 0.0,
        sum2: 0.0,
        dte: (f64::INFINITY, f64::NEG_INFINITY),
        journal: [(f64::INFINITY, f64::NEG_INFINITY); 4],
        ecc: [0.0; 2],
        counts: [0; 4],
        beff: (f64::INFINITY, f64::NEG_INFINITY),
        force: (f64::INFINITY, f64::NEG_INFINITY),
        section: Vec::with_capacity(if settings.keep_section {
            stat_periods as usize + 1
        } else {
            0
        }),
        series: Vec::with_capacity(if settings.series_every > 0 {
            window / settings.series_every as usize + 1
        } else {
            0
        }),
    };
    let report = newmark_run(model, 0.0, q0, v0, &cfg, steps, &mut obs)?;
    let n = obs.n.max(1) as f64;
    let mean = obs.sum / n;
    let var = (obs.sum2 / n - mean * mean).max(0.0);
    let fst = model.static_mesh_force().abs();
    let statistics = RunStatistics {
        samples: obs.n,
        dte_pp_m: obs.dte.1 - obs.dte.0,
        dte_rms_m: var.sqrt(),
        dte_mean_m: mean,
        journal_pp_m: obs.journal.map(|(lo, hi)| hi - lo),
        max_eccentricity: obs.ecc,
        drive_fraction: obs.counts[0] as f64 / n,
        separation_fraction: obs.counts[1] as f64 / n,
        back_contact_fraction: obs.counts[2] as f64 / n,
        wedging_fraction: obs.counts[3] as f64 / n,
        min_effective_backlash_m: obs.beff.0,
        max_effective_backlash_m: obs.beff.1,
        max_mesh_force_n: obs.force.1,
        min_mesh_force_n: obs.force.0,
        dynamic_factor: if fst > 0.0 {
            obs.force.0.abs().max(obs.force.1.abs()) / fst
        } else {
            f64::NAN
        },
    };
    Ok(PointRun {
        status: report.status,
        statistics,
        end: (report.q, report.v),
        start: (q0, v0),
        section: obs.section,
        series: obs.series,
        steps: report.steps,
        newton_iterations: report.newton_iterations,
        step_s: dt,
    })
}

/// Sweep direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Increasing parameter.
    Up,
    /// Decreasing parameter.
    Down,
}

/// One point of a frequency–amplitude sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponsePoint {
    /// The swept value.
    pub value: f64,
    /// Pinion speed at this point \[rpm\].
    pub speed_rpm: f64,
    /// Input torque \[N·m\].
    pub torque_nm: f64,
    /// Sweep direction.
    pub direction: Direction,
    /// The run, or why the point could not be run.
    pub run: Result<PointRun, String>,
}

/// A parameter of the gear pair a sweep varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GearPairParameter {
    /// `operating.pinion_speed_rpm`.
    PinionSpeedRpm,
    /// `operating.input_torque_nm`.
    InputTorqueNm,
}

impl GearPairParameter {
    /// Parses a `--param` name (`pinion_speed_rpm`, `input_torque_nm`, with or without the
    /// `operating.` prefix).
    pub fn parse(name: &str) -> Result<Self, InputError> {
        match name.strip_prefix("operating.").unwrap_or(name) {
            "pinion_speed_rpm" | "speed" | "rpm" => Ok(GearPairParameter::PinionSpeedRpm),
            "input_torque_nm" | "torque" => Ok(GearPairParameter::InputTorqueNm),
            other => Err(InputError::range(
                "--param",
                other,
                "pinion_speed_rpm or input_torque_nm",
            )),
        }
    }

    /// The key name.
    pub fn key(self) -> &'static str {
        match self {
            GearPairParameter::PinionSpeedRpm => "pinion_speed_rpm",
            GearPairParameter::InputTorqueNm => "input_torque_nm",
        }
    }

    /// Axis label with unit.
    pub fn label(self) -> &'static str {
        match self {
            GearPairParameter::PinionSpeedRpm => "pinion speed / rpm",
            GearPairParameter::InputTorqueNm => "input torque / N·m",
        }
    }

    /// The model with this parameter set to `value`.
    pub fn apply(
        self,
        model: &BacklashGearPair,
        value: f64,
    ) -> Result<BacklashGearPair, InputError> {
        let mut op = *model.operating();
        match self {
            GearPairParameter::PinionSpeedRpm => op.pinion_speed_rpm = value,
            GearPairParameter::InputTorqueNm => op.input_torque_nm = value,
        }
        model.with_operating(op)
    }
}

/// A frequency–amplitude sweep: `values` in order (up), then in reverse (down), each point
/// starting from the previous point's end state (continuation), the first from the
/// quasistatic equilibrium; the down-sweep continues from the up-sweep's last state, so jumps
/// and hysteresis show. A point that fails (diverged, not converged, no equilibrium) is
/// reported and the next point restarts from its own equilibrium.
pub fn frequency_response(
    base: &BacklashGearPair,
    parameter: GearPairParameter,
    values: &[f64],
    settings: &RunSettings,
    both_directions: bool,
    progress: &(dyn Fn(&ResponsePoint) + Sync),
) -> Vec<ResponsePoint> {
    let mut out = Vec::with_capacity(values.len() * 2);
    let mut state: Option<([f64; DOF], [f64; DOF])> = None;
    let mut order: Vec<(f64, Direction)> = values.iter().map(|&v| (v, Direction::Up)).collect();
    if both_directions {
        order.extend(values.iter().rev().map(|&v| (v, Direction::Down)));
    }
    for (value, direction) in order {
        let run = parameter
            .apply(base, value)
            .map_err(|e| e.to_string())
            .and_then(|m| {
                let start = match state {
                    Some((q, v)) => Start::State { q, v },
                    None => Start::Equilibrium,
                };
                let r = run_point(&m, start, settings).map_err(|e| e.to_string())?;
                Ok((m, r))
            });
        let (speed_rpm, torque_nm) = match &run {
            Ok((m, _)) => (
                m.operating().pinion_speed_rpm,
                m.operating().input_torque_nm,
            ),
            Err(_) => {
                let op = base.operating();
                match parameter {
                    GearPairParameter::PinionSpeedRpm => (value, op.input_torque_nm),
                    GearPairParameter::InputTorqueNm => (op.pinion_speed_rpm, value),
                }
            }
        };
        let run = run.map(|(_, r)| r);
        state = match &run {
            Ok(r) if r.status.is_ok() => Some(r.end),
            _ => None,
        };
        let p = ResponsePoint {
            value,
            speed_rpm,
            torque_nm,
            direction,
            run,
        };
        progress(&p);
        out.push(p);
    }
    out
}
