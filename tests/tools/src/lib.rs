//! Which outside programs the tests need are on this machine, for the build scripts of
//! the packages whose tests run them (`kanesim-tests`: Octave, sympy; `kanesim`: FMPy,
//! Slurm, Python, Chromium).
//!
//! A test that needs a program carries `#[cfg_attr(kanesim_missing_<tool>, ignore =
//! "needs …")]`. The build script sets `kanesim_missing_<tool>` when the program is not
//! there, so `cargo test` reports the test as ignored, never as passed. Under `CI=true`
//! it is never set: the test runs, and fails saying what is missing (`.ci/run` installs
//! every program first). The probe runs again when `CI`, `PATH`, `KANESIM_FMPY_PYTHON`,
//! `KANESIM_BROWSER_PYTHON` or `KANESIM_SYMPY_PYTHON` change; after installing a program by hand, `touch` the
//! package's `build.rs` (or `cargo clean -p` it) to probe again.

use std::path::{Path, PathBuf};
use std::process::Command;

/// An outside program a test needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tool {
    /// `octave-cli`, which runs the linear model's M-file (Debian's `octave`).
    Octave,
    /// Python with FMPy, which imports the exported FMUs (PyPI's `fmpy`).
    Fmpy,
    /// Python with sympy, whose `sympy.physics.mechanics` is the independent reference
    /// of the constrained models (PyPI's `sympy`).
    Sympy,
    /// A local Slurm cluster: `sbatch`, `slurmctld`, `slurmd` and `munged` (Debian's
    /// `slurm-wlm`), run as root.
    Slurm,
    /// `python3` able to make a virtualenv with pip (Debian's `python3-venv`), in which
    /// the Python module is built and its pytest suite run.
    Python,
    /// A headless browser: `chromium` and `chromedriver` (Debian's `chromium` and
    /// `chromium-driver`), and a Python with Selenium (PyPI's `selenium`) to drive them,
    /// in which `kanesim animate`'s pages are opened.
    Chromium,
}

impl Tool {
    /// The `cfg` set when the tool is missing.
    pub fn cfg(self) -> &'static str {
        match self {
            Tool::Octave => "kanesim_missing_octave",
            Tool::Fmpy => "kanesim_missing_fmpy",
            Tool::Sympy => "kanesim_missing_sympy",
            Tool::Slurm => "kanesim_missing_slurm",
            Tool::Python => "kanesim_missing_python",
            Tool::Chromium => "kanesim_missing_chromium",
        }
    }
}

/// True when `program` is an executable file in a folder of `PATH`.
pub fn on_path(program: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|paths| {
        std::env::split_paths(&paths).any(|dir| {
            let p = dir.join(program);
            p.is_file() && std::fs::metadata(&p).is_ok_and(|m| m.len() > 0)
        })
    })
}

/// The Python the FMU tests run: `KANESIM_FMPY_PYTHON`, else the venv `.ci/run` makes
/// under the workspace's `target/`.
pub fn fmpy_python(workspace: &Path) -> PathBuf {
    std::env::var_os("KANESIM_FMPY_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace.join("target/fmpy-venv/bin/python"))
}

/// The Python the sympy checks run: `KANESIM_SYMPY_PYTHON`, else the venv `.ci/run`
/// makes under the workspace's `target/`.
pub fn sympy_python(workspace: &Path) -> PathBuf {
    std::env::var_os("KANESIM_SYMPY_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace.join("target/sympy-venv/bin/python"))
}

/// The Python the browser tests run Selenium from: `KANESIM_BROWSER_PYTHON`, else the
/// venv `.ci/run` makes under the workspace's `target/`.
pub fn browser_python(workspace: &Path) -> PathBuf {
    std::env::var_os("KANESIM_BROWSER_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace.join("target/browser-venv/bin/python"))
}

/// Why `tool` cannot run here, or `None` when it can. `workspace` is the workspace root.
pub fn missing(tool: Tool, workspace: &Path) -> Option<String> {
    match tool {
        Tool::Octave => (!on_path("octave-cli"))
            .then(|| "octave-cli not found (apt-get install octave)".to_string()),
        Tool::Fmpy => {
            let python = fmpy_python(workspace);
            let works = Command::new(&python)
                .args(["-c", "import fmpy"])
                .output()
                .is_ok_and(|o| o.status.success());
            (!works).then(|| {
                format!(
                    "no Python with FMPy at {} (set KANESIM_FMPY_PYTHON or run .ci/run)",
                    python.display()
                )
            })
        }
        Tool::Sympy => {
            let python = sympy_python(workspace);
            let works = Command::new(&python)
                .args(["-c", "import sympy.physics.mechanics"])
                .output()
                .is_ok_and(|o| o.status.success());
            (!works).then(|| {
                format!(
                    "no Python with sympy at {} (set KANESIM_SYMPY_PYTHON or run .ci/run)",
                    python.display()
                )
            })
        }
        Tool::Chromium => {
            let absent: Vec<&str> = ["chromium", "chromedriver"]
                .into_iter()
                .filter(|t| !on_path(t))
                .collect();
            if !absent.is_empty() {
                return Some(format!(
                    "{} not found (apt-get install chromium chromium-driver)",
                    absent.join(", ")
                ));
            }
            let python = browser_python(workspace);
            let works = Command::new(&python)
                .args(["-c", "import selenium"])
                .output()
                .is_ok_and(|o| o.status.success());
            (!works).then(|| {
                format!(
                    "no Python with Selenium at {} (set KANESIM_BROWSER_PYTHON or run .ci/run)",
                    python.display()
                )
            })
        }
        Tool::Python => {
            let works = Command::new("python3")
                .args(["-c", "import venv, ensurepip"])
                .output()
                .is_ok_and(|o| o.status.success());
            (!works).then(|| {
                "python3 with venv and pip not found (apt-get install python3-venv)".to_string()
            })
        }
        Tool::Slurm => {
            let absent: Vec<&str> = ["sbatch", "slurmctld", "slurmd", "munged"]
                .into_iter()
                .filter(|t| !on_path(t))
                .collect();
            let root = Command::new("id")
                .arg("-u")
                .output()
                .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
            if !absent.is_empty() {
                Some(format!(
                    "{} not installed (apt-get install slurm-wlm)",
                    absent.join(", ")
                ))
            } else if !root {
                Some("not root (the local cluster runs slurmd and munged as root)".into())
            } else {
                None
            }
        }
    }
}

/// True when the tests run under CI (`CI=true`), where a missing tool is a failure.
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

/// For a build script: declares the `cfg` of each of `tools`, sets it for each one that
/// is missing (outside CI), and says when to probe again.
pub fn declare(tools: &[Tool], workspace: &Path) {
    println!("cargo::rerun-if-env-changed=CI");
    println!("cargo::rerun-if-env-changed=PATH");
    println!("cargo::rerun-if-env-changed=KANESIM_FMPY_PYTHON");
    println!("cargo::rerun-if-env-changed=KANESIM_BROWSER_PYTHON");
    println!("cargo::rerun-if-env-changed=KANESIM_SYMPY_PYTHON");
    println!("cargo::rerun-if-changed=build.rs");
    for &tool in tools {
        println!("cargo::rustc-check-cfg=cfg({})", tool.cfg());
        if in_ci() {
            continue;
        }
        // The reason is the test's own `ignore` text (and, under CI, its failure); a
        // warning here would show on every build of the binary.
        if missing(tool, workspace).is_some() {
            println!("cargo::rustc-cfg={}", tool.cfg());
        }
    }
}
