//! The kanesim model language: text → tokens → AST (with spans) → checked model IR.
//!
//! [`compile`] turns the text of a `.mdl` file into an [`ir::Model`] or a set of
//! [`Diagnostics`] that render like rustc's; [`load`] does the same for a file on disk, and
//! [`summary`] prints what `kanesim check` shows.
#![warn(missing_docs)]

mod ast;
mod diag;
mod eval;
mod func;
pub mod ir;
mod lexer;
mod lower;
mod parser;
mod summary;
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
    let lines = diag::LineIndex::new(source);
    let bad_lines: std::collections::HashSet<usize> = errs
        .iter()
        .map(|d| lines.line_col(source, d.span.start).0)
        .collect();
    errs.extend(
        parse_errs
            .into_iter()
            .filter(|d| !bad_lines.contains(&lines.line_col(source, d.span.start).0)),
    );
    errs.extend(too_many_bodies(&file));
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

/// The most bodies a model may have. Kane's method on a chain of n bodies builds
/// expressions that grow as n³ (a chain of 100 bodies took 2.2 GB and a minute to derive
/// on a loaded 2-core machine), so a model beyond this is refused at its first body past
/// the limit rather than left to exhaust the machine.
pub const MAX_BODIES: usize = 100;

/// A diagnostic at the first body past [`MAX_BODIES`], if any.
fn too_many_bodies(file: &ast::File) -> Option<Diagnostic> {
    let body = file
        .stmts
        .iter()
        .filter_map(|s| match s {
            ast::Stmt::Body(b) => Some(b),
            _ => None,
        })
        .nth(MAX_BODIES)?;
    Some(
        Diagnostic::new(
            format!("more than {MAX_BODIES} bodies"),
            body.name.span,
        )
        .label("this body is one too many")
        .help("the derivation grows as the cube of a chain's length; split the model or lump bodies together"),
    )
}

/// The largest model file read (16 MiB; the largest model in `models/` is some tens of
/// kilobytes): a device or an endless pipe given as a model is refused there.
pub const MAX_MODEL_BYTES: u64 = 16 << 20;

/// Reads a model file's text, at most [`MAX_MODEL_BYTES`] (a regular file larger than
/// that is refused before it is read). The error says what went wrong, without the path.
pub fn read_model_text(path: &std::path::Path) -> std::io::Result<String> {
    use std::io::Read;
    let file = std::fs::File::open(path)?;
    let too_large = || {
        std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            format!(
                "larger than the {} MiB a model file may be",
                MAX_MODEL_BYTES >> 20
            ),
        )
    };
    if file.metadata()?.len() > MAX_MODEL_BYTES {
        return Err(too_large());
    }
    let mut text = String::new();
    file.take(MAX_MODEL_BYTES + 1).read_to_string(&mut text)?;
    if text.len() as u64 > MAX_MODEL_BYTES {
        return Err(too_large());
    }
    Ok(text)
}

/// Reads and compiles a model file. A file that cannot be read is a diagnostic too.
pub fn load(path: &std::path::Path) -> Result<ir::Model, Diagnostics> {
    let name = path.display().to_string();
    match read_model_text(path) {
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
