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
