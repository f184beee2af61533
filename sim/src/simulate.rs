//! Simulating a [`Model`]: integration from its initial state with samples of the state
//! and the outputs on an even time grid, inputs switched at given times (the integrator
//! restarts there) or following recorded series (signals), and a progress bar for long
//! runs.

use crate::integrate::{IntegrationError, OdeSystem, Options, RhsError, Stats, integrate_segments};
use crate::model::Model;
use crate::signal::{Drive, InputBinding, SignalBinding};

/// The sampled result of a simulation.
#[derive(Clone, Debug, Default)]
pub struct Trajectory {
    /// Column names: the free coordinates, the speeds, then the outputs.
    pub columns: Vec<String>,
    /// Sample times.
    pub t: Vec<f64>,
    /// One row per sample, in `columns` order.
    pub rows: Vec<Vec<f64>>,
    /// Integrator work counters.
    pub stats: Stats,
}

impl Trajectory {
    /// The index of a column by name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// One column as a series.
    pub fn series(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.column(name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }

    /// The CSV text: header `t,<columns>`, one row per sample, full precision.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("t");
        for c in &self.columns {
            s.push(',');
            s.push_str(c);
        }
        s.push('\n');
        for (t, row) in self.t.iter().zip(&self.rows) {
            s.push_str(&t.to_string());
            for v in row {
                s.push(',');
                s.push_str(&v.to_string());
            }
            s.push('\n');
        }
        s
    }
}

/// A piecewise-constant change of an input: from `time` on, input `input` is `value`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputSwitch {
    /// When the switch happens (s).
    pub time: f64,
    /// Index of the input.
    pub input: usize,
    /// The new value (SI).
    pub value: f64,
}

/// What to simulate and how.
#[derive(Clone, Debug)]
pub struct SimOptions {
    /// Start time (s).
    pub t0: f64,
    /// End time (s).
    pub t_end: f64,
    /// Sample interval (s).
    pub dt_out: f64,
    /// Integrator settings.
    pub integrator: Options,
    /// Show a progress bar on stderr (only drawn when stderr is a terminal).
    pub progress: bool,
    /// Series driving the model's signals (value, rate and acceleration); each must cover
    /// `[t0, t_end]`, and the integrator stops at each of its sample times (where the
    /// interpolant changes polynomial). An unbound signal keeps its input values (zero
    /// unless set); a bound one gets its values back when the run ends.
    pub signals: Vec<SignalBinding>,
    /// Series driving ordinary inputs (value only; they override input switches), with
    /// the same rules.
    pub input_series: Vec<InputBinding>,
}

/// Why a simulation failed, with what was computed before.
#[derive(Debug)]
pub struct SimError {
    /// The samples taken before the failure.
    pub partial: Trajectory,
    /// The failure (time, offending state, reason).
    pub error: IntegrationError,
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.error)
    }
}

impl std::error::Error for SimError {}

/// A model seen as an ODE system `x' = f(t, x)` (what the integrators take), with the
/// series that drive its signals and inputs written into its input values before every
/// evaluation.
pub struct ModelOde<'a> {
    /// The model whose right-hand side is integrated.
    pub model: &'a mut dyn Model,
    /// The bound series (empty: the inputs are left alone, at no cost).
    pub drive: Drive,
}

impl<'a> ModelOde<'a> {
    /// The model with no series bound.
    pub fn new(model: &'a mut dyn Model) -> Self {
        ModelOde {
            model,
            drive: Drive::default(),
        }
    }

    /// Writes the bound series' values at `t` into the model's inputs.
    pub fn drive_inputs(&mut self, t: f64) -> Result<(), String> {
        if self.drive.is_empty() {
            return Ok(());
        }
        self.drive.apply(t, &mut self.model.values_mut().inputs)
    }
}

impl OdeSystem for ModelOde<'_> {
    fn dim(&self) -> usize {
        self.model.n_states()
    }

    fn rhs(&mut self, t: f64, x: &[f64], dxdt: &mut [f64]) -> Result<(), RhsError> {
        self.drive_inputs(t).map_err(RhsError::new)?;
        self.model
            .rhs(t, x, dxdt)
            .map_err(|e| RhsError::new(e.to_string()))
    }
}

/// Simulates `model` from its initial state.
pub fn simulate(model: &mut dyn Model, opts: &SimOptions) -> Result<Trajectory, Box<SimError>> {
    simulate_with(model, opts, &[], |_, _, _| None)
}

/// Simulates `model`, stopping exactly at each of `switch_times` to let `decide(t, model,
/// samples so far)` return new input values (`Some(vec of (input, value))`) before the
/// integrator restarts; `None` leaves the inputs as they are.
pub fn simulate_with(
    model: &mut dyn Model,
    opts: &SimOptions,
    switch_times: &[f64],
    mut decide: impl FnMut(f64, &dyn Model, &Trajectory) -> Option<Vec<(usize, f64)>>,
) -> Result<Trajectory, Box<SimError>> {
    let mut traj = Trajectory {
        columns: model
            .coordinate_names()
            .into_iter()
            .chain(model.speed_names())
            .chain(model.output_names())
            .collect(),
        ..Trajectory::default()
    };
    let x0 = model.values().initial.clone();
    let n = model.n_speeds();
    let n_out = model.ir().outputs.len();
    let drive = match prepare_drive(&*model, opts) {
        Ok(d) => d,
        Err((t, message)) => {
            let refused = IntegrationError {
                t,
                state: x0,
                message,
                stats: Stats::default(),
            };
            return outcome(traj, Err(refused), None);
        }
    };
    // The integrator restarts at every sample time of a bound series, where the
    // interpolant changes polynomial, besides the caller's switch times.
    let breaks = drive.breakpoints(opts.t0, opts.t_end, switch_times);
    let saved_inputs = model.values().inputs.clone();
    let bar = progress_bar(opts);
    let mut sample_error: Option<IntegrationError> = None;
    let mut sys = ModelOde { model, drive };
    let pending = std::cell::RefCell::new(Vec::<(f64, Vec<f64>)>::new());
    let mut dx = vec![0.0; 2 * n];
    let mut out = vec![0.0; n_out];
    let result = integrate_segments(
        &mut sys,
        opts.t0,
        &x0,
        &breaks,
        opts.t_end,
        opts.dt_out,
        &opts.integrator,
        |t, x| {
            pending.borrow_mut().push((t, x.to_vec()));
            if let Some(bar) = &bar {
                bar.set_position(progress_pos(opts, t));
            }
        },
        |t, s: &mut ModelOde<'_>, _x| {
            flush(
                s,
                &mut traj,
                &mut pending.borrow_mut(),
                &mut dx,
                &mut out,
                &mut sample_error,
            );
            // Only the caller's switch times are decisions; a series' sample times are not.
            let switch =
                s.drive.is_empty() || switch_times.binary_search_by(|b| b.total_cmp(&t)).is_ok();
            if let Some(changes) = switch.then(|| decide(t, &*s.model, &traj)).flatten() {
                for (i, v) in changes {
                    s.model.values_mut().inputs[i] = v;
                }
            }
        },
    );
    flush(
        &mut sys,
        &mut traj,
        &mut pending.borrow_mut(),
        &mut dx,
        &mut out,
        &mut sample_error,
    );
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    // The series' last values must not outlive the run (an unbound run after it would
    // see a frozen base acceleration).
    sys.drive
        .restore(&saved_inputs, &mut sys.model.values_mut().inputs);
    outcome(traj, result, sample_error)
}

/// The trajectory, or the first failure (of the integration, else of a sample) with the
/// samples taken before it.
fn outcome(
    mut traj: Trajectory,
    result: Result<Stats, IntegrationError>,
    sample_error: Option<IntegrationError>,
) -> Result<Trajectory, Box<SimError>> {
    let error = match (result, sample_error) {
        (Ok(stats), None) => {
            traj.stats = stats;
            return Ok(traj);
        }
        (Ok(stats), Some(error)) => {
            traj.stats = stats;
            error
        }
        (Err(error), _) => {
            traj.stats = error.stats;
            error
        }
    };
    Err(Box::new(SimError {
        partial: traj,
        error,
    }))
}

/// The options' bindings checked against the model and the time span; the error gives
/// the time it concerns.
fn prepare_drive(model: &dyn Model, opts: &SimOptions) -> Result<Drive, (f64, String)> {
    let drive = Drive::new(model.ir(), &opts.signals, &opts.input_series)
        .map_err(|e| (opts.t0, e.to_string()))?;
    drive.check_span(opts.t0, opts.t_end)?;
    Ok(drive)
}

/// Turns buffered state samples into trajectory rows (state, then outputs).
fn flush(
    s: &mut ModelOde<'_>,
    traj: &mut Trajectory,
    pending: &mut Vec<(f64, Vec<f64>)>,
    dx: &mut [f64],
    out: &mut [f64],
    err: &mut Option<IntegrationError>,
) {
    let n = dx.len() / 2;
    for (t, x) in pending.drain(..) {
        if err.is_some() {
            break;
        }
        let ok = s.drive_inputs(t).and_then(|()| {
            s.model
                .rhs(t, &x, dx)
                .and_then(|_| s.model.outputs(t, &x, &dx[n..], out))
                .map_err(|e| e.to_string())
        });
        if let Err(message) = ok {
            *err = Some(IntegrationError {
                t,
                state: x,
                message,
                stats: Stats::default(),
            });
            break;
        }
        let mut row = x;
        row.extend_from_slice(out);
        traj.t.push(t);
        traj.rows.push(row);
    }
}

fn progress_pos(opts: &SimOptions, t: f64) -> u64 {
    (((t - opts.t0) / (opts.t_end - opts.t0)).clamp(0.0, 1.0) * 1000.0) as u64
}

fn progress_bar(opts: &SimOptions) -> Option<indicatif::ProgressBar> {
    opts.progress.then(|| {
        let bar = indicatif::ProgressBar::new(1000);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} simulating [{bar:40}] {percent}% ({elapsed})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    })
}
