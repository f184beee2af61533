//! `kanesim simulate MODEL.mdl --t-end T [--dt-out H] [--method …] [--rtol R] [--atol A]
//! [--dt H] [--input NAME=FILE.csv]… [--interp cubic|linear] [--out FILE.csv]`: integrate
//! from the initial state; the CSV of the samples streams to the output as they come.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;

use super::{ModelArgs, check_out, open_model, positive, within_cap};
use crate::cli::CliError;
use crate::integrate::{Method, Options};
use crate::signal::{Binding, Interp, Series, Target};
use crate::simulate::{CsvSamples, SimOptions, sample_columns, simulate_streaming};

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
    #[arg(long, default_value = "dop853")]
    pub method: Method,
    /// Relative tolerance (adaptive methods).
    #[arg(long, default_value_t = Options::default().rtol)]
    pub rtol: f64,
    /// Absolute tolerance (adaptive methods).
    #[arg(long, default_value_t = Options::default().atol)]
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
    /// Write the CSV here instead of stdout (`-`: stdout): a file is replaced only by a
    /// complete result; after a failure the samples before it go to NAME.partial.EXT.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Largest number of integrator steps (accepted plus rejected) of the run.
    #[arg(long, default_value_t = Options::default().max_steps)]
    pub max_steps: u64,
    /// Largest number of output samples (--t-end / --dt-out + 1) of the run.
    #[arg(long, default_value_t = MAX_SAMPLES)]
    pub max_samples: u64,
}

/// The default of `--max-samples`: ten million rows (about 2 GB of CSV for a model of 10
/// columns), well beyond any plot or spectrum of the studies.
pub const MAX_SAMPLES: u64 = 10_000_000;

/// Runs `kanesim simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    let opts = sim_options(args)?;
    let mut inputs: Vec<&Path> = vec![&args.model.model];
    inputs.extend(
        args.inputs
            .iter()
            .filter_map(|s| s.split_once('='))
            .map(|(_, f)| Path::new(f.trim())),
    );
    let out = check_out(args.out.as_deref(), &inputs)?;
    let mut model = open_model(&args.model)?;
    let opts = bind_inputs(model.ir(), args, opts)?;
    let started = std::time::Instant::now();
    let mut csv =
        CsvSamples::new(out.open()?, &sample_columns(&*model)).map_err(|e| out.write_error(e))?;
    let result = simulate_streaming(model.as_mut(), &opts, &mut csv);
    let rows = csv.rows();
    let sink = csv.finish().map_err(|e| out.write_error(e))?;
    match result {
        Ok(stats) => {
            crate::note!(
                "kanesim: {rows} samples, {stats} in {:.3} s",
                started.elapsed().as_secs_f64()
            );
            Ok(sink.commit()?)
        }
        Err(e) => {
            // Keep what was computed up to the failure (never over a good file), then
            // report it and where the samples went.
            let kept = match sink.keep_partial()? {
                Some(partial) => format!(
                    "; the {rows} samples before it are in {} ({} left as it was)",
                    partial.display(),
                    out.shown().display()
                ),
                None => format!("; the {rows} samples before it were written"),
            };
            if e.stats.steps + e.stats.rejected >= opts.integrator.max_steps {
                return Err(CliError::Failed(format!(
                    "integration stopped at t = {}: the step limit was reached (raise --max-steps, now {}, or loosen --rtol/--atol){kept}",
                    e.t, opts.integrator.max_steps
                )));
            }
            Err(CliError::Failed(format!("{e}{kept}")))
        }
    }
}

/// The simulation options of the command line, every number checked by name.
fn sim_options(args: &SimulateArgs) -> Result<SimOptions, CliError> {
    let t_end = positive("--t-end", args.t_end)?;
    let dt_out = positive("--dt-out", args.dt_out)?;
    let rtol = positive("--rtol", args.rtol)?;
    let atol = positive("--atol", args.atol)?;
    let dt = args.dt.map(|dt| positive("--dt", dt)).transpose()?;
    if args.method == Method::Rk4 && dt.is_none() {
        return Err("--method rk4 needs a fixed step: --dt H".into());
    }
    if args.max_steps == 0 {
        return Err(CliError::out_of_range("--max-steps", "at least 1", 0));
    }
    within_cap(
        "the number of samples (--t-end / --dt-out + 1)",
        (t_end / dt_out - 1e-9).ceil() + 1.0,
        args.max_samples,
        "raise --max-samples, or a larger --dt-out",
    )?;
    if let Some(dt) = dt
        && args.method == Method::Rk4
    {
        within_cap(
            "the number of rk4 steps (--t-end / --dt)",
            (t_end / dt).ceil(),
            args.max_steps,
            "raise --max-steps, or a larger --dt",
        )?;
    }
    Ok(SimOptions {
        t0: 0.0,
        t_end,
        dt_out,
        integrator: Options {
            method: args.method,
            rtol,
            atol,
            dt,
            max_steps: args.max_steps,
            end_sample: true,
            ..Options::default()
        },
        progress: true,
        signals: Vec::new(),
        input_series: Vec::new(),
    })
}

/// `opts` with the `--input` series bound to the model's signals and inputs.
fn bind_inputs(
    model: &modeldsl::Model,
    args: &SimulateArgs,
    mut opts: SimOptions,
) -> Result<SimOptions, CliError> {
    let mut seen: Vec<&str> = Vec::new();
    for spec in &args.inputs {
        let (name, binding) = input_binding(model, spec, args.interp, args.t_end)?;
        if seen.contains(&name) {
            return Err(CliError::Failed(format!(
                "`--input {spec}`: `{name}` is already bound by an earlier --input"
            )));
        }
        seen.push(name);
        let set_too = args
            .model
            .set
            .iter()
            .find(|s| s.split_once('=').is_some_and(|(n, _)| n.trim() == name));
        if let Some(set) = set_too {
            return Err(CliError::Failed(format!(
                "`--set {set}` has no effect: `--input {spec}` binds `{name}` to a series; \
                 give one or the other"
            )));
        }
        match binding {
            Binding::Signal(b) => opts.signals.push(b),
            Binding::Input(b) => opts.input_series.push(b),
        }
    }
    Ok(opts)
}

/// Reads `--input NAME=FILE.csv` into a binding of `model`'s signal or input `NAME`,
/// whose series must cover the simulated span `[0, t_end]`.
fn input_binding<'s>(
    model: &modeldsl::Model,
    spec: &'s str,
    interp: Interp,
    t_end: f64,
) -> Result<(&'s str, Binding), CliError> {
    let fail = |why: String| format!("`--input {spec}`: {why}");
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
