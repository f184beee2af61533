//! What the run driver needs from a one-step method, and the pieces the methods share:
//! checked right-hand-side evaluation, stage combinations, the low-order part of the
//! Dormand–Prince dense output, error norm, step-size controller and starting step.

// Component loops over several same-length slices read best with an index.
#![allow(clippy::needless_range_loop)]

use super::{OdeSystem, Options};

/// A failure inside the run; the driver adds the work counters.
#[derive(Debug)]
pub(crate) struct Failure {
    pub t: f64,
    pub state: Vec<f64>,
    pub message: String,
}

/// Relative and absolute tolerance of the local error.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tolerances {
    pub rtol: f64,
    pub atol: f64,
}

impl Tolerances {
    /// The tolerances of a run's options.
    pub fn of(opts: &Options) -> Self {
        Self {
            rtol: opts.rtol,
            atol: opts.atol,
        }
    }

    /// Hairer's weighted RMS norm of the error estimate `e` of a step from `x` to `y`:
    /// `sqrt(mean((e_i / (atol + rtol max(|x_i|, |y_i|)))^2))`; a step is accepted when it
    /// is at most 1.
    pub fn error_norm(&self, x: &[f64], y: &[f64], mut e: impl FnMut(usize) -> f64) -> f64 {
        if x.is_empty() {
            return 0.0;
        }
        let sum: f64 = (0..x.len())
            .map(|i| {
                let sc = self.atol + self.rtol * x[i].abs().max(y[i].abs());
                let r = e(i) / sc;
                r * r
            })
            .sum();
        (sum / x.len() as f64).sqrt()
    }
}

/// Constants of the step-size controller of Hairer's codes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ControlParams {
    /// Exponent of the error (1/(q+1) less the stabilisation part).
    pub expo: f64,
    /// Lund stabilisation exponent on the previous error (0 for a plain I controller).
    pub beta: f64,
    /// Safety factor.
    pub safe: f64,
    /// Smallest ratio of new to old step.
    pub min_ratio: f64,
    /// Largest ratio of new to old step.
    pub max_ratio: f64,
}

/// Step-size controller state: proposes `h_new / h` after each attempt.
pub(crate) struct Controller {
    params: ControlParams,
    err_old: f64,
    last_rejected: bool,
}

impl Controller {
    pub fn new(params: ControlParams) -> Self {
        Self {
            params,
            err_old: 1e-4,
            last_rejected: false,
        }
    }

    /// Ratio of the next step to an accepted step of error `err <= 1`.
    pub fn accept(&mut self, err: f64) -> f64 {
        let p = self.params;
        let base = err.powf(p.expo);
        let inv =
            (base / self.err_old.powf(p.beta) / p.safe).clamp(1.0 / p.max_ratio, 1.0 / p.min_ratio);
        self.err_old = err.max(1e-4);
        let mut ratio = 1.0 / inv;
        if self.last_rejected {
            ratio = ratio.min(1.0);
        }
        self.last_rejected = false;
        ratio
    }

    /// Ratio of the retry to a rejected step of error `err > 1`.
    pub fn reject(&mut self, err: f64) -> f64 {
        let p = self.params;
        self.last_rejected = true;
        1.0 / (err.powf(p.expo) / p.safe).min(1.0 / p.min_ratio)
    }
}

/// One step from `(t, x)`, where `f = f(t, x)`, to `t + h`, with the slots for its end:
/// the new state `y` and `fy = f(t + h, y)`.
pub(crate) struct Step<'a> {
    pub t: f64,
    pub h: f64,
    pub x: &'a [f64],
    pub f: &'a [f64],
    pub y: &'a mut [f64],
    pub fy: &'a mut [f64],
}

/// A one-step method as the run driver uses it.
pub(crate) trait Stepper {
    /// Whether the method estimates its error (otherwise every step is accepted).
    const ADAPTIVE: bool;
    /// Order used by the starting-step heuristic.
    const ORDER: i32;
    /// Step-size controller constants.
    const CONTROL: ControlParams;

    /// Attempts `step`: writes the new state to `step.y` and its derivative to `step.fy`;
    /// returns the error norm (0 for fixed-step methods). The dense output of the step
    /// last prepared stays as it was (the switch location relies on it).
    fn attempt<S: OdeSystem>(&mut self, rhs: &mut Rhs<'_, S>, step: Step<'_>) -> Fallible<f64>;

    /// Builds the dense output of the step just accepted; called at most once per step,
    /// only if a sample falls inside it.
    fn prepare_dense<S: OdeSystem>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        step: &Step<'_>,
    ) -> Fallible<()>;

    /// Writes the dense-output state at `t + theta h`, `0 <= theta <= 1`.
    fn interpolate(&self, theta: f64, out: &mut [f64]);
}

/// The result of a part of the run that can stop it.
pub(crate) type Fallible<T> = Result<T, Failure>;

/// The right-hand side as the methods call it: each evaluation is counted and checked.
pub(crate) struct Rhs<'a, S> {
    pub sys: &'a mut S,
    /// Evaluations so far.
    pub evals: u64,
}

impl<S: OdeSystem> Rhs<'_, S> {
    /// Evaluates `f(t, x)` into `out`, turning an error or a non-finite component into a
    /// [`Failure`] at `(t, x)`.
    pub fn eval(&mut self, t: f64, x: &[f64], out: &mut [f64]) -> Fallible<()> {
        self.evals += 1;
        let fail = |message: String| Failure {
            t,
            state: x.to_vec(),
            message,
        };
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(fail(format!("state component {i} is {}", x[i])));
        }
        if let Err(e) = self.sys.rhs(t, x, out) {
            return Err(fail(format!("right-hand side failed: {e}")));
        }
        if let Some(i) = out.iter().position(|v| !v.is_finite()) {
            return Err(fail(format!("derivative component {i} is {}", out[i])));
        }
        Ok(())
    }

    /// Evaluates the switching functions `g(t, x)` into `out`, turning an error or a
    /// non-finite component into a [`Failure`] at `(t, x)` (as [`eval`](Rhs::eval) does).
    pub fn switches(&mut self, t: f64, x: &[f64], out: &mut [f64]) -> Fallible<()> {
        let fail = |message: String| Failure {
            t,
            state: x.to_vec(),
            message,
        };
        if let Err(e) = self.sys.switches(t, x, out) {
            return Err(fail(format!("switching functions failed: {e}")));
        }
        if let Some(i) = out.iter().position(|v| !v.is_finite()) {
            return Err(fail(format!("switching function {i} is {}", out[i])));
        }
        Ok(())
    }
}

/// `a[0] k[0][i] + a[1] k[1][i] + …`, summed from the left (as the methods' published codes
/// do, so the rounding is theirs).
#[inline(always)]
pub(crate) fn weighted<const N: usize>(a: [f64; N], k: [&[f64]; N], i: usize) -> f64 {
    let mut sum = a[0] * k[0][i];
    for j in 1..N {
        sum += a[j] * k[j][i];
    }
    sum
}

/// `out[i] = x[i] + h (a[0] k[0][i] + a[1] k[1][i] + …)` for every component: a stage or
/// solution of an explicit Runge–Kutta method.
#[inline(always)]
pub(crate) fn combine<const N: usize>(
    out: &mut [f64],
    x: &[f64],
    h: f64,
    a: [f64; N],
    k: [&[f64]; N],
) {
    for i in 0..out.len() {
        out[i] = x[i] + h * weighted(a, k, i);
    }
}

/// The four low-order coefficients of the continuous extension both Dormand–Prince
/// methods use (Hairer's `rcont1..4`): `x`, `y - x`, `h f - (y - x)` and
/// `(y - x) - h fy - (h f - (y - x))`.
pub(crate) fn dense_base(r: [&mut [f64]; 4], step: &Step<'_>) {
    let [r0, r1, r2, r3] = r;
    let Step { h, x, f, .. } = *step;
    let (y, fy) = (&*step.y, &*step.fy);
    for i in 0..x.len() {
        let dy = y[i] - x[i];
        let bspl = h * f[i] - dy;
        r0[i] = x[i];
        r1[i] = dy;
        r2[i] = bspl;
        r3[i] = dy - h * fy[i] - bspl;
    }
}

/// Hairer's starting step (HNW I, §II.4): an explicit Euler probe estimates the second
/// derivative, and the step makes the local error of a method of order `order` about 0.01.
/// `probe.h` is the time left to the end of the run (the first step is not longer), and
/// `probe.y`, `probe.fy` are scratch for the probe.
pub(crate) fn initial_step<S: OdeSystem>(
    rhs: &mut Rhs<'_, S>,
    probe: Step<'_>,
    order: i32,
    h_max: f64,
    tol: &Tolerances,
) -> Fallible<f64> {
    let Step {
        t,
        h: span,
        x,
        f,
        y,
        fy,
    } = probe;
    let sc = |i: usize| tol.atol + tol.rtol * x[i].abs();
    let dnf: f64 = (0..x.len()).map(|i| (f[i] / sc(i)).powi(2)).sum();
    let dny: f64 = (0..x.len()).map(|i| (x[i] / sc(i)).powi(2)).sum();
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        0.01 * (dny / dnf).sqrt()
    };
    h = h.min(h_max);
    if span > 0.0 {
        h = h.min(span);
    }
    for i in 0..x.len() {
        y[i] = x[i] + h * f[i];
    }
    rhs.eval(t + h, y, fy)?;
    let der2 = (0..x.len())
        .map(|i| ((fy[i] - f[i]) / sc(i)).powi(2))
        .sum::<f64>()
        .sqrt()
        / h;
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / f64::from(order))
    };
    Ok((100.0 * h).min(h1).min(h_max))
}
