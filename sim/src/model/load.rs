//! Loading a model file into an engine: the generated one when the file's text is the
//! one compiled into the binary, the interpreted one otherwise (or as forced).

use std::path::{Path, PathBuf};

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
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The model file.
        path: PathBuf,
        /// The failure.
        #[source]
        source: std::io::Error,
    },
    /// The model has errors (rendered diagnostics with file, line and column).
    #[error(transparent)]
    Model(#[from] modeldsl::Diagnostics),
    /// The equations could not be derived.
    #[error("{file}: {source}")]
    Derive {
        /// The model file, as shown.
        file: String,
        /// Why the derivation failed.
        #[source]
        source: codegen::DeriveError,
    },
    /// The generated engine was asked for but this model text is not compiled in.
    #[error(
        "{file} is not compiled into this program (no compiled model has its text); add it to \
         models/ and rebuild, or use --engine interpreted"
    )]
    NotCompiled {
        /// The model file, as shown.
        file: String,
    },
    /// The interpreter's tapes could not be compiled.
    #[error(transparent)]
    Tapes(#[from] codegen::tape::TapeError),
    /// The initial state could not be put on the speed constraints.
    #[error("{file}: {source}")]
    Constraints {
        /// The model file, as shown.
        file: String,
        /// Why.
        #[source]
        source: super::ProjectError,
    },
}

/// From this many bodies on, deriving a model's equations at run time is announced on
/// stderr with its duration (a chain of 20 bodies takes about a second).
pub const LONG_DERIVATION_BODIES: usize = 20;

/// Loads the model file at `path` with the chosen engine.
pub fn load(path: &Path, choice: EngineChoice) -> Result<Box<dyn Model>, LoadError> {
    let text = modeldsl::read_model_text(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    load_source(&text, &path.display().to_string(), choice)
}

/// Loads a model from its text; `file_name` is used in diagnostics. The initial state is
/// put on the speed constraints (see [`super::project_initial`]).
pub fn load_source(
    text: &str,
    file_name: &str,
    choice: EngineChoice,
) -> Result<Box<dyn Model>, LoadError> {
    let mut model = load_engine(text, file_name, choice)?;
    super::project_initial(model.as_mut()).map_err(|source| LoadError::Constraints {
        file: file_name.to_string(),
        source,
    })?;
    Ok(model)
}

/// The model of `text` in the chosen engine, its initial state as the file gives it.
fn load_engine(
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
        (EngineChoice::Generated, None) => Err(LoadError::NotCompiled {
            file: file_name.to_string(),
        }),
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
            let eq = codegen::derive(&ir).map_err(|source| LoadError::Derive {
                file: file_name.to_string(),
                source,
            })?;
            if long {
                crate::note!(
                    "kanesim: derived in {:.1} s ({} expression nodes)",
                    started.elapsed().as_secs_f64(),
                    eq.pool.len()
                );
            }
            Ok(Box::new(InterpretedModel::new(eq)?))
        }
    }
}
