//! The generated engine: a model compiled into the binary, called through the registry.

use model_registry::CompiledModel;

use super::{EngineKind, EvalError, Model, Values};

/// A model evaluated by the Rust code generated from it at build time.
#[derive(Debug)]
pub struct GeneratedModel {
    ir: modeldsl::Model,
    values: Values,
    code: &'static CompiledModel,
}

impl From<model_registry::EvalError> for EvalError {
    fn from(e: model_registry::EvalError) -> Self {
        match e {
            model_registry::EvalError::SingularMass { speed } => EvalError::SingularMass(speed),
            model_registry::EvalError::WrongLength { .. } => EvalError::Size,
        }
    }
}

impl GeneratedModel {
    /// Wraps compiled code for `ir` (which must be the same model: same source hash).
    pub fn new(ir: modeldsl::Model, code: &'static CompiledModel) -> GeneratedModel {
        GeneratedModel {
            values: Values::defaults(&ir),
            ir,
            code,
        }
    }

    /// The compiled model's registry entry.
    pub fn code(&self) -> &'static CompiledModel {
        self.code
    }
}

impl Model for GeneratedModel {
    fn engine(&self) -> EngineKind {
        EngineKind::Generated
    }

    fn ir(&self) -> &modeldsl::Model {
        &self.ir
    }

    fn values(&self) -> &Values {
        &self.values
    }

    fn values_mut(&mut self) -> &mut Values {
        &mut self.values
    }

    fn terms(
        &mut self,
        t: f64,
        x: &[f64],
        qdot: &mut [f64],
        mass: &mut [f64],
        forcing: &mut [f64],
    ) -> Result<(), EvalError> {
        (self.code.terms)(
            t,
            x,
            &self.values.params,
            &self.values.inputs,
            qdot,
            mass,
            forcing,
        )
        .map_err(EvalError::from)
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), EvalError> {
        (self.code.rhs)(t, x, &self.values.params, &self.values.inputs, dx).map_err(EvalError::from)
    }

    fn outputs(
        &mut self,
        t: f64,
        x: &[f64],
        udot: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        (self.code.outputs_fn)(t, x, udot, &self.values.params, &self.values.inputs, out)
            .map_err(EvalError::from)
    }

    fn switch_count(&self) -> usize {
        self.code.n_switches
    }

    fn switches(&mut self, t: f64, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        (self.code.switches)(t, x, &self.values.params, &self.values.inputs, g)
            .map_err(EvalError::from)
    }

    fn constraints(&mut self, t: f64, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        (self.code.constraints)(t, x, &self.values.params, &self.values.inputs, g)
            .map_err(EvalError::from)
    }
}
