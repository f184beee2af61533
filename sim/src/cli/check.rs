//! `kanesim check MODEL.mdl [--json]`: parse, validate, summarise.

use std::path::PathBuf;

use clap::Args;

/// Arguments of `kanesim check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The model file (.mdl).
    pub model: PathBuf,
    /// Print the checked model IR as JSON instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// Runs `kanesim check`.
pub fn run(args: &CheckArgs) -> Result<(), String> {
    let model = modeldsl::load(&args.model).map_err(|d| d.render(false))?;
    let text = if args.json {
        let mut s = serde_json::to_string_pretty(&model).map_err(super::user_error)?;
        s.push('\n');
        s
    } else {
        modeldsl::summary(&model)
    };
    super::write_output(&crate::io::Output::stdout(), &text)
}
