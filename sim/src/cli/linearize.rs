//! `kanesim linearize MODEL.mdl [--time T] [--set ...] [--format json|matlab|markdown]`:
//! the linear state-space model about the given operating point.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use nalgebra::DMatrix;
use serde_json::{Value, json};

use super::operating::{AtArgs, apply_at};
use super::{ModelArgs, open_model, write_output};
use crate::cli::CliError;
use crate::linear::minimal::linearize_minimal;
use crate::linear::{LinearModel, linearize, linearizer_for};

/// Output formats of `kanesim linearize`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum LinearFormat {
    /// The matrices as numbers (JSON).
    #[default]
    Json,
    /// An M-file function of the parameters and the operating point (MATLAB, GNU Octave).
    Matlab,
    /// The symbolic matrices in LaTeX (Markdown).
    Markdown,
}

/// Arguments of `kanesim linearize`.
#[derive(Debug, Args)]
pub struct LinearizeArgs {
    /// Model, overrides (parameters, inputs, the operating point's coordinates and speeds) and engine.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The time of the operating point (s).
    #[arg(long, default_value_t = 0.0)]
    pub time: f64,
    /// The operating point.
    #[command(flatten)]
    pub at: AtArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = LinearFormat::Json)]
    pub format: LinearFormat,
    /// Write to this file (atomically) instead of stdout (`-`: stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// For a model with constraints: the JSON model of the full state (every coordinate
    /// and speed) instead of the minimal one in the independent states.
    #[arg(long)]
    pub full_state: bool,
}

/// A matrix as a JSON array of rows.
pub fn matrix_json(m: &DMatrix<f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| json!((0..m.ncols()).map(|j| m[(i, j)]).collect::<Vec<f64>>()))
            .collect(),
    )
}

/// The JSON document of a linear model (the `linearize --format json` output of `docs/CLI.md`).
pub fn linear_json(lin: &LinearModel) -> Value {
    json!({
        "states": lin.states,
        "inputs": lin.inputs,
        "outputs": lin.outputs,
        "A": matrix_json(&lin.a),
        "B": matrix_json(&lin.b),
        "C": matrix_json(&lin.c),
        "D": matrix_json(&lin.d),
    })
}

/// Runs `kanesim linearize`.
pub fn run(args: &LinearizeArgs) -> Result<(), CliError> {
    let mut inputs = vec![args.model.model.as_path()];
    inputs.extend(args.at.file());
    let out = super::check_out(args.out.as_deref(), &inputs)?;
    let mut model = open_model(&args.model)?;
    if !args.time.is_finite() {
        return Err("--time must be a finite number".into());
    }
    apply_at(&mut *model, &args.at.at, args.time)?;
    let source = args.model.model.display().to_string();
    let text = match args.format {
        LinearFormat::Json => {
            let (lin, left_out) = if args.full_state {
                (linearize(&*model, args.time)?, Vec::new())
            } else {
                linearize_minimal(&*model, args.time)?
            };
            let mut doc = linear_json(&lin);
            if !left_out.is_empty() {
                doc["dependent_states"] = json!(left_out);
            }
            let mut s = serde_json::to_string_pretty(&doc)?;
            s.push('\n');
            s
        }
        LinearFormat::Matlab => {
            let l = linearizer_for(model.ir())?;
            let v = model.values();
            let defaults = codegen::emit::Defaults {
                params: &v.params,
                inputs: &v.inputs,
                state: &v.initial,
                time: args.time,
            };
            codegen::emit::emit_matlab(l.jacobians(), &defaults, &source)?
        }
        LinearFormat::Markdown => {
            let l = linearizer_for(model.ir())?;
            codegen::emit::emit_linear_markdown(l.jacobians(), &source)
        }
    };
    write_output(&out, &text)
}
