//! File output that is never left half-written or written over an input ([`output`]),
//! bounded reads of whole files ([`bounded`]), the standard streams ([`stdio`]), and the
//! CSV files of the command line ([`csv`]: a header row naming the columns, then rows of
//! numbers).
//!
//! Numbers are written with the fewest digits that read back to the same bits
//! ([`Shortest`]: `0.1`, `3`, `1e-7`, `NaN`, `inf`), so reading a file back gives the same
//! bits and no number is longer than its digits need.

pub mod bounded;
pub mod cleanup;
pub mod csv;
mod error;
pub mod output;
pub mod stdio;

pub use csv::{CsvError, CsvTable, CsvWriter, MAX_CSV_BYTES, parse_csv, read_csv, write_csv};
pub use error::{BoundedReadError, OutputError, ReadTextError, Refusal};
pub use output::{AtomicFile, Output, Sink, partial_path, write_atomic};

/// An `f64` displayed with the fewest digits that read back to the same bits, in
/// positional form for magnitudes from 1e-5 to 1e16 (`0.25`, `3`, `1500`) and with an
/// exponent outside it (`5e-324`, `1.5e20`), so that no number is printed with hundreds
/// of digits. Non-finite values print as `NaN`, `inf`, `-inf`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shortest(pub f64);

impl std::fmt::Display for Shortest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let v = self.0;
        let magnitude = v.abs();
        if v != 0.0 && v.is_finite() && !(1e-5..1e16).contains(&magnitude) {
            write!(f, "{v:e}")
        } else {
            write!(f, "{v}")
        }
    }
}

#[cfg(test)]
mod shortest_tests {
    use super::Shortest;

    #[test]
    fn numbers_print_short_and_read_back_to_the_same_bits() {
        let cases = [
            (0.0, "0"),
            (-0.0, "-0"),
            (3.0, "3"),
            (0.25, "0.25"),
            (1e-5, "0.00001"),
            (5e-324, "5e-324"),
            (1.5e20, "1.5e20"),
            (-2.2250738585072014e-308, "-2.2250738585072014e-308"),
            (f64::MAX, "1.7976931348623157e308"),
            (f64::NAN, "NaN"),
        ];
        for (v, text) in cases {
            assert_eq!(Shortest(v).to_string(), text);
        }
        let mut x = 1e-320_f64;
        while x < 1e300 {
            let s = Shortest(x).to_string();
            assert!(s.len() <= 24, "{s}");
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits());
            x *= 3.7;
        }
    }
}
