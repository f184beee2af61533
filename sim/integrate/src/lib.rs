//! Time integration of `x' = f(t, x)`: adaptive Dormand–Prince 5(4) and 8(5,3) with dense
//! output, and classical fixed-step RK4, behind a small trait of our own ([`OdeSystem`]).
//!
//! # Why our own integrators and not a crate
//!
//! The project prefers a well-kept crate behind our own trait, and
//! `differential-equations` 0.7 was the candidate. It was evaluated (version 0.7.0, in a
//! scratch crate) and not adopted, for three reasons:
//!
//! 1. **No error channel from the right-hand side.** Its `ODE::diff(&self, t, &y, &mut
//!    dydt)` takes `&self` and returns `()`. A model whose mass matrix turns singular must
//!    stop the run with an error naming the time and the state; through that interface the
//!    error could only be smuggled out through interior mutability plus a poisoned
//!    derivative, after which the solver goes on shrinking the step until it gives up with
//!    its own, unrelated message.
//! 2. **Per-step overhead.** With a `Vec<f64>` state (our state size is known only at run
//!    time: interpreted models) every stage clones the state vector. On a 28-state spring
//!    chain whose right-hand side costs a few nanoseconds, its DOPRI5 at rtol 1e-8 took
//!    about 1.0 µs per step in release (1.7 µs with even-spaced output every millisecond)
//!    and seven evaluations per step; the DOPRI5 here takes about 0.46 µs per step (0.59
//!    µs with the same output; `per_step_overhead` in the tests) and six evaluations per
//!    step (first-same-as-last).
//! 3. **A moving API.** Its API was expected to change between minor versions;
//!    the methods we need are short, classical and well documented.
//!
//! `ode_solvers` 0.6 (wrong default dense output, old nalgebra) and `diffsol` (large stiff
//! systems, minutes of build time) were ruled out as well. So the three methods are
//! implemented here from their published definitions: Dormand & Prince (1980) and the
//! dense output of Shampine (1986) as given in Hairer, Nørsett & Wanner, *Solving Ordinary
//! Differential Equations I*, 2nd ed., §II.4–II.6 (DOPRI5 and DOP853 with the step-size
//! control of their codes), and the classical Runge–Kutta method with cubic Hermite dense
//! output. They are tested against analytic solutions, order conditions and convergence
//! rates in `tests.rs`.
//!
//! # Output and breakpoints
//!
//! Samples are taken on the even grid `t0, t0 + dt_out, …` from each method's dense output
//! (the integrator never shortens a step to hit a sample time). [`integrate_segments`]
//! additionally stops exactly at given breakpoints (times where the caller switches an
//! input), lets the caller change the system there, and restarts the method, so a
//! discontinuity in the right-hand side is never stepped over.
//!
//! # Switching functions
//!
//! A right-hand side with branches inside the state space (a contact that only pushes,
//! `max(0, k d + c v)`; friction `sign(v)`; a conditional) declares switching functions
//! ([`OdeSystem::switch_count`], [`OdeSystem::switches`]) whose signs select the branch.
//! After each accepted step (all three methods) they are evaluated at the step's end; if
//! one changed side (`g < 0` against `g >= 0`: an exact zero counts as positive), the
//! earliest crossing in the step is located on the dense output by a bracketing root
//! finder (Illinois regula falsi with bisection) to `max(16 ε max(|t|, 1), 1e-12 h)` in
//! time, the step is redone to just before it (so no stage of the step sees the new
//! branch), and the method restarts at the switch, as at a breakpoint, with the function
//! on its new side. Samples are delivered up to the switch from the redone step's dense
//! output and after it from the steps on the new branch. [`Stats::switches`] counts the
//! located switches, and [`integrate_switched`] reports each one (time, function, state).
//! A function that changes sign twice within one step is not seen: the step-size control
//! resolves the solution, not the functions.
//!
//! A function that chatters (Coulomb friction at stick, `x' = -sign(x)` at 0: each
//! restart on one side is pushed straight back across) would make the located switches
//! creep on by the time tolerance. So after [`Options::switch_repeat`] (8) located
//! switches of one function in a row, each within [`Options::switch_window`] (`1e-9` of
//! the run's length) of the one before, that function is suspended: its sign changes are
//! stepped over as if it had none, until its side has stayed the same at the ends of
//! `switch_repeat` consecutive accepted steps. [`Stats::suspensions`] counts how often.
//! While suspended the step-size control alone copes with the chattering right-hand
//! side: the run stays near the sliding surface (within 33 times the absolute tolerance
//! in the tests) but its steps stay short there (10 to 100 times the absolute tolerance
//! in the tests).
//!
//! A system without switching functions (the default) runs exactly as before: no extra
//! evaluation, bit-identical samples and counters.

#[cfg(test)]
mod chatter_tests;
mod dop853;
mod dopri5;
mod driver;
mod rk4;
#[cfg(test)]
mod segment_tests;
mod stepper;
mod switching;
#[cfg(test)]
mod switching_tests;
#[cfg(test)]
mod tests;

use std::fmt;

use driver::{Run, Span, validate};
use stepper::{Failure, Rhs, Tolerances};

/// A system of first-order ordinary differential equations `x' = f(t, x)`.
pub trait OdeSystem {
    /// Number of state components.
    fn dim(&self) -> usize;

    /// Writes `f(t, x)` into `dxdt` (both of length [`dim`](OdeSystem::dim)); an error (for
    /// example a singular mass matrix) stops the integration.
    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError>;

    /// Number of switching functions: 0 (the default) for a smooth right-hand side. A
    /// right-hand side with branches (`max`, `min`, `abs`, `sign`, a conditional) has one
    /// per branch point; the integrators end a step where one changes sign and restart
    /// there, so a branch switch is never stepped over (see "Switching functions" in the
    /// crate documentation).
    fn switch_count(&self) -> usize {
        0
    }

    /// Writes the switching functions `g(t, x)` (length [`switch_count`](OdeSystem::switch_count))
    /// into `g`: the right-hand side changes branch where a component changes sign. Each
    /// should be continuous in `t` and `x` (the argument of the branch, `k d + c v` for
    /// `max(0, k d + c v)`, not the branch's value), with `g >= 0` on one branch and
    /// `g < 0` on the other; where `g` is exactly 0 the right-hand side should take the
    /// branch of `g > 0` (the integrators count zero as positive, and a restart after a
    /// switch to that side may sit exactly on it). It is evaluated at the end of every accepted step and at
    /// interpolated states while a crossing is located; an error, or a value that is not
    /// finite, stops the run as a failing right-hand side does.
    fn switches(&mut self, t: f64, x: &[f64], g: &mut [f64]) -> Result<(), RhsError> {
        let _ = (t, x, g);
        Ok(())
    }
}

/// A failure of a right-hand-side evaluation, with a human-readable reason.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RhsError {
    /// What went wrong, e.g. "mass matrix is singular".
    pub message: String,
}

impl RhsError {
    /// Creates an error with the given reason.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }
}

impl fmt::Display for RhsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for RhsError {}

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Dormand–Prince 5(4), adaptive, FSAL, 4th-order dense output.
    Dopri5,
    /// Dormand–Prince 8(5,3), adaptive, 7th-order dense output (the default: see
    /// [`Options::default`]).
    #[default]
    Dop853,
    /// Classical 4th-order Runge–Kutta with a fixed step and cubic Hermite dense output.
    Rk4,
}

impl Method {
    /// The lower-case name used on the command line (`dopri5`, `dop853`, `rk4`).
    pub fn name(self) -> &'static str {
        match self {
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
            Method::Rk4 => "rk4",
        }
    }
}

impl std::str::FromStr for Method {
    type Err = UnknownMethod;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "dopri5" => Ok(Method::Dopri5),
            "dop853" => Ok(Method::Dop853),
            "rk4" => Ok(Method::Rk4),
            other => Err(UnknownMethod(other.into())),
        }
    }
}

/// A method name that is none of `dopri5`, `dop853` and `rk4` (the name given).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownMethod(pub String);

impl fmt::Display for UnknownMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown integration method `{}` (expected dopri5, dop853 or rk4)",
            self.0
        )
    }
}

impl std::error::Error for UnknownMethod {}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Settings of an integration run.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The method.
    pub method: Method,
    /// Relative tolerance of the adaptive methods (per component, on the local error).
    pub rtol: f64,
    /// Absolute tolerance of the adaptive methods.
    pub atol: f64,
    /// RK4: the fixed step (required). Adaptive methods: the initial step; `None` lets the
    /// integrator choose one (Hairer's starting-step algorithm).
    pub dt: Option<f64>,
    /// Largest step allowed (adaptive methods).
    pub h_max: f64,
    /// Largest number of step attempts (accepted plus rejected) over the whole run.
    pub max_steps: u64,
    /// Also sample at `t_end` when the grid `t0 + k dt_out` does not reach it.
    pub end_sample: bool,
    /// Chattering guard: after this many located switches of one switching function in a
    /// row, each within [`switch_window`](Options::switch_window) of the one before, that
    /// function's switches are no longer located until its sign has stayed the same over
    /// this many accepted steps (see "Switching functions" in the crate documentation).
    /// At least 1; no effect on a system without switching functions.
    pub switch_repeat: u32,
    /// The chattering guard's window, relative to the run's length `t_end - t0`: located
    /// switches of one function closer than this in time count as repeated. Finite and not
    /// negative; 0 counts only switches at the same instant.
    pub switch_window: f64,
}

/// The default is DOP853 at rtol 1e-9, atol 1e-11, chosen by measurement
/// (`cargo bench -p kanesim --bench integrators`, BENCHMARKS.md): of the settings at least as
/// accurate as Dormand–Prince 5(4) at rtol 1e-8, atol 1e-10 (the default before) on every
/// model in `models/`, the one that takes the least total time over them.
impl Default for Options {
    fn default() -> Self {
        Self {
            method: Method::Dop853,
            rtol: 1e-9,
            atol: 1e-11,
            dt: None,
            h_max: f64::INFINITY,
            max_steps: 1_000_000,
            end_sample: false,
            switch_repeat: 8,
            switch_window: 1e-9,
        }
    }
}

/// Work counters of an integration run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected step attempts (error estimate above tolerance).
    pub rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Located switches: sign changes of a switching function at which a step was cut
    /// (or ended) and the method restarted; each function that switched counts.
    pub switches: u64,
    /// How often the chattering guard stopped locating a switching function
    /// ([`Options::switch_repeat`]).
    pub suspensions: u64,
}

/// Lists the switches only when there were any (a system without switching functions
/// reads as before).
impl fmt::Display for Stats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "steps: {}, rejected: {}, rhs evaluations: {}",
            self.steps, self.rejected, self.rhs_evals
        )?;
        if self.switches > 0 || self.suspensions > 0 {
            write!(
                f,
                ", switches: {}, suspensions: {}",
                self.switches, self.suspensions
            )?;
        }
        Ok(())
    }
}

/// Why and where an integration run stopped early. Samples at times before `t` were
/// already delivered to the sample callback and remain valid.
#[derive(Debug, Clone, PartialEq)]
pub struct IntegrationError {
    /// Time of the failure: the time at which the right-hand side failed or returned a
    /// non-finite value, or the time the integration had reached.
    pub t: f64,
    /// The offending state: the argument of the failing right-hand-side evaluation, or
    /// the last accepted state.
    pub state: Vec<f64>,
    /// What went wrong.
    pub message: String,
    /// Work done up to the failure.
    pub stats: Stats,
}

impl fmt::Display for IntegrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "integration stopped at t = {}: {} (state: {:?})",
            self.t, self.message, self.state
        )
    }
}

impl std::error::Error for IntegrationError {}

/// Integrates `sys` from `(t0, x0)` to `t_end`, calling `on_sample(t, x)` at
/// `t0, t0 + dt_out, t0 + 2 dt_out, …` up to `t_end` (the last grid point not after
/// `t_end`; a point within 1e-9 `dt_out` of `t_end` counts as `t_end`; with
/// [`Options::end_sample`], `t_end` itself after it). `k dt_out` is the decimal product of
/// `k` and `dt_out`'s shortest decimal form (0.3 on the grid of 0.1). The samples come
/// from the method's dense output. Returns the work counters, or the failure (after the
/// samples computed before it were delivered).
pub fn integrate<S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    dt_out: f64,
    opts: &Options,
    on_sample: impl FnMut(f64, &[f64]),
) -> Result<Stats, IntegrationError> {
    integrate_segments(
        sys,
        t0,
        x0,
        &[],
        t_end,
        dt_out,
        opts,
        on_sample,
        |_, _, _| {},
    )
}

/// Like [`integrate`], but the integration stops exactly at every breakpoint in
/// `(t0, t_end)` (strictly increasing, finite), calls `on_break(t_b, sys, x)` — where the
/// caller may switch inputs of `sys` or even change the state `x` — and restarts the
/// method from there. Samples stay on the same even grid; a sample that falls on a
/// breakpoint is taken before `on_break`. Breakpoints at or outside `t0` and `t_end` are
/// ignored.
#[allow(clippy::too_many_arguments)] // the time span, grid and both callbacks are all needed
pub fn integrate_segments<S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    x0: &[f64],
    breakpoints: &[f64],
    t_end: f64,
    dt_out: f64,
    opts: &Options,
    mut on_sample: impl FnMut(f64, &[f64]),
    on_break: impl FnMut(f64, &mut S, &mut [f64]),
) -> Result<Stats, IntegrationError> {
    integrate_observed(
        sys,
        t0,
        x0,
        breakpoints,
        t_end,
        dt_out,
        opts,
        |t, _, x| {
            on_sample(t, x);
            Ok(())
        },
        on_break,
    )
}

/// Like [`integrate_segments`], but `on_sample(t, sys, x)` also gets the system (to
/// evaluate outputs at the sample) and may stop the run by returning `Err(message)` (a
/// sink that cannot take the sample): the run then fails at that sample's time and state.
#[allow(clippy::too_many_arguments)] // the time span, grid and both callbacks are all needed
pub fn integrate_observed<S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    x0: &[f64],
    breakpoints: &[f64],
    t_end: f64,
    dt_out: f64,
    opts: &Options,
    on_sample: impl FnMut(f64, &mut S, &[f64]) -> Result<(), String>,
    on_break: impl FnMut(f64, &mut S, &mut [f64]),
) -> Result<Stats, IntegrationError> {
    integrate_switched(
        sys,
        t0,
        x0,
        breakpoints,
        t_end,
        dt_out,
        opts,
        on_sample,
        on_break,
        |_, _, _| {},
    )
}

/// Like [`integrate_observed`], and `on_switch(t, i, x)` is called at each located switch
/// of switching function `i` (see [`OdeSystem::switches`]) with the time and state at
/// which the method restarts, as soon as it is located (before the samples of the step
/// that ends there). A system without switching functions never calls it.
#[allow(clippy::too_many_arguments)] // the time span, grid and the three callbacks are all needed
pub fn integrate_switched<S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    x0: &[f64],
    breakpoints: &[f64],
    t_end: f64,
    dt_out: f64,
    opts: &Options,
    mut on_sample: impl FnMut(f64, &mut S, &[f64]) -> Result<(), String>,
    mut on_break: impl FnMut(f64, &mut S, &mut [f64]),
    mut on_switch: impl FnMut(f64, usize, &[f64]),
) -> Result<Stats, IntegrationError> {
    let fail = |message: String| IntegrationError {
        t: t0,
        state: x0.to_vec(),
        message,
        stats: Stats::default(),
    };
    let span = Span {
        t0,
        x0,
        breakpoints,
        t_end,
        dt_out,
    };
    validate(sys.dim(), &span, opts).map_err(fail)?;
    let (n, tol) = (x0.len(), Tolerances::of(opts));
    let mut run = Run::new(&span, opts.end_sample);
    let mut rhs = Rhs { sys, evals: 0 };
    // The three methods share one driver; only the stepper differs.
    macro_rules! drive_with {
        ($stepper:expr) => {
            run.drive(
                &mut rhs,
                &mut $stepper,
                &span,
                opts,
                &mut on_sample,
                &mut on_break,
                &mut on_switch,
            )
        };
    }
    let result = match opts.method {
        Method::Dopri5 => drive_with!(dopri5::Dopri5::new(n, tol)),
        Method::Dop853 => drive_with!(dop853::Dop853::new(n, tol)),
        Method::Rk4 => drive_with!(rk4::Rk4::new(n)),
    };
    let stats = Stats {
        rhs_evals: rhs.evals,
        ..run.stats
    };
    result
        .map(|()| stats)
        .map_err(|Failure { t, state, message }| IntegrationError {
            t,
            state,
            message,
            stats,
        })
}
