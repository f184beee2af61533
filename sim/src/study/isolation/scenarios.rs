//! The scenarios of the closed loop: the mount motion each one drives the platform with.
//!
//! - `paper_free`: the hovering Calibre 3 (free fuselage, attitude held by its flight
//!   controller) started from rest at the largest imbalance that keeps its pitch and roll
//!   below 5° ([`free_drive`]; the paper's 161 g would tumble it), the motion of its
//!   camera mount point, lateral and vertical;
//! - `realistic`: the same with a realistic imbalance (5 g more on one blade);
//! - `two_tone`: a synthetic mount motion whose frequencies switch half-way;
//! - `paper_coupled`: the `paper_free` case with the platform riding on the helicopter
//!   (`models/calibre3_camera.mdl`), reacting back on it;
//! - `speed_step`: coupled, the main rotor's speed changing from 150 to 178 rad/s.
//!
//! A one-way motion is sampled at 1 kHz and bound to the platform model's signals
//! `y_rec`, `z_rec` (cubic spline); the payload starts moving with its mount (the
//! isolator's relative speeds 0), as it does on a vehicle that was already vibrating.

use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

use crate::model::Model;
use crate::signal::{Interp, Series, SignalBinding};
use crate::simulate::SimOptions;
use crate::study::StudyError;
use crate::study::helicopter::runs::{Axis, Point, Quantity, RunSpec, SignalId, Start, run};

use super::closed_loop::Plant;
use super::metrics::detrend;
use super::plants::CoupledPlant;
use super::platform::{self, PlatformSource, names};

/// A recorded (or synthetic) mount motion.
#[derive(Clone, Debug)]
pub struct MountRecord {
    /// Sample times (s), from 0.
    pub t: Vec<f64>,
    /// Lateral displacement (m), 0 at `t = 0`.
    pub y: Vec<f64>,
    /// Vertical displacement (m), 0 at `t = 0`.
    pub z: Vec<f64>,
    /// The helicopter's largest pitch or roll over the record (rad); `None` for a
    /// synthetic motion.
    pub max_attitude_rad: Option<f64>,
    /// The mount's attitude (rad): yaw, pitch and roll (the fuselage's 3-2-1 angles) about
    /// their least-squares lines, from 0 at `t = 0`; `None` for a motion without one.
    pub attitude: Option<[Vec<f64>; 3]>,
}

impl MountRecord {
    /// The record's length (s).
    pub fn duration(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }
}

/// What moves the platform's mount.
#[derive(Clone, Debug)]
pub enum Drive {
    /// A recorded (or synthetic) motion, one-way.
    Recorded(MountRecord),
    /// The helicopter itself, the platform riding on it (coupled).
    Coupled(CoupledPlant),
}

/// A scenario: its name in `summary.json`, a title and what drives the mount.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Identifier (`paper`, `realistic`, `two_tone`, `paper_coupled`, `speed_step`).
    pub name: String,
    /// One-line description.
    pub title: String,
    /// What moves the mount.
    pub drive: Drive,
}

/// The Calibre 3 camera mount's lateral and vertical motion, started from rest with the
/// parameter values `sets` (`--set`) and then the second blade's mass `mb2`, over `t_end` seconds at `dt`: the inertial position of the
/// fuselage's camera point less its least-squares line (the free vehicle drifts: that is
/// no vibration), shifted to start at 0.
pub fn calibre3_mount(
    helicopter: &Path,
    sets: &[(String, f64)],
    mb2: f64,
    t_end: f64,
    dt: f64,
) -> Result<MountRecord, StudyError> {
    let own = [("Mb2".to_string(), mb2), ("Omega_t".to_string(), 0.0)];
    let spec = RunSpec {
        name: format!("Mb2 = {mb2} kg"),
        overrides: sets.iter().cloned().chain(own).collect(),
        start: Start::Rest,
        t_end,
        dt_out: dt,
        find_orbit: false,
    };
    let r = run(helicopter, &spec, 0.0)?;
    let axis = |axis: Axis| {
        let s = r.signal(SignalId {
            point: Point::Camera,
            quantity: Quantity::Position,
            axis,
        });
        from_zero(&detrend(&r.t, s))
    };
    let max_abs = |name: &str| {
        r.angle(name)
            .map_or(0.0, |v| v.iter().fold(0.0f64, |m, a| m.max(a.abs())))
    };
    let angle = |name: &str| -> Result<Vec<f64>, StudyError> {
        let v = r
            .angle(name)
            .ok_or_else(|| format!("the helicopter run has no angle `{name}`"))?;
        Ok(from_zero(&detrend(&r.t, v)))
    };
    Ok(MountRecord {
        t: r.t.clone(),
        y: axis(Axis::Y),
        z: axis(Axis::Z),
        max_attitude_rad: Some(max_abs("fuselage_pitch").max(max_abs("fuselage_roll"))),
        attitude: Some([
            angle("fuselage_yaw")?,
            angle("fuselage_pitch")?,
            angle("fuselage_roll")?,
        ]),
    })
}

/// `x` shifted to start at 0.
fn from_zero(x: &[f64]) -> Vec<f64> {
    let x0 = x.first().copied().unwrap_or(0.0);
    x.iter().map(|v| v - x0).collect()
}

/// The largest pitch or roll the paper-like drive may reach (degrees): beyond a few
/// degrees the hovering helicopter is no longer a vibrating vehicle but a tumbling one.
pub const MAX_ATTITUDE_DEG: f64 = 5.0;

/// The `paper_free` drive: the hovering fuselage at the largest imbalance whose pitch and
/// roll stay below [`MAX_ATTITUDE_DEG`] over the run, and how it was found.
#[derive(Clone, Debug)]
pub struct FreeDrive {
    /// The second blade's mass chosen (kg).
    pub mb2: f64,
    /// The imbalance Mb2 − Mb (kg).
    pub imbalance_kg: f64,
    /// Every imbalance tried (kg) with the largest attitude it gave (degrees), in order.
    pub tries: Vec<(f64, f64)>,
    /// The mount motion at the chosen imbalance.
    pub mount: MountRecord,
}

/// Finds the [`FreeDrive`]. At these amplitudes the attitude is close to linear in the
/// imbalance, so the first try scales the reference run's imbalance (`reference`, at
/// `reference_kg` over `mb`) to 95 % of the limit; a try over the limit is scaled down by
/// the same rule, at most four times.
pub fn free_drive(
    helicopter: &Path,
    sets: &[(String, f64)],
    mb: f64,
    reference_kg: f64,
    reference: &MountRecord,
    t_end: f64,
    dt: f64,
) -> Result<FreeDrive, StudyError> {
    let limit = MAX_ATTITUDE_DEG;
    let attitude = |m: &MountRecord| m.max_attitude_rad.unwrap_or(f64::NAN).to_degrees();
    let mut tries = vec![(reference_kg, attitude(reference))];
    let mut imbalance = reference_kg;
    let mut last = attitude(reference);
    for _ in 0..4 {
        if last.is_nan() || last <= 0.0 {
            return Err(StudyError::Failed(format!(
                "the hovering helicopter does not move in attitude at {} g: no imbalance to scale",
                imbalance * 1e3
            )));
        }
        imbalance *= 0.95 * limit / last;
        let mount = calibre3_mount(helicopter, sets, mb + imbalance, t_end, dt)?;
        last = attitude(&mount);
        tries.push((imbalance, last));
        if last < limit {
            return Ok(FreeDrive {
                mb2: mb + imbalance,
                imbalance_kg: imbalance,
                tries,
                mount,
            });
        }
    }
    Err(StudyError::Failed(format!(
        "no imbalance keeps pitch and roll below {limit} degrees after {} tries: {tries:?}",
        tries.len() - 1
    )))
}

/// A synthetic two-tone mount motion: lateral `f_y` then `f_y2`, vertical `f_z` then
/// `f_z2`, switching at `t_switch`, amplitude `a` on both axes, phase-continuous.
pub fn two_tone(
    a: f64,
    (f_y, f_y2): (f64, f64),
    (f_z, f_z2): (f64, f64),
    t_switch: f64,
    t_end: f64,
    dt: f64,
) -> MountRecord {
    let n = (t_end / dt).round() as usize;
    let t: Vec<f64> = (0..=n).map(|k| k as f64 * dt).collect();
    let tone = |f1: f64, f2: f64| -> Vec<f64> {
        t.iter()
            .map(|&s| {
                let phase = if s < t_switch {
                    2.0 * PI * f1 * s
                } else {
                    2.0 * PI * (f1 * t_switch + f2 * (s - t_switch))
                };
                a * phase.sin()
            })
            .collect()
    };
    MountRecord {
        y: tone(f_y, f_y2),
        z: tone(f_z, f_z2),
        t,
        max_attitude_rad: None,
        attitude: None,
    }
}

/// The platform driven by a recorded mount motion through its signals. A record with an
/// attitude turns the mount too, and the platform's gravity is off: in the hovering
/// helicopter, gravity balanced by the thrust, the payload feels no weight that turns with
/// the fuselage's attitude (the helicopter runs and the coupled model have it off too).
#[derive(Clone, Debug)]
pub struct RecordedPlant {
    /// The platform model.
    pub source: PlatformSource,
    /// The motion bound to the signals `y_rec`, `z_rec` and, with an attitude, `psi_rec`,
    /// `theta_rec`, `phi_rec`.
    pub bindings: Vec<SignalBinding>,
    /// Whether the record turns the mount (and the platform's gravity is off).
    pub turns: bool,
    /// Scenario length (s): the record's.
    pub t_end: f64,
}

impl RecordedPlant {
    /// The plant for `mount`, splined.
    pub fn new(source: PlatformSource, mount: &MountRecord) -> Result<Self, StudyError> {
        let model = source.open()?;
        let mut bindings = Vec::new();
        let mut records: Vec<(&str, &Vec<f64>)> = vec![
            (names::RECORDED[0], &mount.y),
            (names::RECORDED[1], &mount.z),
        ];
        if let Some(attitude) = &mount.attitude {
            records.extend(
                names::RECORDED_ATTITUDE
                    .iter()
                    .copied()
                    .zip(attitude.iter()),
            );
        }
        for (name, v) in records {
            let series = Series::new(mount.t.clone(), v.clone(), Interp::Cubic)
                .map_err(|e| format!("the mount record: {e}"))?;
            let signal = model
                .ir()
                .signals
                .iter()
                .position(|s| s.name == name)
                .ok_or_else(|| StudyError::Missing {
                    model: "platform",
                    what: "signal",
                    name: name.to_string(),
                })?;
            bindings.push(SignalBinding {
                signal,
                series: Arc::new(series),
            });
        }
        Ok(RecordedPlant {
            source,
            bindings,
            turns: mount.attitude.is_some(),
            t_end: mount.duration(),
        })
    }
}

impl Plant for RecordedPlant {
    fn open(&self) -> Result<Box<dyn Model>, StudyError> {
        let mut model = self.source.open()?;
        for axis in 0..2 {
            platform::set(model.as_mut(), names::AMPLITUDE[axis], 0.0)?;
            platform::set(model.as_mut(), names::STROKE_RATE[axis], 0.0)?;
        }
        if self.turns {
            platform::set(model.as_mut(), names::GRAVITY, 0.0)?;
        }
        Ok(model)
    }

    fn options(&self, t0: f64, t_end: f64, dt_out: f64) -> SimOptions {
        let mut opts = platform::sim_options(t0, t_end, dt_out);
        opts.signals = self.bindings.clone();
        opts
    }

    fn t_end(&self) -> f64 {
        self.t_end
    }
}

#[cfg(test)]
#[path = "scenario_tests.rs"]
mod tests;
