//! The Calibre 3 vibration study (the paper's §4, `docs/STUDY.md`): the imbalanced main rotor
//! alone, with the tail rotor, and balanced; the spectra of the fuselage's motion; the
//! explanation of each peak by the rotor's harmonics and blade modes; sweeps of the
//! imbalance, the rotor speed and the lag hinge; a report with tables, data and plots.
//!
//! [`run_study`] does the computing (runs in parallel on the available cores, results in
//! a fixed order, so the output is deterministic); [`write_outputs`] writes `report.md`,
//! `summary.json`, the CSV series and the SVG plots, each atomically.

pub mod analysis;
pub mod controller;
pub mod evidence;
mod evidence_runs;
pub mod ground;
mod headline;
pub mod leakage;
mod plots;
mod report;
pub mod sidebands;
pub mod specs;
mod summary;
pub mod sweeps;
pub mod view;

use std::path::{Path, PathBuf};

use crate::plot::{ImageFormat, PictureDir};
use crate::study::StudyError;
use crate::study::configuration::Configuration;
use crate::study::helicopter::{names, rotor, runs, steady};
use crate::study::outputs::StudyFiles;
use analysis::{AnalysisOptions, SignalSpectrum, analyse};
use evidence_runs::{EvidenceRun, attach_evidence, enlargements};
use rotor::RotorFrequencies;
use runs::{Run, RunSpec, Start};
pub use specs::{CaseSpec, PAPER_MB2, default_perturbations};
use specs::{Defaults, PerturbedSpec, case_specs, perturbed_specs};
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
    /// The parameters perturbed to test the explanation of each peak (attribution by
    /// evidence, [`evidence`]); empty: explanations are left untested.
    pub perturbations: Vec<evidence::Perturbation>,
    /// The cases whose peaks are tested against the perturbations.
    pub evidence_cases: Vec<String>,
    /// Worker threads (at least 1).
    pub threads: usize,
    /// Show a progress bar on stderr.
    pub progress: bool,
    /// Parameter values set for the whole study (`--set`), before each run's own.
    pub sets: Vec<(String, f64)>,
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
            imbalance_masses: sweeps::linspace(0.121, 0.161, 5),
            omegas: vec![168.0, 172.0, 175.0, 177.93, 181.0],
            lag_springs: vec![500.0, 750.0, 1000.0, 1500.0, 2000.0],
            perturbations: default_perturbations(),
            evidence_cases: vec![
                "main_rotor_only".into(),
                "both_rotors".into(),
                "paper_start".into(),
                "paper_literal".into(),
            ],
            threads: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1),
            progress: true,
            sets: Vec::new(),
        }
    }
}

/// A case of the study with its run and spectra.
#[derive(Clone, Debug)]
pub struct CaseResult {
    /// Identifier used in `summary.json` (see [`case_specs`]).
    pub name: String,
    /// One-line description.
    pub title: String,
    /// The configuration the case ran in.
    pub configuration: Configuration,
    /// The run.
    pub run: Run,
    /// The spectra of every signal.
    pub spectra: Vec<SignalSpectrum>,
    /// The candidate lines of the case's parameters.
    pub lines: Vec<rotor::Line>,
}

impl CaseResult {
    /// The spectrum of one signal.
    pub fn spectrum(&self, id: runs::SignalId) -> Option<&SignalSpectrum> {
        self.spectra.iter().find(|s| s.id == id)
    }
}

/// A model parameter's value.
#[derive(Clone, Debug, PartialEq)]
pub struct ParameterValue {
    /// Its name.
    pub name: String,
    /// Its value (SI).
    pub value: f64,
    /// Its unit as written in the model (empty when none).
    pub unit: String,
}

/// A run that failed (a case, or a perturbed run of the evidence).
#[derive(Clone, Debug, PartialEq)]
pub struct FailedCase {
    /// The case's name (or the perturbed run's).
    pub name: String,
    /// One-line description.
    pub title: String,
    /// Why it failed.
    pub error: String,
}

/// Everything the study computed.
#[derive(Clone, Debug)]
pub struct VibrationStudy {
    /// The settings used.
    pub config: VibrationConfig,
    /// The model's parameter values as used by the main case.
    pub parameters: Vec<ParameterValue>,
    /// The closed-form rotor frequencies of the main case.
    pub rotor: RotorFrequencies,
    /// The first blade's mass in the model (kg).
    pub mb: f64,
    /// The second blade's mass in the model (kg): the model's own imbalance.
    pub mb2: f64,
    /// The cases, in a fixed order.
    pub cases: Vec<CaseResult>,
    /// The cases and perturbed runs that could not be run, with the reason.
    pub failed: Vec<FailedCase>,
    /// The sweeps.
    pub sweeps: Vec<Sweep>,
    /// On the ground: the imbalance at which a contact first lifts, or why it could not be
    /// computed.
    pub lift_off: Result<ground::LiftOff, std::sync::Arc<StudyError>>,
}

impl VibrationStudy {
    /// A case by name.
    pub fn case(&self, name: &str) -> Option<&CaseResult> {
        self.cases.iter().find(|c| c.name == name)
    }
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
pub fn run_study(config: &VibrationConfig) -> Result<VibrationStudy, StudyError> {
    let model = runs::open(&config.model, &config.sets)?;
    let defaults = Defaults {
        mb: runs::param(model.as_ref(), names::MB)?,
        mb2: runs::param(model.as_ref(), names::MB2)?,
        omega_t: runs::param(model.as_ref(), names::OMEGA_T)?,
        w_ctrl: runs::param(model.as_ref(), names::W_CTRL).unwrap_or(0.0),
        switches: Configuration::ALL
            .into_iter()
            .map(|c| (c, c.overrides(model.as_ref())))
            .collect(),
    };
    let omega = runs::param(model.as_ref(), names::OMEGA)?;
    let parameters = model
        .ir()
        .params
        .iter()
        .zip(&model.values().params)
        .map(|(p, v)| ParameterValue {
            name: p.name.clone(),
            value: *v,
            unit: p.unit.clone().unwrap_or_default(),
        })
        .collect();
    let mut no_tail = config.sets.clone();
    no_tail.push((names::OMEGA_T.into(), 0.0));
    let mut main = runs::open(&config.model, &no_tail)?;
    let rotor = rotor::frequencies(main.as_mut())?;
    let specs = case_specs(config, &defaults);
    let mut perturbed = Vec::new();
    for case in specs
        .iter()
        .filter(|c| config.evidence_cases.contains(&c.name))
    {
        perturbed.push((case.name.clone(), perturbed_specs(config, case)?));
    }
    let sweep_plan = sweeps::plan(config, omega);
    let mut jobs: Vec<RunSpec> = specs.iter().map(|c| c.run.clone()).collect();
    jobs.extend(
        perturbed
            .iter()
            .flat_map(|(_, runs)| runs.iter().map(|p| p.run.clone())),
    );
    jobs.extend(
        sweep_plan
            .iter()
            .flat_map(|(_, runs)| runs.iter().map(|(_, s)| s.clone())),
    );
    let outcomes = run_all(config, jobs);
    let mut outcomes = outcomes.into_iter();
    let mut cases_out = Vec::new();
    let mut failed = Vec::new();
    for spec in specs {
        match outcomes.next().ok_or("a run is missing")? {
            Ok(run) => cases_out.push(analysed_case(config, spec, run)?),
            Err(error) => failed.push(FailedCase {
                name: spec.name,
                title: spec.title,
                error: error.to_string(),
            }),
        }
    }
    let mut evidence = Vec::new();
    for (case_name, runs) in perturbed {
        let mut analysed = Vec::new();
        let wobble = case_wobble(&cases_out, &case_name);
        for p in runs {
            let outcome = outcomes.next().ok_or("a run is missing")?;
            collect_evidence_run(config, p, outcome, wobble, &mut analysed, &mut failed)?;
        }
        evidence.push((case_name, analysed));
    }
    let mut sweeps_out = Vec::new();
    for (kind, runs) in sweep_plan {
        let mut points = Vec::new();
        for (value, _) in runs {
            points.push((value, outcomes.next().ok_or("a run is missing")?));
        }
        sweeps_out.push(sweeps::evaluate(kind, points, config)?);
    }
    enlarge_and_attach(config, &mut cases_out, evidence, &mut failed)?;
    let mut study = VibrationStudy {
        config: config.clone(),
        parameters,
        rotor,
        mb: defaults.mb,
        mb2: defaults.mb2,
        cases: cases_out,
        failed,
        sweeps: sweeps_out,
        lift_off: Err(std::sync::Arc::new(StudyError::from("not computed"))),
    };
    study.lift_off = ground::lift_off(config, &study).map_err(std::sync::Arc::new);
    Ok(study)
}

/// Runs `jobs` on the configured threads with a progress bar; results in job order.
fn run_all(config: &VibrationConfig, jobs: Vec<RunSpec>) -> Vec<Result<Run, StudyError>> {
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
        runs::run(model_path, spec, skip)
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    outcomes
}

/// A case's run with its spectra and the candidate lines of its own parameters.
fn analysed_case(
    config: &VibrationConfig,
    spec: CaseSpec,
    run: Run,
) -> Result<CaseResult, StudyError> {
    let lines = case_lines(config, &run, None)?;
    let spectra = analyse(&run, &lines, &config.analysis)?;
    Ok(CaseResult {
        name: spec.name,
        title: spec.title,
        configuration: spec.configuration,
        run,
        spectra,
        lines,
    })
}

/// The candidate lines of a run: the rotor's closed-form lines at its parameters, the
/// lines of its periodic orbit's Floquet modes (when the run has no orbit — the forced
/// response has none — those of the balanced rotor's steady state at its parameters),
/// and the 1P sidebands of the fuselage's wobble measured in the run ([`sidebands`];
/// a perturbed run's wobble is sought near the unperturbed run's, `wobble_hint`).
pub(crate) fn case_lines(
    config: &VibrationConfig,
    run: &Run,
    wobble_hint: Option<sidebands::WobbleHint>,
) -> Result<Vec<rotor::Line>, StudyError> {
    let mut lines = rotor_lines(config, run)?;
    match &run.orbit {
        Some(o) => lines.extend(rotor::floquet_lines(o)),
        None => lines.extend(balanced_mode_lines(config, run)?),
    }
    if let Some(w) = sidebands::wobble(run, &config.analysis, wobble_hint) {
        let one_p = sidebands::measured_one_p(run, &config.analysis);
        lines.extend(sidebands::sideband_lines(one_p, w.frequency_hz));
    }
    Ok(lines)
}

/// The Floquet modes of the balanced rotor of the same mass at a run's parameters (both
/// blades at the mean of `Mb` and `Mb2`; free, its steady state is the rest state): each
/// lightly damped mode at `f_F` and its 1P sidebands `1/T ± f_F`. On the ground the rest
/// state is not the steady state (the helicopter sags onto its skids), so there are none;
/// nor are there when the period map cannot be integrated (the candidates are
/// then only the others).
fn balanced_mode_lines(
    config: &VibrationConfig,
    run: &Run,
) -> Result<Vec<rotor::Line>, StudyError> {
    let mut model = runs::open(&config.model, &run.spec.overrides)?;
    if steady::supported(model.as_ref()) {
        return Ok(Vec::new());
    }
    runs::balance_rotor(model.as_mut())?;
    let period = 2.0 * std::f64::consts::PI / run.omega;
    let Ok(f) = crate::linear::floquet(model.as_mut(), period) else {
        return Ok(Vec::new());
    };
    let f1 = 1.0 / period;
    let mut lines = Vec::new();
    for m in f
        .multipliers
        .iter()
        .filter(|m| m.modulus > 0.9 && m.multiplier_im > 0.0)
    {
        let f0 = m.frequency_hz;
        for (label, hz) in [
            ("balanced f_F", f0),
            ("1/T − balanced f_F", f1 - f0),
            ("1/T + balanced f_F", f1 + f0),
        ] {
            lines.push(rotor::Line {
                label: label.into(),
                frequency_hz: hz,
                cause: format!(
                    "a mode of the balanced rotor of the same mass at these parameters (multiplier modulus {:.4}, f_F = {f0:.3} Hz){}",
                    m.modulus,
                    if label == "balanced f_F" { "" } else { ", seen beside 1P" }
                ),
            });
        }
    }
    Ok(lines)
}

/// The wobble (Hz) of the case `name`, if it ran and has one.
fn case_wobble(cases_out: &[CaseResult], name: &str) -> Option<f64> {
    cases_out
        .iter()
        .find(|c| c.name == name)
        .and_then(evidence_runs::case_wobble_hz)
}

/// Analyses one perturbed run into `runs` (its wobble sought near `wobble_hz`, the
/// case's), or records its failure.
fn collect_evidence_run(
    config: &VibrationConfig,
    spec: PerturbedSpec,
    outcome: Result<Run, StudyError>,
    wobble_hz: Option<f64>,
    runs: &mut Vec<EvidenceRun>,
    failed: &mut Vec<FailedCase>,
) -> Result<(), StudyError> {
    match outcome {
        Ok(run) => runs.push(EvidenceRun::new(config, spec, &run, wobble_hz)?),
        Err(error) => failed.push(FailedCase {
            name: spec.run.name,
            title: "a perturbed run of the evidence".into(),
            error: error.to_string(),
        }),
    }
    Ok(())
}

/// Reruns each evidence case's perturbations at the enlarged sizes its candidates need
/// (the sizing rule of [`evidence`]), then attaches the evidence of every size to the
/// case's peaks.
fn enlarge_and_attach(
    config: &VibrationConfig,
    cases_out: &mut [CaseResult],
    mut evidence: Vec<(String, Vec<EvidenceRun>)>,
    failed: &mut Vec<FailedCase>,
) -> Result<(), StudyError> {
    let mut second: Vec<(usize, PerturbedSpec)> = Vec::new();
    for (k, (name, runs)) in evidence.iter().enumerate() {
        if let Some(case) = cases_out.iter().find(|c| &c.name == name) {
            second.extend(enlargements(case, runs).into_iter().map(|s| (k, s)));
        }
    }
    let outcomes = run_all(config, second.iter().map(|(_, s)| s.run.clone()).collect());
    for ((k, spec), outcome) in second.into_iter().zip(outcomes) {
        let wobble = case_wobble(cases_out, &evidence[k].0);
        collect_evidence_run(config, spec, outcome, wobble, &mut evidence[k].1, failed)?;
    }
    for (name, runs) in &evidence {
        if let Some(case) = cases_out.iter_mut().find(|c| &c.name == name) {
            attach_evidence(case, runs);
        }
    }
    Ok(())
}

/// The candidate lines of a run's own parameter values.
pub(crate) fn rotor_lines(
    config: &VibrationConfig,
    run: &Run,
) -> Result<Vec<rotor::Line>, StudyError> {
    let model = runs::open(&config.model, &run.spec.overrides)?;
    Ok(rotor::frequencies(model.as_ref())?.lines())
}

/// Every file a study of `config` writes into `out` with pictures of format `plots`: the
/// plots, one CSV per case, `summary.json`, `report.md` and `view.html`. The command line
/// checks them before the work; [`write_outputs`] writes no other.
pub fn output_files(config: &VibrationConfig, out: &Path, plots: ImageFormat) -> StudyFiles {
    let mut names: Vec<String> = plots::stems(config)
        .iter()
        .map(|stem| plots.file_name(stem))
        .collect();
    names.extend(specs::case_names(config).iter().map(|c| format!("{c}.csv")));
    names.extend(["summary.json".to_string(), "report.md".to_string()]);
    names.push(view::FILE.to_string());
    StudyFiles::new(out, names)
}

/// Writes the report, the summary, the CSV series, the plots and the main case's
/// `view.html` into `out`, the files of [`output_files`]; returns the report's path.
pub fn write_outputs(
    study: &VibrationStudy,
    out: &Path,
    plots: ImageFormat,
) -> Result<PathBuf, StudyError> {
    let files = output_files(&study.config, out, plots);
    files.create_dir()?;
    let figures = plots::write_all(
        study,
        &PictureDir {
            dir: out,
            format: plots,
        },
    )?;
    for (file, _) in &figures {
        files.path(file)?;
    }
    for case in &study.cases {
        write_series(case, &files.path(&format!("{}.csv", case.name))?)?;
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

/// The time series of a case: time, every fuselage signal, the angles.
fn write_series(case: &CaseResult, path: &Path) -> Result<(), StudyError> {
    let run = &case.run;
    let mut header: Vec<String> = vec!["t".into()];
    header.extend(runs::SignalId::all().iter().map(|s| s.column()));
    header.extend(run.angles.iter().map(|(n, _)| n.clone()));
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let rows = (0..run.t.len()).map(|k| {
        let mut row = vec![run.t[k]];
        row.extend(run.signals.iter().map(|s| s[k]));
        row.extend(run.angles.iter().map(|(_, v)| v[k]));
        row
    });
    crate::io::write_csv(path, &header_refs, rows).map_err(StudyError::from)
}

/// A few lines for the terminal: the main case's dominant X and Z lines and the checks.
pub fn checks_line(study: &VibrationStudy) -> String {
    let mut s = String::new();
    if let Some(case) = study.case("main_rotor_only") {
        for axis in [runs::Axis::X, runs::Axis::Z] {
            if let Some(spec) = case.spectrum(runs::SignalId::cm_position(axis)) {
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
