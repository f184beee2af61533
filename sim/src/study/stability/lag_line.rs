//! The regressive lag line of the articulated rotor against the paper's 16.36 Hz. A blade
//! lagging at its damped frequency ω_d = √(ν_ζ² − σ²) in the rotating frame shows in the
//! fixed frame at Ω − ω_d; for that line to sit at the paper's 16.36 Hz the lag mode must
//! decay at the rate σ* = √(ν_ζ² − ω_d*²) with ω_d* = Ω − 2π 16.36 Hz. A mode decaying that
//! fast rings for a few hundredths of a second; a line a 5 s record shows as strongly as 1P
//! needs a lag mode that hardly decays, whose line sits at Ω − ν_ζ instead.

use crate::model::Model;
use crate::study::StudyError;
use crate::study::helicopter::{names, rotor, runs};

/// The regressive lag line of blade 1 at a model's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct LagLine {
    /// The undamped rotating lag frequency ν_ζ (rad/s).
    pub nu_rad_s: f64,
    /// The model's own decay rate of the lag mode σ = c / (2 I) (1/s): the hinge damper and
    /// the air.
    pub sigma_per_s: f64,
    /// The undamped regressive line (Ω − ν_ζ) / 2π (Hz).
    pub undamped_hz: f64,
    /// The damped regressive line (Ω − ω_d) / 2π at the model's damping (Hz).
    pub damped_hz: f64,
    /// The decay rate that puts the damped line at `target_hz` (1/s); `None` when no
    /// damping does.
    pub sigma_for_target_per_s: Option<f64>,
    /// The line aimed at (Hz).
    pub target_hz: f64,
}

impl LagLine {
    /// The time the lag mode takes to decay by a factor e at the rate that puts its line
    /// on the target (s).
    pub fn decay_time_for_target_s(&self) -> Option<f64> {
        self.sigma_for_target_per_s.map(|s| 1.0 / s)
    }
}

/// The regressive lag line of `model` (blade 1), set against `target_hz`.
pub fn lag_line(model: &dyn Model, target_hz: f64) -> Result<LagLine, StudyError> {
    let p = |n: &str| runs::param(model, n);
    let omega = p(names::OMEGA)?;
    let (m, l, c) = (p(names::MB)?, p(names::rotor::L)?, p(names::rotor::CHORD)?);
    let hinge = p(names::rotor::D)? + p(names::rotor::E)?;
    let nu = rotor::lag_frequency(omega, hinge, m, l, c, p(names::rotor::K_LAG)?);
    let inertia = m * (l * l / 3.0 + c * c / 12.0);
    // The air's in-plane damping, where the model has it (its `air` point at r_a).
    let air = match (p("c_ai"), p("r_a")) {
        (Ok(c_ai), Ok(r_a)) => c_ai * r_a * r_a,
        _ => 0.0,
    };
    let sigma = (p(names::rotor::C_LAG)? + air) / (2.0 * inertia);
    let hz = |w: f64| w / (2.0 * std::f64::consts::PI);
    let omega_d = (nu * nu - sigma * sigma).max(0.0).sqrt();
    let target_omega_d = omega - 2.0 * std::f64::consts::PI * target_hz;
    let sigma_for_target = (target_omega_d > 0.0 && target_omega_d <= nu)
        .then(|| (nu * nu - target_omega_d * target_omega_d).sqrt());
    Ok(LagLine {
        nu_rad_s: nu,
        sigma_per_s: sigma,
        undamped_hz: hz(omega - nu),
        damped_hz: hz(omega - omega_d),
        sigma_for_target_per_s: sigma_for_target,
        target_hz,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_articulated_rotors_regressive_lag_line_and_the_damping_it_would_need() {
        let path =
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/calibre3.mdl");
        let model = runs::open(&path, &[]).unwrap();
        let line = lag_line(model.as_ref(), 16.36).unwrap();
        // nu = sqrt(e_h (m l / 2) / (m (l^2/3 + c^2/12))) Omega = 0.4364 Omega = 77.65 rad/s.
        assert!((line.nu_rad_s - 77.65).abs() < 0.01, "{line:?}");
        assert!((line.undamped_hz - 15.96).abs() < 0.01, "{line:?}");
        // More damping lowers omega_d and so raises the regressive line.
        let mut damped = runs::open(&path, &[("c_lag".into(), 1.0)]).unwrap();
        let more = lag_line(damped.as_mut(), 16.36).unwrap();
        assert!(more.damped_hz > line.damped_hz, "{more:?} vs {line:?}");
        // The rate that puts the line on 16.36 Hz: omega_d = Omega - 2 pi 16.36.
        let w = 177.93 - 2.0 * std::f64::consts::PI * 16.36;
        let sigma = (line.nu_rad_s.powi(2) - w * w).sqrt();
        assert!((line.sigma_for_target_per_s.unwrap() - sigma).abs() < 1e-9);
        assert!(line.decay_time_for_target_s().unwrap() < 0.1, "{line:?}");
    }
}
