//! `gearwhirl slurm STUDY.toml --shards N`: a SLURM job array that runs the study's shards
//! and a dependent job that merges them (see [`shard`](mod@super::shard)).
//!
//! Layout below the output folder `DIR`:
//!
//! | path | what |
//! |---|---|
//! | `DIR/slurm-array.sh` | the array job: task K runs `gearwhirl run STUDY --shard K/N --resume --out DIR/shards/K` |
//! | `DIR/slurm-merge.sh` | the merge job: `gearwhirl merge DIR/shards/*/shard-*-of-N.json --out DIR/result` |
//! | `DIR/shards/K/` | shard K's file and its point store (a requeued task resumes from it) |
//! | `DIR/result/` | the merged result: the files of a single-machine `run` |
//! | `DIR/logs/` | the jobs' standard output and error |
//!
//! The merge job is submitted with `--dependency=afterok:<array job id>`, so it starts only
//! when every task succeeded. With `submit`, both are submitted with `sbatch --parsable` and
//! the job ids are returned. The scripts call the program, the study and the folders by
//! absolute paths: the nodes need to see them at the same paths (a shared file system).

use super::RunError;
use serde_json::json;
use std::path::{Path, PathBuf};

/// What `gearwhirl slurm` is asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct SlurmRequest {
    /// The study file (run by every task with `--shard`).
    pub study: PathBuf,
    /// `--set KEY=VALUE` overrides passed to every task.
    pub sets: Vec<String>,
    /// Number of shards N (the array is 1-N).
    pub shards: usize,
    /// `--partition`, if any.
    pub partition: Option<String>,
    /// `--time` limit per task, `[D-]HH:MM:SS`, if any.
    pub time: Option<String>,
    /// CPUs per task (each task's `--threads`).
    pub cpus_per_task: usize,
    /// The output folder `DIR`.
    pub out: PathBuf,
    /// The `gearwhirl` program the jobs run.
    pub program: PathBuf,
    /// Submit both jobs with `sbatch`.
    pub submit: bool,
    /// Print a JSON summary.
    pub json: bool,
}

/// The two generated scripts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SlurmScripts {
    /// The array job.
    pub array: String,
    /// The merge job.
    pub merge: String,
}

/// A word quoted for the shell (single quotes; a `'` becomes `'\''`).
fn quote(word: &str) -> String {
    format!("'{}'", word.replace('\'', r"'\''"))
}

fn absolute(p: &Path) -> Result<PathBuf, RunError> {
    std::path::absolute(p)
        .map_err(|e| RunError::Input(format!("cannot make {} absolute: {e}", p.display())))
}

/// Checks `[D-]HH:MM:SS` (or `MM:SS`, `MM`), the forms sbatch takes that we pass through.
fn valid_time(t: &str) -> bool {
    let (days, rest) = match t.split_once('-') {
        Some((d, r)) => (Some(d), r),
        None => (None, t),
    };
    let parts: Vec<&str> = rest.split(':').collect();
    let digits = |s: &str| !s.is_empty() && s.len() <= 3 && s.bytes().all(|b| b.is_ascii_digit());
    days.is_none_or(digits) && (1..=3).contains(&parts.len()) && parts.iter().all(|p| digits(p))
}

/// The array and merge scripts of a request (pure: nothing is written or checked on disk).
pub fn scripts(r: &SlurmRequest) -> Result<SlurmScripts, RunError> {
    if r.shards == 0 {
        return Err(RunError::Input(
            "--shards = 0 is out of range: allowed >= 1".into(),
        ));
    }
    if r.cpus_per_task == 0 {
        return Err(RunError::Input(
            "--cpus-per-task = 0 is out of range: allowed >= 1".into(),
        ));
    }
    if let Some(t) = &r.time {
        if !valid_time(t) {
            return Err(RunError::Input(format!(
                "--time `{t}`: expected HH:MM:SS or D-HH:MM:SS"
            )));
        }
    }
    if let Some(p) = &r.partition {
        if p.is_empty() || p.chars().any(|c| c.is_whitespace() || c == '\'') {
            return Err(RunError::Input(format!(
                "--partition `{p}`: expected a partition name without spaces"
            )));
        }
    }
    let out = r.out.display().to_string();
    if out.chars().any(char::is_whitespace) {
        return Err(RunError::Input(format!(
            "--out `{out}`: #SBATCH --output cannot name a folder with spaces"
        )));
    }
    let (n, c) = (r.shards, r.cpus_per_task);
    let stem = r
        .study
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "study".into())
        .replace(
            |ch: char| !ch.is_ascii_alphanumeric() && ch != '-' && ch != '_',
            "_",
        );
    let header = |name: &str| {
        let mut h = format!("#!/bin/bash\n#SBATCH --job-name=gearwhirl-{stem}{name}\n");
        if let Some(p) = &r.partition {
            h += &format!("#SBATCH --partition={p}\n");
        }
        if let Some(t) = &r.time {
            h += &format!("#SBATCH --time={t}\n");
        }
        h += &format!("#SBATCH --cpus-per-task={c}\n");
        h
    };
    let array_header = header("");
    let merge_header = header("-merge");
    let sets: String = r
        .sets
        .iter()
        .map(|s| format!(" --set {}", quote(s)))
        .collect();
    let program = quote(&r.program.display().to_string());
    let array = format!(
        "{array_header}#SBATCH --array=1-{n}\n#SBATCH --output={out}/logs/shard-%a.out\n\
         # Written by `gearwhirl slurm`: task K of the array computes shard K/{n} of the study's\n\
         # fresh-start sweeps and maps into {out}/shards/K (a requeued task resumes there).\n\
         set -euo pipefail\n\
         exec {program} run {study}{sets} --shard \"${{SLURM_ARRAY_TASK_ID}}/{n}\" --resume \\\n\
         \x20   --threads \"${{SLURM_CPUS_PER_TASK:-{c}}}\" --out {qout}/shards/\"${{SLURM_ARRAY_TASK_ID}}\"\n",
        study = quote(&r.study.display().to_string()),
        qout = quote(&out),
    );
    let merge = format!(
        "{merge_header}#SBATCH --output={out}/logs/merge.out\n\
         # Written by `gearwhirl slurm`: merges the {n} shards into {out}/result (the files of a\n\
         # single-machine run). Submit it after the array job:\n\
         #   sbatch --dependency=afterok:<array job id> {out}/slurm-merge.sh\n\
         set -euo pipefail\n\
         exec {program} merge {qout}/shards/*/shard-*-of-{n}.json \\\n\
         \x20   --threads \"${{SLURM_CPUS_PER_TASK:-{c}}}\" --out {qout}/result\n",
        qout = quote(&out),
    );
    Ok(SlurmScripts { array, merge })
}

/// The job id in `sbatch --parsable` output (`ID` or `ID;CLUSTER`).
pub fn parse_job_id(stdout: &str) -> Option<u64> {
    stdout.trim().split(';').next()?.trim().parse().ok()
}

fn sbatch(args: &[&str]) -> Result<u64, RunError> {
    let o = std::process::Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .map_err(|e| RunError::Compute(format!("cannot run sbatch: {e}")))?;
    let stdout = String::from_utf8_lossy(&o.stdout);
    if !o.status.success() {
        return Err(RunError::Compute(format!(
            "sbatch {} failed ({}): {}",
            args.join(" "),
            o.status,
            String::from_utf8_lossy(&o.stderr).trim()
        )));
    }
    parse_job_id(&stdout).ok_or_else(|| {
        RunError::Compute(format!(
            "sbatch {}: no job id in its output `{}`",
            args.join(" "),
            stdout.trim()
        ))
    })
}

/// `gearwhirl slurm`: checks the study (as its shards will, so a bad study or a continuation
/// sweep is refused now, not on the cluster), writes the two scripts and with `submit`
/// submits them.
pub fn slurm(r: &SlurmRequest) -> Result<(), RunError> {
    let mut r = r.clone();
    r.study = absolute(&r.study)?;
    r.out = absolute(&r.out)?;
    r.program = absolute(&r.program)?;
    let scripts = scripts(&r)?;
    super::output::check_out_dir(&r.out)?;
    super::rotor::check_shardable(&super::Request {
        study: Some(r.study.clone()),
        sets: r.sets.clone(),
        ..Default::default()
    })?;
    let io = |p: &Path, e: std::io::Error| {
        RunError::Compute(format!("cannot write {}: {e}", p.display()))
    };
    let logs = r.out.join("logs");
    std::fs::create_dir_all(&logs).map_err(|e| io(&logs, e))?;
    let array = r.out.join("slurm-array.sh");
    let merge = r.out.join("slurm-merge.sh");
    for (p, text) in [(&array, &scripts.array), (&merge, &scripts.merge)] {
        crate::io::write_atomic(p, text.as_bytes()).map_err(|e| io(p, e))?;
    }
    note!("wrote {} and {}", array.display(), merge.display());
    let mut summary = json!({
        "array_script": array.display().to_string(),
        "merge_script": merge.display().to_string(),
        "result": r.out.join("result").display().to_string(),
        "shards": r.shards,
    });
    if r.submit {
        let a = sbatch(&[&array.display().to_string()])?;
        let m = sbatch(&[
            &format!("--dependency=afterok:{a}"),
            &merge.display().to_string(),
        ])?;
        note!(
            "submitted array job {a} ({} tasks) and merge job {m}",
            r.shards
        );
        summary["array_job"] = json!(a);
        summary["merge_job"] = json!(m);
    } else {
        note!(
            "submit with: a=$(sbatch --parsable {}) && sbatch --dependency=afterok:$a {}",
            array.display(),
            merge.display()
        );
    }
    if r.json {
        super::print_json(&summary);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request() -> SlurmRequest {
        SlurmRequest {
            study: "/data/it's/sweep.toml".into(),
            sets: vec!["integration.transient_revolutions=10".into()],
            shards: 3,
            partition: Some("short".into()),
            time: Some("01:30:00".into()),
            cpus_per_task: 2,
            out: "/scratch/out".into(),
            program: "/opt/bin/gearwhirl".into(),
            submit: false,
            json: false,
        }
    }

    /// The array script: a 1-3 array whose task K runs shard K/3 into shards/K with the
    /// overrides, partition, time and CPUs; the merge script merges shards/*/shard-*-of-3.json
    /// into result; paths are quoted for the shell.
    #[test]
    fn scripts_hold_the_array_the_shard_and_the_merge() {
        let s = scripts(&request()).unwrap();
        for line in [
            "#!/bin/bash",
            "#SBATCH --array=1-3",
            "#SBATCH --partition=short",
            "#SBATCH --time=01:30:00",
            "#SBATCH --cpus-per-task=2",
            "#SBATCH --output=/scratch/out/logs/shard-%a.out",
            "exec '/opt/bin/gearwhirl' run '/data/it'\\''s/sweep.toml' --set \
             'integration.transient_revolutions=10' --shard \"${SLURM_ARRAY_TASK_ID}/3\" --resume \\",
            "    --threads \"${SLURM_CPUS_PER_TASK:-2}\" --out '/scratch/out'/shards/\"${SLURM_ARRAY_TASK_ID}\"",
        ] {
            assert!(s.array.lines().any(|l| l == line), "{line}\n{}", s.array);
        }
        for line in [
            "#SBATCH --job-name=gearwhirl-sweep-merge",
            "#SBATCH --output=/scratch/out/logs/merge.out",
            "#   sbatch --dependency=afterok:<array job id> /scratch/out/slurm-merge.sh",
            "exec '/opt/bin/gearwhirl' merge '/scratch/out'/shards/*/shard-*-of-3.json \\",
            "    --threads \"${SLURM_CPUS_PER_TASK:-2}\" --out '/scratch/out'/result",
        ] {
            assert!(s.merge.lines().any(|l| l == line), "{line}\n{}", s.merge);
        }
        assert!(!s.merge.contains("--array"));
    }

    /// Bad counts, times, partitions and output folders are refused naming the option.
    #[test]
    fn bad_requests_are_refused() {
        type Edit = fn(&mut SlurmRequest);
        let cases: [(Edit, &str); 5] = [
            (|r| r.shards = 0, "--shards"),
            (|r| r.cpus_per_task = 0, "--cpus-per-task"),
            (|r| r.time = Some("ninety".into()), "--time"),
            (|r| r.partition = Some("a b".into()), "--partition"),
            (|r| r.out = "/a b".into(), "--out"),
        ];
        for (edit, needle) in cases {
            let mut r = request();
            edit(&mut r);
            let e = scripts(&r).unwrap_err().to_string();
            assert!(e.contains(needle), "{needle}: {e}");
        }
        assert!(valid_time("2-00:00:00") && valid_time("30") && valid_time("10:00"));
    }

    /// `sbatch --parsable` prints `ID` or `ID;CLUSTER`.
    #[test]
    fn job_ids_parse() {
        assert_eq!(parse_job_id("1234\n"), Some(1234));
        assert_eq!(parse_job_id("77;cluster\n"), Some(77));
        assert_eq!(parse_job_id("Submitted batch job 5"), None);
    }
}
