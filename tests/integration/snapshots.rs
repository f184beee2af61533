//! insta snapshots of the generated equations and code for small models: review any
//! change to these files like a change to code. One test per model and document, so that
//! one mismatch does not hide the others.

use crate::support::model_path;

fn generate(name: &str) -> codegen::Generated {
    let text = std::fs::read_to_string(model_path(name)).unwrap();
    codegen::generate(&text, &format!("models/{name}.mdl")).unwrap_or_else(|e| panic!("{e}"))
}

/// `test: model, document;` → a test snapshotting `generate(model).document` as
/// `<model>_<document>`.
macro_rules! document_snapshots {
    ($($test:ident: $model:literal, $doc:ident;)*) => {
        $(
            #[test]
            fn $test() {
                let name = concat!($model, "_", stringify!($doc));
                insta::assert_snapshot!(name, generate($model).$doc);
            }
        )*
    };
}

document_snapshots! {
    pendulum_markdown: "pendulum", markdown;
    rotor_lag_markdown: "rotor_lag", markdown;
    vision_platform_markdown: "vision_platform", markdown;
    calibre3_markdown: "calibre3", markdown;
    nonminimal_pendulum_markdown: "nonminimal_pendulum", markdown;
    four_bar_markdown: "four_bar", markdown;
    rolling_disc_markdown: "rolling_disc", markdown;
    spherical_pendulum_markdown: "spherical_pendulum", markdown;
    pendulum_rust: "pendulum", rust;
    rotor_lag_rust: "rotor_lag", rust;
    vision_platform_rust: "vision_platform", rust;
    calibre3_rust: "calibre3", rust;
    nonminimal_pendulum_rust: "nonminimal_pendulum", rust;
}

/// The FMU back end's files of `name` (with a fixed run-time path), after checking that
/// the FMU compiles the generated module itself.
fn fmu_files(name: &str) -> codegen::emit::FmuFiles {
    let runtime = std::path::Path::new("/kanesim/sim/fmi");
    let g = generate(name);
    let starts = codegen::emit::FmuStarts::defaults(&g.equations.model);
    let files = codegen::emit::emit_fmu(&g, &starts, runtime, "kanesim (snapshot)").unwrap();
    assert_eq!(
        files.model_rs, g.rust,
        "the FMU compiles the generated module"
    );
    files
}

/// `modelDescription.xml` of a model without inputs.
#[test]
fn pendulum_fmu_description() {
    let files = fmu_files("pendulum");
    insta::assert_snapshot!("pendulum_fmu_description", files.model_description);
}

/// `modelDescription.xml` of a model with an input.
#[test]
fn pendulum_cart_fmu_description() {
    let files = fmu_files("pendulum_cart");
    insta::assert_snapshot!("pendulum_cart_fmu_description", files.model_description);
}

/// The FMU crate's `lib.rs` of calibre3: its calculated parameters as Rust.
#[test]
fn calibre3_fmu_lib() {
    insta::assert_snapshot!("calibre3_fmu_lib", fmu_files("calibre3").lib_rs);
}
