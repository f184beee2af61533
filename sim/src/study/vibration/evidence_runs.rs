//! The evidence runs of a case: its perturbed reruns, analysed; the enlarged sizes its
//! candidates need (the sizing rule of [`super::evidence`]); and the evidence attached to
//! every candidate of every peak.

use crate::study::StudyError;

use super::analysis::{SignalSpectrum, analyse};
use super::evidence::{self, Change, PerturbedPeaks, Rules, recomputed};
use super::rotor::Line;
use super::runs::Run;
use super::sidebands::WobbleHint;
use super::specs::PerturbedSpec;
use super::{CaseResult, VibrationConfig, case_lines};

/// A perturbed run of a case, analysed.
pub(super) struct EvidenceRun {
    /// What was run.
    pub spec: PerturbedSpec,
    /// The candidate lines at the perturbed parameters (rebuilt from the run: its own
    /// Floquet modes and wobble).
    pub lines: Vec<Line>,
    /// The spectra of the run.
    pub spectra: Vec<SignalSpectrum>,
}

impl EvidenceRun {
    /// Analyses a perturbed run; its wobble is sought near `base_wobble_hz`, the
    /// unperturbed case's (when it has one).
    pub fn new(
        config: &VibrationConfig,
        spec: PerturbedSpec,
        run: &Run,
        base_wobble_hz: Option<f64>,
    ) -> Result<Self, StudyError> {
        let hint = base_wobble_hz.map(|near_hz| WobbleHint {
            near_hz,
            fraction: window_fraction_of(&spec),
        });
        let lines = case_lines(config, run, hint)?;
        let spectra = analyse(run, &lines, &config.analysis)?;
        Ok(Self {
            spec,
            lines,
            spectra,
        })
    }

    /// Whether the run removes a source (tested by amplitude).
    fn removal(&self) -> bool {
        matches!(self.spec.perturbation.change, Change::Removal)
    }

    /// What the run offers the test of a peak of `spectrum`'s signal.
    fn peaks_for(&self, spectrum: &SignalSpectrum) -> Option<PerturbedPeaks> {
        let s = self.spectra.iter().find(|s| s.id == spectrum.id)?;
        Some(PerturbedPeaks {
            parameter: self.spec.perturbation.parameter.clone(),
            delta: self.spec.delta,
            removal: self.removal(),
            window_fraction: window_fraction_of(&self.spec),
            lines: self.lines.clone(),
            peaks: s.tracking.clone(),
        })
    }
}

/// The tracking window's share of a peak's frequency for a perturbed run: 5 % for a
/// removal (its candidates that stay predict no shift), else the relative size of the
/// change ([`evidence::window_fraction`]).
fn window_fraction_of(spec: &PerturbedSpec) -> f64 {
    match spec.perturbation.change {
        Change::Removal => 0.05,
        Change::Step { .. } => evidence::window_fraction(spec.base, spec.delta),
    }
}

/// The unperturbed case's wobble (Hz): its `f_w` candidate line.
pub(super) fn case_wobble_hz(case: &CaseResult) -> Option<f64> {
    case.lines
        .iter()
        .find(|l| l.label == "f_w")
        .map(|l| l.frequency_hz)
}

/// The enlarged reruns `case` needs: for each first-size step of `runs` whose predicted
/// shift for some candidate of some peak (not a side lobe) is below three bins but not
/// zero, the same perturbation at the largest size those candidates ask for, within the
/// bound ([`evidence::Perturbation::enlarged`]).
pub(super) fn enlargements(case: &CaseResult, runs: &[EvidenceRun]) -> Vec<PerturbedSpec> {
    let mut out = Vec::new();
    for run in runs {
        let spec = &run.spec;
        let mut wanted: Option<f64> = None;
        for signal in &case.spectra {
            let target = Rules::new(signal.resolution_hz).min_shift_hz();
            for peak in signal.peaks.iter().filter(|p| p.leakage.is_none()) {
                for c in &peak.candidates {
                    let Some(moved) = recomputed(&c.line, &run.lines) else {
                        continue;
                    };
                    let shift = moved.frequency_hz - c.line.frequency_hz;
                    if let Some(d) = spec
                        .perturbation
                        .enlarged(spec.base, spec.delta, shift, target)
                    {
                        wanted =
                            Some(wanted.map_or(d, |w: f64| if d.abs() > w.abs() { d } else { w }));
                    }
                }
            }
        }
        if let Some(d) = wanted {
            out.push(spec.resized(d));
        }
    }
    out
}

/// Tests every candidate of every peak of `case` against the perturbed runs (every size
/// of each parameter; [`evidence::test_all`] keeps the smallest that tests).
pub(super) fn attach_evidence(case: &mut CaseResult, runs: &[EvidenceRun]) {
    for spectrum in &mut case.spectra {
        let perturbed: Vec<PerturbedPeaks> =
            runs.iter().filter_map(|r| r.peaks_for(spectrum)).collect();
        let rules = Rules::new(spectrum.resolution_hz);
        for peak in &mut spectrum.peaks {
            for c in &mut peak.candidates {
                c.evidence = evidence::test_all(&peak.peak, &c.line, &perturbed, &rules);
            }
        }
    }
}
