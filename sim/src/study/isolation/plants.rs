//! The plants of the scenarios: the platform under sinusoidal mount motion (the table's
//! excitation, and the closed-form checks).

use crate::model::Model;
use crate::simulate::SimOptions;

use super::closed_loop::Plant;
use super::platform::{self, PlatformSource, SineMotion};

/// The platform, its mount moving sinusoidally from `t = 0` under a payload at rest.
#[derive(Clone, Debug)]
pub struct SinePlant {
    /// The platform model.
    pub source: PlatformSource,
    /// The mount motion.
    pub motion: SineMotion,
    /// Parameter overrides applied after the motion (SI).
    pub overrides: Vec<(String, f64)>,
    /// Scenario length (s).
    pub t_end: f64,
}

impl Plant for SinePlant {
    fn open(&self) -> Result<Box<dyn Model>, String> {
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
