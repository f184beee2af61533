//! Signals against independent truth: `models/base_excited.mdl` with its base bound to
//! samples of A sin(w t) follows the same model driven by `A*sin(w*t)` itself, with an
//! error falling as the fourth power of the sample spacing; the generated and interpreted engines agree with the same series
//! bound; and a series that does not cover the run is refused before it starts.

use std::f64::consts::PI;
use std::sync::Arc;

use sim::integrate::Options;
use sim::model::{EngineChoice, Model, load_source};
use sim::signal::{Interp, Series, SignalBinding};
use sim::simulate::{SimOptions, Trajectory, simulate, simulate_with};

use crate::support::{model_path, open};

const A: f64 = 0.01;
const W: f64 = 2.0 * PI * 2.0;
const T_END: f64 = 2.0;

fn options(signals: Vec<SignalBinding>) -> SimOptions {
    SimOptions {
        t0: 0.0,
        t_end: T_END,
        dt_out: 0.01,
        integrator: Options {
            rtol: 1e-11,
            atol: 1e-13,
            ..Options::default()
        },
        progress: false,
        signals,
        input_series: Vec::new(),
    }
}

/// A sin(w t) sampled every `h` seconds over [0, T_END].
fn sine_series(h: f64) -> Arc<Series> {
    let n = (T_END / h).round() as usize;
    let t: Vec<f64> = (0..=n).map(|k| k as f64 * h).collect();
    let y = t.iter().map(|&t| A * (W * t).sin()).collect();
    Arc::new(Series::new(t, y, Interp::Cubic).unwrap())
}

fn run(model: &mut dyn Model, series: Option<Arc<Series>>) -> Trajectory {
    let signals = series
        .map(|series| vec![SignalBinding { signal: 0, series }])
        .unwrap_or_default();
    simulate(model, &options(signals)).unwrap_or_else(|e| panic!("simulation failed: {e}"))
}

/// The same model with the base driven by the formula (interpreted: its text is not
/// compiled in).
fn analytic_model() -> Box<dyn Model> {
    let text = std::fs::read_to_string(model_path("base_excited")).unwrap();
    let text = text
        .replace("driven y_base", &format!("driven {A}*sin({W}*t)"))
        .replace("output v_base = y_base_dot", "");
    assert!(text.contains("sin("));
    load_source(&text, "base_analytic.mdl", EngineChoice::Interpreted).unwrap()
}

/// The largest difference of column `col` between two trajectories on the same grid.
fn max_diff(a: &Trajectory, b: &Trajectory, col: &str) -> f64 {
    let (ia, ib) = (a.column(col).unwrap(), b.column(col).unwrap());
    assert_eq!(a.t, b.t);
    a.rows
        .iter()
        .zip(&b.rows)
        .map(|(r, s)| (r[ia] - s[ib]).abs())
        .fold(0.0, f64::max)
}

fn max_abs(a: &Trajectory, col: &str) -> f64 {
    let i = a.column(col).unwrap();
    a.rows.iter().map(|r| r[i].abs()).fold(0.0, f64::max)
}

#[test]
fn a_sampled_sine_drives_the_base_like_the_formula() {
    let mut truth_model = analytic_model();
    let truth = run(truth_model.as_mut(), None);
    let mut m = open("base_excited", EngineChoice::Generated);
    // The relative coordinate z feels the base's acceleration. The spline's acceleration
    // error is O(h^2) pointwise, but its h^2 part averages to zero over each sample
    // interval and the oscillator filters it: the motion follows to O(h^4) (the
    // integrator stops at every sample, so its own error stays far below). Measured: z
    // within 2.7e-9 and w within 4.7e-9 of their amplitudes at h = 1 ms, each falling 16x
    // from h = 2 ms.
    let fine = run(m.as_mut(), Some(sine_series(1e-3)));
    let coarse = run(m.as_mut(), Some(sine_series(2e-3)));
    for col in ["z", "w", "z_abs", "a_abs"] {
        let scale = max_abs(&truth, col);
        let (e1, e2) = (max_diff(&fine, &truth, col), max_diff(&coarse, &truth, col));
        assert!(e1 <= 1e-8 * scale, "{col}: {e1:e} of {scale:e} at h = 1 ms");
        let ratio = e2 / e1;
        assert!(
            (12.0..21.0).contains(&ratio),
            "{col}: {e2:e} -> {e1:e}, ratio {ratio}"
        );
    }
    // The bound rate itself is the formula's to the spline's O(h^3).
    let v = fine.column("v_base").unwrap();
    for (t, row) in fine.t.iter().zip(&fine.rows) {
        let want = A * W * (W * t).cos();
        assert!((row[v] - want).abs() <= 1e-8, "v_base at {t}: {}", row[v]);
    }
    // Unbound, the base stays put and nothing moves.
    let still = run(m.as_mut(), None);
    assert_eq!(max_abs(&still, "z_abs"), 0.0);
}

#[test]
fn both_engines_agree_with_the_same_series_bound() {
    let series = sine_series(1e-3);
    let mut g = open("base_excited", EngineChoice::Generated);
    let mut i = open("base_excited", EngineChoice::Interpreted);
    let (tg, ti) = (
        run(g.as_mut(), Some(series.clone())),
        run(i.as_mut(), Some(series)),
    );
    for col in ["z", "w", "z_abs", "a_abs", "v_base"] {
        let scale = max_abs(&tg, col).max(1e-300);
        let d = max_diff(&tg, &ti, col);
        assert!(
            d <= 1e-12 * scale,
            "{col}: engines differ by {d:e} of {scale:e}"
        );
    }
}

#[test]
fn a_series_that_does_not_cover_the_run_is_refused_at_the_start() {
    let mut m = open("base_excited", EngineChoice::Generated);
    let short = Arc::new(Series::new(vec![0.0, 1.0], vec![0.0, 0.0], Interp::Linear).unwrap());
    let opts = options(vec![SignalBinding {
        signal: 0,
        series: short,
    }]);
    let e = simulate(m.as_mut(), &opts).unwrap_err();
    assert_eq!(e.error.t, T_END);
    assert_eq!(
        e.error.message,
        "signal `y_base`: time 2 s is outside the series' range [0, 1] s"
    );
    assert!(e.partial.t.is_empty(), "nothing was integrated");
}

#[test]
fn decisions_come_only_at_switch_times_and_bound_inputs_are_given_back() {
    let mut m = open("base_excited", EngineChoice::Interpreted);
    let before = m.values().inputs.clone();
    let opts = options(vec![SignalBinding {
        signal: 0,
        series: sine_series(1e-2),
    }]);
    let mut calls = Vec::new();
    let traj = simulate_with(m.as_mut(), &opts, &[0.5, 1.25], |t, model, _| {
        // At a switch the bound slots hold the series' values at that time.
        let y = model.values().inputs[model.ir().signals[0].inputs[0]];
        calls.push((t, y));
        None
    })
    .unwrap();
    assert_eq!(traj.t.len(), 201);
    assert_eq!(calls.len(), 2, "{calls:?}");
    for (t, y) in calls {
        assert!((y - A * (W * t).sin()).abs() <= 1e-6, "y({t}) = {y}");
    }
    assert_eq!(
        m.values().inputs,
        before,
        "the run's last series values stayed behind"
    );
}
