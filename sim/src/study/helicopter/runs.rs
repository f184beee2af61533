//! One simulation of a helicopter study: a named set of parameter values, the starting
//! state (at rest, as in the paper, or on the periodic orbit), the run itself, and the
//! fuselage signals taken from it (the mass centre's and the camera mount's position and
//! acceleration, all model outputs).

use std::path::Path;

use crate::integrate::{Options, Stats};
use crate::model::Model;
use crate::simulate::{SimOptions, simulate};
use crate::study::StudyError;

use super::names;
use super::steady::{period, remove_drift_of, steady_orbit};
use crate::linear::periodic::PeriodicOrbit;

/// How a run starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// Everything at rest relative to the fuselage, the rotors already at speed (the
    /// paper's start): every mode the sudden start excites rings in the record.
    Rest,
    /// On the periodic orbit of the driven model (the steady state), found by shooting.
    Periodic,
}

impl Start {
    /// The lower-case name (`rest`, `periodic`).
    pub fn name(self) -> &'static str {
        match self {
            Start::Rest => "rest",
            Start::Periodic => "periodic",
        }
    }
}

impl std::str::FromStr for Start {
    type Err = crate::choice::UnknownChoice;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "rest" => Ok(Start::Rest),
            "periodic" => Ok(Start::Periodic),
            other => Err(crate::choice::UnknownChoice {
                what: "start",
                given: other.into(),
                expected: "rest or periodic",
            }),
        }
    }
}

/// What to run: parameter overrides on top of the model file's values.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSpec {
    /// Identifier (a case name, or a sweep point such as `mb2=0.2015`).
    pub name: String,
    /// Parameter values set by name (SI).
    pub overrides: Vec<(String, f64)>,
    /// How the run starts.
    pub start: Start,
    /// End time (s).
    pub t_end: f64,
    /// Sample interval (s).
    pub dt_out: f64,
    /// For a run started at rest: also search the periodic orbit of its parameters (its
    /// Floquet modes name lines and say whether the steady state is stable; a failure is
    /// recorded in [`Run::orbit_error`], not fatal). A periodic start always searches it.
    pub find_orbit: bool,
}

/// Where on the fuselage a signal is taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Point {
    /// The fuselage mass centre.
    MassCentre,
    /// The camera mount point.
    Camera,
}

impl Point {
    /// Both points, mass centre first.
    pub const ALL: [Point; 2] = [Point::MassCentre, Point::Camera];

    /// `cm` or `camera`.
    pub fn name(self) -> &'static str {
        match self {
            Point::MassCentre => "cm",
            Point::Camera => "camera",
        }
    }
}

/// What a signal measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Quantity {
    /// Inertial position (m).
    Position,
    /// Inertial acceleration (m/s²).
    Acceleration,
}

impl Quantity {
    /// Both quantities, position first.
    pub const ALL: [Quantity; 2] = [Quantity::Position, Quantity::Acceleration];

    /// `position` or `acceleration`.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Position => "position",
            Quantity::Acceleration => "acceleration",
        }
    }

    /// The SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Position => "m",
            Quantity::Acceleration => "m/s^2",
        }
    }
}

/// An inertial axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Axis {
    /// x.
    X,
    /// y.
    Y,
    /// z.
    Z,
}

impl Axis {
    /// The three axes in order.
    pub const ALL: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

    /// The axis letter.
    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::Y => "y",
            Axis::Z => "z",
        }
    }

    /// 0, 1, 2 for x, y, z: the component of a vector.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// A fuselage signal: the mass centre or the camera mount, position or acceleration,
/// one inertial axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct SignalId {
    /// Where it is taken.
    pub point: Point,
    /// What it measures.
    pub quantity: Quantity,
    /// Along which inertial axis.
    pub axis: Axis,
}

impl SignalId {
    /// The position of the fuselage mass centre along `axis`.
    pub fn cm_position(axis: Axis) -> Self {
        SignalId {
            point: Point::MassCentre,
            quantity: Quantity::Position,
            axis,
        }
    }

    /// Every signal, mass centre first, positions before accelerations.
    pub fn all() -> Vec<SignalId> {
        let mut v = Vec::new();
        for point in Point::ALL {
            for quantity in Quantity::ALL {
                for axis in Axis::ALL {
                    v.push(SignalId {
                        point,
                        quantity,
                        axis,
                    });
                }
            }
        }
        v
    }

    /// The axis letter.
    pub fn axis_name(self) -> &'static str {
        self.axis.name()
    }

    /// `cm` or `camera`.
    pub fn point_name(self) -> &'static str {
        self.point.name()
    }

    /// `position` or `acceleration`.
    pub fn quantity_name(self) -> &'static str {
        self.quantity.name()
    }

    /// The SI unit.
    pub fn unit(self) -> &'static str {
        self.quantity.unit()
    }

    /// The CSV column name, e.g. `x_cm`, `az_camera`.
    pub fn column(self) -> String {
        let prefix = match self.quantity {
            Quantity::Acceleration => "a",
            Quantity::Position => "",
        };
        format!("{prefix}{}_{}", self.axis_name(), self.point_name())
    }
}

/// What the skid contacts did over a whole run (from its first sample): present when the
/// model has the contact outputs ([`names::CONTACT_NORMALS`], [`names::CONTACT_UPLIFTS`])
/// and stands on its skids.
#[derive(Clone, Debug, PartialEq)]
pub struct Contacts {
    /// The largest height of a contact point above the ground (m).
    pub max_uplift_m: f64,
    /// The smallest normal force of a contact (N): never below 0 for contacts that only push.
    pub min_force_n: f64,
    /// The mean normal force of each contact (N), in the order of the names.
    pub mean_force_n: [f64; 4],
    /// The smallest normal force of each contact (N).
    pub min_force_each_n: [f64; 4],
    /// The first time a contact that carried load carries none (s); `None` when every
    /// loaded contact stays loaded.
    pub first_lift_off_s: Option<f64>,
}

/// The contact figures of a trajectory, when it has the contact columns.
fn contacts(traj: &crate::simulate::Trajectory, supported: bool) -> Option<Contacts> {
    if !supported {
        return None;
    }
    let normals: Vec<Vec<f64>> = names::CONTACT_NORMALS
        .iter()
        .map(|c| traj.series(c))
        .collect::<Option<_>>()?;
    let uplifts: Vec<Vec<f64>> = names::CONTACT_UPLIFTS
        .iter()
        .map(|c| traj.series(c))
        .collect::<Option<_>>()?;
    let fold = |v: &[f64], init: f64, f: fn(f64, f64) -> f64| v.iter().copied().fold(init, f);
    let mut mean_force_n = [0.0; 4];
    let mut min_force_each_n = [0.0; 4];
    for (k, n) in normals.iter().enumerate() {
        mean_force_n[k] = n.iter().sum::<f64>() / n.len().max(1) as f64;
        min_force_each_n[k] = fold(n, f64::INFINITY, f64::min);
    }
    // A contact lifts when it carried load and carries none: a run from rest starts with
    // the contacts touching the ground unloaded, which is no lift-off.
    let mut loaded = [false; 4];
    let first_lift_off_s = (0..traj.t.len())
        .find(|&k| {
            normals.iter().zip(loaded.iter_mut()).any(|(n, was)| {
                let lifted = *was && n[k] <= 0.0;
                *was |= n[k] > 0.0;
                lifted
            })
        })
        .map(|k| traj.t[k]);
    Some(Contacts {
        max_uplift_m: uplifts
            .iter()
            .map(|u| fold(u, 0.0, f64::max))
            .fold(0.0, f64::max),
        min_force_n: fold(&min_force_each_n, f64::INFINITY, f64::min),
        mean_force_n,
        min_force_each_n,
        first_lift_off_s,
    })
}

/// Motion figures over the analysed span (after the skipped start-up).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Motion {
    /// Largest |pitch| and |roll| of the fuselage (rad).
    pub max_pitch: f64,
    /// Largest |roll| (rad).
    pub max_roll: f64,
    /// Mean yaw rate (rad/s): a drift shifts every rotor line by `rate / 2π`.
    pub yaw_rate: f64,
    /// Largest |lag| angle of either main blade (rad).
    pub max_lag: f64,
    /// Largest |flap| angle of either main blade (rad).
    pub max_flap: f64,
    /// Largest |feather| angle of either main blade (rad).
    pub max_feather: f64,
    /// The first time the fuselage's pitch or roll exceeds [`TUMBLE_ANGLE`] (s), over the
    /// whole run: how fast a diverging case leaves small motion. `None`: it never does.
    pub tumble_time: Option<f64>,
}

/// The attitude (rad, 30°) beyond which [`Motion::tumble_time`] says the fuselage has
/// left small motion.
pub const TUMBLE_ANGLE: f64 = std::f64::consts::PI / 6.0;

/// The result of one run.
#[derive(Clone, Debug)]
pub struct Run {
    /// What was run.
    pub spec: RunSpec,
    /// The main rotor speed used (rad/s).
    pub omega: f64,
    /// The tail rotor speed used (rad/s).
    pub omega_t: f64,
    /// The periodic orbit of the run's parameters: the start of a periodic run, or
    /// searched beside a run from rest when [`RunSpec::find_orbit`] asks.
    pub orbit: Option<PeriodicOrbit>,
    /// Why the orbit search of a run from rest failed.
    pub orbit_error: Option<String>,
    /// The state the run started from (`[q, u]`, after the drift removal and the orbit
    /// search).
    pub x0: Vec<f64>,
    /// Sample times (s).
    pub t: Vec<f64>,
    /// The signals of [`SignalId::all`], in that order.
    pub signals: Vec<Vec<f64>>,
    /// Fuselage yaw, pitch, roll (rad) and the main blades' lag, flap and feather angles.
    pub angles: Vec<(String, Vec<f64>)>,
    /// Motion figures after `skip`.
    pub motion: Motion,
    /// The skid contacts over the whole run, on the ground.
    pub contacts: Option<Contacts>,
    /// Integrator work.
    pub stats: Stats,
}

impl Run {
    /// One signal's samples.
    pub fn signal(&self, id: SignalId) -> &[f64] {
        let k = SignalId::all().iter().position(|s| *s == id).unwrap_or(0);
        &self.signals[k]
    }

    /// One angle series by coordinate name.
    pub fn angle(&self, name: &str) -> Option<&[f64]> {
        self.angles
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }
}

/// The integrator settings of the study runs: Dormand–Prince 8(5,3), tight tolerances
/// (the position lines are micrometres on a drift-free record). On the main case it takes
/// less than half the right-hand sides of the 5(4) pair at these tolerances, with the same
/// record to 1e-12 m.
/// They are shooting's ([`crate::linear::periodic::shooting_options`]), so that a case's
/// run and its periodic orbit are integrated alike.
pub fn integrator() -> Options {
    crate::linear::periodic::shooting_options()
}

/// Loads the model and applies the run's overrides.
pub fn open(model_path: &Path, overrides: &[(String, f64)]) -> Result<Box<dyn Model>, StudyError> {
    let mut model = crate::study::builtin::open_model(model_path)?;
    let ir = model.ir().clone();
    for (name, value) in overrides {
        model.values_mut().set(&ir, name, *value)?;
    }
    Ok(model)
}

/// Balances the main rotor without changing its mass: both blades at the mean of `Mb`
/// and `Mb2` (the rotor's inertia about the shaft stays nearly what it was, so its modes
/// are those of the imbalanced rotor without the 1P forcing).
pub fn balance_rotor(model: &mut dyn Model) -> Result<(), StudyError> {
    let mean = (param(model, names::MB)? + param(model, names::MB2)?) / 2.0;
    let ir = model.ir().clone();
    model.values_mut().set(&ir, names::MB, mean)?;
    Ok(model.values_mut().set(&ir, names::MB2, mean)?)
}

/// A parameter's current value by name.
pub fn param(model: &dyn Model, name: &str) -> Result<f64, StudyError> {
    let i = model.ir().param_index(name).ok_or_else(|| {
        format!(
            "model `{}` has no parameter `{name}` (the vibration study needs it)",
            model.ir().name
        )
    })?;
    Ok(model.values().params[i])
}

/// Index of a state column (coordinate or speed) by name.
pub(super) fn state_index(model: &dyn Model, name: &str) -> Result<usize, StudyError> {
    model
        .coordinate_names()
        .into_iter()
        .chain(model.speed_names())
        .position(|c| c == name)
        .ok_or_else(|| {
            StudyError::Failed(format!(
                "model `{}` has no coordinate or speed `{name}`",
                model.ir().name
            ))
        })
}

/// Runs one simulation and extracts the fuselage signals.
pub fn run(model_path: &Path, spec: &RunSpec, skip: f64) -> Result<Run, StudyError> {
    let mut model = open(model_path, &spec.overrides)?;
    let omega = param(model.as_ref(), names::OMEGA)?;
    let omega_t = param(model.as_ref(), names::OMEGA_T)?;
    let opts = integrator();
    let mut x0 = model.values().initial.clone();
    let t_period = match spec.start {
        Start::Periodic => period(omega, omega_t)?,
        Start::Rest => 2.0 * std::f64::consts::PI / omega,
    };
    remove_drift_of(model.as_mut(), &mut x0, t_period)?;
    let mut orbit = None;
    let mut orbit_error = None;
    match spec.start {
        Start::Periodic => {
            let found = steady_orbit(model.as_mut(), &x0, t_period)
                .map_err(|e| format!("{}: {e}", spec.name))?;
            x0 = found.x0.clone();
            remove_drift_of(model.as_mut(), &mut x0, t_period)?;
            orbit = Some(found);
        }
        Start::Rest if spec.find_orbit => {
            match period(omega, omega_t).and_then(|t| steady_orbit(model.as_mut(), &x0, t)) {
                Ok(found) => orbit = Some(found),
                Err(e) => orbit_error = Some(e.to_string()),
            }
        }
        Start::Rest => {}
    }
    model.values_mut().initial = x0.clone();
    let sim = SimOptions {
        t0: 0.0,
        t_end: spec.t_end,
        dt_out: spec.dt_out,
        integrator: opts,
        progress: false,
        signals: Vec::new(),
        input_series: Vec::new(),
    };
    let traj = simulate(model.as_mut(), &sim)
        .map_err(|e| format!("{}: the simulation failed: {e}", spec.name))?;
    let col = |name: &str| {
        traj.series(name)
            .ok_or_else(|| format!("model has no column `{name}` (the vibration study needs it)"))
    };
    let mut signals = Vec::new();
    let (yaw, pitch, roll) = (
        col(names::ANGLES[0])?,
        col(names::ANGLES[1])?,
        col(names::ANGLES[2])?,
    );
    let cm: Vec<Vec<f64>> = names::CM_POSITION
        .iter()
        .map(|c| col(c))
        .collect::<Result<_, _>>()?;
    for id in SignalId::all() {
        let axis = id.axis.index();
        let v = match (id.point, id.quantity) {
            (Point::MassCentre, Quantity::Position) => cm[axis].clone(),
            (Point::MassCentre, Quantity::Acceleration) => col(names::CM_ACCELERATION[axis])?,
            (Point::Camera, Quantity::Acceleration) => col(names::CAMERA_ACCELERATION[axis])?,
            (Point::Camera, Quantity::Position) => col(names::CAMERA_POSITION[axis])?,
        };
        signals.push(v);
    }
    let mut angles = vec![
        (names::ANGLES[0].to_string(), yaw),
        (names::ANGLES[1].to_string(), pitch),
        (names::ANGLES[2].to_string(), roll),
    ];
    for c in names::BLADE_ANGLES {
        if let Some(v) = traj.series(c) {
            angles.push((c.to_string(), v));
        }
    }
    let motion = motion(&traj.t, &angles, skip);
    let contacts = contacts(&traj, super::steady::supported(model.as_ref()));
    Ok(Run {
        spec: spec.clone(),
        omega,
        omega_t,
        orbit,
        orbit_error,
        x0,
        t: traj.t,
        signals,
        angles,
        motion,
        contacts,
        stats: traj.stats,
    })
}

/// Largest magnitudes and the yaw drift after `skip`.
fn motion(t: &[f64], angles: &[(String, Vec<f64>)], skip: f64) -> Motion {
    let first = t.iter().position(|&s| s >= skip).unwrap_or(0);
    let max_of = |names: &[&str]| {
        angles
            .iter()
            .filter(|(n, _)| names.contains(&n.as_str()))
            .flat_map(|(_, v)| v[first..].iter().map(|a| a.abs()))
            .fold(0.0, f64::max)
    };
    let yaw = &angles[0].1;
    let span = t[t.len() - 1] - t[first];
    let yaw_rate = if span > 0.0 {
        (yaw[yaw.len() - 1] - yaw[first]) / span
    } else {
        0.0
    };
    let tumble_time = (0..t.len())
        .find(|&k| angles[1].1[k].abs() > TUMBLE_ANGLE || angles[2].1[k].abs() > TUMBLE_ANGLE)
        .map(|k| t[k]);
    Motion {
        tumble_time,
        max_pitch: max_of(&[names::ANGLES[1]]),
        max_roll: max_of(&[names::ANGLES[2]]),
        yaw_rate,
        max_lag: max_of(&names::BLADE_ANGLES[0..2]),
        max_flap: max_of(&names::BLADE_ANGLES[2..4]),
        max_feather: max_of(&names::BLADE_ANGLES[4..6]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn period_covers_both_rotors() {
        let w = 177.93;
        let base = 2.0 * std::f64::consts::PI / w;
        assert!((period(w, 0.0).unwrap() - base).abs() < 1e-15);
        assert!((period(w, 5.0 * w).unwrap() - base).abs() < 1e-15);
        assert!((period(w, 2.5 * w).unwrap() - 2.0 * base).abs() < 1e-15);
        assert!(period(w, std::f64::consts::PI * w).is_err());
    }
}
