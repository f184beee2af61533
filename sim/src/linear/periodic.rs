//! The period map of a time-periodic model and its derivative, the monodromy matrix (by
//! forward differences, [`monodromy`]: the project's one computation of it, also behind
//! [`crate::linear::floquet`]); periodic orbits, the initial state that the model repeats
//! after one period (shooting with Newton's method on the period map); and the Floquet
//! multipliers of that orbit (the eigenvalues of its monodromy matrix by central
//! differences, see [`STABLE_MODULUS`] for why not the shooting's Jacobian).
//!
//! A model's neutral directions (a free vehicle's translations and rotations, a uniform
//! velocity added to it) make the period map's Jacobian singular: the Newton steps take
//! the minimum-norm solution of a truncated singular value decomposition, which moves
//! only along the directions that matter. Which states must repeat is the caller's to say;
//! [`shoot`] decides it from the model alone: every state but the coordinates the
//! right-hand side does not depend on.

use nalgebra::{DMatrix, DVector, SVD};

use crate::integrate::{Options, integrate};
use crate::model::Model;
use crate::simulate::ModelOde;

use super::LinearError;
use super::floquet::{FloquetExponent, exponents, floquet_options};

/// Largest multiplier modulus of an orbit still called stable. The neutral directions of a
/// free vehicle sit at 1, but in pairs (a tilt and the rate that drifts it, a Jordan
/// block), whose computed eigenvalues move by the square root of the monodromy matrix's
/// error: some 1e-11 at [`floquet_options`], so about 3e-6. Ten times `√1e-11` keeps a
/// margin over that (in one run of the default stability maps, the neutral points lay at
/// most 5.1e-6 above 1 and the least unstable point 2.75e-4 above). At 1e-5, with the
/// shooting's forward-difference multipliers, the verdicts of neutral points followed
/// round-off.
pub const STABLE_MODULUS: f64 = 1.0 + 3.2e-5;

/// A periodic orbit of the driven model.
#[derive(Clone, Debug)]
pub struct PeriodicOrbit {
    /// The state at `t = 0` (free coordinates, then speeds).
    pub x0: Vec<f64>,
    /// The period (s).
    pub period: f64,
    /// Largest absolute mismatch `|x(T) - x(0)|` over the repeating components.
    pub residual: f64,
    /// Newton iterations taken.
    pub iterations: usize,
    /// The Floquet multipliers of the period map on the repeating components, largest
    /// modulus first; empty if their eigenvalue iteration failed.
    pub multipliers: Vec<FloquetExponent>,
}

impl PeriodicOrbit {
    /// The largest multiplier modulus (above 1: the orbit is unstable).
    pub fn max_modulus(&self) -> f64 {
        self.multipliers
            .iter()
            .map(|m| m.modulus)
            .fold(0.0, f64::max)
    }
}

/// The state after one period from `x0` at `t = 0`.
pub fn period_map(
    model: &mut dyn Model,
    x0: &[f64],
    period: f64,
    opts: &Options,
) -> Result<Vec<f64>, LinearError> {
    let mut last = x0.to_vec();
    let mut sys = ModelOde::new(model);
    integrate(&mut sys, 0.0, x0, period, period, opts, |_, x| {
        last.copy_from_slice(x)
    })?;
    Ok(last)
}

/// The states at `k period / n`, `k = 0..=n`, from `x0` at `t = 0`.
pub fn sample_period(
    model: &mut dyn Model,
    x0: &[f64],
    period: f64,
    n: usize,
    opts: &Options,
) -> Result<Vec<Vec<f64>>, LinearError> {
    let mut out = Vec::with_capacity(n + 1);
    let mut sys = ModelOde::new(model);
    integrate(
        &mut sys,
        0.0,
        x0,
        period,
        period / n as f64,
        opts,
        |_, x| out.push(x.to_vec()),
    )?;
    Ok(out)
}

/// Columns of the monodromy matrix and where the trajectory ends.
#[derive(Clone, Debug, PartialEq)]
pub struct Monodromy {
    /// `∂x(T)/∂x_c(0)` for the requested columns `c` (all rows).
    pub matrix: DMatrix<f64>,
    /// The state after one period from the unperturbed start, `x(T)`.
    pub end_state: Vec<f64>,
}

/// How [`monodromy`] differences the period map, each column `c` with the step
/// `h = 1e-6 max(|x_c|, 1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Differences {
    /// `(x(T; x0 + h e_c) − x(T; x0)) / h`: one period map a column, error `O(h)` where
    /// the model is nonlinear (shooting, whose Newton steps need no more).
    Forward,
    /// `(x(T; x0 + h e_c) − x(T; x0 − h e_c)) / 2h`: two a column, error `O(h²)`
    /// (Floquet analysis: near-neutral multipliers within 1e-6 of the unit circle).
    Central,
}

impl Differences {
    /// The step `h` relative to `max(|x_c|, 1)`.
    pub fn relative_step(self) -> f64 {
        match self {
            Differences::Forward => 1e-6,
            Differences::Central => 1e-5,
        }
    }
}

/// The columns `cols` of the monodromy matrix of `model` over `period` about the
/// trajectory from `x0` at `t = 0`, with the period map integrated at `opts`.
pub fn monodromy(
    model: &mut dyn Model,
    x0: &[f64],
    cols: &[usize],
    period: f64,
    scheme: Differences,
    opts: &Options,
) -> Result<Monodromy, LinearError> {
    let end_state = period_map(model, x0, period, opts)?;
    let mut matrix = DMatrix::zeros(x0.len(), cols.len());
    for (c, &j) in cols.iter().enumerate() {
        let h = scheme.relative_step() * x0[j].abs().max(1.0);
        let mut x = x0.to_vec();
        x[j] += h;
        let ahead = period_map(model, &x, period, opts)?;
        let (behind, span) = match scheme {
            Differences::Forward => (end_state.clone(), h),
            Differences::Central => {
                x[j] = x0[j] - h;
                (period_map(model, &x, period, opts)?, 2.0 * h)
            }
        };
        for (i, (a, b)) in ahead.iter().zip(&behind).enumerate() {
            matrix[(i, c)] = (a - b) / span;
        }
    }
    Ok(Monodromy { matrix, end_state })
}

/// The Floquet multipliers of the orbit through `x0` on the components `repeat`, from
/// the monodromy matrix by central differences at [`floquet_options`], as
/// [`crate::linear::floquet`] computes them. Not the shooting's forward-difference
/// Jacobian: a free vehicle's neutral directions pair up (a tilt and the rate that drifts
/// it) into Jordan blocks at 1, whose computed eigenvalues move by the square root of the
/// matrix's error, some 3e-5 for the forward differences, which is more than
/// the stability threshold and made the verdict of such an orbit follow round-off.
/// Empty if the eigenvalue iteration failed.
fn orbit_multipliers(
    model: &mut dyn Model,
    x0: &[f64],
    repeat: &[usize],
    period: f64,
) -> Result<Vec<FloquetExponent>, LinearError> {
    let phi = monodromy(
        model,
        x0,
        repeat,
        period,
        Differences::Central,
        &floquet_options(),
    )?;
    let phi = phi.matrix.select_rows(repeat);
    Ok(exponents(&phi, period).unwrap_or_default())
}

/// The Jacobian `∂x_r(T)/∂x_c(0)` of the period map for rows `rows` and columns `cols`
/// (part of the monodromy matrix), and the map's value at `x0`.
fn jacobian(
    model: &mut dyn Model,
    x0: &[f64],
    rows: &[usize],
    cols: &[usize],
    period: f64,
    opts: &Options,
) -> Result<(DMatrix<f64>, Vec<f64>), LinearError> {
    let phi = monodromy(model, x0, cols, period, Differences::Forward, opts)?;
    Ok((phi.matrix.select_rows(rows), phi.end_state))
}

/// Finds the periodic orbit from the guess `x0`: the components `repeat` must return to
/// their values after `period`, by changing the components `unknown` (a subset of
/// `repeat`; the others keep their initial values, which pins the neutral families such
/// as a constant tilt of the whole vehicle). Stops when the mismatch is below `tol`, or
/// fails after `max_iter` Newton steps. The multipliers are those of the period map on
/// the `repeat` components.
#[allow(clippy::too_many_arguments)] // the model, the guess, both index sets, the period and the solver settings
pub fn find_periodic(
    model: &mut dyn Model,
    x0: &[f64],
    repeat: &[usize],
    unknown: &[usize],
    period: f64,
    opts: &Options,
    tol: f64,
    max_iter: usize,
) -> Result<PeriodicOrbit, LinearError> {
    let mut x = x0.to_vec();
    let (mut jac, mut y) = jacobian(model, &x, repeat, unknown, period, opts)?;
    let mut jac_at_x = true;
    let mut previous = f64::INFINITY;
    let mut step_was_fresh = false;
    for iteration in 0..=max_iter {
        let r: Vec<f64> = repeat.iter().map(|&i| y[i] - x[i]).collect();
        let residual = mismatch(&y, &x, repeat);
        if !residual.is_finite() {
            return Err(LinearError::OrbitDiverged);
        }
        if residual < tol {
            return Ok(PeriodicOrbit {
                multipliers: orbit_multipliers(model, &x, repeat, period)?,
                x0: x,
                period,
                residual,
                iterations: iteration,
            });
        }
        if iteration == max_iter {
            break;
        }
        if residual > 1e3 || (step_was_fresh && residual > 0.9 * previous) {
            break; // far outside a small forced response, or Newton with a fresh Jacobian stalls
        }
        // Chord steps with the old Jacobian while they converge fast; a fresh one otherwise.
        if !jac_at_x && residual > 0.1 * previous {
            jac = jacobian(model, &x, repeat, unknown, period, opts)?.0;
            jac_at_x = true;
        }
        previous = residual;
        step_was_fresh = jac_at_x;
        let mut a = jac.clone();
        for (c, j) in unknown.iter().enumerate() {
            if let Some(row) = repeat.iter().position(|i| i == j) {
                a[(row, c)] -= 1.0;
            }
        }
        let step = min_norm_solve(a, &DVector::from_iterator(r.len(), r.iter().map(|v| -v)))?;
        // Backtracking: the full step, or the first of its halves that lowers the mismatch.
        let mut lambda = 1.0;
        loop {
            let mut trial = x.clone();
            for (k, &i) in unknown.iter().enumerate() {
                trial[i] += lambda * step[k];
            }
            let trial_y = period_map(model, &trial, period, opts);
            let better = trial_y
                .as_ref()
                .map_or(f64::INFINITY, |ty| mismatch(ty, &trial, repeat))
                < residual;
            if better || lambda < 0.1 {
                x = trial;
                y = trial_y?;
                break;
            }
            lambda *= 0.5;
        }
        jac_at_x = false;
    }
    Err(LinearError::NoOrbit)
}

/// The largest `|y_i - x_i|` over `repeat`.
fn mismatch(y: &[f64], x: &[f64], repeat: &[usize]) -> f64 {
    repeat
        .iter()
        .fold(0.0f64, |a, &i| a.max((y[i] - x[i]).abs()))
}

/// The minimum-norm least-squares solution of `a z = b`, singular values below 1e-9 of
/// the largest treated as zero (the neutral directions).
fn min_norm_solve(a: DMatrix<f64>, b: &DVector<f64>) -> Result<DVector<f64>, LinearError> {
    let svd =
        SVD::try_new(a, true, true, f64::EPSILON, 10_000).ok_or(LinearError::NoShootingSvd)?;
    let smax = svd.singular_values.max();
    svd.solve(b, 1e-9 * smax).map_err(LinearError::Solve)
}

/// Which states of a periodic orbit repeat after a period, and which of them shooting
/// solves for.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitSets {
    /// State indices that return to their values.
    pub repeat: Vec<usize>,
    /// State indices changed by the shooting (a subset of `repeat`).
    pub unknown: Vec<usize>,
}

/// The integrator settings of shooting: Dormand–Prince 8(5,3) at tolerances 1e-9
/// (relative and absolute), tight enough for finite differences of the period map.
pub fn shooting_options() -> Options {
    Options {
        method: crate::integrate::Method::Dop853,
        rtol: 1e-9,
        atol: 1e-9,
        max_steps: 400_000,
        ..Options::default()
    }
}

/// The free coordinates (by state index) the right-hand side does not depend on: moving
/// one changes no derivative, bit for bit, at the initial state and at a second state
/// (the initial state moved by a fixed pattern, so that a coordinate whose terms vanish
/// at rest is not taken for one). A free vehicle's position in a uniform field is such a
/// coordinate: its orbit may drift along it, so it need not repeat.
pub fn ignorable_coordinates(model: &mut dyn Model, t: f64) -> Result<Vec<usize>, LinearError> {
    let n = model.n_states();
    let x0 = model.values().initial.clone();
    let moved: Vec<f64> = x0
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.1 * (0.37 + i as f64 * 0.61).sin())
        .collect();
    let rhs = |model: &mut dyn Model, x: &[f64]| -> Result<Vec<f64>, LinearError> {
        let mut dx = vec![0.0; n];
        model.rhs(t, x, &mut dx)?;
        Ok(dx)
    };
    let bases = [rhs(model, &x0)?, rhs(model, &moved)?];
    let mut ignorable = Vec::new();
    for j in 0..model.n_speeds() {
        let mut unchanged = true;
        for (x, base) in [&x0, &moved].into_iter().zip(&bases) {
            let mut x = x.clone();
            x[j] += 0.25;
            unchanged &= rhs(model, &x)?
                .iter()
                .zip(base)
                .all(|(a, b)| a.to_bits() == b.to_bits());
        }
        if unchanged {
            ignorable.push(j);
        }
    }
    Ok(ignorable)
}

/// The periodic orbit of period `period` near the model's initial state, knowing nothing
/// of the model but its equations: every state repeats except the coordinates the
/// right-hand side does not depend on ([`ignorable_coordinates`]), and shooting solves
/// for all that repeat (the neutral families are handled by the minimum-norm steps).
/// Returns the orbit and its sets.
pub fn shoot(
    model: &mut dyn Model,
    period: f64,
) -> Result<(PeriodicOrbit, OrbitSets), LinearError> {
    let ignorable = ignorable_coordinates(model, 0.0)?;
    let repeat: Vec<usize> = (0..model.n_states())
        .filter(|i| !ignorable.contains(i))
        .collect();
    let sets = OrbitSets {
        repeat: repeat.clone(),
        unknown: repeat,
    };
    let x0 = model.values().initial.clone();
    let orbit = find_periodic(
        model,
        &x0,
        &sets.repeat,
        &sets.unknown,
        period,
        &shooting_options(),
        1e-9,
        14,
    )?;
    Ok((orbit, sets))
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;
    use crate::model::{EngineChoice, load};

    fn open(name: &str) -> Box<dyn Model> {
        let p = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../models")).join(name);
        load(&p, EngineChoice::Auto).expect("model loads")
    }

    /// The cart's position appears nowhere in a pendulum on a cart; every angle does.
    #[test]
    fn the_cart_position_is_the_one_ignorable_coordinate() {
        let mut m = open("pendulum_cart.mdl");
        let s = m.coordinate_names().iter().position(|c| c == "s").unwrap();
        assert_eq!(ignorable_coordinates(m.as_mut(), 0.0).unwrap(), [s]);
        // A pendulum's angle is in its gravity moment.
        let mut pendulum = open("pendulum.mdl");
        assert!(
            ignorable_coordinates(pendulum.as_mut(), 0.0)
                .unwrap()
                .is_empty()
        );
    }

    /// A driven flapping blade: shooting finds the orbit the model repeats, and it closes.
    #[test]
    fn shooting_closes_the_orbit_of_a_driven_rotor() {
        let mut m = open("rotor_flap.mdl");
        let period = crate::linear::period_of(m.as_ref(), "psi").unwrap();
        let (orbit, sets) = shoot(m.as_mut(), period).unwrap();
        assert!(orbit.residual < 1e-9, "{}", orbit.residual);
        assert_eq!(sets.repeat.len(), m.n_states());
        let end = period_map(m.as_mut(), &orbit.x0, period, &shooting_options()).unwrap();
        for (a, b) in end.iter().zip(&orbit.x0) {
            assert!((a - b).abs() < 1e-8, "{a} vs {b}");
        }
    }
}
