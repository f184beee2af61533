//! The closed loop of the paper's §6–7 and the strategies it is compared with.
//!
//! Every `window` seconds (0.5 s in the paper) the loop takes the last window of the
//! fuselage mount's lateral and vertical motion (what a sensor on the fuselage gives),
//! finds each axis' dominant frequency with an FFT (Hann window, zero-padded, sub-bin
//! peak), asks a controller for the damping, and holds it for the next window (the
//! integrator restarts at each switch). The other strategies: a rigid mount, passive
//! dampers (nominal and the best single value for the scenario), clipped skyhook at a
//! fast controller rate, and an oracle that searches the best damping per window.

use serde::{Deserialize, Serialize};

use crate::model::Model;
use crate::simulate::{SimOptions, Trajectory};
use crate::spectrum::{PeakOptions, SpectrumOptions, Window, peaks, spectrum};
use crate::study::StudyError;

use super::metrics::{
    AxisMetrics, Camera, LosMetrics, STEADY_FROM, peak, span, steady_jitter, window_jitter,
};
use super::platform::{self, Damping, names};
use super::search::refine_log;

/// A system the loop drives: the platform (one-way, excited by a recorded or synthetic
/// mount motion) or the platform riding on the helicopter (coupled).
pub trait Plant: Sync {
    /// A fresh model, set up for the scenario (parameters set, initial state given).
    fn open(&self) -> Result<Box<dyn Model>, StudyError>;
    /// Simulation settings over `[t0, t_end]` (with the scenario's signal bindings).
    fn options(&self, t0: f64, t_end: f64, dt_out: f64) -> SimOptions;
    /// The scenario's length (s).
    fn t_end(&self) -> f64;
}

/// A damping strategy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Strategy {
    /// No isolator: the base is held to the mount by a very stiff connection.
    Rigid,
    /// A passive damper at the nominal damping.
    PassiveNominal,
    /// A passive damper at the best single damping for the scenario.
    PassiveBest,
    /// The paper's ANFIS, fed with the FFT's dominant frequencies every window.
    Anfis,
    /// Bilinear lookup in the reference table, fed the same way.
    Table,
    /// The same loop with the 3 × 3 system that learned `ln C` (a variant, not the paper's).
    AnfisLogC,
    /// The same loop with a 5 × 5 system learning C (a variant, not the paper's).
    Anfis5x5,
    /// The paper's ANFIS loop, but its first window's damping chosen from the FFT of the
    /// recorded drive's own first window: a look-ahead no real loop has, run only to show
    /// what the paper's first-half-second advantage would need (one-way drives only).
    AnfisLookAhead,
    /// Clipped (on-off) skyhook, per axis, at the fast controller rate.
    Skyhook,
    /// The best damping per window, searched from the state the oracle is in.
    Oracle,
}

impl Strategy {
    /// Every strategy, in report order.
    pub const ALL: [Strategy; 10] = [
        Strategy::Rigid,
        Strategy::PassiveNominal,
        Strategy::PassiveBest,
        Strategy::Anfis,
        Strategy::Table,
        Strategy::AnfisLogC,
        Strategy::Anfis5x5,
        Strategy::AnfisLookAhead,
        Strategy::Skyhook,
        Strategy::Oracle,
    ];

    /// The identifier used in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Strategy::Rigid => "rigid",
            Strategy::PassiveNominal => "passive_nominal",
            Strategy::PassiveBest => "passive_best",
            Strategy::Anfis => "anfis",
            Strategy::Table => "table",
            Strategy::AnfisLogC => "anfis_log_c",
            Strategy::Anfis5x5 => "anfis_5x5",
            Strategy::AnfisLookAhead => "anfis_look_ahead",
            Strategy::Skyhook => "skyhook",
            Strategy::Oracle => "oracle",
        }
    }
}

/// Settings of the loop and the strategies.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoopSettings {
    /// Scheduling window (s): FFT span and damping hold time.
    pub window_s: f64,
    /// Sample interval (s).
    pub dt_out_s: f64,
    /// The damping before the first decision and of the nominal passive damper (N s/m).
    pub c_nominal: f64,
    /// The damper's range (N s/m): every decision is clipped to it.
    pub c_range: [f64; 2],
    /// Damping candidates of the oracle and of the best passive search (N s/m).
    pub c_candidates: Vec<f64>,
    /// Golden-section evaluations refining the best passive damping.
    pub passive_refine: usize,
    /// Rate of the skyhook controller (Hz).
    pub skyhook_rate_hz: f64,
    /// Zero-padding factor of the window FFT.
    pub fft_pad: usize,
    /// Lines below this frequency are ignored (Hz): what is left of a drift.
    pub min_frequency_hz: f64,
    /// Stiffness of the rigid mount's connection (N/m).
    pub rigid_stiffness: f64,
    /// Damping ratio of the rigid mount's connection.
    pub rigid_damping_ratio: f64,
    /// The camera for pixel figures.
    pub camera: Camera,
}

impl LoopSettings {
    /// The paper's loop (0.5 s windows) with the table's candidates.
    pub fn new(c_candidates: Vec<f64>) -> Self {
        LoopSettings {
            window_s: 0.5,
            dt_out_s: 1e-3,
            c_nominal: 4.0,
            c_range: [0.5, 32.0],
            c_candidates,
            passive_refine: 6,
            skyhook_rate_hz: 1000.0,
            fft_pad: 8,
            min_frequency_hz: 1.0,
            rigid_stiffness: 1e7,
            rigid_damping_ratio: 0.2,
            camera: Camera::default(),
        }
    }

    /// The window boundaries after the start: `window, 2 window, …` below `t_end`.
    pub fn switch_times(&self, t_end: f64) -> Vec<f64> {
        multiples(self.window_s, t_end)
    }
}

/// The whole multiples `period, 2 period, …` of `period` below `t_end`.
fn multiples(period: f64, t_end: f64) -> Vec<f64> {
    let n = (t_end / period - 1e-9).floor() as usize;
    (1..=n)
        .map(|k| k as f64 * period)
        .filter(|&t| t < t_end - 1e-9)
        .collect()
}

/// One decision of a windowed schedule: from `t_s` on, damping `c`, chosen from the
/// dominant frequencies of the window before (none for the first window).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Decision {
    /// When the damping takes effect (s).
    pub t_s: f64,
    /// The lateral dominant frequency that chose it (Hz).
    pub f_y_hz: Option<f64>,
    /// The vertical dominant frequency (Hz).
    pub f_z_hz: Option<f64>,
    /// The damping (N s/m).
    pub c: f64,
}

/// The dominant frequency of `x` sampled every `dt` (Hz): the largest spectral line
/// above `min_hz`, located between bins. `None` for a flat record.
pub fn dominant_frequency(x: &[f64], dt: f64, pad: usize, min_hz: f64) -> Option<f64> {
    let opts = SpectrumOptions {
        window: Window::Hann,
        pad_factor: pad,
        skip: 0.0,
        detrend: true,
    };
    let spec = spectrum(x, dt, &opts).ok()?;
    let found = peaks(
        &spec,
        &PeakOptions {
            max_peaks: 1,
            min_frequency_hz: min_hz,
            ..PeakOptions::default()
        },
    );
    found.first().map(|p| p.frequency_hz)
}

/// What a strategy did and how the camera fared.
#[derive(Clone, Debug)]
pub struct StrategyRun {
    /// The strategy.
    pub strategy: Strategy,
    /// The whole run (state, then outputs).
    pub trajectory: Trajectory,
    /// The windowed decisions (empty for strategies without a schedule).
    pub schedule: Vec<Decision>,
    /// The constant damping of a passive strategy.
    pub fixed_c: Option<f64>,
    /// Figures of the run.
    pub metrics: StrategyMetrics,
}

/// Figures of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StrategyMetrics {
    /// Camera displacement, lateral.
    pub camera_y: AxisMetrics,
    /// Camera displacement, vertical.
    pub camera_z: AxisMetrics,
    /// Line of sight.
    pub los: LosMetrics,
    /// Largest isolator stroke, lateral and vertical (m).
    pub stroke_peak_m: [f64; 2],
    /// Largest damper force, lateral and vertical (N).
    pub damper_force_peak_n: [f64; 2],
    /// Per window of the run from its start: `sqrt(std(y)² + std(z)²)` about each
    /// window's own trend (m).
    pub window_criterion_m: Vec<f64>,
    /// The study's criterion ([`super::metrics::JITTER_DEFINITION`]): the RMS of the
    /// windows from 1 s on (m).
    pub criterion_m: f64,
}

fn column(traj: &Trajectory, name: &str) -> Result<Vec<f64>, StudyError> {
    traj.series(name).ok_or_else(|| StudyError::Missing {
        model: "plant",
        what: "column",
        name: name.into(),
    })
}

/// The figures of a run, windows of `settings.window_s`.
pub fn measure(traj: &Trajectory, settings: &LoopSettings) -> Result<StrategyMetrics, StudyError> {
    let t = &traj.t;
    let t0 = t.first().copied().unwrap_or(0.0);
    let y = column(traj, names::CAMERA[0])?;
    let z = column(traj, names::CAMERA[1])?;
    let pan = column(traj, names::LOS[0])?;
    let tilt = column(traj, names::LOS[1])?;
    let mut stroke = [0.0; 2];
    let mut force = [0.0; 2];
    for axis in 0..2 {
        stroke[axis] = peak(&column(traj, names::STROKE[axis])?);
        force[axis] = peak(&column(traj, names::DAMPER_FORCE[axis])?);
    }
    Ok(StrategyMetrics {
        camera_y: AxisMetrics::of(t, &y),
        camera_z: AxisMetrics::of(t, &z),
        los: LosMetrics::of(&pan, &tilt, settings.dt_out_s, &settings.camera),
        stroke_peak_m: stroke,
        damper_force_peak_n: force,
        window_criterion_m: window_jitter(t, &y, &z, t0, settings.window_s),
        criterion_m: steady_jitter(t, &y, &z, STEADY_FROM),
    })
}

/// A damping law from the dominant frequencies `(f_y, f_z)` (Hz) to C (N s/m).
pub type Controller<'a> = &'a (dyn Fn(f64, f64) -> f64 + Sync);

/// Runs the windowed loop with `controller`, the nominal damping in the first window.
pub fn scheduled(
    plant: &dyn Plant,
    settings: &LoopSettings,
    strategy: Strategy,
    controller: Controller<'_>,
) -> Result<StrategyRun, StudyError> {
    let first = Decision {
        t_s: 0.0,
        f_y_hz: None,
        f_z_hz: None,
        c: settings.c_nominal,
    };
    scheduled_from(plant, settings, strategy, controller, first)
}

/// The loop with its first window's damping chosen by `controller` from the dominant
/// frequencies of `mount`'s own first window ([`Strategy::AnfisLookAhead`]).
pub fn look_ahead(
    plant: &dyn Plant,
    settings: &LoopSettings,
    controller: Controller<'_>,
    mount: &super::scenarios::MountRecord,
) -> Result<StrategyRun, StudyError> {
    let window = |x: &[f64]| {
        let w = span(&mount.t, x, 0.0, settings.window_s);
        dominant_frequency(
            w,
            settings.dt_out_s,
            settings.fft_pad,
            settings.min_frequency_hz,
        )
    };
    let (fy, fz) = (window(&mount.y), window(&mount.z));
    let c = match (fy, fz) {
        (Some(a), Some(b)) => controller(a, b).clamp(settings.c_range[0], settings.c_range[1]),
        _ => settings.c_nominal,
    };
    let first = Decision {
        t_s: 0.0,
        f_y_hz: fy,
        f_z_hz: fz,
        c: if c.is_finite() { c } else { settings.c_nominal },
    };
    scheduled_from(plant, settings, Strategy::AnfisLookAhead, controller, first)
}

fn scheduled_from(
    plant: &dyn Plant,
    settings: &LoopSettings,
    strategy: Strategy,
    controller: Controller<'_>,
    first: Decision,
) -> Result<StrategyRun, StudyError> {
    let mut model = plant.open()?;
    let t_end = plant.t_end();
    let opts = plant.options(0.0, t_end, settings.dt_out_s);
    let switches = settings.switch_times(t_end);
    let initial = Damping::both(first.c);
    let mut schedule = vec![first];
    let mount = [
        index_of(model.as_ref(), names::MOUNT[0])?,
        index_of(model.as_ref(), names::MOUNT[1])?,
    ];
    let [lo, hi] = settings.c_range;
    let trajectory =
        platform::run_scheduled(model.as_mut(), &opts, initial, &switches, |t, traj| {
            let from = t - settings.window_s;
            let recent = |k: usize| -> Vec<f64> {
                let all: Vec<f64> = traj.rows.iter().map(|r| r[k]).collect();
                span(&traj.t, &all, from, t).to_vec()
            };
            let dt = settings.dt_out_s;
            let fy = dominant_frequency(
                &recent(mount[0]),
                dt,
                settings.fft_pad,
                settings.min_frequency_hz,
            );
            let fz = dominant_frequency(
                &recent(mount[1]),
                dt,
                settings.fft_pad,
                settings.min_frequency_hz,
            );
            let previous = schedule.last().map_or(settings.c_nominal, |d| d.c);
            let c = match (fy, fz) {
                (Some(a), Some(b)) => controller(a, b).clamp(lo, hi),
                _ => previous,
            };
            let c = if c.is_finite() { c } else { previous };
            schedule.push(Decision {
                t_s: t,
                f_y_hz: fy,
                f_z_hz: fz,
                c,
            });
            Some(Damping::both(c))
        })?;
    let metrics = measure(&trajectory, settings)?;
    Ok(StrategyRun {
        strategy,
        trajectory,
        schedule,
        fixed_c: None,
        metrics,
    })
}

/// The column index of `name` in a trajectory of `model` (state, then outputs).
fn index_of(model: &dyn Model, name: &str) -> Result<usize, StudyError> {
    model
        .coordinate_names()
        .into_iter()
        .chain(model.speed_names())
        .chain(model.output_names())
        .position(|c| c == name)
        .ok_or_else(|| StudyError::Missing {
            model: "plant",
            what: "column",
            name: name.into(),
        })
}

/// A passive damper at `c`.
pub fn passive(
    plant: &dyn Plant,
    settings: &LoopSettings,
    strategy: Strategy,
    c: f64,
) -> Result<StrategyRun, StudyError> {
    let mut model = plant.open()?;
    let opts = plant.options(0.0, plant.t_end(), settings.dt_out_s);
    let trajectory =
        platform::run_scheduled(model.as_mut(), &opts, Damping::both(c), &[], |_, _| None)?;
    let metrics = measure(&trajectory, settings)?;
    Ok(StrategyRun {
        strategy,
        trajectory,
        schedule: Vec::new(),
        fixed_c: Some(c),
        metrics,
    })
}

/// One constant damping tried for a scenario.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PassivePoint {
    /// The damping (N s/m).
    pub c: f64,
    /// The study's criterion (m).
    pub criterion_m: f64,
    /// Camera z standard deviation from 1 s on (m).
    pub z_std_steady_m: f64,
}

/// The best passive damper for the scenario: the candidates, then golden-section search
/// on `ln C` around the best, by the study's criterion (the steady jitter); with every
/// damping tried, in increasing C.
pub fn best_passive(
    plant: &dyn Plant,
    settings: &LoopSettings,
) -> Result<(StrategyRun, Vec<PassivePoint>), StudyError> {
    let mut runs = Vec::new();
    for &c in &settings.c_candidates {
        runs.push(passive(plant, settings, Strategy::PassiveBest, c)?);
    }
    let best = |runs: &[StrategyRun]| {
        (0..runs.len())
            .min_by(|&a, &b| {
                runs[a]
                    .metrics
                    .criterion_m
                    .total_cmp(&runs[b].metrics.criterion_m)
            })
            .unwrap_or(0)
    };
    let k = best(&runs);
    refine_log(&settings.c_candidates, k, settings.passive_refine, |c| {
        let run = passive(plant, settings, Strategy::PassiveBest, c)?;
        let f = run.metrics.criterion_m;
        runs.push(run);
        Ok(f)
    })?;
    let mut sweep: Vec<PassivePoint> = runs
        .iter()
        .map(|r| PassivePoint {
            c: r.fixed_c.unwrap_or(f64::NAN),
            criterion_m: r.metrics.criterion_m,
            z_std_steady_m: r.metrics.camera_z.std_steady_m,
        })
        .collect();
    sweep.sort_by(|a, b| a.c.total_cmp(&b.c));
    let k = best(&runs);
    Ok((runs.swap_remove(k), sweep))
}

/// The rigid mount: the isolator springs replaced by `rigid_stiffness` with damping
/// ratio `rigid_damping_ratio` on the payload mass.
pub fn rigid(plant: &dyn Plant, settings: &LoopSettings) -> Result<StrategyRun, StudyError> {
    let mut model = plant.open()?;
    for name in names::STIFFNESS {
        platform::set(model.as_mut(), name, settings.rigid_stiffness)?;
    }
    let m = platform::param(model.as_ref(), names::PAYLOAD_MASS)?;
    let c = 2.0 * settings.rigid_damping_ratio * (settings.rigid_stiffness * m).sqrt();
    let opts = plant.options(0.0, plant.t_end(), settings.dt_out_s);
    let trajectory =
        platform::run_scheduled(model.as_mut(), &opts, Damping::both(c), &[], |_, _| None)?;
    let metrics = measure(&trajectory, settings)?;
    Ok(StrategyRun {
        strategy: Strategy::Rigid,
        trajectory,
        schedule: Vec::new(),
        fixed_c: Some(c),
        metrics,
    })
}

/// Clipped skyhook at `skyhook_rate_hz`: on each axis the maximum damping while the
/// base's absolute velocity and the isolator's relative speed have the same sign (the
/// damper then pushes against the absolute motion), the minimum otherwise.
pub fn skyhook(plant: &dyn Plant, settings: &LoopSettings) -> Result<StrategyRun, StudyError> {
    let mut model = plant.open()?;
    let t_end = plant.t_end();
    let opts = plant.options(0.0, t_end, settings.dt_out_s);
    let switches = multiples(1.0 / settings.skyhook_rate_hz, t_end);
    let v_abs = [
        index_of(model.as_ref(), names::BASE_VELOCITY[0])?,
        index_of(model.as_ref(), names::BASE_VELOCITY[1])?,
    ];
    let v_rel = [
        index_of(model.as_ref(), names::STROKE_RATE[0])?,
        index_of(model.as_ref(), names::STROKE_RATE[1])?,
    ];
    let [lo, hi] = settings.c_range;
    let law = |row: &[f64], axis: usize| {
        if row[v_abs[axis]] * row[v_rel[axis]] > 0.0 {
            hi
        } else {
            lo
        }
    };
    let trajectory = platform::run_scheduled(
        model.as_mut(),
        &opts,
        Damping::both(lo),
        &switches,
        |_, traj| {
            traj.rows.last().map(|row| Damping {
                y: law(row, 0),
                z: law(row, 1),
            })
        },
    )?;
    let metrics = measure(&trajectory, settings)?;
    Ok(StrategyRun {
        strategy: Strategy::Skyhook,
        trajectory,
        schedule: Vec::new(),
        fixed_c: None,
        metrics,
    })
}
