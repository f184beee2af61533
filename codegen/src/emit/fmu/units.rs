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
    use super::si_unit;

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
