//! A recorded attitude turns the mount, and the line of sight with it.

use super::*;
use crate::study::isolation::closed_loop::{self, LoopSettings, Strategy};

/// A record of `t_end` seconds at 1 kHz: no translation, a slow yaw, pitch and roll
/// (amplitude rad, frequency Hz).
fn turning(t_end: f64, yaw: (f64, f64), pitch: (f64, f64), roll: (f64, f64)) -> MountRecord {
    let t: Vec<f64> = (0..=(t_end * 1e3).round() as usize)
        .map(|k| k as f64 * 1e-3)
        .collect();
    let sine = |(a, f): (f64, f64)| -> Vec<f64> {
        t.iter().map(|s| a * (2.0 * PI * f * s).sin()).collect()
    };
    MountRecord {
        y: vec![0.0; t.len()],
        z: vec![0.0; t.len()],
        attitude: Some([sine(yaw), sine(pitch), sine(roll)]),
        max_attitude_rad: Some(pitch.0),
        t,
    }
}

#[test]
fn a_recorded_attitude_turns_the_line_of_sight_in_space() {
    // Far below the servos' 8 Hz the gimbal holds its angles to the mount, so the line of
    // sight in space turns with the mount: pan by its yaw, tilt by its pitch.
    let record = turning(2.0, (0.02, 0.5), (0.03, 0.5), (0.03, 0.5));
    let plant = RecordedPlant::new(PlatformSource::Builtin, &record).unwrap();
    assert!(plant.turns);
    let settings = LoopSettings::new(vec![4.0]);
    let run = closed_loop::passive(&plant, &settings, Strategy::PassiveNominal, 4.0).unwrap();
    let pan = run.trajectory.series(names::LOS[0]).unwrap();
    let tilt = run.trajectory.series(names::LOS[1]).unwrap();
    let attitude = record.attitude.as_ref().unwrap();
    for (k, t) in run.trajectory.t.iter().enumerate().step_by(97) {
        let i = (t * 1e3).round() as usize;
        assert!(
            (pan[k] - attitude[0][i]).abs() < 0.02 * 0.02,
            "pan at {t}: {} against {}",
            pan[k],
            attitude[0][i]
        );
        assert!(
            (tilt[k] - attitude[1][i]).abs() < 0.02 * 0.03,
            "tilt at {t}: {} against {}",
            tilt[k],
            attitude[1][i]
        );
    }
    // Gravity is off: rolled by 0.03 rad, the mount puts no weight on the lateral spring
    // (with gravity on, m g 0.03 / k_y = 0.47 mm); what is left is the payload's inertia
    // turning with it, tens of micrometres at most.
    let stroke = run.trajectory.series(names::STROKE[0]).unwrap();
    let largest = stroke.iter().fold(0.0f64, |m, s| m.max(s.abs()));
    assert!(largest < 0.05e-3, "{largest:e} m");
}

#[test]
fn without_an_attitude_the_mount_does_not_turn() {
    let mut record = turning(0.5, (0.0, 1.0), (0.0, 1.0), (0.0, 1.0));
    record.attitude = None;
    let plant = RecordedPlant::new(PlatformSource::Builtin, &record).unwrap();
    assert!(!plant.turns);
    assert_eq!(plant.bindings.len(), 2);
}
