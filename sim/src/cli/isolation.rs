//! `kanesim isolation table|merge`: the isolation study's reference table, whole or in
//! shares (`--shard K/N`), and the merge of shares into the whole table.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use crate::cli::CliError;
use crate::io::bounded::{MAX_JSON_BYTES, read_text_within};
use crate::study::isolation::platform::PlatformSource;
use crate::study::isolation::table::{self, Shard, Table, TableJob, TableSettings};

/// The `kanesim isolation` subcommands.
#[derive(Debug, Subcommand)]
pub enum IsolationCommand {
    /// Compute the reference table of the best damping per pair of mount frequencies
    /// (f_y, f_z), or one share of it; writes TABLE.json.
    Table(TableArgs),
    /// Merge table shares into the whole table (byte-identical to an unsharded run).
    Merge(MergeArgs),
}

/// Arguments of `kanesim isolation table`.
#[derive(Debug, Args)]
pub struct TableArgs {
    /// The platform model (default: models/vision_platform.mdl as compiled in).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Output file (JSON).
    #[arg(long)]
    pub out: PathBuf,
    /// Compute share K of N (1-based), e.g. `--shard 3/8`.
    #[arg(long)]
    pub shard: Option<Shard>,
    /// Worker threads (default: the available cores). The result does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Lowest grid frequency (Hz).
    #[arg(long, default_value_t = TableSettings::default().f_min_hz, allow_negative_numbers = true)]
    pub f_min: f64,
    /// Highest grid frequency (Hz).
    #[arg(long, default_value_t = TableSettings::default().f_max_hz, allow_negative_numbers = true)]
    pub f_max: f64,
    /// Grid step (Hz).
    #[arg(long, default_value_t = TableSettings::default().f_step_hz, allow_negative_numbers = true)]
    pub f_step: f64,
    /// Each candidate's run: `steady` (the platform's periodic steady response) or
    /// `from-rest` (a run of --duration seconds from rest, the start-up transient included).
    #[arg(long, default_value = "steady")]
    pub response: table::CellRun,
    /// Simulated time per damping candidate with `--response from-rest` (s).
    #[arg(long, default_value_t = TableSettings::default().duration_s, allow_negative_numbers = true)]
    pub duration: f64,
    /// Number of log-spaced damping candidates.
    #[arg(long, default_value_t = TableSettings::default().n_candidates)]
    pub candidates: usize,
    /// Golden-section evaluations after the candidate scan (0: none).
    #[arg(long, default_value_t = TableSettings::default().refine_iterations)]
    pub refine: usize,
}

/// Arguments of `kanesim isolation merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shares (JSON files written by `isolation table --shard`): every share of one
    /// count exactly once, from the same model and settings, each complete.
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// Output file (JSON).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs a `kanesim isolation` subcommand.
pub fn run(cmd: &IsolationCommand) -> Result<(), CliError> {
    match cmd {
        IsolationCommand::Table(a) => run_table(a),
        IsolationCommand::Merge(a) => run_merge(a),
    }
}

fn run_table(a: &TableArgs) -> Result<(), CliError> {
    let inputs: Vec<&std::path::Path> = a.model.iter().map(|p| p.as_path()).collect();
    let out = super::check_out(Some(&a.out), &inputs)?;
    let settings = TableSettings {
        f_min_hz: a.f_min,
        f_max_hz: a.f_max,
        f_step_hz: a.f_step,
        response: a.response,
        duration_s: a.duration,
        n_candidates: a.candidates,
        refine_iterations: a.refine,
        ..TableSettings::default()
    };
    settings.validate()?;
    let threads = super::study::threads_of(a.threads)?;
    let job = TableJob {
        source: a
            .model
            .clone()
            .map_or(PlatformSource::Builtin, PlatformSource::File),
        settings,
        shard: a.shard,
        threads,
        progress: true,
    };
    let table = table::compute(&job)?;
    super::write_output(&out, &table.to_json())
}

fn run_merge(a: &MergeArgs) -> Result<(), CliError> {
    let inputs: Vec<&std::path::Path> = a.parts.iter().map(|p| p.as_path()).collect();
    let out = super::check_out(Some(&a.out), &inputs)?;
    let mut parts = Vec::new();
    for p in &a.parts {
        let name = p.display().to_string();
        let text = read_text_within(p, MAX_JSON_BYTES)?;
        parts.push((name.clone(), Table::from_json(&text, &name)?));
    }
    let whole = table::merge(&parts)?;
    super::write_output(&out, &whole.to_json())
}
