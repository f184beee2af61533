//! Parameters and inputs: their declarations, the parameters' dependency order (with the
//! cycles reported), and their values.

use super::resolve::{Ctx, Sym};
use super::{Lowerer, names_in, signals, statements};
use crate::ast::{self, File, Ident, Stmt};
use crate::diag::{Diagnostic, Span};
use crate::eval::{eval, is_constant};
use crate::ir::{self, Expr};
use std::collections::HashMap;

/// A `param` or `input` line: a name, its value, and its description.
pub struct ValueDecl<'f> {
    /// The declared name.
    pub name: &'f Ident,
    /// The value, with its unit.
    pub value: &'f ast::Quantity,
    /// The description, if any.
    pub doc: &'f Option<String>,
}

/// The parameters and inputs of a file, each in file order.
pub struct Declarations<'f> {
    /// The `param` lines.
    pub params: Vec<ValueDecl<'f>>,
    /// The `input` lines.
    pub inputs: Vec<ValueDecl<'f>>,
}

impl<'f> Declarations<'f> {
    /// The `param` and `input` lines of `file`.
    pub fn of(file: &'f File) -> Self {
        let decl = |name, value, doc| ValueDecl { name, value, doc };
        Declarations {
            params: statements(file, |s| match s {
                Stmt::Param(n, q, d) => Some(decl(n, q, d)),
                _ => None,
            }),
            inputs: statements(file, |s| match s {
                Stmt::Input(n, q, d) => Some(decl(n, q, d)),
                _ => None,
            }),
        }
    }
}

/// What [`declare`] found: the signals, and the order of the parameters in the IR.
pub struct Declared<'f> {
    /// Each signal's name and description, in file order.
    pub signals: Vec<(&'f Ident, &'f Option<String>)>,
    /// The file index of each IR parameter (dependencies first).
    pub order: Vec<usize>,
}

/// Declares the parameters, the inputs and the signals (in that order) in the shared
/// namespace, orders the parameters by dependency, and enters parameters and inputs in
/// the symbol table.
pub fn declare<'f>(lw: &mut Lowerer, file: &'f File, decls: &Declarations<'f>) -> Declared<'f> {
    for p in &decls.params {
        lw.declare(p.name, "a parameter");
    }
    for i in &decls.inputs {
        lw.declare(i.name, "an input");
    }
    let signals = signals::declare(lw, file, decls.inputs.len());
    let order = param_order(lw, &decls.params);
    for (ir_i, &file_i) in order.iter().enumerate() {
        lw.syms
            .insert(decls.params[file_i].name.name.clone(), Sym::Param(ir_i));
    }
    for (i, input) in decls.inputs.iter().enumerate() {
        lw.syms.insert(input.name.name.clone(), Sym::Input(i));
    }
    Declared { signals, order }
}

/// Orders parameters so that each comes after those its expression uses; reports cycles.
fn param_order(lw: &mut Lowerer, params: &[ValueDecl]) -> Vec<usize> {
    let deps = param_deps(params);
    // 0 = unvisited, 1 = on the stack, 2 = done.
    let mut state = vec![0u8; params.len()];
    let mut order = Vec::new();
    for root in 0..params.len() {
        if state[root] != 0 {
            continue;
        }
        // Iterative depth-first search: (node, next dependency to look at).
        let mut stack = vec![(root, 0usize)];
        state[root] = 1;
        while let Some(&mut (node, ref mut k)) = stack.last_mut() {
            if let Some(&(dep, span)) = deps[node].get(*k) {
                *k += 1;
                match state[dep] {
                    0 => {
                        state[dep] = 1;
                        stack.push((dep, 0));
                    }
                    1 => report_cycle(lw, params, &stack, dep, span),
                    _ => {}
                }
            } else {
                state[node] = 2;
                order.push(node);
                stack.pop();
            }
        }
    }
    order
}

/// For each parameter, the parameters its expression uses (file indices), with where.
fn param_deps(params: &[ValueDecl]) -> Vec<Vec<(usize, Span)>> {
    let index: HashMap<&str, usize> = params
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.name.as_str(), i))
        .collect();
    params
        .iter()
        .map(|p| {
            let mut v = Vec::new();
            names_in(&p.value.expr, &mut |n, s| {
                if let Some(&j) = index.get(n) {
                    v.push((j, s));
                }
            });
            v
        })
        .collect()
}

/// Reports the cycle that the use of `dep` at `span` closes on the search's `stack`.
fn report_cycle(
    lw: &mut Lowerer,
    params: &[ValueDecl],
    stack: &[(usize, usize)],
    dep: usize,
    span: Span,
) {
    lw.param_cycle = true;
    let names: Vec<&str> = stack
        .iter()
        .skip_while(|(n, _)| *n != dep)
        .map(|(n, _)| params[*n].name.name.as_str())
        .collect();
    let dep_name = params[dep].name;
    lw.errs.push(
        Diagnostic::new(
            format!(
                "parameters depend on each other in a cycle: {} -> {}",
                names.join(" -> "),
                dep_name.name
            ),
            span,
        )
        .label(format!("`{}` is used here", dep_name.name))
        .secondary(dep_name.span, "defined here")
        .help("a derived parameter must be computable from parameters defined without it"),
    );
}

/// The IR parameters, in dependency order (`order`), with their values at the default
/// parameters (or as set from outside).
pub fn lower_params(lw: &mut Lowerer, params: &[ValueDecl], order: &[usize]) -> Vec<ir::Param> {
    order
        .iter()
        .map(|&fi| lower_param(lw, &params[fi]))
        .collect()
}

/// One parameter: its value (and the file's value, before any override) recorded for
/// the parameters after it, and its expression when it is derived.
fn lower_param(lw: &mut Lowerer, p: &ValueDecl) -> ir::Param {
    let q = p.value;
    let e = lw.quantity(q, Ctx::params("a parameter"));
    let (value, expr) = match e {
        Some(e) if lw.param_cycle => (eval(&e, &lw.values).unwrap_or(0.0), None),
        Some(e) => {
            let v = lw.finite(eval(&e, &lw.values), q.expr.span, "this parameter");
            (
                v.unwrap_or(0.0),
                if is_constant(&e) { None } else { Some(e) },
            )
        }
        None => (0.0, None),
    };
    let file_value = file_value(lw, &expr, value);
    lw.file_values.push(file_value);
    let value = lw.overrides.get(&p.name.name).copied().unwrap_or(value);
    lw.values.push(value);
    ir::Param {
        name: p.name.name.clone(),
        value,
        expr,
        unit: q.unit.as_ref().map(|u| u.0.clone()),
        doc: p.doc.clone(),
    }
}

/// A parameter's value as the file gives it: that of its expression at the file's values
/// when parameters are overridden, else `value`.
fn file_value(lw: &Lowerer, expr: &Option<Expr>, value: f64) -> f64 {
    match (expr, lw.overrides.is_empty()) {
        (Some(e), false) => eval(e, &lw.file_values).unwrap_or(value),
        _ => value,
    }
}

/// The IR inputs declared with `input`, with their default values in SI.
pub fn lower_inputs(lw: &mut Lowerer, inputs: &[ValueDecl]) -> Vec<ir::Input> {
    let mut out = Vec::new();
    for i in inputs {
        let q = i.value;
        let f = lw.unit(&q.unit).unwrap_or(1.0);
        let v = lw.number(&q.expr, "an input value").unwrap_or(0.0);
        out.push(ir::Input {
            name: i.name.name.clone(),
            value: v * f,
            unit: q.unit.as_ref().map(|u| u.0.clone()),
            doc: i.doc.clone(),
            signal: None,
        });
    }
    out
}
