//! `Model.rhs_batch`: the state derivatives of many states, without the GIL. Generated code
//! is a plain function of `(t, x, params, inputs)`, so its columns are split over threads
//! (`threads=`); the interpreter, which keeps a workspace, runs them in one.

use std::ops::Range;

use numpy::{AllowTypeChange, PyArray2, PyArrayLike1, PyArrayLike2};
use pyo3::prelude::*;

use crate::convert::matrix_from_rows;
use crate::engine::Engine;
use crate::errors::{bad_arg, catch, eval_error, internal};
use crate::model::PyModel;
use sim::model::{EvalError, Model};

/// Below this many columns one thread does the work (starting threads costs more).
pub const MIN_COLUMNS_PER_THREAD: usize = 4096;

/// The states of a batch, copied out of Python's array (row-major, `ns × count`), and
/// their times.
struct Batch {
    states: Vec<f64>,
    ns: usize,
    count: usize,
    times: BatchTimes,
}

/// One evaluation of the right-hand side: `(t, x, dx)`.
type Rhs<'a> = dyn FnMut(f64, &[f64], &mut [f64]) -> Result<(), EvalError> + 'a;

/// The first column whose evaluation failed.
struct Failure {
    column: usize,
    t: f64,
    error: EvalError,
}

/// What one thread computed: the derivatives of its columns, column after column, and the
/// failure that stopped it, if any.
struct Part {
    range: Range<usize>,
    values: Vec<f64>,
    failure: Option<Failure>,
}

impl Batch {
    /// Evaluates the columns of `range` with `rhs`.
    fn part(&self, range: Range<usize>, rhs: &mut Rhs<'_>) -> Part {
        let ns = self.ns;
        let mut values = vec![0.0; ns * range.len()];
        let mut x = vec![0.0; ns];
        let mut failure = None;
        for (i, j) in range.clone().enumerate() {
            for (k, v) in x.iter_mut().enumerate() {
                *v = self.states[k * self.count + j];
            }
            let t = self.times.at(j);
            if let Err(error) = rhs(t, &x, &mut values[i * ns..(i + 1) * ns]) {
                failure = Some(Failure {
                    column: j,
                    t,
                    error,
                });
                break;
            }
        }
        Part {
            range,
            values,
            failure,
        }
    }
}

/// Every column's derivative, in parts (one per thread).
fn evaluate(engine: &mut Engine, batch: &Batch, threads: usize) -> Vec<Part> {
    match engine {
        Engine::Generated(g) if threads > 1 => {
            let code = g.code();
            let v = g.values();
            let (params, inputs) = (&v.params, &v.inputs);
            let per = batch.count.div_ceil(threads);
            std::thread::scope(|s| {
                let handles: Vec<_> = (0..threads)
                    .map(|i| (i * per).min(batch.count)..((i + 1) * per).min(batch.count))
                    .map(|range| {
                        s.spawn(move || {
                            batch.part(range, &mut |t, x, dx| {
                                (code.rhs)(t, x, params, inputs, dx).map_err(EvalError::from)
                            })
                        })
                    })
                    .collect();
                handles
                    .into_iter()
                    .map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p)))
                    .collect()
            })
        }
        _ => {
            let model = engine.model_mut();
            vec![batch.part(0..batch.count, &mut |t, x, dx| model.rhs(t, x, dx))]
        }
    }
}

/// How many threads to use: `threads`, or for generated code as many as the machine has
/// (one per [`MIN_COLUMNS_PER_THREAD`] columns at most).
fn thread_count(engine: &Engine, threads: Option<usize>, count: usize) -> PyResult<usize> {
    if threads == Some(0) {
        return Err(bad_arg("threads must be at least 1, got 0"));
    }
    if !matches!(engine, Engine::Generated(_)) {
        return Ok(1);
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let wanted = threads.unwrap_or(cores);
    Ok(wanted.min(count.div_ceil(MIN_COLUMNS_PER_THREAD)).max(1))
}

/// Runs `Model.rhs_batch`: the states are the columns of `x` (`n_states × N`).
pub fn rhs_batch<'py>(
    m: &mut PyModel,
    py: Python<'py>,
    t: &Bound<'py, PyAny>,
    x: &PyArrayLike2<'py, f64, AllowTypeChange>,
    inputs: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let ns = m.model().n_states();
    let (rows, count) = x.as_array().dim();
    if rows != ns {
        return Err(bad_arg(format!(
            "x must be n_states × N with n_states = {ns} ({}), got shape ({rows}, {count})",
            sim::linear::state_names(m.model()).join(", "),
        )));
    }
    let over = crate::options::input_values(m.model().ir(), inputs)?;
    let threads = thread_count(&m.engine, threads, count)?;
    // A copy (in X's row-major order), so that nothing Python owns is read without the GIL.
    let view = x.as_array();
    let batch = Batch {
        states: view
            .as_slice()
            .map_or_else(|| view.iter().copied().collect(), <[f64]>::to_vec),
        ns,
        count,
        times: batch_times(t, count)?,
    };
    let engine = &mut m.engine;
    let parts = py
        .detach(|| {
            catch(|| {
                let saved = engine.model().values().inputs.clone();
                for o in &over {
                    engine.model_mut().values_mut().inputs[o.index] = o.value;
                }
                let parts = evaluate(engine, &batch, threads);
                engine.model_mut().values_mut().inputs = saved;
                parts
            })
        })
        .map_err(internal)?;
    if let Some(f) = parts
        .iter()
        .filter_map(|p| p.failure.as_ref())
        .min_by_key(|f| f.column)
    {
        let err = eval_error(f.t, &f.error);
        let text = format!("column {} of x: {}", f.column, err.value(py));
        return Err(PyErr::from_type(err.get_type(py), text));
    }
    let mut out = vec![0.0; ns * count];
    for p in &parts {
        for (i, j) in p.range.clone().enumerate() {
            for k in 0..ns {
                out[k * count + j] = p.values[i * ns + k];
            }
        }
    }
    matrix_from_rows(py, ns, count, out)
}

/// The times of a batch: one for all, or one per column.
enum BatchTimes {
    /// The same time for every column.
    One(f64),
    /// A time per column.
    Each(Vec<f64>),
}

impl BatchTimes {
    fn at(&self, j: usize) -> f64 {
        match self {
            BatchTimes::One(t) => *t,
            BatchTimes::Each(v) => v[j],
        }
    }
}

fn batch_times(t: &Bound<'_, PyAny>, count: usize) -> PyResult<BatchTimes> {
    if let Ok(v) = t.extract::<f64>() {
        return Ok(BatchTimes::One(crate::convert::finite("t", v)?));
    }
    let a: PyArrayLike1<'_, f64, AllowTypeChange> = t
        .extract()
        .map_err(|_| bad_arg(format!("t must be a number or {count} times, got {t}")))?;
    let v = a.as_array().to_vec();
    if v.len() != count {
        return Err(bad_arg(format!(
            "t must be a number or one time per column of x ({count}), got {} times",
            v.len()
        )));
    }
    if let Some(bad) = v.iter().find(|t| !t.is_finite()) {
        return Err(bad_arg(format!("t must be finite numbers, got {bad}")));
    }
    Ok(BatchTimes::Each(v))
}
