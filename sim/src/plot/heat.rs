//! Heat maps of values on a grid: one cell per grid point, its tick at the cell's centre,
//! axis titles with units, a colour bar whose title carries the value's unit, and a
//! legend entry for the cells that have no value.

use plotters::coord::Shift;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::TextStyle;

use super::axis::{TickFormat, significant};
use super::picture::FONT_FAMILY;
use super::{Drawing, PlotError, colour};

/// The colour of a cell without a value.
pub const MISSING: RGBColor = RGBColor(200, 200, 200);

/// How values map to colours.
#[derive(Debug, Clone, PartialEq)]
pub struct ColourScale {
    /// The value of the scale's first colour.
    pub lo: f64,
    /// The value of its last colour.
    pub hi: f64,
    /// A logarithmic scale (both ends > 0).
    pub log: bool,
    /// The colour bar's title, with the value's unit.
    pub title: String,
}

impl ColourScale {
    /// Where `v` lies on the scale, 0 to 1 (clamped by [`colour`]).
    pub fn position(&self, v: f64) -> f64 {
        if self.log {
            (v / self.lo).ln() / (self.hi / self.lo).ln()
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    /// The value at position `u` (0 to 1).
    pub fn value(&self, u: f64) -> f64 {
        if self.log {
            self.lo * (self.hi / self.lo).powf(u)
        } else {
            self.lo + u * (self.hi - self.lo)
        }
    }
}

/// A heat map over a regular grid.
pub struct HeatMap<'a> {
    /// The title.
    pub title: &'a str,
    /// The x axis's title, with its unit.
    pub x_label: String,
    /// The y axis's title, with its unit.
    pub y_label: String,
    /// The grid's x values (cell centres, increasing, evenly spaced).
    pub xs: &'a [f64],
    /// The grid's y values.
    pub ys: &'a [f64],
    /// The value at (x index, y index), if any.
    pub value: &'a dyn Fn(usize, usize) -> Option<f64>,
    /// The colours.
    pub scale: ColourScale,
    /// What a grey cell means (e.g. `no periodic orbit`); empty: every cell has a value
    /// (no legend entry).
    pub missing: &'a str,
}

/// Half the spacing of a grid axis (half a cell), 1 for a single value.
pub fn half_step(values: &[f64]) -> f64 {
    if values.len() < 2 {
        1.0
    } else {
        (values[values.len() - 1] - values[0]) / (values.len() - 1) as f64 / 2.0
    }
}

/// The ticks of a grid axis: every cell centre, or every k-th one (first and last
/// included where the step allows) when there are more than 11.
pub fn cell_ticks(values: &[f64]) -> Vec<f64> {
    let step = values.len().div_ceil(11).max(1);
    values.iter().copied().step_by(step).collect()
}

/// A continuous axis whose ticks are given: the cell centres.
struct GridAxis {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

impl GridAxis {
    fn new(range: std::ops::Range<f64>, ticks: Vec<f64>) -> Self {
        Self {
            inner: range.into(),
            ticks,
        }
    }
}

impl Ranged for GridAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<H: KeyPointHint>(&self, _hint: H) -> Vec<f64> {
        self.ticks.clone()
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

/// The width of the colour bar column.
const BAR_COLUMN: u32 = 150;

impl Drawing for HeatMap<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let (xs, ys) = (self.xs, self.ys);
        if xs.is_empty() || ys.is_empty() {
            return Err(PlotError::EmptyGrid);
        }
        let (hx, hy) = (half_step(xs), half_step(ys));
        let x_range = GridAxis::new(xs[0] - hx..xs[xs.len() - 1] + hx, cell_ticks(xs));
        let y_range = GridAxis::new(ys[0] - hy..ys[ys.len() - 1] + hy, cell_ticks(ys));
        let (x_format, y_format) = (
            TickFormat::linear(xs[0], xs[xs.len() - 1] + 2.0 * hx),
            TickFormat::linear(ys[0], ys[ys.len() - 1] + 2.0 * hy),
        );
        let (w, _) = root.dim_in_pixel();
        let (plot, bar) = root.split_horizontally(w.saturating_sub(BAR_COLUMN));
        let tick_font = TextStyle::from((FONT_FAMILY, 13).into_font());
        let widest = cell_ticks(ys)
            .iter()
            .map(|&v| {
                plot.estimate_text_size(&y_format.label(v), &tick_font)
                    .map_or(60, |s| s.0)
            })
            .max()
            .unwrap_or(40);
        let mut chart = ChartBuilder::on(&plot)
            .caption(self.title, (FONT_FAMILY, 15))
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(super::chart::y_label_area(widest))
            .build_cartesian_2d(x_range, y_range)?;
        let x_ticks = |v: &f64| x_format.label(*v);
        let y_ticks = |v: &f64| y_format.label(*v);
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .disable_mesh()
            .label_style(tick_font)
            .axis_desc_style((FONT_FAMILY, 15))
            .x_label_formatter(&x_ticks)
            .y_label_formatter(&y_ticks)
            .draw()?;
        let cells = (0..ys.len()).flat_map(|j| {
            (0..xs.len()).map(move |i| {
                let fill = match (self.value)(i, j) {
                    Some(v) => colour(self.scale.position(v)),
                    None => MISSING,
                };
                Rectangle::new(
                    [(xs[i] - hx, ys[j] - hy), (xs[i] + hx, ys[j] + hy)],
                    fill.filled(),
                )
            })
        });
        chart.draw_series(cells)?;
        self.colour_bar(&bar)
    }
}

impl HeatMap<'_> {
    /// The colour bar: a gradient with six labelled ticks, its title above, and a grey
    /// swatch for the cells without a value below.
    fn colour_bar<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
    ) -> Result<(), PlotError> {
        let (_, h) = area.dim_in_pixel();
        let font = (FONT_FAMILY, 13).into_font();
        let (top, bottom) = (60i32, h as i32 - 110);
        let (x0, x1) = (12i32, 36i32);
        for (k, line) in wrap(&self.scale.title, 18).iter().enumerate() {
            area.draw(&Text::new(
                line.clone(),
                (6, 14 + 16 * k as i32),
                font.clone(),
            ))?;
        }
        let span = (bottom - top).max(1);
        // One pixel row each (a rectangle from y to y has no height in SVG).
        for y in top..bottom {
            let u = f64::from(bottom - y) / f64::from(span);
            area.draw(&Rectangle::new([(x0, y), (x1, y + 1)], colour(u).filled()))?;
        }
        area.draw(&Rectangle::new(
            [(x0, top), (x1, bottom)],
            ShapeStyle::from(&BLACK).stroke_width(1),
        ))?;
        for k in 0..=5 {
            let u = f64::from(k) / 5.0;
            let y = bottom - (u * f64::from(span)).round() as i32;
            area.draw(&PathElement::new(vec![(x1, y), (x1 + 5, y)], BLACK))?;
            let label = significant(self.scale.value(u), 3);
            area.draw(&Text::new(label, (x1 + 9, y - 7), font.clone()))?;
        }
        if self.missing.is_empty() {
            return Ok(());
        }
        let y = bottom + 30;
        area.draw(&Rectangle::new([(x0, y), (x1, y + 20)], MISSING.filled()))?;
        area.draw(&Rectangle::new(
            [(x0, y), (x1, y + 20)],
            ShapeStyle::from(&BLACK).stroke_width(1),
        ))?;
        for (k, line) in wrap(self.missing, 12).iter().enumerate() {
            area.draw(&Text::new(
                line.clone(),
                (x1 + 9, y + 2 + 16 * k as i32),
                font.clone(),
            ))?;
        }
        Ok(())
    }
}

/// `text` broken into lines of at most about `width` characters, at spaces.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        match lines.last_mut() {
            Some(l) if l.chars().count() + 1 + word.chars().count() <= width => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_fall_on_cell_centres() {
        let xs: Vec<f64> = (0..9).map(|i| 0.01 + 0.005 * f64::from(i)).collect();
        assert_eq!(cell_ticks(&xs), xs);
        let many: Vec<f64> = (0..41).map(f64::from).collect();
        let ticks = cell_ticks(&many);
        assert!(ticks.len() <= 11 && ticks.len() >= 6, "{ticks:?}");
        assert!(ticks.iter().all(|t| many.contains(t)));
    }

    #[test]
    fn the_svg_has_units_a_colour_bar_title_and_the_missing_entry() {
        let xs = [0.02, 0.03, 0.04];
        let ys = [0.1, 0.2];
        let value = |i: usize, j: usize| (i + j != 3).then_some(0.5 + 0.1 * i as f64);
        let map = HeatMap {
            title: "map",
            x_label: "Ixx_f (kg m^2)".into(),
            y_label: "Mb2 (kg)".into(),
            xs: &xs,
            ys: &ys,
            value: &value,
            scale: ColourScale {
                lo: 0.95,
                hi: 1.05,
                log: false,
                title: "largest |multiplier| (1)".into(),
            },
            missing: "no periodic orbit",
        };
        let svg = crate::plot::render(&map, (820, 640), crate::plot::ImageFormat::Svg).unwrap();
        let svg = String::from_utf8(svg).unwrap();
        let texts = crate::plot::chart::tests::texts(&svg);
        for text in [
            "Ixx_f (kg m^2)",
            "Mb2 (kg)",
            "largest",
            "|multiplier| (1)",
            "no periodic",
            "0.03",
            "0.2",
        ] {
            assert!(texts.iter().any(|t| t == text), "missing {text}: {texts:?}");
        }
        let grey = format!("#{:02X}{:02X}{:02X}", MISSING.0, MISSING.1, MISSING.2);
        // One grey cell and the legend's swatch.
        assert_eq!(svg.matches(&grey).count(), 2, "{grey}");
        // The colour bar is drawn: rows of the gradient with a height, its two ends'
        // colours among them.
        assert!(!svg.contains("height=\"0\""), "a rectangle without height");
        for u in [0.0, 1.0 - 1.0 / 470.0] {
            let c = colour(u);
            let fill = format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2);
            assert!(svg.contains(&fill), "no {fill} (u = {u}) in the colour bar");
        }
    }
}
