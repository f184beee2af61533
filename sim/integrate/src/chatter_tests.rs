//! Tests of the chattering guard: a sliding mode is suspended, stays on its surface and
//! ends within the step limit, and a suspended function is located again once it keeps
//! its sign.

use super::*;

/// `x' = -sign(x)` (`sign(0) = 0`): from `x(0) = 1` it reaches 0 at `t = 1` and, in
/// Filippov's sense, slides there; the right-hand side chatters across `x = 0`.
struct Relay;

impl OdeSystem for Relay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        d[0] = if x[0] > 0.0 {
            -1.0
        } else if x[0] < 0.0 {
            1.0
        } else {
            0.0
        };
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

/// The relay's samples on `[0, 3]` and the run's outcome.
fn relay_run(o: &Options) -> (Vec<(f64, f64)>, Result<Stats, IntegrationError>) {
    let mut samples = Vec::new();
    let result = integrate(&mut Relay, 0.0, &[1.0], 3.0, 0.01, o, |t, x| {
        samples.push((t, x[0]));
    });
    (samples, result)
}

#[test]
fn a_sliding_mode_is_suspended_and_the_run_stays_on_the_surface() {
    for method in [Method::Dopri5, Method::Dop853] {
        let o = Options {
            method,
            rtol: 1e-6,
            atol: 1e-6,
            ..Options::default()
        };
        let (samples, result) = relay_run(&o);
        let stats = result.unwrap_or_else(|e| panic!("{method}: {e} {}", e.stats));
        assert!(stats.suspensions >= 1, "{method}: {stats}");
        assert_eq!(samples.len(), 301);
        let mut worst = 0.0f64;
        for &(t, x) in &samples {
            let exact = (1.0 - t).max(0.0);
            worst = worst.max((x - exact).abs());
        }
        // Measured: 3.3e-5 (DOPRI5) and 4.8e-6 (DOP853); once suspended, the steps go
        // over the chattering and the error control keeps them short (DOP853 needs about
        // 390,000 attempts for the two seconds of sliding, DOPRI5 27,000).
        assert!(
            worst < 1e-4,
            "{method}: {worst:e} off the closed form ({stats})"
        );
        // Without the guard the located switches creep on by the root tolerance and the
        // step limit runs out just after the surface is reached.
        let unguarded = Options {
            switch_repeat: u32::MAX,
            ..o.clone()
        };
        let (_, result) = relay_run(&unguarded);
        let e = result.expect_err("an unguarded sliding mode exhausts the steps");
        assert!(
            e.message.contains("maximum number of steps"),
            "{}",
            e.message
        );
        assert!(e.t > 1.0 && e.t < 1.001, "{method}: stopped at {}", e.t);
        assert_eq!(e.stats.suspensions, 0);
    }
}

/// The relay with an input: `x' = u - sign(x)`.
struct DrivenRelay {
    u: f64,
}

impl OdeSystem for DrivenRelay {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, x: &[f64], d: &mut [f64]) -> Result<(), RhsError> {
        Relay.rhs(t, x, d)?;
        d[0] += self.u;
        Ok(())
    }
    fn switch_count(&self) -> usize {
        1
    }
    fn switches(&mut self, t: f64, x: &[f64], g: &mut [f64]) -> Result<(), RhsError> {
        Relay.switches(t, x, g)
    }
}

#[test]
fn a_suspended_function_is_located_again_once_it_keeps_its_sign() {
    // Sliding at 0 from t = 1 to 2; u = 2 then lifts x off (x' = 1), and from t = 3 on
    // u = -2 brings it back (x' = -3), across 0 at t = 10/3 (then x' = -1).
    let o = Options {
        method: Method::Dopri5,
        rtol: 1e-6,
        atol: 1e-6,
        ..Options::default()
    };
    let (mut switched, mut last) = (Vec::new(), f64::NAN);
    let stats = integrate_switched(
        &mut DrivenRelay { u: 0.0 },
        0.0,
        &[1.0],
        &[2.0, 3.0],
        4.0,
        0.5,
        &o,
        |_, _, x| {
            last = x[0];
            Ok(())
        },
        |t, sys, _| sys.u = if t == 2.0 { 2.0 } else { -2.0 },
        |t, _, _| switched.push(t),
    )
    .unwrap();
    assert_eq!(stats.suspensions, 1, "{stats}");
    let late: Vec<f64> = switched.iter().copied().filter(|&t| t > 2.5).collect();
    assert_eq!(late.len(), 1, "{switched:?}");
    // The sliding leaves x within 3.3e-5 of 0 at t = 2, which moves the crossing by a
    // third of that.
    assert!((late[0] - 10.0 / 3.0).abs() < 2e-5, "{late:?}");
    assert!((last + 2.0 / 3.0).abs() < 5e-5, "x(4) = {last}");
}
