//! The steady-state table against long runs from rest, and the periods it rests on.

use super::*;
use crate::study::isolation::metrics::{JITTER_WINDOW_S, steady_jitter};
use crate::study::isolation::platform::PlatformSource;
use crate::study::isolation::table::{self, CellRun, TableJob, TableSettings};

/// The criterion of the last `tail` seconds of a run of `t_end` seconds from rest.
fn long_run_criterion(motion: &SineMotion, c: f64, t_end: f64, tail: f64) -> f64 {
    let mut model = PlatformSource::Builtin.open().unwrap();
    motion.apply(model.as_mut()).unwrap();
    let opts = platform::sim_options(0.0, t_end, 1e-3);
    let traj =
        platform::run_scheduled(model.as_mut(), &opts, Damping::both(c), &[], |_, _| None).unwrap();
    let y = traj.series(names::CAMERA[0]).unwrap();
    let z = traj.series(names::CAMERA[1]).unwrap();
    steady_jitter(&traj.t, &y, &z, t_end - tail)
}

fn cell(f_y: f64, f_z: f64) -> SineMotion {
    SineMotion {
        y: (1e-3, f_y),
        z: (1e-3, f_z),
    }
}

fn steady_criterion(motion: &SineMotion, c: f64) -> (f64, SteadyRun) {
    let mut model = PlatformSource::Builtin.open().unwrap();
    let grid = Grid {
        period: 0.5,
        span: 0.5,
        dt: 1e-3,
    };
    let run = steady_run(model.as_mut(), motion, c, grid).unwrap();
    let y = run.trajectory.series(names::CAMERA[0]).unwrap();
    let z = run.trajectory.series(names::CAMERA[1]).unwrap();
    (steady_jitter(&run.trajectory.t, &y, &z, 0.0), run)
}

#[test]
fn the_steady_response_is_what_a_long_run_from_rest_settles_to() {
    // The slowest transient decays at C / (2 m) = 0.625 1/s for C = 0.5 and the 0.4 kg
    // payload: after 24 s it is down by e^-15, far below the 1 % asked of a cell.
    for (f_y, f_z, c) in [
        (28.0, 56.0, 0.5),
        (28.0, 56.0, 4.0),
        (4.0, 6.0, 2.0),
        (10.0, 2.0, 16.0),
    ] {
        let motion = cell(f_y, f_z);
        let (steady, run) = steady_criterion(&motion, c);
        let long = long_run_criterion(&motion, c, 24.0, 2.0);
        assert!(run.repeat_error <= REPEAT_TOLERANCE, "{}", run.repeat_error);
        assert!(
            (steady / long - 1.0).abs() < 0.01,
            "({f_y}, {f_z}) Hz, C = {c}: steady {steady:e} m, long run {long:e} m"
        );
    }
}

#[test]
fn the_table_cell_28_56_is_within_ten_percent_of_the_long_run_minimum() {
    let settings = TableSettings {
        f_min_hz: 28.0,
        f_max_hz: 56.0,
        f_step_hz: 28.0,
        ..TableSettings::default()
    };
    let mut model = PlatformSource::Builtin.open().unwrap();
    let found = table::best_damping(model.as_mut(), &settings, &cell(28.0, 56.0)).unwrap();
    let long_min = settings
        .candidates()
        .iter()
        .map(|&c| long_run_criterion(&cell(28.0, 56.0), c, 24.0, 2.0))
        .fold(f64::INFINITY, f64::min);
    let ratio = found.best.criterion / long_min;
    assert!(
        ratio > 0.9 && ratio < 1.1,
        "table {:e}, long-run minimum {long_min:e}",
        found.best.criterion
    );
    // From rest the start-up transient of the isolator's own modes dominates a 2 s run and
    // asks for more damping: the steady table must not inherit that.
    let from_rest = TableSettings {
        response: CellRun::FromRest,
        ..settings
    };
    let rest = table::best_damping(model.as_mut(), &from_rest, &cell(28.0, 56.0)).unwrap();
    assert!(
        rest.best_c > 2.0 * found.best_c,
        "from rest {} against steady {}",
        rest.best_c,
        found.best_c
    );
}

#[test]
fn above_three_times_both_isolator_frequencies_the_least_damping_is_best() {
    // Above resonance the transmissibility grows with C, and in steady state there is no
    // transient to damp: every cell with both frequencies at 16 Hz or more takes the
    // smallest candidate, 0.5 N s/m (the next is 0.71).
    let settings = TableSettings {
        f_min_hz: 16.0,
        f_max_hz: 58.0,
        f_step_hz: 14.0,
        n_candidates: 13,
        refine_iterations: 2,
        ..TableSettings::default()
    };
    let job = TableJob {
        source: PlatformSource::Builtin,
        settings,
        shard: None,
        threads: 2,
        progress: false,
    };
    let t = table::compute(&job).unwrap();
    let best = t.complete_best_c().unwrap();
    for (i, row) in best.iter().enumerate() {
        for (j, c) in row.iter().enumerate() {
            assert!(
                *c < 0.6,
                "({}, {}) Hz: best C {c}",
                t.f_y_hz[i],
                t.f_z_hz[j]
            );
        }
    }
}

#[test]
fn periods_and_spans_are_whole_multiples() {
    assert_eq!(common_period(&[2.0, 4.0, 60.0]).unwrap(), 0.5);
    assert_eq!(common_period(&[3.0, 5.0]).unwrap(), 1.0);
    assert!((common_period(&[0.25, 0.5]).unwrap() - 4.0).abs() < 1e-12);
    let err = common_period(&[0.1, 0.15]).unwrap_err().to_string();
    assert!(err.contains("--f-step"), "{err}");
    assert!(common_period(&[2.0005]).is_err());
    assert_eq!(measured_span(0.5, JITTER_WINDOW_S).unwrap(), 0.5);
    assert_eq!(measured_span(0.25, JITTER_WINDOW_S).unwrap(), 0.5);
    assert_eq!(measured_span(1.0, JITTER_WINDOW_S).unwrap(), 1.0);
    assert!((measured_span(1.0 / 3.0, JITTER_WINDOW_S).unwrap() - 1.0).abs() < 1e-12);
}
