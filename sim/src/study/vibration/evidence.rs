//! Attribution by evidence. Naming a peak after a candidate line (a rotor harmonic, a
//! blade mode seen in the fixed frame, a coupled fuselage–rotor mode, a sideband) is a
//! hypothesis about what the peak's frequency depends on. The hypothesis is tested the way
//! it could be refuted: a parameter is perturbed, the candidate line is recomputed at the
//! perturbed values (its predicted shift), the run is repeated there and the peak is
//! tracked in the new spectrum (its measured shift).
//!
//! # The rules
//!
//! * **Resolution.** One bin is the raw resolution of the record, `f_s / N = 1 / (N dt)`
//!   for `N` analysed samples. Zero padding interpolates the transform between bins; it
//!   does not resolve, so no rule here counts padded bins.
//! * **Sizing.** A shift can only confirm a candidate when the candidate's predicted shift
//!   is at least [`MIN_SHIFT_BINS`] bins. Each perturbation starts at its nominal size
//!   (a fraction of the parameter's value, or an absolute step when the value is 0, such
//!   as a lag spring of 0). When a candidate's predicted shift at that size is smaller,
//!   the perturbation is rerun enlarged by linear extrapolation to what the candidate
//!   needs, times a margin ([`ENLARGEMENT_MARGIN`]), within a bound: at most
//!   ±[`MAX_RELATIVE`] of the parameter's value, or the absolute step's own maximum. A
//!   candidate that would need more than the bound asks for no rerun (one rerun per
//!   parameter serves every candidate, at the largest size they ask for). A candidate
//!   whose predicted shift is still below three bins is [`Outcome::Untestable`] for that
//!   parameter: it never agrees.
//! * **Agreement.** A testable shift agrees when the measured shift is within 20 % of the
//!   predicted one or one bin, whichever is larger ([`Tolerance`]); otherwise it refutes.
//! * **A shift the candidate does not predict.** When the predicted shift is below three
//!   bins but the peak moves by at least three bins (and outside the tolerance), the
//!   peak depends on a parameter the candidate does not: that refutes the candidate.
//! * **Tracking.** The peak's continuation is the nearest peak of at least a third of its
//!   amplitude within a window that depends on the perturbation's size, never on the
//!   prediction: the relative size (between 5 % and 50 %) of the peak's frequency plus
//!   three bins (a line that scales at most linearly with the parameter stays inside).
//!   A testable candidate whose peak cannot be tracked is [`Outcome::Lost`]: its
//!   prediction was not borne out.
//! * **Removal.** A perturbation that switches a source off (the tail rotor stopped,
//!   `Omega_t = 0`) tests the candidates that vanish with it by amplitude: the peak at the
//!   same frequency (within three bins) keeping at least [`KEPT_AMPLITUDE`] of its
//!   amplitude refutes them (a line that keeps its amplitude with the tail stopped is not a
//!   tail line); falling below [`GONE_AMPLITUDE`] confirms them. A candidate that stays
//!   where it was (a main-rotor harmonic with the tail stopped) is refuted when the line
//!   falls below [`GONE_AMPLITUDE`], and not tested when it stays (staying is what many
//!   candidates predict). The removal's tracking window is 5 % plus three bins.
//! * **Verdict of a candidate** ([`support`]): refuted when any perturbation refutes it or
//!   loses its peak; confirmed when at least one agrees and none refutes; untested
//!   otherwise.
//!
//! Everything here is independent of the helicopter: a [`Line`] and a list of [`Peak`]s
//! per perturbed run are all it needs (the unit tests use a spring–mass, a lagging blade
//! on a driven hub and synthetic spectra, whose lines are known in closed form).

use super::rotor::Line;
use crate::spectrum::Peak;

/// The smallest predicted shift, in resolution bins, that can confirm a candidate.
pub const MIN_SHIFT_BINS: f64 = 3.0;
/// The bound of an enlarged perturbation: this fraction of the parameter's value.
pub const MAX_RELATIVE: f64 = 0.5;
/// The margin of an enlargement over the size linear extrapolation asks for.
pub const ENLARGEMENT_MARGIN: f64 = 1.2;
/// A removal refutes a candidate when the peak keeps at least this share of its amplitude.
pub const KEPT_AMPLITUDE: f64 = 0.5;
/// A removal confirms a candidate when the peak falls below this share of its amplitude.
pub const GONE_AMPLITUDE: f64 = 0.1;

/// An absolute step, for a parameter whose value is 0 (a relative change of 0 is none).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AbsoluteStep {
    /// The first step (SI).
    pub nominal: f64,
    /// The largest step an enlargement may reach (SI).
    pub max: f64,
}

/// What a perturbation does to its parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Change {
    /// A step, sized by the rules of the module documentation.
    Step {
        /// The nominal relative change (0.1: +10 %).
        relative: f64,
        /// The step used when the parameter's value is 0 (`None`: not perturbed then).
        zero_step: Option<AbsoluteStep>,
    },
    /// The parameter set to 0: its source switched off (not perturbed when already 0).
    Removal,
}

/// A change of one parameter for the test of an explanation.
#[derive(Clone, Debug, PartialEq)]
pub struct Perturbation {
    /// The parameter's name in the model.
    pub parameter: String,
    /// What is done to it.
    pub change: Change,
}

impl Perturbation {
    /// A step of `parameter` by `relative` of its value (0.1: +10 %), enlarged up to
    /// ±[`MAX_RELATIVE`] when a candidate needs it; not perturbed when its value is 0.
    pub fn new(parameter: &str, relative: f64) -> Self {
        Self {
            parameter: parameter.to_string(),
            change: Change::Step {
                relative,
                zero_step: None,
            },
        }
    }

    /// As [`Perturbation::new`], with an absolute step for the value 0.
    pub fn with_zero_step(parameter: &str, relative: f64, zero_step: AbsoluteStep) -> Self {
        Self {
            parameter: parameter.to_string(),
            change: Change::Step {
                relative,
                zero_step: Some(zero_step),
            },
        }
    }

    /// The parameter set to 0 (a source switched off).
    pub fn removal(parameter: &str) -> Self {
        Self {
            parameter: parameter.to_string(),
            change: Change::Removal,
        }
    }

    /// The first change of a parameter of value `base`; `None` when it is not perturbed.
    pub fn first_delta(&self, base: f64) -> Option<f64> {
        match self.change {
            Change::Removal => (base != 0.0).then_some(-base),
            Change::Step { relative, .. } if base != 0.0 => Some(base * relative),
            Change::Step { zero_step, .. } => zero_step.map(|z| z.nominal),
        }
    }

    /// The largest change an enlargement may reach, with the sign of the first one.
    pub fn max_delta(&self, base: f64) -> Option<f64> {
        let first = self.first_delta(base)?;
        match self.change {
            Change::Removal => Some(first),
            Change::Step { .. } if base != 0.0 => Some(first.signum() * MAX_RELATIVE * base.abs()),
            Change::Step { zero_step, .. } => zero_step.map(|z| first.signum() * z.max.abs()),
        }
    }

    /// The change that gives a predicted shift of `target_hz`, from the shift `shift_hz`
    /// predicted at `delta`: linear extrapolation, times [`ENLARGEMENT_MARGIN`] and capped
    /// at [`Perturbation::max_delta`]. `None` when no larger change within the bound
    /// would make the candidate testable: the shift is already large enough, does not
    /// depend on the parameter (0), needs more than the bound by linear extrapolation (a
    /// candidate that barely moves, or moves by round-off, asks for no run), the change is
    /// a removal, or `delta` is already at the bound.
    pub fn enlarged(&self, base: f64, delta: f64, shift_hz: f64, target_hz: f64) -> Option<f64> {
        if matches!(self.change, Change::Removal) || shift_hz == 0.0 || delta == 0.0 {
            return None;
        }
        if shift_hz.abs() >= target_hz {
            return None;
        }
        let bound = self.max_delta(base)?;
        let needed = delta * target_hz / shift_hz.abs();
        if needed.abs() > bound.abs() {
            return None;
        }
        let wanted = needed * ENLARGEMENT_MARGIN;
        let capped = if wanted.abs() > bound.abs() {
            bound
        } else {
            wanted
        };
        (capped.abs() > delta.abs() * (1.0 + 1e-9)).then_some(capped)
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
    /// Whether it was a removal (tested by amplitude) or a step (tested by frequency).
    pub removal: bool,
    /// The tracking window's share of the peak's frequency (the relative size of the
    /// change, between 5 % and 50 %; see [`window_fraction`]).
    pub window_fraction: f64,
    /// The candidate lines recomputed at the perturbed parameters.
    pub lines: Vec<Line>,
    /// The peaks of the signal in the perturbed run (a lenient pick, for tracking).
    pub peaks: Vec<Peak>,
}

/// The tracking window's share of the peak's frequency for a change `delta` of a
/// parameter of value `base`: `|delta / base|` between 5 % and 50 % (50 % from a value
/// of 0).
pub fn window_fraction(base: f64, delta: f64) -> f64 {
    if base == 0.0 {
        MAX_RELATIVE
    } else {
        (delta / base).abs().clamp(0.05, MAX_RELATIVE)
    }
}

/// The result of one perturbation for one candidate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// The measured change is the predicted one.
    Agrees,
    /// The measured change contradicts the prediction.
    Refutes,
    /// A testable prediction whose peak could not be tracked in the perturbed run.
    Lost,
    /// The predicted shift is below [`MIN_SHIFT_BINS`] bins (or the candidate cannot be
    /// recomputed there) and the peak did not move either: no test.
    Untestable,
}

impl Outcome {
    /// The lower-case name used in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Agrees => "agrees",
            Outcome::Refutes => "refutes",
            Outcome::Lost => "lost",
            Outcome::Untestable => "untestable",
        }
    }

    /// Whether the outcome counts against the candidate.
    pub fn against(self) -> bool {
        matches!(self, Outcome::Refutes | Outcome::Lost)
    }
}

/// The outcome of one perturbation for one explanation.
#[derive(Clone, Debug, PartialEq)]
pub struct Evidence {
    /// The parameter changed.
    pub parameter: String,
    /// Its absolute change (SI).
    pub delta: f64,
    /// How far the candidate line moves (Hz); `None` when the candidate does not exist
    /// at the perturbed parameters (its source removed, or a Floquet mode that became
    /// too damped to ring).
    pub predicted_shift_hz: Option<f64>,
    /// How far the tracked peak moved (Hz); `None` when no peak could be tracked.
    pub measured_shift_hz: Option<f64>,
    /// For a removal: the amplitude left at the peak's frequency over the peak's.
    pub amplitude_ratio: Option<f64>,
    /// What the test found.
    pub outcome: Outcome,
}

impl Evidence {
    /// Whether the perturbation confirms the candidate.
    pub fn agrees(&self) -> bool {
        self.outcome == Outcome::Agrees
    }
}

/// When a measured shift agrees with a predicted one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// Relative part: a fraction of the predicted shift (0.2).
    pub relative: f64,
    /// Absolute part (Hz): one resolution bin.
    pub absolute_hz: f64,
}

impl Tolerance {
    /// Whether `measured` agrees with `predicted` (both shifts, Hz).
    pub fn agrees(&self, predicted: f64, measured: f64) -> bool {
        (measured - predicted).abs() <= (self.relative * predicted.abs()).max(self.absolute_hz)
    }
}

/// The thresholds of the tests, from the record's resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rules {
    /// The raw resolution `1 / (N dt)` (Hz).
    pub resolution_hz: f64,
    /// The agreement tolerance.
    pub tolerance: Tolerance,
}

impl Rules {
    /// The study's rules for a record of resolution `resolution_hz` (raw, unpadded).
    pub fn new(resolution_hz: f64) -> Self {
        Self {
            resolution_hz,
            tolerance: Tolerance {
                relative: 0.2,
                absolute_hz: resolution_hz,
            },
        }
    }

    /// The smallest testable predicted shift (Hz): [`MIN_SHIFT_BINS`] bins.
    pub fn min_shift_hz(&self) -> f64 {
        MIN_SHIFT_BINS * self.resolution_hz
    }

    /// The tracking window (Hz) around a peak at `f_hz` for a change of relative size
    /// `fraction` (see the module documentation).
    pub fn window_hz(&self, f_hz: f64, fraction: f64) -> f64 {
        fraction * f_hz + self.min_shift_hz()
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

/// The amplitude left at `base`'s frequency (within `window_hz`) over `base`'s: the
/// largest peak there, 0 when there is none.
pub fn amplitude_left(base: &Peak, peaks: &[Peak], window_hz: f64) -> f64 {
    peaks
        .iter()
        .filter(|p| (p.frequency_hz - base.frequency_hz).abs() <= window_hz)
        .map(|p| p.amplitude / base.amplitude)
        .fold(0.0, f64::max)
}

/// Tests the explanation of `base` by `line` against one perturbed run.
pub fn test(base: &Peak, line: &Line, run: &PerturbedPeaks, rules: &Rules) -> Evidence {
    let predicted = recomputed(line, &run.lines).map(|l| l.frequency_hz - line.frequency_hz);
    let evidence = |measured: Option<f64>, ratio: Option<f64>, outcome| Evidence {
        parameter: run.parameter.clone(),
        delta: run.delta,
        predicted_shift_hz: predicted,
        measured_shift_hz: measured,
        amplitude_ratio: ratio,
        outcome,
    };
    let min = rules.min_shift_hz();
    if run.removal && predicted.is_none_or(|p| p.abs() < min) {
        let ratio = amplitude_left(base, &run.peaks, min);
        let outcome = match predicted {
            // The candidate goes with the source: the line must go too.
            None if ratio >= KEPT_AMPLITUDE => Outcome::Refutes,
            None if ratio < GONE_AMPLITUDE => Outcome::Agrees,
            // The candidate stays where it was: a line that goes is not it.
            Some(_) if ratio < GONE_AMPLITUDE => Outcome::Refutes,
            _ => Outcome::Untestable,
        };
        return evidence(None, Some(ratio), outcome);
    }
    let window = rules.window_hz(base.frequency_hz, run.window_fraction);
    let measured = tracked(base, &run.peaks, window).map(|p| p.frequency_hz - base.frequency_hz);
    let outcome = match predicted {
        None => Outcome::Untestable,
        Some(p) if p.abs() >= min => match measured {
            Some(m) if rules.tolerance.agrees(p, m) => Outcome::Agrees,
            Some(_) => Outcome::Refutes,
            None => Outcome::Lost,
        },
        Some(p) => match measured {
            Some(m) if m.abs() >= min && !rules.tolerance.agrees(p, m) => Outcome::Refutes,
            _ => Outcome::Untestable,
        },
    };
    evidence(measured, None, outcome)
}

/// Tests the explanation of `base` by `line` against every perturbed run: one entry per
/// parameter, in the order the parameters first appear. When a parameter was run at
/// several sizes (an enlargement), the entry is that of the smallest size whose test
/// counts, or of the largest size when none does.
pub fn test_all(base: &Peak, line: &Line, runs: &[PerturbedPeaks], rules: &Rules) -> Vec<Evidence> {
    let mut order: Vec<&str> = Vec::new();
    for r in runs {
        if !order.contains(&r.parameter.as_str()) {
            order.push(&r.parameter);
        }
    }
    order
        .into_iter()
        .filter_map(|name| {
            let mut sized: Vec<&PerturbedPeaks> =
                runs.iter().filter(|r| r.parameter == name).collect();
            sized.sort_by(|a, b| a.delta.abs().total_cmp(&b.delta.abs()));
            let tests: Vec<Evidence> = sized.iter().map(|r| test(base, line, r, rules)).collect();
            let chosen = tests.iter().position(|e| e.outcome != Outcome::Untestable);
            match chosen {
                Some(k) => tests.into_iter().nth(k),
                None => tests.into_iter().last(),
            }
        })
        .collect()
}

/// What the evidence says of a candidate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Support {
    /// At least one perturbation agrees and none counts against it.
    Confirmed,
    /// A perturbation refutes it or lost its peak.
    Refuted,
    /// No perturbation could test it.
    Untested,
}

impl Support {
    /// The lower-case name used in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Support::Confirmed => "confirmed",
            Support::Refuted => "refuted",
            Support::Untested => "untested",
        }
    }
}

/// The verdict of the evidence on one candidate (see the module documentation).
pub fn support(evidence: &[Evidence]) -> Support {
    if evidence.iter().any(|e| e.outcome.against()) {
        Support::Refuted
    } else if evidence.iter().any(Evidence::agrees) {
        Support::Confirmed
    } else {
        Support::Untested
    }
}

#[cfg(test)]
#[path = "evidence_tests.rs"]
mod tests;
