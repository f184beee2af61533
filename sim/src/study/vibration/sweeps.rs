//! The sweeps: the imbalance (the 1P amplitude should grow linearly with the mass
//! difference), the rotor speed (the lines should follow it), and the lag hinge spring
//! (does a line sit at the lag mode seen in the fixed frame, `|Ω − ν_ζ| / 2π`?).

use std::f64::consts::PI;

use super::analysis::{analyse_signal, linear_fit};
use super::runs::{Axis, Motion, Run, RunSpec, SignalId, Start};
use super::{VibrationConfig, names, rotor_lines};
use crate::spectrum::{Peak, peak_near, spectrum};
use crate::study::StudyError;

/// Which parameter a sweep varies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SweepKind {
    /// The second blade's mass `Mb2`.
    Imbalance,
    /// The main rotor speed `Omega` (tail rotor stopped).
    RotorSpeed,
    /// The lag hinge spring `k_lag` (started at rest, so the lag mode rings).
    LagSpring,
}

impl SweepKind {
    /// Identifier used in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            SweepKind::Imbalance => "imbalance",
            SweepKind::RotorSpeed => "rotor_speed",
            SweepKind::LagSpring => "lag_spring",
        }
    }

    /// The model parameter varied.
    pub fn parameter(self) -> &'static str {
        match self {
            SweepKind::Imbalance => names::MB2,
            SweepKind::RotorSpeed => names::OMEGA,
            SweepKind::LagSpring => names::rotor::K_LAG,
        }
    }

    /// The parameter's unit.
    pub fn unit(self) -> &'static str {
        match self {
            SweepKind::Imbalance => "kg",
            SweepKind::RotorSpeed => "rad/s",
            SweepKind::LagSpring => "N m/rad",
        }
    }
}

/// One point of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint {
    /// The parameter value.
    pub value: f64,
    /// `Ω / 2π` of the run (Hz).
    pub one_p_hz: f64,
    /// The largest peaks of the mass centre's x position.
    pub x_peaks: Vec<Peak>,
    /// The largest peaks of the mass centre's z position.
    pub z_peaks: Vec<Peak>,
    /// The 1P line of the mass centre's x position.
    pub one_p_x: Option<Peak>,
    /// Lag sweep: the predicted regressive lag line `|Ω − ν_ζ| / 2π` of blades 1 and 2 (Hz).
    pub predicted_hz: Vec<f64>,
    /// Lag sweep: the strongest x-position line within 1 Hz of each prediction.
    pub tracked: Vec<Option<Peak>>,
    /// Motion figures.
    pub motion: Motion,
    /// Why the run failed (no periodic orbit, a failed integration); the other fields are
    /// then empty.
    pub failure: Option<String>,
}

/// A finished sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// What was varied.
    pub kind: SweepKind,
    /// The points in sweep order.
    pub points: Vec<SweepPoint>,
    /// Imbalance sweep: the least-squares line of the 1P amplitude against the mass
    /// difference `Mb2 − Mb`: (R², slope in m/kg, intercept in m).
    pub fit: Option<(f64, f64, f64)>,
}

/// `n` evenly spaced values from `a` to `b`.
pub fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![a],
        _ => (0..n)
            .map(|k| a + (b - a) * k as f64 / (n - 1) as f64)
            .collect(),
    }
}

/// The runs of every sweep: (kind, [(value, run)]).
pub fn plan(config: &VibrationConfig, _omega: f64) -> Vec<(SweepKind, Vec<(f64, RunSpec)>)> {
    let run = |kind: SweepKind, value: f64, start: Start| {
        let mut overrides = config.sets.clone();
        overrides.push((names::OMEGA_T.to_string(), 0.0));
        overrides.push((kind.parameter().to_string(), value));
        (
            value,
            RunSpec {
                name: format!("{}={value}", kind.parameter()),
                overrides,
                start,
                t_end: config.sweep_t_end,
                dt_out: config.dt_out,
                find_orbit: false,
            },
        )
    };
    let mut plan = Vec::new();
    let lists = [
        (SweepKind::Imbalance, &config.imbalance_masses, config.start),
        (SweepKind::RotorSpeed, &config.omegas, config.start),
        (SweepKind::LagSpring, &config.lag_springs, Start::Rest),
    ];
    for (kind, values, start) in lists {
        if !values.is_empty() {
            plan.push((kind, values.iter().map(|&v| run(kind, v, start)).collect()));
        }
    }
    plan
}

/// Analyses the runs of one sweep.
pub fn evaluate(
    kind: SweepKind,
    runs: Vec<(f64, Result<Run, StudyError>)>,
    config: &VibrationConfig,
) -> Result<Sweep, StudyError> {
    let x_id = SignalId::cm_position(Axis::X);
    let z_id = SignalId::cm_position(Axis::Z);
    let mut points = Vec::new();
    for (value, run) in runs {
        let run = match run {
            Ok(run) => run,
            Err(e) => {
                points.push(SweepPoint {
                    value,
                    one_p_hz: f64::NAN,
                    x_peaks: Vec::new(),
                    z_peaks: Vec::new(),
                    one_p_x: None,
                    predicted_hz: Vec::new(),
                    tracked: Vec::new(),
                    motion: Motion::default(),
                    failure: Some(e.to_string()),
                });
                continue;
            }
        };
        let lines = rotor_lines(config, &run)?;
        let x = analyse_signal(&run, x_id, &lines, &config.analysis)?;
        let z = analyse_signal(&run, z_id, &lines, &config.analysis)?;
        let (mut predicted_hz, mut tracked) = (Vec::new(), Vec::new());
        if kind == SweepKind::LagSpring {
            let model = super::runs::open(&config.model, &run.spec.overrides)?;
            let f = super::rotor::frequencies(model.as_ref())?;
            let spec = spectrum(run.signal(x_id), run.spec.dt_out, &config.analysis.spectrum)
                .map_err(|e| e.to_string())?;
            for b in &f.blades {
                let hz = (f.omega - b.lag).abs() / (2.0 * PI);
                predicted_hz.push(hz);
                tracked.push(peak_near(&spec, hz, 1.0));
            }
        }
        points.push(SweepPoint {
            value,
            one_p_hz: run.omega / (2.0 * PI),
            x_peaks: x.peaks.iter().take(3).map(|p| p.peak).collect(),
            z_peaks: z.peaks.iter().take(3).map(|p| p.peak).collect(),
            one_p_x: x.one_p,
            predicted_hz,
            tracked,
            motion: run.motion.clone(),
            failure: None,
        });
    }
    let fit = if kind == SweepKind::Imbalance {
        let model = super::runs::open(&config.model, &config.sets)?;
        let mb = super::runs::param(model.as_ref(), names::MB)?;
        let ok: Vec<&SweepPoint> = points.iter().filter(|p| p.failure.is_none()).collect();
        let dm: Vec<f64> = ok.iter().map(|p| p.value - mb).collect();
        let amp: Vec<f64> = ok
            .iter()
            .map(|p| p.one_p_x.map_or(0.0, |q| q.amplitude))
            .collect();
        (ok.len() >= 3).then(|| linear_fit(&dm, &amp))
    } else {
        None
    };
    Ok(Sweep { kind, points, fit })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linspace_ends_exactly() {
        let v = linspace(0.121, 0.363, 5);
        assert_eq!(v.len(), 5);
        assert_eq!(v[0], 0.121);
        assert_eq!(v[4], 0.363);
        assert!((v[2] - 0.242).abs() < 1e-15);
    }
}
