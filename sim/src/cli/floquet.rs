//! `kanesim floquet MODEL.mdl --period-of COORD | --period T [--json]`: Floquet stability
//! of a time-periodic model over one period.

use std::fmt::Write;

use clap::Args;
use serde_json::json;

use super::linearize::matrix_json;
use super::{ModelArgs, open_model, write_output};
use crate::cli::CliError;
use crate::linear::{FloquetResult, UNSTABLE_MARGIN, floquet, period_of};

/// Arguments of `kanesim floquet`.
#[derive(Debug, Args)]
pub struct FloquetArgs {
    /// Model, overrides (the initial state is the reference trajectory's start) and engine.
    #[command(flatten)]
    pub model: ModelArgs,
    /// The driven coordinate whose revolution is the period (e.g. the rotor azimuth `psi`).
    #[arg(
        long,
        value_name = "COORD",
        conflicts_with = "period",
        required_unless_present = "period"
    )]
    pub period_of: Option<String>,
    /// The period in seconds (for a model whose time dependence is not a driven rotation).
    #[arg(long, value_name = "SECONDS")]
    pub period: Option<f64>,
    /// Find the periodic orbit first (the vibration study's shooting: Newton on the
    /// period map) and analyse about it instead of the orbit from the initial state.
    #[arg(long)]
    pub shoot: bool,
    /// JSON instead of a table (includes the monodromy matrix).
    #[arg(long)]
    pub json: bool,
}

/// `max |x_i(T) − x_i(0)|` above `PERIODIC_TOL (1 + max |x_i(0)|)` means the orbit
/// integrated is not periodic.
pub const PERIODIC_TOL: f64 = 1e-6;

/// How far the integrated orbit is from closing: the largest `|x_i(T) − x_i(0)|` over
/// `repeat` and the state's name, when it is above [`PERIODIC_TOL`].
fn not_closed(
    x0: &[f64],
    x_t: &[f64],
    repeat: &[usize],
    names: &[String],
) -> Option<(f64, String)> {
    let scale = 1.0 + repeat.iter().fold(0.0f64, |a, &i| a.max(x0[i].abs()));
    let (gap, k) = repeat
        .iter()
        .map(|&i| ((x_t[i] - x0[i]).abs(), i))
        .fold((0.0, 0), |b, r| if r.0 > b.0 { r } else { b });
    (gap > PERIODIC_TOL * scale).then(|| (gap, names.get(k).cloned().unwrap_or_default()))
}

/// Runs `kanesim floquet`.
pub fn run(args: &FloquetArgs) -> Result<(), CliError> {
    if let Some(t) = args.period {
        super::positive("--period", t)?;
    }
    let mut model = open_model(&args.model)?;
    let period = match (&args.period_of, args.period) {
        (Some(c), _) => period_of(&*model, c)?,
        (None, Some(t)) => t,
        (None, None) => return Err("give --period-of COORD or --period SECONDS".into()),
    };
    let mut repeat: Vec<usize> = (0..model.n_states()).collect();
    if args.shoot {
        let (orbit, sets) = crate::linear::periodic::shoot(&mut *model, period)
            .map_err(|e| format!("--shoot: {e}"))?;
        crate::note!(
            "kanesim: periodic orbit found by shooting in {} Newton steps (mismatch {:.3e})",
            orbit.iterations,
            orbit.residual
        );
        model.values_mut().initial = orbit.x0;
        repeat = sets.repeat;
    }
    let x0 = model.values().initial.clone();
    let f = floquet(&mut *model, period)?;
    let gap = not_closed(&x0, &f.end_state, &repeat, &f.states);
    if let Some((g, state)) = &gap {
        crate::note!(
            "warning: the orbit integrated from the initial state is not periodic: after one \
             period {state} is off by {g:.6e}; the multipliers describe that transient, not a \
             periodic orbit{}",
            if args.shoot {
                ""
            } else {
                "; find the periodic orbit first with --shoot"
            }
        );
    }
    let text = if args.json {
        json_report(&f, &x0, gap.is_none())?
    } else {
        text_report(&model.ir().name, &f, gap.as_ref(), args.shoot)
    };
    write_output(&crate::io::Output::stdout(), &text)
}

/// The analysis as JSON (`--json`): the multipliers, the monodromy matrix, and whether the
/// orbit from `x0` closed.
fn json_report(f: &FloquetResult, x0: &[f64], periodic: bool) -> Result<String, CliError> {
    let doc = json!({
        "period": f.period,
        "states": f.states,
        "stable": f.stable,
        "periodic": periodic,
        "initial_state": x0,
        "unstable_margin": UNSTABLE_MARGIN,
        "multipliers": f.multipliers.iter().map(|m| json!({
            "multiplier": [m.multiplier_re, m.multiplier_im],
            "modulus": m.modulus,
            "exponent": [m.exponent_re, m.exponent_im],
            "frequency_hz": m.frequency_hz,
            "damping_ratio": m.damping_ratio,
            "unstable": m.unstable,
        })).collect::<Vec<_>>(),
        "monodromy": matrix_json(&f.monodromy),
    });
    let mut s = serde_json::to_string_pretty(&doc)?;
    s.push('\n');
    Ok(s)
}

/// The analysis as a table of multipliers of model `name`, with the verdict; `gap` is
/// the state (and by how much) that did not close after one period, `shoot` whether the
/// orbit was found by shooting.
fn text_report(name: &str, f: &FloquetResult, gap: Option<&(f64, String)>, shoot: bool) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Floquet analysis of {} over T = {} s ({} Hz); frequencies are known modulo {} Hz",
        name,
        f.period,
        1.0 / f.period,
        1.0 / f.period
    );
    let _ = writeln!(
        s,
        "{:>3}  {:>12}  {:>11}  {:>14}  {:>11}  {:>9}",
        "#", "|mu|", "arg(mu) deg", "growth Re s 1/s", "freq (Hz)", "damping"
    );
    for (k, m) in f.multipliers.iter().enumerate() {
        let _ = writeln!(
            s,
            "{:>3}  {:>12.9}  {:>11.4}  {:>14.6e}  {:>11.5}  {:>9.5}{}",
            k + 1,
            m.modulus,
            m.multiplier_im.atan2(m.multiplier_re).to_degrees(),
            m.exponent_re,
            m.frequency_hz,
            m.damping_ratio,
            if m.unstable { "  UNSTABLE" } else { "" }
        );
    }
    if let Some((g, state)) = gap {
        let _ = writeln!(
            s,
            "not periodic: the orbit from the initial state does not close ({state} off by {g:.3e} after T){}",
            if shoot { "" } else { "; try --shoot" }
        );
    }
    let n_unstable = f.multipliers.iter().filter(|m| m.unstable).count();
    if n_unstable == 0 {
        let _ = writeln!(
            s,
            "stable: every multiplier has |mu| <= 1 + {UNSTABLE_MARGIN:e}"
        );
    } else {
        let _ = writeln!(
            s,
            "UNSTABLE: {n_unstable} multiplier(s) outside the unit circle"
        );
    }
    s
}
