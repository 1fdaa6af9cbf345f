//! Plain-data description of a figure: [`Figure`] → [`Panel`]s → [`Series`].

/// Output file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Format {
    /// Raster image (anti-aliased, written with the bundled DejaVu Sans font).
    Png,
    /// Vector image (text kept as text, font family `sans-serif`).
    Svg,
}

impl Format {
    /// Both formats, PNG first: `write_figure(fig, path, Format::BOTH, style)`.
    pub const BOTH: &'static [Format] = &[Format::Png, Format::Svg];

    /// File extension without the dot (`"png"` or `"svg"`).
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
        }
    }
}

/// An RGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

/// The colour palette used by [`Series::color`] indices (Okabe–Ito based, colour-blind safe).
///
/// Index 0 is the near-black used for plain data; indices from 1 on are the distinguishable
/// colours used for classes and overlays. Indices wrap around modulo [`PALETTE`]`.len()`.
pub const PALETTE: [Rgb; 10] = [
    Rgb(25, 25, 25),    // 0 black
    Rgb(0, 114, 178),   // 1 blue
    Rgb(213, 40, 30),   // 2 red
    Rgb(0, 158, 115),   // 3 bluish green
    Rgb(230, 159, 0),   // 4 orange
    Rgb(204, 121, 167), // 5 reddish purple
    Rgb(86, 180, 233),  // 6 sky blue
    Rgb(140, 86, 45),   // 7 brown
    Rgb(120, 120, 120), // 8 grey
    Rgb(110, 60, 170),  // 9 violet
];

/// Named indices into [`PALETTE`].
pub mod colors {
    /// Near-black, for plain data.
    pub const BLACK: usize = 0;
    /// Blue.
    pub const BLUE: usize = 1;
    /// Red (Poincaré points).
    pub const RED: usize = 2;
    /// Bluish green.
    pub const GREEN: usize = 3;
    /// Orange.
    pub const ORANGE: usize = 4;
    /// Reddish purple.
    pub const PURPLE: usize = 5;
    /// Sky blue.
    pub const SKY: usize = 6;
    /// Brown.
    pub const BROWN: usize = 7;
    /// Grey.
    pub const GREY: usize = 8;
    /// Violet.
    pub const VIOLET: usize = 9;

    /// Colour index for class `k` of a classified plot: cycles through the non-black colours.
    pub fn class_color(k: usize) -> usize {
        1 + k % (super::PALETTE.len() - 1)
    }
}

/// Colour of a palette index (wrapping).
pub fn palette_color(index: usize) -> Rgb {
    PALETTE[index % PALETTE.len()]
}

/// Light publication style. All sizes are in output pixels (PNG) or user units (SVG).
#[derive(Debug, Clone, PartialEq)]
pub struct Style {
    /// Figure width in pixels.
    pub width: u32,
    /// Figure height in pixels.
    pub height: u32,
    /// Font size of axis labels, panel titles and legends (pixels).
    pub font_size: f64,
    /// Font size of tick labels (pixels).
    pub tick_font_size: f64,
    /// Font size of the figure title (pixels).
    pub title_font_size: f64,
    /// Side of [`Marker::Pixel`] points in pixels; `1` draws single pixels.
    pub point_size: u32,
    /// Radius of emphasised dots ([`Marker::Dot`] without an explicit radius), pixels.
    pub marker_size: u32,
    /// Width of data lines, pixels.
    pub line_width: u32,
    /// Draw the thin grey mesh at the major ticks.
    pub grid: bool,
    /// PNG anti-aliasing: the raster is drawn this many times larger and averaged down
    /// (1 = off, 2 = default, at most 4). Ignored for SVG.
    pub supersample: u32,
}

impl Default for Style {
    fn default() -> Self {
        Style {
            width: 1000,
            height: 700,
            font_size: 17.0,
            tick_font_size: 14.0,
            title_font_size: 21.0,
            point_size: 1,
            marker_size: 3,
            line_width: 1,
            grid: true,
            supersample: 2,
        }
    }
}

impl Style {
    /// The default style with a size suited to the figure's grid of panels
    /// (see [`Figure::suggested_size`]).
    pub fn for_figure(fig: &Figure) -> Style {
        let (width, height) = fig.suggested_size();
        Style {
            width,
            height,
            ..Style::default()
        }
    }

    /// This style with another size.
    pub fn with_size(mut self, width: u32, height: u32) -> Style {
        self.width = width;
        self.height = height;
        self
    }

    /// Everything (size, fonts, points, lines) multiplied by `factor`, e.g. `2.0` for a
    /// print-resolution PNG with the same look. Pixel sizes never drop below 1.
    pub fn scaled(mut self, factor: f64) -> Style {
        let f = if factor.is_finite() && factor > 0.0 {
            factor
        } else {
            1.0
        };
        let s = |v: u32| ((v as f64 * f).round() as u32).max(1);
        self.width = s(self.width);
        self.height = s(self.height);
        self.font_size *= f;
        self.tick_font_size *= f;
        self.title_font_size *= f;
        self.point_size = s(self.point_size);
        self.marker_size = s(self.marker_size);
        self.line_width = s(self.line_width);
        self
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum SeriesKind {
    /// A polyline through the points, in order. A non-finite point breaks the line.
    #[default]
    Line,
    /// Unconnected markers.
    Points,
    /// A polyline with markers at the points.
    LineAndPoints,
}

/// Marker shape for [`SeriesKind::Points`] and [`SeriesKind::LineAndPoints`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Marker {
    /// A filled square of side [`Style::point_size`]: single pixels by default. The fast
    /// choice for bifurcation diagrams with hundreds of thousands of points.
    #[default]
    Pixel,
    /// A filled square of the given side in pixels.
    Square(u32),
    /// A filled disc of radius [`Style::marker_size`].
    Dot,
    /// A filled disc of the given radius in pixels.
    Disc(u32),
}

/// One data series of a panel.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text; empty means "not in the legend".
    pub label: String,
    /// Data points `(x, y)`. Non-finite points are skipped (and break lines).
    pub points: Vec<(f64, f64)>,
    /// Line, points or both.
    pub kind: SeriesKind,
    /// Index into [`PALETTE`]; `None` picks one from the series' position in its panel.
    pub color: Option<usize>,
    /// Marker for point kinds.
    pub marker: Marker,
    /// Line width in pixels; `None` uses [`Style::line_width`].
    pub line_width: Option<u32>,
}

impl Series {
    /// A line series.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
            kind: SeriesKind::Line,
            ..Series::default()
        }
    }

    /// A point series (tiny pixel markers by default).
    pub fn points(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
            kind: SeriesKind::Points,
            ..Series::default()
        }
    }

    /// A line with markers.
    pub fn line_and_points(label: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
        Series {
            label: label.into(),
            points,
            kind: SeriesKind::LineAndPoints,
            marker: Marker::Dot,
            ..Series::default()
        }
    }

    /// This series with a palette colour.
    pub fn with_color(mut self, color: usize) -> Series {
        self.color = Some(color);
        self
    }

    /// This series with a marker.
    pub fn with_marker(mut self, marker: Marker) -> Series {
        self.marker = marker;
        self
    }

    /// This series with a line width in pixels.
    pub fn with_line_width(mut self, width: u32) -> Series {
        self.line_width = Some(width);
        self
    }
}

/// Corner of the plot area where a panel legend is placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Corner {
    /// Upper right.
    #[default]
    UpperRight,
    /// Upper left.
    UpperLeft,
    /// Lower right.
    LowerRight,
    /// Lower left.
    LowerLeft,
}

/// One set of axes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Title above the plot area (may be empty).
    pub title: String,
    /// Horizontal axis label, with its unit, e.g. `"t Ω / 2π"` or `"x_b / C"`.
    pub x_label: String,
    /// Vertical axis label, with its unit.
    pub y_label: String,
    /// The data, drawn in order (later series on top).
    pub series: Vec<Series>,
    /// Fixed horizontal range; `None` fits the data.
    pub x_range: Option<(f64, f64)>,
    /// Fixed vertical range; `None` fits the data (on a log axis: whole decades).
    pub y_range: Option<(f64, f64)>,
    /// Logarithmic vertical axis (non-positive values are skipped).
    pub log_y: bool,
    /// Same data scale on both axes (orbits). Ignored with `log_y`.
    pub equal_aspect: bool,
    /// Where the legend of labelled series goes; `None` hides it. It is drawn only if at
    /// least one series has a non-empty label.
    pub legend: Option<Corner>,
}

impl Panel {
    /// An empty panel with a title and axis labels; legend upper right.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Panel {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            legend: Some(Corner::UpperRight),
            ..Panel::default()
        }
    }

    /// This panel with one more series.
    pub fn with_series(mut self, series: Series) -> Panel {
        self.series.push(series);
        self
    }
}

/// An entry of the figure-wide legend drawn under the title.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendEntry {
    /// Text.
    pub label: String,
    /// Palette index.
    pub color: usize,
    /// Whether the sample is a line, a marker or both.
    pub kind: SeriesKind,
    /// Marker of the sample (point kinds); pixel markers are shown enlarged.
    pub marker: Marker,
}

/// A figure: a grid of panels, filled row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title at the top; `None` for none.
    pub title: Option<String>,
    /// The panels, row-major.
    pub panels: Vec<Panel>,
    /// Number of columns of the grid (at least 1).
    pub columns: usize,
    /// Panels share the horizontal axis: a common range (unless a panel fixes its own),
    /// and x tick labels and x label only on the bottom panel of each column.
    pub shared_x: bool,
    /// Figure-wide legend, drawn as a row under the title (empty: none).
    pub legend: Vec<LegendEntry>,
}

impl Default for Figure {
    fn default() -> Self {
        Figure {
            title: None,
            panels: Vec::new(),
            columns: 1,
            shared_x: false,
            legend: Vec::new(),
        }
    }
}

impl Figure {
    /// A figure of the given panels in `columns` columns.
    pub fn new(panels: Vec<Panel>, columns: usize) -> Figure {
        Figure {
            panels,
            columns: columns.max(1),
            ..Figure::default()
        }
    }

    /// This figure with a title.
    pub fn with_title(mut self, title: impl Into<String>) -> Figure {
        self.title = Some(title.into());
        self
    }

    /// Number of grid rows.
    pub fn rows(&self) -> usize {
        let c = self.columns.max(1);
        self.panels.len().div_ceil(c).max(1)
    }

    /// Number of grid columns actually used.
    pub fn used_columns(&self) -> usize {
        self.columns.max(1).min(self.panels.len().max(1))
    }

    /// A pixel size that suits the grid at the default font sizes: stacked shared-x panels are
    /// wide and short, equal-aspect panels nearly square, others 4:3-ish.
    pub fn suggested_size(&self) -> (u32, u32) {
        let cols = self.used_columns() as u32;
        let rows = self.rows() as u32;
        let all_equal = !self.panels.is_empty() && self.panels.iter().all(|p| p.equal_aspect);
        let (cw, ch) = if all_equal {
            (360, 350)
        } else if self.shared_x && cols == 1 {
            (1100, if rows <= 2 { 340 } else { 260 })
        } else if cols == 1 {
            (900, 420)
        } else {
            (560, 400)
        };
        let mut header = 0;
        if self.title.is_some() {
            header += 40;
        }
        if !self.legend.is_empty() {
            header += 30;
        }
        (cols * cw, rows * ch + header + 10)
    }
}
