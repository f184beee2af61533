//! Runs kanesim's codegen over every `models/*.mdl` and writes, per model, the Rust module
//! and the Markdown equations document to `OUT_DIR`, plus `registry.rs`. A model with an
//! error fails the build with the same file:line:col diagnostic the CLI prints.

use std::path::{Path, PathBuf};

fn main() {
    let manifest =
        PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let models_dir = match std::env::var("KANESIM_MODELS_DIR") {
        Ok(d) => PathBuf::from(d),
        Err(_) => manifest.join("..").join("models"),
    };
    let out_dir = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    println!("cargo:rerun-if-env-changed=KANESIM_MODELS_DIR");
    println!("cargo:rerun-if-changed={}", models_dir.display());
    if let Err(message) = run(&models_dir, &out_dir) {
        eprintln!("{message}");
        std::process::exit(1);
    }
}

fn run(models_dir: &Path, out_dir: &Path) -> Result<(), String> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(models_dir)
        .map_err(|e| format!("error: cannot read {}: {e}", models_dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mdl"))
        .collect();
    files.sort();
    let mut entries = Vec::new();
    let mut failures = Vec::new();
    for path in &files {
        println!("cargo:rerun-if-changed={}", path.display());
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or_default()
            .to_string();
        let shown = format!(
            "models/{}",
            path.file_name()
                .and_then(|s| s.to_str())
                .unwrap_or_default()
        );
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("error: cannot read {}: {e}", path.display()))?;
        match codegen::generate(&text, &shown) {
            Ok(g) => {
                let rust_file = format!("{stem}.rs");
                let markdown_file = format!("{stem}.md");
                let source_file = format!("{stem}.mdl");
                write_if_changed(&out_dir.join(&rust_file), &g.rust)?;
                write_if_changed(&out_dir.join(&markdown_file), &g.markdown)?;
                write_if_changed(&out_dir.join(&source_file), &text)?;
                entries.push(codegen::emit::RegistryEntry {
                    stem,
                    model_name: g.equations.model.name.clone(),
                    file: shown,
                    rust_file,
                    markdown_file,
                    source_file,
                    hash: g.source_hash,
                });
            }
            // Diagnostics carry their own `error:` headings; the rest are rendered here.
            Err(codegen::GenerateError::Model(d)) => failures.push(d.to_string()),
            Err(e) => failures.push(format!("error: {e}")),
        }
    }
    if !failures.is_empty() {
        return Err(failures.join("\n"));
    }
    let registry = codegen::emit::emit_registry(&entries).map_err(|e| e.to_string())?;
    write_if_changed(&out_dir.join("registry.rs"), &registry)
}

/// Writes `text` unless the file already holds it, so unchanged models do not rebuild.
fn write_if_changed(path: &Path, text: &str) -> Result<(), String> {
    if std::fs::read_to_string(path).is_ok_and(|old| old == text) {
        return Ok(());
    }
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text)
        .map_err(|e| format!("error: cannot write {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("error: cannot write {}: {e}", path.display()))
}
