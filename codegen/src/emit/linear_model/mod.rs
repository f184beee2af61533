//! The documents of a model's symbolic linear model ([`crate::jacobian::Jacobians`]): an
//! M-file that builds `A, B, C, D` ([`emit_matlab`]) and a Markdown document
//! ([`emit_linear_markdown`]).

mod markdown;
mod matlab;

pub use markdown::emit_markdown as emit_linear_markdown;
pub use matlab::{Defaults, emit_matlab};
