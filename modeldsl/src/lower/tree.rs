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
    pub(crate) at: Option<&'a VecAst>,
    pub(crate) orients: Vec<(&'a Axis, &'a ast::Quantity)>,
    pub(crate) joint: Option<&'a ast::JointAst>,
    pub(crate) mass: Option<&'a ast::Quantity>,
    pub(crate) cm: Option<&'a VecAst>,
    pub(crate) inertia: Option<&'a InertiaAst>,
    pub(crate) spring: Option<(&'a ast::Quantity, Option<&'a ast::Quantity>, Span)>,
    pub(crate) damper: Option<(&'a ast::Quantity, Span)>,
    pub(crate) points: Vec<(&'a Ident, &'a VecAst)>,
    pub(crate) speed: Option<&'a Ident>,
    pub(crate) inits: Vec<&'a ast::InitAst>,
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

const SINGLE: [&str; 9] = [
    "parent", "at", "joint", "mass", "cm", "inertia", "spring", "damper", "speed",
];

/// Gathers each body's properties, resolves parents, rejects cycles, and orders the bodies.
pub fn tree<'a>(lw: &mut Lowerer, asts: &[&'a BodyAst]) -> Tree<'a> {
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
    let mut infos: Vec<BodyInfo<'a>> = asts.iter().map(|b| gather(lw, b)).collect();
    // Parents as file indices (None = N).
    let mut parent: Vec<Option<usize>> = vec![None; asts.len()];
    for (i, b) in asts.iter().enumerate() {
        let Some(p) = b.props.iter().find_map(|p| match &p.prop {
            BodyProp::Parent(id) => Some(id),
            _ => None,
        }) else {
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
                    .help(super::resolve::suggest_or(
                        &p.name,
                        by_name.keys().copied().chain(["N"]),
                        "the parent is `N` or the name of another body",
                    )),
            ),
        }
    }
    // Cycles: walk up from each body; a body seen twice on one walk closes a cycle.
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
    // Break cycles (already reported) so that ordering terminates.
    for i in 0..asts.len() {
        if reported[i] {
            parent[i] = None;
        }
    }
    // Order: parents before children, otherwise file order.
    let mut placed = vec![usize::MAX; asts.len()];
    let mut order = Vec::new();
    for i in 0..asts.len() {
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
    for (i, info) in infos.iter_mut().enumerate() {
        info.parent = parent[i].map_or(Frame::N, |p| Frame::Body(placed[p]));
    }
    let mut slots: Vec<Option<BodyInfo<'a>>> = infos.into_iter().map(Some).collect();
    let bodies: Vec<BodyInfo<'a>> = order.iter().filter_map(|&i| slots[i].take()).collect();
    lw.points = bodies
        .iter()
        .map(|b| b.points.iter().map(|p| p.0.name.clone()).collect())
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
    Tree { bodies }
}

fn parent_ident(b: &BodyAst) -> Option<&Ident> {
    b.props.iter().find_map(|p| match &p.prop {
        BodyProp::Parent(id) => Some(id),
        _ => None,
    })
}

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
        let key = prop_name(&p.prop);
        if SINGLE.contains(&key) {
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
                continue;
            }
            seen.insert(key, p.key_span);
        }
        match &p.prop {
            BodyProp::Parent(_) => {}
            BodyProp::At(v) => info.at = Some(v),
            BodyProp::Orient(a, q) => info.orients.push((a, q)),
            BodyProp::Joint(j) => info.joint = Some(j),
            BodyProp::Mass(e) => info.mass = Some(e),
            BodyProp::Cm(v) => info.cm = Some(v),
            BodyProp::Inertia(i) => info.inertia = Some(i),
            BodyProp::Spring(k, f) => info.spring = Some((k, f.as_ref(), p.key_span)),
            BodyProp::Damper(c) => info.damper = Some((c, p.key_span)),
            BodyProp::Point(n, v) => {
                if n.name == "cm" {
                    lw.errs.push(
                        Diagnostic::new(
                            "`cm` is the mass centre and cannot be a point name",
                            n.span,
                        )
                        .label("reserved point name")
                        .help(
                            "set the mass centre with `cm (x, y, z)`, or pick another point name",
                        ),
                    );
                } else if let Some(first) = point_names.get(n.name.as_str()) {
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
                } else {
                    point_names.insert(&n.name, n);
                    info.points.push((n, v));
                }
            }
            BodyProp::Speed(s) => info.speed = Some(s),
            BodyProp::Init(i) => info.inits.push(i),
        }
    }
    info
}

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
