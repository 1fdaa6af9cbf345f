//! The study runner: every command of the `gearwhirl` program as a library function, so that
//! the command line and any binding (Python) run the same code.
//!
//! A [`Request`] says where the study comes from (a study file or a `--preset`), its `--set`
//! overrides, the output folder and whether to print a JSON summary. Each command function
//! ([`simulate`], [`run`], [`bifurcation`], [`map`], [`lyapunov`], [`dimension`], [`embed`],
//! [`equilibrium`], [`stability`], [`response`], [`bearing()`], [`keys`]) looks the preset up in the registry
//! ([`crate::family::PRESETS`]), refuses a command the preset's family does not take (naming the
//! ones it does), and hands the request to that family's runner:
//!
//! | family | module |
//! |---|---|
//! | seed-000 water-gear-rotor | [`rotor`] (study runner, sweeps, maps, diagnostics, Lyapunov) |
//! | seed-001 backlash-gear-pair | [`gear_pair`], [`gear_pair_chaos`] |
//! | Kahraman–Singh reference | [`kahraman_singh`] |
//! | chaos reference systems | [`reference`](mod@reference) |
//! | journal bearing (static) | [`bearing`](mod@bearing) |
//!
//! Results are written below the output folder (data as CSV/NPY, figures as PNG/SVG through
//! `gearwhirl-plot`, and a `manifest.json` with the study echoed, the files, timings and the
//! results, see [`output::OutDir`]). Messages, warnings, progress and the printed summary go
//! through the process-wide [`report::Reporter`] (stderr/stdout by default; the command line
//! installs progress bars, a binding can capture them). Bad input is
//! [`RunError::Input`] and is detected before anything is written; a failed computation is
//! [`RunError::Compute`].
//!
//! Adding a family means adding its model module, its study schema and runner module here, and
//! a registry entry in [`crate::family::PRESETS`] with the commands it takes; the dispatch below
//! routes by [`FamilyKind`].

use crate::error::InputError;
use crate::family::{self, FamilyKind, PresetInfo};
use std::path::PathBuf;

/// Writes a line of human-readable progress or a warning through the [`report::Reporter`]
/// (`eprintln!`-like).
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::runner::report::message(&format!($($arg)*))
    };
}

/// Writes a line of the command's printed output (a JSON summary, a key listing) through the
/// [`report::Reporter`] (`println!`-like).
macro_rules! emit {
    ($($arg:tt)*) => {
        $crate::runner::report::output(&format!($($arg)*))
    };
}

pub mod bearing;
pub mod figures;
pub mod gear_pair;
pub mod gear_pair_chaos;
pub mod kahraman_singh;
pub mod output;
pub mod reference;
pub mod report;
pub mod rotor;
pub mod series;
pub mod shard;
pub mod slurm;

pub use crate::analysis::bifurcation::Continuation;
pub use shard::{merge, Shard};

/// A failure of a command: bad input (the message names the field and the allowed range;
/// nothing has been written) or a failed computation (diverged, could not write, ...).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RunError {
    /// Bad input, with the message naming the field.
    Input(String),
    /// The computation failed.
    Compute(String),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Input(m) | RunError::Compute(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for RunError {}

impl From<InputError> for RunError {
    fn from(e: InputError) -> Self {
        RunError::Input(e.to_string())
    }
}

/// Where a study comes from, its overrides and where its results go: the arguments every
/// command shares.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Request {
    /// Study file (TOML). Without it, `preset` (default per command) is used.
    pub study: Option<PathBuf>,
    /// Preset to start from when no study file is given.
    pub preset: Option<String>,
    /// `KEY=VALUE` overrides of study keys, e.g. `model.speed_ratio=0.5`.
    pub sets: Vec<String>,
    /// Output folder for data, figures and manifest.json (default `gearwhirl-out/<study stem>`
    /// for the commands that always write).
    pub out: Option<PathBuf>,
    /// Print one JSON summary object (through [`report::output`]).
    pub json: bool,
    /// Worker threads asked for (validated here; the pool itself is configured by the caller).
    pub threads: Option<usize>,
}

impl Request {
    /// The `KEY=VALUE` pairs, trimmed; an override without `=` is bad input.
    pub fn set_pairs(&self) -> Result<Vec<(String, String)>, RunError> {
        self.sets
            .iter()
            .map(|s| {
                s.split_once('=')
                    .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                    .ok_or_else(|| RunError::Input(format!("--set `{s}`: expected KEY=VALUE")))
            })
            .collect()
    }

    /// Whether the request names the preset `name`: by `preset`, or by the `preset = "…"` of
    /// the study file when there is no `preset`.
    pub fn names_preset(&self, name: &str) -> bool {
        self.preset_name().is_some_and(|p| p == name)
    }

    /// The output folder: `out`, else `gearwhirl-out/<study file stem>` (or `<stem>` without a
    /// study file).
    pub fn out_or_default(&self, stem: &str) -> PathBuf {
        self.out.clone().unwrap_or_else(|| {
            let study = self
                .study
                .as_ref()
                .and_then(|p| p.file_stem())
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| stem.to_string());
            PathBuf::from("gearwhirl-out").join(study)
        })
    }

    /// The preset the request names: `preset`, else the study file's `preset = "…"`
    /// (`water-gear-rotor` for a readable file without one), else `None`. An unreadable file
    /// gives `None`: the family's loader reports it.
    fn preset_name(&self) -> Option<String> {
        match (&self.study, &self.preset) {
            (_, Some(p)) => Some(p.clone()),
            (Some(path), None) => std::fs::read_to_string(path).ok().map(|t| {
                family::preset_of_toml(&t).unwrap_or_else(|| family::PRESETS[0].name.into())
            }),
            (None, None) => None,
        }
    }
}

/// A measured series and its embedding (the `--data`, `--column`, `--embedding` and `--delay`
/// options of `lyapunov`, `dimension` and `embed`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DataOptions {
    /// A series file: CSV with a header row, or NPY (1-D, or 2-D with `column` as an index).
    pub data: Option<PathBuf>,
    /// The column: a CSV header name (or index), or a 2-D NPY column index; with a reference
    /// preset, a state name.
    pub column: Option<String>,
    /// Embedding dimension m (default 4).
    pub embedding: Option<usize>,
    /// Delay in samples (default: data-driven, see [`crate::analysis::timeseries::defaults`]).
    pub delay: Option<usize>,
}

impl DataOptions {
    fn args(&self) -> series::DataArgs<'_> {
        series::DataArgs {
            data: self.data.as_ref(),
            column: self.column.as_deref(),
        }
    }
}

/// Largest-exponent estimators for measured series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DataMethod {
    /// Rosenstein et al. (1993).
    #[default]
    Rosenstein,
    /// Kantz (1994).
    Kantz,
}

/// A one-parameter sweep (`bifurcation`).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRequest {
    /// Swept parameter (family-specific names, e.g. `s`, `xi_r`, `pinion_speed_rpm`).
    pub param: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (≥ 1).
    pub steps: usize,
    /// Initial state of each point.
    pub continuation: Continuation,
    /// Reuse points already saved in the output folder.
    pub resume: bool,
    /// Also the largest Lyapunov exponent of every point.
    pub mle: bool,
    /// Gear pair over `pinion_speed_rpm`: also the spectrum cascade of this signal.
    pub waterfall: Option<String>,
    /// `--shard K/N`: compute only this shard's points (see [`run`]).
    pub shard: Option<Shard>,
}

/// A model's Lyapunov exponent (`lyapunov`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LyapunovRequest {
    /// Also the full spectrum (QR method).
    pub spectrum: bool,
    /// Initial separation of the two Benettin trajectories (units of C for the rotor).
    pub separation: f64,
    /// A measured series instead of a model.
    pub data: DataOptions,
    /// Sample interval of the data series (exponent per unit time; default per sample).
    pub sample_interval: Option<f64>,
    /// Estimator for data.
    pub method: DataMethod,
}

/// A correlation dimension (`dimension`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DimensionRequest {
    /// The series (or the model's signals when `data.data` is `None`).
    pub data: DataOptions,
    /// Theiler window in samples.
    pub theiler: Option<usize>,
    /// Radii `LO:HI:COUNT` (standard deviations).
    pub radii: Option<String>,
}

/// Frequency–amplitude curves (`response`).
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseRequest {
    /// `pinion_speed_rpm` or `input_torque_nm` (gear pair), `frequency_ratio` (Kahraman–Singh).
    pub param: String,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values.
    pub steps: usize,
    /// Sweep up only.
    pub one_way: bool,
}

/// Prints one JSON object through the reporter (the `--json` summary).
pub(crate) fn print_json(v: &serde_json::Value) {
    emit!("{}", serde_json::to_string(v).expect("serialisable"));
}

/// The family study of a request: parsed from the study file (its text and path given to
/// `load`) or from the preset's defaults (`None`), with the `--set`s applied; returned with its
/// TOML echo for the manifest. A study file and a preset together are bad input.
pub(crate) fn load_study<T: serde::Serialize>(
    req: &Request,
    load: impl FnOnce(Option<&str>, &str, &[(String, String)]) -> Result<T, InputError>,
) -> Result<(T, String), RunError> {
    let sets = req.set_pairs()?;
    let study = match (&req.study, &req.preset) {
        (Some(_), Some(_)) => {
            return Err(RunError::Input(
                "give either a study file or --preset, not both".into(),
            ))
        }
        (Some(path), None) => {
            let text = std::fs::read_to_string(path).map_err(|e| {
                RunError::Input(format!("cannot read study file {}: {e}", path.display()))
            })?;
            load(Some(&text), &path.display().to_string(), &sets)?
        }
        (None, _) => load(None, "--preset", &sets)?,
    };
    let text = toml::to_string(&study).map_err(|e| RunError::Compute(e.to_string()))?;
    Ok((study, text))
}

/// The registry entry the request selects for `command`: its preset (or `default` when it
/// names none), refused when unknown or when its family does not take `command`, and refused
/// when its `out` folder cannot be used ([`output::check_out_dir`]): every command calls this
/// first, so a bad `--out` is reported before any computation.
pub fn select(
    req: &Request,
    command: &str,
    default: &str,
) -> Result<&'static PresetInfo, RunError> {
    let name = req.preset_name().unwrap_or_else(|| default.to_string());
    let info = family::preset(&name)?;
    family::require_command(info, command)?;
    if let Some(out) = &req.out {
        output::check_out_dir(out)?;
    }
    Ok(info)
}

const ROTOR: &str = "water-gear-rotor";
const GEAR_PAIR: &str = "backlash-gear-pair";

/// `gearwhirl simulate`: one operating point (section, series, spectra, orbits).
pub fn simulate(req: &Request) -> Result<(), RunError> {
    match select(req, "simulate", ROTOR)?.family {
        FamilyKind::BacklashGearPair => gear_pair::simulate(req),
        FamilyKind::Reference => reference::simulate(req),
        _ => rotor::simulate(req),
    }
}

/// What a `run` of a study file wrote: its folder, the results (as in the manifest) and the
/// wall time.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// The output folder.
    pub out: PathBuf,
    /// One JSON object per analysis, in study order (the manifest's `results`).
    pub results: serde_json::Value,
    /// Wall time of the run, in seconds.
    pub wall_seconds: f64,
}

/// `gearwhirl run STUDY`: every `[[analysis]]` of the study file, with figures and a manifest.
/// `resume` reuses sweep points saved by an interrupted run. `shard = Some(K/N)` (`--shard`)
/// computes only the shard's points of every fresh-start sweep and map and writes
/// `OUT/shard-K-of-N.json` instead (no figures, no manifest; see [`shard`](mod@shard)); the
/// water-gear-rotor family only.
pub fn run(req: &Request, resume: bool, shard: Option<Shard>) -> Result<RunSummary, RunError> {
    let info = select(req, "run", ROTOR)?;
    match (info.family, shard) {
        (FamilyKind::BacklashGearPair, None) => gear_pair::run(req),
        (FamilyKind::WaterGearRotor, Some(shard)) => {
            rotor::run_mode(req, resume, shard::SweepMode::Shard(shard))
        }
        (_, Some(_)) => Err(refuse_shard(info.name)),
        (_, None) => rotor::run(req, resume),
    }
}

/// `gearwhirl map STUDY`: the study's two-parameter maps (seed 000); `shard` as in [`run`].
pub fn map(req: &Request, resume: bool, shard: Option<Shard>) -> Result<RunSummary, RunError> {
    select(req, "map", ROTOR)?;
    match shard {
        Some(shard) => rotor::map_mode(req, resume, shard::SweepMode::Shard(shard)),
        None => rotor::map(req, resume),
    }
}

/// `--shard K/N` for a family whose sweeps keep no point store (refused before computing).
fn refuse_shard(preset: &str) -> RunError {
    RunError::Input(format!(
        "--shard is available for the water-gear-rotor family only: the sweeps of preset \
         `{preset}` keep no point store to shard and merge; run without --shard"
    ))
}

/// `gearwhirl bifurcation`: a one-parameter sweep sampled on the family's section.
/// `s.shard` as in [`run`]; a sharded continuation sweep is refused (a branch is serial).
pub fn bifurcation(req: &Request, s: &SweepRequest) -> Result<(), RunError> {
    let info = select(req, "bifurcation", ROTOR)?;
    match (info.family, s.shard) {
        (FamilyKind::BacklashGearPair, None) => gear_pair_chaos::bifurcation(
            req,
            &s.param,
            s.from,
            s.to,
            s.steps,
            s.continuation,
            s.resume,
            s.mle,
            s.waterfall.as_deref(),
        ),
        (FamilyKind::WaterGearRotor, Some(shard)) => rotor::bifurcation_mode(
            req,
            &s.param,
            s.from,
            s.to,
            s.steps,
            s.continuation,
            s.resume,
            s.mle,
            s.waterfall.as_deref(),
            shard::SweepMode::Shard(shard),
        ),
        (_, Some(_)) => Err(refuse_shard(info.name)),
        (_, None) => rotor::bifurcation(
            req,
            &s.param,
            s.from,
            s.to,
            s.steps,
            s.continuation,
            s.resume,
            s.mle,
            s.waterfall.as_deref(),
        ),
    }
}

/// `gearwhirl lyapunov`: a model's largest exponent (and spectrum), or a measured series'.
pub fn lyapunov(req: &Request, l: &LyapunovRequest) -> Result<(), RunError> {
    let family = select(req, "lyapunov", ROTOR)?.family;
    match family {
        FamilyKind::BacklashGearPair => {
            gear_pair_chaos::lyapunov(req, l.spectrum, l.separation, l.data.data.is_some())
        }
        _ if l.data.data.is_some() => series::lyapunov_data(
            req,
            &l.data.args(),
            l.data.embedding,
            l.data.delay,
            l.sample_interval,
            l.method,
        ),
        _ => rotor::lyapunov(req, l.spectrum, l.separation),
    }
}

/// `gearwhirl dimension`: the correlation dimension D₂ of a series or of a model's signals.
pub fn dimension(req: &Request, d: &DimensionRequest) -> Result<(), RunError> {
    match select(req, "dimension", ROTOR)?.family {
        FamilyKind::BacklashGearPair => gear_pair_chaos::dimension(
            req,
            d.data.data.is_some(),
            d.data.column.as_deref(),
            d.data.embedding,
            d.data.delay,
            d.theiler,
            d.radii.as_deref(),
        ),
        _ => series::dimension(
            req,
            &d.data.args(),
            d.data.embedding,
            d.data.delay,
            d.theiler,
            d.radii.as_deref(),
        ),
    }
}

/// `gearwhirl embed`: delay and embedding-dimension suggestions for a series.
pub fn embed(req: &Request, data: &DataOptions, max_dimension: usize) -> Result<(), RunError> {
    select(req, "embed", ROTOR)?;
    series::embed(req, &data.args(), max_dimension, data.delay)
}

/// `gearwhirl equilibrium`: the gear pair's quasistatic journal equilibrium.
pub fn equilibrium(req: &Request) -> Result<(), RunError> {
    select(req, "equilibrium", GEAR_PAIR)?;
    gear_pair::equilibrium(&gear_pair_request(req))
}

/// `gearwhirl stability`: the gear pair's linear stability and oil-whirl onset.
pub fn stability(req: &Request) -> Result<(), RunError> {
    select(req, "stability", GEAR_PAIR)?;
    gear_pair::stability(&gear_pair_request(req))
}

/// `gearwhirl response`: frequency–amplitude curves from up- and down-sweeps.
pub fn response(req: &Request, r: &ResponseRequest) -> Result<(), RunError> {
    match select(req, "response", GEAR_PAIR)?.family {
        FamilyKind::KahramanSingh => {
            kahraman_singh::response(req, &r.param, r.from, r.to, r.steps, r.one_way)
        }
        _ => gear_pair::response(
            &gear_pair_request(req),
            &r.param,
            r.from,
            r.to,
            r.steps,
            r.one_way,
        ),
    }
}

/// A gear-pair-only command with neither a study file nor a preset runs the gear pair's
/// defaults.
fn gear_pair_request(req: &Request) -> Request {
    let mut r = req.clone();
    if r.study.is_none() && r.preset.is_none() {
        r.preset = Some(GEAR_PAIR.into());
    }
    r
}

/// `gearwhirl bearing`: a static journal-bearing study (operating point, coefficients,
/// design curves, pressure profiles).
pub fn bearing(req: &Request) -> Result<(), RunError> {
    select(req, "bearing", "journal-bearing")?;
    let mut r = req.clone();
    if r.study.is_none() && r.preset.is_none() {
        r.preset = Some("journal-bearing".into());
    }
    bearing::bearing(&r)
}

/// `gearwhirl keys [--preset NAME]`: every study key of the preset's family with its default.
pub fn keys(preset: Option<&str>) -> Result<(), RunError> {
    let info = family::preset(preset.unwrap_or(ROTOR))?;
    family::require_command(info, "keys")?;
    match info.family {
        FamilyKind::BacklashGearPair => gear_pair::keys(),
        FamilyKind::KahramanSingh => kahraman_singh::keys(),
        FamilyKind::Reference => reference::keys(Some(info.name)),
        FamilyKind::WaterGearRotor => rotor::keys(),
        FamilyKind::JournalBearing => bearing::keys(),
    }
}
