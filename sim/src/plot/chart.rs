//! The line chart: one panel, or a panel and a zoomed panel of a window of it, with the
//! legend in a column of its own right of the panels, so that it never covers data.

use plotters::coord::Shift;
use plotters::coord::combinators::IntoLogRange;
use plotters::coord::ranged1d::{AsRangedCoord, BoldPoints, Ranged, ValueFormatter};
use plotters::prelude::*;
use plotters::style::TextStyle;

use super::axis::TickFormat;
use super::picture::FONT_FAMILY;
use super::{Floor, PlotError, PlotOptions, Series, SeriesStyle};

/// The colours of the series, in order: dark enough to stand out on white (a contrast
/// ratio of at least 3, tested), and told apart by hue.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 90, 181),
    RGBColor(213, 94, 0),
    RGBColor(0, 128, 0),
    RGBColor(117, 56, 158),
    RGBColor(0, 0, 0),
    RGBColor(170, 0, 120),
    RGBColor(0, 128, 128),
    RGBColor(140, 80, 20),
];

/// The colour of series `i`.
pub fn series_colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// The shade of the numerical floor's band and of a zoomed window.
const SHADE: RGBColor = RGBColor(225, 225, 225);

/// The size of the legend's text.
const LEGEND_FONT: u32 = 14;

/// The texts of a chart.
pub struct Labels<'a> {
    /// Title above the panels.
    pub title: &'a str,
    /// The x axis (with its unit).
    pub x_label: &'a str,
    /// The y axis (with its unit).
    pub y_label: &'a str,
}

/// The x and y ranges one panel shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Shown x range.
    pub x: (f64, f64),
    /// Shown y range.
    pub y: (f64, f64),
}

/// What one panel draws.
struct Panel {
    view: View,
    caption: Option<String>,
    /// A window of x to shade (the zoomed one).
    shade_x: Option<(f64, f64)>,
}

/// The chart to draw: labels, series, their visible points, the views.
pub struct LineChart<'a> {
    /// Title and axis labels.
    pub labels: Labels<'a>,
    /// The series.
    pub series: &'a [Series],
    /// Each series' finite points.
    pub data: Vec<Vec<(f64, f64)>>,
    /// Settings.
    pub opts: &'a PlotOptions,
    /// The main panel's view.
    pub main: View,
    /// The zoomed window's view, if any.
    pub zoom: Option<View>,
}

/// The width the legend column takes for `names`, from their text widths.
pub fn legend_width(names: &[String], text_width: impl Fn(&str) -> u32) -> u32 {
    let widest = names.iter().map(|n| text_width(n)).max().unwrap_or(0);
    widest + 52
}

impl LineChart<'_> {
    /// The picture's size: the options' size, 70 % higher with a zoomed panel.
    pub fn size(&self) -> (u32, u32) {
        let (w, h) = self.opts.size;
        match self.zoom {
            Some(_) => (w, h.saturating_mul(17) / 10),
            None => (w, h),
        }
    }

    /// The legend's entries: each series, then the floor.
    fn legend_names(&self) -> Vec<String> {
        let mut names: Vec<String> = self.series.iter().map(|s| s.name.clone()).collect();
        if let Some(f) = &self.opts.floor {
            names.push(f.label.clone());
        }
        names
    }

    /// Draws the whole chart on `root`.
    pub fn draw_on<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), PlotError> {
        let area = if self.labels.title.is_empty() {
            root.clone()
        } else {
            root.titled(self.labels.title, (FONT_FAMILY, 22))?
        };
        let names = self.legend_names();
        let text_width = |t: &str| {
            area.estimate_text_size(t, &TextStyle::from((FONT_FAMILY, LEGEND_FONT).into_font()))
                .map_or(8 * t.len() as u32, |s| s.0)
        };
        let (w, _) = area.dim_in_pixel();
        let legend_w = legend_width(&names, text_width).min(w / 2);
        let (plots, legend) = area.split_horizontally(w - legend_w);
        let main = Panel {
            view: self.main,
            caption: None,
            shade_x: self.zoom.map(|z| z.x),
        };
        match self.zoom {
            None => self.panel(&plots, &main)?,
            Some(z) => {
                let (_, h) = plots.dim_in_pixel();
                let (top, bottom) = plots.split_vertically(h * 55 / 100);
                self.panel(&top, &main)?;
                let zoom = Panel {
                    view: z,
                    caption: Some(format!(
                        "zoom: the shaded window, {} from {} to {}",
                        self.labels.x_label,
                        super::axis::significant(z.x.0, 4),
                        super::axis::significant(z.x.1, 4)
                    )),
                    shade_x: None,
                };
                self.panel(&bottom, &zoom)?;
            }
        }
        self.legend(&legend, &names)
    }

    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        panel: &Panel,
    ) -> Result<(), PlotError> {
        let (x0, x1) = panel.view.x;
        let (y0, y1) = panel.view.y;
        if self.opts.log_y {
            self.draw_panel(area, panel, x0..x1, (y0..y1).log_scale(), TickFormat::Log)
        } else {
            self.draw_panel(area, panel, x0..x1, y0..y1, TickFormat::linear(y0, y1))
        }
    }

    fn draw_panel<DB, Y>(
        &self,
        area: &DrawingArea<DB, Shift>,
        panel: &Panel,
        x: std::ops::Range<f64>,
        y: Y,
        y_format: TickFormat,
    ) -> Result<(), PlotError>
    where
        DB: DrawingBackend,
        Y: AsRangedCoord<Value = f64>,
        Y::CoordDescType: ValueFormatter<f64>,
    {
        let x_format = TickFormat::linear(x.start, x.end);
        let y: Y::CoordDescType = y.into();
        let tick_font = TextStyle::from((FONT_FAMILY, 13).into_font());
        let widest = y
            .key_points(BoldPoints(11))
            .into_iter()
            .map(|v| {
                area.estimate_text_size(&y_format.label(v), &tick_font)
                    .map_or(60, |s| s.0)
            })
            .max()
            .unwrap_or(40);
        let mut builder = ChartBuilder::on(area);
        if let Some(c) = &panel.caption {
            builder.caption(c, (FONT_FAMILY, 14));
        }
        let mut chart = builder
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(y_label_area(widest))
            .build_cartesian_2d(x, y)?;
        let x_ticks = |v: &f64| x_format.label(*v);
        let y_ticks = |v: &f64| y_format.label(*v);
        chart
            .configure_mesh()
            .x_desc(self.labels.x_label)
            .y_desc(self.labels.y_label)
            .light_line_style(WHITE.mix(0.0))
            .bold_line_style(BLACK.mix(0.12))
            .label_style(tick_font.clone())
            .axis_desc_style((FONT_FAMILY, 15))
            .x_label_formatter(&x_ticks)
            .y_label_formatter(&y_ticks)
            .draw()?;
        let (vy0, vy1) = panel.view.y;
        if let Some((a, b)) = panel.shade_x {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(a, vy0), (b, vy1)],
                SHADE.filled(),
            )))?;
        }
        if let Some(Floor { value, .. }) = self.opts.floor {
            let (vx0, vx1) = panel.view.x;
            if value > vy0 {
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(vx0, vy0), (vx1, value.min(vy1))],
                    SHADE.filled(),
                )))?;
            }
            chart.draw_series(LineSeries::new(
                [(vx0, value), (vx1, value)],
                ShapeStyle::from(&RGBColor(110, 110, 110)).stroke_width(1),
            ))?;
        }
        let (vx0, vx1) = panel.view.x;
        // Lines first, then the markers over every line.
        for (i, (s, points)) in self.series.iter().zip(&self.data).enumerate() {
            if matches!(s.style, SeriesStyle::Line | SeriesStyle::LinePoints) {
                let inside = points.iter().copied().filter(|p| p.0 >= vx0 && p.0 <= vx1);
                let style =
                    ShapeStyle::from(&series_colour(i)).stroke_width(line_width(points.len()));
                chart.draw_series(LineSeries::new(inside, style))?;
            }
        }
        for (i, (s, points)) in self.series.iter().zip(&self.data).enumerate() {
            if matches!(s.style, SeriesStyle::Points | SeriesStyle::LinePoints) {
                let inside = points.iter().copied().filter(|p| p.0 >= vx0 && p.0 <= vx1);
                let marker = ShapeStyle::from(&series_colour(i)).filled();
                chart.draw_series(inside.map(|p| Circle::new(p, 3, marker)))?;
            }
        }
        Ok(())
    }

    /// The legend column: a line or marker sample and the name of each series, then the
    /// floor's band.
    fn legend<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        names: &[String],
    ) -> Result<(), PlotError> {
        let (w, _) = area.dim_in_pixel();
        let row = 22i32;
        let top = 20i32;
        let bottom = top + row * names.len() as i32 + 6;
        area.draw(&Rectangle::new(
            [(2, top - 8), (w as i32 - 6, bottom)],
            ShapeStyle::from(&BLACK.mix(0.5)).stroke_width(1),
        ))?;
        for (k, name) in names.iter().enumerate() {
            let y = top + 6 + row * k as i32;
            let (sx, tx) = (10, 42);
            match self.series.get(k) {
                Some(s) => {
                    let colour = series_colour(k);
                    if s.style != SeriesStyle::Points {
                        area.draw(&PathElement::new(
                            vec![(sx, y), (sx + 24, y)],
                            ShapeStyle::from(&colour).stroke_width(3),
                        ))?;
                    }
                    if s.style != SeriesStyle::Line {
                        area.draw(&Circle::new((sx + 12, y), 4, colour.filled()))?;
                    }
                }
                None => {
                    area.draw(&Rectangle::new(
                        [(sx, y - 6), (sx + 24, y + 6)],
                        SHADE.filled(),
                    ))?;
                    area.draw(&PathElement::new(
                        vec![(sx, y - 6), (sx + 24, y - 6)],
                        ShapeStyle::from(&RGBColor(110, 110, 110)).stroke_width(1),
                    ))?;
                }
            }
            area.draw(&Text::new(
                name.as_str(),
                (tx, y - 8),
                (FONT_FAMILY, LEGEND_FONT).into_font(),
            ))?;
        }
        Ok(())
    }
}

/// The width of the y axis's label area for tick labels `widest` pixels wide: the
/// labels, the tick marks, a gap, and the rotated axis title beside them.
pub fn y_label_area(widest: u32) -> u32 {
    widest + 5 + 12 + 18 + 8
}

/// A line's width: 2 pixels, 1 for a series so dense (more than 1500 points) that a
/// wider line fills the panel.
fn line_width(points: usize) -> u32 {
    if points > 1500 { 1 } else { 2 }
}

/// The y range of `data` within the x window `(a, b)`, widened by 5 % (or by a factor of
/// 2 on a log axis); `None` when no point lies in it.
pub fn y_range_within(
    data: &[Vec<(f64, f64)>],
    (a, b): (f64, f64),
    log: bool,
) -> Option<(f64, f64)> {
    let (lo, hi) = data
        .iter()
        .flatten()
        .filter(|p| p.0 >= a && p.0 <= b)
        .fold(None, |acc: Option<(f64, f64)>, p| {
            Some(acc.map_or((p.1, p.1), |(lo, hi)| (lo.min(p.1), hi.max(p.1))))
        })?;
    Some(if log {
        if hi > lo {
            (lo / 2.0, hi * 2.0)
        } else {
            (lo / 10.0, hi * 10.0)
        }
    } else {
        super::widen((lo, hi), 0.05)
    })
}

/// The window a long history is zoomed on: the last eight periods of the oscillation
/// of its liveliest series (the largest RMS about a running mean), when the panel shows
/// more than 60 of them (then a line of it is a solid band at any picture width); `None`
/// for a shorter one.
pub fn auto_zoom(data: &[Vec<(f64, f64)>], (x0, x1): (f64, f64)) -> Option<(f64, f64)> {
    let mut best: Option<Oscillation> = None;
    for points in data {
        if let Some(o) = oscillation(points)
            && best.is_none_or(|b| o.rms > b.rms)
        {
            best = Some(o);
        }
    }
    let period = best?.period;
    if (x1 - x0) / period <= 60.0 {
        return None;
    }
    Some((x1 - 8.0 * period, x1))
}

/// A series' oscillation about its running mean.
#[derive(Debug, Clone, Copy)]
struct Oscillation {
    /// The mean period: twice the span over the sign changes.
    period: f64,
    /// The RMS of the difference from the running mean.
    rms: f64,
}

/// The oscillation of `points` about a running mean over a twentieth of the record
/// (which follows a slow drift but not the oscillation), from prefix sums.
fn oscillation(points: &[(f64, f64)]) -> Option<Oscillation> {
    let n = points.len();
    let half = (n / 40).max(8);
    if n < 2 * half + 2 {
        return None;
    }
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0f64);
    for p in points {
        prefix.push(prefix[prefix.len() - 1] + p.1);
    }
    let (mut crossings, mut last, mut sum2, mut count) = (0usize, 0.0f64, 0.0f64, 0usize);
    for k in half..n - half {
        let mean = (prefix[k + half + 1] - prefix[k - half]) / (2 * half + 1) as f64;
        let d = points[k].1 - mean;
        sum2 += d * d;
        count += 1;
        if d != 0.0 {
            if last != 0.0 && d.signum() != last.signum() {
                crossings += 1;
            }
            last = d;
        }
    }
    let span = points[n - half - 1].0 - points[half].0;
    (span > 0.0 && crossings > 0).then(|| Oscillation {
        period: 2.0 * span / crossings as f64,
        rms: (sum2 / count as f64).sqrt(),
    })
}

#[cfg(test)]
pub(super) mod tests;
