//! The study's acceptance checks on a shortened run of `models/calibre3.mdl`: the X
//! spectrum's dominant line at 1P, the balanced rotor's 1P line at least 100 times weaker,
//! and the 1P amplitude linear in the imbalance.

use std::f64::consts::PI;
use std::path::PathBuf;

use super::runs::{Axis, SignalId};
use super::*;

fn model_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/calibre3.mdl")
}

/// A short study: 1.5 s runs, 0.5 s skipped, the imbalance sweep only.
fn short_config() -> VibrationConfig {
    let mut c = VibrationConfig::new(model_path());
    c.t_end = 1.5;
    c.sweep_t_end = 1.5;
    c.omegas.clear();
    c.lag_springs.clear();
    c.perturbations = vec![
        evidence::Perturbation::new(names::OMEGA, 0.02),
        evidence::Perturbation::new(names::IXX_F, 0.1),
    ];
    c.evidence_cases = vec!["main_rotor_only".into()];
    c.progress = false;
    c
}

#[test]
fn short_study_meets_the_issue_checks() {
    let study = run_study(&short_config()).expect("the study runs");
    let x = SignalId::cm_position(Axis::X);
    let one_p = study.rotor.omega / (2.0 * PI);
    let main = study
        .case("main_rotor_only")
        .and_then(|c| c.spectrum(x))
        .expect("main case");
    let top = main.peaks.first().expect("a peak");
    assert!(
        (top.peak.frequency_hz - one_p).abs() < 0.05,
        "dominant X line {top:?}, 1P = {one_p} Hz"
    );
    // The 1P attribution is tested and confirmed: the rotor speed moves it by its change
    // over 2π (enlarged from 2 % until that is three bins of the 1 s record), the roll
    // inertia not at all.
    assert_eq!(top.verdict(), analysis::Verdict::Explained, "{top:?}");
    let ev = &top.explanation().expect("explained").evidence;
    let speed = ev
        .iter()
        .find(|e| e.parameter == names::OMEGA)
        .expect("Omega");
    assert!((speed.predicted_shift_hz.unwrap() - speed.delta / (2.0 * PI)).abs() < 1e-9);
    assert!(speed.agrees(), "{speed:?}");
    // The 2P line on Z is quadratic in the imbalance (5 g against 0.5 g: 100 times).
    let k = summary::two_p_scaling(&study).expect("2P on Z in both cases");
    assert!((k - 2.0).abs() < 0.2, "2P exponent {k}");
    // The steady state on the skids is stable.
    let orbit = study
        .case("main_rotor_only")
        .unwrap()
        .run
        .orbit
        .as_ref()
        .unwrap();
    assert!(
        orbit.max_modulus() <= crate::linear::periodic::STABLE_MODULUS,
        "{}",
        orbit.max_modulus()
    );
    let balanced = study
        .case("balanced")
        .and_then(|c| c.spectrum(x))
        .expect("balanced case");
    let (a, b) = (
        main.one_p.expect("1P").amplitude,
        balanced.one_p.map_or(0.0, |p| p.amplitude),
    );
    assert!(a >= 100.0 * b, "imbalanced 1P {a} m, balanced {b} m");
    let sweep = study
        .sweeps
        .iter()
        .find(|s| s.kind == sweeps::SweepKind::Imbalance)
        .expect("sweep");
    let (r2, slope, _) = sweep.fit.expect("a fit");
    assert!(r2 > 0.999, "R^2 = {r2}");
    // Independent scale: the fuselage circles the vehicle's fixed mass centre with radius
    // (Mb2 - Mb) r_cm / M_total, r_cm = d + e + l/2 = 0.345 m, M_total = 2.916 kg, so the
    // slope of the 1P amplitude is near 0.345 / 2.916 = 0.118 m/kg (within 30 %: the
    // rotor's other masses and the fuselage's rocking move it).
    assert!((slope - 0.118).abs() < 0.3 * 0.118, "slope {slope} m/kg");
    ground_and_controller_checks(&study);
}

/// On the ground the contacts only push, whatever the imbalance; the paper's imbalance
/// lifts them, the model's 5 g does not, and the lift-off imbalance predicted from the 5 g
/// case is confirmed by its check run. Hovering, halving the flight controller's bandwidth
/// (crossover 0.77 -> 0.39 Hz, both far below 1P) changes the rotor's 1P-3P lines by less
/// than 2 %.
fn ground_and_controller_checks(study: &VibrationStudy) {
    let contacts = |name: &str| {
        study
            .case(name)
            .and_then(|c| c.run.contacts.clone())
            .unwrap_or_else(|| panic!("{name} has contacts"))
    };
    let ground = contacts("ground");
    assert!(ground.first_lift_off_s.is_none(), "{ground:?}");
    assert!(ground.min_force_n > 0.0, "{ground:?}");
    let paper = contacts("ground_paper_imbalance");
    assert!(paper.min_force_n >= 0.0, "a contact pulled: {paper:?}");
    assert!(
        paper.first_lift_off_s.is_some() && paper.max_uplift_m > 0.0,
        "{paper:?}"
    );
    // The static share of the weight: the four mean forces carry M_total g = 28.6 N.
    let weight: f64 = ground.mean_force_n.iter().sum();
    assert!((weight - 2.916 * 9.81).abs() < 0.02 * weight, "{weight} N");
    let lift = study.lift_off.as_ref().expect("a lift-off imbalance");
    assert!(lift.confirmed(), "{lift:?}");
    assert!(lift.predicted_imbalance_kg > 0.005, "{lift:?}");
    let changes = controller::controller_effect(study).expect("both controller cases");
    for c in &changes {
        assert!(c.relative_change() < 0.02, "{c:?}");
    }
}

/// The full default study, written to `results/vibration/` (run with `--ignored`).
#[test]
#[ignore]
fn default_study_writes_its_outputs() {
    let config = VibrationConfig::new(model_path());
    let started = std::time::Instant::now();
    let study = run_study(&config).expect("the study runs");
    let out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../results/vibration");
    let report =
        write_outputs(&study, &out, crate::plot::ImageFormat::Svg).expect("outputs written");
    eprintln!(
        "{}\nreport: {} ({:.1} s)",
        checks_line(&study),
        report.display(),
        started.elapsed().as_secs_f64()
    );
    assert!(report.exists());
}
