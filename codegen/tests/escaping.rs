//! Text from outside the emitters — the model's path, its title, the descriptions and
//! units of its parameters and inputs — cannot change what an artefact means, whatever
//! bytes it holds: the generated Rust parses into exactly the items of the same model
//! with plain text, the M-file has the same statements outside its comments, and
//! `modelDescription.xml` stays well-formed with the text as its attribute values.
//!
//! The language refuses control characters in its strings, but the emitters do not rely
//! on that: these tests put arbitrary text into the checked model directly.

use codegen::emit::{Defaults, FmuStarts, emit_fmu, emit_matlab};
use codegen::{Generated, generate_model};
use proptest::prelude::*;

const MODEL: &str = r#"
model textual "a title"
param m = 2.0 kg "the mass"
param k = 100 N/m "the stiffness"
input F = 0 N "a push"
gravity off
body cart {
  parent N
  joint prismatic x coord s speed v
  mass m
  spring k
}
force push on cart.cm vector (F, 0, 0) in N
"#;

/// The model with `text` as its title and as every description, emitted as coming from
/// the file named `path`.
fn generated(text: &str, path: &str) -> Generated {
    let mut model = modeldsl::compile(MODEL, "textual.mdl").expect("the model checks");
    model.title = Some(text.to_string());
    for p in &mut model.params {
        p.doc = Some(text.to_string());
    }
    for i in &mut model.inputs {
        i.doc = Some(text.to_string());
    }
    generate_model(&model, 7, path).expect("the model derives")
}

/// The names of a Rust file's items, in order, and of the items inside its modules.
fn items(rust: &str) -> Vec<String> {
    let file = syn::parse_file(rust).unwrap_or_else(|e| panic!("does not parse: {e}\n{rust}"));
    let mut names = Vec::new();
    for item in &file.items {
        let name = match item {
            syn::Item::Const(c) => format!("const {}", c.ident),
            syn::Item::Fn(f) => format!("fn {}", f.sig.ident),
            syn::Item::Struct(s) => format!("struct {}", s.ident),
            syn::Item::Static(s) => format!("static {}", s.ident),
            syn::Item::Mod(m) => format!("mod {}", m.ident),
            other => format!("{}", quote::ToTokens::to_token_stream(other)),
        };
        names.push(name);
    }
    names
}

/// The FMU of `g` with its own defaults as start values.
fn fmu(g: &Generated) -> codegen::emit::FmuFiles {
    let m = &g.equations.model;
    let mut states: Vec<f64> = m.speeds.iter().map(|s| m.coords[s.coord].init).collect();
    states.extend(m.speeds.iter().map(|s| s.init));
    let starts = FmuStarts {
        params: m.params.iter().map(|p| p.value).collect(),
        calculated: m.params.iter().map(|p| p.expr.is_some()).collect(),
        inputs: m.inputs.iter().map(|i| i.value).collect(),
        states,
    };
    let runtime = std::path::Path::new("/opt/kanesim \"tree\"\n[x]/sim/fmi");
    emit_fmu(g, &starts, runtime, "kanesim test").expect("the FMU's files")
}

/// The M-file of `g`'s linear model.
fn m_file(g: &Generated, path: &str) -> String {
    let jac = codegen::jacobian::jacobians(&g.equations).expect("the Jacobians");
    let m = &g.equations.model;
    let params: Vec<f64> = m.params.iter().map(|p| p.value).collect();
    let inputs: Vec<f64> = m.inputs.iter().map(|i| i.value).collect();
    let state = vec![0.0; 2 * m.speeds.len()];
    let defaults = Defaults {
        params: &params,
        inputs: &inputs,
        state: &state,
        time: 0.0,
    };
    emit_matlab(&jac, &defaults, path).expect("the M-file")
}

/// Each line of an M-file with its comment removed (a `%` outside a quoted string starts
/// one; `'` after a name, `)` or `]` is the transpose operator, else a string quote).
fn statements(m: &str) -> Vec<String> {
    m.lines()
        .map(|line| {
            let mut in_string = false;
            let mut prev = ' ';
            for (i, c) in line.char_indices() {
                match c {
                    '\'' if in_string => in_string = false,
                    '\'' if !(prev.is_alphanumeric() || matches!(prev, ')' | ']' | '_')) => {
                        in_string = true
                    }
                    '%' if !in_string => return line[..i].to_string(),
                    _ => {}
                }
                prev = c;
            }
            line.to_string()
        })
        .collect()
}

/// Arbitrary text: any Unicode scalar values, with the ones that matter most for
/// injection (line breaks, quotes, comment and block markers, escapes) made likely.
fn any_text() -> impl Strategy<Value = String> {
    let tricky = prop::sample::select(vec![
        "\n",
        "\r",
        "\r\n",
        "\u{2028}",
        "\u{202E}",
        "\u{0}",
        "\u{1b}[31m",
        "*/",
        "/*",
        "//",
        "%{",
        "%}",
        "'",
        "\"",
        "\\",
        "`",
        "|",
        "<",
        "&",
        "]]>",
        "\t",
        "#[",
        "}",
        ");",
    ]);
    prop::collection::vec(
        prop_oneof![
            tricky.prop_map(str::to_string),
            any::<char>().prop_map(String::from)
        ],
        0..24,
    )
    .prop_map(|parts| parts.concat())
}

const PLAIN: &str = "plain text";
const PLAIN_PATH: &str = "models/textual.mdl";

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn generated_rust_has_exactly_the_items_of_plain_text(text in any_text(), path in any_text()) {
        let plain = generated(PLAIN, PLAIN_PATH);
        let g = generated(&text, &path);
        prop_assert_eq!(items(&g.rust), items(&plain.rust));
        let (f, f_plain) = (fmu(&g), fmu(&plain));
        prop_assert_eq!(items(&f.lib_rs), items(&f_plain.lib_rs));
        prop_assert_eq!(items(&f.model_rs), items(&f_plain.model_rs));
        let toml = f.cargo_toml.lines().filter(|l| !l.starts_with('#')).count();
        prop_assert_eq!(toml, f_plain.cargo_toml.lines().filter(|l| !l.starts_with('#')).count());
    }

    #[test]
    fn m_file_statements_do_not_depend_on_the_text(text in any_text(), path in any_text()) {
        let plain = m_file(&generated(PLAIN, PLAIN_PATH), PLAIN_PATH);
        let m = m_file(&generated(&text, &path), &path);
        prop_assert_eq!(statements(&m), statements(&plain));
    }

    #[test]
    fn model_description_is_well_formed_with_the_text_as_written(text in any_text()) {
        let g = generated(&text, PLAIN_PATH);
        let xml = fmu(&g).model_description;
        let doc = roxmltree::Document::parse(&xml)
            .map_err(|e| TestCaseError::fail(format!("{e}\n{xml}")))?;
        let described: Vec<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("ScalarVariable") && n.attribute("name") == Some("m"))
            .filter_map(|n| n.attribute("description"))
            .collect();
        // What XML can hold comes back exactly; the rest is shown as an escape.
        let expected: String = text
            .chars()
            .map(|c| match c {
                '\t' | '\n' | '\r' => c.to_string(),
                c if codegen::emit::escape::is_hazardous(c) => format!("\\u{{{:04X}}}", c as u32),
                c => c.to_string(),
            })
            .collect();
        prop_assert_eq!(described, vec![expected.as_str()]);
    }

    #[test]
    fn markdown_documents_keep_the_text_on_its_line(text in any_text(), path in any_text()) {
        // A title is printed when it is not empty.
        let plain = generated(PLAIN, PLAIN_PATH);
        let g = generated(&format!("t{text}"), &path);
        prop_assert_eq!(g.markdown.lines().count(), plain.markdown.lines().count());
    }
}
