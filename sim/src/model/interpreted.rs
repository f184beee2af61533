//! The interpreted engine: equations derived at run time and evaluated from tapes.

use codegen::Equations;
use codegen::tape::{Program, SolvePlan, Workspace};

use super::{EngineKind, EvalError, Model, Values, solve_planned};

/// A model evaluated by instruction tapes compiled from its equations at load time.
#[derive(Debug)]
pub struct InterpretedModel {
    equations: Equations,
    program: Program,
    /// The sparse LDLᵀ of the mass matrix's pattern (the generated code's solve, run
    /// from a plan).
    plan: SolvePlan,
    ws: Workspace,
    values: Values,
    mass: Vec<f64>,
}

impl InterpretedModel {
    /// Compiles the tapes for `equations`.
    pub fn new(equations: Equations) -> Result<InterpretedModel, super::LoadError> {
        let program = Program::compile(&equations)?;
        let ws = program.workspace();
        let n = equations.model.speeds.len();
        Ok(InterpretedModel {
            values: Values::defaults(&equations.model),
            plan: SolvePlan::of(&equations),
            equations,
            program,
            ws,
            mass: vec![0.0; n * n],
        })
    }

    /// The derived equations.
    pub fn equations(&self) -> &Equations {
        &self.equations
    }

    fn check(&self, x: &[f64]) -> Result<(), EvalError> {
        if x.len() == 2 * self.equations.model.speeds.len() {
            Ok(())
        } else {
            Err(EvalError::Size)
        }
    }

    fn load(&mut self, t: f64, x: &[f64]) {
        self.program
            .load(&mut self.ws, t, x, &self.values.params, &self.values.inputs);
    }

    fn fill(&mut self, qdot: &mut [f64], forcing: &mut [f64]) {
        let n = self.equations.model.speeds.len();
        let terms = self.program.dynamics(&mut self.ws);
        qdot.copy_from_slice(terms.qdot);
        forcing.copy_from_slice(terms.forcing);
        let mut k = 0;
        for r in 0..n {
            for s in r..n {
                self.mass[r * n + s] = terms.mass_upper[k];
                self.mass[s * n + r] = terms.mass_upper[k];
                k += 1;
            }
        }
    }
}

impl Model for InterpretedModel {
    fn engine(&self) -> EngineKind {
        EngineKind::Interpreted
    }

    fn ir(&self) -> &modeldsl::Model {
        &self.equations.model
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
        self.check(x)?;
        let n = self.equations.model.speeds.len();
        if qdot.len() != n || forcing.len() != n || mass.len() != n * n {
            return Err(EvalError::Size);
        }
        self.load(t, x);
        self.fill(qdot, forcing);
        mass.copy_from_slice(&self.mass);
        Ok(())
    }

    fn rhs(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), EvalError> {
        self.check(x)?;
        let n = self.equations.model.speeds.len();
        if dx.len() != 2 * n {
            return Err(EvalError::Size);
        }
        self.load(t, x);
        let (qdot, udot) = dx.split_at_mut(n);
        self.fill(qdot, udot);
        solve_planned(&self.plan, &mut self.mass, udot).map_err(EvalError::SingularMass)
    }

    fn outputs(
        &mut self,
        t: f64,
        x: &[f64],
        udot: &[f64],
        out: &mut [f64],
    ) -> Result<(), EvalError> {
        self.check(x)?;
        if udot.len() != self.equations.model.speeds.len()
            || out.len() != self.equations.model.outputs.len()
        {
            return Err(EvalError::Size);
        }
        self.load(t, x);
        self.program.outputs(&mut self.ws, udot, out);
        Ok(())
    }

    fn switch_count(&self) -> usize {
        self.program.n_switches()
    }

    fn switches(&mut self, t: f64, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        self.check(x)?;
        if g.len() != self.program.n_switches() {
            return Err(EvalError::Size);
        }
        self.load(t, x);
        self.program.switches(&mut self.ws, g);
        Ok(())
    }

    fn constraints(&mut self, t: f64, x: &[f64], g: &mut [f64]) -> Result<(), EvalError> {
        self.check(x)?;
        if g.len() != self.program.n_constraints() {
            return Err(EvalError::Size);
        }
        self.load(t, x);
        self.program.constraints(&mut self.ws, g);
        Ok(())
    }
}
