//! The files of `study bicycle`: the eigenvalues against speed as CSV and as the
//! benchmark's Fig. 3, `summary.json` and `report.md`.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use super::{BicycleStudy, Crossing};
use crate::io::write_csv;
use crate::plot::{ImageFormat, PictureDir, PlotOptions, Series, SeriesStyle};
use crate::study::StudyError;
use crate::study::outputs::StudyFiles;

/// The weave and capsize speeds of the benchmark's parameters as its paper gives them
/// (m/s), which the report sets beside the computed ones when no parameter was set.
const PUBLISHED: (f64, f64) = (4.292382536341, 6.024262015388);

/// The stem of the eigenvalue figure.
const FIGURE: &str = "eigenvalues";

/// The files the study writes into `out`.
pub fn output_files(out: &Path, plots: ImageFormat) -> StudyFiles {
    StudyFiles::new(
        out,
        vec![
            "eigenvalues.csv".to_string(),
            plots.file_name(FIGURE),
            "summary.json".to_string(),
            "report.md".to_string(),
        ],
    )
}

/// Writes the study's files into `out`; returns the report's path.
pub fn write_outputs(
    study: &BicycleStudy,
    out: &Path,
    plots: ImageFormat,
) -> Result<PathBuf, StudyError> {
    let files = output_files(out, plots);
    files.create_dir()?;
    let width = study
        .points
        .iter()
        .map(|p| p.eigenvalues.len())
        .max()
        .unwrap_or(0);
    let mut header = vec!["speed_mps".to_string()];
    for k in 1..=width {
        header.push(format!("re_{k}"));
        header.push(format!("im_{k}"));
    }
    let rows: Vec<Vec<f64>> = study
        .points
        .iter()
        .map(|p| {
            let mut row = vec![p.speed];
            for k in 0..width {
                let z = p.eigenvalues.get(k);
                row.push(z.map_or(f64::NAN, |z| z.re));
                row.push(z.map_or(f64::NAN, |z| z.im));
            }
            row
        })
        .collect();
    let names: Vec<&str> = header.iter().map(String::as_str).collect();
    write_csv(files.path("eigenvalues.csv")?, &names, &rows)?;
    let figure = plots.file_name(FIGURE);
    files.path(&figure)?;
    figure_3(
        study,
        &PictureDir {
            dir: out,
            format: plots,
        },
        &figure,
    )?;
    let text = serde_json::to_string_pretty(&summary(study)).map_err(StudyError::from)?;
    files.write("summary.json", format!("{text}\n").as_bytes())?;
    files.write("report.md", report(study, &figure).as_bytes())?;
    files.path("report.md")
}

/// Beyond this (1/s) the figure leaves a value out, as the benchmark's Fig. 3 does.
const SHOWN: f64 = 10.0;

/// The real parts against speed, and the imaginary parts of the oscillatory ones, as
/// points within ±10 1/s as in the benchmark's Fig. 3.
fn figure_3(study: &BicycleStudy, pictures: &PictureDir, file: &str) -> Result<(), StudyError> {
    let points = |part: fn(&nalgebra::Complex<f64>) -> Option<f64>| {
        let (mut xs, mut ys) = (Vec::new(), Vec::new());
        for p in &study.points {
            for y in p.eigenvalues.iter().filter_map(part) {
                if y.abs() <= SHOWN {
                    xs.push(p.speed);
                    ys.push(y);
                }
            }
        }
        (xs, ys)
    };
    let (xr, yr) = points(|z| Some(z.re));
    let (xi, yi) = points(|z| (z.im > 0.0).then_some(z.im));
    let series = [
        Series {
            style: SeriesStyle::Points,
            ..Series::line("real part (1/s)", xr, yr)
        },
        Series {
            style: SeriesStyle::Points,
            ..Series::line("imaginary part of a pair (rad/s)", xi, yi)
        },
    ];
    let opts = PlotOptions {
        y_range: Some((-SHOWN, SHOWN)),
        ..PlotOptions::default()
    };
    pictures.line_plot(
        file,
        &format!("{}: eigenvalues of the lean and steer", study.model),
        "forward speed v (m/s)",
        "eigenvalue",
        &series,
        &opts,
    )?;
    Ok(())
}

fn crossing_json(c: Option<Crossing>) -> Value {
    c.map_or(Value::Null, |c| json!(c.speed))
}

/// `summary.json`: the speeds that bound the self-stable range and the eigenvalues at
/// every speed.
pub fn summary(study: &BicycleStudy) -> Value {
    json!({
        "model": study.model,
        "sets": study.sets.iter().map(|(n, v)| (n.clone(), json!(v))).collect::<serde_json::Map<String, Value>>(),
        "weave_speed_mps": crossing_json(study.weave),
        "capsize_speed_mps": crossing_json(study.capsize),
        "eigenvalues": study.points.iter().map(|p| json!({
            "speed_mps": p.speed,
            "eigenvalues": p.eigenvalues.iter().map(|z| [z.re, z.im]).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}

fn crossing_text(c: Option<Crossing>, what: &str) -> String {
    match c {
        Some(c) => format!(
            "{:.12} m/s (where {} eigenvalue crosses the imaginary axis)",
            c.speed,
            if c.oscillatory {
                "an oscillatory"
            } else {
                "a real"
            }
        ),
        None => format!("none on the grid ({what})"),
    }
}

/// `report.md`.
fn report(study: &BicycleStudy, figure: &str) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Self-stability of `{}`\n", study.model);
    let _ = writeln!(
        s,
        "The eigenvalues of the lean and steer of the minimal linear model about upright \
         straight running, at {} speeds from {} to {} m/s; the zeros of the neutral states \
         (the contact's position, the heading, the wheels' angles, the forward speed) are \
         left out.\n",
        study.points.len(),
        study.points.first().map_or(0.0, |p| p.speed),
        study.points.last().map_or(0.0, |p| p.speed),
    );
    if study.sets.is_empty() {
        let _ = writeln!(s, "Parameters: the model's own.\n");
    } else {
        let set: Vec<String> = study
            .sets
            .iter()
            .map(|(n, v)| format!("`{n}` = {v}"))
            .collect();
        let _ = writeln!(s, "Parameters set: {}.\n", set.join(", "));
    }
    let _ = writeln!(s, "![eigenvalues against speed]({figure})\n");
    let _ = writeln!(
        s,
        "- Weave speed: {}",
        crossing_text(study.weave, "no stable range")
    );
    let _ = writeln!(
        s,
        "- Capsize speed: {}",
        crossing_text(study.capsize, "stable to the end")
    );
    if study.sets.is_empty() {
        let diff = |c: Option<Crossing>, published: f64| {
            c.map_or("—".to_string(), |c| {
                format!("{:.1e}", (c.speed - published).abs())
            })
        };
        let _ = writeln!(
            s,
            "\nThe benchmark (Meijaard et al. 2007) gives {} and {} m/s for its parameters; \
             the differences here are {} and {} m/s (they are the benchmark's only when the \
             model has Table 1's values).",
            PUBLISHED.0,
            PUBLISHED.1,
            diff(study.weave, PUBLISHED.0),
            diff(study.capsize, PUBLISHED.1)
        );
    }
    let _ = writeln!(s, "\n| v (m/s) | eigenvalues (1/s) |\n|---|---|");
    for p in study
        .points
        .iter()
        .filter(|p| (p.speed - p.speed.round()).abs() < 1e-9)
    {
        let values: Vec<String> = p
            .eigenvalues
            .iter()
            .map(|z| {
                if z.im.abs() > 0.0 {
                    format!(
                        "{:.6} {} {:.6}i",
                        z.re,
                        if z.im < 0.0 { "−" } else { "+" },
                        z.im.abs()
                    )
                } else {
                    format!("{:.6}", z.re)
                }
            })
            .collect();
        let _ = writeln!(s, "| {} | {} |", p.speed, values.join(", "));
    }
    s
}
