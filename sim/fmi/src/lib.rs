//! The run-time of the FMUs that `kanesim fmu` exports: FMI 2.0 Model Exchange and
//! Co-Simulation over a model's generated code.
//!
//! An FMU's crate (written by `codegen::emit::fmu`) holds the model's generated Rust module
//! and one table describing it, [`Model`], exported under the symbol
//! `KANESIM_FMU_MODEL`; this crate supplies everything else:
//!
//! - [`model`]: the table and the layout of the value references ([`Layout`]), the same
//!   layout `modelDescription.xml` is written with;
//! - [`instance`]: one FMU instance as safe Rust — its phase in the FMI state machine,
//!   parameters, inputs, states, and the evaluation of derivatives and outputs;
//! - [`cosim`]: the co-simulation step, integrated with kanesim's own integrator
//!   (`kanesim-integrate`);
//! - `ffi`: the `extern "C"` `fmi2*` functions. It is the one module of the workspace
//!   allowed `unsafe` code (the C interface hands over raw pointers); every `unsafe`
//!   block there states why it is sound. The rest of this crate, like the rest of the
//!   workspace, is safe.
#![warn(missing_docs)]

pub mod cosim;
#[allow(unsafe_code)] // the C interface: raw pointers from the importer (see the module)
mod ffi;
pub mod instance;
pub mod model;

pub use instance::{FmuKind, Instance, Phase};
pub use model::{Layout, Model, VarRef};
/// The generated module's slice interface and its error, as the simulator's registry has
/// them: an FMU's crate adds the interface to its module with `slice_interface!`.
pub use model_registry::{EvalError, slice_interface};

#[cfg(test)]
mod tests;
