//! The table an FMU's crate fills in for its model, and the layout of the FMI value
//! references over it.

use model_registry::EvalError;

/// State derivative over slices: `(t, x, params, inputs, dx)` — `rhs_dyn` of the
/// generated module's slice interface.
pub type RhsFn = fn(f64, &[f64], &[f64], &[f64], &mut [f64]) -> Result<(), EvalError>;

/// Outputs over slices: `(t, x, udot, params, inputs, out)` — `outputs_dyn` of the
/// generated module's slice interface.
pub type OutputsFn = fn(f64, &[f64], &[f64], &[f64], &[f64], &mut [f64]) -> Result<(), EvalError>;

/// Recomputes the calculated (derived) parameters from the others, in place.
pub type DerivedFn = fn(&mut [f64]);

/// One model, as its FMU's crate describes it: sizes, start values and the generated
/// functions. The value references of `modelDescription.xml` follow [`Layout`].
#[derive(Debug)]
pub struct Model {
    /// The model's name (`modelName` and `modelIdentifier`).
    pub name: &'static str,
    /// The GUID written in `modelDescription.xml`; `fmi2Instantiate` refuses any other.
    pub guid: &'static str,
    /// Number of generalized speeds (the states are the free coordinates, then the
    /// speeds, so there are twice as many states).
    pub n_speeds: usize,
    /// Number of outputs.
    pub n_outputs: usize,
    /// Start values of the parameters (SI), calculated ones included.
    pub param_starts: &'static [f64],
    /// Which parameters are calculated from others (`causality="calculatedParameter"`):
    /// they cannot be set, [`derived`](Model::derived) recomputes them.
    pub param_calculated: &'static [bool],
    /// Start values of the inputs (SI).
    pub input_starts: &'static [f64],
    /// Start values of the states (free coordinates, then speeds).
    pub state_starts: &'static [f64],
    /// Recomputes the calculated parameters after a parameter was set.
    pub derived: DerivedFn,
    /// The state derivative.
    pub rhs: RhsFn,
    /// The outputs.
    pub outputs: OutputsFn,
}

impl Model {
    /// The value-reference layout of this model.
    pub fn layout(&self) -> Layout {
        Layout {
            n_states: 2 * self.n_speeds,
            n_params: self.param_starts.len(),
            n_inputs: self.input_starts.len(),
            n_outputs: self.n_outputs,
        }
    }
}

/// The value references, in one sequence: the states, their derivatives, the parameters,
/// the inputs, the outputs (each in the generated module's order). `codegen`'s
/// `modelDescription.xml` emitter numbers the variables the same way.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Number of continuous states.
    pub n_states: usize,
    /// Number of parameters.
    pub n_params: usize,
    /// Number of inputs.
    pub n_inputs: usize,
    /// Number of outputs.
    pub n_outputs: usize,
}

/// What a value reference names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarRef {
    /// A continuous state, by index.
    State(usize),
    /// The derivative of a state, by index.
    Derivative(usize),
    /// A parameter, by index.
    Param(usize),
    /// An input, by index.
    Input(usize),
    /// An output, by index.
    Output(usize),
}

impl Layout {
    /// What the value reference `vr` names, or `None` past the last variable.
    pub fn resolve(&self, vr: u32) -> Option<VarRef> {
        let mut k = usize::try_from(vr).ok()?;
        type Make = fn(usize) -> VarRef;
        let groups: [(usize, Make); 5] = [
            (self.n_states, VarRef::State),
            (self.n_states, VarRef::Derivative),
            (self.n_params, VarRef::Param),
            (self.n_inputs, VarRef::Input),
            (self.n_outputs, VarRef::Output),
        ];
        for (len, make) in groups {
            if k < len {
                return Some(make(k));
            }
            k -= len;
        }
        None
    }

    /// The value reference of `var` (the inverse of [`resolve`](Layout::resolve)).
    pub fn reference(&self, var: VarRef) -> u32 {
        let k = match var {
            VarRef::State(i) => i,
            VarRef::Derivative(i) => self.n_states + i,
            VarRef::Param(i) => 2 * self.n_states + i,
            VarRef::Input(i) => 2 * self.n_states + self.n_params + i,
            VarRef::Output(i) => 2 * self.n_states + self.n_params + self.n_inputs + i,
        };
        u32::try_from(k).unwrap_or(u32::MAX)
    }
}
