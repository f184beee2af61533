//! `view.html` of the isolation study: the camera platform riding on the hovering
//! helicopter (the coupled `paper_coupled` scenario under the ANFIS schedule) in 3D, the
//! page of `kanesim animate` ([`crate::animate`]).

use super::IsolationStudy;
use super::closed_loop::{Plant, Strategy};
use super::scenarios::Drive;
use crate::animate::{MAX_FRAMES, Window};
use crate::study::StudyError;

/// The file's name.
pub const FILE: &str = "view.html";

/// The scenario whose motion the page shows.
pub const SCENARIO: &str = "paper_coupled";

/// The strategy whose run the page shows.
pub const STRATEGY: Strategy = Strategy::Anfis;

/// How long the page shows from the scenario's start (s): 28 turns of the rotor and
/// five periods of the isolator's lateral mode.
pub const T_END: f64 = 1.0;

/// The page of the main scenario's run; `None` when the scenario or the run is missing.
pub fn page(study: &IsolationStudy) -> Result<Option<String>, StudyError> {
    let Some(scenario) = study.scenario(SCENARIO) else {
        return Ok(None);
    };
    let (Drive::Coupled(plant), Some(run)) = (&scenario.scenario.drive, scenario.run(STRATEGY))
    else {
        return Ok(None);
    };
    let model = plant.open()?;
    let window = Window {
        from: None,
        to: Some(T_END),
        max_frames: MAX_FRAMES,
    };
    Ok(Some(crate::animate::trajectory_page(
        model.as_ref(),
        &run.trajectory,
        &window,
    )?))
}
