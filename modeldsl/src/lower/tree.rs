//! The body tree: each block's properties gathered, parents resolved, cycles rejected, and
//! the bodies ordered parents first.

use super::Lowerer;
use crate::ast::{self, Axis, BodyAst, BodyProp, Ident, InertiaAst, VecAst};
use crate::diag::{Diagnostic, Span};
use crate::ir::Frame;
use std::collections::HashMap;

/// One body's properties, gathered from its block.
pub struct BodyInfo<'a> {
    /// The block.
    pub ast: &'a BodyAst,
    /// The resolved parent.
    pub parent: Frame,
    /// `at (x, y, z)`: the joint's position in the parent.
    pub(crate) at: Option<&'a VecAst>,
    /// `orient AXIS ANGLE` lines, in order.
    pub(crate) orients: Vec<Orient<'a>>,
    /// The `joint` line.
    pub(crate) joint: Option<&'a ast::JointAst>,
    /// `mass M`.
    pub(crate) mass: Option<&'a ast::Quantity>,
    /// `cm (x, y, z)`.
    pub(crate) cm: Option<&'a VecAst>,
    /// `inertia ...`.
    pub(crate) inertia: Option<&'a InertiaAst>,
    /// `spring K [free ANGLE]`.
    pub(crate) spring: Option<SpringProp<'a>>,
    /// `damper C`.
    pub(crate) damper: Option<DamperProp<'a>>,
    /// `point NAME (x, y, z)` lines, the valid ones in order.
    pub(crate) points: Vec<PointProp<'a>>,
    /// `speed NAME`.
    pub(crate) speed: Option<&'a Ident>,
    /// `init` lines inside the block.
    pub(crate) inits: Vec<&'a ast::InitAst>,
}

/// An `orient AXIS ANGLE` line.
pub struct Orient<'a> {
    /// The axis of the rotation.
    pub axis: &'a Axis,
    /// Its angle.
    pub angle: &'a ast::Quantity,
}

/// A joint spring: `spring K [free ANGLE]`.
pub struct SpringProp<'a> {
    /// The stiffness.
    pub k: &'a ast::Quantity,
    /// The free (unstretched) position, zero when not given.
    pub free: Option<&'a ast::Quantity>,
    /// The `spring` keyword.
    pub span: Span,
}

/// A joint damper: `damper C`.
pub struct DamperProp<'a> {
    /// The damping coefficient.
    pub c: &'a ast::Quantity,
    /// The `damper` keyword.
    pub span: Span,
}

/// A named point: `point NAME (x, y, z)`.
pub struct PointProp<'a> {
    /// Its name.
    pub name: &'a Ident,
    /// Its position in the body.
    pub pos: &'a VecAst,
}

/// The bodies in IR order (parents before children).
pub struct Tree<'a> {
    /// Bodies, parents first.
    pub bodies: Vec<BodyInfo<'a>>,
}

impl<'a> Tree<'a> {
    /// Every `init` written inside a body block.
    pub fn inits(&self) -> Vec<&'a ast::InitAst> {
        self.bodies
            .iter()
            .flat_map(|b| b.inits.iter().copied())
            .collect()
    }
}

/// The properties a body may give once.
const SINGLE: [&str; 9] = [
    "parent", "at", "joint", "mass", "cm", "inertia", "spring", "damper", "speed",
];

/// Gathers each body's properties, resolves parents, rejects cycles, and orders the bodies.
pub fn tree<'a>(lw: &mut Lowerer, asts: &[&'a BodyAst]) -> Tree<'a> {
    let by_name = index_names(lw, asts);
    let mut infos: Vec<BodyInfo<'a>> = asts.iter().map(|b| gather(lw, b)).collect();
    let mut parent = resolve_parents(lw, asts, &by_name);
    // Break cycles (already reported) so that ordering terminates.
    let reported = report_cycles(lw, asts, &parent);
    for i in 0..asts.len() {
        if reported[i] {
            parent[i] = None;
        }
    }
    let order = parents_first(&parent);
    for (i, info) in infos.iter_mut().enumerate() {
        info.parent = parent[i].map_or(Frame::N, |p| Frame::Body(order.placed[p]));
    }
    let mut slots: Vec<Option<BodyInfo<'a>>> = infos.into_iter().map(Some).collect();
    let bodies: Vec<BodyInfo<'a>> = order
        .order
        .iter()
        .filter_map(|&i| slots[i].take())
        .collect();
    register(lw, &bodies, &by_name, &order.order);
    Tree { bodies }
}

/// The file index of each body by name; `N` as a body name and a name used twice are
/// reported (the first body of a name keeps it).
fn index_names<'a>(lw: &mut Lowerer, asts: &[&'a BodyAst]) -> HashMap<&'a str, usize> {
    let mut by_name: HashMap<&str, usize> = HashMap::new();
    for (i, b) in asts.iter().enumerate() {
        if b.name.name == "N" {
            lw.errs.push(
                Diagnostic::new(
                    "`N` is the inertial frame and cannot be a body",
                    b.name.span,
                )
                .label("reserved")
                .help("give the body another name"),
            );
        } else if let Some(&j) = by_name.get(b.name.name.as_str()) {
            lw.errs.push(
                Diagnostic::new(
                    format!("body `{}` is defined twice", b.name.name),
                    b.name.span,
                )
                .label("second definition")
                .secondary(asts[j].name.span, "first defined here")
                .help("bodies need distinct names"),
            );
        } else {
            by_name.insert(&b.name.name, i);
        }
    }
    by_name
}

/// Each body's parent as a file index (`None` for `N`, and after reporting a missing or
/// unknown parent).
fn resolve_parents(
    lw: &mut Lowerer,
    asts: &[&BodyAst],
    by_name: &HashMap<&str, usize>,
) -> Vec<Option<usize>> {
    let mut parent: Vec<Option<usize>> = vec![None; asts.len()];
    for (i, b) in asts.iter().enumerate() {
        let Some(p) = parent_ident(b) else {
            lw.errs.push(
                Diagnostic::new(
                    format!("body `{}` has no `parent`", b.name.name),
                    b.name.span,
                )
                .label("every body needs a parent")
                .help("add `parent N` (the inertial frame) or `parent BODY` inside the block"),
            );
            continue;
        };
        if p.name == "N" {
            continue;
        }
        match by_name.get(p.name.as_str()) {
            Some(&j) => parent[i] = Some(j),
            None => lw.errs.push(
                Diagnostic::new(format!("unknown parent body `{}`", p.name), p.span)
                    .label("no body has this name")
                    .help(super::suggest::suggest_or(
                        &p.name,
                        by_name.keys().copied().chain(["N"]),
                        "the parent is `N` or the name of another body",
                    )),
            ),
        }
    }
    parent
}

/// Reports each cycle of parents once and returns which bodies are on a reported cycle.
/// A walk up from each body that meets a body twice closes a cycle.
fn report_cycles(lw: &mut Lowerer, asts: &[&BodyAst], parent: &[Option<usize>]) -> Vec<bool> {
    let mut reported = vec![false; asts.len()];
    for start in 0..asts.len() {
        let mut seen = vec![start];
        let mut cur = start;
        while let Some(p) = parent[cur] {
            if let Some(pos) = seen.iter().position(|&s| s == p) {
                let cycle = &seen[pos..];
                if !cycle.iter().any(|&c| reported[c]) {
                    let names: Vec<&str> =
                        cycle.iter().map(|&c| asts[c].name.name.as_str()).collect();
                    let pid = parent_ident(asts[cur]);
                    lw.errs.push(
                        Diagnostic::new(
                            format!("the parent chain of `{}` does not reach `N`: {} -> {}", asts[cur].name.name, names.join(" -> "), asts[p].name.name),
                            pid.map_or(asts[cur].name.span, |i| i.span),
                        )
                        .label("this parent closes a cycle")
                        .help("bodies form a tree rooted at `N`: one body in the cycle must hang from `N` or from a body outside it"),
                    );
                    for &c in cycle {
                        reported[c] = true;
                    }
                }
                break;
            }
            seen.push(p);
            cur = p;
        }
    }
    reported
}

/// The IR order of the bodies: parents before children, otherwise file order.
struct Order {
    /// The file index of each IR body.
    order: Vec<usize>,
    /// The IR index of each file body.
    placed: Vec<usize>,
}

/// Orders the bodies parents first (the parents being acyclic).
fn parents_first(parent: &[Option<usize>]) -> Order {
    let mut placed = vec![usize::MAX; parent.len()];
    let mut order = Vec::new();
    for i in 0..parent.len() {
        let mut chain = vec![];
        let mut cur = Some(i);
        while let Some(c) = cur {
            if placed[c] != usize::MAX {
                break;
            }
            chain.push(c);
            cur = parent[c];
        }
        for &c in chain.iter().rev() {
            placed[c] = order.len();
            order.push(c);
        }
    }
    Order { order, placed }
}

/// Enters the bodies (in IR order; `order` gives each one's file index) and their named
/// points in the lowerer's tables. A body whose name an earlier body took is left out.
fn register(
    lw: &mut Lowerer,
    bodies: &[BodyInfo],
    by_name: &HashMap<&str, usize>,
    order: &[usize],
) {
    lw.points = bodies
        .iter()
        .map(|b| b.points.iter().map(|p| p.name.name.clone()).collect())
        .collect();
    lw.point_index = lw
        .points
        .iter()
        .map(|names| {
            names
                .iter()
                .enumerate()
                .map(|(i, n)| (n.clone(), i))
                .collect()
        })
        .collect();
    for (k, b) in bodies.iter().enumerate() {
        if by_name
            .get(b.ast.name.name.as_str())
            .is_some_and(|&fi| order[k] == fi)
        {
            lw.bodies.insert(b.ast.name.name.clone(), k);
        }
    }
}

/// The `parent` of a body block, if it has one.
fn parent_ident(b: &BodyAst) -> Option<&Ident> {
    b.props.iter().find_map(|p| match &p.prop {
        BodyProp::Parent(id) => Some(id),
        _ => None,
    })
}

/// The properties of one body block; a property given twice and a bad point name are
/// reported (the first is kept).
fn gather<'a>(lw: &mut Lowerer, b: &'a BodyAst) -> BodyInfo<'a> {
    let mut info = BodyInfo {
        ast: b,
        parent: Frame::N,
        at: None,
        orients: Vec::new(),
        joint: None,
        mass: None,
        cm: None,
        inertia: None,
        spring: None,
        damper: None,
        points: Vec::new(),
        speed: None,
        inits: Vec::new(),
    };
    let mut seen: HashMap<&str, Span> = HashMap::new();
    // The points kept so far, by name (a body may have many).
    let mut point_names: HashMap<&str, &Ident> = HashMap::new();
    for p in &b.props {
        if given_twice(lw, b, p, &mut seen) {
            continue;
        }
        let span = p.key_span;
        match &p.prop {
            BodyProp::Parent(_) => {}
            BodyProp::At(v) => info.at = Some(v),
            BodyProp::Orient(axis, angle) => info.orients.push(Orient { axis, angle }),
            BodyProp::Joint(j) => info.joint = Some(j),
            BodyProp::Mass(e) => info.mass = Some(e),
            BodyProp::Cm(v) => info.cm = Some(v),
            BodyProp::Inertia(i) => info.inertia = Some(i),
            BodyProp::Spring(k, f) => {
                info.spring = Some(SpringProp {
                    k,
                    free: f.as_ref(),
                    span,
                })
            }
            BodyProp::Damper(c) => info.damper = Some(DamperProp { c, span }),
            BodyProp::Point(name, pos) => {
                if point_name_ok(lw, b, name, &point_names) {
                    point_names.insert(&name.name, name);
                    info.points.push(PointProp { name, pos });
                }
            }
            BodyProp::Speed(s) => info.speed = Some(s),
            BodyProp::Init(i) => info.inits.push(i),
        }
    }
    info
}

/// Whether `p` is a second line of a property a body has once (reported); records the
/// first in `seen`.
fn given_twice(
    lw: &mut Lowerer,
    b: &BodyAst,
    p: &ast::BodyPropAt,
    seen: &mut HashMap<&'static str, Span>,
) -> bool {
    let key = prop_name(&p.prop);
    if !SINGLE.contains(&key) {
        return false;
    }
    if let Some(&first) = seen.get(key) {
        lw.errs.push(
            Diagnostic::new(
                format!("`{key}` given twice for body `{}`", b.name.name),
                p.key_span,
            )
            .label("second time")
            .secondary(first, "first given here")
            .help(format!("a body has one `{key}`: remove one of the lines")),
        );
        return true;
    }
    seen.insert(key, p.key_span);
    false
}

/// Whether `n` may name a new point of body `b` (not `cm`, not one of `kept`); reports
/// why not.
fn point_name_ok(lw: &mut Lowerer, b: &BodyAst, n: &Ident, kept: &HashMap<&str, &Ident>) -> bool {
    if n.name == "cm" {
        lw.errs.push(
            Diagnostic::new("`cm` is the mass centre and cannot be a point name", n.span)
                .label("reserved point name")
                .help("set the mass centre with `cm (x, y, z)`, or pick another point name"),
        );
        false
    } else if let Some(first) = kept.get(n.name.as_str()) {
        lw.errs.push(
            Diagnostic::new(
                format!(
                    "point `{}` is defined twice on body `{}`",
                    n.name, b.name.name
                ),
                n.span,
            )
            .label("second definition")
            .secondary(first.span, "first defined here")
            .help("points of one body need distinct names"),
        );
        false
    } else {
        true
    }
}

/// The keyword of a body property.
fn prop_name(p: &BodyProp) -> &'static str {
    match p {
        BodyProp::Parent(_) => "parent",
        BodyProp::At(_) => "at",
        BodyProp::Orient(..) => "orient",
        BodyProp::Joint(_) => "joint",
        BodyProp::Mass(_) => "mass",
        BodyProp::Cm(_) => "cm",
        BodyProp::Inertia(_) => "inertia",
        BodyProp::Spring(..) => "spring",
        BodyProp::Damper(_) => "damper",
        BodyProp::Point(..) => "point",
        BodyProp::Speed(_) => "speed",
        BodyProp::Init(_) => "init",
    }
}
