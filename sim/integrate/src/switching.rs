//! Switching functions: detecting a sign change at the end of an accepted step, locating
//! the earliest crossing on the step's dense output, and the guard against chattering
//! (Zeno and sliding modes).
//!
//! # Sides and exact zeros
//!
//! Each value of a switching function lies on one of two sides: negative (`g < 0`) or
//! non-negative (`g >= 0`; an exact zero counts as positive). A function has switched
//! over a step when its side at the end differs from its side at the start. A function
//! that falls to exactly zero and returns has not switched; one that rises from below to
//! exactly zero has (where it reaches zero). A function that changes sign
//! twice within one step is not seen (the sides at the ends agree).
//!
//! # Locating
//!
//! After an accepted step over which a located function changed side, the earliest
//! crossing is bracketed on the step's dense output between a time where every function
//! that switched over the step is still on its starting side and a time where at least one
//! is not. The bracket is narrowed by regula falsi with the Illinois modification (the
//! trial point is the earliest secant estimate over the functions that changed side
//! across the bracket; a value at an end kept twice in a row is halved), with a bisection
//! whenever a trial did not halve the bracket, until it is no wider than the time
//! tolerance `max(16 ε max(|t|, 1), 1e-12 h)` (a few ulps of `t`, and no finer than
//! `1e-12` of the step `h`).
//!
//! The accepted step's stages after the crossing saw the new branch, which bends its dense
//! output (a jump in the right-hand side moves it by `h` times the jump). So the step is
//! redone from its start to the bracket's left end, where no stage sees the new branch;
//! if that redone step crosses after all (the bent output put the bracket late), the
//! crossing is bracketed on the redone step and the step redone again (at most four
//! times; a redone step that fails its error test, having stepped over the crossing, is
//! redone to the secant estimate of the crossing instead). The switch time is the
//! bracket's right end, reached from the redone step's end by an Euler step across the
//! bracket: the function is there on its new side, so the method, restarted there (as at
//! a breakpoint: new derivative, fresh step-size controller), sees the new branch from its
//! first stage. Samples up to the switch come from the redone step's dense output.
//!
//! A rejected attempt over which a located function changed side is retried no longer
//! than to the secant estimate of the crossing (the crossing bends the error estimate,
//! and a step that ends before it is accepted at its natural size).

//! # The chattering guard
//!
//! Each located switch of a function that follows its previous located switch within
//! the window (`Options::switch_window` times the run's span) extends that function's
//! burst; any other starts a new burst of one. When a burst reaches
//! `Options::switch_repeat` switches, the function is suspended: its sign changes are no
//! longer located (the steps go over them, as if the function were absent) until its side
//! has stayed the same at the ends of `switch_repeat` consecutive accepted steps.
//! `Stats::suspensions` counts how often that happened.

use super::stepper::{Fallible, Rhs, Step, Stepper};
use super::{OdeSystem, Options, Stats};

/// The side of zero a value of a switching function lies on (`true`: `g >= 0`).
fn side(g: f64) -> bool {
    g >= 0.0
}

/// Whether any of the functions `candidates` lies on another side in `g` than in `start`.
fn crossed(start: &[f64], g: &[f64], candidates: &[usize]) -> bool {
    candidates.iter().any(|&i| side(g[i]) != side(start[i]))
}

/// The time tolerance of the root finder on a step of length `h` ending at `t_end`.
pub(crate) fn time_tolerance(t_end: f64, h: f64) -> f64 {
    (16.0 * f64::EPSILON * t_end.abs().max(1.0)).max(1e-12 * h)
}

/// Most iterations of the root finder: the bracket at least halves every two iterations,
/// and from a step down to `1e-12` of it takes at most 80.
const MAX_ITERATIONS: usize = 200;

/// Most times a step is redone towards a crossing: each redone step ends at the left end
/// of the bracket located on the step before, and is located on again only if it crossed
/// after all.
const MAX_REDOS: usize = 4;

/// Which end of the bracket the last trial replaced.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Moved {
    Left,
    Right,
    Neither,
}

/// A bracket `[ta, tb]` of the earliest crossing: at `ta` every candidate is on its side
/// in `start`, at `tb` at least one is not. `ga`, `gb` and `gm` hold the functions at the
/// ends and at the trial point.
pub(crate) struct Bracket<'a> {
    pub ta: f64,
    pub tb: f64,
    pub start: &'a [f64],
    pub ga: &'a mut Vec<f64>,
    pub gb: &'a mut Vec<f64>,
    pub gm: &'a mut Vec<f64>,
    pub candidates: &'a [usize],
}

impl Bracket<'_> {
    /// The fraction of the bracket at which the earliest secant estimate of a crossing
    /// lies, with the ends' values weighted by `wa` and `wb` (Illinois).
    fn secant(&self, wa: f64, wb: f64) -> f64 {
        let mut frac = 1.0f64;
        for &i in self.candidates {
            let (a, b) = (wa * self.ga[i], wb * self.gb[i]);
            if side(self.gb[i]) != side(self.start[i]) && a != b {
                frac = frac.min(a / (a - b));
            }
        }
        frac
    }

    /// Narrows the bracket to `tol` with `eval(t, g)`, which writes the functions at `t`;
    /// returns its ends (`ga` and `gb` then hold the functions there).
    pub fn narrow(
        &mut self,
        tol: f64,
        mut eval: impl FnMut(f64, &mut [f64]) -> Fallible<()>,
    ) -> Fallible<(f64, f64)> {
        let (mut wa, mut wb, mut moved, mut bisect) = (1.0, 1.0, Moved::Neither, false);
        for _ in 0..MAX_ITERATIONS {
            let width = self.tb - self.ta;
            if width <= tol {
                break;
            }
            let frac = if bisect { 0.5 } else { self.secant(wa, wb) };
            let tm = (self.ta + frac * width).clamp(self.ta + 0.5 * tol, self.tb - 0.5 * tol);
            if !(tm > self.ta && tm < self.tb) {
                break;
            }
            eval(tm, self.gm)?;
            if crossed(self.start, self.gm, self.candidates) {
                self.tb = tm;
                std::mem::swap(self.gb, self.gm);
                wa = if moved == Moved::Right { 0.5 * wa } else { 1.0 };
                wb = 1.0;
                moved = Moved::Right;
            } else {
                self.ta = tm;
                std::mem::swap(self.ga, self.gm);
                wb = if moved == Moved::Left { 0.5 * wb } else { 1.0 };
                wa = 1.0;
                moved = Moved::Left;
            }
            bisect = self.tb - self.ta > 0.5 * width;
        }
        Ok((self.ta, self.tb))
    }
}

/// The chattering guard's record of one function.
#[derive(Clone, Copy)]
struct Guard {
    /// Time of its last located switch.
    last: f64,
    /// Located switches in its current burst.
    burst: u32,
    /// Whether its switches are no longer located.
    suspended: bool,
    /// Accepted steps since its side last changed (while suspended).
    calm: u32,
}

/// Where an accepted step with a crossing now ends.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cut {
    /// The step's new end: the switch time, or where the redone step stopped short of it.
    pub t: f64,
    /// The length of the step whose dense output covers `(start, t]`.
    pub h: f64,
    /// Whether a switch was located at `t` (the method restarts there).
    pub switched: bool,
}

/// Called with each located switch: its time, the function's index and the state.
pub(crate) type OnSwitch<'a> = &'a mut dyn FnMut(f64, usize, &[f64]);

/// The switching functions' state in a run (only for a system that has some).
pub(crate) struct Switching<'a> {
    /// The functions at the current time.
    g: Vec<f64>,
    /// The functions at the end of the accepted step.
    g_end: Vec<f64>,
    /// Root-finder values at the bracket's ends and its trial point.
    ga: Vec<f64>,
    gb: Vec<f64>,
    gm: Vec<f64>,
    /// Functions that switched over the step and are located.
    candidates: Vec<usize>,
    /// Interpolated state.
    state: Vec<f64>,
    guard: Vec<Guard>,
    repeat: u32,
    window: f64,
    on_switch: OnSwitch<'a>,
}

impl<'a> Switching<'a> {
    /// The switching state of a system with `count` functions and `n` states, or `None`
    /// for a system without any. `span` is the run's length.
    pub fn new(
        count: usize,
        n: usize,
        opts: &Options,
        span: f64,
        on_switch: OnSwitch<'a>,
    ) -> Option<Self> {
        (count > 0).then(|| Self {
            g: vec![0.0; count],
            g_end: vec![0.0; count],
            ga: vec![0.0; count],
            gb: vec![0.0; count],
            gm: vec![0.0; count],
            candidates: Vec::with_capacity(count),
            state: vec![0.0; n],
            guard: vec![
                Guard {
                    last: f64::NEG_INFINITY,
                    burst: 0,
                    suspended: false,
                    calm: 0,
                };
                count
            ],
            repeat: opts.switch_repeat,
            window: opts.switch_window * span,
            on_switch,
        })
    }

    /// Evaluates the functions at a (re)start `(t, x)`: the sides later steps compare with.
    pub fn restart<S: OdeSystem>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        t: f64,
        x: &[f64],
    ) -> Fallible<()> {
        rhs.switches(t, x, &mut self.g)
    }

    /// After the accepted `step` (from `step.t` to `t_end`): evaluates the functions at
    /// its end and, if a located one changed side, brackets the earliest crossing on the
    /// dense output and redoes the step up to the bracket's left end, so that no stage
    /// sees the new branch; if the redone step crosses after all, the crossing is
    /// bracketed again on its dense output and the step redone again. The switch is at
    /// the bracket's right end, reached from the redone step's end by an Euler step across
    /// the bracket (no wider than the time tolerance). Returns `None` (no switch, the step
    /// stands) or where the step now ends, with `step.y` and `step.fy` the state there and
    /// its derivative. `dense` says whether the stepper's dense output (of the step in the
    /// result) is built.
    pub fn after_step<S: OdeSystem, M: Stepper>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        stepper: &mut M,
        dense: &mut bool,
        (step, t_end): (Step<'_>, f64),
        stats: &mut Stats,
    ) -> Fallible<Option<Cut>> {
        rhs.switches(t_end, step.y, &mut self.g_end)?;
        if !self.crossings(false) {
            self.settle(false);
            return Ok(None);
        }
        if !*dense {
            stepper.prepare_dense(rhs, &step)?;
        }
        let (mut ta, mut tb) = self.locate(rhs, stepper, &step, t_end)?;
        let Step { t, x, f, y, fy, .. } = step;
        let mut h_dense = step.h;
        // The crossing as last located, and the length of the step whose dense output
        // located it (the stepper keeps that output while steps are attempted).
        let mut located = tb;
        for round in 1..=MAX_REDOS {
            // A crossing within the tolerance of the start: redo the step to it (its new
            // branch then acts over no more than the tolerance).
            let t_redo = if ta - t <= time_tolerance(tb, tb - t) {
                tb
            } else {
                ta
            };
            let h = t_redo - t;
            let err = stepper.attempt(rhs, Step { t, h, x, f, y, fy })?;
            let redone = Step { t, h, x, f, y, fy };
            if !err.is_finite() || (M::ADAPTIVE && err > 1.0) {
                // The bracket lies past the crossing and the redone step stepped over it:
                // redo the step to the secant estimate of the crossing.
                stats.rejected += 1;
                if err.is_finite() && round < MAX_REDOS {
                    rhs.switches(t_redo, redone.y, &mut self.g_end)?;
                    if let Some(fraction) = self.secant_fraction() {
                        let guess = t + (fraction * h).max(time_tolerance(t_redo, h));
                        (ta, tb) = (guess, guess);
                        continue;
                    }
                }
                break;
            }
            stats.steps += 1;
            *dense = false;
            rhs.switches(t_redo, redone.y, &mut self.g_end)?;
            let crossed = self.crossings(false);
            if t_redo == tb || !crossed {
                stepper.prepare_dense(rhs, &redone)?;
                *dense = true;
                if !crossed && t_redo == tb {
                    self.settle(false);
                    return Ok(Some(Cut {
                        t: tb,
                        h,
                        switched: false,
                    }));
                }
                if !crossed {
                    return self.across(rhs, (ta, tb, h), redone, stats).map(Some);
                }
                std::mem::swap(&mut self.gb, &mut self.g_end);
                return Ok(Some(self.switch_at(tb, h, redone.y, stats)));
            }
            stepper.prepare_dense(rhs, &redone)?;
            (ta, tb) = self.locate(rhs, stepper, &redone, t_redo)?;
            (located, h_dense) = (tb, h);
        }
        // Out of redos: the crossing as last located, on that step's dense output.
        stepper.interpolate((located - t) / h_dense, y);
        rhs.switches(located, y, &mut self.gb)?;
        self.crossings(true);
        rhs.eval(located, y, fy)?;
        *dense = true;
        Ok(Some(self.switch_at(located, h_dense, y, stats)))
    }

    /// The fraction of the step from `g` to `g_end` at which the earliest candidate would
    /// cross if it changed linearly, or `None` if none changed side.
    fn secant_fraction(&mut self) -> Option<f64> {
        if !self.crossings(false) {
            return None;
        }
        let (g, g_end) = (&self.g, &self.g_end);
        let fraction = |&i: &usize| g[i] / (g[i] - g_end[i]);
        self.candidates.iter().map(fraction).reduce(f64::min)
    }

    /// After a step redone to the bracket's left end `ta` ending on the old side: an
    /// Euler step to the right end `tb`; if a located function is on its new side there,
    /// the switch is at `tb`, else the redone step stands (the crossing comes later). With
    /// `ta == tb` the crossing is not bracketed any more: the redone step stands.
    fn across<S: OdeSystem>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        (ta, tb, h): (f64, f64, f64),
        redone: Step<'_>,
        stats: &mut Stats,
    ) -> Fallible<Cut> {
        for ((s, y), fy) in self.state.iter_mut().zip(&*redone.y).zip(&*redone.fy) {
            *s = y + (tb - ta) * fy;
        }
        rhs.switches(tb, &self.state, &mut self.gb)?;
        if !self.crossings(true) {
            self.settle(false);
            return Ok(Cut {
                t: ta,
                h,
                switched: false,
            });
        }
        redone.y.copy_from_slice(&self.state);
        rhs.eval(tb, redone.y, redone.fy)?;
        Ok(self.switch_at(tb, h, redone.y, stats))
    }

    /// Records the switch at `(t, x)` (the functions there in `gb`, the dense output of a
    /// step of length `h` covering the time before it).
    fn switch_at(&mut self, t: f64, h: f64, x: &[f64], stats: &mut Stats) -> Cut {
        self.record(t, x, stats);
        Cut {
            t,
            h,
            switched: true,
        }
    }

    /// After a rejected attempt ending at `(t_end, y)`: the fraction of the attempt at
    /// which the earliest located function would cross if it changed linearly from the
    /// start to the attempt's end, or `None` if none changed side.
    pub fn crossing_fraction<S: OdeSystem>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        t_end: f64,
        y: &[f64],
    ) -> Fallible<Option<f64>> {
        rhs.switches(t_end, y, &mut self.g_end)?;
        Ok(self.secant_fraction())
    }

    /// Finds which located functions changed side from `g` to `g_end` (to `gb` if
    /// `bracket`); whether any did.
    fn crossings(&mut self, bracket: bool) -> bool {
        let now = if bracket { &self.gb } else { &self.g_end };
        self.candidates.clear();
        for (i, guard) in self.guard.iter().enumerate() {
            if !guard.suspended && side(now[i]) != side(self.g[i]) {
                self.candidates.push(i);
            }
        }
        !self.candidates.is_empty()
    }

    /// Brackets the earliest crossing of a candidate on the dense output of `step` (ending
    /// at `t_end`) to the time tolerance; leaves the functions at the ends in `ga`, `gb`.
    fn locate<S: OdeSystem, M: Stepper>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        stepper: &M,
        step: &Step<'_>,
        t_end: f64,
    ) -> Fallible<(f64, f64)> {
        let tol = time_tolerance(t_end, step.h);
        self.ga.copy_from_slice(&self.g);
        self.gb.copy_from_slice(&self.g_end);
        let mut bracket = Bracket {
            ta: step.t,
            tb: t_end,
            start: &self.g,
            ga: &mut self.ga,
            gb: &mut self.gb,
            gm: &mut self.gm,
            candidates: &self.candidates,
        };
        let state = &mut self.state;
        bracket.narrow(tol, |t, g| {
            stepper.interpolate((t - step.t) / step.h, state);
            rhs.switches(t, state, g)
        })
    }

    /// Counts (and reports) the switch at `(t, x)` of the candidates that changed side by
    /// then (the functions there in `gb`), updates their bursts, and moves the current
    /// values on.
    fn record(&mut self, t: f64, x: &[f64], stats: &mut Stats) {
        for &i in &self.candidates {
            if side(self.gb[i]) == side(self.g[i]) {
                continue;
            }
            stats.switches += 1;
            (self.on_switch)(t, i, x);
            let guard = &mut self.guard[i];
            guard.burst = if t - guard.last <= self.window {
                guard.burst.saturating_add(1)
            } else {
                1
            };
            guard.last = t;
            if guard.burst >= self.repeat {
                *guard = Guard {
                    burst: 0,
                    suspended: true,
                    calm: 0,
                    ..*guard
                };
                stats.suspensions += 1;
            }
        }
        self.settle(true);
    }

    /// Moves the current values to those at the step's new end (`g_end`, or `gb` if
    /// `bracket`: a switch), counting the calm steps of the suspended functions and
    /// lifting a suspension after `repeat` of them.
    fn settle(&mut self, bracket: bool) {
        let now = if bracket { &self.gb } else { &self.g_end };
        for (i, guard) in self.guard.iter_mut().enumerate() {
            if guard.suspended {
                guard.calm = if side(now[i]) == side(self.g[i]) {
                    guard.calm + 1
                } else {
                    0
                };
                if guard.calm >= self.repeat {
                    guard.suspended = false;
                }
            }
        }
        if bracket {
            std::mem::swap(&mut self.g, &mut self.gb);
        } else {
            std::mem::swap(&mut self.g, &mut self.g_end);
        }
    }
}
