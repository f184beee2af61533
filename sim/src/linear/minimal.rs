//! The minimal linear model of a constrained system: the full-state model restricted to
//! the constraints, in the independent coordinates and speeds.
//!
//! A model with speed or configuration constraints keeps every coordinate and speed as a
//! state, and its equations keep the constraints' residuals `g(x)` constant, so the full
//! `A` has an eigenvalue 0 for each constraint besides the motion's own. About a point on
//! the constraints the motions that satisfy them to first order are `R δx = 0`, with
//! `R = ∂g/∂x`: one row per constraint, and as many dependent states (the dependent
//! speeds and the coordinates the configuration constraints determine) as rows. Writing
//! `δx` in the independent states `δy`,
//!
//! ```text
//! δx = J δy,   J = [I; −R_D⁻¹ R_I]  (rows: independent states, then dependent ones)
//! ```
//!
//! and since the equations keep `g` constant, `A` maps these motions into themselves, so
//! `δy' = A_II J δy` exactly:
//!
//! ```text
//! A_min = P A J,   B_min = P B,   C_min = C J,   D_min = D      (P picks the rows I)
//! ```
//!
//! whose eigenvalues are those of the constrained motion: the full model's, less one
//! zero per constraint.

use nalgebra::DMatrix;

use super::{LinearError, LinearModel, linearizer_for};
use crate::model::Model;

/// The states a model's constraints make dependent, as indices into its full state
/// `[q, u]` (free coordinates in speed order, then speeds): the coordinates its
/// configuration constraints determine, then the dependent speeds, in the order of the
/// rows of the constraints' Jacobian.
pub fn dependent_states(ir: &modeldsl::Model) -> Vec<usize> {
    let n = ir.speeds.len();
    let speed_of = |coord: usize| {
        ir.speeds
            .iter()
            .position(|s| s.coord == coord)
            .expect("a configuration constraint determines a free coordinate")
    };
    let speeds = ir
        .speed_constraints
        .iter()
        .map(|c| n + c.dependent)
        .chain(ir.configuration_constraints.iter().map(|c| n + c.dependent));
    let coordinates = ir
        .configuration_constraints
        .iter()
        .map(|c| speed_of(c.coordinate));
    speeds.chain(coordinates).collect()
}

/// `full` restricted to the constraints whose Jacobian at the operating point is
/// `jacobian` (constraints × states), `dependent` the states they make dependent (one per
/// row, see [`dependent_states`]): the model in the other states (see the module docs).
pub fn restrict(
    full: &LinearModel,
    jacobian: &DMatrix<f64>,
    dependent: &[usize],
) -> Result<LinearModel, LinearError> {
    let states = full.states.len();
    if jacobian.nrows() != dependent.len() || jacobian.ncols() != states {
        return Err(LinearError::Mismatch);
    }
    let independent: Vec<usize> = (0..states).filter(|s| !dependent.contains(s)).collect();
    let r_d = jacobian.select_columns(dependent);
    let r_i = jacobian.select_columns(&independent);
    let solved = r_d
        .lu()
        .solve(&r_i)
        .filter(|s| s.iter().all(|x| x.is_finite()))
        .ok_or_else(|| LinearError::ConstraintsSingular {
            states: dependent.iter().map(|&d| full.states[d].clone()).collect(),
        })?;
    // J: the full state's motion for each independent state's.
    let mut j = DMatrix::zeros(states, independent.len());
    for (k, &i) in independent.iter().enumerate() {
        j[(i, k)] = 1.0;
    }
    for (row, &d) in dependent.iter().enumerate() {
        for k in 0..independent.len() {
            j[(d, k)] = -solved[(row, k)];
        }
    }
    let a = full.a.select_rows(&independent) * &j;
    let b = full.b.select_rows(&independent);
    let c = &full.c * &j;
    Ok(LinearModel {
        states: independent
            .iter()
            .map(|&i| full.states[i].clone())
            .collect(),
        coordinates: independent
            .iter()
            .filter(|&&i| i < full.coordinates)
            .count(),
        inputs: full.inputs.clone(),
        outputs: full.outputs.clone(),
        a,
        b,
        c,
        d: full.d.clone(),
    })
}

/// The linear model of `model` about its current initial state at time `t` (as
/// [`super::linearize`]), restricted to its constraints when it has any: the minimal
/// model in the independent states. Also returns the states left out (empty for a
/// model without constraints).
pub fn linearize_minimal(
    model: &dyn Model,
    t: f64,
) -> Result<(LinearModel, Vec<String>), LinearError> {
    let full = super::linearize(model, t)?;
    let ir = model.ir();
    let dependent = dependent_states(ir);
    if dependent.is_empty() {
        return Ok((full, Vec::new()));
    }
    let v = model.values();
    let jacobian = linearizer_for(ir)?.constraint_jacobian(t, &v.initial, &v.params, &v.inputs)?;
    let minimal = restrict(&full, &jacobian, &dependent)?;
    let left_out = dependent.iter().map(|&d| full.states[d].clone()).collect();
    Ok((minimal, left_out))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point on a line `y = k x` in the plane, both coordinates states, the constraint
    /// `u_y − k u_x = 0` (and its configuration form, `y − k x = 0`, whose time derivative
    /// it is). The full model moves each coordinate at its speed, and both speeds decay
    /// as `−c u`; restricted to the line, one coordinate and one speed remain.
    #[test]
    fn the_restriction_keeps_the_motion_along_the_constraints() {
        let (k, c) = (2.0, 0.5);
        let names = ["x", "y", "u_x", "u_y"].map(String::from).to_vec();
        let mut a = DMatrix::zeros(4, 4);
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        a[(2, 2)] = -c;
        a[(3, 3)] = -c;
        let full = LinearModel {
            states: names,
            coordinates: 2,
            inputs: Vec::new(),
            outputs: vec!["y".into()],
            a,
            b: DMatrix::zeros(4, 0),
            c: DMatrix::from_row_slice(1, 4, &[0.0, 1.0, 0.0, 0.0]),
            d: DMatrix::zeros(1, 0),
        };
        // Rows: the speed constraint, then the configuration one; dependent: u_y, y.
        let r = DMatrix::from_row_slice(2, 4, &[0.0, 0.0, -k, 1.0, -k, 1.0, 0.0, 0.0]);
        let min = restrict(&full, &r, &[3, 1]).unwrap();
        assert_eq!(min.states, ["x", "u_x"]);
        assert_eq!(min.coordinates, 1);
        assert_eq!(min.a, DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, -c]));
        // The output y = k x along the line.
        assert_eq!(min.c, DMatrix::from_row_slice(1, 2, &[k, 0.0]));
        // Constraints whose dependent columns are singular are refused, naming them.
        let singular = DMatrix::from_row_slice(2, 4, &[0.0, 0.0, -k, 0.0, -k, 0.0, 0.0, 0.0]);
        let err = restrict(&full, &singular, &[3, 1]).unwrap_err();
        assert!(err.to_string().contains("u_y, y"), "{err}");
    }
}
