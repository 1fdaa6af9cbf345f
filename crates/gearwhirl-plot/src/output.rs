//! Rendering to PNG bytes / SVG text and atomic writing of files.

use std::ffi::OsString;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::prelude::*;

use crate::model::{Figure, Format, Style};
use crate::render::{draw_figure, Ctx, FONT_FAMILY};

/// Errors of figure output. Every variant names the file concerned (the final path; the
/// temporary `.tmp.` file is removed on failure).
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The bundled font could not be registered with plotters.
    #[error("cannot register the bundled DejaVu Sans font: {0}")]
    Font(String),
    /// Width or height is zero, or too large.
    #[error("{path}: invalid figure size {width}×{height}")]
    InvalidSize {
        /// File that was to be written.
        path: PathBuf,
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// Drawing failed.
    #[error("{path}: drawing failed: {message}")]
    Render {
        /// File that was to be written.
        path: PathBuf,
        /// What plotters reported.
        message: String,
    },
    /// PNG encoding failed.
    #[error("{path}: PNG encoding failed: {message}")]
    Encode {
        /// File that was to be written.
        path: PathBuf,
        /// What the encoder reported.
        message: String,
    },
    /// Creating the folder, writing the temporary file or renaming it failed.
    #[error("{path}: {source}")]
    Io {
        /// File (or folder) concerned.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
}

static FONT: OnceLock<Result<(), String>> = OnceLock::new();

/// Registers the bundled DejaVu Sans as plotters' `sans-serif` font (once per process), so
/// that text renders on machines without system fonts. Called by every rendering function;
/// public for callers that draw with plotters themselves.
pub fn ensure_font() -> Result<(), PlotError> {
    FONT.get_or_init(|| {
        plotters::style::register_font(
            FONT_FAMILY,
            FontStyle::Normal,
            include_bytes!("../assets/DejaVuSans.ttf"),
        )
        .map_err(|_| "invalid font data".to_string())
    })
    .clone()
    .map_err(PlotError::Font)
}

/// Scale of the SVG drawing coordinates relative to the nominal size.
const SVG_SCALE: u32 = 4;

/// Largest accepted side, in pixels.
const MAX_SIDE: u32 = 20_000;

fn check_size(style: &Style, path: &Path) -> Result<(), PlotError> {
    if style.width == 0 || style.height == 0 || style.width > MAX_SIDE || style.height > MAX_SIDE {
        return Err(PlotError::InvalidSize {
            path: path.to_path_buf(),
            width: style.width,
            height: style.height,
        });
    }
    Ok(())
}

/// The style in backend pixels for a supersampling factor `k`.
fn scaled_ctx(style: &Style, k: u32, raster: bool) -> Ctx {
    let mut s = style.clone();
    if k > 1 {
        s = s.scaled(k as f64);
        s.width = style.width * k;
        s.height = style.height * k;
    }
    Ctx {
        style: s,
        k: k as f64,
        raster,
    }
}

/// Renders the figure as SVG text. `name` only labels errors.
fn svg_string(fig: &Figure, style: &Style, name: &Path) -> Result<String, PlotError> {
    ensure_font()?;
    check_size(style, name)?;
    // plotters' SVG coordinates are integers: draw at SVG_SCALE times the size and show the
    // result at the nominal size (viewBox unchanged), for sub-pixel precision.
    let ctx = scaled_ctx(style, SVG_SCALE, false);
    let (w, h) = (ctx.style.width, ctx.style.height);
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (w, h)).into_drawing_area();
        let res = draw_figure(&root, fig, &ctx).and_then(|_| root.present());
        res.map_err(|e| PlotError::Render {
            path: name.to_path_buf(),
            message: e.to_string(),
        })?;
    }
    let from = format!("<svg width=\"{w}\" height=\"{h}\"");
    let to = format!("<svg width=\"{}\" height=\"{}\"", style.width, style.height);
    Ok(out.replacen(&from, &to, 1))
}

/// Renders the figure as an RGB raster of `style.width × style.height` (anti-aliased by
/// supersampling). `name` only labels errors.
fn rgb_raster(fig: &Figure, style: &Style, name: &Path) -> Result<Vec<u8>, PlotError> {
    ensure_font()?;
    check_size(style, name)?;
    let (w, h) = (style.width as usize, style.height as usize);
    let mut k = style.supersample.clamp(1, 4);
    // keep the supersampled buffer below ~400 MB
    while k > 1 && (w * h * (k * k) as usize * 3) > 400_000_000 {
        k -= 1;
    }
    let ctx = scaled_ctx(style, k, true);
    let (bw, bh) = (w * k as usize, h * k as usize);
    let mut big = vec![255u8; bw * bh * 3];
    {
        let root = BitMapBackend::with_buffer(&mut big, (bw as u32, bh as u32)).into_drawing_area();
        let res = draw_figure(&root, fig, &ctx).and_then(|_| root.present());
        res.map_err(|e| PlotError::Render {
            path: name.to_path_buf(),
            message: e.to_string(),
        })?;
    }
    if k == 1 {
        return Ok(big);
    }
    let k = k as usize;
    let mut out = vec![0u8; w * h * 3];
    let norm = (k * k) as u32;
    for y in 0..h {
        for x in 0..w {
            let mut acc = [0u32; 3];
            for dy in 0..k {
                let row = ((y * k + dy) * bw + x * k) * 3;
                for dx in 0..k {
                    let i = row + dx * 3;
                    acc[0] += big[i] as u32;
                    acc[1] += big[i + 1] as u32;
                    acc[2] += big[i + 2] as u32;
                }
            }
            let o = (y * w + x) * 3;
            for c in 0..3 {
                out[o + c] = ((acc[c] + norm / 2) / norm) as u8;
            }
        }
    }
    Ok(out)
}

fn png_bytes(fig: &Figure, style: &Style, name: &Path) -> Result<Vec<u8>, PlotError> {
    let rgb = rgb_raster(fig, style, name)?;
    let mut bytes = Vec::new();
    let enc_err = |e: png::EncodingError| PlotError::Encode {
        path: name.to_path_buf(),
        message: e.to_string(),
    };
    {
        let mut enc = png::Encoder::new(&mut bytes, style.width, style.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.add_text_chunk("Software".into(), "gearwhirl-plot".into())
            .map_err(enc_err)?;
        if let Some(t) = &fig.title {
            // iTXt is UTF-8; tEXt must be Latin-1, which titles with ω, ξ, τ are not.
            enc.add_itxt_chunk("Title".into(), t.clone())
                .map_err(enc_err)?;
        }
        let mut writer = enc.write_header().map_err(enc_err)?;
        writer.write_image_data(&rgb).map_err(enc_err)?;
        writer.finish().map_err(enc_err)?;
    }
    Ok(bytes)
}

/// Renders the figure to PNG file bytes (`style.width × style.height` pixels).
pub fn render_png(fig: &Figure, style: &Style) -> Result<Vec<u8>, PlotError> {
    png_bytes(fig, style, Path::new("<memory>.png"))
}

/// Renders the figure to SVG text (`style.width × style.height` user units).
pub fn render_svg(fig: &Figure, style: &Style) -> Result<String, PlotError> {
    svg_string(fig, style, Path::new("<memory>.svg"))
}

/// `base` + `.` + `suffix`, keeping any dots already in `base` (so `bif_s=0.5` stays whole).
fn with_suffix(base: &Path, suffix: &str) -> PathBuf {
    let mut s: OsString = base.as_os_str().to_owned();
    s.push(".");
    s.push(suffix);
    PathBuf::from(s)
}

/// Writes `bytes` to `tmp`, flushes it to disk, then renames it to `dest`.
fn write_atomic(dest: &Path, tmp: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| PlotError::Io { path, source }
    };
    let res = (|| -> Result<(), PlotError> {
        let mut f = fs::File::create(tmp).map_err(io(dest))?;
        f.write_all(bytes).map_err(io(dest))?;
        f.sync_all().map_err(io(dest))?;
        drop(f);
        fs::rename(tmp, dest).map_err(io(dest))
    })();
    if res.is_err() {
        let _ = fs::remove_file(tmp);
    }
    res
}

/// Writes the figure in each of `formats` to `path_without_ext.png` / `.svg` and returns the
/// paths written, in the order of `formats` (duplicates are written once).
///
/// Each file is rendered completely in memory, written to `name.tmp.png` / `name.tmp.svg` in
/// the same folder, synced, and only then renamed to its final name: a killed run never leaves
/// a truncated file under the final name. The folder is created if missing.
pub fn write_figure(
    fig: &Figure,
    path_without_ext: &Path,
    formats: &[Format],
    style: &Style,
) -> Result<Vec<PathBuf>, PlotError> {
    if let Some(dir) = path_without_ext.parent() {
        if !dir.as_os_str().is_empty() {
            fs::create_dir_all(dir).map_err(|source| PlotError::Io {
                path: dir.to_path_buf(),
                source,
            })?;
        }
    }
    let mut written = Vec::new();
    for &format in formats {
        let ext = format.extension();
        let dest = with_suffix(path_without_ext, ext);
        if written.contains(&dest) {
            continue;
        }
        let tmp = with_suffix(path_without_ext, &format!("tmp.{ext}"));
        let bytes = match format {
            Format::Png => png_bytes(fig, style, &dest)?,
            Format::Svg => svg_string(fig, style, &dest)?.into_bytes(),
        };
        write_atomic(&dest, &tmp, &bytes)?;
        written.push(dest);
    }
    Ok(written)
}

/// Writes `path_without_ext.png` and `path_without_ext.svg` (see [`write_figure`]).
pub fn write_png_and_svg(
    fig: &Figure,
    path_without_ext: &Path,
    style: &Style,
) -> Result<Vec<PathBuf>, PlotError> {
    write_figure(fig, path_without_ext, Format::BOTH, style)
}
