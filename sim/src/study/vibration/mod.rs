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
pub mod evidence;
mod headline;
pub mod names;
pub mod periodic;
mod plots;
mod report;
pub mod rotor;
pub mod specs;
pub mod steady;
mod summary;
pub mod sweeps;

use std::path::{Path, PathBuf};

use crate::plot::{ImageFormat, PictureDir};
use analysis::{AnalysisOptions, SignalSpectrum, analyse};
use cases::{Run, RunSpec, Start};
use rotor::RotorFrequencies;
pub use specs::{CaseSpec, PAPER_MB2, default_perturbations};
use specs::{Defaults, case_specs, perturbed_specs};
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
    /// The run.
    pub run: Run,
    /// The spectra of every signal.
    pub spectra: Vec<SignalSpectrum>,
    /// The candidate lines of the case's parameters.
    pub lines: Vec<rotor::Line>,
}

impl CaseResult {
    /// The spectrum of one signal.
    pub fn spectrum(&self, id: cases::SignalId) -> Option<&SignalSpectrum> {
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
pub fn run_study(config: &VibrationConfig) -> Result<VibrationStudy, String> {
    let model = cases::open(&config.model, &config.sets)?;
    let defaults = Defaults {
        mb: cases::param(model.as_ref(), names::MB)?,
        mb2: cases::param(model.as_ref(), names::MB2)?,
        omega_t: cases::param(model.as_ref(), names::OMEGA_T)?,
        has_support: model.ir().param_index(names::SUPPORT).is_some(),
        has_aero: model.ir().param_index(names::AERO).is_some(),
    };
    let omega = cases::param(model.as_ref(), names::OMEGA)?;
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
    let mut main = cases::open(&config.model, &no_tail)?;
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
            .flat_map(|(_, runs)| runs.iter().map(|(_, _, s)| s.clone())),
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
                error,
            }),
        }
    }
    for (case_name, runs) in perturbed {
        let mut evidence_runs = Vec::new();
        for (perturbation, delta, _) in runs {
            match outcomes.next().ok_or("a run is missing")? {
                Ok(run) => {
                    let lines = case_lines(config, &run)?;
                    let spectra = analyse(&run, &lines, &config.analysis)?;
                    evidence_runs.push(EvidenceRun {
                        parameter: perturbation.parameter,
                        delta,
                        lines,
                        spectra,
                    });
                }
                Err(error) => failed.push(FailedCase {
                    name: format!("{case_name}: {} perturbed", perturbation.parameter),
                    title: "a perturbed run of the evidence".into(),
                    error,
                }),
            }
        }
        if let Some(case) = cases_out.iter_mut().find(|c| c.name == case_name) {
            attach_evidence(case, &evidence_runs, config.analysis.spectrum.pad_factor);
        }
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
        mb: defaults.mb,
        mb2: defaults.mb2,
        cases: cases_out,
        failed,
        sweeps: sweeps_out,
    })
}

/// Runs `jobs` on the configured threads with a progress bar; results in job order.
fn run_all(config: &VibrationConfig, jobs: Vec<RunSpec>) -> Vec<Result<Run, String>> {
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
    outcomes
}

/// A case's run with its spectra and the candidate lines of its own parameters.
fn analysed_case(config: &VibrationConfig, spec: CaseSpec, run: Run) -> Result<CaseResult, String> {
    let lines = case_lines(config, &run)?;
    let spectra = analyse(&run, &lines, &config.analysis)?;
    Ok(CaseResult {
        name: spec.name,
        title: spec.title,
        run,
        spectra,
        lines,
    })
}

/// The candidate lines of a run: the rotor's closed-form lines at its parameters and the
/// lines of its periodic orbit's Floquet modes; when the run has no orbit (the forced
/// response has none), those of the balanced rotor's steady state at its parameters.
fn case_lines(config: &VibrationConfig, run: &Run) -> Result<Vec<rotor::Line>, String> {
    let mut lines = rotor_lines(config, run)?;
    match &run.orbit {
        Some(o) => lines.extend(o.mode_lines()),
        None => lines.extend(balanced_mode_lines(config, run)?),
    }
    Ok(lines)
}

/// The Floquet modes of the balanced rotor of the same mass at a run's parameters (both
/// blades at the mean of `Mb` and `Mb2`; its steady state is the rest state): each
/// lightly damped mode at `f_F` and its 1P sidebands `1/T ± f_F`.
fn balanced_mode_lines(config: &VibrationConfig, run: &Run) -> Result<Vec<rotor::Line>, String> {
    let mut model = cases::open(&config.model, &run.spec.overrides)?;
    cases::balance_rotor(model.as_mut())?;
    let period = 2.0 * std::f64::consts::PI / run.omega;
    let f = crate::linear::floquet(model.as_mut(), period)?;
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

/// A perturbed run of a case, analysed.
struct EvidenceRun {
    /// The parameter changed.
    parameter: String,
    /// Its absolute change.
    delta: f64,
    /// The candidate lines at the perturbed parameters.
    lines: Vec<rotor::Line>,
    /// The spectra of the run.
    spectra: Vec<SignalSpectrum>,
}

/// Tests every candidate of every peak of `case` against the perturbed runs.
fn attach_evidence(case: &mut CaseResult, runs: &[EvidenceRun], pad_factor: usize) {
    for spec in &mut case.spectra {
        let perturbed: Vec<evidence::PerturbedPeaks> = runs
            .iter()
            .filter_map(|r| {
                let s = r.spectra.iter().find(|s| s.id == spec.id)?;
                Some(evidence::PerturbedPeaks {
                    parameter: r.parameter.clone(),
                    delta: r.delta,
                    lines: r.lines.clone(),
                    peaks: s.tracking.clone(),
                })
            })
            .collect();
        let tol = evidence::Tolerance::new(spec.resolution_hz, pad_factor);
        let resolution = spec.resolution_hz;
        for peak in &mut spec.peaks {
            let window = evidence::window(peak.peak.frequency_hz, resolution);
            for c in &mut peak.candidates {
                c.evidence = evidence::test_all(&peak.peak, &c.line, &perturbed, &tol, window);
            }
        }
    }
}

/// The candidate lines of a run's own parameter values.
pub(crate) fn rotor_lines(config: &VibrationConfig, run: &Run) -> Result<Vec<rotor::Line>, String> {
    let model = cases::open(&config.model, &run.spec.overrides)?;
    Ok(rotor::frequencies(model.as_ref())?.lines())
}

/// Writes the report, the summary, the CSV series and the plots into `out`; returns the
/// report's path.
pub fn write_outputs(
    study: &VibrationStudy,
    out: &Path,
    plots: ImageFormat,
) -> Result<PathBuf, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let figures = plots::write_all(
        study,
        &PictureDir {
            dir: out,
            format: plots,
        },
    )?;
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
        for axis in [cases::Axis::X, cases::Axis::Z] {
            if let Some(spec) = case.spectrum(cases::SignalId::cm_position(axis)) {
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
