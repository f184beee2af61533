//! `kanesim equilibrium MODEL.mdl [--set …] [--free COORD…] [--time T] [--json] [--out F]`:
//! an operating point where `x' = 0`, by Newton's method with the symbolic Jacobian.

use std::fmt::Write;
use std::path::PathBuf;

use clap::Args;

use super::operating::point_json;
use super::{ModelArgs, open_model, write_output};
use crate::cli::CliError;
use crate::linear::{EQUILIBRIUM_TOL, EquilibriumOptions, equilibrium};

/// Arguments of `kanesim equilibrium`.
#[derive(Debug, Args)]
pub struct EquilibriumArgs {
    /// Model, overrides (parameters, inputs, and the starting state) and engine.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The free coordinates that may move (default: all); the others stay at their
    /// initial values, held by whatever holds them.
    #[arg(long, value_name = "COORD", num_args = 1..)]
    pub free: Vec<String>,
    /// The time at which the equations are evaluated (s).
    #[arg(long, default_value_t = 0.0)]
    pub time: f64,
    /// The largest |x'_i| accepted.
    #[arg(long, default_value_t = EQUILIBRIUM_TOL)]
    pub tol: f64,
    /// The largest number of Newton steps.
    #[arg(long, default_value_t = 50)]
    pub max_iter: usize,
    /// JSON (the file `--at FILE.json` of linearize, modes and campbell reads) instead of
    /// a table.
    #[arg(long)]
    pub json: bool,
    /// Write to this file (atomically) instead of stdout (`-`: stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `kanesim equilibrium`.
pub fn run(args: &EquilibriumArgs) -> Result<(), CliError> {
    let out = super::check_out(args.out.as_deref(), &[&args.model.model])?;
    super::finite("--time", args.time)?;
    super::positive("--tol", args.tol)?;
    let mut model = open_model(&args.model)?;
    let moving = if args.free.is_empty() {
        None
    } else {
        let idx = crate::linear::moving_coordinates(&*model, &args.free)
            .map_err(|e| format!("--free {e}"))?;
        Some(idx)
    };
    let opts = EquilibriumOptions {
        time: args.time,
        moving,
        tol: args.tol,
        max_iter: args.max_iter,
    };
    let e = equilibrium(&mut *model, &opts)?;
    let text = if args.json {
        let mut s = serde_json::to_string_pretty(&point_json(&*model, &e, &opts))?;
        s.push('\n');
        s
    } else {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "equilibrium of {} at t = {} ({} Newton steps, largest |x'| = {:.3e})",
            model.ir().name,
            args.time,
            e.iterations,
            e.residual
        );
        let names = crate::linear::state_names(&*model);
        let width = names.iter().map(String::len).max().unwrap_or(0);
        let n = model.n_speeds();
        for (k, (name, v)) in names.iter().zip(&e.state).enumerate() {
            let held = match &opts.moving {
                Some(m) if k < n && !m.contains(&k) => "  (held)",
                _ => "",
            };
            let _ = writeln!(s, "  {name:<width$}  {}{held}", number(*v));
        }
        s
    };
    write_output(&out, &text)
}

/// A number in its shortest round-trip form, with an exponent when it is tiny or huge.
fn number(v: f64) -> String {
    if v != 0.0 && !(1e-4..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}
