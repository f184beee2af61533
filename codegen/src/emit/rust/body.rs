//! The generated module's `outputs` and `switches`, and what every evaluation function
//! shares: the symbols it uses and how it unpacks them from its arguments.

use std::collections::HashSet;

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use super::super::Definition;
use super::super::EmitError;
use super::super::expr::{path, sign_fn_item, text, uses_sign};
use super::super::names::intermediate;
use super::{Module, index};
use crate::sym::walk::postorder;
use crate::sym::{Id, Node, Pool, Sym};

impl Module<'_> {
    /// Rust tokens for a dynamics expression of the intermediates' pool.
    pub(super) fn expr(&self, e: Id) -> TokenStream {
        let namer = self.z.dynamics_namer();
        self.rust(&self.z.pool, e, &|s| path(self.names.sym_ident(namer(s))))
    }

    /// Rust tokens for an output expression (its intermediates shown after the
    /// dynamics').
    fn output_expr(&self, e: Id) -> TokenStream {
        let namer = self.z.output_namer();
        self.rust(&self.z.pool, e, &|s| path(self.names.sym_ident(namer(s))))
    }

    /// `let z<k> = …;` for the dynamics' definition `i`.
    pub(super) fn dynamics_let(&self, i: usize) -> TokenStream {
        let d = &self.z.dynamics_defs()[i];
        let (z, rhs) = (intermediate(d.shown), self.expr(d.expr));
        quote!(let #z = #rhs;)
    }

    /// `let z<k> = …;` for each of the outputs' definitions, by their shown numbers.
    fn output_lets(&self) -> Vec<TokenStream> {
        self.z
            .output_defs()
            .iter()
            .map(|d| {
                let (z, rhs) = (intermediate(d.shown), self.output_expr(d.expr));
                quote!(let #z = #rhs;)
            })
            .collect()
    }
}

/// The symbols one generated function uses: what it unpacks from its arguments, and which
/// arguments it reads at all (an unread one is named `_t`, `_p`, …).
pub(super) struct Used {
    pub(super) syms: HashSet<Sym>,
}

impl Used {
    /// The symbols of `roots` (expressions of `pool`) as printed by `namer`, with those of
    /// the driven and dependent coordinates' values they need, transitively.
    pub(super) fn of(
        module: &Module,
        pool: &Pool,
        roots: &[Id],
        namer: &dyn Fn(Sym) -> Sym,
    ) -> Used {
        let mut used = Used::direct(pool, roots, namer);
        used.close(module);
        used
    }

    /// The symbols of `roots` (expressions of `pool`) as printed by `namer`.
    pub(super) fn direct(pool: &Pool, roots: &[Id], namer: &dyn Fn(Sym) -> Sym) -> Used {
        let mut syms: HashSet<Sym> = HashSet::new();
        for n in postorder(pool, roots) {
            if let Node::Sym(s) = pool.node(n) {
                syms.insert(namer(*s));
            }
        }
        Used { syms }
    }

    /// Adds the symbols of the driven and dependent coordinates' values that the symbols
    /// need, transitively.
    pub(super) fn close(&mut self, module: &Module) {
        let eq = module.eq;
        // A value may use coordinates whose values come earlier: later first, repeated
        // until nothing is added.
        loop {
            let before = self.syms.len();
            for &(j, e) in eq.coord_values.iter().rev() {
                if self.syms.contains(&Sym::Coord(j as u32)) {
                    self.syms.extend(eq.pool.free_syms(e));
                }
            }
            if self.syms.len() == before {
                break;
            }
        }
    }

    pub(super) fn has(&self, s: Sym) -> bool {
        self.syms.contains(&s)
    }

    fn any(&self, f: impl Fn(&Sym) -> bool) -> bool {
        self.syms.iter().any(f)
    }

    /// The argument's name: `name`, or `_name` when the function does not read it.
    fn arg(&self, name: &str, read: bool) -> Ident {
        let shown = if read {
            name.to_string()
        } else {
            format!("_{name}")
        };
        Ident::new(&shown, Span::call_site())
    }

    /// The names of the arguments `t`, `x`, `p` and `inputs`.
    pub(super) fn args(&self) -> [Ident; 4] {
        let x = self.any(|s| matches!(s, Sym::Coord(_) | Sym::Speed(_)));
        [
            self.arg("t", self.has(Sym::Time)),
            self.arg("x", x),
            self.arg("p", self.any(|s| matches!(s, Sym::Param(_)))),
            self.arg("inputs", self.any(|s| matches!(s, Sym::Input(_)))),
        ]
    }

    /// The name of the argument `udot`.
    fn udot_arg(&self) -> Ident {
        self.arg("udot", self.any(|s| matches!(s, Sym::SpeedDot(_))))
    }
}

/// The arguments a function reads unpacked into named locals: parameters, inputs, the
/// state (free coordinates, speeds) and speed derivatives; then the values of the driven
/// and dependent coordinates. Only what `used` names is bound.
pub(super) fn unpack(module: &Module, used: &Used) -> TokenStream {
    let m = &module.eq.model;
    let names = &module.names;
    let n = m.speeds.len();
    let params = (0..m.params.len())
        .filter(|&i| used.has(Sym::Param(i as u32)))
        .map(|i| {
            let (f, k) = (names.param(i), index(i));
            quote!(let #f = p[#k];)
        });
    let inputs = (0..m.inputs.len())
        .filter(|&i| used.has(Sym::Input(i as u32)))
        .map(|i| {
            let (f, k) = (names.input(i), index(i));
            quote!(let #f = inputs[#k];)
        });
    let coords = m
        .speeds
        .iter()
        .enumerate()
        .filter(|(_, s)| used.has(Sym::Coord(s.coord as u32)))
        .map(|(i, s)| {
            let (q, k) = (names.coord(s.coord), index(i));
            quote!(let #q = x[#k];)
        });
    let speeds = (0..n).filter(|&i| used.has(Sym::Speed(i as u32))).map(|i| {
        let (u, k) = (names.speed(i), index(n + i));
        quote!(let #u = x[#k];)
    });
    let speed_dots = (0..n)
        .filter(|&i| used.has(Sym::SpeedDot(i as u32)))
        .map(|i| {
            let (u, k) = (names.speed_dot(i), index(i));
            quote!(let #u = udot[#k];)
        });
    let values = module
        .eq
        .coord_values
        .iter()
        .filter(|&&(j, _)| used.has(Sym::Coord(j as u32)))
        .map(|&(j, e)| {
            let q = names.coord(j);
            let rhs = module.rust(&module.eq.pool, e, &|s| path(names.sym_ident(s)));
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

/// The `outputs` function, each output a named local.
pub(super) fn outputs(module: &mut Module) -> Result<TokenStream, EmitError> {
    let z = module.z;
    let mut roots: Vec<Id> = z.output_defs().iter().map(|d| d.expr).collect();
    roots.extend(z.outputs());
    let used = Used::of(module, &z.pool, &roots, &z.output_namer());
    let [t, x, p, inputs] = used.args();
    let udot = used.udot_arg();
    let unpack = unpack(module, &used);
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
        pub fn outputs(#t: f64, #x: &[f64; N_STATES], #udot: &[f64; N_SPEEDS], #p: &[f64; N_PARAMS], #inputs: &[f64; N_INPUTS]) -> [f64; N_OUTPUTS] {
            #unpack
            #(#lets)*
            #(#values)*
            [#(#names),*]
        }
    })
}

/// A function of the state that the module exports beside `rhs`: its name, the constant
/// counting its values, what it says of them, and its expressions with their
/// intermediates.
struct StateFunction<'a, N: Fn(Sym) -> Sym> {
    /// The function's name.
    name: &'static str,
    /// The constant holding the number of values.
    count: &'static str,
    /// The doc comment's paragraph (lines without the leading space).
    about: &'a [&'a str],
    /// What the doc comment says when there are no values.
    none: &'a str,
    /// The values in the equations' pool, for the doc comment.
    values: &'a [Id],
    /// The same, written with their intermediates.
    short: &'a [Id],
    /// The intermediates' definitions.
    defs: &'a [Definition],
    /// The symbol printed for each symbol.
    namer: N,
}

/// The `switches` function: the switching functions of the right-hand side, with their
/// intermediates (numbered after the outputs'), each documented in the language's
/// notation (a long one with the intermediates).
pub(super) fn switches(module: &Module) -> TokenStream {
    let (eq, z) = (module.eq, module.z);
    state_function(
        module,
        StateFunction {
            name: "switches",
            count: "N_SWITCHES",
            about: &[
                "The switching functions at one state: the right-hand side changes branch only",
                "where one of them changes sign (see `N_SWITCHES`). A long one is written with",
                "the intermediates defined in the body.",
            ],
            none: "The switching functions at one state: none, the right-hand side is smooth\n(`N_SWITCHES` is 0).",
            values: &eq.switches,
            short: z.switches(),
            defs: z.switch_defs(),
            namer: z.switch_namer(),
        },
    )
}

/// The `constraints` function: the residuals of the speed constraints, zero on them.
pub(super) fn constraints(module: &Module) -> TokenStream {
    let (eq, z) = (module.eq, module.z);
    let residuals = eq.constraint_residuals();
    state_function(
        module,
        StateFunction {
            name: "constraints",
            count: "N_CONSTRAINTS",
            about: &[
                "The residuals of the constraints at one state, zero on them: the speed",
                "constraints', then the configuration constraints' (see `N_CONSTRAINTS`,",
                "`DEPENDENT_SPEEDS` and `DEPENDENT_COORDINATES`). A long one is written with",
                "the intermediates defined in the body.",
            ],
            none: "The residuals of the speed constraints at one state: none, the model has no\nspeed constraints (`N_CONSTRAINTS` is 0).",
            values: &residuals,
            short: z.constraints(),
            defs: z.constraint_defs(),
            namer: z.constraint_namer(),
        },
    )
}

fn state_function<N: Fn(Sym) -> Sym>(module: &Module, f: StateFunction<N>) -> TokenStream {
    let z = module.z;
    let fn_name = Ident::new(f.name, Span::call_site());
    let count = Ident::new(f.count, Span::call_site());
    if f.values.is_empty() {
        let doc: Vec<String> = f.none.split('\n').map(|l| format!(" {l}")).collect();
        return quote! {
            #(#[doc = #doc])*
            pub fn #fn_name(_t: f64, _x: &[f64; N_STATES], _p: &[f64; N_PARAMS], _inputs: &[f64; N_INPUTS]) -> [f64; #count] {
                []
            }
        };
    }
    let namer = &f.namer;
    let mut roots: Vec<Id> = f.defs.iter().map(|d| d.expr).collect();
    roots.extend(f.short);
    let used = Used::of(module, &z.pool, &roots, namer);
    let [t, x, p, inputs] = used.args();
    let unpack = unpack(module, &used);
    let name = |s| module.names.sym(namer(s));
    let built = |s| path(module.names.sym_ident(namer(s)));
    let lets: Vec<TokenStream> = f
        .defs
        .iter()
        .map(|d| {
            let (v, rhs) = (intermediate(d.shown), module.rust(&z.pool, d.expr, &built));
            quote!(let #v = #rhs;)
        })
        .collect();
    let values: Vec<TokenStream> = f
        .short
        .iter()
        .map(|&g| module.rust(&z.pool, g, &built))
        .collect();
    let mut doc: Vec<String> = f.about.iter().map(|l| format!(" {l}")).collect();
    doc.push(String::new());
    let plain = |s| module.names.sym(s);
    let eq = module.eq;
    for (k, (&g, &short)) in f.values.iter().zip(f.short).enumerate() {
        let shown = if tree_size_within(&eq.pool, g, MAX_DOC_NODES) {
            text(&eq.pool, g, &|s| plain(s).to_string())
        } else {
            text(&z.pool, short, &|s| name(s).to_string())
        };
        doc.push(format!(" {k}. `{shown}`"));
    }
    quote! {
        #(#[doc = #doc])*
        pub fn #fn_name(#t: f64, #x: &[f64; N_STATES], #p: &[f64; N_PARAMS], #inputs: &[f64; N_INPUTS]) -> [f64; #count] {
            #unpack
            #(#lets)*
            [#(#values),*]
        }
    }
}

/// The most nodes (counted as a tree) of a switching function documented written out.
const MAX_DOC_NODES: usize = 40;

/// True if `e`, counted as a tree (a shared node once per use), has at most `cap` nodes.
fn tree_size_within(pool: &Pool, e: Id, cap: usize) -> bool {
    let mut size: std::collections::HashMap<Id, usize> = std::collections::HashMap::new();
    for n in postorder(pool, &[e]) {
        let kids = pool.node(n).children();
        let total = kids
            .iter()
            .fold(1usize, |acc, c| acc.saturating_add(size[c]))
            .min(cap + 1);
        size.insert(n, total);
    }
    size[&e] <= cap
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
    Some(sign_fn_item())
}
