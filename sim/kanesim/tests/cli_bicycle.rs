//! `kanesim study bicycle` and the linear analyses of the benchmark bicycle from the
//! command line.

mod support;

use support::{assert_refused_at_once, kanesim_in, model, workspace};

fn json(o: &std::process::Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", support::stderr(o));
    serde_json::from_slice(&o.stdout).expect("JSON on stdout")
}

/// Runs `study bicycle --out OUT` with `extra` options, which must succeed, and reads
/// back the summary it wrote.
fn study(out: &std::path::Path, extra: &[&str]) -> serde_json::Value {
    let mut args = vec!["study", "bicycle", "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = kanesim_in(&workspace(), &args);
    assert!(o.status.success(), "{}", support::stderr(&o));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn the_bicycle_study_writes_its_figure_and_the_weave_and_capsize_speeds() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("bicycle");
    let summary = study(&out, &["--points", "41"]);
    for f in [
        "eigenvalues.csv",
        "eigenvalues.svg",
        "summary.json",
        "report.md",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let weave = summary["weave_speed_mps"].as_f64().unwrap();
    let capsize = summary["capsize_speed_mps"].as_f64().unwrap();
    assert!((weave - 4.292382536341).abs() < 1e-9, "{weave}");
    assert!((capsize - 6.024262015388).abs() < 1e-9, "{capsize}");
    let per_speed = summary["eigenvalues"].as_array().unwrap();
    assert_eq!(per_speed.len(), 41);
    assert_eq!(per_speed[20]["speed_mps"], 5.0);
    assert_eq!(per_speed[20]["eigenvalues"].as_array().unwrap().len(), 4);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("Weave speed: 4.2923825363"), "{report}");
}

#[test]
fn a_set_changes_the_bicycle_and_the_forward_speed_is_the_studys_own() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let o = kanesim_in(
        &workspace(),
        &[
            "study",
            "bicycle",
            "--out",
            out.to_str().unwrap(),
            "--points",
            "21",
            "--set",
            "v=3",
        ],
    );
    assert_refused_at_once(&o, &["--set v=", "sweeps the forward speed"]);
    let o = kanesim_in(
        &workspace(),
        &[
            "study",
            "bicycle",
            "--out",
            out.to_str().unwrap(),
            "--max-speed",
            "0",
        ],
    );
    assert_refused_at_once(&o, &["--max-speed", "0.1 to 100"]);
    assert!(!out.exists(), "nothing written on a refusal");
    let summary = study(&out, &["--points", "21", "--set", "mB=70"]);
    assert_eq!(summary["sets"]["mB"], 70.0);
    let weave = summary["weave_speed_mps"].as_f64().unwrap();
    assert!(
        (weave - 4.292382536341).abs() > 1e-3,
        "a lighter rider moves it: {weave}"
    );
}

/// `kanesim modes` of the bicycle at 5 m/s as JSON, with `extra` options.
fn bicycle_modes_at_5_mps(extra: &[&str]) -> std::process::Output {
    let path = model("whipple_bicycle.mdl");
    let mut args = vec!["modes", path.as_str(), "--set", "v=5", "--json"];
    args.extend_from_slice(extra);
    kanesim_in(&workspace(), &args)
}

#[test]
fn modes_of_the_bicycle_at_a_speed_are_its_lean_and_steer_and_labelled_zeros() {
    let o = bicycle_modes_at_5_mps(&[]);
    let e = support::stderr(&o);
    assert!(
        e.contains("steady motion: only x, theta_R, theta_F move"),
        "{e}"
    );
    let doc = json(&o);
    assert_eq!(doc["states"].as_array().unwrap().len(), 10);
    assert_eq!(
        doc["dependent_states"],
        serde_json::json!(["u_x", "u_y", "u_F", "u_psi", "u_theta", "theta"])
    );
    let modes = doc["modes"].as_array().unwrap();
    let moving: Vec<&serde_json::Value> = modes.iter().filter(|m| m["rigid"] == false).collect();
    // Castering, capsize and the weave pair (one mode): the benchmark's four eigenvalues.
    let mut eigenvalues: Vec<(f64, f64)> = moving
        .iter()
        .map(|m| {
            (
                m["eigenvalue"][0].as_f64().unwrap(),
                m["eigenvalue"][1].as_f64().unwrap(),
            )
        })
        .collect();
    eigenvalues.sort_by(|a, b| a.0.total_cmp(&b.0));
    let want = [
        (-14.0783896927982, 0.0),
        (-0.775341882195845, 4.46486771378823),
        (-0.322866429004087, 0.0),
    ];
    assert_eq!(eigenvalues.len(), 3, "{eigenvalues:?}");
    for (g, w) in eigenvalues.iter().zip(want) {
        assert!(
            (g.0 - w.0).abs() < 1e-10 && (g.1 - w.1).abs() < 1e-10,
            "{g:?} vs {w:?}"
        );
    }
    let ignorable: Vec<&str> = modes
        .iter()
        .filter(|m| m["ignorable"] == true)
        .map(|m| m["dominant"][0]["state"].as_str().unwrap())
        .collect();
    assert_eq!(ignorable, ["x", "y", "theta_R", "theta_F"]);
    // The full state keeps every coordinate and speed.
    let o = bicycle_modes_at_5_mps(&["--full-state"]);
    assert_eq!(json(&o)["states"].as_array().unwrap().len(), 16);
}
