//! The models compiled into the running program: the `generated` crate's registry, handed
//! to the simulator once at start-up (the `kanesim` binary does it before parsing its
//! arguments; a test or another program linking `generated` does it with
//! [`install_compiled`]). The simulator library does not depend on `generated`, so editing
//! a model rebuilds only the generated code and the binary.

use std::sync::OnceLock;

use model_registry::CompiledModel;

static COMPILED: OnceLock<&'static [CompiledModel]> = OnceLock::new();

/// Makes `models` the compiled models that loading a model file looks up. The first call
/// wins: a later call with another slice is ignored and returns `false` (the models compiled
/// into one program do not change while it runs).
pub fn install_compiled(models: &'static [CompiledModel]) -> bool {
    let installed = COMPILED.get_or_init(|| models);
    std::ptr::eq(*installed, models)
}

/// The compiled models installed so far (none before [`install_compiled`]).
pub fn compiled_models() -> &'static [CompiledModel] {
    COMPILED.get().copied().unwrap_or(&[])
}

/// The text of the installed compiled model made from `file` (as the registry names it,
/// e.g. `models/calibre3.mdl`), if any.
pub fn compiled_source(file: &str) -> Option<&'static str> {
    compiled_models()
        .iter()
        .find(|m| m.file == file)
        .map(|m| m.source)
}

/// The installed compiled model whose source hash is `hash`, if any.
pub fn find_compiled(hash: u64) -> Option<&'static CompiledModel> {
    compiled_models().iter().find(|m| m.source_hash == hash)
}
