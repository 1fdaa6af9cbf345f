//! Writers for data files: CSV, NPY and JSON, all written atomically (a temporary file in
//! the same folder, then a rename), so an interrupted run never leaves a half-written file
//! that looks complete.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Writes `bytes` to `path` atomically: `.name.tmp-<pid>` in the same folder, then rename.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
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

/// Removes the temporary files a killed process left directly in `dir` (not below it): the
/// `.NAME.tmp-PID` of [`write_atomic_with`] and the runner's `.gearwhirl-write-probe-PID`;
/// returns how many. A missing folder has none.
/// Only for a folder no other process is writing into at the moment.
pub fn remove_stale_temporaries(dir: &Path) -> std::io::Result<usize> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(e),
    };
    let mut removed = 0;
    for e in entries {
        let e = e?;
        let name = e.file_name();
        let name = name.to_string_lossy();
        // `.NAME.tmp-PID` of `write_atomic_with`, `.gearwhirl-write-probe-PID` of the runner's
        // `--out` check (a kill can land between its create and remove: found by the soak test).
        let stale = name.starts_with('.')
            && (name.contains(".tmp-") || name.starts_with(".gearwhirl-write-probe-"));
        if stale && e.file_type()?.is_file() {
            std::fs::remove_file(e.path())?;
            removed += 1;
        }
    }
    Ok(removed)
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

/// Reads one column of a measured (or exported) series: a CSV file with a header row (the
/// column by name, or by 0-based index if `column` is a number), or an NPY file holding a 1-D
/// or 2-D little-endian `f8`/`f4` array in C order (2-D: the column by 0-based index).
///
/// Errors (never a panic, never a NaN result): unreadable or malformed file, a missing column,
/// a CSV row with a different number of fields than the header (with its 1-based line and both
/// counts), a non-numeric or non-finite value (CSV: with its line and column; NPY: with its
/// sample index), an empty series.
pub fn read_series(
    path: &Path,
    column: Option<&str>,
) -> Result<Vec<f64>, crate::error::InputError> {
    use crate::error::InputError;
    let field = format!("--data {}", path.display());
    let bytes = std::fs::read(path)
        .map_err(|e| InputError::invalid(&field, format!("cannot read: {e}")))?;
    parse_series(&bytes, column, &field)
}

/// The series of [`read_series`] from the bytes of a file already in memory: NPY when the
/// bytes start with the NPY magic, else CSV text. `field` names the input in errors (e.g.
/// `--data FILE`). Same checks and errors as [`read_series`]; never panics on any bytes (the
/// `csv_series` and `npy_series` fuzz targets call it).
pub fn parse_series(
    bytes: &[u8],
    column: Option<&str>,
    field: &str,
) -> Result<Vec<f64>, crate::error::InputError> {
    use crate::error::InputError;
    let values = if bytes.starts_with(b"\x93NUMPY") {
        read_npy_column(bytes, column).map_err(|m| InputError::invalid(field, m))?
    } else {
        let text = std::str::from_utf8(bytes)
            .map_err(|_| InputError::invalid(field, "not UTF-8 text (CSV) nor NPY"))?;
        read_csv_column(text, column).map_err(|m| InputError::invalid(field, m))?
    };
    if values.is_empty() {
        return Err(InputError::invalid(field, "the series is empty"));
    }
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        return Err(InputError::invalid(
            field,
            format!("value {} at sample {k} is not finite", values[k]),
        ));
    }
    Ok(values)
}

/// One column of a CSV text with a header row. Blank lines and lines starting with `#` are
/// skipped; every other line must have as many comma-separated fields as the header. Errors
/// name the line as an editor shows it (1-based, counting skipped lines) and, for a bad cell,
/// the column: a ragged row (with both field counts), a non-numeric cell, a NaN or infinite
/// value, no data rows at all.
fn read_csv_column(text: &str, column: Option<&str>) -> Result<Vec<f64>, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(k, l)| (k + 1, l))
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let (header_line, header) = lines.next().ok_or("the CSV file has no header row")?;
    let names: Vec<&str> = header
        .split(',')
        .map(|h| h.trim().trim_matches('"'))
        .collect();
    let index = match column {
        None if names.len() == 1 => 0,
        None => {
            return Err(format!(
                "the CSV file has {} columns; choose one with --column (one of: {})",
                names.len(),
                names.join(", ")
            ))
        }
        Some(c) => match names.iter().position(|n| *n == c) {
            Some(i) => i,
            None => match c.parse::<usize>() {
                Ok(i) if i < names.len() => i,
                _ => {
                    return Err(format!(
                        "no column `{c}`; columns are: {}",
                        names.join(", ")
                    ))
                }
            },
        },
    };
    let name = names[index];
    let mut out = Vec::new();
    for (line_no, line) in lines {
        let fields = line.split(',').count();
        if fields != names.len() {
            return Err(format!(
                "line {line_no} has {fields} fields, but the header (line {header_line}) has {}",
                names.len()
            ));
        }
        let cell = line
            .split(',')
            .nth(index)
            .expect("field count checked")
            .trim()
            .trim_matches('"');
        let v: f64 = cell
            .parse()
            .map_err(|_| format!("line {line_no}, column `{name}`: `{cell}` is not a number"))?;
        if !v.is_finite() {
            return Err(format!(
                "line {line_no}, column `{name}`: `{cell}` is not finite (NaN or infinite)"
            ));
        }
        out.push(v);
    }
    if out.is_empty() {
        return Err(format!(
            "the series is empty: no data rows after the header (line {header_line})"
        ));
    }
    Ok(out)
}

fn read_npy_column(b: &[u8], column: Option<&str>) -> Result<Vec<f64>, String> {
    if b.len() < 10 {
        return Err("truncated NPY header".into());
    }
    let (major, hl, start) = match b[6] {
        1 => (1, u16::from_le_bytes([b[8], b[9]]) as usize, 10),
        2 | 3 if b.len() >= 12 => (
            2,
            u32::from_le_bytes([b[8], b[9], b[10], b[11]]) as usize,
            12,
        ),
        v => return Err(format!("unsupported NPY version {v}")),
    };
    let _ = major;
    let header = b
        .get(start..start + hl)
        .and_then(|h| std::str::from_utf8(h).ok())
        .ok_or("malformed NPY header")?;
    let descr = header
        .split("'descr':")
        .nth(1)
        .and_then(|r| r.split('\'').nth(1))
        .ok_or("NPY header without descr")?;
    let width = match descr {
        "<f8" => 8,
        "<f4" => 4,
        other => {
            return Err(format!(
                "unsupported NPY dtype `{other}` (use little-endian float64 or float32)"
            ))
        }
    };
    if header.contains("'fortran_order': True") {
        return Err("Fortran-ordered NPY arrays are not supported (save with C order)".into());
    }
    let shape_txt = header
        .split("'shape':")
        .nth(1)
        .and_then(|r| r.split('(').nth(1))
        .and_then(|r| r.split(')').next())
        .ok_or("NPY header without shape")?;
    let shape: Vec<usize> = shape_txt
        .split(',')
        .map(|t| t.trim())
        .filter(|t| !t.is_empty())
        .map(|t| {
            t.parse::<usize>()
                .map_err(|_| format!("bad NPY shape `{shape_txt}`"))
        })
        .collect::<Result<_, _>>()?;
    let data = &b[start + hl..];
    let (rows, cols) = match shape.as_slice() {
        [n] => (*n, 1),
        [r, c] => (*r, *c),
        _ => {
            return Err(format!(
                "NPY array of shape {shape:?}: only 1-D or 2-D arrays are supported"
            ))
        }
    };
    if cols == 0 {
        return Err(format!("NPY array of shape {shape:?} has no columns"));
    }
    // Checked: a header can claim any shape, and a wrapped product would pass the length check.
    let needed = rows
        .checked_mul(cols)
        .and_then(|n| n.checked_mul(width))
        .ok_or_else(|| format!("NPY shape {shape:?} is too large"))?;
    if data.len() < needed {
        return Err("NPY data shorter than its shape".into());
    }
    let col = match (column, cols) {
        (None, 1) => 0,
        (None, _) => {
            return Err(format!(
                "the NPY array has {cols} columns; choose one with --column (0…{})",
                cols - 1
            ))
        }
        (Some(c), _) => match c.parse::<usize>() {
            Ok(i) if i < cols => i,
            _ => {
                return Err(format!(
                    "--column `{c}`: a 2-D NPY column is an index 0…{}",
                    cols - 1
                ))
            }
        },
    };
    let read = |k: usize| -> f64 {
        let o = k * width;
        if width == 8 {
            f64::from_le_bytes(data[o..o + 8].try_into().expect("8 bytes"))
        } else {
            f32::from_le_bytes(data[o..o + 4].try_into().expect("4 bytes")) as f64
        }
    };
    Ok((0..rows).map(|r| read(r * cols + col)).collect())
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

    /// Series files: CSV by name and index, NPY 1-D and 2-D (written by our own writer), and
    /// each error case names the problem.
    #[test]
    fn read_series_csv_npy_and_errors() {
        let dir = std::env::temp_dir().join(format!("gearwhirl-io-read-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let csv = dir.join("a.csv");
        std::fs::write(&csv, "t,x\n0,1.5\n1,-2\n").unwrap();
        assert_eq!(read_series(&csv, Some("x")).unwrap(), vec![1.5, -2.0]);
        assert_eq!(read_series(&csv, Some("0")).unwrap(), vec![0.0, 1.0]);
        let e = read_series(&csv, Some("y")).unwrap_err().to_string();
        assert!(e.contains("no column `y`") && e.contains("t, x"), "{e}");
        let e = read_series(&csv, None).unwrap_err().to_string();
        assert!(e.contains("--column"), "{e}");
        std::fs::write(&csv, "x\n1\nabc\n").unwrap();
        assert!(read_series(&csv, None)
            .unwrap_err()
            .to_string()
            .contains("not a number"));
        std::fs::write(&csv, "x\n1\nnan\n").unwrap();
        assert!(read_series(&csv, None)
            .unwrap_err()
            .to_string()
            .contains("not finite"));
        std::fs::write(&csv, "x\n").unwrap();
        assert!(read_series(&csv, None)
            .unwrap_err()
            .to_string()
            .contains("empty"));
        let npy = dir.join("b.npy");
        std::fs::write(&npy, npy_bytes(3, 2, &[1.0, 10.0, 2.0, 20.0, 3.0, 30.0])).unwrap();
        assert_eq!(
            read_series(&npy, Some("1")).unwrap(),
            vec![10.0, 20.0, 30.0]
        );
        assert!(read_series(&npy, Some("2")).is_err());
        assert!(read_series(&npy, None).is_err());
        let one = dir.join("c.npy");
        let mut b = npy_bytes(3, 1, &[4.0, 5.0, 6.0]);
        // Make it 1-D: shape (3,) — rewrite the header text in place, keeping its length.
        let h = String::from_utf8(b[10..74].to_vec())
            .unwrap()
            .replace("(3, 1)", "(3,)  ");
        b[10..74].copy_from_slice(h.as_bytes());
        std::fs::write(&one, b).unwrap();
        assert_eq!(read_series(&one, None).unwrap(), vec![4.0, 5.0, 6.0]);
        std::fs::write(&one, b"\x93NUMPY\x01").unwrap();
        assert!(read_series(&one, None)
            .unwrap_err()
            .to_string()
            .contains("truncated"));
        assert!(read_series(&dir.join("missing.csv"), None)
            .unwrap_err()
            .to_string()
            .contains("cannot read"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A CSV row with more or fewer fields than the header is an error naming its 1-based line
    /// (as an editor shows it, counting blank and `#` lines) and both field counts.
    #[test]
    fn csv_ragged_rows_name_line_and_counts() {
        let e = read_csv_column("t,x\n0,1\n1,2,3\n", Some("x")).unwrap_err();
        assert!(
            e.contains("line 3 has 3 fields") && e.contains("header (line 1) has 2"),
            "{e}"
        );
        let e = read_csv_column("# comment\n\nt,x\n0,1\n\n2\n", Some("t")).unwrap_err();
        assert!(
            e.contains("line 6 has 1 fields") && e.contains("header (line 3) has 2"),
            "{e}"
        );
        // A trailing comma is one field more.
        let e = read_csv_column("x\n1,\n", None).unwrap_err();
        assert!(e.contains("line 2 has 2 fields"), "{e}");
        // Blank and comment lines are skipped, not counted as rows.
        assert_eq!(
            read_csv_column("t,x\n\n# note\n0,1.5\n1,2\n", Some("x")).unwrap(),
            vec![1.5, 2.0]
        );
    }

    /// A non-numeric cell, a NaN or an infinite value names the line and the column; a file
    /// with a header but no data rows is an empty series.
    #[test]
    fn csv_bad_cells_name_line_and_column() {
        let e = read_csv_column("t,x\n0,1\n1,abc\n", Some("x")).unwrap_err();
        assert!(
            e.contains("line 3, column `x`") && e.contains("`abc` is not a number"),
            "{e}"
        );
        for bad in ["nan", "NaN", "inf", "-inf"] {
            let e = read_csv_column(&format!("t,x\n0,{bad}\n"), Some("x")).unwrap_err();
            assert!(
                e.contains("line 2, column `x`") && e.contains("not finite"),
                "{e}"
            );
        }
        let e = read_csv_column("t,x\n\n", Some("x")).unwrap_err();
        assert!(e.contains("empty") && e.contains("line 1"), "{e}");
        // A bad cell in another column is not looked at (only the field count is).
        assert_eq!(
            read_csv_column("t,x\nabc,1\n", Some("x")).unwrap(),
            vec![1.0]
        );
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

    /// An NPY file whose header is `header` (version 1.0, unpadded) followed by `data`.
    fn npy_with_header(header: &str, data: &[u8]) -> Vec<u8> {
        let mut b = b"\x93NUMPY\x01\x00".to_vec();
        b.extend_from_slice(&(header.len() as u16).to_le_bytes());
        b.extend_from_slice(header.as_bytes());
        b.extend_from_slice(data);
        b
    }

    /// Found by the `npy_series` fuzz target: a 2-D shape with zero columns, `(4, 0)`, made the
    /// column check compute `cols - 1` and panic (subtract with overflow) instead of an error.
    #[test]
    fn npy_with_zero_columns_is_an_error_not_a_panic() {
        let b = npy_with_header(
            "{'descr': '<f4', 'fortran_order': False, 'shape': (4, 0), }",
            &[0; 16],
        );
        for column in [None, Some("0"), Some("1")] {
            let e = parse_series(&b, column, "--data x.npy").unwrap_err();
            assert!(e.to_string().contains("no columns"), "{e}");
        }
    }

    /// A header may claim any shape: rows × cols × width must not wrap round (a wrapped product
    /// would pass the length check and index past the data).
    #[test]
    fn npy_with_a_shape_too_large_for_memory_is_an_error() {
        let big = usize::MAX / 2 + 1;
        let b = npy_with_header(
            &format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({big}, 2), }}"),
            &[0; 16],
        );
        let e = parse_series(&b, Some("0"), "--data x.npy").unwrap_err();
        assert!(e.to_string().contains("too large"), "{e}");
    }
}
