//! `kanesim equations MODEL.mdl [--format markdown|rust]`: the derived equations.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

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
    /// The output format.
    #[arg(long, value_enum, default_value_t = Format::Markdown)]
    pub format: Format,
    /// Write to this file (atomically) instead of stdout (`-`: stdout).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Runs `kanesim equations`.
pub fn run(args: &EquationsArgs) -> Result<(), String> {
    let out = super::check_out(args.out.as_deref(), &[&args.model])?;
    let text = std::fs::read_to_string(&args.model)
        .map_err(|e| format!("error: cannot read {}: {e}", args.model.display()))?;
    let shown = args.model.display().to_string();
    let g = codegen::generate(&text, &shown).map_err(|e| e.to_string())?;
    let body = match args.format {
        Format::Markdown => g.markdown,
        Format::Rust => g.rust,
    };
    super::write_output(&out, &body)
}
