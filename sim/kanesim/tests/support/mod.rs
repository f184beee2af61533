//! What the command-line test files share: running the binary and checking a refusal.
//! Each test file that uses it says `mod support;` (integration tests are separate crates,
//! so not every file uses every helper).
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// The workspace root.
pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The path of `models/NAME` as a string.
pub fn model(name: &str) -> String {
    workspace().join("models").join(name).display().to_string()
}

/// Runs the binary with `args` in `dir`, stdin closed.
pub fn kanesim_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kanesim"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .output()
        .expect("kanesim runs")
}

/// The command's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts a user error (status 1) whose stderr contains every one of `needles`, with no
/// panic and no doubled `error: error:`.
pub fn assert_refused(o: &Output, needles: &[&str]) {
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

/// [`assert_refused`], and the error is all of stderr: refused before any work (no
/// engine loaded, no progress).
pub fn assert_refused_at_once(o: &Output, needles: &[&str]) {
    assert_refused(o, needles);
    let e = stderr(o);
    assert!(e.starts_with("error: "), "{e}");
}
