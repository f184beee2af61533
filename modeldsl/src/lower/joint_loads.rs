//! Joint loads under constraints: `joint_force(B)` and `joint_moment(B)` are found by
//! Newton–Euler of B's subtree, which counts every force on the subtree from outside it
//! that the model applies, and takes the rest to come through B's joint. A speed or
//! configuration constraint on a point of a body (a `pos` or `vel` term: a rolling
//! contact, a knife edge, a loop closure) applies a force there that the model does not
//! list, so a joint load of a subtree holding such a body would wrongly include it; those
//! are refused. A constraint written in coordinates and speeds alone acts through the
//! joints of the coordinates it names, inside the subtree or across B's own joint, and
//! leaves the joint loads as they are.

use super::Lowerer;
use crate::ast::{File, Stmt};
use crate::diag::Diagnostic;
use crate::ir::{Body, ConfigurationConstraint, Expr, Frame, Output, Quantity, SpeedConstraint};

/// The bodies whose points the constraints' `pos` and `vel` terms name.
fn constrained_bodies(
    speed: &[SpeedConstraint],
    configuration: &[ConfigurationConstraint],
) -> Vec<usize> {
    let mut out = Vec::new();
    for e in speed
        .iter()
        .map(|c| &c.expr)
        .chain(configuration.iter().map(|c| &c.expr))
    {
        kin_bodies(e, &mut |q, b| {
            if matches!(q, Quantity::Pos | Quantity::Vel | Quantity::AngVel) && !out.contains(&b) {
                out.push(b);
            }
        });
    }
    out
}

/// Calls `f` with the quantity and the body of every kinematic term of `e` on a body.
fn kin_bodies(e: &Expr, f: &mut dyn FnMut(Quantity, usize)) {
    e.visit(&mut |e| {
        if let Expr::Kin {
            quantity, point, ..
        } = e
            && let Frame::Body(b) = point.frame
        {
            f(*quantity, b);
        }
    });
}

/// Whether body `b` is `top` or one of its descendants.
fn in_subtree(bodies: &[Body], top: usize, b: usize) -> bool {
    let mut at = Some(b);
    while let Some(k) = at {
        if k == top {
            return true;
        }
        at = match bodies[k].parent {
            Frame::Body(p) => Some(p),
            Frame::N => None,
        };
    }
    false
}

/// The model's pieces a joint load depends on.
pub struct Constraints<'a> {
    /// The bodies.
    pub bodies: &'a [Body],
    /// The speed constraints.
    pub speed: &'a [SpeedConstraint],
    /// The configuration constraints.
    pub configuration: &'a [ConfigurationConstraint],
}

/// Reports every output of `file` whose joint load's subtree holds a body a constraint
/// acts on at a point (see the module documentation).
pub fn check(lw: &mut Lowerer, file: &File, outputs: &[Output], model: &Constraints) {
    let constrained = constrained_bodies(model.speed, model.configuration);
    if constrained.is_empty() {
        return;
    }
    for s in &file.stmts {
        let Stmt::Output(name, _) = s else { continue };
        let Some(output) = outputs.iter().find(|o| o.name == name.name) else {
            continue;
        };
        let mut refused: Option<(usize, usize)> = None;
        kin_bodies(&output.expr, &mut |q, b| {
            let joint_load = matches!(q, Quantity::JointForce | Quantity::JointMoment);
            if joint_load
                && refused.is_none()
                && let Some(&c) = constrained
                    .iter()
                    .find(|&&c| in_subtree(model.bodies, b, c))
            {
                refused = Some((b, c));
            }
        });
        if let Some((b, c)) = refused {
            let (b, c) = (&model.bodies[b].name, &model.bodies[c].name);
            lw.errs.push(
                Diagnostic::new(
                    format!("the joint load of `{b}` would count a constraint force as coming through its joint"),
                    name.span,
                )
                .label(format!("a constraint acts on `{c}`, in the subtree of `{b}`, at a point"))
                .help("a joint load is Newton–Euler of the body and its descendants; a rolling contact, a knife edge or a loop closure on one of them pushes on it from outside, with a force the equations do not name"),
            );
        }
    }
}
