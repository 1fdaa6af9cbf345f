//! Helpers shared by the end-to-end tests of the output folders (`shard.rs`, `soak.rs`): the
//! binary, a fresh temporary folder, the file list of a folder and the comparison of two
//! output folders (data and figures byte for byte, JSON but for wall times).

#![allow(dead_code)]

use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The `gearwhirl` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearwhirl"))
}

/// A fresh, empty folder `<tmp>/gearwhirl-<suite>-<pid>-<name>`.
pub fn tmp(suite: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearwhirl-{suite}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A path as a command-line argument.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Every file below `dir`, relative.
pub fn files(dir: &Path) -> BTreeSet<PathBuf> {
    let mut out = BTreeSet::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.insert(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out
}

/// Removes every `wall_seconds` key, at any depth.
pub fn without_wall_times(v: &mut Value) {
    match v {
        Value::Object(m) => {
            m.remove("wall_seconds");
            m.values_mut().for_each(without_wall_times);
        }
        Value::Array(a) => a.iter_mut().for_each(without_wall_times),
        _ => {}
    }
}

/// A JSON file's content without wall times (and, for the manifest, the command line
/// `arguments`).
pub fn json_content(path: &Path) -> Value {
    let mut v: Value = serde_json::from_slice(&std::fs::read(path).unwrap())
        .unwrap_or_else(|e| panic!("{} does not parse: {e}", path.display()));
    if path.file_name().unwrap() == "manifest.json" {
        v.as_object_mut().unwrap().remove("arguments");
    }
    without_wall_times(&mut v);
    v
}

/// `got` equals the reference folder `whole`: the same files (no stale temporary file left);
/// every data file and figure (CSV, NPY, PNG, SVG, TXT) identical bytes; every JSON file
/// identical but for its wall times (and the manifest's `arguments`). Returns the number of
/// files compared byte for byte.
pub fn assert_same_output(whole: &Path, got: &Path) -> usize {
    let (a, b) = (files(whole), files(got));
    assert_eq!(a, b, "the same files");
    let mut bytes = 0;
    for f in &a {
        let name = f.to_str().unwrap();
        if name.ends_with(".json") {
            assert_eq!(
                json_content(&whole.join(f)),
                json_content(&got.join(f)),
                "{name} differs beyond wall times"
            );
        } else {
            let same = std::fs::read(whole.join(f)).unwrap() == std::fs::read(got.join(f)).unwrap();
            assert!(same, "{name} differs");
            bytes += 1;
        }
    }
    bytes
}
