//! The generated module's sine and cosine: the items of `codegen/src/trig.rs` (the
//! polynomial `sin_cos` the tape evaluator also uses), copied into every module that
//! calls `sin` or `cos`, with only the entry points it calls.

use std::collections::BTreeSet;

use syn::visit::Visit;

/// The source of the sine and cosine shared with the tape evaluator.
const SOURCE: &str = include_str!("../../trig.rs");

/// The names of the plain functions `file` calls (`sin(x)`, not `x.sin()`).
struct Calls(BTreeSet<String>);

impl<'ast> Visit<'ast> for Calls {
    fn visit_expr_call(&mut self, call: &'ast syn::ExprCall) {
        if let syn::Expr::Path(p) = &*call.func
            && let Some(id) = p.path.get_ident()
        {
            self.0.insert(id.to_string());
        }
        syn::visit::visit_expr_call(self, call);
    }
}

/// The trig items (constants and functions) `file` needs: none if it calls neither `sin` nor `cos`, else the
/// reduction's constants, the polynomials, `sin_cos`, and whichever of `sin` and `cos`
/// it calls.
pub(super) fn items_for(file: &syn::File) -> Result<Vec<syn::Item>, String> {
    let mut calls = Calls(BTreeSet::new());
    calls.visit_file(file);
    let wanted: Vec<&str> = ["sin", "cos"]
        .into_iter()
        .filter(|f| calls.0.contains(*f))
        .collect();
    if wanted.is_empty() {
        return Ok(Vec::new());
    }
    let source: syn::File =
        syn::parse_str(SOURCE).map_err(|e| format!("the trig source does not parse: {e}"))?;
    Ok(source
        .items
        .into_iter()
        .filter(|item| match item {
            syn::Item::Fn(f) => {
                let name = f.sig.ident.to_string();
                !matches!(name.as_str(), "sin" | "cos") || wanted.contains(&name.as_str())
            }
            syn::Item::Const(_) => true,
            // The file's tests stay in codegen.
            _ => false,
        })
        .map(|mut item| {
            // Private in the generated module, where only its own code calls them.
            if let syn::Item::Fn(f) = &mut item {
                f.vis = syn::Visibility::Inherited;
            }
            if let syn::Item::Const(c) = &mut item {
                c.vis = syn::Visibility::Inherited;
            }
            item
        })
        .collect())
}
