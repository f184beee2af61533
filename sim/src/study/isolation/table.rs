//! The paper's reference table (§6): for each pair of dominant mount frequencies
//! `(f_y, f_z)`, the damping C that minimises the camera's displacement.
//!
//! Each cell simulates the platform from rest under sinusoidal mount motion at `f_y`
//! laterally and `f_z` vertically for [`TableSettings::duration_s`], once for each C
//! candidate (log-spaced), then refines the best by golden-section search on `ln C`
//! between its neighbours. The criterion is the camera displacement's standard
//! deviation about its least-squares line, both axes together: `sqrt(std(y)² + std(z)²)`.
//!
//! Cells are independent: they are computed in parallel (rayon, one model per worker),
//! and a share of them (`--shard K/N`) can be computed on its own; [`merge`] puts the
//! shares back together into exactly the table an unsharded run writes.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::model::Model;
use crate::study::StudyError;

use super::metrics::{JITTER_DEFINITION, JITTER_WINDOW_S, LosMetrics, rms, steady_jitter};
use super::platform::{self, Damping, PlatformSource, SineMotion, names};
use super::search::refine_log;
use super::steady;

/// What a table is computed from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TableSettings {
    /// Lowest frequency of the grid, both axes (Hz).
    pub f_min_hz: f64,
    /// Highest frequency of the grid (Hz).
    pub f_max_hz: f64,
    /// Grid step (Hz).
    pub f_step_hz: f64,
    /// What each candidate's run is: the steady periodic response (the default) or a run
    /// from rest. Tables written before the choice existed were from rest.
    #[serde(default = "CellRun::from_rest")]
    pub response: CellRun,
    /// Simulated time per candidate of a run from rest (s).
    pub duration_s: f64,
    /// Sample interval (s).
    pub dt_out_s: f64,
    /// Lateral and vertical mount amplitude (m).
    pub amplitude_m: [f64; 2],
    /// Smallest and largest damping (N s/m).
    pub c_range: [f64; 2],
    /// Number of log-spaced candidates over `c_range`.
    pub n_candidates: usize,
    /// Golden-section evaluations after the candidate scan (at least two when not zero).
    pub refine_iterations: usize,
}

impl Default for TableSettings {
    /// 2-60 Hz in 2 Hz steps, the steady response (2 s for runs from rest), 1 kHz samples, 1 mm on both axes, 13
    /// candidates over 0.5-32 N s/m, 6 golden-section steps.
    fn default() -> Self {
        TableSettings {
            f_min_hz: 2.0,
            f_max_hz: 60.0,
            f_step_hz: 2.0,
            response: CellRun::Steady,
            duration_s: 2.0,
            dt_out_s: 1e-3,
            amplitude_m: [1e-3, 1e-3],
            c_range: [0.5, 32.0],
            n_candidates: 13,
            refine_iterations: 6,
        }
    }
}

impl TableSettings {
    /// The grid's frequencies (Hz), the same on both axes.
    pub fn frequencies(&self) -> Vec<f64> {
        (0..self.grid_len().min(MAX_GRID) as usize)
            .map(|k| self.f_min_hz + k as f64 * self.f_step_hz)
            .collect()
    }

    /// Number of grid frequencies per axis (as a float, so that no setting overflows it).
    fn grid_len(&self) -> f64 {
        ((self.f_max_hz - self.f_min_hz) / self.f_step_hz + 1e-9).floor() + 1.0
    }

    /// The damping candidates, log-spaced from `c_range[0]` to `c_range[1]`.
    pub fn candidates(&self) -> Vec<f64> {
        let [lo, hi] = self.c_range;
        let n = self.n_candidates;
        (0..n)
            .map(|k| {
                if k + 1 == n {
                    hi
                } else {
                    lo * (hi / lo).powf(k as f64 / (n - 1) as f64)
                }
            })
            .collect()
    }

    /// Checks the settings, naming the offending one.
    pub fn validate(&self) -> Result<(), StudyError> {
        let positive = [
            ("f-min", self.f_min_hz),
            ("f-step", self.f_step_hz),
            ("duration", self.duration_s),
            ("dt-out", self.dt_out_s),
            ("c-min", self.c_range[0]),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(StudyError::Failed(format!(
                    "--{name} must be a positive number, got {v}"
                )));
            }
        }
        if !(self.f_max_hz.is_finite() && self.f_max_hz >= self.f_min_hz) {
            return Err(StudyError::Failed(format!(
                "--f-max must be at least --f-min ({}), got {}",
                self.f_min_hz, self.f_max_hz
            )));
        }
        if !(self.c_range[1].is_finite() && self.c_range[1] > self.c_range[0]) {
            return Err(StudyError::Failed(format!(
                "--c-max must exceed --c-min ({}), got {}",
                self.c_range[0], self.c_range[1]
            )));
        }
        if self.n_candidates < 2 || self.n_candidates > 1000 {
            return Err(StudyError::Failed(format!(
                "--candidates must be from 2 to 1000, got {}",
                self.n_candidates
            )));
        }
        let n = self.grid_len();
        if n.is_nan() || n > MAX_GRID {
            return Err(StudyError::Failed(format!(
                "the grid has {n} x {n} cells; at most {MAX_GRID} x {MAX_GRID} (raise --f-step)"
            )));
        }
        if self.duration_s / self.dt_out_s > 1e7 {
            return Err("--duration / --dt-out gives more than 1e7 samples per run".into());
        }
        if self.response == CellRun::Steady {
            self.steady_grid()?;
        }
        Ok(())
    }

    /// The time grid of a steady cell: shot over the shortest span that is a whole number
    /// of the grid's common period and of the criterion's window (so a whole number of
    /// samples too), and measured over it.
    pub fn steady_grid(&self) -> Result<steady::Grid, StudyError> {
        let period = steady::common_period(&self.frequencies())?;
        let span = steady::measured_span(period, JITTER_WINDOW_S)?;
        Ok(steady::Grid {
            period: span,
            span,
            dt: self.dt_out_s,
        })
    }
}

/// What a table cell's run is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CellRun {
    /// The steady periodic response ([`steady`]): what the loop meets, since its isolator
    /// never restarts from rest.
    Steady,
    /// A run of `duration_s` from rest, the payload still in space when the mount starts:
    /// dominated by the start-up transient.
    FromRest,
}

impl CellRun {
    fn from_rest() -> Self {
        CellRun::FromRest
    }
}

impl std::str::FromStr for CellRun {
    type Err = crate::choice::BadOptionValue;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "steady" => Ok(CellRun::Steady),
            "from-rest" => Ok(CellRun::FromRest),
            _ => Err(crate::choice::BadOptionValue {
                option: "--response",
                expects: "steady or from-rest",
                given: s.into(),
            }),
        }
    }
}

/// The largest number of grid frequencies per axis (a million cells).
const MAX_GRID: f64 = 1000.0;

/// Which share of the cells to compute: number `index` (1-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This share, from 1 to `count`.
    pub index: usize,
    /// Number of shares.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = crate::choice::BadOptionValue;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || crate::choice::BadOptionValue {
            option: "--shard",
            expects: "K/N with 1 <= K <= N",
            given: s.into(),
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            k.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// The cells (row-major indices out of `n_cells`) of this share: a contiguous block.
    pub fn cells(&self, n_cells: usize) -> std::ops::Range<usize> {
        let share = |k: usize| (k as u128 * n_cells as u128 / self.count as u128) as usize;
        share(self.index - 1)..share(self.index)
    }
}

/// The platform's response to one cell's excitation at one damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Response {
    /// The criterion ([`JITTER_DEFINITION`]) over the run (m).
    pub criterion: f64,
    /// RMS camera acceleration, both axes together (m/s²).
    pub rms_acceleration: f64,
    /// Line-of-sight jitter (rad).
    pub los_jitter_rad: f64,
}

/// The platform's response to `motion` with damping `c` (both axes), as the settings'
/// [`CellRun`] says, and the camera's figures over it.
pub fn respond(
    model: &mut dyn Model,
    settings: &TableSettings,
    motion: &SineMotion,
    c: f64,
) -> Result<Response, StudyError> {
    let traj = match settings.response {
        CellRun::Steady => {
            steady::steady_run(model, motion, c, settings.steady_grid()?)?.trajectory
        }
        CellRun::FromRest => {
            motion.apply(model)?;
            let opts = platform::sim_options(0.0, settings.duration_s, settings.dt_out_s);
            platform::run_scheduled(model, &opts, Damping::both(c), &[], |_, _| None)?
        }
    };
    let col = |name: &str| {
        traj.series(name).ok_or_else(|| StudyError::Missing {
            model: "platform",
            what: "output",
            name: name.to_string(),
        })
    };
    let (y, z) = (col(names::CAMERA[0])?, col(names::CAMERA[1])?);
    let (ay, az) = (col(names::CAMERA_ACC[0])?, col(names::CAMERA_ACC[1])?);
    let (pan, tilt) = (col(names::LOS[0])?, col(names::LOS[1])?);
    let los = LosMetrics::of(&pan, &tilt, settings.dt_out_s, &Default::default());
    Ok(Response {
        criterion: steady_jitter(&traj.t, &y, &z, 0.0),
        rms_acceleration: rms(&ay).hypot(rms(&az)),
        los_jitter_rad: los.jitter_rad,
    })
}

/// The result of one cell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// The best damping found (N s/m).
    pub best_c: f64,
    /// The response at the best damping.
    pub best: Response,
}

/// Finds the best damping for one cell: the candidate scan, then golden-section search
/// on `ln C` between the best candidate's neighbours; the best of every evaluated point.
pub fn best_damping(
    model: &mut dyn Model,
    settings: &TableSettings,
    motion: &SineMotion,
) -> Result<Cell, StudyError> {
    let candidates = settings.candidates();
    let mut evaluated: Vec<(f64, Response)> = Vec::new();
    for &c in &candidates {
        evaluated.push((c, respond(model, settings, motion, c)?));
    }
    let k = argmin(&evaluated);
    refine_log(&candidates, k, settings.refine_iterations, |c| {
        let r = respond(model, settings, motion, c)?;
        evaluated.push((c, r));
        Ok(r.criterion)
    })?;
    let (best_c, best) = evaluated[argmin(&evaluated)];
    Ok(Cell { best_c, best })
}

/// Index of the smallest criterion (the first of equals).
fn argmin(evaluated: &[(f64, Response)]) -> usize {
    let mut k = 0;
    for (i, (_, r)) in evaluated.iter().enumerate() {
        if r.criterion < evaluated[k].1.criterion {
            k = i;
        }
    }
    k
}

/// Where a table came from: the model text's hash and the settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The platform model's name.
    pub model: String,
    /// FNV-1a 64 hash of the platform model's text, in hex.
    pub model_hash: String,
    /// The settings.
    pub settings: TableSettings,
}

/// A reference table as written to `TABLE.json` (a whole table, or one share of it with
/// the other cells `null`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// Lateral frequencies, the first index of every grid (Hz).
    pub f_y_hz: Vec<f64>,
    /// Vertical frequencies, the second index (Hz).
    pub f_z_hz: Vec<f64>,
    /// The damping candidates of the scan (N s/m).
    pub c_candidates: Vec<f64>,
    /// The best damping per cell, `[i_y][i_z]` (N s/m).
    pub best_c: Vec<Vec<Option<f64>>>,
    /// The criterion at the best damping (m).
    pub criterion: Vec<Vec<Option<f64>>>,
    /// RMS camera acceleration at the best damping (m/s²).
    pub rms_acceleration: Vec<Vec<Option<f64>>>,
    /// Line-of-sight jitter at the best damping (rad).
    pub los_jitter_rad: Vec<Vec<Option<f64>>>,
    /// What the criterion is.
    pub criterion_definition: String,
    /// The model and settings.
    pub provenance: Provenance,
    /// For a share: which one; absent for a whole table.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
}

/// The text of [`Table::criterion_definition`] for tables computed as `settings` say.
pub fn criterion_text(settings: &TableSettings) -> String {
    match settings.response {
        CellRun::Steady => format!(
            "{JITTER_DEFINITION}; each cell on the platform's steady periodic response to the \
             mount's sinusoids"
        ),
        CellRun::FromRest => format!(
            "{JITTER_DEFINITION}; each cell on a run of {} s from rest, its windows from 0",
            settings.duration_s
        ),
    }
}

impl Table {
    /// An empty table for `provenance` (every cell `null`).
    fn empty(provenance: Provenance, shard: Option<Shard>) -> Table {
        let f = provenance.settings.frequencies();
        let grid = vec![vec![None; f.len()]; f.len()];
        Table {
            f_y_hz: f.clone(),
            f_z_hz: f,
            c_candidates: provenance.settings.candidates(),
            best_c: grid.clone(),
            criterion: grid.clone(),
            rms_acceleration: grid.clone(),
            los_jitter_rad: grid,
            criterion_definition: criterion_text(&provenance.settings),
            provenance,
            shard,
        }
    }

    /// Number of cells.
    pub fn n_cells(&self) -> usize {
        self.f_y_hz.len() * self.f_z_hz.len()
    }

    /// Grid indices `(i_y, i_z)` of row-major cell `c`.
    pub fn indices(&self, c: usize) -> (usize, usize) {
        (c / self.f_z_hz.len(), c % self.f_z_hz.len())
    }

    fn put(&mut self, c: usize, cell: &Cell) {
        let (i, j) = self.indices(c);
        self.best_c[i][j] = Some(cell.best_c);
        self.criterion[i][j] = Some(cell.best.criterion);
        self.rms_acceleration[i][j] = Some(cell.best.rms_acceleration);
        self.los_jitter_rad[i][j] = Some(cell.best.los_jitter_rad);
    }

    /// The best damping of every cell, or an error naming the first missing one.
    pub fn complete_best_c(&self) -> Result<Vec<Vec<f64>>, StudyError> {
        self.best_c
            .iter()
            .enumerate()
            .map(|(i, row)| {
                row.iter()
                    .enumerate()
                    .map(|(j, v)| {
                        v.ok_or_else(|| {
                            StudyError::Failed(format!(
                                "the table has no value for f_y = {} Hz, f_z = {} Hz (a share?)",
                                self.f_y_hz[i], self.f_z_hz[j]
                            ))
                        })
                    })
                    .collect()
            })
            .collect()
    }

    /// The JSON text (pretty, with a final newline): the same bytes for the same table.
    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("a table always serialises");
        s.push('\n');
        s
    }

    /// Parses a table, naming `origin` in errors.
    pub fn from_json(text: &str, origin: &str) -> Result<Table, StudyError> {
        let table: Table = serde_json::from_str(text)
            .map_err(|e| format!("{origin}: not a reference table: {e}"))?;
        table
            .validate()
            .map_err(|e| format!("{origin}: not a reference table: {e}"))?;
        Ok(table)
    }

    /// Checks that the grids match the settings and each other in shape, and that the
    /// candidates are at least two, positive and increasing.
    pub fn validate(&self) -> Result<(), StudyError> {
        let settings = &self.provenance.settings;
        settings.validate()?;
        let f = settings.frequencies();
        if self.f_y_hz != f || self.f_z_hz != f {
            return Err("its frequency grids do not match its settings".into());
        }
        let c = &self.c_candidates;
        if c.len() < 2
            || !c.iter().all(|v| v.is_finite() && *v > 0.0)
            || c.windows(2).any(|w| w[0] >= w[1])
        {
            return Err(
                "its damping candidates are not at least two increasing positive values".into(),
            );
        }
        for (name, grid) in [
            ("best_c", &self.best_c),
            ("criterion", &self.criterion),
            ("rms_acceleration", &self.rms_acceleration),
            ("los_jitter_rad", &self.los_jitter_rad),
        ] {
            if grid.len() != f.len() || grid.iter().any(|row| row.len() != f.len()) {
                return Err(StudyError::Failed(format!(
                    "`{name}` is not {} x {}",
                    f.len(),
                    f.len()
                )));
            }
        }
        if self
            .best_c
            .iter()
            .flatten()
            .flatten()
            .any(|v| !(v.is_finite() && *v > 0.0))
        {
            return Err("`best_c` has a value that is not a positive number".into());
        }
        Ok(())
    }
}

/// How to compute a table.
#[derive(Clone, Debug)]
pub struct TableJob {
    /// The platform model.
    pub source: PlatformSource,
    /// The settings.
    pub settings: TableSettings,
    /// The share to compute, or all cells.
    pub shard: Option<Shard>,
    /// Worker threads (at least 1).
    pub threads: usize,
    /// Show a progress bar on stderr.
    pub progress: bool,
}

/// Computes a table (or one share of it).
pub fn compute(job: &TableJob) -> Result<Table, StudyError> {
    job.settings.validate()?;
    let text = job.source.text()?;
    let probe = job.source.open()?;
    let provenance = Provenance {
        model: probe.ir().name.clone(),
        model_hash: format!("{:016x}", model_registry::source_hash(&text)),
        settings: job.settings.clone(),
    };
    drop(probe);
    let mut table = Table::empty(provenance, job.shard);
    let cells: Vec<usize> = match job.shard {
        Some(s) => s.cells(table.n_cells()).collect(),
        None => (0..table.n_cells()).collect(),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(job.threads.max(1))
        .build()
        .map_err(StudyError::threads(job.threads))?;
    let bar = progress_bar(job.progress, cells.len());
    let done = AtomicUsize::new(0);
    let freqs = job.settings.frequencies();
    let nz = freqs.len();
    let results: Vec<Result<Cell, StudyError>> = pool.install(|| {
        cells
            .par_iter()
            .map_init(
                || job.source.open(),
                |model, &c| {
                    let model = model
                        .as_mut()
                        .map_err(|e| StudyError::Failed(e.to_string()))?;
                    let (fy, fz) = (freqs[c / nz], freqs[c % nz]);
                    let motion = SineMotion {
                        y: (job.settings.amplitude_m[0], fy),
                        z: (job.settings.amplitude_m[1], fz),
                    };
                    let cell = best_damping(model.as_mut(), &job.settings, &motion)
                        .map_err(|e| e.within(format!("cell f_y = {fy} Hz, f_z = {fz} Hz")));
                    if let Some(bar) = &bar {
                        bar.set_position(done.fetch_add(1, Ordering::Relaxed) as u64 + 1);
                    }
                    cell
                },
            )
            .collect()
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    for (&c, cell) in cells.iter().zip(results) {
        table.put(c, &cell?);
    }
    Ok(table)
}

fn progress_bar(show: bool, n: usize) -> Option<indicatif::ProgressBar> {
    show.then(|| {
        let bar = indicatif::ProgressBar::new(n as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} reference table [{bar:40}] {pos}/{len} cells ({elapsed}, eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    })
}

#[path = "table_merge.rs"]
mod merge;
pub use merge::merge;
