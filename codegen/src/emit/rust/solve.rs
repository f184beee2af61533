//! The emitted solve of `M u' = f`: a model's [`SolvePlan`] as straight-line Rust, one
//! `let` per factor entry and per solve step, structural zeros of `M` skipped.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

use crate::tape::{FactorOp, SolvePlan};

fn ident(prefix: &str, a: usize) -> Ident {
    Ident::new(&format!("{prefix}_{a}"), Span::call_site())
}

fn ident2(prefix: &str, a: usize, b: usize) -> Ident {
    Ident::new(&format!("{prefix}_{a}_{b}"), Span::call_site())
}

fn index(a: usize) -> Literal {
    Literal::usize_unsuffixed(a)
}

/// `start − Σ products`, where `start` is `m[row][col]` if `from_mass`, else nothing.
fn difference(start: Option<TokenStream>, products: Vec<TokenStream>) -> TokenStream {
    match (start, products.split_first()) {
        (Some(s), _) => quote!(#s #(- #products)*),
        (None, Some((first, rest))) => quote!(-#first #(- #rest)*),
        (None, None) => quote!(0.0),
    }
}

fn mass_entry(from_mass: bool, row: usize, col: usize) -> Option<TokenStream> {
    let (r, c) = (index(row), index(col));
    from_mass.then(|| quote!(m[#r][#c]))
}

/// `text` as doc-comment lines of at most about 80 characters, each with a leading space.
fn wrap(text: &str) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split(' ') {
        match lines.last_mut() {
            Some(line) if line.len() + word.len() < 80 => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(format!(" {word}")),
        }
    }
    lines
}

/// The public function `solve(m, b) -> Result<[f64; N_SPEEDS], SingularMass>` of a generated
/// module, for the plan of its mass matrix; `speeds` names the speeds for its doc comment.
pub(super) fn emit_solve(plan: &SolvePlan, speeds: &[&str]) -> TokenStream {
    let mut body = factorisation(plan);
    body.extend(substitutions(plan));
    if plan.n() == 0 {
        body.push(quote!(let _ = (m, b);));
    }
    let xs = (0..plan.n()).map(|a| ident("x", a));
    let order: Vec<String> = plan
        .order()
        .iter()
        .map(|&a| match speeds.get(a) {
            Some(name) => format!("{a} (`{name}`)"),
            None => a.to_string(),
        })
        .collect();
    let order_doc = wrap(&format!(
        "Elimination order (fill-reducing, by speed index): {}; {} fill entries.",
        order.join(", "),
        plan.fill()
    ));
    quote! {
        /// Solves `m · u' = b` for the symmetric positive definite mass matrix `m` by an
        /// LDLᵀ factorisation unrolled for this model's mass-matrix pattern: entries of `m`
        /// that are structurally zero are never read, and only the factor entries they
        /// leave nonzero are computed.
        ///
        #(#[doc = #order_doc])*
        ///
        /// Names, by speed index: `d_a` is the pivot of speed `a` and `inv_d_a` its
        /// reciprocal; `l_a_b` the factor entry of speed `a` (eliminated later) and speed
        /// `b` (earlier), `u_a_b = l_a_b · d_b`; `w`, `y`, `x` solve `L w = b`, `D y = w`,
        /// `Lᵀ x = y`, and `x` is `u'`.
        ///
        /// `Err(SingularMass { speed: k })` if the pivot of speed `k` is not positive (zero,
        /// negative or NaN): the principal submatrix of `m` on speed `k` and the speeds
        /// eliminated before it is not positive definite, so neither is `m`.
        pub fn solve(m: &[[f64; N_SPEEDS]; N_SPEEDS], b: &[f64; N_SPEEDS]) -> Result<[f64; N_SPEEDS], SingularMass> {
            #(#body)*
            Ok([#(#xs),*])
        }
    }
}

/// The numeric factorisation: one `let` per factor entry and pivot, with the pivot test.
fn factorisation(plan: &SolvePlan) -> Vec<TokenStream> {
    let mut body = Vec::new();
    for op in plan.factor() {
        match op {
            FactorOp::OffDiagonal {
                row,
                col,
                from_mass,
                terms,
            } => {
                let (u, l) = (ident2("u", *row, *col), ident2("l", *row, *col));
                let inv = ident("inv_d", *col);
                let products = terms
                    .iter()
                    .map(|&k| {
                        let (uk, lk) = (ident2("u", *row, k), ident2("l", *col, k));
                        quote!(#uk * #lk)
                    })
                    .collect();
                let value = difference(mass_entry(*from_mass, *row, *col), products);
                body.push(quote! {
                    let #u = #value;
                    let #l = #u * #inv;
                });
            }
            FactorOp::Pivot {
                row,
                from_mass,
                terms,
            } => {
                let (d, inv, k) = (ident("d", *row), ident("inv_d", *row), index(*row));
                let products = terms
                    .iter()
                    .map(|&j| {
                        let (uj, lj) = (ident2("u", *row, j), ident2("l", *row, j));
                        quote!(#uj * #lj)
                    })
                    .collect();
                let value = difference(mass_entry(*from_mass, *row, *row), products);
                body.push(quote! {
                    let #d = #value;
                    if #d <= 0.0 || #d.is_nan() {
                        return Err(SingularMass { speed: #k });
                    }
                    let #inv = 1.0 / #d;
                });
            }
        }
    }
    body
}

/// The forward, diagonal and backward solves.
fn substitutions(plan: &SolvePlan) -> Vec<TokenStream> {
    let mut body = Vec::new();
    for st in plan.forward() {
        let (w, a) = (ident("w", st.target), index(st.target));
        let products = st
            .terms
            .iter()
            .map(|&k| {
                let (l, wk) = (ident2("l", st.target, k), ident("w", k));
                quote!(#l * #wk)
            })
            .collect();
        let value = difference(Some(quote!(b[#a])), products);
        body.push(quote!(let #w = #value;));
    }
    for &a in plan.order() {
        let (y, w, inv) = (ident("y", a), ident("w", a), ident("inv_d", a));
        body.push(quote!(let #y = #w * #inv;));
    }
    for st in plan.backward() {
        let (x, y) = (ident("x", st.target), ident("y", st.target));
        let products = st
            .terms
            .iter()
            .map(|&k| {
                let (l, xk) = (ident2("l", k, st.target), ident("x", k));
                quote!(#l * #xk)
            })
            .collect();
        let value = difference(Some(quote!(#y)), products);
        body.push(quote!(let #x = #value;));
    }
    body
}
