//! `constraint speed LHS = RHS [dependent U]`: speed (nonholonomic) constraints. Each is
//! checked to be linear in the speeds, and makes one speed dependent: the one named with
//! `dependent`, or else the last speed it names that no earlier constraint took.

use super::Lowerer;
use super::resolve::{Ctx, Sym};
use crate::ast::{File, Ident, ImplicitConstraintAst, Stmt};
use crate::diag::Diagnostic;
use crate::diag::Span;
use crate::ir::{self, Expr, Func, Quantity};

/// Where a speed constraint's expression may draw from.
const SPEED_CONSTRAINT: Ctx = Ctx {
    what: "a speed constraint",
    allowed: "parameters, inputs, signals, coordinates, speeds, `t`, and pos/vel/angvel terms",
    ..Ctx::FORCE
};

/// How an expression depends on the speeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Degree {
    /// Not at all.
    Free,
    /// Linearly: a sum of terms, each a speed (or a velocity) times a factor free of them.
    Linear,
    /// Any other way.
    Nonlinear,
}

impl Degree {
    fn sum(self, other: Degree) -> Degree {
        match (self, other) {
            (Degree::Nonlinear, _) | (_, Degree::Nonlinear) => Degree::Nonlinear,
            (Degree::Linear, _) | (_, Degree::Linear) => Degree::Linear,
            _ => Degree::Free,
        }
    }

    fn product(self, other: Degree) -> Degree {
        match (self, other) {
            (Degree::Free, d) | (d, Degree::Free) => d,
            _ => Degree::Nonlinear,
        }
    }
}

/// How `e` depends on the speeds, read from its form (velocities and angular velocities
/// are linear in them).
pub(super) fn degree(e: &Expr) -> Degree {
    match e {
        Expr::Speed(_) => Degree::Linear,
        Expr::Kin { quantity, .. } => match quantity {
            Quantity::Vel | Quantity::AngVel => Degree::Linear,
            Quantity::Pos => Degree::Free,
            _ => Degree::Nonlinear,
        },
        Expr::Num(_) | Expr::Pi | Expr::Time | Expr::Param(_) | Expr::Input(_) | Expr::Coord(_) => {
            Degree::Free
        }
        Expr::Neg(a) => degree(a),
        Expr::Add(a, b) | Expr::Sub(a, b) => degree(a).sum(degree(b)),
        Expr::Mul(a, b) => degree(a).product(degree(b)),
        Expr::Div(a, b) => match degree(b) {
            Degree::Free => degree(a),
            _ => Degree::Nonlinear,
        },
        Expr::Pow(a, b) => match (degree(a), b.as_ref()) {
            (Degree::Free, _) if degree(b) == Degree::Free => Degree::Free,
            (d, Expr::Num(x)) if *x == 1.0 => d,
            _ => Degree::Nonlinear,
        },
        Expr::Call(f, args) => {
            let all_free = args.iter().all(|a| degree(a) == Degree::Free);
            match (f, all_free) {
                (_, true) => Degree::Free,
                // `if(l OP r, a, b)` is linear when its condition is free of the speeds.
                (Func::If(_), false)
                    if degree(&args[0]) == Degree::Free && degree(&args[1]) == Degree::Free =>
                {
                    degree(&args[2]).sum(degree(&args[3]))
                }
                _ => Degree::Nonlinear,
            }
        }
    }
}

/// The speed constraints of the quaternion free joints among `bodies`: each holds its
/// quaternion's norm rate at zero, making it dependent. Each quaternion's scalar part
/// starts at 1 (the identity rotation) unless an `init` says otherwise.
pub fn quaternion_norms(bodies: &[ir::Body], coords: &mut [ir::Coord]) -> Vec<ir::SpeedConstraint> {
    let mut out = Vec::new();
    for b in bodies {
        let ir::Joint::FreeQuaternion { coords: c } = b.joint else {
            continue;
        };
        coords[c[3]].init = 1.0;
        if let ir::CoordKind::Free { speed } = coords[c[6]].kind {
            out.push(ir::SpeedConstraint {
                expr: Expr::Speed(speed),
                dependent: speed,
            });
        }
    }
    out
}

/// The speeds `e` names directly, in speed order.
fn speeds_named(e: &Expr, out: &mut Vec<usize>) {
    e.visit(&mut |e| {
        if let Expr::Speed(i) = e
            && !out.contains(i)
        {
            out.push(*i);
        }
    });
}

/// The IR speed constraints of `file`, in file order; `taken` are the speeds other
/// constraints made dependent already.
pub fn lower_speed_constraints(
    lw: &mut Lowerer,
    file: &File,
    speeds: &[ir::Speed],
    taken: &[usize],
) -> Vec<ir::SpeedConstraint> {
    let mut out: Vec<ir::SpeedConstraint> = Vec::new();
    for s in &file.stmts {
        let Stmt::SpeedConstraint(c) = s else {
            continue;
        };
        let mut all: Vec<usize> = taken.to_vec();
        all.extend(out.iter().map(|c| c.dependent));
        if let Some(lowered) = lower_one(lw, c, speeds, &all) {
            out.push(lowered);
        }
    }
    out
}

fn lower_one(
    lw: &mut Lowerer,
    c: &ImplicitConstraintAst,
    speeds: &[ir::Speed],
    taken: &[usize],
) -> Option<ir::SpeedConstraint> {
    let lhs = lw.expr(&c.lhs, SPEED_CONSTRAINT);
    let rhs = lw.expr(&c.rhs, SPEED_CONSTRAINT);
    let expr = Expr::Sub(Box::new(lhs?), Box::new(rhs?));
    let expr = match expr {
        Expr::Sub(a, b) if b.is_zero() => *a,
        e => e,
    };
    match degree(&expr) {
        Degree::Linear => {}
        Degree::Free => {
            lw.errs.push(
                Diagnostic::new("this speed constraint uses no speed", c.span)
                    .label("no speed or velocity here")
                    .help("a speed constraint is linear in the speeds, e.g. `constraint speed x*u_x + y*u_y = 0`; a relation between coordinates is `constraint COORD = EXPR`"),
            );
            return None;
        }
        Degree::Nonlinear => {
            lw.errs.push(
                Diagnostic::new("this speed constraint is not linear in the speeds", c.span)
                    .label("a speed is squared, divides, or sits inside a function here")
                    .help("a speed constraint is a sum of speeds (or pos/vel/angvel terms) times factors free of them"),
            );
            return None;
        }
    }
    let dependent = dependent_speed(lw, c.dependent.as_ref(), &expr, c.span, speeds, taken)?;
    Some(ir::SpeedConstraint { expr, dependent })
}

/// The speed a speed constraint `expr` (written at `span`) eliminates: `named`, or else
/// the last speed `expr` names that is not `taken` already; `None` after reporting.
pub(super) fn dependent_speed(
    lw: &mut Lowerer,
    named: Option<&Ident>,
    expr: &Expr,
    span: Span,
    speeds: &[ir::Speed],
    taken: &[usize],
) -> Option<usize> {
    match named {
        Some(u) => match lw.syms.get(&u.name) {
            Some(Sym::Speed(i)) if taken.contains(i) => {
                lw.errs.push(
                    Diagnostic::new(format!("`{}` is already dependent", u.name), u.span)
                        .label("another constraint eliminates it")
                        .help("each constraint eliminates a speed of its own"),
                );
                None
            }
            Some(Sym::Speed(i)) => Some(*i),
            _ => {
                lw.errs.push(
                    Diagnostic::new(format!("`{}` is not a generalized speed", u.name), u.span)
                        .label("not a speed")
                        .help(format!(
                            "`dependent` names the speed the constraint eliminates; the speeds are {}",
                            speed_list(speeds)
                        )),
                );
                None
            }
        },
        None => {
            let mut named = Vec::new();
            speeds_named(expr, &mut named);
            named.sort_unstable();
            match named.into_iter().rev().find(|i| !taken.contains(i)) {
                Some(i) => Some(i),
                None => {
                    lw.errs.push(
                        Diagnostic::new("which speed does this constraint eliminate?", span)
                            .label("it names no speed that is still independent")
                            .help("add `dependent SPEED` to name it"),
                    );
                    None
                }
            }
        }
    }
}

fn speed_list(speeds: &[ir::Speed]) -> String {
    let names: Vec<String> = speeds.iter().map(|s| format!("`{}`", s.name)).collect();
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(", ")
    }
}
