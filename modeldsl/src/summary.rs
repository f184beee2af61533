//! Human-readable text for a model: the `kanesim check` summary and an expression printer.

use crate::ir::{CoordKind, Expr, ForceKind, Frame, Func, Joint, Model, PointKind, PointRef};
use std::fmt::Write;

/// Prints an IR expression with names (parameters, inputs, coordinates, speeds, points).
pub fn expr_to_string(model: &Model, e: &Expr) -> String {
    let mut s = String::new();
    write_expr(model, e, 0, &mut s);
    s
}

/// Binding strength of an expression's top operator (higher binds tighter).
fn prec(e: &Expr) -> u8 {
    match e {
        Expr::Add(..) | Expr::Sub(..) => 1,
        Expr::Mul(..) | Expr::Div(..) => 2,
        Expr::Neg(_) => 3,
        Expr::Pow(..) => 4,
        Expr::Num(v) if *v < 0.0 => 3,
        _ => 5,
    }
}

/// Writes `e` to `out`, in parentheses when its top operator binds less tightly than
/// `min`.
fn write_expr(m: &Model, e: &Expr, min: u8, out: &mut String) {
    let p = prec(e);
    let paren = p < min;
    if paren {
        out.push('(');
    }
    let bin = |a: &Expr, op: &str, b: &Expr, out: &mut String, la: u8, lb: u8| {
        write_expr(m, a, la, out);
        out.push_str(op);
        write_expr(m, b, lb, out);
    };
    match e {
        Expr::Num(v) => {
            let _ = write!(out, "{v}");
        }
        Expr::Pi => out.push_str("pi"),
        Expr::Time => out.push('t'),
        Expr::Param(i) => out.push_str(m.params.get(*i).map_or("?", |p| p.name.as_str())),
        Expr::Input(i) => out.push_str(m.inputs.get(*i).map_or("?", |p| p.name.as_str())),
        Expr::Coord(i) => out.push_str(m.coords.get(*i).map_or("?", |p| p.name.as_str())),
        Expr::Speed(i) => out.push_str(m.speeds.get(*i).map_or("?", |p| p.name.as_str())),
        Expr::Neg(a) => {
            out.push('-');
            write_expr(m, a, 3, out);
        }
        Expr::Add(a, b) => bin(a, " + ", b, out, 1, 2),
        Expr::Sub(a, b) => bin(a, " - ", b, out, 1, 2),
        Expr::Mul(a, b) => bin(a, "*", b, out, 2, 3),
        Expr::Div(a, b) => bin(a, "/", b, out, 2, 3),
        Expr::Pow(a, b) => bin(a, "^", b, out, 5, 4),
        Expr::Call(Func::If(cmp), args) if args.len() == 4 => {
            out.push_str("if(");
            write_expr(m, &args[0], 0, out);
            let _ = write!(out, " {} ", cmp.symbol());
            write_expr(m, &args[1], 0, out);
            for a in &args[2..] {
                out.push_str(", ");
                write_expr(m, a, 0, out);
            }
            out.push(')');
        }
        Expr::Call(f, args) => {
            out.push_str(f.name());
            out.push('(');
            for (k, a) in args.iter().enumerate() {
                if k > 0 {
                    out.push_str(", ");
                }
                write_expr(m, a, 0, out);
            }
            out.push(')');
        }
        Expr::Kin {
            quantity,
            point,
            component,
            frame,
        } => {
            let q = quantity.keyword();
            let pt = if quantity.of_body() {
                m.frame_name(point.frame).to_string()
            } else {
                point_name(m, point)
            };
            let c = ["x", "y", "z"].get(*component).copied().unwrap_or("?");
            let _ = write!(out, "{q}({pt}).{c}");
            if *frame != Frame::N {
                let _ = write!(out, " in {}", m.frame_name(*frame));
            }
        }
    }
    if paren {
        out.push(')');
    }
}

/// `body`, `body.cm`, `body.NAME`, `body.contact` or `N`.
pub fn point_name(m: &Model, p: &PointRef) -> String {
    let f = m.frame_name(p.frame);
    match (&p.which, p.frame) {
        (PointKind::Origin, _) => f.to_string(),
        (PointKind::Cm, _) => format!("{f}.cm"),
        (PointKind::Named(i), Frame::Body(b)) => {
            let n = m.bodies[b].points.get(*i).map_or("?", |p| p.name.as_str());
            format!("{f}.{n}")
        }
        (PointKind::Named(_), Frame::N) => format!("{f}.?"),
        (PointKind::Contact(_), _) => format!("{f}.contact"),
    }
}

/// An axis as `x`, `-y`, … when it is one of the coordinate axes, else as its components.
fn axis_name(a: [f64; 3]) -> String {
    let names = ["x", "y", "z"];
    for (k, n) in names.iter().enumerate() {
        if a[k] == 1.0 {
            return n.to_string();
        }
        if a[k] == -1.0 {
            return format!("-{n}");
        }
    }
    format!("({:.4}, {:.4}, {:.4})", a[0], a[1], a[2])
}

/// What a speed is: its definition when the model chooses it, else the rate of its
/// coordinate, or (a free joint's rotation speeds) the component of the body's angular
/// velocity about one of its own axes.
fn speed_meaning(model: &Model, sp: &crate::ir::Speed) -> String {
    if let Some(d) = &sp.definition {
        return format!("defined as {}", expr_to_string(model, d));
    }
    let c = &model.coords[sp.coord];
    let body = &model.bodies[c.body];
    let rotation = match &body.joint {
        Joint::Free { coords } => coords[3..].iter().position(|&i| i == sp.coord),
        Joint::Spherical { coords } => coords.iter().position(|&i| i == sp.coord),
        Joint::FreeQuaternion { coords } if coords[6] == sp.coord => {
            return format!("the norm rate of {}'s quaternion, held at zero", body.name);
        }
        Joint::FreeQuaternion { coords } => coords[3..6].iter().position(|&i| i == sp.coord),
        _ => None,
    };
    if let Some(k) = rotation {
        return format!(
            "angular velocity of {} relative to {} about the body's {} axis (not the rate of {})",
            body.name,
            model.frame_name(body.parent),
            ["x", "y", "z"][k],
            c.name
        );
    }
    format!("the rate of {}", c.name)
}

/// The text `kanesim check` prints: name and title, bodies with parent and joint,
/// degrees of freedom, each speed's meaning, driven coordinates, constraints, inputs, signals (if any), forces,
/// outputs, parameters.
pub fn summary(model: &Model) -> String {
    let mut s = String::new();
    write_header(model, &mut s);
    write_bodies(model, &mut s);
    write_speeds(model, &mut s);
    write_prescribed(model, &mut s);
    write_inputs(model, &mut s);
    write_forces(model, &mut s);
    write_outputs(model, &mut s);
    let derived = model.params.iter().filter(|p| p.expr.is_some()).count();
    let _ = writeln!(
        s,
        "parameters: {} ({} derived)",
        model.params.len(),
        derived
    );
    s
}

/// The model line (name and title) and gravity.
fn write_header(model: &Model, s: &mut String) {
    let _ = write!(s, "model {}", model.name);
    if let Some(t) = &model.title {
        let _ = write!(s, " \"{t}\"");
    }
    s.push('\n');
    let g = model.gravity;
    if g == [0.0; 3] {
        s.push_str("gravity: off\n");
    } else {
        let _ = writeln!(s, "gravity: ({}, {}, {}) m/s^2 in N", g[0], g[1], g[2]);
    }
}

/// Each body with its parent and joint.
fn write_bodies(model: &Model, s: &mut String) {
    let _ = writeln!(s, "bodies ({}):", model.bodies.len());
    for b in &model.bodies {
        let _ = writeln!(
            s,
            "  {:<12} parent {:<12} joint {}",
            b.name,
            model.frame_name(b.parent),
            joint_text(model, &b.joint)
        );
    }
}

/// A joint's kind, axis and coordinates.
fn joint_text(model: &Model, joint: &Joint) -> String {
    match joint {
        Joint::Revolute { axis, coord } => {
            format!(
                "revolute {} ({})",
                axis_name(*axis),
                model.coords[*coord].name
            )
        }
        Joint::Prismatic { axis, coord } => {
            format!(
                "prismatic {} ({})",
                axis_name(*axis),
                model.coords[*coord].name
            )
        }
        Joint::Free { coords } => format!("free ({})", coordinate_list(model, coords)),
        Joint::Spherical { coords } => format!("spherical ({})", coordinate_list(model, coords)),
        Joint::FreeQuaternion { coords } => {
            format!("free quaternion ({})", coordinate_list(model, coords))
        }
        Joint::Fixed => "fixed".to_string(),
    }
}

/// The names of the coordinates `coords`, comma-separated.
fn coordinate_list(model: &Model, coords: &[usize]) -> String {
    let names: Vec<&str> = coords
        .iter()
        .map(|&c| model.coords[c].name.as_str())
        .collect();
    names.join(", ")
}

/// The degrees of freedom (free coordinates) and what each speed is.
fn write_speeds(model: &Model, s: &mut String) {
    let _ = writeln!(s, "degrees of freedom ({}):", model.speeds.len());
    for sp in &model.speeds {
        let c = &model.coords[sp.coord];
        let _ = writeln!(s, "  {:<14} body {}", c.name, model.bodies[c.body].name);
    }
    let _ = writeln!(s, "speeds ({}):", model.speeds.len());
    for sp in &model.speeds {
        let _ = writeln!(s, "  {:<14} {}", sp.name, speed_meaning(model, sp));
    }
}

/// The driven coordinates and the constrained (dependent) ones, with their expressions.
fn write_prescribed(model: &Model, s: &mut String) {
    let driven: Vec<_> = model
        .coords
        .iter()
        .filter_map(|c| match &c.kind {
            CoordKind::Driven(e) => Some((c, e)),
            _ => None,
        })
        .collect();
    let _ = writeln!(s, "driven coordinates ({}):", driven.len());
    for (c, e) in driven {
        let _ = writeln!(s, "  {} = {}", c.name, expr_to_string(model, e));
    }
    let deps: Vec<_> = model
        .coords
        .iter()
        .filter_map(|c| match &c.kind {
            CoordKind::Dependent(e) => Some((c, e)),
            _ => None,
        })
        .collect();
    let _ = writeln!(s, "constraints ({}):", deps.len());
    for (c, e) in deps {
        let _ = writeln!(s, "  {} = {}", c.name, expr_to_string(model, e));
    }
    // Listed only where there are some, so that a summary without them reads as before.
    if !model.wheels.is_empty() {
        let _ = writeln!(s, "rolling wheels ({}):", model.wheels.len());
        for w in &model.wheels {
            let held = if w.height {
                "its contact height a configuration constraint"
            } else {
                "held on the ground by its body chain"
            };
            let _ = writeln!(
                s,
                "  {:<12} radius {}, axle {}, {held}",
                model.bodies[w.body].name,
                expr_to_string(model, &w.radius),
                axis_name(w.axle)
            );
        }
    }
    if !model.configuration_constraints.is_empty() {
        let n = model.configuration_constraints.len();
        let _ = writeln!(s, "configuration constraints ({n}):");
        for c in &model.configuration_constraints {
            let _ = writeln!(
                s,
                "  {} = 0, determining {}",
                expr_to_string(model, &c.expr),
                model.coords[c.coordinate].name
            );
        }
    }
    if !model.speed_constraints.is_empty() {
        let _ = writeln!(s, "speed constraints ({}):", model.speed_constraints.len());
        for c in &model.speed_constraints {
            let _ = writeln!(
                s,
                "  {} = 0, eliminating {}",
                expr_to_string(model, &c.expr),
                model.speeds[c.dependent].name
            );
        }
    }
}

/// The inputs declared with `input`, and the signals (if any) with their inputs.
fn write_inputs(model: &Model, s: &mut String) {
    let plain: Vec<_> = model.inputs.iter().filter(|i| i.signal.is_none()).collect();
    let _ = writeln!(s, "inputs ({}):", plain.len());
    for i in plain {
        let _ = writeln!(s, "  {} = {}", i.name, i.value);
    }
    if !model.signals.is_empty() {
        let _ = writeln!(s, "signals ({}):", model.signals.len());
        for sig in &model.signals {
            let [v, d, dd] = sig.inputs.map(|k| model.inputs[k].name.as_str());
            let _ = writeln!(s, "  {} (inputs {v}, {d}, {dd})", sig.name);
        }
    }
}

/// Each force with what it acts on.
fn write_forces(model: &Model, s: &mut String) {
    let _ = writeln!(s, "forces ({}):", model.forces.len());
    for f in &model.forces {
        let what = match &f.kind {
            ForceKind::Line { a, b, .. } => {
                format!("line {} -- {}", point_name(model, a), point_name(model, b))
            }
            ForceKind::Point { at, frame, .. } => format!(
                "force on {} in {}",
                point_name(model, at),
                model.frame_name(*frame)
            ),
            ForceKind::Moment { on, frame, .. } => format!(
                "moment on {} in {}",
                model.frame_name(*on),
                model.frame_name(*frame)
            ),
        };
        let _ = writeln!(s, "  {}: {what}", f.name);
    }
}

/// Each output with its expression.
fn write_outputs(model: &Model, s: &mut String) {
    let _ = writeln!(s, "outputs ({}):", model.outputs.len());
    for o in &model.outputs {
        let _ = writeln!(s, "  {} = {}", o.name, expr_to_string(model, &o.expr));
    }
}
