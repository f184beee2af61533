//! `kanesim equations MODEL.mdl [--set NAME=VALUE]… [--format markdown|rust]`: the derived equations.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::cli::CliError;

/// Output formats of `kanesim equations`.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Format {
    /// A Markdown document with LaTeX math.
    Markdown,
    /// The generated Rust module.
    Rust,
}

/// Arguments of `kanesim equations`.
#[derive(Debug, Args)]
pub struct EquationsArgs {
    /// The model file (.mdl).
    pub model: PathBuf,
    /// Override a parameter, input, or initial coordinate/speed: NAME=VALUE (SI units);
    /// repeatable. The equations are printed with these values.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// The output format.
    #[arg(long, value_enum, default_value_t = Format::Markdown)]
    pub format: Format,
    /// Write to this file (atomically) instead of stdout (`-`: stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `kanesim equations`.
pub fn run(args: &EquationsArgs) -> Result<(), CliError> {
    let out = super::check_out(args.out.as_deref(), &[&args.model])?;
    let (text, model) = super::common::model_with_sets(&args.model, &args.set)?;
    let shown = args.model.display().to_string();
    let hash = model_registry::source_hash(&text);
    let which = match args.format {
        Format::Markdown => codegen::Document::Markdown,
        Format::Rust => codegen::Document::Rust,
    };
    let body = codegen::generate_document(&model, hash, &shown, which)?;
    super::write_output(&out, &body)
}
