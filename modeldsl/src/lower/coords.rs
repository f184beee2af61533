//! Joint coordinates: their names and speeds, `driven` joints, and explicit constraints
//! (which make coordinates dependent and fix which coordinates get speeds).

use super::resolve::{Ctx, Sym};
use super::tree::Tree;
use super::{Lowerer, names_in};
use crate::ast::{self, Ident, JointKindAst};
use crate::diag::{Diagnostic, Span};
use crate::ir::{self, Expr};

/// Whether a coordinate is a degree of freedom.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoordState {
    /// Free (gets a speed).
    Free,
    /// Prescribed by `driven`.
    Driven,
    /// Dependent through `constraint`.
    Dependent,
}

/// A coordinate while lowering.
pub struct CoordInfo<'a> {
    /// Its name.
    pub name: String,
    /// Where it is named (or the joint kind, for default names).
    pub span: Span,
    /// IR index of the owning body.
    pub body: usize,
    /// Free, driven or dependent.
    pub state: CoordState,
    /// The `driven` expression.
    driven: Option<&'a ast::Expr>,
    /// Index of the constraint that makes it dependent.
    constraint: Option<usize>,
    /// Its speed's name, and the span if written explicitly.
    speed_name: (String, Option<Span>),
    /// Owned by a free joint.
    free_joint: bool,
    /// The speed index once assigned.
    speed: Option<usize>,
}

const FREE_SUFFIX: [&str; 6] = ["x", "y", "z", "yaw", "pitch", "roll"];
const FREE_SPEEDS: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

fn clause_error(lw: &mut Lowerer, span: Span, msg: String, help: &str) {
    lw.errs.push(
        Diagnostic::new(msg, span)
            .label("not valid for this joint")
            .help(help),
    );
}

/// Creates the coordinates of every joint, in body order, and declares their names.
pub fn coordinates<'a>(lw: &mut Lowerer, tree: &Tree<'a>) -> Vec<CoordInfo<'a>> {
    let mut out = Vec::new();
    for (bi, b) in tree.bodies.iter().enumerate() {
        let Some(j) = b.joint else {
            if let Some(s) = b.speed {
                clause_error(
                    lw,
                    s.span,
                    "`speed` on a body without a joint".into(),
                    "a body without `joint` is fixed to its parent and has no speed",
                );
            }
            continue;
        };
        let bname = &b.ast.name.name;
        let one_dof = !matches!(j.kind, JointKindAst::Free | JointKindAst::Fixed);
        if !matches!(j.kind, JointKindAst::Free) {
            for (what, list) in [("coords", &j.coords), ("speeds", &j.speeds)] {
                if let Some((_, span)) = list {
                    clause_error(
                        lw,
                        *span,
                        format!("`{what}` is only for `free` joints"),
                        "a one-coordinate joint takes `coord NAME` and `speed NAME`",
                    );
                }
            }
        }
        if !one_dof {
            let kind = if matches!(j.kind, JointKindAst::Free) {
                "free"
            } else {
                "fixed"
            };
            if let Some(c) = &j.coord {
                clause_error(
                    lw,
                    c.span,
                    format!("`coord` on a `{kind}` joint"),
                    "a free joint names its six coordinates with `coords (x, y, z, yaw, pitch, roll)`; a fixed joint has none",
                );
            }
            if let Some(s) = j.speed.as_ref().or(b.speed) {
                clause_error(
                    lw,
                    s.span,
                    format!("`speed` on a `{kind}` joint"),
                    "a free joint names its six speeds with `speeds (vx, vy, vz, wx, wy, wz)`; a fixed joint has none",
                );
            }
            if let Some(d) = &j.driven {
                clause_error(
                    lw,
                    d.span,
                    format!("`driven` on a `{kind}` joint"),
                    "only one-coordinate joints (revolute, prismatic, feather, flap, lag) can be driven",
                );
            }
        }
        if matches!(j.kind, JointKindAst::Fixed) {
            if let Some((_, span)) = &j.coords {
                clause_error(
                    lw,
                    *span,
                    "`coords` on a `fixed` joint".into(),
                    "a fixed joint has no coordinates",
                );
            }
            continue;
        }
        if one_dof {
            if let (Some(a), Some(b2)) = (&j.speed, b.speed) {
                lw.errs.push(
                    Diagnostic::new("the speed is named twice", b2.span)
                        .label("second name")
                        .secondary(a.span, "named in the joint line")
                        .help("name the speed once, either in the joint line or as `speed NAME`"),
                );
            }
            let (name, span) = match &j.coord {
                Some(c) => (c.name.clone(), c.span),
                None => (format!("{bname}_q"), j.kind_span),
            };
            let speed = match j.speed.as_ref().or(b.speed) {
                Some(s) => (s.name.clone(), Some(s.span)),
                None => (format!("u_{name}"), None),
            };
            out.push(CoordInfo {
                name,
                span,
                body: bi,
                state: if j.driven.is_some() {
                    CoordState::Driven
                } else {
                    CoordState::Free
                },
                driven: j.driven.as_ref(),
                constraint: None,
                speed_name: speed,
                free_joint: false,
                speed: None,
            });
        } else {
            let names = six(lw, &j.coords, "coords", bname, &FREE_SUFFIX, j.kind_span);
            let speeds = six(lw, &j.speeds, "speeds", bname, &FREE_SPEEDS, j.kind_span);
            for (n, s) in names.into_iter().zip(speeds) {
                out.push(CoordInfo {
                    name: n.0,
                    span: n.1.unwrap_or(j.kind_span),
                    body: bi,
                    state: CoordState::Free,
                    driven: None,
                    constraint: None,
                    speed_name: s,
                    free_joint: true,
                    speed: None,
                });
            }
        }
    }
    for (i, c) in out.iter_mut().enumerate() {
        let id = Ident {
            name: c.name.clone(),
            span: c.span,
        };
        if !lw.declare(&id, "a coordinate") && c.speed_name.1.is_none() {
            // Its default speed name would only repeat the same complaint.
            c.speed_name.0.clear();
        }
        lw.syms.entry(c.name.clone()).or_insert(Sym::Coord(i));
    }
    out
}

/// Six names from a `coords (..)`/`speeds (..)` list, or the defaults `BODY_suffix`.
fn six(
    lw: &mut Lowerer,
    list: &Option<(Vec<Ident>, Span)>,
    what: &str,
    body: &str,
    suffix: &[&str; 6],
    _kind: Span,
) -> Vec<(String, Option<Span>)> {
    match list {
        Some((names, _)) if names.len() == 6 => names
            .iter()
            .map(|n| (n.name.clone(), Some(n.span)))
            .collect(),
        Some((names, span)) => {
            lw.errs.push(
                Diagnostic::new(
                    format!("a free joint needs 6 {what}, found {}", names.len()),
                    *span,
                )
                .label("wrong number of names")
                .help(format!("list six names: {}", suffix.join(", "))),
            );
            suffix
                .iter()
                .map(|s| (format!("{body}_{s}"), None))
                .collect()
        }
        None => suffix
            .iter()
            .map(|s| (format!("{body}_{s}"), None))
            .collect(),
    }
}

/// Makes the left side of each constraint dependent, after checking it may be.
pub fn mark_constraints(lw: &mut Lowerer, coords: &mut [CoordInfo], cons: &[(&Ident, &ast::Expr)]) {
    for (ci, (lhs, _)) in cons.iter().enumerate() {
        let err = |msg: String, label: &str, help: &str| {
            Diagnostic::new(msg, lhs.span)
                .label(label.to_string())
                .help(help.to_string())
        };
        let idx = match lw.syms.get(&lhs.name) {
            Some(Sym::Coord(i)) => *i,
            Some(_) => {
                lw.errs.push(err(format!("the left side of a constraint must be a free coordinate, and `{}` is not a coordinate", lhs.name), "not a coordinate", "write `constraint Q = EXPR` where Q is a joint coordinate"));
                continue;
            }
            None => {
                lw.errs.push(err(
                    format!("constraint on unknown coordinate `{}`", lhs.name),
                    "no coordinate has this name",
                    "write `constraint Q = EXPR` where Q is a joint coordinate",
                ));
                continue;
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
                    "`{}` belongs to a free joint and cannot be constrained",
                    lhs.name
                ),
                "a free-joint coordinate",
                "constraints apply to the coordinates of one-coordinate joints",
            )),
            CoordState::Free => {
                c.state = CoordState::Dependent;
                c.constraint = Some(ci);
            }
        }
    }
    // A dependent coordinate may use other dependent ones, but not itself nor in a cycle.
    let n = coords.len();
    let mut deps: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        let Some(ci) = coords[i].constraint else {
            continue;
        };
        let mut own: Option<Span> = None;
        names_in(cons[ci].1, &mut |name, s| {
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
                    let lhs = cons[coords[node].constraint.unwrap_or(0)].0;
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

/// Gives every free coordinate its speed (in coordinate order) and declares the speed names.
pub fn assign_speeds(lw: &mut Lowerer, coords: &mut [CoordInfo]) -> Vec<ir::Speed> {
    let mut speeds = Vec::new();
    for (i, c) in coords.iter_mut().enumerate() {
        let (name, span) = &c.speed_name;
        if c.state == CoordState::Free && name.is_empty() {
            c.speed = Some(speeds.len());
            speeds.push(ir::Speed {
                name: name.clone(),
                coord: i,
                init: 0.0,
            });
        } else if c.state == CoordState::Free {
            lw.declare(
                &Ident {
                    name: name.clone(),
                    span: span.unwrap_or(c.span),
                },
                "a speed",
            );
            lw.syms
                .entry(name.clone())
                .or_insert(Sym::Speed(speeds.len()));
            c.speed = Some(speeds.len());
            speeds.push(ir::Speed {
                name: name.clone(),
                coord: i,
                init: 0.0,
            });
        } else if let Some(s) = span {
            let why = if c.state == CoordState::Driven {
                "driven"
            } else {
                "constrained"
            };
            lw.errs.push(
                Diagnostic::new(
                    format!("`{}` is {why}, so it has no speed to name", c.name),
                    *s,
                )
                .label("this speed would not exist")
                .help("remove the `speed` name: only free coordinates have generalized speeds"),
            );
            lw.syms.entry(name.clone()).or_insert(Sym::NoSpeed);
        }
    }
    speeds
}

/// The IR coordinates, with driven and (substituted) dependent expressions.
pub fn lower_coords(
    lw: &mut Lowerer,
    coords: &mut [CoordInfo],
    cons: &[(&Ident, &ast::Expr)],
) -> Vec<ir::Coord> {
    let mut dep: Vec<Option<Expr>> = vec![None; coords.len()];
    for (i, c) in coords.iter().enumerate() {
        if let Some(k) = c.constraint {
            dep[i] = lw.expr(cons[k].1, Ctx::CONSTRAINT);
        }
    }
    // Substitute dependent coordinates into each other (acyclic after the check above).
    let mut done: Vec<Option<Expr>> = vec![None; coords.len()];
    for i in 0..coords.len() {
        if let Some(e) = &dep[i] {
            done[i] = Some(subst(e, &dep, 0));
        }
    }
    let mut out = Vec::new();
    for (i, c) in coords.iter().enumerate() {
        let kind = match c.state {
            CoordState::Free => ir::CoordKind::Free {
                speed: c.speed.unwrap_or(0),
            },
            CoordState::Driven => ir::CoordKind::Driven(
                c.driven
                    .and_then(|d| lw.expr(d, Ctx::DRIVEN))
                    .unwrap_or(Expr::zero()),
            ),
            CoordState::Dependent => {
                ir::CoordKind::Dependent(done[i].take().unwrap_or(Expr::zero()))
            }
        };
        out.push(ir::Coord {
            name: c.name.clone(),
            body: c.body,
            kind,
            init: 0.0,
        });
    }
    out
}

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
