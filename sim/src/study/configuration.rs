//! The Calibre 3's configurations, named by what they represent: hovering under its
//! flight controller (the default), standing on its skids on the ground, and the paper's
//! own set-up (free in space, no air, no controller). Each is a set of values of the
//! model's three switches (`support`, `aero`, `ctrl`); a model that lacks a switch keeps
//! its own behaviour for it.

use crate::model::Model;

use super::helicopter::names;

/// A configuration of the helicopter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Configuration {
    /// Free fuselage, gravity balanced by the mean thrust (gravity off), rotor aerodynamic
    /// damping, attitude held by the flight controller: the model's defaults.
    Hover,
    /// Standing on the skids with gravity on, contacts that only push, rotor aerodynamic
    /// damping, no flight controller.
    Ground,
    /// The paper's simulation: free in space, gravity off, no air, no controller.
    PaperLiteral,
}

impl Configuration {
    /// Every configuration, in the order the reports list them.
    pub const ALL: [Configuration; 3] = [
        Configuration::Hover,
        Configuration::Ground,
        Configuration::PaperLiteral,
    ];

    /// The name in `summary.json` and on the command line (`hover`, `ground`,
    /// `paper_literal`).
    pub fn name(self) -> &'static str {
        match self {
            Configuration::Hover => "hover",
            Configuration::Ground => "ground",
            Configuration::PaperLiteral => "paper_literal",
        }
    }

    /// The switch values `(support, aero, ctrl)` of the configuration.
    fn switches(self) -> [(&'static str, f64); 3] {
        let (support, aero, ctrl) = match self {
            Configuration::Hover => (0.0, 1.0, 1.0),
            Configuration::Ground => (1.0, 1.0, 0.0),
            Configuration::PaperLiteral => (0.0, 0.0, 0.0),
        };
        [
            (names::SUPPORT, support),
            (names::AERO, aero),
            (names::CTRL, ctrl),
        ]
    }

    /// The parameter values that select this configuration in `model`: one per switch
    /// the model has.
    pub fn overrides(self, model: &dyn Model) -> Vec<(String, f64)> {
        self.switches()
            .into_iter()
            .filter(|(name, _)| model.ir().param_index(name).is_some())
            .map(|(name, value)| (name.to_string(), value))
            .collect()
    }
}

impl std::fmt::Display for Configuration {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Configuration {
    type Err = crate::choice::UnknownChoice;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Configuration::ALL
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| crate::choice::UnknownChoice {
                what: "configuration",
                given: s.into(),
                expected: "hover, ground or paper_literal",
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn calibre3() -> Box<dyn Model> {
        let path =
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/calibre3.mdl");
        crate::study::builtin::open_model(&path).unwrap()
    }

    #[test]
    fn hover_is_the_models_own_default() {
        let model = calibre3();
        for (name, value) in Configuration::Hover.overrides(model.as_ref()) {
            let i = model.ir().param_index(&name).unwrap();
            assert_eq!(model.values().params[i], value, "{name}");
        }
        assert_eq!(Configuration::Hover.overrides(model.as_ref()).len(), 3);
    }

    #[test]
    fn names_round_trip_and_unknown_names_are_refused() {
        for c in Configuration::ALL {
            assert_eq!(c.name().parse::<Configuration>().unwrap(), c);
        }
        let e = "floating".parse::<Configuration>().unwrap_err().to_string();
        assert!(
            e.contains("`floating`") && e.contains("paper_literal"),
            "{e}"
        );
    }
}

/// The articulated rotor of the default model against its closed forms.
#[cfg(test)]
mod rotor_tests {
    use crate::linear::{linearize, modes};
    use crate::model::Model;
    use crate::study::helicopter::runs;

    /// calibre3 with its fuselage made immovable (mass and inertias 10^9 times larger):
    /// the blades then move on a hub turning at constant speed, and the lag motion of each
    /// blade is the single-degree-of-freedom oscillator of its closed form.
    fn on_a_fixed_hub() -> Box<dyn Model> {
        let path =
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/calibre3.mdl");
        let sets: Vec<(String, f64)> = ["Mf", "Ixx_f", "Iyy_f", "Izz_f"]
            .iter()
            .map(|n| (n.to_string(), 1e9))
            .chain([("Omega_t".to_string(), 0.0), ("ctrl".to_string(), 0.0)])
            .collect();
        runs::open(&path, &sets).unwrap()
    }

    /// The articulated lag hinge (no spring): I λ² + c λ + e_h S Ω² = 0 with the blade's
    /// lag inertia I = m (l²/3 + c_b²/12) and first moment S = m l / 2 about the hinge,
    /// e_h = d + e from the shaft, and the damping c = c_lag + c_ai r_a² of the hinge and
    /// the air.
    #[test]
    fn the_articulated_lag_mode_matches_its_closed_form() {
        let model = on_a_fixed_hub();
        let p = |n: &str| runs::param(model.as_ref(), n).unwrap();
        assert_eq!(p("k_lag"), 0.0, "the lag hinge is articulated");
        let lin = linearize(model.as_ref(), 0.0).unwrap();
        let found = modes(&lin);
        for (coord, mass) in [("xi1", p("Mb")), ("xi2", p("Mb2"))] {
            let inertia = mass * (p("l").powi(2) / 3.0 + p("c_b").powi(2) / 12.0);
            let stiffness = (p("d") + p("e")) * mass * p("l") / 2.0 * p("Omega").powi(2);
            let damping = p("c_lag") + p("c_ai") * p("r_a").powi(2);
            let sigma = damping / (2.0 * inertia);
            let omega_d = (stiffness / inertia - sigma * sigma).sqrt();
            let mode = found
                .iter()
                .find(|m| m.dominant.first().is_some_and(|(s, _)| s == coord))
                .unwrap_or_else(|| panic!("no {coord} mode in {found:?}"));
            let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
            assert!(
                rel(-mode.eigenvalue_re, sigma) < 1e-6,
                "{coord}: {mode:?} vs {sigma}"
            );
            assert!(
                rel(mode.eigenvalue_im, omega_d) < 1e-6,
                "{coord}: {mode:?} vs {omega_d}"
            );
            // Without a spring the frequency is the centrifugal one, 0.436/rev.
            let per_rev = (stiffness / inertia).sqrt() / p("Omega");
            assert!((0.43..0.44).contains(&per_rev), "{coord}: {per_rev}/rev");
        }
    }

    /// The flap hinge with its root-flexibility spring: ν² = (1 + e_h S / I) Ω² + k / I
    /// with I = m l²/3 for the thin blade (its chord adds nothing about the flap axis),
    /// damped by c_flap and the air's c_an r_a².
    #[test]
    fn the_flap_mode_matches_its_closed_form_and_a_real_rotors_range() {
        let model = on_a_fixed_hub();
        let p = |n: &str| runs::param(model.as_ref(), n).unwrap();
        let lin = linearize(model.as_ref(), 0.0).unwrap();
        let found = modes(&lin);
        let mass = p("Mb");
        let inertia = mass * p("l").powi(2) / 3.0;
        let first = mass * p("l") / 2.0;
        let omega = p("Omega");
        let nu2 =
            (1.0 + (p("d") + p("e")) * first / inertia) * omega * omega + p("k_flap") / inertia;
        let sigma = (p("c_flap") + p("c_an") * p("r_a").powi(2)) / (2.0 * inertia);
        let omega_d = (nu2 - sigma * sigma).sqrt();
        let mode = found
            .iter()
            .find(|m| m.dominant.first().is_some_and(|(s, _)| s == "beta1"))
            .unwrap_or_else(|| panic!("no beta1 mode in {found:?}"));
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        assert!(
            rel(-mode.eigenvalue_re, sigma) < 1e-6,
            "{mode:?} vs {sigma}"
        );
        assert!(
            rel(mode.eigenvalue_im, omega_d) < 1e-6,
            "{mode:?} vs {omega_d}"
        );
        let per_rev = nu2.sqrt() / omega;
        assert!((1.0..=1.15).contains(&per_rev), "flap at {per_rev}/rev");
        assert!((per_rev - 1.149).abs() < 5e-4, "flap at {per_rev}/rev");
    }

    /// The attitude loop on each axis: L(s) = (Kp + Kd s) / (I_c s²) crosses |L| = 1 at
    /// ω_c = w_c √(2ζ² + √(4ζ⁴ + 1)), 1.543 w_c for ζ = 0.7: 0.77 Hz, at most the 1 Hz of a
    /// small helicopter's attitude loop and far below 1P.
    #[test]
    fn the_attitude_loop_crosses_over_below_one_hertz() {
        let path =
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/calibre3.mdl");
        let model = runs::open(&path, &[]).unwrap();
        let p = |n: &str| runs::param(model.as_ref(), n).unwrap();
        for axis in ["roll", "pitch", "yaw"] {
            let (kp, kd, i) = (
                p(&format!("Kp_{axis}")),
                p(&format!("Kd_{axis}")),
                p(&format!("I_c_{axis}")),
            );
            // |L(jw)| = 1: (Kp² + Kd² w²) = I² w⁴, a quadratic in w².
            let (a, b, c) = (i * i, -kd * kd, -kp * kp);
            let w2 = (-b + (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
            let f_hz = w2.sqrt() / (2.0 * std::f64::consts::PI);
            assert!((f_hz - 0.7714).abs() < 1e-3, "{axis}: crossover {f_hz} Hz");
        }
        assert!(p("Omega") / (2.0 * std::f64::consts::PI) > 25.0);
    }
}
