//! A model's names can be anything the language accepts, including the names of the
//! generated module's own items and locals: the module still compiles, and computes the
//! same as with plain names.

use codegen::emit::names::MODULE_ITEMS;

/// Every name the generated code uses for itself that the language accepts as a
/// parameter name (it reserves a few itself, such as `t` and the function names).
fn own_names() -> Vec<&'static str> {
    let mut names: Vec<&str> = MODULE_ITEMS.to_vec();
    names.extend([
        "t", "x", "p", "inputs", "dx", "udot", "qdot", "mass", "shared",
    ]);
    names.extend(["Some", "None", "Ok", "Err", "z1", "m0_0", "f_v", "y_pos"]);
    names.retain(|n| modeldsl::compile(&model_text(&[n]), "one.mdl").is_ok());
    names
}

/// A cart on a spring whose stiffness is the sum of parameters with every one of `names`
/// (each worth 1 N/m), pushed by an input, with an output.
fn model_text(names: &[&str]) -> String {
    let mut text = String::from("model named \"names\"\ngravity off\n");
    for n in names {
        text.push_str(&format!("param {n} = 1 N/m\n"));
    }
    text.push_str("input push = 0.5 N\n");
    let k = names.join(" + ");
    text.push_str(&format!(
        "body cart {{\n  parent N\n  joint prismatic x coord s speed v\n  mass 2\n  spring {k}\n}}\n\
         force f on cart.cm vector (push, 0, 0) in N\noutput pos = pos(cart.cm).x\n"
    ));
    text
}

#[test]
fn every_item_of_a_generated_module_is_a_reserved_name() {
    let g = codegen::generate(&model_text(&["k"]), "named.mdl").expect("the model derives");
    let file = syn::parse_file(&g.rust).expect("the module parses");
    for item in &file.items {
        let name = match item {
            syn::Item::Const(c) => c.ident.to_string(),
            syn::Item::Fn(f) => f.sig.ident.to_string(),
            syn::Item::Struct(s) => s.ident.to_string(),
            other => panic!("an item the test does not know: {}", quote::quote!(#other)),
        };
        assert!(
            MODULE_ITEMS.contains(&name.as_str()),
            "`{name}` is not in MODULE_ITEMS: a parameter of that name would break the build"
        );
    }
}

#[test]
fn a_model_using_the_generated_codes_own_names_compiles() {
    let names = own_names();
    // Every constant and function of the module is a name a model may use.
    for item in MODULE_ITEMS.iter().filter(|i| **i != "sign") {
        assert!(names.contains(item), "the language refuses `{item}`");
    }
    let text = model_text(&names);
    let g = codegen::generate(&text, "named.mdl").expect("the model derives");
    let dir = tempfile::tempdir().unwrap();
    let lib = dir.path().join("named.rs");
    // The module as the registry includes it, with a check of its numbers.
    let n = names.len();
    let source = format!(
        "#![deny(unused_variables)]\n\
         #[allow(non_snake_case, dead_code)]\n\
         mod model {{\n{}\n}}\n\
         fn main() {{\n\
             let p = model::PARAM_DEFAULTS;\n\
             let mut dx = [0.0; model::N_STATES];\n\
             model::rhs(0.0, &[0.1, 0.0], &p, &model::INPUT_DEFAULTS, &mut dx).unwrap();\n\
             // s'' = (push - k s) / m with k = {n} (each parameter 1 N/m).\n\
             let want = (0.5 - {n}.0 * 0.1) / 2.0;\n\
             assert!((dx[1] - want).abs() < 1e-12, \"{{}} vs {{want}}\", dx[1]);\n\
         }}\n",
        g.rust
    );
    std::fs::write(&lib, source).unwrap();
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let out = std::process::Command::new(rustc)
        .args(["--edition", "2024", "-o"])
        .arg(dir.path().join("named"))
        .arg(&lib)
        .output()
        .expect("rustc runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = std::process::Command::new(dir.path().join("named"))
        .output()
        .expect("the program runs");
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
}
