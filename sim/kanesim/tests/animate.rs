//! `kanesim animate` on the command line: the page of a run, byte-identical on a rerun,
//! its geometry following `--set`, its frames capped, and refusals that name the CSV file
//! and the missing column.

mod support;

use std::path::{Path, PathBuf};

use support::{assert_refused, assert_refused_at_once, kanesim_in, model, stderr};

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("animate")
        .join(name);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

fn ok(dir: &Path, args: &[&str]) -> String {
    let o = kanesim_in(dir, args);
    assert!(o.status.success(), "kanesim {args:?}: {}", stderr(&o));
    stderr(&o)
}

/// The JSON data of a page.
fn data(page: &str) -> serde_json::Value {
    let tag = "id=\"kanesim-data\">";
    let start = page.find(tag).expect("the data element") + tag.len();
    let end = start + page[start..].find("</script>").unwrap();
    serde_json::from_str(&page[start..end]).expect("the data is JSON")
}

#[test]
fn a_page_is_written_whole_and_again_the_same() {
    let dir = scratch("rerun");
    let pendulum = model("double_pendulum.mdl");
    ok(
        &dir,
        &["simulate", &pendulum, "--t-end", "3", "--out", "run.csv"],
    );
    let note = ok(
        &dir,
        &["animate", &pendulum, "run.csv", "--out", "view.html"],
    );
    assert!(note.contains("301 frames of 2 bodies"), "{note}");
    let first = std::fs::read(dir.join("view.html")).unwrap();
    ok(
        &dir,
        &["animate", &pendulum, "run.csv", "--out", "view.html"],
    );
    assert_eq!(
        first,
        std::fs::read(dir.join("view.html")).unwrap(),
        "reruns differ"
    );
    let page = String::from_utf8(first).unwrap();
    assert!(page.starts_with("<!DOCTYPE html>") && page.trim_end().ends_with("</html>"));
    assert!(
        page.contains("default-src 'none'"),
        "no request may be made"
    );
    assert!(
        !page.contains("http://") && !page.contains("https://"),
        "the page names no address"
    );
    let d = data(&page);
    assert_eq!(d["t"].as_array().unwrap().len(), 301);
    assert_eq!(d["bodies"][1]["parent"], 0);
    // Bob 2 at t = 0: link2's origin is bob 1, at (-sin 20°, 0, -cos 20°).
    let f0 = &d["frames"][0];
    let (x, z) = (f0[7].as_f64().unwrap(), f0[9].as_f64().unwrap());
    let a = 20f64.to_radians();
    assert!(
        (x + a.sin()).abs() < 2e-5 && (z + a.cos()).abs() < 2e-5,
        "{x} {z}"
    );
    // To stdout when --out is not given.
    let o = kanesim_in(&dir, &["animate", &pendulum, "run.csv"]);
    assert!(o.status.success());
    assert_eq!(String::from_utf8(o.stdout).unwrap(), page);
}

#[test]
fn set_values_shape_the_geometry_and_the_window_and_cap_apply() {
    let dir = scratch("set");
    let pendulum = model("pendulum.mdl");
    ok(
        &dir,
        &["simulate", &pendulum, "--t-end", "2", "--out", "run.csv"],
    );
    let out = ok(
        &dir,
        &[
            "animate",
            &pendulum,
            "run.csv",
            "--out",
            "-",
            "--set",
            "l=2.5",
            "--from",
            "0.5",
            "--to",
            "1.5",
            "--max-frames",
            "11",
            "--speed",
            "0.25",
        ],
    );
    assert!(out.contains("11 frames of 1 body,"), "{out}");
    let o = kanesim_in(
        &dir,
        &[
            "animate",
            &pendulum,
            "run.csv",
            "--set",
            "l=2.5",
            "--from",
            "0.5",
            "--to",
            "1.5",
            "--max-frames",
            "11",
            "--speed",
            "0.25",
        ],
    );
    let d = data(&String::from_utf8(o.stdout).unwrap());
    assert_eq!(d["bodies"][0]["cm"][2], -2.5);
    assert_eq!(d["speed"], 0.25);
    let t: Vec<f64> = d["t"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(t.len(), 11);
    assert!(
        (t[0] - 0.5).abs() < 1e-12 && (t[10] - 1.5).abs() < 1e-12,
        "{t:?}"
    );
}

#[test]
fn refusals_name_the_file_and_the_column() {
    let dir = scratch("refusals");
    let pendulum = model("double_pendulum.mdl");
    std::fs::write(dir.join("short.csv"), "t,theta1\n0,0\n").unwrap();
    let o = kanesim_in(
        &dir,
        &["animate", &pendulum, "short.csv", "--out", "v.html"],
    );
    assert_refused(&o, &["short.csv", "no column `theta2`", "free coordinate"]);
    assert!(!dir.join("v.html").exists());
    std::fs::write(
        dir.join("back.csv"),
        "t,theta1,theta2\n0,0,0\n1,0,0\n0.5,0,0\n",
    )
    .unwrap();
    let o = kanesim_in(&dir, &["animate", &pendulum, "back.csv", "--out", "v.html"]);
    assert_refused(&o, &["back.csv, line 4", "does not increase"]);
    let o = kanesim_in(
        &dir,
        &["animate", &pendulum, "missing.csv", "--out", "v.html"],
    );
    assert_refused(&o, &["missing.csv: cannot read"]);
    let o = kanesim_in(
        &dir,
        &["animate", &pendulum, "back.csv", "--max-frames", "1"],
    );
    assert_refused_at_once(&o, &["--max-frames must be from 2 to 100000, got 1"]);
    let o = kanesim_in(
        &dir,
        &["animate", &pendulum, "back.csv", "--from", "2", "--to", "1"],
    );
    assert_refused_at_once(&o, &["--from 2 must be before --to 1"]);
    let o = kanesim_in(&dir, &["animate", &pendulum, "back.csv", "--speed", "0"]);
    assert_refused_at_once(&o, &["--speed must be a finite number > 0, got 0"]);
    let o = kanesim_in(
        &dir,
        &["animate", &pendulum, "back.csv", "--out", "back.csv"],
    );
    assert_refused_at_once(&o, &["--out back.csv", "this is the input"]);
}

#[test]
fn a_helicopter_page_stays_within_its_size() {
    let dir = scratch("calibre3");
    let heli = model("calibre3.mdl");
    ok(
        &dir,
        &[
            "simulate", &heli, "--t-end", "0.35", "--dt-out", "1e-4", "--out", "run.csv",
        ],
    );
    let note = ok(&dir, &["animate", &heli, "run.csv", "--out", "view.html"]);
    // 3501 samples, capped at 3000 frames; the tail rotor (889.65 rad/s) sets 0.005x.
    assert!(
        note.contains("3000 frames of 15 bodies") && note.contains("0.005x"),
        "{note}"
    );
    let size = std::fs::metadata(dir.join("view.html")).unwrap().len() as usize;
    // Under 70 bytes per body and frame (docs/CLI.md: 2.8 MB), beside the renderer.
    assert!(size < 3000 * 15 * 70 + 40_000, "{size} bytes");
    assert!(size > 2_700_000, "{size} bytes");
    let page = std::fs::read_to_string(dir.join("view.html")).unwrap();
    let d = data(&page);
    let blade = d["bodies"]
        .as_array()
        .unwrap()
        .iter()
        .position(|b| b["name"] == "blade1");
    let blade = &d["bodies"][blade.unwrap()];
    assert_eq!(blade["points"][0]["name"], "tip");
    assert_eq!(blade["points"][0]["at"][0], 0.55);
}
