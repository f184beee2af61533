//! kanesim's generator: the symbolic engine ([`sym`]), Kane's method ([`kane`]), the
//! run-time evaluation tapes ([`program`]) and the emitters ([`emit`]).
//!
//! Data flows one way: a checked `modeldsl::Model` → [`kane::derive`] →
//! [`kane::Equations`] → emitted Rust / Markdown, or a [`program::Program`] evaluated at
//! run time.
#![warn(missing_docs)]

pub mod emit;
pub mod kane;
pub mod linear;
pub mod program;
pub mod solve_plan;
pub mod sym;

mod generate;

pub use generate::{GenerateError, Generated, generate};
pub use kane::{DeriveError, Equations, derive};
pub use program::{Layout, Program, Workspace};
pub use sym::{Id, Node, Pool, Sym};
