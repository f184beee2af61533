//! The Python exceptions of kanesim, and the boundary that turns every Rust error or panic
//! into one of them (never a crash of the interpreter).

use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::exceptions::{PyArithmeticError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    kanesim,
    ModelError,
    PyValueError,
    "A model that does not parse or validate (also a `set` value the model cannot have): \
     `line` and `column` (1-based) of the first problem, `file`, `message` (its headline) \
     and `diagnostic` (every problem rendered with the source line, as `kanesim check` \
     prints it)."
);

pyo3::create_exception!(
    kanesim,
    SimulationError,
    PyRuntimeError,
    "A simulation that stopped part-way: `t` (where), `state` (the state there), `partial` \
     (a Result with the samples computed before it) and `message`."
);

pyo3::create_exception!(
    kanesim,
    EvaluationError,
    PyArithmeticError,
    "An evaluation of the equations that failed at a state (a singular mass matrix)."
);

/// A `ValueError` naming a bad argument and its value: `t_end must be a finite number > 0,
/// got -1`.
pub fn bad_arg(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// The `ModelError` of a model's diagnostics (the first one's line and column), after
/// `headline` when given.
pub fn model_error(py: Python<'_>, d: &modeldsl::Diagnostics, headline: Option<&str>) -> PyErr {
    let (line, column) = d.line_col(0).unzip();
    let message = d.message(0).unwrap_or("the model is invalid");
    let diagnostic = d.render(false);
    let text = match headline {
        Some(h) => format!("{h}\n{diagnostic}"),
        None => diagnostic.clone(),
    };
    let fields = ErrorFields {
        line,
        column,
        file: d.file_name(),
        message,
        diagnostic: &diagnostic,
    };
    with_fields(
        py,
        ModelError::new_err(text.trim_end().to_string()),
        &fields,
    )
}

/// A `ModelError` without a source position (the equations could not be derived, or the
/// generated engine was asked for a model that is not compiled in).
pub fn model_error_plain(py: Python<'_>, file: &str, message: &str) -> PyErr {
    let fields = ErrorFields {
        line: None,
        column: None,
        file,
        message,
        diagnostic: message,
    };
    with_fields(py, ModelError::new_err(message.to_string()), &fields)
}

/// The attributes of a `ModelError`.
struct ErrorFields<'a> {
    line: Option<usize>,
    column: Option<usize>,
    file: &'a str,
    message: &'a str,
    diagnostic: &'a str,
}

fn with_fields(py: Python<'_>, err: PyErr, f: &ErrorFields<'_>) -> PyErr {
    let value = err.value(py);
    let set = || -> PyResult<()> {
        value.setattr("line", f.line)?;
        value.setattr("column", f.column)?;
        value.setattr("file", f.file)?;
        value.setattr("message", f.message)?;
        value.setattr("diagnostic", f.diagnostic)
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

/// The `EvaluationError` of a failed evaluation at time `t`.
pub fn eval_error(t: f64, e: &sim::model::EvalError) -> PyErr {
    match e {
        sim::model::EvalError::Size => bad_arg(format!("at t = {t}: {e}")),
        _ => EvaluationError::new_err(format!("at t = {t}: {e}")),
    }
}

/// Runs `f`, turning a panic into a `RuntimeError` that says so (PyO3 would raise its
/// `PanicException`, a `BaseException` that `except Exception` does not catch).
pub fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => Err(PyRuntimeError::new_err(format!(
            "kanesim internal error (a bug, please report it with the model): {}",
            panic_text(payload.as_ref())
        ))),
    }
}

/// Runs `f` catching a panic, for work done without the GIL (no Python object may be made
/// there): the panic's text comes back as the error.
pub fn catch<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|p| {
        format!(
            "kanesim internal error (a bug, please report it with the model): {}",
            panic_text(p.as_ref())
        )
    })
}

/// The `RuntimeError` of a panic caught by [`catch`].
pub fn internal(message: String) -> PyErr {
    PyRuntimeError::new_err(message)
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic".to_string()
    }
}
