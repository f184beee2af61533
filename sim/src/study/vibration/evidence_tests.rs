//! The attribution machinery on systems whose lines are known in closed form: it must
//! confirm the right mechanism and refute a wrong one.

use std::f64::consts::PI;

use super::*;
use crate::integrate::Options;
use crate::model::{EngineChoice, load_source};
use crate::simulate::{SimOptions, simulate};
use crate::spectrum::{PeakOptions, SpectrumOptions, peaks, spectrum};

/// A mass on a spring, released from a displacement: one line at sqrt(k/m)/2π.
const SPRING_MASS: &str = "model spring_mass \"mass on a spring\"
gravity off
param m = 0.5 kg
param k = 200 N/m
body b {
  parent N
  joint  prismatic x coord x speed v
  spring k
  mass   m
}
init x = 0.01
";

/// A point-mass blade lagging on a hub driven at Omega: its tip, seen from the ground,
/// moves at Omega with side lines at Omega ± nu, nu² = k/(m r²) + Omega² e/r.
const LAGGING_BLADE: &str = "model lagging_blade \"driven hub, one lagging blade\"
gravity off
param Omega = 30 rad/s
param e = 0.05 m
param r = 0.5 m
param m = 0.1 kg
param k = 5 N*m/rad
body hub {
  parent N
  joint  revolute z coord psi driven Omega*t
}
body blade {
  parent hub
  at     (e, 0, 0)
  joint  lag coord xi
  spring k
  mass   m
  cm     (r, 0, 0)
}
init xi = 0.05
output x_tip = pos(blade.cm).x in N
";

const T_END: f64 = 12.0;
const DT: f64 = 2e-3;

/// The peaks of `column` in a run of `text` with `overrides`, and the record's resolution.
fn run_peaks(text: &str, column: &str, overrides: &[(&str, f64)]) -> (Vec<Peak>, f64) {
    let mut model = load_source(text, "test.mdl", EngineChoice::Interpreted).unwrap();
    let ir = model.ir().clone();
    for (name, value) in overrides {
        model.values_mut().set(&ir, name, *value).unwrap();
    }
    let opts = SimOptions {
        t0: 0.0,
        t_end: T_END,
        dt_out: DT,
        integrator: Options {
            rtol: 1e-10,
            atol: 1e-12,
            ..Options::default()
        },
        progress: false,
        signals: Vec::new(),
        input_series: Vec::new(),
    };
    let traj = simulate(model.as_mut(), &opts).unwrap();
    let samples = traj.series(column).unwrap();
    let spec = spectrum(
        &samples,
        DT,
        &SpectrumOptions {
            pad_factor: 8,
            ..SpectrumOptions::default()
        },
    )
    .unwrap();
    let picked = peaks(
        &spec,
        &PeakOptions {
            threshold: 1e-3,
            max_peaks: 20,
            min_frequency_hz: 0.5,
            ..PeakOptions::default()
        },
    );
    (picked, spec.resolution_hz())
}

fn line(label: &str, frequency_hz: f64) -> Line {
    Line {
        label: label.into(),
        frequency_hz,
        cause: String::new(),
    }
}

/// The natural frequency of the spring–mass (Hz).
fn spring_mass_hz(k: f64, m: f64) -> f64 {
    (k / m).sqrt() / (2.0 * PI)
}

/// A perturbed run of the tests (a step, the window of its relative size).
fn perturbed(
    parameter: &str,
    base: f64,
    value: f64,
    lines: Vec<Line>,
    peaks: Vec<Peak>,
) -> PerturbedPeaks {
    PerturbedPeaks {
        parameter: parameter.into(),
        delta: value - base,
        removal: false,
        window_fraction: window_fraction(base, value - base),
        lines,
        peaks,
    }
}

/// Base peak, perturbed peaks for k +40 % and m +40 % (shifts of about 4.6 and 3.9
/// bins), and the rules of the record.
fn spring_mass_runs(
    lines_at: impl Fn(f64, f64) -> Vec<Line>,
) -> (Peak, Line, Vec<PerturbedPeaks>, Rules) {
    let (k, m) = (200.0, 0.5);
    let (base_peaks, res) = run_peaks(SPRING_MASS, "x", &[]);
    let base = base_peaks[0];
    let base_line = lines_at(k, m)[0].clone();
    let mut runs = Vec::new();
    for (name, k1, m1) in [("k", 1.4 * k, m), ("m", k, 1.4 * m)] {
        let (value, nominal) = if name == "k" { (k1, k) } else { (m1, m) };
        let (p, _) = run_peaks(SPRING_MASS, "x", &[(name, value)]);
        runs.push(perturbed(name, nominal, value, lines_at(k1, m1), p));
    }
    (base, base_line, runs, Rules::new(res))
}

#[test]
fn a_spring_mass_line_is_confirmed_by_its_stiffness_and_mass() {
    let (base, l, runs, rules) =
        spring_mass_runs(|k, m| vec![line("sqrt(k/m)", spring_mass_hz(k, m))]);
    assert!(
        (base.frequency_hz - l.frequency_hz).abs() < 0.01,
        "{base:?}"
    );
    let ev = test_all(&base, &l, &runs, &rules);
    assert_eq!(support(&ev), Support::Confirmed);
    for e in &ev {
        assert!(e.agrees(), "{e:?}");
        // sqrt(1.4) - 1 = +18.32 % for k, 1/sqrt(1.4) - 1 = -15.48 % for m.
        let expected = if e.parameter == "k" { 0.1832 } else { -0.1548 };
        assert!(
            (e.predicted_shift_hz.unwrap() / base.frequency_hz - expected).abs() < 1e-3,
            "{e:?}"
        );
    }
}

#[test]
fn a_wrong_dependence_is_refuted() {
    // A "line" proportional to k (not to its square root) at the same frequency: its
    // predicted shift under k +40 % is more than twice the measured one.
    let f0 = spring_mass_hz(200.0, 0.5);
    let (base, l, runs, rules) = spring_mass_runs(|k, _m| vec![line("k-linear", f0 * k / 200.0)]);
    let ev = test_all(&base, &l, &runs, &rules);
    assert_eq!(ev[0].outcome, Outcome::Refutes, "{:?}", ev[0]);
    // And it does not depend on m at all (no predicted shift), while the peak moves by
    // more than three bins: refuted again.
    assert_eq!(ev[1].predicted_shift_hz, Some(0.0));
    assert_eq!(ev[1].outcome, Outcome::Refutes, "{:?}", ev[1]);
    assert_eq!(support(&ev), Support::Refuted);
}

/// The lag frequency of the point-mass blade (rad/s).
fn lag_nu(omega: f64, k: f64) -> f64 {
    let (e, r, m) = (0.05, 0.5, 0.1);
    (k / (m * r * r) + omega * omega * e / r).sqrt()
}

/// Lines of the lagging blade at (Omega, k): 1P and the two lag side lines.
fn blade_lines(omega: f64, k: f64) -> Vec<Line> {
    let nu = lag_nu(omega, k);
    let hz = |w: f64| w / (2.0 * PI);
    vec![
        line("1P", hz(omega)),
        line("Ω + ν_ζ", hz(omega + nu)),
        line("|Ω − ν_ζ|", hz((omega - nu).abs())),
    ]
}

#[test]
fn the_lag_side_lines_of_a_driven_blade_follow_the_spring_and_the_speed() {
    let (omega, k) = (30.0, 5.0);
    let (base_peaks, res) = run_peaks(LAGGING_BLADE, "x_tip", &[]);
    let mut runs = Vec::new();
    // Omega +10 % and k +50 %: every line's predicted shift is at least 3 bins.
    for (name, w1, k1) in [("Omega", 1.1 * omega, k), ("k", omega, 1.5 * k)] {
        let (value, nominal) = if name == "k" { (k1, k) } else { (w1, omega) };
        let (p, _) = run_peaks(LAGGING_BLADE, "x_tip", &[(name, value)]);
        runs.push(perturbed(name, nominal, value, blade_lines(w1, k1), p));
    }
    let rules = Rules::new(res);
    let lines = blade_lines(omega, k);
    for l in &lines {
        let base = base_peaks
            .iter()
            .find(|p| (p.frequency_hz - l.frequency_hz).abs() < 3.0 * res)
            .unwrap_or_else(|| panic!("no peak at {} ({:?})", l.frequency_hz, base_peaks));
        let ev = test_all(base, l, &runs, &rules);
        // 1P does not depend on the spring: that perturbation cannot test it.
        for e in &ev {
            let expected = if l.label == "1P" && e.parameter == "k" {
                Outcome::Untestable
            } else {
                Outcome::Agrees
            };
            assert_eq!(e.outcome, expected, "{}: {e:?}", l.label);
        }
        assert_eq!(support(&ev), Support::Confirmed, "{}", l.label);
    }
    // The regressive line named as the progressive one moved to its frequency: the speed
    // moves both the same way, but the spring moves them apart, so the spring refutes it.
    let regressive = &lines[2];
    let base = base_peaks
        .iter()
        .find(|p| (p.frequency_hz - regressive.frequency_hz).abs() < 3.0 * res)
        .unwrap();
    let mut wrong = lines[1].clone();
    wrong.frequency_hz = regressive.frequency_hz;
    let shifted: Vec<PerturbedPeaks> = runs
        .iter()
        .map(|r| {
            let mut r = r.clone();
            let moved = blade_lines(
                if r.parameter == "Omega" {
                    1.1 * omega
                } else {
                    omega
                },
                if r.parameter == "k" { 1.5 * k } else { k },
            );
            // The wrong line keeps its own dependence, shifted to start at the peak.
            for l in &mut r.lines {
                if l.label == wrong.label {
                    l.frequency_hz =
                        moved[1].frequency_hz - lines[1].frequency_hz + regressive.frequency_hz;
                }
            }
            r
        })
        .collect();
    let ev = test_all(base, &wrong, &shifted, &rules);
    let spring = ev.iter().find(|e| e.parameter == "k").unwrap();
    assert_eq!(spring.outcome, Outcome::Refutes, "{spring:?}");
}

#[test]
fn tolerance_and_tracking_rules() {
    let tol = Tolerance {
        relative: 0.2,
        absolute_hz: 0.01,
    };
    assert!(tol.agrees(1.0, 1.19) && !tol.agrees(1.0, 1.21));
    assert!(tol.agrees(0.0, 0.009) && !tol.agrees(0.0, 0.02));
    let base = p(10.0, 1.0);
    let peaks = [p(10.3, 0.1), p(10.6, 0.9), p(9.0, 1.0)];
    // The small peak nearby is not the line; the big one within the window is.
    assert_eq!(
        tracked(&base, &peaks, 0.8).map(|q| q.frequency_hz),
        Some(10.6)
    );
    assert!(tracked(&base, &peaks, 0.5).is_none());
    let lines = [line("F", 3.0), line("F", 5.0), line("G", 4.0)];
    assert_eq!(
        recomputed(&line("F", 4.6), &lines).map(|l| l.frequency_hz),
        Some(5.0)
    );
    // The window follows the size of the change, never the prediction.
    assert_eq!(window_fraction(100.0, 2.0), 0.05);
    assert_eq!(window_fraction(100.0, -20.0), 0.2);
    assert_eq!(window_fraction(0.0, 5.0), MAX_RELATIVE);
}

fn p(f: f64, a: f64) -> Peak {
    Peak {
        frequency_hz: f,
        amplitude: a,
        phase: 0.0,
    }
}

/// A synthetic perturbed run: the candidate `label` moved to `line_hz`, the peak to
/// `peak_hz` (same amplitude).
fn moved(label: &str, line_hz: f64, peak_hz: f64) -> PerturbedPeaks {
    PerturbedPeaks {
        parameter: "k_flap".into(),
        delta: 200.0,
        removal: false,
        window_fraction: 0.1,
        lines: vec![line(label, line_hz)],
        peaks: vec![p(peak_hz, 1.0)],
    }
}

#[test]
fn a_predicted_shift_under_three_bins_is_untested() {
    // Resolution 0.222 Hz (4.5 s): three bins are 0.667 Hz. A candidate predicted to move
    // by 0.002 Hz "agrees" with a peak that does not move under any tolerance of a bin or
    // more; by the sizing rule it is untested, never confirmed.
    let rules = Rules::new(1.0 / 4.5);
    let base = p(20.0, 1.0);
    let l = line("ν_β", 20.0);
    let e = test(&base, &l, &moved("ν_β", 20.002, 20.0), &rules);
    assert!(rules.tolerance.agrees(0.002, 0.0));
    assert_eq!(e.outcome, Outcome::Untestable, "{e:?}");
    assert_eq!(support(&[e]), Support::Untested);
    // The same candidate predicted to move by 0.8 Hz (3.6 bins): confirmed when the
    // peak follows, refuted when it stays.
    let e = test(&base, &l, &moved("ν_β", 20.8, 20.79), &rules);
    assert_eq!(e.outcome, Outcome::Agrees, "{e:?}");
    let e = test(&base, &l, &moved("ν_β", 20.8, 20.0), &rules);
    assert_eq!(e.outcome, Outcome::Refutes, "{e:?}");
    // Just under three bins: untested again.
    let e = test(&base, &l, &moved("ν_β", 20.66, 20.66), &rules);
    assert_eq!(e.outcome, Outcome::Untestable, "{e:?}");
    // A prediction whose peak is gone counts against it.
    let mut gone = moved("ν_β", 20.8, 20.0);
    gone.peaks.clear();
    assert_eq!(test(&base, &l, &gone, &rules).outcome, Outcome::Lost);
}

#[test]
fn perturbations_are_enlarged_to_three_bins_within_their_bound() {
    // The flap line of a blade: ν_β² = Ω² (1 + e S / I) + k / I.
    let (w, e_h, m, l) = (177.93, 0.07, 0.121, 0.55);
    let f = |k: f64| crate::study::helicopter::rotor::flap_frequency(w, e_h, m, l, k) / (2.0 * PI);
    let target = Rules::new(1.0 / 4.5).min_shift_hz();
    // A stiff flap spring (2000 N m/rad) stepped by 1 %: 0.28 Hz, under three bins.
    let (k0, step) = (2000.0, Perturbation::new("k_flap", 0.01));
    let d0 = step.first_delta(k0).unwrap();
    assert_eq!(d0, 20.0);
    let s0 = f(k0 + d0) - f(k0);
    assert!(s0 > 0.0 && s0 < target, "{s0}");
    // Linear extrapolation with the margin, below the bound: the enlarged step reaches
    // three bins in the closed form too.
    let d1 = step.enlarged(k0, d0, s0, target).unwrap();
    assert!((d1 - d0 * ENLARGEMENT_MARGIN * target / s0).abs() < 1e-9);
    assert!(
        d1 < MAX_RELATIVE * k0 && f(k0 + d1) - f(k0) >= target,
        "{d1}"
    );
    // Just reachable: a line that needs 45 % of the value gets the bound (the margin
    // is capped), and no more after it.
    let d_b = step
        .enlarged(k0, d0, target * d0 / (0.45 * k0), target)
        .unwrap();
    assert_eq!(d_b, MAX_RELATIVE * k0);
    assert!(step.enlarged(k0, d_b, target / 2.0, target).is_none());
    // A soft flap spring (5 N m/rad, centrifugal stiffening dominates) stepped by 10 %:
    // 0.017 Hz; three bins would need about four times the value, beyond the bound: no
    // rerun, and at the bound itself the closed form is indeed still under three bins.
    // The spring cannot test the flap line (untested, never agreeing).
    let (k0, step) = (5.0, Perturbation::new("k_flap", 0.1));
    let d0 = step.first_delta(k0).unwrap();
    let s0 = f(k0 + d0) - f(k0);
    assert!(step.enlarged(k0, d0, s0, target).is_none());
    assert!(f(k0 + MAX_RELATIVE * k0) - f(k0) < target);
    // Nothing to enlarge: the shift suffices, or the line does not depend on it.
    assert!(step.enlarged(k0, d0, 2.0 * target, target).is_none());
    assert!(step.enlarged(k0, d0, 0.0, target).is_none());
    // A spring of 0: no relative step; an absolute one when given.
    assert!(step.first_delta(0.0).is_none());
    let zero = Perturbation::with_zero_step(
        "k_lag",
        0.1,
        AbsoluteStep {
            nominal: 10.0,
            max: 100.0,
        },
    );
    assert_eq!(zero.first_delta(0.0), Some(10.0));
    assert_eq!(zero.max_delta(0.0), Some(100.0));
    assert_eq!(zero.first_delta(1000.0), Some(100.0));
    // A removal sets the value to 0, once.
    let stop = Perturbation::removal("Omega_t");
    assert_eq!(stop.first_delta(889.65), Some(-889.65));
    assert!(stop.first_delta(0.0).is_none());
    assert!(stop.enlarged(889.65, -889.65, 1.0, 10.0).is_none());
}

#[test]
fn the_smallest_testable_size_of_a_parameter_is_the_evidence() {
    // The same parameter at two sizes: the small one cannot test the candidate (0.1 Hz
    // predicted), the enlarged one can (1.0 Hz) and agrees.
    let rules = Rules::new(1.0 / 4.5);
    let base = p(20.0, 1.0);
    let l = line("ν_β", 20.0);
    let mut small = moved("ν_β", 20.1, 20.1);
    small.delta = 100.0;
    let mut large = moved("ν_β", 21.0, 21.02);
    large.delta = 1000.0;
    let ev = test_all(&base, &l, &[large.clone(), small.clone()], &rules);
    assert_eq!(ev.len(), 1);
    assert_eq!((ev[0].delta, ev[0].outcome), (1000.0, Outcome::Agrees));
    // When neither can test it, the largest size is reported, untestable.
    large.lines[0].frequency_hz = 20.3;
    large.peaks[0].frequency_hz = 20.3;
    let ev = test_all(&base, &l, &[small, large], &rules);
    assert_eq!((ev[0].delta, ev[0].outcome), (1000.0, Outcome::Untestable));
}

/// `Σ a cos(2π f t)` sampled at 1 kHz for 5 s, analysed as the study does: its lenient
/// peak pick and the record's resolution.
fn synthetic_peaks(parts: &[(f64, f64)]) -> (Vec<Peak>, f64) {
    let opts = super::super::analysis::AnalysisOptions::default();
    let x: Vec<f64> = (0..5000)
        .map(|k| {
            let t = k as f64 * 1e-3;
            parts
                .iter()
                .map(|(a, f)| a * (2.0 * PI * f * t).cos())
                .sum()
        })
        .collect();
    let s = spectrum(&x, 1e-3, &opts.spectrum).unwrap();
    (
        peaks(&s, &super::super::analysis::TRACKING_PEAKS),
        s.resolution_hz(),
    )
}

#[test]
fn a_tail_line_on_5p_is_told_apart_by_stopping_the_tail() {
    // A 5:1 tail gear: 1T = 5P = 141.6 Hz. Two worlds with the same base spectrum: in one
    // the 141.6 Hz line is the main rotor's 5P, in the other the tail rotor's 1T. Each is
    // rerun with the tail stopped (Omega_t = 0) and with Omega +3 % (the tail geared to
    // it, as the study perturbs it): the speed moves 5P and 1T alike, only the stopped
    // tail tells them apart.
    let omega = 2.0 * PI * 28.32;
    let omega_t = 5.0 * omega;
    let f1 = omega / (2.0 * PI);
    let lines_at = |w: f64, wt: f64| crate::study::helicopter::rotor::harmonic_lines(w, wt);
    for tail_is_the_line in [false, true] {
        let signal = |w: f64, wt: f64| {
            let f = w / (2.0 * PI);
            let mut parts = vec![(1.0, f)];
            if tail_is_the_line {
                if wt != 0.0 {
                    parts.push((0.05, wt / (2.0 * PI)));
                }
            } else {
                parts.push((0.05, 5.0 * f));
            }
            synthetic_peaks(&parts)
        };
        let (base_peaks, res) = signal(omega, omega_t);
        let base = *base_peaks
            .iter()
            .find(|q| (q.frequency_hz - 5.0 * f1).abs() < 0.05)
            .expect("the 141.6 Hz line");
        let (stopped, _) = signal(omega, 0.0);
        let (faster, _) = signal(1.03 * omega, 1.03 * omega_t);
        let runs = [
            PerturbedPeaks {
                parameter: "Omega_t".into(),
                delta: -omega_t,
                removal: true,
                window_fraction: 0.05,
                lines: lines_at(omega, 0.0),
                peaks: stopped,
            },
            perturbed(
                "Omega",
                omega,
                1.03 * omega,
                lines_at(1.03 * omega, 1.03 * omega_t),
                faster,
            ),
        ];
        let rules = Rules::new(res);
        let lines = lines_at(omega, omega_t);
        let verdict = |label: &str| {
            let l = lines.iter().find(|l| l.label == label).unwrap();
            assert!((l.frequency_hz - base.frequency_hz).abs() < 0.05);
            let ev = test_all(&base, l, &runs, &rules);
            (support(&ev), ev)
        };
        let (tail, tail_ev) = verdict("1T");
        let (main, main_ev) = verdict("5P");
        // The speed agrees with both.
        assert_eq!(tail_ev[1].outcome, Outcome::Agrees, "{tail_ev:?}");
        assert_eq!(main_ev[1].outcome, Outcome::Agrees, "{main_ev:?}");
        if tail_is_the_line {
            // Gone with the tail stopped: the tail's line, and not the main rotor's 5P.
            assert_eq!(tail, Support::Confirmed, "{tail_ev:?}");
            assert_eq!(main_ev[0].outcome, Outcome::Refutes, "{main_ev:?}");
            assert_eq!(main, Support::Refuted);
        } else {
            // Kept its amplitude with the tail stopped: not a tail line.
            assert_eq!(tail_ev[0].outcome, Outcome::Refutes, "{tail_ev:?}");
            assert!(tail_ev[0].amplitude_ratio.unwrap() > 0.9);
            assert_eq!(tail, Support::Refuted);
            assert_eq!(main, Support::Confirmed, "{main_ev:?}");
        }
    }
}
