//! Ready-made figures of the gearwhirl tool, built from plain data.
//!
//! Each builder returns an ordinary [`Figure`] whose fields can still be changed (title,
//! ranges, colours…) before [`write_figure`](crate::write_figure). Size it with
//! [`Style::for_figure`](crate::Style::for_figure).

use crate::model::{colors, Figure, LegendEntry, Marker, Panel, Series, SeriesKind};
use crate::ticks;

/// A point of a classified bifurcation diagram: `(parameter, Poincaré value, class index)`.
pub type ClassedPoint = (f64, f64, u8);

/// Decades shown by default on the log amplitude axis of [`spectrum_figure`].
pub const SPECTRUM_DECADES: f64 = 8.0;

fn stacked_panel(x_label: &str, y_label: &str) -> Panel {
    Panel {
        x_label: x_label.to_string(),
        y_label: y_label.to_string(),
        legend: None,
        ..Panel::default()
    }
}

fn stacked(panels: Vec<Panel>) -> Figure {
    Figure {
        shared_x: true,
        ..Figure::new(panels, 1)
    }
}

/// Bifurcation diagram: one stacked panel per Poincaré coordinate, sharing the parameter axis.
///
/// `param_label` is the axis label of the control parameter with its unit (e.g.
/// `"s = Ω / ω_n"`); each entry of `panels` is `(y label, points (parameter, Poincaré value))`,
/// e.g. `("x_b / C", points)`. Points are drawn as single dark pixels, which keeps hundreds of
/// thousands of points fast (and coincident points are drawn once).
pub fn bifurcation_figure(param_label: &str, panels: &[(&str, Vec<(f64, f64)>)]) -> Figure {
    let panels = panels
        .iter()
        .map(|(y_label, pts)| {
            stacked_panel(param_label, y_label).with_series(
                Series::points("", pts.clone())
                    .with_color(colors::BLACK)
                    .with_marker(Marker::Pixel),
            )
        })
        .collect();
    stacked(panels)
}

/// Like [`bifurcation_figure`], with points coloured by a class index (e.g. period-1,
/// period-n, quasi-periodic, chaotic): points are `(parameter, Poincaré value, class)`.
/// Class `k` is drawn in [`colors::class_color`]`(k)` and named `class_names[k]` (or
/// `"class k"` beyond the list) in a figure legend under the title, which lists the classes
/// that occur, in index order.
pub fn bifurcation_figure_classified(
    param_label: &str,
    panels: &[(&str, Vec<ClassedPoint>)],
    class_names: &[&str],
) -> Figure {
    let mut present = [false; 256];
    let panels = panels
        .iter()
        .map(|(y_label, pts)| {
            let mut by_class: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 256];
            for &(x, y, c) in pts {
                by_class[c as usize].push((x, y));
            }
            let mut panel = stacked_panel(param_label, y_label);
            for (c, pts) in by_class.into_iter().enumerate() {
                if pts.is_empty() {
                    continue;
                }
                present[c] = true;
                panel.series.push(
                    Series::points("", pts)
                        .with_color(colors::class_color(c))
                        .with_marker(Marker::Pixel),
                );
            }
            panel
        })
        .collect();
    let mut fig = stacked(panels);
    fig.legend = (0..256)
        .filter(|&c| present[c])
        .map(|c| LegendEntry {
            label: class_names
                .get(c)
                .map(|s| s.to_string())
                .unwrap_or_else(|| format!("class {c}")),
            color: colors::class_color(c),
            kind: SeriesKind::Points,
            marker: Marker::Pixel,
        })
        .collect();
    fig
}

/// A body whose orbit is shown in [`orbit_poincare_figure`]: a column of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OrbitBody<'a> {
    /// Name shown in the panel titles, e.g. `"bearing"`.
    pub name: &'a str,
    /// Horizontal axis label with unit, e.g. `"x_b / C"`.
    pub x_label: &'a str,
    /// Vertical axis label with unit, e.g. `"y_b / C"`.
    pub y_label: &'a str,
}

/// Orbit and Poincaré points of one body at one parameter value.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OrbitCase {
    /// The orbit `(x, y)`, in time order (drawn as a thin line).
    pub orbit: Vec<(f64, f64)>,
    /// The Poincaré points `(x, y)` (drawn as red dots on top).
    pub poincare: Vec<(f64, f64)>,
}

/// `1` → `"1.0"`, `0.25` → `"0.25"`.
fn param_value(v: f64) -> String {
    if v.is_finite() && v == v.trunc() && v.abs() < 1e15 {
        format!("{v:.1}")
    } else {
        format!("{v}")
    }
}

/// Orbits with Poincaré points: a grid with one row per parameter value and one column per
/// body; each panel (equal aspect) shows the orbit as a thin blue line and the Poincaré points
/// as larger red dots, titled `"<body>, <param_name> = <value>"`.
///
/// `cases[i][j]` is the data of body `j` at `param_values[i]`; missing entries give empty
/// panels marked "no data".
pub fn orbit_poincare_figure(
    param_name: &str,
    param_values: &[f64],
    bodies: &[OrbitBody<'_>],
    cases: &[Vec<OrbitCase>],
) -> Figure {
    let empty = OrbitCase::default();
    let mut panels = Vec::with_capacity(param_values.len() * bodies.len());
    for (i, &v) in param_values.iter().enumerate() {
        for (j, body) in bodies.iter().enumerate() {
            let case = cases.get(i).and_then(|row| row.get(j)).unwrap_or(&empty);
            let title = format!("{}, {} = {}", body.name, param_name, param_value(v));
            panels.push(Panel {
                title,
                x_label: body.x_label.to_string(),
                y_label: body.y_label.to_string(),
                series: vec![
                    Series::line("", case.orbit.clone()).with_color(colors::BLUE),
                    Series::points("", case.poincare.clone())
                        .with_color(colors::RED)
                        .with_marker(Marker::Dot),
                ],
                equal_aspect: true,
                legend: None,
                ..Panel::default()
            });
        }
    }
    let mut fig = Figure::new(panels, bodies.len().max(1));
    fig.legend = vec![
        LegendEntry {
            label: "orbit".into(),
            color: colors::BLUE,
            kind: SeriesKind::Line,
            marker: Marker::Pixel,
        },
        LegendEntry {
            label: "Poincaré points".into(),
            color: colors::RED,
            kind: SeriesKind::Points,
            marker: Marker::Dot,
        },
    ];
    fig
}

/// Amplitude spectra: one stacked panel per signal, sharing the frequency axis, amplitude on a
/// log axis. `freq_label` is e.g. `"f / f_s (multiples of the spin frequency)"`; each entry of
/// `panels` is `(amplitude label with unit, points (frequency, amplitude))`. Non-positive
/// amplitudes are skipped; the amplitude axis spans whole decades, at most
/// [`SPECTRUM_DECADES`] below the largest amplitude (set `y_range` to change it).
pub fn spectrum_figure(freq_label: &str, panels: &[(&str, Vec<(f64, f64)>)]) -> Figure {
    let panels = panels
        .iter()
        .map(|(y_label, pts)| {
            let mut p = stacked_panel(freq_label, y_label)
                .with_series(Series::line("", pts.clone()).with_color(colors::BLUE));
            p.log_y = true;
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for &(f, a) in pts {
                if f.is_finite() && a.is_finite() && a > 0.0 {
                    lo = lo.min(a);
                    hi = hi.max(a);
                }
            }
            if hi > 0.0 {
                let (l, h) = ticks::fit_log_range(lo, hi, SPECTRUM_DECADES);
                p.y_range = Some((10f64.powf(l), 10f64.powf(h)));
            }
            p
        })
        .collect();
    stacked(panels)
}

/// Time histories: one stacked panel per signal, sharing the time axis, drawn as lines.
/// `time_label` is e.g. `"t / T_s (shaft revolutions)"`; each entry of `panels` is
/// `(signal label with unit, points (time, value))`.
pub fn time_series_figure(time_label: &str, panels: &[(&str, Vec<(f64, f64)>)]) -> Figure {
    let panels = panels
        .iter()
        .map(|(y_label, pts)| {
            stacked_panel(time_label, y_label)
                .with_series(Series::line("", pts.clone()).with_color(colors::BLUE))
        })
        .collect();
    stacked(panels)
}
