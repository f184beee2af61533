//! The stability study's `summary.json` entries and `report.md`: per map, how many points
//! have a stable orbit, an unstable one or none; per line map, where the line is
//! comparable to 1P and whether the nutation sideband `1P − f_nutation` predicts it.

use std::fmt::Write;

use serde_json::{Value, json};

use super::map::{Measure, PointResult};
use super::{MapResult, PAPER_LINE_HALF_WIDTH_HZ, PAPER_LINE_HZ};
use crate::study::isolation::plots::Figure;

pub use crate::linear::periodic::STABLE_MODULUS;

/// A line at least this fraction of the 1P line is "comparable" (the paper: "similar
/// amplitude").
pub const COMPARABLE: f64 = 0.5;

/// A line within this distance of the predicted sideband agrees with it (Hz).
pub const SIDEBAND_TOLERANCE_HZ: f64 = 0.5;

/// Counts of a stability map's points.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StabilityCounts {
    /// Points with a periodic orbit whose largest modulus is at most [`STABLE_MODULUS`].
    pub stable: usize,
    /// Points with an orbit above it.
    pub unstable: usize,
    /// Points without an orbit.
    pub no_orbit: usize,
}

/// Counts the points of a stability map.
pub fn stability_counts(points: &[PointResult]) -> StabilityCounts {
    let mut c = StabilityCounts::default();
    for p in points {
        match p.value {
            Some(v) if v <= STABLE_MODULUS => c.stable += 1,
            Some(_) => c.unstable += 1,
            None => c.no_orbit += 1,
        }
    }
    c
}

/// A point of a line map whose line is comparable to 1P.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComparablePoint {
    /// The x parameter's value.
    pub x: f64,
    /// The y parameter's value.
    pub y: f64,
    /// The line's amplitude over the 1P line's.
    pub ratio: f64,
    /// The line's frequency (Hz).
    pub line_hz: f64,
    /// The nutation sideband `1P − f_nutation` at this column (Hz).
    pub predicted_hz: f64,
}

/// A line map's comparable points and the sideband's agreement.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LineRegion {
    /// Points whose line is at least [`COMPARABLE`] × 1P.
    pub comparable: Vec<ComparablePoint>,
    /// Of those, how many lie within [`SIDEBAND_TOLERANCE_HZ`] of `1P − f_nutation`.
    pub agreeing: usize,
}

/// The comparable points of a line map and their agreement with the nutation sideband.
pub fn line_region(m: &MapResult) -> LineRegion {
    let spec = &m.map.spec;
    let mut r = LineRegion::default();
    for j in 0..spec.y.values.len() {
        for i in 0..spec.x.values.len() {
            let Some(p) = m.map.at(i, j) else { continue };
            let (Some(ratio), Some(f)) = (p.value, p.frequency_hz) else {
                continue;
            };
            if ratio < COMPARABLE {
                continue;
            }
            let predicted = m
                .nutation
                .iter()
                .find(|n| n.index == p.index)
                .map_or(f64::NAN, |n| m.one_p_hz - n.frequency_hz);
            if (f - predicted).abs() <= SIDEBAND_TOLERANCE_HZ {
                r.agreeing += 1;
            }
            r.comparable.push(ComparablePoint {
                x: spec.x.values[i],
                y: spec.y.values[j],
                ratio,
                line_hz: f,
                predicted_hz: predicted,
            });
        }
    }
    r
}

/// One map's entry of `summary.json`.
pub fn summary(m: &MapResult) -> Value {
    let spec = &m.map.spec;
    let mut v = json!({
        "map": spec.name,
        "title": spec.title,
        "x": spec.x.parameter,
        "y": spec.y.parameter,
        "points": spec.len(),
    });
    match spec.measure {
        Measure::Stability => {
            let c = stability_counts(&m.map.points);
            v["stable"] = json!(c.stable);
            v["unstable"] = json!(c.unstable);
            v["no_orbit"] = json!(c.no_orbit);
            v["stable_modulus"] = json!(STABLE_MODULUS);
        }
        Measure::Line { .. } => {
            let r = line_region(m);
            v["points_with_line"] =
                json!(m.map.points.iter().filter(|p| p.value.is_some()).count());
            v["regressive_lag"] = match &m.lag_line {
                Some(l) => json!({
                    "nu_rad_s": l.nu_rad_s,
                    "sigma_per_s": l.sigma_per_s,
                    "undamped_hz": l.undamped_hz,
                    "damped_hz": l.damped_hz,
                    "sigma_for_target_per_s": l.sigma_for_target_per_s,
                    "decay_time_for_target_s": l.decay_time_for_target_s(),
                }),
                None => Value::Null,
            };
            v["comparable_points"] = json!(r.comparable.len());
            v["agreeing_with_nutation_sideband"] = json!(r.agreeing);
            v["comparable"] = json!(r.comparable.iter().map(|c| json!({
                "x": c.x, "y": c.y, "ratio_to_one_p": c.ratio, "line_hz": c.line_hz, "predicted_hz": c.predicted_hz,
            })).collect::<Vec<_>>());
            v["nutation"] = json!(
                m.nutation
                    .iter()
                    .map(|n| json!({
                        "index": n.index, "frequency_hz": n.frequency_hz, "modulus": n.modulus,
                    }))
                    .collect::<Vec<_>>()
            );
        }
    }
    v
}

/// The report.
pub fn report(maps: &[MapResult], figures: &[Figure]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Stability maps of the Calibre 3\n");
    let _ = writeln!(
        s,
        "Computed by `kanesim study stability`; every number below is computed by this run. A \
         stability point is the periodic orbit of the driven model (tail rotor stopped), found \
         by shooting from rest; its value is the largest Floquet multiplier modulus (stable: at \
         most {STABLE_MODULUS}, the neutral rigid-body directions of a free fuselage sitting at 1). \
         A line point is a 5 s run from rest, as the paper's (0.5 s skipped): the strongest Z \
         line of the mass centre within {PAPER_LINE_HALF_WIDTH_HZ} Hz of {PAPER_LINE_HZ} Hz \
         (the paper's frequency bin), over the 1P line. Each map runs in a configuration: \
         `hover` (the model as it is: free, the air, the flight controller), `ground` (on the \
         skids with gravity on) or `paper_literal` (free in space, no air, no controller).\n"
    );
    for (m, fig) in maps.iter().zip(figures) {
        let spec = &m.map.spec;
        let _ = writeln!(s, "## `{}`: {}\n", spec.name, spec.title);
        let _ = writeln!(
            s,
            "{} from {:.4} to {:.4} (x), {} from {:.4} to {:.4} (y), {} points.\n",
            spec.x.parameter,
            spec.x.values[0],
            spec.x.values[spec.x.values.len() - 1],
            spec.y.parameter,
            spec.y.values[0],
            spec.y.values[spec.y.values.len() - 1],
            spec.len()
        );
        match spec.measure {
            Measure::Stability => {
                let c = stability_counts(&m.map.points);
                let _ = writeln!(
                    s,
                    "Stable orbit at {} points, unstable at {}, no orbit at {}.\n",
                    c.stable, c.unstable, c.no_orbit
                );
            }
            Measure::Line { .. } => line_section(&mut s, m),
        }
        let _ = writeln!(s, "![{}]({})\n", fig.caption, fig.file);
    }
    s
}

fn line_section(s: &mut String, m: &MapResult) {
    let r = line_region(m);
    let found = m.map.points.iter().filter(|p| p.value.is_some()).count();
    let _ = writeln!(
        s,
        "A Z line within {PAPER_LINE_HALF_WIDTH_HZ} Hz of {PAPER_LINE_HZ} Hz at {found} of {} points.\n",
        m.map.spec.len()
    );
    if let Some(l) = &m.lag_line {
        lag_words(s, l);
    }
    let _ = writeln!(
        s,
        "A Z line within {PAPER_LINE_HALF_WIDTH_HZ} Hz of {PAPER_LINE_HZ} Hz of at least {COMPARABLE} × the 1P line at {} points; \
         at {} of them the line lies within {SIDEBAND_TOLERANCE_HZ} Hz of 1P − f_nutation, the \
         lower 1P sideband of the fuselage's nutation (the least-damped oscillatory \
         Floquet mode of the balanced rotor of the same mass at that point).\n",
        r.comparable.len(),
        r.agreeing
    );
    if !r.comparable.is_empty() {
        let _ = writeln!(
            s,
            "| {} | {} | line / 1P | line (Hz) | 1P − f_nutation (Hz) |\n|---|---|---|---|---|",
            m.map.spec.x.parameter, m.map.spec.y.parameter
        );
        for c in &r.comparable {
            let _ = writeln!(
                s,
                "| {:.4} | {:.4} | {:.2} | {:.2} | {:.2} |",
                c.x, c.y, c.ratio, c.line_hz, c.predicted_hz
            );
        }
        s.push('\n');
    }
}

/// What the regressive lag line of the articulated rotor says of the paper's line.
fn lag_words(s: &mut String, l: &super::lag_line::LagLine) {
    let _ = write!(
        s,
        "**The regressive lag line.** The articulated lag hinge rings at ν_ζ = {:.2} rad/s in the \
         rotating frame, so its regressive line lies at (Ω − ν_ζ)/2π = {:.2} Hz undamped and at \
         {:.2} Hz with the model's lag damping (decay rate σ = {:.1} 1/s: the mode has decayed \
         by e^{:.0} before the analysed window starts at 0.5 s). ",
        l.nu_rad_s,
        l.undamped_hz,
        l.damped_hz,
        l.sigma_per_s,
        -(l.sigma_per_s * 0.5)
    );
    match (l.sigma_for_target_per_s, l.decay_time_for_target_s()) {
        (Some(sigma), Some(tau)) => {
            let _ = writeln!(
                s,
                "For the damped line to sit at {} Hz the mode must decay at σ* = {:.1} 1/s, by a \
                 factor e in {:.3} s: a mode that fast cannot make a line in a 5 s record \
                 comparable to the sustained 1P line, and a lightly damped one, which could, \
                 puts its line at {:.2} Hz, outside the paper's bin. The regressive lag line \
                 does not explain the paper's 16.36 Hz.\n",
                l.target_hz, sigma, tau, l.undamped_hz
            );
        }
        _ => {
            let _ = writeln!(
                s,
                "No damping puts the damped line at {} Hz.\n",
                l.target_hz
            );
        }
    }
}
