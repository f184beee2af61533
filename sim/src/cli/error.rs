//! The command line's error: the layers' errors wrapped, and the checks of the options.
//! Only [`main`](super::main) renders it, as `error: {message}` (a model's rendered
//! diagnostics carry their own `error:` headings and are printed as they are).

use std::path::PathBuf;

use crate::io::Shortest;

/// Why a `kanesim` command failed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The model file has errors: its rendered diagnostics.
    #[error(transparent)]
    Diagnostics(#[from] modeldsl::Diagnostics),
    /// A model could not be loaded.
    #[error(transparent)]
    Load(#[from] crate::model::LoadError),
    /// A `--set` could not be applied.
    #[error(transparent)]
    Set(#[from] crate::model::SetError),
    /// The model's equations could not be evaluated.
    #[error(transparent)]
    Eval(#[from] crate::model::EvalError),
    /// The equations could not be derived.
    #[error(transparent)]
    Derive(#[from] codegen::DeriveError),
    /// Generated code could not be emitted.
    #[error(transparent)]
    Emit(#[from] codegen::emit::EmitError),
    /// A model could not be derived or emitted in full.
    #[error(transparent)]
    Generate(codegen::GenerateError),
    /// A linear analysis failed.
    #[error(transparent)]
    Linear(#[from] crate::linear::LinearError),
    /// A picture could not be made or written.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// An animation page could not be made.
    #[error(transparent)]
    Animate(#[from] crate::animate::AnimateError),
    /// An output could not be written.
    #[error(transparent)]
    Output(#[from] crate::io::OutputError),
    /// An input file could not be read within its size cap.
    #[error(transparent)]
    ReadText(#[from] crate::io::ReadTextError),
    /// An FMU could not be built.
    #[error(transparent)]
    Fmu(#[from] crate::fmu::FmuError),
    /// A study failed.
    #[error(transparent)]
    Study(#[from] crate::study::StudyError),
    /// An ANFIS command failed.
    #[error(transparent)]
    Anfis(#[from] crate::anfis::AnfisError),
    /// A simulation failed.
    #[error(transparent)]
    Simulation(#[from] Box<crate::simulate::SimError>),
    /// A JSON document could not be made.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// A number option that must be finite and positive.
    #[error("{option} must be a finite number > 0, got {}", Shortest(*value))]
    NotPositive {
        /// The option.
        option: String,
        /// Its value.
        value: f64,
    },
    /// A number option that must be finite.
    #[error("{option} must be a finite number, got {}", Shortest(*value))]
    NotFinite {
        /// The option.
        option: String,
        /// Its value.
        value: f64,
    },
    /// An option whose value is outside what it accepts.
    #[error("{option} must be {expected}, got {value}")]
    OutOfRange {
        /// The option.
        option: String,
        /// What it accepts (`from 2 to 60 per axis`, `at least 1`).
        expected: String,
        /// The value given.
        value: String,
    },
    /// A size or count computed from the options is above its limit.
    #[error("{what} would be {value:.4e}, above the limit of {limit}; {raise}")]
    OverLimit {
        /// What would be too large.
        what: String,
        /// Its value.
        value: f64,
        /// The limit.
        limit: u64,
        /// How to raise or avoid it.
        raise: String,
    },
    /// The folder given with `--out` is under something that is not a folder.
    #[error("--out {}: `{}` exists and is not a folder", out.display(), blocker.display())]
    OutNotFolder {
        /// The folder given.
        out: PathBuf,
        /// Its ancestor that is not a folder.
        blocker: PathBuf,
    },
    /// A file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The failure.
        #[source]
        source: std::io::Error,
    },
    /// The `--set` values break the model's own checks.
    #[error("{sets}: the model is invalid with these values:\n{source}")]
    InvalidWithSets {
        /// The `--set` options, as given.
        sets: String,
        /// The model's diagnostics.
        #[source]
        source: modeldsl::Diagnostics,
    },
    /// An error that belongs to one option (`--at FILE`, `--model`), with its cause.
    #[error("{option}: {source}")]
    Option {
        /// The option and its value as given.
        option: String,
        /// The failure.
        #[source]
        source: Box<CliError>,
    },
    /// A check particular to one command failed; the message says what and where.
    #[error("{0}")]
    Failed(String),
}

impl CliError {
    /// `option` given `value`, which is not what it accepts (`expected`: `at least 1`,
    /// `from 2 to 60 per axis`).
    pub fn out_of_range(
        option: impl Into<String>,
        expected: impl Into<String>,
        value: impl std::fmt::Display,
    ) -> CliError {
        CliError::OutOfRange {
            option: option.into(),
            expected: expected.into(),
            value: value.to_string(),
        }
    }

    /// The text `main` prints on stderr: `error: ` and the message, or a model's rendered
    /// diagnostics as they are (each already starts with its `error:` heading).
    pub fn report(&self) -> String {
        let text = self.to_string();
        match self.diagnostics() {
            Some(d) if d.to_string() == text => text,
            _ => format!("error: {text}"),
        }
    }

    /// The model diagnostics this error is, through the transparent wrappers.
    fn diagnostics(&self) -> Option<&modeldsl::Diagnostics> {
        match self {
            CliError::Diagnostics(d) | CliError::Load(crate::model::LoadError::Model(d)) => Some(d),
            CliError::Study(crate::study::StudyError::Load(crate::model::LoadError::Model(d))) => {
                Some(d)
            }
            _ => None,
        }
    }
}

impl From<String> for CliError {
    fn from(message: String) -> CliError {
        CliError::Failed(message)
    }
}

impl From<&str> for CliError {
    fn from(message: &str) -> CliError {
        CliError::Failed(message.to_string())
    }
}

impl From<codegen::GenerateError> for CliError {
    fn from(e: codegen::GenerateError) -> CliError {
        match e {
            codegen::GenerateError::Model(d) => CliError::Diagnostics(d),
            other => CliError::Generate(other),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::CliError;

    #[test]
    fn a_bad_option_value_names_the_option_and_the_value() {
        match super::super::positive("--speed", -2.5).unwrap_err() {
            CliError::NotPositive { option, value } => {
                assert_eq!(option, "--speed");
                assert_eq!(value, -2.5);
            }
            other => panic!("not a positive-number error: {other:?}"),
        }
        let e = super::super::within_cap("the samples", 1e9, 1000, "raise --dt-out").unwrap_err();
        assert!(
            matches!(&e, CliError::OverLimit { what, limit: 1000, .. } if what == "the samples"),
            "{e:?}"
        );
    }

    #[test]
    fn only_the_report_says_error_and_diagnostics_keep_their_own_heading() {
        let e = super::super::finite("--from", f64::NAN).unwrap_err();
        assert_eq!(e.to_string(), "--from must be a finite number, got NaN");
        assert_eq!(e.report(), "error: --from must be a finite number, got NaN");
        let d = modeldsl::compile("model m\nbody b {", "m.mdl").unwrap_err();
        let e = CliError::from(crate::model::LoadError::Model(d));
        let report = e.report();
        assert!(
            report.starts_with("error") && !report.starts_with("error: error"),
            "{report}"
        );
        assert_eq!(report, e.to_string());
    }
}
