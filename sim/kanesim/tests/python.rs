//! The Python module (`sim/python`): `bash sim/python/ci.sh` builds it with maturin in a
//! virtualenv, lints it, installs it with `python -m pip install ./sim/python` and runs
//! its pytest suite, which compares every result with this package's `kanesim` binary.
//! Needs `python3` with venv and pip (and PyPI for maturin, numpy and pytest); ignored
//! when the build script found none, failing under `CI=true`.

use std::path::PathBuf;
use std::process::Command;

#[test]
#[cfg_attr(
    kanesim_missing_python,
    ignore = "needs python3 with venv and pip (Debian's python3-venv)"
)]
fn the_python_module_passes_its_pytest_suite() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    if let Some(why) = kanesim_test_tools::missing(kanesim_test_tools::Tool::Python, &root) {
        panic!("the Python module cannot be built: {why}");
    }
    let out = Command::new("bash")
        .arg(root.join("sim/python/ci.sh"))
        .env("KANESIM_BIN", env!("CARGO_BIN_EXE_kanesim"))
        .current_dir(&root)
        .output()
        .expect("bash runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stdout}\n{stderr}");
    // pytest's summary line, e.g. `39 passed in 6.25s`, with nothing failed or skipped.
    let summary = stdout
        .lines()
        .rev()
        .find(|l| l.contains(" passed"))
        .unwrap_or_else(|| panic!("no pytest summary in:\n{stdout}"));
    assert!(
        !summary.contains("failed") && !summary.contains("skipped") && !summary.contains("error"),
        "{summary}"
    );
    eprintln!("pytest: {summary}");
}
