//! Tests of breakpoints, failure reporting, work counters and per-step cost.

use super::*;

/// The settings these tests were written for: Dormand–Prince 5(4) at rtol 1e-8, atol
/// 1e-10 (their counts and snapshots are this method's).
fn dopri5() -> Options {
    Options {
        method: Method::Dopri5,
        rtol: 1e-8,
        atol: 1e-10,
        ..Options::default()
    }
}

/// `x' = u - x` with a step input `u` switched by the caller (or, if `switch_inside`, by
/// the right-hand side itself at `t = 0.5`).
struct StepInput {
    u: f64,
    switch_inside: bool,
}

impl OdeSystem for StepInput {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
        let u = if self.switch_inside {
            if t >= 0.5 { 1.0 } else { 0.0 }
        } else {
            self.u
        };
        dxdt[0] = u - x[0];
        Ok(())
    }
}

/// From `x(0) = 1`: `e^-t` until 0.5, then `1 + (e^-0.5 - 1) e^-(t - 0.5)`.
fn step_exact(t: f64) -> f64 {
    if t <= 0.5 {
        (-t).exp()
    } else {
        1.0 + ((-0.5f64).exp() - 1.0) * (-(t - 0.5)).exp()
    }
}

fn step_error(restart: bool, o: &Options) -> (f64, Vec<f64>, Vec<f64>) {
    let mut sys = StepInput {
        u: 0.0,
        switch_inside: !restart,
    };
    let mut worst = 0.0f64;
    let mut times = Vec::new();
    let mut breaks = Vec::new();
    let bps: &[f64] = if restart { &[0.5] } else { &[] };
    integrate_segments(
        &mut sys,
        0.0,
        &[1.0],
        bps,
        2.0,
        0.01,
        o,
        |t, x| {
            worst = worst.max((x[0] - step_exact(t)).abs());
            times.push(t);
        },
        |t, s, _x| {
            breaks.push(t);
            s.u = 1.0;
        },
    )
    .unwrap();
    (worst, times, breaks)
}

#[test]
fn restart_at_a_breakpoint_matches_the_piecewise_solution() {
    let o = Options {
        rtol: 1e-11,
        atol: 1e-13,
        ..dopri5()
    };
    let (with, times, breaks) = step_error(true, &o);
    assert!(with < 1e-9, "with restart: {with:e}");
    assert_eq!(breaks, vec![0.5]);
    assert_eq!(times.len(), 201);
    for (k, t) in times.iter().enumerate() {
        assert_eq!(*t, format!("{k}e-2").parse::<f64>().unwrap().min(2.0));
    }
    let (without, _, _) = step_error(false, &o);
    assert!(
        without > 10.0 * with,
        "without restart {without:e} vs {with:e}"
    );

    // RK4 with a step that does not divide 0.5: the restart keeps fourth order, stepping over
    // the switch loses it.
    let rk = Options {
        method: Method::Rk4,
        dt: Some(0.03),
        ..dopri5()
    };
    let (with, _, _) = step_error(true, &rk);
    let (without, _, _) = step_error(false, &rk);
    assert!(with < 1e-7, "rk4 with restart: {with:e}");
    assert!(without > 1e-4, "rk4 without restart: {without:e}");
}

#[test]
fn breakpoint_callback_can_change_the_state() {
    // x' = 0; an impulse at t = 1 adds 2.
    let mut sys = StepInput {
        u: 0.0,
        switch_inside: false,
    };
    let mut last = f64::NAN;
    let o = dopri5();
    integrate_segments(
        &mut sys,
        0.0,
        &[0.0],
        &[1.0],
        2.0,
        0.5,
        &o,
        |_, x| last = x[0],
        |_, _, x| {
            x[0] += 2.0;
        },
    )
    .unwrap();
    // After the jump x' = -x from 2: x(2) = 2 e^-1.
    assert!((last - 2.0 * (-1.0f64).exp()).abs() < 1e-8, "{last}");
}

#[test]
fn many_and_nearly_coincident_breakpoints() {
    // A switch every 0.1 s that changes nothing, plus two breakpoints one ulp apart: the
    // solution of x' = -x is unaffected and every breakpoint is visited once.
    let mut sys = StepInput {
        u: 0.0,
        switch_inside: false,
    };
    let mut bps: Vec<f64> = (1..30).map(|k| f64::from(k) * 0.1).collect();
    let next = f64::from_bits(1.55f64.to_bits() + 1);
    bps.extend([1.55, next]);
    bps.sort_by(f64::total_cmp);
    let mut visits = 0;
    let mut worst = 0.0f64;
    let mut count = 0;
    let o = Options {
        rtol: 1e-10,
        atol: 1e-12,
        ..dopri5()
    };
    integrate_segments(
        &mut sys,
        0.0,
        &[1.0],
        &bps,
        3.0,
        0.05,
        &o,
        |t, x| {
            worst = worst.max((x[0] - (-t).exp()).abs());
            count += 1;
        },
        |_, _, _| visits += 1,
    )
    .unwrap();
    assert_eq!(visits, bps.len());
    assert_eq!(count, 61);
    assert!(worst < 1e-9, "{worst:e}");
}

struct NanAfter(f64);

impl OdeSystem for NanAfter {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, _x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
        dxdt[0] = if t > self.0 { f64::NAN } else { 1.0 };
        Ok(())
    }
}

#[test]
fn nan_derivative_stops_with_its_time_and_keeps_earlier_samples() {
    for method in [Method::Dopri5, Method::Dop853, Method::Rk4] {
        let o = Options {
            method,
            dt: Some(0.01),
            h_max: 0.05,
            ..dopri5()
        };
        let mut samples = Vec::new();
        let err = integrate(&mut NanAfter(0.7), 0.0, &[0.0], 2.0, 0.1, &o, |t, x| {
            samples.push((t, x[0]));
        })
        .unwrap_err();
        assert!(err.t > 0.7 && err.t < 0.8, "{method}: {}", err.t);
        assert!(
            err.message.contains("derivative component 0 is NaN"),
            "{}",
            err.message
        );
        assert!(err.to_string().contains(&format!("t = {}", err.t)));
        // Samples up to 0.7 were delivered (x = t there).
        assert!(samples.len() >= 7 && samples.iter().all(|&(t, _)| t <= err.t));
        for (t, x) in samples {
            assert!((x - t).abs() < 1e-12);
        }
        assert!(err.stats.rhs_evals > 0);
    }
}

/// `x' = 1` whose "mass matrix" turns singular once `x > 2`.
struct Singular;

impl OdeSystem for Singular {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
        if x[0] > 2.0 {
            return Err(RhsError::new("mass matrix is singular"));
        }
        dxdt[0] = 1.0;
        Ok(())
    }
}

#[test]
fn rhs_error_names_time_and_state() {
    let err = integrate(&mut Singular, 0.0, &[0.0], 5.0, 0.5, &dopri5(), |_, _| {}).unwrap_err();
    assert!(err.message.contains("mass matrix is singular"));
    assert!(err.state[0] > 2.0);
    // x = t along the exact solution, and stage states are x + c h f.
    assert!((err.state[0] - err.t).abs() < 1e-9 && err.t > 2.0);
}

#[test]
fn finite_time_blow_up_is_reported_near_the_singularity() {
    // x' = x^2 from 1: x = 1 / (1 - t) blows up at t = 1.
    struct Blow;
    impl OdeSystem for Blow {
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
            dxdt[0] = x[0] * x[0];
            Ok(())
        }
    }
    let mut last_t = 0.0;
    let err = integrate(&mut Blow, 0.0, &[1.0], 2.0, 0.01, &dopri5(), |t, _| {
        last_t = t
    })
    .unwrap_err();
    assert!(
        err.t > 0.99 && err.t < 1.0 + 1e-6,
        "{}: {}",
        err.t,
        err.message
    );
    assert!(last_t >= 0.99 && last_t <= err.t, "{last_t}");
}

#[test]
fn bad_arguments_are_errors_not_panics() {
    let o = dopri5();
    let rk4 = Options {
        method: Method::Rk4,
        ..dopri5()
    };
    let cases: Vec<(Result<Stats, IntegrationError>, &str)> = vec![
        (
            integrate(&mut Harmonic2, 0.0, &[1.0], 1.0, 0.1, &o, |_, _| {}),
            "components",
        ),
        (
            integrate(&mut Harmonic2, 0.0, &[1.0, 0.0], 1.0, 0.1, &rk4, |_, _| {}),
            "dt",
        ),
        (
            integrate(&mut Harmonic2, 1.0, &[1.0, 0.0], 0.0, 0.1, &o, |_, _| {}),
            "time span",
        ),
        (
            integrate(&mut Harmonic2, 0.0, &[1.0, 0.0], 1.0, 0.0, &o, |_, _| {}),
            "output",
        ),
        (
            integrate(
                &mut Harmonic2,
                0.0,
                &[f64::NAN, 0.0],
                1.0,
                0.1,
                &o,
                |_, _| {},
            ),
            "NaN",
        ),
    ];
    for (r, needle) in cases {
        let e = r.unwrap_err();
        assert!(e.message.contains(needle), "{} lacks {needle}", e.message);
    }
    let tight = Options {
        max_steps: 5,
        ..dopri5()
    };
    let e = integrate(
        &mut Harmonic2,
        0.0,
        &[1.0, 0.0],
        100.0,
        1.0,
        &tight,
        |_, _| {},
    )
    .unwrap_err();
    assert!(e.message.contains("maximum number of steps (5)"));
    assert_eq!(e.stats.steps + e.stats.rejected, 5);
}

struct Harmonic2;

impl OdeSystem for Harmonic2 {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
        dxdt[0] = x[1];
        dxdt[1] = -x[0];
        Ok(())
    }
}

#[test]
fn evaluation_counts_follow_the_method_structure() {
    let o = dopri5();
    let s = integrate(&mut Harmonic2, 0.0, &[1.0, 0.0], 10.0, 0.1, &o, |_, _| {}).unwrap();
    // One initial evaluation, one for the starting step, six per attempt (FSAL).
    assert_eq!(s.rhs_evals, 2 + 6 * (s.steps + s.rejected));
    let rk = Options {
        method: Method::Rk4,
        dt: Some(0.01),
        ..dopri5()
    };
    let s = integrate(&mut Harmonic2, 0.0, &[1.0, 0.0], 10.0, 0.1, &rk, |_, _| {}).unwrap();
    assert_eq!((s.steps, s.rejected, s.rhs_evals), (1000, 0, 1 + 4 * 1000));
}

#[test]
fn solver_statistics_snapshot() {
    let s = integrate(
        &mut Harmonic2,
        0.0,
        &[1.0, 0.0],
        10.0,
        0.1,
        &dopri5(),
        |_, _| {},
    )
    .unwrap();
    insta::assert_snapshot!(s.to_string(), @"steps: 135, rejected: 4, rhs evaluations: 836");
}

/// A 28-state damped spring chain: a cheap right-hand side that exposes the integrator's
/// own cost.
struct Chain;

impl OdeSystem for Chain {
    fn dim(&self) -> usize {
        28
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dydt: &mut [f64]) -> Result<(), RhsError> {
        let n = y.len() / 2;
        for i in 0..n {
            let left = if i > 0 { y[i - 1] } else { 0.0 };
            let right = if i + 1 < n { y[i + 1] } else { 0.0 };
            dydt[i] = y[n + i];
            dydt[n + i] = -(2.0 * y[i] - left - right) * 100.0 - 0.1 * y[n + i];
        }
        Ok(())
    }
}

/// Run with `cargo test --release -- --ignored --nocapture per_step_overhead`.
#[test]
#[ignore = "timing; run in release"]
fn per_step_overhead() {
    let mut x0 = vec![0.0; 28];
    x0[0] = 1.0;
    for method in [Method::Dopri5, Method::Dop853] {
        let o = Options { method, ..dopri5() };
        let mut rhs_only = Chain;
        let mut d = vec![0.0; 28];
        let start = std::time::Instant::now();
        for _ in 0..100_000 {
            rhs_only
                .rhs(0.0, std::hint::black_box(&x0), &mut d)
                .unwrap();
        }
        let rhs_ns = start.elapsed().as_nanos() as f64 / 1e5;
        for dt_out in [1e-3, 10.0] {
            let mut sink = 0.0;
            let start = std::time::Instant::now();
            let s = integrate(&mut Chain, 0.0, &x0, 10.0, dt_out, &o, |_, x| sink += x[0]).unwrap();
            let ns = start.elapsed().as_nanos() as f64;
            let attempts = (s.steps + s.rejected) as f64;
            println!(
                "{method}, dt_out {dt_out}: {s}; {:.0} ns per step, {:.0} ns per step excluding rhs ({rhs_ns:.0} ns per rhs), sink {sink:.3}",
                ns / attempts,
                (ns - rhs_ns * s.rhs_evals as f64) / attempts
            );
        }
    }
}
