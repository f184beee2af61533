//! The interface between kanesim's generated code and its simulator.
//!
//! The `generated` crate compiles every `models/*.mdl` into Rust and lists the results as a
//! slice of [`CompiledModel`]; the simulator (`sim`) depends only on this crate, not on
//! `generated`, and is handed that slice by the `kanesim` binary at start-up. Editing a
//! model therefore rebuilds the generated code and the thin binary, never the simulator.

mod slices;

pub use slices::{EvalError, fixed, fixed_mut};

/// State derivative over slices: `(t, x, params, inputs, dx)`.
pub type RhsFn = fn(f64, &[f64], &[f64], &[f64], &mut [f64]) -> Result<(), EvalError>;

/// Kinematical equations, mass matrix (row-major) and forcing over slices:
/// `(t, x, params, inputs, qdot, mass, forcing)`.
pub type TermsFn =
    fn(f64, &[f64], &[f64], &[f64], &mut [f64], &mut [f64], &mut [f64]) -> Result<(), EvalError>;

/// Outputs over slices: `(t, x, udot, params, inputs, out)`.
pub type OutputsFn =
    fn(f64, &[f64], &[f64], &[f64], &[f64], &mut [f64]) -> Result<(), EvalError>;

/// Switching functions over slices: `(t, x, params, inputs, g)`.
pub type SwitchesFn = fn(f64, &[f64], &[f64], &[f64], &mut [f64]) -> Result<(), EvalError>;

/// A model compiled into this crate, described for the simulator.
#[derive(Debug)]
pub struct CompiledModel {
    /// The model's name, from its `model` line.
    pub name: &'static str,
    /// The model file (e.g. `models/pendulum.mdl`).
    pub file: &'static str,
    /// FNV-1a 64 hash of the model file's text when it was compiled.
    pub source_hash: u64,
    /// Number of generalized speeds.
    pub n_speeds: usize,
    /// Number of parameters.
    pub n_params: usize,
    /// Number of inputs.
    pub n_inputs: usize,
    /// Number of outputs.
    pub n_outputs: usize,
    /// Number of switching functions (0 for a smooth right-hand side).
    pub n_switches: usize,
    /// Names of the free coordinates (state order).
    pub coordinates: &'static [&'static str],
    /// Names of the speeds (state order).
    pub speeds: &'static [&'static str],
    /// Names of the parameters.
    pub params: &'static [&'static str],
    /// Names of the inputs.
    pub inputs: &'static [&'static str],
    /// Names of the outputs.
    pub outputs: &'static [&'static str],
    /// Default parameter values.
    pub param_defaults: &'static [f64],
    /// Default input values.
    pub input_defaults: &'static [f64],
    /// Initial state from the model file.
    pub initial_state: &'static [f64],
    /// State derivative: `(t, x, params, inputs, dx)`; an error on a singular mass matrix
    /// or a slice of the wrong length.
    pub rhs: RhsFn,
    /// Kinematical equations, mass matrix (row-major) and forcing:
    /// `(t, x, params, inputs, qdot, mass, forcing)`.
    pub terms: TermsFn,
    /// Outputs: `(t, x, udot, params, inputs, out)`.
    pub outputs_fn: OutputsFn,
    /// Switching functions: `(t, x, params, inputs, g)`, `g` of length `n_switches`; the
    /// right-hand side changes branch only where one changes sign. An error on a slice of
    /// the wrong length.
    pub switches: SwitchesFn,
    /// The Markdown equations document.
    pub markdown: &'static str,
    /// The model file's text as compiled (its FNV-1a hash is `source_hash`): what a study
    /// runs when its default model file is not where it is looked for.
    pub source: &'static str,
}
