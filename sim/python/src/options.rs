//! The `set=` and `inputs=` arguments: names and values checked against the model, applied
//! as the command line's `--set` applies them.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::errors::{bad_arg, model_error};
use sim::model::Model;

/// One `NAME=VALUE` override.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    /// A parameter, input, free coordinate or speed.
    pub name: String,
    /// Its value (SI).
    pub value: f64,
}

/// Reads `set=`: a dict `{name: value}`, or a list of `"NAME=VALUE"` strings.
pub fn assignments(set: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<Assignment>> {
    let Some(set) = set.filter(|s| !s.is_none()) else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    if let Ok(d) = set.cast::<PyDict>() {
        for (k, v) in d.iter() {
            let name: String = k
                .extract()
                .map_err(|_| bad_arg(format!("set: the key {k} is not a name (a str)")))?;
            let value: f64 = v.extract().map_err(|_| {
                bad_arg(format!(
                    "set: the value of {name:?} must be a number, got {v}"
                ))
            })?;
            out.push(Assignment { name, value });
        }
        return Ok(out);
    }
    if set.is_instance_of::<PyString>() {
        return Err(bad_arg(
            "set must be a dict {name: value} or a list of 'NAME=VALUE' strings, got a str",
        ));
    }
    for item in set.try_iter().map_err(|_| {
        bad_arg(format!(
            "set must be a dict {{name: value}} or a list of 'NAME=VALUE' strings, got {set}"
        ))
    })? {
        let item = item?;
        let text: String = item
            .extract()
            .map_err(|_| bad_arg(format!("set: {item} is not a 'NAME=VALUE' string")))?;
        let (name, value) = text
            .split_once('=')
            .ok_or_else(|| bad_arg(format!("set: {text:?}: expected NAME=VALUE")))?;
        let value: f64 = value
            .trim()
            .parse()
            .map_err(|_| bad_arg(format!("set: {text:?}: `{}` is not a number", value.trim())))?;
        out.push(Assignment {
            name: name.trim().to_string(),
            value,
        });
    }
    Ok(out)
}

/// Applies `sets` to `model`'s values (in order, so a repeated name keeps its last value),
/// then runs the model's own checks at the parameter values set (`source`, named `file`,
/// is the model's text): a value the model cannot have raises `ModelError` with the line
/// it breaks, as `kanesim --set` does.
pub fn apply(
    py: Python<'_>,
    model: &mut dyn Model,
    source: &str,
    file: &str,
    sets: &[Assignment],
) -> PyResult<()> {
    if sets.is_empty() {
        return Ok(());
    }
    let ir = model.ir().clone();
    for a in sets {
        model
            .values_mut()
            .set(&ir, &a.name, a.value)
            .map_err(|e| bad_arg(format!("set {}={}: {e}", a.name, a.value)))?;
    }
    // As the command line's `--set`: the initial state put back on the constraints.
    sim::model::project_initial(model).map_err(|e| {
        let shown: Vec<String> = sets
            .iter()
            .map(|a| format!("{}={}", a.name, a.value))
            .collect();
        bad_arg(format!("set {}: {e}", shown.join(" ")))
    })?;
    let params: Vec<(String, f64)> = sets
        .iter()
        .filter(|a| ir.param_index(&a.name).is_some())
        .map(|a| (a.name.clone(), a.value))
        .collect();
    if params.is_empty() {
        return Ok(());
    }
    modeldsl::compile_with_params(source, file, &params)
        .map(|_| ())
        .map_err(|d| {
            let shown: Vec<String> = params.iter().map(|(n, v)| format!("{n}={v}")).collect();
            let headline = format!(
                "set {}: the model is invalid with these values:",
                shown.join(" ")
            );
            model_error(py, &d, Some(&headline))
        })
}

/// An input override of `inputs=`: the input's index and its value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputValue {
    /// Index into the model's inputs.
    pub index: usize,
    /// The value (SI).
    pub value: f64,
}

/// Reads `inputs=` of `rhs` and friends: a dict `{input name: value}`.
pub fn input_values(
    ir: &modeldsl::Model,
    inputs: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<InputValue>> {
    let Some(inputs) = inputs.filter(|s| !s.is_none()) else {
        return Ok(Vec::new());
    };
    let d = inputs.cast::<PyDict>().map_err(|_| {
        bad_arg(format!(
            "inputs must be a dict {{input name: value}}, got {inputs}"
        ))
    })?;
    let mut out = Vec::with_capacity(d.len());
    for (k, v) in d.iter() {
        let name: String = k
            .extract()
            .map_err(|_| bad_arg(format!("inputs: the key {k} is not a name (a str)")))?;
        let index = input_index(ir, &name)?;
        let value: f64 = v.extract().map_err(|_| {
            bad_arg(format!(
                "inputs: the value of {name:?} must be a number, got {v}"
            ))
        })?;
        out.push(InputValue { index, value });
    }
    Ok(out)
}

/// The index of input `name`, or the error listing the model's inputs.
pub fn input_index(ir: &modeldsl::Model, name: &str) -> PyResult<usize> {
    ir.input_index(name).ok_or_else(|| {
        let names: Vec<&str> = ir.inputs.iter().map(|i| i.name.as_str()).collect();
        bad_arg(format!(
            "inputs: {name:?} is not an input of model `{}` (its inputs: {})",
            ir.name,
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        ))
    })
}
