//! Why an emitter failed: [`EmitError`], one variant per check of the printers and
//! emitters.

/// Why a document or a source file could not be emitted. Each variant carries the names
/// or values it reports.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum EmitError {
    /// A model name that is not a Rust identifier.
    #[error("`{name}` is not a valid identifier")]
    InvalidIdentifier {
        /// The name.
        name: String,
    },
    /// A model name that is not a MATLAB identifier.
    #[error("`{name}` is not a valid MATLAB identifier")]
    InvalidMatlabIdentifier {
        /// The name.
        name: String,
    },
    /// A model name ending in `_dot` that takes a speed derivative's MATLAB name.
    #[error("a model name ends in `_dot` and clashes with a speed derivative")]
    SpeedDotClash,
    /// The source hash could not be written as a literal.
    #[error("cannot format the source hash")]
    SourceHash,
    /// The generated module's tokens are not a Rust file.
    #[error("emitted code does not parse: {message}")]
    CodeDoesNotParse {
        /// The parser's message.
        message: String,
    },
    /// The registry's tokens are not a Rust file.
    #[error("registry does not parse: {message}")]
    RegistryDoesNotParse {
        /// The parser's message.
        message: String,
    },
    /// The linear model's defaults have other sizes than its model.
    #[error("emit_matlab: the defaults do not match the model's sizes")]
    DefaultsSizes,
    /// The FMU's start values have other sizes than its model.
    #[error("the FMU's start values do not match model `{model}`")]
    StartSizes {
        /// The model's name.
        model: String,
    },
    /// A model name that cannot be an FMU's `modelIdentifier`.
    #[error("model name `{name}` cannot name an FMU (letters, digits and `_` only)")]
    FmuIdentifier {
        /// The model's name.
        name: String,
    },
    /// A parameter marked calculated in the FMU without an expression to calculate it.
    #[error("parameter `{param}` is marked calculated but has no expression")]
    CalculatedWithoutExpression {
        /// The parameter's name.
        param: String,
    },
    /// A parameter expression that uses time, an input or the state.
    #[error("a calculated parameter depends on time, an input or the state")]
    NotAParameterExpression,
    /// A function called with a number of arguments it does not take.
    #[error("`{function}` with {args} arguments")]
    Arity {
        /// The function's name.
        function: &'static str,
        /// The number of arguments given.
        args: usize,
    },
}
