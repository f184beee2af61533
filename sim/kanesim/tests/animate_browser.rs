//! `kanesim animate`'s page as a user sees it: a real headless Chromium (Debian's, driven
//! through chromedriver by Selenium, `tests/browser/view_check.py`) opens `view.html` from
//! a file with no network, and
//!
//! - the console stays empty (no error, no warning) — while a malformed page address does
//!   warn there, so the capture is not blind;
//! - two screenshots at different times (`#t=…&paused`) differ, in enough pixels, and
//!   only in the region where the moving body is: around where the page projects the
//!   closed-form place of the pendulum's bob at both times, which is itself a changed
//!   pixel;
//! - the same time shows the same pixels after a reload and after a change of fragment.
//!
//! The Calibre 3's blades are checked the same way at two rotor angles a quarter turn
//! apart. Under `CI=true` a missing browser fails the tests; elsewhere they are ignored
//! (the build script probes, see `kanesim-test-tools`).

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

use support::{kanesim_in, model, stderr, workspace};

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("animate_browser")
        .join(name);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// The Python with Selenium; a test that calls this is ignored when the build script
/// found no browser (outside CI); if it went missing since, the test fails saying so.
fn python() -> PathBuf {
    let root = workspace();
    if let Some(why) = kanesim_test_tools::missing(kanesim_test_tools::Tool::Chromium, &root) {
        panic!("the browser tests cannot run: {why}");
    }
    kanesim_test_tools::browser_python(&root)
}

/// Runs `kanesim` in `dir`, asserting success.
fn run(dir: &Path, args: &[&str]) {
    let o = kanesim_in(dir, args);
    assert!(o.status.success(), "kanesim {args:?}: {}", stderr(&o));
}

/// The row of the CSV at time `t` (exactly), by column name.
fn row_at(csv: &Path, t: f64) -> std::collections::HashMap<String, f64> {
    let text = std::fs::read_to_string(csv).expect("the CSV");
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    for line in lines {
        let values: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        if values[0] == t {
            return names.into_iter().zip(values).collect();
        }
    }
    panic!("no row at t = {t} in {}", csv.display());
}

/// What the browser saw (see `view_check.py`).
fn open_in_browser(
    dir: &Path,
    page: &Path,
    shots: serde_json::Value,
    margin: f64,
) -> serde_json::Value {
    let which = |p: &str| {
        let o = Command::new("sh")
            .args(["-c", &format!("command -v {p}")])
            .output()
            .unwrap();
        String::from_utf8_lossy(&o.stdout).trim().to_string()
    };
    let cfg = serde_json::json!({
        "page": page.canonicalize().unwrap(),
        "chromium": which("chromium"),
        "chromedriver": which("chromedriver"),
        "shots": shots,
        "margin": margin,
    });
    let cfg_path = dir.join("view_check.json");
    std::fs::write(&cfg_path, cfg.to_string()).unwrap();
    let script = workspace().join("sim/kanesim/tests/browser/view_check.py");
    let o = Command::new(python())
        .arg(&script)
        .arg(&cfg_path)
        .output()
        .expect("python runs");
    assert!(
        o.status.success(),
        "view_check.py failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).expect("the report is JSON")
}

/// No console entry at all on a good page; the malformed fragment's warning is seen.
fn assert_console_clean(report: &serde_json::Value) {
    let console = report["console"].as_array().unwrap();
    let bad: Vec<&serde_json::Value> = console
        .iter()
        .filter(|e| matches!(e["level"].as_str(), Some("SEVERE" | "WARNING")))
        .collect();
    assert!(bad.is_empty(), "console errors or warnings: {bad:?}");
    let warned = report["console_after_bad_fragment"].as_array().unwrap();
    assert!(
        warned.iter().any(|e| e["level"] == "WARNING"
            && e["message"]
                .as_str()
                .unwrap_or("")
                .contains("ignoring #bogus=1")),
        "the console capture saw no warning for a malformed fragment: {warned:?}"
    );
    assert_eq!(
        report["same_after_reload"], true,
        "a reload changed the picture"
    );
    assert_eq!(
        report["same_after_fragment_change"], true,
        "the picture depends on the way there"
    );
}

#[test]
#[cfg_attr(
    kanesim_missing_chromium,
    ignore = "needs chromium, chromedriver and Python with Selenium (.ci/run installs them)"
)]
fn pendulum_page_shows_the_bob_where_it_swings() {
    let python = python();
    assert!(python.exists());
    let dir = scratch("pendulum");
    let csv = dir.join("run.csv");
    let page = dir.join("view.html");
    run(
        &dir,
        &[
            "simulate",
            &model("pendulum.mdl"),
            "--t-end",
            "2.5",
            "--out",
            csv.to_str().unwrap(),
        ],
    );
    run(
        &dir,
        &[
            "animate",
            &model("pendulum.mdl"),
            csv.to_str().unwrap(),
            "--out",
            page.to_str().unwrap(),
        ],
    );
    // Half a period apart (2.006 s): the bob at +10 and about -10 degrees.
    let (t1, t2) = (0.0, 1.0);
    let bob = |t: f64| {
        let q = row_at(&csv, t)["theta"];
        vec![-q.sin(), 0.0, -q.cos()]
    };
    let shots = serde_json::json!([
        {"t": t1, "points": [[0.0, 0.0, 0.0], bob(t1)], "save": dir.join("t1.png")},
        {"t": t2, "points": [[0.0, 0.0, 0.0], bob(t2)], "save": dir.join("t2.png")},
    ]);
    let report = open_in_browser(&dir, &page, shots, 40.0);
    assert_console_clean(&report);
    let [w, h] = [0, 1].map(|i| report["canvas"][i].as_f64().unwrap());
    assert!(w >= 600.0 && h >= 300.0, "canvas {w} x {h}");
    // The bob is 0.35 m from one side to the other: far apart on the canvas.
    let p = &report["projected"];
    let (x1, x2) = (p[0][1][0].as_f64().unwrap(), p[1][1][0].as_f64().unwrap());
    assert!((x1 - x2).abs() > 50.0, "bob at x {x1} and {x2}");
    for shot in p.as_array().unwrap() {
        for q in shot.as_array().unwrap() {
            let (x, y) = (q[0].as_f64().unwrap(), q[1].as_f64().unwrap());
            assert!(
                (0.0..w).contains(&x) && (0.0..h).contains(&y),
                "{q} off the canvas"
            );
        }
    }
    let changed = report["changed"].as_u64().unwrap();
    assert!(changed > 500, "only {changed} pixels changed");
    assert_eq!(
        report["changed_outside_region"], 0,
        "pixels changed away from the pendulum: {report}"
    );
    // The bob's own pixel changes at both times (its box is drawn there at one time only).
    assert_eq!(report["point_changed"][0][1], true, "{report}");
    assert_eq!(report["point_changed"][1][1], true, "{report}");
}

#[test]
#[cfg_attr(
    kanesim_missing_chromium,
    ignore = "needs chromium, chromedriver and Python with Selenium (.ci/run installs them)"
)]
fn calibre3_page_shows_the_blades_turning() {
    let python = python();
    assert!(python.exists());
    let dir = scratch("calibre3");
    let csv = dir.join("run.csv");
    let page = dir.join("view.html");
    let heli = model("calibre3.mdl");
    let csv_s = csv.to_str().unwrap();
    // The main rotor only (the tail rotor stopped), so that only the rotor moves visibly.
    let stop = ["--set", "Omega_t=0"];
    run(
        &dir,
        &[
            &[
                "simulate", &heli, "--t-end", "0.03", "--dt-out", "1e-4", "--out", csv_s,
            ][..],
            &stop,
        ]
        .concat(),
    );
    run(
        &dir,
        &[
            &["animate", &heli, csv_s, "--out", page.to_str().unwrap()][..],
            &stop,
        ]
        .concat(),
    );
    // The hub turns at Omega = 177.93 rad/s: a quarter turn takes 8.83 ms. The blade tips
    // sit d + e + l = 0.62 m from the shaft, h = 0.105 m above the fuselage's mass centre
    // (which moves micrometres; the blades flap and lag by less than a degree here).
    let (t1, t2) = (0.01, 0.0188);
    let tip = |t: f64, side: f64| {
        let psi = 177.93 * t;
        vec![side * 0.62 * psi.cos(), side * 0.62 * psi.sin(), 0.105]
    };
    let shots = serde_json::json!([
        {"t": t1, "points": [tip(t1, 1.0), tip(t1, -1.0)], "save": dir.join("t1.png")},
        {"t": t2, "points": [tip(t2, 1.0), tip(t2, -1.0)], "save": dir.join("t2.png")},
    ]);
    let report = open_in_browser(&dir, &page, shots, 60.0);
    assert_console_clean(&report);
    let changed = report["changed"].as_u64().unwrap();
    assert!(changed > 1000, "only {changed} pixels changed");
    assert_eq!(
        report["changed_outside_region"], 0,
        "pixels changed away from the rotor: {report}"
    );
    for k in 0..2 {
        for side in 0..2 {
            assert_eq!(
                report["point_changed"][k][side], true,
                "blade tip {side} at shot {k}: {report}"
            );
        }
    }
}
