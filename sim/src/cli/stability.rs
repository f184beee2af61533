//! `kanesim stability map|merge`: one of the Calibre 3's stability maps, whole or in
//! shares (`--shard K/N`), and the merge of shares into the whole map.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use super::study::{study_sets, threads_of};
use crate::cli::CliError;
use crate::io::bounded::{MAX_JSON_BYTES, read_text_within};
use crate::study::isolation::table::Shard;
use crate::study::stability::{self, map};

/// The `kanesim stability` subcommands.
#[derive(Debug, Subcommand)]
pub enum StabilityCommand {
    /// Compute one map (or one share of it); writes MAP.json.
    Map(MapArgs),
    /// Merge shares of a map into the whole map (byte-identical to an unsharded run).
    Merge(MergeArgs),
}

/// Arguments of `kanesim stability map`.
#[derive(Debug, Args)]
pub struct MapArgs {
    /// Which map: inertia_imbalance_hover, inertia_imbalance_paper_literal,
    /// lag_damping_flap_hover, lag_damping_skids_ground, line_16hz_hover or
    /// line_16hz_paper_literal.
    pub name: String,
    /// The helicopter model.
    #[arg(long, default_value = "models/calibre3.mdl")]
    pub model: PathBuf,
    /// Override a parameter of the model at every point: NAME=VALUE (SI units);
    /// repeatable. The map's own settings have the last word (as in `study stability`).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Points per axis (2 to 60).
    #[arg(long, default_value_t = 7)]
    pub points: usize,
    /// Compute share K of N (1-based), e.g. `--shard 3/8`.
    #[arg(long)]
    pub shard: Option<Shard>,
    /// Worker threads (default: the available cores). The result does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output file (JSON).
    #[arg(long)]
    pub out: PathBuf,
}

/// Arguments of `kanesim stability merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The shares (JSON files written by `stability map --shard`): every share of one
    /// count exactly once, of the same map and model, each complete.
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// Output file (JSON).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs a `kanesim stability` subcommand.
pub fn run(cmd: &StabilityCommand) -> Result<(), CliError> {
    match cmd {
        StabilityCommand::Map(a) => {
            if !(2..=60).contains(&a.points) {
                return Err(CliError::out_of_range(
                    "--points",
                    "from 2 to 60 per axis",
                    a.points,
                ));
            }
            let out = super::check_out(Some(&a.out), &[a.model.as_path()])?;
            let sets = study_sets(&a.model, &a.set)?;
            let spec = stability::default_map(&a.model, &a.name, a.points, &sets)?;
            let threads = threads_of(a.threads)?;
            let m = map::compute(&a.model, &spec, a.shard, threads, true)?;
            super::write_output(&out, &m.to_json())
        }
        StabilityCommand::Merge(a) => {
            let inputs: Vec<&std::path::Path> = a.parts.iter().map(|p| p.as_path()).collect();
            let out = super::check_out(Some(&a.out), &inputs)?;
            let mut parts = Vec::new();
            for p in &a.parts {
                let name = p.display().to_string();
                let text = read_text_within(p, MAX_JSON_BYTES)?;
                let part = map::StabilityMap::from_json(&text, &name)?;
                parts.push((name, part));
            }
            let whole = map::merge(&parts)?;
            super::write_output(&out, &whole.to_json())
        }
    }
}
