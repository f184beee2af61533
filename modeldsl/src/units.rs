//! Units: the names a value may carry, and their factors to SI.
//!
//! A unit is a product of named units with optional integer powers, e.g. `N*m/rad`,
//! `kg*m^2`, `N*s/m`. Its factor is the product of the factors of its parts; dimensions are
//! not checked (the value is simply scaled to SI). Angles are in radians, so `deg`,
//! `rpm`, `rev` and `Hz` carry a factor of pi: `Hz` means cycles per second and is
//! converted to rad/s (1 Hz = 2 pi rad/s).

use std::f64::consts::PI;

/// Every unit name with its SI factor and what it is, in the order shown in help texts.
pub const UNITS: &[(&str, f64, &str)] = &[
    ("m", 1.0, "metre"),
    ("cm", 0.01, "centimetre"),
    ("mm", 0.001, "millimetre"),
    ("km", 1000.0, "kilometre"),
    ("kg", 1.0, "kilogram"),
    ("g", 0.001, "gram"),
    ("s", 1.0, "second"),
    ("ms", 0.001, "millisecond"),
    ("min", 60.0, "minute"),
    ("rad", 1.0, "radian"),
    ("deg", PI / 180.0, "degree"),
    ("rev", 2.0 * PI, "revolution"),
    ("rpm", 2.0 * PI / 60.0, "revolutions per minute, to rad/s"),
    ("Hz", 2.0 * PI, "cycles per second, to rad/s"),
    ("N", 1.0, "newton"),
    ("kN", 1000.0, "kilonewton"),
    ("mN", 0.001, "millinewton"),
];

/// The SI factor of one unit name.
pub fn factor_of(name: &str) -> Option<f64> {
    UNITS.iter().find(|u| u.0 == name).map(|u| u.1)
}

/// A unit text that is not a product of known units: the first part that is not one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum UnitError {
    /// A name that is not in [`UNITS`].
    UnknownName {
        /// The name.
        name: String,
    },
    /// A part whose power is not an integer from -12 to 12 (`s^x`).
    BadPower {
        /// The whole part, name and power.
        part: String,
    },
}

impl UnitError {
    /// The part of the unit text that is not a known unit.
    pub fn part(&self) -> &str {
        match self {
            UnitError::UnknownName { name } => name,
            UnitError::BadPower { part } => part,
        }
    }
}

impl std::fmt::Display for UnitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "unknown unit `{}`", self.part())
    }
}

impl std::error::Error for UnitError {}

/// The factor of a whole unit text like `N*m/rad` or `kg*m^2` (as the parser writes it:
/// names joined by `*` and `/`, each with an optional `^POWER`). On failure, the error
/// names the first part that is not a known unit.
pub fn factor(text: &str) -> Result<f64, UnitError> {
    let mut f = 1.0;
    let mut rest = text;
    let mut divide = false;
    loop {
        let end = rest.find(['*', '/']).unwrap_or(rest.len());
        let part = &rest[..end];
        let (name, power) = match part.split_once('^') {
            Some((n, p)) => match p.parse::<i32>() {
                Ok(p) if p.abs() <= 12 => (n, p),
                _ => {
                    return Err(UnitError::BadPower {
                        part: part.to_string(),
                    });
                }
            },
            None => (part, 1),
        };
        let uf = factor_of(name).ok_or_else(|| UnitError::UnknownName {
            name: name.to_string(),
        })?;
        let uf = uf.powi(power);
        if divide {
            f /= uf;
        } else {
            f *= uf;
        }
        if end == rest.len() {
            return Ok(f);
        }
        divide = rest.as_bytes()[end] == b'/';
        rest = &rest[end + 1..];
    }
}

/// The list of unit names for a help line.
pub fn known_units() -> String {
    UNITS.iter().map(|u| u.0).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products() {
        assert_eq!(factor("kg*m^2"), Ok(1.0));
        assert!((factor("rpm").unwrap() * 1700.0 - 178.0236).abs() < 1e-3);
        assert!((factor("N*m/deg").unwrap() - 180.0 / PI).abs() < 1e-12);
        assert!((factor("g*cm^2").unwrap() - 1e-7).abs() < 1e-20);
        assert!((factor("mm").unwrap() * 30.0 - 0.030).abs() < 1e-15);
        assert!((factor("Hz").unwrap() * 28.32 - 177.94).abs() < 1e-2);
        assert_eq!(factor("N*m*s/rad"), Ok(1.0));
        let unknown = factor("kgs").unwrap_err();
        assert_eq!(
            unknown,
            UnitError::UnknownName {
                name: "kgs".to_string()
            }
        );
        assert_eq!(unknown.to_string(), "unknown unit `kgs`");
        let power = factor("m/s^x").unwrap_err();
        assert_eq!(power.part(), "s^x");
        assert!(matches!(power, UnitError::BadPower { .. }));
        assert_eq!(factor("m/s^13").unwrap_err().part(), "s^13");
    }
}
