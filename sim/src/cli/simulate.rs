//! `kanesim simulate MODEL.mdl --t-end T [--dt-out H] [--method …] [--rtol R] [--atol A]
//! [--dt H] [--input NAME=FILE.csv]… [--interp cubic|linear] [--out FILE.csv]`: integrate
//! from the initial state, CSV of the samples.

use std::path::PathBuf;
use std::sync::Arc;

use clap::Args;

use super::{ModelArgs, open_model, write_output};
use crate::integrate::{Method, Options};
use crate::signal::{Binding, Interp, Series, Target};
use crate::simulate::{SimOptions, simulate};

/// Arguments of `kanesim simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// Model, overrides and engine.
    #[command(flatten)]
    pub model: ModelArgs,
    /// End time (s).
    #[arg(long)]
    pub t_end: f64,
    /// Sample interval of the output (s).
    #[arg(long, default_value_t = 0.01)]
    pub dt_out: f64,
    /// Integration method: dopri5, dop853 or rk4.
    #[arg(long, default_value = "dopri5")]
    pub method: Method,
    /// Relative tolerance (adaptive methods).
    #[arg(long, default_value_t = 1e-8)]
    pub rtol: f64,
    /// Absolute tolerance (adaptive methods).
    #[arg(long, default_value_t = 1e-10)]
    pub atol: f64,
    /// Fixed step for rk4 (s); the initial step for the adaptive methods.
    #[arg(long)]
    pub dt: Option<f64>,
    /// Drive a signal (or an ordinary input) with a recorded series: NAME=FILE.csv, where
    /// FILE.csv has a `t` column (s) and a column named NAME (SI units) covering
    /// [0, --t-end]; a signal's rate and acceleration come from the interpolant.
    /// Repeatable.
    #[arg(long = "input", value_name = "NAME=FILE.csv")]
    pub inputs: Vec<String>,
    /// Interpolation of the --input series: cubic (not-a-knot spline, C²) or linear.
    #[arg(long, default_value = "cubic", value_name = "cubic|linear")]
    pub interp: Interp,
    /// Write the CSV here (atomically) instead of stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `kanesim simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), String> {
    let mut model = open_model(&args.model)?;
    if args.method == Method::Rk4 && args.dt.is_none() {
        return Err("error: --method rk4 needs a fixed step: --dt H".into());
    }
    let mut opts = SimOptions {
        t0: 0.0,
        t_end: args.t_end,
        dt_out: args.dt_out,
        integrator: Options {
            method: args.method,
            rtol: args.rtol,
            atol: args.atol,
            dt: args.dt,
            ..Options::default()
        },
        progress: true,
        signals: Vec::new(),
        input_series: Vec::new(),
    };
    let mut seen: Vec<&str> = Vec::new();
    for spec in &args.inputs {
        let (name, binding) = input_binding(model.ir(), spec, args.interp, args.t_end)?;
        if seen.contains(&name) {
            return Err(format!(
                "error: `--input {spec}`: `{name}` is already bound by an earlier --input"
            ));
        }
        seen.push(name);
        match binding {
            Binding::Signal(b) => opts.signals.push(b),
            Binding::Input(b) => opts.input_series.push(b),
        }
    }
    let started = std::time::Instant::now();
    match simulate(model.as_mut(), &opts) {
        Ok(traj) => {
            eprintln!(
                "kanesim: {} samples, {} in {:.3} s",
                traj.t.len(),
                traj.stats,
                started.elapsed().as_secs_f64()
            );
            write_output(args.out.as_deref(), &traj.to_csv())
        }
        Err(e) => {
            // Keep what was computed up to the failure, then report it.
            write_output(args.out.as_deref(), &e.partial.to_csv())?;
            Err(format!("error: {}", e.error))
        }
    }
}

/// Reads `--input NAME=FILE.csv` into a binding of `model`'s signal or input `NAME`,
/// whose series must cover the simulated span `[0, t_end]`.
fn input_binding<'s>(
    model: &modeldsl::Model,
    spec: &'s str,
    interp: Interp,
    t_end: f64,
) -> Result<(&'s str, Binding), String> {
    let fail = |why: String| format!("error: `--input {spec}`: {why}");
    let (name, file) = spec
        .split_once('=')
        .map(|(n, f)| (n.trim(), f.trim()))
        .filter(|(n, f)| !n.is_empty() && !f.is_empty())
        .ok_or_else(|| fail("expected NAME=FILE.csv".to_string()))?;
    let target = Target::resolve(model, name).map_err(|e| fail(e.to_string()))?;
    let series = Series::from_csv(file, name)
        .map_err(|e| fail(e.to_string()))?
        .with_interp(interp);
    for t in [0.0, t_end] {
        series
            .eval(t)
            .map_err(|e| fail(format!("{e}, but the simulation runs over [0, {t_end}] s")))?;
    }
    Ok((name, target.with(Arc::new(series))))
}
