//! `summary.json` of the isolation study: the table's provenance and statistics, the
//! ANFIS figures, and per scenario the schedule and every strategy's figures.

use serde_json::{Map, Value, json};

use super::closed_loop::{Strategy, StrategyRun};
use super::{IsolationStudy, ScenarioResult};

/// The whole summary.
pub fn summary(study: &IsolationStudy) -> Value {
    let paper = &study.learned.reports[0];
    let mut scenarios = Map::new();
    let low_below_hz = 2.0 * study.platform.isolator_hz().into_iter().fold(0.0, f64::max);
    for s in &study.scenarios {
        scenarios.insert(s.scenario.name.clone(), scenario(s, low_below_hz));
    }
    let best = study.table.complete_best_c().unwrap_or_default();
    let all: Vec<f64> = best.iter().flatten().copied().collect();
    let (lo, hi) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    json!({
        "study": "isolation",
        "isolator": {
            "model": study.platform.file,
            "payload_kg": study.platform.payload_kg,
            "k_y_n_per_m": study.platform.stiffness[0],
            "k_z_n_per_m": study.platform.stiffness[1],
            "f_y_hz": study.platform.isolator_hz()[0],
            "f_z_hz": study.platform.isolator_hz()[1],
            "servo_bandwidth_hz": study.platform.servo_hz,
            "x_cam_m": study.platform.x_cam_m,
        },
        "table": {
            "cells": study.table.n_cells(),
            "criterion": study.table.criterion_definition,
            "provenance": study.table.provenance,
            "best_c_min": lo,
            "best_c_max": hi,
            "distinct_best_c_at_1_percent": distinct(&all, 0.01),
        },
        "anfis": {
            "mfs_per_input": paper.mfs_per_input,
            "rules": paper.rules,
            "order": paper.order,
            "mf_kind": "gbell",
            "train_rmse": paper.train_rmse,
            "check_rmse": paper.check_rmse,
            "n_train": paper.n_train,
            "n_check": paper.n_check,
            "seed": study.config.fit.seed,
            "epochs": study.config.fit.epochs,
        },
        "predictors": study.learned.reports,
        "loop": study.loop_settings,
        "scenarios": scenarios,
    })
}

/// How many values differ from every smaller kept one by more than `rel`.
fn distinct(values: &[f64], rel: f64) -> usize {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let mut n = 0;
    let mut last = f64::NEG_INFINITY;
    for x in v {
        if x > last * (1.0 + rel) {
            n += 1;
            last = x;
        }
    }
    n
}

fn scenario(s: &ScenarioResult, low_below_hz: f64) -> Value {
    let mut strategies = Map::new();
    for run in &s.runs {
        strategies.insert(run.strategy.name().into(), strategy(run));
    }
    let schedule = s
        .run(Strategy::Anfis)
        .map(|r| serde_json::to_value(&r.schedule).unwrap_or(Value::Null))
        .unwrap_or(Value::Null);
    let table_schedule = s
        .run(Strategy::Table)
        .map(|r| serde_json::to_value(&r.schedule).unwrap_or(Value::Null))
        .unwrap_or(Value::Null);
    let oracle: Vec<Value> = s
        .oracle_searches
        .iter()
        .map(|w| json!({"t_s": w.t_s, "criteria_m": w.criteria_m, "chosen": w.chosen}))
        .collect();
    json!({
        "title": s.scenario.title,
        "duration_s": s.mount.duration(),
        "mount": {
            "y_std_m": super::metrics::std_about_trend(&s.mount.t, &s.mount.y),
            "z_std_m": super::metrics::std_about_trend(&s.mount.t, &s.mount.z),
            "y_peak_m": super::metrics::peak(&s.mount.y),
            "z_peak_m": super::metrics::peak(&s.mount.z),
            "max_attitude_deg": s.mount.max_attitude_rad.map(f64::to_degrees),
        },
        "schedule": schedule,
        "table_schedule": table_schedule,
        "oracle_windows": oracle,
        "strategies": strategies,
        "passive_sweep": s.passive_sweep,
        "ranking": super::ranking::rank(s, low_below_hz),
    })
}

fn strategy(run: &StrategyRun) -> Value {
    let m = &run.metrics;
    json!({
        "camera_y": m.camera_y,
        "camera_z": m.camera_z,
        "criterion_m": m.criterion_m,
        "window_criterion_m": m.window_criterion_m,
        "los": m.los,
        "stroke_peak_m": m.stroke_peak_m,
        "damper_force_peak_n": m.damper_force_peak_n,
        "fixed_c": run.fixed_c,
        "rhs_evaluations_of_this_run": run.trajectory.stats.rhs_evals,
    })
}
