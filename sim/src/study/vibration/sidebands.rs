//! Amplitude-dependent sidebands of the 1P line. A free fuselage carrying an imbalanced
//! rotor wobbles (rocks in roll and pitch) at a frequency that depends on the amplitude
//! of the motion, not only on the parameters, so no linear (Floquet or closed-form)
//! frequency predicts it. The wobble modulates the 1P response and puts lines at
//! `1P ± f_wobble`. The candidate is built from the run itself: `f_wobble` is the dominant
//! line of the fuselage's roll and pitch spectra below [`WOBBLE_MAX_OF_ONE_P`] × 1P
//! (analysed like the other signals), and 1P is the run's measured once-per-revolution
//! line (the strongest line of the fuselage's x position within 1 Hz of `Ω / 2π`; a
//! yawing fuselage moves it off `Ω / 2π`). In a perturbed run the candidate is rebuilt
//! from that run's own lines, so its prediction moves with the run.

use std::f64::consts::PI;

use super::analysis::{AnalysisOptions, TRACKING_PEAKS};
use super::evidence::MIN_SHIFT_BINS;
use super::names;
use super::rotor::Line;
use super::runs::{Axis, Run, SignalId};
use crate::spectrum::{Peak, peak_near, peaks, spectrum};

/// The wobble is sought below this fraction of the 1P frequency.
pub const WOBBLE_MAX_OF_ONE_P: f64 = 0.8;

/// Where a perturbed run looks for its wobble: near the unperturbed run's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WobbleHint {
    /// The unperturbed run's wobble (Hz).
    pub near_hz: f64,
    /// The tracking window's share of it (the relative size of the perturbation; the
    /// window adds three bins, as the peaks' tracking does).
    pub fraction: f64,
}

/// The dominant low-frequency line of the attitude angles `series` (sampled every `dt`):
/// the largest peak (in radians) among them between the peak pick's lowest frequency and
/// [`WOBBLE_MAX_OF_ONE_P`] × `one_p_hz` — with a `hint`, only within its window (a
/// perturbed run's wobble is the continuation of the unperturbed one, not whichever line
/// of a tumbling fuselage is largest).
pub fn wobble_in(
    series: &[&[f64]],
    dt: f64,
    opts: &AnalysisOptions,
    one_p_hz: f64,
    hint: Option<WobbleHint>,
) -> Option<Peak> {
    let pick = crate::spectrum::PeakOptions {
        min_frequency_hz: opts.peaks.min_frequency_hz,
        ..TRACKING_PEAKS
    };
    series
        .iter()
        .filter_map(|x| spectrum(x, dt, &opts.spectrum).ok())
        .flat_map(|s| {
            let window = hint.map(|h| {
                (
                    h.near_hz,
                    h.fraction * h.near_hz + MIN_SHIFT_BINS * s.resolution_hz(),
                )
            });
            peaks(&s, &pick)
                .into_iter()
                .filter(move |p| window.is_none_or(|(f, w)| (p.frequency_hz - f).abs() <= w))
        })
        .filter(|p| p.frequency_hz < WOBBLE_MAX_OF_ONE_P * one_p_hz)
        .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
}

/// The measured 1P line of a run (Hz): the strongest line of the fuselage mass centre's
/// x position within 1 Hz of `Ω / 2π`, or `Ω / 2π` when there is none.
pub fn measured_one_p(run: &Run, opts: &AnalysisOptions) -> f64 {
    let nominal = run.omega / (2.0 * PI);
    let x = run.signal(SignalId::cm_position(Axis::X));
    spectrum(x, run.spec.dt_out, &opts.spectrum)
        .ok()
        .and_then(|s| peak_near(&s, nominal, 1.0))
        .map_or(nominal, |p| p.frequency_hz)
}

/// The wobble of a run: [`wobble_in`] over its fuselage pitch and roll.
pub fn wobble(run: &Run, opts: &AnalysisOptions, hint: Option<WobbleHint>) -> Option<Peak> {
    let series: Vec<&[f64]> = [names::ANGLES[1], names::ANGLES[2]]
        .iter()
        .filter_map(|n| run.angle(n))
        .collect();
    wobble_in(&series, run.spec.dt_out, opts, run.omega / (2.0 * PI), hint)
}

/// The candidate lines of a wobble at `wobble_hz` beside the measured 1P line at
/// `one_p_hz`: the two sidebands and the wobble itself.
pub fn sideband_lines(one_p_hz: f64, wobble_hz: f64) -> Vec<Line> {
    let cause = |what: &str| {
        format!(
            "{what} of the fuselage's wobble (f_w = {wobble_hz:.3} Hz, the dominant line of this \
             run's roll and pitch, amplitude-dependent; 1P = {one_p_hz:.3} Hz as measured)"
        )
    };
    vec![
        Line {
            label: "1P − f_w".into(),
            frequency_hz: one_p_hz - wobble_hz,
            cause: cause("the lower 1P sideband"),
        },
        Line {
            label: "1P + f_w".into(),
            frequency_hz: one_p_hz + wobble_hz,
            cause: cause("the upper 1P sideband"),
        },
        Line {
            label: "f_w".into(),
            frequency_hz: wobble_hz,
            cause: cause("the line"),
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::vibration::evidence::{Outcome, PerturbedPeaks, Rules, test};

    const DT: f64 = 1e-3;

    fn tone(parts: &[(f64, f64)]) -> Vec<f64> {
        (0..5000)
            .map(|k| {
                let t = k as f64 * DT;
                parts
                    .iter()
                    .map(|(a, f)| a * (2.0 * PI * f * t).cos())
                    .sum()
            })
            .collect()
    }

    fn study_peaks(x: &[f64], opts: &AnalysisOptions) -> (Vec<Peak>, f64) {
        let s = spectrum(x, DT, &opts.spectrum).unwrap();
        (peaks(&s, &TRACKING_PEAKS), s.resolution_hz())
    }

    #[test]
    fn the_sideband_candidate_moves_with_the_run_s_own_wobble() {
        // Roll wobbles at 12.02 Hz (with some 1P in it); Z carries the 1P line and its
        // lower sideband at 28.67 − 12.02 = 16.65 Hz. In the "perturbed" run the wobble is
        // at 11.0 Hz (a larger amplitude) and the sideband at 17.67 Hz.
        let opts = AnalysisOptions::default();
        let one_p = 28.67;
        let run = |f_w: f64| {
            let roll = tone(&[(0.2, f_w), (0.01, one_p)]);
            let w = wobble_in(&[&roll], DT, &opts, one_p, None).expect("a wobble");
            let (z, res) = study_peaks(&tone(&[(1.0, one_p), (0.3, one_p - f_w)]), &opts);
            (w, z, res)
        };
        let (w0, z0, res) = run(12.02);
        let (w1, z1, _) = run(11.0);
        assert!((w0.frequency_hz - 12.02).abs() < 0.01, "{w0:?}");
        let lines0 = sideband_lines(one_p, w0.frequency_hz);
        let base = *z0
            .iter()
            .find(|p| (p.frequency_hz - 16.65).abs() < 0.05)
            .expect("the sideband");
        let perturbed = PerturbedPeaks {
            parameter: "Ixx_f".into(),
            delta: 0.011,
            removal: false,
            window_fraction: 0.5,
            lines: sideband_lines(one_p, w1.frequency_hz),
            peaks: z1,
        };
        let rules = Rules::new(res);
        let e = test(&base, &lines0[0], &perturbed, &rules);
        assert_eq!(e.outcome, Outcome::Agrees, "{e:?}");
        assert!((e.predicted_shift_hz.unwrap() - 1.02).abs() < 0.02, "{e:?}");
        // A fixed line at the same place (a linear frequency the perturbation does not
        // move) is refuted by the same run.
        let fixed = Line {
            label: "linear".into(),
            frequency_hz: base.frequency_hz,
            cause: String::new(),
        };
        let mut fixed_run = perturbed.clone();
        fixed_run.lines = vec![fixed.clone()];
        let e = test(&base, &fixed, &fixed_run, &rules);
        assert_eq!(e.outcome, Outcome::Refutes, "{e:?}");
    }

    #[test]
    fn a_perturbed_run_s_wobble_continues_the_unperturbed_one() {
        // Roll with a 12.0 Hz wobble and a larger 4.4 Hz line (a tumbling fuselage has
        // several): the largest is 4.4 Hz, the continuation of a 12.02 Hz wobble under a
        // 3 % change is the 12.0 Hz one.
        let opts = AnalysisOptions::default();
        let roll = tone(&[(0.1, 12.0), (0.3, 4.4)]);
        let largest = wobble_in(&[&roll], DT, &opts, 28.67, None).unwrap();
        assert!((largest.frequency_hz - 4.4).abs() < 0.01, "{largest:?}");
        let hint = WobbleHint {
            near_hz: 12.02,
            fraction: 0.05,
        };
        let near = wobble_in(&[&roll], DT, &opts, 28.67, Some(hint)).unwrap();
        assert!((near.frequency_hz - 12.0).abs() < 0.01, "{near:?}");
    }
}
