//! Golden outputs of the seed-000 models (tier 4, regression): a few stroboscopic values and
//! largest exponents per model variant, produced once by this program and stored in
//! `tests/golden/seed000.json`, so that a refactor that changes a result cannot slip by.
//!
//! The values go through the command line (`gearwhirl simulate --json` and
//! `gearwhirl lyapunov --json`): the study keys are the most stable interface there is, so the
//! file stays valid while the library underneath is restructured.
//!
//! Regenerate (only after a change of result that is understood and intended, and say so in the
//! commit): `GEARWHIRL_BLESS=1 cargo test -p gearwhirl-cli --test golden`.

use serde_json::{json, Value};
use std::path::PathBuf;
use std::process::Command;

/// Run length of the section values: short enough that each case takes a few milliseconds,
/// long enough that the transient has passed through every nonlinearity (film, backlash).
const SECTION_RUN: [&str; 4] = [
    "--set",
    "integration.transient_revolutions=30",
    "--set",
    "integration.recorded_revolutions=4",
];

/// Run length of the exponents (Benettin, renormalised once per revolution).
const EXPONENT_RUN: [&str; 4] = [
    "--set",
    "integration.transient_revolutions=30",
    "--set",
    "integration.recorded_revolutions=40",
];

/// Section values agree to this (units of C). Same arithmetic gives the same bits (the test
/// also counts them); a reordering of sums changes a value by a few ulps per step, and on the
/// contracting (period-1) and neutral (torus) orbits used here that stays below 1e-12 over the
/// 20 400 steps of a run. A change of the model moves values by far more than 1e-6.
const SECTION_TOLERANCE: f64 = 1e-11;

/// Exponents agree to this (per unit τ). The Benettin separation d₀ = 1e-8 carries a relative
/// round-off of ~1e-16/1e-8 = 1e-8 per renormalisation; averaged over 40 revolutions (251 τ) of
/// ln(d/d₀) that is ~1e-9 per unit τ. Physical changes (a different model or method) move the
/// exponent by more than 1e-4.
const EXPONENT_TOLERANCE: f64 = 1e-7;

/// The variants: name, speed ratio, extra `--set` overrides.
const CASES: &[(&str, f64, &[&str])] = &[
    ("base", 0.5, &[]),
    ("base-torus", 2.0, &[]),
    ("base-plain-rk4", 1.0, &["integration.method=rk4-plain"]),
    ("v1-frozen-torsion", 0.5, &["model.torsion=frozen"]),
    ("v2-separate-pinion", 0.5, &["model.pinion=separate"]),
    ("v3-two-stations", 0.5, &["model.stations=two"]),
    (
        "v2-v3",
        0.5,
        &["model.pinion=separate", "model.stations=two"],
    ),
    (
        "v4-quadratic-damping",
        0.5,
        &["parameters.housing_quadratic_damping_ns2_per_m2=2.0e4"],
    ),
    (
        "line-of-action-vertical",
        0.5,
        &["model.line_of_action=vertical"],
    ),
    (
        "line-of-action-20deg",
        0.5,
        &[
            "model.line_of_action=pressure-angle",
            "model.pressure_angle_deg=20",
        ],
    ),
    (
        "rectangular-mesh",
        0.5,
        &["model.mesh_stiffness=rectangular"],
    ),
    ("no-backlash", 0.5, &["model.backlash=false"]),
    (
        "suspension-frequency",
        0.5,
        &["model.natural_frequency=suspension"],
    ),
    ("short-pi-film", 0.5, &["model.film_law=short-pi-film"]),
    ("long-pi-film", 0.5, &["model.film_law=long-pi-film"]),
    ("laminar", 0.5, &["model.turbulence=laminar"]),
    ("constantinescu", 0.5, &["model.turbulence=constantinescu"]),
    ("hirs", 0.5, &["model.turbulence=hirs"]),
    (
        "static-equilibrium-start",
        0.5,
        &["model.start=static-equilibrium"],
    ),
];

const SIGNALS: [&str; 6] = ["x_b", "y_b", "x_g", "y_g", "x_r", "y_r"];

fn golden_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden/seed000.json")
}

fn args_of(command: &str, s: f64, sets: &[&str], run: &[&str]) -> Vec<String> {
    let mut a = vec![
        command.to_string(),
        "--json".into(),
        "--set".into(),
        format!("model.speed_ratio={s}"),
    ];
    a.extend(run.iter().map(|v| v.to_string()));
    for kv in sets {
        a.push("--set".into());
        a.push(kv.to_string());
    }
    a
}

fn run_json(args: &[String]) -> Value {
    let o = Command::new(env!("CARGO_BIN_EXE_gearwhirl"))
        .args(args)
        .output()
        .expect("binary runs");
    assert!(
        o.status.success(),
        "gearwhirl {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("JSON summary")
}

/// Computes every case now.
fn compute() -> Value {
    let cases: Vec<Value> = CASES
        .iter()
        .map(|(name, s, sets)| {
            let sim_args = args_of("simulate", *s, sets, &SECTION_RUN);
            let sim = run_json(&sim_args);
            assert_eq!(sim["status"], "ok", "{name}");
            let lyap_args = args_of("lyapunov", *s, sets, &EXPONENT_RUN);
            let lyap = run_json(&lyap_args);
            let mut poincare = serde_json::Map::new();
            for k in SIGNALS {
                poincare.insert(k.into(), sim["poincare"][k].clone());
            }
            json!({
                "name": name,
                "simulate": format!("gearwhirl {}", sim_args.join(" ")),
                "lyapunov": format!("gearwhirl {}", lyap_args.join(" ")),
                "poincare": poincare,
                "mle": lyap["mle"],
            })
        })
        .collect();
    json!({
        "about": "Golden outputs of the seed-000 models; regenerate with \
                  GEARWHIRL_BLESS=1 cargo test -p gearwhirl-cli --test golden",
        "cases": cases,
    })
}

fn num(v: &Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{what}: not a number: {v}"))
}

/// Oracle: the stored golden file (values this program produced at the commit that blessed
/// it). Tolerances: [`SECTION_TOLERANCE`], [`EXPONENT_TOLERANCE`]; every case, every signal.
#[test]
fn seed000_golden_outputs_are_unchanged() {
    let now = compute();
    if std::env::var_os("GEARWHIRL_BLESS").is_some() {
        let text = serde_json::to_string_pretty(&now).expect("serialisable") + "\n";
        std::fs::create_dir_all(golden_path().parent().unwrap()).unwrap();
        std::fs::write(golden_path(), text).expect("write the golden file");
        eprintln!("blessed {}", golden_path().display());
        return;
    }
    let stored: Value = serde_json::from_str(
        &std::fs::read_to_string(golden_path()).expect("the golden file exists"),
    )
    .expect("golden JSON");
    let stored = stored["cases"].as_array().expect("cases");
    let now = now["cases"].as_array().unwrap();
    assert_eq!(stored.len(), now.len(), "number of golden cases");
    let (mut compared, mut identical) = (0usize, 0usize);
    let mut failures = Vec::new();
    for (g, n) in stored.iter().zip(now) {
        let name = g["name"].as_str().unwrap();
        assert_eq!(g["name"], n["name"], "case order");
        for k in SIGNALS {
            let gv = g["poincare"][k].as_array().expect("stored values");
            let nv = n["poincare"][k].as_array().expect("values");
            assert_eq!(gv.len(), nv.len(), "{name} {k}: number of section points");
            for (a, b) in gv.iter().zip(nv) {
                let (a, b) = (num(a, name), num(b, name));
                compared += 1;
                identical += (a.to_bits() == b.to_bits()) as usize;
                if (a - b).abs() > SECTION_TOLERANCE {
                    failures.push(format!("{name} {k}: golden {a:e}, now {b:e}"));
                }
            }
        }
        let (a, b) = (num(&g["mle"], name), num(&n["mle"], name));
        compared += 1;
        identical += (a.to_bits() == b.to_bits()) as usize;
        if (a - b).abs() > EXPONENT_TOLERANCE {
            failures.push(format!("{name} mle: golden {a:e}, now {b:e}"));
        }
    }
    eprintln!("golden: {identical} of {compared} values identical bit for bit");
    assert!(
        failures.is_empty(),
        "golden outputs changed:\n{}",
        failures.join("\n")
    );
}
