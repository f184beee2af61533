//! The oracle: the best damping per window, found by trying every candidate.
//!
//! Window by window, from the state the oracle itself has reached, each damping
//! candidate is simulated over the window and the one with the least camera criterion
//! (`sqrt(std(y)² + std(z)²)` about the window's trend) is kept; the run continues from its end
//! state. It is greedy: a window's choice does not look at what it leaves to the next
//! window (the transient carried across a switch), so it is the best constant-per-window
//! schedule only window by window, not over the whole run. Every strategy starts the
//! first window from the same state, so there the oracle is no worse than any constant
//! damping among its candidates.

use crate::simulate::Trajectory;
use crate::study::StudyError;

use super::closed_loop::{Decision, LoopSettings, Plant, Strategy, StrategyRun, measure};
use super::metrics::std_about_trend;
use super::platform::{self, Damping, names};

/// One window's search: every candidate's criterion and the one chosen.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowSearch {
    /// Window start (s).
    pub t_s: f64,
    /// The criterion of each candidate from the window's start state (m).
    pub criteria_m: Vec<f64>,
    /// Index of the chosen candidate.
    pub chosen: usize,
}

/// The oracle's run and its per-window searches.
#[derive(Clone, Debug)]
pub struct OracleRun {
    /// The run, as a strategy.
    pub run: StrategyRun,
    /// The searches, one per window.
    pub searches: Vec<WindowSearch>,
}

/// Runs the oracle over the plant's scenario.
pub fn oracle(plant: &dyn Plant, settings: &LoopSettings) -> Result<OracleRun, StudyError> {
    let mut model = plant.open()?;
    let n_state = model.n_states();
    let t_end = plant.t_end();
    let mut bounds = vec![0.0];
    bounds.extend(settings.switch_times(t_end));
    bounds.push(t_end);
    let mut x = model.values().initial.clone();
    let mut whole: Option<Trajectory> = None;
    let mut schedule = Vec::new();
    let mut searches = Vec::new();
    for w in bounds.windows(2) {
        let (a, b) = (w[0], w[1]);
        let opts = plant.options(a, b, settings.dt_out_s);
        let mut best: Option<(usize, f64, Trajectory)> = None;
        let mut criteria = Vec::new();
        for (k, &c) in settings.c_candidates.iter().enumerate() {
            model.values_mut().initial = x.clone();
            let traj =
                platform::run_scheduled(model.as_mut(), &opts, Damping::both(c), &[], |_, _| None)?;
            let f = window_criterion(&traj, b >= t_end - 1e-9)?;
            criteria.push(f);
            if best.as_ref().is_none_or(|(_, g, _)| f < *g) {
                best = Some((k, f, traj));
            }
        }
        let (k, _, traj) = best.ok_or("the oracle needs at least one damping candidate")?;
        x = traj
            .rows
            .last()
            .map(|r| r[..n_state].to_vec())
            .ok_or("an oracle window produced no samples")?;
        schedule.push(Decision {
            t_s: a,
            f_y_hz: None,
            f_z_hz: None,
            c: settings.c_candidates[k],
        });
        searches.push(WindowSearch {
            t_s: a,
            criteria_m: criteria,
            chosen: k,
        });
        whole = Some(match whole {
            None => traj,
            Some(mut all) => {
                append(&mut all, traj);
                all
            }
        });
    }
    let trajectory = whole.ok_or("the scenario has no window")?;
    let metrics = measure(&trajectory, settings)?;
    Ok(OracleRun {
        run: StrategyRun {
            strategy: Strategy::Oracle,
            trajectory,
            schedule,
            fixed_c: None,
            metrics,
        },
        searches,
    })
}

/// The criterion of a window's run, `sqrt(std(y_cam)² + std(z_cam)²)` about the window's
/// trend, over the samples
/// the whole run's window figures use: the window's end belongs to the next window, except
/// at the end of the run (see [`measure`]).
fn window_criterion(traj: &Trajectory, last: bool) -> Result<f64, StudyError> {
    let keep = if last {
        traj.t.len()
    } else {
        traj.t.len().saturating_sub(1)
    };
    let t = &traj.t[..keep];
    let col = |name: &str| {
        let mut v = traj.series(name).ok_or_else(|| StudyError::Missing {
            model: "plant",
            what: "output",
            name: name.to_string(),
        })?;
        v.truncate(keep);
        Ok::<_, StudyError>(v)
    };
    Ok(std_about_trend(t, &col(names::CAMERA[0])?)
        .hypot(std_about_trend(t, &col(names::CAMERA[1])?)))
}

/// Appends `next` (which starts where `all` ends) to `all`, dropping its first sample.
fn append(all: &mut Trajectory, next: Trajectory) {
    all.t.extend(next.t.into_iter().skip(1));
    all.rows.extend(next.rows.into_iter().skip(1));
    all.stats.steps += next.stats.steps;
    all.stats.rejected += next.stats.rejected;
    all.stats.rhs_evals += next.stats.rhs_evals;
    all.stats.switches += next.stats.switches;
    all.stats.suspensions += next.stats.suspensions;
}
