//! Which integrator and tolerances `simulate` should use by default, chosen by measurement.
//!
//! Every model compiled into the program is simulated for 5 s from its initial state (a
//! sample every 1 ms, generated code) with each adaptive method at each tolerance of a grid,
//! and compared with a reference run (DOP853 at rtol 1e-13, atol 1e-15). For each run the
//! table gives the median wall time of five runs, the right-hand-side evaluations and the
//! error: the largest difference from the reference over the samples and the coordinates
//! and speeds, each relative to that column's largest magnitude in the reference run.
//!
//! The choice: among the settings at least as accurate as dopri5 at rtol 1e-8, atol 1e-10
//! (the default until this measurement) on every model, the one with the least total time
//! over the models (what a user simulating each of them waits; the two Calibre 3 models
//! dominate it). `cargo bench -p kanesim --bench integrators`.

use std::time::Instant;

use sim::integrate::{Method, Options};
use sim::model::{EngineChoice, Model, load_source};
use sim::simulate::{SimOptions, Trajectory, simulate};

/// Simulated time of every run (s).
const T_END: f64 = 5.0;
/// Timed repetitions of every run (the median is reported).
const REPEATS: usize = 5;

/// One integrator setting of the grid.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Setting {
    method: Method,
    rtol: f64,
    atol: f64,
}

impl Setting {
    fn options(self) -> SimOptions {
        SimOptions {
            t0: 0.0,
            t_end: T_END,
            dt_out: 1e-3,
            integrator: Options {
                method: self.method,
                rtol: self.rtol,
                atol: self.atol,
                ..Options::default()
            },
            progress: false,
            signals: Vec::new(),
            input_series: Vec::new(),
        }
    }

    fn label(self) -> String {
        format!("{} rtol {:e} atol {:e}", self.method, self.rtol, self.atol)
    }
}

/// What one setting measured on one model.
#[derive(Clone, Copy, Debug)]
struct Measured {
    seconds: f64,
    rhs_evals: u64,
    error: f64,
}

/// The settings compared: both adaptive methods, rtol 1e-6 … 1e-10 with atol = rtol / 100.
fn grid() -> Vec<Setting> {
    let mut settings = Vec::new();
    for method in [Method::Dopri5, Method::Dop853] {
        for exponent in 6..=10 {
            settings.push(Setting {
                method,
                rtol: 10f64.powi(-exponent),
                atol: 10f64.powi(-exponent - 2),
            });
        }
    }
    settings
}

/// The default before this measurement: the baseline of "equal accuracy".
const BASELINE: Setting = Setting {
    method: Method::Dopri5,
    rtol: 1e-8,
    atol: 1e-10,
};

/// Largest difference over samples and state columns, relative to each column's magnitude.
fn relative_error(run: &Trajectory, reference: &Trajectory, n_state: usize) -> f64 {
    let mut worst = 0.0f64;
    for col in 0..n_state {
        let scale = reference
            .rows
            .iter()
            .map(|r| r[col].abs())
            .fold(0.0, f64::max);
        if scale < 1e-12 {
            continue;
        }
        for (row, reference_row) in run.rows.iter().zip(&reference.rows) {
            worst = worst.max((row[col] - reference_row[col]).abs() / scale);
        }
    }
    worst
}

fn measure(model: &mut dyn Model, setting: Setting, reference: &Trajectory) -> Measured {
    let options = setting.options();
    let n_state = model.values().initial.len();
    let mut times = Vec::with_capacity(REPEATS);
    let mut last = None;
    for _ in 0..REPEATS {
        let start = Instant::now();
        let run = simulate(model, &options).expect("the model simulates");
        times.push(start.elapsed().as_secs_f64());
        last = Some(run);
    }
    times.sort_by(f64::total_cmp);
    let run = last.expect("at least one repetition");
    Measured {
        seconds: times[REPEATS / 2],
        rhs_evals: run.stats.rhs_evals,
        error: relative_error(&run, reference, n_state),
    }
}

fn main() {
    // `cargo bench` passes `--bench`; any other argument filters the models by name.
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let grid = grid();
    let mut table: Vec<(String, Vec<Measured>)> = Vec::new();
    sim::model::install_compiled(generated::REGISTRY);
    for compiled in generated::REGISTRY {
        if !filter.is_empty() && !filter.iter().any(|f| compiled.name.contains(f.as_str())) {
            continue;
        }
        let mut model = load_source(compiled.source, compiled.file, EngineChoice::Generated)
            .expect("the compiled model loads");
        let reference_setting = Setting {
            method: Method::Dop853,
            rtol: 1e-13,
            atol: 1e-15,
        };
        let reference =
            simulate(model.as_mut(), &reference_setting.options()).expect("the reference runs");
        let row = grid
            .iter()
            .map(|s| measure(model.as_mut(), *s, &reference))
            .collect();
        table.push((compiled.name.to_string(), row));
    }
    print_table(&grid, &table);
    print_choice(&grid, &table);
}

fn print_table(grid: &[Setting], table: &[(String, Vec<Measured>)]) {
    println!("| model | setting | median time | rhs evaluations | error vs reference |");
    println!("|---|---|---|---|---|");
    for (name, row) in table {
        for (setting, m) in grid.iter().zip(row) {
            println!(
                "| {name} | {} | {:.2} ms | {} | {:.1e} |",
                setting.label(),
                m.seconds * 1e3,
                m.rhs_evals,
                m.error
            );
        }
    }
}

fn print_choice(grid: &[Setting], table: &[(String, Vec<Measured>)]) {
    let base = grid
        .iter()
        .position(|s| *s == BASELINE)
        .expect("the baseline is in the grid");
    let total = |k: usize| table.iter().map(|(_, row)| row[k].seconds).sum::<f64>();
    let evals = |k: usize| table.iter().map(|(_, row)| row[k].rhs_evals).sum::<u64>();
    let mut best: Option<usize> = None;
    for k in 0..grid.len() {
        let as_accurate = table.iter().all(|(_, row)| row[k].error <= row[base].error);
        if !as_accurate {
            continue;
        }
        println!(
            "as accurate as the baseline on every model: {}: total {:.1} ms ({:.3}× the baseline's {:.1} ms), {} rhs evaluations ({:.3}×)",
            grid[k].label(),
            total(k) * 1e3,
            total(k) / total(base),
            total(base) * 1e3,
            evals(k),
            evals(k) as f64 / evals(base) as f64
        );
        if best.is_none_or(|b| total(k) < total(b)) {
            best = Some(k);
        }
    }
    if let Some(k) = best {
        println!(
            "chosen: {} ({:.3}× the baseline's total time)",
            grid[k].label(),
            total(k) / total(base)
        );
    }
}
