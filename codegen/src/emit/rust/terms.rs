//! The generated module's `terms` (the kinematical equations, the mass matrix and the
//! forcing, with the `Terms` struct), emitted as three functions: `terms` itself, with the
//! intermediates that the kinematical equations use or that the mass matrix and the
//! forcing share, and `mass_matrix` and `forcing`, each with the intermediates only it
//! uses. What they share is passed by name in the module's `Shared` struct (those
//! intermediates, and the driven and dependent coordinates' values), read as
//! `shared.z12`. Every intermediate
//! is still computed once, by the same expression, so the numbers are those of one
//! function. The helpers are `#[inline(never)]`: compiled on their own, calibre3's
//! right-hand side was faster than as one function (or with the helpers inlined), in a
//! side-by-side timing of both modules in one process.

use std::collections::HashMap;

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use super::super::EmitError;
use super::super::expr::path;
use super::super::names::intermediate;
use super::body::{Used, unpack};
use super::{Module, index};
use crate::sym::walk::postorder;
use crate::sym::{Id, Node, Sym};

/// A definition used by the kinematical equations.
const QDOT: u8 = 1;
/// A definition used by the mass matrix.
const MASS: u8 = 2;
/// A definition used by the forcing.
const FORCING: u8 = 4;

/// The shown numbers of the intermediates that `roots` print directly.
fn refs(module: &Module, roots: &[Id]) -> Vec<u32> {
    let z = module.z;
    let namer = z.dynamics_namer();
    let mut out = Vec::new();
    for n in postorder(&z.pool, roots) {
        if let Node::Sym(s) = z.pool.node(n)
            && let Sym::Var(k) = namer(*s)
        {
            out.push(k);
        }
    }
    out
}

/// The mass matrix's nonzero entries on and above the diagonal, row by row.
fn mass_entries(module: &Module) -> Vec<(usize, usize, Id)> {
    let z = module.z;
    let n = module.eq.model.speeds.len();
    (0..n)
        .flat_map(|r| (r..n).map(move |s| (r, s, z.mass(r, s))))
        .filter(|&(_, _, e)| !z.pool.is_zero(e))
        .collect()
}

/// Which parts (`QDOT`, `MASS`, `FORCING`) use each dynamics definition, directly or
/// through later definitions, in `dynamics_defs` order.
fn users(module: &Module, pos: &HashMap<u32, usize>) -> Vec<u8> {
    let z = module.z;
    let defs = z.dynamics_defs();
    let mut users = vec![0u8; defs.len()];
    let mass: Vec<Id> = mass_entries(module).iter().map(|e| e.2).collect();
    for (roots, part) in [(z.qdot(), QDOT), (&mass[..], MASS), (z.forcing(), FORCING)] {
        for k in refs(module, roots) {
            users[pos[&k]] |= part;
        }
    }
    // A definition uses only earlier ones: latest first.
    for i in (0..defs.len()).rev() {
        if users[i] != 0 {
            for k in refs(module, &[defs[i].expr]) {
                users[pos[&k]] |= users[i];
            }
        }
    }
    users
}

/// One of the helper functions: its own definitions (indices into `dynamics_defs`),
/// its results' expressions, and what it reads from `Shared` (shown symbols, in the
/// struct's order).
struct Part {
    defs: Vec<usize>,
    roots: Vec<Id>,
    used: Used,
    shared: Vec<Sym>,
}

impl Part {
    /// The part of the definitions used only by `part`, computing `roots`; `top` says
    /// which definitions `terms` computes.
    fn new(module: &Module, users: &[u8], part: u8, roots: Vec<Id>, top: &[bool]) -> Part {
        let z = module.z;
        let defs: Vec<usize> = (0..users.len()).filter(|&i| users[i] == part).collect();
        let mut all: Vec<Id> = defs.iter().map(|&i| z.dynamics_defs()[i].expr).collect();
        all.extend(&roots);
        let mut used = Used::direct(&z.pool, &all, &z.dynamics_namer());
        let pos = positions(module);
        let is_value = |j: u32| module.eq.coord_values.iter().any(|&(c, _)| c as u32 == j);
        let in_shared = |s: &Sym| match *s {
            Sym::Var(k) => top[pos[&k]],
            Sym::Coord(j) => is_value(j),
            _ => false,
        };
        let shared: Vec<Sym> = shared_order(module, top)
            .into_iter()
            .filter(|s| used.syms.contains(s))
            .collect();
        used.syms.retain(|s| !in_shared(s));
        Part {
            defs,
            roots,
            used,
            shared,
        }
    }

    /// `(parameters, arguments)` of the helper's signature and call: `shared` if it reads
    /// the struct, then `t`, `x`, `p` and `inputs` if it reads them.
    fn signature(&self) -> (Vec<TokenStream>, Vec<TokenStream>) {
        let (mut params, mut args) = (Vec::new(), Vec::new());
        if !self.shared.is_empty() {
            params.push(quote!(shared: &Shared));
            args.push(quote!(&shared));
        }
        let [t, x, p, inputs] = self.used.args();
        let kinds = [
            (t, quote!(f64)),
            (x, quote!(&[f64; N_STATES])),
            (p, quote!(&[f64; N_PARAMS])),
            (inputs, quote!(&[f64; N_INPUTS])),
        ];
        for (name, ty) in kinds {
            if !name.to_string().starts_with('_') {
                params.push(quote!(#name: #ty));
                args.push(quote!(#name));
            }
        }
        (params, args)
    }

    /// A dynamics expression as the helper prints it: what it reads from `Shared` as
    /// `shared.<name>`.
    fn expr(&self, module: &Module, e: Id) -> TokenStream {
        let namer = module.z.dynamics_namer();
        let shared = Ident::new("shared", Span::call_site());
        let name = |s: Sym| {
            let s = namer(s);
            let n = module.names.sym_ident(s);
            if self.shared.contains(&s) {
                syn::Expr::Field(syn::ExprField {
                    attrs: Vec::new(),
                    base: Box::new(path(shared.clone())),
                    dot_token: Default::default(),
                    member: syn::Member::Named(n),
                })
            } else {
                path(n)
            }
        };
        module.rust(&module.z.pool, e, &name)
    }

    /// The helper's first lines: what it unpacks from its arguments, its definitions.
    fn prologue(&self, module: &Module) -> TokenStream {
        let unpack = unpack(module, &self.used);
        let defs = module.z.dynamics_defs();
        let own = self.defs.iter().map(|&i| {
            let (z, rhs) = (intermediate(defs[i].shown), self.expr(module, defs[i].expr));
            quote!(let #z = #rhs;)
        });
        quote! {
            #unpack
            #(#own)*
        }
    }
}

/// Shown number of each dynamics definition → its index in `dynamics_defs`.
fn positions(module: &Module) -> HashMap<u32, usize> {
    let defs = module.z.dynamics_defs();
    defs.iter().enumerate().map(|(i, d)| (d.shown, i)).collect()
}

/// Every symbol that `Shared` may hold, in its order: the driven and dependent
/// coordinates (in the order of their values), then the definitions `terms` computes.
fn shared_order(module: &Module, top: &[bool]) -> Vec<Sym> {
    let values = module
        .eq
        .coord_values
        .iter()
        .map(|&(j, _)| Sym::Coord(j as u32));
    let defs = module.z.dynamics_defs().iter().enumerate();
    let defs = defs
        .filter(|&(i, _)| top[i])
        .map(|(_, d)| Sym::Var(d.shown));
    values.chain(defs).collect()
}

/// The `mass_matrix` function: row by row, its nonzero entries on and above the diagonal,
/// then each nonzero entry above the diagonal copied below it; structural zeros stay
/// `0.0`.
fn mass_fn(module: &Module, part: &Part) -> TokenStream {
    let (params, _) = part.signature();
    let prologue = part.prologue(module);
    let mut entries = Vec::new();
    let mut mirrors = Vec::new();
    for (r, s, e) in mass_entries(module) {
        let (ri, si, rhs) = (index(r), index(s), part.expr(module, e));
        entries.push(quote!(mass[#ri][#si] = #rhs;));
        if s > r {
            mirrors.push(quote!(mass[#si][#ri] = mass[#ri][#si];));
        }
    }
    let mass = if entries.is_empty() {
        quote!(_mass)
    } else {
        quote!(mass)
    };
    quote! {
        /// The mass matrix of `terms` (row and column `i` belong to speed `SPEEDS[i]`)
        /// into `mass`, whose structural zeros are left as they are (zero).
        #[inline(never)]
        fn mass_matrix(#(#params,)* #mass: &mut [[f64; N_SPEEDS]; N_SPEEDS]) {
            #prologue
            #(#entries)*
            #(#mirrors)*
        }
    }
}

/// The `forcing` function: `f_<speed>`, the entry of each speed, in speed order.
fn forcing_fn(module: &mut Module, part: &Part) -> Result<TokenStream, EmitError> {
    let (params, _) = part.signature();
    let prologue = part.prologue(module);
    let mut lets = Vec::new();
    let mut names = Vec::new();
    for (i, s) in module.eq.model.speeds.iter().enumerate() {
        let f = module.names.alloc.ident(&format!("f_{}", s.name))?;
        let rhs = part.expr(module, part.roots[i]);
        lets.push(quote!(let #f = #rhs;));
        names.push(quote!(#f));
    }
    Ok(quote! {
        /// The forcing vector of `terms` (`mass · u' = forcing`) into `forcing`.
        #[inline(never)]
        fn forcing(#(#params,)* forcing: &mut [f64; N_SPEEDS]) {
            #prologue
            #(#lets)*
            *forcing = [#(#names),*];
        }
    })
}

/// The `Terms` struct, the `terms` function, `Shared`, `mass_matrix` and `forcing`.
pub(super) fn terms(module: &mut Module) -> Result<TokenStream, EmitError> {
    let z = module.z;
    let pos = positions(module);
    let users = users(module, &pos);
    // terms computes what the kinematical equations use, what both helpers use, and
    // (never expected) what nothing uses
    let top: Vec<bool> = users.iter().map(|&u| u != MASS && u != FORCING).collect();
    let mass_roots = mass_entries(module).iter().map(|e| e.2).collect();
    let mass = Part::new(module, &users, MASS, mass_roots, &top);
    let forcing = Part::new(module, &users, FORCING, z.forcing().to_vec(), &top);
    let shared: Vec<Sym> = shared_order(module, &top)
        .into_iter()
        .filter(|s| mass.shared.contains(s) || forcing.shared.contains(s))
        .collect();
    let mut roots: Vec<Id> = (0..top.len())
        .filter(|&i| top[i])
        .map(|i| z.dynamics_defs()[i].expr)
        .collect();
    roots.extend(z.qdot());
    let mut used = Used::direct(&z.pool, &roots, &z.dynamics_namer());
    used.syms
        .extend(shared.iter().filter(|s| matches!(s, Sym::Coord(_))));
    used.close(module);
    // terms reads an argument if it or a helper it passes the argument to does
    let mut reads = Used::direct(&z.pool, &[], &z.dynamics_namer());
    for u in [&used, &mass.used, &forcing.used] {
        reads.syms.extend(u.syms.iter().copied());
    }
    let [t, x, p, inputs] = reads.args();
    let unpack = unpack(module, &used);
    let top_lets: Vec<TokenStream> = (0..top.len())
        .filter(|&i| top[i])
        .map(|i| module.dynamics_let(i))
        .collect();
    let qdot: Vec<TokenStream> = z.qdot().iter().map(|&e| module.expr(e)).collect();
    let fields: Vec<TokenStream> = shared.iter().map(|&s| module.names.sym(s)).collect();
    let (shared_struct, shared_let) = if fields.is_empty() {
        (quote!(), quote!())
    } else {
        (
            quote! {
                /// What `terms` computes for both `mass_matrix` and `forcing`: the driven
                /// and dependent coordinates and the intermediates they share.
                #[derive(Clone, Copy)]
                struct Shared { #(#fields: f64,)* }
            },
            quote!(let shared = Shared { #(#fields,)* };),
        )
    };
    let (_, mass_args) = mass.signature();
    let (_, forcing_args) = forcing.signature();
    let mass_fn = mass_fn(module, &mass);
    let forcing_fn = forcing_fn(module, &forcing)?;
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
        /// to speed `SPEEDS[i]`, see `mass_matrix`) and the forcing (`f_<speed>`, the entry
        /// of each speed, see `forcing`).
        pub fn terms(#t: f64, #x: &[f64; N_STATES], #p: &[f64; N_PARAMS], #inputs: &[f64; N_INPUTS]) -> Terms {
            #unpack
            #(#top_lets)*
            let qdot = [#(#qdot),*];
            #shared_let
            let mut terms = Terms {
                qdot,
                mass: [[0.0; N_SPEEDS]; N_SPEEDS],
                forcing: [0.0; N_SPEEDS],
            };
            mass_matrix(#(#mass_args,)* &mut terms.mass);
            forcing(#(#forcing_args,)* &mut terms.forcing);
            terms
        }

        #shared_struct
        #mass_fn
        #forcing_fn
    })
}
