//! `constraint Q = EXPR`: explicit constraints, which make a free coordinate dependent
//! on others (checked for misuse, self-reference and cycles), and the dependent
//! coordinates' expressions with the dependent coordinates they use substituted.

use super::coords::{CoordInfo, CoordState};
use super::resolve::{Ctx, Sym};
use super::{Lowerer, names_in, statements};
use crate::ast::{self, File, Ident, Stmt};
use crate::diag::{Diagnostic, Span};
use crate::ir::Expr;

/// A `constraint` line.
pub struct Constraint<'f> {
    /// The coordinate it makes dependent.
    pub lhs: &'f Ident,
    /// The expression of that coordinate.
    pub rhs: &'f ast::Expr,
}

/// The `constraint` lines of `file`, in file order.
pub fn of(file: &File) -> Vec<Constraint<'_>> {
    statements(file, |s| match s {
        Stmt::Constraint(lhs, rhs) => Some(Constraint { lhs, rhs }),
        _ => None,
    })
}

/// Makes the left side of each constraint dependent, after checking it may be, and
/// reports a constraint that uses its own coordinate or closes a cycle.
pub fn mark_constraints(lw: &mut Lowerer, coords: &mut [CoordInfo], cons: &[Constraint]) {
    for (ci, con) in cons.iter().enumerate() {
        mark_one(lw, coords, ci, con.lhs);
    }
    // A dependent coordinate may use other dependent ones, but not itself nor in a cycle.
    let deps = dependencies(lw, coords, cons);
    report_cycles(lw, coords, cons, &deps);
}

/// Makes the coordinate `lhs` dependent through constraint `ci`, or reports why it
/// cannot be.
fn mark_one(lw: &mut Lowerer, coords: &mut [CoordInfo], ci: usize, lhs: &Ident) {
    let err = |msg: String, label: &str, help: &str| {
        Diagnostic::new(msg, lhs.span)
            .label(label.to_string())
            .help(help.to_string())
    };
    let idx = match lw.syms.get(&lhs.name) {
        Some(Sym::Coord(i)) => *i,
        Some(_) => {
            lw.errs.push(err(format!("the left side of a constraint must be a free coordinate, and `{}` is not a coordinate", lhs.name), "not a coordinate", "write `constraint Q = EXPR` where Q is a joint coordinate"));
            return;
        }
        None => {
            lw.errs.push(err(
                format!("constraint on unknown coordinate `{}`", lhs.name),
                "no coordinate has this name",
                "write `constraint Q = EXPR` where Q is a joint coordinate",
            ));
            return;
        }
    };
    let c = &mut coords[idx];
    match c.state {
        CoordState::Driven => lw.errs.push(err(
            format!("`{}` is driven, so it cannot also be constrained", lhs.name),
            "a driven coordinate",
            "the left side of a constraint must be a free coordinate",
        )),
        CoordState::Dependent => lw.errs.push(err(
            format!("`{}` is constrained twice", lhs.name),
            "second constraint",
            "a coordinate can depend on one constraint only",
        )),
        CoordState::Free if c.free_joint => lw.errs.push(err(
            format!(
                "`{}` belongs to a free or spherical joint and cannot be constrained",
                lhs.name
            ),
            "a coordinate of a multi-axis joint",
            "constraints apply to the coordinates of one-coordinate joints",
        )),
        CoordState::Free => {
            c.state = CoordState::Dependent;
            c.constraint = Some(ci);
        }
    }
}

/// For each coordinate, the other dependent coordinates its constraint uses; a
/// constraint that uses its own coordinate is reported.
fn dependencies(lw: &mut Lowerer, coords: &[CoordInfo], cons: &[Constraint]) -> Vec<Vec<usize>> {
    let n = coords.len();
    let mut deps: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        let Some(ci) = coords[i].constraint else {
            continue;
        };
        let mut own: Option<Span> = None;
        names_in(cons[ci].rhs, &mut |name, s| {
            if let Some(j) = coords
                .iter()
                .position(|c| c.name == name && c.constraint.is_some())
            {
                if j == i {
                    own.get_or_insert(s);
                } else {
                    deps[i].push(j);
                }
            }
        });
        if let Some(s) = own {
            lw.errs.push(
                Diagnostic::new(
                    format!(
                        "the constraint on `{}` uses `{}` itself",
                        coords[i].name, coords[i].name
                    ),
                    s,
                )
                .label("used on its own right side")
                .help("the right side of a constraint must not contain its left side"),
            );
        }
    }
    deps
}

/// Reports each cycle among the constraints' dependencies `deps`, at the constraint that
/// closes it.
fn report_cycles(lw: &mut Lowerer, coords: &[CoordInfo], cons: &[Constraint], deps: &[Vec<usize>]) {
    let n = coords.len();
    // 0 = unvisited, 1 = on the current path, 2 = done.
    let mut state = vec![0u8; n];
    for root in 0..n {
        if state[root] != 0 || coords[root].constraint.is_none() {
            continue;
        }
        let mut stack = vec![(root, 0usize)];
        state[root] = 1;
        while let Some(&mut (node, ref mut k)) = stack.last_mut() {
            if let Some(&dep) = deps[node].get(*k) {
                *k += 1;
                if state[dep] == 0 {
                    state[dep] = 1;
                    stack.push((dep, 0));
                } else if state[dep] == 1 {
                    let names: Vec<&str> = stack
                        .iter()
                        .skip_while(|(c, _)| *c != dep)
                        .map(|(c, _)| coords[*c].name.as_str())
                        .collect();
                    let lhs = cons[coords[node].constraint.unwrap_or(0)].lhs;
                    lw.errs.push(
                        Diagnostic::new(format!("constraints depend on each other in a cycle: {} -> {}", names.join(" -> "), coords[dep].name), lhs.span)
                            .label("this constraint closes the cycle")
                            .help("the right side of a constraint may use dependent coordinates only without a cycle"),
                    );
                }
            } else {
                state[node] = 2;
                stack.pop();
            }
        }
    }
}

/// Each coordinate's constraint expression (`None` for one without a constraint or whose
/// expression has errors), with the dependent coordinates it uses substituted (acyclic
/// after the checks of [`mark_constraints`]).
pub fn dependent_exprs(
    lw: &mut Lowerer,
    coords: &[CoordInfo],
    cons: &[Constraint],
) -> Vec<Option<Expr>> {
    let mut dep: Vec<Option<Expr>> = vec![None; coords.len()];
    for (i, c) in coords.iter().enumerate() {
        if let Some(k) = c.constraint {
            dep[i] = lw.expr(cons[k].rhs, Ctx::CONSTRAINT);
        }
    }
    // Substitute dependent coordinates into each other.
    let mut done: Vec<Option<Expr>> = vec![None; coords.len()];
    for i in 0..coords.len() {
        if let Some(e) = &dep[i] {
            done[i] = Some(subst(e, &dep, 0));
        }
    }
    done
}

/// `e` with each dependent coordinate replaced by its expression, recursively (to a
/// depth of 64).
fn subst(e: &Expr, dep: &[Option<Expr>], depth: usize) -> Expr {
    let b = |x: &Expr| Box::new(subst(x, dep, depth));
    match e {
        Expr::Coord(j) if depth < 64 => match &dep[*j] {
            Some(d) => subst(d, dep, depth + 1),
            None => e.clone(),
        },
        Expr::Neg(a) => Expr::Neg(b(a)),
        Expr::Add(x, y) => Expr::Add(b(x), b(y)),
        Expr::Sub(x, y) => Expr::Sub(b(x), b(y)),
        Expr::Mul(x, y) => Expr::Mul(b(x), b(y)),
        Expr::Div(x, y) => Expr::Div(b(x), b(y)),
        Expr::Pow(x, y) => Expr::Pow(b(x), b(y)),
        Expr::Call(f, args) => Expr::Call(*f, args.iter().map(|a| subst(a, dep, depth)).collect()),
        _ => e.clone(),
    }
}
