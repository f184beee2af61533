//! The files a study writes into its output folder, listed before the work: the command
//! line checks every one of them as it checks a single `--out` ([`Output::check`]: not a
//! read-only file, not a directory, not one of the command's inputs after resolving
//! links) before any run starts, and the study writes only files of the same list
//! ([`StudyFiles::path`] refuses any other), so the check and the writing cannot drift.

use std::path::{Path, PathBuf};

use crate::io::Output;
use crate::study::StudyError;

/// The files one study writes into its folder (names relative to it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StudyFiles {
    dir: PathBuf,
    names: Vec<String>,
}

impl StudyFiles {
    /// The files `names` in the folder `dir`.
    pub fn new(dir: &Path, names: Vec<String>) -> Self {
        StudyFiles {
            dir: dir.to_path_buf(),
            names,
        }
    }

    /// The output folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The file names, in the order the study lists them.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Checks every file as the destination of a command that reads `inputs`, with the
    /// rules of a single `--out` ([`Output::check`]); the error names the file's path and
    /// the reason (`error: --out results/isolation/summary.json: the file is read-only; …`).
    pub fn check(&self, inputs: &[&Path]) -> Result<(), StudyError> {
        for name in &self.names {
            Output::check("--out", Some(&self.dir.join(name)), inputs)?;
        }
        Ok(())
    }

    /// The path of the file `name` of the folder; an error when `name` is not one of the
    /// files listed (and so checked before the work).
    pub fn path(&self, name: &str) -> Result<PathBuf, StudyError> {
        if self.names.iter().any(|n| n == name) {
            Ok(self.dir.join(name))
        } else {
            Err(StudyError::Failed(format!(
                "{}: not among the files checked before the work ({}); refusing to write it",
                self.dir.join(name).display(),
                self.names.join(", ")
            )))
        }
    }

    /// Writes `bytes` to the file `name` atomically (see [`StudyFiles::path`]); the
    /// error names the file.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), StudyError> {
        let path = self.path(name)?;
        crate::io::write_atomic(&path, bytes).map_err(|source| StudyError::Write { path, source })
    }

    /// Creates the folder (and its missing parents).
    pub fn create_dir(&self) -> Result<(), StudyError> {
        std::fs::create_dir_all(&self.dir).map_err(|source| StudyError::CreateDir {
            path: self.dir.clone(),
            source,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    #[test]
    fn every_file_is_checked_and_only_listed_files_are_written() {
        let dir = tempfile::tempdir().unwrap();
        let files = StudyFiles::new(dir.path(), vec!["a.json".into(), "report.md".into()]);
        files.check(&[]).unwrap();
        files.write("a.json", b"{}").unwrap();
        let err = files.write("other.csv", b"x").unwrap_err().to_string();
        assert!(
            err.contains("other.csv") && err.contains("not among"),
            "{err}"
        );
        assert!(!dir.path().join("other.csv").exists());
        // A read-only file, a directory, an input: refused by path and reason.
        let a = dir.path().join("a.json");
        std::fs::set_permissions(&a, std::fs::Permissions::from_mode(0o444)).unwrap();
        let err = files.check(&[]).unwrap_err().to_string();
        assert!(err.contains("a.json: the file is read-only"), "{err}");
        std::fs::set_permissions(&a, std::fs::Permissions::from_mode(0o644)).unwrap();
        std::fs::create_dir(dir.path().join("report.md")).unwrap();
        let err = files.check(&[]).unwrap_err().to_string();
        assert!(err.contains("report.md: is a directory"), "{err}");
        std::fs::remove_dir(dir.path().join("report.md")).unwrap();
        let err = files.check(&[&a]).unwrap_err().to_string();
        assert!(err.contains("a.json: this is the input"), "{err}");
    }
}
