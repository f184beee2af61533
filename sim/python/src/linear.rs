//! `Model.equilibrium`, `Model.linearize`, `Model.modes` and `Model.equations`, and the
//! objects they return.

use std::ffi::CString;

use nalgebra::DMatrix;
use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike1};
use pyo3::exceptions::PyRuntimeWarning;
use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyDict, PyString};

use crate::convert::{array, finite, matrix, positive, vector};
use crate::errors::{EvaluationError, bad_arg, catch, internal};
use crate::model::PyModel;
use sim::linear::{EQUILIBRIUM_TOL, EquilibriumOptions, LinearModel, residual_at, state_names};
use sim::model::Model;

/// The arguments of `Model.equilibrium`.
pub struct EquilibriumRequest {
    /// The coordinates that may move (`None`: all).
    pub free: Option<Vec<String>>,
    /// The time of the equations (s).
    pub time: f64,
    /// The largest `|x'_i|` accepted.
    pub tol: f64,
    /// The most Newton steps.
    pub max_iter: usize,
}

/// An error of `sim::linear` as an `EvaluationError` (its message).
fn numeric(e: sim::linear::LinearError) -> PyErr {
    EvaluationError::new_err(e.to_string())
}

/// The state indices of the coordinates named in `free`.
fn moving(model: &dyn Model, free: &[String]) -> PyResult<Vec<usize>> {
    sim::linear::moving_coordinates(model, free).map_err(|e| bad_arg(format!("free: {e}")))
}

/// Runs `Model.equilibrium`.
pub fn equilibrium(
    m: &mut PyModel,
    py: Python<'_>,
    r: &EquilibriumRequest,
) -> PyResult<PyEquilibrium> {
    let time = finite("time", r.time)?;
    let tol = positive("tol", r.tol)?;
    let moving = r
        .free
        .as_deref()
        .map(|f| moving(m.model(), f))
        .transpose()?;
    let opts = EquilibriumOptions {
        time,
        moving: moving.clone(),
        tol,
        max_iter: r.max_iter,
    };
    let engine = &mut m.engine;
    let found = py
        .detach(|| catch(|| sim::linear::equilibrium(engine.model_mut(), &opts)))
        .map_err(internal)?
        .map_err(numeric)?;
    let model = m.model();
    let coords = model.coordinate_names();
    let free = match &moving {
        Some(idx) => idx.iter().map(|&i| coords[i].clone()).collect(),
        None => coords.clone(),
    };
    Ok(PyEquilibrium {
        names: state_names(model),
        n_coords: model.n_speeds(),
        x: found.state,
        residual: found.residual,
        iterations: found.iterations,
        free,
        time,
    })
}

/// The operating point of `at`: the model's initial state, the equilibrium found from it,
/// or the state given. Warns (`RuntimeWarning`) when it is not an equilibrium.
fn operating_point(
    m: &mut PyModel,
    py: Python<'_>,
    at: Option<&Bound<'_, PyAny>>,
    time: f64,
) -> PyResult<Vec<f64>> {
    let names = state_names(m.model());
    let x = match at.filter(|a| !a.is_none()) {
        None => m.model().values().initial.clone(),
        Some(a) if a.is_instance_of::<PyString>() => match a.extract::<String>()?.as_str() {
            "initial" => m.model().values().initial.clone(),
            "equilibrium" => {
                let opts = EquilibriumOptions {
                    time,
                    ..EquilibriumOptions::default()
                };
                let engine = &mut m.engine;
                py.detach(|| catch(|| sim::linear::equilibrium(engine.model_mut(), &opts)))
                    .map_err(internal)?
                    .map_err(numeric)?
                    .state
            }
            other => {
                return Err(bad_arg(format!(
                    "at must be 'initial', 'equilibrium', an Equilibrium or a state of {} numbers, got {other:?}",
                    names.len()
                )));
            }
        },
        Some(a) => {
            if let Ok(e) = a.cast::<PyEquilibrium>() {
                e.get().x.clone()
            } else {
                let v: PyArrayLike1<'_, f64, AllowTypeChange> = a.extract().map_err(|_| {
                    bad_arg(format!(
                        "at must be 'initial', 'equilibrium', an Equilibrium or a state of {} numbers, got {a}",
                        names.len()
                    ))
                })?;
                vector(&v, names.len(), "at", &names)?.as_slice().to_vec()
            }
        }
    };
    if let Some(bad) = x.iter().find(|v| !v.is_finite()) {
        return Err(bad_arg(format!(
            "at: the state must be finite numbers, got {bad}"
        )));
    }
    let r = residual_at(m.engine.model_mut(), time, &x, None).map_err(numeric)?;
    if r.value > EQUILIBRIUM_TOL {
        let text = format!(
            "the state linearised about is not an equilibrium: the largest |x'| is {:.6e} ({}'); \
             linearise about one with at='equilibrium'",
            r.value, r.state
        );
        let c = CString::new(text).map_err(|e| bad_arg(e.to_string()))?;
        PyErr::warn(py, &py.get_type::<PyRuntimeWarning>(), &c, 2)?;
    }
    Ok(x)
}

/// Which states a constrained model's linear model has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateChoice {
    /// The independent coordinates and speeds (the default, as the command line's).
    Minimal,
    /// Every coordinate and speed (`full_state=True`).
    Full,
}

impl StateChoice {
    /// The choice of a `full_state` argument.
    pub fn of(full_state: bool) -> StateChoice {
        if full_state {
            StateChoice::Full
        } else {
            StateChoice::Minimal
        }
    }
}

/// The linear model at `at` (the model's values are left as they were).
fn linear_model(
    m: &mut PyModel,
    py: Python<'_>,
    at: Option<&Bound<'_, PyAny>>,
    time: f64,
    state: StateChoice,
) -> PyResult<(LinearModel, Vec<f64>)> {
    let time = finite("time", time)?;
    let x = operating_point(m, py, at, time)?;
    let saved = m.model().values().initial.clone();
    m.engine.model_mut().values_mut().initial = x.clone();
    let engine = &m.engine;
    let lin = py.detach(|| {
        catch(|| match state {
            StateChoice::Full => sim::linear::linearize(engine.model(), time),
            StateChoice::Minimal => {
                sim::linear::minimal::linearize_minimal(engine.model(), time).map(|(l, _)| l)
            }
        })
    });
    m.engine.model_mut().values_mut().initial = saved;
    Ok((lin.map_err(internal)?.map_err(numeric)?, x))
}

/// Runs `Model.linearize`.
pub fn linearize(
    m: &mut PyModel,
    py: Python<'_>,
    at: Option<&Bound<'_, PyAny>>,
    time: f64,
    state: StateChoice,
) -> PyResult<PyLinearModel> {
    let (lin, x) = linear_model(m, py, at, time, state)?;
    Ok(PyLinearModel { lin, x, time })
}

/// Runs `Model.modes`.
pub fn modes(
    m: &mut PyModel,
    py: Python<'_>,
    at: Option<&Bound<'_, PyAny>>,
    time: f64,
    state: StateChoice,
) -> PyResult<Vec<PyMode>> {
    let (lin, _) = linear_model(m, py, at, time, state)?;
    let ms = sim::linear::modes(&lin);
    if ms.is_empty() && lin.a.nrows() > 0 {
        return Err(EvaluationError::new_err(
            "the eigenvalues of A could not be computed",
        ));
    }
    Ok(ms.into_iter().map(|mode| PyMode { mode }).collect())
}

/// Runs `Model.equations`: the Markdown or the Rust module of the model with its current
/// values (as `kanesim equations --set` prints them).
pub fn equations(m: &mut PyModel, py: Python<'_>, rust: bool) -> PyResult<String> {
    let model = m.model();
    let mut ir = model.ir().clone();
    model.values().write_into(&mut ir);
    let hash = codegen::emit::source_hash(&m.source);
    let file = m.file.clone();
    let g = py
        .detach(|| catch(|| codegen::generate_model(&ir, hash, &file).map_err(|e| e.to_string())))
        .map_err(internal)?
        .map_err(|e| crate::errors::model_error_plain(py, &m.file, &e))?;
    Ok(if rust { g.rust } else { g.markdown })
}

/// An operating point found by `Model.equilibrium`.
#[pyclass(module = "kanesim", name = "Equilibrium", frozen)]
pub struct PyEquilibrium {
    names: Vec<String>,
    n_coords: usize,
    x: Vec<f64>,
    residual: f64,
    iterations: usize,
    free: Vec<String>,
    time: f64,
}

#[pymethods]
impl PyEquilibrium {
    /// The state `[q, u]`.
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.x)
    }

    /// The free coordinates' values by name.
    #[getter]
    fn coordinates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.names.iter().zip(&self.x).take(self.n_coords) {
            d.set_item(k, *v)?;
        }
        Ok(d)
    }

    /// The speeds' values by name.
    #[getter]
    fn speeds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.names.iter().zip(&self.x).skip(self.n_coords) {
            d.set_item(k, *v)?;
        }
        Ok(d)
    }

    /// The state names.
    #[getter]
    fn states(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The largest `|x'_i|` left.
    #[getter]
    fn residual(&self) -> f64 {
        self.residual
    }

    /// Newton steps taken.
    #[getter]
    fn iterations(&self) -> usize {
        self.iterations
    }

    /// The coordinates that were free to move.
    #[getter]
    fn free(&self) -> Vec<String> {
        self.free.clone()
    }

    /// The time of the equations (s).
    #[getter]
    fn time(&self) -> f64 {
        self.time
    }

    fn __repr__(&self) -> String {
        format!(
            "<kanesim.Equilibrium {} Newton steps, largest |x'| = {:.3e}>",
            self.iterations, self.residual
        )
    }
}

/// A linear model `dx' = A dx + B dw`, `dy = C dx + D dw` about an operating point.
#[pyclass(module = "kanesim", name = "LinearModel", frozen)]
pub struct PyLinearModel {
    lin: LinearModel,
    x: Vec<f64>,
    time: f64,
}

#[pymethods]
impl PyLinearModel {
    /// `∂x'/∂x` (states × states).
    #[getter(A)]
    fn a<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.lin.a)
    }

    /// `∂x'/∂w` (states × inputs).
    #[getter(B)]
    fn b<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.lin.b)
    }

    /// `∂y/∂x` (outputs × states).
    #[getter(C)]
    fn c<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.lin.c)
    }

    /// `∂y/∂w` (outputs × inputs).
    #[getter(D)]
    fn d<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        matrix(py, &self.lin.d)
    }

    /// The state names (rows and columns of A).
    #[getter]
    fn states(&self) -> Vec<String> {
        self.lin.states.clone()
    }

    /// The input names (columns of B and D).
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.lin.inputs.clone()
    }

    /// The output names (rows of C and D).
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.lin.outputs.clone()
    }

    /// The operating point's state.
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.x)
    }

    /// The operating point's time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.time
    }

    fn __repr__(&self) -> String {
        let shape = |m: &DMatrix<f64>| format!("{}×{}", m.nrows(), m.ncols());
        format!(
            "<kanesim.LinearModel A {}, B {}, C {}, D {}>",
            shape(&self.lin.a),
            shape(&self.lin.b),
            shape(&self.lin.c),
            shape(&self.lin.d)
        )
    }
}

/// One mode of a linear model.
#[pyclass(module = "kanesim", name = "Mode", frozen)]
pub struct PyMode {
    mode: sim::linear::Mode,
}

#[pymethods]
impl PyMode {
    /// The eigenvalue (1/s), with a non-negative imaginary part.
    #[getter]
    fn eigenvalue<'py>(&self, py: Python<'py>) -> Bound<'py, PyComplex> {
        PyComplex::from_doubles(py, self.mode.eigenvalue_re, self.mode.eigenvalue_im)
    }

    /// Damped frequency `|Im λ| / 2π` (Hz).
    #[getter]
    fn frequency_hz(&self) -> f64 {
        self.mode.frequency_hz
    }

    /// Natural frequency `|λ| / 2π` (Hz).
    #[getter]
    fn natural_frequency_hz(&self) -> f64 {
        self.mode.eigenvalue_re.hypot(self.mode.eigenvalue_im) / (2.0 * std::f64::consts::PI)
    }

    /// Damping ratio `−Re λ / |λ|` (0 for a rigid mode).
    #[getter]
    fn damping_ratio(&self) -> f64 {
        self.mode.damping_ratio
    }

    /// A zero eigenvalue (a rigid-body or neighbouring steady motion).
    #[getter]
    fn rigid(&self) -> bool {
        self.mode.rigid
    }

    /// A rigid mode of one coordinate the equations do not depend on (a cyclic one).
    #[getter]
    fn ignorable(&self) -> bool {
        self.mode.ignorable
    }

    /// The dominant states and their relative amplitudes (largest 1).
    #[getter]
    fn dominant(&self) -> Vec<(String, f64)> {
        self.mode.dominant.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "<kanesim.Mode λ = {:.6e} {:+.6e}i, {:.5} Hz, damping {:.5}>",
            self.mode.eigenvalue_re,
            self.mode.eigenvalue_im,
            self.mode.frequency_hz,
            self.mode.damping_ratio
        )
    }
}
