//! `gearwhirl`: the command-line program. Argument parsing and glue only; the physics,
//! numerics and analyses live in the `gearwhirl` library and the figures in `gearwhirl-plot`.
//!
//! Exit codes: 0 success, 2 bad input (the field is named), 1 a failure of the computation.

mod commands;
mod figures;
mod gear_pair;
mod gear_pair_chaos;
mod kahraman_singh;
mod output;
mod progress;
mod reference;
mod series;

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

/// Nonlinear dynamics of geared rotor–journal-bearing systems.
#[derive(Parser, Debug)]
#[command(name = "gearwhirl", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// Where the study comes from, and overrides.
#[derive(Args, Debug, Clone)]
pub struct StudyArgs {
    /// Study file (TOML). Without it, `--preset` (default `water-gear-rotor`) is used.
    pub study: Option<PathBuf>,
    /// Preset to start from when no study file is given: `water-gear-rotor`, or a reference
    /// system with known answers (`lorenz`, `rossler`, `henon`, `logistic`, `duffing`,
    /// `linear-oscillator`; see `gearwhirl keys --preset NAME`).
    #[arg(long)]
    pub preset: Option<String>,
    /// Override a study key, e.g. `--set model.speed_ratio=0.5` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Output folder for data, figures and manifest.json.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON summary object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Worker threads for parallel work (default: all cores). Applies to every command:
    /// the global thread pool is configured once, before any work.
    #[arg(long)]
    pub threads: Option<usize>,
}

impl StudyArgs {
    /// The `--set KEY=VALUE` pairs, trimmed; a `--set` without `=` is bad input.
    pub fn set_pairs(&self) -> Result<Vec<(String, String)>, Failure> {
        self.sets
            .iter()
            .map(|s| {
                s.split_once('=')
                    .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                    .ok_or_else(|| Failure::Input(format!("--set `{s}`: expected KEY=VALUE")))
            })
            .collect()
    }

    /// Whether the arguments name the preset `name`: by `--preset`, or by the `preset = "…"`
    /// of the study file when there is no `--preset`.
    pub fn names_preset(&self, name: &str) -> bool {
        match (&self.study, &self.preset) {
            (_, Some(p)) => p == name,
            (Some(path), None) => std::fs::read_to_string(path)
                .ok()
                .and_then(|t| gearwhirl::family::preset_of_toml(&t))
                .is_some_and(|p| p == name),
            (None, None) => false,
        }
    }
}

/// A measured series and its embedding.
#[derive(Args, Debug, Clone)]
pub struct DataOpts {
    /// A series file: CSV with a header row, or NPY (1-D, or 2-D with --column as an index).
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// The column: a CSV header name (or index), or a 2-D NPY column index; with a reference
    /// `--preset`, a state name (overrides `analysis.signal`).
    #[arg(long)]
    pub column: Option<String>,
    /// Embedding dimension m (default 4).
    #[arg(long)]
    pub embedding: Option<usize>,
    /// Delay in samples (default for a --data series: the smaller of the first minimum of
    /// the mutual information and the autocorrelation delay; for a model signal: the
    /// autocorrelation delay, i.e. its first zero, else its first 1/e crossing).
    #[arg(long)]
    pub delay: Option<usize>,
}

/// Largest-exponent estimators for measured series.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum DataMethod {
    /// Rosenstein et al. (1993).
    Rosenstein,
    /// Kantz (1994).
    Kantz,
}

/// Continuation choices on the command line.
#[derive(ValueEnum, Debug, Clone, Copy)]
pub enum ContinuationArg {
    /// Fresh start at every point (parallel).
    None,
    /// Continue from the previous point, increasing values.
    Forward,
    /// Continue from the previous point, decreasing values.
    Backward,
    /// Both branches (reveals hysteresis).
    Both,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Integrate one operating point: section, time series, spectra, orbits.
    Simulate {
        #[command(flatten)]
        study: StudyArgs,
    },
    /// Bifurcation diagram over one parameter.
    Bifurcation {
        #[command(flatten)]
        study: StudyArgs,
        /// Swept parameter: `s`, `xi_r` (damping_ratio), `xi_b`, `xi_j`, `xi_g`, a [parameters] key or a dotted path.
        #[arg(long)]
        param: String,
        /// First value.
        #[arg(long, allow_hyphen_values = true)]
        from: f64,
        /// Last value.
        #[arg(long, allow_hyphen_values = true)]
        to: f64,
        /// Number of values.
        #[arg(long)]
        steps: usize,
        /// Initial state of each point.
        #[arg(long, value_enum, default_value = "none")]
        continuation: ContinuationArg,
        /// Finish an interrupted sweep: reuse the points already saved in the output folder.
        #[arg(long)]
        resume: bool,
        /// Also compute the largest Lyapunov exponent of every point (separates quasi-periodic
        /// from chaotic points; doubles the cost).
        #[arg(long)]
        mle: bool,
        /// Preset backlash-gear-pair with --param pinion_speed_rpm: also write the spectrum
        /// cascade of SIGNAL (`dte`, `x_p`, `y_p`, `x_g`, `y_g`) from the same runs.
        #[arg(long, value_name = "SIGNAL")]
        waterfall: Option<String>,
    },
    /// Run every analysis a study file lists.
    Run {
        #[command(flatten)]
        study: StudyArgs,
        /// Finish an interrupted run: reuse sweep points already saved in the output folder.
        #[arg(long)]
        resume: bool,
    },
    /// Largest Lyapunov exponent of a model (two-trajectory Benettin), and with --spectrum the
    /// full spectrum (QR of the tangent dynamics). Exponents per unit τ and per revolution.
    /// With a reference --preset: one tangent vector (or the QR spectrum), per unit time or per
    /// iteration, next to the known answer.
    Lyapunov {
        #[command(flatten)]
        study: StudyArgs,
        /// Also compute the full spectrum (QR method; finite-difference Jacobian for the rotor).
        #[arg(long)]
        spectrum: bool,
        /// Initial separation of the two Benettin trajectories (units of C).
        #[arg(long, default_value_t = 1e-8)]
        separation: f64,
        #[command(flatten)]
        data: DataOpts,
        /// Sample interval of the --data series (exponent per unit time; default: per sample).
        #[arg(long)]
        sample_interval: Option<f64>,
        /// Estimator for --data: Rosenstein (nearest neighbour) or Kantz (neighbours in a radius).
        #[arg(long, value_enum, default_value = "rosenstein")]
        method: DataMethod,
    },
    /// Correlation dimension D₂ (Grassberger–Procaccia) of a series, or of x_b, x_g, x_r of
    /// a simulated model, or of `analysis.signal` of a reference preset.
    Dimension {
        #[command(flatten)]
        study: StudyArgs,
        #[command(flatten)]
        data: DataOpts,
        /// Theiler window in samples (default: one mean period of a --data series, one
        /// revolution for a model signal).
        #[arg(long)]
        theiler: Option<usize>,
        /// Radii of the correlation sum: COUNT log-spaced radii from LO to HI standard
        /// deviations of the series, both ends included (0 < LO < HI, COUNT >= 2; default
        /// 0.01:1:32). The W7 workload uses 0.1:0.5:32.
        #[arg(long, value_name = "LO:HI:COUNT")]
        radii: Option<String>,
    },
    /// Delay (autocorrelation, mutual information) and embedding dimension (false nearest
    /// neighbours) suggestions for a series, for `analysis.signal` of a reference preset, or
    /// for x_b, x_g, x_r of a simulated model.
    Embed {
        #[command(flatten)]
        study: StudyArgs,
        #[command(flatten)]
        data: DataOpts,
        /// Largest embedding dimension tested.
        #[arg(long, default_value_t = 10)]
        max_dimension: usize,
    },
    /// Two-parameter maps (response class and MLE on a grid) listed in a study file.
    Map {
        #[command(flatten)]
        study: StudyArgs,
        /// Finish an interrupted map: reuse the cells already saved in the output folder.
        #[arg(long)]
        resume: bool,
    },
    /// List every study-file key with its default value (of the rotor, or of `--preset NAME`).
    Keys {
        /// A preset whose keys to list (default: the rotor preset).
        #[arg(long)]
        preset: Option<String>,
    },
    /// Quasistatic journal equilibrium of the gear pair (preset backlash-gear-pair): journal
    /// eccentricities and attitude angles, effective backlash, wedging.
    Equilibrium {
        #[command(flatten)]
        study: StudyArgs,
    },
    /// Linear stability and the oil-whirl onset of the gear pair (preset backlash-gear-pair),
    /// searched upward from `stability.lower_rpm` to `stability.upper_rpm` (default 60 000).
    Stability {
        #[command(flatten)]
        study: StudyArgs,
    },
    /// Frequency–amplitude curves: up- and down-sweeps with continuation (preset
    /// backlash-gear-pair): DTE peak-to-peak and RMS, journal amplitudes, contact fractions.
    Response {
        #[command(flatten)]
        study: StudyArgs,
        /// `pinion_speed_rpm` or `input_torque_nm`.
        #[arg(long)]
        param: String,
        /// First value.
        #[arg(long, allow_hyphen_values = true)]
        from: f64,
        /// Last value.
        #[arg(long, allow_hyphen_values = true)]
        to: f64,
        /// Number of values.
        #[arg(long)]
        steps: usize,
        /// Sweep up only (no down-sweep).
        #[arg(long)]
        one_way: bool,
    },
}

/// A CLI failure: bad input (exit 2) or a failed computation (exit 1).
#[derive(Debug)]
pub enum Failure {
    /// Bad input, with the message naming the field.
    Input(String),
    /// The computation failed (diverged, could not write, ...).
    Compute(String),
}

impl From<gearwhirl::error::InputError> for Failure {
    fn from(e: gearwhirl::error::InputError) -> Self {
        Failure::Input(e.to_string())
    }
}

impl Command {
    /// The `--threads` of the command (every command but `keys` takes the study arguments).
    fn threads(&self) -> Option<usize> {
        match self {
            Command::Simulate { study }
            | Command::Bifurcation { study, .. }
            | Command::Run { study, .. }
            | Command::Lyapunov { study, .. }
            | Command::Dimension { study, .. }
            | Command::Embed { study, .. }
            | Command::Map { study, .. }
            | Command::Equilibrium { study }
            | Command::Stability { study }
            | Command::Response { study, .. } => study.threads,
            Command::Keys { .. } => None,
        }
    }
}

/// Configures rayon's global pool with `--threads` before any parallel work, for every
/// command (the library's parallel loops all run on the global pool). Without the flag the
/// pool keeps rayon's default (one thread per core).
fn configure_threads(threads: Option<usize>) -> Result<(), Failure> {
    let Some(t) = threads else {
        return Ok(());
    };
    if t == 0 {
        return Err(Failure::Input(
            "--threads = 0 is out of range: allowed >= 1".into(),
        ));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(t)
        .build_global()
        .map_err(|e| Failure::Compute(format!("cannot start {t} worker threads: {e}")))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Err(f) = configure_threads(cli.command.threads()) {
        return report(f);
    }
    let result = match cli.command {
        Command::Simulate { study } if gear_pair::selected(&study) => gear_pair::simulate(&study),
        Command::Run { study, .. } if gear_pair::selected(&study) => gear_pair::run(&study),
        Command::Bifurcation {
            study,
            param,
            from,
            to,
            steps,
            continuation,
            resume,
            mle,
            waterfall,
        } if gear_pair::selected(&study) => gear_pair_chaos::bifurcation(
            &study,
            &param,
            from,
            to,
            steps,
            continuation,
            resume,
            mle,
            waterfall.as_deref(),
        ),
        Command::Lyapunov {
            study,
            spectrum,
            separation,
            data,
            ..
        } if gear_pair::selected(&study) => {
            gear_pair_chaos::lyapunov(&study, spectrum, separation, data.data.is_some())
        }
        Command::Dimension {
            study,
            data,
            theiler,
            radii,
        } if gear_pair::selected(&study) => gear_pair_chaos::dimension(
            &study,
            data.data.is_some(),
            data.column.as_deref(),
            data.embedding,
            data.delay,
            theiler,
            radii.as_deref(),
        ),
        Command::Keys { preset } if preset.as_deref() == Some(gear_pair_preset()) => {
            gear_pair::keys()
        }
        Command::Keys { preset }
            if preset.as_deref() == Some(gearwhirl::reference::kahraman_singh_study::PRESET) =>
        {
            kahraman_singh::keys()
        }
        Command::Response {
            study,
            param,
            from,
            to,
            steps,
            one_way,
        } if kahraman_singh::selected(&study) => {
            kahraman_singh::response(&study, &param, from, to, steps, one_way)
        }
        Command::Equilibrium { study } => {
            gear_pair_only(&study, "equilibrium").and_then(|s| gear_pair::equilibrium(&s))
        }
        Command::Stability { study } => {
            gear_pair_only(&study, "stability").and_then(|s| gear_pair::stability(&s))
        }
        Command::Response {
            study,
            param,
            from,
            to,
            steps,
            one_way,
        } => gear_pair_only(&study, "response")
            .and_then(|s| gear_pair::response(&s, &param, from, to, steps, one_way)),
        Command::Simulate { study } => commands::simulate(&study),
        Command::Bifurcation {
            study,
            param,
            from,
            to,
            steps,
            continuation,
            resume,
            mle,
            waterfall,
        } => {
            if waterfall.is_some() {
                return report(Failure::Input(
                    "--waterfall is available only for the backlash-gear-pair preset".into(),
                ));
            }
            commands::bifurcation(&study, &param, from, to, steps, continuation, resume, mle)
        }
        Command::Run { study, resume } => commands::run(&study, resume),
        Command::Lyapunov {
            study,
            spectrum,
            separation,
            data,
            sample_interval,
            method,
        } => {
            let d = series::DataArgs {
                data: data.data.as_ref(),
                column: data.column.as_deref(),
            };
            if data.data.is_some() {
                series::lyapunov_data(
                    &study,
                    &d,
                    data.embedding,
                    data.delay,
                    sample_interval,
                    method,
                )
            } else {
                commands::lyapunov(&study, spectrum, separation)
            }
        }
        Command::Dimension {
            study,
            data,
            theiler,
            radii,
        } => {
            let d = series::DataArgs {
                data: data.data.as_ref(),
                column: data.column.as_deref(),
            };
            series::dimension(
                &study,
                &d,
                data.embedding,
                data.delay,
                theiler,
                radii.as_deref(),
            )
        }
        Command::Embed {
            study,
            data,
            max_dimension,
        } => {
            let d = series::DataArgs {
                data: data.data.as_ref(),
                column: data.column.as_deref(),
            };
            series::embed(&study, &d, max_dimension, data.delay)
        }
        Command::Map { study, resume } => commands::map(&study, resume),
        Command::Keys { preset } => reference::keys(preset.as_deref()),
    };
    match result {
        Ok(code) => code,
        Err(f) => report(f),
    }
}

fn gear_pair_preset() -> &'static str {
    gearwhirl::gear_pair::study::PRESET
}

/// The arguments of a command that only the gear-pair family has: with neither a study file
/// nor `--preset`, the gear pair's defaults; another family's preset is refused, naming the
/// commands that take it.
fn gear_pair_only(args: &StudyArgs, command: &str) -> Result<StudyArgs, Failure> {
    if gear_pair::selected(args) {
        return Ok(args.clone());
    }
    let named = match (&args.study, &args.preset) {
        (None, None) => None,
        (_, Some(p)) => Some(p.clone()),
        (Some(path), None) => Some(
            std::fs::read_to_string(path)
                .ok()
                .and_then(|t| gearwhirl::family::preset_of_toml(&t))
                .unwrap_or_else(|| "water-gear-rotor".into()),
        ),
    };
    match named {
        None => {
            let mut a = args.clone();
            a.preset = Some(gear_pair_preset().into());
            Ok(a)
        }
        Some(p) => {
            let info = gearwhirl::family::preset(&p)?;
            gearwhirl::family::require_command(info, command)?;
            Err(Failure::Input(format!(
                "`gearwhirl {command}` for the preset `{p}` is not implemented in this version"
            )))
        }
    }
}

/// Prints a failure and returns its exit code (2 bad input, 1 computation).
fn report(f: Failure) -> ExitCode {
    match f {
        Failure::Input(m) => {
            eprintln!("error: {m}");
            ExitCode::from(2)
        }
        Failure::Compute(m) => {
            eprintln!("error: {m}");
            ExitCode::from(1)
        }
    }
}
