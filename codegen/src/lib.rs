//! kanesim's generator, in layers: the symbolic engine ([`sym`], the algebra only),
//! Kane's method ([`kane`]), the symbolic Jacobians of the linear model ([`jacobian`]),
//! every printer and emitter ([`emit`]) and the run-time evaluator ([`tape`]: tapes,
//! their schedule, register allocation and execution, and the sparse solve).
//!
//! Data flows one way: a checked `modeldsl::Model` → [`kane::derive`] →
//! [`kane::Equations`] → emitted Rust / Markdown, or a [`tape::Program`] evaluated at
//! run time.
#![warn(missing_docs)]

pub mod emit;
pub mod jacobian;
pub mod kane;
pub mod sym;
pub mod tape;

mod generate;

pub use generate::{
    Document, GenerateError, Generated, generate, generate_document, generate_model,
};
pub use kane::{DeriveError, DeriveStages, Equations, TimedEquations, derive, derive_timed};
pub use sym::{Id, Node, Pool, Sym};
pub use tape::{Layout, Program, Workspace};
