//! Bad input on the command line, one test per case: the exit status, the message naming
//! the problem, and the files that existed before, byte-identical afterwards.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn kanesim(args: &[&str]) -> Output {
    kanesim_in(&workspace(), args)
}

fn kanesim_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kanesim"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .expect("kanesim runs")
}

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn model(name: &str) -> String {
    workspace()
        .join("models")
        .join(name)
        .to_str()
        .unwrap()
        .to_string()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts a user error (status 1) whose message contains every one of `needles`, no
/// panic, and no doubled `error: error:`.
fn assert_refused(o: &Output, needles: &[&str]) {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    for n in needles {
        assert!(e.contains(n), "`{n}` not in:\n{e}");
    }
    assert!(
        !e.contains("panicked") && !e.contains("error: error:"),
        "{e}"
    );
}

/// Every file in `dir` with its bytes.
fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files: Vec<_> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            let bytes = fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect();
    files.sort();
    files
}

/// A folder with a copy of the pendulum model and a good CSV result.
fn workdir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    fs::copy(model("pendulum.mdl"), dir.path().join("mypend.mdl")).unwrap();
    fs::write(dir.path().join("good.csv"), "t,x\n0,1\n0.5,2\n").unwrap();
    dir
}

#[test]
fn an_output_that_is_an_input_is_refused_and_the_input_kept() {
    let dir = workdir();
    let before = snapshot(dir.path());
    std::os::unix::fs::symlink("mypend.mdl", dir.path().join("link.mdl")).unwrap();
    for args in [
        &[
            "simulate",
            "mypend.mdl",
            "--t-end",
            "0.1",
            "--out",
            "mypend.mdl",
        ][..],
        &[
            "simulate",
            "mypend.mdl",
            "--t-end",
            "0.1",
            "--out",
            "link.mdl",
        ],
        &["equations", "mypend.mdl", "--out", "mypend.mdl"],
        &["linearize", "mypend.mdl", "--out", "./mypend.mdl"],
        &[
            "anfis", "train", "good.csv", "--output", "x", "--out", "good.csv",
        ],
    ] {
        let o = kanesim_in(dir.path(), args);
        assert_refused(&o, &["--out", "is the input", "refusing to overwrite"]);
    }
    fs::remove_file(dir.path().join("link.mdl")).unwrap();
    assert_eq!(snapshot(dir.path()), before);
}

#[test]
fn a_symlink_is_written_through_and_a_read_only_file_is_refused() {
    use std::os::unix::fs::PermissionsExt;
    let dir = workdir();
    std::os::unix::fs::symlink("good.csv", dir.path().join("link.csv")).unwrap();
    let o = kanesim_in(
        dir.path(),
        &[
            "simulate",
            "mypend.mdl",
            "--t-end",
            "0.1",
            "--out",
            "link.csv",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let link = fs::symlink_metadata(dir.path().join("link.csv")).unwrap();
    assert!(link.file_type().is_symlink(), "the link was replaced");
    let text = fs::read_to_string(dir.path().join("good.csv")).unwrap();
    assert!(text.starts_with("t,theta,omega"), "{text}");
    let ro = dir.path().join("ro.csv");
    fs::write(&ro, "keep me\n").unwrap();
    fs::set_permissions(&ro, fs::Permissions::from_mode(0o444)).unwrap();
    let before = snapshot(dir.path());
    let o = kanesim_in(
        dir.path(),
        &[
            "simulate",
            "mypend.mdl",
            "--t-end",
            "0.1",
            "--out",
            "ro.csv",
        ],
    );
    assert_refused(&o, &["--out ro.csv", "read-only"]);
    assert_eq!(snapshot(dir.path()), before);
}

#[test]
fn devices_and_stdout_are_written_directly() {
    let dir = workdir();
    let before = snapshot(dir.path());
    let o = kanesim_in(
        dir.path(),
        &[
            "simulate",
            "mypend.mdl",
            "--t-end",
            "0.1",
            "--out",
            "/dev/full",
        ],
    );
    assert_refused(&o, &["cannot write /dev/full"]);
    let o = kanesim_in(
        dir.path(),
        &[
            "simulate",
            "mypend.mdl",
            "--t-end",
            "0.1",
            "--out",
            "/dev/null",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = kanesim_in(
        dir.path(),
        &["simulate", "mypend.mdl", "--t-end", "0.1", "--out", "-"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("t,theta,omega"));
    assert!(!dir.path().join("-").exists(), "a file named `-` was made");
    assert_eq!(snapshot(dir.path()), before);
    assert!(Path::new("/dev/full").exists() && Path::new("/dev/null").exists());
}

#[test]
fn a_full_stdout_is_an_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("d.csv");
    let mut csv = String::from("a,y\n");
    for i in 0..40 {
        csv.push_str(&format!("{},{}\n", f64::from(i) * 0.1, f64::from(i % 7)));
    }
    fs::write(&data, csv).unwrap();
    let fis = dir.path().join("fis.json");
    let full = fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_kanesim"))
        .args(["anfis", "train", data.to_str().unwrap(), "--output", "y"])
        .args(["--epochs", "2", "--out", fis.to_str().unwrap()])
        .stdout(full)
        .output()
        .unwrap();
    assert_refused(&o, &["cannot write to stdout"]);
}

#[test]
fn a_failed_run_leaves_the_old_file_and_names_the_partial_one() {
    let dir = workdir();
    // A massless slider has a zero mass matrix: the run fails at t = 0 after the header.
    fs::write(
        dir.path().join("massless.mdl"),
        "model massless\nbody b {\n  parent N\n  joint prismatic x coord s\n}\n",
    )
    .unwrap();
    let before = snapshot(dir.path());
    let o = kanesim_in(
        dir.path(),
        &[
            "simulate",
            "massless.mdl",
            "--t-end",
            "1",
            "--out",
            "good.csv",
        ],
    );
    assert_refused(
        &o,
        &[
            "t = 0",
            "singular",
            "good.partial.csv",
            "good.csv left as it was",
        ],
    );
    let partial = fs::read_to_string(dir.path().join("good.partial.csv")).unwrap();
    assert!(partial.starts_with("t,s,u_s"), "{partial}");
    fs::remove_file(dir.path().join("good.partial.csv")).unwrap();
    assert_eq!(snapshot(dir.path()), before);
}

#[test]
fn a_dead_run_temporary_file_is_cleaned_up_by_the_next() {
    let dir = workdir();
    let stale = dir.path().join(".out.csv.kanesim-4194305-0.tmp");
    fs::write(&stale, "left by a run killed with SIGKILL").unwrap();
    let o = kanesim_in(
        dir.path(),
        &[
            "simulate",
            "mypend.mdl",
            "--t-end",
            "0.1",
            "--out",
            "out.csv",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stale.exists());
}

#[test]
fn sigterm_during_a_write_removes_the_temporary_file() {
    let dir = workdir();
    let before = snapshot(dir.path());
    let mut child = Command::new(env!("CARGO_BIN_EXE_kanesim"))
        .args([
            "simulate",
            "mypend.mdl",
            "--t-end",
            "100000",
            "--dt-out",
            "0.01",
        ])
        .args(["--max-steps", "100000000", "--max-samples", "100000000"])
        .args(["--out", "good.csv"])
        .current_dir(dir.path())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let temp = || {
        fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .find(|n| n.starts_with(".good.csv.kanesim-"))
    };
    let started = std::time::Instant::now();
    while temp().is_none() {
        assert!(
            started.elapsed().as_secs() < 60,
            "no temporary file appeared"
        );
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(200));
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    assert_eq!(temp(), None, "the temporary file was left behind");
    assert_eq!(snapshot(dir.path()), before);
}

#[test]
fn numbers_that_size_work_are_capped_by_name() {
    let dir = workdir();
    let before = snapshot(dir.path());
    let pend = "mypend.mdl";
    let cases: [(&[&str], &[&str]); 5] = [
        (
            &[
                "simulate", pend, "--t-end", "1", "--dt-out", "1e-12", "--out", "good.csv",
            ],
            &["number of samples", "--max-samples"],
        ),
        (
            &["simulate", pend, "--t-end", "1e12", "--out", "good.csv"],
            &["number of samples", "--max-samples"],
        ),
        (
            &[
                "simulate",
                pend,
                "--t-end",
                "100",
                "--max-steps",
                "10",
                "--out",
                "good.csv",
            ],
            &["raise --max-steps, now 10", "good.partial.csv"],
        ),
        (
            &[
                "anfis",
                "train",
                "good.csv",
                "--output",
                "x",
                "--epochs",
                "1000000000",
            ],
            &["--epochs", "above the limit of 1000000"],
        ),
        (
            &[
                "campbell",
                pend,
                "--param",
                "l",
                "--from",
                "1",
                "--to",
                "2",
                "--steps",
                "100000000",
            ],
            &["--steps", "above the limit of 10000"],
        ),
    ];
    for (args, needles) in cases {
        assert_refused(&kanesim_in(dir.path(), args), needles);
    }
    fs::remove_file(dir.path().join("good.partial.csv")).unwrap();
    let mut wide = String::from("a,b,y\n");
    for i in 0..20 {
        wide.push_str(&format!("{i},{},{}\n", i % 3, i % 5));
    }
    fs::write(dir.path().join("wide.csv"), wide).unwrap();
    let o = kanesim_in(
        dir.path(),
        &[
            "anfis", "train", "wide.csv", "--output", "y", "--mfs", "1000",
        ],
    );
    assert_refused(
        &o,
        &["number of rules", "above the limit of 10000", "--mfs"],
    );
    fs::remove_file(dir.path().join("wide.csv")).unwrap();
    assert_eq!(snapshot(dir.path()), before);
}

#[test]
fn bad_numbers_are_named_with_their_option() {
    let pend = model("pendulum.mdl");
    let p = pend.as_str();
    let cases: [(&[&str], &str); 11] = [
        (
            &["modes", p, "--time", "nan"],
            "--time must be a finite number, got NaN",
        ),
        (
            &["floquet", p, "--period", "-2"],
            "--period must be a finite number > 0, got -2",
        ),
        (
            &["simulate", p, "--t-end", "-1"],
            "--t-end must be a finite number > 0, got -1",
        ),
        (
            &["simulate", p, "--t-end=-1"],
            "--t-end must be a finite number > 0, got -1",
        ),
        (
            &["simulate", p, "--t-end", "nan"],
            "--t-end must be a finite number > 0, got NaN",
        ),
        (
            &["simulate", p, "--t-end", "inf"],
            "--t-end must be a finite number > 0, got inf",
        ),
        (
            &["simulate", p, "--t-end", "1", "--dt", "0"],
            "--dt must be a finite number > 0, got 0",
        ),
        (
            &["simulate", p, "--t-end", "1", "--rtol", "0"],
            "--rtol must be a finite number > 0, got 0",
        ),
        (
            &["simulate", p, "--t-end", "1", "--atol", "-1e-9"],
            "--atol must be a finite number > 0",
        ),
        (
            &["eval", p, "--time", "nan"],
            "--time must be a finite number, got NaN",
        ),
        (
            &["campbell", p, "--param", "l", "--from", "-inf", "--to", "2"],
            "--from must be a finite number",
        ),
    ];
    for (args, needle) in cases {
        let o = kanesim(args);
        assert_refused(&o, &[needle]);
        assert!(o.stdout.is_empty(), "{args:?} wrote to stdout");
    }
    // A negative value where one is allowed is a value, not an option.
    let o = kanesim(&["eval", p, "--time", "-0.5"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn set_goes_through_the_models_own_checks() {
    let pend = model("pendulum.mdl");
    let o = kanesim(&["simulate", &pend, "--t-end", "1", "--set", "m=0"]);
    assert_refused(
        &o,
        &["--set m=0", "zero mass for body `bob`", "pendulum.mdl:24:"],
    );
    let o = kanesim(&["simulate", &pend, "--t-end", "1", "--set", "m=-1"]);
    assert_refused(&o, &["--set m=-1", "negative mass", "pendulum.mdl:24:"]);
    let calibre = model("calibre3.mdl");
    // The diagnostic points at the fuselage's inertia line, wherever it is in the file.
    let line = std::fs::read_to_string(&calibre)
        .unwrap()
        .lines()
        .position(|l| l.trim_start().starts_with("inertia (Ixx_f"))
        .expect("the fuselage's inertia line")
        + 1;
    let at = format!("calibre3.mdl:{line}:");
    let o = kanesim(&["eval", &calibre, "--set", "Ixx_f=0"]);
    assert_refused(&o, &["--set Ixx_f=0", "triangle inequality", &at]);
    let o = kanesim(&["eval", &pend, "--set", "m=2", "--set", "theta=-0.3"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn empty_data_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("d.csv");
    let mut csv = String::from("a,y\n");
    for i in 0..30 {
        csv.push_str(&format!("{},{}\n", f64::from(i) * 0.1, f64::from(i % 4)));
    }
    fs::write(&data, csv).unwrap();
    let fis = dir.path().join("fis.json");
    let (d, f) = (data.to_str().unwrap(), fis.to_str().unwrap());
    let o = kanesim(&[
        "anfis", "train", d, "--output", "y", "--epochs", "2", "--out", f,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let header_only = dir.path().join("h.csv");
    fs::write(&header_only, "a,y\n").unwrap();
    let h = header_only.to_str().unwrap();
    let o = kanesim(&["anfis", "eval", f, h]);
    assert_refused(&o, &["h.csv", "header row but no data rows"]);
    fs::write(&header_only, "").unwrap();
    let o = kanesim(&["anfis", "eval", f, h]);
    assert_refused(&o, &["h.csv", "empty"]);
}

#[test]
fn study_options_are_checked_before_the_work() {
    let dir = tempfile::tempdir().unwrap();
    let afile = dir.path().join("afile");
    fs::write(&afile, "not a folder").unwrap();
    let calibre = model("calibre3.mdl");
    let started = std::time::Instant::now();
    let o = kanesim(&[
        "study",
        "vibration",
        "--model",
        &calibre,
        "--out",
        afile.to_str().unwrap(),
    ]);
    assert_refused(&o, &["--out", "is not a folder"]);
    let o = kanesim(&["study", "vibration", "--model", &calibre, "--pad", "3"]);
    assert_refused(&o, &["--pad must be a power of two", "got 3"]);
    assert!(
        started.elapsed().as_secs() < 30,
        "the checks came after the work"
    );
    assert_eq!(fs::read(&afile).unwrap(), b"not a folder");
}

#[test]
fn a_missing_model_is_one_error_line_not_two_prefixes() {
    let o = kanesim(&["simulate", "models/nope.mdl", "--t-end", "1"]);
    assert_refused(&o, &["nope.mdl"]);
}

#[test]
fn parser_edges_are_bounded_and_a_bom_is_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let bom = dir.path().join("bom.mdl");
    let text = fs::read_to_string(model("pendulum.mdl")).unwrap();
    fs::write(&bom, format!("\u{feff}{text}")).unwrap();
    let o = kanesim(&["check", bom.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let sum = dir.path().join("sum.mdl");
    fs::write(&sum, format!("model s\nparam a = 1{}\n", "+1".repeat(256))).unwrap();
    let o = kanesim(&["check", sum.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let deep = dir.path().join("deep.mdl");
    let nest = 100_000;
    fs::write(
        &deep,
        format!(
            "model d\nparam a = {}1{}\n",
            "(".repeat(nest),
            ")".repeat(nest)
        ),
    )
    .unwrap();
    let o = kanesim(&["check", deep.to_str().unwrap()]);
    assert_refused(&o, &["nested too deeply", "deep.mdl:2:"]);
    assert!(
        o.stderr.len() < 20_000,
        "{} bytes of diagnostics",
        o.stderr.len()
    );
    let long = dir.path().join("long.mdl");
    fs::write(
        &long,
        format!("model l\nparam a = 1 {}\n", "x ".repeat(2_500_000)),
    )
    .unwrap();
    let o = kanesim(&["check", long.to_str().unwrap()]);
    assert_refused(&o, &["long.mdl:2:", "characters long; not shown"]);
    assert!(
        o.stderr.len() < 20_000,
        "{} bytes of diagnostics",
        o.stderr.len()
    );
    let many = dir.path().join("many.mdl");
    let bad: String = (0..100)
        .map(|i| format!("param p{i} = 1 furlongs\n"))
        .collect();
    fs::write(&many, format!("model m\n{bad}")).unwrap();
    let o = kanesim(&["check", many.to_str().unwrap()]);
    assert_refused(&o, &["and 80 more problems"]);
    assert_eq!(stderr(&o).matches("unknown unit").count(), 20);
}
