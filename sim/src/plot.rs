//! Charts made with plotters: time histories, spectra (optionally on a logarithmic
//! amplitude axis) and Campbell diagrams (points and lines), written atomically as SVG or
//! PNG ([`picture`]).

mod antialias;
pub mod axis;
mod chart;
mod error;
pub mod heat;
pub mod picture;
pub mod units;

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

pub use chart::{PALETTE, series_colour};
pub use error::PlotError;
pub use picture::{Drawing, ImageFormat, render, write_picture};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SeriesStyle {
    /// A polyline through the points.
    #[default]
    Line,
    /// Markers only.
    Points,
    /// A polyline with markers.
    LinePoints,
}

/// One named data series.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Name shown in the legend.
    pub name: String,
    /// Abscissae.
    pub xs: Vec<f64>,
    /// Ordinates (as many as `xs`).
    pub ys: Vec<f64>,
    /// Drawing style.
    pub style: SeriesStyle,
}

impl Series {
    /// A line series.
    pub fn line(name: impl Into<String>, xs: Vec<f64>, ys: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            xs,
            ys,
            style: SeriesStyle::Line,
        }
    }
}

/// Axis and size settings of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct PlotOptions {
    /// Logarithmic y axis (points with y <= 0 are left out).
    pub log_y: bool,
    /// Shown x range; `None`: the data's.
    pub x_range: Option<(f64, f64)>,
    /// Shown y range; `None`: the data's, with a margin.
    pub y_range: Option<(f64, f64)>,
    /// Picture size in pixels (of the main panel: a zoomed panel adds to the height).
    pub size: (u32, u32),
    /// A zoomed second panel.
    pub zoom: Zoom,
    /// A numerical floor to draw.
    pub floor: Option<Floor>,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self {
            log_y: false,
            x_range: None,
            y_range: None,
            size: (900, 500),
            zoom: Zoom::None,
            floor: None,
        }
    }
}

/// How a chart zooms into a window of x, drawn as a second panel under the whole.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Zoom {
    /// One panel.
    #[default]
    None,
    /// A second panel when the history is long: more than 60 periods of its fastest
    /// oscillation shown (a line of it is then a solid band); it shows the last eight.
    Auto,
    /// A second panel of this x window.
    Window(f64, f64),
}

/// A level below which the values are numerical noise (a log axis's spectrum below the
/// integration tolerance): drawn as a line with the band under it shaded, and named in
/// the legend; the data under it are drawn too.
#[derive(Debug, Clone, PartialEq)]
pub struct Floor {
    /// The level, in the y axis's unit.
    pub value: f64,
    /// Its legend entry.
    pub label: String,
}

/// A line chart: what [`line_plot`] draws, as a [`Drawing`] for either format.
fn line_chart<'a>(
    labels: chart::Labels<'a>,
    series: &'a [Series],
    opts: &'a PlotOptions,
) -> Result<chart::LineChart<'a>, PlotError> {
    let data = visible_points(series, opts)?;
    let x = match opts.x_range {
        Some(r) => checked_range(r, "x")?,
        // Room for a marker at either end.
        None => {
            let markers = series.iter().any(|s| s.style != SeriesStyle::Line);
            let margin = if markers { 0.03 } else { 0.0 };
            widen(bounds(data.iter().flatten().map(|p| p.0))?, margin)
        }
    };
    let y = match opts.y_range {
        Some(r) => checked_range(r, "y")?,
        None => chart::y_range_within(&data, x, opts.log_y).ok_or(PlotError::NoPoints)?,
    };
    let y = match (&opts.floor, opts.y_range) {
        // Show the floor with a decade of room under it.
        (Some(f), None) if opts.log_y && f.value > 0.0 => (y.0.min(f.value / 10.0), y.1),
        _ => y,
    };
    let window = match opts.zoom {
        Zoom::None => None,
        Zoom::Auto => chart::auto_zoom(&data, x),
        Zoom::Window(a, b) => Some(checked_range((a, b), "zoom")?),
    };
    let zoom = window.and_then(|w| {
        Some(chart::View {
            x: w,
            y: chart::y_range_within(&data, w, opts.log_y)?,
        })
    });
    Ok(chart::LineChart {
        labels,
        series,
        data,
        opts,
        main: chart::View { x, y },
        zoom,
    })
}

impl Drawing for chart::LineChart<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        self.draw_on(root)
    }
}

/// Renders the chart in `format` (SVG text or PNG bytes). Axis labels should carry
/// units, e.g. `"time (s)"`.
pub fn line_plot_bytes(
    labels: [&str; 3],
    series: &[Series],
    opts: &PlotOptions,
    format: ImageFormat,
) -> Result<Vec<u8>, PlotError> {
    let [title, x_label, y_label] = labels;
    let labels = chart::Labels {
        title,
        x_label,
        y_label,
    };
    let chart = line_chart(labels, series, opts)?;
    render(&chart, chart.size(), format)
}

/// Renders the chart to SVG text. Axis labels should carry units, e.g. `"time (s)"`.
pub fn line_plot_svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    opts: &PlotOptions,
) -> Result<String, PlotError> {
    let bytes = line_plot_bytes([title, x_label, y_label], series, opts, ImageFormat::Svg)?;
    String::from_utf8(bytes).map_err(PlotError::NotUtf8)
}

/// Renders the chart and writes it atomically to `path`, as SVG or PNG by its extension
/// (parent folders are created).
pub fn line_plot(
    path: impl AsRef<Path>,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    opts: &PlotOptions,
) -> Result<(), PlotError> {
    let labels = chart::Labels {
        title,
        x_label,
        y_label,
    };
    let chart = line_chart(labels, series, opts)?;
    write_picture(path, &chart, chart.size())
}

/// The folder a study writes its pictures into, and their format (`--plots`).
#[derive(Debug, Clone, Copy)]
pub struct PictureDir<'a> {
    /// The output folder.
    pub dir: &'a Path,
    /// The format of every picture.
    pub format: ImageFormat,
}

impl PictureDir<'_> {
    /// The file name of the picture `stem` (`stem.svg` or `stem.png`).
    pub fn file(&self, stem: &str) -> String {
        self.format.file_name(stem)
    }

    /// [`line_plot`] into the file `file` (a name made by [`PictureDir::file`]) of the
    /// folder, the error naming the file: how the studies write their charts.
    pub fn line_plot(
        &self,
        file: &str,
        title: &str,
        x_label: &str,
        y_label: &str,
        series: &[Series],
        opts: &PlotOptions,
    ) -> Result<(), PlotError> {
        line_plot(self.dir.join(file), title, x_label, y_label, series, opts).map_err(|e| {
            PlotError::InFile {
                file: file.into(),
                source: Box::new(e),
            }
        })
    }

    /// Writes `drawing` into the file `file` of the folder, the error naming the file.
    pub fn write(
        &self,
        file: &str,
        drawing: &impl Drawing,
        size: (u32, u32),
    ) -> Result<(), PlotError> {
        write_picture(self.dir.join(file), drawing, size).map_err(|e| PlotError::InFile {
            file: file.into(),
            source: Box::new(e),
        })
    }
}

/// The finite points of each series inside the shown x range (and positive, on a log
/// axis).
fn visible_points(
    series: &[Series],
    opts: &PlotOptions,
) -> Result<Vec<Vec<(f64, f64)>>, PlotError> {
    if series.is_empty() {
        return Err(PlotError::NoSeries);
    }
    let data: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|s| {
            if s.xs.len() != s.ys.len() {
                return Err(PlotError::Lengths {
                    name: s.name.clone(),
                    xs: s.xs.len(),
                    ys: s.ys.len(),
                });
            }
            Ok(s.xs
                .iter()
                .zip(&s.ys)
                .map(|(&x, &y)| (x, y))
                .filter(|&(x, y)| x.is_finite() && y.is_finite() && (!opts.log_y || y > 0.0))
                .filter(|&(x, _)| opts.x_range.is_none_or(|(a, b)| x >= a && x <= b))
                .collect())
        })
        .collect::<Result<_, _>>()?;
    if data.iter().all(Vec::is_empty) {
        return Err(PlotError::NoPoints);
    }
    Ok(data)
}

fn bounds(values: impl Iterator<Item = f64>) -> Result<(f64, f64), PlotError> {
    values
        .fold(None, |acc: Option<(f64, f64)>, v| {
            Some(acc.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))))
        })
        .ok_or(PlotError::NoPoints)
}

/// Adds a relative margin; a degenerate range becomes one unit (or 10 %) wide.
fn widen((lo, hi): (f64, f64), margin: f64) -> (f64, f64) {
    if hi > lo {
        let m = margin * (hi - lo);
        (lo - m, hi + m)
    } else {
        let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - half, hi + half)
    }
}

fn checked_range((a, b): (f64, f64), axis: &str) -> Result<(f64, f64), PlotError> {
    if a.is_finite() && b.is_finite() && b > a {
        Ok((a, b))
    } else {
        Err(PlotError::Range {
            axis: axis.into(),
            from: a,
            to: b,
        })
    }
}

/// A colour for `u` in [0, 1] (clamped) for heat maps: dark blue through green to
/// yellow.
pub fn colour(u: f64) -> RGBColor {
    const STOPS: [(f64, [f64; 3]); 4] = [
        (0.0, [40.0, 20.0, 100.0]),
        (0.35, [30.0, 110.0, 160.0]),
        (0.7, [60.0, 180.0, 100.0]),
        (1.0, [250.0, 230.0, 40.0]),
    ];
    let u = u.clamp(0.0, 1.0);
    let k = STOPS
        .iter()
        .rposition(|s| s.0 <= u)
        .unwrap_or(0)
        .min(STOPS.len() - 2);
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let v = (u - a.0) / (b.0 - a.0);
    let mix = |i: usize| (a.1[i] + v * (b.1[i] - a.1[i])).round() as u8;
    RGBColor(mix(0), mix(1), mix(2))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine() -> Series {
        let xs: Vec<f64> = (0..200).map(|i| f64::from(i) * 0.01).collect();
        let ys = xs
            .iter()
            .map(|t| (2.0 * std::f64::consts::PI * t).sin() * 1e-3)
            .collect();
        Series::line("fuselage x", xs, ys)
    }

    #[test]
    fn time_history_renders_svg_with_labels_and_legend() {
        let svg = line_plot_svg(
            "Fuselage displacement",
            "time (s)",
            "displacement (m)",
            &[sine()],
            &PlotOptions::default(),
        )
        .unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        for text in [
            "Fuselage displacement",
            "time (s)",
            "displacement (m)",
            "fuselage x",
        ] {
            assert!(svg.contains(text), "missing {text}");
        }
        assert!(svg.contains("<polyline"));
    }

    #[test]
    fn log_spectrum_and_campbell_points_are_written_to_files() {
        let dir = tempfile::tempdir().unwrap();
        let f: Vec<f64> = (1..100).map(f64::from).collect();
        let amp: Vec<f64> = f
            .iter()
            .map(|x| 1.0 / (1.0 + (x - 28.3f64).powi(2)))
            .collect();
        let path = dir.path().join("plots/spectrum.svg");
        let log = PlotOptions {
            log_y: true,
            x_range: Some((0.0, 80.0)),
            ..PlotOptions::default()
        };
        let spec = Series::line("x", f.clone(), amp);
        line_plot(
            &path,
            "Spectrum",
            "frequency (Hz)",
            "amplitude (m)",
            &[spec],
            &log,
        )
        .unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("frequency (Hz)") && text.contains("amplitude (m)"));

        let modes = Series {
            name: "lag mode".to_string(),
            xs: vec![0.0, 50.0, 100.0, 150.0],
            ys: vec![5.0, 6.0, 8.0, 11.0],
            style: SeriesStyle::Points,
        };
        let one_p = Series {
            name: "1P".to_string(),
            xs: vec![0.0, 150.0],
            ys: vec![0.0, 150.0 / (2.0 * std::f64::consts::PI)],
            style: SeriesStyle::LinePoints,
        };
        let path = dir.path().join("campbell.svg");
        line_plot(
            &path,
            "Campbell",
            "rotor speed (rad/s)",
            "frequency (Hz)",
            &[modes, one_p],
            &PlotOptions::default(),
        )
        .unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("<circle") && text.contains("lag mode") && text.contains("1P"));
    }

    #[test]
    fn bad_input_is_an_error() {
        let o = PlotOptions::default();
        assert!(line_plot_svg("t", "x", "y", &[], &o).is_err());
        let bad = Series::line("a", vec![1.0, 2.0], vec![1.0]);
        assert!(
            line_plot_svg("t", "x", "y", &[bad], &o)
                .unwrap_err()
                .to_string()
                .contains("2 x values")
        );
        let negative = Series::line("a", vec![1.0, 2.0], vec![-1.0, 0.0]);
        let log = PlotOptions {
            log_y: true,
            ..PlotOptions::default()
        };
        assert!(line_plot_svg("t", "x", "y", &[negative], &log).is_err());
        let dir = tempfile::tempdir().unwrap();
        let jpg = dir.path().join("a.jpg");
        let e = line_plot(&jpg, "t", "x", "y", &[sine()], &o).unwrap_err();
        let text = e.to_string();
        assert!(text.contains("a.jpg") && text.contains("SVG or PNG"), "{e}");
        assert!(!jpg.exists());
    }
}
