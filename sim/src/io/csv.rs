//! The CSV files of the command line: a header row naming the columns, then rows of
//! finite numbers. One writer ([`CsvWriter`], [`write_csv`]) and one reader
//! ([`read_csv`], [`parse_csv`]); what the writer writes, the reader reads back, names
//! and bits alike.
//!
//! The reader streams: a line is checked as it is read, and a table holds its numbers in
//! one flat array, so that reading a file costs at most about six times its size in
//! memory (a one-column file of one-digit numbers: 2 bytes of text, 8 of number and 4 of
//! line number per row), and a file larger than [`MAX_CSV_BYTES`] is refused at its
//! first byte past the limit.

use std::fmt;
use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use super::output::AtomicFile;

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
    /// A line is longer than [`MAX_LINE_BYTES`].
    LineTooLong {
        /// 1-based line number.
        line: usize,
    },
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
            CsvError::LineTooLong { line } => write!(
                f,
                "line {line} is longer than the {} MiB a line may be (a row of numbers is far \
                 shorter: is this a CSV file?)",
                MAX_LINE_BYTES >> 20
            ),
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
            fmt::Write::write_fmt(&mut self.line, format_args!("{}", super::Shortest(*v)))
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

/// A header name as written: quoted when it holds a comma, quote or line break, or
/// starts or ends with a space (which the reader would otherwise trim).
fn quote_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) || s.trim() != s || s.is_empty() {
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

/// A CSV file read into memory: column names and rows of numbers, stored row after row
/// in one array.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvTable {
    /// The column names, in order.
    pub header: Vec<String>,
    values: Vec<f64>,
    lines: Vec<u32>,
}

impl CsvTable {
    /// Index of the column named `name`.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The values of the column named `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.column_index(name)?;
        Some(self.rows().map(|r| r[i]).collect())
    }

    /// The number of data rows.
    pub fn n_rows(&self) -> usize {
        self.lines.len()
    }

    /// Data row `k` (0-based), as long as the header.
    pub fn row(&self, k: usize) -> &[f64] {
        let w = self.header.len();
        &self.values[k * w..(k + 1) * w]
    }

    /// The data rows, in order.
    pub fn rows(&self) -> impl ExactSizeIterator<Item = &[f64]> + '_ {
        self.values.chunks_exact(self.header.len())
    }

    /// The 1-based line number of data row `k` in the text (blank lines are skipped).
    pub fn line(&self, k: usize) -> usize {
        self.lines[k] as usize
    }

    /// The header and the values, row after row.
    pub fn into_parts(self) -> (Vec<String>, Vec<f64>) {
        (self.header, self.values)
    }
}

/// The largest CSV file read (256 MiB); read, it takes at most about six times its size
/// in memory (see the module's notes), and far less for numbers of usual length.
pub const MAX_CSV_BYTES: u64 = 256 << 20;

/// The longest line read (16 MiB, some hundred thousand numbers): a file without line
/// breaks (a device, a binary file) is refused there, not read to the size limit.
pub const MAX_LINE_BYTES: u64 = 16 << 20;

/// Reads a CSV file of numbers with a header row (at most [`MAX_CSV_BYTES`]; a FIFO or a
/// device is read up to that many bytes too), checking each line as it is read.
pub fn read_csv(path: impl AsRef<Path>) -> Result<CsvTable, CsvError> {
    read_csv_within(path.as_ref(), MAX_CSV_BYTES)
}

fn read_csv_within(path: &Path, limit: u64) -> Result<CsvTable, CsvError> {
    let io_err = |source| CsvError::Io {
        path: path.to_path_buf(),
        source,
    };
    let too_large = || CsvError::TooLarge {
        path: path.to_path_buf(),
        limit,
    };
    let file = fs::File::open(path).map_err(io_err)?;
    let meta = file.metadata().map_err(io_err)?;
    if meta.is_file() && meta.len() > limit {
        return Err(too_large());
    }
    let reader = io::BufReader::new(io::Read::take(file, limit.saturating_add(1)));
    match read_from(reader, limit) {
        Err(ReadError::Csv(e)) => Err(e),
        Err(ReadError::Io(e)) => Err(io_err(e)),
        Err(ReadError::TooLarge) => Err(too_large()),
        Ok(t) => Ok(t),
    }
}

/// Parses CSV text: a header row naming distinct columns, then at least one row of
/// finite numbers; a leading byte-order mark and blank lines are skipped and fields may
/// be surrounded by spaces. The one CSV reader of the crate (simulation inputs, ANFIS
/// data), as [`read_csv`] applies it to a file.
pub fn parse_csv(text: &str) -> Result<CsvTable, CsvError> {
    match read_from(text.as_bytes(), u64::MAX) {
        Ok(t) => Ok(t),
        Err(ReadError::Csv(e)) => Err(e),
        Err(ReadError::Io(e)) => Err(CsvError::Header(e.to_string())),
        Err(ReadError::TooLarge) => Err(CsvError::Header("too large".to_string())),
    }
}

/// Why [`read_from`] stopped.
enum ReadError {
    Csv(CsvError),
    Io(io::Error),
    TooLarge,
}

/// Reads a table line by line from `reader`, refusing more than `limit` bytes.
fn read_from(mut reader: impl io::BufRead, limit: u64) -> Result<CsvTable, ReadError> {
    use io::BufRead as _;
    let csv = ReadError::Csv;
    let mut buf = Vec::new();
    let (mut read, mut line_no) = (0u64, 0usize);
    let mut header: Option<Vec<String>> = None;
    let (mut values, mut lines) = (Vec::new(), Vec::new());
    loop {
        buf.clear();
        let n = io::Read::take(&mut reader, MAX_LINE_BYTES + 1)
            .read_until(b'\n', &mut buf)
            .map_err(ReadError::Io)?;
        if n == 0 {
            break;
        }
        if n as u64 > MAX_LINE_BYTES {
            return Err(csv(CsvError::LineTooLong { line: line_no + 1 }));
        }
        read += n as u64;
        if read > limit {
            return Err(ReadError::TooLarge);
        }
        line_no += 1;
        let text = std::str::from_utf8(&buf).map_err(|_| {
            csv(CsvError::Header(format!(
                "line {line_no} is not UTF-8 text"
            )))
        })?;
        let text = if line_no == 1 {
            text.strip_prefix('\u{feff}').unwrap_or(text)
        } else {
            text
        };
        let text = text.trim_end_matches(['\n', '\r']);
        if text.trim().is_empty() {
            continue;
        }
        let Some(names) = &header else {
            header = Some(checked_header(text).map_err(csv)?);
            continue;
        };
        parse_row(text, line_no, names, &mut values).map_err(csv)?;
        let line = u32::try_from(line_no)
            .map_err(|_| csv(CsvError::Header("more than 2^32 lines".to_string())))?;
        lines.push(line);
    }
    let Some(header) = header else {
        return Err(csv(CsvError::Header("the file is empty".to_string())));
    };
    if lines.is_empty() {
        return Err(csv(CsvError::NoRows));
    }
    values.shrink_to_fit();
    lines.shrink_to_fit();
    Ok(CsvTable {
        header,
        values,
        lines,
    })
}

/// The header row's names, which must be distinct and not empty.
fn checked_header(text: &str) -> Result<Vec<String>, CsvError> {
    let header = split_header(text)?;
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
    Ok(header)
}

/// Appends the numbers of data line `line_no` to `values`.
fn parse_row(
    text: &str,
    line_no: usize,
    header: &[String],
    values: &mut Vec<f64>,
) -> Result<(), CsvError> {
    let start = values.len();
    for (k, field) in text.split(',').enumerate() {
        let Some(name) = header.get(k) else {
            values.truncate(start);
            return Err(CsvError::Shape {
                line: line_no,
                expected: header.len(),
                found: text.split(',').count(),
            });
        };
        let field = field.trim();
        match field.parse::<f64>() {
            Ok(v) if v.is_finite() => values.push(v),
            _ => {
                return Err(CsvError::Number {
                    line: line_no,
                    column: elide(name),
                    text: elide(field),
                });
            }
        }
    }
    let found = values.len() - start;
    if found != header.len() {
        return Err(CsvError::Shape {
            line: line_no,
            expected: header.len(),
            found,
        });
    }
    Ok(())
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
    // A quoted name is kept as written (spaces too); an unquoted one is trimmed.
    let mut was_quoted = false;
    let finish = |current: &mut String, was_quoted: &mut bool| {
        let name = std::mem::take(current);
        let name = if *was_quoted {
            name
        } else {
            name.trim().to_string()
        };
        *was_quoted = false;
        name
    };
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', false) if current.trim().is_empty() && !was_quoted => {
                current.clear();
                quoted = true;
                was_quoted = true;
            }
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                current.push('"');
            }
            ('"', true) => quoted = false,
            (',', false) => names.push(finish(&mut current, &mut was_quoted)),
            // Spaces after a closing quote are not part of the name.
            (c, false) if was_quoted && c.is_whitespace() => {}
            _ => current.push(c),
        }
    }
    if quoted {
        return Err(CsvError::Header("unterminated quoted name".to_string()));
    }
    names.push(finish(&mut current, &mut was_quoted));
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
        assert!(text.starts_with("t,\"x,1\",\"say \"\"hi\"\"\"\n0,0.1,"));
        let table = read_csv(&path).unwrap();
        assert_eq!(table.header, vec!["t", "x,1", "say \"hi\""]);
        for (a, b) in table.rows().flatten().zip(rows.iter().flatten()) {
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
        assert_eq!(read_csv_within(&path, 1 << 20).unwrap().n_rows(), 1000);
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
        assert_eq!((ok.line(0), ok.line(1)), (3, 5));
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
        assert_eq!(ok.row(0), &[0.0, 2.5]);
        assert_eq!(ok.n_rows(), 1);
        assert_eq!(ok.header, vec!["t", "x"]);
    }

    #[test]
    fn writer_rejects_rows_of_the_wrong_length() {
        let mut w = CsvWriter::new(Vec::new(), &["a", "b"]).unwrap();
        w.write_row(&[1.0, 2.0]).unwrap();
        assert!(w.write_row(&[1.0]).is_err());
        assert_eq!(String::from_utf8(w.into_inner()).unwrap(), "a,b\n1,2\n");
    }
}
