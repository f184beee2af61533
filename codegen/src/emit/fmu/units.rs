//! The SI unit of a value whose unit was written in the model file: the language scales
//! every value to SI (`45 deg` is stored as 0.785…), so the FMU must declare the SI unit
//! (`rad`), not the one written.

/// The SI unit of the unit text `written` (as the parser keeps it: names joined by `*`
/// and `/`, each with an optional `^POWER`); `None` if a part is not a known unit.
/// A unit already in SI (factor 1) is kept as written.
pub fn si_unit(written: &str) -> Option<String> {
    if modeldsl::units::factor(written).ok()? == 1.0 {
        return Some(written.to_string());
    }
    // Exponents of the base units, in the order printed.
    const BASES: [&str; 5] = ["N", "kg", "m", "rad", "s"];
    let mut powers = [0i32; 5];
    let mut divide = false;
    let mut rest = written;
    loop {
        let end = rest.find(['*', '/']).unwrap_or(rest.len());
        let part = &rest[..end];
        let (name, power) = match part.split_once('^') {
            Some((n, p)) => (n, p.parse::<i32>().ok()?),
            None => (part, 1),
        };
        let sign = if divide { -power } else { power };
        for (base, p) in base_of(name)? {
            let k = BASES.iter().position(|b| b == base)?;
            powers[k] += p * sign;
        }
        if end == rest.len() {
            break;
        }
        divide = rest.as_bytes()[end] == b'/';
        rest = &rest[end + 1..];
    }
    let term = |b: &str, p: i32| {
        if p == 1 {
            b.to_string()
        } else {
            format!("{b}^{p}")
        }
    };
    let up: Vec<String> = BASES
        .iter()
        .zip(powers)
        .filter(|(_, p)| *p > 0)
        .map(|(b, p)| term(b, p))
        .collect();
    let down: Vec<String> = BASES
        .iter()
        .zip(powers)
        .filter(|(_, p)| *p < 0)
        .map(|(b, p)| term(b, -p))
        .collect();
    let up = if up.is_empty() {
        "1".to_string()
    } else {
        up.join("*")
    };
    Some(if down.is_empty() {
        up
    } else {
        format!("{up}/{}", down.join("/"))
    })
}

/// The units of a state pair: a free coordinate, its generalized speed, and the speed's
/// rate (the unit of the speed's derivative).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StateUnits {
    /// The coordinate's unit (`rad` or `m`).
    pub coordinate: &'static str,
    /// The speed's unit, also the coordinate's derivative's (`rad/s` or `m/s`).
    pub speed: &'static str,
    /// The speed's derivative's unit (`rad/s^2` or `m/s^2`).
    pub acceleration: &'static str,
}

const ANGLE: StateUnits = StateUnits {
    coordinate: "rad",
    speed: "rad/s",
    acceleration: "rad/s^2",
};

const LENGTH: StateUnits = StateUnits {
    coordinate: "m",
    speed: "m/s",
    acceleration: "m/s^2",
};

/// The units of the free coordinate with index `coord` and of its speed, known from the
/// joint that owns it: a revolute joint's angle and a free (or spherical) joint's three Euler angles are
/// in rad (their speeds, the joint rate and the body's angular velocity components, in
/// rad/s); a prismatic joint's and a free joint's translations are in m (m/s). `None`
/// for a coordinate no joint names.
pub fn state_units(model: &modeldsl::Model, coord: usize) -> Option<StateUnits> {
    let body = model.bodies.get(model.coords.get(coord)?.body)?;
    match &body.joint {
        modeldsl::Joint::Revolute { coord: c, .. } if *c == coord => Some(ANGLE),
        modeldsl::Joint::Prismatic { coord: c, .. } if *c == coord => Some(LENGTH),
        modeldsl::Joint::Free { coords } => match coords.iter().position(|&c| c == coord)? {
            0..=2 => Some(LENGTH),
            _ => Some(ANGLE),
        },
        modeldsl::Joint::Spherical { coords } => coords.contains(&coord).then_some(ANGLE),
        // A quaternion's parts are numbers, and their state pairs them with the angular
        // velocity and the norm rate: no one unit pair fits.
        modeldsl::Joint::FreeQuaternion { coords } => {
            (coords[..3].contains(&coord)).then_some(LENGTH)
        }
        _ => None,
    }
}

/// The SI base units of one unit name, with their powers.
fn base_of(name: &str) -> Option<&'static [(&'static str, i32)]> {
    Some(match name {
        "m" | "cm" | "mm" | "km" => &[("m", 1)],
        "kg" | "g" => &[("kg", 1)],
        "s" | "ms" | "min" => &[("s", 1)],
        "rad" | "deg" | "rev" => &[("rad", 1)],
        "rpm" | "Hz" => &[("rad", 1), ("s", -1)],
        "N" | "kN" | "mN" => &[("N", 1)],
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::{si_unit, state_units};

    #[test]
    fn states_take_the_unit_of_their_joint() {
        let text = "model m\n\
            body drone {\n  parent N\n  joint free\n  mass 1\n  inertia (1, 1, 1)\n}\n\
            body slider {\n  parent drone\n  joint prismatic x coord s\n  mass 1\n}\n\
            body arm {\n  parent slider\n  joint lag coord xi\n  mass 1\n  cm (1, 0, 0)\n}\n";
        let model = modeldsl::compile(text, "m.mdl").unwrap();
        let unit_of = |name: &str| {
            let c = model.coords.iter().position(|c| c.name == name).unwrap();
            state_units(&model, c).map(|u| (u.coordinate, u.speed, u.acceleration))
        };
        let free: Vec<String> = model
            .coords
            .iter()
            .take(6)
            .map(|c| c.name.clone())
            .collect();
        for (k, name) in free.iter().enumerate() {
            let want = if k < 3 { "m" } else { "rad" };
            assert_eq!(unit_of(name).map(|u| u.0), Some(want), "{name}");
        }
        assert_eq!(unit_of("s"), Some(("m", "m/s", "m/s^2")));
        assert_eq!(unit_of("xi"), Some(("rad", "rad/s", "rad/s^2")));
        assert_eq!(state_units(&model, model.coords.len()), None);
    }

    #[test]
    fn units_in_si_are_kept_as_written() {
        assert_eq!(si_unit("kg*m^2").as_deref(), Some("kg*m^2"));
        assert_eq!(si_unit("N*s/m").as_deref(), Some("N*s/m"));
    }

    #[test]
    fn scaled_units_become_their_si_unit() {
        assert_eq!(si_unit("deg").as_deref(), Some("rad"));
        assert_eq!(si_unit("rpm").as_deref(), Some("rad/s"));
        assert_eq!(si_unit("mm").as_deref(), Some("m"));
        assert_eq!(si_unit("N*m/deg").as_deref(), Some("N*m/rad"));
        assert_eq!(si_unit("g*cm^2").as_deref(), Some("kg*m^2"));
        assert_eq!(si_unit("1/min").as_deref(), None, "`1` is not a unit name");
        assert_eq!(si_unit("Hz").as_deref(), Some("rad/s"));
    }
}
