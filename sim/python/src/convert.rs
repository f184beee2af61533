//! numpy in and out: state vectors checked against the model, matrices as 2-D arrays.

use nalgebra::DMatrix;
use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike1};
use pyo3::prelude::*;

use crate::errors::bad_arg;

/// The entries of a 1-D array as a contiguous slice when they are one, else copied.
pub enum Floats<'a> {
    /// The array's own memory.
    Borrowed(&'a [f64]),
    /// A copy of a strided array.
    Owned(Vec<f64>),
}

impl Floats<'_> {
    /// The values.
    pub fn as_slice(&self) -> &[f64] {
        match self {
            Floats::Borrowed(s) => s,
            Floats::Owned(v) => v,
        }
    }
}

/// The values of `x` (any 1-D sequence of numbers), which must have `n` entries;
/// `what` names the argument and `names` the entries in the error.
pub fn vector<'a>(
    x: &'a PyArrayLike1<'_, f64, AllowTypeChange>,
    n: usize,
    what: &str,
    names: &[String],
) -> PyResult<Floats<'a>> {
    let len = x.as_array().len();
    if len != n {
        return Err(bad_arg(format!(
            "{what} must have {n} entries ({}), got {len}",
            names.join(", ")
        )));
    }
    Ok(match x.as_slice() {
        Ok(s) => Floats::Borrowed(s),
        Err(_) => Floats::Owned(x.as_array().iter().copied().collect()),
    })
}

/// A row-major `rows × cols` buffer as a 2-D array.
pub fn matrix_from_rows<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    data: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let a = Array2::from_shape_vec((rows, cols), data)
        .map_err(|e| bad_arg(format!("internal shape error: {e}")))?;
    Ok(a.into_pyarray(py))
}

/// A nalgebra matrix as a 2-D array of the same shape.
pub fn matrix<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// A vector as a 1-D array.
pub fn array<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

/// A finite number, or the error naming the argument and the value.
pub fn finite(what: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(bad_arg(format!("{what} must be a finite number, got {v}")))
    }
}

/// A finite number greater than zero, or the error naming the argument and the value.
pub fn positive(what: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(bad_arg(format!(
            "{what} must be a finite number > 0, got {v}"
        )))
    }
}
