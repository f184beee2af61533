//! `summary.json`: every figure of the report, with the inputs used. The fuselage mass
//! centre's position peaks are at `cases.<case>.<axis>.peaks`.

use serde_json::{Map, Value, json};

use super::analysis::{Attribution, ExplainedPeak, SignalSpectrum};
use super::cases::{Axis, Motion, Point, Quantity, SignalId};
use super::evidence::Evidence;
use super::rotor::RotorFrequencies;
use super::sweeps::Sweep;
use super::{CaseResult, VibrationStudy, names};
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
        "agrees": e.agrees,
    })
}

fn attribution(a: &Attribution) -> Value {
    json!({
        "line": a.line.label,
        "line_hz": a.line.frequency_hz,
        "cause": a.line.cause,
        "confirmed": a.confirmed(),
        "evidence": a.evidence.iter().map(evidence).collect::<Vec<_>>(),
    })
}

/// A peak with its verdict, its explanation (`explained_by`), the evidence for it (or,
/// when every candidate was refuted, against the nearest one) and every candidate tried.
fn explained(p: &ExplainedPeak) -> Value {
    let mut v = peak(&p.peak);
    if let Value::Object(m) = &mut v {
        m.insert("verdict".into(), json!(p.verdict().name()));
        if let Some(a) = p.explanation() {
            m.insert(
                "explained_by".into(),
                json!({"line": a.line.label, "line_hz": a.line.frequency_hz, "cause": a.line.cause}),
            );
        }
        let shown = p.explanation().or(p.candidates.first());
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

fn spectrum(s: &SignalSpectrum) -> Value {
    json!({
        "peaks": s.peaks.iter().map(explained).collect::<Vec<_>>(),
        "one_p": s.one_p.as_ref().map(peak),
        "resolution_hz": s.resolution_hz,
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
                "multipliers": o.multipliers.iter().map(|(re, im)| json!([re, im])).collect::<Vec<_>>(),
            }),
        );
    }
    if let Some(e) = &c.run.orbit_error {
        m.insert("orbit_error".into(), json!(e));
    }
    m.insert("motion".into(), motion(&c.run.motion));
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
            "perturbations": c.perturbations.iter().map(|p| json!({"parameter": p.parameter, "relative": p.relative})).collect::<Vec<_>>(),
            "evidence_cases": c.evidence_cases,
        },
        "paper": {"x_hz": PAPER_X_HZ, "z_hz": PAPER_Z_HZ},
        "rotor": rotor(&study.rotor),
        "cases": study.cases.iter().map(|k| (k.name.clone(), case(k))).collect::<Map<String, Value>>(),
        "failed": study.failed.iter().map(|f| json!({"name": f.name, "title": f.title, "error": f.error})).collect::<Vec<_>>(),
        "sweeps": study.sweeps.iter().map(|s| (s.kind.name().to_string(), sweep(s))).collect::<Map<String, Value>>(),
        "checks": checks(study),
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
