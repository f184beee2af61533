//! `kanesim campbell MODEL.mdl --param P --from A --to B --steps N [--out FILE.svg|FILE.png]
//! [--json]`: modal frequencies against a parameter (the rotor speed), modes tracked by
//! mode-shape similarity, with the 1P, 2P, ... lines.

use std::fmt::Write;
use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use super::modes::mode_json;
use super::operating::{At, AtArgs, apply_at, warn_if_not_equilibrium};
use super::{ModelArgs, open_model, write_output};
use crate::cli::CliError;
use crate::linear::{CampbellResult, EquilibriumOptions, MAC_MIN, SweepPoint, campbell};
use crate::plot::{ImageFormat, PlotOptions, Series, SeriesStyle, line_plot};

/// Arguments of `kanesim campbell`.
#[derive(Debug, Args)]
pub struct CampbellArgs {
    /// Model, overrides (the operating point included) and engine.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The parameter to sweep (a rotor speed in rad/s for the per-revolution lines).
    #[arg(long)]
    pub param: String,
    /// First value of the parameter (SI).
    #[arg(long)]
    pub from: f64,
    /// Last value of the parameter (SI).
    #[arg(long)]
    pub to: f64,
    /// Number of values, ends included (at least 2, at most 10,000).
    #[arg(long, default_value_t = 21)]
    pub steps: usize,
    /// The time of the operating point (s).
    #[arg(long, default_value_t = 0.0)]
    pub time: f64,
    /// The operating point: `equilibrium` solves for it at every value of the parameter.
    #[command(flatten)]
    pub at: AtArgs,
    /// The plot: SVG or PNG by the extension (`.svg`, `.png`).
    #[arg(long, default_value = "campbell.svg")]
    pub out: PathBuf,
    /// Per-revolution lines 1P ... NP drawn (the parameter read as rad/s); 0 for none, at
    /// most 100.
    #[arg(long, default_value_t = 4)]
    pub per_rev: usize,
    /// Upper end of the frequency axis (Hz); default: the data's.
    #[arg(long)]
    pub max_hz: Option<f64>,
    /// Print the tracked modes as JSON on stdout (else a summary table).
    #[arg(long)]
    pub json: bool,
}

fn plot(args: &CampbellArgs, c: &CampbellResult, title: &str, unit: &str) -> Result<(), CliError> {
    let mut series: Vec<Series> = c
        .tracks
        .iter()
        .map(|t| Series {
            name: t.label.clone(),
            xs: t.points.iter().map(|p| c.values[p.step]).collect(),
            ys: t.points.iter().map(|p| p.mode.frequency_hz).collect(),
            style: SeriesStyle::LinePoints,
        })
        .collect();
    for k in 1..=args.per_rev {
        let xs = vec![args.from, args.to];
        let ys = xs
            .iter()
            .map(|w| k as f64 * w / (2.0 * std::f64::consts::PI))
            .collect();
        series.push(Series::line(format!("{k}P"), xs, ys));
    }
    let opts = PlotOptions {
        y_range: args.max_hz.map(|h| (0.0, h)),
        size: (1000, 650),
        ..PlotOptions::default()
    };
    line_plot(
        &args.out,
        title,
        &format!("{} ({unit})", args.param),
        "frequency (Hz)",
        &series,
        &opts,
    )?;
    Ok(())
}

/// The largest `--steps` (values of the swept parameter).
pub const MAX_STEPS: u64 = 10_000;

/// The most per-revolution lines `--per-rev` draws (each is a line and a legend entry).
pub const MAX_PER_REV: u64 = 100;

/// Runs `kanesim campbell`.
pub fn run(args: &CampbellArgs) -> Result<(), CliError> {
    check_args(args)?;
    let mut model = open_model(&args.model)?;
    let point = match &args.at.at {
        At::Equilibrium => SweepPoint::Equilibrium(EquilibriumOptions {
            time: args.time,
            ..EquilibriumOptions::default()
        }),
        at @ At::File(_) => {
            apply_at(&mut *model, at, args.time)?;
            SweepPoint::Initial
        }
        At::Initial => SweepPoint::Initial,
    };
    let c = campbell(
        &mut *model,
        &args.param,
        (args.from, args.to),
        args.steps,
        args.time,
        &point,
    )?;
    if let Some((k, worst)) = c
        .residuals
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.value.total_cmp(&b.1.value))
        && worst.value > crate::linear::EQUILIBRIUM_TOL
    {
        crate::note!("kanesim: at {} = {}:", args.param, c.values[k]);
        warn_if_not_equilibrium(worst, &args.at.at);
    }
    let title = format!("Campbell diagram: {}", model.ir().name);
    let ir = model.ir();
    let unit = ir
        .param_index(&args.param)
        .and_then(|k| ir.params[k].unit.clone())
        .unwrap_or_else(|| "SI".into());
    plot(args, &c, &title, &unit)?;
    crate::note!("kanesim: wrote {}", args.out.display());
    let text = if args.json {
        json_report(&c)?
    } else {
        text_report(args, &c)
    };
    write_output(&crate::io::Output::stdout(), &text)
}

/// Every check of the options that needs no model: the picture's name, the files, the
/// numbers and the caps.
fn check_args(args: &CampbellArgs) -> Result<(), CliError> {
    ImageFormat::of_path(&args.out).map_err(|e| format!("--out {e}"))?;
    let mut inputs = vec![args.model.model.as_path()];
    inputs.extend(args.at.file());
    super::check_out(Some(&args.out), &inputs)?;
    super::finite("--from", args.from)?;
    super::finite("--to", args.to)?;
    super::finite("--time", args.time)?;
    if !(args.to - args.from).is_finite() {
        return Err(CliError::Failed(format!(
            "--from {:e} --to {:e}: the range is too wide to step through (its width \
             overflows)",
            args.from, args.to
        )));
    }
    if let Some(hz) = args.max_hz {
        super::positive("--max-hz", hz)?;
    }
    super::within_cap(
        "--per-rev",
        args.per_rev as f64,
        MAX_PER_REV,
        "draw at most that many per-revolution lines",
    )?;
    super::within_cap(
        "--steps",
        args.steps as f64,
        MAX_STEPS,
        "each step is one eigen-analysis; sweep in pieces",
    )
}

/// The sweep as JSON (`--json`): the tracks, point by point, with their modes.
fn json_report(c: &CampbellResult) -> Result<String, CliError> {
    let doc = json!({
        "param": c.param,
        "values": c.values,
        "mac_min": MAC_MIN,
        "rigid_modes": c.rigid,
        "tracks": c.tracks.iter().map(|t| json!({
            "label": t.label,
            "points": t.points.iter().map(|p| json!({
                "value": c.values[p.step],
                "mac": p.mac,
                "mode": mode_json(&p.mode),
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    });
    let mut s = serde_json::to_string_pretty(&doc)?;
    s.push('\n');
    Ok(s)
}

/// The sweep as a table: each tracked mode's frequency at both ends and its lowest MAC.
fn text_report(args: &CampbellArgs, c: &CampbellResult) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{} tracked modes over {} = {} .. {} ({} steps)",
        c.tracks.len(),
        c.param,
        args.from,
        args.to,
        args.steps
    );
    let _ = writeln!(
        s,
        "{:<28} {:>12} {:>12} {:>12} {:>12} {:>9}",
        "mode", "from", "f (Hz)", "to", "f (Hz)", "min MAC"
    );
    for t in &c.tracks {
        let (Some(a), Some(b)) = (t.points.first(), t.points.last()) else {
            continue;
        };
        let min_mac = t
            .points
            .iter()
            .skip(1)
            .map(|p| p.mac)
            .fold(1.0f64, f64::min);
        let _ = writeln!(
            s,
            "{:<28} {:>12.4} {:>12.4} {:>12.4} {:>12.4} {:>9.3}",
            t.label,
            c.values[a.step],
            a.mode.frequency_hz,
            c.values[b.step],
            b.mode.frequency_hz,
            min_mac
        );
    }
    s
}
