//! `kanesim check MODEL.mdl [--set NAME=VALUE]… [--json]`: parse, validate, summarise.

use std::path::PathBuf;

use clap::Args;

use crate::cli::CliError;

/// Arguments of `kanesim check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The model file (.mdl).
    pub model: PathBuf,
    /// Override a parameter, input, or initial coordinate/speed: NAME=VALUE (SI units);
    /// repeatable. The model is checked, and summarised, with these values.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Print the checked model IR as JSON instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// Runs `kanesim check`.
pub fn run(args: &CheckArgs) -> Result<(), CliError> {
    let (_, model) = super::common::model_with_sets(&args.model, &args.set)?;
    let text = if args.json {
        let mut s = serde_json::to_string_pretty(&model)?;
        s.push('\n');
        s
    } else {
        modeldsl::summary(&model)
    };
    super::write_output(&crate::io::Output::stdout(), &text)
}
