//! The interface between kanesim's generated code and its simulator.
//!
//! The `generated` crate compiles every `models/*.mdl` into Rust and lists the results as a
//! slice of [`CompiledModel`]; the simulator (`sim`) depends only on this crate, not on
//! `generated`, and is handed that slice by the `kanesim` binary at start-up. Editing a
//! model therefore rebuilds the generated code and the thin binary, never the simulator.

mod slices;

pub use slices::{EvalError, fixed, fixed_mut};

/// FNV-1a 64-bit hash of a model file's text (stable across platforms and releases): the
/// key by which the simulator finds a model's compiled code ([`CompiledModel::source_hash`],
/// written by the build from the same function). A model file whose hash no compiled
/// model has runs on the interpreter.
pub fn source_hash(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.as_bytes() {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// State derivative over slices: `(t, x, params, inputs, dx)`.
pub type RhsFn = fn(f64, &[f64], &[f64], &[f64], &mut [f64]) -> Result<(), EvalError>;

/// Kinematical equations, mass matrix (row-major) and forcing over slices:
/// `(t, x, params, inputs, qdot, mass, forcing)`.
pub type TermsFn =
    fn(f64, &[f64], &[f64], &[f64], &mut [f64], &mut [f64], &mut [f64]) -> Result<(), EvalError>;

/// Outputs over slices: `(t, x, udot, params, inputs, out)`.
pub type OutputsFn = fn(f64, &[f64], &[f64], &[f64], &[f64], &mut [f64]) -> Result<(), EvalError>;

/// Switching functions over slices: `(t, x, params, inputs, g)`.
pub type SwitchesFn = fn(f64, &[f64], &[f64], &[f64], &mut [f64]) -> Result<(), EvalError>;

/// Speed constraints' residuals over slices: `(t, x, params, inputs, g)`.
pub type ConstraintsFn = fn(f64, &[f64], &[f64], &[f64], &mut [f64]) -> Result<(), EvalError>;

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
    /// Number of speed constraints.
    pub n_constraints: usize,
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
    /// The speed constraints' residuals: `(t, x, params, inputs, g)`, `g` of length
    /// `n_constraints`, zero on the constraints. An error on a slice of the wrong length.
    pub constraints: ConstraintsFn,
    /// The Markdown equations document.
    pub markdown: &'static str,
    /// The model file's text as compiled (its FNV-1a hash is `source_hash`): what a study
    /// runs when its default model file is not where it is looked for.
    pub source: &'static str,
}

#[cfg(test)]
mod tests {
    use super::source_hash;

    /// The published FNV-1a 64 test values.
    #[test]
    fn the_hash_is_fnv1a_64() {
        assert_eq!(source_hash(""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(source_hash("a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(source_hash("foobar"), 0x8594_4171_f739_67e8);
    }
}
