//! The two engines behind one type that can leave the GIL: a model's text compiled and
//! handed to the generated code (when the text is a compiled-in model's) or to the
//! interpreter, exactly as `sim::model::load_source` chooses (which returns a `Box<dyn
//! Model>`, not `Send`).

use sim::model::{EngineKind, GeneratedModel, InterpretedModel, Model, find_compiled};

/// Which engine the caller asked for (`engine=` of `load` and `Model.from_text`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Choice {
    /// Generated code when the text is compiled in, else the interpreter.
    Auto,
    /// Generated code; an error when the text is not compiled in.
    Generated,
    /// Always the interpreter.
    Interpreted,
}

impl Choice {
    /// Parses `auto`, `generated` or `interpreted`.
    pub fn parse(s: &str) -> Result<Choice, String> {
        match s {
            "auto" => Ok(Choice::Auto),
            "generated" => Ok(Choice::Generated),
            "interpreted" => Ok(Choice::Interpreted),
            other => Err(format!(
                "engine must be 'auto', 'generated' or 'interpreted', got {other:?}"
            )),
        }
    }
}

/// A loaded model in one of the two engines.
#[derive(Debug)]
pub enum Engine {
    /// The code generated at build time.
    Generated(Box<GeneratedModel>),
    /// The run-time tapes.
    Interpreted(Box<InterpretedModel>),
}

/// Why a model could not be opened.
pub enum OpenError {
    /// The text has errors (positions in the diagnostics).
    Diagnostics(modeldsl::Diagnostics),
    /// Anything else: the equations, or the engine asked for.
    Other(String),
}

impl Engine {
    /// Compiles `text` (named `file` in diagnostics) into the chosen engine.
    pub fn open(text: &str, file: &str, choice: Choice) -> Result<Engine, OpenError> {
        let ir = modeldsl::compile(text, file).map_err(OpenError::Diagnostics)?;
        let compiled = find_compiled(codegen::emit::source_hash(text));
        match (choice, compiled) {
            (Choice::Auto | Choice::Generated, Some(code)) => {
                Ok(Engine::Generated(Box::new(GeneratedModel::new(ir, code))))
            }
            (Choice::Generated, None) => Err(OpenError::Other(format!(
                "{file} is not compiled into this module (no compiled model has its text); \
                 use engine='interpreted' or 'auto'"
            ))),
            _ => {
                let eq =
                    codegen::derive(&ir).map_err(|e| OpenError::Other(format!("{file}: {e}")))?;
                let m = InterpretedModel::new(eq).map_err(|e| OpenError::Other(e.to_string()))?;
                Ok(Engine::Interpreted(Box::new(m)))
            }
        }
    }

    /// The model, whichever engine runs it.
    pub fn model(&self) -> &dyn Model {
        match self {
            Engine::Generated(m) => m.as_ref(),
            Engine::Interpreted(m) => m.as_ref(),
        }
    }

    /// The model, mutably.
    pub fn model_mut(&mut self) -> &mut dyn Model {
        match self {
            Engine::Generated(m) => m.as_mut(),
            Engine::Interpreted(m) => m.as_mut(),
        }
    }

    /// Which engine this is.
    pub fn kind(&self) -> EngineKind {
        self.model().engine()
    }
}
