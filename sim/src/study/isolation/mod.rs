//! The camera isolation study (the paper's §5–7): the vision platform on a semi-active
//! isolator, the reference table of the best damping per pair of dominant mount
//! frequencies, an ANFIS trained on it, and the closed loop that picks the damping every
//! 0.5 s from the FFT of the fuselage mount's motion, compared with other strategies.
//!
//! [`run_study`] computes (the table's cells and the scenarios' strategies in parallel,
//! results in a fixed order, so reruns are byte-identical); [`write_outputs`] writes
//! `report.md`, `summary.json`, `table.json`, CSV series and SVG plots.

pub mod closed_loop;
pub mod decay;
pub mod learn;
pub mod metrics;
pub mod oracle;
mod paper_figures;
pub mod plants;
pub mod platform;
pub(crate) mod plots;
pub mod ranking;
mod report;
pub mod scenarios;
pub mod search;
pub mod steady;
mod summary;
pub mod table;
pub mod view;

#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};

use crate::plot::{ImageFormat, PictureDir};
use crate::study::StudyError;
use crate::study::configuration::Configuration;
use crate::study::outputs::StudyFiles;
use rayon::prelude::*;

use closed_loop::{LoopSettings, Plant, Strategy, StrategyRun};
use learn::{FitSettings, Learned};
use oracle::WindowSearch;
use plants::CoupledPlant;
use platform::PlatformSource;
use scenarios::{Drive, MountRecord, RecordedPlant, Scenario};
use table::{Table, TableJob, TableSettings};

/// Where the reference table comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum TableSource {
    /// Computed by the study with these settings.
    Compute(TableSettings),
    /// Read from a file written by `kanesim isolation table` (or `merge`).
    File(PathBuf),
}

/// Everything the study needs to know.
#[derive(Clone, Debug)]
pub struct IsolationConfig {
    /// The platform model.
    pub platform: PlatformSource,
    /// The helicopter model whose fuselage motion drives the `paper` and `realistic`
    /// scenarios.
    pub helicopter: PathBuf,
    /// Parameter values of the helicopter for the whole study (`--set`): set before a
    /// scenario's own values (its blade mass, rotor speeds) in the helicopter runs and in
    /// the coupled model. The platform model and the table are not changed.
    pub sets: Vec<(String, f64)>,
    /// The reference table.
    pub table: TableSource,
    /// ANFIS training.
    pub fit: FitSettings,
    /// Length of each scenario (s).
    pub t_end: f64,
    /// The realistic imbalance: mass added to the second blade (kg).
    pub realistic_imbalance_kg: f64,
    /// Worker threads (at least 1).
    pub threads: usize,
    /// Show progress bars on stderr.
    pub progress: bool,
}

impl IsolationConfig {
    /// The default study: compiled-in platform, `helicopter` for the fuselage motion, the
    /// default table computed, 5 s scenarios, a 5 g realistic imbalance.
    pub fn new(helicopter: impl Into<PathBuf>) -> Self {
        IsolationConfig {
            platform: PlatformSource::Builtin,
            helicopter: helicopter.into(),
            sets: Vec::new(),
            table: TableSource::Compute(TableSettings::default()),
            fit: FitSettings::default(),
            t_end: 5.0,
            realistic_imbalance_kg: 0.005,
            threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
            progress: true,
        }
    }
}

/// One scenario's runs.
#[derive(Clone, Debug)]
pub struct ScenarioResult {
    /// The scenario.
    pub scenario: Scenario,
    /// The mount's motion about its drift line, from 0 at `t = 0` (for a coupled scenario:
    /// under the nominal passive damper).
    pub mount: MountRecord,
    /// One run per strategy, in [`Strategy::ALL`] order (no look-ahead on a coupled drive).
    pub runs: Vec<StrategyRun>,
    /// The oracle's per-window searches.
    pub oracle_searches: Vec<WindowSearch>,
    /// Every constant damping the best-passive search tried, in increasing C.
    pub passive_sweep: Vec<closed_loop::PassivePoint>,
}

/// What a strategy's run brings besides the run itself.
enum Extra {
    /// Nothing.
    None,
    /// The oracle's per-window searches.
    Oracle(Vec<WindowSearch>),
    /// The best-passive search's points.
    Sweep(Vec<closed_loop::PassivePoint>),
}

impl ScenarioResult {
    /// The run of one strategy.
    pub fn run(&self, s: Strategy) -> Option<&StrategyRun> {
        self.runs.iter().find(|r| r.strategy == s)
    }
}

/// The platform model's figures, read from it: what the report says of the platform.
#[derive(Clone, Debug, PartialEq)]
pub struct PlatformFigures {
    /// The model's file (or `models/vision_platform.mdl` for the compiled-in one).
    pub file: String,
    /// Payload mass (kg).
    pub payload_kg: f64,
    /// Isolator stiffness, lateral and vertical (N/m).
    pub stiffness: [f64; 2],
    /// Servo position-loop bandwidth (Hz).
    pub servo_hz: f64,
    /// Camera mass centre ahead of the tilt axis (m).
    pub x_cam_m: f64,
    /// The platform's modes at the nominal damping, slowest decay first.
    pub modes_nominal: Vec<decay::ModeDecay>,
}

impl PlatformFigures {
    /// The isolator's natural frequency on each axis (Hz).
    pub fn isolator_hz(&self) -> [f64; 2] {
        self.stiffness
            .map(|k| (k / self.payload_kg).sqrt() / (2.0 * std::f64::consts::PI))
    }
}

/// Everything the study computed.
#[derive(Clone, Debug)]
pub struct IsolationStudy {
    /// The settings used.
    pub config: IsolationConfig,
    /// The reference table.
    pub table: Table,
    /// The loop settings.
    pub loop_settings: LoopSettings,
    /// The ANFIS and the other predictors.
    pub learned: Learned,
    /// The scenarios, in a fixed order.
    pub scenarios: Vec<ScenarioResult>,
    /// The platform's figures the report quotes.
    pub platform: PlatformFigures,
    /// The table's cell at 28 and 56 Hz computed from rest as well, when the grid has it.
    pub from_rest_cell: Option<RestComparison>,
}

/// One table cell, steady against from rest: what the start-up transient does to the
/// best damping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RestComparison {
    /// Lateral frequency (Hz).
    pub f_y_hz: f64,
    /// Vertical frequency (Hz).
    pub f_z_hz: f64,
    /// The table's (steady) best damping (N s/m).
    pub steady_best_c: f64,
    /// The best damping of a run of the table's `duration_s` from rest (N s/m).
    pub rest_best_c: f64,
    /// The steady criterion at the from-rest damping over the steady best (both steady).
    pub steady_ratio_at_rest_c: f64,
}

/// The cell `(f_y, f_z)` of `table` from rest, with the steady criterion at the from-rest
/// damping; `None` when the grid lacks the cell or the table is itself from rest.
fn compare_from_rest(
    source: &PlatformSource,
    table: &Table,
    (f_y, f_z): (f64, f64),
) -> Result<Option<RestComparison>, StudyError> {
    let settings = &table.provenance.settings;
    let at = |f: &[f64], v: f64| f.iter().position(|g| (g - v).abs() < 1e-9);
    let (Some(i), Some(j)) = (at(&table.f_y_hz, f_y), at(&table.f_z_hz, f_z)) else {
        return Ok(None);
    };
    if settings.response != table::CellRun::Steady {
        return Ok(None);
    }
    let (Some(steady_c), Some(steady_f)) = (table.best_c[i][j], table.criterion[i][j]) else {
        return Ok(None);
    };
    let motion = platform::SineMotion {
        y: (settings.amplitude_m[0], f_y),
        z: (settings.amplitude_m[1], f_z),
    };
    let mut model = source.open()?;
    let rest = table::TableSettings {
        response: table::CellRun::FromRest,
        ..settings.clone()
    };
    let cell = table::best_damping(model.as_mut(), &rest, &motion)?;
    let at_rest_c = table::respond(model.as_mut(), settings, &motion, cell.best_c)?;
    Ok(Some(RestComparison {
        f_y_hz: f_y,
        f_z_hz: f_z,
        steady_best_c: steady_c,
        rest_best_c: cell.best_c,
        steady_ratio_at_rest_c: at_rest_c.criterion / steady_f,
    }))
}

impl IsolationStudy {
    /// A scenario by name.
    pub fn scenario(&self, name: &str) -> Option<&ScenarioResult> {
        self.scenarios.iter().find(|s| s.scenario.name == name)
    }
}

/// Runs the whole study.
pub fn run_study(config: &IsolationConfig) -> Result<IsolationStudy, StudyError> {
    let table = load_table(config)?;
    let best_c = table.complete_best_c()?;
    let learned = learn::fit(&table, &config.fit)?;
    let loop_settings = LoopSettings::new(table.c_candidates.clone());
    let platform_figures = platform_figures(config, loop_settings.c_nominal)?;
    let from_rest_cell = compare_from_rest(&config.platform, &table, (28.0, 56.0))?;
    let scenario_list = build_scenarios(config)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(config.threads.max(1))
        .build()
        .map_err(StudyError::threads(config.threads))?;
    let (f_lo, f_hi) = (table.f_y_hz[0], table.f_y_hz[table.f_y_hz.len() - 1]);
    let anfis = |fy: f64, fz: f64| {
        learned
            .anfis
            .predict(&[fy.clamp(f_lo, f_hi), fz.clamp(f_lo, f_hi)])
            .unwrap_or(f64::NAN)
    };
    let lookup = |fy: f64, fz: f64| learn::table_lookup(&table, &best_c, fy, fz);
    let variant = |name: &str| {
        learned
            .variants
            .iter()
            .find(|v| v.name == name)
            .cloned()
            .ok_or_else(|| format!("no fitted system `{name}`"))
    };
    let (log_c, grid_5x5) = (variant("anfis_3x3_log_c")?, variant("anfis_5x5")?);
    let log_c = |fy: f64, fz: f64| log_c.damping(fy.clamp(f_lo, f_hi), fz.clamp(f_lo, f_hi));
    let grid_5x5 = |fy: f64, fz: f64| grid_5x5.damping(fy.clamp(f_lo, f_hi), fz.clamp(f_lo, f_hi));
    let controllers = Controllers {
        anfis: &anfis,
        table: &lookup,
        log_c: &log_c,
        grid_5x5: &grid_5x5,
    };
    let scenarios = scenario_list
        .into_iter()
        .map(|scenario| run_scenario(scenario, config, &pool, &loop_settings, &controllers))
        .collect::<Result<Vec<_>, StudyError>>()?;
    Ok(IsolationStudy {
        config: config.clone(),
        table,
        loop_settings,
        learned,
        scenarios,
        platform: platform_figures,
        from_rest_cell,
    })
}

/// The reference table: computed, or read from a file made for this platform model.
fn load_table(config: &IsolationConfig) -> Result<Table, StudyError> {
    match &config.table {
        TableSource::Compute(settings) => table::compute(&TableJob {
            source: config.platform.clone(),
            settings: settings.clone(),
            shard: None,
            threads: config.threads,
            progress: config.progress,
        }),
        TableSource::File(path) => {
            let text =
                crate::io::bounded::read_text_within(path, crate::io::bounded::MAX_JSON_BYTES)?;
            let table = Table::from_json(&text, &path.display().to_string())?;
            let hash = format!(
                "{:016x}",
                model_registry::source_hash(&config.platform.text()?)
            );
            if table.provenance.model_hash != hash {
                return Err(StudyError::Failed(format!(
                    "{}: the table was computed for another platform model (text hash {}, this one {hash})",
                    path.display(),
                    table.provenance.model_hash
                )));
            }
            Ok(table)
        }
    }
}

/// The platform's figures for the report, its modes at the nominal damping `c_nominal`.
fn platform_figures(
    config: &IsolationConfig,
    c_nominal: f64,
) -> Result<PlatformFigures, StudyError> {
    let probe = config.platform.open()?;
    let p = |name: &str| platform::param(probe.as_ref(), name);
    Ok(PlatformFigures {
        file: match &config.platform {
            PlatformSource::Builtin => platform::MODEL_FILE.to_string(),
            PlatformSource::File(f) => f.display().to_string(),
        },
        payload_kg: p(platform::names::PAYLOAD_MASS)?,
        stiffness: [
            p(platform::names::STIFFNESS[0])?,
            p(platform::names::STIFFNESS[1])?,
        ],
        servo_hz: p("f_servo")? / (2.0 * std::f64::consts::PI),
        x_cam_m: p("x_cam")?,
        modes_nominal: decay::platform_modes(config.platform.open()?.as_mut(), c_nominal)?,
    })
}

/// The damping schedules the loop runs: the fitted ANFIS, exact table lookup, and the
/// two fitted variants.
struct Controllers<'a> {
    anfis: closed_loop::Controller<'a>,
    table: closed_loop::Controller<'a>,
    log_c: closed_loop::Controller<'a>,
    grid_5x5: closed_loop::Controller<'a>,
}

/// Every strategy on one scenario, in parallel on `pool`, in [`Strategy::ALL`] order.
fn run_scenario(
    scenario: Scenario,
    config: &IsolationConfig,
    pool: &rayon::ThreadPool,
    ls: &LoopSettings,
    controllers: &Controllers,
) -> Result<ScenarioResult, StudyError> {
    let plant: Box<dyn Plant> = match &scenario.drive {
        Drive::Recorded(m) => Box::new(RecordedPlant::new(config.platform.clone(), m)?),
        Drive::Coupled(p) => Box::new(p.clone()),
    };
    let plant = plant.as_ref();
    let strategies: Vec<Strategy> = Strategy::ALL
        .into_iter()
        .filter(|&s| s != Strategy::AnfisLookAhead || matches!(scenario.drive, Drive::Recorded(_)))
        .collect();
    let results: Vec<Result<(StrategyRun, Extra), StudyError>> = pool.install(|| {
        strategies
            .par_iter()
            .map(|&s| run_strategy(s, plant, ls, &scenario.drive, controllers))
            .collect()
    });
    let mut runs = Vec::new();
    let mut oracle_searches = Vec::new();
    let mut passive_sweep = Vec::new();
    for r in results {
        let (run, extra) = r.map_err(|e| format!("scenario {}: {e}", scenario.name))?;
        match extra {
            Extra::None => {}
            Extra::Oracle(searches) => oracle_searches = searches,
            Extra::Sweep(sweep) => passive_sweep = sweep,
        }
        runs.push(run);
    }
    let mount = match &scenario.drive {
        Drive::Recorded(m) => m.clone(),
        Drive::Coupled(_) => mount_of(&runs, Strategy::PassiveNominal)?,
    };
    Ok(ScenarioResult {
        scenario,
        mount,
        runs,
        oracle_searches,
        passive_sweep,
    })
}

/// One strategy's closed-loop run on `plant`, with what it brings besides.
fn run_strategy(
    s: Strategy,
    plant: &dyn Plant,
    ls: &LoopSettings,
    drive: &Drive,
    c: &Controllers,
) -> Result<(StrategyRun, Extra), StudyError> {
    let run = match s {
        Strategy::Rigid => closed_loop::rigid(plant, ls)?,
        Strategy::PassiveNominal => closed_loop::passive(plant, ls, s, ls.c_nominal)?,
        Strategy::PassiveBest => {
            let (run, sweep) = closed_loop::best_passive(plant, ls)?;
            return Ok((run, Extra::Sweep(sweep)));
        }
        Strategy::Anfis => closed_loop::scheduled(plant, ls, s, c.anfis)?,
        Strategy::Table => closed_loop::scheduled(plant, ls, s, c.table)?,
        Strategy::AnfisLogC => closed_loop::scheduled(plant, ls, s, c.log_c)?,
        Strategy::Anfis5x5 => closed_loop::scheduled(plant, ls, s, c.grid_5x5)?,
        Strategy::AnfisLookAhead => match drive {
            Drive::Recorded(m) => closed_loop::look_ahead(plant, ls, c.anfis, m)?,
            Drive::Coupled(_) => return Err("no look-ahead on a coupled drive".into()),
        },
        Strategy::Skyhook => closed_loop::skyhook(plant, ls)?,
        Strategy::Oracle => {
            let o = oracle::oracle(plant, ls)?;
            return Ok((o.run, Extra::Oracle(o.searches)));
        }
    };
    Ok((run, Extra::None))
}

/// The mount's motion in one strategy's run, about its drift line, from 0 at `t = 0`.
fn mount_of(runs: &[StrategyRun], strategy: Strategy) -> Result<MountRecord, StudyError> {
    let run = runs
        .iter()
        .find(|r| r.strategy == strategy)
        .ok_or("no run to take the mount motion from")?;
    let axis = |name: &str| -> Result<Vec<f64>, StudyError> {
        let v = run
            .trajectory
            .series(name)
            .ok_or_else(|| format!("the coupled model has no output `{name}`"))?;
        let d = metrics::detrend(&run.trajectory.t, &v);
        let d0 = d.first().copied().unwrap_or(0.0);
        Ok(d.iter().map(|x| x - d0).collect())
    };
    Ok(MountRecord {
        t: run.trajectory.t.clone(),
        y: axis(platform::names::MOUNT[0])?,
        z: axis(platform::names::MOUNT[1])?,
        max_attitude_rad: None,
        attitude: None,
    })
}

/// An imbalance in grams, to 0.1 g.
fn format_g(kg: f64) -> String {
    format!("{:.1}", kg * 1e3)
}

/// The scenarios of the study (the helicopter hovering, as its configuration says).
pub(crate) fn build_scenarios(config: &IsolationConfig) -> Result<Vec<Scenario>, StudyError> {
    let dt = 1e-3;
    let heli = crate::study::helicopter::runs::open(&config.helicopter, &config.sets)?;
    let mb = crate::study::helicopter::runs::param(heli.as_ref(), "Mb")?;
    // Hovering, whatever `--set` says of the configuration's switches.
    let sets: Vec<(String, f64)> = config
        .sets
        .iter()
        .cloned()
        .chain(Configuration::Hover.overrides(heli.as_ref()))
        .collect();
    let realistic = mb + config.realistic_imbalance_kg;
    let real = scenarios::calibre3_mount(&config.helicopter, &sets, realistic, config.t_end, dt)?;
    let free = scenarios::free_drive(
        &config.helicopter,
        &sets,
        mb,
        config.realistic_imbalance_kg,
        &real,
        config.t_end,
        dt,
    )?;
    let mb2 = free.mb2;
    let coupled = |own: Vec<(String, f64)>| {
        let overrides = sets.iter().cloned().chain(own).collect();
        CoupledPlant::new(overrides, config.t_end)
    };
    let no_tail = ("Omega_t".to_string(), 0.0);
    let found = free.tries.last().map_or(f64::NAN, |t| t.1);
    Ok(vec![
        Scenario {
            name: SCENARIOS[0].into(),
            title: format!(
                "Calibre 3 hovering from rest at Mb2 = Mb + {} g, the largest imbalance that keeps pitch and roll below {} degrees (reached: {found:.2}), one-way",
                format_g(free.imbalance_kg),
                scenarios::MAX_ATTITUDE_DEG
            ),
            drive: Drive::Recorded(free.mount),
        },
        Scenario {
            name: SCENARIOS[1].into(),
            title: format!(
                "Calibre 3 fuselage from rest, a realistic imbalance (Mb2 = Mb + {} g), one-way",
                config.realistic_imbalance_kg * 1e3
            ),
            drive: Drive::Recorded(real),
        },
        Scenario {
            name: SCENARIOS[2].into(),
            title: "synthetic mount motion, 1 mm per axis: lateral 3 -> 24 Hz, vertical 4 -> 20 Hz at 2.5 s (both axes below their isolator corners, then both above)".into(),
            drive: Drive::Recorded(scenarios::two_tone(1e-3, (3.0, 24.0), (4.0, 20.0), 2.5, config.t_end, dt)),
        },
        Scenario {
            name: SCENARIOS[3].into(),
            title: format!(
                "the paper_free scenario with the platform riding on the helicopter (coupled, Mb2 = {mb2:.4} kg)"
            ),
            drive: Drive::Coupled(coupled(vec![("Mb2".into(), mb2), no_tail.clone()])?),
        },
        Scenario {
            name: SCENARIOS[4].into(),
            title: "coupled, the paper_free imbalance, main rotor speed 150 -> 178 rad/s around 2.5 s".into(),
            drive: Drive::Coupled(coupled(vec![
                ("Mb2".into(), mb2),
                no_tail,
                ("Omega".into(), 150.0),
                ("Omega_2".into(), 178.0),
            ])?),
        },
    ])
}

/// The scenarios, in the study's order (their CSV series are `NAME.csv`).
pub const SCENARIOS: [&str; 5] = [
    "paper_free",
    "realistic",
    "two_tone",
    "paper_coupled",
    "speed_step",
];

/// Every file the study writes into `out` with pictures of format `plots`: `table.json`,
/// the plots, one CSV per scenario, `summary.json`, `report.md` and `view.html`. The
/// command line checks them before the work; [`write_outputs`] writes no other.
pub fn output_files(out: &Path, plots: ImageFormat) -> StudyFiles {
    let mut names = vec!["table.json".to_string()];
    names.extend(plots::STEMS.iter().map(|stem| plots.file_name(stem)));
    names.extend(SCENARIOS.iter().map(|s| format!("{s}.csv")));
    names.extend(["summary.json".to_string(), "report.md".to_string()]);
    names.push(view::FILE.to_string());
    StudyFiles::new(out, names)
}

/// Writes `report.md`, `summary.json`, `table.json`, the CSV series and the plots into
/// `out` (created if needed), the files of [`output_files`]; returns the report's path.
pub fn write_outputs(
    study: &IsolationStudy,
    out: &Path,
    plots: ImageFormat,
) -> Result<PathBuf, StudyError> {
    let files = output_files(out, plots);
    files.create_dir()?;
    files.write("table.json", study.table.to_json().as_bytes())?;
    let figures = plots::write_all(
        study,
        &PictureDir {
            dir: out,
            format: plots,
        },
    )?;
    for f in &figures {
        files.path(&f.file)?;
    }
    for s in &study.scenarios {
        write_series(s, &files.path(&format!("{}.csv", s.scenario.name))?)?;
    }
    let json = summary::summary(study);
    let text = serde_json::to_string_pretty(&json).map_err(StudyError::from)?;
    files.write("summary.json", format!("{text}\n").as_bytes())?;
    files.write("report.md", report::report(study, &figures).as_bytes())?;
    if let Some(page) = view::page(study)? {
        files.write(view::FILE, page.as_bytes())?;
    }
    files.path("report.md")
}

/// The time series of a scenario: time, the mount, and each strategy's camera.
fn write_series(s: &ScenarioResult, path: &Path) -> Result<(), StudyError> {
    let mut header: Vec<String> = vec!["t".into(), "y_mount".into(), "z_mount".into()];
    let mut columns: Vec<Vec<f64>> = vec![s.mount.y.clone(), s.mount.z.clone()];
    for run in &s.runs {
        for axis in 0..2 {
            let name = platform::names::CAMERA[axis];
            header.push(format!("{name}_{}", run.strategy.name()));
            columns.push(run.trajectory.series(name).unwrap_or_default());
        }
    }
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let t = &s.mount.t;
    let rows = (0..t.len()).map(|k| {
        let mut row = vec![t[k]];
        row.extend(
            columns
                .iter()
                .map(|c| c.get(k).copied().unwrap_or(f64::NAN)),
        );
        row
    });
    crate::io::write_csv(path, &header_refs, rows).map_err(StudyError::from)
}
