//! `kanesim simulate --input NAME=FILE.csv [--interp cubic|linear]`: a recorded series
//! drives a signal, and every mistake is an error naming the option and its value.
//! (A separate file in the style of `cli.rs`, for the same reason: the binary's path.)

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn kanesim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kanesim"))
        .args(args)
        .current_dir(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../.."))
        .output()
        .expect("kanesim runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `y_base = A sin(w t)` sampled every millisecond over [0, 1] s.
fn sine_csv(dir: &Path) -> PathBuf {
    let mut text = String::from("t,y_base\n");
    for k in 0..=1000 {
        let t = k as f64 * 1e-3;
        text.push_str(&format!("{t},{}\n", 0.01 * (4.0 * PI * t).sin()));
    }
    let path = dir.join("base.csv");
    std::fs::write(&path, text).unwrap();
    path
}

/// Runs `simulate models/base_excited.mdl --t-end T` with `extra` and returns the column
/// `v_base` of the CSV on stdout, by sample.
fn v_base(t_end: &str, extra: &[&str]) -> Vec<(f64, f64)> {
    let mut args = vec!["simulate", "models/base_excited.mdl", "--t-end", t_end];
    args.extend_from_slice(&["--dt-out", "0.125"]);
    args.extend_from_slice(extra);
    let o = kanesim(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let v = header.iter().position(|h| *h == "v_base").unwrap();
    lines
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (f[0], f[v])
        })
        .collect()
}

#[test]
fn an_input_file_drives_the_signal_with_the_chosen_interpolation() {
    let dir = tempfile::tempdir().unwrap();
    let csv = sine_csv(dir.path());
    let spec = format!("y_base={}", csv.display());
    let cubic = v_base("1", &["--input", &spec]);
    assert_eq!(cubic.len(), 9);
    for &(t, v) in &cubic {
        let want = 0.01 * 4.0 * PI * (4.0 * PI * t).cos();
        assert!((v - want).abs() < 1e-8, "cubic rate at {t}: {v} vs {want}");
    }
    // Linear: the rate is the slope of the sample interval starting at t.
    let linear = v_base("1", &["--input", &spec, "--interp", "linear"]);
    for &(t, v) in &linear[..linear.len() - 1] {
        let y = |t: f64| 0.01 * (4.0 * PI * t).sin();
        let want = (y(t + 1e-3) - y(t)) / 1e-3;
        assert!((v - want).abs() < 1e-9, "linear rate at {t}: {v} vs {want}");
    }
    // Unbound, the signal is zero.
    assert!(v_base("1", &[]).iter().all(|&(_, v)| v == 0.0));
}

#[test]
fn bad_input_options_name_the_option_and_value() {
    let dir = tempfile::tempdir().unwrap();
    let csv = sine_csv(dir.path());
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "t,y_base\n0,0\n0.5,oops\n1,0\n").unwrap();
    let third = dir.path().join("third.mdl");
    std::fs::write(
        &third,
        "model third\nsignal y\nbody b { parent N; joint prismatic z coord zb driven y_dot; mass 1 }\n\
         body c { parent b; joint prismatic z coord z; mass 1; spring 1 }\n",
    )
    .unwrap();
    let good = format!("y_base={}", csv.display());
    let bad_spec = format!("y_base={}", bad.display());
    let unknown = format!("nope={}", csv.display());
    let rate = format!("y_base_dot={}", csv.display());
    let cases: Vec<(Vec<&str>, String)> = vec![
        (
            vec!["--t-end", "1", "--input", "y_base"],
            "error: `--input y_base`: expected NAME=FILE.csv".to_string(),
        ),
        (
            vec!["--t-end", "1", "--input", &bad_spec],
            format!(
                "error: `--input {bad_spec}`: {}: line 3, column `y_base`: `oops` is not a finite number",
                bad.display()
            ),
        ),
        (
            vec!["--t-end", "5", "--input", &good],
            format!(
                "error: `--input {good}`: time 5 s is outside the series' range [0, 1] s, but the simulation runs over [0, 5] s"
            ),
        ),
        (
            vec!["--t-end", "1", "--input", &unknown],
            format!(
                "error: `--input {unknown}`: `nope` is not a signal or an input of model `base_excited`"
            ),
        ),
        (
            vec!["--t-end", "1", "--input", &rate],
            format!(
                "error: `--input {rate}`: `y_base_dot` is a time derivative of signal `y_base`"
            ),
        ),
        (
            vec!["--t-end", "1", "--input", &good, "--input", &good],
            format!("error: `--input {good}`: `y_base` is already bound by an earlier --input"),
        ),
        (
            vec!["--t-end", "1", "--interp", "cubik"],
            "unknown interpolation `cubik` (expected cubic or linear)".to_string(),
        ),
    ];
    for (extra, want) in cases {
        let mut args = vec!["simulate", "models/base_excited.mdl"];
        args.extend(extra.iter().copied());
        let o = kanesim(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let e = stderr(&o);
        assert!(e.contains(&want), "{args:?}:\n{e}\nlacks\n{want}");
        assert!(!e.contains("panicked"), "{e}");
    }
    // A driven expression that would need the signal's third derivative fails the check,
    // at its line and column.
    let o = kanesim(&["check", third.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("`y_dot` is the rate of signal `y` and cannot be used in a driven expression")
            && e.contains("third.mdl:3:54"),
        "{e}"
    );
}

#[test]
fn the_help_text_describes_input_and_interp() {
    let o = kanesim(&["simulate", "--help"]);
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout).into_owned();
    for want in [
        "--input <NAME=FILE.csv>",
        "--interp <cubic|linear>",
        "not-a-knot",
    ] {
        assert!(help.contains(want), "help lacks `{want}`:\n{help}");
    }
}
