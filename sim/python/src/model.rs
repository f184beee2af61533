//! `kanesim.Model`: a loaded model, its names and values, and every evaluation and
//! analysis of it (the methods delegate the longer work to `simulate` and `linear`).

use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike1, PyArrayLike2};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{array, finite, matrix_from_rows, vector};
use crate::engine::{Choice, Engine, OpenError};
use crate::errors::{bad_arg, catch, eval_error, guard, internal, model_error, model_error_plain};
use crate::options::{InputValue, apply, assignments, input_values};
use sim::model::{Model, Values};

/// A model loaded from a file or text: `kanesim.load(path)` or `Model.from_text(text)`.
#[pyclass(module = "kanesim", name = "Model")]
pub struct PyModel {
    pub(crate) engine: Engine,
    pub(crate) source: String,
    pub(crate) file: String,
    dx: Vec<f64>,
}

/// Loads the model file at `path`, with `set` applied (a dict `{name: value}` or a list of
/// `"NAME=VALUE"` strings), in the engine chosen by `engine` (`auto`, `generated`,
/// `interpreted`).
#[pyfunction]
#[pyo3(signature = (path, set=None, engine="auto"))]
pub fn load(
    py: Python<'_>,
    path: std::path::PathBuf,
    set: Option<&Bound<'_, PyAny>>,
    engine: &str,
) -> PyResult<PyModel> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(&path).map_err(|e| {
        let message = format!("cannot read {shown}: {e}");
        if e.kind() == std::io::ErrorKind::NotFound {
            PyFileNotFoundError::new_err(message)
        } else {
            PyOSError::new_err(message)
        }
    })?;
    PyModel::open(py, text, shown, set, engine)
}

impl PyModel {
    /// Compiles `text` (named `file`) and applies `set`.
    fn open(
        py: Python<'_>,
        text: String,
        file: String,
        set: Option<&Bound<'_, PyAny>>,
        engine: &str,
    ) -> PyResult<PyModel> {
        let choice = Choice::parse(engine).map_err(bad_arg)?;
        let sets = assignments(set)?;
        let opened = py
            .detach(|| catch(|| Engine::open(&text, &file, choice)))
            .map_err(internal)?;
        let engine = match opened {
            Ok(e) => e,
            Err(OpenError::Diagnostics(d)) => return Err(model_error(py, &d, None)),
            Err(OpenError::Other(m)) => return Err(model_error_plain(py, &file, &m)),
        };
        let n = engine.model().n_states();
        let mut engine = engine;
        // As the command line loads a model: its initial state put on its constraints.
        sim::model::project_initial(engine.model_mut())
            .map_err(|e| model_error_plain(py, &file, &format!("{file}: {e}")))?;
        let mut model = PyModel {
            engine,
            source: text,
            file,
            dx: vec![0.0; n],
        };
        apply(
            py,
            model.engine.model_mut(),
            &model.source,
            &model.file,
            &sets,
        )?;
        Ok(model)
    }

    /// The model.
    pub(crate) fn model(&self) -> &dyn Model {
        self.engine.model()
    }

    /// Runs `f` with `set` applied to the model's values, which are restored afterwards.
    pub(crate) fn with_sets<T>(
        &mut self,
        py: Python<'_>,
        set: Option<&Bound<'_, PyAny>>,
        f: impl FnOnce(&mut Self) -> PyResult<T>,
    ) -> PyResult<T> {
        let sets = assignments(set)?;
        if sets.is_empty() {
            return f(self);
        }
        let saved: Values = self.model().values().clone();
        let applied = apply(py, self.engine.model_mut(), &self.source, &self.file, &sets);
        let result = applied.and_then(|()| f(self));
        *self.engine.model_mut().values_mut() = saved;
        result
    }

    /// The state names, for error messages.
    fn state_names(&self) -> Vec<String> {
        sim::linear::state_names(self.model())
    }
}

/// Runs `f` with the input overrides in place; the model's inputs are restored after.
fn with_inputs<T>(
    model: &mut dyn Model,
    over: &[InputValue],
    f: impl FnOnce(&mut dyn Model) -> T,
) -> T {
    if over.is_empty() {
        return f(model);
    }
    let saved = model.values().inputs.clone();
    for o in over {
        model.values_mut().inputs[o.index] = o.value;
    }
    let r = f(&mut *model);
    model.values_mut().inputs = saved;
    r
}

/// The terms `qdot`, `M` (row-major) and `f` at one state.
struct Terms {
    mass: Vec<f64>,
    forcing: Vec<f64>,
}

impl PyModel {
    fn terms(
        &mut self,
        t: f64,
        x: &PyArrayLike1<'_, f64, AllowTypeChange>,
        inputs: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Terms> {
        let t = finite("t", t)?;
        let names = self.state_names();
        let x = vector(x, self.model().n_states(), "x", &names)?;
        let over = input_values(self.model().ir(), inputs)?;
        let n = self.model().n_speeds();
        let (mut qdot, mut mass, mut forcing) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n]);
        with_inputs(self.engine.model_mut(), &over, |m| {
            m.terms(t, x.as_slice(), &mut qdot, &mut mass, &mut forcing)
        })
        .map_err(|e| eval_error(t, &e))?;
        Ok(Terms { mass, forcing })
    }
}

#[pymethods]
impl PyModel {
    /// Compiles model text (`name` is the file name its errors show).
    #[staticmethod]
    #[pyo3(signature = (text, set=None, name="<text>", engine="auto"))]
    fn from_text(
        py: Python<'_>,
        text: String,
        set: Option<&Bound<'_, PyAny>>,
        name: &str,
        engine: &str,
    ) -> PyResult<PyModel> {
        PyModel::open(py, text, name.to_string(), set, engine)
    }

    /// The model's name (its `model` line).
    #[getter]
    fn name(&self) -> String {
        self.model().ir().name.clone()
    }

    /// The model's title.
    #[getter]
    fn title(&self) -> Option<String> {
        self.model().ir().title.clone()
    }

    /// The file the model was read from (or the `name` given to `from_text`).
    #[getter]
    fn file(&self) -> String {
        self.file.clone()
    }

    /// The model's text.
    #[getter]
    fn source(&self) -> String {
        self.source.clone()
    }

    /// Which engine evaluates it: `generated` or `interpreted`.
    #[getter]
    fn engine(&self) -> String {
        self.engine.kind().to_string()
    }

    /// The parameters and their current values (SI), in model order.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let m = self.model();
        for (p, v) in m.ir().params.iter().zip(&m.values().params) {
            d.set_item(&p.name, *v)?;
        }
        Ok(d)
    }

    /// The names of the inputs (signals give three: `y`, `y_dot`, `y_ddot`).
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.model()
            .ir()
            .inputs
            .iter()
            .map(|i| i.name.clone())
            .collect()
    }

    /// The inputs and their current (constant) values.
    #[getter]
    fn input_values<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let m = self.model();
        for (i, v) in m.ir().inputs.iter().zip(&m.values().inputs) {
            d.set_item(&i.name, *v)?;
        }
        Ok(d)
    }

    /// The state's names: the free coordinates, then the speeds.
    #[getter]
    fn states(&self) -> Vec<String> {
        self.state_names()
    }

    /// The free coordinates' names, in state order.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.model().coordinate_names()
    }

    /// The speeds' names, in state order.
    #[getter]
    fn speeds(&self) -> Vec<String> {
        self.model().speed_names()
    }

    /// The outputs' names.
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.model().output_names()
    }

    /// The initial state `[q, u]` (after `set`).
    #[getter]
    fn initial_state<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, &self.model().values().initial)
    }

    /// Sets parameters, inputs, or initial coordinates and speeds by name, for good.
    fn set(&mut self, py: Python<'_>, values: &Bound<'_, PyAny>) -> PyResult<()> {
        let sets = assignments(Some(values))?;
        let saved = self.model().values().clone();
        let r = apply(py, self.engine.model_mut(), &self.source, &self.file, &sets);
        if r.is_err() {
            *self.engine.model_mut().values_mut() = saved;
        }
        r
    }

    /// The state derivative `x' = [q', u']` at `(t, x)`; `inputs` overrides inputs'
    /// values for this call (`{name: value}`).
    #[pyo3(signature = (t, x, inputs=None))]
    fn rhs<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        x: PyArrayLike1<'py, f64, AllowTypeChange>,
        inputs: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let t = finite("t", t)?;
            let n = self.dx.len();
            let xs = match x.as_slice() {
                Ok(s) if s.len() == n => crate::convert::Floats::Borrowed(s),
                _ => vector(&x, n, "x", &self.state_names())?,
            };
            let over = input_values(self.model().ir(), inputs)?;
            let dx = &mut self.dx;
            with_inputs(self.engine.model_mut(), &over, |m| {
                m.rhs(t, xs.as_slice(), dx)
            })
            .map_err(|e| eval_error(t, &e))?;
            Ok(array(py, &self.dx))
        })
    }

    /// The state derivatives of many states at once: `X` is `n_states × N` (one state per
    /// column), `t` a number or `N` times; the result has `X`'s shape. The GIL is released
    /// while it runs; generated code is split over `threads` (default: every core).
    #[pyo3(signature = (t, x, inputs=None, threads=None))]
    fn rhs_batch<'py>(
        &mut self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        x: PyArrayLike2<'py, f64, AllowTypeChange>,
        inputs: Option<&Bound<'py, PyAny>>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| crate::batch::rhs_batch(self, py, t, &x, inputs, threads))
    }

    /// The mass matrix `M(t, x)` (`n_speeds × n_speeds`).
    #[pyo3(signature = (t, x, inputs=None))]
    fn mass_matrix<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        x: PyArrayLike1<'py, f64, AllowTypeChange>,
        inputs: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        guard(|| {
            let terms = self.terms(t, &x, inputs)?;
            let n = self.model().n_speeds();
            matrix_from_rows(py, n, n, terms.mass)
        })
    }

    /// The forcing `f(t, x)` of `M u' = f`.
    #[pyo3(signature = (t, x, inputs=None))]
    fn forcing<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        x: PyArrayLike1<'py, f64, AllowTypeChange>,
        inputs: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| Ok(array(py, &self.terms(t, &x, inputs)?.forcing)))
    }

    /// The outputs' values at `(t, x)`, in `outputs` order.
    #[pyo3(signature = (t, x, inputs=None))]
    fn output_values<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        x: PyArrayLike1<'py, f64, AllowTypeChange>,
        inputs: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        guard(|| {
            let t = finite("t", t)?;
            let names = self.state_names();
            let xs = vector(&x, self.model().n_states(), "x", &names)?;
            let over = input_values(self.model().ir(), inputs)?;
            let out = with_inputs(self.engine.model_mut(), &over, |m| {
                m.outputs_at(t, xs.as_slice())
            })
            .map_err(|e| eval_error(t, &e))?;
            Ok(array(py, &out))
        })
    }

    /// Integrates from the initial state to `t_end`; see docs/PYTHON.md for the options.
    #[pyo3(signature = (t_end, dt_out=None, set=None, inputs=None, rtol=None, atol=None,
        method="dop853", dt=None, max_steps=None, max_samples=None, interp="cubic", progress=false))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &mut self,
        py: Python<'py>,
        t_end: f64,
        dt_out: Option<f64>,
        set: Option<&Bound<'py, PyAny>>,
        inputs: Option<&Bound<'py, PyAny>>,
        rtol: Option<f64>,
        atol: Option<f64>,
        method: &str,
        dt: Option<f64>,
        max_steps: Option<u64>,
        max_samples: Option<u64>,
        interp: &str,
        progress: bool,
    ) -> PyResult<crate::simulate::PyResult_> {
        let request = crate::simulate::Request {
            t_end,
            dt_out,
            rtol,
            atol,
            method,
            dt,
            max_steps,
            max_samples,
            interp,
            progress,
        };
        guard(|| self.with_sets(py, set, |m| crate::simulate::run(m, py, &request, inputs)))
    }

    /// An operating point where `x' = 0`, by Newton's method from the initial state.
    #[pyo3(signature = (free=None, time=0.0, tol=sim::linear::EQUILIBRIUM_TOL, max_iter=50, set=None))]
    fn equilibrium(
        &mut self,
        py: Python<'_>,
        free: Option<Vec<String>>,
        time: f64,
        tol: f64,
        max_iter: usize,
        set: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<crate::linear::PyEquilibrium> {
        let opts = crate::linear::EquilibriumRequest {
            free,
            time,
            tol,
            max_iter,
        };
        guard(|| self.with_sets(py, set, |m| crate::linear::equilibrium(m, py, &opts)))
    }

    /// The linear model `A, B, C, D` about `at`: `"initial"`, `"equilibrium"` or a state;
    /// a constrained model's minimal one unless `full_state`.
    #[pyo3(signature = (at=None, time=0.0, set=None, full_state=false))]
    fn linearize(
        &mut self,
        py: Python<'_>,
        at: Option<&Bound<'_, PyAny>>,
        time: f64,
        set: Option<&Bound<'_, PyAny>>,
        full_state: bool,
    ) -> PyResult<crate::linear::PyLinearModel> {
        let state = crate::linear::StateChoice::of(full_state);
        guard(|| {
            self.with_sets(py, set, |m| {
                crate::linear::linearize(m, py, at, time, state)
            })
        })
    }

    /// The modes (eigen-analysis of `A`) about `at`, as `linearize` takes it.
    #[pyo3(signature = (at=None, time=0.0, set=None, full_state=false))]
    fn modes(
        &mut self,
        py: Python<'_>,
        at: Option<&Bound<'_, PyAny>>,
        time: f64,
        set: Option<&Bound<'_, PyAny>>,
        full_state: bool,
    ) -> PyResult<Vec<crate::linear::PyMode>> {
        let state = crate::linear::StateChoice::of(full_state);
        guard(|| self.with_sets(py, set, |m| crate::linear::modes(m, py, at, time, state)))
    }

    /// The derived equations: `format="markdown"` (LaTeX) or `"rust"` (the generated module).
    #[pyo3(signature = (format="markdown", set=None))]
    fn equations(
        &mut self,
        py: Python<'_>,
        format: &str,
        set: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<String> {
        let rust = match format {
            "markdown" => false,
            "rust" => true,
            other => {
                return Err(bad_arg(format!(
                    "format must be 'markdown' or 'rust', got {other:?}"
                )));
            }
        };
        guard(|| self.with_sets(py, set, |m| crate::linear::equations(m, py, rust)))
    }

    fn __repr__(&self) -> String {
        let m = self.model();
        format!(
            "<kanesim.Model {} ({} engine, {} states, {} inputs, {} outputs) from {}>",
            m.ir().name,
            self.engine.kind(),
            m.n_states(),
            m.ir().inputs.len(),
            m.ir().outputs.len(),
            self.file
        )
    }
}
