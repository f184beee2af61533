//! The camera platform as the isolation study uses it: the model (compiled in, or a file
//! given by the user), its parameter and input names, and one simulation of it under a
//! prescribed damping schedule with the camera's motion taken from the result.

use crate::integrate::Options;
use crate::model::{EngineChoice, Model, load, load_source};
use crate::simulate::{SimOptions, Trajectory, simulate_with};
use crate::study::StudyError;

/// The platform model's file, as compiled into the binary.
pub const MODEL_FILE: &str = "models/vision_platform.mdl";

/// The platform model's text as compiled in, so that the study runs from any directory
/// (and through the generated code: the text hashes to its registry entry).
pub fn model_text() -> Result<String, StudyError> {
    crate::study::builtin::default_text(MODEL_FILE)
}

/// The names the study reads from and writes to the platform model.
pub mod names {
    /// Lateral and vertical damping inputs (N s/m).
    pub const DAMPING: [&str; 2] = ["C_y", "C_z"];
    /// Isolator stiffnesses, lateral and vertical (N/m).
    pub const STIFFNESS: [&str; 2] = ["k_y", "k_z"];
    /// Amplitudes of the sinusoidal mount motion (m).
    pub const AMPLITUDE: [&str; 2] = ["A_y", "A_z"];
    /// Angular frequencies of the sinusoidal mount motion (rad/s).
    pub const ANGULAR_FREQUENCY: [&str; 2] = ["w_y", "w_z"];
    /// The recorded mount motion, lateral and vertical (signals).
    pub const RECORDED: [&str; 2] = ["y_rec", "z_rec"];
    /// The recorded mount attitude: yaw, pitch, roll (signals, rad).
    pub const RECORDED_ATTITUDE: [&str; 3] = ["psi_rec", "theta_rec", "phi_rec"];
    /// The gravitational acceleration (m/s²).
    pub const GRAVITY: &str = "g";
    /// Total payload mass (kg), a derived parameter.
    pub const PAYLOAD_MASS: &str = "m_tot";
    /// Camera position (m, inertial).
    pub const CAMERA: [&str; 2] = ["y_cam", "z_cam"];
    /// Camera acceleration (m/s², inertial).
    pub const CAMERA_ACC: [&str; 2] = ["ay_cam", "az_cam"];
    /// Mount position (m).
    pub const MOUNT: [&str; 2] = ["y_mount", "z_mount"];
    /// Line-of-sight angles: pan and tilt (rad).
    pub const LOS: [&str; 2] = ["los_pan", "los_tilt"];
    /// Isolator strokes (m).
    pub const STROKE: [&str; 2] = ["stroke_y", "stroke_z"];
    /// Damper forces (N).
    pub const DAMPER_FORCE: [&str; 2] = ["f_damp_y", "f_damp_z"];
    /// Absolute velocity of the isolated base (m/s).
    pub const BASE_VELOCITY: [&str; 2] = ["vy_base", "vz_base"];
    /// Relative (isolator) speeds (m/s).
    pub const STROKE_RATE: [&str; 2] = ["v_sy", "v_sz"];
}

/// Where the platform model comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PlatformSource {
    /// The model compiled into the binary ([`model_text`]).
    Builtin,
    /// A model file given by the user.
    File(std::path::PathBuf),
}

impl PlatformSource {
    /// Loads the model (generated engine when the text was compiled in).
    pub fn open(&self) -> Result<Box<dyn Model>, StudyError> {
        match self {
            PlatformSource::Builtin => load_source(&model_text()?, MODEL_FILE, EngineChoice::Auto),
            PlatformSource::File(p) => load(p, EngineChoice::Auto),
        }
        .map_err(StudyError::from)
    }

    /// The text of the model, for hashing into the table's provenance.
    pub fn text(&self) -> Result<String, StudyError> {
        match self {
            PlatformSource::Builtin => model_text(),
            PlatformSource::File(p) => {
                modeldsl::read_model_text(p).map_err(|source| StudyError::Read {
                    path: p.clone(),
                    source,
                })
            }
        }
    }
}

/// Sets a parameter or input by name, with the model's name in the error.
pub fn set(model: &mut dyn Model, name: &str, value: f64) -> Result<(), StudyError> {
    let ir = model.ir().clone();
    Ok(model.values_mut().set(&ir, name, value)?)
}

/// A parameter's current value by name.
pub fn param(model: &dyn Model, name: &str) -> Result<f64, StudyError> {
    let ir = model.ir();
    let i = ir.param_index(name).ok_or_else(|| {
        format!(
            "model `{}` has no parameter `{name}` (the isolation study needs it)",
            ir.name
        )
    })?;
    Ok(model.values().params[i])
}

/// Index of an input by name.
pub fn input_index(model: &dyn Model, name: &str) -> Result<usize, StudyError> {
    model.ir().input_index(name).ok_or_else(|| {
        StudyError::Failed(format!(
            "model `{}` has no input `{name}` (the isolation study needs it)",
            model.ir().name
        ))
    })
}

/// The integrator settings of every platform run: Dormand–Prince 5(4) at rtol 1e-8.
pub fn integrator() -> Options {
    Options {
        method: crate::integrate::Method::Dopri5,
        rtol: 1e-8,
        atol: 1e-11,
        max_steps: 2_000_000,
        ..Options::default()
    }
}

/// The mount's sinusoidal motion per axis: `(amplitude m, frequency Hz)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SineMotion {
    /// Lateral amplitude (m) and frequency (Hz).
    pub y: (f64, f64),
    /// Vertical amplitude (m) and frequency (Hz).
    pub z: (f64, f64),
}

impl SineMotion {
    /// Sets the model's amplitude and angular-frequency parameters, and starts the payload
    /// at rest in space: the mount `A sin(w t)` moves at `A w` from `t = 0` on, so the
    /// isolator's relative speeds start at `-A w` (the vibration sets in suddenly under a
    /// payload that was still).
    pub fn apply(&self, model: &mut dyn Model) -> Result<(), StudyError> {
        for (axis, (a, f)) in [self.y, self.z].into_iter().enumerate() {
            let w = 2.0 * std::f64::consts::PI * f;
            set(model, names::AMPLITUDE[axis], a)?;
            set(model, names::ANGULAR_FREQUENCY[axis], w)?;
            set(model, names::STROKE_RATE[axis], -a * w)?;
        }
        Ok(())
    }
}

/// Damping per axis (N s/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping {
    /// Lateral damper.
    pub y: f64,
    /// Vertical damper.
    pub z: f64,
}

impl Damping {
    /// The same damping on both axes (the paper's single C).
    pub fn both(c: f64) -> Self {
        Damping { y: c, z: c }
    }
}

/// Simulation settings for a platform run over `[t0, t_end]` sampled every `dt_out`.
pub fn sim_options(t0: f64, t_end: f64, dt_out: f64) -> SimOptions {
    SimOptions {
        t0,
        t_end,
        dt_out,
        integrator: integrator(),
        progress: false,
        signals: Vec::new(),
        input_series: Vec::new(),
    }
}

/// Simulates `model` from its initial state as `opts` says, starting with `initial`
/// damping; at each of `switch_times` `decide(t, trajectory so far)` may return a new
/// damping, held until the next switch (the integrator restarts there).
pub fn run_scheduled(
    model: &mut dyn Model,
    opts: &SimOptions,
    initial: Damping,
    switch_times: &[f64],
    mut decide: impl FnMut(f64, &Trajectory) -> Option<Damping>,
) -> Result<Trajectory, StudyError> {
    let inputs = [
        input_index(model, names::DAMPING[0])?,
        input_index(model, names::DAMPING[1])?,
    ];
    model.values_mut().inputs[inputs[0]] = initial.y;
    model.values_mut().inputs[inputs[1]] = initial.z;
    simulate_with(model, opts, switch_times, |t, _, traj| {
        decide(t, traj).map(|d| vec![(inputs[0], d.y), (inputs[1], d.z)])
    })
    .map_err(|e| StudyError::Failed(format!("the platform simulation failed: {e}")))
}
