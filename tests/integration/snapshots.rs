//! insta snapshots of the generated equations and code for small models: review any
//! change to these files like a change to code.

use crate::support::model_path;

fn generate(name: &str) -> codegen::Generated {
    let text = std::fs::read_to_string(model_path(name)).unwrap();
    codegen::generate(&text, &format!("models/{name}.mdl")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn markdown_equations() {
    for name in ["pendulum", "rotor_lag", "vision_platform", "calibre3"] {
        insta::assert_snapshot!(format!("{name}_markdown"), generate(name).markdown);
    }
}

#[test]
fn generated_rust() {
    for name in ["pendulum", "rotor_lag", "vision_platform", "calibre3"] {
        insta::assert_snapshot!(format!("{name}_rust"), generate(name).rust);
    }
}

/// The FMU back end: `modelDescription.xml` of a model without inputs and of one with an
/// input, and the FMU crate's `lib.rs` of calibre3 (its calculated parameters as Rust).
#[test]
fn fmu_files() {
    let runtime = std::path::Path::new("/kanesim/sim/fmi");
    for name in ["pendulum", "pendulum_cart", "calibre3"] {
        let g = generate(name);
        let starts = codegen::emit::FmuStarts::defaults(&g.equations.model);
        let files = codegen::emit::emit_fmu(&g, &starts, runtime, "kanesim (snapshot)").unwrap();
        assert_eq!(
            files.model_rs, g.rust,
            "the FMU compiles the generated module"
        );
        if name == "calibre3" {
            insta::assert_snapshot!(format!("{name}_fmu_lib"), files.lib_rs);
        } else {
            insta::assert_snapshot!(format!("{name}_fmu_description"), files.model_description);
        }
    }
}
