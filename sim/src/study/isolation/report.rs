//! `report.md` of the isolation study: every number is computed by the run that writes it.

use std::fmt::Write;

use super::closed_loop::Strategy;
use super::metrics::AxisMetrics;
use super::plots::Figure;
use super::{IsolationStudy, ScenarioResult};

/// The report text.
pub fn report(study: &IsolationStudy, figures: &[Figure]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Camera isolation study (paper §5–7)\n");
    let _ = writeln!(
        s,
        "Written by `kanesim study isolation`. Every number below is computed by the run that \
         wrote this file; `summary.json` holds them all, `table.json` the reference table, \
         `<scenario>.csv` the camera's motion under every strategy.\n"
    );
    platform_section(&mut s, study);
    table_section(&mut s, study);
    anfis_section(&mut s, study);
    for sc in &study.scenarios {
        scenario_section(&mut s, study, sc);
    }
    coupling_section(&mut s, study);
    super::paper_figures::paper_section(&mut s, study);
    let _ = writeln!(s, "## Figures\n");
    for f in figures {
        let _ = writeln!(s, "- [{}]({}): {}", f.file, f.file, f.caption);
    }
    let _ = writeln!(s);
    limits_section(&mut s);
    s
}

fn platform_section(s: &mut String, study: &IsolationStudy) {
    let p = &study.platform;
    let [fy, fz] = p.isolator_hz();
    let _ = writeln!(s, "## The platform\n");
    let _ = writeln!(
        s,
        "`{}`: the SPT 200 pan/tilt platform with its camera ({:.2} kg in all) on a two-axis \
         isolator, lateral (y) {} N/m and vertical (z) {} N/m: isolator frequencies {fy:.2} Hz \
         and {fz:.2} Hz. Axes are the fuselage's, z vertical (the paper calls the gravity axis \
         Y in §5 and Z in §7). The damping C acts on both axes (the clipped skyhook alone \
         switches them separately). The servos are position loops of {:.1} Hz bandwidth; the \
         camera's mass centre is {:.1} cm ahead of the tilt axis, so base accelerations turn \
         the line of sight.\n",
        p.file,
        p.payload_kg,
        p.stiffness[0],
        p.stiffness[1],
        p.servo_hz,
        p.x_cam_m * 100.0
    );
}

fn table_section(s: &mut String, study: &IsolationStudy) {
    let t = &study.table;
    let st = &t.provenance.settings;
    let _ = writeln!(s, "## The reference table (§6)\n");
    let run = match st.response {
        super::table::CellRun::Steady => format!(
            "computes the platform's steady periodic response (shooting on the period map, \
             checked to repeat within {} of each state's range)",
            super::steady::REPEAT_TOLERANCE
        ),
        super::table::CellRun::FromRest => format!(
            "simulates the platform from rest (the payload still in space when the mount starts \
             moving) for {} s",
            st.duration_s
        ),
    };
    let _ = writeln!(
        s,
        "{} cells: f_y and f_z from {} to {} Hz in {} Hz steps. Each cell {run} under mount motion \
         of {} mm per axis, for {} log-spaced C from {} to {} N s/m, then refines the best by {} \
         golden-section evaluations on ln C. Criterion: {}.\n",
        t.n_cells(),
        st.f_min_hz,
        st.f_max_hz,
        st.f_step_hz,
        st.amplitude_m[0] * 1e3,
        st.n_candidates,
        st.c_range[0],
        st.c_range[1],
        st.refine_iterations,
        t.criterion_definition
    );
    let Ok(best) = t.complete_best_c() else {
        return;
    };
    let pick: Vec<usize> = [2.0, 4.0, 6.0, 8.0, 12.0, 20.0, 30.0, 40.0, 60.0]
        .iter()
        .filter_map(|f| t.f_y_hz.iter().position(|g| (g - f).abs() < 1e-9))
        .collect();
    let _ = write!(
        s,
        "Best C (N s/m) at a few cells, rows f_y, columns f_z (Hz):\n\n| f_y \\ f_z |"
    );
    for &j in &pick {
        let _ = write!(s, " {} |", t.f_z_hz[j]);
    }
    let _ = write!(s, "\n|---|");
    for _ in &pick {
        let _ = write!(s, "---|");
    }
    let _ = writeln!(s);
    for &i in &pick {
        let _ = write!(s, "| {} |", t.f_y_hz[i]);
        for &j in &pick {
            let _ = write!(s, " {:.2} |", best[i][j]);
        }
        let _ = writeln!(s);
    }
    high_frequency_cells(s, study, &best);
    if let Some(r) = &study.from_rest_cell {
        let _ = writeln!(
            s,
            "From rest instead ({} s runs, the start-up transient of the isolator's own modes \
             included), the cell ({}, {}) Hz would take C = {:.2} N s/m against the steady {:.2}; \
             in steady state that damping gives {:.2}× the steady best criterion. In the loop the \
             isolator never restarts from rest, so the table is the steady one.\n",
            study.table.provenance.settings.duration_s,
            r.f_y_hz,
            r.f_z_hz,
            r.rest_best_c,
            r.steady_best_c,
            r.steady_ratio_at_rest_c
        );
    }
}

/// What the table says of the cells well above both isolator frequencies (three times
/// the higher): how many take the smallest damping, and the largest best C among them.
fn high_frequency_cells(s: &mut String, study: &IsolationStudy, best: &[Vec<f64>]) {
    let t = &study.table;
    let above = 3.0 * study.platform.isolator_hz().into_iter().fold(0.0, f64::max);
    let c_min = t.c_candidates.first().copied().unwrap_or(f64::NAN);
    let mut n = 0;
    let mut at_min = 0;
    let mut largest = f64::NEG_INFINITY;
    for (i, fy) in t.f_y_hz.iter().enumerate() {
        for (j, fz) in t.f_z_hz.iter().enumerate() {
            if *fy >= above && *fz >= above {
                n += 1;
                at_min += usize::from(best[i][j] <= c_min * 1.01);
                largest = largest.max(best[i][j]);
            }
        }
    }
    if n > 0 {
        let _ = writeln!(
            s,
            "\nOf the {n} cells with both frequencies at least {above:.1} Hz (three times the \
             higher isolator frequency), {at_min} take the smallest damping, {c_min} N s/m; the \
             largest best C among them is {largest:.3} N s/m. Above resonance the \
             transmissibility grows with C, and in steady state there is no transient to damp.\n"
        );
    }
}

fn anfis_section(s: &mut String, study: &IsolationStudy) {
    let _ = writeln!(s, "## Learning the table: ANFIS and the alternatives\n");
    let f = &study.config.fit;
    let _ = writeln!(
        s,
        "Seeded split (seed {}): {:.0} % of the cells train, the rest check; {} epochs of Jang's \
         hybrid rule, the system of least checking error kept (as MATLAB's `anfis` does with \
         checking data: the checking cells choose the epoch, so their error is not a fully \
         held-out figure; neighbour lookup does not use them at all). The paper's system: 2 inputs, 3 \
         generalised-bell membership functions each, first-order consequents \
         z = p f_y + q f_z + r (its equations 8a–8c, which list three rules; the full grid of \
         3 × 3 membership functions, used here, has nine). Errors are in N s/m on C itself.\n",
        f.seed,
        f.train_fraction * 100.0,
        f.epochs
    );
    let _ = writeln!(
        s,
        "| predictor | MFs/input | rules | learns | train RMSE | check RMSE |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    for r in &study.learned.reports {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:?} | {:.4} | {:.4} |",
            r.name, r.mfs_per_input, r.rules, r.target, r.train_rmse, r.check_rmse
        );
    }
    let _ = writeln!(
        s,
        "\n`table_neighbours` predicts each checking cell from its training neighbours only (the \
         fair test of plain lookup); in the closed loop the `table` strategy interpolates the \
         whole table bilinearly.\n"
    );
}

fn axis_cells(m: &AxisMetrics) -> String {
    format!(
        "{:.3} | {:.3} | {:.3} | {:.3} | {:.3}",
        m.std_0_0p5_m * 1e3,
        m.std_0_1_m * 1e3,
        m.std_steady_m * 1e3,
        m.peak_0_0p5_m * 1e3,
        m.peak_steady_m * 1e3
    )
}

fn scenario_section(s: &mut String, study: &IsolationStudy, sc: &ScenarioResult) {
    let _ = writeln!(s, "## Scenario `{}`\n", sc.scenario.name);
    let mount = &sc.mount;
    let _ = writeln!(
        s,
        "{}. Mount motion: std y {:.3} mm, z {:.3} mm; peak y {:.3} mm, z {:.3} mm over {} s.\n",
        sc.scenario.title,
        super::metrics::std_about_trend(&mount.t, &mount.y) * 1e3,
        super::metrics::std_about_trend(&mount.t, &mount.z) * 1e3,
        super::metrics::peak(&mount.y) * 1e3,
        super::metrics::peak(&mount.z) * 1e3,
        mount.duration()
    );
    let _ = writeln!(
        s,
        "Camera z (mm): std 0–0.5 s | std 0–1 s | std 1 s–end | peak 0–0.5 s | peak 1 s–end; then \
         camera y std 1 s–end, line-of-sight jitter and blur (px, {:.0} px over {}°, {} ms \
         exposure), isolator stroke and damper force peaks (vertical).\n",
        study.loop_settings.camera.pixels,
        study.loop_settings.camera.fov_deg,
        study.loop_settings.camera.exposure_s * 1e3
    );
    let _ = writeln!(
        s,
        "| strategy | C | z std 0–0.5 | z std 0–1 | z std 1–end | z peak 0–0.5 | z peak 1–end | y std 1–end | LOS jitter px | blur rms px | stroke z mm | force z N |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for run in &sc.runs {
        let m = &run.metrics;
        let c = match (run.strategy, run.fixed_c) {
            (Strategy::Rigid, _) => "rigid".to_string(),
            (_, Some(c)) => format!("{c:.2}"),
            (Strategy::Skyhook, None) => "0.5/32".into(),
            _ => "scheduled".into(),
        };
        let _ = writeln!(
            s,
            "| {} | {c} | {} | {:.3} | {:.3} | {:.3} | {:.2} | {:.2} |",
            run.strategy.name(),
            axis_cells(&m.camera_z),
            m.camera_y.std_steady_m * 1e3,
            m.los.jitter_px,
            m.los.blur_rms_px,
            m.stroke_peak_m[1] * 1e3,
            m.damper_force_peak_n[1]
        );
    }
    if let Some(anfis) = sc.run(Strategy::Anfis) {
        let _ = write!(s, "\nANFIS schedule (t s: f_y, f_z Hz → C N s/m): ");
        let parts: Vec<String> = anfis
            .schedule
            .iter()
            .map(|d| match (d.f_y_hz, d.f_z_hz) {
                (Some(a), Some(b)) => format!("{:.1}: {a:.2}, {b:.2} → {:.2}", d.t_s, d.c),
                _ => format!("{:.1}: nominal {:.2}", d.t_s, d.c),
            })
            .collect();
        let _ = writeln!(s, "{}.", parts.join("; "));
    }
    oracle_comparison(s, sc);
    if let Some(r) = super::ranking::rank(
        sc,
        2.0 * study.platform.isolator_hz().into_iter().fold(0.0, f64::max),
    ) {
        let _ = writeln!(s, "\n{}", super::ranking::describe(&r));
    }
    let _ = writeln!(s);
}

fn oracle_comparison(s: &mut String, sc: &ScenarioResult) {
    let Some(oracle) = sc.run(Strategy::Oracle) else {
        return;
    };
    let windows = oracle.metrics.window_criterion_m.len();
    let mut beaten = Vec::new();
    for run in &sc.runs {
        let n = run
            .metrics
            .window_criterion_m
            .iter()
            .zip(&oracle.metrics.window_criterion_m)
            .filter(|(a, o)| *a < *o)
            .count();
        if n > 0 {
            beaten.push(format!("{} in {n}", run.strategy.name()));
        }
    }
    let _ = writeln!(
        s,
        "\nThe oracle chooses per window from the state it has reached; other strategies arrive \
         at each window in other states, so only the first window compares like with like. Of \
         the {windows} windows, other strategies had a smaller window criterion than the oracle: {}.",
        if beaten.is_empty() {
            "none".to_string()
        } else {
            beaten.join(", ")
        }
    );
}

/// One-way (recorded motion) against coupled (the platform riding on the helicopter).
fn coupling_section(s: &mut String, study: &IsolationStudy) {
    let (Some(one), Some(two)) = (
        study.scenario("paper_free"),
        study.scenario("paper_coupled"),
    ) else {
        return;
    };
    let _ = writeln!(
        s,
        "## One-way against coupled (`paper` against `paper_coupled`)\n"
    );
    let m = |sc: &ScenarioResult| {
        (
            super::metrics::std_about_trend(&sc.mount.t, &sc.mount.y) * 1e3,
            super::metrics::std_about_trend(&sc.mount.t, &sc.mount.z) * 1e3,
        )
    };
    let (a, b) = (m(one), m(two));
    let _ = writeln!(
        s,
        "The 0.40 kg platform reacts on the 3 kg helicopter: the mount's motion (about its \
         trend) has std y {:.3} mm, z {:.3} mm recorded without the platform, and {:.3} mm, \
         {:.3} mm with it riding on the fuselage (under the nominal passive damper). Camera \
         std from 1 s on (mm):\n",
        a.0, a.1, b.0, b.1
    );
    let _ = writeln!(
        s,
        "| strategy | y one-way | y coupled | z one-way | z coupled |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for strategy in Strategy::ALL {
        if let (Some(r1), Some(r2)) = (one.run(strategy), two.run(strategy)) {
            let _ = writeln!(
                s,
                "| {} | {:.3} | {:.3} | {:.3} | {:.3} |",
                strategy.name(),
                r1.metrics.camera_y.std_steady_m * 1e3,
                r2.metrics.camera_y.std_steady_m * 1e3,
                r1.metrics.camera_z.std_steady_m * 1e3,
                r2.metrics.camera_z.std_steady_m * 1e3
            );
        }
    }
    let _ = writeln!(s);
}

fn limits_section(s: &mut String) {
    let _ = writeln!(s, "## What this model leaves out\n");
    let _ = writeln!(
        s,
        "- One-way scenarios: the recorded fuselage motion (the camera point's translation and \
         the fuselage's attitude) drives the platform, which does not act back on the \
         helicopter; the coupled scenarios have the reaction too. Both have gravity off, as in \
         the hovering helicopter runs; the synthetic drive keeps it.\n\
         - The servos are linear position loops (spring-damper at the loop bandwidth), no \
         saturation or backlash; the damper is ideal (its C changes instantly and is exact).\n\
         - The paper gives no platform masses, isolator stiffness or damping range: the values \
         are documented estimates (models/vision_platform.mdl), and the table depends on them."
    );
}
