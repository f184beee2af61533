//! A map as a heat map (SVG or PNG): one cell per point, coloured by its value (the largest
//! Floquet multiplier modulus from 0.95 to 1.05, or the line's amplitude over the 1P
//! line's from 0 to 2); grey where there is no value (no periodic orbit, no line).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::map::{Measure, StabilityMap};
use crate::plot::picture::FONT_FAMILY;
use crate::plot::{Drawing, PictureDir, PlotError, colour};
use crate::study::isolation::plots::Figure;

/// The colour range of a map's values and the legend's title.
fn range(map: &StabilityMap) -> (f64, f64, &'static str) {
    match map.spec.measure {
        Measure::Stability => (0.95, 1.05, "max |μ|"),
        Measure::Line { .. } => (0.0, 2.0, "line / 1P"),
    }
}

/// Half the spacing of a grid axis (the half-width of a cell), 1 for a single value.
fn half_step(values: &[f64]) -> f64 {
    if values.len() < 2 {
        1.0
    } else {
        (values[values.len() - 1] - values[0]) / (values.len() - 1) as f64 / 2.0
    }
}

/// Draws the heat map of `map` into `out/<name>.svg` (or `.png`).
pub fn heat_map(map: &StabilityMap, out: &PictureDir) -> Result<Figure, String> {
    let file = out.file(&map.spec.name);
    out.write(&file, &MapHeatMap(map), (820, 640))?;
    Ok(Figure {
        caption: format!("{}: {} (grey: no value)", map.spec.name, map.spec.title),
        file,
    })
}

/// A map's heat map with its colour legend.
struct MapHeatMap<'a>(&'a StabilityMap);

impl Drawing for MapHeatMap<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let map = self.0;
        let (lo, hi, legend_title) = range(map);
        let (xs, ys) = (&map.spec.x.values, &map.spec.y.values);
        let (hx, hy) = (half_step(xs), half_step(ys));
        let x_range = xs[0] - hx..xs[xs.len() - 1] + hx;
        let y_range = ys[0] - hy..ys[ys.len() - 1] + hy;
        let (plot, legend) = root.split_horizontally(700);
        let mut chart = ChartBuilder::on(&plot)
            .caption(&map.spec.title, (FONT_FAMILY, 15))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x_range, y_range)?;
        chart
            .configure_mesh()
            .x_desc(&map.spec.x.parameter)
            .y_desc(&map.spec.y.parameter)
            .disable_mesh()
            .draw()?;
        let cells = (0..ys.len()).flat_map(|j| {
            (0..xs.len()).map(move |i| {
                let fill = match map.at(i, j).and_then(|p| p.value) {
                    Some(v) => colour((v - lo) / (hi - lo)),
                    None => RGBColor(200, 200, 200),
                };
                Rectangle::new(
                    [(xs[i] - hx, ys[j] - hy), (xs[i] + hx, ys[j] + hy)],
                    fill.filled(),
                )
            })
        });
        chart.draw_series(cells)?;
        legend.draw(&Text::new(legend_title, (6, 20), (FONT_FAMILY, 14)))?;
        for k in 0..=5 {
            let v = lo + (hi - lo) * k as f64 / 5.0;
            let y = 560 - k * 90;
            legend.draw(&Rectangle::new(
                [(10, y - 30), (40, y + 30)],
                colour(k as f64 / 5.0).filled(),
            ))?;
            legend.draw(&Text::new(
                format!("{v:.2}"),
                (46, y - 6),
                (FONT_FAMILY, 14),
            ))?;
        }
        Ok(())
    }
}
