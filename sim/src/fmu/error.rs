//! Why an FMU could not be built or packaged.

use std::path::PathBuf;

/// Why `kanesim fmu` could not build or package an FMU.
#[derive(Debug, thiserror::Error)]
pub enum FmuError {
    /// FMI 2.0 has no platform folder for this host.
    #[error("FMI 2.0 names no platform for this host ({os}, {arch})")]
    NoPlatform {
        /// The host's operating system.
        os: &'static str,
        /// The host's architecture.
        arch: &'static str,
    },
    /// The source tree the run-time is built from is gone.
    #[error(
        "kanesim fmu builds the FMU against the kanesim source tree it was built from, but {} \
         is missing (rebuild kanesim from a checkout of its source)",
        .0.display()
    )]
    NoSourceTree(PathBuf),
    /// The build folder could not be made in the temporary folder.
    #[error(
        "cannot create the FMU's build folder in {} (the temporary folder, TMPDIR): {source}",
        base.display()
    )]
    TempDir {
        /// The temporary folder.
        base: PathBuf,
        /// The failure.
        #[source]
        source: std::io::Error,
    },
    /// A folder of the build project could not be made.
    #[error("cannot create {}: {source}", path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// The failure.
        #[source]
        source: std::io::Error,
    },
    /// A file of the build project could not be written.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The failure.
        #[source]
        source: std::io::Error,
    },
    /// Cargo could not be started or waited for.
    #[error(
        "cannot run `{} build` (kanesim fmu compiles the FMU with cargo): {source}",
        cargo.display()
    )]
    Cargo {
        /// The cargo program.
        cargo: PathBuf,
        /// The failure.
        #[source]
        source: std::io::Error,
    },
    /// Cargo failed to build the FMU's library.
    #[error("cargo build of the FMU of `{identifier}` failed ({status}):\n{log}")]
    BuildFailed {
        /// The model identifier.
        identifier: String,
        /// Cargo's exit status.
        status: std::process::ExitStatus,
        /// Cargo's standard error.
        log: String,
    },
    /// The built library cannot be read.
    #[error("cargo built the FMU but {} cannot be read: {source}", library.display())]
    Library {
        /// The library file.
        library: PathBuf,
        /// The failure.
        #[source]
        source: std::io::Error,
    },
    /// The FMU's zip archive could not be written.
    #[error("cannot write the FMU archive: {0}")]
    Archive(#[source] zip::result::ZipError),
    /// A file could not be written into the archive.
    #[error("cannot write the FMU archive: {0}")]
    ArchiveWrite(#[source] std::io::Error),
}
