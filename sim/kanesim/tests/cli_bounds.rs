//! Every reader bounded, every option that scales the work capped, and no small lie: a
//! result that is not a number, an option that has no effect, or a number printed with
//! hundreds of digits is an error or is written short. Each case: the exit status, the
//! message naming the option or file and the limit, and (where a file could be
//! overwritten) the files byte-identical afterwards. Memory-bound cases run under
//! `ulimit -v 4000000`, as a user on a small machine would.

use std::path::Path;
use std::process::{Command, Output, Stdio};

mod support;

use support::{assert_refused, kanesim_in, model, stderr, workspace};

/// Runs `script` in bash with `$K` the binary and `$M` the models folder, under a 4 GB
/// address-space limit.
fn bash_limited(dir: &Path, script: &str) -> Output {
    Command::new("bash")
        .args(["-c", &format!("ulimit -v 4000000; {script}")])
        .env("K", env!("CARGO_BIN_EXE_kanesim"))
        .env("M", workspace().join("models"))
        .current_dir(dir)
        .output()
        .expect("bash runs")
}

#[test]
fn options_that_scale_the_work_are_capped_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let pend = model("pendulum.mdl");
    let campbell = |extra: &[&str]| {
        let mut args = vec![
            "campbell", &pend, "--param", "l", "--from", "1", "--to", "2",
        ];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", "c.svg"]);
        kanesim_in(d, &args)
    };
    assert_refused(&campbell(&["--per-rev", "10000000"]), &["--per-rev", "100"]);
    assert_refused(&campbell(&["--max-hz", "0"]), &["--max-hz", "> 0", "got 0"]);
    let wide = kanesim_in(
        d,
        &[
            "campbell", &pend, "--param", "l", "--from", "-1e308", "--to", "1e308", "--out",
            "c.svg",
        ],
    );
    assert_refused(&wide, &["--from -1e308 --to 1e308", "too wide"]);
    let table = ["isolation", "table", "--f-step", "14", "--out", "t.json"];
    for (threads, needle) in [("100000", "at most 256"), ("0", "at least 1")] {
        let mut args = table.to_vec();
        args.extend_from_slice(&["--threads", threads]);
        assert_refused(&kanesim_in(d, &args), &["--threads", needle]);
        let o = kanesim_in(
            d,
            &["study", "vibration", "--threads", threads, "--out", "v"],
        );
        assert_refused(&o, &["--threads", needle]);
    }
    assert!(
        std::fs::read_dir(d).unwrap().next().is_none(),
        "nothing written"
    );
}

#[test]
fn a_model_past_the_body_limit_is_refused_at_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = String::from("model chain \"101 links\"\n");
    for k in 0..101 {
        let parent = if k == 0 {
            "N".to_string()
        } else {
            format!("b{}", k - 1)
        };
        text.push_str(&format!(
            "body b{k} {{\n  parent {parent}\n  at (0, 0, -1)\n  joint revolute y coord q{k} speed u{k}\n  mass 1\n}}\n"
        ));
    }
    let path = dir.path().join("chain.mdl");
    std::fs::write(&path, &text).unwrap();
    let line = 2 + 100 * 6;
    let o = kanesim_in(dir.path(), &["check", "chain.mdl"]);
    assert_refused(
        &o,
        &["more than 100 bodies", &format!("chain.mdl:{line}:6")],
    );
}

#[test]
fn readers_stop_at_their_limits_within_the_memory_limit() {
    let dir = tempfile::tempdir().unwrap();
    let o = bash_limited(dir.path(), "$K check /dev/zero");
    assert_refused(&o, &["/dev/zero", "16 MiB a model file may be"]);
    let o = bash_limited(
        dir.path(),
        "$K simulate $M/base_excited.mdl --t-end 1 --input y_base=/dev/zero",
    );
    assert_refused(&o, &["--input y_base=/dev/zero", "16 MiB a line may be"]);
    let o = bash_limited(
        dir.path(),
        "head -c 300000000 /dev/zero | $K simulate $M/base_excited.mdl --t-end 1 \
         --input y_base=/dev/stdin",
    );
    assert_refused(&o, &["16 MiB a line may be"]);
    let o = bash_limited(dir.path(), "$K anfis eval /dev/zero /dev/null");
    assert_refused(&o, &["/dev/zero", "16 MiB a system file may be"]);
}

#[test]
fn results_that_are_not_numbers_are_errors_not_nulls() {
    let dir = tempfile::tempdir().unwrap();
    let o = kanesim_in(
        dir.path(),
        &["eval", &model("pendulum.mdl"), "--set", "m=5e-324"],
    );
    assert_refused(&o, &["udot[0] is -inf", "not a finite number", "at t = 0"]);
    assert!(o.stdout.is_empty(), "nothing on stdout");
}

#[test]
fn a_set_that_an_input_series_overrides_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let series = dir.path().join("base.csv");
    std::fs::write(&series, "t,y_base\n0,0\n2,0.01\n").unwrap();
    let spec = format!("y_base={}", series.display());
    let o = kanesim_in(
        dir.path(),
        &[
            "simulate",
            &model("base_excited.mdl"),
            "--t-end",
            "1",
            "--set",
            "y_base=5",
            "--input",
            &spec,
        ],
    );
    assert_refused(&o, &["--set y_base=5", "has no effect", "--input"]);
}

#[test]
fn tiny_numbers_are_written_with_few_digits() {
    let dir = tempfile::tempdir().unwrap();
    let o = kanesim_in(
        dir.path(),
        &["simulate", &model("pendulum.mdl"), "--t-end", "5e-324"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let last = out.lines().last().unwrap();
    assert!(last.starts_with("5e-324,"), "{last}");
    assert!(out.lines().all(|l| l.len() < 200), "{out}");
}

#[test]
fn what_anfis_eval_writes_kanesim_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // An output column whose name needs quoting, and an input column already called
    // `<output>_pred`.
    let mut text = String::from("\"y, m_pred\",\"y, m\"\n");
    for k in 0..30 {
        let x = f64::from(k) / 29.0;
        text.push_str(&format!("{x},{}\n", x * x));
    }
    std::fs::write(d.join("data.csv"), &text).unwrap();
    let o = kanesim_in(
        d,
        &[
            "anfis", "train", "data.csv", "--output", "y, m", "--epochs", "3", "--out", "fis.json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = kanesim_in(
        d,
        &["anfis", "eval", "fis.json", "data.csv", "--out", "pred.csv"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let pred = std::fs::read_to_string(d.join("pred.csv")).unwrap();
    assert_eq!(
        pred.lines().next().unwrap(),
        "\"y, m_pred\",\"y, m\",\"y, m_pred2\""
    );
    // Read back by kanesim: the prediction file is valid data for the system again.
    let o = kanesim_in(d, &["anfis", "eval", "fis.json", "pred.csv"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn the_fmu_build_folder_is_never_created_under_a_missing_tmpdir() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such-tmp");
    let o = Command::new(env!("CARGO_BIN_EXE_kanesim"))
        .args(["fmu", &model("pendulum.mdl"), "--out", "p.fmu"])
        .env("TMPDIR", &missing)
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert_refused(&o, &["no-such-tmp", "TMPDIR"]);
    assert!(!missing.exists(), "TMPDIR was created");
    assert!(!dir.path().join("p.fmu").exists());
}

#[test]
fn an_interrupted_fmu_export_leaves_no_build_folder() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    for signal in ["TERM", "HUP"] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_kanesim"))
            .args(["fmu", &model("pendulum.mdl"), "--out", "p.fmu"])
            .env("TMPDIR", &tmp)
            // A target folder of its own, so the build is still running when signalled.
            .env(
                "CARGO_TARGET_DIR",
                dir.path().join(format!("target-{signal}")),
            )
            .current_dir(dir.path())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Wait until the build folder exists, then interrupt.
        let started = std::time::Instant::now();
        while std::fs::read_dir(&tmp).unwrap().next().is_none() {
            assert!(started.elapsed().as_secs() < 60, "no build folder appeared");
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        std::thread::sleep(std::time::Duration::from_millis(300));
        let status = Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(status.success());
        let code = child.wait().unwrap().code();
        assert_eq!(code, Some(130), "SIG{signal}");
        std::thread::sleep(std::time::Duration::from_millis(200));
        let left: Vec<_> = std::fs::read_dir(&tmp).unwrap().collect();
        assert!(left.is_empty(), "SIG{signal} left {left:?}");
        assert!(!dir.path().join("p.fmu").exists());
    }
}
