//! The kanesim model language: text → tokens → AST (with spans) → checked model IR.
//!
//! [`compile`] turns the text of a `.mdl` file into an [`ir::Model`] or a set of
//! [`Diagnostics`] that render like rustc's; [`load`] does the same for a file on disk, and
//! [`summary`] prints what `kanesim check` shows.
#![warn(missing_docs)]

mod ast;
mod bodies;
mod coords;
mod diag;
mod eval;
mod forces;
mod func;
pub mod ir;
mod lexer;
mod lower;
mod parser;
mod resolve;
mod signals;
mod summary;
mod tree;
pub mod units;

pub use diag::{Diagnostic, Diagnostics, Span};
pub use eval::eval as eval_expr;
pub use ir::*;
pub use lexer::is_hazardous;
pub use summary::{expr_to_string, summary};

/// Parses, checks and lowers the text of one model. `file_name` is used in diagnostics.
pub fn compile(source: &str, file_name: &str) -> Result<ir::Model, Diagnostics> {
    compile_with_params(source, file_name, &[])
}

/// Like [`compile`], with the parameters named in `overrides` set to the given values (SI),
/// as a command line's `--set` does: every check of the model (masses, inertias, finite
/// values, …) runs at those values, and a problem points at the line it concerns. Names
/// that are not parameters are ignored here.
pub fn compile_with_params(
    source: &str,
    file_name: &str,
    overrides: &[(String, f64)],
) -> Result<ir::Model, Diagnostics> {
    let overrides: std::collections::HashMap<String, f64> = overrides.iter().cloned().collect();
    // A UTF-8 byte-order mark (some editors write one) is not part of the text.
    let source = source.strip_prefix('\u{feff}').unwrap_or(source);
    let (tokens, mut errs) = lexer::lex(source);
    let (file, parse_errs) = parser::parse(&tokens);
    // A syntax error on a line that already has a lexical error is most likely its echo
    // (the bad character or literal was dropped): keep only the lexical one.
    let bad_lines: Vec<usize> = errs
        .iter()
        .map(|d| diag::line_col(source, d.span.start).0)
        .collect();
    errs.extend(
        parse_errs
            .into_iter()
            .filter(|d| !bad_lines.contains(&diag::line_col(source, d.span.start).0)),
    );
    // Semantic errors are only meaningful on a file that parsed; still, report them
    // when parsing succeeded so that one run lists every problem.
    if errs.is_empty() {
        match lower::lower_with(&file, &overrides) {
            Ok(m) => return Ok(m),
            Err(e) => errs = e,
        }
    }
    errs.sort_by_key(|d| d.span.start);
    Err(Diagnostics::new(file_name, source, errs))
}

/// Reads and compiles a model file. A file that cannot be read is a diagnostic too.
pub fn load(path: &std::path::Path) -> Result<ir::Model, Diagnostics> {
    let name = path.display().to_string();
    match std::fs::read_to_string(path) {
        Ok(src) => compile(&src, &name),
        Err(e) => Err(Diagnostics::new(
            &name,
            "",
            vec![
                Diagnostic::new(format!("cannot read `{name}`: {e}"), Span::new(0, 0))
                    .label("while opening this file")
                    .help("check the path and the file's permissions"),
            ],
        )),
    }
}

/// The value of every unit the language knows, for documentation and tools.
pub fn unit_factor(unit: &str) -> Option<f64> {
    units::factor(unit).ok()
}
