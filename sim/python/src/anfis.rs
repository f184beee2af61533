//! `kanesim.anfis`: training an ANFIS on numpy arrays (Jang's hybrid rule, as `kanesim
//! anfis train`) and evaluating one (as `kanesim anfis eval`).

use numpy::{AllowTypeChange, PyArray1, PyArrayLike1, PyArrayLike2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::array;
use crate::errors::{bad_arg, catch, internal};
use sim::anfis::stepsize::{DEFAULT_DECREASE, DEFAULT_INCREASE, DEFAULT_INITIAL};
use sim::anfis::{
    Anfis, AnfisError, EpochRecord, Method, MfKind, Order, RuleKind, Samples, StopReason,
    Structure, TrainOptions, TrainReport,
};

/// The most epochs of one `train` (the command line's limit).
pub const MAX_EPOCHS: usize = 1_000_000;
/// The most rules (the command line's limit).
pub const MAX_RULES: f64 = 10_000.0;

fn anfis_error(e: AnfisError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A trained ANFIS (first- or zero-order Takagi–Sugeno, any number of inputs, one output).
#[pyclass(module = "kanesim.anfis", name = "Fis", frozen)]
pub struct PyFis {
    fis: Anfis,
    training: Option<Training>,
}

/// The per-epoch record of a training run.
#[derive(Clone, Debug)]
struct Training {
    train_rmse: Vec<f64>,
    check_rmse: Vec<f64>,
    step_size: Vec<f64>,
    best_epoch: usize,
    stop: StopReason,
}

impl Training {
    fn of(report: &TrainReport) -> Training {
        Training {
            train_rmse: report.epochs.iter().map(|r| r.train_rmse).collect(),
            check_rmse: report.epochs.iter().filter_map(|r| r.check_rmse).collect(),
            step_size: report.epochs.iter().map(|r| r.step_size).collect(),
            best_epoch: report.best_epoch,
            stop: report.stop,
        }
    }
}

/// Samples from `x` (`N × n_inputs`) and `y` (`N`).
fn samples(
    x: &PyArrayLike2<'_, f64, AllowTypeChange>,
    y: &PyArrayLike1<'_, f64, AllowTypeChange>,
    what: &str,
) -> PyResult<Samples> {
    let (n, k) = x.as_array().dim();
    if y.as_array().len() != n {
        return Err(bad_arg(format!(
            "{what}: x has {n} rows (samples) but y has {} values",
            y.as_array().len()
        )));
    }
    let flat: Vec<f64> = x.as_array().iter().copied().collect();
    if let Some(bad) = flat
        .iter()
        .chain(y.as_array().iter())
        .find(|v| !v.is_finite())
    {
        return Err(bad_arg(format!(
            "{what}: every value must be a finite number, got {bad}"
        )));
    }
    Samples::new(k, flat, y.as_array().to_vec()).map_err(anfis_error)
}

/// The structure asked for.
fn structure(mfs: Vec<usize>, mf: &str, rules: &str, order: u8) -> PyResult<Structure> {
    let mf_kind = match mf {
        "gbell" => MfKind::Gbell,
        "gauss" => MfKind::Gauss,
        "tri" => MfKind::Tri,
        "trap" => MfKind::Trap,
        other => {
            return Err(bad_arg(format!(
                "mf must be 'gbell', 'gauss', 'tri' or 'trap', got {other:?}"
            )));
        }
    };
    let rules = match rules {
        "grid" => RuleKind::Grid,
        "paired" => RuleKind::Paired,
        other => {
            return Err(bad_arg(format!(
                "rules must be 'grid' or 'paired', got {other:?}"
            )));
        }
    };
    let order = match order {
        0 => Order::Zero,
        1 => Order::First,
        other => return Err(bad_arg(format!("order must be 0 or 1, got {other}"))),
    };
    Ok(Structure {
        mfs,
        mf_kind,
        rules,
        order,
    })
}

/// The options of one training run.
struct TrainRequest {
    structure: Structure,
    names: Vec<String>,
    output: String,
    options: TrainOptions,
    progress: bool,
}

fn check_rules(s: &Structure, n_inputs: usize) -> PyResult<()> {
    let per = |i: usize| s.mfs.get(i).or(s.mfs.last()).copied().unwrap_or(0) as f64;
    let rules = match s.rules {
        RuleKind::Grid => (0..n_inputs).map(per).product::<f64>(),
        RuleKind::Paired => per(0),
    };
    if rules > MAX_RULES {
        return Err(bad_arg(format!(
            "the number of rules (mfs per input, multiplied over the inputs with rules='grid') \
             would be {rules:.4e}, above the limit of {MAX_RULES}; use fewer mfs or rules='paired'"
        )));
    }
    Ok(())
}

fn run_training(
    req: &TrainRequest,
    train_set: &Samples,
    check: Option<&Samples>,
) -> Result<PyFis, AnfisError> {
    let mut fis = Anfis::initial(&req.structure, &req.names, &req.output, train_set)?;
    let total = req.options.epochs;
    let report = sim::anfis::train(
        &mut fis,
        train_set,
        check,
        &req.options,
        |r: &EpochRecord| {
            if req.progress {
                let check = r
                    .check_rmse
                    .map(|c| format!("  check RMSE {c:.6e}"))
                    .unwrap_or_default();
                eprintln!(
                    "epoch {}/{total}  train RMSE {:.6e}{check}  step {:.6e}",
                    r.epoch, r.train_rmse, r.step_size
                );
            }
        },
    )?;
    Ok(PyFis {
        fis,
        training: Some(Training::of(&report)),
    })
}

/// Trains an ANFIS on `x` (`N × n_inputs`) and `y` (`N`); see docs/PYTHON.md.
#[pyfunction]
#[pyo3(signature = (x, y, *, inputs=None, output="y", mfs=None, mf="gbell",
    rules="grid", epochs=100, check=None, split=0.8, seed=1, order=1, goal=0.0,
    method="hybrid", step_size=DEFAULT_INITIAL, step_increase=DEFAULT_INCREASE,
    step_decrease=DEFAULT_DECREASE, progress=false))]
#[allow(clippy::too_many_arguments)]
pub fn anfis_train(
    py: Python<'_>,
    x: PyArrayLike2<'_, f64, AllowTypeChange>,
    y: PyArrayLike1<'_, f64, AllowTypeChange>,
    inputs: Option<Vec<String>>,
    output: &str,
    mfs: Option<Vec<usize>>,
    mf: &str,
    rules: &str,
    epochs: usize,
    check: Option<(
        PyArrayLike2<'_, f64, AllowTypeChange>,
        PyArrayLike1<'_, f64, AllowTypeChange>,
    )>,
    split: f64,
    seed: u64,
    order: u8,
    goal: f64,
    method: &str,
    step_size: f64,
    step_increase: f64,
    step_decrease: f64,
    progress: bool,
) -> PyResult<PyFis> {
    if epochs == 0 || epochs > MAX_EPOCHS {
        return Err(bad_arg(format!(
            "epochs must be between 1 and {MAX_EPOCHS}, got {epochs}"
        )));
    }
    let data = samples(&x, &y, "x, y")?;
    let k = x.as_array().dim().1;
    let names = inputs.unwrap_or_else(|| (1..=k).map(|i| format!("x{i}")).collect());
    if names.len() != k {
        return Err(bad_arg(format!(
            "inputs names {} columns, but x has {k}",
            names.len()
        )));
    }
    let structure = structure(mfs.unwrap_or_else(|| vec![3]), mf, rules, order)?;
    check_rules(&structure, k)?;
    let method = match method {
        "hybrid" => Method::Hybrid,
        "backprop" => Method::Backprop,
        other => {
            return Err(bad_arg(format!(
                "method must be 'hybrid' or 'backprop', got {other:?}"
            )));
        }
    };
    let (train_set, check_set) = match &check {
        Some((cx, cy)) => {
            if cx.as_array().dim().1 != k {
                return Err(bad_arg(format!(
                    "check: x has {} columns, the training x {k}",
                    cx.as_array().dim().1
                )));
            }
            (data, Some(samples(cx, cy, "check")?))
        }
        None => {
            let (a, b) = data.split(split, seed).map_err(anfis_error)?;
            (a, (!b.is_empty()).then_some(b))
        }
    };
    let req = TrainRequest {
        structure,
        names,
        output: output.to_string(),
        options: TrainOptions {
            epochs,
            goal,
            initial_step: step_size,
            step_increase,
            step_decrease,
            method,
        },
        progress,
    };
    py.detach(|| catch(|| run_training(&req, &train_set, check_set.as_ref())))
        .map_err(internal)?
        .map_err(anfis_error)
}

/// Evaluates `fis` on `x` (`N × n_inputs`): the predictions (`N`).
#[pyfunction]
pub fn anfis_evaluate<'py>(
    py: Python<'py>,
    fis: &PyFis,
    x: PyArrayLike2<'py, f64, AllowTypeChange>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    fis.predict(py, x)
}

/// Reads a system written by `kanesim anfis train --out FILE.json` (or `Fis.save`).
#[pyfunction]
pub fn anfis_load(path: std::path::PathBuf) -> PyResult<PyFis> {
    let fis = Anfis::load(&path).map_err(anfis_error)?;
    Ok(PyFis {
        fis,
        training: None,
    })
}

#[pymethods]
impl PyFis {
    /// A system from its JSON text (the format of `kanesim anfis train`).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<PyFis> {
        Ok(PyFis {
            fis: Anfis::from_json(text).map_err(anfis_error)?,
            training: None,
        })
    }

    /// The system as JSON (what `kanesim anfis train --out` writes, without its last newline).
    fn to_json(&self) -> PyResult<String> {
        self.fis.to_json().map_err(anfis_error)
    }

    /// Writes the system as JSON to `path`.
    fn save(&self, path: std::path::PathBuf) -> PyResult<()> {
        self.fis.save(&path).map_err(anfis_error)
    }

    /// The predictions on `x` (`N × n_inputs`).
    fn predict<'py>(
        &self,
        py: Python<'py>,
        x: PyArrayLike2<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let k = self.fis.n_inputs();
        if x.as_array().dim().1 != k {
            return Err(bad_arg(format!(
                "x must have {k} columns ({}), got {}",
                self.fis.input_names().join(", "),
                x.as_array().dim().1
            )));
        }
        let flat: Vec<f64> = x.as_array().iter().copied().collect();
        let out = self.fis.predict_rows(&flat).map_err(anfis_error)?;
        Ok(array(py, &out))
    }

    /// The input names.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.fis.input_names()
    }

    /// The output name.
    #[getter]
    fn output(&self) -> String {
        self.fis.output.clone()
    }

    /// The number of rules.
    #[getter]
    fn n_rules(&self) -> usize {
        self.fis.rules.len()
    }

    /// The training record (`None` for a loaded system): `epochs`, `train_rmse`,
    /// `check_rmse`, `step_size` (arrays, one entry per epoch), `best_epoch` (the epoch
    /// whose system was kept) and `stop` (why training stopped), as the command line's
    /// summary.
    #[getter]
    fn training<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(t) = &self.training else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("epochs", t.train_rmse.len())?;
        d.set_item("train_rmse", array(py, &t.train_rmse))?;
        d.set_item("check_rmse", array(py, &t.check_rmse))?;
        d.set_item("step_size", array(py, &t.step_size))?;
        d.set_item("best_epoch", t.best_epoch)?;
        let stop = match t.stop {
            StopReason::GoalReached => "goal",
            StopReason::ZeroGradient => "zero_gradient",
            StopReason::EpochLimit => "epochs",
        };
        d.set_item("stop", stop)?;
        Ok(Some(d))
    }

    fn __repr__(&self) -> String {
        format!(
            "<kanesim.anfis.Fis {} inputs ({}), output {}, {} rules>",
            self.fis.n_inputs(),
            self.fis.input_names().join(", "),
            self.fis.output,
            self.fis.rules.len()
        )
    }
}
