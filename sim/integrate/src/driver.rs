//! The run driver shared by all methods: argument checks, the even sample grid, the
//! step loop with step-size control, breakpoint and switch restarts and dense-output
//! sampling.

use super::stepper::{self, Controller, Failure, Fallible, Rhs, Step, Stepper, Tolerances};
use super::switching::{OnSwitch, Switching};
use super::{Method, OdeSystem, Options, Stats};

/// What a run covers: the initial time and state, the breakpoints, the end time and the
/// sample interval (as the caller gave them).
pub(crate) struct Span<'a> {
    pub t0: f64,
    pub x0: &'a [f64],
    pub breakpoints: &'a [f64],
    pub t_end: f64,
    pub dt_out: f64,
}

/// Checks the arguments of a run; the message says which one is wrong.
pub(crate) fn validate(dim: usize, span: &Span<'_>, opts: &Options) -> Result<(), String> {
    let Span {
        t0,
        x0,
        breakpoints,
        t_end,
        dt_out,
    } = *span;
    if x0.len() != dim {
        return Err(format!(
            "initial state has {} components but the system has {dim}",
            x0.len()
        ));
    }
    if let Some(i) = x0.iter().position(|v| !v.is_finite()) {
        return Err(format!("initial state component {i} is {}", x0[i]));
    }
    if !t0.is_finite() || !t_end.is_finite() || t_end < t0 {
        return Err(format!(
            "invalid time span [{t0}, {t_end}] (need finite t0 <= t_end)"
        ));
    }
    if !(dt_out.is_finite() && dt_out > 0.0) {
        return Err(format!(
            "output interval must be positive and finite, got {dt_out}"
        ));
    }
    if breakpoints.iter().any(|b| !b.is_finite()) || breakpoints.windows(2).any(|w| w[1] <= w[0]) {
        return Err("breakpoints must be finite and strictly increasing".to_string());
    }
    match opts.method {
        Method::Rk4 => match opts.dt {
            Some(dt) if dt.is_finite() && dt > 0.0 => {}
            Some(dt) => return Err(format!("rk4 step must be positive and finite, got {dt}")),
            None => return Err("rk4 needs a fixed step (dt)".to_string()),
        },
        Method::Dopri5 | Method::Dop853 => {
            if !(opts.rtol.is_finite()
                && opts.rtol > 0.0
                && opts.atol.is_finite()
                && opts.atol > 0.0)
            {
                return Err(format!(
                    "tolerances must be positive and finite, got rtol {} and atol {}",
                    opts.rtol, opts.atol
                ));
            }
            if let Some(dt) = opts.dt
                && !(dt.is_finite() && dt > 0.0)
            {
                return Err(format!(
                    "initial step must be positive and finite, got {dt}"
                ));
            }
            if opts.h_max.is_nan() || opts.h_max <= 0.0 {
                return Err(format!("h_max must be positive, got {}", opts.h_max));
            }
        }
    }
    if opts.max_steps == 0 {
        return Err("max_steps must be at least 1".to_string());
    }
    if opts.switch_repeat == 0 {
        return Err("switch_repeat must be at least 1".to_string());
    }
    if !(opts.switch_window.is_finite() && opts.switch_window >= 0.0) {
        return Err(format!(
            "switch_window must be finite and not negative, got {}",
            opts.switch_window
        ));
    }
    Ok(())
}

/// The even output grid `t0 + k dt_out`, `k = 0..=last`, each point the double nearest
/// the decimal product of `k` and `dt_out`'s shortest decimal form (the grid of 0.1 has
/// 0.3, not 0.30000000000000004), and optionally `t_end` after it when the grid does not
/// reach it.
pub(crate) struct SampleGrid {
    t0: f64,
    t_end: f64,
    dt_out: f64,
    /// `dt_out` as `digits × 10^exponent` (its shortest round-trip decimal form).
    decimal: Option<(u128, i32)>,
    next: u64,
    last: u64,
    /// One more sample at `t_end` after `last`.
    end: bool,
}

impl SampleGrid {
    pub fn new(t0: f64, t_end: f64, dt_out: f64, end_sample: bool) -> Self {
        // `as` saturates; the span was validated as finite and non-negative.
        let last = ((t_end - t0) / dt_out + 1e-9).floor() as u64;
        let mut grid = Self {
            t0,
            t_end,
            dt_out,
            decimal: decimal_form(dt_out),
            next: 0,
            last,
            end: false,
        };
        grid.end = end_sample && grid.at(last) < t_end;
        grid
    }

    /// Grid point `k` (not beyond `t_end`).
    fn at(&self, k: u64) -> f64 {
        let offset = self
            .decimal
            .and_then(|(digits, exp)| {
                let product = digits.checked_mul(u128::from(k))?;
                format!("{product}e{exp}").parse::<f64>().ok()
            })
            .unwrap_or(k as f64 * self.dt_out);
        (self.t0 + offset).min(self.t_end)
    }

    /// The next sample time not yet delivered, if any.
    fn peek(&self) -> Option<f64> {
        if self.next <= self.last {
            Some(self.at(self.next))
        } else {
            (self.end && self.next == self.last + 1).then_some(self.t_end)
        }
    }
}

/// A positive finite number as `digits × 10^exponent`, from its shortest round-trip
/// decimal form (`0.1` is `1 × 10^-1`).
fn decimal_form(v: f64) -> Option<(u128, i32)> {
    let text = format!("{v:e}");
    let (mantissa, exp) = text.split_once('e')?;
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits: u128 = format!("{int}{frac}").parse().ok()?;
    let exp: i32 = exp.parse().ok()?;
    Some((digits, exp - i32::try_from(frac.len()).ok()?))
}

/// Where a run is: the current time, the size of the next step, the step-size
/// controller that proposes it, and the switching functions' sides (if the system has
/// any).
struct Clock<'a> {
    t: f64,
    h: f64,
    control: Controller,
    switching: Option<Switching<'a>>,
}

/// The mutable state of one run: counters, sample grid and work vectors.
pub(crate) struct Run {
    pub stats: Stats,
    pub grid: SampleGrid,
    /// State at the current time.
    pub x: Vec<f64>,
    /// Derivative at the current time.
    pub f: Vec<f64>,
    /// State at the end of the attempted step.
    pub y: Vec<f64>,
    /// Derivative at the end of the attempted step.
    pub fy: Vec<f64>,
    /// Scratch for interpolated samples.
    pub buf: Vec<f64>,
}

impl Run {
    /// A run at the start of `span`, before any evaluation.
    pub fn new(span: &Span<'_>, end_sample: bool) -> Self {
        let n = span.x0.len();
        Self {
            stats: Stats::default(),
            grid: SampleGrid::new(span.t0, span.t_end, span.dt_out, end_sample),
            x: span.x0.to_vec(),
            f: vec![0.0; n],
            y: vec![0.0; n],
            fy: vec![0.0; n],
            buf: vec![0.0; n],
        }
    }

    /// Integrates over `span` with `stepper`, delivering samples, calling `on_break` at
    /// each breakpoint and `on_switch` at each located switch.
    #[allow(clippy::too_many_arguments)] // the run's parts and its three callbacks
    pub fn drive<S: OdeSystem, M: Stepper>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        stepper: &mut M,
        span: &Span<'_>,
        opts: &Options,
        on_sample: &mut impl FnMut(f64, &mut S, &[f64]) -> Result<(), String>,
        on_break: &mut impl FnMut(f64, &mut S, &mut [f64]),
        on_switch: OnSwitch<'_>,
    ) -> Result<(), Failure> {
        let Span {
            t0,
            breakpoints,
            t_end,
            ..
        } = *span;
        let t = t0;
        rhs.eval(t, &self.x, &mut self.f)?;
        let count = rhs.sys.switch_count();
        let mut switching = Switching::new(count, self.x.len(), opts, t_end - t0, on_switch);
        if let Some(sw) = &mut switching {
            sw.restart(rhs, t, &self.x)?;
        }
        if self.grid.peek().is_some_and(|ts| ts <= t0) {
            sampled(on_sample(t0, rhs.sys, &self.x), t0, &self.x)?;
            self.grid.next += 1;
        }
        let h = match opts.dt {
            Some(dt) => dt,
            None if M::ADAPTIVE => {
                let probe = Step {
                    t,
                    h: t_end - t,
                    x: &self.x,
                    f: &self.f,
                    y: &mut self.y,
                    fy: &mut self.fy,
                };
                let tol = Tolerances::of(opts);
                stepper::initial_step(rhs, probe, M::ORDER, opts.h_max, &tol)?
            }
            None => return Err(self.stopped(t, "a fixed-step method needs dt".to_string())),
        };
        let mut clock = Clock {
            t,
            h,
            control: Controller::new(M::CONTROL),
            switching,
        };
        let ends = breakpoints
            .iter()
            .copied()
            .filter(|&b| b > t0 && b < t_end)
            .chain(std::iter::once(t_end));
        for seg_end in ends {
            self.segment(rhs, stepper, &mut clock, seg_end, opts, on_sample)?;
            if seg_end < t_end {
                on_break(seg_end, rhs.sys, &mut self.x);
                if let Some(i) = self.x.iter().position(|v| !v.is_finite()) {
                    return Err(Failure {
                        t: seg_end,
                        state: self.x.clone(),
                        message: format!(
                            "state component {i} is {} after the breakpoint callback",
                            self.x[i]
                        ),
                    });
                }
                rhs.eval(clock.t, &self.x, &mut self.f)?;
                if let Some(sw) = &mut clock.switching {
                    sw.restart(rhs, clock.t, &self.x)?;
                }
                clock.control = Controller::new(M::CONTROL);
            }
        }
        Ok(())
    }

    /// Integrates from `clock.t` exactly to `seg_end`, delivering samples.
    fn segment<S: OdeSystem, M: Stepper>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        stepper: &mut M,
        clock: &mut Clock<'_>,
        seg_end: f64,
        opts: &Options,
        on_sample: &mut impl FnMut(f64, &mut S, &[f64]) -> Result<(), String>,
    ) -> Result<(), Failure> {
        let Clock {
            t,
            h,
            control,
            switching,
        } = clock;
        if seg_end - *t <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
            // Two breakpoints closer than the time resolution: nothing to integrate.
            while let Some(ts) = self.grid.peek().filter(|&ts| ts <= seg_end) {
                sampled(on_sample(ts, rhs.sys, &self.x), ts, &self.x)?;
                self.grid.next += 1;
            }
            *t = seg_end;
            return Ok(());
        }
        while *t < seg_end {
            if self.stats.steps + self.stats.rejected >= opts.max_steps {
                return Err(self.stopped(
                    *t,
                    format!(
                        "maximum number of steps ({}) reached; raise the step limit or loosen the tolerances",
                        opts.max_steps
                    ),
                ));
            }
            let remaining = seg_end - *t;
            let step = step_length::<M>(*h, remaining, opts.h_max);
            if step <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
                return Err(self.stopped(*t, format!("step size underflow (h = {step:e})")));
            }
            let attempt = Step {
                t: *t,
                h: step,
                x: &self.x,
                f: &self.f,
                y: &mut self.y,
                fy: &mut self.fy,
            };
            let err = stepper.attempt(rhs, attempt)?;
            if !err.is_finite() {
                return Err(Failure {
                    t: *t + step,
                    state: self.y.clone(),
                    message: "the error estimate is not finite".to_string(),
                });
            }
            if !M::ADAPTIVE || err <= 1.0 {
                self.stats.steps += 1;
                let t_new = if step == remaining {
                    seg_end
                } else {
                    *t + step
                };
                let switched;
                (*t, switched) = self.advance(rhs, stepper, switching, *t, t_new, on_sample)?;
                if M::ADAPTIVE {
                    let next = step * control.accept(err);
                    // A clamped last step says nothing about the right step size.
                    *h = if step == remaining { h.max(next) } else { next };
                }
                if switched {
                    // As at a breakpoint: the step history is that of the old branch.
                    *control = Controller::new(M::CONTROL);
                    if seg_end - *t <= 16.0 * f64::EPSILON * t.abs().max(1.0) {
                        // A switch within the time resolution of the segment end is at it.
                        *t = seg_end;
                    }
                }
            } else {
                self.stats.rejected += 1;
                *h = step * control.reject(err);
                if let Some(sw) = switching
                    && let Some(fraction) = sw.crossing_fraction(rhs, *t + step, &self.y)?
                {
                    // A switch in the rejected attempt bends its error estimate: retry no
                    // further than the secant estimate of the crossing (no less than 2 %
                    // of the attempt), where the old branch alone acts.
                    *h = h.min(step * fraction.max(0.02));
                }
            }
        }
        Ok(())
    }

    /// Completes the accepted step from `t` to `t_new`: locates the earliest switch in it
    /// (which may redo it shorter), delivers the samples up to where it ends and moves the
    /// state there. Returns that time and whether a switch was located.
    fn advance<S: OdeSystem, M: Stepper>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        stepper: &mut M,
        switching: &mut Option<Switching<'_>>,
        t: f64,
        t_new: f64,
        on_sample: &mut impl FnMut(f64, &mut S, &[f64]) -> Result<(), String>,
    ) -> Fallible<(f64, bool)> {
        let mut dense = false;
        let mut reached = (t_new, false);
        let mut h = t_new - t;
        if let Some(sw) = switching {
            let accepted = Step {
                t,
                h: t_new - t,
                x: &self.x,
                f: &self.f,
                y: &mut self.y,
                fy: &mut self.fy,
            };
            let found =
                sw.after_step(rhs, stepper, &mut dense, (accepted, t_new), &mut self.stats)?;
            if let Some(cut) = found {
                (reached, h) = ((cut.t, cut.switched), cut.h);
            }
        }
        self.deliver(rhs, stepper, (t, h), reached.0, &mut dense, on_sample)?;
        std::mem::swap(&mut self.x, &mut self.y);
        std::mem::swap(&mut self.f, &mut self.fy);
        Ok(reached)
    }

    /// Emits every pending sample in `(t, t_upto]` from the dense output of the accepted
    /// step `(t, h)` (`t_upto` is its end, or the switch that cut it; the state there is in
    /// `y`). `dense` says whether the stepper's dense output is built.
    fn deliver<S: OdeSystem, M: Stepper>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        stepper: &mut M,
        (t, h): (f64, f64),
        t_upto: f64,
        dense: &mut bool,
        on_sample: &mut impl FnMut(f64, &mut S, &[f64]) -> Result<(), String>,
    ) -> Result<(), Failure> {
        while let Some(ts) = self.grid.peek() {
            if ts > t_upto + 1e-12 * h {
                break;
            }
            if (t_upto - ts).abs() <= 1e-12 * h {
                sampled(on_sample(ts, rhs.sys, &self.y), ts, &self.y)?;
            } else {
                if !*dense {
                    let accepted = Step {
                        t,
                        h,
                        x: &self.x,
                        f: &self.f,
                        y: &mut self.y,
                        fy: &mut self.fy,
                    };
                    stepper.prepare_dense(rhs, &accepted)?;
                    *dense = true;
                }
                stepper.interpolate((ts - t) / h, &mut self.buf);
                sampled(on_sample(ts, rhs.sys, &self.buf), ts, &self.buf)?;
            }
            self.grid.next += 1;
        }
        Ok(())
    }

    fn stopped(&self, t: f64, message: String) -> Failure {
        Failure {
            t,
            state: self.x.clone(),
            message,
        }
    }
}

/// The next step of a method whose proposed step is `h` (the fixed step, for a fixed-step
/// method), with `remaining` left to the segment end.
fn step_length<M: Stepper>(h: f64, remaining: f64, h_max: f64) -> f64 {
    if M::ADAPTIVE {
        let proposed = h.min(h_max);
        // As in Hairer's codes: stretch a step by up to 1 % rather than leave a sliver
        // before the segment end.
        if 1.01 * proposed >= remaining {
            remaining
        } else {
            proposed
        }
    } else {
        // Equal fixed steps no longer than dt that land exactly on the segment end.
        let count = (remaining / h - 1e-9).ceil().max(1.0);
        remaining / count
    }
}

/// A sample callback's refusal (its sink failed) as the failure that stops the run at the
/// sample's time and state.
fn sampled(result: Result<(), String>, t: f64, x: &[f64]) -> Result<(), Failure> {
    result.map_err(|message| Failure {
        t,
        state: x.to_vec(),
        message,
    })
}
