//! One call per model file, for `generated/build.rs` and the CLI: text → checked model →
//! equations → their intermediates → Rust source and Markdown document.

use crate::emit::{EmitError, Intermediates, RustOptions, emit_markdown, emit_rust, source_hash};
use crate::kane::{DeriveError, Equations, derive};

/// What codegen makes of one model file.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The derived equations.
    pub equations: Equations,
    /// The stand-alone Rust module.
    pub rust: String,
    /// The Markdown equations document.
    pub markdown: String,
    /// FNV-1a 64-bit hash of the model text.
    pub source_hash: u64,
}

/// Why codegen failed on a model file.
#[derive(Debug, thiserror::Error)]
pub enum GenerateError {
    /// The model text did not parse or check; the diagnostics name file, line and column.
    #[error("{0}")]
    Model(modeldsl::Diagnostics),
    /// The equations of the model in `file` could not be derived.
    #[error("{file}: {error}")]
    Derive {
        /// The model file's name as given.
        file: String,
        /// Why.
        error: DeriveError,
    },
    /// The derived equations could not be emitted.
    #[error(transparent)]
    Emit(EmitError),
}

/// Compiles, derives and emits the model in `source`; `file_name` is used in
/// diagnostics and in the generated code's header.
pub fn generate(source: &str, file_name: &str) -> Result<Generated, GenerateError> {
    let model = modeldsl::compile(source, file_name).map_err(GenerateError::Model)?;
    generate_model(&model, source_hash(source), file_name)
}

/// Derives and emits an already checked model (for instance one whose parameter values
/// were changed from the file's); `hash` is the source hash recorded in the generated
/// code's header, `file_name` the file it is said to come from.
pub fn generate_model(
    model: &modeldsl::Model,
    hash: u64,
    file_name: &str,
) -> Result<Generated, GenerateError> {
    let (equations, intermediates) = derived(model, file_name)?;
    let rust = rust(&equations, &intermediates, hash, file_name)?;
    let markdown = emit_markdown(&equations, &intermediates, file_name);
    Ok(Generated {
        equations,
        rust,
        markdown,
        source_hash: hash,
    })
}

/// One of the documents [`generate_model`] makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Document {
    /// The stand-alone Rust module.
    Rust,
    /// The Markdown equations document.
    Markdown,
}

/// The one document `which` of an already checked model, as [`generate_model`] makes it
/// (without the cost of the other).
pub fn generate_document(
    model: &modeldsl::Model,
    hash: u64,
    file_name: &str,
    which: Document,
) -> Result<String, GenerateError> {
    let (equations, intermediates) = derived(model, file_name)?;
    match which {
        Document::Rust => rust(&equations, &intermediates, hash, file_name),
        Document::Markdown => Ok(emit_markdown(&equations, &intermediates, file_name)),
    }
}

/// The equations of `model` (from `file_name`) and their intermediates.
fn derived(
    model: &modeldsl::Model,
    file_name: &str,
) -> Result<(Equations, Intermediates), GenerateError> {
    let equations = derive(model).map_err(|error| GenerateError::Derive {
        file: file_name.to_string(),
        error,
    })?;
    let intermediates = Intermediates::of(&equations);
    Ok((equations, intermediates))
}

/// The Rust module of `equations`.
fn rust(
    equations: &Equations,
    intermediates: &Intermediates,
    hash: u64,
    file_name: &str,
) -> Result<String, GenerateError> {
    let options = RustOptions {
        source_file: file_name.to_string(),
        source_hash: hash,
    };
    emit_rust(equations, intermediates, &options).map_err(GenerateError::Emit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_document_is_the_one_of_both() {
        let src = include_str!("../../models/double_pendulum.mdl");
        let model = modeldsl::compile(src, "double_pendulum.mdl").unwrap();
        let both = generate_model(&model, 7, "double_pendulum.mdl").unwrap();
        let one = |which| generate_document(&model, 7, "double_pendulum.mdl", which).unwrap();
        assert_eq!(one(Document::Rust), both.rust);
        assert_eq!(one(Document::Markdown), both.markdown);
    }
}
