//! Writes each figure type to a temporary folder and checks the files.

use std::f64::consts::PI;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use gearwhirl_plot::*;

/// A fresh, unique folder under the system temp dir, removed when the test passes (kept for
/// inspection when it fails).
struct TempDir(PathBuf);

impl std::ops::Deref for TempDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = fs::remove_dir_all(&self.0);
        }
    }
}

fn temp_dir(name: &str) -> TempDir {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let dir = std::env::temp_dir().join(format!(
        "gearwhirl-plot-test-{}-{}-{}-{name}",
        std::process::id(),
        nanos,
        COUNTER.fetch_add(1, Ordering::SeqCst)
    ));
    fs::create_dir_all(&dir).unwrap();
    TempDir(dir)
}

/// Width and height from the IHDR chunk.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(bytes.len() > 33, "PNG too short");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |o: usize| u32::from_be_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
    (be(16), be(20))
}

/// Decoded RGB pixels.
fn png_pixels(bytes: &[u8]) -> Vec<[u8; 3]> {
    let mut reader = png::Decoder::new(bytes).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf[..info.buffer_size()]
        .chunks(3)
        .map(|c| [c[0], c[1], c[2]])
        .collect()
}

/// Checks the PNG: exists, has the size, is a real picture (not one colour, mostly white).
fn check_png(path: &Path, style: &Style) -> Vec<[u8; 3]> {
    let bytes = fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(
        png_size(&bytes),
        (style.width, style.height),
        "{}",
        path.display()
    );
    let px = png_pixels(&bytes);
    assert_eq!(px.len(), (style.width * style.height) as usize);
    let white = px.iter().filter(|p| **p == [255, 255, 255]).count();
    let dark = px.iter().filter(|p| p.iter().all(|&c| c < 100)).count();
    assert!(white > px.len() / 2, "white background expected");
    assert!(
        dark > 200,
        "{}: almost no dark pixels (text, frame)",
        path.display()
    );
    px
}

fn check_svg(path: &Path, style: &Style, needles: &[&str]) -> String {
    let svg = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert!(svg.starts_with("<svg"), "not an SVG");
    assert!(
        svg.contains(&format!(
            "width=\"{}\" height=\"{}\"",
            style.width, style.height
        )),
        "SVG size"
    );
    assert!(svg.trim_end().ends_with("</svg>"), "SVG not closed");
    for n in needles {
        assert!(svg.contains(n), "{}: missing {n:?}", path.display());
    }
    svg
}

fn assert_no_tmp(dir: &Path) {
    for e in fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(!name.contains(".tmp."), "temporary file left: {name}");
    }
}

fn write_both(fig: &Figure, dir: &Path, name: &str, style: &Style) -> (PathBuf, PathBuf) {
    let written = write_figure(fig, &dir.join(name), Format::BOTH, style).unwrap();
    assert_eq!(written.len(), 2);
    assert_eq!(written[0], dir.join(format!("{name}.png")));
    assert_eq!(written[1], dir.join(format!("{name}.svg")));
    assert_no_tmp(dir);
    (written[0].clone(), written[1].clone())
}

fn sine(n: usize, t_end: f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let t = t_end * i as f64 / (n - 1) as f64;
            (t, (2.0 * PI * t).sin())
        })
        .collect()
}

#[test]
fn bifurcation_many_points() {
    let dir = temp_dir("bif");
    let mut a = Vec::new();
    let mut b = Vec::new();
    for i in 0..1000 {
        let r = 2.9 + 1.1 * i as f64 / 999.0;
        let mut x: f64 = 0.5;
        for k in 0..300 {
            x = r * x * (1.0 - x);
            if k >= 100 {
                a.push((r, x));
                b.push((r, -x));
            }
        }
    }
    assert_eq!(a.len() + b.len(), 400_000);
    let fig = bifurcation_figure("s = Ω / ω_n", &[("x_b / C", a), ("y_b / C", b)])
        .with_title("Bifurcation test");
    let style = Style::for_figure(&fig);
    let t = std::time::Instant::now();
    let (png, svg) = write_both(&fig, &dir, "bifurcation", &style);
    assert!(t.elapsed().as_secs() < 30, "too slow: {:?}", t.elapsed());
    let px = check_png(&png, &style);
    let black = px.iter().filter(|p| p.iter().all(|&c| c < 60)).count();
    assert!(black > 20_000, "points not visible ({black} dark pixels)");
    check_svg(
        &svg,
        &style,
        &["s = Ω / ω_n", "x_b / C", "y_b / C", "Bifurcation test"],
    );
    // shared x axis: the parameter label appears once
    let svg = fs::read_to_string(&svg).unwrap();
    assert_eq!(svg.matches("s = Ω / ω_n").count(), 1);
}

#[test]
fn bifurcation_classified_has_legend() {
    let dir = temp_dir("bifc");
    let pts: Vec<ClassedPoint> = (0..5000)
        .map(|i| {
            let s = i as f64 / 5000.0 * 6.0;
            (s, (s * 3.0).sin(), (i % 6) as u8)
        })
        .collect();
    let names = [
        "period 1",
        "period 2",
        "period n",
        "quasi-periodic",
        "chaotic",
    ];
    let fig = bifurcation_figure_classified("s", &[("x_b / C", pts)], &names);
    assert_eq!(fig.legend.len(), 6);
    assert_eq!(fig.legend[5].label, "class 5");
    let style = Style::for_figure(&fig);
    let (png, svg) = write_both(&fig, &dir, "classified", &style);
    let px = check_png(&png, &style);
    // at least six distinct saturated colours of the palette are present
    let found = (1..=6)
        .filter(|&k| {
            let c = palette_color(colors::class_color(k - 1));
            px.contains(&[c.0, c.1, c.2])
        })
        .count();
    assert_eq!(found, 6, "class colours missing");
    let mut needles = names.to_vec();
    needles.extend(["class 5", "x_b / C"]);
    check_svg(&svg, &style, &needles);
}

fn orbit_cases(values: &[f64], bodies: usize) -> Vec<Vec<OrbitCase>> {
    values
        .iter()
        .map(|&s| {
            (0..bodies)
                .map(|j| {
                    let r = 0.1 + 0.1 * j as f64;
                    let orbit = (0..2000)
                        .map(|i| {
                            let t = i as f64 * 0.01;
                            (r * t.cos() + 0.02 * (s * t).cos(), 0.5 * r * t.sin())
                        })
                        .collect();
                    let poincare = (0..20)
                        .map(|k| {
                            let t = 2.0 * PI * k as f64;
                            (r * t.cos() + 0.02 * (s * t).cos(), 0.5 * r * t.sin())
                        })
                        .collect();
                    OrbitCase { orbit, poincare }
                })
                .collect()
        })
        .collect()
}

#[test]
fn orbit_poincare_grid() {
    let dir = temp_dir("orbit");
    let values = [0.1, 0.5, 1.0, 1.2, 2.0, 6.0];
    let bodies = [
        OrbitBody {
            name: "bearing",
            x_label: "x_b / C",
            y_label: "y_b / C",
        },
        OrbitBody {
            name: "journal",
            x_label: "x_j / C",
            y_label: "y_j / C",
        },
        OrbitBody {
            name: "rotor",
            x_label: "x_r / C",
            y_label: "y_r / C",
        },
        OrbitBody {
            name: "gear centre",
            x_label: "x_g / C",
            y_label: "y_g / C",
        },
    ];
    let mut cases = orbit_cases(&values, 4);
    cases[5].pop(); // a missing case becomes an empty panel
    let fig = orbit_poincare_figure("s", &values, &bodies, &cases).with_title("Orbits");
    assert_eq!(fig.panels.len(), 24);
    assert_eq!(fig.columns, 4);
    assert!(fig.panels.iter().all(|p| p.equal_aspect));
    let style = Style::for_figure(&fig);
    let (png, svg) = write_both(&fig, &dir, "orbits", &style);
    let px = check_png(&png, &style);
    let red = palette_color(colors::RED);
    let reds = px.iter().filter(|p| **p == [red.0, red.1, red.2]).count();
    assert!(reds > 500, "Poincaré dots not visible ({reds} red pixels)");
    let svg = check_svg(
        &svg,
        &style,
        &[
            "Orbits",
            "bearing, s = 0.1",
            "gear centre, s = 6.0",
            "journal, s = 1.2",
            "x_b / C",
            "y_g / C",
            "Poincaré points",
            "no data",
        ],
    );
    assert_eq!(svg.matches("x_b / C").count(), 6);
}

#[test]
fn spectrum_log_axis() {
    let dir = temp_dir("spec");
    let spec: Vec<(f64, f64)> = (0..2000)
        .map(|i| {
            let f = i as f64 * 0.005;
            let a = 1e-6 + 0.1 / (1.0 + ((f - 1.0) / 0.01).powi(2));
            (f, a)
        })
        .collect();
    let mut with_bad = spec.clone();
    with_bad.extend([
        (3.0, 0.0),
        (4.0, -1.0),
        (f64::NAN, 1.0),
        (5.0, f64::INFINITY),
    ]);
    let fig = spectrum_figure("f / f_s", &[("|X_b| / C", spec), ("|Y_b| / C", with_bad)])
        .with_title("Spectrum test");
    assert!(fig.panels.iter().all(|p| p.log_y));
    let style = Style::for_figure(&fig);
    let (png, svg) = write_both(&fig, &dir, "spectrum", &style);
    check_png(&png, &style);
    check_svg(
        &svg,
        &style,
        &[
            "f / f_s",
            "|X_b| / C",
            "|Y_b| / C",
            "Spectrum test",
            "10⁻⁶",
            "10⁻¹",
        ],
    );
}

#[test]
fn time_series_panels() {
    let dir = temp_dir("ts");
    let fig = time_series_figure(
        "t / T_s",
        &[
            ("x_b / C", sine(5000, 10.0)),
            (
                "F_m / N",
                sine(5000, 10.0)
                    .into_iter()
                    .map(|(t, y)| (t, 1e4 + 50.0 * y))
                    .collect(),
            ),
            (
                "tiny / m",
                sine(500, 10.0)
                    .into_iter()
                    .map(|(t, y)| (t, 2e-6 * y))
                    .collect(),
            ),
        ],
    )
    .with_title("Time test");
    let style = Style::for_figure(&fig);
    let (png, svg) = write_both(&fig, &dir, "time", &style);
    check_png(&png, &style);
    // the tiny signal gets a power-of-ten factor in its axis label
    check_svg(
        &svg,
        &style,
        &[
            "t / T_s",
            "x_b / C",
            "F_m / N",
            "tiny / m (×10⁻⁶)",
            "Time test",
        ],
    );
}

#[test]
fn bad_inputs_do_not_panic() {
    let dir = temp_dir("bad");
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    let bad = vec![(nan, 1.0), (1.0, nan), (inf, 2.0), (2.0, -inf), (nan, nan)];
    let style = Style::default().with_size(500, 400);

    // every builder with only non-finite data, and with nothing
    let figs = [
        bifurcation_figure("p", &[("y", bad.clone()), ("z", vec![])]),
        bifurcation_figure("p", &[]),
        bifurcation_figure_classified("p", &[("y", vec![(nan, 1.0, 3)])], &[]),
        orbit_poincare_figure(
            "s",
            &[1.0],
            &[OrbitBody {
                name: "b",
                x_label: "x",
                y_label: "y",
            }],
            &[],
        ),
        spectrum_figure(
            "f",
            &[("a", bad.clone()), ("b", vec![(1.0, 0.0), (2.0, -3.0)])],
        ),
        time_series_figure("t", &[("x", bad.clone())]),
        Figure::default(),
        Figure::new(vec![Panel::new("", "", "")], 3),
    ];
    for (i, fig) in figs.iter().enumerate() {
        let name = format!("bad{i}");
        let (png, svg) = write_both(fig, &dir, &name, &style);
        let bytes = fs::read(&png).unwrap();
        assert_eq!(png_size(&bytes), (500, 400));
        let svg = fs::read_to_string(&svg).unwrap();
        assert!(svg.contains("no data"), "figure {i} lacks the no-data note");
    }

    // mixed good and bad points, degenerate ranges, silly explicit ranges
    let mut mixed = sine(200, 1.0);
    mixed.insert(50, (nan, nan));
    mixed.insert(100, (0.5, inf));
    let flat = vec![(1.0, 3.0), (1.0, 3.0), (1.0, 3.0)];
    let zero = vec![(0.0, 0.0); 10];
    let panels = vec![
        Panel::new("mixed", "t / s", "x / m").with_series(Series::line_and_points("x", mixed)),
        Panel::new("flat", "t / s", "x / m").with_series(Series::points("flat", flat.clone())),
        Panel::new("zero", "t / s", "x / m").with_series(Series::line("zero", zero)),
        Panel {
            x_range: Some((5.0, -5.0)),
            y_range: Some((nan, 1.0)),
            equal_aspect: true,
            ..Panel::new("ranges", "x / m", "y / m").with_series(Series::line("", flat.clone()))
        },
        Panel {
            log_y: true,
            y_range: Some((-1.0, 0.0)),
            ..Panel::new("log", "f / Hz", "A / m").with_series(Series::line("", flat))
        },
        Panel {
            x_range: Some((1e300, f64::MAX)),
            ..Panel::new("huge", "x", "y").with_series(Series::line("", sine(10, 1.0)))
        },
    ];
    let fig = Figure::new(panels, 3).with_title("bad inputs");
    let (png, svg) = write_both(&fig, &dir, "mixed", &style);
    check_png(&png, &style);
    check_svg(
        &svg,
        &style,
        &["mixed", "flat", "zero", "ranges", "log", "t / s"],
    );

    // extreme magnitudes
    let extreme = vec![
        (f64::MIN, f64::MAX),
        (0.0, f64::MIN_POSITIVE),
        (1e-310, -1e-310),
        (f64::MAX, 0.0),
    ];
    let fig2 = Figure::new(
        vec![
            Panel::new("e", "x", "y").with_series(Series::line_and_points("", extreme.clone())),
            Panel {
                log_y: true,
                equal_aspect: true,
                ..Panel::new("e log", "x", "y").with_series(Series::points("", extreme.clone()))
            },
            Panel {
                equal_aspect: true,
                ..Panel::new("sub", "x", "y")
                    .with_series(Series::points("", vec![(1e-310, 1e-310), (2e-310, 3e-310)]))
            },
        ],
        3,
    );
    write_both(&fig2, &dir, "extreme", &style);

    // tiny and odd styles
    for st in [
        Style::default().with_size(40, 30),
        Style {
            supersample: 0,
            ..Style::default().with_size(300, 200)
        },
        Style {
            supersample: 9,
            point_size: 0,
            marker_size: 0,
            line_width: 0,
            ..Style::default().with_size(300, 200)
        },
        Style::default().scaled(f64::NAN).with_size(120, 90),
    ] {
        let p = write_figure(&fig, &dir.join("odd"), Format::BOTH, &st).unwrap();
        assert_eq!(png_size(&fs::read(&p[0]).unwrap()), (st.width, st.height));
    }
    assert_no_tmp(&dir);
}

#[test]
fn names_with_dots_and_new_folders() {
    let dir = temp_dir("names");
    let fig = time_series_figure("t", &[("x", sine(100, 1.0))]);
    let style = Style::default().with_size(400, 300);
    let base = dir.join("sub/deeper/orbit_s=0.5");
    // a stale temporary file from a killed run is replaced
    fs::create_dir_all(base.parent().unwrap()).unwrap();
    fs::write(dir.join("sub/deeper/orbit_s=0.5.tmp.png"), b"half").unwrap();
    let written = write_figure(
        &fig,
        &base,
        &[Format::Png, Format::Svg, Format::Png],
        &style,
    )
    .unwrap();
    assert_eq!(
        written,
        vec![
            dir.join("sub/deeper/orbit_s=0.5.png"),
            dir.join("sub/deeper/orbit_s=0.5.svg")
        ]
    );
    assert_no_tmp(&dir.join("sub/deeper"));
    let only_svg = write_png_and_svg(&fig, &dir.join("both"), &style).unwrap();
    assert_eq!(only_svg.len(), 2);
    assert!(write_figure(&fig, &dir.join("none"), &[], &style)
        .unwrap()
        .is_empty());
}

#[test]
fn errors_name_the_file() {
    let dir = temp_dir("err");
    let fig = time_series_figure("t", &[("x", sine(10, 1.0))]);
    let err = write_figure(
        &fig,
        &dir.join("zero"),
        &[Format::Png],
        &Style::default().with_size(0, 100),
    )
    .unwrap_err();
    assert!(matches!(err, PlotError::InvalidSize { .. }));
    assert!(err.to_string().contains("zero.png"), "{err}");

    // parent "folder" is a file
    fs::write(dir.join("file"), b"x").unwrap();
    let err =
        write_figure(&fig, &dir.join("file/fig"), Format::BOTH, &Style::default()).unwrap_err();
    assert!(matches!(err, PlotError::Io { .. }));
    assert!(err.to_string().contains("file"), "{err}");
    assert_no_tmp(&dir);
}

#[test]
fn in_memory_rendering() {
    let fig = Figure::new(
        vec![Panel::new("overlay", "x / m", "y / m")
            .with_series(Series::line("a", sine(100, 1.0)))
            .with_series(Series::points("b", sine(30, 1.0)).with_marker(Marker::Disc(3)))],
        1,
    );
    let style = Style::default().with_size(320, 240);
    let png = render_png(&fig, &style).unwrap();
    assert_eq!(png_size(&png), (320, 240));
    let svg = render_svg(&fig, &style).unwrap();
    // the panel legend lists both labelled series
    assert!(
        svg.contains(">\na\n</text>") && svg.contains(">\nb\n</text>"),
        "{svg:.2000}"
    );
}

#[test]
fn million_point_time_series_is_fast_and_small() {
    let dir = temp_dir("big");
    let n = 1_000_000;
    let pts: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let t = i as f64 * 1e-4;
            (t, (2.0 * PI * t).sin() + 0.3 * (2.0 * PI * 37.0 * t).sin())
        })
        .collect();
    let fig = time_series_figure("t / T_s", &[("x_b / C", pts)]);
    let style = Style::for_figure(&fig);
    let t = std::time::Instant::now();
    let (png, svg) = write_both(&fig, &dir, "big", &style);
    assert!(t.elapsed().as_secs() < 30, "too slow: {:?}", t.elapsed());
    check_png(&png, &style);
    let len = fs::metadata(&svg).unwrap().len();
    assert!(len < 3_000_000, "SVG of {len} bytes");
}

/// Regression: a title with characters outside Latin-1 (ω, ξ, τ) must not break the PNG
/// metadata (it is stored as UTF-8 iTXt), and the title appears in the SVG.
#[test]
fn non_latin1_title_writes_png_and_svg() {
    let dir = temp_dir("unicode-title");
    let mut fig = bifurcation_figure(
        "speed ratio s = ω/ω_n",
        &[("x_b / C", vec![(0.1, 0.2), (0.3, 0.4)])],
    );
    fig.title = Some("Bifurcation over ξ_r at τ = 2πn".into());
    let style = Style::for_figure(&fig);
    let paths = write_figure(&fig, &dir.join("uni"), Format::BOTH, &style).unwrap();
    assert_eq!(paths.len(), 2);
    check_png(&paths[0], &style);
    check_svg(&paths[1], &style, &["ξ_r", "ω/ω_n"]);
}
