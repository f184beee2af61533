//! `kanesim eval MODEL.mdl [--time T] [--set ...]`: the equations at one state, as JSON.

use clap::Args;
use serde_json::{Map, Value, json};

use super::{ModelArgs, open_model};
use crate::cli::CliError;
use crate::io::Shortest;

/// Arguments of `kanesim eval`.
#[derive(Debug, Args)]
pub struct EvalArgs {
    /// Model, overrides and engine.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The time at which to evaluate (s).
    #[arg(long, default_value_t = 0.0)]
    pub time: f64,
}

/// Runs `kanesim eval`.
pub fn run(args: &EvalArgs) -> Result<(), CliError> {
    let t = super::finite("--time", args.time)?;
    let mut model = open_model(&args.model)?;
    let n = model.n_speeds();
    let x = model.values().initial.clone();
    let (mut qdot, mut mass, mut forcing) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n]);
    model
        .terms(t, &x, &mut qdot, &mut mass, &mut forcing)
        .map_err(|e| format!("at t = {}: {e}", Shortest(t)))?;
    let mut dx = vec![0.0; 2 * n];
    model
        .rhs(t, &x, &mut dx)
        .map_err(|e| format!("at t = {}: {e}", Shortest(t)))?;
    let names = model.output_names();
    let mut out = vec![0.0; names.len()];
    model
        .outputs(t, &x, &dx[n..], &mut out)
        .map_err(|e| format!("at t = {}: {e}", Shortest(t)))?;
    let values = [
        ("qdot", &qdot[..]),
        ("mass_matrix", &mass[..]),
        ("forcing", &forcing[..]),
        ("udot", &dx[n..]),
        ("outputs", &out[..]),
    ];
    for (what, v) in values {
        if let Some((k, bad)) = v.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(CliError::Failed(format!(
                "at t = {}: {what}[{k}] is {bad}, not a finite number: the equations \
                 overflow at this state with these parameter values",
                Shortest(t)
            )));
        }
    }
    let mut outputs = Map::new();
    for (k, v) in names.iter().zip(&out) {
        outputs.insert(k.clone(), json!(v));
    }
    let rows: Vec<Vec<f64>> = mass.chunks(n.max(1)).take(n).map(|r| r.to_vec()).collect();
    let doc = json!({
        "coordinates": model.coordinate_names(),
        "speeds": model.speed_names(),
        "q": &x[..n],
        "u": &x[n..],
        "qdot": qdot,
        "udot": &dx[n..],
        "mass_matrix": rows,
        "forcing": forcing,
        "outputs": Value::Object(outputs),
    });
    let mut s = serde_json::to_string_pretty(&doc)?;
    s.push('\n');
    super::write_output(&crate::io::Output::stdout(), &s)
}
