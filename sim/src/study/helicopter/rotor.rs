//! Closed-form blade frequencies of the articulated rotor, and the lines they put in the
//! fixed-frame (fuselage) spectrum, used to explain the peaks.
//!
//! Each main blade is a thin plate of mass `m`, length `l` and chord `c`, hinged at
//! `e_h = d + e` from the shaft (the lag and flap hinges share that point), turning at
//! `Ω`. About its hinges, with the static moment `S = m l / 2`:
//!
//! * lag: `I_ζ = m (l²/3 + c²/12)`, `ν_ζ² = (k_lag + Ω² e_h S) / I_ζ` (the centrifugal
//!   force restores the blade through the hinge offset only);
//! * flap: `I_β = m l²/3`, `ν_β² = Ω² (1 + e_h S / I_β) + k_flap / I_β`;
//! * feather: `I_θ = m c²/12 + I_g`, `ν_θ² = (k_pitch + Ω² m c²/12) / I_θ` (the
//!   "propeller moment" of the plate adds `Ω² (I_zz − I_yy)`).
//!
//! In the fixed frame a blade motion at `ν` in the rotating frame moves the hub at
//! `Ω ± ν`: the regressive line `|Ω − ν|` and the progressive line `Ω + ν`. Collective
//! (vertical) flapping also shows at `ν_β` itself. The rotor harmonics are `n Ω` up to
//! 8P, and the tail rotor's `n Ω_t` (1T, 2T): with a 5:1 tail gear 1T sits on 5P, and only
//! a run with the tail rotor stopped tells them apart (`evidence`, removal).

use std::f64::consts::PI;

use super::names;
use super::runs::param;
use crate::model::Model;
use crate::study::StudyError;

/// The rotating-frame natural frequencies of one blade (rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BladeFrequencies {
    /// Blade mass (kg).
    pub mass: f64,
    /// Lag frequency `ν_ζ`.
    pub lag: f64,
    /// Flap frequency `ν_β`.
    pub flap: f64,
    /// Feather frequency `ν_θ`.
    pub feather: f64,
}

/// The rotor's closed-form frequencies at the model's parameter values.
#[derive(Clone, Debug, PartialEq)]
pub struct RotorFrequencies {
    /// Main rotor speed (rad/s).
    pub omega: f64,
    /// Tail rotor speed (rad/s).
    pub omega_t: f64,
    /// Hinge offset from the shaft `e_h = d + e` (m).
    pub hinge_offset: f64,
    /// Blade length (m).
    pub blade_length: f64,
    /// Blade chord (m).
    pub chord: f64,
    /// Blade 1 and blade 2.
    pub blades: [BladeFrequencies; 2],
}

/// A line the model can put in the spectrum, with its origin.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// Short label, e.g. `1P`, `Ω − ν_ζ (blade 2)`.
    pub label: String,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// What causes it.
    pub cause: String,
}

/// The lines a lightly damped Floquet mode of the periodic `orbit` puts in the spectrum:
/// a multiplier `|μ| e^{iθ}` (θ in (0, π], modulus above 0.9) rings at `θ / (2π T)` plus
/// any multiple of `1 / T`; the first three such frequencies are returned.
pub fn floquet_lines(orbit: &crate::linear::periodic::PeriodicOrbit) -> Vec<Line> {
    let mut lines = Vec::new();
    for m in &orbit.multipliers {
        let (modulus, theta) = (m.modulus, m.multiplier_im.atan2(m.multiplier_re));
        if modulus < 0.9 || theta < 1e-3 {
            continue;
        }
        let f0 = theta / (2.0 * std::f64::consts::PI * orbit.period);
        let f1 = 1.0 / orbit.period;
        for (label, f) in [("f_F", f0), ("1/T − f_F", f1 - f0), ("1/T + f_F", f1 + f0)] {
            lines.push(Line {
                label: format!("Floquet {label}"),
                frequency_hz: f,
                cause: format!(
                    "a coupled fuselage–rotor mode of the periodic orbit (multiplier modulus {modulus:.4}, f_F = {f0:.3} Hz)"
                ),
            });
        }
    }
    lines
}

/// Lag frequency of a blade (rad/s), as in the module documentation.
pub fn lag_frequency(omega: f64, hinge_offset: f64, m: f64, l: f64, c: f64, k_lag: f64) -> f64 {
    let inertia = m * (l * l / 3.0 + c * c / 12.0);
    ((k_lag + omega * omega * hinge_offset * m * l / 2.0) / inertia).sqrt()
}

/// The lag spring that puts the lag frequency at `nu` (N m/rad; negative when the hinge
/// offset alone already gives more than `nu`).
pub fn lag_spring_for(omega: f64, hinge_offset: f64, m: f64, l: f64, c: f64, nu: f64) -> f64 {
    nu * nu * m * (l * l / 3.0 + c * c / 12.0) - omega * omega * hinge_offset * m * l / 2.0
}

/// The hinge offset that puts the lag frequency at `nu` with no lag spring (m).
pub fn hinge_offset_for(omega: f64, l: f64, c: f64, nu: f64) -> f64 {
    nu * nu * (l * l / 3.0 + c * c / 12.0) / (omega * omega * l / 2.0)
}

/// Flap frequency of a blade (rad/s).
pub fn flap_frequency(omega: f64, hinge_offset: f64, m: f64, l: f64, k_flap: f64) -> f64 {
    let inertia = m * l * l / 3.0;
    (omega * omega * (1.0 + hinge_offset * m * l / 2.0 / inertia) + k_flap / inertia).sqrt()
}

/// Feather frequency of a blade (rad/s).
pub fn feather_frequency(omega: f64, m: f64, c: f64, i_grip: f64, k_pitch: f64) -> f64 {
    let plate = m * c * c / 12.0;
    ((k_pitch + omega * omega * plate) / (plate + i_grip)).sqrt()
}

/// The closed-form frequencies at the model's current parameter values.
pub fn frequencies(model: &dyn Model) -> Result<RotorFrequencies, StudyError> {
    let p = |n: &str| param(model, n);
    let omega = p(names::OMEGA)?;
    let omega_t = p(names::OMEGA_T)?;
    let hinge_offset = p(names::rotor::D)? + p(names::rotor::E)?;
    let (l, c) = (p(names::rotor::L)?, p(names::rotor::CHORD)?);
    let (k_lag, k_flap, k_pitch, i_g) = (
        p(names::rotor::K_LAG)?,
        p(names::rotor::K_FLAP)?,
        p(names::rotor::K_PITCH)?,
        p(names::rotor::I_GRIP)?,
    );
    let blade = |m: f64| BladeFrequencies {
        mass: m,
        lag: lag_frequency(omega, hinge_offset, m, l, c, k_lag),
        flap: flap_frequency(omega, hinge_offset, m, l, k_flap),
        feather: feather_frequency(omega, m, c, i_g, k_pitch),
    };
    Ok(RotorFrequencies {
        omega,
        omega_t,
        hinge_offset,
        blade_length: l,
        chord: c,
        blades: [blade(p(names::MB)?), blade(p(names::MB2)?)],
    })
}

/// The highest main-rotor harmonic among the candidate lines (`8P`).
pub const MAIN_HARMONICS: usize = 8;
/// The highest tail-rotor harmonic among the candidate lines (`2T`).
pub const TAIL_HARMONICS: usize = 2;

/// The rotor harmonics at main rotor speed `omega` and tail rotor speed `omega_t` (rad/s):
/// `1P` to [`MAIN_HARMONICS`]`P`, and `1T` to [`TAIL_HARMONICS`]`T` when the tail rotor
/// turns (a stopped tail rotor has no lines, so a removal of it predicts their absence).
pub fn harmonic_lines(omega: f64, omega_t: f64) -> Vec<Line> {
    let hz = |w: f64| w / (2.0 * PI);
    let mut v = Vec::new();
    for n in 1..=MAIN_HARMONICS {
        v.push(Line {
            label: format!("{n}P"),
            frequency_hz: hz(n as f64 * omega),
            cause: if n == 1 {
                "the main rotor's once-per-revolution harmonic (the imbalance's rotating centrifugal force)".into()
            } else {
                format!("the main rotor's {n}-per-revolution harmonic")
            },
        });
    }
    if omega_t != 0.0 {
        for n in 1..=TAIL_HARMONICS {
            v.push(Line {
                label: format!("{n}T"),
                frequency_hz: hz(n as f64 * omega_t),
                cause: format!("the tail rotor's {n}-per-revolution harmonic"),
            });
        }
    }
    v
}

impl RotorFrequencies {
    /// The candidate lines: the rotor harmonics of [`harmonic_lines`], and each blade's
    /// lag and flap lines in the fixed frame.
    pub fn lines(&self) -> Vec<Line> {
        let hz = |w: f64| w / (2.0 * PI);
        let mut v = harmonic_lines(self.omega, self.omega_t);
        let same = (self.blades[0].lag - self.blades[1].lag).abs() < 1e-9 * self.blades[0].lag;
        for (b, f) in self.blades.iter().enumerate() {
            if b == 1 && same {
                break;
            }
            let who = if same {
                String::new()
            } else {
                format!(" (blade {})", b + 1)
            };
            let w = self.omega;
            v.push(Line {
                label: format!("|Ω − ν_ζ|{who}"),
                frequency_hz: hz((w - f.lag).abs()),
                cause: format!(
                    "the lag mode (ν_ζ = {:.2} rad/s) seen in the fixed frame, regressive",
                    f.lag
                ),
            });
            v.push(Line {
                label: format!("Ω + ν_ζ{who}"),
                frequency_hz: hz(w + f.lag),
                cause: format!(
                    "the lag mode (ν_ζ = {:.2} rad/s) seen in the fixed frame, progressive",
                    f.lag
                ),
            });
            v.push(Line {
                label: format!("ν_ζ{who}"),
                frequency_hz: hz(f.lag),
                cause: "the collective lag mode (torque on the shaft, fuselage yaw)".into(),
            });
            v.push(Line {
                label: format!("ν_β{who}"),
                frequency_hz: hz(f.flap),
                cause: format!(
                    "the flap mode (ν_β = {:.2} rad/s), collective: vertical hub force",
                    f.flap
                ),
            });
            v.push(Line {
                label: format!("|ν_β − Ω|{who}"),
                frequency_hz: hz((f.flap - w).abs()),
                cause: "the flap mode seen in the fixed frame, regressive (disc tilt)".into(),
            });
            v.push(Line {
                label: format!("ν_β + Ω{who}"),
                frequency_hz: hz(f.flap + w),
                cause: "the flap mode seen in the fixed frame, progressive (disc tilt)".into(),
            });
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hingeless_limits() {
        // No offset, no spring: flap at exactly 1P, lag at zero (textbook results).
        assert!((flap_frequency(100.0, 0.0, 0.1, 0.5, 0.0) - 100.0).abs() < 1e-12);
        assert!(lag_frequency(100.0, 0.0, 0.1, 0.5, 0.0, 0.0).abs() < 1e-12);
        // Offset e with a slender blade (c = 0): ν_ζ²/Ω² = 3 e / (2 l).
        let nu = lag_frequency(100.0, 0.05, 0.1, 0.5, 0.0, 0.0);
        assert!((nu * nu / 1e4 - 0.15).abs() < 1e-12);
        // Non-rotating: the spring alone, sqrt(k / I).
        let nu = flap_frequency(0.0, 0.05, 0.1, 0.5, 3.0);
        assert!((nu - (3.0f64 / (0.1 * 0.25 / 3.0)).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn inverse_formulas_round_trip() {
        let (w, e, m, l, c) = (177.93, 0.07, 0.121, 0.55, 0.055);
        let k = lag_spring_for(w, e, m, l, c, 280.0);
        assert!((lag_frequency(w, e, m, l, c, k) - 280.0).abs() < 1e-9);
        let e0 = hinge_offset_for(w, l, c, 75.0);
        assert!((lag_frequency(w, e0, m, l, c, 0.0) - 75.0).abs() < 1e-9);
    }
}
