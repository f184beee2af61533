//! The plants of the scenarios: the platform under sinusoidal mount motion (the table's
//! excitation, and the closed-form checks), and the platform riding on the helicopter
//! (the coupled model). The platform under recorded motion is in [`super::scenarios`].

use crate::model::{EngineChoice, Model, load_source};
use crate::simulate::SimOptions;
use crate::study::StudyError;

use super::closed_loop::Plant;
use super::platform::{self, PlatformSource, SineMotion};

/// The platform, its mount moving sinusoidally from `t = 0` under a payload at rest.
#[derive(Clone, Debug)]
pub struct SinePlant {
    /// The platform model.
    pub source: PlatformSource,
    /// The mount motion.
    pub motion: SineMotion,
    /// Parameter overrides (SI), applied before the motion.
    pub overrides: Vec<(String, f64)>,
    /// Scenario length (s).
    pub t_end: f64,
}

impl Plant for SinePlant {
    fn open(&self) -> Result<Box<dyn Model>, StudyError> {
        let mut model = self.source.open()?;
        for (name, value) in &self.overrides {
            platform::set(model.as_mut(), name, *value)?;
        }
        self.motion.apply(model.as_mut())?;
        Ok(model)
    }

    fn options(&self, t0: f64, t_end: f64, dt_out: f64) -> SimOptions {
        platform::sim_options(t0, t_end, dt_out)
    }

    fn t_end(&self) -> f64 {
        self.t_end
    }
}

/// The coupled model's file, as compiled into the binary.
pub const COUPLED_FILE: &str = "models/calibre3_camera.mdl";

/// The coupled model's text (the platform riding on the Calibre 3), as compiled in.
pub fn coupled_text() -> Result<String, StudyError> {
    crate::study::builtin::default_text(COUPLED_FILE)
}

/// The platform riding on the free helicopter (`models/calibre3_camera.mdl`, always the
/// compiled-in text), started from rest with the rotor at speed, the vehicle's drift
/// removed as in the vibration study, and the payload moving with its mount.
#[derive(Clone, Debug)]
pub struct CoupledPlant {
    /// Parameter overrides (SI), e.g. the imbalance or a rotor speed change.
    pub overrides: Vec<(String, f64)>,
    /// The initial state with the drift removed.
    pub initial: Vec<f64>,
    /// Scenario length (s).
    pub t_end: f64,
}

impl CoupledPlant {
    /// The plant with `overrides`, its initial state computed once.
    pub fn new(overrides: Vec<(String, f64)>, t_end: f64) -> Result<Self, StudyError> {
        let mut plant = CoupledPlant {
            overrides,
            initial: Vec::new(),
            t_end,
        };
        let mut model = plant.configured()?;
        let omega = platform::param(model.as_ref(), "Omega")?;
        let mut x0 = model.values().initial.clone();
        crate::study::helicopter::steady::remove_drift_of(
            model.as_mut(),
            &mut x0,
            2.0 * std::f64::consts::PI / omega,
        )?;
        // The payload moving with its mount: the isolator's relative speeds stay 0.
        plant.initial = x0;
        Ok(plant)
    }

    fn configured(&self) -> Result<Box<dyn Model>, StudyError> {
        let mut model = load_source(&coupled_text()?, COUPLED_FILE, EngineChoice::Auto)
            .map_err(StudyError::from)?;
        for (name, value) in &self.overrides {
            platform::set(model.as_mut(), name, *value)?;
        }
        Ok(model)
    }
}

impl Plant for CoupledPlant {
    fn open(&self) -> Result<Box<dyn Model>, StudyError> {
        let mut model = self.configured()?;
        model.values_mut().initial = self.initial.clone();
        Ok(model)
    }

    fn options(&self, t0: f64, t_end: f64, dt_out: f64) -> SimOptions {
        platform::sim_options(t0, t_end, dt_out)
    }

    fn t_end(&self) -> f64 {
        self.t_end
    }
}
