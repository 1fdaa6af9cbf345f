//! Publication-style figures (PNG and SVG) for gearwhirl.
//!
//! The crate takes plain data — no dependency on the core's result types. A [`Figure`] is a
//! grid of [`Panel`]s, each holding [`Series`] of `(x, y)` points; [`write_figure`] renders it
//! with one drawing routine (generic over the plotters `DrawingBackend`) to PNG and/or SVG.
//!
//! * White background, thin grey mesh at the major ticks, a thin frame, outward ticks,
//!   mandatory axis labels (with units, given by the caller).
//! * Text uses the bundled DejaVu Sans (registered with plotters' `ab_glyph` support), so PNGs
//!   render identically on machines without system fonts. PNGs are anti-aliased by
//!   supersampling ([`Style::supersample`]).
//! * Robust to bad data: non-finite points are skipped (and break lines), non-positive values
//!   are skipped on log axes, a panel without data shows "no data", degenerate ranges are
//!   widened. Lines are clipped to the plot area; points are drawn once per pixel, so
//!   bifurcation diagrams with hundreds of thousands of points stay fast and SVGs small.
//! * Files are written atomically (`name.tmp.png` in the same folder, then renamed).
//!
//! Ready-made figures: [`bifurcation_figure`], [`bifurcation_figure_classified`],
//! [`orbit_poincare_figure`], [`spectrum_figure`], [`time_series_figure`].
//!
//! ```no_run
//! use gearwhirl_plot::*;
//! let pts: Vec<(f64, f64)> = (0..1000).map(|i| (i as f64 * 1e-3, (i as f64).sin())).collect();
//! let fig = time_series_figure("t / T_s", &[("x_b / C", pts)]).with_title("Bearing response");
//! let written = write_figure(&fig, "out/response".as_ref(), Format::BOTH, &Style::for_figure(&fig))?;
//! # Ok::<(), PlotError>(())
//! ```

mod figures;
mod model;
mod output;
mod render;
mod ticks;

pub use figures::{
    bifurcation_figure, bifurcation_figure_classified, orbit_poincare_figure, spectrum_figure,
    time_series_figure, ClassedPoint, OrbitBody, OrbitCase, SPECTRUM_DECADES,
};
pub use model::{
    colors, palette_color, Corner, Figure, Format, LegendEntry, Marker, Panel, Rgb, Series,
    SeriesKind, Style, PALETTE,
};
pub use output::{ensure_font, render_png, render_svg, write_figure, write_png_and_svg, PlotError};
