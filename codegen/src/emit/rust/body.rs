//! The generated module's two evaluation functions: `terms` (the kinematical equations,
//! the mass matrix and the forcing) and `outputs`, with the `Terms` struct.

use proc_macro2::TokenStream;
use quote::quote;

use super::super::expr::{SIGN_FN, rust_tokens, text, uses_sign};
use super::super::names::intermediate;
use super::{Module, index};
use crate::sym::Id;

impl Module<'_> {
    /// Rust tokens for an expression of the intermediates' pool.
    fn expr(&self, e: Id) -> TokenStream {
        rust_tokens(&self.z.pool, e, &|s| self.names.sym(s))
    }

    /// Rust tokens for an output expression (its intermediates shown after the
    /// dynamics').
    fn output_expr(&self, e: Id) -> TokenStream {
        let namer = self.z.output_namer();
        rust_tokens(&self.z.pool, e, &|s| self.names.sym(namer(s)))
    }

    /// `let z<k> = …;` for each of the dynamics' definitions.
    fn dynamics_lets(&self) -> Vec<TokenStream> {
        self.z
            .dynamics_defs()
            .iter()
            .map(|&(k, e)| {
                let (z, rhs) = (intermediate(k), self.expr(e));
                quote!(let #z = #rhs;)
            })
            .collect()
    }

    /// `let z<k> = …;` for each of the outputs' definitions, by their shown numbers.
    fn output_lets(&self) -> Vec<TokenStream> {
        self.z
            .output_defs()
            .iter()
            .map(|&(k, e)| {
                let z = intermediate(self.z.output_number(k));
                let rhs = self.output_expr(e);
                quote!(let #z = #rhs;)
            })
            .collect()
    }
}

/// The arguments unpacked into named locals: parameters, inputs, the state (free
/// coordinates, speeds) and, if `udot`, the speed derivatives; then the values of the
/// driven and dependent coordinates.
fn unpack(module: &Module, udot: bool) -> TokenStream {
    let m = &module.eq.model;
    let names = &module.names;
    let n = m.speeds.len();
    let params = (0..m.params.len()).map(|i| {
        let (f, k) = (names.param(i), index(i));
        quote!(let #f = p[#k];)
    });
    let inputs = (0..m.inputs.len()).map(|i| {
        let (f, k) = (names.input(i), index(i));
        quote!(let #f = inputs[#k];)
    });
    let coords = m.speeds.iter().enumerate().map(|(i, s)| {
        let (q, k) = (names.coord(s.coord), index(i));
        quote!(let #q = x[#k];)
    });
    let speeds = (0..n).map(|i| {
        let (u, k) = (names.speed(i), index(n + i));
        quote!(let #u = x[#k];)
    });
    let speed_dots = (0..n).filter(|_| udot).map(|i| {
        let (u, k) = (names.speed_dot(i), index(i));
        quote!(let #u = udot[#k];)
    });
    let values = module.eq.coord_values.iter().map(|&(j, e)| {
        let q = names.coord(j);
        let rhs = rust_tokens(&module.eq.pool, e, &|s| names.sym(s));
        quote!(let #q = #rhs;)
    });
    quote! {
        #(#params)*
        #(#inputs)*
        #(#coords)*
        #(#speeds)*
        #(#speed_dots)*
        #(#values)*
    }
}

/// The mass matrix: its nonzero entries on and above the diagonal, row by row, and the
/// mirror of the upper triangle; structural zeros stay `0.0`.
fn mass_matrix(module: &Module) -> TokenStream {
    let n = module.eq.model.speeds.len();
    let z = module.z;
    let mut entries = Vec::new();
    let mut off_diagonal = false;
    for r in 0..n {
        for s in r..n {
            let e = z.mass(r, s);
            if z.pool.is_zero(e) {
                continue;
            }
            off_diagonal |= s > r;
            let (ri, si, rhs) = (index(r), index(s), module.expr(e));
            entries.push(quote!(mass[#ri][#si] = #rhs;));
        }
    }
    if entries.is_empty() {
        return quote!(let mass = [[0.0; N_SPEEDS]; N_SPEEDS];);
    }
    let mirror = off_diagonal.then(|| {
        quote! {
            for r in 1..N_SPEEDS {
                for s in 0..r {
                    mass[r][s] = mass[s][r];
                }
            }
        }
    });
    quote! {
        let mut mass = [[0.0; N_SPEEDS]; N_SPEEDS];
        #(#entries)*
        #mirror
    }
}

/// `let f_<speed> = …;` for each forcing entry, and the names in speed order.
fn forcing(module: &mut Module) -> Result<(Vec<TokenStream>, Vec<TokenStream>), String> {
    let mut lets = Vec::new();
    let mut names = Vec::new();
    for (i, s) in module.eq.model.speeds.iter().enumerate() {
        let f = module.names.alloc.ident(&format!("f_{}", s.name))?;
        let rhs = module.expr(module.z.forcing()[i]);
        lets.push(quote!(let #f = #rhs;));
        names.push(quote!(#f));
    }
    Ok((lets, names))
}

/// The `Terms` struct and the `terms` function.
pub(super) fn terms(module: &mut Module) -> Result<TokenStream, String> {
    let unpack = unpack(module, false);
    let lets = module.dynamics_lets();
    let qdot: Vec<TokenStream> = module.z.qdot().iter().map(|&e| module.expr(e)).collect();
    let mass = mass_matrix(module);
    let (forcing_lets, forcing) = forcing(module)?;
    Ok(quote! {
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

        /// Evaluates the kinematical equations, the mass matrix (row and column `i` belong
        /// to speed `SPEEDS[i]`) and the forcing (`f_<speed>`, the entry of each speed).
        pub fn terms(t: f64, x: &[f64; N_STATES], p: &[f64; N_PARAMS], inputs: &[f64; N_INPUTS]) -> Terms {
            #unpack
            #(#lets)*
            let qdot = [#(#qdot),*];
            #mass
            #(#forcing_lets)*
            Terms {
                qdot,
                mass,
                forcing: [#(#forcing),*],
            }
        }
    })
}

/// The `outputs` function, each output a named local.
pub(super) fn outputs(module: &mut Module) -> Result<TokenStream, String> {
    let unpack = unpack(module, true);
    let lets = module.output_lets();
    let mut values = Vec::new();
    let mut names = Vec::new();
    for (o, &e) in module.eq.model.outputs.iter().zip(module.z.outputs()) {
        let y = module.names.alloc.ident(&format!("y_{}", o.name))?;
        let rhs = module.output_expr(e);
        values.push(quote!(let #y = #rhs;));
        names.push(y);
    }
    Ok(quote! {
        /// The outputs at one state, given the speed derivatives `udot` (`y_<output>`, in
        /// `OUTPUTS` order).
        pub fn outputs(t: f64, x: &[f64; N_STATES], udot: &[f64; N_SPEEDS], p: &[f64; N_PARAMS], inputs: &[f64; N_INPUTS]) -> [f64; N_OUTPUTS] {
            #unpack
            #(#lets)*
            #(#values)*
            [#(#names),*]
        }
    })
}

/// The `switches` function: the switching functions of the right-hand side, each
/// documented in the language's notation.
pub(super) fn switches(module: &Module) -> TokenStream {
    let eq = module.eq;
    if eq.switches.is_empty() {
        return quote! {
            /// The switching functions at one state: none, the right-hand side is smooth
            /// (`N_SWITCHES` is 0).
            pub fn switches(t: f64, x: &[f64; N_STATES], p: &[f64; N_PARAMS], inputs: &[f64; N_INPUTS]) -> [f64; N_SWITCHES] {
                []
            }
        };
    }
    let unpack = unpack(module, false);
    let name = |s| module.names.sym(s);
    let values: Vec<TokenStream> = eq
        .switches
        .iter()
        .map(|&g| rust_tokens(&eq.pool, g, &name))
        .collect();
    let mut doc = vec![
        " The switching functions at one state: the right-hand side changes branch only"
            .to_string(),
        " where one of them changes sign (see `N_SWITCHES`).".to_string(),
    ];
    doc.push(String::new());
    for (k, &g) in eq.switches.iter().enumerate() {
        let shown = text(&eq.pool, g, &|s| name(s).to_string());
        doc.push(format!(" {k}. `{shown}`"));
    }
    quote! {
        #(#[doc = #doc])*
        pub fn switches(t: f64, x: &[f64; N_STATES], p: &[f64; N_PARAMS], inputs: &[f64; N_INPUTS]) -> [f64; N_SWITCHES] {
            #unpack
            [#(#values),*]
        }
    }
}

/// The module's `sign` (0 at 0, unlike `f64::signum`), if its expressions use `sign`.
pub(super) fn sign_fn(module: &Module) -> Option<TokenStream> {
    let eq = module.eq;
    let mut roots: Vec<Id> = eq.qdot.clone();
    roots.extend(eq.mass.iter().flatten());
    roots.extend(&eq.forcing);
    roots.extend(&eq.outputs);
    roots.extend(&eq.switches);
    roots.extend(eq.coord_values.iter().map(|&(_, e)| e));
    if !uses_sign(&eq.pool, &roots) {
        return None;
    }
    let f = proc_macro2::Ident::new(SIGN_FN, proc_macro2::Span::call_site());
    Some(quote! {
        /// The sign of `x`: 1 if positive, -1 if negative, 0 at zero (where `f64::signum`
        /// gives 1), NaN for NaN.
        fn #f(x: f64) -> f64 {
            if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                x
            }
        }
    })
}
