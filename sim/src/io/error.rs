//! The errors of the I/O layer: an output that cannot be written ([`OutputError`], naming
//! the option and the path) and a bounded read that failed ([`ReadTextError`]).

use std::io;
use std::path::PathBuf;

/// Why an output (a file given with an option such as `--out`, or standard output) cannot
/// be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Standard output was asked for but is closed.
    #[error(
        "{option} -: standard output is closed (the command was started with `>&-`); give \
         {option} FILE or open stdout"
    )]
    StdoutClosed {
        /// The option that named standard output.
        option: String,
    },
    /// The destination was refused before the work started.
    #[error("{option} {}: {reason}", path.display())]
    Refused {
        /// The option that named the destination.
        option: String,
        /// The destination as given.
        path: PathBuf,
        /// Why it was refused.
        reason: Refusal,
    },
    /// Writing to standard output failed.
    #[error("cannot write to stdout: {source}")]
    Stdout {
        /// The failure.
        #[source]
        source: io::Error,
    },
    /// Writing a file failed.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file as given.
        path: PathBuf,
        /// The failure.
        #[source]
        source: io::Error,
    },
}

/// Why a destination was refused by [`Output::check`](super::Output::check).
#[derive(Debug, thiserror::Error)]
pub enum Refusal {
    /// The path has no file name (`dir/..`, `/`).
    #[error("does not name a file")]
    NoFileName,
    /// The path could not be resolved or examined.
    #[error("{0}")]
    Io(#[from] io::Error),
    /// The path is one of the command's inputs.
    #[error("this is the input `{}`; refusing to overwrite it (choose another --out)", .0.display())]
    IsInput(PathBuf),
    /// The path is a directory.
    #[error("is a directory")]
    IsDirectory,
    /// The file exists and is read-only.
    #[error(
        "the file is read-only; refusing to replace it (make it writable or choose another --out)"
    )]
    ReadOnly,
    /// An ancestor of the path exists and is not a directory.
    #[error("`{}` is not a directory", .0.display())]
    NotADirectory(PathBuf),
}

/// Why a bounded read of a whole text file failed (see [`read_within`](super::bounded::read_within)).
#[derive(Debug, thiserror::Error)]
pub enum BoundedReadError {
    /// The file could not be opened or read (or is not UTF-8).
    #[error("{0}")]
    Io(#[from] io::Error),
    /// The file has more than `limit` bytes.
    #[error("larger than the limit of {limit} bytes")]
    TooLarge {
        /// The cap, in bytes.
        limit: u64,
    },
}

/// A bounded read of a named file that failed: [`read_text_within`](super::bounded::read_text_within).
#[derive(Debug, thiserror::Error)]
pub enum ReadTextError {
    /// The file could not be opened or read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The failure.
        #[source]
        source: io::Error,
    },
    /// The file is larger than the cap.
    #[error(
        "{} is larger than the limit of {limit} bytes ({} MiB); refusing to read it",
        path.display(),
        limit >> 20
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The cap, in bytes.
        limit: u64,
    },
}
