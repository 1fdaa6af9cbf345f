//! `gearwhirl._gearwhirl`: the native half of the Python module `gearwhirl`.
//!
//! Every function runs the library's study runner (`gearwhirl::runner`, the code behind each
//! command of the `gearwhirl` program) with the command's JSON summary switched on, captures
//! that summary through a process-wide reporter and converts it to Python objects: JSON
//! objects become dicts, every list of numbers a numpy array (float64; int64 when every item
//! is an integer; a `null` among floats, which is how the summary writes NaN, becomes NaN), a
//! list of equal-length lists of numbers a 2-D float64 array. Numbers are parsed from the same
//! text the command line prints, so they are equal bit for bit to `gearwhirl ... --json`.
//!
//! The work runs on a separate thread with the GIL released. The calling thread wakes every
//! 50 ms, takes the GIL for a moment, prints the runner's messages to `sys.stderr`, calls the
//! progress callback and checks for Ctrl-C (`PyErr_CheckSignals`, which only the main thread
//! can do, hence the extra thread). An interrupt (or an exception raised by the callback) asks
//! the runner to stop: seed-000 sweeps and maps stop before their next point, with every
//! finished point kept in the output folder's store (`resume=True` reuses them); other
//! commands run to their end; then the exception is raised.
//!
//! The pure-Python package (`python/gearwhirl/__init__.py`) adds the study sources (preset
//! name, file, TOML text, dict), `set={...}` overrides and the tqdm bar.

use gearwhirl::runner::{self, report, RunError};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;
use std::panic::AssertUnwindSafe;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::time::Duration;

/// One command at a time: the runner's reporter is process-wide.
static CALL: Mutex<()> = Mutex::new(());

/// How often the waiting thread looks at progress, messages and signals.
const POLL: Duration = Duration::from_millis(50);

/// Captures the runner's output and messages, counts progress, and carries the stop request.
#[derive(Default)]
struct Collector {
    output: Mutex<Vec<String>>,
    messages: Mutex<Vec<String>>,
    done: AtomicU64,
    total: AtomicU64,
    stop: AtomicBool,
}

impl report::Reporter for Collector {
    fn message(&self, text: &str) {
        lock(&self.messages).push(text.to_string());
    }
    fn output(&self, text: &str) {
        lock(&self.output).push(text.to_string());
    }
    fn start(&self, _what: &str, len: u64) {
        self.done.store(0, Ordering::SeqCst);
        self.total.store(len, Ordering::SeqCst);
    }
    fn advance(&self, n: u64) {
        self.done.fetch_add(n, Ordering::SeqCst);
    }
    fn interrupted(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// What the worker thread hands back: the command's result, or the panic payload.
type Outcome = std::thread::Result<Result<(), RunError>>;

/// Runs `work` on a worker thread (GIL released) with a [`Collector`] installed, serving
/// messages, progress and signals from the calling thread; returns the captured output.
fn execute(
    py: Python<'_>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
    work: impl FnOnce() -> Result<(), RunError> + Send + 'static,
) -> PyResult<Vec<String>> {
    if threads == Some(0) {
        return Err(PyValueError::new_err(
            "threads = 0 is out of range: allowed >= 1",
        ));
    }
    let collector = Arc::new(Collector::default());
    let shared = collector.clone();
    let (tx, rx) = mpsc::channel::<Outcome>();
    std::thread::Builder::new()
        .name("gearwhirl".into())
        .spawn(move || {
            let _one = lock(&CALL);
            report::set_reporter(shared);
            let outcome = std::panic::catch_unwind(AssertUnwindSafe(|| match threads {
                Some(t) => rayon::ThreadPoolBuilder::new()
                    .num_threads(t)
                    .build()
                    .map_err(|e| RunError::Compute(format!("cannot start {t} worker threads: {e}")))
                    .and_then(|pool| pool.install(work)),
                None => work(),
            }));
            report::set_reporter(Arc::new(report::StdStreams));
            let _ = tx.send(outcome);
        })
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start the worker thread: {e}")))?;

    let mut pending: Option<PyErr> = None;
    let mut shown = (u64::MAX, u64::MAX);
    let mut rx = rx;
    let outcome = loop {
        let (got, back) = py.detach(move || (rx.recv_timeout(POLL), rx));
        rx = back;
        flush_messages(py, &collector)?;
        let now = (
            collector.done.load(Ordering::SeqCst),
            collector.total.load(Ordering::SeqCst),
        );
        if now != shown && now.1 > 0 {
            shown = now;
            if let (Some(cb), None) = (&progress, &pending) {
                if let Err(e) = cb.call1(py, now) {
                    collector.stop.store(true, Ordering::SeqCst);
                    pending = Some(e);
                }
            }
        }
        if pending.is_none() {
            if let Err(e) = py.check_signals() {
                collector.stop.store(true, Ordering::SeqCst);
                pending = Some(e);
            }
        }
        match got {
            Ok(o) => break o,
            Err(mpsc::RecvTimeoutError::Timeout) => continue,
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                return Err(PyRuntimeError::new_err(
                    "the worker thread ended without a result",
                ))
            }
        }
    };
    flush_messages(py, &collector)?;
    let output = std::mem::take(&mut *lock(&collector.output));
    if let Some(e) = pending {
        return Err(e);
    }
    match outcome {
        Ok(Ok(())) => Ok(output),
        Ok(Err(RunError::Input(m))) => Err(PyValueError::new_err(m)),
        Ok(Err(RunError::Compute(m))) => {
            let err = PyRuntimeError::new_err(m);
            // The summary printed before the failure (if any), for the status of each point.
            if let Some(v) = last_json(&output) {
                let _ = err.value(py).setattr("result", to_py(py, &v)?);
            }
            Err(err)
        }
        Err(payload) => {
            if payload.downcast_ref::<report::Interrupted>().is_some() {
                // Only raised on request; the request's exception is raised above.
                return Err(PyRuntimeError::new_err("interrupted"));
            }
            let what = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            Err(PyRuntimeError::new_err(format!("internal error: {what}")))
        }
    }
}

/// Writes the runner's queued messages to `sys.stderr`.
fn flush_messages(py: Python<'_>, c: &Collector) -> PyResult<()> {
    let lines = std::mem::take(&mut *lock(&c.messages));
    if lines.is_empty() {
        return Ok(());
    }
    let stderr = py.import("sys")?.getattr("stderr")?;
    if stderr.is_none() {
        return Ok(());
    }
    for l in lines {
        stderr.call_method1("write", (format!("{l}\n"),))?;
    }
    let _ = stderr.call_method0("flush");
    Ok(())
}

/// The last output line that is a JSON object (the command's summary).
fn last_json(output: &[String]) -> Option<Value> {
    output.iter().rev().find_map(|l| {
        serde_json::from_str::<Value>(l)
            .ok()
            .filter(Value::is_object)
    })
}

/// The JSON summary of a command as Python objects.
fn summary(py: Python<'_>, output: &[String]) -> PyResult<Py<PyAny>> {
    match last_json(output) {
        Some(v) => to_py(py, &v),
        None => Err(PyRuntimeError::new_err(
            "the command printed no JSON summary",
        )),
    }
}

/// A JSON value as Python objects, numeric lists as numpy arrays (see the crate docs).
fn to_py(py: Python<'_>, v: &Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        Value::Null => py.None(),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any().unbind(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any().unbind()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any().unbind()
            } else {
                n.as_f64()
                    .unwrap_or(f64::NAN)
                    .into_pyobject(py)?
                    .into_any()
                    .unbind()
            }
        }
        Value::String(s) => s.into_pyobject(py)?.into_any().unbind(),
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any().unbind()
        }
        Value::Array(a) => {
            if let Some(arr) = numeric_array(py, a)? {
                arr
            } else {
                let l = PyList::empty(py);
                for x in a {
                    l.append(to_py(py, x)?)?;
                }
                l.into_any().unbind()
            }
        }
    })
}

/// A non-empty list of numbers (nulls allowed among floats) as a 1-D array, or a list of
/// equal-length non-empty lists of numbers as a 2-D float64 array; `None` otherwise.
fn numeric_array(py: Python<'_>, a: &[Value]) -> PyResult<Option<Py<PyAny>>> {
    if a.is_empty() {
        return Ok(None);
    }
    if a.iter().all(|x| x.is_i64()) {
        let v: Vec<i64> = a.iter().filter_map(Value::as_i64).collect();
        return Ok(Some(PyArray1::from_vec(py, v).into_any().unbind()));
    }
    if let Some(v) = floats(a) {
        return Ok(Some(PyArray1::from_vec(py, v).into_any().unbind()));
    }
    let cols = match &a[0] {
        Value::Array(r) if !r.is_empty() => r.len(),
        _ => return Ok(None),
    };
    let mut rows = Vec::with_capacity(a.len());
    for r in a {
        match r {
            Value::Array(r) if r.len() == cols => match floats(r) {
                Some(v) => rows.push(v),
                None => return Ok(None),
            },
            _ => return Ok(None),
        }
    }
    let arr = PyArray2::from_vec2(py, &rows)
        .map_err(|e| PyRuntimeError::new_err(format!("internal error: {e}")))?;
    Ok(Some(arr.into_any().unbind()))
}

/// The items as f64 when all are numbers or nulls (NaN) with at least one number.
fn floats(a: &[Value]) -> Option<Vec<f64>> {
    if !a.iter().any(Value::is_number) {
        return None;
    }
    a.iter()
        .map(|x| match x {
            Value::Number(n) => n.as_f64(),
            Value::Null => Some(f64::NAN),
            _ => None,
        })
        .collect()
}

/// The shared arguments of a command.
fn request(
    study: Option<PathBuf>,
    preset: Option<String>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
) -> runner::Request {
    runner::Request {
        study,
        preset,
        sets,
        out,
        json: true,
        threads,
    }
}

/// Runs a command whose result is its JSON summary.
fn command(
    py: Python<'_>,
    req: runner::Request,
    progress: Option<Py<PyAny>>,
    work: impl FnOnce(&runner::Request) -> Result<(), RunError> + Send + 'static,
) -> PyResult<Py<PyAny>> {
    let threads = req.threads;
    let output = execute(py, threads, progress, move || work(&req))?;
    summary(py, &output)
}

fn continuation(name: &str) -> PyResult<runner::Continuation> {
    Ok(match name {
        "none" => runner::Continuation::None,
        "forward" => runner::Continuation::Forward,
        "backward" => runner::Continuation::Backward,
        "both" => runner::Continuation::Both,
        other => {
            return Err(PyValueError::new_err(format!(
                "continuation = `{other}`: allowed none, forward, backward, both"
            )))
        }
    })
}

fn data_method(name: &str) -> PyResult<runner::DataMethod> {
    Ok(match name {
        "rosenstein" => runner::DataMethod::Rosenstein,
        "kantz" => runner::DataMethod::Kantz,
        other => {
            return Err(PyValueError::new_err(format!(
                "method = `{other}`: allowed rosenstein, kantz"
            )))
        }
    })
}

/// `shard="K/N"` parsed as `--shard` is (bad text is a `ValueError` naming `--shard`).
fn shard(text: Option<String>) -> PyResult<Option<runner::shard::Shard>> {
    text.map(|t| runner::shard::Shard::parse(&t))
        .transpose()
        .map_err(|e| PyValueError::new_err(e.to_string()))
}

/// `gearwhirl merge FILES… --out OUT`: the shard files joined into the single-machine result.
#[pyfunction]
#[pyo3(signature = (files, out, progress=None))]
fn merge(
    py: Python<'_>,
    files: Vec<PathBuf>,
    out: PathBuf,
    progress: Option<Py<PyAny>>,
) -> PyResult<Py<PyAny>> {
    let output = execute(py, None, progress, move || {
        runner::merge(&files, &out, true)
    })?;
    summary(py, &output)
}

/// `gearwhirl simulate`.
#[pyfunction]
#[pyo3(signature = (study=None, preset=None, sets=vec![], out=None, threads=None, progress=None))]
fn simulate(
    py: Python<'_>,
    study: Option<PathBuf>,
    preset: Option<String>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Py<PyAny>> {
    let req = request(study, preset, sets, out, threads);
    command(py, req, progress, runner::simulate)
}

/// `gearwhirl bifurcation`.
#[pyfunction]
#[pyo3(signature = (study=None, preset=None, sets=vec![], out=None, threads=None, progress=None,
    *, param, from_, to, steps, continuation="none", resume=false, mle=false, waterfall=None,
    shard=None))]
fn bifurcation(
    py: Python<'_>,
    study: Option<PathBuf>,
    preset: Option<String>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
    param: String,
    from_: f64,
    to: f64,
    steps: usize,
    continuation: &str,
    resume: bool,
    mle: bool,
    waterfall: Option<String>,
    shard: Option<String>,
) -> PyResult<Py<PyAny>> {
    let shard = self::shard(shard)?;
    let s = runner::SweepRequest {
        param,
        from: from_,
        to,
        steps,
        continuation: self::continuation(continuation)?,
        resume,
        mle,
        waterfall,
        shard,
    };
    let req = request(study, preset, sets, out, threads);
    command(py, req, progress, move |r| runner::bifurcation(r, &s))
}

/// `gearwhirl run`.
#[pyfunction]
#[pyo3(signature = (study=None, preset=None, sets=vec![], out=None, threads=None, progress=None,
    *, resume=false, shard=None))]
fn run(
    py: Python<'_>,
    study: Option<PathBuf>,
    preset: Option<String>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
    resume: bool,
    shard: Option<String>,
) -> PyResult<Py<PyAny>> {
    let shard = self::shard(shard)?;
    let req = request(study, preset, sets, out, threads);
    command(py, req, progress, move |r| {
        runner::run(r, resume, shard).map(|_| ())
    })
}

/// `gearwhirl map`.
#[pyfunction]
#[pyo3(signature = (study=None, preset=None, sets=vec![], out=None, threads=None, progress=None,
    *, resume=false, shard=None))]
fn map(
    py: Python<'_>,
    study: Option<PathBuf>,
    preset: Option<String>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
    resume: bool,
    shard: Option<String>,
) -> PyResult<Py<PyAny>> {
    let shard = self::shard(shard)?;
    let req = request(study, preset, sets, out, threads);
    command(py, req, progress, move |r| {
        runner::map(r, resume, shard).map(|_| ())
    })
}

fn data_options(
    data: Option<PathBuf>,
    column: Option<String>,
    embedding: Option<usize>,
    delay: Option<usize>,
) -> runner::DataOptions {
    runner::DataOptions {
        data,
        column,
        embedding,
        delay,
    }
}

/// `gearwhirl lyapunov`.
#[pyfunction]
#[pyo3(signature = (study=None, preset=None, sets=vec![], out=None, threads=None, progress=None,
    *, spectrum=false, separation=1e-8, data=None, column=None, embedding=None, delay=None,
    sample_interval=None, method="rosenstein"))]
fn lyapunov(
    py: Python<'_>,
    study: Option<PathBuf>,
    preset: Option<String>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
    spectrum: bool,
    separation: f64,
    data: Option<PathBuf>,
    column: Option<String>,
    embedding: Option<usize>,
    delay: Option<usize>,
    sample_interval: Option<f64>,
    method: &str,
) -> PyResult<Py<PyAny>> {
    let l = runner::LyapunovRequest {
        spectrum,
        separation,
        data: data_options(data, column, embedding, delay),
        sample_interval,
        method: data_method(method)?,
    };
    let req = request(study, preset, sets, out, threads);
    command(py, req, progress, move |r| runner::lyapunov(r, &l))
}

/// `gearwhirl dimension`.
#[pyfunction]
#[pyo3(signature = (study=None, preset=None, sets=vec![], out=None, threads=None, progress=None,
    *, data=None, column=None, embedding=None, delay=None, theiler=None, radii=None))]
fn dimension(
    py: Python<'_>,
    study: Option<PathBuf>,
    preset: Option<String>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
    data: Option<PathBuf>,
    column: Option<String>,
    embedding: Option<usize>,
    delay: Option<usize>,
    theiler: Option<usize>,
    radii: Option<String>,
) -> PyResult<Py<PyAny>> {
    let d = runner::DimensionRequest {
        data: data_options(data, column, embedding, delay),
        theiler,
        radii,
    };
    let req = request(study, preset, sets, out, threads);
    command(py, req, progress, move |r| runner::dimension(r, &d))
}

/// `gearwhirl embed`.
#[pyfunction]
#[pyo3(signature = (study=None, preset=None, sets=vec![], out=None, threads=None, progress=None,
    *, data=None, column=None, embedding=None, delay=None, max_dimension=10))]
fn embed(
    py: Python<'_>,
    study: Option<PathBuf>,
    preset: Option<String>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
    data: Option<PathBuf>,
    column: Option<String>,
    embedding: Option<usize>,
    delay: Option<usize>,
    max_dimension: usize,
) -> PyResult<Py<PyAny>> {
    let d = data_options(data, column, embedding, delay);
    let req = request(study, preset, sets, out, threads);
    command(py, req, progress, move |r| {
        runner::embed(r, &d, max_dimension)
    })
}

/// `gearwhirl equilibrium`.
#[pyfunction]
#[pyo3(signature = (study=None, preset=None, sets=vec![], out=None, threads=None, progress=None))]
fn equilibrium(
    py: Python<'_>,
    study: Option<PathBuf>,
    preset: Option<String>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Py<PyAny>> {
    let req = request(study, preset, sets, out, threads);
    command(py, req, progress, runner::equilibrium)
}

/// `gearwhirl stability`.
#[pyfunction]
#[pyo3(signature = (study=None, preset=None, sets=vec![], out=None, threads=None, progress=None))]
fn stability(
    py: Python<'_>,
    study: Option<PathBuf>,
    preset: Option<String>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Py<PyAny>> {
    let req = request(study, preset, sets, out, threads);
    command(py, req, progress, runner::stability)
}

/// `gearwhirl bearing`.
#[pyfunction]
#[pyo3(signature = (study=None, preset=None, sets=vec![], out=None, threads=None, progress=None))]
fn bearing(
    py: Python<'_>,
    study: Option<PathBuf>,
    preset: Option<String>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Py<PyAny>> {
    let req = request(study, preset, sets, out, threads);
    command(py, req, progress, runner::bearing)
}

/// `gearwhirl response`.
#[pyfunction]
#[pyo3(signature = (study=None, preset=None, sets=vec![], out=None, threads=None, progress=None,
    *, param, from_, to, steps, one_way=false))]
fn response(
    py: Python<'_>,
    study: Option<PathBuf>,
    preset: Option<String>,
    sets: Vec<String>,
    out: Option<PathBuf>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
    param: String,
    from_: f64,
    to: f64,
    steps: usize,
    one_way: bool,
) -> PyResult<Py<PyAny>> {
    let r = runner::ResponseRequest {
        param,
        from: from_,
        to,
        steps,
        one_way,
    };
    let req = request(study, preset, sets, out, threads);
    command(py, req, progress, move |q| runner::response(q, &r))
}

/// `gearwhirl keys [--preset NAME]`: the listing's text (a TOML document with comments).
#[pyfunction]
#[pyo3(signature = (preset=None))]
fn keys_text(py: Python<'_>, preset: Option<String>) -> PyResult<String> {
    let output = execute(py, None, None, move || runner::keys(preset.as_deref()))?;
    Ok(output.join("\n"))
}

/// TOML text as JSON text (for the Python side, which may lack `tomllib`).
#[pyfunction]
fn toml_to_json(text: &str) -> PyResult<String> {
    let v: toml::Value = toml::from_str(text).map_err(|e| PyValueError::new_err(e.to_string()))?;
    serde_json::to_string(&v).map_err(|e| PyValueError::new_err(e.to_string()))
}

/// JSON text (an object) as a TOML document (a study given as a dict).
#[pyfunction]
fn json_to_toml(text: &str) -> PyResult<String> {
    let v: toml::Value =
        serde_json::from_str(text).map_err(|e| PyValueError::new_err(format!("study: {e}")))?;
    toml::to_string(&v).map_err(|e| PyValueError::new_err(format!("study: {e}")))
}

/// The names of the presets in the registry.
#[pyfunction]
fn presets() -> Vec<&'static str> {
    gearwhirl::family::PRESETS.iter().map(|p| p.name).collect()
}

/// The native module.
#[pymodule]
fn _gearwhirl(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(bifurcation, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(map, m)?)?;
    m.add_function(wrap_pyfunction!(merge, m)?)?;
    m.add_function(wrap_pyfunction!(lyapunov, m)?)?;
    m.add_function(wrap_pyfunction!(dimension, m)?)?;
    m.add_function(wrap_pyfunction!(embed, m)?)?;
    m.add_function(wrap_pyfunction!(equilibrium, m)?)?;
    m.add_function(wrap_pyfunction!(stability, m)?)?;
    m.add_function(wrap_pyfunction!(bearing, m)?)?;
    m.add_function(wrap_pyfunction!(response, m)?)?;
    m.add_function(wrap_pyfunction!(keys_text, m)?)?;
    m.add_function(wrap_pyfunction!(toml_to_json, m)?)?;
    m.add_function(wrap_pyfunction!(json_to_toml, m)?)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    Ok(())
}
