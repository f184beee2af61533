//! Force elements: line spring-dampers, point forces and moments.

use super::Lowerer;
use super::bodies::vec3;
use super::resolve::Ctx;
use crate::ast::{ForceAstKind, Ident};
use crate::diag::Diagnostic;
use crate::ir::{Expr, ForceKind, Frame};

/// Lowers one force statement; `None` after reporting a problem with its points or frames.
pub fn lower_force(lw: &mut Lowerer, kind: &ForceAstKind) -> Option<ForceKind> {
    match kind {
        ForceAstKind::Line { a, b, k, c, length } => {
            let pa = point(lw, a);
            let pb = point(lw, b);
            let mut coef = |e: &Option<crate::ast::Expr>| match e {
                Some(e) => lw.expr(e, Ctx::COEFF).unwrap_or(Expr::zero()),
                None => Expr::zero(),
            };
            let (k, c, length) = (coef(k), coef(c), coef(length));
            if let (Some(pa), Some(pb)) = (&pa, &pb)
                && pa == pb
            {
                lw.errs.push(
                    Diagnostic::new("a line force between a point and itself", b.span)
                        .label("same point as the first")
                        .secondary(a.span, "first point")
                        .help("a line force acts along the line between two different points"),
                );
                return None;
            }
            Some(ForceKind::Line {
                a: pa?,
                b: pb?,
                k,
                c,
                length,
            })
        }
        ForceAstKind::Point {
            at,
            vector,
            frame,
            react,
        } => {
            let p = point(lw, at);
            let v = vec3(lw, vector, Ctx::FORCE);
            let f = frame_or_n(lw, frame.as_ref());
            let r = react_body(lw, react.as_ref());
            Some(ForceKind::Point {
                at: p?,
                vector: v,
                frame: f?,
                react: r?,
            })
        }
        ForceAstKind::Moment {
            on,
            vector,
            frame,
            react,
        } => {
            let body = match lw.scope().frame(on) {
                Ok(Frame::N) => {
                    lw.errs.push(
                        Diagnostic::new("a moment cannot act on `N`", on.span)
                            .label("the inertial frame")
                            .help("a moment acts on a body; use `react BODY` for its reaction"),
                    );
                    None
                }
                Ok(f) => Some(f),
                Err(d) => {
                    lw.errs.push(Diagnostic {
                        message: format!("moment on a body that does not exist: `{}`", on.name),
                        ..d
                    });
                    None
                }
            };
            let v = vec3(lw, vector, Ctx::FORCE);
            let f = frame_or_n(lw, frame.as_ref());
            let r = react_body(lw, react.as_ref());
            Some(ForceKind::Moment {
                on: body?,
                vector: v,
                frame: f?,
                react: r?,
            })
        }
    }
}

fn point(lw: &mut Lowerer, p: &crate::ast::PointAst) -> Option<crate::ir::PointRef> {
    match lw.scope().point(p) {
        Ok(p) => Some(p),
        Err(d) => {
            lw.errs.push(d);
            None
        }
    }
}

fn frame_or_n(lw: &mut Lowerer, f: Option<&Ident>) -> Option<Frame> {
    match f.map(|f| lw.scope().frame(f)) {
        None => Some(Frame::N),
        Some(Ok(f)) => Some(f),
        Some(Err(d)) => {
            lw.errs.push(d);
            None
        }
    }
}

/// `react BODY`: a body (not `N`, which needs no reaction), or nothing. The outer `None`
/// means an error was reported.
fn react_body(lw: &mut Lowerer, r: Option<&Ident>) -> Option<Option<Frame>> {
    let Some(r) = r else { return Some(None) };
    match lw.scope().frame(r) {
        Ok(Frame::N) => {
            lw.errs.push(
                Diagnostic::new("`react N` has no effect", r.span)
                    .label("the inertial frame takes no reaction")
                    .help(
                        "remove `react N`; name a body to apply the equal and opposite load to it",
                    ),
            );
            None
        }
        Ok(f) => Some(Some(f)),
        Err(d) => {
            lw.errs.push(Diagnostic {
                message: format!("reaction on a body that does not exist: `{}`", r.name),
                ..d
            });
            None
        }
    }
}
