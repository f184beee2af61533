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

const T_END: f64 = 8.0;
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

/// Base peak, perturbed peaks for k +10 % and m +10 %, the tolerance and the window.
fn spring_mass_runs(
    lines_at: impl Fn(f64, f64) -> Vec<Line>,
) -> (Peak, Line, Vec<PerturbedPeaks>, Tolerance, f64) {
    let (k, m) = (200.0, 0.5);
    let (base_peaks, res) = run_peaks(SPRING_MASS, "x", &[]);
    let base = base_peaks[0];
    let base_line = lines_at(k, m)[0].clone();
    let mut runs = Vec::new();
    for (name, k1, m1) in [("k", 1.1 * k, m), ("m", k, 1.1 * m)] {
        let value = if name == "k" { k1 } else { m1 };
        let (p, _) = run_peaks(SPRING_MASS, "x", &[(name, value)]);
        runs.push(PerturbedPeaks {
            parameter: name.into(),
            delta: 0.1 * if name == "k" { k } else { m },
            lines: lines_at(k1, m1),
            peaks: p,
        });
    }
    let tol = Tolerance::new(res, 8);
    let win = window(base.frequency_hz, res);
    (base, base_line, runs, tol, win)
}

#[test]
fn a_spring_mass_line_is_confirmed_by_its_stiffness_and_mass() {
    let (base, l, runs, tol, win) =
        spring_mass_runs(|k, m| vec![line("sqrt(k/m)", spring_mass_hz(k, m))]);
    assert!(
        (base.frequency_hz - l.frequency_hz).abs() < 0.01,
        "{base:?}"
    );
    let ev = test_all(&base, &l, &runs, &tol, win);
    for e in &ev {
        assert!(e.agrees, "{e:?}");
        // sqrt(1.1) - 1 = +4.88 % for k, 1/sqrt(1.1) - 1 = -4.65 % for m.
        let expected = if e.parameter == "k" { 0.0488 } else { -0.0465 };
        assert!(
            (e.predicted_shift_hz.unwrap() / base.frequency_hz - expected).abs() < 1e-3,
            "{e:?}"
        );
    }
}

#[test]
fn a_wrong_dependence_is_refuted() {
    // A "line" proportional to k (not to its square root) at the same frequency: its
    // predicted shift under k +10 % is twice the measured one.
    let f0 = spring_mass_hz(200.0, 0.5);
    let (base, l, runs, tol, win) =
        spring_mass_runs(|k, _m| vec![line("k-linear", f0 * k / 200.0)]);
    let ev = test_all(&base, &l, &runs, &tol, win);
    assert!(!ev[0].agrees, "{:?}", ev[0]);
    // And it does not depend on m at all, while the peak moves: refuted again.
    assert!(!ev[1].agrees, "{:?}", ev[1]);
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
    for (name, w1, k1) in [("Omega", 1.05 * omega, k), ("k", omega, 1.2 * k)] {
        let value = if name == "k" { k1 } else { w1 };
        let (p, _) = run_peaks(LAGGING_BLADE, "x_tip", &[(name, value)]);
        runs.push(PerturbedPeaks {
            parameter: name.into(),
            delta: value - if name == "k" { k } else { omega },
            lines: blade_lines(w1, k1),
            peaks: p,
        });
    }
    let tol = Tolerance::new(res, 8);
    let lines = blade_lines(omega, k);
    for l in &lines {
        let base = base_peaks
            .iter()
            .find(|p| (p.frequency_hz - l.frequency_hz).abs() < 3.0 * res)
            .unwrap_or_else(|| panic!("no peak at {} ({:?})", l.frequency_hz, base_peaks));
        let ev = test_all(base, l, &runs, &tol, window(base.frequency_hz, res));
        assert!(ev.iter().all(|e| e.agrees), "{}: {ev:?}", l.label);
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
                    1.05 * omega
                } else {
                    omega
                },
                if r.parameter == "k" { 1.2 * k } else { k },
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
    let ev = test_all(base, &wrong, &shifted, &tol, window(base.frequency_hz, res));
    let spring = ev.iter().find(|e| e.parameter == "k").unwrap();
    assert!(!spring.agrees, "{spring:?}");
}

#[test]
fn tolerance_and_tracking_rules() {
    let tol = Tolerance {
        relative: 0.2,
        absolute_hz: 0.01,
    };
    assert!(tol.agrees(1.0, 1.19) && !tol.agrees(1.0, 1.21));
    assert!(tol.agrees(0.0, 0.009) && !tol.agrees(0.0, 0.02));
    let p = |f: f64, a: f64| Peak {
        frequency_hz: f,
        amplitude: a,
        phase: 0.0,
    };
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
}
