//! The operating point a linear analysis is about (`--at initial|equilibrium|FILE.json`),
//! the JSON document of an operating point that `kanesim equilibrium --json` writes and
//! `--at FILE.json` reads, and the warning printed when the point is not an equilibrium.

use std::path::{Path, PathBuf};

use clap::Args;
use serde_json::{Map, Value, json};

use crate::cli::CliError;
use crate::linear::{
    EQUILIBRIUM_TOL, Equilibrium, EquilibriumOptions, Residual, equilibrium, residual_at,
};
use crate::model::Model;

/// Where a linear analysis linearises.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum At {
    /// The model's initial state (its `init` lines and `--set`).
    Initial,
    /// The equilibrium found from the initial state.
    Equilibrium,
    /// The state written by `kanesim equilibrium --json`.
    File(PathBuf),
}

impl std::str::FromStr for At {
    type Err = crate::choice::BadOptionValue;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "initial" => Ok(At::Initial),
            "equilibrium" => Ok(At::Equilibrium),
            "" => Err(crate::choice::BadOptionValue {
                option: "--at",
                expects: "initial, equilibrium or FILE.json",
                given: String::new(),
            }),
            file => Ok(At::File(PathBuf::from(file))),
        }
    }
}

/// The `--at` option of `linearize`, `modes` and `campbell`.
#[derive(Debug, Clone, Args)]
pub struct AtArgs {
    /// The operating point: the initial state, the equilibrium found from it, or a state
    /// written by `kanesim equilibrium --json`.
    #[arg(
        long,
        default_value = "initial",
        value_name = "initial|equilibrium|FILE.json"
    )]
    pub at: At,
}

impl AtArgs {
    /// The file `--at` reads, if any (an input the output must not replace).
    pub fn file(&self) -> Option<&Path> {
        match &self.at {
            At::File(p) => Some(p),
            _ => None,
        }
    }
}

/// Moves `model`'s initial state to the operating point `at` (at time `t`), then warns on
/// stderr when it is not an equilibrium. Returns the residual there.
pub fn apply_at(model: &mut dyn Model, at: &At, t: f64) -> Result<Residual, CliError> {
    match at {
        At::Initial => {}
        At::Equilibrium => {
            let opts = EquilibriumOptions {
                time: t,
                ..EquilibriumOptions::default()
            };
            let e = equilibrium(model, &opts)?;
            crate::note!(
                "kanesim: equilibrium found in {} Newton steps (largest |x'| = {:.3e})",
                e.iterations,
                e.residual
            );
            model.values_mut().initial = e.state;
        }
        At::File(path) => {
            model.values_mut().initial = read_point(model, path)?;
        }
    }
    let x = model.values().initial.clone();
    let r = residual_at(model, t, &x, None)?;
    match steady_motion(model, t, &x)? {
        Some(moving) if r.value > EQUILIBRIUM_TOL => crate::note!(
            "kanesim: the state linearised about is a steady motion: only {} move, and the \
             equations do not depend on them",
            moving.join(", ")
        ),
        _ => warn_if_not_equilibrium(&r, at),
    }
    Ok(r)
}

/// The coordinates that move at `(t, x)` when only coordinates move and the equations do
/// not depend on them (cyclic coordinates: a wheel's angle, a contact's position): a
/// steady motion, about which a linear model is as valid as about an equilibrium. `None`
/// otherwise, and for an equilibrium.
fn steady_motion(
    model: &mut dyn Model,
    t: f64,
    x: &[f64],
) -> Result<Option<Vec<String>>, CliError> {
    let mut dx = vec![0.0; x.len()];
    model
        .rhs(t, x, &mut dx)
        .map_err(crate::linear::LinearError::AtOperatingPoint)?;
    let n = model.n_speeds();
    let moving: Vec<usize> = (0..x.len())
        .filter(|&i| dx[i].abs() > EQUILIBRIUM_TOL)
        .collect();
    if moving.is_empty() || moving.iter().any(|&i| i >= n) {
        return Ok(None);
    }
    let lin = crate::linear::linearize(model, t)?;
    let scale = lin.a.amax().max(1.0);
    let cyclic = moving
        .iter()
        .all(|&j| lin.a.column(j).amax() <= 1e-12 * scale);
    Ok(cyclic.then(|| moving.iter().map(|&j| lin.states[j].clone()).collect()))
}

/// The warning printed when the state linearised about is not an equilibrium.
pub fn warn_if_not_equilibrium(r: &Residual, at: &At) {
    if r.value > EQUILIBRIUM_TOL {
        let hint = if *at == At::Initial {
            "; linearise about one with --at equilibrium"
        } else {
            ""
        };
        crate::note!(
            "warning: the state linearised about is not an equilibrium: the largest |x'| is \
             {:.6e} ({}'){hint}",
            r.value,
            r.state
        );
    }
}

/// The JSON document of an equilibrium of `model` (what `--at FILE.json` reads back).
pub fn point_json(model: &dyn Model, e: &Equilibrium, opts: &EquilibriumOptions) -> Value {
    let n = model.n_speeds();
    let named = |names: Vec<String>, values: &[f64]| -> Value {
        Value::Object(
            names
                .into_iter()
                .zip(values.iter().map(|v| json!(v)))
                .collect::<Map<String, Value>>(),
        )
    };
    let ir = model.ir();
    let v = model.values();
    let coords = model.coordinate_names();
    let moving: Vec<&String> = match &opts.moving {
        Some(idx) => idx.iter().map(|&i| &coords[i]).collect(),
        None => coords.iter().collect(),
    };
    json!({
        "model": ir.name,
        "time": opts.time,
        "coordinates": named(coords.clone(), &e.state[..n]),
        "speeds": named(model.speed_names(), &e.state[n..]),
        "free": moving,
        "residual": e.residual,
        "iterations": e.iterations,
        "parameters": named(ir.params.iter().map(|p| p.name.clone()).collect(), &v.params),
        "inputs": named(ir.inputs.iter().map(|p| p.name.clone()).collect(), &v.inputs),
    })
}

/// Reads the state of an operating-point file for `model`: every free coordinate and
/// speed by name, the model's name matching.
pub fn read_point(model: &dyn Model, path: &Path) -> Result<Vec<f64>, CliError> {
    let shown = path.display();
    let text = crate::io::bounded::read_text_within(path, crate::io::bounded::MAX_JSON_BYTES)
        .map_err(|e| format!("--at {shown}: {e}"))?;
    let doc: Value = serde_json::from_str(&text)
        .map_err(|e| format!("--at {shown}:{}:{}: not JSON: {e}", e.line(), e.column()))?;
    let name = doc.get("model").and_then(Value::as_str).unwrap_or("");
    if name != model.ir().name {
        return Err(CliError::Failed(format!(
            "--at {shown}: the operating point is of model `{name}`, not `{}`",
            model.ir().name
        )));
    }
    let mut x = Vec::with_capacity(model.n_states());
    for (group, names) in [
        ("coordinates", model.coordinate_names()),
        ("speeds", model.speed_names()),
    ] {
        let values = doc.get(group).and_then(Value::as_object).ok_or_else(|| {
            format!("--at {shown}: no `{group}` object (write it with kanesim equilibrium --json)")
        })?;
        if let Some(unknown) = values.keys().find(|k| !names.contains(k)) {
            return Err(CliError::Failed(format!(
                "--at {shown}: `{unknown}` is not one of the model's free {group}"
            )));
        }
        for n in &names {
            let v = values
                .get(n)
                .and_then(Value::as_f64)
                .filter(|v| v.is_finite());
            x.push(v.ok_or_else(|| {
                format!("--at {shown}: `{group}.{n}` is missing or not a finite number")
            })?);
        }
    }
    Ok(x)
}
