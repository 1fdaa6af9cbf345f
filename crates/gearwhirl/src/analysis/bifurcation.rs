//! Bifurcation sweeps: the stroboscopic section of the steady response at each value of a
//! parameter, with a fresh start at every point or continuation from the previous point.
//!
//! - **Fresh start** ([`Continuation::None`]): every point starts from the model's default
//!   initial state; the points run in parallel (rayon) and are collected by index, so the
//!   result is identical bit for bit to a serial run.
//! - **Continuation** ([`Continuation::Forward`], [`Continuation::Backward`],
//!   [`Continuation::Both`]): each point starts from the final state of the previous point of
//!   its branch (which ends at τ = 2πn, so the forcing phase matches). A branch is serial by
//!   nature; with `Both` the two branches run in parallel. Comparing the branches reveals
//!   hysteresis and coexisting attractors. After a point that failed, the next one starts
//!   fresh.
//!
//! A sweep never aborts on one bad point: each point carries a [`PointStatus`]. With a
//! [`PointStore`] every finished point is saved at once, and a resumed sweep only computes the
//! missing points.

use super::lyapunov::benettin_flow;
use super::lyapunov::BenettinSettings;
use super::response::{run_response, ResponseSettings};
use crate::integrate::rk4::Rk4Config;
use crate::integrate::RunStatus;
use crate::system::DynamicalSystem;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// How the initial state of each point is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Continuation {
    /// Every point starts from the default initial state (parallel over points).
    None,
    /// Continuation in increasing order of the sweep values.
    Forward,
    /// Continuation in decreasing order.
    Backward,
    /// Both branches (run in parallel with each other).
    Both,
}

/// Which branch a point belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Branch {
    /// Fresh start at every point.
    Fresh,
    /// Forward continuation.
    Forward,
    /// Backward continuation.
    Backward,
}

impl Branch {
    /// Lower-case name.
    pub fn name(&self) -> &'static str {
        match self {
            Branch::Fresh => "fresh",
            Branch::Forward => "forward",
            Branch::Backward => "backward",
        }
    }
}

/// The outcome of one point, in a form that can be stored and compared.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointStatus {
    /// `ok`, `diverged`, `error_too_large`, `step_limit`, `stopped` or `invalid_input`.
    pub label: String,
    /// Human-readable detail (empty for `ok`).
    pub detail: String,
    /// Time τ of the failure, if any.
    pub t: Option<f64>,
    /// For plain RK4: `false` when the stiffness estimate exceeded the stability limit or the
    /// measured local error exceeded the tolerance (the point may have settled on a wrong orbit).
    pub reliable: bool,
}

impl PointStatus {
    /// Status of a finished run.
    pub fn from_run(status: &RunStatus, reliable: bool) -> Self {
        let t = match status {
            RunStatus::Completed => None,
            RunStatus::Diverged { t, .. }
            | RunStatus::ErrorTooLarge { t, .. }
            | RunStatus::StepLimit { t }
            | RunStatus::Stopped { t } => Some(*t),
        };
        PointStatus {
            label: status.label().to_string(),
            detail: if status.is_ok() {
                String::new()
            } else {
                status.to_string()
            },
            t,
            reliable,
        }
    }

    /// `true` when the point's section can be used.
    pub fn is_ok(&self) -> bool {
        self.label == "ok" || self.label == "stopped"
    }
}

/// One point of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// Index of the value in the sweep's value list.
    pub index: usize,
    /// The parameter value.
    pub value: f64,
    /// Branch of the point.
    pub branch: Branch,
    /// Outcome.
    pub status: PointStatus,
    /// Stroboscopic section: full states (rows), empty if the run failed.
    pub section: Vec<Vec<f64>>,
    /// State at the end of the run (the continuation start of the next point).
    pub final_state: Vec<f64>,
    /// Largest step-doubling local-error estimate seen (NaN when never measured; stored as
    /// `null` in JSON).
    #[serde(with = "nan_as_null")]
    pub max_error_estimate: f64,
    /// Largest number of RK4 sub-steps per output step.
    pub max_substeps: u32,
    /// Wall time of the point \[s\] (not part of the comparison of results).
    pub wall_seconds: f64,
    /// Fingerprint of the study that produced the point: a resumed sweep reuses a saved point
    /// only when it matches (so a changed study never picks up stale results).
    #[serde(default)]
    pub fingerprint: u64,
    /// Largest Lyapunov exponent (per unit τ) from the end of the run, when the sweep asked
    /// for it ([`SweepOptions::mle`]) and it could be computed.
    #[serde(default)]
    pub mle: Option<f64>,
    /// Its convergence spread (standard error of the block exponents, per unit τ).
    #[serde(default)]
    pub mle_standard_error: Option<f64>,
    /// Revolutions it was measured over (the sequential stop may end a decided run early).
    #[serde(default)]
    pub mle_revolutions: Option<u64>,
    /// `ok`, or why the exponent failed (a diverged or lost separation: the point's section
    /// stands, but the exponent is missing for a reason, never silently).
    #[serde(default)]
    pub mle_status: Option<String>,
}

/// Serialises a float with NaN as `null` and reads `null` back as NaN (JSON has no NaN).
mod nan_as_null {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_f64(*v)
        } else {
            s.serialize_none()
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
    }
}

/// A stable 64-bit FNV-1a hash of a text (for [`SweepOptions::fingerprint`]).
pub fn fingerprint(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

impl SweepPoint {
    /// Section values of state component `i`.
    pub fn component(&self, i: usize) -> Vec<f64> {
        self.section.iter().map(|r| r[i]).collect()
    }

    /// Compares everything but the wall time.
    pub fn same_result(&self, other: &SweepPoint) -> bool {
        let bits = |v: Option<f64>| v.map(f64::to_bits);
        let a = (
            self.index,
            self.value.to_bits(),
            self.branch,
            &self.status,
            &self.section,
            &self.final_state,
            (bits(self.mle), bits(self.mle_standard_error)),
            (self.mle_revolutions, &self.mle_status),
        );
        let b = (
            other.index,
            other.value.to_bits(),
            other.branch,
            &other.status,
            &other.section,
            &other.final_state,
            (bits(other.mle), bits(other.mle_standard_error)),
            (other.mle_revolutions, &other.mle_status),
        );
        a == b
    }

    /// The point's exponent with its spread, per unit τ with a section every 2π, for
    /// [`crate::analysis::classify::classify`]; `None` without an exponent.
    pub fn exponent(&self) -> Option<crate::analysis::classify::Exponent> {
        self.mle.map(|value| crate::analysis::classify::Exponent {
            value,
            standard_error: self.mle_standard_error.unwrap_or(f64::NAN),
            section_interval: std::f64::consts::TAU,
        })
    }

    /// Classifies the point from its section (the state `components`), its run's error
    /// estimate and its exponent; `None` for a point that did not finish.
    pub fn classify(
        &self,
        components: &[usize],
        settings: &crate::analysis::classify::ClassifySettings,
    ) -> Option<crate::analysis::classify::Classification> {
        self.status.is_ok().then(|| {
            crate::analysis::classify::classify(
                &self.section,
                components,
                self.max_error_estimate,
                self.exponent(),
                settings,
            )
        })
    }
}

/// Where finished points are saved as they complete (for `--resume`).
pub trait PointStore: Sync {
    /// A previously saved point, if any.
    fn load(&self, branch: Branch, index: usize) -> Option<SweepPoint>;
    /// Saves a finished point (atomically).
    fn save(&self, point: &SweepPoint) -> std::io::Result<()>;
    /// The first failed save, if any (a full disk, an unwritable folder), as a message naming
    /// the file. Once a store reports a failure the sweep computes no further points (they
    /// could not be kept either): it returns the points finished so far and placeholders
    /// (status `not_computed`) for the rest, and the caller reports the failure.
    fn failure(&self) -> Option<String> {
        None
    }
}

/// A [`PointStore`] holding one JSON file per point in a folder.
///
/// Crash safety: a point file is written to a temporary file in the same folder and renamed
/// ([`crate::io::write_atomic`]), so a kill at any moment leaves either the complete file or
/// none (plus perhaps a stale `.NAME.tmp-PID`, removed by [`DirectoryStore::remove_stale_temporaries`]).
/// A point file that is nevertheless truncated or garbled (a crash of the file system, a
/// copy cut short) does not parse and is treated as missing, so it is recomputed, never read
/// as data.
#[derive(Debug, Clone)]
pub struct DirectoryStore {
    /// The folder.
    pub dir: PathBuf,
    /// The first failed save (see [`PointStore::failure`]).
    failed: std::sync::Arc<std::sync::Mutex<Option<String>>>,
}

impl DirectoryStore {
    /// A store in `dir` (created on first save).
    pub fn new(dir: impl AsRef<Path>) -> Self {
        DirectoryStore {
            dir: dir.as_ref().to_path_buf(),
            failed: Default::default(),
        }
    }

    /// Removes the temporary files (`.NAME.tmp-PID`) a killed process left in the folder;
    /// returns how many. Call it before a resumed sweep starts (no other process may be
    /// writing into the folder then).
    pub fn remove_stale_temporaries(&self) -> std::io::Result<usize> {
        crate::io::remove_stale_temporaries(&self.dir)
    }

    fn path(&self, branch: Branch, index: usize) -> PathBuf {
        self.dir.join(format!("{}-{index:05}.json", branch.name()))
    }
}

impl PointStore for DirectoryStore {
    fn load(&self, branch: Branch, index: usize) -> Option<SweepPoint> {
        // Unreadable, truncated or garbled (does not parse), or another point's file: missing.
        let text = std::fs::read_to_string(self.path(branch, index)).ok()?;
        serde_json::from_str::<SweepPoint>(&text)
            .ok()
            .filter(|p| p.index == index && p.branch == branch)
    }

    fn save(&self, point: &SweepPoint) -> std::io::Result<()> {
        let path = self.path(point.branch, point.index);
        let result = std::fs::create_dir_all(&self.dir).and_then(|()| {
            let text = serde_json::to_string(point).map_err(std::io::Error::other)?;
            crate::io::write_atomic(&path, text.as_bytes())
        });
        result.map_err(|e| {
            let e = std::io::Error::new(e.kind(), format!("{}: {e}", path.display()));
            let mut failed = self.failed.lock().unwrap_or_else(|p| p.into_inner());
            failed.get_or_insert_with(|| e.to_string());
            e
        })
    }

    fn failure(&self) -> Option<String> {
        self.failed
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clone()
    }
}

/// A point that carries only a status (`label`, `detail`): no section, no state.
fn status_only(
    index: usize,
    value: f64,
    branch: Branch,
    fingerprint: u64,
    label: &str,
    detail: String,
) -> SweepPoint {
    SweepPoint {
        index,
        value,
        branch,
        status: PointStatus {
            label: label.into(),
            detail,
            t: None,
            reliable: false,
        },
        section: Vec::new(),
        final_state: Vec::new(),
        max_error_estimate: f64::NAN,
        max_substeps: 0,
        wall_seconds: 0.0,
        fingerprint,
        mle: None,
        mle_standard_error: None,
        mle_revolutions: None,
        mle_status: None,
    }
}

/// The placeholder of a point a sweep did not compute because its store had failed.
fn not_computed(index: usize, value: f64, branch: Branch, fingerprint: u64) -> SweepPoint {
    status_only(
        index,
        value,
        branch,
        fingerprint,
        "not_computed",
        "not computed: the point store failed".into(),
    )
}

/// A finished sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BifurcationDiagram {
    /// Name of the swept parameter.
    pub parameter: String,
    /// The sweep values, in the order given.
    pub values: Vec<f64>,
    /// How initial states were chosen.
    pub continuation: Continuation,
    /// All points: for each branch, in the order of `values`.
    pub points: Vec<SweepPoint>,
}

impl BifurcationDiagram {
    /// Points of one branch, in the order of `values`.
    pub fn branch(&self, branch: Branch) -> impl Iterator<Item = &SweepPoint> {
        self.points.iter().filter(move |p| p.branch == branch)
    }

    /// Number of points whose status is not ok.
    pub fn failures(&self) -> usize {
        self.points.iter().filter(|p| !p.status.is_ok()).count()
    }
}

/// Runs one point: builds the model at `value`, integrates from `start` (or the model's
/// default initial state).
fn run_point<S, B, const N: usize, const N2: usize>(
    build: &B,
    index: usize,
    value: f64,
    branch: Branch,
    start: Option<[f64; N]>,
    settings: &ResponseSettings,
    reliability_tolerance: f64,
    fingerprint: u64,
    mle: Option<&BenettinSettings>,
) -> SweepPoint
where
    S: DynamicalSystem<N> + Sync,
    B: Fn(f64) -> Result<(S, [f64; N]), String> + Sync,
{
    match build(value) {
        Err(message) => status_only(index, value, branch, fingerprint, "invalid_input", message),
        Ok((sys, x_default)) => {
            let x0 = start.unwrap_or(x_default);
            let r = run_response(&sys, x0, settings);
            let ok = r.report.status.is_ok();
            let reliable = !r.report.unreliable(reliability_tolerance);
            // The end of the run is on the attractor: continue from its state *and its time*
            // (with a non-integer tooth count the mesh forcing is not 2π-periodic, so
            // restarting the clock at 0 would jump the mesh phase off the attractor).
            let exponent = match (ok, mle) {
                (true, Some(bs)) => {
                    let cfg = Rk4Config {
                        step: settings.step(),
                        mode: settings.mode,
                    };
                    Some(benettin_flow::<S, N, N2>(
                        &sys, r.report.t, r.report.x, &cfg, bs,
                    ))
                }
                _ => None,
            };
            let (mle, mle_standard_error, mle_revolutions, mle_status) = match exponent {
                Some(Ok(e)) => (
                    Some(e.mle),
                    e.standard_error.is_finite().then_some(e.standard_error),
                    Some(e.measured_intervals),
                    Some("ok".to_string()),
                ),
                Some(Err(err)) => (None, None, None, Some(format!("failed: {err}"))),
                None => (None, None, None, None),
            };
            SweepPoint {
                index,
                value,
                branch,
                status: PointStatus::from_run(&r.report.status, reliable),
                section: if ok {
                    r.section.points.iter().map(|p| p.to_vec()).collect()
                } else {
                    Vec::new()
                },
                // A diverged state holds non-finite numbers: keep none of it.
                final_state: if r.report.x.iter().all(|v| v.is_finite()) {
                    r.report.x.to_vec()
                } else {
                    Vec::new()
                },
                max_error_estimate: r.report.max_error_estimate,
                max_substeps: r.report.max_substeps,
                wall_seconds: r.wall_seconds,
                fingerprint,
                mle,
                mle_standard_error,
                mle_revolutions,
                mle_status,
            }
        }
    }
}

/// Settings of a sweep beyond the response settings.
pub struct SweepOptions<'a> {
    /// How initial states are chosen.
    pub continuation: Continuation,
    /// Save / resume finished points.
    pub store: Option<&'a dyn PointStore>,
    /// Called once per finished point (from worker threads).
    pub progress: &'a (dyn Fn(&SweepPoint) + Sync),
    /// Local-error level above which a plain-RK4 point is flagged unreliable.
    pub reliability_tolerance: f64,
    /// Run fresh-start points in parallel (results are identical either way).
    pub parallel: bool,
    /// Fingerprint of the study (see [`fingerprint`]); saved points with another one are
    /// recomputed on resume.
    pub fingerprint: u64,
    /// Compute the largest Lyapunov exponent of every ok point with these settings (from the
    /// point's final state, with the sweep's integrator), or not at all.
    pub mle: Option<BenettinSettings>,
}

/// Runs a sweep of `parameter` over `values`. `build(value)` returns the model at that value
/// and its default initial state, or a message for an invalid value. `N2` must be `2N`
/// (checked at compile time): the per-point largest exponent stacks the reference and the
/// perturbed trajectory ([`benettin_flow`]), and stable Rust cannot write `2N` in a type, so
/// the caller spells it (`run_sweep::<_, _, 18, 36>`).
pub fn run_sweep<S, B, const N: usize, const N2: usize>(
    parameter: &str,
    values: &[f64],
    build: B,
    settings: &ResponseSettings,
    opts: &SweepOptions<'_>,
) -> BifurcationDiagram
where
    S: DynamicalSystem<N> + Sync,
    B: Fn(f64) -> Result<(S, [f64; N]), String> + Sync,
{
    run_sweep_subset::<S, B, N, N2>(parameter, values, None, build, settings, opts)
}

/// [`run_sweep`] restricted to the value indices `only` (ascending, each `< values.len()`):
/// the points of one shard of a sharded sweep. Every point is computed exactly as in the
/// whole sweep (a fresh-start point depends only on its own value), so the union of the
/// shards' points is the whole sweep bit for bit. `values` stays the full list (the
/// diagram's `values`), `points` holds only the subset, in the order of `only`. A
/// continuation branch is serial (each point starts from the previous one), so a subset is
/// refused there: `only` must be `None` unless `opts.continuation` is
/// [`Continuation::None`] (panics otherwise; the runner refuses `--shard` with continuation
/// before computing).
pub fn run_sweep_subset<S, B, const N: usize, const N2: usize>(
    parameter: &str,
    values: &[f64],
    only: Option<&[usize]>,
    build: B,
    settings: &ResponseSettings,
    opts: &SweepOptions<'_>,
) -> BifurcationDiagram
where
    S: DynamicalSystem<N> + Sync,
    B: Fn(f64) -> Result<(S, [f64; N]), String> + Sync,
{
    use rayon::prelude::*;
    assert!(
        only.is_none() || opts.continuation == Continuation::None,
        "run_sweep_subset: a subset of a continuation branch is not defined"
    );
    const { assert!(N2 == 2 * N, "run_sweep: N2 must be 2N") };
    let mle = opts.mle.as_ref();
    let tol = opts.reliability_tolerance;
    let fp = opts.fingerprint;
    let matches =
        |p: &SweepPoint, i: usize| p.value.to_bits() == values[i].to_bits() && p.fingerprint == fp;
    let finish = |p: SweepPoint| {
        if let Some(store) = opts.store {
            // A failed save is remembered by the store (`failure`): the sweep then stops
            // computing and the caller reports it, with the points saved so far intact.
            if let Err(e) = store.save(&p) {
                eprintln!("warning: could not save sweep point {}: {e}", p.index);
            }
        }
        (opts.progress)(&p);
        p
    };
    let failed = || opts.store.is_some_and(|s| s.failure().is_some());
    let fresh = |i: usize| -> SweepPoint {
        if let Some(p) = opts.store.and_then(|s| s.load(Branch::Fresh, i)) {
            if matches(&p, i) {
                (opts.progress)(&p);
                return p;
            }
        }
        if failed() {
            return not_computed(i, values[i], Branch::Fresh, fp);
        }
        finish(run_point::<S, B, N, N2>(
            &build,
            i,
            values[i],
            Branch::Fresh,
            None,
            settings,
            tol,
            fp,
            mle,
        ))
    };
    let chain = |branch: Branch| -> Vec<SweepPoint> {
        let mut order: Vec<usize> = (0..values.len()).collect();
        order.sort_by(|&a, &b| values[a].total_cmp(&values[b]).then(a.cmp(&b)));
        if branch == Branch::Backward {
            order.reverse();
        }
        let mut out: Vec<Option<SweepPoint>> = vec![None; values.len()];
        let mut start: Option<[f64; N]> = None;
        for &i in &order {
            let loaded = opts
                .store
                .and_then(|s| s.load(branch, i))
                .filter(|p| matches(p, i));
            let p = match loaded {
                Some(p) => {
                    (opts.progress)(&p);
                    p
                }
                None if failed() => not_computed(i, values[i], branch, fp),
                None => finish(run_point::<S, B, N, N2>(
                    &build, i, values[i], branch, start, settings, tol, fp, mle,
                )),
            };
            start = if p.status.is_ok() && p.final_state.len() == N {
                let mut x = [0.0; N];
                x.copy_from_slice(&p.final_state);
                Some(x)
            } else {
                None
            };
            out[i] = Some(p);
        }
        out.into_iter()
            .map(|p| p.expect("every index visited"))
            .collect()
    };
    let points = match opts.continuation {
        Continuation::None => {
            let all: Vec<usize>;
            let indices = match only {
                Some(only) => only,
                None => {
                    all = (0..values.len()).collect();
                    &all
                }
            };
            if opts.parallel {
                indices.par_iter().map(|&i| fresh(i)).collect()
            } else {
                indices.iter().map(|&i| fresh(i)).collect()
            }
        }
        Continuation::Forward => chain(Branch::Forward),
        Continuation::Backward => chain(Branch::Backward),
        Continuation::Both => {
            let (mut f, b) = if opts.parallel {
                rayon::join(|| chain(Branch::Forward), || chain(Branch::Backward))
            } else {
                (chain(Branch::Forward), chain(Branch::Backward))
            };
            f.extend(b);
            f
        }
    };
    BifurcationDiagram {
        parameter: parameter.to_string(),
        values: values.to_vec(),
        continuation: opts.continuation,
        points,
    }
}

/// `steps` values evenly spaced from `from` to `to` inclusive (`steps ≥ 2`), or `[from]`.
pub fn linspace(from: f64, to: f64, steps: usize) -> Vec<f64> {
    if steps <= 1 {
        return vec![from];
    }
    let d = (to - from) / (steps - 1) as f64;
    (0..steps)
        .map(|i| {
            if i + 1 == steps {
                to
            } else {
                from + i as f64 * d
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::water_gear_rotor::{Options, Parameters, WaterGearRotor, STATES};

    fn build(s: f64) -> Result<(WaterGearRotor, [f64; STATES]), String> {
        let m = WaterGearRotor::new(&Parameters::default(), &Options::default(), s)
            .map_err(|e| e.to_string())?;
        let x0 = m.default_initial_state();
        Ok((m, x0))
    }

    fn settings() -> ResponseSettings {
        ResponseSettings {
            transient_revolutions: 20,
            recorded_revolutions: 4,
            ..Default::default()
        }
    }

    fn sweep(
        continuation: Continuation,
        parallel: bool,
        store: Option<&dyn PointStore>,
    ) -> BifurcationDiagram {
        let values = linspace(0.3, 2.5, 8);
        let opts = SweepOptions {
            continuation,
            store,
            progress: &|_| {},
            reliability_tolerance: 1e-6,
            parallel,
            fingerprint: 1,
            mle: None,
        };
        run_sweep::<_, _, STATES, { 2 * STATES }>("s", &values, build, &settings(), &opts)
    }

    fn same(a: &BifurcationDiagram, b: &BifurcationDiagram) -> bool {
        a.points.len() == b.points.len()
            && a.points
                .iter()
                .zip(&b.points)
                .all(|(p, q)| p.same_result(q))
    }

    /// Parallel fresh-start and parallel two-branch sweeps are identical bit for bit to serial
    /// runs (collected by index, each point deterministic).
    #[test]
    fn parallel_sweeps_equal_serial_bit_for_bit() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        for c in [Continuation::None, Continuation::Both] {
            let serial = sweep(c, false, None);
            let parallel = pool.install(|| sweep(c, true, None));
            assert!(same(&serial, &parallel), "{c:?}");
            assert_eq!(serial.failures(), 0);
        }
    }

    /// Shards: the subsets i mod 3 = k of a fresh-start sweep hold exactly their indices, and
    /// their union is the whole sweep bit for bit (each point depends only on its value).
    #[test]
    fn subsets_of_a_fresh_sweep_union_to_the_whole_sweep() {
        let whole = sweep(Continuation::None, true, None);
        let values = linspace(0.3, 2.5, 8);
        let opts = SweepOptions {
            continuation: Continuation::None,
            store: None,
            progress: &|_| {},
            reliability_tolerance: 1e-6,
            parallel: true,
            fingerprint: 1,
            mle: None,
        };
        let mut merged: Vec<Option<SweepPoint>> = vec![None; values.len()];
        for k in 0..3 {
            let only: Vec<usize> = (k..values.len()).step_by(3).collect();
            let d = run_sweep_subset::<_, _, STATES, { 2 * STATES }>(
                "s",
                &values,
                Some(&only),
                build,
                &settings(),
                &opts,
            );
            let got: Vec<usize> = d.points.iter().map(|p| p.index).collect();
            assert_eq!(got, only);
            for p in d.points {
                let i = p.index;
                assert!(merged[i].replace(p).is_none());
            }
        }
        for (p, q) in whole.points.iter().zip(&merged) {
            assert!(p.same_result(q.as_ref().expect("covered")));
        }
    }

    /// Continuation: the forward branch's point k starts from point k−1's final state, so its
    /// first point equals the fresh run and the others generally differ; the backward branch
    /// visits values in decreasing order. Both branches hold every value.
    #[test]
    fn continuation_branches_chain_final_states() {
        let fresh = sweep(Continuation::None, true, None);
        let both = sweep(Continuation::Both, true, None);
        let fwd: Vec<_> = both.branch(Branch::Forward).collect();
        let bwd: Vec<_> = both.branch(Branch::Backward).collect();
        assert_eq!(fwd.len(), 8);
        assert_eq!(bwd.len(), 8);
        // First forward point = fresh first point (same start state).
        assert_eq!(fwd[0].section, fresh.points[0].section);
        // Last backward point (largest value, visited first) = fresh last point.
        assert_eq!(bwd[7].section, fresh.points[7].section);
        // Chaining: re-running forward point 3 from point 2's final state reproduces it.
        let mut x = [0.0; STATES];
        x.copy_from_slice(&fwd[2].final_state);
        let again = run_point::<_, _, STATES, { 2 * STATES }>(
            &build,
            3,
            fwd[3].value,
            Branch::Forward,
            Some(x),
            &settings(),
            1e-6,
            1,
            None,
        );
        assert!(again.same_result(fwd[3]));
    }

    /// Resume: a sweep whose saved points are partly missing (as after a kill) recomputes only
    /// the missing ones and gives the same result as an uninterrupted run.
    #[test]
    fn resumed_sweep_equals_uninterrupted_sweep() {
        for c in [Continuation::None, Continuation::Forward] {
            let dir =
                std::env::temp_dir().join(format!("gearwhirl-resume-{}-{c:?}", std::process::id()));
            let _ = std::fs::remove_dir_all(&dir);
            let store = DirectoryStore::new(&dir);
            let full = sweep(c, true, Some(&store));
            let branch = if c == Continuation::None {
                Branch::Fresh
            } else {
                Branch::Forward
            };
            // "Kill": remove the files of points 2, 5, 6, 7, and corrupt nothing else.
            for i in [2usize, 5, 6, 7] {
                std::fs::remove_file(store.path(branch, i)).unwrap();
            }
            let counting = CountingStore {
                inner: &store,
                saves: std::sync::atomic::AtomicUsize::new(0),
            };
            let values = linspace(0.3, 2.5, 8);
            let opts = SweepOptions {
                continuation: c,
                store: Some(&counting),
                progress: &|_| {},
                reliability_tolerance: 1e-6,
                parallel: true,
                fingerprint: 1,
                mle: None,
            };
            let resumed =
                run_sweep::<_, _, STATES, { 2 * STATES }>("s", &values, build, &settings(), &opts);
            assert!(same(&full, &resumed), "{c:?}");
            assert_eq!(
                counting.saves.load(std::sync::atomic::Ordering::Relaxed),
                4,
                "only the 4 missing points are recomputed"
            );
            for i in 0..8 {
                assert!(store.load(branch, i).is_some());
            }
            std::fs::remove_dir_all(&dir).unwrap();
        }
    }

    /// Counts the points saved (i.e. computed) through it.
    struct CountingStore<'a> {
        inner: &'a DirectoryStore,
        saves: std::sync::atomic::AtomicUsize,
    }

    impl PointStore for CountingStore<'_> {
        fn load(&self, branch: Branch, index: usize) -> Option<SweepPoint> {
            self.inner.load(branch, index)
        }
        fn save(&self, point: &SweepPoint) -> std::io::Result<()> {
            self.saves
                .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            self.inner.save(point)
        }
    }

    /// A saved point of another study (different fingerprint) is recomputed, not reused; a
    /// point with a NaN error estimate round-trips through JSON (as null).
    #[test]
    fn stale_points_are_not_reused_and_nan_roundtrips() {
        let dir = std::env::temp_dir().join(format!("gearwhirl-stale-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let store = DirectoryStore::new(&dir);
        let values = [1.0];
        let mut opts = SweepOptions {
            continuation: Continuation::None,
            store: Some(&store),
            progress: &|_| {},
            reliability_tolerance: 1e-6,
            parallel: false,
            fingerprint: 7,
            mle: None,
        };
        let plain = ResponseSettings {
            mode: crate::integrate::rk4::Rk4Mode::Plain { probe_interval: 0 },
            ..settings()
        };
        let a = run_sweep::<_, _, STATES, { 2 * STATES }>("s", &values, build, &plain, &opts);
        assert!(a.points[0].max_error_estimate.is_nan());
        let loaded = store
            .load(Branch::Fresh, 0)
            .expect("NaN point saved and readable");
        assert!(loaded.max_error_estimate.is_nan() && loaded.fingerprint == 7);
        let counting = CountingStore {
            inner: &store,
            saves: std::sync::atomic::AtomicUsize::new(0),
        };
        opts.store = Some(&counting);
        run_sweep::<_, _, STATES, { 2 * STATES }>("s", &values, build, &plain, &opts);
        assert_eq!(
            counting.saves.load(std::sync::atomic::Ordering::Relaxed),
            0,
            "same study: reused"
        );
        opts.fingerprint = 8;
        run_sweep::<_, _, STATES, { 2 * STATES }>("s", &values, build, &plain, &opts);
        assert_eq!(
            counting.saves.load(std::sync::atomic::Ordering::Relaxed),
            1,
            "other study: recomputed"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// An invalid value becomes an `invalid_input` point; the sweep goes on.
    #[test]
    fn invalid_point_does_not_abort_the_sweep() {
        let values = [-1.0, 1.0];
        let opts = SweepOptions {
            continuation: Continuation::None,
            store: None,
            progress: &|_| {},
            reliability_tolerance: 1e-6,
            parallel: false,
            fingerprint: 1,
            mle: None,
        };
        let d = run_sweep::<_, _, STATES, { 2 * STATES }>("s", &values, build, &settings(), &opts);
        assert_eq!(d.points[0].status.label, "invalid_input");
        assert!(d.points[0].status.detail.contains("speed_ratio"));
        assert!(d.points[1].status.is_ok());
        assert_eq!(d.failures(), 1);
    }

    /// Oracle: the per-point exponent is Benettin's estimate continued from the end of the
    /// point's own run — its final state *at its final time* — bit for bit (same settings, same
    /// integrator). With a non-integer tooth count (20.5: the mesh forcing is not 2π-periodic)
    /// restarting the clock at 0 would change it; the test checks that it does, so the
    /// equality cannot hold by accident. The exponent's spread and length are reported.
    #[test]
    fn sweep_exponent_continues_the_run_at_its_true_time() {
        let teeth = |s: f64| -> Result<(WaterGearRotor, [f64; STATES]), String> {
            let p = Parameters {
                pinion_teeth: 20.5,
                ..Parameters::default()
            };
            let m = WaterGearRotor::new(&p, &Options::default(), s).map_err(|e| e.to_string())?;
            let x0 = m.default_initial_state();
            Ok((m, x0))
        };
        let mut bs = BenettinSettings::revolutions(600, 5, 40);
        bs.time_base = crate::analysis::lyapunov::TimeBase::SpinAngle;
        let opts = SweepOptions {
            continuation: Continuation::None,
            store: None,
            progress: &|_| {},
            reliability_tolerance: 1e-6,
            parallel: true,
            fingerprint: 1,
            mle: Some(bs),
        };
        let d = run_sweep::<_, _, STATES, { 2 * STATES }>("s", &[1.0], teeth, &settings(), &opts);
        let p = &d.points[0];
        assert_eq!(p.mle_status.as_deref(), Some("ok"));
        assert_eq!(p.mle_revolutions, Some(40));
        assert!(p
            .mle_standard_error
            .is_some_and(|e| e.is_finite() && e > 0.0));
        let (m, x0) = teeth(1.0).unwrap();
        let r = run_response(&m, x0, &settings());
        let cfg = Rk4Config {
            step: settings().step(),
            mode: settings().mode,
        };
        let benettin = |t0: f64| {
            benettin_flow::<_, STATES, { 2 * STATES }>(&m, t0, r.report.x, &cfg, &bs).unwrap()
        };
        let at_end = benettin(r.report.t);
        let at_zero = benettin(0.0);
        assert_eq!(p.mle.map(f64::to_bits), Some(at_end.mle.to_bits()));
        assert_ne!(at_zero.mle.to_bits(), at_end.mle.to_bits());
    }

    /// A failed exponent is a status, not a silent gap: settings the estimator rejects
    /// (a zero renormalisation interval) leave the point's section in place, no exponent, and
    /// `mle_status` saying why.
    #[test]
    fn failed_exponent_is_reported_as_a_status() {
        let mut bs = BenettinSettings::revolutions(600, 5, 40);
        bs.renormalisation_interval = 0;
        let opts = SweepOptions {
            continuation: Continuation::None,
            store: None,
            progress: &|_| {},
            reliability_tolerance: 1e-6,
            parallel: false,
            fingerprint: 1,
            mle: Some(bs),
        };
        let d = run_sweep::<_, _, STATES, { 2 * STATES }>("s", &[1.0], build, &settings(), &opts);
        let p = &d.points[0];
        assert!(p.status.is_ok());
        assert!(!p.section.is_empty());
        assert_eq!(p.mle, None);
        let status = p.mle_status.as_deref().unwrap_or_default();
        assert!(
            status.starts_with("failed:") && status.contains("renormalisation_interval"),
            "{status}"
        );
    }

    /// linspace includes both ends exactly.
    #[test]
    fn linspace_ends_exact() {
        let v = linspace(0.1, 6.1, 601);
        assert_eq!(v.len(), 601);
        assert_eq!(v[0], 0.1);
        assert_eq!(v[600], 6.1);
        assert!((v[300] - 3.1).abs() < 1e-14);
    }
}
