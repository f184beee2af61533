//! Tests of the integrators against analytic solutions, order conditions and convergence
//! rates.

use super::*;

/// `x'' = -x` as `[x, v]`; from `[1, 0]` the solution is `[cos t, -sin t]`.
struct Harmonic;

impl OdeSystem for Harmonic {
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
        dxdt[0] = x[1];
        dxdt[1] = -x[0];
        Ok(())
    }
}

/// `x' = rate * x`.
struct Exponential {
    rate: f64,
}

impl OdeSystem for Exponential {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
        dxdt[0] = self.rate * x[0];
        Ok(())
    }
}

fn opts(method: Method, rtol: f64, atol: f64, dt: Option<f64>) -> Options {
    Options {
        method,
        rtol,
        atol,
        dt,
        ..Options::default()
    }
}

/// Largest deviation of the harmonic oscillator's samples from `[cos t, -sin t]`.
fn harmonic_error(o: &Options, t_end: f64, dt_out: f64) -> (f64, usize, Stats) {
    let mut worst = 0.0f64;
    let mut count = 0;
    let stats = integrate(&mut Harmonic, 0.0, &[1.0, 0.0], t_end, dt_out, o, |t, x| {
        worst = worst
            .max((x[0] - t.cos()).abs())
            .max((x[1] + t.sin()).abs());
        count += 1;
    })
    .expect("harmonic oscillator integrates");
    (worst, count, stats)
}

#[test]
fn harmonic_oscillator_matches_cos_sin_for_each_method() {
    for (o, bound) in [
        (opts(Method::Dopri5, 1e-10, 1e-12, None), 1e-8),
        (opts(Method::Dop853, 1e-10, 1e-12, None), 1e-8),
        (opts(Method::Rk4, 0.0, 0.0, Some(1e-3)), 1e-10),
    ] {
        let (err, count, _) = harmonic_error(&o, 10.0, 0.1);
        assert_eq!(count, 101, "{}", o.method);
        assert!(err < bound, "{}: error {err:e}", o.method);
        assert!(err > 1e-17, "{}: suspiciously exact", o.method);
    }
}

#[test]
fn looser_tolerance_gives_larger_but_consistent_error() {
    for method in [Method::Dopri5, Method::Dop853] {
        let (tight, _, st) = harmonic_error(&opts(method, 1e-10, 1e-12, None), 10.0, 0.1);
        let (loose, _, sl) = harmonic_error(&opts(method, 1e-5, 1e-7, None), 10.0, 0.1);
        assert!(
            loose < 1e-3 && loose > tight,
            "{method}: {loose:e} vs {tight:e}"
        );
        assert!(sl.steps < st.steps, "{method}");
    }
}

#[test]
fn exponential_decay_relative_error() {
    for method in [Method::Dopri5, Method::Dop853] {
        let o = opts(method, 1e-9, 1e-14, None);
        let mut worst = 0.0f64;
        integrate(
            &mut Exponential { rate: -2.0 },
            0.0,
            &[1.0],
            3.0,
            0.05,
            &o,
            |t, x| {
                let exact = (-2.0 * t).exp();
                worst = worst.max(((x[0] - exact) / exact).abs());
            },
        )
        .unwrap();
        assert!(worst < 1e-7, "{method}: {worst:e}");
    }
}

#[test]
fn samples_lie_on_the_even_grid() {
    let mut times = Vec::new();
    let o = Options::default();
    integrate(&mut Harmonic, 0.0, &[1.0, 0.0], 1.0, 0.3, &o, |t, _| {
        times.push(t)
    })
    .unwrap();
    // The grid is decimal: 3 x 0.3 is 0.9, not 0.8999999999999999.
    assert_eq!(times, vec![0.0, 0.3, 0.6, 0.9]);
    times.clear();
    integrate(&mut Harmonic, 2.0, &[1.0, 0.0], 2.0, 0.1, &o, |t, _| {
        times.push(t)
    })
    .unwrap();
    assert_eq!(times, vec![2.0]);
    times.clear();
    integrate(&mut Harmonic, 0.0, &[1.0, 0.0], 1.0, 0.1, &o, |t, _| {
        times.push(t)
    })
    .unwrap();
    assert_eq!(times.len(), 11);
    assert_eq!(*times.last().unwrap(), 1.0);
    assert_eq!(times[3], 0.3);
    assert_eq!(times[7], 0.7);
}

#[test]
fn an_end_sample_closes_a_grid_that_does_not_reach_t_end() {
    let mut times = Vec::new();
    let o = Options {
        end_sample: true,
        ..Options::default()
    };
    integrate(&mut Harmonic, 0.0, &[1.0, 0.0], 1.0, 0.3, &o, |t, _| {
        times.push(t)
    })
    .unwrap();
    assert_eq!(times, vec![0.0, 0.3, 0.6, 0.9, 1.0]);
    // A dividing interval gets no second sample at t_end.
    times.clear();
    integrate(&mut Harmonic, 0.0, &[1.0, 0.0], 1.2, 0.3, &o, |t, _| {
        times.push(t)
    })
    .unwrap();
    assert_eq!(times, vec![0.0, 0.3, 0.6, 0.9, 1.2]);
}

#[test]
fn rk4_converges_with_order_four() {
    // End point and dense samples between the steps (dt_out is not a multiple of dt).
    let errs: Vec<(f64, f64)> = [0.1, 0.05, 0.025]
        .iter()
        .map(|&dt| {
            let o = opts(Method::Rk4, 0.0, 0.0, Some(dt));
            let (dense, _, _) = harmonic_error(&o, 2.0, 0.03);
            let mut end = 0.0;
            integrate(&mut Harmonic, 0.0, &[1.0, 0.0], 2.0, 2.0, &o, |t, x| {
                end = (x[0] - t.cos()).abs();
            })
            .unwrap();
            (end, dense)
        })
        .collect();
    for w in errs.windows(2) {
        let end_ratio = w[0].0 / w[1].0;
        let dense_ratio = w[0].1 / w[1].1;
        assert!((14.0..18.5).contains(&end_ratio), "end ratio {end_ratio}");
        assert!(
            (13.0..19.0).contains(&dense_ratio),
            "dense ratio {dense_ratio}"
        );
    }
}

/// Error of one step of size `h` on `x' = x` from `x(0) = 1`, at the end and at `h/2`
/// (dense output), with tolerances so loose that the step is always accepted.
fn single_step_errors(method: Method, h: f64) -> (f64, f64) {
    let o = Options {
        h_max: h,
        ..opts(method, 1e3, 1e3, Some(h))
    };
    let mut errs = Vec::new();
    let stats = integrate(
        &mut Exponential { rate: 1.0 },
        0.0,
        &[1.0],
        h,
        h / 2.0,
        &o,
        |t, x| {
            errs.push((x[0] - t.exp()).abs());
        },
    )
    .unwrap();
    assert_eq!((stats.steps, stats.rejected), (1, 0));
    (errs[2], errs[1])
}

#[test]
fn local_error_orders_of_the_adaptive_methods_and_their_dense_output() {
    // Local error of an order-p method is O(h^(p+1)); of its order-q dense output O(h^(q+1)).
    for (method, h, step_ratio, dense_ratio) in [
        (Method::Dopri5, 0.2, 64.0, 32.0),
        (Method::Dop853, 0.8, 512.0, 256.0),
    ] {
        let (e1, d1) = single_step_errors(method, h);
        let (e2, d2) = single_step_errors(method, h / 2.0);
        let (rs, rd) = (e1 / e2, d1 / d2);
        assert!(
            rs > 0.75 * step_ratio && rs < 1.3 * step_ratio,
            "{method} step ratio {rs}"
        );
        assert!(
            rd > 0.75 * dense_ratio && rd < 1.3 * dense_ratio,
            "{method} dense ratio {rd}"
        );
    }
}

#[test]
fn dopri5_tableau_satisfies_order_conditions() {
    use super::dopri5::*;
    let c = [0.0, C2, C3, C4, C5, 1.0, 1.0];
    let b = [B1, 0.0, B3, B4, B5, B6, 0.0];
    for k in 0..5 {
        let moment: f64 = (0..7).map(|i| b[i] * c[i].powi(k)).sum();
        assert!(
            (moment - 1.0 / f64::from(k + 1)).abs() < 1e-15,
            "moment {k}"
        );
    }
    let rows = [
        (C2, A21),
        (C3, A31 + A32),
        (C4, A41 + A42 + A43),
        (C5, A51 + A52 + A53 + A54),
        (1.0, A61 + A62 + A63 + A64 + A65),
    ];
    for (ci, sum) in rows {
        assert!((ci - sum).abs() < 1e-14);
    }
    let e_sum = E1 + E3 + E4 + E5 + E6 + E7;
    assert!(e_sum.abs() < 1e-16);
    // The dense output at theta = 1/2 is exact for x' = x to O(h^5): checked through the
    // convergence test above; here its weights must make the derivative consistent.
    let d_sum = D1 + D3 + D4 + D5 + D6 + D7;
    assert!(d_sum.abs() < 1e-12, "dense weights sum {d_sum}");
}

#[test]
fn dop853_tableau_satisfies_order_conditions() {
    use super::dop853::*;
    for i in (1..12).chain(13..16) {
        let sum: f64 = A[i].iter().sum();
        assert!((sum - C[i]).abs() < 1e-13, "row {i}: {sum} vs {}", C[i]);
    }
    for k in 0..8 {
        let m: f64 = (0..12).map(|j| B[j] * C[j].powi(k)).sum();
        assert!(
            (m - 1.0 / f64::from(k + 1)).abs() < 1e-13,
            "b moment {k}: {m}"
        );
    }
    for k in 0..3 {
        let m: f64 = (0..12).map(|j| BHH[j] * C[j].powi(k)).sum();
        assert!(
            (m - 1.0 / f64::from(k + 1)).abs() < 1e-13,
            "bhh moment {k}: {m}"
        );
    }
    for k in 0..5 {
        let m: f64 = (0..12).map(|j| ER[j] * C[j].powi(k)).sum();
        assert!(m.abs() < 1e-13, "error moment {k}: {m}");
    }
}
