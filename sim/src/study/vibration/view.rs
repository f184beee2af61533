//! `view.html` of the vibration study: the main case's motion in 3D, the page of
//! `kanesim animate` ([`crate::animate`]).

use crate::study::StudyError;

use super::{VibrationStudy, runs};

/// The file's name.
pub const FILE: &str = "view.html";

/// The case whose motion the page shows.
pub const CASE: &str = "main_rotor_only";

/// How long the page shows (s) from the case's start (on its periodic orbit): 5.7 turns
/// of the rotor.
pub const T_END: f64 = 0.2;

/// Its sample interval (s): 8 degrees of rotor turn.
pub const DT: f64 = 2e-4;

/// The page of the main case's motion, rerun from its start (the same model, values and
/// integrator) over [`T_END`]; `None` when the case did not run.
pub fn page(study: &VibrationStudy) -> Result<Option<String>, StudyError> {
    let Some(case) = study.case(CASE) else {
        return Ok(None);
    };
    let mut model = runs::open(&study.config.model, &case.run.spec.overrides)?;
    model.values_mut().initial = case.run.x0.clone();
    let opts = crate::simulate::SimOptions {
        t0: 0.0,
        t_end: T_END,
        dt_out: DT,
        integrator: runs::integrator(),
        progress: false,
        signals: Vec::new(),
        input_series: Vec::new(),
    };
    Ok(Some(crate::animate::simulated_page(model.as_mut(), &opts)?))
}
