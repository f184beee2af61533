//! `kanesim animate MODEL.mdl RESULT.csv --out VIEW.html [--set NAME=VALUE]… [--from T0]
//! [--to T1] [--max-frames N] [--speed S]`: the motion of a run in 3D, as one
//! self-contained HTML page (see [`crate::animate`]).

use std::path::PathBuf;

use clap::Args;

use super::{ModelArgs, check_out, finite, open_model, positive};
use crate::animate::{MAX_FRAMES, MAX_FRAMES_LIMIT, Motion, Scene, Window, html};
use crate::cli::CliError;

/// Arguments of `kanesim animate`.
#[derive(Debug, Args)]
pub struct AnimateArgs {
    /// Model, overrides (give the run's `--set` values, so the geometry matches) and engine.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The run: a CSV with a `t` column and one column per free coordinate (what
    /// `kanesim simulate` writes); a column named after an input sets it per sample.
    pub result: PathBuf,
    /// Write the page here (`-`: stdout); a file is replaced only by a complete page.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// First time shown (s); default: the run's start.
    #[arg(long)]
    pub from: Option<f64>,
    /// Last time shown (s); default: the run's end.
    #[arg(long)]
    pub to: Option<f64>,
    /// Largest number of frames the page holds, chosen evenly from the samples shown.
    #[arg(long, default_value_t = MAX_FRAMES)]
    pub max_frames: usize,
    /// Initial playback speed as a fraction of real time (default: the fastest of 1,
    /// 0.5, 0.2, … 0.0001 at which no body turns more than a revolution per second).
    #[arg(long)]
    pub speed: Option<f64>,
}

/// The window of samples the arguments ask for, every number checked by name.
fn window(args: &AnimateArgs) -> Result<Window, CliError> {
    let from = args.from.map(|v| finite("--from", v)).transpose()?;
    let to = args.to.map(|v| finite("--to", v)).transpose()?;
    if let (Some(a), Some(b)) = (from, to)
        && a >= b
    {
        return Err(CliError::Failed(format!(
            "--from {} must be before --to {}",
            crate::io::Shortest(a),
            crate::io::Shortest(b)
        )));
    }
    if !(2..=MAX_FRAMES_LIMIT).contains(&args.max_frames) {
        return Err(CliError::out_of_range(
            "--max-frames",
            format!("from 2 to {MAX_FRAMES_LIMIT}"),
            args.max_frames,
        ));
    }
    Ok(Window {
        from,
        to,
        max_frames: args.max_frames,
    })
}

/// Runs `kanesim animate`.
pub fn run(args: &AnimateArgs) -> Result<(), CliError> {
    let window = window(args)?;
    let speed = args.speed.map(|s| positive("--speed", s)).transpose()?;
    let out = check_out(args.out.as_deref(), &[&args.model.model, &args.result])?;
    let model = open_model(&args.model)?;
    let shown = args.result.display();
    let table = crate::io::read_csv(&args.result).map_err(|e| match e {
        crate::io::CsvError::Io { source, .. } => format!("{shown}: cannot read: {source}"),
        e @ crate::io::CsvError::TooLarge { .. } => e.to_string(),
        e => format!("{shown}: {e}"),
    })?;
    let motion = Motion::from_csv(model.as_ref(), &table, &args.result, &window)?;
    let scene = Scene::build(model.as_ref(), &motion, speed)?;
    for w in &scene.warnings {
        crate::note!("kanesim: {w}");
    }
    out.write_all(html::page(&scene).as_bytes())?;
    let bodies = scene.bodies.len();
    crate::note!(
        "kanesim: {} frames of {bodies} {}, t from {} to {} s, {}x real time",
        scene.t.len(),
        if bodies == 1 { "body" } else { "bodies" },
        crate::io::Shortest(scene.t[0]),
        crate::io::Shortest(scene.t[scene.t.len() - 1]),
        crate::io::Shortest(scene.speed)
    );
    Ok(())
}
