//! Force elements: line spring-dampers, point forces and moments.

use super::Lowerer;
use super::bodies::vec3;
use super::resolve::Ctx;
use crate::ast::{self, File, ForceAstKind, Ident, PointAst, Stmt, VecAst};
use crate::diag::{Diagnostic, Span};
use crate::ir::{self, Expr, ForceKind, Frame, PointRef};
use std::collections::HashMap;

/// The IR forces, in file order; a name used twice is reported (and both are kept).
pub fn lower_forces(lw: &mut Lowerer, file: &File) -> Vec<ir::Force> {
    let mut out = Vec::new();
    let mut seen: HashMap<String, Span> = HashMap::new();
    for s in &file.stmts {
        let Stmt::Force(f) = s else { continue };
        if let Some(&first) = seen.get(&f.name.name) {
            lw.errs.push(
                Diagnostic::new(
                    format!("force `{}` is defined twice", f.name.name),
                    f.name.span,
                )
                .label("second definition")
                .secondary(first, "first defined here")
                .help("forces and moments need distinct names"),
            );
        }
        seen.insert(f.name.name.clone(), f.name.span);
        if let Some(kind) = lower_force(lw, &f.kind) {
            out.push(ir::Force {
                name: f.name.name.clone(),
                kind,
            });
        }
    }
    out
}

/// Lowers one force statement; `None` after reporting a problem with its points or frames.
fn lower_force(lw: &mut Lowerer, kind: &ForceAstKind) -> Option<ForceKind> {
    match kind {
        ForceAstKind::Line { a, b, k, c, length } => line_force(lw, a, b, [k, c, length]),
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
        } => moment(lw, on, vector, frame.as_ref(), react.as_ref()),
    }
}

/// A spring-damper along the line between points `a` and `b`, with its stiffness,
/// damping and free length (each zero when not given).
fn line_force(
    lw: &mut Lowerer,
    a: &PointAst,
    b: &PointAst,
    coefs: [&Option<ast::Expr>; 3],
) -> Option<ForceKind> {
    let pa = point(lw, a);
    let pb = point(lw, b);
    let [k, c, length] = coefs.map(|e| match e {
        Some(e) => lw.expr(e, Ctx::COEFF).unwrap_or(Expr::zero()),
        None => Expr::zero(),
    });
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

/// A moment on body `on` (not `N`), in `frame` (`N` if none), with its reaction.
fn moment(
    lw: &mut Lowerer,
    on: &Ident,
    vector: &VecAst,
    frame: Option<&Ident>,
    react: Option<&Ident>,
) -> Option<ForceKind> {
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
    let f = frame_or_n(lw, frame);
    let r = react_body(lw, react);
    Some(ForceKind::Moment {
        on: body?,
        vector: v,
        frame: f?,
        react: r?,
    })
}

/// A point resolved, or `None` after reporting it.
fn point(lw: &mut Lowerer, p: &PointAst) -> Option<PointRef> {
    match lw.scope().point(p) {
        Ok(p) => Some(p),
        Err(d) => {
            lw.errs.push(d);
            None
        }
    }
}

/// A frame resolved (`N` when none is given), or `None` after reporting it.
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
