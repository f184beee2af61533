//! Keeping a state on the model's speed constraints.
//!
//! A speed constraint `g(q, u, t) = 0` is linear in the speeds, so the dependent speeds
//! that put a state on it are one linear solve away: [`project_speeds`] takes the
//! residuals' Jacobian with respect to the dependent speeds (exact by differences, the
//! residual being linear in them) and solves, repeating once more only if rounding left a
//! residual. The equations of motion keep `g` constant along a motion (see
//! `codegen::kane::nonholonomic`), so a run that starts on the constraints stays on them
//! up to the integrator's error, which [`constraint_residual`] measures.

use nalgebra::{DMatrix, DVector};

use super::{EvalError, Model};

/// Why a state could not be put on the speed constraints.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProjectError {
    /// The model could not be evaluated.
    #[error(transparent)]
    Eval(#[from] EvalError),
    /// The constraints do not fix the dependent speeds at this state.
    #[error(
        "the speed constraints cannot be solved for the dependent speeds {} at the initial \
         state (their coefficients are singular there); choose other dependent speeds with \
         `dependent`, or another initial state",
        speeds.join(", ")
    )]
    Singular {
        /// The dependent speeds' names.
        speeds: Vec<String>,
    },
}

/// The dependent speeds of `model` (indices into its speeds), one per speed constraint.
pub fn dependent_speeds(model: &dyn Model) -> Vec<usize> {
    model
        .ir()
        .speed_constraints
        .iter()
        .map(|c| c.dependent)
        .collect()
}

/// The largest absolute residual of the speed constraints at `(t, x)`; 0 for a model
/// without them.
pub fn constraint_residual(model: &mut dyn Model, t: f64, x: &[f64]) -> Result<f64, EvalError> {
    let m = model.ir().speed_constraints.len();
    if m == 0 {
        return Ok(0.0);
    }
    let mut g = vec![0.0; m];
    model.constraints(t, x, &mut g)?;
    Ok(g.iter().fold(0.0f64, |a, v| a.max(v.abs())))
}

/// Sets the dependent speeds of the state `x` so that it satisfies the speed constraints
/// at time `t`; the other entries of `x` are kept. A model without speed constraints is
/// left as it is.
pub fn project_speeds(model: &mut dyn Model, t: f64, x: &mut [f64]) -> Result<(), ProjectError> {
    let dependent = dependent_speeds(model);
    let m = dependent.len();
    if m == 0 {
        return Ok(());
    }
    let n = model.n_speeds();
    let mut g = vec![0.0; m];
    let mut shifted = vec![0.0; m];
    for _ in 0..3 {
        model.constraints(t, x, &mut g)?;
        let mut jacobian = DMatrix::zeros(m, m);
        for (col, &d) in dependent.iter().enumerate() {
            let at = n + d;
            let saved = x[at];
            let step = 1.0 + saved.abs();
            x[at] = saved + step;
            model.constraints(t, x, &mut shifted)?;
            x[at] = saved;
            for row in 0..m {
                jacobian[(row, col)] = (shifted[row] - g[row]) / step;
            }
        }
        let singular = || ProjectError::Singular {
            speeds: dependent
                .iter()
                .map(|&d| model.ir().speeds[d].name.clone())
                .collect(),
        };
        let lu = jacobian.full_piv_lu();
        if !lu.is_invertible() {
            return Err(singular());
        }
        let delta = lu
            .solve(&DVector::from_column_slice(&g))
            .ok_or_else(singular)?;
        for (k, &d) in dependent.iter().enumerate() {
            x[n + d] -= delta[k];
        }
        model.constraints(t, x, &mut g)?;
        let scale = x[n..].iter().fold(1.0f64, |a, v| a.max(v.abs()));
        if g.iter().all(|v| v.abs() <= 1e-14 * scale) {
            break;
        }
    }
    Ok(())
}

/// Puts `model`'s initial state on its speed constraints (see [`project_speeds`]), at
/// time 0.
pub fn project_initial(model: &mut dyn Model) -> Result<(), ProjectError> {
    let mut x = model.values().initial.clone();
    project_speeds(model, 0.0, &mut x)?;
    model.values_mut().initial = x;
    Ok(())
}
