//! Why an animation page could not be made.

use std::path::PathBuf;

use crate::io::Shortest;

/// Why an animation could not be built from a model and its samples.
#[derive(Debug, thiserror::Error)]
pub enum AnimateError {
    /// The symbolic poses could not be derived or compiled (codegen's message).
    #[error("the poses of `{model}`: {detail}")]
    Poses {
        /// The model.
        model: String,
        /// What failed, as codegen words it.
        detail: String,
    },
    /// A body's pose is NaN or infinite at a sample.
    #[error(
        "the pose of body `{body}` is {value} at t = {} (a coordinate or parameter out of \
         range?)",
        Shortest(*t)
    )]
    NotFinite {
        /// The body.
        body: String,
        /// The first non-finite pose entry.
        value: f64,
        /// The sample's time.
        t: f64,
    },
    /// No sample lies in the `--from`/`--to` window.
    #[error(
        "no sample lies within --from {} --to {} (the run covers [{}, {}] s)",
        Shortest(*from),
        Shortest(*to),
        Shortest(*first),
        Shortest(*last)
    )]
    EmptyWindow {
        /// The window's start.
        from: f64,
        /// The window's end.
        to: f64,
        /// The first sample's time.
        first: f64,
        /// The last sample's time.
        last: f64,
    },
    /// The times do not increase from one row to the next.
    #[error("{place}: t = {} does not increase from the row before (t = {})", Shortest(*t), Shortest(*before))]
    NotIncreasing {
        /// The row (`run.csv, line 4`, `the trajectory's sample 3`).
        place: String,
        /// Its time.
        t: f64,
        /// The row before's time.
        before: f64,
    },
    /// The CSV file lacks a column the animation needs.
    #[error(
        "{}: no column `{name}` ({what}); `kanesim simulate` writes t and every free \
         coordinate (the columns are: {})",
        file.display(),
        columns.join(", ")
    )]
    NoColumn {
        /// The CSV file.
        file: PathBuf,
        /// The column missing.
        name: String,
        /// What it is (`the time`, `a free coordinate of model `m``).
        what: String,
        /// The file's columns.
        columns: Vec<String>,
    },
    /// A simulated trajectory lacks a coordinate's column.
    #[error("the trajectory has no column `{0}`")]
    NoTrajectoryColumn(String),
    /// The simulation of the animated run failed.
    #[error("the run of the animation failed: {0}")]
    Run(#[source] Box<crate::simulate::SimError>),
}
