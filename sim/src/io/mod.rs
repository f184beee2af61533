//! File output that is never left half-written, and the CSV files of the command line
//! (a header row naming the columns, then rows of numbers).
//!
//! Numbers are written with Rust's shortest round-trip formatting (`{:?}` of `f64`: `0.1`,
//! `1e-7`, `NaN`, `inf`), so reading a file back gives the same bits.

use std::fmt;
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A file being written under a temporary name in its final directory; [`commit`]
/// flushes it to disk and renames it into place, and dropping it uncommitted removes it.
///
/// [`commit`]: AtomicFile::commit
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    out: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Creates the temporary file next to `path`, creating missing parent directories.
    pub fn create(path: impl AsRef<Path>) -> io::Result<Self> {
        static COUNTER: AtomicU64 = AtomicU64::new(0);
        let target = path.as_ref().to_path_buf();
        let name = target.file_name().ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("`{}` does not name a file", target.display()),
            )
        })?;
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        fs::create_dir_all(&dir)?;
        let unique = COUNTER.fetch_add(1, Ordering::Relaxed);
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(name);
        temp_name.push(format!(".{}.{unique}.tmp", std::process::id()));
        let temp = dir.join(temp_name);
        let file = File::create(&temp)?;
        Ok(Self {
            target,
            temp,
            out: Some(BufWriter::new(file)),
        })
    }

    /// Flushes and syncs the data, then renames the file to its final name. On failure the
    /// temporary file is removed and the target is left as it was.
    pub fn commit(mut self) -> io::Result<()> {
        let Some(out) = self.out.take() else {
            return Err(io::Error::other("file already committed"));
        };
        let result = out
            .into_inner()
            .map_err(|e| e.into_error())
            .and_then(|file| file.sync_all())
            .and_then(|()| fs::rename(&self.temp, &self.target));
        if result.is_err() {
            // The write already failed; a failure to clean up adds nothing reportable.
            let _ = fs::remove_file(&self.temp);
        }
        result
    }

    fn writer(&mut self) -> io::Result<&mut BufWriter<File>> {
        self.out
            .as_mut()
            .ok_or_else(|| io::Error::other("file already committed"))
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer()?.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer()?.flush()
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.out.take().is_some() {
            // Not committed: leave nothing behind. A failure to remove is not reportable here.
            let _ = fs::remove_file(&self.temp);
        }
    }
}

/// Writes `bytes` to `path` atomically: a reader sees either the old file or the whole
/// new one, never a part.
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> io::Result<()> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes)?;
    f.commit()
}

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
    /// A field is not a number.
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
            CsvError::Number { line, column, text } => {
                write!(
                    f,
                    "line {line}, column `{column}`: `{text}` is not a number"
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

/// Reads a CSV file of numbers with a header row.
pub fn read_csv(path: impl AsRef<Path>) -> Result<CsvTable, CsvError> {
    let path = path.as_ref();
    let text = fs::read_to_string(path).map_err(|source| CsvError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_csv(&text)
}

/// Parses CSV text: a header row naming distinct columns, then rows of numbers; blank
/// lines are skipped and fields may be surrounded by spaces.
pub fn parse_csv(text: &str) -> Result<CsvTable, CsvError> {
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
            return Err(CsvError::Header(format!("column `{name}` appears twice")));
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
                f.trim().parse::<f64>().map_err(|_| CsvError::Number {
                    line: line_no,
                    column: name.clone(),
                    text: f.trim().to_string(),
                })
            })
            .collect::<Result<Vec<f64>, CsvError>>()?;
        rows.push(row);
        line_numbers.push(line_no);
    }
    Ok(CsvTable {
        header,
        rows,
        lines: line_numbers,
    })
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
    fn write_atomic_creates_parents_and_replaces_whole_files() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a/b/out.txt");
        write_atomic(&path, b"first").unwrap();
        write_atomic(&path, b"second").unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "second");
        let leftovers: Vec<_> = fs::read_dir(path.parent().unwrap()).unwrap().collect();
        assert_eq!(leftovers.len(), 1, "temporary files were left behind");
    }

    #[test]
    fn an_uncommitted_file_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.csv");
        {
            let mut f = AtomicFile::create(&path).unwrap();
            f.write_all(b"partial").unwrap();
        }
        assert!(!path.exists());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
        // Renaming onto a directory fails, and the temporary file is cleaned up.
        let target = dir.path().join("sub");
        fs::create_dir(&target).unwrap();
        assert!(write_atomic(&target, b"x").is_err());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn csv_round_trips_every_bit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("series.csv");
        let rows = vec![
            vec![0.0, 0.1, -1.0 / 3.0],
            vec![1e-300, 6.02214076e23, f64::MIN_POSITIVE],
            vec![f64::INFINITY, -0.0, std::f64::consts::PI],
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
    fn bad_data_names_the_line_and_column() {
        let ok = parse_csv("t,x\n\n0,1\n\n0.1,2\n").unwrap();
        assert_eq!(ok.lines, vec![3, 5]);
        let e = parse_csv("t,x\n0,1\n\n0.1,abc\n").unwrap_err();
        assert_eq!(e.to_string(), "line 4, column `x`: `abc` is not a number");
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
