//! One FMU instance in safe Rust: its phase in the FMI 2.0 state machine, its parameters,
//! inputs and states, and the evaluation of derivatives and outputs.

use model_registry::EvalError;

use crate::model::{Layout, Model, VarRef};

/// Which interface the importer instantiated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmuKind {
    /// Model Exchange: the importer integrates the states.
    ModelExchange,
    /// Co-Simulation: the FMU integrates over each communication step.
    CoSimulation,
}

/// Where an instance is in the FMI 2.0 state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// After `fmi2Instantiate` (start values may be set).
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// Model Exchange's event mode.
    Event,
    /// Model Exchange's continuous-time mode, or Co-Simulation's step mode.
    Running,
    /// After `fmi2Terminate`.
    Terminated,
    /// After an error: only `fmi2Reset` or `fmi2FreeInstance` help.
    Failed,
}

/// A refused call: what was wrong, for the importer's logger.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FmiError {
    /// The message.
    pub message: String,
}

impl FmiError {
    /// An error with this message.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
        }
    }
}

/// Relative tolerance of the co-simulation integrator when the importer sets none.
pub const DEFAULT_TOLERANCE: f64 = 1e-8;

/// One instance of a model.
#[derive(Debug)]
pub struct Instance {
    /// The model.
    pub model: &'static Model,
    /// Model Exchange or Co-Simulation.
    pub kind: FmuKind,
    /// The phase.
    pub phase: Phase,
    layout: Layout,
    /// Current time.
    pub time: f64,
    /// The states (free coordinates, then speeds).
    pub states: Vec<f64>,
    /// The parameters (calculated ones included).
    pub params: Vec<f64>,
    /// The inputs.
    pub inputs: Vec<f64>,
    /// Co-Simulation: the first time derivatives of the inputs, set by
    /// `fmi2SetRealInputDerivatives` (zero unless set); a step uses `u + u' (t - t_step)`.
    pub input_rates: Vec<f64>,
    /// Relative tolerance of the co-simulation integrator (`fmi2SetupExperiment`).
    pub tolerance: f64,
    derivatives: Vec<f64>,
    outputs: Vec<f64>,
    fresh: bool,
}

impl Instance {
    /// A new instance with the model's start values, in phase `Instantiated`.
    pub fn new(model: &'static Model, kind: FmuKind) -> Self {
        let layout = model.layout();
        let mut instance = Self {
            model,
            kind,
            phase: Phase::Instantiated,
            layout,
            time: 0.0,
            states: Vec::new(),
            params: Vec::new(),
            inputs: Vec::new(),
            input_rates: Vec::new(),
            tolerance: DEFAULT_TOLERANCE,
            derivatives: vec![0.0; layout.n_states],
            outputs: vec![0.0; layout.n_outputs],
            fresh: false,
        };
        instance.reset();
        instance
    }

    /// Back to the start values and phase `Instantiated` (`fmi2Reset`).
    pub fn reset(&mut self) {
        self.phase = Phase::Instantiated;
        self.time = 0.0;
        self.states = self.model.state_starts.to_vec();
        self.params = self.model.param_starts.to_vec();
        self.inputs = self.model.input_starts.to_vec();
        self.input_rates = vec![0.0; self.inputs.len()];
        self.tolerance = DEFAULT_TOLERANCE;
        self.fresh = false;
    }

    /// The layout of the value references.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// Moves to `to` if the state machine allows it from the current phase.
    pub fn enter(&mut self, to: Phase) -> Result<(), FmiError> {
        use Phase::*;
        let allowed = match to {
            Initialization => self.phase == Instantiated,
            Event => matches!(self.phase, Initialization | Running | Event),
            Running => match self.kind {
                FmuKind::ModelExchange => matches!(self.phase, Event | Running),
                FmuKind::CoSimulation => matches!(self.phase, Initialization | Running),
            },
            Terminated => matches!(self.phase, Event | Running | Initialization),
            Instantiated | Failed => true,
        };
        if allowed {
            self.phase = to;
            Ok(())
        } else {
            Err(FmiError::new(format!(
                "cannot go from phase {:?} to {to:?}",
                self.phase
            )))
        }
    }

    /// `fmi2SetupExperiment`: the start time and, if given, the tolerance.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64) -> Result<(), FmiError> {
        if self.phase != Phase::Instantiated {
            return Err(FmiError::new("fmi2SetupExperiment after initialization"));
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return Err(FmiError::new(format!("tolerance must be > 0, got {tol}")));
            }
            self.tolerance = tol;
        }
        if !start.is_finite() {
            return Err(FmiError::new(format!(
                "start time must be finite, got {start}"
            )));
        }
        self.time = start;
        self.fresh = false;
        Ok(())
    }

    /// The value of the variable with reference `vr`.
    pub fn get(&mut self, vr: u32) -> Result<f64, FmiError> {
        let var = self.resolve(vr)?;
        Ok(match var {
            VarRef::State(i) => self.states[i],
            VarRef::Param(i) => self.params[i],
            VarRef::Input(i) => self.inputs[i],
            VarRef::Derivative(i) => {
                self.evaluate()?;
                self.derivatives[i]
            }
            VarRef::Output(i) => {
                self.evaluate()?;
                self.outputs[i]
            }
        })
    }

    /// Sets the variable with reference `vr`: a parameter or a state's start value before
    /// the run (tunable parameters also during it), an input at any time. Calculated
    /// parameters, derivatives and outputs are refused.
    pub fn set(&mut self, vr: u32, value: f64) -> Result<(), FmiError> {
        let var = self.resolve(vr)?;
        let before_run = matches!(self.phase, Phase::Instantiated | Phase::Initialization);
        match var {
            VarRef::Param(i) if self.model.param_calculated[i] => {
                return Err(FmiError::new(format!(
                    "value reference {vr} is a calculated parameter: set the ones it is computed from"
                )));
            }
            VarRef::Param(i) => {
                self.params[i] = value;
                (self.model.derived)(&mut self.params);
            }
            VarRef::Input(i) => self.inputs[i] = value,
            VarRef::State(i) if before_run => self.states[i] = value,
            VarRef::State(_) => {
                return Err(FmiError::new(format!(
                    "value reference {vr} is a state: set it with fmi2SetContinuousStates"
                )));
            }
            VarRef::Derivative(_) | VarRef::Output(_) => {
                return Err(FmiError::new(format!(
                    "value reference {vr} is computed by the model and cannot be set"
                )));
            }
        }
        self.fresh = false;
        Ok(())
    }

    /// `fmi2SetTime`.
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
        self.fresh = false;
    }

    /// `fmi2SetContinuousStates`.
    pub fn set_states(&mut self, x: &[f64]) -> Result<(), FmiError> {
        if x.len() != self.states.len() {
            return Err(FmiError::new(format!(
                "{} states given, the model has {}",
                x.len(),
                self.states.len()
            )));
        }
        self.states.copy_from_slice(x);
        self.fresh = false;
        Ok(())
    }

    /// `fmi2GetDerivatives`: the state derivative at the current time and state.
    pub fn derivatives(&mut self) -> Result<&[f64], FmiError> {
        self.evaluate()?;
        Ok(&self.derivatives)
    }

    /// Marks the cached derivatives and outputs stale (after the states were changed from
    /// outside, e.g. by a co-simulation step).
    pub fn invalidate(&mut self) {
        self.fresh = false;
    }

    fn resolve(&self, vr: u32) -> Result<VarRef, FmiError> {
        self.layout
            .resolve(vr)
            .ok_or_else(|| FmiError::new(format!("no variable has value reference {vr}")))
    }

    /// Computes the derivatives and then the outputs (which take the speed derivatives)
    /// unless they are current.
    fn evaluate(&mut self) -> Result<(), FmiError> {
        if self.fresh {
            return Ok(());
        }
        let m = self.model;
        (m.rhs)(
            self.time,
            &self.states,
            &self.params,
            &self.inputs,
            &mut self.derivatives,
        )
        .map_err(|e| eval_failed(self.time, e))?;
        let udot = &self.derivatives[m.n_speeds..];
        (m.outputs)(
            self.time,
            &self.states,
            udot,
            &self.params,
            &self.inputs,
            &mut self.outputs,
        )
        .map_err(|e| eval_failed(self.time, e))?;
        self.fresh = true;
        Ok(())
    }
}

/// The error of a failed evaluation of the generated code at time `t`.
pub fn eval_failed(t: f64, e: EvalError) -> FmiError {
    FmiError::new(format!("at t = {t}: {e}"))
}
