//! The `Model` trait that both engines implement, and loading a model file into one.
//!
//! A model file compiled into the program (its text hashes to an entry of the registry
//! installed with [`install_compiled`]) runs through the generated code ([`GeneratedModel`]); any other runs through the run-time
//! tapes ([`InterpretedModel`]). Both share [`Values`] (parameters, inputs, initial state
//! by name) and give the same numbers.

mod compiled;
mod constrain;
mod generated;
mod interpreted;
mod load;
mod values;

pub use codegen::tape::{solve_planned, solve_spd};
pub use compiled::{compiled_models, compiled_source, find_compiled, install_compiled};
pub use constrain::{
    ProjectError, constraint_residual, dependent_coordinates, dependent_speeds, project_initial,
    project_state,
};
pub use generated::GeneratedModel;
pub use interpreted::InterpretedModel;
pub use load::{EngineChoice, LoadError, load, load_source};
pub use values::{SetError, Values};

/// Which engine evaluates a model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EngineKind {
    /// Rust generated at build time and compiled into the binary.
    Generated,
    /// Instruction tapes compiled from the equations at run time.
    Interpreted,
}

impl std::fmt::Display for EngineKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            EngineKind::Generated => "generated",
            EngineKind::Interpreted => "interpreted",
        })
    }
}

/// Why an evaluation failed.
#[derive(Clone, Debug, PartialEq)]
pub enum EvalError {
    /// The mass matrix is not positive definite at this state: the LDLᵀ pivot of this
    /// speed (0-based index into the model's speeds) is zero, negative or NaN.
    SingularMass(usize),
    /// Argument sizes do not match the model.
    Size,
}

impl std::fmt::Display for EvalError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EvalError::SingularMass(k) => {
                write!(
                    f,
                    "the mass matrix is singular: the LDLᵀ pivot of speed {} (of the model's \
                     speeds, counted from 1) is not positive",
                    k + 1
                )
            }
            EvalError::Size => f.write_str("argument sizes do not match the model"),
        }
    }
}

impl std::error::Error for EvalError {}

/// A model ready to evaluate: names and state layout, parameters and inputs by name,
/// the state derivative and the outputs.
///
/// The state is `x = [q, u]`: the free coordinates (in speed order), then the speeds.
pub trait Model {
    /// Which engine this is.
    fn engine(&self) -> EngineKind;
    /// The checked model (names, structure, defaults).
    fn ir(&self) -> &modeldsl::Model;
    /// Current parameter and input values and the initial state.
    fn values(&self) -> &Values;
    /// Mutable access to the values (set parameters, inputs, initial state by name).
    fn values_mut(&mut self) -> &mut Values;
    /// Kinematical equations `qdot`, mass matrix (row-major, `n × n`) and forcing at `(t, x)`.
    fn terms(
        &mut self,
        t: f64,
        x: &[f64],
        qdot: &mut [f64],
        mass: &mut [f64],
        forcing: &mut [f64],
    ) -> Result<(), EvalError>;
    /// The state derivative `dx = [q', u']` at `(t, x)`.
    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), EvalError>;
    /// The outputs at `(t, x)` given the speed derivatives `udot`.
    fn outputs(
        &mut self,
        t: f64,
        x: &[f64],
        udot: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError>;

    /// Number of switching functions of the right-hand side: 0 for a smooth one; one per
    /// distinct branch point of `abs`, `min`, `max`, `sign` and the conditionals.
    fn switch_count(&self) -> usize;
    /// The switching functions at `(t, x)` (`g.len() == switch_count()`): the argument of
    /// `abs` and `sign`, `a - b` of `min(a, b)` and `max(a, b)`, `l - r` of
    /// `if(l OP r, ..)`, with the current parameters and inputs. The right-hand side
    /// changes branch only where one of them changes sign.
    fn switches(&mut self, t: f64, x: &[f64], g: &mut [f64]) -> Result<(), EvalError>;

    /// The speed constraints' residuals at `(t, x)` (`g.len()` is the number of the
    /// model's speed constraints), zero on the constraints, with the current parameters
    /// and inputs.
    fn constraints(&mut self, t: f64, x: &[f64], g: &mut [f64]) -> Result<(), EvalError>;

    /// Number of generalized speeds.
    fn n_speeds(&self) -> usize {
        self.ir().speeds.len()
    }
    /// Number of states (`2 × n_speeds`).
    fn n_states(&self) -> usize {
        2 * self.n_speeds()
    }
    /// Names of the free coordinates, in state order.
    fn coordinate_names(&self) -> Vec<String> {
        let m = self.ir();
        m.speeds
            .iter()
            .map(|s| m.coords[s.coord].name.clone())
            .collect()
    }
    /// Names of the speeds, in state order.
    fn speed_names(&self) -> Vec<String> {
        self.ir().speeds.iter().map(|s| s.name.clone()).collect()
    }
    /// Names of the outputs.
    fn output_names(&self) -> Vec<String> {
        self.ir().outputs.iter().map(|o| o.name.clone()).collect()
    }
    /// Outputs at `(t, x)`, computing the speed derivatives first.
    fn outputs_at(&mut self, t: f64, x: &[f64]) -> Result<Vec<f64>, EvalError> {
        let n = self.n_speeds();
        let mut dx = vec![0.0; 2 * n];
        self.rhs(t, x, &mut dx)?;
        let mut out = vec![0.0; self.ir().outputs.len()];
        self.outputs(t, x, &dx[n..], &mut out)?;
        Ok(out)
    }
}
