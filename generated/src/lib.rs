//! Rust code generated at build time from `models/*.mdl` by kanesim's codegen.
//!
//! Each model becomes a module named after its file (`generated::pendulum`, …) with
//! stand-alone functions (`terms`, `rhs`, `outputs`, and `solve`, the model's sparse LDLᵀ
//! of `M u' = f` in straight-line code) and constants naming its state, parameters,
//! inputs and outputs with their defaults. [`REGISTRY`] lists them, with their source
//! hashes, as [`CompiledModel`]s (the type lives in the `model-registry` crate, which is all
//! the simulator depends on); the `kanesim` binary hands it to the simulator at start-up.
//! The model modules depend on nothing but the standard library's `f64` methods; the
//! registry adds to each its slice interface (`model_registry::slice_interface!`).
#![warn(missing_docs)]

pub use model_registry::{CompiledModel, EvalError, OutputsFn, RhsFn, SwitchesFn, TermsFn};

include!(concat!(env!("OUT_DIR"), "/registry.rs"));

/// The compiled model whose source hash is `hash`, if any.
pub fn find_by_hash(hash: u64) -> Option<&'static CompiledModel> {
    REGISTRY.iter().find(|m| m.source_hash == hash)
}
