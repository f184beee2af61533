//! The standard streams closed, full or cut short: no panic, the `--out` file still
//! written whole, and a result that cannot reach stdout an error that says so (never exit
//! status 0 with the output lost). Run through `bash` so that the redirections are the
//! shell's own (`2>/dev/full`, `>&-`, `| head`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `script` in bash in `dir` with `$K` the kanesim binary and `$M` the models folder.
fn bash(dir: &Path, script: &str) -> Output {
    Command::new("bash")
        .args(["-c", script])
        .env("K", env!("CARGO_BIN_EXE_kanesim"))
        .env("M", workspace().join("models"))
        .current_dir(dir)
        .output()
        .expect("bash runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The last line of stdout: the script's `echo $?` (or `${PIPESTATUS[0]}`).
fn status_line(o: &Output) -> i32 {
    let out = text(&o.stdout);
    let last = out.lines().last().unwrap_or_default();
    last.trim()
        .parse()
        .unwrap_or_else(|_| panic!("no status in {out:?}; stderr {}", text(&o.stderr)))
}

#[test]
fn a_full_stderr_loses_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let o = bash(
        dir.path(),
        "$K simulate $M/pendulum.mdl --t-end 1 --out quiet.csv 2>/dev/full; echo $?\n\
         $K simulate $M/pendulum.mdl --t-end 1 --out loud.csv 2>/dev/null; echo $?",
    );
    let out = text(&o.stdout);
    assert_eq!(out, "0\n0\n", "{}", text(&o.stderr));
    let quiet = std::fs::read(dir.path().join("quiet.csv")).unwrap();
    let loud = std::fs::read(dir.path().join("loud.csv")).unwrap();
    assert_eq!(quiet, loud);
    assert_eq!(text(&quiet).lines().count(), 102);
}

#[test]
fn training_with_its_messages_cut_short_still_writes_the_system() {
    let dir = tempfile::tempdir().unwrap();
    let mut data = String::from("a,y\n");
    for k in 0..=40 {
        let a = k as f64 / 40.0;
        data.push_str(&format!("{a},{}\n", a * a));
    }
    std::fs::write(dir.path().join("data.csv"), data).unwrap();
    let o = bash(
        dir.path(),
        "$K anfis train data.csv --output y --epochs 50 --out fis.json 2>&1 | head -2 \
         >/dev/null; echo ${PIPESTATUS[0]}",
    );
    // Its training summary goes to stdout, into the same closed pipe: depending on when
    // `head` exits that is an error (1) or not (0); a panic would be 101.
    let status = status_line(&o);
    assert!(status == 0 || status == 1, "{status}: {}", text(&o.stderr));
    let fis = std::fs::read_to_string(dir.path().join("fis.json")).unwrap();
    let parsed: serde_json::Value = serde_json::from_str(&fis).expect("a whole JSON file");
    assert!(parsed.is_object());
}

#[test]
fn a_stdout_its_caller_opened_on_the_null_device_is_open() {
    // Python's `subprocess.DEVNULL` opens /dev/null for reading and writing, as Rust's
    // runtime does in place of a closed stdout: the output is discarded on purpose.
    let null = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open("/dev/null")
        .unwrap();
    let model = workspace().join("models/pendulum.mdl");
    let o = Command::new(env!("CARGO_BIN_EXE_kanesim"))
        .args(["eval", model.to_str().unwrap()])
        .stdout(null)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_closed_or_full_stdout_is_an_error_not_a_silent_success() {
    let dir = tempfile::tempdir().unwrap();
    for (script, reason) in [
        (
            "$K eval $M/pendulum.mdl >&- 2>err; echo $?",
            "standard output is closed",
        ),
        (
            "$K eval $M/pendulum.mdl >/dev/full 2>err; echo $?",
            "No space left",
        ),
        (
            "$K simulate $M/pendulum.mdl --t-end 1 >&- 2>err; echo $?",
            "standard output is closed",
        ),
        (
            "$K check $M/pendulum.mdl >/dev/full 2>err; echo $?",
            "No space left",
        ),
        ("$K --help >/dev/full 2>err; echo $?", ""),
    ] {
        let o = bash(dir.path(), script);
        assert_eq!(status_line(&o), 1, "{script}");
        let err = std::fs::read_to_string(dir.path().join("err")).unwrap();
        assert!(err.contains(reason), "{script}: {err}");
        assert!(!err.contains("panicked"), "{script}: {err}");
    }
    // The same commands with stdout open succeed: the status is about the stream.
    let o = bash(
        dir.path(),
        "$K eval $M/pendulum.mdl >/dev/null 2>&1; echo $?",
    );
    assert_eq!(status_line(&o), 0);
}

#[test]
fn a_pipe_closed_early_ends_the_command_without_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let o = bash(
        dir.path(),
        "$K simulate $M/pendulum.mdl --t-end 50 --dt-out 0.001 2>err | head -1 >/dev/null; \
         echo ${PIPESTATUS[0]}",
    );
    assert_eq!(status_line(&o), 1);
    let err = std::fs::read_to_string(dir.path().join("err")).unwrap();
    assert!(err.contains("cannot write to stdout"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn an_interrupt_before_any_file_exists_exits_130() {
    let dir = tempfile::tempdir().unwrap();
    // A long run to stdout: no temporary file is ever created.
    let o = bash(
        dir.path(),
        "$K simulate $M/calibre3.mdl --t-end 100000 --dt-out 1000 >/dev/null 2>err & \
         sleep 1; kill -TERM $!; wait $!; echo $?",
    );
    assert_eq!(status_line(&o), 130, "{}", text(&o.stderr));
}
