//! The units axes are labelled with: the SI unit of a parameter (the model file may write
//! `g` or `mm`; kanesim stores and writes SI), and the unit of each column of a CSV file
//! that `kanesim simulate` writes for a model (time, coordinates, speeds, outputs).

use modeldsl::{Expr, Joint, Model};

/// The SI unit of a unit as a model file writes it (`g` → `kg`, `N*m*s/rad` →
/// `N m s/rad`, `rpm` → `rad/s`), in the notation axis labels use; `None` for a text
/// with a part that is not a known unit.
pub fn si_unit(written: &str) -> Option<String> {
    let (mut num, mut den) = (Vec::new(), Vec::new());
    let mut divide = false;
    let mut rest = written.trim();
    if rest.is_empty() {
        return None;
    }
    loop {
        let end = rest.find(['*', '/']).unwrap_or(rest.len());
        let (name, power) = match rest[..end].split_once('^') {
            Some((n, p)) => (n, p.parse::<i32>().ok()?),
            None => (&rest[..end], 1),
        };
        let (top, bottom) = base_of(name)?;
        let (up, down) = if divide {
            (&mut den, &mut num)
        } else {
            (&mut num, &mut den)
        };
        for part in top {
            up.push(powered(part, power));
        }
        for part in bottom {
            down.push(powered(part, power));
        }
        if end == rest.len() {
            break;
        }
        divide = rest.as_bytes()[end] == b'/';
        rest = &rest[end + 1..];
    }
    let top = if num.is_empty() {
        "1".to_string()
    } else {
        num.join(" ")
    };
    Some(match den.len() {
        0 => top,
        1 => format!("{top}/{}", den[0]),
        _ => format!("{top}/({})", den.join(" ")),
    })
}

fn powered(name: &str, power: i32) -> String {
    if power == 1 {
        name.to_string()
    } else {
        format!("{name}^{power}")
    }
}

/// The SI parts (numerator, denominator) of one unit name.
fn base_of(name: &str) -> Option<(&'static [&'static str], &'static [&'static str])> {
    Some(match name {
        "m" | "cm" | "mm" | "km" => (&["m"], &[]),
        "kg" | "g" => (&["kg"], &[]),
        "s" | "ms" | "min" => (&["s"], &[]),
        "rad" | "deg" | "rev" => (&["rad"], &[]),
        "rpm" | "Hz" => (&["rad"], &["s"]),
        "N" | "kN" | "mN" => (&["N"], &[]),
        _ => return None,
    })
}

/// The unit of coordinate `c`: m along a prismatic joint or a free joint's first three,
/// rad about a revolute joint or a free joint's angles; `None` for a coordinate of no
/// joint (none in a valid model).
pub fn coordinate_unit(model: &Model, c: usize) -> Option<&'static str> {
    model.bodies.iter().find_map(|b| match &b.joint {
        Joint::Prismatic { coord, .. } if *coord == c => Some("m"),
        Joint::Revolute { coord, .. } if *coord == c => Some("rad"),
        Joint::Free { coords } => coords
            .iter()
            .position(|&k| k == c)
            .map(|i| if i < 3 { "m" } else { "rad" }),
        Joint::Spherical { coords } => coords.contains(&c).then_some("rad"),
        Joint::FreeQuaternion { coords } => coords[..3].contains(&c).then_some("m"),
        _ => None,
    })
}

/// The unit of an expression, where it follows from its form: a kinematic term, a
/// coordinate, a speed, time, a parameter or input of known unit, their negation, and
/// sums of one unit; products by plain numbers keep it. `None` otherwise.
fn expr_unit(model: &Model, e: &Expr) -> Option<String> {
    match e {
        Expr::Kin { quantity, .. } => Some(quantity.unit().to_string()),
        Expr::Coord(c) => coordinate_unit(model, *c).map(str::to_string),
        Expr::Speed(s) => speed_unit(model, *s),
        Expr::Time => Some("s".to_string()),
        Expr::Param(p) => model.params[*p].unit.as_deref().and_then(si_unit),
        Expr::Input(i) => model.inputs[*i].unit.as_deref().and_then(si_unit),
        Expr::Neg(a) => expr_unit(model, a),
        Expr::Add(a, b) | Expr::Sub(a, b) => {
            let (ua, ub) = (expr_unit(model, a)?, expr_unit(model, b)?);
            (ua == ub).then_some(ua)
        }
        Expr::Mul(a, b) => match (&**a, &**b) {
            (Expr::Num(_), x) | (x, Expr::Num(_)) => expr_unit(model, x),
            _ => None,
        },
        Expr::Div(a, b) if matches!(**b, Expr::Num(_)) => expr_unit(model, a),
        _ => None,
    }
}

/// The unit of speed `s`: its coordinate's unit per second.
fn speed_unit(model: &Model, s: usize) -> Option<String> {
    // A free joint's angular speeds are angular velocity components: rad/s too.
    let unit = coordinate_unit(model, model.speeds.get(s)?.coord)?;
    Some(format!("{unit}/s"))
}

/// The unit of the CSV column `name` of a `kanesim simulate` run of `model`: `t` (s), a
/// coordinate, a speed or an output whose unit follows from its expression. `None` when
/// the model does not name the column or its unit cannot be told.
pub fn column_unit(model: &Model, name: &str) -> Option<String> {
    if name == "t" {
        return Some("s".to_string());
    }
    if let Some(c) = model.coords.iter().position(|c| c.name == name) {
        return coordinate_unit(model, c).map(str::to_string);
    }
    if let Some(s) = model.speeds.iter().position(|s| s.name == name) {
        return speed_unit(model, s);
    }
    let output = model.outputs.iter().find(|o| o.name == name)?;
    expr_unit(model, &output.expr)
}

/// `name (unit)`, or `name` alone without a unit.
pub fn with_unit(name: &str, unit: Option<&str>) -> String {
    match unit {
        Some(u) => format!("{name} ({u})"),
        None => name.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_units_become_si() {
        assert_eq!(si_unit("kg*m^2").as_deref(), Some("kg m^2"));
        assert_eq!(si_unit("g").as_deref(), Some("kg"));
        assert_eq!(si_unit("N*m*s/rad").as_deref(), Some("N m s/rad"));
        assert_eq!(si_unit("N*m/rad").as_deref(), Some("N m/rad"));
        assert_eq!(si_unit("rpm").as_deref(), Some("rad/s"));
        assert_eq!(si_unit("N*s/m").as_deref(), Some("N s/m"));
        assert_eq!(si_unit("mm/s^2").as_deref(), Some("m/s^2"));
        assert_eq!(si_unit("mmm"), None);
        assert_eq!(si_unit(""), None);
    }

    #[test]
    fn the_columns_of_a_simulation_have_their_units() {
        let text = crate::study::builtin::default_text("models/calibre3.mdl").unwrap();
        let model = modeldsl::compile(&text, "calibre3.mdl").unwrap();
        let unit = |n: &str| column_unit(&model, n);
        assert_eq!(unit("t").as_deref(), Some("s"));
        assert_eq!(unit("x_f").as_deref(), Some("m"));
        assert_eq!(unit("az_cam").as_deref(), Some("m/s^2"));
        assert_eq!(unit("lag1").as_deref(), Some("rad"));
        assert_eq!(unit("no_such_column"), None);
        // The fuselage's free joint: positions in m, angles in rad, speeds per second.
        let free = model
            .bodies
            .iter()
            .find_map(|b| match &b.joint {
                Joint::Free { coords } => Some(*coords),
                _ => None,
            })
            .unwrap();
        assert_eq!(unit(&model.coords[free[0]].name).as_deref(), Some("m"));
        assert_eq!(unit(&model.coords[free[3]].name).as_deref(), Some("rad"));
        let speed = model.speeds.iter().find(|s| s.coord == free[2]).unwrap();
        assert_eq!(unit(&speed.name).as_deref(), Some("m/s"));
    }
}
