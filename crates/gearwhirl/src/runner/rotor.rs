//! The subcommands.

use super::output::OutDir;
use super::series::Signal;
use super::shard::{
    canonical_fingerprint, hex, study_fingerprint, write_shard_file, Shard, ShardCommand,
    ShardFile, ShardSweep, SweepMode, SHARD_FORMAT,
};
use super::{figures, print_json, report, Request, RunError};
use crate::analysis::bifurcation::{
    run_sweep_subset, BifurcationDiagram, Branch, Continuation, DirectoryStore, PointStore,
    SweepOptions, SweepPoint,
};
use crate::analysis::classify::{Classification, ClassifySettings, ResponseClass};
use crate::analysis::response::{run_response, Response, ResponseSettings};
use crate::config::{sweep_values, Analysis, RawStudy, Study, SweepParameter, PRESETS};
use crate::model::water_gear_rotor::WaterGearRotor;
use crate::model::water_gear_rotor_extended::{WaterGearRotorExtended, EXTENDED_STATES};
use crate::model::RotorModel;
use serde_json::{json, Value};
use std::path::Path;
use std::time::Instant;

/// Loads the study from a file or a preset and applies `--set`s.
pub(crate) fn load(args: &Request) -> Result<(Study, String), RunError> {
    let sets = args.set_pairs()?;
    let raw = match (&args.study, &args.preset) {
        (Some(_), Some(_)) => {
            return Err(RunError::Input(
                "give either a study file or --preset, not both".into(),
            ))
        }
        (Some(path), None) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                RunError::Input(format!("cannot read study file {}: {e}", path.display()))
            })?;
            if let Some(p) = crate::reference::preset::preset_of_toml(&text)
                .filter(|p| crate::reference::preset::is_reference_preset(p))
            {
                return Err(super::reference::rotor_only(&p));
            }
            RawStudy::from_toml(&text, &path.display().to_string())?
        }
        (None, preset) => {
            let name = preset.as_deref().unwrap_or(PRESETS[0]);
            if crate::reference::preset::is_reference_preset(name) {
                return Err(super::reference::rotor_only(name));
            }
            if !PRESETS.contains(&name) {
                return Err(RunError::Input(format!(
                    "--preset `{name}` is unknown; known presets: {}",
                    PRESETS.join(", ")
                )));
            }
            let mut r = RawStudy::minimal();
            r.preset = name.to_string();
            r
        }
    };
    let raw = raw.with_sets(&sets)?;
    let study = raw.validate()?;
    let text = toml::to_string(&study.raw).map_err(|e| RunError::Compute(e.to_string()))?;
    Ok((study, text))
}

/// The `poincare` JSON object: the family's section signals ([`ModelFamily::section_signals`]).
fn poincare_json(signals: &[(&str, usize)], section: &[Vec<f64>]) -> Value {
    let mut m = serde_json::Map::new();
    for &(name, i) in signals {
        m.insert(
            name.into(),
            json!(section.iter().map(|r| r[i]).collect::<Vec<f64>>()),
        );
    }
    Value::Object(m)
}

fn response_summary<M: RotorModel<N>, const N: usize>(
    model: &M,
    r: &Response<N>,
    tolerance: f64,
) -> Value {
    let ok = r.report.status.is_ok();
    let section: Vec<Vec<f64>> = if ok {
        r.section.points.iter().map(|p| p.to_vec()).collect()
    } else {
        Vec::new()
    };
    let g = model.groups();
    json!({
        "status": r.report.status.label(),
        "status_detail": if ok { String::new() } else { r.report.status.to_string() },
        "reliable": !r.report.unreliable(tolerance),
        "speed_ratio": g.speed_ratio,
        "spin_rad_s": g.spin_rad_s,
        "reynolds": g.reynolds,
        "turbulence_factor": g.turbulence_factor,
        "model_states": N,
        "stroboscopic": model.input_period().is_some(),
        "poincare_unit": "radial clearance C",
        "poincare": poincare_json(M::section_signals(), &section),
        "revolutions": r.report.t / std::f64::consts::TAU,
        "max_error_estimate": r.report.max_error_estimate,
        "max_substeps": r.report.max_substeps,
        "max_stability_ratio": r.report.max_stability_ratio,
        "rhs_evaluations": r.report.rhs_evaluations,
        "wall_seconds": r.wall_seconds,
    })
}

/// Calls `$f::<Model, N, 2N>(args…)` with the model of the study's state layout.
macro_rules! with_model {
    ($study:expr, $f:ident ( $($arg:expr),* )) => {{
        use crate::model::water_gear_rotor::STATES;
        use crate::model::water_gear_rotor_extended::{
            PinionRotor, RotorLayout, TwoStationRotor, PINION_STATES, TWO_STATION_STATES,
        };
        match $study.layout() {
            RotorLayout::Base => $f::<WaterGearRotor, STATES, { 2 * STATES }>($($arg),*),
            RotorLayout::SeparatePinion => {
                $f::<PinionRotor, PINION_STATES, { 2 * PINION_STATES }>($($arg),*)
            }
            RotorLayout::TwoStations => {
                $f::<TwoStationRotor, TWO_STATION_STATES, { 2 * TWO_STATION_STATES }>($($arg),*)
            }
            RotorLayout::PinionAndTwoStations => {
                $f::<WaterGearRotorExtended, EXTENDED_STATES, { 2 * EXTENDED_STATES }>($($arg),*)
            }
        }
    }};
}

/// Spec §6: with a non-integer tooth number the forcing is not 2π-periodic, so the
/// once-per-revolution sample is not a stroboscopic Poincaré section.
fn warn_if_not_stroboscopic<M: RotorModel<N>, const N: usize>(model: &M) {
    if model.input_period().is_none() {
        note!(
            "warning: parameters.pinion_teeth = {} is not an integer: the mesh forcing is not \
             2π-periodic, so the once-per-revolution points are not a stroboscopic Poincaré section",
            model.groups().teeth
        );
    }
}

/// Indices of named states in a model's state vector (names were validated with the study).
pub(crate) fn indices<M: RotorModel<N>, const N: usize, const N2: usize>(
    names: &[String],
) -> Vec<usize> {
    names
        .iter()
        .filter_map(|n| M::state_names().iter().position(|s| s == n))
        .collect()
}

/// `gearwhirl simulate`.
pub fn simulate(args: &Request) -> Result<(), RunError> {
    if super::reference::selected(args)? {
        return super::reference::simulate(args);
    }
    let (study, text) = load(args)?;
    with_model!(study, simulate_with(args, &study, &text))
}

fn simulate_with<M: RotorModel<N>, const N: usize, const N2: usize>(
    args: &Request,
    study: &Study,
    text: &str,
) -> Result<(), RunError> {
    let clock = Instant::now();
    let model: M = study.build()?;
    let x0 = study.initial_state_of(&model)?;
    let mut settings = study.response;
    settings.record_series = args.out.is_some();
    note!(
        "simulating s = {} ({} + {} revolutions, {} steps per revolution, {} states)",
        study.speed_ratio,
        settings.transient_revolutions,
        settings.recorded_revolutions,
        settings.steps_per_revolution,
        N
    );
    warn_if_not_stroboscopic(&model);
    let r = run_response(&model, x0, &settings);
    let mut summary = response_summary(&model, &r, study.tolerance);
    if let Some(dir) = &args.out {
        if r.report.status.is_ok() {
            let mut out = OutDir::create(dir)?;
            let signals = indices::<M, N, N2>(&["x_b".into(), "x_g".into(), "x_r".into()]);
            write_simulation::<M, N, N2>(&mut out, "simulate", study, &r, &signals)?;
            summary["files"] = json!(out.files.clone());
            out.manifest(
                "simulate",
                text,
                summary.clone(),
                clock.elapsed().as_secs_f64(),
            )?;
        }
    }
    if args.json {
        print_json(&summary);
    } else {
        note!("status: {}", r.report.status);
    }
    if r.report.status.is_ok() && r.report.unreliable(study.tolerance) {
        note!(
            "warning: the result is unreliable: largest local-error estimate {:.2e} (tolerance \
             {:.1e}), stiffness/stability ratio {:.2} (> 1 means beyond RK4's stability limit); \
             use integration.method = \"rk4-substep\"",
            r.report.max_error_estimate,
            study.tolerance,
            r.report.max_stability_ratio
        );
    }
    if !r.report.status.is_ok() {
        return Err(RunError::Compute(format!("simulation {}", r.report.status)));
    }
    Ok(())
}

/// Writes a simulation's section, series, spectra and figures.
pub(crate) fn write_simulation<M: RotorModel<N>, const N: usize, const N2: usize>(
    out: &mut OutDir,
    stem: &str,
    study: &Study,
    r: &Response<N>,
    spectrum_signals: &[usize],
) -> Result<(), RunError> {
    let names = M::state_names();
    let mut header = vec!["tau"];
    header.extend(names.iter());
    let rows: Vec<Vec<f64>> = r
        .section
        .points
        .iter()
        .zip(&r.section.times)
        .map(|(p, &t)| std::iter::once(t).chain(p.iter().copied()).collect())
        .collect();
    out.csv(&format!("{stem}-poincare.csv"), &header, &rows)?;
    if let Some(series) = &r.series {
        let n = series.len();
        let mut data = Vec::with_capacity(n * (N + 1));
        for (k, &t) in series.times.iter().enumerate() {
            data.push(t);
            data.extend_from_slice(&series.data[k * N..(k + 1) * N]);
        }
        out.npy(&format!("{stem}-series.npy"), n, N + 1, &data)?;
        out.text(
            &format!("{stem}-series.columns.txt"),
            &format!("{}\n", header.join(",")),
        )?;
        let dt = study.response.step() * series.every as f64;
        let spectra = figures::spectra(series, spectrum_signals, names, dt)?;
        let mut cols = vec!["frequency_per_spin".to_string()];
        cols.extend(
            spectrum_signals
                .iter()
                .map(|&i| format!("amplitude_{}", names[i])),
        );
        let cols_ref: Vec<&str> = cols.iter().map(|s| s.as_str()).collect();
        let nf = spectra.first().map(|s| s.frequency.len()).unwrap_or(0);
        let srows: Vec<Vec<f64>> = (0..nf)
            .map(|k| {
                std::iter::once(spectra[0].frequency[k])
                    .chain(spectra.iter().map(|s| s.amplitude[k]))
                    .collect()
            })
            .collect();
        out.csv(&format!("{stem}-spectrum.csv"), &cols_ref, &srows)?;
        let paths = figures::simulation_figures(
            &out.dir,
            stem,
            study,
            r,
            series,
            spectrum_signals,
            names,
            &spectra,
            M::bodies(),
        )?;
        out.figures(&paths);
    }
    Ok(())
}

/// The identity of a sweep parameter in a fingerprint (not a `Debug` string).
fn parameter_key(p: &SweepParameter) -> String {
    match p {
        SweepParameter::SpeedRatio => "model.speed_ratio".into(),
        SweepParameter::DampingRatio(c) => format!("damping_ratio.{c}"),
        SweepParameter::Path(path) => path.clone(),
    }
}

/// The point fingerprint of a sweep: the study (canonical JSON of its raw form, so the key
/// order and whitespace of its file do not matter), the program version and point format, and
/// the sweep definition ([`canonical_fingerprint`]). A resumed sweep or a merge reuses a
/// saved point only when its fingerprint is this one.
pub(crate) fn sweep_fingerprint(study: &Study, definition: &Value) -> u64 {
    canonical_fingerprint("sweep", &study.raw, definition)
}

/// The definition of a one-parameter sweep in its fingerprint.
fn bifurcation_definition(
    param: &SweepParameter,
    values: &[f64],
    continuation: Continuation,
    mle: bool,
) -> Value {
    json!({
        "kind": "bifurcation",
        "parameter": parameter_key(param),
        "values": values,
        "continuation": continuation,
        "mle": mle,
    })
}

/// The definition of a two-parameter map in its fingerprint.
fn map_definition(
    x: &(SweepParameter, Vec<f64>),
    y: &(SweepParameter, Vec<f64>),
    mle: bool,
) -> Value {
    json!({
        "kind": "map",
        "x": parameter_key(&x.0),
        "x_values": x.1,
        "y": parameter_key(&y.0),
        "y_values": y.1,
        "mle": mle,
    })
}

/// In a merge every point must already be in the store with the sweep's fingerprint and its
/// value: a missing one is an error, never a recomputation.
fn check_merged(
    store: Option<&dyn PointStore>,
    values: &[f64],
    continuation: Continuation,
    fp: u64,
) -> Result<(), RunError> {
    let branches: &[Branch] = match continuation {
        Continuation::None => &[Branch::Fresh],
        Continuation::Forward => &[Branch::Forward],
        Continuation::Backward => &[Branch::Backward],
        Continuation::Both => &[Branch::Forward, Branch::Backward],
    };
    for &b in branches {
        for (i, v) in values.iter().enumerate() {
            let found = store
                .and_then(|s| s.load(b, i))
                .is_some_and(|p| p.fingerprint == fp && p.value.to_bits() == v.to_bits());
            if !found {
                return Err(RunError::Compute(format!(
                    "merge: point {i} ({} branch) is not among the shards' points with this                      study's fingerprint {} (the shards were computed by another version or                      study); nothing recomputed",
                    b.name(),
                    hex(fp)
                )));
            }
        }
    }
    Ok(())
}

/// Runs a sweep of `param` with the study as base, with progress and optional resume: the
/// whole sweep, one shard's points, or (merge) none, every point read from the store. Returns
/// the diagram and the sweep's point fingerprint.
fn sweep<M: RotorModel<N>, const N: usize, const N2: usize>(
    study: &Study,
    param: &SweepParameter,
    values: &[f64],
    continuation: Continuation,
    store: Option<&dyn PointStore>,
    mle: bool,
    mode: SweepMode,
) -> Result<(BifurcationDiagram, u64), RunError> {
    // Everything that determines a point: the study (with its --sets) and the sweep.
    let fp = sweep_fingerprint(
        study,
        &bifurcation_definition(param, values, continuation, mle),
    );
    if mode == SweepMode::Merge {
        check_merged(store, values, continuation, fp)?;
    }
    let only = mode.shard().map(|s| s.indices(values.len()));
    let branches = if continuation == Continuation::Both {
        2
    } else {
        1
    };
    let count = only.as_ref().map_or(values.len(), Vec::len);
    let bar = report::bar((count * branches) as u64, "sweep");
    let tick = |_: &SweepPoint| bar.inc(1);
    let build = |v: f64| -> Result<(M, [f64; N]), String> {
        report::check_interrupt();
        let s = study.at(param, v).map_err(|e| e.to_string())?;
        model_and_start::<M, N, N2>(&s)
    };
    let opts = SweepOptions {
        continuation,
        store,
        progress: &tick,
        reliability_tolerance: study.tolerance,
        parallel: true,
        fingerprint: fp,
        mle: mle.then(|| mle_settings(study)),
    };
    let d = run_sweep_subset::<_, _, N, N2>(
        &param.short(),
        values,
        only.as_deref(),
        build,
        &study.response,
        &opts,
    );
    bar.finish_and_clear();
    check_saved(store, &d)?;
    Ok((d, fp))
}

/// The error of a sweep whose store failed to save a point (a full disk, an unwritable
/// folder): it names the file and the system's reason; the points saved before are kept.
fn check_saved(store: Option<&dyn PointStore>, d: &BifurcationDiagram) -> Result<(), RunError> {
    match store.and_then(|s| s.failure()) {
        None => Ok(()),
        Some(why) => {
            let kept = d.points.iter().filter(|p| p.status.label != "not_computed");
            Err(RunError::Compute(format!(
                "cannot save sweep point {why}; the sweep stopped ({} of {} points finished); \
                 the points saved before are kept: free space or fix the output folder, then \
                 rerun with --resume",
                kept.count(),
                d.points.len()
            )))
        }
    }
}

/// Benettin settings of a sweep's per-point exponent (`integration.lyapunov_*` keys):
/// renormalised every revolution, per unit τ, with the sequential stop.
pub(crate) fn mle_settings(study: &Study) -> crate::analysis::lyapunov::BenettinSettings {
    study.point_lyapunov
}

/// Program version and sweep-point format in every fingerprint: a resumed sweep never reuses
/// points saved by another version (whose exponent or fields may differ).
/// Format 3: the fingerprint hashes the canonical JSON of the study and of the sweep
/// definition (format 2 hashed a `Debug` string).
pub(crate) const POINT_FORMAT: &str =
    concat!("gearwhirl ", env!("CARGO_PKG_VERSION"), " point format 3");

/// The classification of a sweep point from its section (x_b, x_r, x_g), its run's error
/// estimate and its exponent with the exponent's spread.
pub(crate) fn classification_of(p: &SweepPoint, components: &[usize]) -> Option<Classification> {
    let settings = ClassifySettings {
        significance: crate::config::POINT_LYAPUNOV_SIGNIFICANCE,
        ..ClassifySettings::default()
    };
    p.classify(components, &settings)
}

/// The class of a sweep point ([`classification_of`]).
pub(crate) fn class_of(p: &SweepPoint, components: &[usize]) -> Option<ResponseClass> {
    classification_of(p, components).map(|c| c.class)
}

/// The study at a grid cell (two parameters set).
fn study_at_cell(
    study: &Study,
    x: &(SweepParameter, Vec<f64>),
    y: &(SweepParameter, Vec<f64>),
    k: usize,
) -> Result<Study, String> {
    let (ix, iy) = (k % x.1.len(), k / x.1.len());
    study
        .raw
        .with_parameter(&x.0, x.1[ix])
        .and_then(|r| r.with_parameter(&y.0, y.1[iy]))
        .and_then(|r| r.validate())
        .map_err(|e| e.to_string())
}

/// Validates every cell of a map up front.
fn check_grid(
    study: &Study,
    x: &(SweepParameter, Vec<f64>),
    y: &(SweepParameter, Vec<f64>),
) -> Result<(), RunError> {
    for k in 0..x.1.len() * y.1.len() {
        study_at_cell(study, x, y, k).map_err(|e| RunError::Input(format!("map cell {k}: {e}")))?;
    }
    Ok(())
}

/// The cells of a two-parameter map: every cell is a fresh-start point of a sweep over the
/// cell index (parallel, resumable, identical bit for bit on any thread count): all of them,
/// one shard's, or (merge) none, every cell read from the store. Returns the points and the
/// map's point fingerprint.
fn map_points<M: RotorModel<N>, const N: usize, const N2: usize>(
    study: &Study,
    x: &(SweepParameter, Vec<f64>),
    y: &(SweepParameter, Vec<f64>),
    mle: bool,
    store: &DirectoryStore,
    mode: SweepMode,
) -> Result<(BifurcationDiagram, u64), RunError> {
    let cells = x.1.len() * y.1.len();
    let index: Vec<f64> = (0..cells).map(|k| k as f64).collect();
    let fp = sweep_fingerprint(study, &map_definition(x, y, mle));
    if mode == SweepMode::Merge {
        check_merged(Some(store), &index, Continuation::None, fp)?;
    }
    let only = mode.shard().map(|s| s.indices(cells));
    let bar = report::bar(only.as_ref().map_or(cells, Vec::len) as u64, "map");
    let tick = |_: &SweepPoint| bar.inc(1);
    let build = |v: f64| -> Result<(M, [f64; N]), String> {
        report::check_interrupt();
        let s = study_at_cell(study, x, y, v as usize)?;
        model_and_start::<M, N, N2>(&s)
    };
    let opts = SweepOptions {
        continuation: Continuation::None,
        store: Some(store),
        progress: &tick,
        reliability_tolerance: study.tolerance,
        parallel: true,
        fingerprint: fp,
        mle: mle.then(|| mle_settings(study)),
    };
    let d = run_sweep_subset::<_, _, N, N2>(
        "cell",
        &index,
        only.as_deref(),
        build,
        &study.response,
        &opts,
    );
    bar.finish_and_clear();
    check_saved(Some(store), &d)?;
    Ok((d, fp))
}

/// Writes a two-parameter map (its cells classified by section and exponent): CSV, figure;
/// returns its JSON summary.
fn write_map<M: RotorModel<N>, const N: usize, const N2: usize>(
    out: &mut OutDir,
    name: &str,
    study: &Study,
    x: &(SweepParameter, Vec<f64>),
    y: &(SweepParameter, Vec<f64>),
    d: &BifurcationDiagram,
) -> Result<Value, RunError> {
    let cells = x.1.len() * y.1.len();
    let mut rows = Vec::with_capacity(cells);
    let mut lines = vec![format!(
        "{},{},status,class,mle_per_tau,mle_standard_error,mle_status",
        x.0.short(),
        y.0.short()
    )];
    let mut classed = Vec::with_capacity(cells);
    for p in &d.points {
        let k = p.index;
        let (vx, vy) = (x.1[k % x.1.len()], y.1[k / x.1.len()]);
        let class = class_of(p, M::classification_components());
        lines.push(format!(
            "{vx:?},{vy:?},{},{},{},{},{}",
            p.status.label,
            class.map(|c| c.name()).unwrap_or_default(),
            p.mle.map(|m| format!("{m:?}")).unwrap_or_default(),
            p.mle_standard_error
                .map(|m| format!("{m:?}"))
                .unwrap_or_default(),
            p.mle_status
                .as_deref()
                .unwrap_or_default()
                .replace(',', ";"),
        ));
        rows.push(json!({
            "x": vx, "y": vy, "status": p.status.label,
            "class": class.map(|c| c.name()), "mle": p.mle,
            "mle_standard_error": p.mle_standard_error, "mle_status": p.mle_status,
        }));
        if let Some(c) = class {
            classed.push((vx, vy, c.colour_index()));
        }
    }
    let csv = format!("{name}.csv");
    out.text(&csv, &(lines.join("\n") + "\n"))?;
    let paths = figures::class_map(
        &out.dir,
        name,
        study,
        (&x.0.label(), &y.0.label()),
        classed,
        (x.1.len(), y.1.len()),
    )?;
    out.figures(&paths);
    Ok(json!({
        "kind": "map",
        "name": name,
        "x": x.0.short(),
        "y": y.0.short(),
        "cells": rows,
        "file": csv,
        "mle_unit": "1/τ (per unit dimensionless time)",
    }))
}

/// `gearwhirl map STUDY.toml`: runs the study's `map` analyses.
pub fn map(args: &Request, resume: bool) -> Result<super::RunSummary, RunError> {
    map_mode(args, resume, SweepMode::Whole)
}

/// [`map`] as a whole run, one shard or a merge.
pub(crate) fn map_mode(
    args: &Request,
    resume: bool,
    mode: SweepMode,
) -> Result<super::RunSummary, RunError> {
    if args.study.is_none() {
        return Err(RunError::Input(
            "`map` needs a study file with a [[analysis]] of kind \"map\"".into(),
        ));
    }
    let (study, text) = load(args)?;
    let mut any = false;
    for a in &study.analyses {
        if let Analysis::Map { x, y, .. } = a {
            check_grid(&study, x, y)?;
            any = true;
        }
    }
    if !any {
        return Err(RunError::Input(
            "the study lists no [[analysis]] of kind \"map\"".into(),
        ));
    }
    with_model!(study, run_with(args, &study, &text, resume, true, mode))
}

/// The model of a (validated) study and its initial state, as a sweep's `build` wants them.
fn model_and_start<M: RotorModel<N>, const N: usize, const N2: usize>(
    s: &Study,
) -> Result<(M, [f64; N]), String> {
    let m: M = s.build().map_err(|e| e.to_string())?;
    let x0 = s.initial_state_of(&m).map_err(|e| e.to_string())?;
    Ok((m, x0))
}

/// Validates every sweep value up front so that bad input produces no output at all.
fn check_values(study: &Study, param: &SweepParameter, values: &[f64]) -> Result<(), RunError> {
    for &v in values {
        study
            .at(param, v)
            .map_err(|e| RunError::Input(format!("at {} = {v}: {e}", param.short())))?;
    }
    Ok(())
}

/// One sweep point as JSON; the Poincaré points only when asked (the manifest refers to the
/// CSV instead, which keeps a 1 000-point sweep's memory small).
fn point_json<M: RotorModel<N>, const N: usize>(
    p: &SweepPoint,
    file: Option<&str>,
    with_poincare: bool,
) -> Value {
    let c = classification_of(p, M::classification_components());
    let mut v = json!({
        "value": p.value,
        "branch": p.branch.name(),
        "status": p.status.label,
        "status_detail": p.status.detail,
        "reliable": p.status.reliable,
        "max_error_estimate": p.max_error_estimate,
        "max_substeps": p.max_substeps,
        "wall_seconds": p.wall_seconds,
        "mle": p.mle,
        "mle_unit": p.mle.map(|_| "1/τ (per unit dimensionless time)"),
        "mle_standard_error": p.mle_standard_error,
        "mle_revolutions": p.mle_revolutions,
        "mle_status": p.mle_status,
        "class": c.as_ref().map(|c| c.class.name()),
        "class_reason": c.as_ref().map(|c| c.reason.clone()),
        "file": file,
    });
    if with_poincare {
        v["poincare"] = poincare_json(M::section_signals(), &p.section);
    }
    v
}

/// Writes a bifurcation diagram's data and figures; returns its JSON summary.
fn write_bifurcation<M: RotorModel<N>, const N: usize, const N2: usize>(
    out: &mut OutDir,
    name: &str,
    param: &SweepParameter,
    d: &BifurcationDiagram,
    signals: &[usize],
    study: &Study,
) -> Result<Value, RunError> {
    let names = M::state_names();
    let mut header = vec!["value", "branch", "point", "revolution"];
    header.extend(names.iter());
    let width = header.len();
    let total: usize = d.points.iter().map(|p| p.section.len()).sum();
    let mut flat = Vec::with_capacity(total * width);
    for p in &d.points {
        let branch = match p.branch.name() {
            "forward" => 1.0,
            "backward" => 2.0,
            _ => 0.0,
        };
        for (k, s) in p.section.iter().enumerate() {
            flat.extend_from_slice(&[p.value, branch, p.index as f64, k as f64]);
            flat.extend_from_slice(s);
        }
    }
    let csv = format!("{name}.csv");
    out.csv_flat(&csv, &header, &flat)?;
    out.npy(&format!("{name}.npy"), total, width, &flat)?;
    drop(flat);
    let status_rows: Vec<String> = d
        .points
        .iter()
        .map(|p| {
            let c = classification_of(p, M::classification_components());
            format!(
                "{:?},{},{},{},{},{:?},{},{},{},{},{},{},\"{}\",\"{}\"",
                p.value,
                p.branch.name(),
                p.index,
                p.status.label,
                p.status.reliable,
                p.max_error_estimate,
                p.max_substeps,
                p.mle.map(|m| format!("{m:?}")).unwrap_or_default(),
                p.mle_standard_error
                    .map(|m| format!("{m:?}"))
                    .unwrap_or_default(),
                p.mle_revolutions.map(|m| m.to_string()).unwrap_or_default(),
                p.mle_status
                    .as_deref()
                    .unwrap_or_default()
                    .replace(',', ";"),
                c.as_ref().map(|c| c.class.name()).unwrap_or_default(),
                c.map(|c| c.reason).unwrap_or_default().replace('"', "'"),
                p.status.detail.replace('"', "'")
            )
        })
        .collect();
    out.text(
        &format!("{name}-status.csv"),
        &format!(
            "value,branch,point,status,reliable,max_error_estimate,max_substeps,mle_per_tau,\
             mle_standard_error,mle_revolutions,mle_status,class,class_reason,detail\n{}\n",
            status_rows.join("\n")
        ),
    )?;
    let paths = figures::bifurcation(
        &out.dir,
        name,
        param,
        d,
        signals,
        names,
        M::classification_components(),
        study,
    )?;
    out.figures(&paths);
    Ok(json!({
        "kind": "bifurcation",
        "name": name,
        "parameter": param.short(),
        "parameter_label": param.label(),
        "continuation": d.continuation,
        "failures": d.failures(),
        "points": d.points.iter().map(|p| point_json::<M, N>(p, Some(&csv), false)).collect::<Vec<_>>(),
    }))
}

/// The index of state `name` in the model's state vector, or bad input naming `field`.
fn state_index<M: RotorModel<N>, const N: usize>(
    field: &str,
    name: &str,
) -> Result<usize, RunError> {
    M::state_names()
        .iter()
        .position(|s| *s == name)
        .ok_or_else(|| {
            RunError::Input(format!(
                "{field} = `{name}` is not a state of this model; allowed: {}",
                M::state_names().join(", ")
            ))
        })
}

/// The spectrum of state `signal` at one sweep point: the point's model run once more from
/// the point's final state (so it stays on the point's branch), with no transient and the
/// study's recorded revolutions, Hann window, frequency in multiples of the spin frequency.
fn cascade_line<M: RotorModel<N>, const N: usize>(
    study: &Study,
    param: &SweepParameter,
    p: &SweepPoint,
    signal: usize,
) -> Result<crate::analysis::spectrum::Spectrum, String> {
    use crate::analysis::spectrum::{amplitude_spectrum, Window};
    if p.status.label != "ok" {
        return Err(format!("point {}", p.status.label));
    }
    let s = study.at(param, p.value).map_err(|e| e.to_string())?;
    let model: M = s.build().map_err(|e| e.to_string())?;
    let x0: [f64; N] = p
        .final_state
        .as_slice()
        .try_into()
        .map_err(|_| "no final state".to_string())?;
    let mut settings = s.response;
    settings.transient_revolutions = 0;
    settings.record_series = true;
    let r = run_response(&model, x0, &settings);
    if !r.report.status.is_ok() {
        return Err(format!("spectrum run {}", r.report.status));
    }
    let series = r.series.ok_or("no series recorded")?;
    let dt = settings.step() * series.every as f64;
    amplitude_spectrum(
        &series.column(signal),
        dt,
        Window::Hann,
        std::f64::consts::TAU,
        "multiples of the spin frequency",
    )
    .map_err(|e| e.to_string())
}

/// The spectrum cascade (waterfall) of state `signal` over a sweep: one spectrum per point
/// (run in parallel, collected in sweep order), written as `<name>-waterfall.csv` (value,
/// branch, order, frequency / ω_n = order·s, amplitude / C) and drawn with the order lines
/// 1×, z×, 2z× and ½× of the spin. Over the speed ratio the frequency axis is ω/ω_n = order·s,
/// so orders are rays and a natural frequency is a vertical line; over other parameters it is
/// the order itself. Returns the JSON summary (per point: the largest non-DC peak).
fn write_cascade<M: RotorModel<N>, const N: usize, const N2: usize>(
    out: &mut OutDir,
    name: &str,
    study: &Study,
    param: &SweepParameter,
    d: &BifurcationDiagram,
    signal: usize,
) -> Result<Value, RunError> {
    use super::figures::{cascade_figure, CascadeLine, OrderLine};
    use rayon::prelude::*;
    let names = M::state_names();
    note!(
        "{name}: spectrum cascade of {} over {} points",
        names[signal],
        d.points.len()
    );
    let bar = report::bar(d.points.len() as u64, "cascade");
    let spectra: Vec<Result<crate::analysis::spectrum::Spectrum, String>> = d
        .points
        .par_iter()
        .map(|p| {
            let r = cascade_line::<M, N>(study, param, p, signal);
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let over_speed = matches!(param, SweepParameter::SpeedRatio);
    let scale = |p: &SweepPoint| if over_speed { p.value } else { 1.0 };
    let mut rows = Vec::new();
    let mut lines = Vec::new();
    let mut summary = Vec::new();
    for (p, sp) in d.points.iter().zip(&spectra) {
        match sp {
            Ok(sp) => {
                let branch = match p.branch.name() {
                    "forward" => 1.0,
                    "backward" => 2.0,
                    _ => 0.0,
                };
                let s_point = if over_speed {
                    p.value
                } else {
                    study.speed_ratio
                };
                for (f, a) in sp.frequency.iter().zip(&sp.amplitude) {
                    rows.push(vec![p.value, branch, *f, f * s_point, *a]);
                }
                let (k, a) = sp
                    .amplitude
                    .iter()
                    .enumerate()
                    .skip(1)
                    .fold((0, 0.0), |b, (k, &a)| if a > b.1 { (k, a) } else { b });
                summary.push(json!({
                    "value": p.value, "branch": p.branch.name(), "status": "ok",
                    "peak_order": sp.frequency[k], "peak_amplitude": a,
                    "resolution_order": sp.frequency.get(1).copied(),
                }));
                // The forward branch only (or the points of a one-way sweep), so that each
                // row of the map is one run.
                if p.branch.name() != "backward" {
                    lines.push(CascadeLine {
                        value: p.value,
                        bins: sp
                            .frequency
                            .iter()
                            .zip(&sp.amplitude)
                            .map(|(f, a)| (f * scale(p), *a))
                            .collect(),
                    });
                }
            }
            Err(e) => summary.push(json!({
                "value": p.value, "branch": p.branch.name(), "status": e,
            })),
        }
    }
    let csv = format!("{name}-waterfall.csv");
    out.csv(
        &csv,
        &[
            "value",
            "branch",
            "order",
            "frequency_over_natural",
            "amplitude_over_c",
        ],
        &rows,
    )?;
    if !lines.is_empty() {
        let (lo, hi) = lines
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), l| {
                (a.min(l.value), b.max(l.value))
            });
        let z = study.build::<M, N>()?.groups().teeth;
        let orders: Vec<OrderLine> = [
            (0.5, "½×".to_string(), 4usize),
            (1.0, "1× spin".to_string(), 1),
            (z, "mesh z×".to_string(), 3),
            (2.0 * z, "2z×".to_string(), 3),
        ]
        .into_iter()
        .map(|(o, label, color)| OrderLine {
            frequencies: if over_speed { (o * lo, o * hi) } else { (o, o) },
            label,
            color,
        })
        .collect();
        // Up to 1.2 × the highest frequency with a bin within 40 dB of the map's largest
        // amplitude (at least twice the highest spin frequency), below the Nyquist limit.
        let peak = lines
            .iter()
            .flat_map(|l| l.bins.iter().skip(1).map(|b| b.1))
            .fold(0.0, f64::max);
        let busy = lines
            .iter()
            .flat_map(|l| l.bins.iter().skip(1))
            .filter(|b| b.1 >= 0.01 * peak)
            .map(|b| b.0)
            .fold(0.0, f64::max);
        let f_max = lines
            .iter()
            .filter_map(|l| l.bins.last().map(|b| b.0))
            .fold(f64::INFINITY, f64::min)
            .min((1.2 * busy).max(if over_speed { 2.0 * hi } else { 2.0 }));
        let x_label = if over_speed {
            "frequency / natural frequency ω_n"
        } else {
            "frequency / spin frequency"
        };
        let (mut fig, top) = cascade_figure(&lines, &orders, (x_label, &param.label()), "", f_max);
        fig.title = Some(format!(
            "Spectrum cascade of {} over {} (max {:.3e} C)",
            names[signal],
            param.label(),
            top
        ));
        let paths = figures::cascade(&out.dir, &format!("{name}-waterfall"), &fig, study)?;
        out.figures(&paths);
    }
    Ok(json!({
        "signal": names[signal],
        "file": csv,
        "frequency_unit": if over_speed { "natural frequency ω_n (order × s)" } else { "spin frequency" },
        "lines": summary,
    }))
}

fn store_for(dir: &Path, name: &str, resume: bool) -> Result<DirectoryStore, RunError> {
    let pdir = dir.join("points").join(name);
    if !resume && pdir.exists() {
        std::fs::remove_dir_all(&pdir)
            .map_err(|e| RunError::Compute(format!("cannot clear {}: {e}", pdir.display())))?;
    }
    let store = DirectoryStore::new(pdir);
    // A killed run may have left temporary files of points it was writing.
    store
        .remove_stale_temporaries()
        .map_err(|e| RunError::Compute(format!("cannot clean {}: {e}", store.dir.display())))?;
    Ok(store)
}

/// `gearwhirl bifurcation`.
pub fn bifurcation(
    args: &Request,
    param: &str,
    from: f64,
    to: f64,
    steps: usize,
    continuation: Continuation,
    resume: bool,
    mle: bool,
    waterfall: Option<&str>,
) -> Result<(), RunError> {
    bifurcation_mode(
        args,
        param,
        from,
        to,
        steps,
        continuation,
        resume,
        mle,
        waterfall,
        SweepMode::Whole,
    )
}

/// The refusal of `--shard` for a continuation sweep (a branch is serial).
fn refuse_shard_of_continuation(what: &str, continuation: Continuation) -> RunError {
    RunError::Input(format!(
        "--shard: {what} uses continuation = \"{}\"; a continuation branch is serial (each point \
         starts from the previous point's final state), so it cannot be split into shards; use \
         continuation \"none\" or run it without --shard",
        serde_json::to_value(continuation)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default()
    ))
}

/// [`bifurcation`] as a whole run, one shard or a merge.
pub(crate) fn bifurcation_mode(
    args: &Request,
    param: &str,
    from: f64,
    to: f64,
    steps: usize,
    continuation: Continuation,
    resume: bool,
    mle: bool,
    waterfall: Option<&str>,
    mode: SweepMode,
) -> Result<(), RunError> {
    if mode.shard().is_some() && continuation != Continuation::None {
        return Err(refuse_shard_of_continuation("the sweep", continuation));
    }
    let (study, text) = load(args)?;
    let param_name = param;
    let param = SweepParameter::parse(param)?;
    let values = sweep_values("--", from, to, steps)?;
    check_values(&study, &param, &values)?;
    let c = continuation;
    let command = ShardCommand::Bifurcation {
        param: param_name.to_string(),
        from,
        to,
        steps,
        mle,
        waterfall: waterfall.map(String::from),
    };
    let sweep = (&param, &values[..], c);
    with_model!(
        study,
        bifurcation_with(args, &study, &text, sweep, resume, mle, waterfall, mode, &command)
    )
}

/// Writes a shard's file (no figures, no manifest) and reports it.
fn finish_shard(
    dir: &Path,
    shard: Shard,
    study: &Study,
    text: &str,
    command: ShardCommand,
    sweeps: Vec<ShardSweep>,
    json: bool,
) -> Result<Value, RunError> {
    let points: usize = sweeps.iter().map(|s| s.points.len()).sum();
    let file = ShardFile {
        format: SHARD_FORMAT.into(),
        gearwhirl_version: env!("CARGO_PKG_VERSION").into(),
        fingerprint: hex(study_fingerprint(&study.raw, &command)),
        shard: shard.k,
        shards: shard.n,
        command,
        study_toml: text.to_string(),
        sweeps,
    };
    std::fs::create_dir_all(dir)
        .map_err(|e| RunError::Compute(format!("cannot create {}: {e}", dir.display())))?;
    let path = write_shard_file(dir, &file)?;
    let summary = json!({
        "shard": shard.k,
        "shards": shard.n,
        "fingerprint": file.fingerprint,
        "points": points,
        "file": path.display().to_string(),
    });
    if json {
        print_json(&summary);
    }
    note!(
        "shard {shard}: {points} points; shard file {} (merge all {} with `gearwhirl merge`)",
        path.display(),
        shard.n
    );
    Ok(summary)
}

/// A shard's record of one sweep.
fn shard_sweep(name: &str, kind: &str, fp: u64, total: usize, d: BifurcationDiagram) -> ShardSweep {
    ShardSweep {
        name: name.to_string(),
        kind: kind.to_string(),
        fingerprint: hex(fp),
        total,
        indices: d.points.iter().map(|p| p.index).collect(),
        points: d.points,
    }
}

fn bifurcation_with<M: RotorModel<N>, const N: usize, const N2: usize>(
    args: &Request,
    study: &Study,
    text: &str,
    (param, values, continuation): (&SweepParameter, &[f64], Continuation),
    resume: bool,
    mle: bool,
    waterfall: Option<&str>,
    mode: SweepMode,
    command: &ShardCommand,
) -> Result<(), RunError> {
    let waterfall = match waterfall {
        Some(w) => Some(state_index::<M, N>("--waterfall", w)?),
        None => None,
    };
    let clock = Instant::now();
    let dir = args.out_or_default("bifurcation");
    let name = format!("bifurcation-{}", param.short());
    let store = store_for(&dir, &name, resume)?;
    note!(
        "sweeping {} over {} values from {} to {}",
        param.label(),
        values.len(),
        values[0],
        values[values.len() - 1]
    );
    warn_if_not_stroboscopic(&study.build::<M, N>()?);
    let (d, fp) = sweep::<M, N, N2>(study, param, values, continuation, Some(&store), mle, mode)?;
    if let Some(shard) = mode.shard() {
        let sweeps = vec![shard_sweep(&name, "bifurcation", fp, values.len(), d)];
        finish_shard(&dir, shard, study, text, command.clone(), sweeps, args.json)?;
        return Ok(());
    }
    let mut out = OutDir::create(&dir)?;
    let signals = indices::<M, N, N2>(&["x_b".into(), "x_g".into(), "x_r".into()]);
    let mut summary = write_bifurcation::<M, N, N2>(&mut out, &name, param, &d, &signals, study)?;
    if let Some(w) = waterfall {
        summary["waterfall"] = write_cascade::<M, N, N2>(&mut out, &name, study, param, &d, w)?;
    }
    out.manifest(
        "bifurcation",
        text,
        json!([summary.clone()]),
        clock.elapsed().as_secs_f64(),
    )?;
    if args.json {
        // The JSON summary on stdout carries every value's Poincaré points, built one at a time.
        let mut full = summary.clone();
        full["points"] = Value::Array(Vec::new());
        let whole = serde_json::to_string(&full).expect("serialisable");
        let at = whole.rfind("\"points\":[]").expect("points key") + "\"points\":[".len();
        let (mut text, rest) = (whole[..at].to_string(), &whole[at + 1..]);
        for (k, p) in d.points.iter().enumerate() {
            if k > 0 {
                text.push(',');
            }
            let file = format!("{name}.csv");
            text.push_str(
                &serde_json::to_string(&point_json::<M, N>(p, Some(&file), true))
                    .expect("serialisable"),
            );
        }
        text.push(']');
        text.push_str(rest);
        emit!("{text}");
    }
    note!(
        "{} points, {} not ok; results in {}",
        d.points.len(),
        d.failures(),
        dir.display()
    );
    Ok(())
}

/// `gearwhirl run`.
pub fn run(args: &Request, resume: bool) -> Result<super::RunSummary, RunError> {
    run_mode(args, resume, SweepMode::Whole)
}

/// [`run`] as a whole run, one shard or a merge.
pub(crate) fn run_mode(
    args: &Request,
    resume: bool,
    mode: SweepMode,
) -> Result<super::RunSummary, RunError> {
    let (study, text) = check_run(args, mode.shard().is_some())?;
    with_model!(study, run_with(args, &study, &text, resume, false, mode))
}

/// Loads a `run` study and validates every analysis before any computation; with `sharded`,
/// also refuses continuation sweeps (a branch is serial).
fn check_run(args: &Request, sharded: bool) -> Result<(Study, String), RunError> {
    if args.study.is_none() {
        return Err(RunError::Input("`run` needs a study file".into()));
    }
    let (study, text) = load(args)?;
    if study.analyses.is_empty() {
        return Err(RunError::Input("the study lists no [[analysis]]".into()));
    }
    for a in &study.analyses {
        match a {
            Analysis::Bifurcation { param, values, .. }
            | Analysis::Orbits { param, values, .. }
            | Analysis::Diagnostics {
                at: Some((param, values)),
                ..
            } => check_values(&study, param, values)?,
            Analysis::Map { x, y, .. } => check_grid(&study, x, y)?,
            Analysis::Simulate { .. } | Analysis::Section { .. } | Analysis::Diagnostics { .. } => {
            }
        }
        if let Analysis::Bifurcation {
            name, continuation, ..
        } = a
        {
            if sharded && *continuation != Continuation::None {
                return Err(refuse_shard_of_continuation(
                    &format!("analysis `{name}`"),
                    *continuation,
                ));
            }
        }
    }
    Ok((study, text))
}

/// Checks that `gearwhirl run --shard` would accept the study (for `gearwhirl slurm`, before
/// anything is submitted): a water-gear-rotor study file whose analyses are valid and whose
/// sweeps start fresh.
pub(crate) fn check_shardable(args: &Request) -> Result<(), RunError> {
    let info = super::select(args, "run", super::ROTOR)?;
    if info.family != crate::family::FamilyKind::WaterGearRotor {
        return Err(RunError::Input(format!(
            "--shard is available for the water-gear-rotor family only, not preset `{}`",
            info.name
        )));
    }
    check_run(args, true).map(|_| ())
}

fn run_with<M: RotorModel<N>, const N: usize, const N2: usize>(
    args: &Request,
    study: &Study,
    text: &str,
    resume: bool,
    maps_only: bool,
    mode: SweepMode,
) -> Result<super::RunSummary, RunError> {
    let clock = Instant::now();
    warn_if_not_stroboscopic(&study.build::<M, N>()?);
    let dir = args.out_or_default("run");
    if let Some(shard) = mode.shard() {
        return run_shard::<M, N, N2>(args, study, text, resume, maps_only, shard, &dir, clock);
    }
    let mut out = OutDir::create(&dir)?;
    let mut results = Vec::new();
    for a in &study.analyses {
        if maps_only && !matches!(a, Analysis::Map { .. }) {
            continue;
        }
        match a {
            Analysis::Map { name, x, y, mle } => {
                note!(
                    "{name}: {} × {} map over {} × {} values",
                    x.0.short(),
                    y.0.short(),
                    x.1.len(),
                    y.1.len()
                );
                let store = store_for(&dir, name, resume)?;
                let (d, _) = map_points::<M, N, N2>(study, x, y, *mle, &store, mode)?;
                results.push(write_map::<M, N, N2>(&mut out, name, study, x, y, &d)?);
            }
            Analysis::Bifurcation {
                name,
                param,
                values,
                continuation,
                signals,
                mle,
                waterfall,
            } => {
                note!("{name}: {} over {} values", param.label(), values.len());
                let store = store_for(&dir, name, resume)?;
                let (d, _) = sweep::<M, N, N2>(
                    study,
                    param,
                    values,
                    *continuation,
                    Some(&store),
                    *mle,
                    mode,
                )?;
                let signals = indices::<M, N, N2>(signals);
                let mut summary =
                    write_bifurcation::<M, N, N2>(&mut out, name, param, &d, &signals, study)?;
                if let Some(w) = waterfall {
                    let w = state_index::<M, N>(&format!("{name}.waterfall"), w)?;
                    summary["waterfall"] =
                        write_cascade::<M, N, N2>(&mut out, name, study, param, &d, w)?;
                }
                results.push(summary);
            }
            Analysis::Orbits {
                name,
                param,
                values,
                revolutions_shown,
            } => {
                note!("{name}: orbits at {} = {values:?}", param.short());
                results.push(orbits::<M, N, N2>(
                    &mut out,
                    name,
                    study,
                    param,
                    values,
                    *revolutions_shown,
                )?);
            }
            Analysis::Section {
                name,
                signal,
                value,
                direction,
                plot,
                points,
                dopri,
            } => {
                note!(
                    "{name}: DOPRI5 section {signal} = {value} ({direction:?}) at s = {}",
                    study.speed_ratio
                );
                results.push(section::<M, N, N2>(
                    &mut out,
                    name,
                    study,
                    (signal, *value, *direction),
                    plot,
                    *points,
                    dopri,
                )?);
            }
            Analysis::Diagnostics {
                name,
                signals,
                embedding,
                delay,
                at,
            } => match at {
                None => {
                    note!("{name}: chaos diagnostics at s = {}", study.speed_ratio);
                    results.push(super::series::diagnostics::<M, N, N2>(
                        &mut out, name, study, signals, *embedding, *delay,
                    )?);
                }
                Some((param, values)) => {
                    for v in values {
                        let s = study.at(param, *v)?;
                        let stem = format!("{name}-{}{v}", param.short());
                        note!("{stem}: chaos diagnostics at {} = {v}", param.short());
                        let mut r = super::series::diagnostics::<M, N, N2>(
                            &mut out, &stem, &s, signals, *embedding, *delay,
                        )?;
                        r["parameter"] = json!(param.short());
                        r["value"] = json!(v);
                        results.push(r);
                    }
                }
            },
            Analysis::Simulate { name, signals } => {
                note!("{name}: s = {}", study.speed_ratio);
                let model: M = study.build()?;
                let mut settings = study.response;
                settings.record_series = true;
                let r = run_response(&model, study.initial_state_of(&model)?, &settings);
                let mut summary = response_summary(&model, &r, study.tolerance);
                if r.report.status.is_ok() {
                    write_simulation::<M, N, N2>(
                        &mut out,
                        name,
                        study,
                        &r,
                        &indices::<M, N, N2>(signals),
                    )?;
                }
                summary["kind"] = json!("simulate");
                summary["name"] = json!(name);
                results.push(summary);
            }
        }
    }
    let results = Value::Array(results);
    out.manifest("run", text, results.clone(), clock.elapsed().as_secs_f64())?;
    if args.json {
        print_json(&json!({ "analyses": results, "out": dir.display().to_string() }));
    }
    let wall_seconds = clock.elapsed().as_secs_f64();
    note!("done in {wall_seconds:.1} s; results in {}", dir.display());
    Ok(super::RunSummary {
        out: dir,
        results,
        wall_seconds,
    })
}

/// One shard of `run` (or `map`): only this shard's points of every sweep and map, then the
/// shard file. The other analyses (orbits, sections, diagnostics, simulations) are left to the
/// merge, which runs them as a single-machine run does.
fn run_shard<M: RotorModel<N>, const N: usize, const N2: usize>(
    args: &Request,
    study: &Study,
    text: &str,
    resume: bool,
    maps_only: bool,
    shard: Shard,
    dir: &Path,
    clock: Instant,
) -> Result<super::RunSummary, RunError> {
    let mode = SweepMode::Shard(shard);
    let mut sweeps = Vec::new();
    for a in &study.analyses {
        match a {
            Analysis::Map { name, x, y, mle } => {
                note!(
                    "{name}: shard {shard} of a {} × {} map",
                    x.1.len(),
                    y.1.len()
                );
                let store = store_for(dir, name, resume)?;
                let (d, fp) = map_points::<M, N, N2>(study, x, y, *mle, &store, mode)?;
                sweeps.push(shard_sweep(name, "map", fp, x.1.len() * y.1.len(), d));
            }
            Analysis::Bifurcation {
                name,
                param,
                values,
                continuation,
                mle,
                ..
            } if !maps_only => {
                note!("{name}: shard {shard} of {} values", values.len());
                let store = store_for(dir, name, resume)?;
                let (d, fp) = sweep::<M, N, N2>(
                    study,
                    param,
                    values,
                    *continuation,
                    Some(&store),
                    *mle,
                    mode,
                )?;
                sweeps.push(shard_sweep(name, "bifurcation", fp, values.len(), d));
            }
            _ if maps_only => {}
            other => note!(
                "{}: not a sweep; computed by `gearwhirl merge`",
                analysis_name(other)
            ),
        }
    }
    let command = if maps_only {
        ShardCommand::Map
    } else {
        ShardCommand::Run
    };
    let summary = finish_shard(dir, shard, study, text, command, sweeps, args.json)?;
    Ok(super::RunSummary {
        out: dir.to_path_buf(),
        results: summary,
        wall_seconds: clock.elapsed().as_secs_f64(),
    })
}

/// The `name` of an analysis.
fn analysis_name(a: &Analysis) -> &str {
    match a {
        Analysis::Map { name, .. }
        | Analysis::Bifurcation { name, .. }
        | Analysis::Orbits { name, .. }
        | Analysis::Section { name, .. }
        | Analysis::Diagnostics { name, .. }
        | Analysis::Simulate { name, .. } => name,
    }
}

/// A hyperplane Poincaré section by DOPRI5 at the study's operating point.
fn section<M: RotorModel<N>, const N: usize, const N2: usize>(
    out: &mut OutDir,
    name: &str,
    study: &Study,
    (signal, value, direction): (&str, f64, crate::integrate::events::Direction),
    plot: &[String; 2],
    points: usize,
    dopri: &crate::integrate::dopri::DopriConfig,
) -> Result<Value, RunError> {
    use crate::analysis::section::hyperplane_section;
    let model: M = study.build()?;
    let x0 = study.initial_state_of(&model)?;
    let idx = indices::<M, N, N2>(&[signal.to_string()])[0];
    let tau = std::f64::consts::TAU;
    let st = &study.response;
    let r = hyperplane_section(
        &model,
        x0,
        st.transient_revolutions as f64 * tau,
        st.recorded_revolutions as f64 * tau,
        (idx, value, direction),
        points,
        dopri,
        st.divergence_bound,
    );
    let status = if r.transient.status.is_ok() {
        &r.report.status
    } else {
        &r.transient.status
    };
    let mut summary = json!({
        "kind": "section",
        "name": name,
        "status": status.label(),
        "status_detail": if status.is_ok() { String::new() } else { status.to_string() },
        "points": r.points.len(),
        "accepted_steps": r.transient.accepted_steps + r.report.accepted_steps,
        "rejected_steps": r.transient.rejected_steps + r.report.rejected_steps,
    });
    if r.is_ok() {
        let names = M::state_names();
        let mut header = vec!["tau"];
        header.extend(names.iter());
        let mut flat = Vec::with_capacity(r.points.len() * (N + 1));
        for p in &r.points {
            flat.push(p.t);
            flat.extend_from_slice(&p.x);
        }
        let csv = format!("{name}.csv");
        out.csv_flat(&csv, &header, &flat)?;
        summary["file"] = json!(csv);
        let pair = indices::<M, N, N2>(&plot[..]);
        let pts: Vec<(f64, f64)> = r
            .points
            .iter()
            .map(|p| (p.x[pair[0]], p.x[pair[1]]))
            .collect();
        let title = format!(
            "Hyperplane section {signal} = {value} ({direction:?}), s = {}, DOPRI5 rtol {:.0e}",
            study.speed_ratio, dopri.rtol
        );
        let paths = figures::section(
            &out.dir,
            name,
            &title,
            (names[pair[0]], names[pair[1]]),
            pts,
            study,
        )?;
        out.figures(&paths);
    } else {
        note!("{name}: {status}");
    }
    Ok(summary)
}

/// Orbit/Poincaré panels at a list of values (run in parallel, collected in order).
fn orbits<M: RotorModel<N>, const N: usize, const N2: usize>(
    out: &mut OutDir,
    name: &str,
    study: &Study,
    param: &SweepParameter,
    values: &[f64],
    revolutions_shown: u32,
) -> Result<Value, RunError> {
    use rayon::prelude::*;
    let bar = report::bar(values.len() as u64, "orbits");
    let runs: Vec<Result<(Study, M, Response<N>), RunError>> = values
        .par_iter()
        .map(|&v| {
            let s = study.at(param, v)?;
            let m: M = s.build()?;
            let mut settings: ResponseSettings = s.response;
            settings.record_series = true;
            let r = run_response(&m, s.initial_state_of(&m)?, &settings);
            bar.inc(1);
            Ok((s, m, r))
        })
        .collect();
    bar.finish_and_clear();
    let mut cases = Vec::new();
    let mut summaries = Vec::new();
    for (v, run) in values.iter().zip(runs) {
        let (s, model, r) = run?;
        let mut summary = response_summary(&model, &r, s.tolerance);
        summary["value"] = json!(v);
        summaries.push(summary);
        if r.report.status.is_ok() {
            let stem = format!("{name}-{v}");
            let signals = indices::<M, N, N2>(&["x_b".into(), "x_g".into(), "x_r".into()]);
            write_simulation::<M, N, N2>(out, &stem, &s, &r, &signals)?;
        }
        cases.push((*v, r));
    }
    let paths = figures::orbits(
        &out.dir,
        name,
        param,
        &cases,
        revolutions_shown,
        study,
        M::bodies(),
    )?;
    out.figures(&paths);
    Ok(json!({ "kind": "orbits", "name": name, "parameter": param.short(), "points": summaries }))
}

/// `gearwhirl lyapunov` on a model: Benettin MLE (renormalised once per revolution over
/// `integration.recorded_revolutions` after `transient_revolutions`), and with `--spectrum` the
/// QR spectrum (re-orthonormalised ten times per revolution, finite-difference Jacobian).
pub fn lyapunov(args: &Request, spectrum: bool, separation: f64) -> Result<(), RunError> {
    if super::reference::selected(args)? {
        return super::reference::lyapunov(args, spectrum);
    }
    let (study, text) = load(args)?;
    if !(separation.is_finite() && separation > 0.0 && separation < 1.0) {
        return Err(RunError::Input(format!(
            "--separation = {separation} is out of range: allowed (0, 1) (units of C)"
        )));
    }
    with_model!(
        study,
        lyapunov_with(args, &study, &text, spectrum, separation)
    )
}

fn lyapunov_with<M: RotorModel<N>, const N: usize, const N2: usize>(
    args: &Request,
    study: &Study,
    text: &str,
    spectrum: bool,
    separation: f64,
) -> Result<(), RunError> {
    use crate::analysis::lyapunov::{
        benettin_flow, spectrum_flow, BenettinSettings, JacobianSource, QrSettings, TimeBase,
    };
    use crate::integrate::rk4::Rk4Config;
    let clock = Instant::now();
    let model: M = study.build()?;
    let x0 = study.initial_state_of(&model)?;
    let st = &study.response;
    let cfg = Rk4Config {
        step: st.step(),
        mode: st.mode,
    };
    let mut bs = BenettinSettings::revolutions(
        st.steps_per_revolution,
        st.transient_revolutions as u64,
        st.recorded_revolutions as u64,
    );
    bs.initial_separation = separation;
    bs.time_base = TimeBase::SpinAngle;
    note!(
        "Benettin MLE at s = {}: {} + {} revolutions, renormalised every revolution",
        study.speed_ratio,
        st.transient_revolutions,
        st.recorded_revolutions
    );
    let est = benettin_flow::<M, N, N2>(&model, 0.0, x0, &cfg, &bs)
        .map_err(|e| RunError::Compute(format!("Lyapunov exponent: {e}")))?;
    let mut summary = json!({
        "speed_ratio": study.speed_ratio,
        "mle": est.mle,
        "unit": est.unit,
        "mle_per_revolution": est.per_revolution,
        "per_revolution_unit": est.per_revolution_unit,
        "mle_standard_error": est.standard_error.is_finite().then_some(est.standard_error),
        "mle_blocks": est.blocks,
        "method": est.method,
        "nonsmooth_handling": est.nonsmooth_handling,
        "initial_separation": separation,
        "revolutions_measured": st.recorded_revolutions,
    });
    let mut spec = None;
    if spectrum {
        let per_rev = 10u32.min(st.steps_per_revolution).max(1);
        let interval = (st.steps_per_revolution / per_rev).max(1);
        let qs = QrSettings {
            reorthonormalisation_interval: interval,
            transient_intervals: st.transient_revolutions as u64 * per_rev as u64,
            measured_intervals: st.recorded_revolutions as u64 * per_rev as u64,
            jacobian: JacobianSource::FiniteDifference,
            record_every: per_rev as u64,
            time_base: TimeBase::SpinAngle,
        };
        note!(
            "QR spectrum ({} exponents of the evolving states, fixed RK4 step Δτ = {:.6})",
            model.evolving_states().iter().filter(|&&m| m).count(),
            st.step()
        );
        let sp = spectrum_flow(&model, 0.0, x0, st.step(), &qs)
            .map_err(|e| RunError::Compute(format!("Lyapunov spectrum: {e}")))?;
        summary["spectrum"] = json!(sp.exponents);
        summary["spectrum_unit"] = json!(sp.unit);
        summary["spectrum_per_revolution"] = json!(sp.per_revolution);
        summary["spectrum_sum"] = json!(sp.sum);
        summary["kaplan_yorke_dimension"] = json!(sp.kaplan_yorke_dimension);
        summary["spectrum_method"] = json!(sp.method);
        summary["spectrum_nonsmooth_handling"] = json!(sp.nonsmooth_handling);
        summary["spectrum_max_stability_ratio"] = json!(sp.max_stability_ratio);
        spec = Some(sp);
    }
    if let Some(dir) = &args.out {
        let mut out = OutDir::create(dir)?;
        let rows: Vec<Vec<f64>> = est
            .convergence
            .iter()
            .map(|&(t, l)| vec![t / std::f64::consts::TAU, l])
            .collect();
        out.csv(
            "lyapunov-convergence.csv",
            &["revolution", "mle_per_tau"],
            &rows,
        )?;
        let pts: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[1])).collect();
        let paths = figures::convergence(&out.dir, "lyapunov-convergence", study, pts, &est.unit)?;
        out.figures(&paths);
        if let Some(sp) = &spec {
            let cols: Vec<String> = std::iter::once("revolution".to_string())
                .chain((1..=sp.exponents.len()).map(|k| format!("lambda_{k}")))
                .collect();
            let cols: Vec<&str> = cols.iter().map(|c| c.as_str()).collect();
            let rows: Vec<Vec<f64>> = sp
                .convergence
                .iter()
                .map(|(t, l)| {
                    std::iter::once(t / std::f64::consts::TAU)
                        .chain(l.iter().copied())
                        .collect()
                })
                .collect();
            out.csv("lyapunov-spectrum-convergence.csv", &cols, &rows)?;
        }
        summary["files"] = json!(out.files.clone());
        out.manifest(
            "lyapunov",
            text,
            summary.clone(),
            clock.elapsed().as_secs_f64(),
        )?;
    }
    if args.json {
        print_json(&summary);
    } else {
        note!("{est}");
        if let Some(sp) = &spec {
            note!("{sp}");
        }
    }
    Ok(())
}

/// Simulates the study's operating point and returns the recorded series of `names`
/// (name, samples, sample interval in τ, unit).
/// The signals `names` of a `simulate` run of the study's model, sampled every
/// `output.series_every` output steps (so one revolution is
/// `⌈steps_per_revolution / every⌉` samples: their origin for the time-series defaults).
pub(crate) fn simulated_signals(study: &Study, names: &[&str]) -> Result<Vec<Signal>, RunError> {
    with_model!(study, simulated_signals_with(study, names))
}

fn simulated_signals_with<M: RotorModel<N>, const N: usize, const N2: usize>(
    study: &Study,
    names: &[&str],
) -> Result<Vec<Signal>, RunError> {
    let model: M = study.build()?;
    let mut settings = study.response;
    settings.record_series = true;
    note!(
        "simulating s = {} ({} + {} revolutions) for the series",
        study.speed_ratio,
        settings.transient_revolutions,
        settings.recorded_revolutions
    );
    let r = run_response(&model, study.initial_state_of(&model)?, &settings);
    if !r.report.status.is_ok() {
        return Err(RunError::Compute(format!("simulation {}", r.report.status)));
    }
    let series = r.series.expect("recorded");
    let dt = settings.step() * series.every as f64;
    let origin = crate::analysis::timeseries::SeriesOrigin::model(
        settings.steps_per_revolution,
        series.every,
    );
    let owned: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    Ok(indices::<M, N, N2>(&owned)
        .into_iter()
        .zip(names)
        .map(|(i, n)| Signal {
            name: n.to_string(),
            values: series.column(i),
            sample_interval: dt,
            unit: "unit τ".to_string(),
            origin,
        })
        .collect())
}

/// `gearwhirl keys`: every study key with its default.
pub fn keys() -> Result<(), RunError> {
    let text =
        toml::to_string(&RawStudy::minimal()).map_err(|e| RunError::Compute(e.to_string()))?;
    emit!("# Every key of a study file, with its default value (units in the key names).");
    emit!(
        "# Optional, not set by default: parameters.water_temperature_c (0-100 °C) replaces \
         viscosity_pa_s by the Vogel law of water."
    );
    emit!(
        "# [initial] takes state names: {}",
        crate::model::water_gear_rotor_extended::EXTENDED_STATE_NAMES.join(", ")
    );
    emit!("{text}");
    Ok(())
}
