//! The lexer: source text to tokens with byte spans.
//!
//! Lexing never fails as a whole: a character or literal that cannot be read becomes a
//! diagnostic and the lexer carries on, so the parser still sees the rest of the file.

use crate::diag::{Diagnostic, Span};

/// True for a character text in a model may not hold (and that every document kanesim
/// writes shows as an escape): a control character other than tab (line breaks among
/// them), a Unicode line or paragraph separator, a text-direction mark or override (which
/// can make text read differently from what it is), a byte-order mark, or one of the two
/// non-characters XML forbids.
pub fn is_hazardous(c: char) -> bool {
    (c.is_control() && c != '\t')
        || matches!(
            c,
            '\u{2028}'
                | '\u{2029}'
                | '\u{200E}'
                | '\u{200F}'
                | '\u{061C}'
                | '\u{202A}'..='\u{202E}'
                | '\u{2066}'..='\u{2069}'
                | '\u{FEFF}'
                | '\u{FFFE}'
                | '\u{FFFF}'
        )
}

/// A diagnostic for each [hazardous](is_hazardous) character of the string between byte
/// offsets `from` and `to` of `src`.
fn hidden_characters(src: &str, from: usize, to: usize, errs: &mut Vec<Diagnostic>) {
    for (k, c) in src[from..to].char_indices() {
        if is_hazardous(c) {
            let at = from + k;
            errs.push(
                Diagnostic::new(
                    format!("a string may not hold the character U+{:04X}", c as u32),
                    Span::new(at, at + c.len_utf8()),
                )
                .label("a control, line-separator or text-direction character")
                .help("remove it; write the text on one line with visible characters"),
            );
        }
    }
}

/// What a token is.
#[derive(Clone, Debug, PartialEq)]
pub enum Tok {
    /// A name `[A-Za-z_][A-Za-z0-9_]*`.
    Ident(String),
    /// A number literal (always non-negative; `-` is an operator).
    Num(f64),
    /// A string literal between double quotes, without the quotes.
    Str(String),
    /// `(`
    LParen,
    /// `)`
    RParen,
    /// `[`
    LBracket,
    /// `]`
    RBracket,
    /// `{`
    LBrace,
    /// `}`
    RBrace,
    /// `,`
    Comma,
    /// `.`
    Dot,
    /// `=`
    Eq,
    /// `+`
    Plus,
    /// `-`
    Minus,
    /// `*`
    Star,
    /// `/`
    Slash,
    /// `^`
    Caret,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// The end of a statement: a line break or `;`.
    Newline,
    /// The end of the file.
    Eof,
}

impl Tok {
    /// How the token is named in "expected X, found Y" messages.
    pub fn describe(&self) -> String {
        match self {
            Tok::Ident(s) => format!("`{s}`"),
            Tok::Num(_) => "a number".to_string(),
            Tok::Str(_) => "a string".to_string(),
            Tok::LParen => "`(`".into(),
            Tok::RParen => "`)`".into(),
            Tok::LBracket => "`[`".into(),
            Tok::RBracket => "`]`".into(),
            Tok::LBrace => "`{`".into(),
            Tok::RBrace => "`}`".into(),
            Tok::Comma => "`,`".into(),
            Tok::Dot => "`.`".into(),
            Tok::Eq => "`=`".into(),
            Tok::Plus => "`+`".into(),
            Tok::Minus => "`-`".into(),
            Tok::Star => "`*`".into(),
            Tok::Slash => "`/`".into(),
            Tok::Caret => "`^`".into(),
            Tok::Lt => "`<`".into(),
            Tok::Le => "`<=`".into(),
            Tok::Gt => "`>`".into(),
            Tok::Ge => "`>=`".into(),
            Tok::Newline => "the end of the line".into(),
            Tok::Eof => "the end of the file".into(),
        }
    }
}

/// A token and where it is in the source.
#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    /// The token.
    pub tok: Tok,
    /// Its byte range in the source.
    pub span: Span,
}

/// Splits `src` into tokens. The last token is always [`Tok::Eof`]. Problems (a stray
/// character, an unterminated string, a malformed number) are returned as diagnostics.
pub fn lex(src: &str) -> (Vec<Token>, Vec<Diagnostic>) {
    let mut lx = Lexer {
        src,
        bytes: src.as_bytes(),
        i: 0,
        toks: Vec::new(),
        errs: Vec::new(),
    };
    while lx.i < lx.bytes.len() {
        lx.step();
    }
    let end = src.len();
    lx.push(Tok::Newline, end, end);
    lx.push(Tok::Eof, end, end);
    (lx.toks, lx.errs)
}

/// The state of one run of [`lex`]: the text, the position, and what was found so far.
struct Lexer<'s> {
    /// The source text.
    src: &'s str,
    /// Its bytes.
    bytes: &'s [u8],
    /// The byte position of the next character.
    i: usize,
    /// The tokens so far.
    toks: Vec<Token>,
    /// The problems so far.
    errs: Vec<Diagnostic>,
}

impl Lexer<'_> {
    /// Adds a token spanning the bytes `start..end`.
    fn push(&mut self, tok: Tok, start: usize, end: usize) {
        self.toks.push(Token {
            tok,
            span: Span::new(start, end),
        });
    }

    /// Reads what starts at the current position: blank, comment or one token (or a
    /// character that is not part of the language).
    fn step(&mut self) {
        let c = self.bytes[self.i];
        match c {
            b' ' | b'\t' | b'\r' => self.i += 1,
            b'#' => self.comment(),
            b'\n' | b';' => {
                // Zero width, so that "found the end of the line" points at the line's end.
                self.push(Tok::Newline, self.i, self.i);
                self.i += 1;
            }
            b'<' | b'>' => self.comparison(c),
            b'"' => self.string(),
            b'0'..=b'9' => self.number(),
            c if c.is_ascii_alphabetic() || c == b'_' => self.ident(),
            c => match punctuation(c) {
                Some(t) => {
                    self.push(t, self.i, self.i + 1);
                    self.i += 1;
                }
                None => self.unexpected(),
            },
        }
    }

    /// Skips a `#` comment, up to the end of its line.
    fn comment(&mut self) {
        while self.i < self.bytes.len() && self.bytes[self.i] != b'\n' {
            self.i += 1;
        }
    }

    /// `<`, `<=`, `>` or `>=`; `c` is the first byte.
    fn comparison(&mut self, c: u8) {
        let start = self.i;
        let or_equal = self.bytes.get(self.i + 1) == Some(&b'=');
        let tok = match (c, or_equal) {
            (b'<', false) => Tok::Lt,
            (b'<', true) => Tok::Le,
            (_, false) => Tok::Gt,
            (_, true) => Tok::Ge,
        };
        self.i += if or_equal { 2 } else { 1 };
        self.push(tok, start, self.i);
    }

    /// A string literal, which must close on its line and may not hold hazardous
    /// characters; an unterminated one is reported and kept up to the end of the line.
    fn string(&mut self) {
        let (src, bytes, start) = (self.src, self.bytes, self.i);
        self.i += 1;
        while self.i < bytes.len() && bytes[self.i] != b'"' && bytes[self.i] != b'\n' {
            self.i += 1;
        }
        let i = self.i;
        hidden_characters(src, start + 1, i, &mut self.errs);
        if i < bytes.len() && bytes[i] == b'"' {
            self.push(Tok::Str(src[start + 1..i].to_string()), start, i + 1);
            self.i += 1;
        } else {
            self.errs.push(
                Diagnostic::new("unterminated string", Span::new(start, start + 1))
                    .label("this string is never closed")
                    .help("close the string with `\"` on the same line"),
            );
            self.push(Tok::Str(src[start + 1..i].to_string()), start, i);
        }
    }

    /// A number literal (a malformed one is reported and read as 0).
    fn number(&mut self) {
        let start = self.i;
        let (tok, end, err) = lex_number(self.src, start);
        if let Some(e) = err {
            self.errs.push(e);
        }
        self.push(tok, start, end);
        self.i = end;
    }

    /// A name: letters, digits and `_`.
    fn ident(&mut self) {
        let (bytes, start) = (self.bytes, self.i);
        while self.i < bytes.len()
            && (bytes[self.i].is_ascii_alphanumeric() || bytes[self.i] == b'_')
        {
            self.i += 1;
        }
        self.push(
            Tok::Ident(self.src[start..self.i].to_string()),
            start,
            self.i,
        );
    }

    /// Reports the character at the current position and steps over it.
    fn unexpected(&mut self) {
        let start = self.i;
        // Step over a whole UTF-8 character so spans stay on char boundaries.
        let ch = self.src[start..].chars().next().unwrap_or('\u{fffd}');
        self.i += ch.len_utf8().max(1);
        self.errs.push(
            Diagnostic::new(
                format!("unexpected character `{}`", ch.escape_debug()),
                Span::new(start, self.i),
            )
            .label("not part of the language")
            .help("names are letters, digits and `_`; `#` starts a comment"),
        );
    }
}

/// The one-character token `c` is, if it is one.
fn punctuation(c: u8) -> Option<Tok> {
    Some(match c {
        b'(' => Tok::LParen,
        b')' => Tok::RParen,
        b'[' => Tok::LBracket,
        b']' => Tok::RBracket,
        b'{' => Tok::LBrace,
        b'}' => Tok::RBrace,
        b',' => Tok::Comma,
        b'.' => Tok::Dot,
        b'=' => Tok::Eq,
        b'+' => Tok::Plus,
        b'-' => Tok::Minus,
        b'*' => Tok::Star,
        b'/' => Tok::Slash,
        b'^' => Tok::Caret,
        _ => return None,
    })
}

/// Reads a number starting at `start`: digits, an optional fraction, an optional exponent.
/// Letters or a second `.` glued to the number make it malformed.
fn lex_number(src: &str, start: usize) -> (Tok, usize, Option<Diagnostic>) {
    let b = src.as_bytes();
    let mut i = start;
    let digits = |mut i: usize| {
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        i
    };
    i = digits(i);
    if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
        i = digits(i + 1);
    } else if i < b.len() && b[i] == b'.' && !(i + 1 < b.len() && b[i + 1].is_ascii_alphabetic()) {
        // `12.` followed by a space or an operator: accept as `12.0`.
        i += 1;
    }
    let mut bad = false;
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            i = digits(j);
        } else {
            bad = true;
            i = j;
        }
    }
    // Anything name-like or another `.digit` glued on makes the literal malformed.
    while i < b.len()
        && (b[i].is_ascii_alphanumeric()
            || b[i] == b'_'
            || (b[i] == b'.' && i + 1 < b.len() && b[i + 1].is_ascii_digit()))
    {
        bad = true;
        i += 1;
    }
    let text = &src[start..i];
    if !bad && let Ok(v) = text.parse::<f64>() {
        return (Tok::Num(v), i, None);
    }
    let err = Diagnostic::new(format!("malformed number `{text}`"), Span::new(start, i))
        .label("not a number")
        .help(
            "numbers look like `12`, `0.105` or `1e-3`; put a space between a number and its unit",
        );
    (Tok::Num(0.0), i, Some(err))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn toks(s: &str) -> Vec<Tok> {
        lex(s).0.into_iter().map(|t| t.tok).collect()
    }

    #[test]
    fn numbers_and_names() {
        assert_eq!(
            toks("a.b 1e-3 0.105"),
            vec![
                Tok::Ident("a".into()),
                Tok::Dot,
                Tok::Ident("b".into()),
                Tok::Num(1e-3),
                Tok::Num(0.105),
                Tok::Newline,
                Tok::Eof
            ]
        );
    }

    #[test]
    fn comparisons() {
        let (t, e) = lex("a<b <= c>d>=e");
        assert!(e.is_empty());
        let kinds: Vec<&Tok> = t.iter().map(|t| &t.tok).collect();
        assert_eq!(kinds[1], &Tok::Lt);
        assert_eq!((kinds[3], t[3].span), (&Tok::Le, Span::new(4, 6)));
        assert_eq!(kinds[5], &Tok::Gt);
        assert_eq!((kinds[7], t[7].span), (&Tok::Ge, Span::new(10, 12)));
    }

    #[test]
    fn bad_number_and_string() {
        let (_, e) = lex("x = 1.2.3\ny = \"abc\n");
        assert_eq!(e.len(), 2);
        assert!(e[0].message.contains("malformed number"));
        assert!(e[1].message.contains("unterminated"));
    }
}
