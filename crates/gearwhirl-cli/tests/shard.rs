//! End-to-end tests of sharded sweeps (`--shard K/N`), `gearwhirl merge` and `gearwhirl
//! slurm`: a merged 3-shard run equals the unsharded run byte for byte on every data and
//! figure file; the manifest and the point files differ only in wall times and the command
//! line; bad shard sets and bad `--shard` values are refused.

mod common;

use common::{assert_same_output, bin, files, s, without_wall_times};
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Output;

fn tmp(name: &str) -> PathBuf {
    common::tmp("shard", name)
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("binary runs")
}

fn ok(args: &[&str]) -> Output {
    let o = run(args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// Tiny sweeps: 10 transient and 5 recorded revolutions per point.
const FAST: [&str; 4] = [
    "--set",
    "integration.transient_revolutions=10",
    "--set",
    "integration.recorded_revolutions=5",
];

/// Runs `args` once whole into `dir/whole` and as 3 shards into `dir/shard-K`, merges the
/// shards (given in a shuffled order) into `dir/merged` and compares; returns the shard files.
fn shard_and_merge(dir: &Path, args: &[&str]) -> Vec<PathBuf> {
    let whole = dir.join("whole");
    let mut a = args.to_vec();
    a.extend(["--out", s(&whole)]);
    ok(&a);
    let mut shard_files = Vec::new();
    for k in 1..=3 {
        let out = dir.join(format!("shard-{k}"));
        let spec = format!("{k}/3");
        let mut a = args.to_vec();
        a.extend(["--shard", &spec, "--out", s(&out)]);
        ok(&a);
        let file = out.join(format!("shard-{k}-of-3.json"));
        assert!(file.exists());
        assert!(
            !out.join("manifest.json").exists()
                && !files(&out)
                    .iter()
                    .any(|f| f.extension().is_some_and(|e| e == "png" || e == "csv")),
            "a shard writes no manifest and no figures or tables"
        );
        shard_files.push(file);
    }
    let merged = dir.join("merged");
    ok(&[
        "merge",
        s(&shard_files[2]),
        s(&shard_files[0]),
        s(&shard_files[1]),
        "--out",
        s(&merged),
    ]);
    let compared = assert_same_output(&whole, &merged);
    assert!(compared >= 3, "data and figure files compared: {compared}");
    shard_files
}

/// A 3-shard `bifurcation` merged equals the unsharded run (7 points: shards of 3, 2, 2).
#[test]
fn sharded_bifurcation_merges_to_the_unsharded_run() {
    let dir = tmp("bif");
    let mut args = vec![
        "bifurcation",
        "--param",
        "s",
        "--from",
        "0.5",
        "--to",
        "1.7",
        "--steps",
        "7",
    ];
    args.extend(FAST);
    let shards = shard_and_merge(&dir, &args);
    let sizes: Vec<usize> = shards
        .iter()
        .map(|f| {
            let v: Value = serde_json::from_slice(&std::fs::read(f).unwrap()).unwrap();
            v["sweeps"][0]["points"].as_array().unwrap().len()
        })
        .collect();
    assert_eq!(sizes, [3, 2, 2]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A study with a map and a sweep: 3-shard `run` and 3-shard `map` merged equal their
/// unsharded runs.
#[test]
fn sharded_run_and_map_merge_to_the_unsharded_runs() {
    let dir = tmp("run");
    let study = dir.join("study.toml");
    std::fs::write(
        &study,
        "preset = \"water-gear-rotor\"\n[integration]\ntransient_revolutions = 10\n\
         recorded_revolutions = 5\n\
         [[analysis]]\nkind = \"map\"\nx = \"s\"\nx_from = 0.6\nx_to = 1.0\nx_steps = 3\n\
         y = \"xi_r\"\ny_from = 0.1\ny_to = 0.3\ny_steps = 2\n\
         [[analysis]]\nkind = \"bifurcation\"\nparam = \"s\"\nfrom = 0.5\nto = 1.5\nsteps = 5\n\
         signals = [\"x_b\", \"x_g\", \"x_r\"]\n",
    )
    .unwrap();
    shard_and_merge(&dir.join("run"), &["run", s(&study)]);
    shard_and_merge(&dir.join("map"), &["map", s(&study)]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The merge refuses, naming the cause and writing nothing: a missing shard (named), a
/// duplicated shard, a shard of another study (fingerprint) and shards of another N.
#[test]
fn merge_refuses_missing_duplicate_and_foreign_shards() {
    let dir = tmp("bad");
    let sweep = |out: &Path, shard: &str, extra: &[&str]| {
        let mut a = vec![
            "bifurcation",
            "--param",
            "s",
            "--from",
            "0.8",
            "--to",
            "1.2",
            "--steps",
            "3",
            "--shard",
            shard,
            "--out",
            s(out),
        ];
        a.extend(FAST);
        a.extend(extra);
        ok(&a);
    };
    let f = |name: &str, k: usize, n: usize| dir.join(name).join(format!("shard-{k}-of-{n}.json"));
    for k in 1..=3 {
        sweep(&dir.join(format!("a{k}")), &format!("{k}/3"), &[]);
    }
    sweep(
        &dir.join("other"),
        "2/3",
        &["--set", "parameters.rotor_mass_kg=33"],
    );
    sweep(&dir.join("n2"), "2/2", &[]);
    let merged = dir.join("merged");
    let cases: Vec<(Vec<PathBuf>, &str)> = vec![
        (vec![f("a1", 1, 3), f("a3", 3, 3)], "shard 2 of 3 missing"),
        (vec![f("a1", 1, 3)], "shards 2, 3 of 3 missing"),
        (
            vec![f("a1", 1, 3), f("a2", 2, 3), f("a3", 3, 3), f("a1", 1, 3)],
            "shard 1 of 3 is given twice",
        ),
        (
            vec![f("a1", 1, 3), f("other", 2, 3), f("a3", 3, 3)],
            "another study",
        ),
        (vec![f("a1", 1, 3), f("n2", 2, 2), f("a3", 3, 3)], "one N"),
    ];
    for (shards, needle) in cases {
        let mut a = vec!["merge".to_string()];
        a.extend(shards.iter().map(|p| s(p).to_string()));
        a.extend(["--out".into(), s(&merged).into()]);
        let o = bin().args(&a).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{needle}: {err}");
        assert!(err.contains(needle), "{needle}: {err}");
        assert!(!merged.exists(), "nothing written: {needle}");
    }
    // Not a shard file at all.
    let junk = dir.join("junk.json");
    std::fs::write(&junk, "{\"a\": 1}").unwrap();
    let o = run(&["merge", s(&junk), "--out", s(&merged)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a gearwhirl shard file"));
    // The complete set merges.
    ok(&[
        "merge",
        s(&f("a1", 1, 3)),
        s(&f("a2", 2, 3)),
        s(&f("a3", 3, 3)),
        "--out",
        s(&merged),
    ]);
    assert!(merged.join("bifurcation-s.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--shard 0/3`, `4/3`, `a/b` (and `3`) are refused by `bifurcation`, `run` and `map` with
/// exit 2 naming `--shard` and the form K/N, before any output; a continuation sweep is
/// refused with `--shard` because a branch is serial; the gear pair has no sharding.
#[test]
fn bad_shard_values_and_continuation_are_refused() {
    let dir = tmp("spec");
    let out = dir.join("out");
    let study = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/quick-speed-sweep.toml");
    let bif = [
        "bifurcation",
        "--param",
        "s",
        "--from",
        "1",
        "--to",
        "2",
        "--steps",
        "2",
    ];
    let commands: [Vec<&str>; 3] = [bif.to_vec(), vec!["run", s(&study)], vec!["map", s(&study)]];
    for c in &commands {
        for spec in ["0/3", "4/3", "a/b", "3"] {
            let mut a = c.clone();
            a.extend(["--shard", spec, "--out", s(&out)]);
            let o = run(&a);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{a:?}: {err}");
            assert!(
                err.contains("--shard") && err.contains("K/N"),
                "{a:?}: {err}"
            );
            assert!(!out.exists(), "{a:?}: nothing written");
        }
    }
    let mut a = bif.to_vec();
    a.extend([
        "--continuation",
        "forward",
        "--shard",
        "1/2",
        "--out",
        s(&out),
    ]);
    let o = run(&a);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--shard") && err.contains("serial"), "{err}");
    assert!(!out.exists());
    let cont = dir.join("cont.toml");
    std::fs::write(
        &cont,
        "preset = \"water-gear-rotor\"\n[[analysis]]\nkind = \"bifurcation\"\nname = \"up\"\n\
         param = \"s\"\nfrom = 0.5\nto = 1.5\nsteps = 3\ncontinuation = \"forward\"\n",
    )
    .unwrap();
    let o = run(&["run", s(&cont), "--shard", "1/2", "--out", s(&out)]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("analysis `up`") && err.contains("serial"),
        "{err}"
    );
    let o = run(&[
        "bifurcation",
        "--preset",
        "backlash-gear-pair",
        "--param",
        "pinion_speed_rpm",
        "--from",
        "8000",
        "--to",
        "9000",
        "--steps",
        "2",
        "--shard",
        "1/2",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--shard") && err.contains("water-gear-rotor"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--resume` on a shard whose run was interrupted (two of its point files gone) computes
/// only those points: the others keep their bytes (their wall times would change if
/// recomputed) and the shard file equals the uninterrupted one but for those wall times.
#[test]
fn resume_on_a_shard_computes_only_its_missing_points() {
    let dir = tmp("resume");
    let out = dir.join("shard");
    let mut args = vec![
        "bifurcation",
        "--param",
        "s",
        "--from",
        "0.5",
        "--to",
        "1.5",
        "--steps",
        "9",
        "--shard",
        "2/3",
        "--out",
        s(&out),
    ];
    args.extend(FAST);
    ok(&args);
    let points = out.join("points").join("bifurcation-s");
    let read = |f: &str| std::fs::read(points.join(f)).unwrap();
    let names = ["fresh-00001.json", "fresh-00004.json", "fresh-00007.json"];
    assert_eq!(
        files(&points),
        names.iter().map(PathBuf::from).collect::<BTreeSet<_>>()
    );
    let kept = read(names[1]);
    let before: Value =
        serde_json::from_slice(&std::fs::read(out.join("shard-2-of-3.json")).unwrap()).unwrap();
    std::fs::remove_file(points.join(names[0])).unwrap();
    std::fs::remove_file(points.join(names[2])).unwrap();
    std::fs::remove_file(out.join("shard-2-of-3.json")).unwrap();
    args.push("--resume");
    ok(&args);
    assert_eq!(
        read(names[1]),
        kept,
        "the saved point is reused, not recomputed"
    );
    assert!(points.join(names[0]).exists() && points.join(names[2]).exists());
    let mut after: Value =
        serde_json::from_slice(&std::fs::read(out.join("shard-2-of-3.json")).unwrap()).unwrap();
    assert_eq!(
        after["sweeps"][0]["points"][1], before["sweeps"][0]["points"][1],
        "reused point identical, wall time included"
    );
    let mut before = before;
    without_wall_times(&mut after);
    without_wall_times(&mut before);
    assert_eq!(after, before);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `gearwhirl slurm` writes an array script (1-N, each task `run --shard K/N` into
/// shards/K) and a merge script, submits nothing without `--submit`, and refuses a study
/// whose sweeps use continuation before writing anything.
#[test]
fn slurm_writes_the_array_and_merge_scripts() {
    let dir = tmp("slurm");
    let study = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/quick-speed-sweep.toml");
    let out = dir.join("cluster");
    let o = ok(&[
        "slurm",
        s(&study),
        "--shards",
        "3",
        "--partition",
        "debug",
        "--time",
        "00:10:00",
        "--set",
        "integration.transient_revolutions=10",
        "--out",
        s(&out),
        "--json",
    ]);
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v.get("array_job").is_none(), "not submitted");
    let array = std::fs::read_to_string(out.join("slurm-array.sh")).unwrap();
    let merge = std::fs::read_to_string(out.join("slurm-merge.sh")).unwrap();
    for needle in [
        "#SBATCH --array=1-3",
        "#SBATCH --partition=debug",
        "#SBATCH --time=00:10:00",
        " run '",
        "quick-speed-sweep.toml' --set 'integration.transient_revolutions=10' --shard \
         \"${SLURM_ARRAY_TASK_ID}/3\" --resume",
        "/shards/\"${SLURM_ARRAY_TASK_ID}\"",
        env!("CARGO_BIN_EXE_gearwhirl"),
    ] {
        assert!(array.contains(needle), "{needle}\n{array}");
    }
    for needle in [" merge '", "/shards/*/shard-*-of-3.json", "'/result"] {
        assert!(merge.contains(needle), "{needle}\n{merge}");
    }
    let cont = dir.join("cont.toml");
    std::fs::write(
        &cont,
        "preset = \"water-gear-rotor\"\n[[analysis]]\nkind = \"bifurcation\"\nparam = \"s\"\n\
         from = 0.5\nto = 1.5\nsteps = 3\ncontinuation = \"both\"\n",
    )
    .unwrap();
    let out2 = dir.join("cont-out");
    let o = run(&["slurm", s(&cont), "--shards", "2", "--out", s(&out2)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("serial"));
    assert!(!out2.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
