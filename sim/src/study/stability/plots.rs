//! A map as an SVG heat map: one cell per point, coloured by its value (the largest
//! Floquet multiplier modulus from 0.95 to 1.05, or the line's amplitude over the 1P
//! line's from 0 to 2); grey where there is no value (no periodic orbit, no line).

use std::path::Path;

use plotters::prelude::*;

use super::map::{Measure, StabilityMap};
use crate::plot::colour;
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

/// Draws the heat map of `map` into `out/<name>.svg`.
pub fn heat_map(map: &StabilityMap, out: &Path) -> Result<Figure, String> {
    let file = format!("{}.svg", map.spec.name);
    let (lo, hi, legend_title) = range(map);
    let (xs, ys) = (&map.spec.x.values, &map.spec.y.values);
    let (hx, hy) = (half_step(xs), half_step(ys));
    let x_range = xs[0] - hx..xs[xs.len() - 1] + hx;
    let y_range = ys[0] - hy..ys[ys.len() - 1] + hy;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 640)).into_drawing_area();
        let draw_err = |e: DrawingAreaErrorKind<_>| format!("{file}: {e}");
        root.fill(&WHITE).map_err(draw_err)?;
        let (plot, legend) = root.split_horizontally(700);
        let mut chart = ChartBuilder::on(&plot)
            .caption(&map.spec.title, ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x_range, y_range)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc(&map.spec.x.parameter)
            .y_desc(&map.spec.y.parameter)
            .disable_mesh()
            .draw()
            .map_err(draw_err)?;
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
        chart.draw_series(cells).map_err(draw_err)?;
        legend
            .draw(&Text::new(legend_title, (6, 20), ("sans-serif", 14)))
            .map_err(draw_err)?;
        for k in 0..=5 {
            let v = lo + (hi - lo) * k as f64 / 5.0;
            let y = 560 - k * 90;
            legend
                .draw(&Rectangle::new(
                    [(10, y - 30), (40, y + 30)],
                    colour(k as f64 / 5.0).filled(),
                ))
                .map_err(draw_err)?;
            legend
                .draw(&Text::new(
                    format!("{v:.2}"),
                    (46, y - 6),
                    ("sans-serif", 14),
                ))
                .map_err(draw_err)?;
        }
        root.present().map_err(draw_err)?;
    }
    crate::io::write_atomic(out.join(&file), svg.as_bytes())
        .map_err(|e| format!("cannot write {file}: {e}"))?;
    Ok(Figure {
        caption: format!("{}: {} (grey: no value)", map.spec.name, map.spec.title),
        file,
    })
}
