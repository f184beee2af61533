//! Charts made with plotters: time histories, spectra (optionally on a logarithmic
//! amplitude axis) and Campbell diagrams (points and lines), written atomically as SVG or
//! PNG ([`picture`]).

pub mod picture;

use std::fmt;
use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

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
    /// Picture size in pixels.
    pub size: (u32, u32),
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self {
            log_y: false,
            x_range: None,
            y_range: None,
            size: (900, 500),
        }
    }
}

/// Why a chart could not be made.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlotError(pub String);

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PlotError {}

/// A line chart: what [`line_plot`] draws, as a [`Drawing`] for either format.
struct LineChart<'a> {
    labels: Labels<'a>,
    series: &'a [Series],
    data: Vec<Vec<(f64, f64)>>,
    opts: &'a PlotOptions,
}

impl<'a> LineChart<'a> {
    fn new(
        labels: Labels<'a>,
        series: &'a [Series],
        opts: &'a PlotOptions,
    ) -> Result<Self, PlotError> {
        let data = visible_points(series, opts)?;
        Ok(Self {
            labels,
            series,
            data,
            opts,
        })
    }
}

impl Drawing for LineChart<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (opts, data) = (self.opts, &self.data);
        let (x0, x1) = match opts.x_range {
            Some(r) => checked_range(r, "x")?,
            None => widen(bounds(data.iter().flatten().map(|p| p.0))?, 0.0),
        };
        let ys = data.iter().flatten().map(|p| p.1);
        if opts.log_y {
            let (y0, y1) = match opts.y_range {
                Some(r) => checked_range(r, "y")?,
                None => {
                    let (lo, hi) = bounds(ys)?;
                    if hi > lo {
                        (lo / 2.0, hi * 2.0)
                    } else {
                        (lo / 10.0, hi * 10.0)
                    }
                }
            };
            draw(
                root,
                &self.labels,
                self.series,
                data,
                x0..x1,
                (y0..y1).log_scale(),
            )
        } else {
            let (y0, y1) = match opts.y_range {
                Some(r) => checked_range(r, "y")?,
                None => widen(bounds(ys)?, 0.05),
            };
            draw(root, &self.labels, self.series, data, x0..x1, y0..y1)
        }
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
    let labels = Labels {
        title,
        x_label,
        y_label,
    };
    render(&LineChart::new(labels, series, opts)?, opts.size, format)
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
    String::from_utf8(bytes).map_err(|e| PlotError(format!("SVG text is not UTF-8: {e}")))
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
    let labels = Labels {
        title,
        x_label,
        y_label,
    };
    write_picture(path, &LineChart::new(labels, series, opts)?, opts.size)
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
    ) -> Result<(), String> {
        line_plot(self.dir.join(file), title, x_label, y_label, series, opts)
            .map_err(|e| format!("{file}: {e}"))
    }

    /// Writes `drawing` into the file `file` of the folder, the error naming the file.
    pub fn write(
        &self,
        file: &str,
        drawing: &impl Drawing,
        size: (u32, u32),
    ) -> Result<(), String> {
        write_picture(self.dir.join(file), drawing, size).map_err(|e| format!("{file}: {e}"))
    }
}

struct Labels<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
}

/// The finite points of each series inside the shown x range (and positive, on a log
/// axis).
fn visible_points(
    series: &[Series],
    opts: &PlotOptions,
) -> Result<Vec<Vec<(f64, f64)>>, PlotError> {
    if series.is_empty() {
        return Err(PlotError("no series to plot".to_string()));
    }
    let data: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|s| {
            if s.xs.len() != s.ys.len() {
                return Err(PlotError(format!(
                    "series `{}` has {} x values and {} y values",
                    s.name,
                    s.xs.len(),
                    s.ys.len()
                )));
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
        return Err(PlotError("no plottable points".to_string()));
    }
    Ok(data)
}

fn bounds(values: impl Iterator<Item = f64>) -> Result<(f64, f64), PlotError> {
    values
        .fold(None, |acc: Option<(f64, f64)>, v| {
            Some(acc.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))))
        })
        .ok_or_else(|| PlotError("no plottable points".to_string()))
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
        Err(PlotError(format!("invalid {axis} range [{a}, {b}]")))
    }
}

fn draw_error(e: impl std::error::Error) -> PlotError {
    PlotError(format!("drawing failed: {e}"))
}

/// A tick label with at most six significant digits and no float noise
/// (`1e-5`, not `9.999999999999999e-6`).
fn tick_label(v: &f64) -> String {
    let rounded: f64 = format!("{v:.5e}").parse().unwrap_or(*v);
    let text = format!("{rounded:?}");
    text.strip_suffix(".0").map(str::to_string).unwrap_or(text)
}

fn draw<DB, Y>(
    root: &DrawingArea<DB, Shift>,
    labels: &Labels<'_>,
    series: &[Series],
    data: &[Vec<(f64, f64)>],
    x: std::ops::Range<f64>,
    y: Y,
) -> Result<(), PlotError>
where
    DB: DrawingBackend,
    Y: AsRangedCoord<Value = f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(root)
        .caption(labels.title, (picture::FONT_FAMILY, 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(x, y)
        .map_err(draw_error)?;
    chart
        .configure_mesh()
        .x_desc(labels.x_label)
        .y_desc(labels.y_label)
        .light_line_style(WHITE.mix(0.0))
        .label_style((picture::FONT_FAMILY, 13))
        .axis_desc_style((picture::FONT_FAMILY, 15))
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .draw()
        .map_err(draw_error)?;
    for (i, (s, points)) in series.iter().zip(data).enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let style = ShapeStyle::from(&color).stroke_width(2);
        let legend =
            move |(px, py): (i32, i32)| PathElement::new(vec![(px, py), (px + 20, py)], style);
        if matches!(s.style, SeriesStyle::Line | SeriesStyle::LinePoints) {
            let drawn = chart
                .draw_series(LineSeries::new(points.iter().copied(), style))
                .map_err(draw_error)?;
            drawn.label(s.name.clone()).legend(legend);
        }
        if matches!(s.style, SeriesStyle::Points | SeriesStyle::LinePoints) {
            let marker = ShapeStyle::from(&color).filled();
            let drawn = chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 3, marker)))
                .map_err(draw_error)?;
            if s.style == SeriesStyle::Points {
                drawn
                    .label(s.name.clone())
                    .legend(move |(px, py)| Circle::new((px + 10, py), 3, marker));
            }
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((picture::FONT_FAMILY, 14))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(draw_error)?;
    Ok(())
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
    fn tick_labels_have_no_float_noise() {
        assert_eq!(tick_label(&9.999999999999999e-6), "1e-5");
        assert_eq!(tick_label(&0.30000000000000004), "0.3");
        assert_eq!(tick_label(&20.0), "20");
        assert_eq!(tick_label(&-0.0008), "-0.0008");
    }

    #[test]
    fn bad_input_is_an_error() {
        let o = PlotOptions::default();
        assert!(line_plot_svg("t", "x", "y", &[], &o).is_err());
        let bad = Series::line("a", vec![1.0, 2.0], vec![1.0]);
        assert!(
            line_plot_svg("t", "x", "y", &[bad], &o)
                .unwrap_err()
                .0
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
        assert!(e.0.contains("a.jpg") && e.0.contains("SVG or PNG"), "{e}");
        assert!(!jpg.exists());
    }
}
