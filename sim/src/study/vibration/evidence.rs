//! Attribution by evidence. Naming a peak after a candidate line (a rotor harmonic, a
//! blade mode seen in the fixed frame, a coupled fuselage–rotor mode) is a hypothesis
//! about what the peak's frequency depends on. The hypothesis is tested the way it could
//! be refuted: a parameter is perturbed, the candidate line is recomputed at the
//! perturbed values (its predicted shift), the run is repeated there and the peak is
//! tracked in the new spectrum (its measured shift). The explanation stands only if every
//! measured shift agrees with its prediction.
//!
//! Everything here is independent of the helicopter: a [`Line`] and a list of [`Peak`]s
//! per perturbed run are all it needs (the unit tests use a spring–mass and a lagging
//! blade on a driven hub, whose frequencies are known in closed form).

use super::rotor::Line;
use crate::spectrum::Peak;

/// A change of one parameter for the test of an explanation.
#[derive(Clone, Debug, PartialEq)]
pub struct Perturbation {
    /// The parameter's name in the model.
    pub parameter: String,
    /// The relative change (0.1: +10 %).
    pub relative: f64,
}

impl Perturbation {
    /// A perturbation of `parameter` by `relative` (0.1: +10 %).
    pub fn new(parameter: &str, relative: f64) -> Self {
        Self {
            parameter: parameter.to_string(),
            relative,
        }
    }
}

/// What one perturbed run offers the test: the perturbation (with its absolute size),
/// the candidate lines at the perturbed parameters, and the peaks of the same signal in
/// the perturbed run's spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct PerturbedPeaks {
    /// The parameter changed.
    pub parameter: String,
    /// Its absolute change (SI).
    pub delta: f64,
    /// The candidate lines recomputed at the perturbed parameters.
    pub lines: Vec<Line>,
    /// The peaks of the signal in the perturbed run (a lenient pick, for tracking).
    pub peaks: Vec<Peak>,
}

/// The outcome of one perturbation for one explanation.
#[derive(Clone, Debug, PartialEq)]
pub struct Evidence {
    /// The parameter changed.
    pub parameter: String,
    /// Its absolute change (SI).
    pub delta: f64,
    /// How far the candidate line moves (Hz); `None` when the candidate does not exist
    /// at the perturbed parameters (a Floquet mode that became too damped to ring).
    pub predicted_shift_hz: Option<f64>,
    /// How far the tracked peak moved (Hz); `None` when no peak could be tracked.
    pub measured_shift_hz: Option<f64>,
    /// Whether the two agree within the [`Tolerance`].
    pub agrees: bool,
}

/// When a measured shift agrees with a predicted one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Relative part: a fraction of the predicted shift (0.2).
    pub relative: f64,
    /// Absolute part (Hz): the frequency resolution of the peak estimate.
    pub absolute_hz: f64,
}

impl Tolerance {
    /// The study's rule: within 20 % of the prediction or three bins of the zero-padded
    /// transform (`resolution / pad`), whichever is larger.
    pub fn new(resolution_hz: f64, pad_factor: usize) -> Self {
        Self {
            relative: 0.2,
            absolute_hz: 3.0 * resolution_hz / pad_factor.max(1) as f64,
        }
    }

    /// Whether `measured` agrees with `predicted` (both shifts, Hz).
    pub fn agrees(&self, predicted: f64, measured: f64) -> bool {
        (measured - predicted).abs() <= (self.relative * predicted.abs()).max(self.absolute_hz)
    }
}

/// The candidate `line` recomputed in `lines`: the line of the same label (the nearest in
/// frequency when several share it, as the modes of a Floquet analysis do).
pub fn recomputed<'a>(line: &Line, lines: &'a [Line]) -> Option<&'a Line> {
    lines
        .iter()
        .filter(|l| l.label == line.label)
        .min_by(|a, b| {
            (a.frequency_hz - line.frequency_hz)
                .abs()
                .total_cmp(&(b.frequency_hz - line.frequency_hz).abs())
        })
}

/// The peak of `peaks` that continues `base`: the nearest in frequency within `window_hz`
/// among those at least a third of its amplitude. The window does not depend on any
/// prediction, so a line that moves elsewhere is not found where it was expected.
pub fn tracked<'a>(base: &Peak, peaks: &'a [Peak], window_hz: f64) -> Option<&'a Peak> {
    peaks
        .iter()
        .filter(|p| p.amplitude >= base.amplitude / 3.0)
        .filter(|p| (p.frequency_hz - base.frequency_hz).abs() <= window_hz)
        .min_by(|a, b| {
            (a.frequency_hz - base.frequency_hz)
                .abs()
                .total_cmp(&(b.frequency_hz - base.frequency_hz).abs())
        })
}

/// The tracking window around a peak at `f_hz`: 5 % of its frequency plus three bins of
/// the record (`resolution_hz`).
pub fn window(f_hz: f64, resolution_hz: f64) -> f64 {
    0.05 * f_hz + 3.0 * resolution_hz
}

/// Tests the explanation of `base` by `line` against one perturbed run.
pub fn test(
    base: &Peak,
    line: &Line,
    run: &PerturbedPeaks,
    tol: &Tolerance,
    window_hz: f64,
) -> Evidence {
    let predicted = recomputed(line, &run.lines).map(|l| l.frequency_hz - line.frequency_hz);
    let measured = tracked(base, &run.peaks, window_hz).map(|p| p.frequency_hz - base.frequency_hz);
    let agrees = match (predicted, measured) {
        (Some(p), Some(m)) => tol.agrees(p, m),
        _ => false,
    };
    Evidence {
        parameter: run.parameter.clone(),
        delta: run.delta,
        predicted_shift_hz: predicted,
        measured_shift_hz: measured,
        agrees,
    }
}

/// Tests the explanation of `base` by `line` against every perturbed run.
pub fn test_all(
    base: &Peak,
    line: &Line,
    runs: &[PerturbedPeaks],
    tol: &Tolerance,
    window_hz: f64,
) -> Vec<Evidence> {
    runs.iter()
        .map(|r| test(base, line, r, tol, window_hz))
        .collect()
}

#[cfg(test)]
#[path = "evidence_tests.rs"]
mod tests;
