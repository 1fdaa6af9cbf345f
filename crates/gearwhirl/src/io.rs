//! Writers for data files: CSV, NPY and JSON, all written atomically (a temporary file in
//! the same folder, then a rename), so an interrupted run never leaves a half-written file
//! that looks complete.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically: `path.tmp-<pid>` then rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let file_name = path
        .file_name()
        .ok_or_else(|| std::io::Error::other(format!("{} has no file name", path.display())))?
        .to_string_lossy()
        .into_owned();
    let tmp: PathBuf = path.with_file_name(format!(".{file_name}.tmp-{}", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}

/// Writes a file atomically by streaming into a temporary file in the same folder, then
/// renaming it (no whole-file buffer in memory).
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let file_name = path
        .file_name()
        .ok_or_else(|| std::io::Error::other(format!("{} has no file name", path.display())))?
        .to_string_lossy()
        .into_owned();
    let tmp: PathBuf = path.with_file_name(format!(".{file_name}.tmp-{}", std::process::id()));
    let result = (|| {
        let f = std::fs::File::create(&tmp)?;
        let mut w = std::io::BufWriter::with_capacity(1 << 16, f);
        fill(&mut w)?;
        let f = w.into_inner().map_err(|e| e.into_error())?;
        f.sync_all()
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path)
}

/// Streams a CSV table from row-major data with `header.len()` columns to a file, atomically.
pub fn write_csv_flat(path: &Path, header: &[&str], data: &[f64]) -> std::io::Result<()> {
    let cols = header.len().max(1);
    write_atomic_with(path, |w| {
        writeln!(w, "{}", header.join(","))?;
        for row in data.chunks(cols) {
            for (k, v) in row.iter().enumerate() {
                if k > 0 {
                    w.write_all(b",")?;
                }
                write!(w, "{v:?}")?;
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    })
}

/// A CSV table: header plus rows of numbers (written with full `f64` round-trip precision).
pub fn csv_string(header: &[&str], rows: &[Vec<f64>]) -> String {
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        let line: Vec<String> = r.iter().map(|v| format!("{v:?}")).collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    s
}

/// A CSV table from row-major data with `header.len()` columns (no per-row allocation).
pub fn csv_string_flat(header: &[&str], data: &[f64]) -> String {
    use std::fmt::Write as _;
    let cols = header.len().max(1);
    let mut s = String::with_capacity(data.len() * 20 + 64);
    s.push_str(&header.join(","));
    s.push('\n');
    for row in data.chunks(cols) {
        for (k, v) in row.iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            let _ = write!(s, "{v:?}");
        }
        s.push('\n');
    }
    s
}

/// Writes a CSV table atomically.
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) -> std::io::Result<()> {
    write_atomic(path, csv_string(header, rows).as_bytes())
}

/// Encodes a 2-D little-endian `f64` array in NPY format version 1.0 (C order).
pub fn npy_bytes(rows: usize, cols: usize, data: &[f64]) -> Vec<u8> {
    assert_eq!(
        rows * cols,
        data.len(),
        "npy shape does not match data length"
    );
    let mut header =
        format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    // Magic (6) + version (2) + header length (2) + header + '\n' must be a multiple of 64.
    let unpadded = 10 + header.len() + 1;
    let pad = (64 - unpadded % 64) % 64;
    header.push_str(&" ".repeat(pad));
    header.push('\n');
    let mut out = Vec::with_capacity(10 + header.len() + 8 * data.len());
    out.extend_from_slice(b"\x93NUMPY\x01\x00");
    out.extend_from_slice(&(header.len() as u16).to_le_bytes());
    out.extend_from_slice(header.as_bytes());
    for v in data {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

/// Writes a 2-D `f64` array as NPY atomically.
pub fn write_npy(path: &Path, rows: usize, cols: usize, data: &[f64]) -> std::io::Result<()> {
    write_atomic(path, &npy_bytes(rows, cols, data))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// NPY layout: magic, version 1.0, header padded to a multiple of 64, then raw f64 LE.
    #[test]
    fn npy_header_is_aligned_and_data_roundtrips() {
        let data = [1.0, -2.5, 3.25, f64::MAX, 0.0, 1e-300];
        let b = npy_bytes(2, 3, &data);
        assert_eq!(&b[..8], b"\x93NUMPY\x01\x00");
        let hl = u16::from_le_bytes([b[8], b[9]]) as usize;
        assert_eq!((10 + hl) % 64, 0);
        let header = std::str::from_utf8(&b[10..10 + hl]).unwrap();
        assert!(header.contains("'shape': (2, 3)"));
        assert!(header.ends_with('\n'));
        let body = &b[10 + hl..];
        assert_eq!(body.len(), 48);
        for (k, v) in data.iter().enumerate() {
            let x = f64::from_le_bytes(body[8 * k..8 * k + 8].try_into().unwrap());
            assert_eq!(x.to_bits(), v.to_bits());
        }
    }

    /// CSV numbers use Rust's shortest round-trip formatting, so parsing gives the same bits.
    #[test]
    fn csv_roundtrips_floats_exactly() {
        let v = 0.1 + 0.2;
        let s = csv_string(&["a", "b"], &[vec![v, -1e-17]]);
        let line = s.lines().nth(1).unwrap();
        let parsed: Vec<f64> = line.split(',').map(|t| t.parse().unwrap()).collect();
        assert_eq!(parsed[0].to_bits(), v.to_bits());
        assert_eq!(parsed[1].to_bits(), (-1e-17f64).to_bits());
    }

    /// The flat writer gives the same text as the row writer.
    #[test]
    fn flat_csv_equals_row_csv() {
        let rows = vec![vec![1.0, 2.5], vec![-0.1, 1e-300]];
        let flat: Vec<f64> = rows.iter().flatten().copied().collect();
        assert_eq!(
            csv_string(&["a", "b"], &rows),
            csv_string_flat(&["a", "b"], &flat)
        );
    }

    /// The streaming writer gives the same bytes as the in-memory one.
    #[test]
    fn streamed_csv_equals_in_memory_csv() {
        let dir = std::env::temp_dir().join(format!("gearwhirl-io-stream-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("t.csv");
        let flat = [1.0, 2.5, -0.1, 1e-300, f64::MAX, 0.1 + 0.2];
        write_csv_flat(&p, &["a", "b"], &flat).unwrap();
        assert_eq!(
            std::fs::read_to_string(&p).unwrap(),
            csv_string_flat(&["a", "b"], &flat)
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Atomic write leaves no temporary file and replaces an existing file.
    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("gearwhirl-io-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("x.txt");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "two");
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
            .collect();
        assert!(leftovers.is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
