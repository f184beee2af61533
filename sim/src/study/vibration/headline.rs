//! The report's opening: the model as it is beside the paper's own setup, what each
//! case's steady state does, the strongest Z lines with what the evidence says of them,
//! the 16.36 Hz question and the 2P line.

use std::f64::consts::PI;
use std::fmt::Write;

use super::analysis::{ExplainedPeak, Verdict};
use super::report::{cell, num};
use super::runs::{Axis, SignalId};
use super::summary::{PAPER_Z_HZ, two_p_scaling};
use super::{CaseResult, VibrationStudy};

/// The cases of the side-by-side table, in order.
const HEADLINE_CASES: [&str; 7] = [
    "main_rotor_only",
    "imbalance_0p5g",
    "paper_double",
    "paper_imbalance",
    "ground",
    "ground_paper_imbalance",
    "paper_literal",
];

/// What a case's steady state does, in words.
fn steady_state(case: &CaseResult) -> String {
    match (&case.run.orbit, &case.run.orbit_error) {
        (Some(o), _) => {
            let m = o.max_modulus();
            format!(
                "periodic, max \\|μ\\| = {} ({})",
                num(m),
                if m <= crate::linear::periodic::STABLE_MODULUS {
                    "stable"
                } else {
                    "unstable"
                }
            )
        }
        (None, Some(_)) => "no periodic orbit found".into(),
        (None, None) => "not searched".into(),
    }
}

/// The three strongest Z peaks with their labels.
fn z_lines(case: &CaseResult) -> String {
    let Some(z) = case.spectrum(SignalId::cm_position(Axis::Z)) else {
        return "—".into();
    };
    z.peaks
        .iter()
        .take(3)
        .map(|p| {
            format!(
                "{} Hz ({})",
                num(p.peak.frequency_hz),
                cell(&short_label(p))
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// A peak's label with its verdict when it was tested.
fn short_label(p: &ExplainedPeak) -> String {
    match p.verdict() {
        Verdict::Explained => format!("{}, confirmed", p.label()),
        Verdict::Untested => format!("{}, untested", p.label()),
        Verdict::Unexplained => "unexplained".into(),
        Verdict::Leakage => p.label(),
        Verdict::NoCandidate => "no candidate".into(),
    }
}

/// Writes the headline section.
pub fn headline(s: &mut String, study: &VibrationStudy) {
    let _ = writeln!(s, "## The model as it is and the paper's setup\n");
    let _ = writeln!(
        s,
        "Each case runs in a configuration: `hover` (the model as it is: free, gravity balanced \
         by the thrust, the air's damping, the attitude held by the flight controller), `ground` \
         (on the skids with gravity on, contacts that only push) or `paper_literal` (the paper's \
         simulation: free in space, no air, no controller). \"Tumbles at\": the first time \
         pitch or roll exceeds 30°.\n"
    );
    let _ = writeln!(
        s,
        "| case | steady state | tumbles at | X 1P amplitude (m) | strongest Z lines |\n|---|---|---|---|---|"
    );
    for name in HEADLINE_CASES {
        let Some(case) = study.case(name) else {
            continue;
        };
        let x = case.spectrum(SignalId::cm_position(Axis::X));
        let _ = writeln!(
            s,
            "| `{name}` — {} | {} | {} | {} | {} |",
            cell(&case.title),
            steady_state(case),
            case.run
                .motion
                .tumble_time
                .map_or("never".to_string(), |t| format!("{} s", num(t))),
            x.and_then(|x| x.one_p)
                .map_or("—".to_string(), |p| num(p.amplitude)),
            z_lines(case)
        );
    }
    s.push('\n');
    sixteen_hz(s, study);
    two_p(s, study);
}

/// Where a Z line near the paper's 16.36 Hz appears, and what it is.
fn sixteen_hz(s: &mut String, study: &VibrationStudy) {
    let target = PAPER_Z_HZ[0];
    let _ = writeln!(
        s,
        "**The 16.36 Hz line.** The strongest Z line within 1 Hz of {target} Hz in each case, against \
         the case's 1P line on Z (`kanesim study stability` maps where it appears over the roll \
         inertia and the imbalance):\n"
    );
    for case in &study.cases {
        let Some(z) = case.spectrum(SignalId::cm_position(Axis::Z)) else {
            continue;
        };
        let Some(p) = z
            .peaks
            .iter()
            .filter(|p| (p.peak.frequency_hz - target).abs() <= 1.0)
            .max_by(|a, b| a.peak.amplitude.total_cmp(&b.peak.amplitude))
        else {
            continue;
        };
        let ratio = z.one_p.map_or(f64::NAN, |o| p.peak.amplitude / o.amplitude);
        let why = match p.explanation() {
            Some(a) => format!(": {}", a.line.cause),
            None => sideband_words(case, p),
        };
        let _ = writeln!(
            s,
            "- `{}`: {} Hz, {} × the 1P line; {}{}",
            case.name,
            num(p.peak.frequency_hz),
            num(ratio),
            short_label(p),
            why
        );
    }
    s.push('\n');
}

/// For a line no candidate explains: whether its mirror about 1P (`2·1P − f`) is also a
/// Z peak of the case, i.e. whether it is one of a pair of 1P sidebands at `±Δ`.
fn sideband_words(case: &CaseResult, p: &ExplainedPeak) -> String {
    let nearest = case
        .lines
        .iter()
        .min_by(|a, b| {
            (a.frequency_hz - p.peak.frequency_hz)
                .abs()
                .total_cmp(&(b.frequency_hz - p.peak.frequency_hz).abs())
        })
        .map_or(String::new(), |l| {
            format!(
                " (the nearest candidate: {} at {} Hz)",
                cell(&l.label),
                num(l.frequency_hz)
            )
        });
    let Some(z) = case.spectrum(SignalId::cm_position(Axis::Z)) else {
        return nearest;
    };
    let one_p = case.run.omega / (2.0 * PI);
    let mirror = 2.0 * one_p - p.peak.frequency_hz;
    let tol = super::analysis::match_tolerance(z.resolution_hz);
    match z
        .tracking
        .iter()
        .find(|q| (q.frequency_hz - mirror).abs() <= tol)
    {
        Some(q) => format!(
            "; with the Z line at {} Hz it is a pair of 1P sidebands at ±{} Hz (a modulation of \
             the 1P response at that frequency), which no candidate line explains{nearest}",
            num(q.frequency_hz),
            num((q.frequency_hz - p.peak.frequency_hz) / 2.0)
        ),
        None => nearest,
    }
}

/// The 2P line on Z and how it scales with the imbalance.
fn two_p(s: &mut String, study: &VibrationStudy) {
    let two_p_hz = 2.0 * study.rotor.omega / (2.0 * PI);
    let main_2p = study
        .case("main_rotor_only")
        .and_then(|c| c.spectrum(SignalId::cm_position(Axis::Z)))
        .and_then(|z| {
            z.peaks
                .iter()
                .find(|p| (p.peak.frequency_hz - two_p_hz).abs() < 0.5)
        })
        .map_or("not among the main case's Z peaks".to_string(), |p| {
            format!("in the main case: {}", short_label(p))
        });
    match two_p_scaling(study) {
        Some(k) => {
            let _ = writeln!(
                s,
                "**The 2P line** ({} Hz) on Z, {main_2p}. Between the main case and \
                 `imbalance_0p5g` its amplitude grows as the imbalance to the power {}: a line \
                 linear in the imbalance would give 1, one of second order (a product of two \
                 1P motions) 2.\n",
                num(two_p_hz),
                num(k)
            );
        }
        None => {
            let _ = writeln!(
                s,
                "**The 2P line** ({} Hz) on Z, {main_2p}; it is not found in both the main                  case and `imbalance_0p5g`.\n",
                num(two_p_hz)
            );
        }
    }
}
