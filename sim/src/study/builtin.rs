//! The models the studies use by default, compiled into the binary, so that a study runs
//! from any directory: a model path that names an existing file is read from disk; one of
//! the default names (`models/calibre3.mdl`, …) with no such file is the compiled-in text.

use std::path::Path;

use crate::model::{EngineChoice, Model, load, load_source};

/// The default helicopter model's name, as the studies' `--model` shows it.
pub const CALIBRE3_FILE: &str = "models/calibre3.mdl";

/// The text of `models/calibre3.mdl` as compiled in.
pub const CALIBRE3_TEXT: &str = include_str!("../../../models/calibre3.mdl");

/// The compiled-in models by their default names.
fn builtin(path: &Path) -> Option<&'static str> {
    let table: [(&str, &str); 3] = [
        (CALIBRE3_FILE, CALIBRE3_TEXT),
        (
            super::isolation::platform::MODEL_FILE,
            super::isolation::platform::MODEL_TEXT,
        ),
        (
            "models/calibre3_camera.mdl",
            super::isolation::plants::COUPLED_TEXT,
        ),
    ];
    if path.exists() {
        return None;
    }
    table
        .iter()
        .find(|(name, _)| Path::new(name) == path)
        .map(|(_, text)| *text)
}

/// The text of the model at `path`: the file, or the compiled-in model of that default
/// name when there is no such file.
pub fn model_text(path: &Path) -> Result<String, String> {
    match builtin(path) {
        Some(text) => Ok(text.to_string()),
        None => std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display())),
    }
}

/// Loads the model at `path` (see [`model_text`]); the generated engine runs when its
/// text was compiled in.
pub fn open_model(path: &Path) -> Result<Box<dyn Model>, String> {
    match builtin(path) {
        Some(text) => load_source(text, &path.display().to_string(), EngineChoice::Auto),
        None => load(path, EngineChoice::Auto),
    }
    .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_default_name_without_the_file_is_the_compiled_in_model() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("nowhere/calibre3.mdl");
        let e = open_model(&missing).err().expect("no such file");
        assert!(e.contains("cannot read"), "{e}");
        // Relative to the test's working directory (sim/), models/ does not exist.
        let m = open_model(Path::new(CALIBRE3_FILE)).unwrap();
        assert_eq!(m.ir().name, "calibre3");
        assert_eq!(m.engine(), crate::model::EngineKind::Generated);
        assert_eq!(model_text(Path::new(CALIBRE3_FILE)).unwrap(), CALIBRE3_TEXT);
    }
}
