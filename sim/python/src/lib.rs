//! kanesim as a Python extension module (`kanesim._native`, re-exported by the pure-Python
//! package `kanesim`): load a model file or text, evaluate its right-hand side one state or
//! many at a time, simulate, find equilibria, linearise, compute modes, print the
//! equations, and train and evaluate ANFIS systems, all on numpy arrays. Reference:
//! docs/PYTHON.md.
//!
//! Every model compiled into this module at build time (the `generated` crate's registry)
//! runs through its generated code when the text given is byte for byte the compiled one;
//! any other text runs through the interpreter, exactly as the `kanesim` command line.
// PyO3's #[pymodule], #[pyclass] and #[pymethods] expand to `unsafe` calls of the Python
// C API (the module and type objects, argument extraction); the crate's lints deny
// `unsafe_code` (the workspace forbids it), and this allow lets the macro expansions
// through. No `unsafe` block is written by hand in this crate.
#![allow(unsafe_code)]

mod anfis;
mod batch;
mod convert;
mod engine;
mod errors;
mod linear;
mod model;
mod options;
mod simulate;

use pyo3::prelude::*;

/// The extension module: the classes, the exceptions and the functions of `kanesim`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    sim::model::install_compiled(generated::REGISTRY);
    let py = m.py();
    m.add("ModelError", py.get_type::<errors::ModelError>())?;
    m.add("SimulationError", py.get_type::<errors::SimulationError>())?;
    m.add("EvaluationError", py.get_type::<errors::EvaluationError>())?;
    m.add_class::<model::PyModel>()?;
    m.add_class::<simulate::PyResult_>()?;
    m.add_class::<linear::PyLinearModel>()?;
    m.add_class::<linear::PyEquilibrium>()?;
    m.add_class::<linear::PyMode>()?;
    m.add_class::<anfis::PyFis>()?;
    m.add_function(wrap_pyfunction!(model::load, m)?)?;
    m.add_function(wrap_pyfunction!(anfis::anfis_train, m)?)?;
    m.add_function(wrap_pyfunction!(anfis::anfis_evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(anfis::anfis_load, m)?)?;
    m.add_function(wrap_pyfunction!(compiled_models, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_tests, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}

/// The files of the models compiled into this module (`models/pendulum.mdl`, …): a model
/// whose text is one of these runs through generated code.
#[pyfunction]
fn compiled_models() -> Vec<&'static str> {
    sim::model::compiled_models()
        .iter()
        .map(|m| m.file)
        .collect()
}

/// Panics inside the error boundary, with the GIL held or (`detached`) released: the tests
/// check that a panic comes back as a `RuntimeError` and the interpreter goes on.
#[pyfunction]
#[pyo3(signature = (detached=false))]
fn _panic_for_tests(py: Python<'_>, detached: bool) -> PyResult<()> {
    errors::guard(|| {
        if detached {
            py.detach(|| errors::catch(|| panic!("a test panic, without the GIL")))
                .map_err(errors::internal)
        } else {
            panic!("a test panic, with the GIL")
        }
    })
}
