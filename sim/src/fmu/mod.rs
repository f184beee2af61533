//! FMU export: the files `codegen::emit::fmu` writes for a model are built into a shared
//! library with cargo ([`build`]) and zipped with `modelDescription.xml` into the `.fmu`
//! ([`package`]). `kanesim fmu` (`sim::cli`) is the command.

pub mod build;
mod error;
pub mod package;

pub use build::{Platform, Runtime, build_library};
pub use error::FmuError;
pub use package::package;
