//! Compiling an FMU's shared library: its cargo project is written to a temporary folder
//! (removed afterwards, also on failure) and built with `cargo build --release` against
//! the `kanesim-fmi` run-time of the kanesim source tree this program was built from.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use codegen::emit::FmuFiles;

use super::FmuError;

/// The FMI platform of the host: the `binaries/` folder and the library's file name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform {
    /// The folder under `binaries/` (`linux64`, `darwin64`, `win64`).
    pub folder: &'static str,
    /// What cargo puts before the crate name (`lib` on Unix).
    pub cargo_prefix: &'static str,
    /// The library's extension (`so`, `dylib`, `dll`).
    pub extension: &'static str,
}

impl Platform {
    /// The host's platform, or an error naming it when FMI 2.0 has no name for it.
    pub fn host() -> Result<Platform, FmuError> {
        let (os, arch) = (std::env::consts::OS, std::env::consts::ARCH);
        let bits64 = cfg!(target_pointer_width = "64");
        match (os, bits64) {
            ("linux", true) => Ok(Platform {
                folder: "linux64",
                cargo_prefix: "lib",
                extension: "so",
            }),
            ("macos", true) => Ok(Platform {
                folder: "darwin64",
                cargo_prefix: "lib",
                extension: "dylib",
            }),
            ("windows", true) => Ok(Platform {
                folder: "win64",
                cargo_prefix: "",
                extension: "dll",
            }),
            _ => Err(FmuError::NoPlatform { os, arch }),
        }
    }
}

/// Where the FMU's crate finds the `kanesim-fmi` run-time: the kanesim source tree this
/// program was compiled from.
#[derive(Clone, Debug)]
pub struct Runtime {
    /// The `sim/fmi` folder.
    pub crate_dir: PathBuf,
}

impl Runtime {
    /// The run-time of the source tree this binary was built from, or an error saying
    /// that the tree is gone.
    pub fn of_source_tree() -> Result<Runtime, FmuError> {
        let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fmi");
        if crate_dir.join("Cargo.toml").is_file()
            && crate_dir.join("../integrate/Cargo.toml").is_file()
        {
            Ok(Runtime { crate_dir })
        } else {
            Err(FmuError::NoSourceTree(crate_dir))
        }
    }
}

/// The FMU's cargo project folder: created fresh under the temporary folder (`TMPDIR`,
/// which must exist: it is never created), removed when dropped and, through
/// [`crate::io::cleanup`], when the process is interrupted.
struct TempDir(PathBuf);

impl TempDir {
    fn new(stem: &str) -> Result<TempDir, FmuError> {
        let base = std::env::temp_dir();
        let dir = tempfile::Builder::new()
            .prefix(&format!("kanesim-fmu-{stem}-"))
            .tempdir_in(&base)
            .map_err(|source| FmuError::TempDir {
                base: base.clone(),
                source,
            })?
            // Removed by `Drop` below, under the interrupt handler's lock.
            .keep();
        crate::io::cleanup::register_folder(&dir);
        let made = TempDir(dir);
        std::fs::create_dir(made.path().join("src")).map_err(|source| FmuError::CreateDir {
            path: made.path().to_path_buf(),
            source,
        })?;
        Ok(made)
    }

    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        // Best effort: a folder that cannot be removed is left in the temporary folder.
        let _ = crate::io::cleanup::remove_folder(&self.0);
    }
}

/// Builds the FMU's shared library and returns its bytes. Cargo's output is shown only
/// when the build fails. `CARGO_TARGET_DIR`, when set, is used as cargo uses it (builds of
/// several FMUs then share the compiled run-time); otherwise the build happens inside the
/// temporary folder.
pub fn build_library(files: &FmuFiles, platform: Platform) -> Result<Vec<u8>, FmuError> {
    let dir = TempDir::new(&files.identifier)?;
    let write = |rel: &str, text: &str| {
        let path = dir.path().join(rel);
        std::fs::write(&path, text).map_err(|source| FmuError::Write { path, source })
    };
    for (rel, text) in files.project_files() {
        write(rel, text)?;
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| dir.path().join("target"));
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let cannot_run = |source: std::io::Error| FmuError::Cargo {
        cargo: PathBuf::from(&cargo),
        source,
    };
    // In a process group of its own, so that an interrupt stops cargo and the compilers
    // it started together (`crate::io::cleanup`).
    let child = std::os::unix::process::CommandExt::process_group(&mut Command::new(&cargo), 0)
        .args(["build", "--release", "--quiet", "--manifest-path"])
        .arg(dir.path().join("Cargo.toml"))
        .arg("--target-dir")
        .arg(&target)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(cannot_run)?;
    // Stopped before its folder is removed if kanesim is interrupted.
    crate::io::cleanup::register_child(child.id());
    let output = child.wait_with_output();
    crate::io::cleanup::unregister_child();
    let output = output.map_err(cannot_run)?;
    if !output.status.success() {
        let log = String::from_utf8_lossy(&output.stderr);
        return Err(FmuError::BuildFailed {
            identifier: files.identifier.clone(),
            status: output.status,
            log: log.trim_end().to_string(),
        });
    }
    let library = target.join("release").join(format!(
        "{}{}.{}",
        platform.cargo_prefix, files.identifier, platform.extension
    ));
    std::fs::read(&library).map_err(|source| FmuError::Library {
        library: library.clone(),
        source,
    })
}
