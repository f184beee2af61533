//! What the flight controller does to the rotor's lines. A hovering helicopter's attitude
//! loop crosses over below 1 Hz, far below the rotor's nP forcing, so it should change the
//! nP response of the fuselage very little. The study runs the main case a second time
//! under a controller of half the bandwidth (`hover_slower_controller`: w_c / 2, so Kp / 4
//! and Kd / 2; both hold the attitude level, so both runs start on their periodic orbits)
//! and compares the amplitudes of the 1P, 2P and 3P harmonics of the mass centre's
//! acceleration, each fitted by least squares over the whole rotor revolutions of the
//! second half of each run. (Without any controller the free fuselage's attitude is
//! neutral and drifts, so such a run compares a drifting attitude, not a controller.)

use std::f64::consts::PI;

use super::runs::{Axis, Point, Quantity, Run, SignalId};
use super::{CaseResult, VibrationStudy};

/// The case the controller is compared in.
pub const WITH_CONTROLLER: &str = "main_rotor_only";
/// The same case under a controller of half the bandwidth.
pub const SLOWER_CONTROLLER: &str = "hover_slower_controller";

/// One harmonic of one axis under the two controllers.
#[derive(Clone, Debug, PartialEq)]
pub struct HarmonicChange {
    /// The inertial axis.
    pub axis: Axis,
    /// The harmonic's order n (nP).
    pub order: u32,
    /// Its acceleration amplitude under the model's controller (m/s²).
    pub nominal: f64,
    /// Its amplitude under the controller of half the bandwidth (m/s²).
    pub slower: f64,
}

impl HarmonicChange {
    /// |nominal − slower| / nominal.
    pub fn relative_change(&self) -> f64 {
        (self.nominal - self.slower).abs() / self.nominal
    }
}

/// The amplitude of the harmonic at `f_hz` in `y` sampled at `t`: the least-squares fit
/// of `a cos + b sin` (with a constant and a linear trend, for a slow drift of the
/// uncontrolled attitude) over the samples from `t_from` on.
pub fn harmonic_amplitude(t: &[f64], y: &[f64], f_hz: f64, t_from: f64) -> f64 {
    let w = 2.0 * PI * f_hz;
    // Normal equations of [1, t - t_from, cos, sin]: 4 x 4, solved by nalgebra.
    let mut ata = nalgebra::Matrix4::<f64>::zeros();
    let mut atb = nalgebra::Vector4::<f64>::zeros();
    for (&ti, &yi) in t.iter().zip(y).filter(|(ti, _)| **ti >= t_from) {
        let row = nalgebra::Vector4::new(1.0, ti - t_from, (w * ti).cos(), (w * ti).sin());
        ata += row * row.transpose();
        atb += row * yi;
    }
    match ata.lu().solve(&atb) {
        Some(c) => c[2].hypot(c[3]),
        None => f64::NAN,
    }
}

/// The start of the whole rotor revolutions that end the second half of a run: past the
/// start-up of a run from rest (the blade modes decay within a few tenths of a second).
fn whole_revolutions_from(run: &Run) -> f64 {
    let period = 2.0 * PI / run.omega;
    let t_end = run.t.last().copied().unwrap_or(0.0);
    let start = run.t.first().copied().unwrap_or(0.0);
    let half = (t_end - start) / 2.0;
    t_end - (half / period).floor() * period
}

/// The 1P–3P harmonics of the mass centre's acceleration on each axis under the two
/// controllers; `None` when either case is missing.
pub fn controller_effect(study: &VibrationStudy) -> Option<Vec<HarmonicChange>> {
    let nominal = study.case(WITH_CONTROLLER)?;
    let slower = study.case(SLOWER_CONTROLLER)?;
    let amplitude = |case: &CaseResult, axis: Axis, order: u32| {
        let id = SignalId {
            point: Point::MassCentre,
            quantity: Quantity::Acceleration,
            axis,
        };
        let f = f64::from(order) * case.run.omega / (2.0 * PI);
        let from = whole_revolutions_from(&case.run);
        harmonic_amplitude(&case.run.t, case.run.signal(id), f, from)
    };
    let mut out = Vec::new();
    for axis in Axis::ALL {
        for order in 1..=3 {
            out.push(HarmonicChange {
                axis,
                order,
                nominal: amplitude(nominal, axis, order),
                slower: amplitude(slower, axis, order),
            });
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fit_recovers_a_known_harmonic_beside_others() {
        let t: Vec<f64> = (0..5000).map(|k| k as f64 * 1e-3).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&s| {
                0.3 + 0.01 * s
                    + 2.0 * (2.0 * PI * 28.32 * s + 0.4).cos()
                    + 0.5 * (2.0 * PI * 56.64 * s).sin()
            })
            .collect();
        // Over whole periods of both lines (100 revolutions of 28.32 Hz are 3.531 s).
        let from = 5.0 - 100.0 / 28.32;
        let a1 = harmonic_amplitude(&t, &y, 28.32, from);
        let a2 = harmonic_amplitude(&t, &y, 56.64, from);
        assert!((a1 - 2.0).abs() < 2e-3, "{a1}");
        assert!((a2 - 0.5).abs() < 2e-3, "{a2}");
    }
}
