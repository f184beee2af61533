//! Tests of the switching functions: located switches against closed-form piecewise
//! solutions, switches at samples and breakpoints, several functions in one step,
//! failures, and that systems without switches are untouched.

use std::f64::consts::PI;

use super::*;

/// A forced, damped Duffing oscillator: smooth, so its runs pin the integrators' results.
/// With `never` it has one switching function that never changes sign.
struct Duffing {
    never: bool,
}

impl OdeSystem for Duffing {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = x[1];
        d[1] = -0.2 * x[1] - x[0] - x[0] * x[0] * x[0] + 0.5 * (1.3 * t).cos();
        Ok(())
    }
    fn switch_count(&self) -> usize {
        usize::from(self.never)
    }
    fn switches(&mut self, _t: f64, x: &[f64], g: &mut [f64]) -> Result<(), RhsError> {
        g[0] = 10.0 + x[0] * x[0];
        Ok(())
    }
}

/// FNV-1a over the bits of every sample's time and state, and the work counters, of the
/// Duffing run with two state-changing breakpoints.
fn duffing_fingerprint(method: Method, never: bool) -> (u64, Stats) {
    let dt = (method == Method::Rk4).then_some(0.01);
    let o = Options {
        method,
        dt,
        ..Options::default()
    };
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let stats = integrate_segments(
        &mut Duffing { never },
        0.0,
        &[1.0, 0.0],
        &[2.5, 7.25],
        12.0,
        0.1,
        &o,
        |t, x| {
            for v in [t, x[0], x[1]] {
                hash = (hash ^ v.to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
            }
        },
        |_, _, x| x[1] += 0.5,
    )
    .unwrap();
    (hash, stats)
}

#[test]
fn systems_without_switches_give_the_same_bits_as_before_switching_existed() {
    // Fingerprints recorded with the integrators before switching functions were located
    // (the commit that added `switch_count` and `switches` to the trait).
    let before = [
        (Method::Dopri5, 0x4b26_5d06_1551_1f04, (334, 5, 2038)),
        (Method::Dop853, 0xff11_e64e_1faf_5b47, (61, 9, 1018)),
        (Method::Rk4, 0x9015_53f0_8039_001c, (1200, 0, 4803)),
    ];
    for (method, hash, (steps, rejected, rhs_evals)) in before {
        let expected = Stats {
            steps,
            rejected,
            rhs_evals,
            ..Stats::default()
        };
        assert_eq!(
            duffing_fingerprint(method, false),
            (hash, expected),
            "{method}"
        );
        // A switching function that never changes sign changes nothing either.
        assert_eq!(
            duffing_fingerprint(method, true),
            (hash, expected),
            "{method}"
        );
    }
}

const GRAVITY: f64 = 9.81;
/// Angular frequency of the contact spring (per unit mass): stiffness 2500.
const OMEGA: f64 = 50.0;
const DROP: f64 = 1.0;

/// A unit mass dropped from `DROP` onto a one-sided linear spring at `x = 0`:
/// `x'' = -g + max(0, -OMEGA^2 x)`; the switching function is `x` (when `located`).
struct Bouncer {
    located: bool,
}

impl OdeSystem for Bouncer {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = x[1];
        d[1] = -GRAVITY + (-OMEGA * OMEGA * x[0]).max(0.0);
        Ok(())
    }
    fn switch_count(&self) -> usize {
        usize::from(self.located)
    }
    fn switches(&mut self, _t: f64, x: &[f64], g: &mut [f64]) -> Result<(), RhsError> {
        g[0] = x[0];
        Ok(())
    }
}

/// The bouncer's closed form: flight time to touchdown, contact duration, and the
/// contact's `x + g/ω² = a cos ωu + b sin ωu` (`u` from touchdown).
struct Bounce {
    flight: f64,
    contact: f64,
    a: f64,
    b: f64,
}

impl Bounce {
    fn new() -> Self {
        let flight = (2.0 * DROP / GRAVITY).sqrt();
        let v_touch = -(2.0 * GRAVITY * DROP).sqrt();
        let (a, b) = (GRAVITY / (OMEGA * OMEGA), v_touch / OMEGA);
        // Contact ends when a cos ωu + b sin ωu = a again: R cos(ωu + ψ), ψ = atan2(-b, a).
        let contact = 2.0 * (PI - (-b).atan2(a)) / OMEGA;
        Self {
            flight,
            contact,
            a,
            b,
        }
    }

    fn period(&self) -> f64 {
        2.0 * self.flight + self.contact
    }

    /// `[x, v]` at `t`: the motion repeats with the period (energy is conserved).
    fn state(&self, t: f64) -> [f64; 2] {
        let s = t.rem_euclid(self.period());
        let v_up = (2.0 * GRAVITY * DROP).sqrt();
        if s <= self.flight {
            [DROP - 0.5 * GRAVITY * s * s, -GRAVITY * s]
        } else if s <= self.flight + self.contact {
            let (sin, cos) = (OMEGA * (s - self.flight)).sin_cos();
            let x = self.a * cos + self.b * sin - self.a;
            [x, OMEGA * (self.b * cos - self.a * sin)]
        } else {
            let u = s - self.flight - self.contact;
            [v_up * u - 0.5 * GRAVITY * u * u, v_up - GRAVITY * u]
        }
    }

    /// Touchdown and lift-off times before `t_end`, in order.
    fn switch_times(&self, t_end: f64) -> Vec<f64> {
        let mut times = Vec::new();
        for k in 0.. {
            let touch = self.flight + f64::from(k) * self.period();
            if touch >= t_end {
                break;
            }
            times.push(touch);
            times.push(touch + self.contact);
        }
        times.retain(|&t| t < t_end);
        times
    }
}

/// Largest sample error of the bouncer over `[0, 5]` against the closed form, the located
/// switch times, and the counters.
fn bounce_run(o: &Options, located: bool) -> (f64, Vec<f64>, Stats) {
    let exact = Bounce::new();
    let mut worst = 0.0f64;
    let mut times = Vec::new();
    let stats = integrate_switched(
        &mut Bouncer { located },
        0.0,
        &[DROP, 0.0],
        &[],
        5.0,
        0.01,
        o,
        |t, _, x| {
            let e = exact.state(t);
            worst = worst
                .max((x[0] - e[0]).abs())
                .max((x[1] - e[1]).abs() / OMEGA);
            Ok(())
        },
        |_, _, _| {},
        |t, i, _| {
            assert_eq!(i, 0);
            times.push(t);
        },
    )
    .unwrap();
    (worst, times, stats)
}

#[test]
fn bouncing_mass_touchdown_and_lift_off_match_the_closed_form() {
    let exact = Bounce::new();
    // The contact lasts half a period of the spring, a little longer under gravity (the
    // spring's rest point is g/ω² below the contact point).
    assert!(exact.contact > PI / OMEGA && exact.contact < 1.03 * PI / OMEGA);
    let expected = exact.switch_times(5.0);
    assert_eq!(expected.len(), 10);
    for method in [Method::Dopri5, Method::Dop853] {
        let o = Options {
            method,
            rtol: 1e-10,
            atol: 1e-12,
            ..Options::default()
        };
        let (err, times, stats) = bounce_run(&o, true);
        assert_eq!(times.len(), expected.len(), "{method}: {times:?}");
        for (t, e) in times.iter().zip(&expected) {
            assert!((t - e).abs() < 1e-9, "{method}: switch at {t}, exact {e}");
        }
        assert_eq!((stats.switches, stats.suspensions), (10, 0), "{method}");
        assert!(
            stats
                .to_string()
                .ends_with(", switches: 10, suspensions: 0"),
            "{stats}"
        );
        assert!(err < 1e-8, "{method}: located error {err:e}");
        // The same rtol stepping over the switches: far less accurate (measured: 67 times
        // the error with DOPRI5, 25 times with DOP853) with more rejected steps (116
        // against 77, 166 against 78).
        let (blind, none, blind_stats) = bounce_run(&o, false);
        assert!(none.is_empty() && blind_stats.switches == 0);
        assert!(blind > 15.0 * err, "{method}: {blind:e} vs located {err:e}");
        assert!(
            4 * stats.rejected < 3 * blind_stats.rejected,
            "{method}: rejected {} vs blind {}",
            stats.rejected,
            blind_stats.rejected
        );
    }
}

#[test]
fn rk4_restarts_at_located_switches_too() {
    let o = Options {
        method: Method::Rk4,
        dt: Some(2e-4),
        ..Options::default()
    };
    let (err, times, stats) = bounce_run(&o, true);
    let expected = Bounce::new().switch_times(5.0);
    assert_eq!(times.len(), expected.len());
    for (t, e) in times.iter().zip(&expected) {
        assert!((t - e).abs() < 1e-9, "rk4: switch at {t}, exact {e}");
    }
    let (blind, _, _) = bounce_run(&o, false);
    assert!(err < 1e-6, "rk4 located error {err:e}");
    assert!(blind > 100.0 * err, "rk4: {blind:e} vs located {err:e}");
    assert_eq!(stats.switches, 10);
}

/// `[x, y]` with `x' = 1` from `x(0) = -0.5` and `y' = 1` once `x >= 0`: the switch is at
/// `t = 0.5` exactly, `y = max(0, t - 0.5)`.
struct Threshold;

impl OdeSystem for Threshold {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = 1.0;
        d[1] = if x[0] >= 0.0 { 1.0 } else { 0.0 };
        Ok(())
    }
    fn switch_count(&self) -> usize {
        1
    }
    fn switches(&mut self, _t: f64, x: &[f64], g: &mut [f64]) -> Result<(), RhsError> {
        g[0] = x[0];
        Ok(())
    }
}

#[test]
fn a_switch_on_a_sample_time_or_a_breakpoint() {
    for method in [Method::Dopri5, Method::Dop853, Method::Rk4] {
        let o = Options {
            method,
            dt: (method == Method::Rk4).then_some(0.03),
            ..Options::default()
        };
        for breakpoints in [&[][..], &[0.5]] {
            let (mut samples, mut switched, mut breaks) = (Vec::new(), Vec::new(), Vec::new());
            let stats = integrate_switched(
                &mut Threshold,
                0.0,
                &[-0.5, 0.0],
                breakpoints,
                1.0,
                0.1,
                &o,
                |t, _, x| {
                    samples.push((t, x[1]));
                    Ok(())
                },
                |t, _, _| breaks.push(t),
                |t, i, x| switched.push((t, i, x[0])),
            )
            .unwrap_or_else(|e| panic!("{method}, {breakpoints:?}: {e}"));
            assert_eq!(breaks, breakpoints, "{method}");
            assert_eq!(stats.switches, 1, "{method}, {breakpoints:?}: {switched:?}");
            let (t, i, x) = switched[0];
            assert_eq!(i, 0);
            assert!(
                (t - 0.5).abs() < 1e-12 && (0.0..1e-12).contains(&x),
                "{switched:?}"
            );
            // Every grid point once, in order, on the closed form.
            assert_eq!(samples.len(), 11, "{method}, {breakpoints:?}");
            for (k, &(t, y)) in samples.iter().enumerate() {
                assert_eq!(t, format!("{k}e-1").parse::<f64>().unwrap());
                let exact = (t - 0.5).max(0.0);
                assert!((y - exact).abs() < 1e-12, "{method}: y({t}) = {y:e}");
            }
        }
    }
}

/// `x' = 1 + (number of thresholds passed)`, thresholds at 0.2, 0.25 and 0.3 (listed out
/// of order): from `x(0) = 0` they are passed at 0.2, 0.225 and 0.225 + 0.05/3.
struct Staircase;

const STAIRS: [f64; 3] = [0.3, 0.2, 0.25];

impl OdeSystem for Staircase {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = 1.0 + STAIRS.iter().filter(|&&s| x[0] >= s).count() as f64;
        Ok(())
    }
    fn switch_count(&self) -> usize {
        STAIRS.len()
    }
    fn switches(&mut self, _t: f64, x: &[f64], g: &mut [f64]) -> Result<(), RhsError> {
        for (g, s) in g.iter_mut().zip(STAIRS) {
            *g = x[0] - s;
        }
        Ok(())
    }
}

#[test]
fn of_several_switches_in_one_step_the_earliest_is_taken() {
    let passed = [0.2, 0.225, 0.225 + 0.05 / 3.0];
    for method in [Method::Dopri5, Method::Dop853] {
        // A first step of 1 covers all three thresholds.
        let o = Options {
            method,
            dt: Some(1.0),
            ..Options::default()
        };
        let mut switched = Vec::new();
        let mut last = f64::NAN;
        let stats = integrate_switched(
            &mut Staircase,
            0.0,
            &[0.0],
            &[],
            1.0,
            1.0,
            &o,
            |_, _, x| {
                last = x[0];
                Ok(())
            },
            |_, _, _| {},
            |t, i, _| switched.push((t, i)),
        )
        .unwrap();
        let order: Vec<usize> = switched.iter().map(|&(_, i)| i).collect();
        assert_eq!(order, [1, 2, 0], "{method}: {switched:?}");
        for (&(t, _), exact) in switched.iter().zip(passed) {
            assert!((t - exact).abs() < 1e-12, "{method}: {t} vs {exact}");
        }
        assert_eq!(stats.switches, 3);
        let exact = 0.3 + 4.0 * (1.0 - passed[2]);
        assert!((last - exact).abs() < 1e-12, "{method}: x(1) = {last}");
    }
}

/// `x' = -x` whose switching function fails (or is not finite) from `t = 0.7` on.
struct FailingSwitch {
    nan: bool,
}

impl OdeSystem for FailingSwitch {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = -x[0];
        Ok(())
    }
    fn switch_count(&self) -> usize {
        1
    }
    fn switches(&mut self, t: f64, x: &[f64], g: &mut [f64]) -> Result<(), RhsError> {
        if t < 0.7 {
            g[0] = x[0];
        } else if self.nan {
            g[0] = f64::NAN;
        } else {
            return Err(RhsError::new("contact table lookup out of range"));
        }
        Ok(())
    }
}

#[test]
fn a_failing_switching_function_stops_the_run_like_the_right_hand_side() {
    for (nan, text) in [
        (
            false,
            "switching functions failed: contact table lookup out of range",
        ),
        (true, "switching function 0 is NaN"),
    ] {
        for method in [Method::Dopri5, Method::Dop853, Method::Rk4] {
            let o = Options {
                method,
                dt: (method == Method::Rk4).then_some(0.01),
                ..Options::default()
            };
            let mut times = Vec::new();
            let e = integrate(
                &mut FailingSwitch { nan },
                0.0,
                &[1.0],
                2.0,
                0.1,
                &o,
                |t, _| times.push(t),
            )
            .unwrap_err();
            assert_eq!(e.message, text, "{method}");
            assert!(e.t >= 0.7 && e.t < 1.0, "{method}: failed at {}", e.t);
            assert!(
                (e.state[0] - (-e.t).exp()).abs() < 1e-6,
                "{method}: {:?}",
                e.state
            );
            assert!(times.iter().all(|&t| t < e.t), "{method}: {times:?}");
        }
    }
}

#[test]
fn the_chattering_guard_settings_are_checked() {
    for (repeat, window, text) in [
        (0, 1e-9, "switch_repeat must be at least 1"),
        (
            8,
            -1.0,
            "switch_window must be finite and not negative, got -1",
        ),
        (
            8,
            f64::NAN,
            "switch_window must be finite and not negative, got NaN",
        ),
    ] {
        let o = Options {
            switch_repeat: repeat,
            switch_window: window,
            ..Options::default()
        };
        let e = integrate(&mut Threshold, 0.0, &[-0.5, 0.0], 1.0, 0.1, &o, |_, _| {}).unwrap_err();
        assert_eq!((e.message.as_str(), e.t), (text, 0.0));
    }
}
