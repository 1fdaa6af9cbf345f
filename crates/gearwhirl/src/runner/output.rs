//! Output folders, data files and manifest.json.

use super::RunError;
use crate::io::{write_atomic, write_csv, write_npy};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// Refuses an output folder (`--out`) that cannot be used, before any computation: an
/// existing regular file, a folder that cannot be created (a path component is a file, the
/// parent is not writable, ...) or a folder in which no file can be created. Writability is
/// probed by creating the folder and a temporary file in it; the file and every folder the
/// probe created are removed again, so a refused or later failing command leaves nothing
/// behind. An existing folder (for instance the results of an earlier run, reused by
/// `--resume`) is accepted and left as it is.
pub fn check_out_dir(dir: &Path) -> Result<(), RunError> {
    let refuse = |why: String| RunError::Input(format!("--out {}: {why}", dir.display()));
    if dir.as_os_str().is_empty() {
        return Err(refuse("an empty path is not an output folder".into()));
    }
    if let Ok(meta) = std::fs::metadata(dir) {
        if !meta.is_dir() {
            return Err(refuse(
                "is an existing file, not a folder (give a folder for the results)".into(),
            ));
        }
    }
    // The folders the probe creates, deepest first (removed again afterwards).
    let created: Vec<PathBuf> = dir
        .ancestors()
        .take_while(|a| !a.as_os_str().is_empty() && std::fs::symlink_metadata(a).is_err())
        .map(Path::to_path_buf)
        .collect();
    let clean_up = || {
        for d in &created {
            let _ = std::fs::remove_dir(d);
        }
    };
    if let Err(e) = std::fs::create_dir_all(dir) {
        clean_up();
        return Err(refuse(format!("cannot create the output folder: {e}")));
    }
    let probe = dir.join(format!(".gearwhirl-write-probe-{}", std::process::id()));
    let written = std::fs::File::create(&probe).and_then(|f| f.sync_all());
    let _ = std::fs::remove_file(&probe);
    clean_up();
    written.map_err(|e| refuse(format!("the output folder is not writable: {e}")))
}

/// An output folder and the list of files written into it.
pub struct OutDir {
    /// The folder.
    pub dir: PathBuf,
    /// Files written (relative names), for the manifest.
    pub files: Vec<String>,
}

impl OutDir {
    /// Creates the folder (only called after all input has been validated).
    pub fn create(dir: &Path) -> Result<OutDir, RunError> {
        std::fs::create_dir_all(dir).map_err(|e| {
            RunError::Compute(format!(
                "cannot create output folder {}: {e}",
                dir.display()
            ))
        })?;
        // Temporary files of a killed earlier run (`--resume` writes every file again).
        crate::io::remove_stale_temporaries(dir).map_err(|e| {
            RunError::Compute(format!("cannot clean output folder {}: {e}", dir.display()))
        })?;
        Ok(OutDir {
            dir: dir.to_path_buf(),
            files: Vec::new(),
        })
    }

    fn record(&mut self, path: &Path) {
        let rel = path.strip_prefix(&self.dir).unwrap_or(path);
        self.files.push(rel.display().to_string());
    }

    fn io_err(path: &Path, e: std::io::Error) -> RunError {
        RunError::Compute(format!("cannot write {}: {e}", path.display()))
    }

    /// Writes a CSV table.
    pub fn csv(
        &mut self,
        name: &str,
        header: &[&str],
        rows: &[Vec<f64>],
    ) -> Result<PathBuf, RunError> {
        let p = self.dir.join(name);
        write_csv(&p, header, rows).map_err(|e| Self::io_err(&p, e))?;
        self.record(&p);
        Ok(p)
    }

    /// Writes a CSV table from row-major data.
    pub fn csv_flat(
        &mut self,
        name: &str,
        header: &[&str],
        data: &[f64],
    ) -> Result<PathBuf, RunError> {
        let p = self.dir.join(name);
        crate::io::write_csv_flat(&p, header, data).map_err(|e| Self::io_err(&p, e))?;
        self.record(&p);
        Ok(p)
    }

    /// Writes a 2-D NPY array.
    pub fn npy(
        &mut self,
        name: &str,
        rows: usize,
        cols: usize,
        data: &[f64],
    ) -> Result<PathBuf, RunError> {
        let p = self.dir.join(name);
        write_npy(&p, rows, cols, data).map_err(|e| Self::io_err(&p, e))?;
        self.record(&p);
        Ok(p)
    }

    /// Writes a text file.
    pub fn text(&mut self, name: &str, text: &str) -> Result<PathBuf, RunError> {
        let p = self.dir.join(name);
        write_atomic(&p, text.as_bytes()).map_err(|e| Self::io_err(&p, e))?;
        self.record(&p);
        Ok(p)
    }

    /// Records figure files written by the plot crate.
    pub fn figures(&mut self, paths: &[PathBuf]) {
        for p in paths {
            self.record(p);
        }
    }

    /// Writes manifest.json: version, command, inputs echoed, settings, timings, results.
    pub fn manifest(
        &mut self,
        command: &str,
        study_toml: &str,
        results: Value,
        wall_seconds: f64,
    ) -> Result<(), RunError> {
        let files = self.files.clone();
        let m = json!({
            "gearwhirl_version": env!("CARGO_PKG_VERSION"),
            "command": command,
            "arguments": std::env::args().collect::<Vec<_>>(),
            "study_toml": study_toml,
            "results": results,
            "files": files,
            "wall_seconds": wall_seconds,
            "threads": rayon::current_num_threads(),
        });
        let text = serde_json::to_string_pretty(&m).expect("serialisable manifest");
        self.text("manifest.json", &text)?;
        Ok(())
    }
}
