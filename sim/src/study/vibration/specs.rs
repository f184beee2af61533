//! The study's cases before they run: the model's own values they start from, the case
//! list, the perturbations that test each peak's explanation, and the perturbed runs.

use super::runs::{self, RunSpec, Start};
use super::{VibrationConfig, evidence, names};
use crate::study::StudyError;
use crate::study::configuration::Configuration;

/// The default perturbations, each the first size of a step the evidence enlarges when a
/// candidate needs it (up to ±50 % of the value; [`evidence`]): the rotor speed +3 % (1P
/// moves by about 0.85 Hz, four bins of a 4.5 s record; a turning tail rotor is geared to
/// it), +10 % of the fuselage roll inertia and of the skids' horizontal and vertical
/// stiffness, +10 % of the lag and flap springs — or, for a spring of 0 (an articulated
/// hinge), an absolute step of 10 N m/rad up to 100 N m/rad for the lag hinge and
/// 40 N m/rad up to 400 N m/rad for the flap hinge (about 14 % and 10 % of the blade's
/// centrifugal stiffness about each hinge, `Ω² e_h S` ≈ 74 N m/rad and `Ω² I_β` ≈
/// 390 N m/rad at 1700 rpm) — and the tail rotor stopped (`Omega_t = 0`, in the cases
/// where it turns), which tells its lines from the main rotor's harmonics.
pub fn default_perturbations() -> Vec<evidence::Perturbation> {
    use evidence::{AbsoluteStep, Perturbation as P};
    vec![
        P::new(names::OMEGA, 0.03),
        P::with_zero_step(
            names::rotor::K_LAG,
            0.1,
            AbsoluteStep {
                nominal: 10.0,
                max: 100.0,
            },
        ),
        P::with_zero_step(
            names::rotor::K_FLAP,
            0.1,
            AbsoluteStep {
                nominal: 40.0,
                max: 400.0,
            },
        ),
        P::new(names::IXX_F, 0.1),
        P::new(names::K_SUPPORT_HORIZONTAL, 0.1),
        P::new(names::K_SUPPORT_VERTICAL, 0.1),
        P::removal(names::OMEGA_T),
    ]
}

/// One case of the study before it runs.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseSpec {
    /// Identifier used in `summary.json`.
    pub name: String,
    /// One-line description.
    pub title: String,
    /// The configuration the case runs in.
    pub configuration: Configuration,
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
    /// The attitude loop's closed-loop natural frequency (rad/s; 0 when the model has no
    /// controller).
    pub w_ctrl: f64,
    /// The parameter values of each configuration in this model
    /// ([`Configuration::overrides`]).
    pub switches: Vec<(Configuration, Vec<(String, f64)>)>,
}

impl Defaults {
    /// The parameter values that select `configuration`.
    fn switches(&self, configuration: Configuration) -> Vec<(String, f64)> {
        self.switches
            .iter()
            .find(|(c, _)| *c == configuration)
            .map(|(_, o)| o.clone())
            .unwrap_or_default()
    }
}

/// The names of the cases of a study of `config`, in order (their CSV series are
/// `NAME.csv`): the names [`case_specs`] gives, which do not depend on the model's values.
pub(super) fn case_names(config: &VibrationConfig) -> Vec<String> {
    let any = Defaults {
        mb: 0.0,
        mb2: 0.0,
        omega_t: 0.0,
        w_ctrl: 0.0,
        switches: Vec::new(),
    };
    case_specs(config, &any)
        .into_iter()
        .map(|c| c.name)
        .collect()
}

/// What one case varies: its name, title, configuration, own parameter values and start.
struct CaseDef {
    name: &'static str,
    title: String,
    configuration: Configuration,
    own: Vec<(String, f64)>,
    start: Start,
}

/// The cases. Hovering (the default configuration): the model as it is
/// (`main_rotor_only`, `both_rotors`, `balanced`, `paper_start` from rest), the main case
/// under a controller of half the bandwidth (`hover_slower_controller`), a near-matched
/// pair of blades (`imbalance_0p5g`), and the paper's imbalance in both readings of its Mb2
/// (`paper_imbalance` 0.282 kg, `paper_double` 2 Mb). On the ground: the model's imbalance
/// (`ground`) and the paper's (`ground_paper_imbalance`). The paper's own set-up, free in
/// space with no air and no controller (`paper_literal`). The paper's imbalances start
/// from rest, as the paper's runs did, and search their periodic orbit beside the run.
/// Every case's values are the `--set` values, then its configuration's switches, then
/// its own: a case is what its configuration says.
pub(super) fn case_specs(config: &VibrationConfig, d: &Defaults) -> Vec<CaseSpec> {
    let mut defs = hover_cases(config, d);
    defs.extend(paper_and_ground_cases(config, d));
    defs.into_iter()
        .map(|c| CaseSpec {
            name: c.name.into(),
            title: c.title,
            configuration: c.configuration,
            run: RunSpec {
                name: c.name.to_string(),
                overrides: config
                    .sets
                    .iter()
                    .cloned()
                    .chain(d.switches(c.configuration))
                    .chain(c.own)
                    .collect(),
                start: c.start,
                t_end: config.t_end,
                dt_out: config.dt_out,
                find_orbit: true,
            },
        })
        .collect()
}

/// One case's definition.
fn def(
    name: &'static str,
    title: String,
    configuration: Configuration,
    own: Vec<(String, f64)>,
    start: Start,
) -> CaseDef {
    CaseDef {
        name,
        title,
        configuration,
        own,
        start,
    }
}

/// The tail rotor stopped.
fn no_tail() -> (String, f64) {
    (names::OMEGA_T.to_string(), 0.0)
}

/// The second main blade's mass set to `v` (kg).
fn mb2(v: f64) -> (String, f64) {
    (names::MB2.to_string(), v)
}

/// The hovering cases of the model as it is and of its variants, in report order.
fn hover_cases(config: &VibrationConfig, d: &Defaults) -> Vec<CaseDef> {
    use Configuration::Hover;
    let imbalance_g = (d.mb2 - d.mb) * 1e3;
    vec![
        def(
            "main_rotor_only",
            format!(
                "hovering, the model as it is (Mb2 = Mb + {imbalance_g:.3} g), tail rotor stopped"
            ),
            Hover,
            vec![no_tail()],
            config.start,
        ),
        def(
            "both_rotors",
            format!(
                "hovering, the model as it is, tail rotor at {} rad/s",
                d.omega_t
            ),
            Hover,
            vec![(names::OMEGA_T.into(), d.omega_t)],
            config.start,
        ),
        def(
            super::controller::SLOWER_CONTROLLER,
            format!(
                "hovering under a controller of half the bandwidth (w_c / 2: gains Kp / 4, Kd / 2), the model as it is (Mb2 = Mb + {imbalance_g:.3} g), tail rotor stopped"
            ),
            Hover,
            vec![no_tail(), (names::W_CTRL.into(), d.w_ctrl / 2.0)],
            config.start,
        ),
        def(
            "balanced",
            format!(
                "hovering, balanced main rotor (Mb2 = Mb = {} kg), tail rotor stopped",
                d.mb
            ),
            Hover,
            vec![no_tail(), mb2(d.mb)],
            config.start,
        ),
        def(
            "paper_start",
            "hovering, the model as it is, tail rotor stopped, started from rest as in the paper"
                .into(),
            Hover,
            vec![no_tail()],
            Start::Rest,
        ),
        def(
            "imbalance_0p5g",
            "hovering, a matched pair of blades (Mb2 = Mb + 0.5 g), tail rotor stopped".into(),
            Hover,
            vec![no_tail(), mb2(d.mb + 5e-4)],
            config.start,
        ),
    ]
}

/// The paper's imbalances hovering, the ground cases and the paper's own set-up, in report
/// order.
fn paper_and_ground_cases(config: &VibrationConfig, d: &Defaults) -> Vec<CaseDef> {
    use Configuration::{Ground, Hover, PaperLiteral};
    let imbalance_g = (d.mb2 - d.mb) * 1e3;
    vec![
        def(
            "paper_double",
            format!(
                "hovering, the paper's \"double\" blade mass, Mb2 = 2 Mb = {} kg, from rest",
                2.0 * d.mb
            ),
            Hover,
            vec![no_tail(), mb2(2.0 * d.mb)],
            Start::Rest,
        ),
        def(
            "paper_imbalance",
            format!("hovering, the paper's printed Mb2 = {PAPER_MB2} kg, from rest"),
            Hover,
            vec![no_tail(), mb2(PAPER_MB2)],
            Start::Rest,
        ),
        def(
            "ground",
            format!(
                "on the ground, the model as it is (Mb2 = Mb + {imbalance_g:.3} g), tail rotor stopped"
            ),
            Ground,
            vec![no_tail()],
            config.start,
        ),
        def(
            "ground_paper_imbalance",
            format!("on the ground, the paper's Mb2 = {PAPER_MB2} kg, from rest"),
            Ground,
            vec![no_tail(), mb2(PAPER_MB2)],
            Start::Rest,
        ),
        def(
            "paper_literal",
            format!(
                "the paper's set-up: Mb2 = {PAPER_MB2} kg, free in space, no air, no controller, from rest"
            ),
            PaperLiteral,
            vec![no_tail(), mb2(PAPER_MB2)],
            Start::Rest,
        ),
    ]
}

/// A perturbed run of a case before it runs.
#[derive(Clone, Debug, PartialEq)]
pub struct PerturbedSpec {
    /// The perturbation.
    pub perturbation: evidence::Perturbation,
    /// The parameter's value in the case (SI).
    pub base: f64,
    /// Its change (SI).
    pub delta: f64,
    /// The case's own run.
    pub case_run: RunSpec,
    /// The case's tail rotor speed (rad/s), geared to a perturbed main rotor speed.
    pub omega_t: f64,
    /// The perturbed run.
    pub run: RunSpec,
}

impl PerturbedSpec {
    /// The same perturbation of the same case with the change `delta`.
    pub fn resized(&self, delta: f64) -> Self {
        perturbed_spec(
            &self.case_run,
            &self.perturbation,
            self.base,
            delta,
            self.omega_t,
        )
    }
}

/// The run of `case_run` with `perturbation`'s parameter changed from `base` by `delta`.
/// A change of the main rotor speed changes a turning tail rotor's speed by the same
/// factor (the tail is geared to the main rotor; the run stays periodic).
fn perturbed_spec(
    case_run: &RunSpec,
    perturbation: &evidence::Perturbation,
    base: f64,
    delta: f64,
    omega_t: f64,
) -> PerturbedSpec {
    let name = &perturbation.parameter;
    let mut run = case_run.clone();
    run.name = format!("{}: {} {:+}", case_run.name, name, delta);
    let mut set = vec![(name.clone(), base + delta)];
    if name == names::OMEGA && omega_t != 0.0 && base != 0.0 {
        set.push((names::OMEGA_T.into(), omega_t * (base + delta) / base));
    }
    run.overrides
        .retain(|(n, _)| set.iter().all(|(m, _)| m != n));
    run.overrides.extend(set);
    PerturbedSpec {
        perturbation: perturbation.clone(),
        base,
        delta,
        case_run: case_run.clone(),
        omega_t,
        run,
    }
}

/// The perturbed runs of one case (none for the skids' stiffnesses of a case that is not
/// on the ground) at their first sizes: one per perturbation whose
/// parameter the model has and that applies to its value (a relative step of a value
/// of 0 with no absolute step, or a removal of a source already off, does not).
pub(super) fn perturbed_specs(
    config: &VibrationConfig,
    case: &CaseSpec,
) -> Result<Vec<PerturbedSpec>, StudyError> {
    let model = runs::open(&config.model, &case.run.overrides)?;
    let omega_t = runs::param(model.as_ref(), names::OMEGA_T).unwrap_or(0.0);
    // The skids' stiffnesses act only on the ground: hovering they move nothing.
    let inert: &[&str] = if super::steady::supported(model.as_ref()) {
        &[]
    } else {
        &[names::K_SUPPORT_HORIZONTAL, names::K_SUPPORT_VERTICAL]
    };
    let mut out = Vec::new();
    for p in &config.perturbations {
        if inert.contains(&p.parameter.as_str()) {
            continue;
        }
        let Ok(base) = runs::param(model.as_ref(), &p.parameter) else {
            continue;
        };
        let Some(delta) = p.first_delta(base) else {
            continue;
        };
        out.push(perturbed_spec(&case.run, p, base, delta, omega_t));
    }
    Ok(out)
}
