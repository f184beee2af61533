//! The Calibre 3 vibration study (the paper's §4, `docs/STUDY.md`): the imbalanced main rotor
//! alone, with the tail rotor, and balanced; the spectra of the fuselage's motion; the
//! explanation of each peak by the rotor's harmonics and blade modes; sweeps of the
//! imbalance, the rotor speed and the lag hinge; a report with tables, data and plots.
//!
//! [`run_study`] does the computing (runs in parallel on the available cores, results in
//! a fixed order, so the output is deterministic); [`write_outputs`] writes `report.md`,
//! `summary.json`, the CSV series and the SVG plots, each atomically.

pub mod analysis;
pub mod cases;
pub mod names;
pub mod periodic;
mod plots;
mod report;
pub mod rotor;
mod summary;
pub mod sweeps;

use std::path::{Path, PathBuf};

use analysis::{AnalysisOptions, SignalSpectrum, analyse};
use cases::{Run, RunSpec, Start};
use rotor::RotorFrequencies;
use sweeps::Sweep;

/// Everything the study needs to know.
#[derive(Clone, Debug, PartialEq)]
pub struct VibrationConfig {
    /// The model file.
    pub model: PathBuf,
    /// Length of the case runs (s).
    pub t_end: f64,
    /// Length of the sweep runs (s).
    pub sweep_t_end: f64,
    /// Sample interval (s).
    pub dt_out: f64,
    /// How the case and sweep runs start.
    pub start: Start,
    /// Spectrum and peak settings (including the skipped start-up).
    pub analysis: AnalysisOptions,
    /// Second-blade masses of the imbalance sweep (kg).
    pub imbalance_masses: Vec<f64>,
    /// Rotor speeds of the speed sweep (rad/s).
    pub omegas: Vec<f64>,
    /// Lag hinge springs of the lag sweep (N m/rad); these runs start at rest, so the
    /// lag mode rings.
    pub lag_springs: Vec<f64>,
    /// Worker threads (at least 1).
    pub threads: usize,
    /// Show a progress bar on stderr.
    pub progress: bool,
}

impl VibrationConfig {
    /// The default study on `model`: 5 s cases, 2 s sweeps, 1 kHz sampling, 0.5 s skipped.
    pub fn new(model: impl Into<PathBuf>) -> Self {
        Self {
            model: model.into(),
            t_end: 5.0,
            sweep_t_end: 2.0,
            dt_out: 1e-3,
            start: Start::Periodic,
            analysis: AnalysisOptions::default(),
            imbalance_masses: sweeps::linspace(0.121, 0.363, 7),
            omegas: vec![168.0, 172.0, 175.0, 177.93, 181.0],
            lag_springs: vec![500.0, 750.0, 1000.0, 1500.0, 2000.0],
            threads: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1),
            progress: true,
        }
    }
}

/// A case of the study with its run and spectra.
#[derive(Clone, Debug)]
pub struct CaseResult {
    /// Identifier used in `summary.json` (`main_rotor_only`, `both_rotors`, `balanced`,
    /// `paper_start`).
    pub name: String,
    /// One-line description.
    pub title: String,
    /// The run.
    pub run: Run,
    /// The spectra of every signal.
    pub spectra: Vec<SignalSpectrum>,
}

impl CaseResult {
    /// The spectrum of one signal.
    pub fn spectrum(&self, id: cases::SignalId) -> Option<&SignalSpectrum> {
        self.spectra.iter().find(|s| s.id == id)
    }
}

/// Everything the study computed.
#[derive(Clone, Debug)]
pub struct VibrationStudy {
    /// The settings used.
    pub config: VibrationConfig,
    /// The model's parameter values (name, value, unit) as used by the main case.
    pub parameters: Vec<(String, f64, String)>,
    /// The closed-form rotor frequencies of the main case.
    pub rotor: RotorFrequencies,
    /// The cases, in a fixed order.
    pub cases: Vec<CaseResult>,
    /// The sweeps.
    pub sweeps: Vec<Sweep>,
}

impl VibrationStudy {
    /// A case by name.
    pub fn case(&self, name: &str) -> Option<&CaseResult> {
        self.cases.iter().find(|c| c.name == name)
    }
}

/// The cases: (name, title, overrides, start override).
fn case_specs(config: &VibrationConfig, mb: f64, omega_t: f64) -> Vec<(String, String, RunSpec)> {
    let spec = |name: &str, overrides: Vec<(String, f64)>, start: Start| RunSpec {
        name: name.to_string(),
        overrides,
        start,
        t_end: config.t_end,
        dt_out: config.dt_out,
    };
    vec![
        (
            "main_rotor_only".into(),
            "imbalanced main rotor, tail rotor stopped".into(),
            spec(
                "main_rotor_only",
                vec![(names::OMEGA_T.into(), 0.0)],
                config.start,
            ),
        ),
        (
            "both_rotors".into(),
            format!("imbalanced main rotor, tail rotor at {omega_t} rad/s"),
            spec(
                "both_rotors",
                vec![(names::OMEGA_T.into(), omega_t)],
                config.start,
            ),
        ),
        (
            "balanced".into(),
            format!("balanced main rotor (Mb2 = Mb = {mb} kg), tail rotor stopped"),
            spec(
                "balanced",
                vec![(names::OMEGA_T.into(), 0.0), (names::MB2.into(), mb)],
                config.start,
            ),
        ),
        (
            "paper_start".into(),
            "imbalanced main rotor, tail rotor stopped, started from rest as in the paper".into(),
            spec(
                "paper_start",
                vec![(names::OMEGA_T.into(), 0.0)],
                Start::Rest,
            ),
        ),
    ]
}

/// Runs `jobs` on `threads` workers; results in job order.
fn parallel<T: Sync, R: Send>(
    jobs: Vec<T>,
    threads: usize,
    progress: Option<&indicatif::ProgressBar>,
    work: impl Fn(&T) -> R + Sync,
) -> Vec<R> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<std::sync::Mutex<Option<R>>> =
        jobs.iter().map(|_| std::sync::Mutex::new(None)).collect();
    std::thread::scope(|s| {
        for _ in 0..threads.max(1).min(jobs.len().max(1)) {
            s.spawn(|| {
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                    let Some(job) = jobs.get(k) else { break };
                    let r = work(job);
                    if let Ok(mut slot) = results[k].lock() {
                        *slot = Some(r);
                    }
                    if let Some(bar) = progress {
                        bar.inc(1);
                    }
                }
            });
        }
    });
    results
        .into_iter()
        .filter_map(|m| m.into_inner().ok().flatten())
        .collect()
}

/// Runs the whole study.
pub fn run_study(config: &VibrationConfig) -> Result<VibrationStudy, String> {
    let model = cases::open(&config.model, &[])?;
    let mb = cases::param(model.as_ref(), names::MB)?;
    let omega = cases::param(model.as_ref(), names::OMEGA)?;
    let omega_t = cases::param(model.as_ref(), names::OMEGA_T)?;
    let parameters = model
        .ir()
        .params
        .iter()
        .zip(&model.values().params)
        .map(|(p, v)| (p.name.clone(), *v, p.unit.clone().unwrap_or_default()))
        .collect();
    let mut main = cases::open(&config.model, &[(names::OMEGA_T.into(), 0.0)])?;
    let rotor = rotor::frequencies(main.as_mut())?;
    let specs = case_specs(config, mb, omega_t);
    let sweep_plan = sweeps::plan(config, omega);
    let mut jobs: Vec<RunSpec> = specs.iter().map(|(_, _, s)| s.clone()).collect();
    jobs.extend(
        sweep_plan
            .iter()
            .flat_map(|(_, runs)| runs.iter().map(|(_, s)| s.clone())),
    );
    let bar = config.progress.then(|| {
        let bar = indicatif::ProgressBar::new(jobs.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} vibration study [{bar:40}] {pos}/{len} runs ({elapsed})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let skip = config.analysis.spectrum.skip;
    let model_path: &Path = &config.model;
    let outcomes = parallel(jobs, config.threads, bar.as_ref(), |spec| {
        cases::run(model_path, spec, skip)
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let mut outcomes = outcomes.into_iter();
    let mut cases_out = Vec::new();
    let mut main_orbit: Option<periodic::PeriodicOrbit> = None;
    for (name, title, _) in specs {
        let run = outcomes.next().ok_or("a run is missing")??;
        let mut lines = rotor_lines(config, &run)?;
        if name == "main_rotor_only" {
            main_orbit = run.orbit.clone();
        }
        // A run from rest has no orbit of its own: the main case's has the same parameters.
        let orbit = run.orbit.as_ref().or(if name == "paper_start" {
            main_orbit.as_ref()
        } else {
            None
        });
        if let Some(o) = orbit {
            lines.extend(o.mode_lines());
        }
        let spectra = analyse(&run, &lines, &config.analysis)?;
        cases_out.push(CaseResult {
            name,
            title,
            run,
            spectra,
        });
    }
    let mut sweeps_out = Vec::new();
    for (kind, runs) in sweep_plan {
        let mut points = Vec::new();
        for (value, _) in runs {
            points.push((value, outcomes.next().ok_or("a run is missing")?));
        }
        sweeps_out.push(sweeps::evaluate(kind, points, config)?);
    }
    Ok(VibrationStudy {
        config: config.clone(),
        parameters,
        rotor,
        cases: cases_out,
        sweeps: sweeps_out,
    })
}

/// The candidate lines of a run's own parameter values.
pub(crate) fn rotor_lines(config: &VibrationConfig, run: &Run) -> Result<Vec<rotor::Line>, String> {
    let model = cases::open(&config.model, &run.spec.overrides)?;
    Ok(rotor::frequencies(model.as_ref())?.lines())
}

/// Writes the report, the summary, the CSV series and the plots into `out`; returns the
/// report's path.
pub fn write_outputs(study: &VibrationStudy, out: &Path) -> Result<PathBuf, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let figures = plots::write_all(study, out)?;
    for case in &study.cases {
        write_series(case, &out.join(format!("{}.csv", case.name)))?;
    }
    let json = summary::summary(study);
    let text = serde_json::to_string_pretty(&json).map_err(|e| e.to_string())?;
    crate::io::write_atomic(out.join("summary.json"), format!("{text}\n").as_bytes())
        .map_err(|e| format!("cannot write summary.json: {e}"))?;
    let report_path = out.join("report.md");
    let md = report::report(study, &figures);
    crate::io::write_atomic(&report_path, md.as_bytes())
        .map_err(|e| format!("cannot write {}: {e}", report_path.display()))?;
    Ok(report_path)
}

/// The time series of a case: time, every fuselage signal, the angles.
fn write_series(case: &CaseResult, path: &Path) -> Result<(), String> {
    let run = &case.run;
    let mut header: Vec<String> = vec!["t".into()];
    header.extend(cases::SignalId::all().iter().map(|s| s.column()));
    header.extend(run.angles.iter().map(|(n, _)| n.clone()));
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let rows = (0..run.t.len()).map(|k| {
        let mut row = vec![run.t[k]];
        row.extend(run.signals.iter().map(|s| s[k]));
        row.extend(run.angles.iter().map(|(_, v)| v[k]));
        row
    });
    crate::io::write_csv(path, &header_refs, rows).map_err(|e| e.to_string())
}

/// A few lines for the terminal: the main case's dominant X and Z lines and the checks.
pub fn checks_line(study: &VibrationStudy) -> String {
    let mut s = String::new();
    if let Some(case) = study.case("main_rotor_only") {
        for axis in [0usize, 2] {
            if let Some(spec) = case.spectrum(cases::SignalId {
                point: 0,
                quantity: 0,
                axis,
            }) {
                let peaks: Vec<String> = spec
                    .peaks
                    .iter()
                    .take(3)
                    .map(|p| format!("{:.2} Hz ({:.3e} m)", p.peak.frequency_hz, p.peak.amplitude))
                    .collect();
                s.push_str(&format!(
                    "main_rotor_only {}: {}\n",
                    spec.id.axis_name(),
                    peaks.join(", ")
                ));
            }
        }
    }
    let v = summary::checks(study);
    let f = |k: &str| {
        v.get(k)
            .and_then(|x| x.as_f64())
            .map_or("n/a".to_string(), report::num)
    };
    s.push_str(&format!(
        "checks: dominant X - 1P = {} Hz; imbalanced/balanced 1P = {}; imbalance sweep R^2 = {}",
        f("x_dominant_minus_one_p_hz"),
        f("imbalanced_to_balanced_one_p_ratio"),
        f("imbalance_sweep_r_squared")
    ));
    s
}

#[cfg(test)]
mod tests;
