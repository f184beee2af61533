//! The model-wide lines: `model NAME "title"` (exactly one) and `gravity` (at most one).

use super::Lowerer;
use super::bodies;
use super::resolve::Ctx;
use crate::ast::{Axis, File, Ident, Quantity, Stmt};
use crate::diag::{Diagnostic, Span};
use crate::eval::eval;
use crate::ir::{Expr, Vec3};

/// The model's name and title, from its `model` line.
pub struct Header {
    /// The model's name (empty when the line is missing).
    pub name: String,
    /// Its title, if the line gives one.
    pub title: Option<String>,
}

/// The model's name and title from the file's one `model` line; a second line or a
/// missing one is reported.
pub fn model_line(lw: &mut Lowerer, file: &File) -> Header {
    let mut found: Option<(&Ident, &Option<String>)> = None;
    for s in &file.stmts {
        if let Stmt::Model(n, t) = s {
            if let Some((first, _)) = found {
                lw.errs.push(
                    Diagnostic::new("a second `model` line", n.span)
                        .label("the model is already named")
                        .secondary(first.span, "first named here")
                        .help("a file holds one model: remove one `model` line"),
                );
            } else {
                found = Some((n, t));
            }
        }
    }
    match found {
        Some((n, t)) => Header {
            name: n.name.clone(),
            title: t.clone(),
        },
        None => {
            lw.errs.push(
                Diagnostic::new("the file has no `model NAME` line", Span::new(0, 0))
                    .label("expected `model NAME \"title\"` at the top")
                    .help("start the file with e.g. `model pendulum \"a simple pendulum\"`"),
            );
            Header {
                name: String::new(),
                title: None,
            }
        }
    }
}

/// The gravity vector of the model.
pub struct Gravity {
    /// At the default parameters (SI).
    pub value: [f64; 3],
    /// As expressions, when its magnitude uses parameters.
    pub expr: Option<Vec3>,
}

/// The gravity vector from the file's `gravity` line (9.81 m/s² along -z without one);
/// a second line is reported and ignored.
pub fn gravity(lw: &mut Lowerer, file: &File) -> Gravity {
    let mut g = Gravity {
        value: [0.0, 0.0, -9.81],
        expr: None,
    };
    let mut seen: Option<Span> = None;
    for s in &file.stmts {
        let span = match s {
            Stmt::GravityOff(sp) => *sp,
            Stmt::Gravity(_, _, sp) => *sp,
            _ => continue,
        };
        if let Some(first) = seen {
            lw.errs.push(
                Diagnostic::new("gravity given twice", span)
                    .label("second `gravity` line")
                    .secondary(first, "first given here")
                    .help("keep one `gravity` line"),
            );
            continue;
        }
        seen = Some(span);
        match s {
            Stmt::GravityOff(_) => {
                g = Gravity {
                    value: [0.0; 3],
                    expr: None,
                }
            }
            Stmt::Gravity(q, axis, _) => {
                if let Some(given) = gravity_along(lw, q, axis) {
                    g = given;
                }
            }
            _ => {}
        }
    }
    g
}

/// The gravity of a `gravity MAGNITUDE along AXIS` line; `None` after reporting a problem
/// with its magnitude or axis.
fn gravity_along(lw: &mut Lowerer, q: &Quantity, axis: &Axis) -> Option<Gravity> {
    let e = lw.quantity(q, Ctx::params("the gravity magnitude"));
    let a = bodies::axis(lw, axis);
    let (Some(e), Some(a)) = (e, a) else {
        return None;
    };
    let v = eval(&e, &lw.values);
    let m = lw.finite(v, q.expr.span, "the gravity magnitude")?;
    let value = [m * a[0], m * a[1], m * a[2]];
    let expr = (!matches!(e, Expr::Num(_))).then(|| {
        a.map(|c| match c {
            0.0 => Expr::zero(),
            1.0 => e.clone(),
            -1.0 => Expr::Neg(Box::new(e.clone())),
            c => Expr::Mul(Box::new(e.clone()), Box::new(Expr::Num(c))),
        })
    });
    Some(Gravity { value, expr })
}
