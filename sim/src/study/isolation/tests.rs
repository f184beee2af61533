//! Checks of the isolation study against independent truth: the closed-form
//! transmissibility of a base-excited spring-damper, the energy balance of the platform,
//! shards and threads that change no byte, and the schedule's timing and range.

use std::f64::consts::PI;

use super::closed_loop::{self, LoopSettings, Plant, Strategy};
use super::oracle::oracle;
use super::plants::SinePlant;
use super::platform::{self, Damping, PlatformSource, SineMotion, names};
use super::table::{self, Shard, TableJob, TableSettings};

/// The mount's sinusoid and the camera's response, projected on `e^{i w t}` over the
/// samples with `t >= from` (a whole number of periods): `(amplitude ratio, phase lag)`.
fn lock_in(t: &[f64], mount: &[f64], camera: &[f64], w: f64, from: f64) -> (f64, f64) {
    let project = |x: &[f64]| {
        let (mut re, mut im) = (0.0, 0.0);
        let mut n = 0.0;
        for (k, &tk) in t.iter().enumerate() {
            if tk >= from - 1e-9 && k + 1 < t.len() {
                re += x[k] * (w * tk).cos();
                im += x[k] * (w * tk).sin();
                n += 1.0;
            }
        }
        (re / n, im / n)
    };
    let (mr, mi) = project(mount);
    let (cr, ci) = project(camera);
    let ratio = cr.hypot(ci) / mr.hypot(mi);
    // x = a sin(w t + phi) projects to (a sin(phi), a cos(phi)) / 2: atan2 gives pi/2 - phi.
    let lag = (ci.atan2(cr) - mi.atan2(mr)).rem_euclid(2.0 * PI);
    (ratio, lag)
}

#[test]
fn the_isolator_alone_has_the_closed_form_transmissibility() {
    // With the camera's mass centre on both servo axes nothing turns, and each axis is the
    // base-excited spring-damper m x'' + C (x' - y') + k (x - y) = 0 with m = 0.40 kg:
    // X/Y = (k + i C w) / (k - m w^2 + i C w).
    for &(c, f) in &[
        (4.0, 2.0),
        (4.0, 13.0),
        (16.0, 5.0),
        (32.0, 40.0),
        (16.0, 60.0),
    ] {
        let plant = SinePlant {
            source: PlatformSource::Builtin,
            motion: SineMotion {
                y: (1e-3, f),
                z: (1e-3, f),
            },
            overrides: vec![("x_cam".into(), 0.0)],
            t_end: 7.0,
        };
        let mut model = plant.open().unwrap();
        let m = platform::param(model.as_ref(), names::PAYLOAD_MASS).unwrap();
        let opts = plant.options(0.0, plant.t_end, 1e-3);
        let traj =
            platform::run_scheduled(model.as_mut(), &opts, Damping::both(c), &[], |_, _| None)
                .unwrap();
        let w = 2.0 * PI * f;
        for axis in 0..2 {
            let k = platform::param(model.as_ref(), names::STIFFNESS[axis]).unwrap();
            let mount = traj.series(names::MOUNT[axis]).unwrap();
            let camera = traj.series(names::CAMERA[axis]).unwrap();
            let (ratio, lag) = lock_in(&traj.t, &mount, &camera, w, 6.0);
            let (nr, ni) = (k, c * w);
            let (dr, di) = (k - m * w * w, c * w);
            let exact_ratio = nr.hypot(ni) / dr.hypot(di);
            let exact_lag = (di.atan2(dr) - ni.atan2(nr)).rem_euclid(2.0 * PI);
            assert!(
                (ratio / exact_ratio - 1.0).abs() < 1e-6,
                "C = {c}, f = {f}, axis {axis}: |T| = {ratio}, closed form {exact_ratio}"
            );
            assert!(
                (lag - exact_lag).abs() < 1e-6,
                "C = {c}, f = {f}, axis {axis}: phase lag {lag}, closed form {exact_lag}"
            );
        }
    }
}

#[test]
fn the_damper_and_servo_work_equals_the_energy_lost() {
    // Mount still, every degree of freedom displaced and moving, the camera nose-heavy (the
    // servos carry a gravity moment): E = ½ uᵀ M u + V must fall by exactly the work of the
    // dampers, ∫ (C_y v_y² + C_z v_z² + c_pan w_pan² + c_tilt w_tilt²) dt.
    let plant = SinePlant {
        source: PlatformSource::Builtin,
        motion: SineMotion::default(),
        overrides: vec![
            ("s_y".into(), 4e-3),
            ("s_z".into(), -3e-3),
            ("psi_c".into(), 0.05),
            ("theta_c".into(), -0.04),
            ("w_pan".into(), 0.3),
            ("w_tilt".into(), -0.2),
        ],
        t_end: 1.0,
    };
    let mut model = plant.open().unwrap();
    // The motion's apply() set the stroke rates to -A w = 0; give them a value now.
    platform::set(model.as_mut(), "v_sy", 0.05).unwrap();
    platform::set(model.as_mut(), "v_sz", -0.02).unwrap();
    let dt = 1e-4;
    let c = 3.0;
    let traj = platform::run_scheduled(
        model.as_mut(),
        &plant.options(0.0, 1.0, dt),
        Damping::both(c),
        &[],
        |_, _| None,
    )
    .unwrap();
    let n = model.n_speeds();
    let pe = traj.column("energy_potential").unwrap();
    let c_pan = platform::param(model.as_ref(), "c_pan").unwrap();
    let c_tilt = platform::param(model.as_ref(), "c_tilt").unwrap();
    let dampers = [c, c, c_pan, c_tilt];
    let mut energy = Vec::new();
    let mut power = Vec::new();
    let (mut qdot, mut mass, mut forcing) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n]);
    for (t, row) in traj.t.iter().zip(&traj.rows) {
        model
            .terms(*t, &row[..2 * n], &mut qdot, &mut mass, &mut forcing)
            .unwrap();
        let u = &row[n..2 * n];
        let mut ke = 0.0;
        for i in 0..n {
            for j in 0..n {
                ke += 0.5 * u[i] * mass[i * n + j] * u[j];
            }
        }
        energy.push(ke + row[pe]);
        power.push((0..n).map(|i| dampers[i] * u[i] * u[i]).sum::<f64>());
    }
    // Simpson's rule over the 10,000 intervals.
    let mut work = 0.0;
    for k in (0..power.len() - 2).step_by(2) {
        work += dt / 3.0 * (power[k] + 4.0 * power[k + 1] + power[k + 2]);
    }
    let lost = energy[0] - energy[energy.len() - 1];
    assert!(lost > 0.0);
    assert!(
        (work - lost).abs() < 1e-6 * lost,
        "damper work {work} J, energy lost {lost} J"
    );
}

fn tiny_table() -> TableSettings {
    TableSettings {
        f_min_hz: 2.0,
        f_max_hz: 14.0,
        f_step_hz: 4.0,
        duration_s: 0.5,
        n_candidates: 5,
        refine_iterations: 3,
        ..TableSettings::default()
    }
}

#[test]
fn shards_merged_and_thread_counts_change_no_byte() {
    let job = |shard: Option<Shard>, threads: usize| TableJob {
        source: PlatformSource::Builtin,
        settings: tiny_table(),
        shard,
        threads,
        progress: false,
    };
    let whole = table::compute(&job(None, 1)).unwrap();
    let two = table::compute(&job(None, 2)).unwrap();
    assert_eq!(whole.to_json(), two.to_json());
    let parts: Vec<(String, table::Table)> = (1..=3)
        .map(|k| {
            let shard = Shard { index: k, count: 3 };
            (
                format!("part{k}"),
                table::compute(&job(Some(shard), 2)).unwrap(),
            )
        })
        .collect();
    let merged = table::merge(&parts).unwrap();
    assert_eq!(merged.to_json(), whole.to_json());
    // A part missing, or given twice, is refused by name.
    let err = table::merge(&parts[..2]).unwrap_err().to_string();
    assert!(err.contains("no value"), "{err}");
    let twice = vec![parts[0].clone(), parts[0].clone()];
    assert!(
        table::merge(&twice)
            .unwrap_err()
            .to_string()
            .contains("part1")
    );
    // A table read back is validated: a cut row, a reversed grid or no candidates are refused.
    let text = whole.to_json();
    assert_eq!(
        table::Table::from_json(&text, "t.json").unwrap().to_json(),
        text
    );
    let mut cut = whole.clone();
    cut.best_c[1].pop();
    assert!(
        table::Table::from_json(&cut.to_json(), "t.json")
            .unwrap_err()
            .to_string()
            .contains("best_c")
    );
    let mut reversed = whole.clone();
    reversed.f_y_hz.reverse();
    assert!(table::Table::from_json(&reversed.to_json(), "t.json").is_err());
    let mut none = whole.clone();
    none.c_candidates.clear();
    assert!(
        table::Table::from_json(&none.to_json(), "t.json")
            .unwrap_err()
            .to_string()
            .contains("candidates")
    );
    // Settings that would overflow the grid are refused by name.
    for step in [1e-300, 1e-9] {
        let s = TableSettings {
            f_step_hz: step,
            ..TableSettings::default()
        };
        assert!(
            s.validate().unwrap_err().to_string().contains("--f-step"),
            "{step}"
        );
    }
    // Every best damping is within the range, and a candidate or between candidates.
    for row in whole.complete_best_c().unwrap() {
        for c in row {
            assert!((0.5..=32.0).contains(&c), "{c}");
        }
    }
}

#[test]
fn shard_specs_parse_and_cover_every_cell_once() {
    assert_eq!(
        "3/8".parse::<Shard>().unwrap(),
        Shard { index: 3, count: 8 }
    );
    for bad in ["0/3", "4/3", "3", "a/b", "1/0"] {
        assert!(bad.parse::<Shard>().is_err(), "{bad}");
    }
    let huge = Shard {
        index: usize::MAX,
        count: usize::MAX,
    };
    assert_eq!(huge.cells(900), 899..900);
    let mut seen = vec![0; 900];
    for k in 1..=7 {
        for c in (Shard { index: k, count: 7 }).cells(900) {
            seen[c] += 1;
        }
    }
    assert!(seen.iter().all(|&n| n == 1));
}

#[test]
fn the_schedule_switches_every_half_second_within_the_range() {
    let plant = SinePlant {
        source: PlatformSource::Builtin,
        motion: SineMotion {
            y: (1e-3, 12.0),
            z: (1e-3, 28.0),
        },
        overrides: Vec::new(),
        t_end: 2.2,
    };
    let settings = LoopSettings::new(TableSettings::default().candidates());
    // A controller that asks for more than the damper can give: the loop must clip it.
    let wild = |fy: f64, fz: f64| 10.0 * (fy + fz);
    let run = closed_loop::scheduled(&plant, &settings, Strategy::Anfis, &wild).unwrap();
    let times: Vec<f64> = run.schedule.iter().map(|d| d.t_s).collect();
    assert_eq!(times, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
    assert_eq!(run.schedule[0].c, settings.c_nominal);
    for d in &run.schedule[1..] {
        assert!((d.f_y_hz.unwrap() - 12.0).abs() < 0.1, "{d:?}");
        assert!((d.f_z_hz.unwrap() - 28.0).abs() < 0.1, "{d:?}");
        assert_eq!(d.c, 32.0);
    }
    // The damping in force follows the schedule: the damper force over the stroke rate.
    let force = run.trajectory.column(names::DAMPER_FORCE[1]).unwrap();
    let rate = run.trajectory.column(names::STROKE_RATE[1]).unwrap();
    for (t, row) in run.trajectory.t.iter().zip(&run.trajectory.rows) {
        let on_switch = (2.0 * t - (2.0 * t).round()).abs() < 1e-6;
        if row[rate].abs() > 1e-6 && !on_switch {
            let expected = if *t < 0.5 { settings.c_nominal } else { 32.0 };
            assert!((row[force] / row[rate] - expected).abs() < 1e-9, "t = {t}");
        }
    }
}

#[test]
fn the_oracle_is_no_worse_than_any_candidate_from_its_own_states() {
    let plant = SinePlant {
        source: PlatformSource::Builtin,
        motion: SineMotion {
            y: (1e-3, 6.0),
            z: (1e-3, 30.0),
        },
        overrides: Vec::new(),
        t_end: 1.5,
    };
    let mut settings = LoopSettings::new(vec![0.5, 2.0, 4.0, 16.0]);
    settings.passive_refine = 0;
    let found = oracle(&plant, &settings).unwrap();
    assert_eq!(found.searches.len(), 3);
    for (w, s) in found.searches.iter().enumerate() {
        let best = s.criteria_m.iter().cloned().fold(f64::INFINITY, f64::min);
        assert_eq!(s.criteria_m[s.chosen], best);
        // The run's own window figure is the chosen candidate's.
        let own = found.run.metrics.window_criterion_m[w];
        assert!(
            (own / best - 1.0).abs() < 1e-12,
            "window {w}: {own} vs {best}"
        );
    }
    // In the first window every strategy starts from the same state: the passive damper
    // at a candidate value cannot beat the oracle there.
    for &c in &settings.c_candidates {
        let run = closed_loop::passive(&plant, &settings, Strategy::PassiveNominal, c).unwrap();
        assert!(
            run.metrics.window_criterion_m[0]
                >= found.run.metrics.window_criterion_m[0] * (1.0 - 1e-12)
        );
    }
}

#[test]
fn skyhook_switches_between_the_range_limits() {
    let plant = SinePlant {
        source: PlatformSource::Builtin,
        motion: SineMotion {
            y: (1e-3, 3.0),
            z: (1e-3, 5.0),
        },
        overrides: Vec::new(),
        t_end: 0.3,
    };
    let settings = LoopSettings::new(TableSettings::default().candidates());
    let run = closed_loop::skyhook(&plant, &settings).unwrap();
    let force = run.trajectory.column(names::DAMPER_FORCE[1]).unwrap();
    let rate = run.trajectory.column(names::STROKE_RATE[1]).unwrap();
    let mut seen = [false; 2];
    for row in &run.trajectory.rows[1..] {
        if row[rate].abs() > 1e-5 {
            let c = row[force] / row[rate];
            if (c - 0.5).abs() < 1e-9 {
                seen[0] = true;
            } else if (c - 32.0).abs() < 1e-9 {
                seen[1] = true;
            } else {
                panic!("damping {c} is neither limit");
            }
        }
    }
    assert_eq!(seen, [true, true]);
}

/// A table whose best damping is `f(f_y, f_z)` on the default grid.
fn synthetic_table(f: impl Fn(f64, f64) -> f64) -> table::Table {
    let settings = TableSettings::default();
    let freqs = settings.frequencies();
    let grid = |g: &dyn Fn(f64, f64) -> f64| -> Vec<Vec<Option<f64>>> {
        freqs
            .iter()
            .map(|&fy| freqs.iter().map(|&fz| Some(g(fy, fz))).collect())
            .collect()
    };
    table::Table {
        f_y_hz: freqs.clone(),
        f_z_hz: freqs.clone(),
        c_candidates: settings.candidates(),
        best_c: grid(&f),
        criterion: grid(&|_, _| 1e-3),
        rms_acceleration: grid(&|_, _| 1.0),
        los_jitter_rad: grid(&|_, _| 1e-4),
        criterion_definition: table::criterion_text(&settings),
        provenance: table::Provenance {
            model: "synthetic".into(),
            model_hash: "0".into(),
            settings,
        },
        shard: None,
    }
}

#[test]
fn a_first_order_anfis_learns_a_plane_exactly_and_lookup_a_bilinear_surface() {
    use super::learn::{FitSettings, Target, fit, table_lookup};
    // First-order consequents (the paper's 8a-8c) hold a plane in every rule: training must
    // find it to round-off, on the training and the checking cells alike.
    let plane = synthetic_table(|fy, fz| 2.0 + 0.3 * fy + 0.1 * fz);
    let learned = fit(
        &plane,
        &FitSettings {
            epochs: 5,
            ..FitSettings::default()
        },
    )
    .unwrap();
    let paper = &learned.reports[0];
    assert_eq!(
        (paper.name.as_str(), paper.mfs_per_input, paper.rules),
        ("anfis_3x3", 3, 9)
    );
    assert_eq!(paper.order, "first");
    assert_eq!(paper.target, Target::Damping);
    assert_eq!((paper.n_train, paper.n_check), (720, 180));
    assert!(
        paper.train_rmse < 1e-8 && paper.check_rmse < 1e-8,
        "{paper:?}"
    );
    assert_eq!(learned.anfis.consequent_width(), 3);
    // Neighbour lookup of a plane is exact inside the grid (the mean of opposite
    // neighbours), so only edge cells with a one-sided neighbour can miss.
    let lookup = learned
        .reports
        .iter()
        .find(|r| r.name == "table_neighbours")
        .unwrap();
    assert_eq!(lookup.train_rmse, 0.0);
    assert!(lookup.check_rmse < 1.0, "{lookup:?}");
    // Bilinear lookup reproduces a bilinear surface between grid points and clamps outside.
    let bilinear = |fy: f64, fz: f64| 1.0 + 0.2 * fy + 0.05 * fz + 0.01 * fy * fz;
    let surface = synthetic_table(bilinear);
    let best = surface.complete_best_c().unwrap();
    for &(fy, fz) in &[(3.3, 17.9), (2.0, 60.0), (41.0, 5.5)] {
        let v = table_lookup(&surface, &best, fy, fz);
        assert!((v - bilinear(fy, fz)).abs() < 1e-12, "{fy}, {fz}: {v}");
    }
    assert!((table_lookup(&surface, &best, 70.0, 1.0) - bilinear(60.0, 2.0)).abs() < 1e-12);
}

#[test]
fn a_short_study_writes_every_promised_figure() {
    use super::{IsolationConfig, TableSource, run_study, write_outputs};
    use crate::plot::ImageFormat;
    let helicopter =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/calibre3.mdl");
    let mut config = IsolationConfig::new(helicopter);
    config.table = TableSource::Compute(TableSettings {
        f_step_hz: 29.0,
        duration_s: 0.5,
        n_candidates: 4,
        refine_iterations: 0,
        ..TableSettings::default()
    });
    config.t_end = 1.2;
    config.progress = false;
    config.fit.epochs = 3;
    let study = run_study(&config).unwrap();
    let dir = tempfile::tempdir().unwrap();
    write_outputs(&study, dir.path(), ImageFormat::Svg).unwrap();
    // What was written is what the command line checks before the work.
    let mut written: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    written.sort();
    let mut listed = super::output_files(dir.path(), ImageFormat::Svg)
        .names()
        .to_vec();
    listed.sort();
    assert_eq!(written, listed);
    for f in [
        "report.md",
        "summary.json",
        "table.json",
        "paper_free.csv",
        "speed_step.csv",
    ] {
        assert!(dir.path().join(f).is_file(), "{f} missing");
    }
    let pngs = tempfile::tempdir().unwrap();
    write_outputs(&study, pngs.path(), ImageFormat::Png).unwrap();
    for stem in [
        "table_best_c",
        "fig9_camera_z_rigid",
        "fig10_dominant_frequency",
        "fig11_anfis_vs_passive",
        "transmissibility",
    ] {
        let svg = std::fs::read_to_string(dir.path().join(format!("{stem}.svg")));
        assert!(svg.unwrap().starts_with("<svg"), "{stem}.svg");
        let png = std::fs::read(pngs.path().join(format!("{stem}.png"))).unwrap();
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "{stem}.png");
        assert!(!pngs.path().join(format!("{stem}.svg")).exists());
    }
    // The report shows the pictures it was written with.
    let report = std::fs::read_to_string(pngs.path().join("report.md")).unwrap();
    assert!(report.contains("table_best_c.png") && !report.contains(".svg"));
    let text = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
    let s: serde_json::Value = serde_json::from_str(&text).unwrap();
    for key in [
        "mfs_per_input",
        "rules",
        "train_rmse",
        "check_rmse",
        "n_train",
        "n_check",
    ] {
        assert!(s["anfis"][key].is_number(), "anfis.{key}");
    }
    assert_eq!(s["anfis"]["rules"], 9);
    for name in [
        "paper_free",
        "realistic",
        "two_tone",
        "paper_coupled",
        "speed_step",
    ] {
        let sc = &s["scenarios"][name];
        let schedule = sc["schedule"]
            .as_array()
            .unwrap_or_else(|| panic!("{name}"));
        assert_eq!(schedule.len(), 3, "{name}: decisions at 0, 0.5 and 1 s");
        for d in schedule {
            let c = d["c"].as_f64().unwrap();
            assert!((0.5..=32.0).contains(&c) && d["t_s"].is_number());
        }
        assert!(schedule[1]["f_y_hz"].is_number() && schedule[1]["f_z_hz"].is_number());
        let coupled = name == "paper_coupled" || name == "speed_step";
        let places = sc["ranking"]["places"].as_array().unwrap();
        let expected = Strategy::ALL.len() - usize::from(coupled);
        assert_eq!(places.len(), expected, "{name}: every strategy ranked");
        assert!(!sc["passive_sweep"].as_array().unwrap().is_empty());
        for strategy in Strategy::ALL {
            if coupled && strategy == Strategy::AnfisLookAhead {
                assert!(
                    sc["strategies"][strategy.name()].is_null(),
                    "{name}: no look-ahead"
                );
                continue;
            }
            let criterion = sc["strategies"][strategy.name()]["criterion_m"].as_f64();
            assert!(
                criterion.is_some_and(|c| c.is_finite() && c >= 0.0),
                "{name}"
            );
            for axis in ["camera_y", "camera_z"] {
                let m = &sc["strategies"][strategy.name()][axis];
                for key in [
                    "std_m",
                    "peak_m",
                    "std_0_0p5_m",
                    "std_0_1_m",
                    "std_steady_m",
                ] {
                    let v = m[key]
                        .as_f64()
                        .unwrap_or_else(|| panic!("{name}.{}.{axis}.{key}", strategy.name()));
                    assert!(v.is_finite() && v >= 0.0);
                }
            }
        }
    }
}

#[test]
fn the_coupled_model_keeps_the_values_of_the_two_it_joins() {
    // models/calibre3_camera.mdl copies the helicopter and the platform: every parameter
    // and input they share must have the same value (gravity is off in the coupled model,
    // so `g` is the one the platform alone has and the coupled one does not).
    let model = |text: &str, name: &str| modeldsl::compile(text, name).unwrap();
    let coupled = model(
        &super::plants::coupled_text().unwrap(),
        "calibre3_camera.mdl",
    );
    let heli_text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/calibre3.mdl"),
    )
    .unwrap();
    let heli = model(&heli_text, "calibre3.mdl");
    let platform = model(
        &super::platform::model_text().unwrap(),
        "vision_platform.mdl",
    );
    let mut shared = 0;
    for part in [&heli, &platform] {
        for p in &part.params {
            if let Some(q) = coupled.params.iter().find(|q| q.name == p.name) {
                assert_eq!(p.value, q.value, "parameter {}", p.name);
                shared += 1;
            } else {
                assert!(
                    ["g", "A_y", "A_z", "w_y", "w_z"].contains(&p.name.as_str()),
                    "{} missing",
                    p.name
                );
            }
        }
        for i in part.inputs.iter().filter(|i| i.signal.is_none()) {
            let j = coupled.inputs.iter().find(|j| j.name == i.name).unwrap();
            assert_eq!(i.value, j.value, "input {}", i.name);
        }
    }
    assert!(shared > 60, "{shared}");
}

#[test]
fn skyhook_follows_the_karnopp_sign_rule() {
    // The damping in force between two switches is chosen from the state at the first:
    // C_max where the base's absolute velocity and the stroke rate have the same sign.
    let plant = SinePlant {
        source: PlatformSource::Builtin,
        motion: SineMotion {
            y: (1e-3, 7.0),
            z: (1e-3, 11.0),
        },
        overrides: Vec::new(),
        t_end: 0.4,
    };
    let settings = LoopSettings::new(TableSettings::default().candidates());
    let run = closed_loop::skyhook(&plant, &settings).unwrap();
    let traj = &run.trajectory;
    let mut checked = 0;
    for axis in 0..2 {
        let force = traj.column(names::DAMPER_FORCE[axis]).unwrap();
        let rate = traj.column(names::STROKE_RATE[axis]).unwrap();
        let v_abs = traj.column(names::BASE_VELOCITY[axis]).unwrap();
        for k in 1..traj.rows.len() - 1 {
            let (prev, row) = (&traj.rows[k], &traj.rows[k + 1]);
            if row[rate].abs() < 1e-6 {
                continue;
            }
            let expected = if prev[v_abs] * prev[rate] > 0.0 {
                32.0
            } else {
                0.5
            };
            assert!(
                (row[force] / row[rate] - expected).abs() < 1e-9,
                "axis {axis}, t = {}",
                traj.t[k + 1]
            );
            checked += 1;
        }
    }
    assert!(checked > 600, "{checked}");
}

#[test]
fn the_mount_motion_scales_with_the_imbalance_and_paper_free_stays_below_its_attitude_limit() {
    // Hovering, the 1P force that drives the fuselage from rest is m Omega^2 r of the
    // blades' mass difference, and at these amplitudes the response is linear: halving the
    // realistic scenario's imbalance halves its lateral mount motion. The `paper_free`
    // scenario's imbalance is the largest found to keep pitch and roll below 5 degrees,
    // and a `--set` reaches the coupled model too, before the scenario's own Mb2.
    let helicopter =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/calibre3.mdl");
    let mut config = super::IsolationConfig::new(helicopter);
    config.t_end = 1.0;
    config.sets = vec![("c_lag".into(), 0.6)];
    let lateral_rms = |config: &super::IsolationConfig, name: &str| {
        let scenarios = super::build_scenarios(config).unwrap();
        let sc = scenarios.iter().find(|s| s.name == name).unwrap();
        let super::Drive::Recorded(m) = &sc.drive else {
            panic!("{name} is one-way")
        };
        let y = super::metrics::detrend(&m.t, &m.y);
        let rms = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
        (rms, m.max_attitude_rad, scenarios)
    };
    let (base, _, scenarios) = lateral_rms(&config, "realistic");
    config.realistic_imbalance_kg /= 2.0;
    let (half, _, _) = lateral_rms(&config, "realistic");
    let ratio = half / base;
    assert!((0.48..0.52).contains(&ratio), "{half} / {base} = {ratio}");
    let free = scenarios.iter().find(|s| s.name == "paper_free").unwrap();
    let super::Drive::Recorded(m) = &free.drive else {
        panic!("paper_free is one-way")
    };
    let attitude = m.max_attitude_rad.unwrap().to_degrees();
    assert!((3.0..5.0).contains(&attitude), "{attitude} degrees");
    let coupled = scenarios
        .iter()
        .find(|s| s.name == "paper_coupled")
        .unwrap();
    let super::Drive::Coupled(plant) = &coupled.drive else {
        panic!("paper_coupled is coupled")
    };
    assert_eq!(plant.overrides[0], ("c_lag".to_string(), 0.6));
    assert!(plant.overrides.iter().any(|(n, _)| n == "Mb2"));
}
