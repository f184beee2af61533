//! Tick labels rounded to the precision of their axis, and the width they need.
//!
//! A tick at zero computed as `0.1 - 0.1` or `-0.05 + 0.05` comes out as `6.9e-18`; the
//! label is rounded to a quantum a thousandth of the axis's span, so that it reads `0`,
//! and every label of an axis has the same kind of notation (plain or scientific).

/// How the labels of one axis are written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TickFormat {
    /// A linear axis over a span: values rounded to `quantum` (a power of ten).
    Linear {
        /// The rounding quantum: 10^(⌊log10 span⌋ - 3).
        quantum: f64,
        /// The exponent of the scientific notation, for an axis whose values are all
        /// below 1e-3 or reach 1e6; `None`: plain decimals.
        exponent: Option<i32>,
    },
    /// A logarithmic axis: each value to three significant digits.
    Log,
}

/// The power of ten at or below `v` (> 0), as an exponent.
fn decade(v: f64) -> i32 {
    let e = v.log10().floor();
    // log10 of an exact power of ten may land just below the integer.
    if 10f64.powf(e + 1.0) <= v {
        e as i32 + 1
    } else {
        e as i32
    }
}

impl TickFormat {
    /// The format of a linear axis from `lo` to `hi`.
    pub fn linear(lo: f64, hi: f64) -> Self {
        let span = (hi - lo).abs();
        let largest = lo.abs().max(hi.abs());
        if !(span.is_finite() && span > 0.0 && largest.is_finite()) {
            return Self::Log;
        }
        let quantum = 10f64.powi(decade(span) - 3);
        let exponent = (!(1e-3..1e6).contains(&largest)).then(|| decade(largest));
        Self::Linear { quantum, exponent }
    }

    /// The label of the tick at `v`.
    pub fn label(&self, v: f64) -> String {
        match *self {
            Self::Log => significant(v, 3),
            Self::Linear { quantum, exponent } => {
                let steps = (v / quantum).round();
                if steps == 0.0 {
                    return "0".to_string();
                }
                let q = decade(quantum);
                match exponent {
                    None => {
                        let decimals = (-q).max(0) as usize;
                        trim(format!("{:.*}", decimals, steps * quantum))
                    }
                    Some(e) => {
                        let mantissa = steps * quantum / 10f64.powi(e);
                        let decimals = (e - q).max(0) as usize;
                        format!("{}e{e}", trim(format!("{mantissa:.decimals$}")))
                    }
                }
            }
        }
    }
}

/// `v` to `digits` significant digits, plain between 1e-3 and 1e5, else as `1.5e-7`.
pub fn significant(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 {
            "0".to_string()
        } else {
            v.to_string()
        };
    }
    let e = decade(v.abs());
    if (-3..5).contains(&e) {
        let decimals = (digits - 1 - e).max(0) as usize;
        trim(format!("{v:.decimals$}"))
    } else {
        let mantissa = v / 10f64.powi(e);
        let text = trim(format!("{:.*}", (digits - 1).max(0) as usize, mantissa));
        // Rounding may carry the mantissa to 10.
        if text.trim_start_matches('-') == "10" {
            format!("{}e{}", if v < 0.0 { "-1" } else { "1" }, e + 1)
        } else {
            format!("{text}e{e}")
        }
    }
}

/// Drops trailing zeros after a decimal point, and the point itself (`-0` becomes `0`).
fn trim(text: String) -> String {
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    if text == "-0" { "0".to_string() } else { text }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::coord::ranged1d::Ranged;
    use plotters::coord::types::RangedCoordf64;

    /// The labels plotters' own ticks of `lo..hi` get.
    fn labels(lo: f64, hi: f64) -> Vec<(f64, String)> {
        let f = TickFormat::linear(lo, hi);
        let axis: RangedCoordf64 = (lo..hi).into();
        axis.key_points(10)
            .into_iter()
            .map(|v| (v, f.label(v)))
            .collect()
    }

    #[test]
    fn a_zero_tick_reads_zero_on_ranges_across_zero() {
        let ranges = [
            (-0.2273, 0.2011),
            (-0.1, 0.3),
            (-3.3e-4, 2.1e-4),
            (-1.0, 1.0),
            (-7e-9, 3e-9),
            (-12.5, 80.2),
            (-0.35, 0.05),
            (-2.5e6, 1.5e6),
        ];
        for (lo, hi) in ranges {
            let ticks = labels(lo, hi);
            assert!(ticks.len() >= 3, "{lo}..{hi}: {ticks:?}");
            // A tick within a millionth of the span of zero is the zero tick.
            let zero: Vec<_> = ticks
                .iter()
                .filter(|(v, _)| v.abs() < 1e-6 * (hi - lo))
                .collect();
            assert_eq!(zero.len(), 1, "{lo}..{hi}: {ticks:?}");
            assert_eq!(zero[0].1, "0", "{lo}..{hi}");
            for (v, text) in &ticks {
                assert!(text.len() <= 8, "{lo}..{hi}: {v} as {text}");
                let back: f64 = text.parse().unwrap();
                assert!((back - v).abs() <= 1e-3 * (hi - lo), "{v} as {text}");
            }
        }
    }

    #[test]
    fn float_noise_never_reaches_a_label() {
        let f = TickFormat::linear(-0.25, 0.25);
        assert_eq!(f.label(6.938893903907228e-18), "0");
        assert_eq!(f.label(-6.938893903907228e-18), "0");
        assert_eq!(f.label(0.30000000000000004), "0.3");
        assert_eq!(f.label(-0.15000000000000002), "-0.15");
        let f = TickFormat::linear(0.0, 100.0);
        assert_eq!(f.label(20.000000000000004), "20");
        let tiny = TickFormat::linear(-3e-7, 3e-7);
        assert_eq!(tiny.label(1.5e-7), "1.5e-7");
        assert_eq!(tiny.label(-2.0000000000000003e-7), "-2e-7");
        assert_eq!(tiny.label(1e-23), "0");
    }

    #[test]
    fn log_ticks_have_three_significant_digits() {
        assert_eq!(TickFormat::Log.label(9.999999999999999e-6), "1e-5");
        assert_eq!(TickFormat::Log.label(1e-9), "1e-9");
        assert_eq!(TickFormat::Log.label(0.0001), "1e-4");
        assert_eq!(TickFormat::Log.label(0.001), "0.001");
        assert_eq!(TickFormat::Log.label(0.01), "0.01");
        assert_eq!(TickFormat::Log.label(2.5e-12), "2.5e-12");
        assert_eq!(TickFormat::Log.label(100.0), "100");
        assert_eq!(TickFormat::Log.label(-0.0008), "-8e-4");
    }
}
