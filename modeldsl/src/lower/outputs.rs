//! `output NAME = EXPR`: the named quantities a model reports.

use super::Lowerer;
use super::resolve::Ctx;
use crate::ast::{File, Stmt};
use crate::diag::{Diagnostic, Span};
use crate::ir;
use std::collections::HashMap;

/// The IR outputs, in file order; a name used twice is reported (and both are kept).
pub fn lower_outputs(lw: &mut Lowerer, file: &File) -> Vec<ir::Output> {
    let mut out = Vec::new();
    let mut seen: HashMap<String, Span> = HashMap::new();
    for s in &file.stmts {
        let Stmt::Output(n, e) = s else { continue };
        if let Some(&first) = seen.get(&n.name) {
            lw.errs.push(
                Diagnostic::new(format!("output `{}` is defined twice", n.name), n.span)
                    .label("second definition")
                    .secondary(first, "first defined here")
                    .help("outputs need distinct names"),
            );
        }
        seen.insert(n.name.clone(), n.span);
        if let Some(expr) = lw.expr(e, Ctx::OUTPUT) {
            out.push(ir::Output {
                name: n.name.clone(),
                expr,
            });
        }
    }
    out
}
