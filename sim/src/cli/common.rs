//! Options and helpers shared by the subcommands that take a model.

use std::path::{Path, PathBuf};

use clap::Args;

use crate::cli::CliError;
use crate::io::Output;
use crate::model::{EngineChoice, Model, load};

/// The model file, parameter overrides and engine choice.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// The model file (.mdl).
    pub model: PathBuf,
    /// Override a parameter, input, or initial coordinate/speed: NAME=VALUE (SI units); repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Which engine evaluates the model.
    #[arg(long, value_enum, default_value_t = EngineChoice::Auto)]
    pub engine: EngineChoice,
}

/// Loads the model with the overrides applied, saying on stderr which engine runs.
pub fn open_model(args: &ModelArgs) -> Result<Box<dyn Model>, CliError> {
    let mut model = load(&args.model, args.engine)?;
    let ir = model.ir().clone();
    for s in &args.set {
        model.values_mut().set_str(&ir, s)?;
    }
    check_overrides(args, &ir)?;
    if !args.set.is_empty() {
        crate::model::project_initial(model.as_mut()).map_err(|source| {
            crate::model::LoadError::Constraints {
                file: args.model.display().to_string(),
                source,
            }
        })?;
    }
    crate::note!(
        "kanesim: {} engine for {}",
        model.engine(),
        args.model.display()
    );
    Ok(model)
}

/// Runs the model's own checks (masses, inertias, …) at the parameter values set with
/// `--set`, so that a value the model file could not have is refused with the line it
/// breaks.
pub(super) fn check_overrides(args: &ModelArgs, ir: &modeldsl::Model) -> Result<(), CliError> {
    let overrides: Vec<(String, f64)> = args
        .set
        .iter()
        .filter_map(|s| s.split_once('='))
        .filter(|(n, _)| ir.param_index(n.trim()).is_some())
        .filter_map(|(n, v)| Some((n.trim().to_string(), v.trim().parse().ok()?)))
        .collect();
    if overrides.is_empty() {
        return Ok(());
    }
    let source = modeldsl::read_model_text(&args.model).map_err(|source| CliError::Read {
        path: args.model.clone(),
        source,
    })?;
    let shown = args.model.display().to_string();
    let sets: Vec<String> = overrides
        .iter()
        .map(|(n, v)| format!("--set {n}={v}"))
        .collect();
    modeldsl::compile_with_params(&source, &shown, &overrides)
        .map(|_| ())
        .map_err(|source| CliError::InvalidWithSets {
            sets: sets.join(" "),
            source,
        })
}

/// Checks `--out` (`None` or `-`: stdout) before the work starts, against the command's
/// `inputs` (see [`Output::check`]).
pub fn check_out(out: Option<&Path>, inputs: &[&Path]) -> Result<Output, CliError> {
    Ok(Output::check("--out", out, inputs)?)
}

/// Writes the whole of `text` to `out` (a file atomically; stdout, a FIFO or a device
/// directly).
pub fn write_output(out: &Output, text: &str) -> Result<(), CliError> {
    Ok(out.write_all(text.as_bytes())?)
}

/// `value` of `option` when it is a finite number greater than zero; otherwise the
/// error naming both (`--t-end must be > 0, got -1`).
pub fn positive(option: &str, value: f64) -> Result<f64, CliError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(CliError::NotPositive {
            option: option.into(),
            value,
        })
    }
}

/// `value` of `option` when it is a finite number; otherwise the error naming both.
pub fn finite(option: &str, value: f64) -> Result<f64, CliError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(CliError::NotFinite {
            option: option.into(),
            value,
        })
    }
}

/// Refuses a size or count `what` (computed from the user's numbers) above `limit`, with
/// how to raise the limit (`raise`: the option, or what to change).
pub fn within_cap(what: &str, value: f64, limit: u64, raise: &str) -> Result<(), CliError> {
    if value <= limit as f64 {
        Ok(())
    } else {
        Err(CliError::OverLimit {
            what: what.into(),
            value,
            limit,
            raise: raise.into(),
        })
    }
}

/// Prints `text` on stdout; a failed write (a closed pipe, a full device) is an error
/// naming stdout, not a panic.
pub fn print_stdout(text: &str) -> Result<(), CliError> {
    Ok(Output::stdout().write_all(text.as_bytes())?)
}

/// Checks a folder given with `--out` before the work starts: it, or the nearest of its
/// ancestors that exists, must be a folder.
pub fn check_out_dir(out: &Path) -> Result<(), CliError> {
    match out
        .ancestors()
        .find(|a| a.as_os_str().is_empty() || a.exists())
    {
        Some(a) if !a.as_os_str().is_empty() && !a.is_dir() => Err(CliError::OutNotFolder {
            out: out.to_path_buf(),
            blocker: a.to_path_buf(),
        }),
        _ => Ok(()),
    }
}

/// The model file's text and its checked model with the `--set` overrides written into
/// it (parameters, with the derived ones recomputed, inputs, and the initial values of
/// free coordinates and speeds), for the commands that print a model rather than run it.
/// A value the model cannot have is refused with the line it breaks.
pub fn model_with_sets(
    path: &Path,
    sets: &[String],
) -> Result<(String, modeldsl::Model), CliError> {
    let mut ir = modeldsl::load(path)?;
    let source = modeldsl::read_model_text(path).map_err(|source| CliError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    if sets.is_empty() {
        return Ok((source, ir));
    }
    let mut values = crate::model::Values::defaults(&ir);
    for s in sets {
        values.set_str(&ir, s)?;
    }
    let args = ModelArgs {
        model: path.to_path_buf(),
        set: sets.to_vec(),
        engine: EngineChoice::Auto,
    };
    check_overrides(&args, &ir)?;
    values.write_into(&mut ir);
    Ok((source, ir))
}
