//! The platform's periodic steady state under sinusoidal mount motion, by shooting: what
//! the reference table is measured on, since in the loop the isolator never restarts from
//! rest.
//!
//! The mount frequencies of a table cell are whole multiples of the grid's common
//! frequency, so the forced response repeats with the common period `T`. The state `x0`
//! on that orbit at `t = 0` is the fixed point of the period map `x0 ↦ x(T; x0)`. The
//! platform is linear to within its millimetre strokes, so the map is
//! `x(T; x0) = x_e + Φ (x0 − x_e) + p`, with `x_e` the static equilibrium, `Φ = exp(A T)`
//! from the model's exact Jacobian `A` at `x_e` (mount at rest) and `p` the forced run from
//! `x_e`: one Newton step `x0 = x_e + (I − Φ)⁻¹ p`. The run from `x0` is then checked to
//! repeat (every state within [`REPEAT_TOLERANCE`] of its range over the orbit) and
//! corrected by further steps with the same `Φ` if it does not; a cell that does not
//! repeat after [`MAX_STEPS`] is an error, never a figure.

use nalgebra::{DMatrix, DVector};

use crate::model::Model;
use crate::simulate::Trajectory;
use crate::study::StudyError;

use super::platform::{self, Damping, SineMotion, names};

/// How closely the steady run must repeat after one period: the largest change of any
/// state over the period, as a fraction of that state's range over the orbit.
pub const REPEAT_TOLERANCE: f64 = 1e-3;

/// Newton steps on the period map before a cell is given up.
pub const MAX_STEPS: usize = 4;

/// The longest common period accepted (s): a grid whose frequencies share no period this
/// short would need runs too long for a table.
pub const MAX_PERIOD_S: f64 = 5.0;

/// The common period (s) of the frequencies `f` (Hz), which must be whole multiples of a
/// millihertz: `1 / gcd`. Errors name the frequencies when the period exceeds
/// [`MAX_PERIOD_S`].
pub fn common_period(f: &[f64]) -> Result<f64, StudyError> {
    let mut g: u64 = 0;
    for &v in f {
        let m = (v * 1e3).round();
        if !(m >= 1.0 && (v * 1e3 - m).abs() < 1e-6 && m < 1e12) {
            return Err(StudyError::Failed(format!(
                "the steady-state table needs frequencies in whole millihertz, got {v} Hz"
            )));
        }
        g = gcd(g, m as u64);
    }
    let period = 1e3 / g as f64;
    if g == 0 || period > MAX_PERIOD_S {
        return Err(StudyError::Failed(format!(
            "the grid's frequencies have a common period of {period} s, more than {MAX_PERIOD_S} s: \
             choose --f-min and --f-step as multiples of {} Hz (or --response from-rest)",
            1.0 / MAX_PERIOD_S
        )));
    }
    Ok(period)
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// The shortest span that is a whole number of both `period` and `window` (s), at most
/// [`MAX_PERIOD_S`]: a steady run this long has every window alike.
pub fn measured_span(period: f64, window: f64) -> Result<f64, StudyError> {
    for n in 1..=((MAX_PERIOD_S / period).floor() as usize).max(1) {
        let s = n as f64 * period;
        let k = (s / window).round();
        if k >= 1.0 && (s - k * window).abs() < 1e-9 * s {
            return Ok(s);
        }
    }
    Err(StudyError::Failed(format!(
        "no span of at most {MAX_PERIOD_S} s is a whole number of the period {period} s and of \
         the {window} s window: choose --f-min and --f-step as multiples of {} Hz (or \
         --response from-rest)",
        1.0 / MAX_PERIOD_S
    )))
}

/// A steady periodic run.
#[derive(Clone, Debug)]
pub struct SteadyRun {
    /// The run over the measured span from the orbit's state at `t = 0`.
    pub trajectory: Trajectory,
    /// The largest change of a state over one period, relative to its range (≤
    /// [`REPEAT_TOLERANCE`]).
    pub repeat_error: f64,
    /// Newton steps taken.
    pub steps: usize,
}

/// The time grid of a steady run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// The orbit's period (s): the span shot over.
    pub period: f64,
    /// The span run on the orbit and measured (s), a whole number of periods.
    pub span: f64,
    /// Sample interval (s), a whole fraction of the period.
    pub dt: f64,
}

/// The steady response of the platform `model` to `motion` at damping `c` (both axes):
/// the orbit of `grid.period`, run over `grid.span` sampled every `grid.dt`. The model's
/// initial state is left as it was.
pub fn steady_run(
    model: &mut dyn Model,
    motion: &SineMotion,
    c: f64,
    grid: Grid,
) -> Result<SteadyRun, StudyError> {
    let saved = model.values().initial.clone();
    let result = shoot(model, motion, c, grid);
    model.values_mut().initial = saved;
    result
}

fn shoot(
    model: &mut dyn Model,
    motion: &SineMotion,
    c: f64,
    Grid { period, span, dt }: Grid,
) -> Result<SteadyRun, StudyError> {
    let x_e = equilibrium(model);
    let n = x_e.len();
    let phi = period_matrix(model, c, period)?;
    let step = (DMatrix::identity(n, n) - phi)
        .lu()
        .try_inverse()
        .ok_or_else(|| {
            format!("at C = {c} N s/m the platform has an undamped mode: no steady state")
        })?;
    motion.apply(model)?;
    let forced = run(model, &x_e, Damping::both(c), period, period)?;
    let mut x0 = add(
        &x_e,
        &step * DVector::from_vec(sub(&last_state(&forced, n), &x_e)),
    );
    let per_period = (period / dt).round() as usize;
    if per_period == 0 || (per_period as f64 * dt - period).abs() > 1e-9 * period {
        return Err(StudyError::Failed(format!(
            "the period {period} s is not a whole number of samples of {dt} s"
        )));
    }
    for steps in 1..=MAX_STEPS {
        let trajectory = run(model, &x0, Damping::both(c), span, dt)?;
        let after = trajectory
            .rows
            .get(per_period)
            .ok_or("the steady run is shorter than one period")?[..n]
            .to_vec();
        let repeat_error = repeat_error(&trajectory, &x0, &after);
        if repeat_error <= REPEAT_TOLERANCE {
            return Ok(SteadyRun {
                trajectory,
                repeat_error,
                steps,
            });
        }
        x0 = add(&x0, &step * DVector::from_vec(sub(&after, &x0)));
    }
    Err(StudyError::Failed(format!(
        "the platform's response to {} mm at {} Hz (y) and {} mm at {} Hz (z), C = {c} N s/m, does \
         not repeat within {REPEAT_TOLERANCE} after {MAX_STEPS} Newton steps",
        motion.y.0 * 1e3,
        motion.y.1,
        motion.z.0 * 1e3,
        motion.z.1
    )))
}

/// The static equilibrium: the model file's initial coordinates (not the state a previous
/// run left in `values().initial`), every speed 0.
fn equilibrium(model: &dyn Model) -> Vec<f64> {
    let mut x = crate::model::Values::defaults(model.ir()).initial;
    let n = model.n_speeds();
    x[n..].iter_mut().for_each(|v| *v = 0.0);
    x
}

/// `exp(A T)` with `A` the platform's [`state_matrix`].
fn period_matrix(model: &dyn Model, c: f64, period: f64) -> Result<DMatrix<f64>, StudyError> {
    Ok((state_matrix(model, c)? * period).exp())
}

/// The exact Jacobian `A` of the platform's state equations at its static equilibrium,
/// the mount at rest (sinusoid amplitudes 0, recorded signals unbound) and damping `c` on
/// both axes.
pub fn state_matrix(model: &dyn Model, c: f64) -> Result<DMatrix<f64>, StudyError> {
    let lin = crate::linear::linearizer_for(model.ir())?;
    let ir = model.ir().clone();
    let mut values = model.values().clone();
    for axis in 0..2 {
        values.set(&ir, names::AMPLITUDE[axis], 0.0)?;
        values.set(&ir, names::DAMPING[axis], c)?;
    }
    Ok(lin.a_matrix(0.0, &equilibrium(model), &values.params, &values.inputs)?)
}

/// Runs the platform from `x0` over `[0, t_end]` at constant damping.
fn run(
    model: &mut dyn Model,
    x0: &[f64],
    damping: Damping,
    t_end: f64,
    dt: f64,
) -> Result<Trajectory, StudyError> {
    model.values_mut().initial = x0.to_vec();
    let opts = platform::sim_options(0.0, t_end, dt);
    platform::run_scheduled(model, &opts, damping, &[], |_, _| None)
}

fn last_state(traj: &Trajectory, n: usize) -> Vec<f64> {
    traj.rows.last().map_or(vec![0.0; n], |r| r[..n].to_vec())
}

/// The largest `|after − x0|` of a state over its range in `traj`. A range is counted as
/// at least 1e-3 of the largest range among the states of its kind (coordinates, speeds),
/// so that a state the excitation barely reaches is not judged on round-off.
fn repeat_error(traj: &Trajectory, x0: &[f64], after: &[f64]) -> f64 {
    let ranges: Vec<f64> = (0..x0.len())
        .map(|i| {
            let (lo, hi) = traj
                .rows
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| {
                    (lo.min(r[i]), hi.max(r[i]))
                });
            hi - lo
        })
        .collect();
    let half = x0.len() / 2;
    let floor = |i: usize| {
        let group = if i < half {
            &ranges[..half]
        } else {
            &ranges[half..]
        };
        (1e-3 * group.iter().copied().fold(0.0, f64::max)).max(1e-300)
    };
    (0..x0.len())
        .map(|i| (after[i] - x0[i]).abs() / ranges[i].max(floor(i)))
        .fold(0.0, f64::max)
}

fn sub(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

fn add(a: &[f64], d: DVector<f64>) -> Vec<f64> {
    a.iter().zip(d.iter()).map(|(x, y)| x + y).collect()
}

#[cfg(test)]
#[path = "steady_tests.rs"]
mod tests;
