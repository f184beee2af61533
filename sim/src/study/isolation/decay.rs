//! What the paper's Figs 9 and 11 ask of the dynamics: the camera's vibration falling
//! tenfold within the first half second needs a decay rate of at least
//! `ln 10 / 0.5 s` ([`required_rate`]). The modes that could supply it are the platform's
//! (its eigenvalues at a damping, [`platform_modes`]) and the source's (the drive's own
//! fall from its first window to its second, [`apparent_rate`]).

use serde::Serialize;

use crate::model::Model;
use crate::study::StudyError;

use super::metrics::{JITTER_WINDOW_S, span, std_about_trend};
use super::scenarios::MountRecord;

/// The drop the paper's figures show within the first half second.
pub const PAPER_DROP: f64 = 10.0;

/// The decay rate (1/s) a [`PAPER_DROP`] within one window needs.
pub fn required_rate() -> f64 {
    PAPER_DROP.ln() / JITTER_WINDOW_S
}

/// One mode of the platform: its damped frequency and decay rate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ModeDecay {
    /// Damped frequency (Hz); 0 for a real eigenvalue.
    pub frequency_hz: f64,
    /// Decay rate `−Re λ` (1/s).
    pub decay_per_s: f64,
}

/// The platform's modes at damping `c` on both axes, linearised about its static
/// equilibrium with the mount at rest: one per complex pair or real eigenvalue, slowest
/// decay first.
pub fn platform_modes(model: &dyn Model, c: f64) -> Result<Vec<ModeDecay>, StudyError> {
    let a = super::steady::state_matrix(model, c)?;
    let mut modes: Vec<ModeDecay> = a
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im >= 0.0)
        .map(|l| ModeDecay {
            frequency_hz: l.im / (2.0 * std::f64::consts::PI),
            decay_per_s: -l.re,
        })
        .collect();
    modes.sort_by(|a, b| a.decay_per_s.total_cmp(&b.decay_per_s));
    Ok(modes)
}

/// The drive's own fall from its first window to its second, as a decay rate (1/s):
/// `ln(rms₁ / rms₂) / window` of the mount displacement about each window's line, both
/// axes together. Negative when the motion grows.
pub fn apparent_rate(mount: &MountRecord) -> f64 {
    let w = JITTER_WINDOW_S;
    let rms = |a: f64, b: f64| {
        let t = span(&mount.t, &mount.t, a, b);
        std_about_trend(t, span(&mount.t, &mount.y, a, b))
            .hypot(std_about_trend(t, span(&mount.t, &mount.z, a, b)))
    };
    (rms(0.0, w) / rms(w, 2.0 * w)).ln() / w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::isolation::platform::{PlatformSource, names};

    #[test]
    fn the_isolator_modes_decay_at_c_over_twice_the_mass() {
        // With the camera's mass centre on the tilt axis (x_cam = 0) the payload translates
        // rigidly and each isolator axis is m x'' + C x' + k x = 0: a decay rate of
        // C / (2 m), independent of the stiffness. The nose-heavy camera couples the
        // servos in and moves the rates (measured: 1.31 and 1.49 1/s at C = 1).
        let mut model = PlatformSource::Builtin.open().unwrap();
        crate::study::isolation::platform::set(model.as_mut(), "x_cam", 0.0).unwrap();
        let m =
            crate::study::isolation::platform::param(model.as_ref(), names::PAYLOAD_MASS).unwrap();
        for c in [1.0, 4.0] {
            let modes = platform_modes(model.as_ref(), c).unwrap();
            let expected = c / (2.0 * m);
            let near = modes
                .iter()
                .filter(|md| (md.decay_per_s / expected - 1.0).abs() < 1e-6)
                .count();
            assert!(
                near >= 2,
                "C = {c}: {modes:?}, expected two near {expected}"
            );
        }
        assert!((required_rate() - 4.605).abs() < 1e-3);
    }

    #[test]
    fn a_motion_decaying_at_a_known_rate_is_measured_at_that_rate() {
        let dt = 1e-3;
        let t: Vec<f64> = (0..=1000).map(|k| k as f64 * dt).collect();
        let sigma = 3.0;
        let y: Vec<f64> = t
            .iter()
            .map(|&s| (-sigma * s).exp() * (2.0 * std::f64::consts::PI * 40.0 * s).sin())
            .collect();
        let mount = MountRecord {
            z: vec![0.0; t.len()],
            y,
            t,
            max_attitude_rad: None,
            attitude: None,
        };
        let r = apparent_rate(&mount);
        assert!((r / sigma - 1.0).abs() < 0.02, "{r}");
    }
}
