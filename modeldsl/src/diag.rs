//! Diagnostics: what went wrong, where, and what to do about it, rendered like rustc.

use codespan_reporting::diagnostic as cs;
use codespan_reporting::files::SimpleFile;
use codespan_reporting::term;
use std::fmt;

/// A byte range `start..end` in the source text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// The span `start..end`.
    pub fn new(start: usize, end: usize) -> Span {
        Span { start, end }
    }

    /// The smallest span covering both.
    pub fn to(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }
}

/// One error: a message, the primary span with its label, secondary labelled spans and an
/// optional help line.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// The headline, e.g. "unknown unit `kgs`".
    pub message: String,
    /// Where the problem is.
    pub span: Span,
    /// The text under the caret.
    pub label: String,
    /// Other places that explain the problem (e.g. the first definition of a duplicate).
    pub secondary: Vec<(Span, String)>,
    /// A line saying how to fix it.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic with a message at a span, no label yet.
    pub fn new(message: impl Into<String>, span: Span) -> Diagnostic {
        Diagnostic {
            message: message.into(),
            span,
            label: String::new(),
            secondary: Vec::new(),
            help: None,
        }
    }

    /// Sets the primary label.
    pub fn label(mut self, label: impl Into<String>) -> Diagnostic {
        self.label = label.into();
        self
    }

    /// Adds a secondary labelled span.
    pub fn secondary(mut self, span: Span, label: impl Into<String>) -> Diagnostic {
        self.secondary.push((span, label.into()));
        self
    }

    /// Sets the help line.
    pub fn help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }
}

/// All the errors found in one file, with the file's name and text so they can be rendered.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostics {
    file_name: String,
    source: String,
    diags: Vec<Diagnostic>,
    lines: LineIndex,
}

impl Diagnostics {
    /// Wraps diagnostics found in `source` (named `file_name` in the output).
    pub fn new(file_name: &str, source: &str, diags: Vec<Diagnostic>) -> Diagnostics {
        Diagnostics {
            file_name: file_name.to_string(),
            source: source.to_string(),
            diags,
            lines: LineIndex::new(source),
        }
    }

    /// The file name given when compiling.
    pub fn file_name(&self) -> &str {
        &self.file_name
    }

    /// The diagnostics, in source order of discovery.
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diags
    }

    /// How many diagnostics there are.
    pub fn len(&self) -> usize {
        self.diags.len()
    }

    /// True if there are none.
    pub fn is_empty(&self) -> bool {
        self.diags.is_empty()
    }

    /// The message of diagnostic `i`.
    pub fn message(&self, i: usize) -> Option<&str> {
        self.diags.get(i).map(|d| d.message.as_str())
    }

    /// The 1-based line and column (in characters) where diagnostic `i` starts.
    pub fn line_col(&self, i: usize) -> Option<(usize, usize)> {
        self.diags
            .get(i)
            .map(|d| self.lines.line_col(&self.source, d.span.start))
    }

    /// Renders every diagnostic like rustc: `error: ...`, ` --> file:line:col`, the source
    /// line with a caret, and `= help: ...`. ANSI colour when `color` is true.
    pub fn render(&self, color: bool) -> String {
        // Neither the file's name nor its text may reach the terminal with characters
        // that move the cursor, recolour it or hide text.
        let (name, source) = (shown_text(&self.file_name), shown_source(&self.source));
        let file = SimpleFile::new(name.as_str(), &*source);
        // ASCII borders, as rustc draws them: ` --> file:line:col`, `|`, `^`, `= help:`.
        let config = term::Config {
            chars: term::Chars::ascii(),
            ..term::Config::default()
        };
        let mut out = String::new();
        for d in self.diags.iter().take(MAX_SHOWN) {
            if let Some(plain) = self.long_line(d) {
                out.push_str(&plain);
                continue;
            }
            let diag = to_codespan(d, self.source.len());
            if color {
                let mut w = term::termcolor::Ansi::new(Vec::new());
                if term::emit_to_write_style(&mut w, &config, &file, &diag).is_ok() {
                    out.push_str(&String::from_utf8_lossy(&w.into_inner()));
                    continue;
                }
            } else if let Ok(s) = term::emit_into_string(&config, &file, &diag) {
                out.push_str(&s);
                continue;
            }
            // Rendering only fails on spans outside the text; fall back to a plain line.
            let (l, c) = self.lines.line_col(&self.source, d.span.start);
            out.push_str(&format!(
                "error: {}\n --> {}:{}:{}\n",
                shown_text(&d.message),
                name,
                l,
                c
            ));
        }
        if self.diags.len() > MAX_SHOWN {
            out.push_str(&format!(
                "error: and {} more problems in {} (the first {MAX_SHOWN} are shown)\n",
                self.diags.len() - MAX_SHOWN,
                name
            ));
        }
        out
    }

    /// A diagnostic on a line longer than [`MAX_LINE`] characters, rendered without the
    /// line (`None` for an ordinary line).
    fn long_line(&self, d: &Diagnostic) -> Option<String> {
        let mut start = d.span.start.min(self.source.len());
        while !self.source.is_char_boundary(start) {
            start -= 1;
        }
        let begin = self.source[..start].rfind('\n').map_or(0, |i| i + 1);
        let end = self.source[start..]
            .find('\n')
            .map_or(self.source.len(), |i| start + i);
        let chars = self.source[begin..end].chars().count();
        if chars <= MAX_LINE {
            return None;
        }
        let (l, c) = self.lines.line_col(&self.source, d.span.start);
        let mut text = format!(
            "error: {}\n --> {}:{l}:{c}\n  = note: line {l} is {chars} characters long; not shown\n",
            shown_text(&d.message),
            shown_text(&self.file_name)
        );
        if let Some(h) = &d.help {
            text.push_str(&format!("  = help: {}\n", shown_text(h)));
        }
        Some(text)
    }
}

/// At most this many diagnostics are rendered; a last line counts the rest.
pub const MAX_SHOWN: usize = 20;

/// Source lines longer than this (in characters) are not printed under a diagnostic.
pub const MAX_LINE: usize = 400;

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(false))
    }
}

impl std::error::Error for Diagnostics {}

/// Clamps a span into the text and to char boundaries so the renderer accepts it.
fn clamp(span: Span, len: usize) -> std::ops::Range<usize> {
    let s = span.start.min(len);
    let e = span.end.clamp(s, len);
    s..e
}

/// A file name or message as diagnostics print it: every [hazardous](crate::is_hazardous)
/// character (a line break, an escape) written as `\u{XXXX}`.
pub(crate) fn shown_text(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for c in name.chars() {
        if crate::is_hazardous(c) || c == '\t' {
            out.push_str(&format!("\\u{{{:04X}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    out
}

/// The model text as diagnostics print its lines: each [hazardous](crate::is_hazardous)
/// character but the line breaks (LF, and CR before LF) replaced by a visible one of the
/// same length in bytes (`?`, `¿` or `�`), so that every span and column still points
/// where it did.
fn shown_source(source: &str) -> std::borrow::Cow<'_, str> {
    let mut chars = source.chars().peekable();
    if !source.chars().any(|c| crate::is_hazardous(c) && c != '\n') {
        return std::borrow::Cow::Borrowed(source);
    }
    let mut out = String::with_capacity(source.len());
    while let Some(c) = chars.next() {
        let line_break = c == '\n' || (c == '\r' && chars.peek() == Some(&'\n'));
        if !crate::is_hazardous(c) || line_break {
            out.push(c);
            continue;
        }
        out.push(match c.len_utf8() {
            1 => '?',
            2 => '¿',
            _ => '\u{FFFD}',
        });
    }
    std::borrow::Cow::Owned(out)
}

/// The codespan-reporting form of a diagnostic, its spans clamped to a text of `len` bytes.
fn to_codespan(d: &Diagnostic, len: usize) -> cs::Diagnostic<()> {
    let mut labels =
        vec![cs::Label::primary((), clamp(d.span, len)).with_message(shown_text(&d.label))];
    for (s, l) in &d.secondary {
        labels.push(cs::Label::secondary((), clamp(*s, len)).with_message(shown_text(l)));
    }
    let mut diag = cs::Diagnostic::error()
        .with_message(shown_text(&d.message))
        .with_labels(labels);
    if let Some(h) = &d.help {
        diag = diag.with_notes(vec![format!("help: {}", shown_text(h))]);
    }
    diag
}

/// The byte offsets where the lines of a text start, for finding the line and column of
/// many offsets in one text without reading it from the start each time.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    /// The index of `src`'s lines.
    pub fn new(src: &str) -> LineIndex {
        let mut starts = vec![0];
        starts.extend(
            src.bytes()
                .enumerate()
                .filter(|(_, b)| *b == b'\n')
                .map(|(i, _)| i + 1),
        );
        LineIndex { starts }
    }

    /// The 1-based line and column (counted in characters) of byte offset `pos` in `src`,
    /// the text the index was made of: the line by binary search, the column by counting
    /// the characters of that line before `pos`.
    pub fn line_col(&self, src: &str, pos: usize) -> (usize, usize) {
        let pos = pos.min(src.len());
        let line = self.starts.partition_point(|&s| s <= pos);
        let start = self.starts[line - 1];
        let col = src[start..]
            .char_indices()
            .take_while(|(i, _)| start + i < pos)
            .count();
        (line, col + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::LineIndex;

    /// The reference: a scan from the start of the text.
    fn line_col(src: &str, pos: usize) -> (usize, usize) {
        let pos = pos.min(src.len());
        let mut line = 1;
        let mut col = 1;
        for (i, ch) in src.char_indices() {
            if i >= pos {
                break;
            }
            if ch == '\n' {
                line += 1;
                col = 1;
            } else {
                col += 1;
            }
        }
        (line, col)
    }

    #[test]
    fn the_line_index_finds_every_offset_as_a_scan_from_the_start_does() {
        let texts = [
            "",
            "\n",
            "model m\n\nparam k = 1 \"é à\"\r\nbody b {\n}\n",
            "no newline at the end µ",
            "\n\n\nα\nβγ\n",
        ];
        for src in texts {
            let index = LineIndex::new(src);
            for pos in 0..=src.len() + 2 {
                assert_eq!(
                    index.line_col(src, pos),
                    line_col(src, pos),
                    "{src:?} at {pos}"
                );
            }
        }
    }
}
