//! A map as a heat map (SVG or PNG): one cell per point, coloured by its value (the largest
//! Floquet multiplier modulus from 0.95 to 1.05, or the line's amplitude over the 1P
//! line's from 0 to 2); grey where there is no value (no periodic orbit, no line), said
//! in the colour bar's legend. The axes carry the parameters' SI units, from the model.

use super::map::{Measure, StabilityMap};
use crate::plot::PictureDir;
use crate::plot::heat::{ColourScale, HeatMap};
use crate::plot::units::{si_unit, with_unit};
use crate::study::StudyError;
use crate::study::isolation::plots::Figure;

/// The colour scale of a map's values, and what a grey cell means.
fn scale(map: &StabilityMap) -> (ColourScale, &'static str) {
    match map.spec.measure {
        Measure::Stability => (
            ColourScale {
                lo: 0.95,
                hi: 1.05,
                log: false,
                title: "largest Floquet multiplier |μ| (dimensionless)".into(),
            },
            "no periodic orbit, or the run failed",
        ),
        Measure::Line { .. } => (
            ColourScale {
                lo: 0.0,
                hi: 2.0,
                log: false,
                title: "line amplitude / 1P amplitude (ratio)".into(),
            },
            "no line in the band, no orbit, or the run failed",
        ),
    }
}

/// The SI unit of parameter `name` of the map's model, if the model file gives it one.
fn parameter_unit(map: &StabilityMap, name: &str) -> Option<String> {
    let text = crate::study::builtin::model_text(&map.model).ok()?;
    let model = modeldsl::compile(&text, &map.model.display().to_string()).ok()?;
    let p = model.param_index(name)?;
    model.params[p].unit.as_deref().and_then(si_unit)
}

/// The axis title of a grid axis: the parameter with its unit.
fn axis_label(map: &StabilityMap, name: &str) -> String {
    with_unit(name, parameter_unit(map, name).as_deref())
}

/// Draws the heat map of `map` into `out/<name>.svg` (or `.png`).
pub fn heat_map(map: &StabilityMap, out: &PictureDir) -> Result<Figure, StudyError> {
    let file = out.file(&map.spec.name);
    let (scale, missing) = scale(map);
    let value = |i: usize, j: usize| map.at(i, j).and_then(|p| p.value);
    let drawing = HeatMap {
        title: &map.spec.title,
        x_label: axis_label(map, &map.spec.x.parameter),
        y_label: axis_label(map, &map.spec.y.parameter),
        xs: &map.spec.x.values,
        ys: &map.spec.y.values,
        value: &value,
        scale,
        missing,
    };
    out.write(&file, &drawing, (820, 640))?;
    Ok(Figure {
        caption: format!("{}: {} (grey: {missing})", map.spec.name, map.spec.title),
        file,
    })
}
