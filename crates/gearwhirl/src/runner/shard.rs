//! Sharded sweeps and their bit-identical merge (`--shard K/N`, `gearwhirl merge`).
//!
//! **Assignment.** Shard K of N (1 ≤ K ≤ N) owns the point indices i with
//! i mod N = K − 1 of every fresh-start sweep and map of the study: a fixed rule of the
//! index alone, so the subset never depends on which node runs it, and the shards differ in
//! size by at most one point (balanced; neighbouring values, which often cost alike, go to
//! different shards). A fresh-start point depends only on its own value, so a point computed
//! in a shard is bit for bit the point of a single-machine run.
//!
//! **Continuation.** A continuation branch is serial (each point starts from the previous
//! point's final state), so `--shard` is refused for a sweep with `continuation` other than
//! `none`, before any computation, with that reason. (Sharding by branch would give at most
//! two shards and was not worth the special case.)
//!
//! **Shard file.** A shard writes `OUT/shard-K-of-N.json` ([`ShardFile`]): the format tag, the
//! program version, the study fingerprint, K and N, the command with its sweep arguments, the
//! study as canonical TOML (so `merge` needs nothing but the shard files) and, per sweep, its
//! point fingerprint, its number of points, the indices owned and the points. Its points are
//! also kept in `OUT/points/<sweep>/` as in any sweep, so `--resume` on a shard computes only
//! its missing points. A shard writes no figures and no manifest.
//!
//! **Merge.** [`merge`] reads the shard files and refuses them unless they carry one format,
//! one study fingerprint and one N, no shard appears twice and none is missing (the missing K
//! are named), and, per sweep, the indices of all shards cover every point exactly once with
//! each index owned by its shard's rule and each point at its index. It then writes the
//! points into `DIR/points/<sweep>/` and runs the study's normal output path (figures, CSV,
//! NPY, manifest) over that store with every point found; a point the store lacks (a
//! fingerprint that does not match after reloading the study) is an error, never a
//! recomputation. Analyses that are not sweeps (orbits, sections, diagnostics, simulations)
//! and the spectrum cascades (which rerun each point from its final state) are computed by the
//! merge itself, exactly as a single-machine run computes them.

use super::RunError;
use crate::analysis::bifurcation::{fingerprint, DirectoryStore, PointStore, SweepPoint};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Format tag of a shard file (bumped when its fields change).
pub const SHARD_FORMAT: &str = "gearwhirl shard 1";

/// One shard of a sharded run: shard `k` of `n` (1 ≤ k ≤ n).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard's number, 1-based.
    pub k: usize,
    /// The number of shards.
    pub n: usize,
}

impl Shard {
    /// Parses `K/N` (whole numbers, 1 ≤ K ≤ N); anything else is bad input naming `--shard`
    /// and the allowed form.
    pub fn parse(text: &str) -> Result<Shard, RunError> {
        let bad = || {
            RunError::Input(format!(
                "--shard `{text}`: expected K/N with whole numbers 1 <= K <= N (for example 2/3)"
            ))
        };
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }

    /// Whether the shard owns point index `i` (i mod N = K − 1).
    pub fn owns(&self, i: usize) -> bool {
        i % self.n == self.k - 1
    }

    /// The indices of `total` points the shard owns, ascending.
    pub fn indices(&self, total: usize) -> Vec<usize> {
        (self.k - 1..total).step_by(self.n).collect()
    }

    /// The shard file's name, `shard-K-of-N.json`.
    pub fn file_name(&self) -> String {
        format!("shard-{}-of-{}.json", self.k, self.n)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

/// How the runner treats the sweeps of a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SweepMode {
    /// A normal single-machine run.
    Whole,
    /// Compute only this shard's points and write its shard file.
    Shard(Shard),
    /// Every point is already in the store (written by [`merge`]): compute none.
    Merge,
}

impl SweepMode {
    /// The shard, when sharding.
    pub(crate) fn shard(&self) -> Option<Shard> {
        match self {
            SweepMode::Shard(s) => Some(*s),
            _ => None,
        }
    }
}

/// The command a shard belongs to, with what the merge needs to rerun its output path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "name", rename_all = "lowercase")]
pub enum ShardCommand {
    /// `gearwhirl bifurcation` with its sweep arguments (continuation is always `none`).
    Bifurcation {
        /// `--param` as given.
        param: String,
        /// `--from`.
        from: f64,
        /// `--to`.
        to: f64,
        /// `--steps`.
        steps: usize,
        /// `--mle`.
        mle: bool,
        /// `--waterfall`.
        waterfall: Option<String>,
    },
    /// `gearwhirl run STUDY`.
    Run,
    /// `gearwhirl map STUDY`.
    Map,
}

/// The points of one sweep (or map) computed by a shard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardSweep {
    /// The sweep's name (its point folder below `points/`).
    pub name: String,
    /// `bifurcation` or `map`.
    pub kind: String,
    /// The sweep's point fingerprint (16 hex digits), as stored in each point.
    pub fingerprint: String,
    /// Number of points of the whole sweep.
    pub total: usize,
    /// The indices this shard owns, ascending.
    pub indices: Vec<usize>,
    /// Its points, in the order of `indices`.
    pub points: Vec<SweepPoint>,
}

/// A shard result file (`shard-K-of-N.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardFile {
    /// [`SHARD_FORMAT`].
    pub format: String,
    /// The program version that computed it.
    pub gearwhirl_version: String,
    /// The study fingerprint ([`study_fingerprint`], 16 hex digits): equal for every shard of
    /// one study and command.
    pub fingerprint: String,
    /// K.
    pub shard: usize,
    /// N.
    pub shards: usize,
    /// The command and its sweep arguments.
    pub command: ShardCommand,
    /// The study (with its `--set`s applied) as canonical TOML.
    pub study_toml: String,
    /// The sweeps' points.
    pub sweeps: Vec<ShardSweep>,
}

/// A fingerprint as 16 hex digits (JSON numbers above 2⁵³ lose digits in many readers).
pub(crate) fn hex(fp: u64) -> String {
    format!("{fp:016x}")
}

/// The canonical JSON text of a value: object keys sorted at every level, no whitespace,
/// floats in serde_json's shortest round-trip form. Independent of serde_json's
/// `preserve_order` feature (the keys are sorted here, not by the map type).
pub fn canonical_json(v: &serde_json::Value) -> String {
    use serde_json::Value;
    match v {
        Value::Object(m) => {
            let sorted: BTreeMap<&String, &Value> = m.iter().collect();
            let fields: Vec<String> = sorted
                .into_iter()
                .map(|(k, v)| {
                    format!(
                        "{}:{}",
                        serde_json::to_string(k).expect("a string serialises"),
                        canonical_json(v)
                    )
                })
                .collect();
            format!("{{{}}}", fields.join(","))
        }
        Value::Array(a) => format!(
            "[{}]",
            a.iter().map(canonical_json).collect::<Vec<_>>().join(",")
        ),
        other => serde_json::to_string(other).expect("a JSON value serialises"),
    }
}

/// The fingerprint of a serialisable input plus a definition: FNV-1a 64 ([`fingerprint`], a
/// fixed algorithm, unlike Rust's `DefaultHasher`) of `tag`, the program version and point
/// format, the canonical JSON of `input` and of `definition`, one per line. Key order and
/// whitespace of a study file cannot change it (the study is parsed first); any value can.
pub fn canonical_fingerprint<T: Serialize>(
    tag: &str,
    input: &T,
    definition: &serde_json::Value,
) -> u64 {
    let input = serde_json::to_value(input).expect("a study serialises to JSON");
    fingerprint(&format!(
        "{tag}\n{}\n{}\n{}",
        super::rotor::POINT_FORMAT,
        canonical_json(&input),
        canonical_json(definition)
    ))
}

/// The study fingerprint of a shard file: the study and the command.
pub fn study_fingerprint<T: Serialize>(study: &T, command: &ShardCommand) -> u64 {
    let command = serde_json::to_value(command).expect("serialisable");
    canonical_fingerprint("study", study, &command)
}

/// Writes `dir/shard-K-of-N.json` atomically; returns its path.
pub(crate) fn write_shard_file(dir: &Path, file: &ShardFile) -> Result<PathBuf, RunError> {
    let path = dir.join(Shard::file_name(&Shard {
        k: file.shard,
        n: file.shards,
    }));
    let text = serde_json::to_string(file).expect("serialisable shard");
    crate::io::write_atomic(&path, text.as_bytes())
        .map_err(|e| RunError::Compute(format!("cannot write {}: {e}", path.display())))?;
    Ok(path)
}

/// Reads a shard file; an unreadable or malformed file is bad input naming it.
pub fn read_shard_file(path: &Path) -> Result<ShardFile, RunError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| RunError::Input(format!("cannot read shard file {}: {e}", path.display())))?;
    let file: ShardFile = serde_json::from_str(&text).map_err(|e| {
        RunError::Input(format!(
            "{} is not a gearwhirl shard file: {e}",
            path.display()
        ))
    })?;
    if file.format != SHARD_FORMAT {
        return Err(RunError::Input(format!(
            "{}: shard format `{}`, this program reads `{SHARD_FORMAT}`",
            path.display(),
            file.format
        )));
    }
    Ok(file)
}

/// Checks that `shards` (with the files they came from) are the complete, disjoint shards of
/// one study: one fingerprint, one N, every K from 1 to N once, and per sweep every index
/// exactly once, owned by its shard and holding its own point.
pub fn check_shards(shards: &[(PathBuf, ShardFile)]) -> Result<(), RunError> {
    let bad = |m: String| Err(RunError::Input(m));
    let Some((first_path, first)) = shards.first() else {
        return bad("merge: give at least one shard file".into());
    };
    for (path, s) in shards {
        if s.fingerprint != first.fingerprint {
            return bad(format!(
                "{} belongs to another study or command (fingerprint {}) than {} (fingerprint \
                 {}): shards of different studies cannot be merged",
                path.display(),
                s.fingerprint,
                first_path.display(),
                first.fingerprint
            ));
        }
        if s.shards != first.shards {
            return bad(format!(
                "{} is a shard of {}, {} of {}: all shards must have one N",
                path.display(),
                s.shards,
                first_path.display(),
                first.shards
            ));
        }
        if s.shard == 0 || s.shard > s.shards {
            return bad(format!(
                "{}: shard {} of {} is out of range",
                path.display(),
                s.shard,
                s.shards
            ));
        }
    }
    let n = first.shards;
    let mut seen: BTreeMap<usize, &Path> = BTreeMap::new();
    for (path, s) in shards {
        if let Some(other) = seen.insert(s.shard, path) {
            return bad(format!(
                "shard {} of {n} is given twice ({} and {})",
                s.shard,
                other.display(),
                path.display()
            ));
        }
    }
    // At most 10 missing shards are named (a forged N of 10¹⁸ must not be enumerated).
    let absent = n - seen.len();
    if absent > 0 {
        let mut missing: Vec<String> = (1..=n)
            .filter(|k| !seen.contains_key(k))
            .take(10)
            .map(|k| k.to_string())
            .collect();
        if absent > missing.len() {
            missing.push(format!("and {} more", absent - missing.len()));
        }
        return bad(format!(
            "shard{} {} of {n} missing (expected shard-K-of-{n}.json for every K from 1 to {n})",
            if absent > 1 { "s" } else { "" },
            missing.join(", ")
        ));
    }
    if let Some((path, _)) = shards
        .iter()
        .find(|(_, s)| s.sweeps.len() != first.sweeps.len())
    {
        return bad(format!(
            "{} lists another number of sweeps than {}",
            path.display(),
            first_path.display()
        ));
    }
    for (j, sweep) in first.sweeps.iter().enumerate() {
        // The points the shards hold must number the sweep's total before a table of that size
        // is made (a forged total cannot make the merge allocate more than the files hold).
        let held: usize = shards
            .iter()
            .map(|(_, s)| s.sweeps.get(j).map_or(0, |w| w.points.len()))
            .sum();
        if held != sweep.total {
            return bad(format!(
                "sweep `{}`: the shards hold {held} points, the sweep has {} (every point must be \
                 in exactly one shard)",
                sweep.name, sweep.total
            ));
        }
        let mut covered = vec![0usize; sweep.total];
        for (path, s) in shards {
            let Some(own) = s.sweeps.get(j).filter(|w| {
                w.name == sweep.name && w.fingerprint == sweep.fingerprint && w.total == sweep.total
            }) else {
                return bad(format!(
                    "{}: its sweeps differ from {}'s (sweep `{}`)",
                    path.display(),
                    first_path.display(),
                    sweep.name
                ));
            };
            let shard = Shard { k: s.shard, n };
            if own.points.len() != own.indices.len() {
                return bad(format!(
                    "{}: sweep `{}` lists {} indices but {} points",
                    path.display(),
                    sweep.name,
                    own.indices.len(),
                    own.points.len()
                ));
            }
            for (&i, p) in own.indices.iter().zip(&own.points) {
                if i >= sweep.total || !shard.owns(i) || p.index != i {
                    return bad(format!(
                        "{}: sweep `{}` point index {i} is not one of shard {shard}'s",
                        path.display(),
                        sweep.name
                    ));
                }
                covered[i] += 1;
            }
        }
        if let Some(i) = covered.iter().position(|&c| c != 1) {
            return bad(format!(
                "sweep `{}`: point {i} is covered {} times by the shards (must be once)",
                sweep.name, covered[i]
            ));
        }
    }
    Ok(())
}

/// `gearwhirl merge SHARD_FILES… --out DIR`: checks the shards ([`check_shards`]) and writes
/// into `out` exactly what the single-machine run of the study writes (see the module
/// documentation), computing no sweep point.
pub fn merge(files: &[PathBuf], out: &Path, json: bool) -> Result<(), RunError> {
    let mut shards = Vec::with_capacity(files.len());
    for f in files {
        shards.push((f.clone(), read_shard_file(f)?));
    }
    check_shards(&shards)?;
    super::output::check_out_dir(out)?;
    let first = &shards[0].1;
    super::report::message(&format!(
        "merging {} shards of {} sweep(s) into {}",
        first.shards,
        first.sweeps.len(),
        out.display()
    ));
    // The study as a file for the normal loader, outside the output folder.
    let study = std::env::temp_dir().join(format!(
        "gearwhirl-merge-{}-{}.toml",
        std::process::id(),
        first.fingerprint
    ));
    crate::io::write_atomic(&study, first.study_toml.as_bytes())
        .map_err(|e| RunError::Compute(format!("cannot write {}: {e}", study.display())))?;
    let result = (|| {
        for (j, sweep) in first.sweeps.iter().enumerate() {
            let dir = out.join("points").join(&sweep.name);
            if dir.exists() {
                std::fs::remove_dir_all(&dir).map_err(|e| {
                    RunError::Compute(format!("cannot clear {}: {e}", dir.display()))
                })?;
            }
            let store = DirectoryStore::new(&dir);
            for (_, s) in &shards {
                for p in &s.sweeps[j].points {
                    store.save(p).map_err(|e| {
                        RunError::Compute(format!("cannot write into {}: {e}", dir.display()))
                    })?;
                }
            }
        }
        let req = super::Request {
            study: Some(study.clone()),
            out: Some(out.to_path_buf()),
            json,
            ..Default::default()
        };
        match &first.command {
            ShardCommand::Bifurcation {
                param,
                from,
                to,
                steps,
                mle,
                waterfall,
            } => super::rotor::bifurcation_mode(
                &req,
                param,
                *from,
                *to,
                *steps,
                crate::analysis::bifurcation::Continuation::None,
                true,
                *mle,
                waterfall.as_deref(),
                SweepMode::Merge,
            ),
            ShardCommand::Run => super::rotor::run_mode(&req, true, SweepMode::Merge).map(|_| ()),
            ShardCommand::Map => super::rotor::map_mode(&req, true, SweepMode::Merge).map(|_| ()),
        }
    })();
    let _ = std::fs::remove_file(&study);
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `K/N` parses for 1 ≤ K ≤ N; 0/3, 4/3, a/b, 3 and empty are refused naming `--shard`.
    #[test]
    fn shard_parse_and_assignment() {
        assert_eq!(Shard::parse("2/3").unwrap(), Shard { k: 2, n: 3 });
        assert_eq!(Shard::parse("1/1").unwrap(), Shard { k: 1, n: 1 });
        for bad in ["0/3", "4/3", "a/b", "3", "", "1/0", "-1/3", "1/3/4"] {
            let e = Shard::parse(bad).unwrap_err().to_string();
            assert!(e.contains("--shard") && e.contains("K/N"), "{bad}: {e}");
        }
        // Every index owned by exactly one shard; sizes differ by at most one.
        let total = 10;
        let mut owner = vec![0; total];
        let mut sizes = Vec::new();
        for k in 1..=3 {
            let s = Shard { k, n: 3 };
            let idx = s.indices(total);
            sizes.push(idx.len());
            for i in idx {
                assert!(s.owns(i));
                owner[i] += 1;
            }
        }
        assert!(owner.iter().all(|&c| c == 1));
        assert_eq!(sizes, [4, 3, 3]);
        assert!(Shard { k: 3, n: 5 }.indices(2).is_empty());
    }

    /// The sweep and study fingerprints hash the parsed study: two study files that differ
    /// only in key order, table order and whitespace give one fingerprint; a changed value, a
    /// changed sweep definition or another command gives another.
    #[test]
    fn fingerprints_ignore_layout_and_see_values() {
        use crate::config::RawStudy;
        let a = "preset = \"water-gear-rotor\"\n[integration]\ntransient_revolutions = 10\n\
                 recorded_revolutions = 5\n[parameters]\nrotor_mass_kg = 30.0\n";
        let b =
            "  preset='water-gear-rotor'  # comment\n[parameters]\n  rotor_mass_kg   =   30.0\n\n\
                 [integration]\nrecorded_revolutions=5\ntransient_revolutions=10\n";
        let c = a.replace("30.0", "30.5");
        let study = |t: &str| RawStudy::from_toml(t, "test").unwrap().validate().unwrap();
        let def = serde_json::json!({"kind": "bifurcation", "values": [0.5, 1.0]});
        let fp = |t: &str| crate::runner::rotor::sweep_fingerprint(&study(t), &def);
        assert_eq!(fp(a), fp(b));
        assert_ne!(fp(a), fp(&c));
        let other = serde_json::json!({"kind": "bifurcation", "values": [0.5, 1.25]});
        assert_ne!(
            fp(a),
            crate::runner::rotor::sweep_fingerprint(&study(a), &other)
        );
        let run = |t: &str| study_fingerprint(&study(t).raw, &ShardCommand::Run);
        assert_eq!(run(a), run(b));
        assert_ne!(run(a), run(&c));
        assert_ne!(run(a), study_fingerprint(&study(a).raw, &ShardCommand::Map));
    }

    /// Forged sizes cannot make the check allocate or loop beyond the files' contents: an N of
    /// 2⁶⁰ names ten missing shards and counts the rest; a sweep total of 2⁶⁰ with no points
    /// is refused by its point count before any table of that size is made.
    #[test]
    fn check_shards_is_bounded_by_the_files_not_by_forged_sizes() {
        let forged = |shards: usize, total: usize| ShardFile {
            format: SHARD_FORMAT.into(),
            gearwhirl_version: "0".into(),
            fingerprint: "00".into(),
            shard: 1,
            shards,
            command: ShardCommand::Run,
            study_toml: String::new(),
            sweeps: vec![ShardSweep {
                name: "up".into(),
                kind: "bifurcation".into(),
                fingerprint: "00".into(),
                total,
                indices: vec![],
                points: vec![],
            }],
        };
        let f = PathBuf::from("forged.json");
        let e = check_shards(&[(f.clone(), forged(1 << 60, 3))])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("shards 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, and 1152921504606846965 more"),
            "{e}"
        );
        let e = check_shards(&[(f, forged(1, 1 << 60))])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("the shards hold 0 points, the sweep has 1152921504606846976"),
            "{e}"
        );
    }

    /// Canonical JSON sorts keys at every level.
    #[test]
    fn canonical_json_sorts_keys() {
        let a: serde_json::Value =
            serde_json::from_str(r#"{"b":1,"a":{"y":[1.5,{"d":2,"c":3}],"x":null}}"#).unwrap();
        assert_eq!(
            canonical_json(&a),
            r#"{"a":{"x":null,"y":[1.5,{"c":3,"d":2}]},"b":1}"#
        );
    }
}
