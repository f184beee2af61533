//! Each body's IR: geometry, orientation, joint, mass properties (with the inertia
//! checks), joint springs and dampers, and named points.

use super::Lowerer;
use super::coords::{CoordInfo, CoordState};
use super::resolve::Ctx;
use super::tree::Tree;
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
    let geo = Ctx::params("body geometry");
    let mut out = Vec::new();
    for (bi, b) in tree.bodies.iter().enumerate() {
        let zero = || [Expr::zero(), Expr::zero(), Expr::zero()];
        let at = b.at.map_or_else(zero, |v| vec3(lw, v, geo));
        let mut orient = Vec::new();
        for (a, q) in &b.orients {
            let ax = axis(lw, a);
            let ang = lw.quantity(q, Ctx::params("an orient angle"));
            if let (Some(ax), Some(ang)) = (ax, ang) {
                orient.push((ax.map(Expr::Num), ang));
            }
        }
        let mine: Vec<usize> = (0..coords.len())
            .filter(|&i| coords[i].body == bi)
            .collect();
        let first = mine.first().copied().unwrap_or(0);
        let joint = match b.joint.map(|j| &j.kind) {
            None | Some(JointKindAst::Fixed) => ir::Joint::Fixed,
            Some(JointKindAst::Free) => {
                let mut c = [0; 6];
                for (k, slot) in c.iter_mut().enumerate() {
                    *slot = mine.get(k).copied().unwrap_or(0);
                }
                ir::Joint::Free { coords: c }
            }
            Some(JointKindAst::Revolute(a)) => ir::Joint::Revolute {
                axis: axis(lw, a).unwrap_or([0.0, 0.0, 1.0]),
                coord: first,
            },
            Some(JointKindAst::Prismatic(a)) => ir::Joint::Prismatic {
                axis: axis(lw, a).unwrap_or([0.0, 0.0, 1.0]),
                coord: first,
            },
            Some(JointKindAst::Feather) => ir::Joint::Revolute {
                axis: [1.0, 0.0, 0.0],
                coord: first,
            },
            Some(JointKindAst::Flap) => ir::Joint::Revolute {
                axis: [0.0, -1.0, 0.0],
                coord: first,
            },
            Some(JointKindAst::Lag) => ir::Joint::Revolute {
                axis: [0.0, 0.0, -1.0],
                coord: first,
            },
        };
        let one_dof = matches!(
            joint,
            ir::Joint::Revolute { .. } | ir::Joint::Prismatic { .. }
        );
        let driven = one_dof && coords[first].state == CoordState::Driven;
        let check_sd = |lw: &mut Lowerer, span: Span, what: &str| {
            if !one_dof {
                lw.errs.push(Diagnostic::new(format!("a joint {what} needs a one-coordinate joint"), span)
                    .label(format!("body `{}` has no single joint coordinate", b.ast.name.name))
                    .help("use a `force NAME between P1 P2 spring K damper C` line for other joints"));
                false
            } else if driven {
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
        };
        let spring = match b.spring {
            Some((k, free, span)) if check_sd(lw, span, "spring") => Some(ir::Spring {
                k: lw.quantity(k, Ctx::COEFF).unwrap_or(Expr::zero()),
                free: free
                    .and_then(|f| lw.quantity(f, Ctx::COEFF))
                    .unwrap_or(Expr::zero()),
            }),
            _ => None,
        };
        let damper = match b.damper {
            Some((c, span)) if check_sd(lw, span, "damper") => {
                Some(lw.quantity(c, Ctx::COEFF).unwrap_or(Expr::zero()))
            }
            _ => None,
        };
        let mass = match b.mass {
            Some(m) => {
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
                    // Set to zero from outside: the equations of a body that has mass in
                    // the file would be singular.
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
            None => Expr::zero(),
        };
        let cm = b.cm.map_or_else(zero, |v| vec3(lw, v, geo));
        let inertia = inertia(lw, b.inertia, &b.ast.name.name);
        let points = b
            .points
            .iter()
            .map(|(n, v)| ir::NamedPoint {
                name: n.name.clone(),
                pos: vec3(lw, v, geo),
            })
            .collect();
        out.push(ir::Body {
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
        });
    }
    out
}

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
