//! `Model.simulate` and its `Result` (the integration runs with the GIL released).

use std::sync::Arc;

use numpy::{AllowTypeChange, PyArray1, PyArray2, PyArrayLike1};
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::convert::{array, matrix_from_rows, positive};
use crate::errors::{SimulationError, bad_arg, catch, internal};
use crate::model::PyModel;
use sim::integrate::{IntegrationError, Method, Options, Stats};
use sim::signal::{Binding, Interp, Series, Target};
use sim::simulate::{SampleError, SampleSink, SimOptions, sample_columns, simulate_streaming};

/// The largest number of samples of a run unless `max_samples` says otherwise (the
/// command line's `--max-samples` default).
pub const MAX_SAMPLES: u64 = 10_000_000;

/// The options of one `simulate` call, as given (checked by [`options`]).
pub struct Request<'a> {
    /// End time (s).
    pub t_end: f64,
    /// Sample interval (s); default 0.01.
    pub dt_out: Option<f64>,
    /// Relative tolerance; default the command line's.
    pub rtol: Option<f64>,
    /// Absolute tolerance; default the command line's.
    pub atol: Option<f64>,
    /// `dopri5`, `dop853` or `rk4`.
    pub method: &'a str,
    /// The fixed step of rk4, the first step of the adaptive methods.
    pub dt: Option<f64>,
    /// Largest number of integrator steps.
    pub max_steps: Option<u64>,
    /// Largest number of samples.
    pub max_samples: Option<u64>,
    /// `cubic` or `linear`, the interpolation of the `inputs` series.
    pub interp: &'a str,
    /// Draw a progress bar on stderr (only when it is a terminal).
    pub progress: bool,
}

/// The simulation options of a request, every number checked by its argument's name (the
/// command line's rules and messages).
fn options(r: &Request<'_>) -> PyResult<SimOptions> {
    let defaults = Options::default();
    let t_end = positive("t_end", r.t_end)?;
    let dt_out = positive("dt_out", r.dt_out.unwrap_or(0.01))?;
    let rtol = positive("rtol", r.rtol.unwrap_or(defaults.rtol))?;
    let atol = positive("atol", r.atol.unwrap_or(defaults.atol))?;
    let dt = r.dt.map(|dt| positive("dt", dt)).transpose()?;
    let method: Method = r
        .method
        .parse()
        .map_err(|e: sim::integrate::UnknownMethod| {
            bad_arg(format!("method={:?}: {e}", r.method))
        })?;
    if method == Method::Rk4 && dt.is_none() {
        return Err(bad_arg("method='rk4' needs a fixed step: dt=H"));
    }
    let max_steps = r.max_steps.unwrap_or(defaults.max_steps);
    if max_steps == 0 {
        return Err(bad_arg("max_steps must be at least 1, got 0"));
    }
    let max_samples = r.max_samples.unwrap_or(MAX_SAMPLES);
    let samples = (t_end / dt_out - 1e-9).ceil() + 1.0;
    if samples > max_samples as f64 {
        return Err(bad_arg(format!(
            "the number of samples (t_end / dt_out + 1) would be {samples:.4e}, above the \
             limit of {max_samples}; raise max_samples, or a larger dt_out"
        )));
    }
    if let (Some(dt), Method::Rk4) = (dt, method)
        && (t_end / dt).ceil() > max_steps as f64
    {
        return Err(bad_arg(format!(
            "the number of rk4 steps (t_end / dt) would be {:.4e}, above the limit of \
             {max_steps}; raise max_steps, or a larger dt",
            (t_end / dt).ceil()
        )));
    }
    Ok(SimOptions {
        t0: 0.0,
        t_end,
        dt_out,
        integrator: Options {
            method,
            rtol,
            atol,
            dt,
            max_steps,
            end_sample: true,
            ..defaults
        },
        progress: r.progress,
        signals: Vec::new(),
        input_series: Vec::new(),
    })
}

/// Binds `inputs=` (`{name: (t_array, y_array)}`) to the model's signals and inputs.
fn bind(
    ir: &modeldsl::Model,
    inputs: Option<&Bound<'_, PyAny>>,
    interp: Interp,
    opts: &mut SimOptions,
) -> PyResult<()> {
    let Some(inputs) = inputs.filter(|i| !i.is_none()) else {
        return Ok(());
    };
    let d = inputs.cast::<PyDict>().map_err(|_| {
        bad_arg(format!(
            "inputs must be a dict {{name: (t_array, y_array)}}, got {inputs}"
        ))
    })?;
    for (k, v) in d.iter() {
        let name: String = k
            .extract()
            .map_err(|_| bad_arg(format!("inputs: the key {k} is not a name (a str)")))?;
        let fail = |why: String| bad_arg(format!("inputs[{name:?}]: {why}"));
        let pair = v
            .cast::<PyTuple>()
            .ok()
            .filter(|p| p.len() == 2)
            .ok_or_else(|| fail(format!("expected a pair (t_array, y_array), got {v}")))?;
        let t: PyArrayLike1<'_, f64, AllowTypeChange> = pair.get_item(0)?.extract()?;
        let y: PyArrayLike1<'_, f64, AllowTypeChange> = pair.get_item(1)?.extract()?;
        let t = t.as_array().to_vec();
        let y = y.as_array().to_vec();
        let target = Target::resolve(ir, &name).map_err(|e| fail(e.to_string()))?;
        let series = Series::new(t, y, interp).map_err(|e| fail(e.to_string()))?;
        for at in [opts.t0, opts.t_end] {
            series.eval(at).map_err(|e| {
                fail(format!(
                    "{e}, but the simulation runs over [0, {}] s",
                    opts.t_end
                ))
            })?;
        }
        match target.with(Arc::new(series)) {
            Binding::Signal(b) => opts.signals.push(b),
            Binding::Input(b) => opts.input_series.push(b),
        }
    }
    Ok(())
}

/// The samples of a run, kept column-ready: the times and the rows, flat.
#[derive(Default)]
struct Columns {
    t: Vec<f64>,
    rows: Vec<f64>,
}

impl SampleSink for Columns {
    fn sample(&mut self, t: f64, row: &[f64]) -> Result<(), SampleError> {
        self.t.push(t);
        self.rows.extend_from_slice(row);
        Ok(())
    }
}

/// Runs `Model.simulate` (the model's values already carry `set`).
pub fn run(
    m: &mut PyModel,
    py: Python<'_>,
    request: &Request<'_>,
    inputs: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyResult_> {
    let mut opts = options(request)?;
    let interp: Interp = request
        .interp
        .parse()
        .map_err(|e: sim::choice::UnknownChoice| {
            bad_arg(format!("interp={:?}: {e}", request.interp))
        })?;
    bind(m.model().ir(), inputs, interp, &mut opts)?;
    let columns = sample_columns(m.model());
    let engine = &mut m.engine;
    let (sink, outcome) = py
        .detach(|| {
            catch(|| {
                let mut sink = Columns::default();
                let r = simulate_streaming(engine.model_mut(), &opts, &mut sink);
                (sink, r)
            })
        })
        .map_err(internal)?;
    let result = PyResult_::new(py, columns, sink)?;
    match outcome {
        Ok(stats) => Ok(result.with_stats(stats)),
        Err(e) => Err(failure(py, e, result, opts.integrator.max_steps)),
    }
}

/// The `SimulationError` of a run that stopped, with the samples before it.
fn failure(py: Python<'_>, e: IntegrationError, partial: PyResult_, max_steps: u64) -> PyErr {
    let message = if e.stats.steps + e.stats.rejected >= max_steps {
        format!(
            "integration stopped at t = {}: the step limit was reached (raise max_steps, now \
             {max_steps}, or loosen rtol/atol); {} samples before it are in .partial",
            e.t,
            partial.t.len()
        )
    } else {
        format!("{e}; {} samples before it are in .partial", partial.t.len())
    };
    let err = SimulationError::new_err(message.clone());
    let value = err.value(py);
    let set = || -> PyResult<()> {
        value.setattr("t", e.t)?;
        value.setattr("state", array(py, &e.state))?;
        value.setattr("message", e.message.as_str())?;
        value.setattr("partial", Py::new(py, partial.with_stats(e.stats))?)
    };
    match set() {
        Ok(()) => err,
        Err(x) => x,
    }
}

/// The result of `Model.simulate`: the sample times `t` and one array per column.
#[pyclass(module = "kanesim", name = "Result", frozen)]
pub struct PyResult_ {
    columns: Vec<String>,
    t: Vec<f64>,
    rows: Vec<f64>,
    arrays: Vec<Py<PyArray1<f64>>>,
    t_array: Py<PyArray1<f64>>,
    stats: Stats,
}

impl PyResult_ {
    fn new(py: Python<'_>, columns: Vec<String>, sink: Columns) -> PyResult<PyResult_> {
        let width = columns.len();
        let n = sink.t.len();
        let arrays = (0..width)
            .map(|k| {
                let col: Vec<f64> = (0..n).map(|i| sink.rows[i * width + k]).collect();
                PyArray1::from_vec(py, col).unbind()
            })
            .collect();
        Ok(PyResult_ {
            t_array: PyArray1::from_slice(py, &sink.t).unbind(),
            columns,
            t: sink.t,
            rows: sink.rows,
            arrays,
            stats: Stats::default(),
        })
    }

    fn with_stats(mut self, stats: Stats) -> PyResult_ {
        self.stats = stats;
        self
    }
}

#[pymethods]
impl PyResult_ {
    /// The sample times (s).
    #[getter]
    fn t(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.t_array.clone_ref(py)
    }

    /// The column names after `t`: the free coordinates, the speeds, then the outputs.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.columns.clone()
    }

    /// The integrator's work: `steps`, `rejected`, `rhs_evals`, `switches`.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("steps", self.stats.steps)?;
        d.set_item("rejected", self.stats.rejected)?;
        d.set_item("rhs_evals", self.stats.rhs_evals)?;
        d.set_item("switches", self.stats.switches)?;
        Ok(d)
    }

    /// One column by name (`"t"` too).
    fn __getitem__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyArray1<f64>>> {
        if name == "t" {
            return Ok(self.t_array.clone_ref(py));
        }
        match self.columns.iter().position(|c| c == name) {
            Some(k) => Ok(self.arrays[k].clone_ref(py)),
            None => Err(PyKeyError::new_err(format!(
                "{name:?} is not a column of this result (its columns: t, {})",
                self.columns.join(", ")
            ))),
        }
    }

    fn __contains__(&self, name: &str) -> bool {
        name == "t" || self.columns.iter().any(|c| c == name)
    }

    /// The number of samples.
    fn __len__(&self) -> usize {
        self.t.len()
    }

    /// `["t", columns...]`.
    fn keys(&self) -> Vec<String> {
        std::iter::once("t".to_string())
            .chain(self.columns.iter().cloned())
            .collect()
    }

    /// The samples as one array, a row per sample and the columns of `keys()` (`t` first),
    /// as the command line's CSV.
    fn to_numpy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let width = self.columns.len();
        let mut data = Vec::with_capacity(self.t.len() * (width + 1));
        for (i, t) in self.t.iter().enumerate() {
            data.push(*t);
            data.extend_from_slice(&self.rows[i * width..(i + 1) * width]);
        }
        matrix_from_rows(py, self.t.len(), width + 1, data)
    }

    fn __repr__(&self) -> String {
        format!(
            "<kanesim.Result {} samples, t in [{}, {}], columns t, {}>",
            self.t.len(),
            self.t.first().copied().unwrap_or(f64::NAN),
            self.t.last().copied().unwrap_or(f64::NAN),
            self.columns.join(", ")
        )
    }
}
