//! Loading a model file into an engine: the generated one when the file's text is the
//! one compiled into the binary, the interpreted one otherwise (or as forced).

use std::path::Path;

use super::{GeneratedModel, InterpretedModel, Model, find_compiled};

/// Which engine the user asked for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum EngineChoice {
    /// Generated code when the model is compiled in, else the interpreter.
    #[default]
    Auto,
    /// The generated code; an error if this model text is not compiled in.
    Generated,
    /// The run-time interpreter.
    Interpreted,
}

/// Why a model could not be loaded.
#[derive(Debug)]
pub enum LoadError {
    /// The file could not be read.
    Io(String),
    /// The model has errors (rendered diagnostics with file, line and column).
    Model(modeldsl::Diagnostics),
    /// The equations could not be derived, or the requested engine is not available.
    Other(String),
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::Io(s) | LoadError::Other(s) => write!(f, "error: {s}"),
            LoadError::Model(d) => write!(f, "{}", d.render(false)),
        }
    }
}

impl std::error::Error for LoadError {}

/// From this many bodies on, deriving a model's equations at run time is announced on
/// stderr with its duration (a chain of 20 bodies takes about a second).
pub const LONG_DERIVATION_BODIES: usize = 20;

/// Loads the model file at `path` with the chosen engine.
pub fn load(path: &Path, choice: EngineChoice) -> Result<Box<dyn Model>, LoadError> {
    let text = modeldsl::read_model_text(path)
        .map_err(|e| LoadError::Io(format!("cannot read {}: {e}", path.display())))?;
    load_source(&text, &path.display().to_string(), choice)
}

/// Loads a model from its text; `file_name` is used in diagnostics.
pub fn load_source(
    text: &str,
    file_name: &str,
    choice: EngineChoice,
) -> Result<Box<dyn Model>, LoadError> {
    let ir = modeldsl::compile(text, file_name).map_err(LoadError::Model)?;
    let hash = model_registry::source_hash(text);
    let compiled = find_compiled(hash);
    match (choice, compiled) {
        (EngineChoice::Generated | EngineChoice::Auto, Some(code)) => {
            Ok(Box::new(GeneratedModel::new(ir, code)))
        }
        (EngineChoice::Generated, None) => Err(LoadError::Other(format!(
            "{file_name} is not compiled into this program (no compiled model has its text); \
             add it to models/ and rebuild, or use --engine interpreted"
        ))),
        _ => {
            // A large model takes seconds to derive: say so, and how long it took.
            let long = ir.bodies.len() >= LONG_DERIVATION_BODIES;
            if long {
                crate::note!(
                    "kanesim: deriving the equations of {} bodies and {} speeds (Kane's method)…",
                    ir.bodies.len(),
                    ir.speeds.len()
                );
            }
            let started = std::time::Instant::now();
            let eq =
                codegen::derive(&ir).map_err(|e| LoadError::Other(format!("{file_name}: {e}")))?;
            if long {
                crate::note!(
                    "kanesim: derived in {:.1} s ({} expression nodes)",
                    started.elapsed().as_secs_f64(),
                    eq.pool.len()
                );
            }
            Ok(Box::new(
                InterpretedModel::new(eq).map_err(LoadError::Other)?,
            ))
        }
    }
}
