//! Expressions spliced into the generated module after it is parsed.
//!
//! The module's items are written as tokens and parsed once; the expressions of the
//! equations, by far the largest part, are built as `syn` trees directly
//! ([`crate::emit::expr::rust_syn`]) and stand in the tokens as placeholders,
//! `__kanesim_expr!(k)`, that [`Spliced::fill`] replaces after the parse. Tokens written
//! and parsed back cost most of the emitter's time for a large model; the printed module
//! is the same.

use proc_macro2::{Literal, TokenStream};
use quote::quote;
use syn::visit_mut::{self, VisitMut};

/// The macro name of a placeholder.
const PLACEHOLDER: &str = "__kanesim_expr";

/// The expressions placeholders stand for, by number.
#[derive(Default)]
pub(super) struct Spliced {
    exprs: Vec<Option<syn::Expr>>,
}

impl Spliced {
    /// Stores `e` and returns the placeholder that stands for it.
    pub(super) fn placeholder(&mut self, e: syn::Expr) -> TokenStream {
        let k = Literal::usize_unsuffixed(self.exprs.len());
        self.exprs.push(Some(e));
        let name = proc_macro2::Ident::new(PLACEHOLDER, proc_macro2::Span::call_site());
        quote!(#name!(#k))
    }

    /// Replaces every placeholder of `file` by its expression.
    pub(super) fn fill(mut self, file: &mut syn::File) {
        self.visit_file_mut(file);
        debug_assert!(
            self.exprs.iter().all(Option::is_none),
            "every placeholder is in the module once"
        );
    }
}

impl VisitMut for Spliced {
    fn visit_expr_mut(&mut self, e: &mut syn::Expr) {
        if let syn::Expr::Macro(m) = e
            && m.mac.path.is_ident(PLACEHOLDER)
        {
            let k: usize = m
                .mac
                .tokens
                .to_string()
                .parse()
                .expect("a placeholder holds its number");
            *e = self.exprs[k].take().expect("each placeholder once");
            return;
        }
        visit_mut::visit_expr_mut(self, e);
    }
}
