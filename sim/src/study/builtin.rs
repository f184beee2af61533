//! The models the studies use by default, compiled into the binary, so that a study runs
//! from any directory: a model path that names an existing file is read from disk; one of
//! the default names (`models/calibre3.mdl`, …) with no such file is the compiled-in text.

use std::path::Path;

use crate::model::{EngineChoice, Model, compiled_source, load, load_source};
use crate::study::StudyError;

/// The default helicopter model's name, as the studies' `--model` shows it.
pub const CALIBRE3_FILE: &str = "models/calibre3.mdl";

/// The text of a model the program was built with, by its default name (`models/NAME.mdl`):
/// the compiled model's text when the registry is installed (the `kanesim` binary), else
/// the file of that name in the source tree this library was built from (the simulator's
/// own tests). Read at run time, so editing a model never rebuilds the simulator.
pub fn default_text(name: &str) -> Result<String, StudyError> {
    if let Some(text) = compiled_source(name) {
        return Ok(text.to_string());
    }
    let in_tree = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(name);
    std::fs::read_to_string(&in_tree).map_err(|e| {
        StudyError::Failed(format!(
            "{name} is not compiled into this program and cannot be read ({e})"
        ))
    })
}

/// The compiled-in text for `path` when `path` is a default name with no such file.
fn builtin(path: &Path) -> Option<String> {
    if path.exists() {
        return None;
    }
    default_text(path.to_str()?).ok()
}

/// The text of the model at `path`: the file, or the compiled-in model of that default
/// name when there is no such file.
pub fn model_text(path: &Path) -> Result<String, StudyError> {
    match builtin(path) {
        Some(text) => Ok(text),
        None => modeldsl::read_model_text(path).map_err(|source| StudyError::Read {
            path: path.to_path_buf(),
            source,
        }),
    }
}

/// Loads the model at `path` (see [`model_text`]); the generated engine runs when its
/// text was compiled in.
pub fn open_model(path: &Path) -> Result<Box<dyn Model>, StudyError> {
    match builtin(path) {
        Some(text) => load_source(&text, &path.display().to_string(), EngineChoice::Auto),
        None => load(path, EngineChoice::Auto),
    }
    .map_err(StudyError::from)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_default_name_without_the_file_is_the_compiled_in_model() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("nowhere/calibre3.mdl");
        let e = open_model(&missing).err().expect("no such file");
        assert!(e.to_string().contains("cannot read"), "{e}");
        // Relative to the test's working directory (sim/), models/ does not exist; no
        // registry is installed here, so the text is the source tree's file.
        let m = open_model(Path::new(CALIBRE3_FILE)).unwrap();
        assert_eq!(m.ir().name, "calibre3");
        let on_disk = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/calibre3.mdl"),
        )
        .unwrap();
        assert_eq!(model_text(Path::new(CALIBRE3_FILE)).unwrap(), on_disk);
        let e = default_text("models/nothing.mdl").unwrap_err().to_string();
        assert!(e.contains("not compiled into this program"), "{e}");
    }
}
