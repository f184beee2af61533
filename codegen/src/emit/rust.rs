//! The Rust emitter: derived equations → a stand-alone, formatted Rust module.
//!
//! The module depends on nothing but `core`: constants naming the state, parameters,
//! inputs and outputs; a `Params` struct with the model's defaults; `terms` (kinematical
//! equations, mass matrix, forcing, with the common subexpressions as `let` bindings);
//! `solve` (`M u' = f` by an LDLᵀ factorisation unrolled for the model's mass-matrix
//! pattern, see [`crate::solve_plan`]); `rhs` (the state derivative); `outputs`; and slice
//! adapters for the registry.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{ToTokens, format_ident, quote};

use super::names::{Names, intermediate};
use super::solve;
use crate::kane::Equations;
use crate::solve_plan::SolvePlan;
use crate::sym::{Id, Pool, Sym, cse, rust_tokens};

/// Options for the Rust emitter.
#[derive(Clone, Debug)]
pub struct RustOptions {
    /// The model file's name as shown in the header (e.g. `models/pendulum.mdl`).
    pub source_file: String,
    /// A hash of the model file's text, shown in the header and exported.
    pub source_hash: u64,
}

/// FNV-1a 64-bit hash of a model's source text (stable across platforms and releases).
pub fn source_hash(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.as_bytes() {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn lit(x: f64) -> TokenStream {
    if x.is_finite() {
        let l = Literal::f64_unsuffixed(x);
        quote!(#l)
    } else if x.is_nan() {
        quote!(f64::NAN)
    } else if x > 0.0 {
        quote!(f64::INFINITY)
    } else {
        quote!(f64::NEG_INFINITY)
    }
}

fn usize_lit(n: usize) -> Literal {
    Literal::usize_unsuffixed(n)
}

/// Identifiers for every model symbol.
struct Idents {
    params: Vec<Ident>,
    inputs: Vec<Ident>,
    coords: Vec<Ident>,
    speeds: Vec<Ident>,
    speed_dots: Vec<Ident>,
}

impl Idents {
    fn new(eq: &Equations) -> Result<Idents, String> {
        let mut n = Names::new();
        let m = &eq.model;
        let params = m
            .params
            .iter()
            .map(|x| n.ident(&x.name))
            .collect::<Result<_, _>>()?;
        let inputs = m
            .inputs
            .iter()
            .map(|x| n.ident(&x.name))
            .collect::<Result<_, _>>()?;
        let coords = m
            .coords
            .iter()
            .map(|x| n.ident(&x.name))
            .collect::<Result<_, _>>()?;
        let speeds = m
            .speeds
            .iter()
            .map(|x| n.ident(&x.name))
            .collect::<Result<_, _>>()?;
        let speed_dots = m
            .speeds
            .iter()
            .map(|x| n.ident(&format!("{}_dot", x.name)))
            .collect::<Result<_, _>>()?;
        Ok(Idents {
            params,
            inputs,
            coords,
            speeds,
            speed_dots,
        })
    }

    fn of(&self, s: Sym) -> TokenStream {
        match s {
            Sym::Time => quote!(t),
            Sym::Param(i) => self.params[i as usize].clone().into_token_stream(),
            Sym::Input(i) => self.inputs[i as usize].clone().into_token_stream(),
            Sym::Coord(i) => self.coords[i as usize].clone().into_token_stream(),
            Sym::Speed(i) => self.speeds[i as usize].clone().into_token_stream(),
            Sym::SpeedDot(i) => self.speed_dots[i as usize].clone().into_token_stream(),
            Sym::Var(k) => intermediate(k).into_token_stream(),
        }
    }
}

/// `let` bindings for the common subexpressions of `roots`, and the rewritten roots.
fn bindings(pool: &mut Pool, roots: &[Id], ids: &Idents) -> (Vec<TokenStream>, Vec<TokenStream>) {
    let c = cse(pool, roots, 1);
    let name = |s: Sym| ids.of(s);
    let lets = c
        .defs
        .iter()
        .map(|&(v, e)| {
            let z = intermediate(v);
            let rhs = rust_tokens(pool, e, &name);
            quote!(let #z = #rhs;)
        })
        .collect();
    let outs = c
        .roots
        .iter()
        .map(|&e| rust_tokens(pool, e, &name))
        .collect();
    (lets, outs)
}

/// Emits the Rust module for `eq` as formatted source text.
pub fn emit_rust(eq: &Equations, opts: &RustOptions) -> Result<String, String> {
    let mut pool = eq.pool.clone();
    let m = &eq.model;
    let ids = Idents::new(eq)?;
    let n = m.speeds.len();
    let (np, ni, no, nc) = (
        m.params.len(),
        m.inputs.len(),
        m.outputs.len(),
        m.coords.len(),
    );
    let (n_l, nx_l, np_l, ni_l, no_l, nc_l) = (
        usize_lit(n),
        usize_lit(2 * n),
        usize_lit(np),
        usize_lit(ni),
        usize_lit(no),
        usize_lit(nc),
    );
    let name = &m.name;
    let file = &opts.source_file;
    let hash: Literal = format!("{:#018x}", opts.source_hash)
        .parse()
        .map_err(|_| "cannot format the source hash".to_string())?;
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

    // Parameters struct with named fields.
    let pfields = &ids.params;
    let pdocs: Vec<String> = m
        .params
        .iter()
        .map(|p| {
            let unit = p
                .unit
                .as_deref()
                .map(|u| format!(" (given in {u})"))
                .unwrap_or_default();
            match &p.doc {
                Some(d) => format!("{d}{unit}; SI value."),
                None => format!("Parameter `{}`{unit}; SI value.", p.name),
            }
        })
        .collect();
    let pidx: Vec<Literal> = (0..np).map(usize_lit).collect();
    let mut derived = Vec::new();
    for (i, p) in m.params.iter().enumerate() {
        if let Some(e) = &p.expr {
            let id = crate::kane::lower_plain(&mut pool, e);
            let rhs = rust_tokens(&pool, id, &|s| match s {
                Sym::Param(k) => {
                    let f = &ids.params[k as usize];
                    quote!(self.#f)
                }
                other => ids.of(other),
            });
            let f = &ids.params[i];
            derived.push(quote!(self.#f = #rhs;));
        }
    }

    // Unpacking of the arguments into named locals.
    let unpack_params: Vec<TokenStream> = (0..np)
        .map(|i| {
            let f = &ids.params[i];
            let k = usize_lit(i);
            quote!(let #f = p[#k];)
        })
        .collect();
    let unpack_inputs: Vec<TokenStream> = (0..ni)
        .map(|i| {
            let f = &ids.inputs[i];
            let k = usize_lit(i);
            quote!(let #f = inputs[#k];)
        })
        .collect();
    let mut unpack_state = Vec::new();
    for (i, s) in m.speeds.iter().enumerate() {
        let q = &ids.coords[s.coord];
        let k = usize_lit(i);
        unpack_state.push(quote!(let #q = x[#k];));
    }
    for i in 0..n {
        let u = &ids.speeds[i];
        let k = usize_lit(n + i);
        unpack_state.push(quote!(let #u = x[#k];));
    }
    let coord_lets: Vec<TokenStream> = eq
        .coord_values
        .iter()
        .map(|&(j, e)| {
            let q = &ids.coords[j];
            let rhs = rust_tokens(&pool, e, &|s| ids.of(s));
            quote!(let #q = #rhs;)
        })
        .collect();

    // Terms: qdot, M (upper), f with shared intermediates.
    let mut roots = eq.qdot.clone();
    for r in 0..n {
        roots.extend_from_slice(&eq.mass[r][r..]);
    }
    roots.extend_from_slice(&eq.forcing);
    let (lets, outs) = bindings(&mut pool, &roots, &ids);
    let qdot_out = &outs[..n];
    let mut mass_rows = Vec::new();
    let mut k = n;
    let mut upper = vec![vec![TokenStream::new(); n]; n];
    for (r, row) in upper.iter_mut().enumerate() {
        for entry in row.iter_mut().skip(r) {
            *entry = outs[k].clone();
            k += 1;
        }
    }
    for r in 0..n {
        let row: Vec<TokenStream> = (0..n)
            .map(|s| {
                if s >= r {
                    let idx = format_ident!("m{}_{}", r, s);
                    quote!(#idx)
                } else {
                    let idx = format_ident!("m{}_{}", s, r);
                    quote!(#idx)
                }
            })
            .collect();
        mass_rows.push(quote!([#(#row),*]));
    }
    let mut mass_lets = Vec::new();
    for (r, row) in upper.iter().enumerate() {
        for (s, e) in row.iter().enumerate().skip(r) {
            let idx = format_ident!("m{}_{}", r, s);
            mass_lets.push(quote!(let #idx = #e;));
        }
    }
    let forcing_out = &outs[k..];

    // Outputs.
    let (out_lets, out_vals) = bindings(&mut pool, &eq.outputs, &ids);
    let unpack_udot: Vec<TokenStream> = (0..n)
        .map(|i| {
            let u = &ids.speed_dots[i];
            let k = usize_lit(i);
            quote!(let #u = udot[#k];)
        })
        .collect();

    let solve_fn = solve::emit_solve(&SolvePlan::of(eq), &speed_names);

    let tokens = quote! {
        /// The model's name, from its `model` line.
        pub const NAME: &str = #name;
        /// The model file this code was generated from.
        pub const SOURCE_FILE: &str = #file;
        /// FNV-1a 64-bit hash of the model file's text.
        pub const SOURCE_HASH: u64 = #hash;
        /// Number of generalized speeds (and of free coordinates).
        pub const N_SPEEDS: usize = #n_l;
        /// Number of states: free coordinates, then speeds.
        pub const N_STATES: usize = #nx_l;
        /// Number of parameters.
        pub const N_PARAMS: usize = #np_l;
        /// Number of inputs.
        pub const N_INPUTS: usize = #ni_l;
        /// Number of outputs.
        pub const N_OUTPUTS: usize = #no_l;
        /// Number of coordinates of every kind (free, driven, dependent).
        pub const N_COORDS: usize = #nc_l;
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
        /// Default parameter values (SI).
        pub const PARAM_DEFAULTS: [f64; N_PARAMS] = [#(#param_defaults),*];
        /// Default input values (SI).
        pub const INPUT_DEFAULTS: [f64; N_INPUTS] = [#(#input_defaults),*];
        /// Initial state from the model file.
        pub const INITIAL_STATE: [f64; N_STATES] = [#(#init),*];

        /// The model's parameters, by name.
        #[derive(Clone, Debug, PartialEq)]
        pub struct Params {
            #(#[doc = #pdocs] pub #pfields: f64,)*
        }

        impl Default for Params {
            fn default() -> Self {
                Self::from_array(&PARAM_DEFAULTS)
            }
        }

        impl Params {
            /// Parameters from an array in `PARAMS` order.
            pub fn from_array(p: &[f64; N_PARAMS]) -> Self {
                Self { #(#pfields: p[#pidx],)* }
            }

            /// The parameters as an array in `PARAMS` order.
            pub fn to_array(&self) -> [f64; N_PARAMS] {
                [#(self.#pfields),*]
            }

            /// Recomputes every derived parameter from the ones it depends on.
            pub fn update_derived(&mut self) {
                #(#derived)*
            }
        }

        /// Kinematical equations, mass matrix and forcing at one state.
        #[derive(Clone, Debug, PartialEq)]
        pub struct Terms {
            /// Rates of the free coordinates.
            pub qdot: [f64; N_SPEEDS],
            /// The symmetric mass matrix.
            pub mass: [[f64; N_SPEEDS]; N_SPEEDS],
            /// The forcing vector: `mass · u' = forcing`.
            pub forcing: [f64; N_SPEEDS],
        }

        /// Evaluates the kinematical equations, mass matrix and forcing.
        pub fn terms(t: f64, x: &[f64; N_STATES], p: &[f64; N_PARAMS], inputs: &[f64; N_INPUTS]) -> Terms {
            #(#unpack_params)*
            #(#unpack_inputs)*
            #(#unpack_state)*
            #(#coord_lets)*
            #(#lets)*
            #(#mass_lets)*
            Terms {
                qdot: [#(#qdot_out),*],
                mass: [#(#mass_rows),*],
                forcing: [#(#forcing_out),*],
            }
        }

        /// The state derivative `[q', u']`; `Err(k)` if the mass matrix is not positive
        /// definite (the pivot of speed `k` was not positive, see `solve`).
        pub fn rhs(t: f64, x: &[f64; N_STATES], p: &[f64; N_PARAMS], inputs: &[f64; N_INPUTS], dx: &mut [f64; N_STATES]) -> Result<(), usize> {
            let terms = terms(t, x, p, inputs);
            let udot = solve(&terms.mass, &terms.forcing)?;
            dx[..N_SPEEDS].copy_from_slice(&terms.qdot);
            dx[N_SPEEDS..].copy_from_slice(&udot);
            Ok(())
        }

        /// The outputs at one state, given the speed derivatives `udot`.
        pub fn outputs(t: f64, x: &[f64; N_STATES], udot: &[f64; N_SPEEDS], p: &[f64; N_PARAMS], inputs: &[f64; N_INPUTS]) -> [f64; N_OUTPUTS] {
            #(#unpack_params)*
            #(#unpack_inputs)*
            #(#unpack_state)*
            #(#unpack_udot)*
            #(#coord_lets)*
            #(#out_lets)*
            [#(#out_vals),*]
        }

        #solve_fn

        /// `rhs` over slices (for the registry); `Err` on a size mismatch or a singular
        /// mass matrix.
        pub fn rhs_dyn(t: f64, x: &[f64], p: &[f64], inputs: &[f64], dx: &mut [f64]) -> Result<(), usize> {
            let (Ok(x), Ok(p), Ok(inputs), Ok(dx)) = (
                <&[f64; N_STATES]>::try_from(x),
                <&[f64; N_PARAMS]>::try_from(p),
                <&[f64; N_INPUTS]>::try_from(inputs),
                <&mut [f64; N_STATES]>::try_from(dx),
            ) else {
                return Err(usize::MAX);
            };
            rhs(t, x, p, inputs, dx)
        }

        /// `terms` over slices (for the registry): the mass matrix row-major.
        pub fn terms_dyn(t: f64, x: &[f64], p: &[f64], inputs: &[f64], qdot: &mut [f64], mass: &mut [f64], forcing: &mut [f64]) -> Result<(), usize> {
            let (Ok(x), Ok(p), Ok(inputs)) = (
                <&[f64; N_STATES]>::try_from(x),
                <&[f64; N_PARAMS]>::try_from(p),
                <&[f64; N_INPUTS]>::try_from(inputs),
            ) else {
                return Err(usize::MAX);
            };
            if qdot.len() != N_SPEEDS || forcing.len() != N_SPEEDS || mass.len() != N_SPEEDS * N_SPEEDS {
                return Err(usize::MAX);
            }
            let tm = terms(t, x, p, inputs);
            qdot.copy_from_slice(&tm.qdot);
            forcing.copy_from_slice(&tm.forcing);
            for (r, row) in tm.mass.iter().enumerate() {
                mass[r * N_SPEEDS..(r + 1) * N_SPEEDS].copy_from_slice(row);
            }
            Ok(())
        }

        /// `outputs` over slices (for the registry).
        pub fn outputs_dyn(t: f64, x: &[f64], udot: &[f64], p: &[f64], inputs: &[f64], out: &mut [f64]) -> Result<(), usize> {
            let (Ok(x), Ok(udot), Ok(p), Ok(inputs)) = (
                <&[f64; N_STATES]>::try_from(x),
                <&[f64; N_SPEEDS]>::try_from(udot),
                <&[f64; N_PARAMS]>::try_from(p),
                <&[f64; N_INPUTS]>::try_from(inputs),
            ) else {
                return Err(usize::MAX);
            };
            if out.len() != N_OUTPUTS {
                return Err(usize::MAX);
            }
            out.copy_from_slice(&outputs(t, x, udot, p, inputs));
            Ok(())
        }
    };
    let file_ast: syn::File =
        syn::parse2(tokens).map_err(|e| format!("emitted code does not parse: {e}"))?;
    let body = prettyplease::unparse(&file_ast);
    Ok(format!(
        "// Equations of motion of the model `{name}`, generated by kanesim's codegen from\n\
         // `{file}` (FNV-1a 64 hash {hash:#018x}). Do not edit: edit the model and rebuild.\n\n{body}",
        hash = opts.source_hash
    ))
}
