//! `gearwhirl`: the command-line program. Argument parsing only: every command is a function
//! of the library's study runner (`gearwhirl::runner`), which routes it by the preset registry
//! to its model family; the figures are drawn by `gearwhirl-plot` through the library.
//!
//! Exit codes: 0 success, 2 bad input (the field is named), 1 a failure of the computation.

mod progress;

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
    /// The library's request.
    fn request(&self) -> runner::Request {
        runner::Request {
            study: self.study.clone(),
            preset: self.preset.clone(),
            sets: self.sets.clone(),
            out: self.out.clone(),
            json: self.json,
            threads: self.threads,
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
        /// Compute only shard K of N of the fresh-start sweep points (indices i with
        /// i mod N = K-1) and write OUT/shard-K-of-N.json, no figures; join the shards with
        /// `gearwhirl merge`. Refused for continuation sweeps (a branch is serial).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
    /// Run every analysis a study file lists.
    Run {
        #[command(flatten)]
        study: StudyArgs,
        /// Finish an interrupted run: reuse sweep points already saved in the output folder.
        #[arg(long)]
        resume: bool,
        /// Compute only shard K of N of the fresh-start sweep points (indices i with
        /// i mod N = K-1) and write OUT/shard-K-of-N.json, no figures; join the shards with
        /// `gearwhirl merge`. Refused for continuation sweeps (a branch is serial).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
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
        /// Compute only shard K of N of the fresh-start sweep points (indices i with
        /// i mod N = K-1) and write OUT/shard-K-of-N.json, no figures; join the shards with
        /// `gearwhirl merge`. Refused for continuation sweeps (a branch is serial).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
    },
    /// Merge the shard files of a sharded `run`, `map` or `bifurcation` (`--shard K/N`) into
    /// exactly the output of a single-machine run (figures, data, manifest), computing no
    /// sweep point. All shards of one study and one N are needed, each once.
    Merge {
        /// The shard files (`shard-K-of-N.json`), in any order.
        #[arg(required = true, value_name = "SHARD_FILES")]
        files: Vec<PathBuf>,
        /// Output folder of the merged result.
        #[arg(long)]
        out: PathBuf,
        /// Print one JSON summary object on stdout.
        #[arg(long)]
        json: bool,
        /// Worker threads (for the analyses the merge computes: cascades, orbits, ...).
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Write (and with --submit submit) a SLURM array job that runs the study's N shards and a
    /// merge job that depends on it (`--dependency=afterok`). Layout: OUT/slurm-array.sh,
    /// OUT/slurm-merge.sh, OUT/shards/K, OUT/logs, merged result in OUT/result.
    Slurm {
        /// Study file (TOML) run by every task with `gearwhirl run --shard K/N`.
        study: PathBuf,
        /// Override a study key in every task (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Number of shards N (array tasks 1-N).
        #[arg(long)]
        shards: usize,
        /// SLURM partition of both jobs.
        #[arg(long)]
        partition: Option<String>,
        /// Time limit of each job, HH:MM:SS or D-HH:MM:SS.
        #[arg(long, value_name = "HH:MM:SS")]
        time: Option<String>,
        /// CPUs per task (each task's --threads).
        #[arg(long, default_value_t = 1)]
        cpus_per_task: usize,
        /// Folder of the scripts, shards, logs and result (default gearwhirl-out/<stem>-slurm).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Submit both jobs with sbatch (the merge after the array succeeded).
        #[arg(long)]
        submit: bool,
        /// Print one JSON summary object on stdout (scripts, job ids).
        #[arg(long)]
        json: bool,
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
    /// Static study of a finite-length journal bearing (preset journal-bearing): Reynolds
    /// solution with a named cavitation model at a given eccentricity or load, Sommerfeld
    /// number, attitude, minimum film, peak pressure, friction, flows, the eight stiffness and
    /// damping coefficients; optional design curves and pressure profiles for several L/D.
    Bearing {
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

use gearwhirl::runner::{self, RunError};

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
            | Command::Bearing { study }
            | Command::Response { study, .. } => study.threads,
            Command::Merge { threads, .. } => *threads,
            Command::Keys { .. } | Command::Slurm { .. } => None,
        }
    }
}

/// Configures rayon's global pool with `--threads` before any parallel work, for every
/// command (the library's parallel loops all run on the global pool). Without the flag the
/// pool keeps rayon's default (one thread per core).
fn configure_threads(threads: Option<usize>) -> Result<(), RunError> {
    let Some(t) = threads else {
        return Ok(());
    };
    if t == 0 {
        return Err(RunError::Input(
            "--threads = 0 is out of range: allowed >= 1".into(),
        ));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(t)
        .build_global()
        .map_err(|e| RunError::Compute(format!("cannot start {t} worker threads: {e}")))
}

impl DataOpts {
    fn options(&self) -> runner::DataOptions {
        runner::DataOptions {
            data: self.data.clone(),
            column: self.column.clone(),
            embedding: self.embedding,
            delay: self.delay,
        }
    }
}

impl From<ContinuationArg> for runner::Continuation {
    fn from(c: ContinuationArg) -> Self {
        match c {
            ContinuationArg::None => runner::Continuation::None,
            ContinuationArg::Forward => runner::Continuation::Forward,
            ContinuationArg::Backward => runner::Continuation::Backward,
            ContinuationArg::Both => runner::Continuation::Both,
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Err(f) = configure_threads(cli.command.threads()) {
        return report(f);
    }
    runner::report::set_reporter(std::sync::Arc::new(progress::Terminal::default()));
    let result = match cli.command {
        Command::Simulate { study } => runner::simulate(&study.request()),
        Command::Run {
            study,
            resume,
            shard,
        } => parse_shard(shard.as_deref())
            .and_then(|s| runner::run(&study.request(), resume, s).map(|_| ())),
        Command::Map {
            study,
            resume,
            shard,
        } => parse_shard(shard.as_deref())
            .and_then(|s| runner::map(&study.request(), resume, s).map(|_| ())),
        Command::Merge {
            files, out, json, ..
        } => runner::merge(&files, &out, json),
        Command::Slurm {
            study,
            sets,
            shards,
            partition,
            time,
            cpus_per_task,
            out,
            submit,
            json,
        } => std::env::current_exe()
            .map_err(|e| RunError::Compute(format!("cannot find this program's path: {e}")))
            .and_then(|program| {
                let out = out.unwrap_or_else(|| {
                    let stem = study
                        .file_stem()
                        .map(|s| s.to_string_lossy().into_owned())
                        .unwrap_or_else(|| "study".into());
                    PathBuf::from("gearwhirl-out").join(format!("{stem}-slurm"))
                });
                runner::slurm::slurm(&runner::slurm::SlurmRequest {
                    study,
                    sets,
                    shards,
                    partition,
                    time,
                    cpus_per_task,
                    out,
                    program,
                    submit,
                    json,
                })
            }),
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
            shard,
        } => parse_shard(shard.as_deref()).and_then(|s| {
            runner::bifurcation(
                &study.request(),
                &runner::SweepRequest {
                    param,
                    from,
                    to,
                    steps,
                    continuation: continuation.into(),
                    resume,
                    mle,
                    waterfall,
                    shard: s,
                },
            )
        }),
        Command::Lyapunov {
            study,
            spectrum,
            separation,
            data,
            sample_interval,
            method,
        } => runner::lyapunov(
            &study.request(),
            &runner::LyapunovRequest {
                spectrum,
                separation,
                data: data.options(),
                sample_interval,
                method: match method {
                    DataMethod::Rosenstein => runner::DataMethod::Rosenstein,
                    DataMethod::Kantz => runner::DataMethod::Kantz,
                },
            },
        ),
        Command::Dimension {
            study,
            data,
            theiler,
            radii,
        } => runner::dimension(
            &study.request(),
            &runner::DimensionRequest {
                data: data.options(),
                theiler,
                radii,
            },
        ),
        Command::Embed {
            study,
            data,
            max_dimension,
        } => runner::embed(&study.request(), &data.options(), max_dimension),
        Command::Keys { preset } => runner::keys(preset.as_deref()),
        Command::Equilibrium { study } => runner::equilibrium(&study.request()),
        Command::Stability { study } => runner::stability(&study.request()),
        Command::Bearing { study } => runner::bearing(&study.request()),
        Command::Response {
            study,
            param,
            from,
            to,
            steps,
            one_way,
        } => runner::response(
            &study.request(),
            &runner::ResponseRequest {
                param,
                from,
                to,
                steps,
                one_way,
            },
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => report(f),
    }
}

/// The `--shard K/N` of a command, checked (bad input names `--shard` and the form).
fn parse_shard(text: Option<&str>) -> Result<Option<runner::Shard>, RunError> {
    text.map(runner::Shard::parse).transpose()
}

/// Prints a failure and returns its exit code (2 bad input, 1 computation).
fn report(f: RunError) -> ExitCode {
    eprintln!("error: {f}");
    match f {
        RunError::Input(_) => ExitCode::from(2),
        RunError::Compute(_) => ExitCode::from(1),
    }
}
