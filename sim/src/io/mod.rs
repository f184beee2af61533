//! File output that is never left half-written or written over an input ([`output`]),
//! and the CSV files of the command line (a header row naming the columns, then rows of
//! numbers).
//!
//! Numbers are written with Rust's shortest round-trip formatting (`{:?}` of `f64`: `0.1`,
//! `1e-7`, `NaN`, `inf`), so reading a file back gives the same bits.

pub mod output;

use std::fmt;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

pub use output::{AtomicFile, Output, Sink, partial_path, write_atomic};

/// What went wrong reading or writing a CSV file.
#[derive(Debug)]
pub enum CsvError {
    /// The file could not be read or written.
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: io::Error,
    },
    /// The header row is missing or invalid.
    Header(String),
    /// A row has the wrong number of fields.
    Shape {
        /// 1-based line number.
        line: usize,
        /// Fields in the header.
        expected: usize,
        /// Fields in the row.
        found: usize,
    },
    /// The file is larger than a CSV input may be ([`MAX_CSV_BYTES`]).
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The largest size read, in bytes.
        limit: u64,
    },
    /// The header row has no data rows under it.
    NoRows,
    /// A field is not a finite number.
    Number {
        /// 1-based line number.
        line: usize,
        /// The column's name.
        column: String,
        /// The text of the field.
        text: String,
    },
}

impl fmt::Display for CsvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CsvError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            CsvError::Header(m) => write!(f, "bad header row: {m}"),
            CsvError::Shape {
                line,
                expected,
                found,
            } => write!(
                f,
                "line {line}: {found} fields, but the header names {expected} columns"
            ),
            CsvError::TooLarge { path, limit } => {
                let size = if *limit >= 1 << 20 {
                    format!("{} MiB", limit >> 20)
                } else {
                    format!("{limit} bytes")
                };
                write!(
                    f,
                    "{}: larger than the {size} a CSV input may be (its numbers would take \
                     several times that in memory); split it or resample it",
                    path.display()
                )
            }
            CsvError::NoRows => write!(f, "the file has a header row but no data rows"),
            CsvError::Number { line, column, text } => {
                write!(
                    f,
                    "line {line}, column `{column}`: `{text}` is not a finite number"
                )
            }
        }
    }
}

impl std::error::Error for CsvError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            CsvError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Writes CSV rows of numbers under a header to any writer.
pub struct CsvWriter<W: Write> {
    out: W,
    columns: usize,
    line: String,
}

impl<W: Write> CsvWriter<W> {
    /// Writes the header row (names with a comma, quote or line break are quoted).
    pub fn new(mut out: W, header: &[&str]) -> io::Result<Self> {
        let fields: Vec<String> = header.iter().map(|h| quote_field(h)).collect();
        writeln!(out, "{}", fields.join(","))?;
        Ok(Self {
            out,
            columns: header.len(),
            line: String::new(),
        })
    }

    /// Writes one row; it must have as many values as the header has names.
    pub fn write_row(&mut self, row: &[f64]) -> io::Result<()> {
        if row.len() != self.columns {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "row has {} values but the header names {} columns",
                    row.len(),
                    self.columns
                ),
            ));
        }
        self.line.clear();
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                self.line.push(',');
            }
            fmt::Write::write_fmt(&mut self.line, format_args!("{v:?}"))
                .map_err(|_| io::Error::other("formatting failed"))?;
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes())
    }

    /// Returns the writer (flush it or commit it as it requires).
    pub fn into_inner(self) -> W {
        self.out
    }
}

fn quote_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Writes a whole CSV file atomically.
pub fn write_csv<R: AsRef<[f64]>>(
    path: impl AsRef<Path>,
    header: &[&str],
    rows: impl IntoIterator<Item = R>,
) -> Result<(), CsvError> {
    let path = path.as_ref();
    let io_err = |source| CsvError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = AtomicFile::create(path).map_err(io_err)?;
    let mut w = CsvWriter::new(file, header).map_err(io_err)?;
    for row in rows {
        w.write_row(row.as_ref()).map_err(io_err)?;
    }
    w.into_inner().commit().map_err(io_err)
}

/// A CSV file read into memory: column names and rows of numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvTable {
    /// The column names, in order.
    pub header: Vec<String>,
    /// The rows, each as long as the header.
    pub rows: Vec<Vec<f64>>,
    /// The 1-based line number of each row in the text (blank lines are skipped).
    pub lines: Vec<usize>,
}

impl CsvTable {
    /// Index of the column named `name`.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The values of the column named `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.column_index(name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// The largest CSV file read (256 MiB): parsed, a file of short numbers takes up to about
/// twenty times its size in memory, so this bounds what reading one can cost.
pub const MAX_CSV_BYTES: u64 = 256 << 20;

/// Reads a CSV file of numbers with a header row (at most [`MAX_CSV_BYTES`]; a FIFO or a
/// device is read up to that many bytes too).
pub fn read_csv(path: impl AsRef<Path>) -> Result<CsvTable, CsvError> {
    read_csv_within(path.as_ref(), MAX_CSV_BYTES)
}

fn read_csv_within(path: &Path, limit: u64) -> Result<CsvTable, CsvError> {
    use std::io::Read;
    let io_err = |source| CsvError::Io {
        path: path.to_path_buf(),
        source,
    };
    let file = fs::File::open(path).map_err(io_err)?;
    let mut text = String::new();
    file.take(limit + 1)
        .read_to_string(&mut text)
        .map_err(io_err)?;
    if text.len() as u64 > limit {
        return Err(CsvError::TooLarge {
            path: path.to_path_buf(),
            limit,
        });
    }
    parse_csv(&text)
}

/// Parses CSV text: a header row naming distinct columns, then at least one row of
/// finite numbers; a leading byte-order mark and blank lines are skipped and fields may
/// be surrounded by spaces. The one CSV reader of the crate (simulation inputs, ANFIS
/// data).
pub fn parse_csv(text: &str) -> Result<CsvTable, CsvError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let Some((_, head)) = lines.next() else {
        return Err(CsvError::Header("the file is empty".to_string()));
    };
    let header = split_header(head)?;
    for (i, name) in header.iter().enumerate() {
        if name.is_empty() {
            return Err(CsvError::Header(format!("column {} has no name", i + 1)));
        }
        if header[..i].contains(name) {
            return Err(CsvError::Header(format!(
                "column `{}` appears twice",
                elide(name)
            )));
        }
    }
    let (mut rows, mut line_numbers) = (Vec::new(), Vec::new());
    for (index, line) in lines {
        let line_no = index + 1;
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != header.len() {
            return Err(CsvError::Shape {
                line: line_no,
                expected: header.len(),
                found: fields.len(),
            });
        }
        let row = fields
            .iter()
            .zip(&header)
            .map(|(f, name)| {
                let field = f.trim();
                match field.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(CsvError::Number {
                        line: line_no,
                        column: elide(name),
                        text: elide(field),
                    }),
                }
            })
            .collect::<Result<Vec<f64>, CsvError>>()?;
        rows.push(row);
        line_numbers.push(line_no);
    }
    if rows.is_empty() {
        return Err(CsvError::NoRows);
    }
    Ok(CsvTable {
        header,
        rows,
        lines: line_numbers,
    })
}

/// A field or a name for a message: at most 40 characters, the rest elided.
fn elide(field: &str) -> String {
    match field.char_indices().nth(40) {
        Some((i, _)) => format!("{}…", &field[..i]),
        None => field.to_string(),
    }
}

/// Splits a header row into names, honouring double-quoted fields.
fn split_header(line: &str) -> Result<Vec<String>, CsvError> {
    let mut names = Vec::new();
    let mut current = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', false) if current.trim().is_empty() => {
                current.clear();
                quoted = true;
            }
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                current.push('"');
            }
            ('"', true) => quoted = false,
            (',', false) => names.push(std::mem::take(&mut current).trim().to_string()),
            _ => current.push(c),
        }
    }
    if quoted {
        return Err(CsvError::Header("unterminated quoted name".to_string()));
    }
    names.push(current.trim().to_string());
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_every_bit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("series.csv");
        let rows = vec![
            vec![0.0, 0.1, -1.0 / 3.0],
            vec![1e-300, 6.02214076e23, f64::MIN_POSITIVE],
            vec![f64::MAX, -0.0, std::f64::consts::PI],
        ];
        write_csv(&path, &["t", "x,1", "say \"hi\""], &rows).unwrap();
        let text = fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("t,\"x,1\",\"say \"\"hi\"\"\"\n0.0,0.1,"));
        let table = read_csv(&path).unwrap();
        assert_eq!(table.header, vec!["t", "x,1", "say \"hi\""]);
        for (a, b) in table.rows.iter().flatten().zip(rows.iter().flatten()) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        assert_eq!(table.column("x,1").unwrap(), vec![0.1, 6.02214076e23, -0.0]);
        assert!(table.column("nope").is_none());
    }

    #[test]
    fn a_file_over_the_limit_is_refused_by_name_without_reading_it_all() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.csv");
        let body: String = (0..1000).map(|k| format!("{k},{k}\n")).collect();
        fs::write(&path, format!("t,x\n{body}")).unwrap();
        assert_eq!(read_csv_within(&path, 1 << 20).unwrap().rows.len(), 1000);
        let e = read_csv_within(&path, 1 << 10).unwrap_err();
        assert!(matches!(e, CsvError::TooLarge { limit: 1024, .. }), "{e}");
        assert!(
            e.to_string()
                .contains("big.csv: larger than the 1024 bytes"),
            "{e}"
        );
    }

    #[test]
    fn bad_data_names_the_line_and_column() {
        let ok = parse_csv("t,x\n\n0,1\n\n0.1,2\n").unwrap();
        assert_eq!(ok.lines, vec![3, 5]);
        let e = parse_csv("t,x\n0,1\n\n0.1,abc\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 4, column `x`: `abc` is not a finite number"
        );
        for bad in ["nan", "inf", "-inf", "1e999"] {
            let e = parse_csv(&format!("t,x\n0,{bad}\n")).unwrap_err();
            assert!(e.to_string().contains("not a finite number"), "{e}");
        }
        assert!(matches!(parse_csv("t,x\n"), Err(CsvError::NoRows)));
        assert!(matches!(parse_csv("t,x\n\n  \n"), Err(CsvError::NoRows)));
        let bom = parse_csv("\u{feff}t,x\n0,1\n").unwrap();
        assert_eq!(bom.header, vec!["t", "x"]);
        let long = "9".repeat(5000) + "x";
        let e = parse_csv(&format!("t\n{long}\n")).unwrap_err().to_string();
        assert!(e.len() < 120, "{e}");
        let e = parse_csv("t,x\n0,1,2\n").unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 2: 3 fields, but the header names 2 columns"
        );
        assert!(matches!(parse_csv(""), Err(CsvError::Header(_))));
        assert!(matches!(parse_csv("a,a\n1,2\n"), Err(CsvError::Header(_))));
        assert!(matches!(parse_csv("a,\n1,2\n"), Err(CsvError::Header(_))));
        let ok = parse_csv("t, x\r\n 0 , 2.5\r\n").unwrap();
        assert_eq!(ok.rows, vec![vec![0.0, 2.5]]);
        assert_eq!(ok.header, vec!["t", "x"]);
    }

    #[test]
    fn writer_rejects_rows_of_the_wrong_length() {
        let mut w = CsvWriter::new(Vec::new(), &["a", "b"]).unwrap();
        w.write_row(&[1.0, 2.0]).unwrap();
        assert!(w.write_row(&[1.0]).is_err());
        assert_eq!(String::from_utf8(w.into_inner()).unwrap(), "a,b\n1.0,2.0\n");
    }
}
