//! Recorded time series that drive a simulation, as MATLAB's `lsim` or PyDy's specified
//! quantities do: a model's `signal NAME` (value, rate and acceleration, SI units) or an
//! ordinary `input` follows a [`Series`] of samples while it is integrated.
//!
//! A [`Series`] interpolates its samples with a C² cubic spline (not-a-knot, see
//! [`spline`]) or linearly, and gives the value and its first two time derivatives at
//! any time inside its range. A [`SignalBinding`] or [`InputBinding`] says which of a
//! model's signals or inputs a series drives; [`SimOptions`](crate::simulate::SimOptions)
//! carries them and [`ModelOde`](crate::simulate::ModelOde) writes the slots into the
//! model's inputs before every evaluation, through a validated [`Drive`].

mod binding;
mod spline;
#[cfg(test)]
mod tests;

use std::path::{Path, PathBuf};

pub use binding::{
    BindError, Binding, Drive, DriveError, InputBinding, SignalBinding, Target, bind,
};

use spline::Cubic;

/// How a [`Series`] interpolates between its samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Interp {
    /// The not-a-knot cubic spline: C², exact for cubic polynomials, errors O(h⁴) in the
    /// value, O(h³) in the rate and O(h²) in the acceleration for sample spacing h.
    #[default]
    Cubic,
    /// Straight lines between samples: the rate is each interval's slope (at a sample,
    /// that of the interval after it; at the last sample, of the one before) and the
    /// acceleration is zero.
    Linear,
}

impl Interp {
    /// The lower-case name used on the command line (`cubic`, `linear`).
    pub fn name(self) -> &'static str {
        match self {
            Interp::Cubic => "cubic",
            Interp::Linear => "linear",
        }
    }
}

impl std::str::FromStr for Interp {
    type Err = crate::choice::UnknownChoice;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "cubic" => Ok(Interp::Cubic),
            "linear" => Ok(Interp::Linear),
            other => Err(crate::choice::UnknownChoice {
                what: "interpolation",
                given: other.into(),
                expected: "cubic or linear",
            }),
        }
    }
}

/// Why a series could not be built or evaluated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SeriesError {
    /// Fewer than two samples.
    #[error("a series needs at least 2 samples, found {found}")]
    TooFew {
        /// How many there were.
        found: usize,
    },
    /// The times and the values differ in number.
    #[error("{times} times but {values} values")]
    Lengths {
        /// Number of times.
        times: usize,
        /// Number of values.
        values: usize,
    },
    /// A time or a value is infinite or NaN.
    #[error("sample {index}: the {what} {value} is not finite")]
    NotFinite {
        /// 0-based sample index.
        index: usize,
        /// `"time"` or `"value"`.
        what: &'static str,
        /// The offending number.
        value: f64,
    },
    /// The times do not increase strictly.
    #[error(
        "sample {index}: time {t} s does not come after {prev} s (times must increase strictly)"
    )]
    NotIncreasing {
        /// 0-based sample index.
        index: usize,
        /// The time of the sample before.
        prev: f64,
        /// This sample's time.
        t: f64,
    },
    /// A time outside the samples' range.
    #[error("time {t} s is outside the series' range [{start}, {end}] s")]
    OutOfRange {
        /// The time asked for.
        t: f64,
        /// The first sample's time.
        start: f64,
        /// The last sample's time.
        end: f64,
    },
    /// A CSV file could not be read or does not hold a valid series; the message names
    /// the line and the column or value where it can.
    #[error("{}: {message}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// Samples `(t_i, y_i)` of a function of time, `t` strictly increasing, and their
/// interpolant.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    t: Vec<f64>,
    y: Vec<f64>,
    interp: Interp,
    /// One polynomial per interval, in `t - t_i`.
    pieces: Vec<Cubic>,
}

impl Series {
    /// A series of the samples `(t[i], y[i])`: at least two, all finite, `t` strictly
    /// increasing.
    pub fn new(t: Vec<f64>, y: Vec<f64>, interp: Interp) -> Result<Series, SeriesError> {
        if t.len() != y.len() {
            return Err(SeriesError::Lengths {
                times: t.len(),
                values: y.len(),
            });
        }
        if t.len() < 2 {
            return Err(SeriesError::TooFew { found: t.len() });
        }
        for (index, (&ti, &yi)) in t.iter().zip(&y).enumerate() {
            for (what, value) in [("time", ti), ("value", yi)] {
                if !value.is_finite() {
                    return Err(SeriesError::NotFinite { index, what, value });
                }
            }
            if index > 0 && ti <= t[index - 1] {
                let prev = t[index - 1];
                return Err(SeriesError::NotIncreasing { index, prev, t: ti });
            }
        }
        let pieces = pieces(&t, &y, interp);
        Ok(Series {
            t,
            y,
            interp,
            pieces,
        })
    }

    /// Reads the column `t` (times, s) and the column named `column` (values, SI) of a CSV
    /// file with a header row (the project's CSV format, [`crate::io::parse_csv`]), and
    /// interpolates them with the cubic spline ([`Series::with_interp`] changes that).
    /// Errors name the file and, for bad data, the line and column.
    pub fn from_csv(path: impl AsRef<Path>, column: &str) -> Result<Series, SeriesError> {
        let path = path.as_ref();
        let fail = |message: String| SeriesError::File {
            path: path.to_path_buf(),
            message,
        };
        // The one bounded, streaming reader: a device or an endless pipe is refused at
        // the size limit, not read until memory runs out.
        let table = crate::io::read_csv(path).map_err(|e| match e {
            crate::io::CsvError::Io { source, .. } => fail(format!("cannot read: {source}")),
            other => fail(other.to_string()),
        })?;
        let col = |name: &str| {
            table.column(name).ok_or_else(|| {
                fail(format!(
                    "no column `{name}` (the header names: {})",
                    table.header.join(", ")
                ))
            })
        };
        let (t, y) = (col("t")?, col(column)?);
        Series::new(t, y, Interp::Cubic).map_err(|e| {
            fail(match e {
                SeriesError::TooFew { found } => {
                    format!("{found} data rows, but a series needs at least 2")
                }
                SeriesError::NotFinite { index, what, value } => format!(
                    "line {}, column `{}`: {value} is not finite",
                    table.line(index),
                    if what == "time" { "t" } else { column }
                ),
                SeriesError::NotIncreasing { index, prev, t } => format!(
                    "line {}, column `t`: time {t} s does not come after {prev} s on the line before (times must increase strictly)",
                    table.line(index)
                ),
                other => other.to_string(),
            })
        })
    }

    /// The same samples with another interpolation.
    pub fn with_interp(self, interp: Interp) -> Series {
        let pieces = pieces(&self.t, &self.y, interp);
        Series {
            interp,
            pieces,
            ..self
        }
    }

    /// The interpolation.
    pub fn interp(&self) -> Interp {
        self.interp
    }

    /// The sample times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// The sample values.
    pub fn values(&self) -> &[f64] {
        &self.y
    }

    /// The first and the last sample time.
    pub fn range(&self) -> (f64, f64) {
        (self.t[0], self.t[self.t.len() - 1])
    }

    /// True if `t` is inside the range, counting as inside a time beyond an end by a few
    /// rounding units of the range's magnitude (an integrator's last stage lands on the
    /// end time only up to rounding).
    pub fn covers(&self, t: f64) -> bool {
        let (start, end) = self.range();
        let slack = 8.0 * f64::EPSILON * start.abs().max(end.abs());
        t >= start - slack && t <= end + slack
    }

    /// The value, rate and acceleration at time `t`; an error outside the range.
    pub fn eval(&self, t: f64) -> Result<[f64; 3], SeriesError> {
        if !self.covers(t) {
            let (start, end) = self.range();
            return Err(SeriesError::OutOfRange { t, start, end });
        }
        // The interval [t_i, t_{i+1}) holding t; the last one also holds its right end.
        let i = self
            .t
            .partition_point(|&ti| ti <= t)
            .saturating_sub(1)
            .min(self.pieces.len() - 1);
        let [c0, c1, c2, c3] = self.pieces[i];
        let u = t - self.t[i];
        Ok([
            c0 + u * (c1 + u * (c2 + u * c3)),
            c1 + u * (2.0 * c2 + u * 3.0 * c3),
            2.0 * c2 + u * 6.0 * c3,
        ])
    }
}

fn pieces(t: &[f64], y: &[f64], interp: Interp) -> Vec<Cubic> {
    match interp {
        Interp::Cubic => spline::not_a_knot(t, y),
        Interp::Linear => spline::linear(t, y),
    }
}
