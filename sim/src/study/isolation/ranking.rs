//! The strategies of a scenario ranked by the study's one criterion (the steady camera
//! jitter), and, when the paper's ANFIS is not within [`ANFIS_TOLERANCE`] of the best
//! passive damper, the figures that say why: the damping it chose against the table's at
//! the same frequencies, what an exact table and the two other fitted systems achieve,
//! and what a constant damper at the ANFIS's own damping would have given.

use serde::Serialize;

use super::ScenarioResult;
use super::closed_loop::{Decision, PassivePoint, Strategy, StrategyRun};
use super::metrics::{JITTER_WINDOW_S, STEADY_FROM};
use super::platform::names;
use crate::spectrum::{SpectrumOptions, Window, spectrum};

/// How close the ANFIS must come to the best passive damper (a ratio of criteria).
pub const ANFIS_TOLERANCE: f64 = 1.05;

/// One strategy's place.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Place {
    /// The strategy's identifier.
    pub strategy: &'static str,
    /// Its criterion (m).
    pub criterion_m: f64,
    /// Its criterion over the best passive damper's.
    pub ratio_to_passive_best: f64,
}

/// Why the ANFIS is where it is: every figure from the scenario's runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Diagnosis {
    /// The mean damping the ANFIS held over the steady windows (N s/m).
    pub anfis_mean_c: f64,
    /// The mean damping bilinear lookup in the table held there (N s/m).
    pub table_mean_c: f64,
    /// The best passive damping (N s/m).
    pub passive_best_c: f64,
    /// The criterion of a constant damper at `anfis_mean_c`, interpolated in ln C between
    /// the best-passive search's points, over the best passive's (`None` outside them).
    pub constant_at_anfis_c_ratio: Option<f64>,
    /// Criterion over the best passive's: table lookup, the `ln C` system, the 5 × 5 one.
    pub table_ratio: Option<f64>,
    /// See [`Diagnosis::table_ratio`].
    pub log_c_ratio: Option<f64>,
    /// See [`Diagnosis::table_ratio`].
    pub grid_5x5_ratio: Option<f64>,
    /// The frequency below which camera motion is at the isolator's resonance or slower
    /// (twice the higher isolator frequency, Hz).
    pub low_below_hz: f64,
    /// The share of the ANFIS run's camera power (both axes, from 1 s on) below
    /// `low_below_hz`.
    pub anfis_low_share: f64,
    /// The same for the best passive damper.
    pub passive_best_low_share: f64,
    /// Windows from 1 s on in which the ANFIS's camera jitter is below the best passive's,
    /// and how many windows there are.
    pub anfis_better_windows: [usize; 2],
    /// The ANFIS run's window jitter from 1 s on (m).
    pub anfis_windows_m: Vec<f64>,
    /// The best passive damper's (m).
    pub passive_best_windows_m: Vec<f64>,
}

/// A scenario's ranking.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Ranking {
    /// Every strategy, best first.
    pub places: Vec<Place>,
    /// The ANFIS's criterion over the best passive damper's.
    pub anfis_ratio: f64,
    /// Whether that ratio is within [`ANFIS_TOLERANCE`].
    pub anfis_within_tolerance: bool,
    /// The figures behind the ANFIS's place.
    pub diagnosis: Diagnosis,
}

/// The ranking of `sc`, camera motion below `low_below_hz` counted as at the
/// isolator's resonance or slower; `None` when it lacks the passive-best or ANFIS run.
pub fn rank(sc: &ScenarioResult, low_below_hz: f64) -> Option<Ranking> {
    let best = sc.run(Strategy::PassiveBest)?;
    let anfis = sc.run(Strategy::Anfis)?;
    let reference = best.metrics.criterion_m;
    let ratio = |run: &StrategyRun| run.metrics.criterion_m / reference;
    let mut places: Vec<Place> = sc
        .runs
        .iter()
        .map(|r| Place {
            strategy: r.strategy.name(),
            criterion_m: r.metrics.criterion_m,
            ratio_to_passive_best: ratio(r),
        })
        .collect();
    places.sort_by(|a, b| a.criterion_m.total_cmp(&b.criterion_m));
    let anfis_mean_c = steady_mean_c(&anfis.schedule, sc.mount.duration());
    let ratio_of = |s: Strategy| sc.run(s).map(ratio);
    let diagnosis = Diagnosis {
        anfis_mean_c,
        table_mean_c: sc.run(Strategy::Table).map_or(f64::NAN, |r| {
            steady_mean_c(&r.schedule, sc.mount.duration())
        }),
        passive_best_c: best.fixed_c.unwrap_or(f64::NAN),
        constant_at_anfis_c_ratio: interpolate(&sc.passive_sweep, anfis_mean_c)
            .map(|c| c / reference),
        table_ratio: ratio_of(Strategy::Table),
        log_c_ratio: ratio_of(Strategy::AnfisLogC),
        grid_5x5_ratio: ratio_of(Strategy::Anfis5x5),
        low_below_hz,
        anfis_low_share: low_share(anfis, low_below_hz),
        passive_best_low_share: low_share(best, low_below_hz),
        anfis_better_windows: better_windows(anfis, best),
        anfis_windows_m: steady_windows(anfis),
        passive_best_windows_m: steady_windows(best),
    };
    let anfis_ratio = ratio(anfis);
    Some(Ranking {
        places,
        anfis_ratio,
        anfis_within_tolerance: anfis_ratio <= ANFIS_TOLERANCE,
        diagnosis,
    })
}

/// The share of a run's camera power from 1 s on (Hann window, each axis detrended) below
/// `cut_hz`, both axes together; NaN when the run is too short.
pub fn low_share(run: &StrategyRun, cut_hz: f64) -> f64 {
    low_share_of(run, cut_hz, &names::CAMERA)
}

/// [`low_share`] over the camera columns `axes` only.
pub fn low_share_of(run: &StrategyRun, cut_hz: f64, axes: &[&str]) -> f64 {
    let opts = SpectrumOptions {
        window: Window::Hann,
        pad_factor: 1,
        skip: STEADY_FROM,
        detrend: true,
    };
    let (mut low, mut all) = (0.0, 0.0);
    for name in axes {
        let Some(x) = run.trajectory.series(name) else {
            return f64::NAN;
        };
        let dt = run
            .trajectory
            .t
            .get(1)
            .map_or(f64::NAN, |t1| t1 - run.trajectory.t[0]);
        let Ok(spec) = spectrum(&x, dt, &opts) else {
            return f64::NAN;
        };
        for (f, a) in spec.freqs.iter().zip(&spec.amps) {
            all += a * a;
            if *f < cut_hz {
                low += a * a;
            }
        }
    }
    low / all
}

/// A run's window jitter from 1 s on (m).
fn steady_windows(run: &StrategyRun) -> Vec<f64> {
    let first = (STEADY_FROM / JITTER_WINDOW_S).round() as usize;
    run.metrics
        .window_criterion_m
        .iter()
        .skip(first)
        .copied()
        .collect()
}

/// The windows from 1 s on in which `a`'s window jitter is below `b`'s, and their number.
fn better_windows(a: &StrategyRun, b: &StrategyRun) -> [usize; 2] {
    let (a, b) = (steady_windows(a), steady_windows(b));
    let n = a.len().min(b.len());
    [a.iter().zip(&b).filter(|(x, y)| x < y).count(), n]
}

/// The time-weighted mean damping of `schedule` over `[STEADY_FROM, t_end]`.
pub fn steady_mean_c(schedule: &[Decision], t_end: f64) -> f64 {
    let mut sum = 0.0;
    for (k, d) in schedule.iter().enumerate() {
        let to = schedule.get(k + 1).map_or(t_end, |n| n.t_s);
        let held = (to.min(t_end) - d.t_s.max(STEADY_FROM)).max(0.0);
        sum += d.c * held;
    }
    sum / (t_end - STEADY_FROM).max(f64::MIN_POSITIVE)
}

/// The criterion at damping `c`, linear in ln C between the sweep's neighbours.
fn interpolate(sweep: &[PassivePoint], c: f64) -> Option<f64> {
    let k = sweep.windows(2).position(|w| w[0].c <= c && c <= w[1].c)?;
    let (a, b) = (sweep[k], sweep[k + 1]);
    let s = if b.c > a.c {
        (c.ln() - a.c.ln()) / (b.c.ln() - a.c.ln())
    } else {
        0.0
    };
    Some(a.criterion_m + s * (b.criterion_m - a.criterion_m))
}

/// The low-frequency share and the window-by-window comparison of the ANFIS with the best
/// passive damper, as a sentence.
fn windows_and_low_share(d: &Diagnosis) -> String {
    let mm = |v: &[f64]| -> String {
        v.iter()
            .map(|x| format!("{:.3}", x * 1e3))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "Below {:.1} Hz (twice the higher isolator frequency: its resonance and anything \
         slower) lies \
         {:.0} % of the ANFIS camera's power from 1 s on, against {:.0} % under the best passive \
         damper; the ANFIS is the better of the two in {} of the {} steady windows (mm: ANFIS \
         {}; best passive {}). ",
        d.low_below_hz,
        d.anfis_low_share * 100.0,
        d.passive_best_low_share * 100.0,
        d.anfis_better_windows[0],
        d.anfis_better_windows[1],
        mm(&d.anfis_windows_m),
        mm(&d.passive_best_windows_m)
    )
}

/// The report's paragraph on a ranking.
pub fn describe(r: &Ranking) -> String {
    let list: Vec<String> = r
        .places
        .iter()
        .map(|p| {
            format!(
                "{} {:.4} mm ({:.2}×)",
                p.strategy,
                p.criterion_m * 1e3,
                p.ratio_to_passive_best
            )
        })
        .collect();
    let d = &r.diagnosis;
    let mut s = format!(
        "Ranked by the criterion (best first; × the best passive damper's): {}.\n\n",
        list.join(", ")
    );
    if r.anfis_within_tolerance {
        s += &format!(
            "The ANFIS is within {:.0} % of the best passive damper ({:.3}×).",
            (ANFIS_TOLERANCE - 1.0) * 100.0,
            r.anfis_ratio
        );
        if r.anfis_ratio >= 1.0 {
            s += &format!(" It does not beat it. {}", windows_and_low_share(d));
        }
        s.push('\n');
        return s;
    }
    let opt = |v: Option<f64>| v.map_or("n/a".to_string(), |x| format!("{x:.3}×"));
    s += &format!(
        "The ANFIS is not within {:.0} % of the best passive damper ({:.3}×). Over the steady \
         windows it held C = {:.2} N s/m on average, where lookup in the table held {:.2} and the \
         best constant is {:.2}; a constant damper at the ANFIS's mean C would give {}. Exact \
         lookup in the table gives {}, the 3 × 3 system learning ln C {}, the 5 × 5 system {}. ",
        (ANFIS_TOLERANCE - 1.0) * 100.0,
        r.anfis_ratio,
        d.anfis_mean_c,
        d.table_mean_c,
        d.passive_best_c,
        opt(d.constant_at_anfis_c_ratio),
        opt(d.table_ratio),
        opt(d.log_c_ratio),
        opt(d.grid_5x5_ratio)
    );
    s += &windows_and_low_share(d);
    let fixes = |v: Option<f64>| v.is_some_and(|x| x <= ANFIS_TOLERANCE);
    s += &if fixes(d.table_ratio) {
        format!(
            "The table itself would do: the loss is the fit's ({} with ln C, {} with 5 × 5).\n",
            if fixes(d.log_c_ratio) {
                "fixed"
            } else {
                "not fixed"
            },
            if fixes(d.grid_5x5_ratio) {
                "fixed"
            } else {
                "not fixed"
            }
        )
    } else {
        format!(
            "Exact lookup does not do it either: the table's damping for 1 mm sinusoids at the \
             windows' dominant frequencies ({:.2} N s/m) is not this drive's best constant \
             ({:.2} N s/m), so no closer fit of the table closes the gap.\n",
            d.table_mean_c, d.passive_best_c
        )
    };
    s
}
