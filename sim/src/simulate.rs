//! Simulating a [`Model`]: integration from its initial state with samples of the state
//! and the outputs on an even time grid, inputs switched at given times (the integrator
//! restarts there) or following recorded series (signals), and a progress bar for long
//! runs.

use crate::integrate::{IntegrationError, OdeSystem, Options, RhsError, Stats, integrate_observed};
use crate::model::Model;
use crate::signal::{Drive, DriveError, InputBinding, SignalBinding};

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
    pub fn drive_inputs(&mut self, t: f64) -> Result<(), DriveError> {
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
        self.drive_inputs(t)
            .map_err(|e| RhsError::new(e.to_string()))?;
        self.model
            .rhs(t, x, dxdt)
            .map_err(|e| RhsError::new(e.to_string()))
    }

    fn switch_count(&self) -> usize {
        self.model.switch_count()
    }

    /// The model's switching functions, with the bound series' inputs at `t` (a switch
    /// inside the model's expressions; a step of an input is a breakpoint instead).
    fn switches(&mut self, t: f64, x: &[f64], g: &mut [f64]) -> Result<(), RhsError> {
        self.drive_inputs(t)
            .map_err(|e| RhsError::new(e.to_string()))?;
        self.model
            .switches(t, x, g)
            .map_err(|e| RhsError::new(e.to_string()))
    }
}

/// Simulates `model` from its initial state.
pub fn simulate(model: &mut dyn Model, opts: &SimOptions) -> Result<Trajectory, Box<SimError>> {
    simulate_with(model, opts, &[], |_, _, _| None)
}

/// Where the samples of a run go, one row at a time as they are computed (so a run's
/// memory does not grow with its length). A sink that cannot take a row returns
/// an error, which stops the run at that sample.
pub trait SampleSink {
    /// Takes the sample at `t`: the state, then the outputs, in [`sample_columns`] order.
    fn sample(&mut self, t: f64, row: &[f64]) -> Result<(), SampleError>;
}

/// Why a sample could not be taken: it stops the run (the integrator reports the message
/// with the time).
#[derive(Debug, thiserror::Error)]
pub enum SampleError {
    /// A [`SampleSink`] could not write the row.
    #[error("the samples cannot be written: {0}")]
    Write(#[source] std::io::Error),
    /// A bound series does not cover the sample's time.
    #[error(transparent)]
    Drive(#[from] DriveError),
    /// The model's equations or outputs could not be evaluated at the sample.
    #[error(transparent)]
    Eval(#[from] crate::model::EvalError),
}

impl SampleSink for Trajectory {
    fn sample(&mut self, t: f64, row: &[f64]) -> Result<(), SampleError> {
        self.t.push(t);
        self.rows.push(row.to_vec());
        Ok(())
    }
}

impl<T: SampleSink + ?Sized> SampleSink for &mut T {
    fn sample(&mut self, t: f64, row: &[f64]) -> Result<(), SampleError> {
        (**self).sample(t, row)
    }
}

/// A [`SampleSink`] writing CSV as it goes: the header `t,<columns>`, then one row per
/// sample at full precision (Rust's shortest round-trip formatting). A write error stops
/// the run and is kept for [`CsvSamples::finish`] to report.
pub struct CsvSamples<W: std::io::Write> {
    out: W,
    line: String,
    rows: u64,
    failed: Option<std::io::Error>,
}

impl<W: std::io::Write> CsvSamples<W> {
    /// Writes the header row to `out`.
    pub fn new(mut out: W, columns: &[String]) -> std::io::Result<Self> {
        let mut header = String::from("t");
        for c in columns {
            header.push(',');
            header.push_str(c);
        }
        header.push('\n');
        out.write_all(header.as_bytes())?;
        Ok(Self {
            out,
            line: String::new(),
            rows: 0,
            failed: None,
        })
    }

    /// Number of rows written.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// The writer back, or the write error that stopped the run.
    pub fn finish(self) -> std::io::Result<W> {
        match self.failed {
            Some(e) => Err(e),
            None => Ok(self.out),
        }
    }
}

impl<W: std::io::Write> SampleSink for CsvSamples<W> {
    fn sample(&mut self, t: f64, row: &[f64]) -> Result<(), SampleError> {
        use std::fmt::Write as _;
        self.line.clear();
        // Writing into a String cannot fail.
        let _ = write!(self.line, "{}", crate::io::Shortest(t));
        for v in row {
            let _ = write!(self.line, ",{}", crate::io::Shortest(*v));
        }
        self.line.push('\n');
        match self.out.write_all(self.line.as_bytes()) {
            Ok(()) => {
                self.rows += 1;
                Ok(())
            }
            Err(e) => {
                let reported = std::io::Error::new(e.kind(), e.to_string());
                self.failed = Some(e);
                Err(SampleError::Write(reported))
            }
        }
    }
}

/// The column names of a sample of `model` (after `t`): the free coordinates, the speeds,
/// then the outputs.
pub fn sample_columns(model: &dyn Model) -> Vec<String> {
    model
        .coordinate_names()
        .into_iter()
        .chain(model.speed_names())
        .chain(model.output_names())
        .collect()
}

/// Simulates `model` from its initial state, handing every sample to `sink` as soon as
/// it is computed (nothing is kept). Returns the work counters, or the failure; the
/// samples before it were already delivered.
pub fn simulate_streaming(
    model: &mut dyn Model,
    opts: &SimOptions,
    mut sink: &mut dyn SampleSink,
) -> Result<Stats, IntegrationError> {
    run(model, opts, &[], &mut |_, _, _| None, &mut sink)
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
        columns: sample_columns(&*model),
        ..Trajectory::default()
    };
    let result = run(model, opts, switch_times, &mut decide, &mut traj);
    outcome(traj, result)
}

/// The input changes `decide(t, model, samples so far)` makes at a switch time, if any:
/// `(input index, new value)` pairs.
type Decide<'d, K> = dyn FnMut(f64, &dyn Model, &K) -> Option<Vec<(usize, f64)>> + 'd;

/// The one simulation loop: samples (state, then outputs evaluated at the sample) go to
/// `sink`; at the caller's switch times `decide` sees the sink.
fn run<K: SampleSink>(
    model: &mut dyn Model,
    opts: &SimOptions,
    switch_times: &[f64],
    decide: &mut Decide<'_, K>,
    sink: &mut K,
) -> Result<Stats, IntegrationError> {
    let x0 = model.values().initial.clone();
    let n = model.n_speeds();
    let n_out = model.ir().outputs.len();
    let drive = prepare_drive(&*model, opts).map_err(|(t, message)| IntegrationError {
        t,
        state: x0.clone(),
        message,
        stats: Stats::default(),
    })?;
    // The integrator restarts at every sample time of a bound series, where the
    // interpolant changes polynomial, besides the caller's switch times.
    let mut breaks = drive.breakpoints(opts.t0, opts.t_end, switch_times);
    // A constrained model's state is put back on its constraints at every sample time
    // (the integrator restarting there), which bounds the drift the integrator's error
    // would otherwise accumulate; the largest residual met is reported.
    let constrained = !crate::model::dependent_speeds(&*model).is_empty();
    if constrained {
        breaks.extend(sample_grid(opts));
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
    }
    let drift = std::cell::Cell::new(0.0f64);
    let saved_inputs = model.values().inputs.clone();
    let bar = progress_bar(opts);
    let mut sys = ModelOde { model, drive };
    let sink = std::cell::RefCell::new(sink);
    let mut row = Row {
        dx: vec![0.0; 2 * n],
        out: vec![0.0; n_out],
        values: Vec::with_capacity(2 * n + n_out),
    };
    let result = integrate_observed(
        &mut sys,
        opts.t0,
        &x0,
        &breaks,
        opts.t_end,
        opts.dt_out,
        &opts.integrator,
        |t, s: &mut ModelOde<'_>, x| {
            if let Some(bar) = &bar {
                bar.set_position(progress_pos(opts, t));
            }
            let values = row.of(s, t, x).map_err(|e| e.to_string())?;
            sink.borrow_mut()
                .sample(t, values)
                .map_err(|e| e.to_string())
        },
        |t, s: &mut ModelOde<'_>, x| {
            if constrained {
                if let Ok(r) = crate::model::constraint_residual(s.model, t, x) {
                    drift.set(drift.get().max(r));
                }
                // A state that cannot be projected runs on as it is: its residual, kept
                // constant by the equations, is what the report shows.
                let _ = crate::model::project_state(s.model, t, x);
            }
            // Only the caller's switch times are decisions; a series' sample times and
            // the projections' are not.
            let switch = switch_times.binary_search_by(|b| b.total_cmp(&t)).is_ok();
            if let Some(changes) = switch
                .then(|| decide(t, &*s.model, &sink.borrow()))
                .flatten()
            {
                for (i, v) in changes {
                    s.model.values_mut().inputs[i] = v;
                }
            }
        },
    );
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    if constrained {
        crate::note!(
            "kanesim: the state was put back on the constraints at every sample; the largest \
             residual met there was {:.2e}",
            drift.get()
        );
    }
    // The series' last values must not outlive the run (an unbound run after it would
    // see a frozen base acceleration).
    sys.drive
        .restore(&saved_inputs, &mut sys.model.values_mut().inputs);
    result
}

/// The sample times after `t0` and before `t_end`.
fn sample_grid(opts: &SimOptions) -> Vec<f64> {
    let span = opts.t_end - opts.t0;
    let count = (span / opts.dt_out).floor() as usize;
    (1..=count)
        .map(|k| opts.t0 + k as f64 * opts.dt_out)
        .filter(|&t| t < opts.t_end)
        .collect()
}

/// Work vectors for one sample row: the state derivative, the outputs, and the row.
struct Row {
    dx: Vec<f64>,
    out: Vec<f64>,
    values: Vec<f64>,
}

impl Row {
    /// The row of the sample `(t, x)`: the state, then the outputs evaluated there.
    fn of(&mut self, s: &mut ModelOde<'_>, t: f64, x: &[f64]) -> Result<&[f64], SampleError> {
        let n = self.dx.len() / 2;
        s.drive_inputs(t)?;
        s.model
            .rhs(t, x, &mut self.dx)
            .and_then(|_| s.model.outputs(t, x, &self.dx[n..], &mut self.out))?;
        self.values.clear();
        self.values.extend_from_slice(x);
        self.values.extend_from_slice(&self.out);
        Ok(&self.values)
    }
}

/// The trajectory, or the failure with the samples taken before it.
fn outcome(
    mut traj: Trajectory,
    result: Result<Stats, IntegrationError>,
) -> Result<Trajectory, Box<SimError>> {
    match result {
        Ok(stats) => {
            traj.stats = stats;
            Ok(traj)
        }
        Err(error) => {
            traj.stats = error.stats;
            Err(Box::new(SimError {
                partial: traj,
                error,
            }))
        }
    }
}

/// The options' bindings checked against the model and the time span; the error gives
/// the time it concerns.
fn prepare_drive(model: &dyn Model, opts: &SimOptions) -> Result<Drive, (f64, String)> {
    let drive = Drive::new(model.ir(), &opts.signals, &opts.input_series)
        .map_err(|e| (opts.t0, e.to_string()))?;
    drive.check_span(opts.t0, opts.t_end)?;
    Ok(drive)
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
