//! `constraint LHS = RHS [dependent Q]`: configuration (holonomic) constraints written as
//! equations, such as a loop closure. Each makes one free coordinate dependent (the one
//! named with `dependent`, or else the last coordinate it names whose speed no earlier
//! constraint took); the coordinate stays a state, and its speed becomes dependent.

use super::Lowerer;
use super::resolve::{Ctx, Sym};
use super::speed_constraints::{Degree, degree};
use crate::ast::{File, Ident, ImplicitConstraintAst, Stmt};
use crate::diag::Diagnostic;
use crate::diag::Span;
use crate::ir::{self, Expr};

/// Where a configuration constraint's expression may draw from.
const CONFIGURATION_CONSTRAINT: Ctx = Ctx {
    what: "a configuration constraint",
    speeds: false,
    allowed: "parameters, inputs, signals, coordinates, `t`, and pos terms",
    ..Ctx::FORCE
};

/// The IR configuration constraints of `file`, in file order.
pub fn lower_configuration_constraints(
    lw: &mut Lowerer,
    file: &File,
    speeds: &[ir::Speed],
) -> Vec<ir::ConfigurationConstraint> {
    let mut out: Vec<ir::ConfigurationConstraint> = Vec::new();
    for s in &file.stmts {
        let Stmt::ConfigurationConstraint(c) = s else {
            continue;
        };
        let taken: Vec<usize> = out.iter().map(|c| c.dependent).collect();
        if let Some(lowered) = lower_one(lw, c, speeds, &taken) {
            out.push(lowered);
        }
    }
    out
}

/// The coordinates `e` names directly.
fn coordinates_named(e: &Expr, out: &mut Vec<usize>) {
    e.visit(&mut |e| {
        if let Expr::Coord(j) = e
            && !out.contains(j)
        {
            out.push(*j);
        }
    });
}

fn lower_one(
    lw: &mut Lowerer,
    c: &ImplicitConstraintAst,
    speeds: &[ir::Speed],
    taken: &[usize],
) -> Option<ir::ConfigurationConstraint> {
    let lhs = lw.expr(&c.lhs, CONFIGURATION_CONSTRAINT);
    let rhs = lw.expr(&c.rhs, CONFIGURATION_CONSTRAINT);
    let expr = Expr::Sub(Box::new(lhs?), Box::new(rhs?));
    if degree(&expr) != Degree::Free {
        lw.errs.push(
            Diagnostic::new("a configuration constraint cannot use velocities", c.span)
                .label("a vel or angvel term here")
                .help("a relation between velocities is a speed constraint: `constraint speed EXPR = EXPR`"),
        );
        return None;
    }
    let dependent = dependent_coordinate(lw, c.dependent.as_ref(), &expr, c.span, speeds, taken)?;
    Some(ir::ConfigurationConstraint {
        expr,
        coordinate: dependent.0,
        dependent: dependent.1,
    })
}

/// The coordinate a configuration constraint `expr` (written at `span`) determines, with
/// its speed: `named`, or else the last free coordinate `expr` names whose speed is not
/// `taken` already; `None` after reporting.
pub(super) fn dependent_coordinate(
    lw: &mut Lowerer,
    named: Option<&Ident>,
    expr: &Expr,
    span: Span,
    speeds: &[ir::Speed],
    taken: &[usize],
) -> Option<(usize, usize)> {
    let speed_of = |j: usize| speeds.iter().position(|s| s.coord == j);
    match named {
        Some(q) => {
            let Some(Sym::Coord(j)) = lw.syms.get(&q.name).copied() else {
                lw.errs.push(
                    Diagnostic::new(format!("`{}` is not a coordinate", q.name), q.span)
                        .label("not a coordinate")
                        .help("`dependent` names the coordinate the constraint determines"),
                );
                return None;
            };
            match speed_of(j) {
                Some(i) if taken.contains(&i) => {
                    lw.errs.push(
                        Diagnostic::new(format!("`{}` is already dependent", q.name), q.span)
                            .label("another constraint determines it")
                            .help("each constraint determines a coordinate of its own"),
                    );
                    None
                }
                Some(i) => Some((j, i)),
                None => {
                    lw.errs.push(
                        Diagnostic::new(format!("`{}` is not a free coordinate", q.name), q.span)
                            .label("driven or constrained")
                            .help("`dependent` names a free coordinate, which the constraint then determines"),
                    );
                    None
                }
            }
        }
        None => {
            let mut named = Vec::new();
            coordinates_named(expr, &mut named);
            let mut free: Vec<(usize, usize)> = named
                .into_iter()
                .filter_map(|j| speed_of(j).map(|i| (j, i)))
                .filter(|(_, i)| !taken.contains(i))
                .collect();
            free.sort_by_key(|&(_, i)| i);
            match free.last() {
                Some(&pair) => Some(pair),
                None => {
                    lw.errs.push(
                        Diagnostic::new("which coordinate does this constraint determine?", span)
                            .label("it names no free coordinate that is still independent")
                            .help("add `dependent COORD` to name it"),
                    );
                    None
                }
            }
        }
    }
}
