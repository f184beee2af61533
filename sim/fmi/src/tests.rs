//! The instance and the co-simulation step on a hand-written model: the harmonic
//! oscillator `q'' = -k q + F` (states q, u; parameter k and the calculated k2 = 2 k;
//! input F; output the energy), whose solution is known in closed form.

use model_registry::EvalError;

use crate::cosim::do_step;
use crate::instance::{FmuKind, Instance, Phase};
use crate::model::{Layout, Model, VarRef};

fn rhs(_t: f64, x: &[f64], p: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), EvalError> {
    if p[0] <= 0.0 {
        return Err(EvalError::SingularMass { speed: 0 });
    }
    dx[0] = x[1];
    dx[1] = -p[0] * x[0] + u[0];
    Ok(())
}

fn outputs(
    _t: f64,
    x: &[f64],
    _ud: &[f64],
    p: &[f64],
    _u: &[f64],
    y: &mut [f64],
) -> Result<(), EvalError> {
    y[0] = 0.5 * x[1] * x[1] + 0.5 * p[0] * x[0] * x[0];
    Ok(())
}

fn derived(p: &mut [f64]) {
    p[1] = 2.0 * p[0];
}

/// The model table the FFI module reads in this crate's own tests (an FMU's crate
/// defines its own; `no_mangle` is what the FFI module links against).
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
static KANESIM_FMU_MODEL: Model = Model {
    name: "oscillator",
    guid: "{00000000-0000-0000-0000-000000000000}",
    n_speeds: 1,
    n_outputs: 1,
    param_starts: &[4.0, 8.0],
    param_calculated: &[false, true],
    input_starts: &[0.0],
    state_starts: &[1.0, 0.0],
    derived,
    rhs,
    outputs,
};

fn model() -> &'static Model {
    &KANESIM_FMU_MODEL
}

#[test]
fn value_references_cover_every_variable_once() {
    let layout = model().layout();
    assert_eq!(
        layout,
        Layout {
            n_states: 2,
            n_params: 2,
            n_inputs: 1,
            n_outputs: 1
        }
    );
    let names: Vec<VarRef> = (0..8).filter_map(|vr| layout.resolve(vr)).collect();
    assert_eq!(
        names,
        [
            VarRef::State(0),
            VarRef::State(1),
            VarRef::Derivative(0),
            VarRef::Derivative(1),
            VarRef::Param(0),
            VarRef::Param(1),
            VarRef::Input(0),
            VarRef::Output(0),
        ]
    );
    for (vr, var) in names.iter().enumerate() {
        assert_eq!(layout.reference(*var), vr as u32);
    }
}

#[test]
fn setting_a_parameter_recomputes_the_calculated_one_which_cannot_be_set() {
    let mut inst = Instance::new(model(), FmuKind::ModelExchange);
    inst.set(4, 9.0).unwrap();
    assert_eq!(inst.get(5).unwrap(), 18.0);
    let err = inst.set(5, 1.0).unwrap_err();
    assert!(
        err.message.contains("calculated parameter"),
        "{}",
        err.message
    );
    assert!(inst.set(7, 1.0).is_err(), "an output is not settable");
    assert!(inst.get(99).is_err());
}

#[test]
fn derivatives_and_outputs_follow_the_state() {
    let mut inst = Instance::new(model(), FmuKind::ModelExchange);
    inst.set(6, 0.5).unwrap();
    inst.set_states(&[2.0, 3.0]).unwrap();
    assert_eq!(inst.derivatives().unwrap(), &[3.0, -4.0 * 2.0 + 0.5]);
    assert_eq!(inst.get(7).unwrap(), 0.5 * 9.0 + 0.5 * 4.0 * 4.0);
    assert!(inst.set_states(&[1.0]).is_err());
}

#[test]
fn a_failing_evaluation_is_an_error_not_a_panic() {
    let mut inst = Instance::new(model(), FmuKind::ModelExchange);
    inst.set(4, -1.0).unwrap();
    let err = inst.derivatives().unwrap_err();
    assert!(
        err.message.contains("not positive definite"),
        "{}",
        err.message
    );
}

#[test]
fn co_simulation_steps_follow_the_closed_form_solution() {
    let mut inst = Instance::new(model(), FmuKind::CoSimulation);
    inst.setup_experiment(Some(1e-10), 0.0).unwrap();
    inst.enter(Phase::Initialization).unwrap();
    inst.enter(Phase::Running).unwrap();
    let h = 0.01;
    for k in 0..100 {
        do_step(&mut inst, f64::from(k) * h, h).unwrap();
    }
    // q = cos(2 t), u = -2 sin(2 t) from q(0) = 1, u(0) = 0 with k = 4.
    let t = inst.time;
    assert!((t - 1.0).abs() < 1e-12);
    assert!(
        (inst.states[0] - (2.0 * t).cos()).abs() < 1e-8,
        "{:?}",
        inst.states
    );
    assert!(
        (inst.states[1] + 2.0 * (2.0 * t).sin()).abs() < 1e-8,
        "{:?}",
        inst.states
    );
}

#[test]
fn input_rates_extrapolate_the_input_over_a_step() {
    // k tiny: q'' ≈ F(t) = F0 + F' t, so u(h) ≈ F0 h + F' h² / 2.
    let mut inst = Instance::new(model(), FmuKind::CoSimulation);
    inst.set(4, 1e-12).unwrap();
    inst.set_states(&[0.0, 0.0]).unwrap();
    inst.enter(Phase::Initialization).unwrap();
    inst.enter(Phase::Running).unwrap();
    inst.set(6, 1.0).unwrap();
    inst.input_rates[0] = 2.0;
    do_step(&mut inst, 0.0, 0.5).unwrap();
    assert!(
        (inst.states[1] - (0.5 + 0.25)).abs() < 1e-9,
        "{:?}",
        inst.states
    );
    assert!((inst.inputs[0] - 2.0).abs() < 1e-15);
}

#[test]
fn the_state_machine_refuses_steps_out_of_order() {
    let mut inst = Instance::new(model(), FmuKind::CoSimulation);
    assert!(
        do_step(&mut inst, 0.0, 0.1).is_err(),
        "before initialization"
    );
    inst.enter(Phase::Initialization).unwrap();
    inst.enter(Phase::Running).unwrap();
    assert!(
        do_step(&mut inst, 0.5, 0.1).is_err(),
        "not at the instance's time"
    );
    assert!(do_step(&mut inst, 0.0, -0.1).is_err(), "negative step");
    assert!(inst.enter(Phase::Initialization).is_err());
}
