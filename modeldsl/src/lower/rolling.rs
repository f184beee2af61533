//! `rolling WHEEL radius R axle AXIS dependent U1, U2 [height Q]`: a wheel rolling without
//! slipping on the ground, the plane through the origin of `N` normal to gravity.
//!
//! The statement names the wheel's contact point `WHEEL.contact` and becomes ordinary
//! constraints on it: the two ground-plane components of its velocity vanish (speed
//! constraints that eliminate `U1` and `U2`), and, with `height Q`, its depth below the
//! ground vanishes (a configuration constraint that determines `Q`). Without `height` the
//! body chain itself must hold the wheel on the ground, as when the chain starts at the
//! contact point; the derivation checks that it does.

use super::Lowerer;
use super::bodies;
use super::configuration_constraints::dependent_coordinate;
use super::resolve::Ctx;
use super::speed_constraints::dependent_speed;
use super::suggest::suggest_or;
use crate::ast::{File, RollingAst, Stmt};
use crate::diag::Diagnostic;
use crate::ir::{self, Expr, Frame, PointKind, PointRef, Quantity};

/// A `rolling` statement whose wheel was declared, with its index into the model's wheels.
pub struct Declared<'f> {
    /// The statement.
    pub ast: &'f RollingAst,
    /// Index into [`ir::Model::wheels`].
    pub wheel: usize,
}

/// The wheels of `file`'s `rolling` statements, registered with `lw` so that expressions
/// may name their contact points; `gravity` is the model's gravity vector.
pub fn declare<'f>(
    lw: &mut Lowerer,
    file: &'f File,
    gravity: [f64; 3],
) -> (Vec<ir::Wheel>, Vec<Declared<'f>>) {
    let mut wheels = Vec::new();
    let mut declared = Vec::new();
    for s in &file.stmts {
        let Stmt::Rolling(r) = s else {
            continue;
        };
        if let Some(wheel) = declare_one(lw, r, gravity) {
            lw.wheels.insert(wheel.body, wheels.len());
            declared.push(Declared {
                ast: r,
                wheel: wheels.len(),
            });
            wheels.push(wheel);
        }
    }
    (wheels, declared)
}

fn declare_one(lw: &mut Lowerer, r: &RollingAst, gravity: [f64; 3]) -> Option<ir::Wheel> {
    let radius = lw.quantity(&r.radius, Ctx::params("a wheel radius"));
    let axle = bodies::axis(lw, &r.axle);
    let Some(&body) = lw.bodies.get(&r.wheel.name) else {
        let help = suggest_or(
            &r.wheel.name,
            lw.bodies.keys().map(String::as_str),
            "the wheel is a body declared with `body NAME { ... }`",
        );
        lw.errs.push(
            Diagnostic::new(format!("unknown wheel `{}`", r.wheel.name), r.wheel.span)
                .label("no body has this name")
                .help(help),
        );
        return None;
    };
    if lw.wheels.contains_key(&body) {
        lw.errs.push(
            Diagnostic::new(format!("`{}` already rolls", r.wheel.name), r.wheel.span)
                .label("a second `rolling` statement for this body")
                .help("a wheel touches the ground at one point: keep one `rolling` line"),
        );
        return None;
    }
    if lw.point_index[body].contains_key("contact") {
        lw.errs.push(
            Diagnostic::new(
                format!("`{}` has a point named `contact`", r.wheel.name),
                r.wheel.span,
            )
            .label("a rolling wheel's contact point is `WHEEL.contact`")
            .help("rename the body's point"),
        );
        return None;
    }
    let norm = gravity.iter().map(|g| g * g).sum::<f64>().sqrt();
    if norm == 0.0 {
        lw.errs.push(
            Diagnostic::new("a wheel rolls on the ground, and this model has no gravity", r.span)
                .label("rolls on a ground plane that gravity would define")
                .help("the ground is the plane through the origin of N normal to gravity: add `gravity G along AXIS`, e.g. `gravity g along -z`"),
        );
        return None;
    }
    let (radius, axle) = (radius?, axle?);
    match crate::eval::eval(&radius, &lw.values) {
        Some(v) if v > 0.0 => {}
        _ => {
            lw.errs.push(
                Diagnostic::new("a wheel's radius must be positive", r.radius.expr.span)
                    .label("not positive at the default parameters")
                    .help("give the rim's radius, e.g. `radius 0.3 m`"),
            );
            return None;
        }
    }
    Some(ir::Wheel {
        body,
        radius,
        axle,
        down: gravity.map(|g| g / norm),
        height: r.height.is_some(),
    })
}

/// `Σ dir_i · Q(WHEEL.contact)_i` in `N` components: the contact point's quantity along
/// a fixed direction.
fn along(quantity: Quantity, wheel: &ir::Wheel, index: usize, dir: [f64; 3]) -> Expr {
    let point = PointRef {
        frame: Frame::Body(wheel.body),
        which: PointKind::Contact(index),
    };
    let mut sum: Option<Expr> = None;
    for (component, &d) in dir.iter().enumerate() {
        if d == 0.0 {
            continue;
        }
        let kin = Expr::Kin {
            quantity,
            point: point.clone(),
            component,
            frame: Frame::N,
        };
        let term = if d == 1.0 {
            kin
        } else {
            Expr::Mul(Box::new(Expr::Num(d)), Box::new(kin))
        };
        sum = Some(match sum {
            None => term,
            Some(s) => Expr::Add(Box::new(s), Box::new(term)),
        });
    }
    sum.unwrap_or_else(Expr::zero)
}

/// Two unit directions spanning the ground plane normal to `down`: the other two axes of
/// `N` when `down` is along one of them.
fn ground_directions(down: [f64; 3]) -> [[f64; 3]; 2] {
    if let Some(k) = down.iter().position(|d| d.abs() == 1.0) {
        let axis = |i: usize| {
            let mut v = [0.0; 3];
            v[i] = 1.0;
            v
        };
        return [axis((k + 1) % 3), axis((k + 2) % 3)];
    }
    // The axis of N least along `down`, less its part along `down`, then `down ×` it.
    let k = (0..3)
        .min_by(|&a, &b| down[a].abs().total_cmp(&down[b].abs()))
        .unwrap_or(0);
    let mut t1 = [0.0; 3];
    t1[k] = 1.0;
    let along_down = down[k];
    let t1 = [0, 1, 2].map(|i| t1[i] - along_down * down[i]);
    let n = t1.iter().map(|x| x * x).sum::<f64>().sqrt();
    let t1 = t1.map(|x| x / n);
    let t2 = [
        down[1] * t1[2] - down[2] * t1[1],
        down[2] * t1[0] - down[0] * t1[2],
        down[0] * t1[1] - down[1] * t1[0],
    ];
    [t1, t2]
}

/// The configuration constraints of the wheels that name a `height` coordinate: the
/// contact's depth below the ground vanishes. `taken` are the speeds made dependent so far.
pub fn height_constraints(
    lw: &mut Lowerer,
    wheels: &[ir::Wheel],
    declared: &[Declared],
    speeds: &[ir::Speed],
    taken: &[usize],
) -> Vec<ir::ConfigurationConstraint> {
    let mut out: Vec<ir::ConfigurationConstraint> = Vec::new();
    for d in declared {
        let Some(q) = &d.ast.height else {
            continue;
        };
        let wheel = &wheels[d.wheel];
        let expr = along(Quantity::Pos, wheel, d.wheel, wheel.down);
        let mut all = taken.to_vec();
        all.extend(out.iter().map(|c| c.dependent));
        if let Some((coordinate, dependent)) =
            dependent_coordinate(lw, Some(q), &expr, d.ast.span, speeds, &all)
        {
            out.push(ir::ConfigurationConstraint {
                expr,
                coordinate,
                dependent,
            });
        }
    }
    out
}

/// The no-slip speed constraints of the wheels, two each: the contact point's velocity
/// along the ground vanishes. `taken` are the speeds made dependent so far.
pub fn slip_constraints(
    lw: &mut Lowerer,
    wheels: &[ir::Wheel],
    declared: &[Declared],
    speeds: &[ir::Speed],
    taken: &[usize],
) -> Vec<ir::SpeedConstraint> {
    let mut out: Vec<ir::SpeedConstraint> = Vec::new();
    for d in declared {
        let wheel = &wheels[d.wheel];
        for (dir, u) in ground_directions(wheel.down).iter().zip(&d.ast.dependent) {
            let expr = along(Quantity::Vel, wheel, d.wheel, *dir);
            let mut all = taken.to_vec();
            all.extend(out.iter().map(|c| c.dependent));
            if let Some(dependent) = dependent_speed(lw, Some(u), &expr, d.ast.span, speeds, &all) {
                out.push(ir::SpeedConstraint { expr, dependent });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::ground_directions;

    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        a.iter().zip(&b).map(|(x, y)| x * y).sum()
    }

    #[test]
    fn the_ground_directions_are_orthonormal_and_normal_to_gravity() {
        let tilted = {
            let v = [0.3, -0.2, -0.9f64];
            let n = dot(v, v).sqrt();
            v.map(|x| x / n)
        };
        for down in [[0.0, 0.0, -1.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0], tilted] {
            let [t1, t2] = ground_directions(down);
            for (a, b, want) in [
                (t1, t1, 1.0),
                (t2, t2, 1.0),
                (t1, t2, 0.0),
                (t1, down, 0.0),
                (t2, down, 0.0),
            ] {
                assert!((dot(a, b) - want).abs() < 1e-15, "{down:?}: {t1:?} {t2:?}");
            }
        }
        // Gravity along an axis of N: the other two axes, as written.
        assert_eq!(
            ground_directions([0.0, 0.0, 1.0]),
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
        );
    }
}
