//! Each body's IR: geometry, orientation, joint, mass properties (with the inertia
//! checks), joint springs and dampers, and named points.

use super::Lowerer;
use super::coords::{CoordInfo, CoordState};
use super::resolve::Ctx;
use super::tree::{BodyInfo, Tree};
use crate::ast::{Axis, InertiaAst, JointKindAst, VecAst};
use crate::diag::{Diagnostic, Span};
use crate::eval::{InertiaProblem, check_inertia, eval};
use crate::ir::{self, Expr, Vec3};

/// A unit axis from `x`, `-y`, ... or a vector (evaluated at the default parameters).
pub fn axis(lw: &mut Lowerer, a: &Axis) -> Option<[f64; 3]> {
    match a {
        Axis::Named {
            index, negative, ..
        } => {
            let mut v = [0.0; 3];
            v[*index] = if *negative { -1.0 } else { 1.0 };
            Some(v)
        }
        Axis::Vector(v) => {
            let mut c = [0.0; 3];
            for (k, e) in v.comps.iter().enumerate() {
                c[k] = lw.number_in(e, Ctx::constant("an axis direction"))?;
            }
            let n = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
            if !(n > 0.0 && n.is_finite()) {
                lw.errs.push(
                    Diagnostic::new("the axis is the zero vector", v.span)
                        .label("has no direction")
                        .help("give a non-zero direction, e.g. `(0, 0, 1)` or `z`"),
                );
                return None;
            }
            Some([c[0] / n, c[1] / n, c[2] / n])
        }
    }
}

/// A vector in a context, zeros on error.
pub fn vec3(lw: &mut Lowerer, v: &VecAst, ctx: Ctx) -> Vec3 {
    let [a, b, c] = &v.comps;
    [a, b, c].map(|e| lw.expr(e, ctx).unwrap_or(Expr::zero()))
}

/// The IR bodies: geometry, joints, mass properties, springs, points.
pub fn lower_bodies(lw: &mut Lowerer, tree: &Tree, coords: &[CoordInfo]) -> Vec<ir::Body> {
    tree.bodies
        .iter()
        .enumerate()
        .map(|(bi, b)| lower_body(lw, bi, b, coords))
        .collect()
}

/// The context of body geometry: joint positions, mass centres, points.
const GEOMETRY: Ctx = Ctx::params("body geometry");

/// A position, the origin when not given.
fn position(lw: &mut Lowerer, v: Option<&VecAst>) -> Vec3 {
    v.map_or_else(
        || [Expr::zero(), Expr::zero(), Expr::zero()],
        |v| vec3(lw, v, GEOMETRY),
    )
}

/// Body `bi` of the tree, its properties lowered in the order they are written in the
/// IR (which is the order of their diagnostics).
fn lower_body(lw: &mut Lowerer, bi: usize, b: &BodyInfo, coords: &[CoordInfo]) -> ir::Body {
    let at = position(lw, b.at);
    let orient = orientation(lw, b);
    let mine: Vec<usize> = (0..coords.len())
        .filter(|&i| coords[i].body == bi)
        .collect();
    let joint = joint(lw, b, &mine);
    let one_dof = matches!(
        joint,
        ir::Joint::Revolute { .. } | ir::Joint::Prismatic { .. }
    );
    let first = mine.first().copied().unwrap_or(0);
    let coupling = Coupling {
        one_dof,
        driven: one_dof && coords[first].state == CoordState::Driven,
    };
    let spring = spring(lw, b, coupling);
    let damper = damper(lw, b, coupling);
    let mass = mass(lw, b);
    let cm = position(lw, b.cm);
    let inertia = inertia(lw, b.inertia, &b.ast.name.name);
    let points = b
        .points
        .iter()
        .map(|p| ir::NamedPoint {
            name: p.name.name.clone(),
            pos: vec3(lw, p.pos, GEOMETRY),
        })
        .collect();
    ir::Body {
        name: b.ast.name.name.clone(),
        parent: b.parent,
        at,
        orient,
        joint,
        mass,
        cm,
        inertia,
        spring,
        damper,
        points,
    }
}

/// The body's `orient` rotations (axis, angle), in order; one with an error is left out.
fn orientation(lw: &mut Lowerer, b: &BodyInfo) -> Vec<(Vec3, Expr)> {
    let mut orient = Vec::new();
    for o in &b.orients {
        let ax = axis(lw, o.axis);
        let ang = lw.quantity(o.angle, Ctx::params("an orient angle"));
        if let (Some(ax), Some(ang)) = (ax, ang) {
            orient.push((ax.map(Expr::Num), ang));
        }
    }
    orient
}

/// The body's joint; `mine` are the IR indices of its coordinates, in order.
fn joint(lw: &mut Lowerer, b: &BodyInfo, mine: &[usize]) -> ir::Joint {
    let first = mine.first().copied().unwrap_or(0);
    let revolute = |axis| ir::Joint::Revolute { axis, coord: first };
    match b.joint.map(|j| &j.kind) {
        None | Some(JointKindAst::Fixed) => ir::Joint::Fixed,
        Some(JointKindAst::Free) => {
            let mut c = [0; 6];
            for (k, slot) in c.iter_mut().enumerate() {
                *slot = mine.get(k).copied().unwrap_or(0);
            }
            ir::Joint::Free { coords: c }
        }
        Some(JointKindAst::FreeQuaternion) => {
            let mut c = [0; 7];
            for (k, slot) in c.iter_mut().enumerate() {
                *slot = mine.get(k).copied().unwrap_or(0);
            }
            ir::Joint::FreeQuaternion { coords: c }
        }
        Some(JointKindAst::Spherical) => {
            let mut c = [0; 3];
            for (k, slot) in c.iter_mut().enumerate() {
                *slot = mine.get(k).copied().unwrap_or(0);
            }
            ir::Joint::Spherical { coords: c }
        }
        Some(JointKindAst::Revolute(a)) => revolute(axis(lw, a).unwrap_or([0.0, 0.0, 1.0])),
        Some(JointKindAst::Prismatic(a)) => ir::Joint::Prismatic {
            axis: axis(lw, a).unwrap_or([0.0, 0.0, 1.0]),
            coord: first,
        },
        Some(JointKindAst::Feather) => revolute([1.0, 0.0, 0.0]),
        Some(JointKindAst::Flap) => revolute([0.0, -1.0, 0.0]),
        Some(JointKindAst::Lag) => revolute([0.0, 0.0, -1.0]),
    }
}

/// What a joint spring or damper acts through.
#[derive(Clone, Copy)]
struct Coupling {
    /// The joint has one coordinate.
    one_dof: bool,
    /// That coordinate is driven.
    driven: bool,
}

/// Whether a joint `what` (spring or damper) written at `span` can act on the joint;
/// reports why not.
fn coupling_ok(lw: &mut Lowerer, b: &BodyInfo, joint: Coupling, span: Span, what: &str) -> bool {
    if !joint.one_dof {
        lw.errs.push(
            Diagnostic::new(format!("a joint {what} needs a one-coordinate joint"), span)
                .label(format!(
                    "body `{}` has no single joint coordinate",
                    b.ast.name.name
                ))
                .help("use a `force NAME between P1 P2 spring K damper C` line for other joints"),
        );
        false
    } else if joint.driven {
        lw.errs.push(
            Diagnostic::new(
                format!("a joint {what} on a driven joint has no effect"),
                span,
            )
            .label("the joint coordinate is prescribed")
            .help("remove it, or make the joint free by removing `driven`"),
        );
        false
    } else {
        true
    }
}

/// The body's joint spring, if it has one that can act.
fn spring(lw: &mut Lowerer, b: &BodyInfo, joint: Coupling) -> Option<ir::Spring> {
    let s = b.spring.as_ref()?;
    if !coupling_ok(lw, b, joint, s.span, "spring") {
        return None;
    }
    Some(ir::Spring {
        k: lw.quantity(s.k, Ctx::COEFF).unwrap_or(Expr::zero()),
        free: s
            .free
            .and_then(|f| lw.quantity(f, Ctx::COEFF))
            .unwrap_or(Expr::zero()),
    })
}

/// The body's joint damping coefficient, if it has a damper that can act.
fn damper(lw: &mut Lowerer, b: &BodyInfo, joint: Coupling) -> Option<Expr> {
    let d = b.damper.as_ref()?;
    if !coupling_ok(lw, b, joint, d.span, "damper") {
        return None;
    }
    Some(lw.quantity(d.c, Ctx::COEFF).unwrap_or(Expr::zero()))
}

/// The body's mass (zero when not given), after checking it is not negative, nor set to
/// zero from outside when the file gives it one.
fn mass(lw: &mut Lowerer, b: &BodyInfo) -> Expr {
    let Some(m) = b.mass else {
        return Expr::zero();
    };
    let e = lw
        .quantity(m, Ctx::params("a mass"))
        .unwrap_or(Expr::zero());
    let at = if lw.overrides.is_empty() {
        "at the default parameters"
    } else {
        "with the parameters set"
    };
    let v = eval(&e, &lw.values);
    if let Some(v) = v
        && v < 0.0
    {
        lw.errs.push(
            Diagnostic::new(
                format!("negative mass {v} kg for body `{}`", b.ast.name.name),
                m.expr.span,
            )
            .label(format!("evaluates below zero {at}"))
            .help("a mass must be zero (massless) or positive"),
        );
    } else if v == Some(0.0) && eval(&e, &lw.file_values).is_some_and(|d| d > 0.0) {
        // Set to zero from outside: the equations of a body that has mass in the file
        // would be singular.
        lw.errs.push(
            Diagnostic::new(
                format!("zero mass for body `{}`", b.ast.name.name),
                m.expr.span,
            )
            .label(format!("evaluates to zero {at}"))
            .help("a body with a mass in the file must keep a positive mass"),
        );
    }
    e
}

/// The inertia matrix about the mass centre (zero when not given), after checking that
/// some rigid body can have it.
fn inertia(lw: &mut Lowerer, ia: Option<&InertiaAst>, body: &str) -> [[Expr; 3]; 3] {
    let ctx = Ctx::params("an inertia");
    let z = Expr::zero;
    let (m, spans, whole): ([[Expr; 3]; 3], [[Span; 3]; 3], Span) = match ia {
        None => return [[z(), z(), z()], [z(), z(), z()], [z(), z(), z()]],
        Some(InertiaAst::Diag(v)) => {
            let [a, b, c] = vec3(lw, v, ctx);
            let s = [v.comps[0].span, v.comps[1].span, v.comps[2].span];
            (
                [[a, z(), z()], [z(), b, z()], [z(), z(), c]],
                [s, s, s],
                v.span,
            )
        }
        Some(InertiaAst::Full(rows, span)) => {
            let m = rows.each_ref().map(|r| {
                r.each_ref()
                    .map(|e| lw.expr(e, ctx).unwrap_or(Expr::zero()))
            });
            let s = rows.each_ref().map(|r| r.each_ref().map(|e| e.span));
            (m, s, *span)
        }
    };
    let vals = m
        .each_ref()
        .map(|r| r.each_ref().map(|e| eval(e, &lw.values)));
    if vals.iter().flatten().any(|v| v.is_none()) {
        return m;
    }
    let num = vals.map(|r| r.map(|v| v.unwrap_or(0.0)));
    let help = "an inertia matrix is symmetric, positive semi-definite, and its principal moments satisfy A + B >= C";
    match check_inertia(num) {
        None => {}
        Some(InertiaProblem::NotSymmetric(r, c)) => lw.errs.push(
            Diagnostic::new(format!("the inertia matrix of `{body}` is not symmetric: I[{r}][{c}] = {} but I[{c}][{r}] = {}", num[r][c], num[c][r]), spans[r][c])
                .label("differs from its mirror entry")
                .secondary(spans[c][r], "mirror entry")
                .help(help),
        ),
        Some(InertiaProblem::NotPsd(ev)) => lw.errs.push(
            Diagnostic::new(format!("the inertia matrix of `{body}` is not positive semi-definite (a principal moment is {})", num_text(ev)), whole)
                .label("has a negative principal moment")
                .help(help),
        ),
        Some(InertiaProblem::Triangle(ev)) => lw.errs.push(
            Diagnostic::new(format!("the inertia of `{body}` violates the triangle inequality: principal moments {} + {} < {}", num_text(ev[0]), num_text(ev[1]), num_text(ev[2])), whole)
                .label("no rigid body has these moments")
                .help(help),
        ),
        Some(InertiaProblem::NotFinite) => lw.errs.push(
            Diagnostic::new(format!("the inertia of `{body}` is not finite"), whole).label("infinite or NaN").help(help),
        ),
    }
    m
}

/// A number for a message: plain for ordinary magnitudes, scientific otherwise.
fn num_text(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-3..1e4).contains(&a) {
        format!("{}", (v * 1e6).round() / 1e6)
    } else {
        format!("{v:.4e}")
    }
}
