//! The steady state of the driven helicopter: the rotor period, whether the fuselage is
//! supported, the removal of a free vehicle's drift, and the periodic orbit the cases
//! start from.

use crate::integrate::Options;
use crate::model::Model;
use crate::study::StudyError;

use super::names;
use super::runs::{integrator, state_index};
use crate::linear::periodic::{OrbitSets, PeriodicOrbit, find_periodic, sample_period};

/// The rotor period: one main-rotor revolution, or a whole number of them when the tail
/// rotor turns at a rational multiple (up to 1/8 revolution steps) of the main rotor.
pub fn period(omega: f64, omega_t: f64) -> Result<f64, StudyError> {
    let base = 2.0 * std::f64::consts::PI / omega;
    if omega_t == 0.0 {
        return Ok(base);
    }
    let ratio = omega_t / omega;
    for q in 1..=8u32 {
        let p = ratio * f64::from(q);
        if (p - p.round()).abs() < 1e-6 {
            return Ok(base * f64::from(q));
        }
    }
    Err(StudyError::Failed(format!(
        "the tail to main rotor speed ratio {ratio} is not a simple fraction: the model is not periodic, use --start rest"
    )))
}

/// Whether the switch parameter `name` of the model is on (present and not zero).
fn switched_on(model: &dyn Model, name: &str) -> bool {
    model
        .ir()
        .param_index(name)
        .is_some_and(|i| model.values().params[i] != 0.0)
}

/// Whether the model's fuselage stands on its skids: a parameter `support`
/// ([`names::SUPPORT`]) that is not zero. A supported fuselage has no neutral rigid-body
/// motion: nothing drifts, and its whole state repeats on a periodic orbit. A model
/// without the parameter is free.
pub fn supported(model: &dyn Model) -> bool {
    switched_on(model, names::SUPPORT)
}

/// Whether a flight controller holds the free fuselage's attitude: a parameter `ctrl`
/// ([`names::CTRL`]) that is not zero. A held attitude repeats on a periodic orbit and is
/// solved for; only the position of a free vehicle stays neutral.
pub fn attitude_held(model: &dyn Model) -> bool {
    switched_on(model, names::CTRL)
}

/// Removes the drift of a model with the Calibre 3 fuselage from the initial state `x0`
/// (see [`remove_drift`]), `period` being one rotor revolution; the study's integrator.
/// A supported fuselage ([`supported`]) does not drift: `x0` is left alone.
pub fn remove_drift_of(
    model: &mut dyn Model,
    x0: &mut [f64],
    period: f64,
) -> Result<(), StudyError> {
    if supported(model) {
        return Ok(());
    }
    let vel = [
        state_index(model, names::FUSELAGE_SPEEDS[0])?,
        state_index(model, names::FUSELAGE_SPEEDS[1])?,
        state_index(model, names::FUSELAGE_SPEEDS[2])?,
    ];
    remove_drift(model, x0, &vel, period, &integrator())
}

/// Removes the vehicle's linear momentum: the mean fuselage velocity over the first
/// period (the velocity of the system's mass centre on a periodic orbit) is subtracted
/// from the initial fuselage velocity, so that the vehicle hovers in place instead of
/// drifting.
fn remove_drift(
    model: &mut dyn Model,
    x0: &mut [f64],
    vel: &[usize; 3],
    period: f64,
    opts: &Options,
) -> Result<(), StudyError> {
    let samples = sample_period(model, x0, period, 64, opts)?;
    // The mean of equally spaced samples of a periodic function, end point left out.
    let kept = &samples[..samples.len() - 1];
    for &i in vel {
        x0[i] -= kept.iter().map(|x| x[i]).sum::<f64>() / kept.len() as f64;
    }
    Ok(())
}

/// The periodic orbit of period `period` near `x0`. A free fuselage: every state but the
/// fuselage position repeats, and the fuselage attitude is pinned (the neutral families of
/// a free vehicle) unless a controller holds it. A supported one: the whole state repeats
/// and is solved for.
pub fn steady_orbit(
    model: &mut dyn Model,
    x0: &[f64],
    period: f64,
) -> Result<PeriodicOrbit, StudyError> {
    let sets = orbit_sets(model)?;
    Ok(find_periodic(
        model,
        x0,
        &sets.repeat,
        &sets.unknown,
        period,
        &integrator(),
        1e-9,
        14,
    )?)
}

/// The sets of [`steady_orbit`] for a model with the Calibre 3 fuselage.
fn orbit_sets(model: &dyn Model) -> Result<OrbitSets, StudyError> {
    let n_states = 2 * model.n_speeds();
    if supported(model) {
        let all: Vec<usize> = (0..n_states).collect();
        return Ok(OrbitSets {
            repeat: all.clone(),
            unknown: all,
        });
    }
    let pos: Vec<usize> = names::FUSELAGE_POSITION
        .iter()
        .map(|c| state_index(model, c))
        .collect::<Result<_, _>>()?;
    let angles: Vec<usize> = names::ANGLES
        .iter()
        .map(|c| state_index(model, c))
        .collect::<Result<_, _>>()?;
    let repeat: Vec<usize> = (0..n_states).filter(|i| !pos.contains(i)).collect();
    if attitude_held(model) {
        return Ok(OrbitSets {
            repeat: repeat.clone(),
            unknown: repeat,
        });
    }
    let unknown = repeat
        .iter()
        .copied()
        .filter(|i| !angles.contains(i))
        .collect();
    Ok(OrbitSets { repeat, unknown })
}
