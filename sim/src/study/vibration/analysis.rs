//! Spectra of a run's fuselage signals: the dominant peaks, the once-per-revolution line
//! tracked at `Ω / 2π`, each peak's decay rate and window leakage, and each peak's
//! candidate lines (tested by [`super::evidence`]).

use std::f64::consts::PI;

use super::evidence::{self, Evidence, Support};
use super::leakage::{DecayingLine, Leakage, decay_rate, leakage_of};
use super::rotor::Line;
use super::runs::{Run, SignalId};
use crate::spectrum::{Peak, PeakOptions, Spectrum, SpectrumOptions, peak_near, peaks, spectrum};
use crate::study::StudyError;

/// How the spectra are taken.
#[derive(Clone, Debug, PartialEq)]
pub struct AnalysisOptions {
    /// Window, zero-padding, skip and detrending.
    pub spectrum: SpectrumOptions,
    /// Peak picking.
    pub peaks: PeakOptions,
    /// Highest frequency kept for the plotted spectra (Hz).
    pub plot_max_hz: f64,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            spectrum: SpectrumOptions {
                pad_factor: 8,
                skip: 0.5,
                ..SpectrumOptions::default()
            },
            peaks: PeakOptions {
                threshold: 0.01,
                max_peaks: 6,
                min_frequency_hz: 1.0,
                ..PeakOptions::default()
            },
            plot_max_hz: 100.0,
        }
    }
}

/// A candidate explanation of a peak: the line, and the evidence of the perturbed runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Attribution {
    /// The candidate line (label, frequency at the run's parameters, cause).
    pub line: Line,
    /// One entry per perturbed parameter (empty when the case was not perturbed).
    pub evidence: Vec<Evidence>,
}

impl Attribution {
    /// What the evidence says of the candidate ([`evidence::support`]).
    pub fn support(&self) -> Support {
        evidence::support(&self.evidence)
    }

    /// Whether at least one testable perturbation agrees and none counts against it.
    pub fn confirmed(&self) -> bool {
        self.support() == Support::Confirmed
    }
}

/// What the study concludes about a peak.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// A candidate line is near, at least one testable perturbation agrees with it and
    /// none refutes it: the peak carries that evidence.
    Explained,
    /// Candidates are near, but the perturbations refute every one of them.
    Unexplained,
    /// The peak is a side lobe of a stronger line (see [`super::leakage`]).
    Leakage,
    /// A candidate line is near, and no perturbation could test it (the case was not
    /// perturbed, or every predicted shift is below three bins) nor refuted them all.
    Untested,
    /// No candidate line is near the peak.
    NoCandidate,
}

impl Verdict {
    /// The lower-case name used in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Explained => "explained",
            Verdict::Unexplained => "unexplained",
            Verdict::Leakage => "leakage",
            Verdict::Untested => "untested",
            Verdict::NoCandidate => "no_candidate",
        }
    }
}

/// A peak and what may explain it.
#[derive(Clone, Debug, PartialEq)]
pub struct ExplainedPeak {
    /// The measured line.
    pub peak: Peak,
    /// Its decay rate over the record (1/s, [`super::leakage::decay_rate`]; 0 when it
    /// could not be measured).
    pub decay_per_s: f64,
    /// The stronger line it is a side lobe of, if it is one.
    pub leakage: Option<Leakage>,
    /// The candidate lines within the matching tolerance, nearest first.
    pub candidates: Vec<Attribution>,
}

impl ExplainedPeak {
    /// The study's verdict on the peak: leakage first (a side lobe is no line of its own,
    /// whatever is near it), then the candidates' evidence.
    pub fn verdict(&self) -> Verdict {
        if self.leakage.is_some() {
            Verdict::Leakage
        } else if self.candidates.is_empty() {
            Verdict::NoCandidate
        } else if self.candidates.iter().any(Attribution::confirmed) {
            Verdict::Explained
        } else if self
            .candidates
            .iter()
            .all(|c| c.support() == Support::Refuted)
        {
            Verdict::Unexplained
        } else {
            Verdict::Untested
        }
    }

    /// The explanation: the nearest confirmed candidate, only when the peak is explained.
    pub fn explanation(&self) -> Option<&Attribution> {
        match self.verdict() {
            Verdict::Explained => self.candidates.iter().find(|c| c.confirmed()),
            _ => None,
        }
    }

    /// The candidates the verdict concerns: the confirmed one when explained, else those
    /// not refuted (every one when all are).
    pub fn shown_candidates(&self) -> Vec<&Attribution> {
        if let Some(a) = self.explanation() {
            return vec![a];
        }
        let open: Vec<&Attribution> = self
            .candidates
            .iter()
            .filter(|c| c.support() != Support::Refuted)
            .collect();
        if open.is_empty() {
            self.candidates.iter().collect()
        } else {
            open
        }
    }

    /// A short label: the explanation, the untested candidates (`a ≈ b`), the stronger
    /// line of a side lobe, or what the verdict says.
    pub fn label(&self) -> String {
        let names = |v: Vec<&Attribution>| {
            let mut labels: Vec<&str> = Vec::new();
            for c in v {
                if !labels.contains(&c.line.label.as_str()) {
                    labels.push(&c.line.label);
                }
            }
            labels.join(" ≈ ")
        };
        match self.verdict() {
            Verdict::Explained | Verdict::Untested => names(self.shown_candidates()),
            Verdict::Leakage => self.leakage.map_or(String::new(), |l| {
                format!("side lobe of the {:.3} Hz line", l.of_hz)
            }),
            Verdict::Unexplained => format!(
                "unexplained (refuted: {})",
                names(self.candidates.iter().collect()).replace(" ≈ ", ", ")
            ),
            Verdict::NoCandidate => "no candidate".to_string(),
        }
    }
}

/// The spectrum of one signal.
#[derive(Clone, Debug, PartialEq)]
pub struct SignalSpectrum {
    /// Which signal.
    pub id: SignalId,
    /// The dominant peaks, largest first.
    pub peaks: Vec<ExplainedPeak>,
    /// A lenient pick of peaks (down to 0.1 % of the largest), in which a perturbed run's
    /// lines are tracked.
    pub tracking: Vec<Peak>,
    /// The line nearest `Ω / 2π` (within 1 Hz).
    pub one_p: Option<Peak>,
    /// Frequency resolution of the record (Hz).
    pub resolution_hz: f64,
    /// Frequencies (Hz) and amplitudes up to the plotting limit.
    pub curve: (Vec<f64>, Vec<f64>),
}

/// The lenient peak pick of [`SignalSpectrum::tracking`].
pub const TRACKING_PEAKS: PeakOptions = PeakOptions {
    threshold: 1e-3,
    min_separation_hz: None,
    max_peaks: 40,
    min_frequency_hz: 1.0,
};

/// The candidate lines within `tol_hz` of `f_hz`, nearest first.
pub fn candidates(lines: &[Line], f_hz: f64, tol_hz: f64) -> Vec<&Line> {
    let mut near: Vec<&Line> = lines
        .iter()
        .filter(|l| (l.frequency_hz - f_hz).abs() <= tol_hz)
        .collect();
    near.sort_by(|a, b| {
        (a.frequency_hz - f_hz)
            .abs()
            .total_cmp(&(b.frequency_hz - f_hz).abs())
    });
    near
}

/// The tolerance for matching a peak to a candidate line (Hz): three resolution bins,
/// at least 0.3 Hz.
pub fn match_tolerance(resolution_hz: f64) -> f64 {
    (3.0 * resolution_hz).max(0.3)
}

/// Analyses one signal of a run.
pub fn analyse_signal(
    run: &Run,
    id: SignalId,
    lines: &[Line],
    opts: &AnalysisOptions,
) -> Result<SignalSpectrum, StudyError> {
    let dt = run.spec.dt_out;
    let spec: Spectrum = spectrum(run.signal(id), dt, &opts.spectrum)
        .map_err(|e| format!("{}: {} spectrum: {e}", run.spec.name, id.column()))?;
    let tol = match_tolerance(spec.resolution_hz());
    let samples = run.signal(id);
    let measured: Vec<DecayingLine> = peaks(&spec, &opts.peaks)
        .into_iter()
        .map(|peak| DecayingLine {
            peak,
            decay_per_s: decay_rate(samples, dt, &opts.spectrum, peak.frequency_hz).unwrap_or(0.0),
        })
        .collect();
    let found = measured
        .iter()
        .map(|m| ExplainedPeak {
            peak: m.peak,
            decay_per_s: m.decay_per_s,
            leakage: leakage_of(&m.peak, &measured, samples.len(), dt, &opts.spectrum),
            candidates: candidates(lines, m.peak.frequency_hz, tol)
                .into_iter()
                .map(|line| Attribution {
                    line: line.clone(),
                    evidence: Vec::new(),
                })
                .collect(),
        })
        .collect();
    let tracking = peaks(&spec, &TRACKING_PEAKS);
    let one_p = peak_near(&spec, run.omega / (2.0 * PI), 1.0);
    let keep = spec
        .freqs
        .iter()
        .take_while(|&&f| f <= opts.plot_max_hz)
        .count();
    Ok(SignalSpectrum {
        id,
        peaks: found,
        tracking,
        one_p,
        resolution_hz: spec.resolution_hz(),
        curve: (spec.freqs[..keep].to_vec(), spec.amps[..keep].to_vec()),
    })
}

/// Analyses every signal of a run.
pub fn analyse(
    run: &Run,
    lines: &[Line],
    opts: &AnalysisOptions,
) -> Result<Vec<SignalSpectrum>, StudyError> {
    SignalId::all()
        .into_iter()
        .map(|id| analyse_signal(run, id, lines, opts))
        .collect()
}

/// The coefficient of determination of the least-squares line through `(x, y)`, with the
/// slope and intercept.
pub fn linear_fit(x: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let syy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    let intercept = my - slope * mx;
    let ss_res: f64 = x
        .iter()
        .zip(y)
        .map(|(a, b)| (b - intercept - slope * a).powi(2))
        .sum();
    let r2 = if syy > 0.0 { 1.0 - ss_res / syy } else { 1.0 };
    (r2, slope, intercept)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn candidates_nearest_first_within_the_tolerance() {
        let line = |label: &str, f: f64| Line {
            label: label.into(),
            frequency_hz: f,
            cause: String::new(),
        };
        let lines = vec![line("a", 10.0), line("b", 10.4), line("c", 11.0)];
        let near: Vec<&str> = candidates(&lines, 10.3, 0.5)
            .iter()
            .map(|l| l.label.as_str())
            .collect();
        assert_eq!(near, ["b", "a"]);
        assert!(candidates(&lines, 12.0, 0.5).is_empty());
    }

    #[test]
    fn explained_needs_evidence_and_leakage_comes_first() {
        use crate::study::vibration::evidence::Outcome;
        let ev = |outcome| Evidence {
            parameter: "Omega".into(),
            delta: 5.0,
            predicted_shift_hz: Some(0.8),
            measured_shift_hz: Some(0.8),
            amplitude_ratio: None,
            outcome,
        };
        let cand = |label: &str, evidence: Vec<Evidence>| Attribution {
            line: Line {
                label: label.into(),
                frequency_hz: 28.3,
                cause: String::new(),
            },
            evidence,
        };
        let mut p = ExplainedPeak {
            peak: Peak {
                frequency_hz: 28.3,
                amplitude: 1.0,
                phase: 0.0,
            },
            decay_per_s: 0.0,
            leakage: None,
            candidates: vec![cand("1P", vec![ev(Outcome::Untestable)])],
        };
        // Near a candidate, but nothing could test it: untested, no explanation.
        assert_eq!(p.verdict(), Verdict::Untested);
        assert!(p.explanation().is_none());
        p.candidates = vec![cand("1P", Vec::new())];
        assert_eq!(p.verdict(), Verdict::Untested);
        // One testable perturbation agrees: explained, and the explanation carries it.
        p.candidates = vec![cand(
            "1P",
            vec![ev(Outcome::Untestable), ev(Outcome::Agrees)],
        )];
        assert_eq!(p.verdict(), Verdict::Explained);
        assert!(
            p.explanation()
                .unwrap()
                .evidence
                .iter()
                .any(Evidence::agrees)
        );
        // One against it: refuted; all refuted: unexplained.
        p.candidates = vec![cand("1P", vec![ev(Outcome::Agrees), ev(Outcome::Lost)])];
        assert_eq!(p.verdict(), Verdict::Unexplained);
        // A side lobe is leakage whatever is near it.
        p.candidates = vec![cand("1P", vec![ev(Outcome::Agrees)])];
        p.leakage = Some(Leakage {
            of_hz: 27.8,
            of_amplitude: 100.0,
            decay_per_s: 0.0,
            expected_amplitude: 1.0,
        });
        assert_eq!(p.verdict(), Verdict::Leakage);
        assert_eq!(p.verdict().name(), "leakage");
    }

    #[test]
    fn fit_of_exact_and_noisy_lines() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let (r2, b, a) = linear_fit(&x, &[1.0, 3.0, 5.0, 7.0]);
        assert!((r2 - 1.0).abs() < 1e-15 && (b - 2.0).abs() < 1e-15 && (a - 1.0).abs() < 1e-15);
        // y = x + (1, -1, -1, 1): the residual is orthogonal to the line; R² = 1 - 4 / 9.
        let (r2, b, _) = linear_fit(&x, &[1.0, 0.0, 1.0, 4.0]);
        assert!((b - 1.0).abs() < 1e-15);
        assert!((r2 - (1.0 - 4.0 / 9.0)).abs() < 1e-12, "{r2}");
    }
}
