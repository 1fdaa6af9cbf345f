//! The time-series commands: `embed`, `dimension`, and `lyapunov --data`, on a measured series
//! (CSV or NPY column) or on signals of a simulated model.

use crate::commands::{load, simulated_signals};
use crate::{Failure, StudyArgs};
use gearwhirl::analysis::timeseries::correlation::CorrelationSumConfig;
use gearwhirl::analysis::timeseries::delay::{
    average_mutual_information, delay_from_autocorrelation, HistogramBins,
};
use gearwhirl::analysis::timeseries::dimension::{correlation_dimension, ScalingRegionConfig};
use gearwhirl::analysis::timeseries::embedding::{
    false_nearest_neighbours, smith_criterion, FnnConfig,
};
use gearwhirl::analysis::timeseries::lyapunov_data::{
    kantz, rosenstein, KantzConfig, RosensteinConfig,
};
use gearwhirl::analysis::timeseries::{TheilerWindow, TimeSeriesError};
use gearwhirl::io::read_series;
use serde_json::{json, Value};
use std::path::PathBuf;
use std::process::ExitCode;

/// A series with its name, sample interval and the unit of that interval.
pub type NamedSeries = (String, Vec<f64>, f64, String);

/// Where a series comes from.
pub struct DataArgs<'a> {
    /// A data file, or `None` for the model.
    pub data: Option<&'a PathBuf>,
    /// Column name or index.
    pub column: Option<&'a str>,
}

fn ts_err(what: &str, e: TimeSeriesError) -> Failure {
    // Every time-series error is about the input (too short, constant, non-finite, invalid).
    Failure::Input(format!("{what}: {e}"))
}

/// The series to analyse: one from a file, or x_b, x_g, x_r of the simulated model.
/// Returns (name, series, sample interval, interval unit).
fn series_of(
    args: &StudyArgs,
    d: &DataArgs,
    sample_interval: Option<f64>,
) -> Result<Vec<NamedSeries>, Failure> {
    if let Some(path) = d.data {
        if args.study.is_some() || args.preset.is_some() || !args.sets.is_empty() {
            return Err(Failure::Input(
                "give either --data or a study/preset, not both".into(),
            ));
        }
        let v = read_series(path, d.column)?;
        let dt = sample_interval.unwrap_or(1.0);
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Failure::Input(format!(
                "--sample-interval = {dt} is out of range: allowed > 0"
            )));
        }
        let unit = if sample_interval.is_some() {
            "unit time".to_string()
        } else {
            "sample".to_string()
        };
        let name = d
            .column
            .map(str::to_string)
            .unwrap_or_else(|| "series".into());
        Ok(vec![(name, v, dt, unit)])
    } else {
        if crate::reference::selected(args)? {
            return crate::reference::series(args, d.column);
        }
        if d.column.is_some() {
            return Err(Failure::Input("--column needs --data".into()));
        }
        let (study, _) = load(args)?;
        simulated_signals(&study, &["x_b", "x_g", "x_r"])
    }
}

fn acf_delay(name: &str, x: &[f64]) -> Result<(usize, Value), Failure> {
    let max_lag = (x.len() / 10).clamp(2, 20_000);
    let a = delay_from_autocorrelation(x, max_lag).map_err(|e| ts_err(name, e))?;
    let delay = a.first_zero.or(a.first_one_over_e).unwrap_or(1).max(1);
    Ok((
        delay,
        json!({"first_zero": a.first_zero, "first_one_over_e": a.first_one_over_e, "max_lag": max_lag}),
    ))
}

/// The default delay: the smaller of the first minimum of the average mutual information
/// (Fraser–Swinney) and the autocorrelation delay (first zero, else first 1/e). The smaller
/// one guards each rule's failure: the ACF zero of a flow can be many correlation times late
/// (Lorenz: 318 vs 20 samples), and the AMI of a map decays at once, so its "first minimum"
/// is noise (Hénon: 18 vs 1).
fn default_delay(name: &str, x: &[f64]) -> Result<usize, Failure> {
    let max_lag = (x.len() / 10).clamp(2, 20_000);
    let ami = average_mutual_information(x, max_lag, HistogramBins::Sturges)
        .map_err(|e| ts_err(name, e))?;
    let acf = acf_delay(name, x)?.0;
    Ok(match ami.first_minimum {
        Some(d) if d >= 1 => d.min(acf),
        _ => acf,
    })
}

/// `gearwhirl embed`: delay (ACF, AMI) and embedding-dimension (FNN) suggestions.
pub fn embed(
    args: &StudyArgs,
    d: &DataArgs,
    max_dimension: usize,
    delay: Option<usize>,
) -> Result<ExitCode, Failure> {
    if d.data.is_none() && !crate::reference::selected(args)? {
        return Err(Failure::Input(
            "`embed` needs --data FILE (and --column NAME), or a reference --preset".into(),
        ));
    }
    let mut out = Vec::new();
    let fixed_delay = delay;
    for (name, x, _, _) in series_of(args, d, None)? {
        let (delay, acf) = acf_delay(&name, &x)?;
        let max_lag = (x.len() / 10).clamp(2, 20_000);
        let ami = average_mutual_information(&x, max_lag, HistogramBins::Sturges)
            .map_err(|e| ts_err(&name, e))?;
        let fnn_delay = match fixed_delay {
            Some(t) => t.max(1),
            None => default_delay(&name, &x)?,
        };
        let fnn = false_nearest_neighbours(&x, &FnnConfig::new(max_dimension, fnn_delay))
            .map_err(|e| ts_err(&name, e))?;
        let m = fnn.suggested;
        let smith = m.map(|m| smith_criterion(x.len(), m as f64));
        let mut warnings: Vec<String> = fnn.warnings.iter().map(|w| w.to_string()).collect();
        if let Some(sm) = &smith {
            if !sm.met {
                warnings.push(format!(
                    "Smith's criterion N ≥ 42^M is not met: N = {}, 42^{} = {:.0}",
                    sm.samples, sm.integer_dimension, sm.required_samples
                ));
            }
        }
        for w in &warnings {
            eprintln!("warning ({name}): {w}");
        }
        out.push(json!({
            "signal": name,
            "samples": x.len(),
            "delay_autocorrelation": delay,
            "autocorrelation": acf,
            "delay_mutual_information": ami.first_minimum,
            "embedding_fnn": m,
            "fnn_delay": fnn_delay,
            "fnn_fraction": fnn.fraction,
            "theiler": fnn.theiler,
            "warnings": warnings,
        }));
    }
    let v = out.into_iter().next().unwrap_or(Value::Null);
    if args.json {
        println!("{v}");
    } else {
        eprintln!(
            "delay: {} (autocorrelation), {} (mutual information); embedding: {} (false nearest neighbours)",
            v["delay_autocorrelation"], v["delay_mutual_information"], v["embedding_fnn"]
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// `gearwhirl dimension`: Grassberger–Procaccia D₂ with scaling-region detection.
pub fn dimension(
    args: &StudyArgs,
    d: &DataArgs,
    embedding: Option<usize>,
    delay: Option<usize>,
    theiler: Option<usize>,
) -> Result<ExitCode, Failure> {
    let mut results = Vec::new();
    for (name, x, _, _) in series_of(args, d, None)? {
        let tau = match delay {
            Some(d) => d,
            None => default_delay(&name, &x)?,
        };
        let m = embedding.unwrap_or(4);
        if tau == 0 || m == 0 {
            return Err(Failure::Input(
                "--delay and --embedding must be >= 1".into(),
            ));
        }
        let mut cfg = CorrelationSumConfig::new(m, tau);
        if let Some(w) = theiler {
            cfg.theiler = TheilerWindow::Fixed(w);
        }
        eprintln!(
            "{name}: correlation sum, m = {m}, delay = {tau}, {} samples",
            x.len()
        );
        let r = correlation_dimension(&x, &cfg, &ScalingRegionConfig::default())
            .map_err(|e| ts_err(&name, e))?;
        let warnings: Vec<String> = r.warnings.iter().map(|w| w.to_string()).collect();
        for w in &warnings {
            eprintln!("warning ({name}): {w}");
        }
        results.push(json!({
            "signal": name,
            "d2": r.d2,
            "fit_range": r.fit_range.map(|(a, b)| vec![a, b]),
            "embedding": m,
            "delay": tau,
            "theiler": r.sum.theiler,
            "samples": x.len(),
            "radii": r.sum.radii,
            "correlation_sum": r.sum.c,
            "local_slopes": r.local_slopes,
            "warnings": warnings,
        }));
    }
    let mut top = results[0].clone();
    if results.len() > 1 {
        top["signals"] = Value::Array(results.clone());
    }
    if args.json {
        println!("{top}");
    } else {
        for r in &results {
            eprintln!("{}: D2 = {} over {}", r["signal"], r["d2"], r["fit_range"]);
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// `gearwhirl lyapunov --data`: Rosenstein's largest exponent of a series.
pub fn lyapunov_data(
    args: &StudyArgs,
    d: &DataArgs,
    embedding: Option<usize>,
    delay: Option<usize>,
    sample_interval: Option<f64>,
    method: crate::DataMethod,
) -> Result<ExitCode, Failure> {
    let (name, x, dt, unit) = series_of(args, d, sample_interval)?.remove(0);
    let tau = match delay {
        Some(d) => d.max(1),
        None => default_delay(&name, &x)?,
    };
    let m = embedding.unwrap_or(4).max(1);
    let steps = (x.len() / 20).clamp(10, 500);
    let (r, method_name) = if method == crate::DataMethod::Kantz {
        let mut cfg = KantzConfig::new(m, tau, steps);
        cfg.sample_interval = dt;
        (
            kantz(&x, &cfg).map_err(|e| ts_err(&name, e))?,
            "Kantz (1994), neighbours within a radius",
        )
    } else {
        let mut cfg = RosensteinConfig::new(m, tau, steps);
        cfg.sample_interval = dt;
        (
            rosenstein(&x, &cfg).map_err(|e| ts_err(&name, e))?,
            "Rosenstein (1993), k-d tree nearest neighbours",
        )
    };
    let warnings: Vec<String> = r.warnings.iter().map(|w| w.to_string()).collect();
    for w in &warnings {
        eprintln!("warning ({name}): {w}");
    }
    let v = json!({
        "signal": name,
        "mle": r.lambda_per_time,
        "unit": format!("per {unit}"),
        "mle_per_sample": r.lambda_per_sample,
        "method": method_name,
        "fit_range": [r.fit_range.0, r.fit_range.1],
        "embedding": m,
        "delay": tau,
        "theiler": r.theiler,
        "divergence": r.divergence,
        "warnings": warnings,
    });
    if args.json {
        println!("{v}");
    } else {
        eprintln!("{name}: MLE = {} per {unit}", r.lambda_per_time);
    }
    Ok(ExitCode::SUCCESS)
}

/// The `diagnostics` analysis: simulate, then for each signal D₂ and Rosenstein's exponent,
/// and Benettin's exponent of the model; data, figures and a JSON summary.
pub fn diagnostics<M: gearwhirl::model::RotorModel<N>, const N: usize>(
    out: &mut crate::output::OutDir,
    name: &str,
    study: &gearwhirl::config::Study,
    signals: &[String],
    embedding: usize,
    delay: Option<usize>,
) -> Result<Value, Failure> {
    use crate::commands::{indices, mle_settings, write_simulation};
    use gearwhirl::analysis::response::run_response;
    use gearwhirl::integrate::rk4::Rk4Config;
    let model: M = study.build()?;
    let mut settings = study.response;
    settings.record_series = true;
    let r = run_response(&model, study.initial_state_of(&model)?, &settings);
    if !r.report.status.is_ok() {
        return Err(Failure::Compute(format!(
            "{name}: simulation {}",
            r.report.status
        )));
    }
    let idx = indices::<M, N>(signals);
    write_simulation::<M, N>(out, name, study, &r, &idx)?;
    let series = r.series.as_ref().expect("recorded");
    let dt = settings.step() * series.every as f64;
    let cfg = Rk4Config {
        step: settings.step(),
        mode: settings.mode,
    };
    let bs = mle_settings(study);
    let system = model
        .largest_lyapunov(r.report.t, r.report.x, &cfg, &bs)
        .map_err(|e| Failure::Compute(format!("{name}: Lyapunov exponent: {e}")))?;
    let mut per_signal = Vec::new();
    let mut dim_curves = Vec::new();
    let mut div_curves = Vec::new();
    for (&i, sig) in idx.iter().zip(signals) {
        let x = series.column(i);
        let tau = match delay {
            Some(d) => d,
            None => default_delay(sig, &x)?,
        };
        let d2 = correlation_dimension(
            &x,
            &CorrelationSumConfig::new(embedding, tau),
            &ScalingRegionConfig::default(),
        )
        .map_err(|e| ts_err(sig, e))?;
        let mut rc = RosensteinConfig::new(embedding, tau, (x.len() / 20).clamp(10, 500));
        rc.sample_interval = dt;
        let ro = rosenstein(&x, &rc).map_err(|e| ts_err(sig, e))?;
        let warnings: Vec<String> = d2
            .warnings
            .iter()
            .map(|w| format!("D2: {w}"))
            .chain(ro.warnings.iter().map(|w| format!("Rosenstein: {w}")))
            .collect();
        per_signal.push(json!({
            "signal": sig,
            "d2": d2.d2,
            "fit_range": d2.fit_range.map(|(a, b)| vec![a, b]),
            "embedding": embedding,
            "delay": tau,
            "theiler": d2.sum.theiler,
            "mle_rosenstein": ro.lambda_per_time,
            "mle_rosenstein_per_revolution": ro.lambda_per_time * std::f64::consts::TAU,
            "mle_unit": "1/τ (per unit dimensionless time)",
            "warnings": warnings,
        }));
        dim_curves.push((sig.clone(), d2));
        div_curves.push((sig.clone(), ro));
    }
    let paths =
        crate::figures::diagnostics(&out.dir, name, study, &dim_curves, &div_curves, &system)?;
    out.figures(&paths);
    Ok(json!({
        "kind": "diagnostics",
        "name": name,
        "speed_ratio": study.speed_ratio,
        "mle": system.mle,
        "unit": system.unit,
        "mle_per_revolution": system.per_revolution,
        "mle_method": system.method,
        "signals": per_signal,
    }))
}
