//! The study's cases before they run: the model's own values they start from, the case
//! list, the perturbations that test each peak's explanation, and the perturbed runs.

use super::cases::{self, RunSpec, Start};
use super::{VibrationConfig, evidence, names};

/// The default perturbations: the rotor speed +2 %, and +10 % of the lag and flap
/// springs, the fuselage roll inertia and the skids' horizontal and vertical stiffness —
/// the parameters the candidate mechanisms depend on.
pub fn default_perturbations() -> Vec<evidence::Perturbation> {
    use evidence::Perturbation as P;
    vec![
        P::new(names::OMEGA, 0.02),
        P::new(names::rotor::K_LAG, 0.1),
        P::new(names::rotor::K_FLAP, 0.1),
        P::new(names::IXX_F, 0.1),
        P::new(names::K_SUPPORT_HORIZONTAL, 0.1),
        P::new(names::K_SUPPORT_VERTICAL, 0.1),
    ]
}

/// One case of the study before it runs.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseSpec {
    /// Identifier used in `summary.json`.
    pub name: String,
    /// One-line description.
    pub title: String,
    /// What to run.
    pub run: RunSpec,
}

/// The second blade's mass of the paper's imbalance (kg; the paper's §4 figure).
pub const PAPER_MB2: f64 = 0.282;

/// The model's own values of the study's case parameters.
pub(super) struct Defaults {
    /// First blade's mass (kg).
    pub mb: f64,
    /// Second blade's mass (kg).
    pub mb2: f64,
    /// Tail rotor speed (rad/s).
    pub omega_t: f64,
    /// Whether the model has the `support` parameter.
    pub has_support: bool,
    /// Whether the model has the `aero` parameter.
    pub has_aero: bool,
}

/// The cases: the model as it is (`main_rotor_only`, `both_rotors`, `balanced`,
/// `paper_start` from rest), a near-matched pair of blades (`imbalance_0p5g`), and the
/// paper's imbalance on the supported helicopter in both readings of its Mb2
/// (`paper_imbalance` 0.282 kg, `paper_double` 2 Mb) and in the paper's own setup, free in
/// space with no air (`paper_literal`). The paper's imbalances start from rest, as the
/// paper's runs did, and search their periodic orbit beside the run.
pub(super) fn case_specs(config: &VibrationConfig, d: &Defaults) -> Vec<CaseSpec> {
    let no_tail = (names::OMEGA_T.to_string(), 0.0);
    let mb2 = |v: f64| (names::MB2.to_string(), v);
    let case = |name: &str, title: String, overrides: Vec<(String, f64)>, start: Start| CaseSpec {
        name: name.into(),
        title,
        run: RunSpec {
            name: name.to_string(),
            overrides: config.sets.iter().cloned().chain(overrides).collect(),
            start,
            t_end: config.t_end,
            dt_out: config.dt_out,
            find_orbit: true,
        },
    };
    let imbalance_g = (d.mb2 - d.mb) * 1e3;
    let mut literal = vec![no_tail.clone(), mb2(PAPER_MB2)];
    if d.has_support {
        literal.push((names::SUPPORT.into(), 0.0));
    }
    if d.has_aero {
        literal.push((names::AERO.into(), 0.0));
    }
    vec![
        case(
            "main_rotor_only",
            format!("the model as it is (Mb2 = Mb + {imbalance_g:.3} g), tail rotor stopped"),
            vec![no_tail.clone()],
            config.start,
        ),
        case(
            "both_rotors",
            format!("the model as it is, tail rotor at {} rad/s", d.omega_t),
            vec![(names::OMEGA_T.into(), d.omega_t)],
            config.start,
        ),
        case(
            "balanced",
            format!(
                "balanced main rotor (Mb2 = Mb = {} kg), tail rotor stopped",
                d.mb
            ),
            vec![no_tail.clone(), mb2(d.mb)],
            config.start,
        ),
        case(
            "paper_start",
            "the model as it is, tail rotor stopped, started from rest as in the paper".into(),
            vec![no_tail.clone()],
            Start::Rest,
        ),
        case(
            "imbalance_0p5g",
            "a matched pair of blades (Mb2 = Mb + 0.5 g), tail rotor stopped".into(),
            vec![no_tail.clone(), mb2(d.mb + 5e-4)],
            config.start,
        ),
        case(
            "paper_double",
            format!(
                "the paper's \"double\" blade mass, Mb2 = 2 Mb = {} kg, from rest",
                2.0 * d.mb
            ),
            vec![no_tail.clone(), mb2(2.0 * d.mb)],
            Start::Rest,
        ),
        case(
            "paper_imbalance",
            format!("the paper's printed Mb2 = {PAPER_MB2} kg on this model, from rest"),
            vec![no_tail, mb2(PAPER_MB2)],
            Start::Rest,
        ),
        case(
            "paper_literal",
            format!("the paper's setup: Mb2 = {PAPER_MB2} kg, free in space, no air, from rest"),
            literal,
            Start::Rest,
        ),
    ]
}

/// The perturbed runs of one case: one per perturbation whose parameter the model has.
pub(super) fn perturbed_specs(
    config: &VibrationConfig,
    case: &CaseSpec,
) -> Result<Vec<(evidence::Perturbation, f64, RunSpec)>, String> {
    let model = cases::open(&config.model, &case.run.overrides)?;
    let mut out = Vec::new();
    for p in &config.perturbations {
        let Ok(base) = cases::param(model.as_ref(), &p.parameter) else {
            continue;
        };
        let delta = base * p.relative;
        let mut run = case.run.clone();
        run.name = format!("{}: {} {:+}", case.name, p.parameter, delta);
        run.overrides.retain(|(n, _)| n != &p.parameter);
        run.overrides.push((p.parameter.clone(), base + delta));
        out.push((p.clone(), delta, run));
    }
    Ok(out)
}
