//! On the ground: the imbalance at which a skid contact first lifts. While every contact
//! is loaded the helicopter on its skids is a linear system forced by the imbalance, so
//! each contact's load is its static share plus a part proportional to the imbalance:
//! N_i(t) = N̄_i + (Δm / Δm₀) (N_i,₀(t) − N̄_i) for the reference run at Δm₀. A contact
//! lifts first where min_t N_i reaches 0, at Δm* = Δm₀ min_i N̄_i / (N̄_i − min_t N_i,₀).
//! The prediction is then checked by a run from the steady state at 0.9 Δm*: no contact
//! may lift, and the first contact's smallest load must be close to the 10 % of its
//! static share that linearity predicts. (Beyond Δm* a contact leaves the ground once a
//! revolution and the steady state is no longer smooth; the paper's imbalance on the
//! ground shows what happens there.)

use crate::study::StudyError;

use super::runs::{self, Contacts, RunSpec, Start};
use super::{VibrationConfig, VibrationStudy, names};

/// The reference case: the model's own imbalance on the ground.
pub const REFERENCE_CASE: &str = "ground";

/// The predicted lift-off imbalance and its check.
#[derive(Clone, Debug, PartialEq)]
pub struct LiftOff {
    /// The reference run's imbalance Mb2 − Mb (kg).
    pub reference_imbalance_kg: f64,
    /// The predicted imbalance at which a contact first lifts (kg).
    pub predicted_imbalance_kg: f64,
    /// The contact predicted to lift first (index into the contact names).
    pub first_contact: usize,
    /// The contacts of the check run at [`CHECK_FACTOR`] × the prediction.
    pub below: Contacts,
}

/// The check run's imbalance as a fraction of the predicted lift-off imbalance.
pub const CHECK_FACTOR: f64 = 0.9;

impl LiftOff {
    /// The first contact's smallest load in the check run over its static share
    /// (linearity predicts 1 − [`CHECK_FACTOR`]).
    pub fn check_margin(&self) -> f64 {
        let k = self.first_contact;
        self.below.min_force_each_n[k] / self.below.mean_force_n[k]
    }

    /// Whether the check run agrees with the prediction: no lift-off, and the margin
    /// within 0.05 of the linear 1 − [`CHECK_FACTOR`].
    pub fn confirmed(&self) -> bool {
        self.below.first_lift_off_s.is_none()
            && (self.check_margin() - (1.0 - CHECK_FACTOR)).abs() < 0.05
    }
}

/// The imbalance Δm* at which the first contact lifts, from a reference run at `reference_kg`
/// whose contacts all stayed loaded; `None` when a contact already lifted or none is loaded.
/// Also returns the index of that contact.
pub fn predicted_imbalance(reference_kg: f64, contacts: &Contacts) -> Option<(f64, usize)> {
    if contacts.first_lift_off_s.is_some() {
        return None;
    }
    contacts
        .mean_force_n
        .iter()
        .zip(&contacts.min_force_each_n)
        .enumerate()
        .filter(|(_, (mean, min))| **mean > 0.0 && *mean > *min)
        .map(|(k, (mean, min))| (reference_kg * mean / (mean - min), k))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

/// The lift-off imbalance of the study's ground case, checked by two runs; an error says
/// why it could not be computed.
pub fn lift_off(config: &VibrationConfig, study: &VibrationStudy) -> Result<LiftOff, StudyError> {
    let case = study
        .case(REFERENCE_CASE)
        .ok_or_else(|| format!("no `{REFERENCE_CASE}` case"))?;
    let contacts = case
        .run
        .contacts
        .as_ref()
        .ok_or_else(|| format!("the `{REFERENCE_CASE}` case has no contact outputs"))?;
    let reference_kg = study.mb2 - study.mb;
    let (predicted, first_contact) =
        predicted_imbalance(reference_kg, contacts).ok_or_else(|| {
            format!(
                "a contact already lifts at the model's imbalance ({} g), or none is loaded",
                reference_kg * 1e3
            )
        })?;
    let mut overrides = case.run.spec.overrides.clone();
    overrides.push((names::MB2.into(), study.mb + CHECK_FACTOR * predicted));
    let spec = RunSpec {
        name: format!("lift-off check at {CHECK_FACTOR} x the predicted imbalance"),
        overrides,
        start: Start::Periodic,
        t_end: config.sweep_t_end,
        dt_out: config.dt_out,
        find_orbit: true,
    };
    let below = runs::run(&config.model, &spec, config.analysis.spectrum.skip)?
        .contacts
        .ok_or_else(|| "the check run has no contact outputs".to_string())?;
    Ok(LiftOff {
        reference_imbalance_kg: reference_kg,
        predicted_imbalance_kg: predicted,
        first_contact,
        below,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contacts(mean: [f64; 4], min: [f64; 4]) -> Contacts {
        Contacts {
            max_uplift_m: 0.0,
            min_force_n: min.iter().copied().fold(f64::INFINITY, f64::min),
            mean_force_n: mean,
            min_force_each_n: min,
            first_lift_off_s: None,
        }
    }

    #[test]
    fn the_contact_with_the_least_margin_lifts_first() {
        // 5 g swings the second contact from its mean 7 N down to 5 N: 2 N per 5 g, so its 7 N
        // are gone at 17.5 g, before any other contact's.
        let c = contacts([7.0, 7.0, 6.0, 6.0], [6.0, 5.0, 5.5, 5.0]);
        let (p, k) = predicted_imbalance(0.005, &c).unwrap();
        assert!((p - 0.0175).abs() < 1e-15, "{p}");
        assert_eq!(k, 1);
    }

    #[test]
    fn no_prediction_once_a_contact_has_lifted() {
        let mut c = contacts([7.0; 4], [0.0; 4]);
        c.first_lift_off_s = Some(0.1);
        assert_eq!(predicted_imbalance(0.005, &c), None);
    }
}
