//! `summary.json`: every figure of the report, with the inputs used. The fuselage mass
//! centre's position peaks are at `cases.<case>.<axis>.peaks`.

use serde_json::{Map, Value, json};

use super::analysis::{Attribution, ExplainedPeak, SignalSpectrum};
use super::evidence::{self, Evidence};
use super::rotor::{self, RotorFrequencies};
use super::runs::{Axis, Contacts, Motion, Point, Quantity, SignalId};
use super::sweeps::Sweep;
use super::{CaseResult, VibrationStudy, names};
use super::{leakage, sidebands};
use crate::spectrum::Peak;

/// The paper's reported lines (§4): X spectrum and Z spectrum (Hz).
pub const PAPER_X_HZ: [f64; 1] = [28.32];
/// The paper's Z lines (Hz).
pub const PAPER_Z_HZ: [f64; 2] = [16.36, 28.32];

fn peak(p: &Peak) -> Value {
    json!({"frequency_hz": p.frequency_hz, "amplitude": p.amplitude, "phase": p.phase})
}

fn evidence(e: &Evidence) -> Value {
    json!({
        "parameter": e.parameter,
        "delta": e.delta,
        "predicted_shift_hz": e.predicted_shift_hz,
        "measured_shift_hz": e.measured_shift_hz,
        "amplitude_ratio": e.amplitude_ratio,
        "outcome": e.outcome.name(),
        "agrees": e.agrees(),
    })
}

fn attribution(a: &Attribution) -> Value {
    json!({
        "line": a.line.label,
        "line_hz": a.line.frequency_hz,
        "cause": a.line.cause,
        "support": a.support().name(),
        "confirmed": a.confirmed(),
        "evidence": a.evidence.iter().map(evidence).collect::<Vec<_>>(),
    })
}

/// A peak with its verdict, its explanation (`explained_by`, only when explained), the
/// evidence (of the explanation; otherwise of the nearest candidate the verdict concerns),
/// the side lobe it is (`leakage`), its decay rate and every candidate tried.
fn explained(p: &ExplainedPeak) -> Value {
    let mut v = peak(&p.peak);
    if let Value::Object(m) = &mut v {
        m.insert("verdict".into(), json!(p.verdict().name()));
        m.insert("decay_per_s".into(), json!(p.decay_per_s));
        if let Some(a) = p.explanation() {
            m.insert(
                "explained_by".into(),
                json!({"line": a.line.label, "line_hz": a.line.frequency_hz, "cause": a.line.cause}),
            );
        }
        if let Some(l) = &p.leakage {
            m.insert(
                "leakage".into(),
                json!({
                    "of_hz": l.of_hz, "of_amplitude": l.of_amplitude,
                    "of_decay_per_s": l.decay_per_s, "expected_amplitude": l.expected_amplitude,
                }),
            );
        }
        let shown = p.shown_candidates().first().copied();
        m.insert(
            "evidence".into(),
            json!(shown.map_or(Vec::new(), |a| a.evidence.iter().map(evidence).collect())),
        );
        m.insert(
            "candidates".into(),
            json!(p.candidates.iter().map(attribution).collect::<Vec<_>>()),
        );
    }
    v
}

/// The raw resolution of the case spectra, `1 / (N dt)` (Hz; the first case's, which all
/// share when their records are as long).
pub fn spectrum_resolution_hz(study: &VibrationStudy) -> Option<f64> {
    study
        .cases
        .first()
        .and_then(|c| c.spectra.first())
        .map(|s| s.resolution_hz)
}

/// The paper's spectral resolution (Hz): 1 kHz sampling over 4096 points.
pub const PAPER_RESOLUTION_HZ: f64 = 1000.0 / 4096.0;

/// The rules of the attribution, as used.
fn attribution_rules() -> Value {
    json!({
        "min_shift_bins": evidence::MIN_SHIFT_BINS,
        "max_relative_change": evidence::MAX_RELATIVE,
        "enlargement_margin": evidence::ENLARGEMENT_MARGIN,
        "agreement_relative": 0.2,
        "agreement_absolute_bins": 1.0,
        "removal_kept_amplitude": evidence::KEPT_AMPLITUDE,
        "removal_gone_amplitude": evidence::GONE_AMPLITUDE,
        "leakage_bins": leakage::LEAKAGE_BINS,
        "leakage_margin": leakage::LEAKAGE_MARGIN,
        "highest_main_harmonic": rotor::MAIN_HARMONICS,
        "highest_tail_harmonic": rotor::TAIL_HARMONICS,
        "wobble_max_of_one_p": sidebands::WOBBLE_MAX_OF_ONE_P,
    })
}

fn spectrum(s: &SignalSpectrum) -> Value {
    json!({
        "peaks": s.peaks.iter().map(explained).collect::<Vec<_>>(),
        "one_p": s.one_p.as_ref().map(peak),
        "resolution_hz": s.resolution_hz,
    })
}

/// The skid contacts of a case on the ground.
fn contacts(c: &Contacts) -> Value {
    json!({
        "max_uplift_m": c.max_uplift_m,
        "min_force_n": c.min_force_n,
        "mean_force_n": c.mean_force_n,
        "min_force_each_n": c.min_force_each_n,
        "first_lift_off_s": c.first_lift_off_s,
    })
}

fn motion(m: &Motion) -> Value {
    json!({
        "max_pitch_rad": m.max_pitch, "max_roll_rad": m.max_roll, "yaw_rate_rad_s": m.yaw_rate,
        "max_lag_rad": m.max_lag, "max_flap_rad": m.max_flap, "max_feather_rad": m.max_feather,
        "tumble_time_s": m.tumble_time,
    })
}

fn case(c: &CaseResult) -> Value {
    let mut m = Map::new();
    m.insert("title".into(), json!(c.title));
    m.insert("configuration".into(), json!(c.configuration.name()));
    m.insert("start".into(), json!(c.run.spec.start.name()));
    m.insert(
        "overrides".into(),
        Value::Object(
            c.run
                .spec
                .overrides
                .iter()
                .map(|(k, v)| (k.clone(), json!(v)))
                .collect(),
        ),
    );
    m.insert("omega_rad_s".into(), json!(c.run.omega));
    m.insert("omega_t_rad_s".into(), json!(c.run.omega_t));
    if let Some(o) = &c.run.orbit {
        m.insert(
            "periodic_orbit".into(),
            json!({
                "period_s": o.period, "residual": o.residual, "newton_iterations": o.iterations,
                "max_multiplier_modulus": o.max_modulus(),
                "multipliers": o.multipliers.iter().map(|m| json!([m.multiplier_re, m.multiplier_im])).collect::<Vec<_>>(),
            }),
        );
    }
    if let Some(e) = &c.run.orbit_error {
        m.insert("orbit_error".into(), json!(e));
    }
    m.insert("motion".into(), motion(&c.run.motion));
    if let Some(k) = &c.run.contacts {
        m.insert("contacts".into(), contacts(k));
    }
    for s in &c.spectra {
        if s.id.point == Point::MassCentre && s.id.quantity == Quantity::Position {
            m.insert(s.id.axis_name().into(), spectrum(s));
        }
    }
    let signals: Map<String, Value> = c
        .spectra
        .iter()
        .map(|s| (s.id.column(), spectrum(s)))
        .collect();
    m.insert("signals".into(), Value::Object(signals));
    m.insert(
        "integrator".into(),
        json!({"steps": c.run.stats.steps, "rejected": c.run.stats.rejected, "rhs_evaluations": c.run.stats.rhs_evals}),
    );
    Value::Object(m)
}

fn rotor(r: &RotorFrequencies) -> Value {
    let tau = 2.0 * std::f64::consts::PI;
    json!({
        "omega_rad_s": r.omega, "one_p_hz": r.omega / tau, "omega_t_rad_s": r.omega_t,
        "hinge_offset_m": r.hinge_offset,
        "blades": r.blades.iter().map(|b| json!({
            "mass_kg": b.mass, "lag_rad_s": b.lag, "flap_rad_s": b.flap, "feather_rad_s": b.feather,
            "lag_regressive_hz": (r.omega - b.lag).abs() / tau, "lag_progressive_hz": (r.omega + b.lag) / tau,
            "flap_hz": b.flap / tau,
        })).collect::<Vec<_>>(),
        "lines": r.lines().iter().map(|l| json!({"line": l.label, "frequency_hz": l.frequency_hz, "cause": l.cause})).collect::<Vec<_>>(),
    })
}

fn sweep(s: &Sweep) -> Value {
    json!({
        "parameter": s.kind.parameter(), "unit": s.kind.unit(),
        "fit_one_p_x_vs_mass_difference": s.fit.map(|(r2, slope, intercept)| json!({"r_squared": r2, "slope_m_per_kg": slope, "intercept_m": intercept})),
        "points": s.points.iter().map(|p| json!({
            "value": p.value, "one_p_hz": p.one_p_hz,
            "one_p_x": p.one_p_x.as_ref().map(peak),
            "x_peaks": p.x_peaks.iter().map(peak).collect::<Vec<_>>(),
            "z_peaks": p.z_peaks.iter().map(peak).collect::<Vec<_>>(),
            "predicted_lag_regressive_hz": p.predicted_hz,
            "tracked_lag_line_x": p.tracked.iter().map(|t| t.as_ref().map(peak)).collect::<Vec<_>>(),
            "motion": motion(&p.motion),
            "failure": p.failure,
        })).collect::<Vec<_>>(),
    })
}

fn perturbation(p: &evidence::Perturbation) -> Value {
    match p.change {
        evidence::Change::Step {
            relative,
            zero_step,
        } => json!({
            "parameter": p.parameter, "change": "step", "relative": relative,
            "max_relative": evidence::MAX_RELATIVE,
            "zero_step": zero_step.map(|z| json!({"nominal": z.nominal, "max": z.max})),
        }),
        evidence::Change::Removal => json!({"parameter": p.parameter, "change": "removal"}),
    }
}

/// The whole summary.
pub fn summary(study: &VibrationStudy) -> Value {
    let c = &study.config;
    let parameters: Map<String, Value> = study
        .parameters
        .iter()
        .map(|p| (p.name.clone(), json!(p.value)))
        .collect();
    json!({
        "model": c.model.display().to_string(),
        "inputs": {
            "t_end_s": c.t_end, "sweep_t_end_s": c.sweep_t_end, "dt_out_s": c.dt_out,
            "start": c.start.name(), "skip_s": c.analysis.spectrum.skip,
            "window": c.analysis.spectrum.window.name(), "pad_factor": c.analysis.spectrum.pad_factor,
            "detrend": c.analysis.spectrum.detrend, "peak_threshold": c.analysis.peaks.threshold,
            "imbalance_masses_kg": c.imbalance_masses, "omegas_rad_s": c.omegas, "lag_springs_n_m_per_rad": c.lag_springs,
            "parameters": parameters,
            "perturbations": c.perturbations.iter().map(perturbation).collect::<Vec<_>>(),
            "evidence_cases": c.evidence_cases,
            "attribution_rules": attribution_rules(),
        },
        "spectrum_resolution_hz": spectrum_resolution_hz(study),
        "paper": {"x_hz": PAPER_X_HZ, "z_hz": PAPER_Z_HZ, "resolution_hz": PAPER_RESOLUTION_HZ},
        "rotor": rotor(&study.rotor),
        "cases": study.cases.iter().map(|k| (k.name.clone(), case(k))).collect::<Map<String, Value>>(),
        "failed": study.failed.iter().map(|f| json!({"name": f.name, "title": f.title, "error": f.error})).collect::<Vec<_>>(),
        "sweeps": study.sweeps.iter().map(|s| (s.kind.name().to_string(), sweep(s))).collect::<Map<String, Value>>(),
        "checks": checks(study),
        "controller_effect": controller_effect(study),
        "lift_off": lift_off(study),
    })
}

/// On the ground: the imbalance at which a contact first lifts, with its two check runs.
fn lift_off(study: &VibrationStudy) -> Value {
    match &study.lift_off {
        Ok(l) => json!({
            "reference_imbalance_kg": l.reference_imbalance_kg,
            "predicted_imbalance_kg": l.predicted_imbalance_kg,
            "first_contact": names::CONTACT_NORMALS[l.first_contact],
            "check_factor": super::ground::CHECK_FACTOR,
            "check": contacts(&l.below),
            "check_margin": l.check_margin(),
            "confirmed": l.confirmed(),
        }),
        Err(e) => json!({ "error": e.to_string() }),
    }
}

/// The flight controller's effect on the 1P–3P lines of the mass centre's acceleration
/// (`super::controller`): each harmonic under the model's controller and one of half its
/// bandwidth, and the largest relative
/// change; null when a case is missing.
fn controller_effect(study: &VibrationStudy) -> Value {
    let Some(changes) = super::controller::controller_effect(study) else {
        return Value::Null;
    };
    let max = changes
        .iter()
        .map(|c| c.relative_change())
        .fold(0.0f64, f64::max);
    json!({
        "nominal": super::controller::WITH_CONTROLLER,
        "slower": super::controller::SLOWER_CONTROLLER,
        "max_relative_change": max,
        "harmonics": changes.iter().map(|c| json!({
            "axis": c.axis.name(),
            "order": c.order,
            "nominal_m_s2": c.nominal,
            "slower_m_s2": c.slower,
            "relative_change": c.relative_change(),
        })).collect::<Vec<_>>(),
    })
}

/// The study's acceptance checks, as computed: the X dominant peak against 1P, the
/// balanced/imbalanced 1P ratio, and the imbalance sweep's R².
pub fn checks(study: &VibrationStudy) -> Value {
    let x = SignalId::cm_position(Axis::X);
    let one_p = study.rotor.omega / (2.0 * std::f64::consts::PI);
    let main = study.case("main_rotor_only").and_then(|c| c.spectrum(x));
    let bal = study.case("balanced").and_then(|c| c.spectrum(x));
    let dominant = main
        .and_then(|s| s.peaks.first())
        .map(|p| p.peak.frequency_hz);
    let ratio = match (main.and_then(|s| s.one_p), bal.and_then(|s| s.one_p)) {
        (Some(a), Some(b)) if b.amplitude > 0.0 => Some(a.amplitude / b.amplitude),
        _ => None,
    };
    let r2 = study.sweeps.iter().find_map(|s| s.fit.map(|f| f.0));
    let two_p = two_p_scaling(study);
    json!({
        "one_p_hz": one_p,
        "x_dominant_hz": dominant,
        "x_dominant_minus_one_p_hz": dominant.map(|f| f - one_p),
        "imbalanced_to_balanced_one_p_ratio": ratio,
        "imbalance_sweep_r_squared": r2,
        "z_two_p_imbalance_exponent": two_p,
    })
}

/// How the 2P line on Z scales with the imbalance: `ln(a / a₀) / ln(Δm / Δm₀)` between the
/// main case and the near-matched one (`imbalance_0p5g`); 1 for a line linear in the
/// imbalance, 2 for a quadratic one (a product of two 1P motions).
pub fn two_p_scaling(study: &VibrationStudy) -> Option<f64> {
    let z = SignalId::cm_position(Axis::Z);
    let amp = |name: &str| -> Option<(f64, f64)> {
        let case = study.case(name)?;
        let spec = case.spectrum(z)?;
        let f2 = 2.0 * case.run.omega / (2.0 * std::f64::consts::PI);
        let line = spec
            .tracking
            .iter()
            .filter(|p| (p.frequency_hz - f2).abs() < 0.5)
            .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))?;
        let mb2 = case
            .run
            .spec
            .overrides
            .iter()
            .find(|(n, _)| n == names::MB2)
            .map(|o| o.1);
        Some((line.amplitude, mb2.unwrap_or(study.mb2) - study.mb))
    };
    let (a, dm) = amp("main_rotor_only")?;
    let (a0, dm0) = amp("imbalance_0p5g")?;
    (dm > 0.0 && dm0 > 0.0 && dm != dm0).then(|| (a / a0).ln() / (dm / dm0).ln())
}
