//! Emitters: derived equations → Rust source, Markdown documents, linear models.

mod markdown;
mod names;
mod registry;
mod rust;
mod solve;
mod tex;

pub use markdown::emit_markdown;
pub use names::{Names, intermediate};
pub use registry::{RegistryEntry, emit_registry};
pub use rust::{RustOptions, emit_rust, source_hash};
pub use tex::{tex_name, tex_sym};
