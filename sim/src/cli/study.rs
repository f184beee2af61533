//! `kanesim study vibration|isolation|all`: the paper's §4 vibration study and its §5–7
//! camera isolation study (each writes a report, a summary, CSV series and plots), or both.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::cli::CliError;
use crate::model::SetError;
use crate::plot::ImageFormat;
use crate::spectrum::Window;
use crate::study::bicycle::{self, BicycleConfig};
use crate::study::helicopter::runs::Start;
use crate::study::isolation::platform::PlatformSource;
use crate::study::isolation::{self, IsolationConfig, TableSource};
use crate::study::stability;
use crate::study::vibration::{self, VibrationConfig, run_study, write_outputs};

/// The `kanesim study` subcommands.
#[derive(Debug, Subcommand)]
pub enum StudyCommand {
    /// The Calibre 3 vibration study (paper §4): spectra of the fuselage motion with an
    /// imbalanced main rotor, their explanation, sweeps; writes report.md, summary.json,
    /// CSV series and SVG (or PNG) plots.
    Vibration(VibrationArgs),
    /// The camera isolation study (paper §5-7): the reference table of the best damping,
    /// the ANFIS trained on it, the closed loop against passive, skyhook and oracle
    /// strategies; writes report.md, summary.json, table.json, CSV series and SVG (or PNG) plots.
    Isolation(IsolationArgs),
    /// The Calibre 3's stability maps: the largest Floquet multiplier over (roll inertia x
    /// second blade mass) and (flap damping x lag stiffness), free and on the skids, and
    /// where a 16.36 Hz Z line appears; writes report.md, summary.json, JSON maps, heat maps (SVG or PNG).
    Stability(StabilityArgs),
    /// Every study with its defaults: results/vibration, results/stability and
    /// results/isolation.
    All(AllArgs),
    /// The benchmark bicycle (Meijaard et al. 2007): the eigenvalues of its lean and steer
    /// against forward speed (the paper's Fig. 3) and the weave and capsize speeds that
    /// bound its self-stable range; writes report.md, summary.json, eigenvalues.csv and
    /// an SVG (or PNG) plot. Not part of `study all`.
    Bicycle(BicycleArgs),
}

/// Arguments of `kanesim study bicycle`.
#[derive(Debug, Parser)]
pub struct BicycleArgs {
    /// The bicycle model, with a forward-speed parameter `v` its initial state follows
    /// (default: models/whipple_bicycle.mdl as compiled in, when there is no such file).
    #[arg(long, default_value = bicycle::BICYCLE_FILE)]
    pub model: PathBuf,
    /// Override a parameter (any of Table 1's but `v`, which the study sweeps):
    /// NAME=VALUE (SI units); repeatable.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Output folder.
    #[arg(long, default_value = "results/bicycle")]
    pub out: PathBuf,
    /// The highest forward speed (m/s), from 0.1 to 100; the sweep starts at 0.
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub max_speed: f64,
    /// Speeds in the sweep, from 11 to 10001.
    #[arg(long, default_value_t = 201)]
    pub points: usize,
    /// The format of the pictures: svg or png.
    #[arg(long, value_enum, default_value = "svg")]
    pub plots: ImageFormat,
}

/// Arguments of `kanesim study isolation`.
#[derive(Debug, Parser)]
pub struct IsolationArgs {
    /// The helicopter model whose fuselage motion drives the scenarios (default:
    /// models/calibre3.mdl as compiled in, when there is no such file).
    #[arg(long, default_value = "models/calibre3.mdl")]
    pub helicopter: PathBuf,
    /// Override a parameter of the helicopter for the whole study: NAME=VALUE (SI units);
    /// repeatable. It applies to the helicopter runs of the one-way scenarios and to the
    /// coupled model (helicopter and platform); a scenario's own values (its blade mass,
    /// rotor speeds) have the last word. The platform model is not changed (see --model).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// The platform model of the one-way scenarios and the table (default:
    /// models/vision_platform.mdl as compiled in). The coupled scenarios always use the
    /// compiled-in models/calibre3_camera.mdl.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "results/isolation")]
    pub out: PathBuf,
    /// A reference table written by `kanesim isolation table` or `merge`, used instead of
    /// computing one.
    #[arg(long)]
    pub table: Option<PathBuf>,
    /// Length of each scenario (s), 1 to 60.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub t_end: f64,
    /// The format of the pictures: svg or png.
    #[arg(long, value_enum, default_value = "svg")]
    pub plots: ImageFormat,
    /// Worker threads (default: the available cores). The results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Arguments of `kanesim study stability`.
#[derive(Debug, Parser)]
pub struct StabilityArgs {
    /// The helicopter model (default: models/calibre3.mdl as compiled in, when there is no
    /// such file).
    #[arg(long, default_value = "models/calibre3.mdl")]
    pub model: PathBuf,
    /// Override a parameter of the model in every map: NAME=VALUE (SI units); repeatable.
    /// A map's own settings (its axes, the free maps' `support = 0`) have the last word.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Output folder.
    #[arg(long, default_value = "results/stability")]
    pub out: PathBuf,
    /// Points per axis of every map (2 to 60).
    #[arg(long, default_value_t = 7)]
    pub points: usize,
    /// The format of the pictures: svg or png.
    #[arg(long, value_enum, default_value = "svg")]
    pub plots: ImageFormat,
    /// Worker threads (default: the available cores). The results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// Arguments of `kanesim study all`.
#[derive(Debug, Args)]
pub struct AllArgs {
    /// Parent folder of the two studies' folders.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// The format of the pictures: svg or png.
    #[arg(long, value_enum, default_value = "svg")]
    pub plots: ImageFormat,
    /// Worker threads (default: the available cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Override a parameter of the helicopter model in every study: NAME=VALUE (SI
    /// units); repeatable. Passed to each study's own `--set`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

/// Arguments of `kanesim study vibration`.
#[derive(Debug, Parser)]
pub struct VibrationArgs {
    /// The helicopter model (default: models/calibre3.mdl as compiled in, when there is no
    /// such file).
    #[arg(long, default_value = "models/calibre3.mdl")]
    pub model: PathBuf,
    /// Override a parameter of the model for the whole study: NAME=VALUE (SI units);
    /// repeatable. A case or sweep that sets the parameter itself has the last word.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Output folder.
    #[arg(long, default_value = "results/vibration")]
    pub out: PathBuf,
    /// Length of each case run (s).
    #[arg(long, default_value_t = 5.0)]
    pub t_end: f64,
    /// Length of each sweep run (s).
    #[arg(long, default_value_t = 2.0)]
    pub sweep_t_end: f64,
    /// Start-up transient left out of the spectra (s).
    #[arg(long, default_value_t = 0.5)]
    pub skip: f64,
    /// Sample interval (s).
    #[arg(long, default_value_t = 1e-3)]
    pub dt_out: f64,
    /// Spectral window: hann, hamming or rectangular.
    #[arg(long, default_value = "hann")]
    pub window: Window,
    /// Zero-padding factor of the FFT (a power of two).
    #[arg(long, default_value_t = 8)]
    pub pad: usize,
    /// How the cases start: `periodic` (on the steady periodic orbit) or `rest` (rotors at
    /// speed, everything else still, as in the paper).
    #[arg(long, default_value = "periodic")]
    pub start: Start,
    /// The format of the pictures: svg or png.
    #[arg(long, value_enum, default_value = "svg")]
    pub plots: ImageFormat,
    /// Worker threads (default: the available cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No sweeps: only the cases.
    #[arg(long)]
    pub no_sweeps: bool,
}

/// Runs a `kanesim study` subcommand.
pub fn run(cmd: &StudyCommand) -> Result<(), CliError> {
    match cmd {
        StudyCommand::Vibration(a) => run_vibration(&prepare_vibration(a)?),
        StudyCommand::Isolation(a) => run_isolation(&prepare_isolation(a)?),
        StudyCommand::Stability(a) => run_stability(&prepare_stability(a)?),
        StudyCommand::Bicycle(a) => run_bicycle(&prepare_bicycle(a)?),
        StudyCommand::All(a) => {
            let threads: Vec<String> = a
                .threads
                .map(|t| vec!["--threads".into(), t.to_string()])
                .unwrap_or_default();
            let args = |name: &str| {
                let out = a.out.join(name).display().to_string();
                let plots = a.plots.extension().to_string();
                [
                    name.to_string(),
                    "--out".into(),
                    out,
                    "--plots".into(),
                    plots,
                ]
                .into_iter()
                .chain(threads.clone())
                .chain(a.set.iter().flat_map(|v| ["--set".to_string(), v.clone()]))
                .collect::<Vec<String>>()
            };
            // Every study's options and every file of every folder are checked before
            // the first study starts.
            super::common::check_out_dir(&a.out)?;
            let vibration = prepare_vibration(&VibrationArgs::parse_from(args("vibration")))?;
            let stability = prepare_stability(&StabilityArgs::parse_from(args("stability")))?;
            let isolation = prepare_isolation(&IsolationArgs::parse_from(args("isolation")))?;
            let headline = a.out.join(crate::study::headline::HEADLINE_FILE);
            super::check_out(Some(&headline), &isolation.inputs())?;
            run_vibration(&vibration)?;
            run_stability(&stability)?;
            run_isolation(&isolation)?;
            let path = crate::study::headline::write_headline(&a.out)?;
            crate::note!("kanesim: headline: {}", path.display());
            Ok(())
        }
    }
}

/// The largest `--pad`: the padded FFT of a 5 s run sampled every millisecond is then
/// 320,000 points.
const MAX_PAD: usize = 64;

/// A study whose options are checked and whose output files are checked, ready to run.
struct Prepared<C> {
    /// The study's configuration.
    config: C,
    /// Its output folder.
    out: PathBuf,
    /// The format of its pictures.
    plots: ImageFormat,
}

/// Checks the vibration study's options and every file it writes.
fn prepare_vibration(a: &VibrationArgs) -> Result<Prepared<VibrationConfig>, CliError> {
    for (name, v) in [
        ("--t-end", a.t_end),
        ("--sweep-t-end", a.sweep_t_end),
        ("--dt-out", a.dt_out),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(CliError::Failed(format!(
                "{name} must be a positive number of seconds, got {v}"
            )));
        }
    }
    if !a.pad.is_power_of_two() {
        return Err(CliError::out_of_range(
            "--pad",
            "a power of two (1, 2, 4, 8, …)",
            a.pad,
        ));
    }
    if a.pad > MAX_PAD {
        return Err(CliError::Failed(format!(
            "--pad {} is above the limit of {MAX_PAD} (the padded FFT grows with it)",
            a.pad
        )));
    }
    super::common::check_out_dir(&a.out)?;
    if !(a.skip.is_finite() && a.skip >= 0.0 && a.skip < a.t_end.min(a.sweep_t_end)) {
        return Err(CliError::out_of_range(
            "--skip",
            "at least 0 and shorter than the runs",
            a.skip,
        ));
    }
    let mut config = VibrationConfig::new(&a.model);
    config.sets = study_sets(&a.model, &a.set)?;
    config.t_end = a.t_end;
    config.sweep_t_end = a.sweep_t_end;
    config.dt_out = a.dt_out;
    config.start = a.start;
    config.analysis.spectrum.skip = a.skip;
    config.analysis.spectrum.window = a.window;
    config.analysis.spectrum.pad_factor = a.pad;
    if a.threads.is_some() {
        config.threads = threads_of(a.threads)?;
    }
    if a.no_sweeps {
        config.imbalance_masses.clear();
        config.omegas.clear();
        config.lag_springs.clear();
    }
    vibration::output_files(&config, &a.out, a.plots).check(&[a.model.as_path()])?;
    Ok(Prepared {
        config,
        out: a.out.clone(),
        plots: a.plots,
    })
}

/// Runs a prepared vibration study and writes its files.
fn run_vibration(p: &Prepared<VibrationConfig>) -> Result<(), CliError> {
    let started = std::time::Instant::now();
    let study = run_study(&p.config)?;
    let report = write_outputs(&study, &p.out, p.plots)?;
    let checks = crate::study::vibration::checks_line(&study);
    crate::note!(
        "kanesim: vibration study done in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    super::common::print_stdout(&format!("{checks}\nreport: {}\n", report.display()))
}

/// The `--set NAME=VALUE` overrides of a study, each checked against the model: a name
/// it does not have or a value that is not a number is refused by name.
pub(crate) fn study_sets(
    model: &std::path::Path,
    sets: &[String],
) -> Result<Vec<(String, f64)>, CliError> {
    if sets.is_empty() {
        return Ok(Vec::new());
    }
    let mut m = crate::study::builtin::open_model(model)?;
    let ir = m.ir().clone();
    let mut out = Vec::new();
    for s in sets {
        m.values_mut().set_str(&ir, s).map_err(|e| match e {
            // These name the `--set` already.
            SetError::NoEquals { .. } | SetError::NotANumber { .. } => CliError::Set(e),
            e => CliError::Option {
                option: format!("--set {s}"),
                source: Box::new(CliError::Set(e)),
            },
        })?;
        let (name, value) = s.split_once('=').unwrap_or((s, ""));
        let value: f64 = value.trim().parse().map_err(|_| SetError::NotANumber {
            assignment: s.clone(),
            value: value.trim().into(),
        })?;
        out.push((name.trim().to_string(), value));
    }
    Ok(out)
}

/// The most worker threads `--threads` takes: each is an operating-system thread with its
/// own stack, and more threads than cores only add the cost of starting them.
pub const MAX_THREADS: usize = 256;

/// The worker threads of `--threads` (default: the available cores), from 1 to
/// [`MAX_THREADS`].
pub(crate) fn threads_of(option: Option<usize>) -> Result<usize, CliError> {
    match option {
        Some(0) => Err(CliError::out_of_range("--threads", "at least 1", 0)),
        Some(n) if n > MAX_THREADS => Err(CliError::Failed(format!(
            "--threads must be at most {MAX_THREADS} (more threads than cores add \
             only the cost of starting them), got {n}"
        ))),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

/// Checks the stability study's options and every file it writes.
fn prepare_stability(a: &StabilityArgs) -> Result<Prepared<stability::StabilityConfig>, CliError> {
    if !(2..=60).contains(&a.points) {
        return Err(CliError::out_of_range(
            "--points",
            "from 2 to 60 per axis",
            a.points,
        ));
    }
    super::common::check_out_dir(&a.out)?;
    let config = stability::StabilityConfig {
        model: a.model.clone(),
        points: a.points,
        sets: study_sets(&a.model, &a.set)?,
        threads: threads_of(a.threads)?,
        progress: true,
    };
    stability::output_files(&config, &a.out, a.plots)?.check(&[a.model.as_path()])?;
    Ok(Prepared {
        config,
        out: a.out.clone(),
        plots: a.plots,
    })
}

/// Runs a prepared stability study and writes its files.
fn run_stability(p: &Prepared<stability::StabilityConfig>) -> Result<(), CliError> {
    let started = std::time::Instant::now();
    let maps = stability::run_study(&p.config)?;
    let report = stability::write_outputs(&maps, &p.out, p.plots)?;
    crate::note!(
        "kanesim: stability study done in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    // The report is written; a closed or full stdout loses only this line.
    let _ = super::print_stdout(&format!("report: {}\n", report.display()));
    Ok(())
}

/// Checks the bicycle study's options and every file it writes.
fn prepare_bicycle(a: &BicycleArgs) -> Result<Prepared<BicycleConfig>, CliError> {
    if !(a.max_speed.is_finite() && (0.1..=100.0).contains(&a.max_speed)) {
        return Err(CliError::out_of_range(
            "--max-speed",
            "from 0.1 to 100 m/s",
            a.max_speed,
        ));
    }
    if !(11..=10001).contains(&a.points) {
        return Err(CliError::out_of_range(
            "--points",
            "from 11 to 10001",
            a.points,
        ));
    }
    super::common::check_out_dir(&a.out)?;
    let mut config = BicycleConfig::new(&a.model);
    config.sets = study_sets(&a.model, &a.set)?;
    if let Some((name, _)) = config.sets.iter().find(|(n, _)| n == bicycle::SPEED) {
        return Err(CliError::Failed(format!(
            "--set {name}=…: the study sweeps the forward speed `{name}` itself (see --max-speed)"
        )));
    }
    config.max_speed = a.max_speed;
    config.points = a.points;
    bicycle::output_files(&a.out, a.plots).check(&[a.model.as_path()])?;
    Ok(Prepared {
        config,
        out: a.out.clone(),
        plots: a.plots,
    })
}

/// Runs a prepared bicycle study and writes its files.
fn run_bicycle(p: &Prepared<BicycleConfig>) -> Result<(), CliError> {
    let started = std::time::Instant::now();
    let study = bicycle::run_study(&p.config)?;
    let report = bicycle::write_outputs(&study, &p.out, p.plots)?;
    crate::note!(
        "kanesim: bicycle study done in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    let _ = super::print_stdout(&format!("report: {}\n", report.display()));
    Ok(())
}

/// Checks the isolation study's options and every file it writes.
fn prepare_isolation(a: &IsolationArgs) -> Result<Prepared<IsolationConfig>, CliError> {
    if !(a.t_end.is_finite() && (1.0..=60.0).contains(&a.t_end)) {
        return Err(CliError::out_of_range(
            "--t-end",
            "from 1 s (two scheduling windows) to 60 s",
            a.t_end,
        ));
    }
    super::common::check_out_dir(&a.out)?;
    let mut config = IsolationConfig::new(&a.helicopter);
    config.sets = study_sets(&a.helicopter, &a.set)?;
    config.t_end = a.t_end;
    if let Some(m) = &a.model {
        config.platform = PlatformSource::File(m.clone());
    }
    if let Some(t) = &a.table {
        config.table = TableSource::File(t.clone());
    }
    if a.threads.is_some() {
        config.threads = threads_of(a.threads)?;
    }
    let prepared = Prepared {
        config,
        out: a.out.clone(),
        plots: a.plots,
    };
    isolation::output_files(&a.out, a.plots).check(&prepared.inputs())?;
    Ok(prepared)
}

impl Prepared<IsolationConfig> {
    /// The files the isolation study reads: the helicopter model, the platform model and
    /// the table given.
    fn inputs(&self) -> Vec<&std::path::Path> {
        let mut inputs = vec![self.config.helicopter.as_path()];
        if let PlatformSource::File(p) = &self.config.platform {
            inputs.push(p);
        }
        if let TableSource::File(t) = &self.config.table {
            inputs.push(t);
        }
        inputs
    }
}

/// Runs a prepared isolation study and writes its files.
fn run_isolation(p: &Prepared<IsolationConfig>) -> Result<(), CliError> {
    let started = std::time::Instant::now();
    let study = isolation::run_study(&p.config)?;
    let report = isolation::write_outputs(&study, &p.out, p.plots)?;
    crate::note!(
        "kanesim: isolation study done in {:.1} s",
        started.elapsed().as_secs_f64()
    );
    super::common::print_stdout(&format!("report: {}\n", report.display()))
}
