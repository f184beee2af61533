//! The FMU's cargo project: a `cdylib` crate holding the generated module (`model.rs`),
//! the calculated parameters as Rust, and the model table `KANESIM_FMU_MODEL` that the
//! `kanesim-fmi` run-time reads. The crate itself has no `unsafe` block: the only
//! `unsafe` it names is the `no_mangle` attribute that exports the table to the run-time.

use std::fmt::Write;

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use super::FmuStarts;
use crate::emit::EmitError;
use crate::emit::escape::{rust_comment, toml_string};
use crate::emit::expr::{ir_uses_sign, rust_tokens_ir, sign_fn_item};
use crate::sym::Sym;

/// `Cargo.toml`: a `cdylib` named `identifier`, depending on `kanesim-fmi` at `runtime`
/// only, in its own workspace (so it never joins one it is written inside of).
pub fn cargo_toml(identifier: &str, runtime: &std::path::Path) -> String {
    let runtime = toml_string(&runtime.display().to_string().replace('\\', "/"));
    format!(
        r#"# The FMU of model `{identifier}`, written by `kanesim fmu`.
[package]
name = "{identifier}"
version = "0.1.0"
edition = "2024"
publish = false

[lib]
crate-type = ["cdylib"]
path = "src/lib.rs"

[dependencies]
kanesim-fmi = {{ path = "{runtime}" }}

[profile.release]
opt-level = 3
codegen-units = 1
debug = false

[workspace]
"#
    )
}

/// `sources/README.md` of the archive of FMU `identifier` (GUID `guid`, made by `tool`).
pub fn readme(identifier: &str, guid: &str, tool: &str) -> String {
    format!(
        r#"# The sources of FMU `{identifier}`

This folder holds the Rust from which `binaries/` was compiled, written by {tool} for
the FMU with GUID `{guid}`:

- `Cargo.toml`: the `cdylib` crate `{identifier}`; it depends on `kanesim-fmi`, the FMI 2.0
  run-time in the kanesim source tree (folder `sim/fmi`), by the path the tree had on
  the machine that built the FMU;
- `src/lib.rs`: the model table with the start values, and the calculated parameters;
- `src/model.rs`: the module kanesim generated from the model's equations.

They document the binary. They are not C sources: `modelDescription.xml` lists no
`SourceFiles`, so an importer does not try to compile them. To rebuild the library,
export the model again with `kanesim fmu`.
"#
    )
}

/// `src/lib.rs`: the model table with the start values, and the calculated parameters.
pub fn lib_rs(
    model: &modeldsl::Model,
    starts: &FmuStarts,
    guid: &str,
) -> Result<String, EmitError> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "//! The FMU of model `{}`, written by `kanesim fmu`: the generated module, the\n\
         //! calculated parameters, and the table the `kanesim-fmi` run-time exports.\n",
        model.name
    );
    s.push_str(
        "// The model's names (parameters like `Mf`) and numbers (`3.1416`) as written.\n\
         #[allow(non_snake_case, clippy::approx_constant)]\nmod model;\n\n\
         /// The generated module's slice interface (`rhs_dyn`, `outputs_dyn`, …).\n\
         pub mod slices {\n    use super::model::*;\n    kanesim_fmi::slice_interface!();\n}\n\n",
    );
    s.push_str(&derived(model, starts)?);
    s.push_str(
        "/// The model table; `kanesim-fmi` links against this symbol (the `unsafe` of\n\
         /// `no_mangle` is only that promise: one symbol of this name in the library).\n\
         #[unsafe(no_mangle)]\n\
         pub static KANESIM_FMU_MODEL: kanesim_fmi::Model = kanesim_fmi::Model {\n",
    );
    let _ = writeln!(s, "    name: {:?},", model.name);
    let _ = writeln!(s, "    guid: {guid:?},");
    s.push_str("    n_speeds: model::N_SPEEDS,\n    n_outputs: model::N_OUTPUTS,\n");
    let _ = writeln!(s, "    param_starts: &[{}],", floats(&starts.params));
    let flags: Vec<String> = starts.calculated.iter().map(|c| c.to_string()).collect();
    let _ = writeln!(s, "    param_calculated: &[{}],", flags.join(", "));
    let _ = writeln!(s, "    input_starts: &[{}],", floats(&starts.inputs));
    let _ = writeln!(s, "    state_starts: &[{}],", floats(&starts.states));
    s.push_str("    derived,\n    rhs: slices::rhs_dyn,\n    outputs: slices::outputs_dyn,\n};\n");
    Ok(s)
}

/// `fn derived`: the calculated parameters recomputed from the others in model order,
/// each printed by the generated module's Rust printer (so `p[i] = …` computes what the
/// simulator's `modeldsl::eval_expr` computes), with the module's `sign` if they use it.
fn derived(model: &modeldsl::Model, starts: &FmuStarts) -> Result<String, EmitError> {
    let mut uses_sign = false;
    let mut body = String::new();
    for (i, p) in model.params.iter().enumerate() {
        if !starts.calculated[i] {
            continue;
        }
        let expr = p
            .expr
            .as_ref()
            .ok_or_else(|| EmitError::CalculatedWithoutExpression {
                param: p.name.clone(),
            })?;
        uses_sign |= ir_uses_sign(expr);
        let value = rust_tokens_ir(expr, &param_slot)?;
        let k = Literal::usize_unsuffixed(i);
        let _ = writeln!(body, "    // {}", rust_comment(&p.name));
        body.push_str(&statement(quote!(p[#k] = #value;))?);
    }
    let mut s = String::new();
    if uses_sign {
        s.push_str(&unparse(sign_fn_item())?);
        s.push('\n');
    }
    s.push_str("/// Recomputes the calculated parameters from the others, in model order.\n");
    s.push_str("#[allow(unused_variables)]\nfn derived(p: &mut [f64]) {\n");
    s.push_str(&body);
    s.push_str("}\n\n");
    Ok(s)
}

/// `p[i]`: where `derived` reads parameter `i`.
fn param_slot(s: Sym) -> TokenStream {
    let i = match s {
        Sym::Param(i) => Literal::u32_unsuffixed(i),
        // rust_tokens_ir prints no other symbol (it refuses the expression first)
        _ => Literal::u32_unsuffixed(u32::MAX),
    };
    quote!(p[#i])
}

/// Items formatted by prettyplease.
fn unparse(items: TokenStream) -> Result<String, EmitError> {
    let file: syn::File = syn::parse2(items).map_err(|e| EmitError::CodeDoesNotParse {
        message: e.to_string(),
    })?;
    Ok(prettyplease::unparse(&file))
}

/// One statement of `derived`'s body, formatted by prettyplease and indented as the body.
fn statement(stmt: TokenStream) -> Result<String, EmitError> {
    let text = unparse(quote!(fn derived() { #stmt }))?;
    let lines: Vec<&str> = text.lines().collect();
    let inner = lines.get(1..lines.len().saturating_sub(1)).unwrap_or(&[]);
    Ok(inner.iter().map(|l| format!("{l}\n")).collect())
}

/// Float literals that read back to the same bits.
fn floats(values: &[f64]) -> String {
    let v: Vec<String> = values.iter().map(|x| format!("{x:?}_f64")).collect();
    v.join(", ")
}
