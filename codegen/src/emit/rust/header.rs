//! The generated module's constants: its name and source, sizes, the names of the state,
//! parameters, inputs and outputs, and their defaults (each parameter and input
//! documented on the defaults).

use modeldsl::Model;
use proc_macro2::{Literal, TokenStream};
use quote::quote;

use super::{Module, index, lit};
use crate::emit::EmitError;
use crate::emit::escape::rust_comment;

/// How a value's unit is described: the model file's unit if it is already SI, else that
/// the value has been converted.
fn unit_note(unit: Option<&str>) -> Option<String> {
    let u = unit?;
    Some(match modeldsl::unit_factor(u) {
        Some(1.0) => u.to_string(),
        _ => format!("SI; the model file gives {u}"),
    })
}

/// One doc line for a parameter or input: ``- `name` (unit): description.``
/// The unit and the description are the model file's text, written as one comment line.
fn doc_line(name: &str, note: Option<String>, doc: Option<&str>) -> String {
    let note = note
        .map(|n| format!(" ({})", rust_comment(&n)))
        .unwrap_or_default();
    match doc {
        Some(d) if !d.is_empty() => format!(" - `{name}`{note}: {}.", rust_comment(d)),
        _ => format!(" - `{name}`{note}."),
    }
}

/// The doc comment of `PARAM_DEFAULTS`: every parameter with its unit and description.
fn param_docs(m: &Model) -> Vec<String> {
    let mut lines = vec![
        " Default parameter values (SI), in `PARAMS` order:".to_string(),
        String::new(),
    ];
    for p in &m.params {
        let note = match &p.expr {
            Some(_) => Some("derived from other parameters".to_string()),
            None => unit_note(p.unit.as_deref()),
        };
        lines.push(doc_line(&p.name, note, p.doc.as_deref()));
    }
    lines
}

/// The doc comment of `INPUT_DEFAULTS`: every input with its unit and description.
fn input_docs(m: &Model) -> Vec<String> {
    if m.inputs.is_empty() {
        return vec![" Default input values (SI): the model has no inputs.".to_string()];
    }
    let mut lines = vec![
        " Default input values (SI), in `INPUTS` order:".to_string(),
        String::new(),
    ];
    for i in &m.inputs {
        lines.push(doc_line(
            &i.name,
            unit_note(i.unit.as_deref()),
            i.doc.as_deref(),
        ));
    }
    lines
}

/// The module's constants.
pub(super) fn constants(module: &Module) -> Result<TokenStream, EmitError> {
    let m = &module.eq.model;
    let n = m.speeds.len();
    let n_speeds = index(n);
    let n_states = index(2 * n);
    let n_params = index(m.params.len());
    let n_inputs = index(m.inputs.len());
    let n_outputs = index(m.outputs.len());
    let n_coords = index(m.coords.len());
    let n_switches = index(module.eq.switches.len());
    let eq = module.eq;
    let n_constraints = index(eq.speed_constraints.len() + eq.configuration_constraints.len());
    let n_dependent = index(eq.speed_constraints.len());
    let dependent: Vec<Literal> = eq
        .speed_constraints
        .iter()
        .map(|c| index(c.dependent))
        .collect();
    let n_determined = index(eq.configuration_constraints.len());
    let determined: Vec<Literal> = eq
        .configuration_constraints
        .iter()
        .map(|c| match m.coords[c.coordinate].kind {
            modeldsl::CoordKind::Free { speed } => index(speed),
            _ => unreachable!("a configuration constraint determines a free coordinate"),
        })
        .collect();
    let name = &m.name;
    let file = &module.opts.source_file;
    let hash: Literal = format!("{:#018x}", module.opts.source_hash)
        .parse()
        .map_err(|_| EmitError::SourceHash)?;
    let free_names: Vec<&str> = m
        .speeds
        .iter()
        .map(|s| m.coords[s.coord].name.as_str())
        .collect();
    let speed_names: Vec<&str> = m.speeds.iter().map(|s| s.name.as_str()).collect();
    let param_names: Vec<&str> = m.params.iter().map(|p| p.name.as_str()).collect();
    let input_names: Vec<&str> = m.inputs.iter().map(|p| p.name.as_str()).collect();
    let output_names: Vec<&str> = m.outputs.iter().map(|p| p.name.as_str()).collect();
    let param_defaults: Vec<TokenStream> = m.params.iter().map(|p| lit(p.value)).collect();
    let input_defaults: Vec<TokenStream> = m.inputs.iter().map(|p| lit(p.value)).collect();
    let mut init: Vec<TokenStream> = m
        .speeds
        .iter()
        .map(|s| lit(m.coords[s.coord].init))
        .collect();
    init.extend(m.speeds.iter().map(|s| lit(s.init)));
    let (pdocs, idocs) = (param_docs(m), input_docs(m));
    Ok(quote! {
        /// The model's name, from its `model` line.
        pub const NAME: &str = #name;
        /// The model file this code was generated from.
        pub const SOURCE_FILE: &str = #file;
        /// FNV-1a 64-bit hash of the model file's text.
        pub const SOURCE_HASH: u64 = #hash;
        /// Number of generalized speeds (and of free coordinates).
        pub const N_SPEEDS: usize = #n_speeds;
        /// Number of states: free coordinates, then speeds.
        pub const N_STATES: usize = #n_states;
        /// Number of parameters.
        pub const N_PARAMS: usize = #n_params;
        /// Number of inputs.
        pub const N_INPUTS: usize = #n_inputs;
        /// Number of outputs.
        pub const N_OUTPUTS: usize = #n_outputs;
        /// Number of coordinates of every kind (free, driven, dependent).
        pub const N_COORDS: usize = #n_coords;
        /// Number of switching functions (see `switches`); 0 for a smooth right-hand side.
        pub const N_SWITCHES: usize = #n_switches;
        /// Number of constraint residuals (see `constraints`): one per speed constraint (the
        /// model's own, then the configuration constraints' time derivatives), then one per
        /// configuration constraint; 0 for a model without constraints.
        pub const N_CONSTRAINTS: usize = #n_constraints;
        /// The speed each speed constraint eliminates (indices into `SPEEDS`): it stays a
        /// state, its derivative follows from the constraint's.
        pub const DEPENDENT_SPEEDS: [usize; #n_dependent] = [#(#dependent),*];
        /// The coordinate each configuration constraint determines (indices into
        /// `COORDINATES`): it stays a state, solved from the constraint initially.
        pub const DEPENDENT_COORDINATES: [usize; #n_determined] = [#(#determined),*];
        /// Names of the free coordinates, in state order.
        pub const COORDINATES: [&str; N_SPEEDS] = [#(#free_names),*];
        /// Names of the generalized speeds, in state order.
        pub const SPEEDS: [&str; N_SPEEDS] = [#(#speed_names),*];
        /// Names of the parameters.
        pub const PARAMS: [&str; N_PARAMS] = [#(#param_names),*];
        /// Names of the inputs.
        pub const INPUTS: [&str; N_INPUTS] = [#(#input_names),*];
        /// Names of the outputs.
        pub const OUTPUTS: [&str; N_OUTPUTS] = [#(#output_names),*];
        #(#[doc = #pdocs])*
        pub const PARAM_DEFAULTS: [f64; N_PARAMS] = [#(#param_defaults),*];
        #(#[doc = #idocs])*
        pub const INPUT_DEFAULTS: [f64; N_INPUTS] = [#(#input_defaults),*];
        /// Initial state from the model file.
        pub const INITIAL_STATE: [f64; N_STATES] = [#(#init),*];
    })
}
