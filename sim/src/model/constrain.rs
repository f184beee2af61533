//! Keeping a state on the model's constraints.
//!
//! A configuration constraint `f(q, t) = 0` determines a coordinate: [`project_state`]
//! solves for it by Newton's method from its value in the state (which picks the branch,
//! the assembly of a linkage). A speed constraint `g(q, u, t) = 0` (the model's own, or a
//! configuration constraint's time derivative) is linear in the speeds, so the dependent
//! speeds are one linear solve away, the Jacobian by differences; a second step mops up
//! rounding. The equations of motion keep every `g` constant along a motion (see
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
    /// Newton's method found no configuration on the configuration constraints.
    #[error(
        "the configuration constraints cannot be solved for {} from their initial values: \
         no configuration closes them nearby (the linkage cannot be assembled there); \
         give other `init` values, or check the geometry",
        coordinates.join(", ")
    )]
    NotClosed {
        /// The coordinates they determine.
        coordinates: Vec<String>,
    },
}

/// The dependent speeds of `model` (indices into its speeds), one per speed-level
/// constraint, in the order of its constraint residuals: the speed constraints', then the
/// configuration constraints'.
pub fn dependent_speeds(model: &dyn Model) -> Vec<usize> {
    let ir = model.ir();
    ir.speed_constraints
        .iter()
        .map(|c| c.dependent)
        .chain(ir.configuration_constraints.iter().map(|c| c.dependent))
        .collect()
}

/// The coordinates the configuration constraints determine, as indices into the state
/// (a free coordinate's index is its speed's).
pub fn dependent_coordinates(model: &dyn Model) -> Vec<usize> {
    model
        .ir()
        .configuration_constraints
        .iter()
        .map(|c| c.dependent)
        .collect()
}

/// The number of constraint residuals: speed-level ones, then configuration ones.
fn residual_count(model: &dyn Model) -> usize {
    let ir = model.ir();
    ir.speed_constraints.len() + 2 * ir.configuration_constraints.len()
}

/// The largest absolute constraint residual at `(t, x)` (speed and configuration
/// constraints alike); 0 for a model without constraints.
pub fn constraint_residual(model: &mut dyn Model, t: f64, x: &[f64]) -> Result<f64, EvalError> {
    let m = residual_count(model);
    if m == 0 {
        return Ok(0.0);
    }
    let mut g = vec![0.0; m];
    model.constraints(t, x, &mut g)?;
    Ok(g.iter().fold(0.0f64, |a, v| a.max(v.abs())))
}

/// Newton's method on the entries `unknowns` of `x` for the residuals `rows` of the
/// model's constraint residuals, the Jacobian by forward differences of step
/// `1e-7 (1 + |x_i|)`. True once every residual is within `1e-14` of the state's largest
/// entry (at least 1); false when the Jacobian is singular or `iterations` left a
/// residual above `1e-12` of it.
fn newton(
    model: &mut dyn Model,
    t: f64,
    x: &mut [f64],
    unknowns: &[usize],
    rows: std::ops::Range<usize>,
    iterations: usize,
) -> Result<bool, EvalError> {
    let total = residual_count(model);
    let m = unknowns.len();
    let mut g = vec![0.0; total];
    let mut shifted = vec![0.0; total];
    for _ in 0..iterations {
        model.constraints(t, x, &mut g)?;
        let scale = x.iter().fold(1.0f64, |a, v| a.max(v.abs()));
        if g[rows.clone()].iter().all(|v| v.abs() <= 1e-14 * scale) {
            return Ok(true);
        }
        let mut jacobian = DMatrix::zeros(m, m);
        for (col, &at) in unknowns.iter().enumerate() {
            let saved = x[at];
            let step = 1e-7 * (1.0 + saved.abs());
            x[at] = saved + step;
            model.constraints(t, x, &mut shifted)?;
            x[at] = saved;
            for (row, r) in rows.clone().enumerate() {
                jacobian[(row, col)] = (shifted[r] - g[r]) / step;
            }
        }
        let lu = jacobian.full_piv_lu();
        let Some(delta) = lu.solve(&DVector::from_column_slice(&g[rows.clone()])) else {
            return Ok(false);
        };
        if !lu.is_invertible() {
            return Ok(false);
        }
        for (k, &at) in unknowns.iter().enumerate() {
            x[at] -= delta[k];
        }
    }
    model.constraints(t, x, &mut g)?;
    let scale = x.iter().fold(1.0f64, |a, v| a.max(v.abs()));
    Ok(g[rows].iter().all(|v| v.abs() <= 1e-12 * scale))
}

/// Sets the coordinates the configuration constraints determine so that `x` satisfies
/// them at time `t` (Newton's method from their values in `x`, so those choose the
/// branch: the assembly of a linkage), then the dependent speeds so that it satisfies the
/// speed constraints, the configuration constraints' time derivatives among them. The
/// other entries of `x` are kept. A model without constraints is left as it is.
pub fn project_state(model: &mut dyn Model, t: f64, x: &mut [f64]) -> Result<(), ProjectError> {
    let n = model.n_speeds();
    let speeds = dependent_speeds(model);
    let coordinates = dependent_coordinates(model);
    let names = |model: &dyn Model, idx: &[usize], coordinates: bool| -> Vec<String> {
        let ir = model.ir();
        idx.iter()
            .map(|&i| {
                if coordinates {
                    ir.coords[ir.speeds[i].coord].name.clone()
                } else {
                    ir.speeds[i].name.clone()
                }
            })
            .collect()
    };
    if !coordinates.is_empty() {
        let rows = speeds.len()..speeds.len() + coordinates.len();
        if !newton(model, t, x, &coordinates, rows, 50)? {
            return Err(ProjectError::NotClosed {
                coordinates: names(model, &coordinates, true),
            });
        }
    }
    if speeds.is_empty() {
        return Ok(());
    }
    let unknowns: Vec<usize> = speeds.iter().map(|&d| n + d).collect();
    // Linear in the speeds: one step solves, a second mops up rounding.
    if !newton(model, t, x, &unknowns, 0..speeds.len(), 3)? {
        return Err(ProjectError::Singular {
            speeds: names(model, &speeds, false),
        });
    }
    Ok(())
}

/// Puts `model`'s initial state on its constraints (see [`project_state`]), at time 0.
pub fn project_initial(model: &mut dyn Model) -> Result<(), ProjectError> {
    let mut x = model.values().initial.clone();
    project_state(model, 0.0, &mut x)?;
    model.values_mut().initial = x;
    Ok(())
}
