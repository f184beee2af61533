//! Every printer and emitter: derived equations → the generated Rust module, the Markdown
//! equations document, the registry; symbolic Jacobians → the linear model's M-file and
//! Markdown document.
//!
//! - [`escape`]: how outside text (paths, titles, descriptions) is written into each
//!   artefact;
//! - [`expr`]: expression printers (text, LaTeX, Rust tokens) over one printing engine;
//! - [`names`]: the one naming module — every model symbol's Rust, LaTeX and MATLAB name;
//! - [`rust`], [`markdown`], [`registry`]: the documents of a model;
//! - [`fmu`]: the FMU back end (`modelDescription.xml` and the FMU's cargo project);
//! - [`linear_model`]: the documents of its linear model.

mod error;
pub mod escape;
pub mod expr;
pub mod fmu;
pub mod intermediates;
pub mod linear_model;
pub mod markdown;
pub mod names;
pub mod registry;
pub mod rust;

pub use error::EmitError;
pub use expr::{latex, rust_tokens, text};
pub use fmu::{FmuFiles, FmuStarts, emit_fmu};
pub use intermediates::{Definition, Further, Intermediates};
pub use linear_model::{Defaults, emit_linear_markdown, emit_matlab};
pub use markdown::emit_markdown;
/// The hash that selects a model's compiled code (defined beside the registry it keys).
pub use model_registry::source_hash;
pub use names::{Names, intermediate, tex_name, tex_sym};
pub use registry::{RegistryEntry, emit_registry};
pub use rust::{RustOptions, emit_rust};
