//! The co-simulation step (`fmi2DoStep`): the model integrated over one communication
//! step with kanesim's DOPRI5, the inputs held at their values or, when the importer set
//! input derivatives, extrapolated linearly from the step's start.

use kanesim_integrate::{Method, OdeSystem, Options, RhsError, integrate};

use crate::instance::{FmiError, FmuKind, Instance, Phase, eval_failed};
use crate::model::Model;

/// The absolute tolerance of a step: this fraction of the relative tolerance (kanesim
/// simulate's defaults, 1e-8 and 1e-10, have the same ratio).
pub const ATOL_PER_RTOL: f64 = 1e-2;

/// The model as an ODE over one step, its inputs `u(t) = u0 + u' (t - t0)`.
struct StepSystem<'a> {
    model: &'static Model,
    params: &'a [f64],
    inputs_at_start: &'a [f64],
    input_rates: &'a [f64],
    t_start: f64,
    inputs: Vec<f64>,
}

impl OdeSystem for StepSystem<'_> {
    fn dim(&self) -> usize {
        2 * self.model.n_speeds
    }

    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
        let dt = t - self.t_start;
        for ((u, u0), rate) in self
            .inputs
            .iter_mut()
            .zip(self.inputs_at_start)
            .zip(self.input_rates)
        {
            *u = u0 + rate * dt;
        }
        (self.model.rhs)(t, x, self.params, &self.inputs, dxdt)
            .map_err(|e| RhsError::new(eval_failed(t, e).message))
    }
}

/// Integrates `instance` from `t` (which must be its current time) over `h`; afterwards
/// its time is `t + h`, its states those at `t + h` and its inputs extrapolated there.
pub fn do_step(instance: &mut Instance, t: f64, h: f64) -> Result<(), FmiError> {
    if instance.kind != FmuKind::CoSimulation || instance.phase != Phase::Running {
        return Err(FmiError::new(format!(
            "fmi2DoStep in phase {:?} of a {:?} instance",
            instance.phase, instance.kind
        )));
    }
    if !(h.is_finite() && h > 0.0) {
        return Err(FmiError::new(format!(
            "communication step size must be > 0, got {h}"
        )));
    }
    let mismatch = (t - instance.time).abs();
    if mismatch > 1e-9 * h.max(t.abs()) {
        return Err(FmiError::new(format!(
            "fmi2DoStep from t = {t}, but the instance is at t = {}",
            instance.time
        )));
    }
    let t_end = t + h;
    let opts = Options {
        method: Method::Dopri5,
        rtol: instance.tolerance,
        atol: instance.tolerance * ATOL_PER_RTOL,
        h_max: h,
        ..Options::default()
    };
    let mut system = StepSystem {
        model: instance.model,
        params: &instance.params,
        inputs_at_start: &instance.inputs,
        input_rates: &instance.input_rates,
        t_start: t,
        inputs: instance.inputs.clone(),
    };
    let mut end = None;
    integrate(
        &mut system,
        t,
        &instance.states,
        t_end,
        h,
        &opts,
        |ts, x| {
            if ts > t {
                end = Some(x.to_vec());
            }
        },
    )
    .map_err(|e| FmiError::new(e.to_string()))?;
    let x = end.ok_or_else(|| FmiError::new(format!("no state reached at t = {t_end}")))?;
    let inputs: Vec<f64> = instance
        .inputs
        .iter()
        .zip(&instance.input_rates)
        .map(|(u, rate)| u + rate * h)
        .collect();
    instance.states = x;
    instance.inputs = inputs;
    instance.time = t_end;
    instance.invalidate();
    Ok(())
}
