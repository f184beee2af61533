//! Helpers shared by the integration tests: model paths and loading.

use std::path::PathBuf;

use sim::model::{EngineChoice, Model, install_compiled, load};

/// The path of `models/NAME.mdl` in the workspace.
pub fn model_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("models")
        .join(format!("{name}.mdl"))
}

/// Loads `models/NAME.mdl` with the given engine (panics with the diagnostic on error).
pub fn open(name: &str, engine: EngineChoice) -> Box<dyn Model> {
    install_compiled(generated::REGISTRY);
    match load(&model_path(name), engine) {
        Ok(m) => m,
        Err(e) => panic!("cannot load {name}: {e}"),
    }
}

/// The current value of parameter `name`.
pub fn param(m: &dyn Model, name: &str) -> f64 {
    let i = m
        .ir()
        .param_index(name)
        .unwrap_or_else(|| panic!("no parameter `{name}`"));
    m.values().params[i]
}

/// The current values of several parameters, in the order named.
pub fn params<const N: usize>(m: &dyn Model, names: [&str; N]) -> [f64; N] {
    names.map(|n| param(m, n))
}

/// Every model file in `models/`, by stem, sorted.
pub fn all_models() -> Vec<String> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join("models");
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("models/ exists")
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let p = e.path();
            (p.extension()? == "mdl").then(|| p.file_stem()?.to_str().map(str::to_string))?
        })
        .collect();
    v.sort();
    v
}

/// A run from the initial state to `t_end` at tight tolerances (`rtol`; `atol` 1e-12),
/// sampled every 0.05 s.
pub fn tight_run(t_end: f64, rtol: f64) -> sim::simulate::SimOptions {
    sim::simulate::SimOptions {
        t0: 0.0,
        t_end,
        dt_out: 0.05,
        integrator: sim::integrate::Options {
            rtol,
            atol: 1e-12,
            ..sim::integrate::Options::default()
        },
        progress: false,
        signals: Vec::new(),
        input_series: Vec::new(),
    }
}

/// The Python with sympy; fails the test, saying why, when there is none (the tests that
/// call it are ignored when the build script found none outside CI).
pub fn sympy_python() -> PathBuf {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    if let Some(why) = kanesim_test_tools::missing(kanesim_test_tools::Tool::Sympy, &root) {
        panic!("the sympy check cannot run: {why}");
    }
    kanesim_test_tools::sympy_python(&root)
}
