//! `kanesim modes MODEL.mdl [--set ...] [--time T] [--json]`: the eigen-analysis of `A`.

use std::fmt::Write;

use clap::Args;
use serde_json::{Value, json};

use super::operating::{AtArgs, apply_at};
use super::{ModelArgs, open_model, write_output};
use crate::cli::CliError;
use crate::linear::minimal::linearize_minimal;
use crate::linear::{Mode, linearize, modes};

/// Arguments of `kanesim modes`.
#[derive(Debug, Args)]
pub struct ModesArgs {
    /// Model, overrides (the operating point included) and engine.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The time of the operating point (s).
    #[arg(long, default_value_t = 0.0)]
    pub time: f64,
    /// The operating point.
    #[command(flatten)]
    pub at: AtArgs,
    /// JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// For a model with constraints: the modes of the full state (every coordinate and
    /// speed, each constraint adding an eigenvalue 0) instead of the minimal model's.
    #[arg(long)]
    pub full_state: bool,
}

/// One mode as JSON.
pub fn mode_json(m: &Mode) -> Value {
    let natural = m.eigenvalue_re.hypot(m.eigenvalue_im) / (2.0 * std::f64::consts::PI);
    json!({
        "eigenvalue": [m.eigenvalue_re, m.eigenvalue_im],
        "frequency_hz": m.frequency_hz,
        "natural_frequency_hz": natural,
        "damping_ratio": m.damping_ratio,
        "rigid": m.rigid,
        "ignorable": m.ignorable,
        "dominant": m.dominant.iter().map(|(s, a)| json!({"state": s, "amplitude": a})).collect::<Vec<_>>(),
    })
}

/// The dominant states as `name (0.53), ...`.
pub fn dominant_text(m: &Mode) -> String {
    m.dominant
        .iter()
        .map(|(s, a)| format!("{s} ({a:.2})"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// `; the constraints determine x, y` when states were left out.
fn left_out_text(left_out: &[String]) -> String {
    if left_out.is_empty() {
        String::new()
    } else {
        format!("; the constraints determine {}", left_out.join(", "))
    }
}

/// Runs `kanesim modes`.
pub fn run(args: &ModesArgs) -> Result<(), CliError> {
    super::finite("--time", args.time)?;
    let mut model = open_model(&args.model)?;
    let residual = apply_at(&mut *model, &args.at.at, args.time)?;
    let (lin, left_out) = if args.full_state {
        (linearize(&*model, args.time)?, Vec::new())
    } else {
        linearize_minimal(&*model, args.time)?
    };
    let ms = modes(&lin);
    if ms.is_empty() && lin.a.nrows() > 0 {
        return Err("the eigenvalues of A could not be computed".into());
    }
    let text = if args.json {
        let mut doc = json!({
            "states": lin.states,
            "time": args.time,
            "state": model.values().initial,
            "residual": residual.value,
            "modes": ms.iter().map(mode_json).collect::<Vec<_>>(),
        });
        if !left_out.is_empty() {
            doc["dependent_states"] = json!(left_out);
        }
        let mut s = serde_json::to_string_pretty(&doc)?;
        s.push('\n');
        s
    } else {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{} modes of {} ({} states{}) at t = {}",
            ms.len(),
            model.ir().name,
            lin.states.len(),
            left_out_text(&left_out),
            args.time
        );
        let _ = writeln!(
            s,
            "{:>3}  {:>14} {:>14}  {:>11}  {:>9}  dominant states",
            "#", "Re(lambda) 1/s", "Im(lambda) r/s", "freq (Hz)", "damping"
        );
        for (k, m) in ms.iter().enumerate() {
            let damping = if m.ignorable {
                "ignorable".to_string()
            } else if m.rigid {
                "rigid".to_string()
            } else {
                format!("{:.5}", m.damping_ratio)
            };
            let _ = writeln!(
                s,
                "{:>3}  {:>14.6e} {:>14.6e}  {:>11.5}  {:>9}  {}",
                k + 1,
                m.eigenvalue_re,
                m.eigenvalue_im,
                m.frequency_hz,
                damping,
                dominant_text(m)
            );
        }
        s
    };
    write_output(&crate::io::Output::stdout(), &text)
}
