//! Layout and drawing of a [`Figure`], generic over the plotters [`DrawingBackend`].
//!
//! Everything is drawn in backend pixels on a [`Shift`] drawing area: the data→pixel mapping,
//! the clipping of lines to the plot area and the de-duplication of points are done here, so
//! that PNG and SVG come from exactly the same code.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontTransform;

use crate::model::{
    palette_color, Corner, Figure, LegendEntry, Marker, Panel, Rgb, Series, SeriesKind, Style,
};
use crate::ticks::{self, Ticks};

/// Error type of drawing on backend `DB`.
pub(crate) type DrawError<DB> = DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>;

/// Font family name under which the bundled DejaVu Sans is registered.
pub(crate) const FONT_FAMILY: &str = "sans-serif";

const TEXT: Rgb = Rgb(20, 20, 20);
const TICK_TEXT: Rgb = Rgb(40, 40, 40);
const FRAME: Rgb = Rgb(60, 60, 60);
const GRID: Rgb = Rgb(222, 222, 222);
const NOTE: Rgb = Rgb(130, 130, 130);
const LEGEND_BORDER: Rgb = Rgb(190, 190, 190);

fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// Rendering context: the style in backend pixels plus the backend kind.
pub(crate) struct Ctx {
    /// The style, with all sizes already in backend pixels.
    pub style: Style,
    /// Backend pixels per output pixel (the PNG supersampling factor; 1 for SVG).
    pub k: f64,
    /// Raster backend: wide lines are drawn segment by segment (plotters fills the outline of a
    /// whole wide polyline as one polygon, which goes wrong for self-intersecting orbits).
    pub raster: bool,
}

impl Ctx {
    fn hair(&self) -> f64 {
        (self.style.line_width as f64).max(1.0)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}

impl Rect {
    fn w(&self) -> f64 {
        self.x1 - self.x0
    }
    fn h(&self) -> f64 {
        self.y1 - self.y0
    }
}

fn text_style(size: f64, color: Rgb) -> TextStyle<'static> {
    let mut style = TextStyle::from((FONT_FAMILY, size).into_font());
    style.color = rgb(color).to_backend_color();
    style
}

fn text_width<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, text: &str, size: f64) -> f64 {
    if text.is_empty() {
        return 0.0;
    }
    area.estimate_text_size(text, &text_style(size, TEXT))
        .map(|(w, _)| w as f64)
        .unwrap_or(text.chars().count() as f64 * size * 0.6)
}

/// Draws one line of text whose visual (cap-height) centre is at `yc`.
fn draw_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    size: f64,
    color: Rgb,
    x: f64,
    yc: f64,
    h: HPos,
) -> Result<(), DrawError<DB>> {
    if text.is_empty() {
        return Ok(());
    }
    let style = text_style(size, color).pos(Pos::new(h, VPos::Top));
    area.draw_text(
        text,
        &style,
        (x.round() as i32, (yc - 0.25 * size).round() as i32),
    )
}

/// Draws text rotated to read bottom-to-top, centred on `(xc, yc)`.
fn draw_text_vertical<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    size: f64,
    color: Rgb,
    xc: f64,
    yc: f64,
) -> Result<(), DrawError<DB>> {
    if text.is_empty() {
        return Ok(());
    }
    let style = text_style(size, color)
        .pos(Pos::new(HPos::Center, VPos::Top))
        .transform(FontTransform::Rotate270);
    area.draw_text(
        text,
        &style,
        ((xc - 0.25 * size).round() as i32, yc.round() as i32),
    )
}

fn fill_rect<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    color: Rgb,
) -> Result<(), DrawError<DB>> {
    let (a, b) = (x0.round() as i32, y0.round() as i32);
    let (c, d) = (x1.round() as i32, y1.round() as i32);
    // plotters rectangles exclude their bottom-right corner (bitmap and SVG alike)
    let (c, d) = (c.max(a.saturating_add(1)), d.max(b.saturating_add(1)));
    area.draw(&Rectangle::new([(a, b), (c, d)], rgb(color).filled()))
}

fn stroke_rect<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    r: Rect,
    width: f64,
    color: Rgb,
) -> Result<(), DrawError<DB>> {
    let w = width.max(1.0);
    fill_rect(area, r.x0, r.y0, r.x1, r.y0 + w, color)?;
    fill_rect(area, r.x0, r.y1 - w, r.x1, r.y1, color)?;
    fill_rect(area, r.x0, r.y0, r.x0 + w, r.y1, color)?;
    fill_rect(area, r.x1 - w, r.y0, r.x1, r.y1, color)
}

/// Data of one series in axis space (log10 for a log axis), non-finite points removed
/// (`None` marks a break).
fn axis_points(s: &Series, log_y: bool) -> Vec<Option<(f64, f64)>> {
    s.points
        .iter()
        .map(|&(x, y)| {
            let y = if log_y {
                if y > 0.0 {
                    y.log10()
                } else {
                    f64::NAN
                }
            } else {
                y
            };
            if x.is_finite() && y.is_finite() {
                Some((x, y))
            } else {
                None
            }
        })
        .collect()
}

/// Per-panel layout and scales.
struct Plan {
    cell: Rect,
    plot: Rect,
    base_x: (f64, f64),
    base_y: (f64, f64),
    x: (f64, f64),
    y: (f64, f64),
    xt: Ticks,
    yt: Ticks,
    show_x: bool,
    has_data: bool,
    y_axis_w: f64,
    data: Vec<Vec<Option<(f64, f64)>>>,
}

#[derive(Default, Clone, Copy)]
struct Extent {
    xmin: f64,
    xmax: f64,
    ymin: f64,
    ymax: f64,
    n: usize,
}

impl Extent {
    fn new() -> Self {
        Extent {
            xmin: f64::INFINITY,
            xmax: f64::NEG_INFINITY,
            ymin: f64::INFINITY,
            ymax: f64::NEG_INFINITY,
            n: 0,
        }
    }
    fn add(&mut self, x: f64, y: f64) {
        self.xmin = self.xmin.min(x);
        self.xmax = self.xmax.max(x);
        self.ymin = self.ymin.min(y);
        self.ymax = self.ymax.max(y);
        self.n += 1;
    }
}

fn data_extent(data: &[Vec<Option<(f64, f64)>>], x_filter: Option<(f64, f64)>) -> Extent {
    let mut e = Extent::new();
    for s in data {
        for &(x, y) in s.iter().flatten() {
            if let Some((lo, hi)) = x_filter {
                if x < lo || x > hi {
                    continue;
                }
            }
            e.add(x, y);
        }
    }
    e
}

/// Ranges before any equal-aspect adjustment (x in data space, y in axis space).
fn base_ranges(panel: &Panel, data: &[Vec<Option<(f64, f64)>>]) -> ((f64, f64), (f64, f64), bool) {
    let all = data_extent(data, None);
    let has_data = all.n > 0;
    let only_lines = panel.series.iter().all(|s| s.kind == SeriesKind::Line);
    let x_pad = if panel.equal_aspect {
        0.05
    } else if only_lines {
        0.0
    } else {
        0.02
    };
    let x = match panel.x_range.and_then(ticks::sanitize_range) {
        Some(r) => r,
        None if has_data && only_lines && !panel.equal_aspect && all.xmax > all.xmin => {
            ticks::snap_range(all.xmin, all.xmax, 0.02)
        }
        None if has_data => ticks::fit_range(all.xmin, all.xmax, x_pad),
        None => (0.0, 1.0),
    };
    // fit y to the data inside the x range
    let inside = data_extent(data, Some(x));
    let e = if inside.n > 0 { inside } else { all };
    let y = if panel.log_y {
        match panel.y_range {
            Some((a, b)) if a > 0.0 && b > 0.0 && a.is_finite() && b.is_finite() => {
                ticks::fit_range(a.log10(), b.log10(), 0.0)
            }
            _ if e.n > 0 => ticks::fit_log_range(10f64.powf(e.ymin), 10f64.powf(e.ymax), 12.0),
            _ => (0.0, 1.0),
        }
    } else {
        match panel.y_range.and_then(ticks::sanitize_range) {
            Some(r) => r,
            None if e.n > 0 => ticks::fit_range(e.ymin, e.ymax, 0.05),
            None => (0.0, 1.0),
        }
    };
    (x, y, has_data)
}

/// Expands the ranges about their centres so that one data unit has the same pixel length on
/// both axes.
fn equal_aspect(x: (f64, f64), y: (f64, f64), w: f64, h: f64) -> ((f64, f64), (f64, f64)) {
    if !(w > 1.0 && h > 1.0) {
        return (x, y);
    }
    let ux = (x.1 - x.0) / w;
    let uy = (y.1 - y.0) / h;
    let u = ux.max(uy);
    let cx = 0.5 * (x.0 + x.1);
    let cy = 0.5 * (y.0 + y.1);
    (
        (cx - 0.5 * u * w, cx + 0.5 * u * w),
        (cy - 0.5 * u * h, cy + 0.5 * u * h),
    )
}

fn max_label_w<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, t: &Ticks, size: f64) -> f64 {
    t.major
        .iter()
        .map(|t| text_width(area, &t.label, size))
        .fold(0.0, f64::max)
}

fn x_ticks<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    range: (f64, f64),
    plot_w: f64,
    ts: f64,
) -> Ticks {
    let mut target = ((plot_w / (5.5 * ts)).floor() as usize).clamp(2, 10);
    loop {
        let t = ticks::linear_ticks(range.0, range.1, target);
        let widths: f64 = t
            .major
            .iter()
            .map(|t| text_width(area, &t.label, ts) + 1.2 * ts)
            .sum();
        if widths <= plot_w || target <= 2 {
            return t;
        }
        target -= 1;
    }
}

fn y_ticks(range: (f64, f64), log: bool, plot_h: f64, ts: f64) -> Ticks {
    let target = ((plot_h / (2.6 * ts)).floor() as usize).clamp(2, 8);
    if log {
        ticks::log_ticks(range.0, range.1, target)
    } else {
        ticks::linear_ticks(range.0, range.1, target)
    }
}

struct Header {
    title_yc: f64,
    legend_rows: Vec<(f64, Vec<usize>)>, // (yc, entry indices)
    bottom: f64,
}

fn legend_entry_w<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    e: &LegendEntry,
    fs: f64,
) -> f64 {
    sample_w(e.kind, fs) + 0.4 * fs + text_width(area, &e.label, fs)
}

fn sample_w(kind: SeriesKind, fs: f64) -> f64 {
    match kind {
        SeriesKind::Points => 0.8 * fs,
        _ => 1.8 * fs,
    }
}

fn layout_header<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    ctx: &Ctx,
    width: f64,
) -> Header {
    let st = &ctx.style;
    let fs = st.font_size;
    let mut y = 0.4 * fs;
    let mut title_yc = 0.0;
    if fig.title.as_deref().is_some_and(|t| !t.is_empty()) {
        title_yc = y + 0.6 * st.title_font_size;
        y += 1.5 * st.title_font_size;
    }
    let mut legend_rows = Vec::new();
    if !fig.legend.is_empty() {
        let gap = 1.5 * fs;
        let avail = width - 2.0 * fs;
        let mut row: Vec<usize> = Vec::new();
        let mut row_w = 0.0;
        for (i, e) in fig.legend.iter().enumerate() {
            let w = legend_entry_w(area, e, fs);
            if !row.is_empty() && row_w + gap + w > avail {
                legend_rows.push((y + 0.6 * fs, std::mem::take(&mut row)));
                y += 1.4 * fs;
                row_w = 0.0;
            }
            if !row.is_empty() {
                row_w += gap;
            }
            row_w += w;
            row.push(i);
        }
        legend_rows.push((y + 0.6 * fs, row));
        y += 1.4 * fs;
    }
    Header {
        title_yc,
        legend_rows,
        bottom: y,
    }
}

/// Draws the whole figure on `root` (which must be the full canvas).
pub(crate) fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    ctx: &Ctx,
) -> Result<(), DrawError<DB>> {
    let st = &ctx.style;
    let (w, h) = root.dim_in_pixel();
    let (w, h) = (w as f64, h as f64);
    root.fill(&WHITE)?;
    let fs = st.font_size;
    let ts = st.tick_font_size;

    let header = layout_header(root, fig, ctx, w);
    if let Some(t) = fig.title.as_deref() {
        draw_text(
            root,
            t,
            st.title_font_size,
            TEXT,
            w / 2.0,
            header.title_yc,
            HPos::Center,
        )?;
    }
    for (yc, row) in &header.legend_rows {
        let gap = 1.5 * fs;
        let total: f64 = row
            .iter()
            .map(|&i| legend_entry_w(root, &fig.legend[i], fs))
            .sum::<f64>()
            + gap * (row.len().saturating_sub(1)) as f64;
        let mut x = (w - total) / 2.0;
        for &i in row {
            let e = &fig.legend[i];
            draw_sample(root, ctx, e.kind, e.marker, e.color, None, x, *yc)?;
            let sw = sample_w(e.kind, fs);
            draw_text(root, &e.label, fs, TEXT, x + sw + 0.4 * fs, *yc, HPos::Left)?;
            x += legend_entry_w(root, e, fs) + gap;
        }
    }

    let grid = Rect {
        x0: 0.3 * fs,
        y0: header.bottom,
        x1: w - 0.3 * fs,
        y1: h - 0.3 * fs,
    };
    if fig.panels.is_empty() {
        let yc = 0.5 * (grid.y0 + grid.y1);
        return draw_text(root, "no data", fs, NOTE, w / 2.0, yc, HPos::Center);
    }
    let cols = fig.used_columns();
    let rows = fig.rows();
    let cw = grid.w() / cols as f64;
    let chh = grid.h() / rows as f64;

    // --- plan the panels ---
    let tick_len = (0.35 * ts).max(2.0);
    let pad = 0.4 * ts;
    let mut plans: Vec<Plan> = fig
        .panels
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let (r, c) = (i / cols, i % cols);
            let cell = Rect {
                x0: grid.x0 + c as f64 * cw,
                y0: grid.y0 + r as f64 * chh,
                x1: grid.x0 + (c + 1) as f64 * cw,
                y1: grid.y0 + (r + 1) as f64 * chh,
            };
            let data: Vec<_> = p.series.iter().map(|s| axis_points(s, p.log_y)).collect();
            let (bx, by, has_data) = base_ranges(p, &data);
            let show_x = !fig.shared_x || i + cols >= fig.panels.len();
            Plan {
                cell,
                plot: cell,
                base_x: bx,
                base_y: by,
                x: bx,
                y: by,
                xt: Ticks::default(),
                yt: Ticks::default(),
                show_x,
                has_data,
                y_axis_w: 0.0,
                data,
            }
        })
        .collect();

    if fig.shared_x {
        let shared: Vec<usize> = (0..plans.len())
            .filter(|&i| fig.panels[i].x_range.is_none() && plans[i].has_data)
            .collect();
        if !shared.is_empty() {
            let lo = shared
                .iter()
                .map(|&i| plans[i].base_x.0)
                .fold(f64::INFINITY, f64::min);
            let hi = shared
                .iter()
                .map(|&i| plans[i].base_x.1)
                .fold(f64::NEG_INFINITY, f64::max);
            for i in 0..plans.len() {
                if fig.panels[i].x_range.is_none() {
                    plans[i].base_x = (lo, hi);
                    // y was fitted to the panel's own x extent: fine within the union
                }
            }
        }
    }

    let bottom_h = |show_x: bool| {
        if show_x {
            tick_len + pad + 0.85 * ts + 0.55 * fs + 0.9 * fs + 0.3 * fs
        } else {
            tick_len + 0.9 * ts
        }
    };
    let mut col_w = vec![0.3 * fs + 0.9 * fs + 0.4 * fs + 3.0 * ts + pad + tick_len; cols];
    for _pass in 0..3 {
        for (i, (plan, p)) in plans.iter_mut().zip(&fig.panels).enumerate() {
            let c = i % cols;
            let top = if p.title.is_empty() {
                0.8 * ts
            } else {
                1.6 * fs
            };
            let right = {
                let last = plan.xt.major.last().map(|t| t.label.as_str()).unwrap_or("");
                (0.5 * text_width(root, last, ts) + 0.3 * ts).max(0.9 * ts)
            };
            let cell = plan.cell;
            let mut plot = Rect {
                x0: cell.x0 + col_w[c],
                y0: cell.y0 + top,
                x1: cell.x1 - right,
                y1: cell.y1 - bottom_h(plan.show_x),
            };
            if plot.w() < 10.0 {
                plot.x1 = plot.x0 + 10.0;
            }
            if plot.h() < 10.0 {
                plot.y1 = plot.y0 + 10.0;
            }
            plan.plot = plot;
            let (x, y) = if p.equal_aspect && !p.log_y {
                equal_aspect(plan.base_x, plan.base_y, plot.w(), plot.h())
            } else {
                (plan.base_x, plan.base_y)
            };
            plan.x = x;
            plan.y = y;
            plan.xt = x_ticks(root, x, plot.w(), ts);
            plan.yt = y_ticks(y, p.log_y, plot.h(), ts);
            plan.y_axis_w =
                0.3 * fs + 0.9 * fs + 0.45 * fs + max_label_w(root, &plan.yt, ts) + pad + tick_len;
        }
        for c in 0..cols {
            col_w[c] = plans
                .iter()
                .enumerate()
                .filter(|(i, _)| i % cols == c)
                .map(|(_, p)| p.y_axis_w)
                .fold(0.0, f64::max);
        }
    }

    for (plan, p) in plans.iter().zip(&fig.panels) {
        draw_panel(root, ctx, p, plan, tick_len, pad)?;
    }
    Ok(())
}

struct Scale {
    x: (f64, f64),
    y: (f64, f64),
    plot: Rect,
}

impl Scale {
    fn px(&self, v: f64) -> f64 {
        self.plot.x0 + (v - self.x.0) / (self.x.1 - self.x.0) * self.plot.w()
    }
    fn py(&self, v: f64) -> f64 {
        self.plot.y1 - (v - self.y.0) / (self.y.1 - self.y.0) * self.plot.h()
    }
    fn map(&self, (x, y): (f64, f64)) -> (i32, i32) {
        (self.px(x).round() as i32, self.py(y).round() as i32)
    }
    fn inside(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x.0 && x <= self.x.1 && y >= self.y.0 && y <= self.y.1
    }
    /// Liang–Barsky clipping; returns the clipped segment and whether each end was moved.
    #[allow(clippy::type_complexity)]
    fn clip(&self, a: (f64, f64), b: (f64, f64)) -> Option<((f64, f64), (f64, f64), bool, bool)> {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let mut t0 = 0.0f64;
        let mut t1 = 1.0f64;
        for (p, q) in [
            (-dx, a.0 - self.x.0),
            (dx, self.x.1 - a.0),
            (-dy, a.1 - self.y.0),
            (dy, self.y.1 - a.1),
        ] {
            if p == 0.0 {
                if q < 0.0 {
                    return None;
                }
            } else {
                let r = q / p;
                if p < 0.0 {
                    if r > t1 {
                        return None;
                    }
                    t0 = t0.max(r);
                } else {
                    if r < t0 {
                        return None;
                    }
                    t1 = t1.min(r);
                }
            }
        }
        let pa = (a.0 + t0 * dx, a.1 + t0 * dy);
        let pb = (a.0 + t1 * dx, a.1 + t1 * dy);
        Some((pa, pb, t0 > 0.0, t1 < 1.0))
    }
}

fn line_paths(sc: &Scale, pts: &[Option<(f64, f64)>]) -> Vec<Vec<(i32, i32)>> {
    let mut paths = Vec::new();
    let mut cur: Vec<(i32, i32)> = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    let mut connected = false;
    let flush = |cur: &mut Vec<(i32, i32)>, paths: &mut Vec<Vec<(i32, i32)>>| {
        if cur.len() >= 2 {
            paths.push(std::mem::take(cur));
        } else {
            cur.clear();
        }
    };
    for &p in pts {
        let Some(p) = p else {
            flush(&mut cur, &mut paths);
            prev = None;
            connected = false;
            continue;
        };
        match prev {
            None => {
                flush(&mut cur, &mut paths);
                connected = sc.inside(p);
                if connected {
                    cur.push(sc.map(p));
                }
            }
            Some(q) => match sc.clip(q, p) {
                None => {
                    flush(&mut cur, &mut paths);
                    connected = false;
                }
                Some((a, b, a_moved, b_moved)) => {
                    if a_moved || !connected || cur.is_empty() {
                        flush(&mut cur, &mut paths);
                        cur.push(sc.map(a));
                    }
                    let pb = sc.map(b);
                    if cur.last() != Some(&pb) {
                        cur.push(pb);
                    }
                    if b_moved {
                        // keep single-pixel segments visible
                        if cur.len() == 1 {
                            cur.push(pb);
                        }
                        flush(&mut cur, &mut paths);
                        connected = false;
                    } else {
                        connected = true;
                    }
                }
            },
        }
        prev = Some(p);
    }
    if cur.len() == 1 {
        let p = cur[0];
        cur.push(p);
    }
    flush(&mut cur, &mut paths);
    paths.into_iter().map(compress_columns).collect()
}

/// Within each run of consecutive vertices in the same pixel column, keeps only the first, the
/// lowest, the highest and the last: the drawn pixels are the same, the path much shorter for
/// long time series (and the SVG much smaller).
fn compress_columns(path: Vec<(i32, i32)>) -> Vec<(i32, i32)> {
    if path.len() <= 4 {
        return path;
    }
    let mut out = Vec::with_capacity(path.len().min(4096));
    let mut i = 0;
    while i < path.len() {
        let x = path[i].0;
        let mut j = i + 1;
        while j < path.len() && path[j].0 == x {
            j += 1;
        }
        let run = &path[i..j];
        if run.len() <= 4 {
            out.extend_from_slice(run);
        } else {
            let (mut imin, mut imax) = (0, 0);
            for (k, p) in run.iter().enumerate() {
                if p.1 < run[imin].1 {
                    imin = k;
                }
                if p.1 > run[imax].1 {
                    imax = k;
                }
            }
            out.push(run[0]);
            let (a, b) = if imin <= imax {
                (imin, imax)
            } else {
                (imax, imin)
            };
            for k in [a, b] {
                if k != 0 && k != run.len() - 1 && out.last() != Some(&run[k]) {
                    out.push(run[k]);
                }
            }
            out.push(run[run.len() - 1]);
        }
        i = j;
    }
    out
}

fn draw_path<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ctx: &Ctx,
    path: Vec<(i32, i32)>,
    color: Rgb,
    width: u32,
) -> Result<(), DrawError<DB>> {
    let style = ShapeStyle {
        color: rgb(color).to_rgba(),
        filled: false,
        stroke_width: width.max(1),
    };
    if width <= 1 || !ctx.raster {
        area.draw(&PathElement::new(path, style))
    } else if width <= 6 {
        // exact `width`-pixel strokes: the 1-pixel line repeated across the minor axis
        let thin = ShapeStyle {
            stroke_width: 1,
            ..style
        };
        let w = width as i32;
        for seg in path.windows(2) {
            let (a, b) = (seg[0], seg[1]);
            let x_major = (b.0 - a.0).abs() >= (b.1 - a.1).abs();
            for o in 0..w {
                let d = o - (w - 1) / 2;
                let (pa, pb) = if x_major {
                    ((a.0, a.1 + d), (b.0, b.1 + d))
                } else {
                    ((a.0 + d, a.1), (b.0 + d, b.1))
                };
                area.draw(&PathElement::new(vec![pa, pb], thin))?;
            }
        }
        Ok(())
    } else {
        for seg in path.windows(2) {
            area.draw(&PathElement::new(vec![seg[0], seg[1]], style))?;
        }
        Ok(())
    }
}

enum MarkerPx {
    Square(i32),
    Disc(i32),
}

fn marker_px(ctx: &Ctx, m: Marker) -> MarkerPx {
    let k = ctx.k;
    let st = &ctx.style;
    match m {
        Marker::Pixel => MarkerPx::Square(st.point_size.max(1) as i32),
        Marker::Square(s) => MarkerPx::Square(((s.max(1) as f64) * k).round() as i32),
        Marker::Dot => MarkerPx::Disc(st.marker_size.max(1) as i32),
        Marker::Disc(r) => MarkerPx::Disc(((r.max(1) as f64) * k).round() as i32),
    }
}

fn draw_markers<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ctx: &Ctx,
    sc: &Scale,
    pts: &[Option<(f64, f64)>],
    marker: Marker,
    color: Rgb,
) -> Result<(), DrawError<DB>> {
    // Points are de-duplicated on a grid of `cell` backend pixels: the output pixel grid for
    // pixel markers (crisp single pixels even when supersampled), backend pixels otherwise.
    let cell = if marker == Marker::Pixel {
        ctx.k.max(1.0)
    } else {
        1.0
    };
    let gx0 = (sc.plot.x0 / cell).floor() as i64 - 1;
    let gy0 = (sc.plot.y0 / cell).floor() as i64 - 1;
    let bw = (sc.plot.w() / cell).ceil() as usize + 3;
    let bh = (sc.plot.h() / cell).ceil() as usize + 3;
    let mut seen = vec![false; bw * bh];
    let c = rgb(color);
    let m = marker_px(ctx, marker);
    let ci = cell as i32;
    for &p in pts.iter().flatten() {
        if !sc.inside(p) {
            continue;
        }
        let (fx, fy) = (sc.px(p.0), sc.py(p.1));
        let (gx, gy) = ((fx / cell).floor() as i64, (fy / cell).floor() as i64);
        let (ix, iy) = ((gx - gx0) as usize, (gy - gy0) as usize);
        if ix >= bw || iy >= bh || seen[iy * bw + ix] {
            continue;
        }
        seen[iy * bw + ix] = true;
        match m {
            MarkerPx::Square(1) if ci == 1 => area.draw_pixel((gx as i32, gy as i32), &c)?,
            MarkerPx::Square(s) => {
                let (x, y) = if marker == Marker::Pixel {
                    (gx as i32 * ci + (ci - s) / 2, gy as i32 * ci + (ci - s) / 2)
                } else {
                    (
                        fx.round() as i32 - (s - 1) / 2,
                        fy.round() as i32 - (s - 1) / 2,
                    )
                };
                area.draw(&Rectangle::new([(x, y), (x + s, y + s)], c.filled()))?
            }
            MarkerPx::Disc(r) => {
                let (x, y) = (fx.round() as i32, fy.round() as i32);
                area.draw(&Circle::new((x, y), r, c.filled()))?
            }
        }
    }
    Ok(())
}

/// Draws a legend sample (line, marker or both) starting at `x`, centred on `yc`.
#[allow(clippy::too_many_arguments)]
fn draw_sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ctx: &Ctx,
    kind: SeriesKind,
    marker: Marker,
    color: usize,
    line_width: Option<u32>,
    x: f64,
    yc: f64,
) -> Result<(), DrawError<DB>> {
    let fs = ctx.style.font_size;
    let col = palette_color(color);
    let sw = sample_w(kind, fs);
    let lw = line_width
        .map(|w| (w as f64 * ctx.k).round() as u32)
        .unwrap_or(ctx.style.line_width)
        .max((1.5 * ctx.k).round() as u32);
    if kind != SeriesKind::Points {
        let y = yc.round() as i32;
        draw_path(
            area,
            ctx,
            vec![(x.round() as i32, y), ((x + sw).round() as i32, y)],
            col,
            lw,
        )?;
    }
    if kind != SeriesKind::Line {
        let (cx, cy) = ((x + sw / 2.0).round() as i32, yc.round() as i32);
        let c = rgb(col);
        match marker_px(ctx, marker) {
            MarkerPx::Square(s) => {
                let s = s.max((0.6 * fs).round() as i32);
                let a = (cx - s / 2, cy - s / 2);
                area.draw(&Rectangle::new([a, (a.0 + s, a.1 + s)], c.filled()))?;
            }
            MarkerPx::Disc(r) => {
                let r = r.max((0.22 * fs).round() as i32);
                area.draw(&Circle::new((cx, cy), r, c.filled()))?;
            }
        }
    }
    Ok(())
}

fn series_color(s: &Series, index: usize) -> usize {
    s.color.unwrap_or(index)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    ctx: &Ctx,
    p: &Panel,
    plan: &Plan,
    tick_len: f64,
    pad: f64,
) -> Result<(), DrawError<DB>> {
    let st = &ctx.style;
    let fs = st.font_size;
    let ts = st.tick_font_size;
    let hair = ctx.hair();
    let plot = Rect {
        x0: plan.plot.x0.round(),
        y0: plan.plot.y0.round(),
        x1: plan.plot.x1.round(),
        y1: plan.plot.y1.round(),
    };
    let sc = Scale {
        x: plan.x,
        y: plan.y,
        plot,
    };

    // mesh
    if st.grid {
        for t in &plan.xt.major {
            let x = sc.px(t.pos).round();
            if x > plot.x0 + hair && x < plot.x1 - 2.0 * hair {
                fill_rect(area, x, plot.y0, x + hair, plot.y1, GRID)?;
            }
        }
        for t in &plan.yt.major {
            let y = sc.py(t.pos).round();
            if y > plot.y0 + hair && y < plot.y1 - 2.0 * hair {
                fill_rect(area, plot.x0, y, plot.x1, y + hair, GRID)?;
            }
        }
    }

    // data
    for (i, (s, pts)) in p.series.iter().zip(&plan.data).enumerate() {
        let col = palette_color(series_color(s, i));
        if s.kind != SeriesKind::Points {
            let lw = s
                .line_width
                .map(|w| ((w.max(1) as f64) * ctx.k).round() as u32)
                .unwrap_or(st.line_width);
            for path in line_paths(&sc, pts) {
                draw_path(area, ctx, path, col, lw)?;
            }
        }
        if s.kind != SeriesKind::Line {
            draw_markers(area, ctx, &sc, pts, s.marker, col)?;
        }
    }
    if !plan.has_data {
        let (xc, yc) = (0.5 * (plot.x0 + plot.x1), 0.5 * (plot.y0 + plot.y1));
        draw_text(area, "no data", fs, NOTE, xc, yc, HPos::Center)?;
    }

    // frame (covers data that touches the edges)
    stroke_rect(area, plot, hair, FRAME)?;

    // ticks and tick labels
    let ty = plot.y1 + tick_len;
    for t in &plan.xt.major {
        let x = sc.px(t.pos).round();
        fill_rect(area, x, plot.y1, x + hair, ty, FRAME)?;
        if plan.show_x {
            let yc = ty + pad + 0.4 * ts;
            draw_text(
                area,
                &t.label,
                ts,
                TICK_TEXT,
                x + 0.5 * hair,
                yc,
                HPos::Center,
            )?;
        }
    }
    for &m in &plan.xt.minor {
        let x = sc.px(m).round();
        fill_rect(area, x, plot.y1, x + hair, plot.y1 + 0.55 * tick_len, FRAME)?;
    }
    for t in &plan.yt.major {
        let y = sc.py(t.pos).round();
        fill_rect(area, plot.x0 - tick_len, y, plot.x0, y + hair, FRAME)?;
        let x = plot.x0 - tick_len - pad;
        draw_text(
            area,
            &t.label,
            ts,
            TICK_TEXT,
            x,
            y + 0.5 * hair,
            HPos::Right,
        )?;
    }
    for &m in &plan.yt.minor {
        let y = sc.py(m).round();
        fill_rect(area, plot.x0 - 0.55 * tick_len, y, plot.x0, y + hair, FRAME)?;
    }

    // axis labels
    if plan.show_x {
        let label = format!("{}{}", p.x_label, ticks::exponent_suffix(plan.xt.exponent));
        let yc = ty + pad + 0.85 * ts + 0.55 * fs + 0.4 * fs;
        draw_text(
            area,
            &label,
            fs,
            TEXT,
            0.5 * (plot.x0 + plot.x1),
            yc,
            HPos::Center,
        )?;
    }
    let label = format!("{}{}", p.y_label, ticks::exponent_suffix(plan.yt.exponent));
    let xc = plan.cell.x0 + 0.3 * fs + 0.45 * fs;
    draw_text_vertical(area, &label, fs, TEXT, xc, 0.5 * (plot.y0 + plot.y1))?;

    // panel title
    if !p.title.is_empty() {
        let yc = plot.y0 - 0.75 * fs;
        draw_text(
            area,
            &p.title,
            fs,
            TEXT,
            0.5 * (plot.x0 + plot.x1),
            yc,
            HPos::Center,
        )?;
    }

    // legend
    if let Some(corner) = p.legend {
        let entries: Vec<(usize, &Series)> = p
            .series
            .iter()
            .enumerate()
            .filter(|(_, s)| !s.label.is_empty())
            .collect();
        if !entries.is_empty() {
            let row_h = 1.35 * fs;
            let inner_w = entries
                .iter()
                .map(|(_, s)| sample_w(s.kind, fs) + 0.4 * fs + text_width(area, &s.label, fs))
                .fold(0.0, f64::max);
            let bw = inner_w + 1.0 * fs;
            let bh = entries.len() as f64 * row_h + 0.4 * fs;
            let m = 0.5 * fs;
            let (bx, by) = match corner {
                Corner::UpperRight => (plot.x1 - m - bw, plot.y0 + m),
                Corner::UpperLeft => (plot.x0 + m, plot.y0 + m),
                Corner::LowerRight => (plot.x1 - m - bw, plot.y1 - m - bh),
                Corner::LowerLeft => (plot.x0 + m, plot.y1 - m - bh),
            };
            let b = Rect {
                x0: bx.round(),
                y0: by.round(),
                x1: (bx + bw).round(),
                y1: (by + bh).round(),
            };
            fill_rect(area, b.x0, b.y0, b.x1, b.y1, Rgb(255, 255, 255))?;
            stroke_rect(area, b, hair, LEGEND_BORDER)?;
            for (row, (i, s)) in entries.iter().enumerate() {
                let yc = b.y0 + 0.2 * fs + (row as f64 + 0.5) * row_h;
                let x = b.x0 + 0.5 * fs;
                let color = series_color(s, *i);
                draw_sample(area, ctx, s.kind, s.marker, color, s.line_width, x, yc)?;
                let tx = x + sample_w(s.kind, fs) + 0.4 * fs;
                draw_text(area, &s.label, fs, TEXT, tx, yc, HPos::Left)?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ink_box(buf: &[u8], w: usize) -> (usize, usize, usize, usize) {
        let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
        for (i, px) in buf.chunks(3).enumerate() {
            if px[0] < 128 {
                let (x, y) = (i % w, i / w);
                x0 = x0.min(x);
                y0 = y0.min(y);
                x1 = x1.max(x);
                y1 = y1.max(y);
            }
        }
        (x0, y0, x1, y1)
    }

    fn scale() -> Scale {
        Scale {
            x: (0.0, 10.0),
            y: (0.0, 10.0),
            plot: Rect {
                x0: 0.0,
                y0: 0.0,
                x1: 100.0,
                y1: 100.0,
            },
        }
    }

    #[test]
    fn lines_are_clipped_and_broken() {
        let sc = scale();
        // crosses the right edge and comes back: two pieces, ends on the border
        let pts = vec![Some((5.0, 5.0)), Some((15.0, 5.0)), Some((5.0, 6.0))];
        let paths = line_paths(&sc, &pts);
        assert_eq!(paths.len(), 2, "{paths:?}");
        assert_eq!(paths[0], vec![(50, 50), (100, 50)]);
        assert_eq!(paths[1][0].0, 100);
        // a break (non-finite point) splits the line
        let pts = vec![
            Some((1.0, 1.0)),
            Some((2.0, 2.0)),
            None,
            Some((3.0, 3.0)),
            Some((4.0, 4.0)),
        ];
        assert_eq!(line_paths(&sc, &pts).len(), 2);
        // entirely outside: nothing
        let pts = vec![Some((-5.0, 20.0)), Some((-1.0, 30.0))];
        assert!(line_paths(&sc, &pts).is_empty());
        // passing through the box from outside to outside
        let pts = vec![Some((-5.0, 5.0)), Some((15.0, 5.0))];
        assert_eq!(line_paths(&sc, &pts), vec![vec![(0, 50), (100, 50)]]);
    }

    #[test]
    fn column_compression_keeps_extremes() {
        let path = vec![(0, 5), (1, 3), (1, 9), (1, 1), (1, 7), (1, 4), (2, 2)];
        assert_eq!(
            compress_columns(path),
            vec![(0, 5), (1, 3), (1, 9), (1, 1), (1, 4), (2, 2)]
        );
    }

    #[test]
    fn equal_aspect_equalises_units() {
        let (x, y) = equal_aspect((0.0, 1.0), (0.0, 4.0), 200.0, 100.0);
        let ux = (x.1 - x.0) / 200.0;
        let uy = (y.1 - y.0) / 100.0;
        assert!((ux - uy).abs() < 1e-12);
        assert_eq!(y, (0.0, 4.0));
    }

    #[test]
    fn vertical_text_is_vertical() {
        crate::ensure_font().unwrap();
        let mut buf = vec![255u8; 300 * 300 * 3];
        {
            let root = BitMapBackend::with_buffer(&mut buf, (300, 300)).into_drawing_area();
            draw_text_vertical(&root, "Hello world", 20.0, TEXT, 150.0, 150.0).unwrap();
            root.present().unwrap();
        }
        let (x0, y0, x1, y1) = ink_box(&buf, 300);
        assert!(y1 - y0 > 3 * (x1 - x0), "{x0} {y0} {x1} {y1}");
    }
}
