//! The error of the studies (vibration, isolation, stability, the headline figures): the
//! lower layers' errors wrapped, the studies' own failures, and the messages of checks
//! whose wording is particular to one study.

use std::path::PathBuf;

/// Why a study (or a step of one: a run, a table, a merge, a figure) failed.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A model could not be loaded.
    #[error(transparent)]
    Load(#[from] crate::model::LoadError),
    /// A parameter or initial value could not be set.
    #[error(transparent)]
    Set(#[from] crate::model::SetError),
    /// The model's equations could not be evaluated.
    #[error(transparent)]
    Eval(#[from] crate::model::EvalError),
    /// A linear analysis (equilibrium, eigenvalues, Floquet, periodic orbit) failed.
    #[error(transparent)]
    Linear(#[from] crate::linear::LinearError),
    /// A simulation failed.
    #[error(transparent)]
    Simulation(#[from] Box<crate::simulate::SimError>),
    /// A figure could not be drawn or written.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// An animation page could not be made.
    #[error(transparent)]
    Animate(#[from] crate::animate::AnimateError),
    /// An output file could not be written.
    #[error(transparent)]
    Output(#[from] crate::io::OutputError),
    /// An input file could not be read within its size cap.
    #[error(transparent)]
    ReadText(#[from] crate::io::ReadTextError),
    /// A CSV file could not be read or written.
    #[error(transparent)]
    Csv(#[from] crate::io::CsvError),
    /// An ANFIS could not be built or trained.
    #[error(transparent)]
    Anfis(#[from] crate::anfis::AnfisError),
    /// A spectrum could not be computed.
    #[error(transparent)]
    Spectrum(#[from] crate::spectrum::SpectrumError),
    /// The pool of worker threads could not be started.
    #[error("cannot start {threads} worker threads: {source}")]
    Threads {
        /// The number asked for.
        threads: usize,
        /// The failure.
        #[source]
        source: rayon::ThreadPoolBuildError,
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
    /// A file could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The failure.
        #[source]
        source: std::io::Error,
    },
    /// A folder could not be created.
    #[error("cannot create {}: {source}", path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// The failure.
        #[source]
        source: std::io::Error,
    },
    /// A JSON document could not be made or read.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// A model lacks a column, output, signal or parameter a study needs.
    #[error("the {model} model has no {what} `{name}`")]
    Missing {
        /// Which model (`plant`, `platform`, `coupled`).
        model: &'static str,
        /// What is missing (`column`, `output`, `signal`).
        what: &'static str,
        /// Its name.
        name: String,
    },
    /// A failure in one named part of a study (a case, a scenario, a share), with its
    /// cause.
    #[error("{context}: {source}")]
    In {
        /// The part (`scenario hover`, `cell f_y = 1 Hz, f_z = 2 Hz`).
        context: String,
        /// Its failure.
        #[source]
        source: Box<StudyError>,
    },
    /// A check particular to one study failed; the message says what and where.
    #[error("{0}")]
    Failed(String),
}

impl StudyError {
    /// The error for a pool of `threads` worker threads that could not start.
    pub fn threads(threads: usize) -> impl FnOnce(rayon::ThreadPoolBuildError) -> StudyError {
        move |source| StudyError::Threads { threads, source }
    }

    /// `self` as the failure of the part of a study named `context`.
    pub fn within(self, context: impl Into<String>) -> StudyError {
        StudyError::In {
            context: context.into(),
            source: Box::new(self),
        }
    }
}

impl From<String> for StudyError {
    fn from(message: String) -> StudyError {
        StudyError::Failed(message)
    }
}

impl From<&str> for StudyError {
    fn from(message: &str) -> StudyError {
        StudyError::Failed(message.to_string())
    }
}
