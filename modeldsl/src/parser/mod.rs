//! The parser: tokens to the syntax tree, by hand-written recursive descent.
//!
//! A syntax error abandons only the statement (or body property line) it is in: the parser
//! skips to the next line and carries on, so one run reports every broken line.

use crate::ast::*;
use crate::diag::{Diagnostic, Span};
use crate::lexer::{Tok, Token};

mod body;
mod expr;
mod help;

use help::{GENERIC_HELP, with_syntax};

/// Statement keywords, for the help of "unknown statement".
const STATEMENTS: &str = "model, gravity, param, input, signal, body, constraint, rolling, speed, init, force, moment, output";
/// Body property keywords, for the help of "unknown body property".
const PROPERTIES: &str =
    "parent, at, orient, joint, mass, cm, inertia, spring, damper, point, speed, init";

type PResult<T> = Result<T, Diagnostic>;

/// Parses a token stream (ending in [`Tok::Eof`]) into a file, collecting syntax errors.
pub fn parse(tokens: &[Token]) -> (File, Vec<Diagnostic>) {
    let mut p = Parser {
        toks: tokens,
        pos: 0,
        errs: Vec::new(),
    };
    let mut file = File::default();
    loop {
        p.skip_newlines();
        if p.at_eof() {
            break;
        }
        match p.statement() {
            Ok(s) => file.stmts.push(s),
            Err(e) => {
                p.errs.push(e);
                p.recover_statement();
            }
        }
    }
    (file, p.errs)
}

/// The state of one parse: the tokens, the position, the problems found so far.
struct Parser<'a> {
    toks: &'a [Token],
    pos: usize,
    errs: Vec<Diagnostic>,
}

impl<'a> Parser<'a> {
    /// The current token (the last, `Eof`, past the end).
    fn peek(&self) -> &'a Token {
        &self.toks[self.pos.min(self.toks.len() - 1)]
    }

    /// The token `k` places after the current one.
    fn peek_at(&self, k: usize) -> &'a Token {
        &self.toks[(self.pos + k).min(self.toks.len() - 1)]
    }

    /// Takes the current token (never moving past `Eof`).
    fn bump(&mut self) -> &'a Token {
        let t = self.peek();
        if !matches!(t.tok, Tok::Eof) {
            self.pos += 1;
        }
        t
    }

    /// Whether the whole file has been read.
    fn at_eof(&self) -> bool {
        matches!(self.peek().tok, Tok::Eof)
    }

    /// Skips blank lines.
    fn skip_newlines(&mut self) {
        while matches!(self.peek().tok, Tok::Newline) {
            self.bump();
        }
    }

    /// Skips to just after the end of the current line, at top level (a stray `}` is
    /// skipped too).
    fn recover_statement(&mut self) {
        while !self.at_eof() {
            if matches!(self.bump().tok, Tok::Newline) {
                return;
            }
        }
    }

    /// Skips to just after the end of the current line (or to `}` / EOF).
    fn recover_line(&mut self) {
        loop {
            match self.peek().tok {
                Tok::Newline => {
                    self.bump();
                    return;
                }
                Tok::Eof | Tok::RBrace => return,
                _ => {
                    self.bump();
                }
            }
        }
    }

    /// The error "expected `what`, found …" at the current token.
    fn expected(&self, what: &str) -> Diagnostic {
        let t = self.peek();
        Diagnostic::new(
            format!("expected {what}, found {}", t.tok.describe()),
            t.span,
        )
        .label(format!("expected {what}"))
        .help(self.help_for(what))
    }

    /// The help line of an "expected `what`" error.
    fn help_for(&self, what: &str) -> String {
        match what {
            "a vector `(x, y, z)`" => "write a vector as three comma-separated expressions in parentheses, e.g. `(0, 0, h)`".into(),
            "an expression" => "an expression is built from numbers, names, `+ - * / ^`, parentheses and function calls".into(),
            "a name" => "names are letters, digits and `_`, starting with a letter or `_`".into(),
            _ => GENERIC_HELP.into(),
        }
    }

    /// Takes the current token if it is `tok`.
    fn eat(&mut self, tok: &Tok) -> bool {
        if &self.peek().tok == tok {
            self.bump();
            true
        } else {
            false
        }
    }

    /// Takes the current token, which must be `tok` (described as `what` otherwise).
    fn expect(&mut self, tok: Tok, what: &str) -> PResult<Span> {
        if self.peek().tok == tok {
            Ok(self.bump().span)
        } else {
            Err(self.expected(what))
        }
    }

    /// Whether the current token is the keyword `kw`.
    fn is_kw(&self, kw: &str) -> bool {
        matches!(&self.peek().tok, Tok::Ident(s) if s == kw)
    }

    /// Takes the keyword `kw` if it is the current token.
    fn eat_kw(&mut self, kw: &str) -> Option<Span> {
        if self.is_kw(kw) {
            Some(self.bump().span)
        } else {
            None
        }
    }

    /// Takes the keyword `kw`, which must be the current token.
    fn expect_kw(&mut self, kw: &str) -> PResult<Span> {
        self.eat_kw(kw)
            .ok_or_else(|| self.expected(&format!("`{kw}`")))
    }

    /// A name.
    fn ident(&mut self) -> PResult<Ident> {
        match &self.peek().tok {
            Tok::Ident(s) => {
                let span = self.bump().span;
                Ok(Ident {
                    name: s.clone(),
                    span,
                })
            }
            _ => Err(self.expected("a name")),
        }
    }

    /// A string literal, if one is next.
    fn string_opt(&mut self) -> Option<String> {
        if let Tok::Str(s) = &self.peek().tok {
            self.bump();
            Some(s.clone())
        } else {
            None
        }
    }

    /// Requires the end of a statement: a line break, `;` or the end of the file.
    fn end_of_statement(&mut self) -> PResult<()> {
        match self.peek().tok {
            Tok::Newline => {
                self.bump();
                Ok(())
            }
            Tok::Eof => Ok(()),
            _ => Err(self.expected("the end of the line")),
        }
    }

    /// One top-level statement; an error carries the syntax of its keyword's statement.
    fn statement(&mut self) -> PResult<Stmt> {
        let kw = match &self.peek().tok {
            Tok::Ident(s) => s.clone(),
            _ => String::new(),
        };
        self.statement_inner().map_err(|d| with_syntax(d, &kw))
    }

    /// One top-level statement, by its keyword.
    fn statement_inner(&mut self) -> PResult<Stmt> {
        let kw = self.ident().map_err(|_| {
            let t = self.peek();
            Diagnostic::new(
                format!("expected a statement, found {}", t.tok.describe()),
                t.span,
            )
            .label("expected a statement keyword")
            .help(format!("a statement starts with one of: {STATEMENTS}"))
        })?;
        let stmt = match kw.name.as_str() {
            "model" => {
                let name = self.ident()?;
                let title = self.string_opt();
                Stmt::Model(name, title)
            }
            "gravity" => {
                if let Some(s) = self.eat_kw("off") {
                    Stmt::GravityOff(kw.span.to(s))
                } else {
                    let g = self.quantity()?;
                    self.expect_kw("along")?;
                    let axis = self.axis()?;
                    Stmt::Gravity(g, axis, kw.span)
                }
            }
            "param" | "input" => {
                let name = self.ident()?;
                self.expect(Tok::Eq, "`=`")?;
                let q = self.quantity()?;
                let doc = self.string_opt();
                if kw.name == "param" {
                    Stmt::Param(name, q, doc)
                } else {
                    Stmt::Input(name, q, doc)
                }
            }
            "signal" => Stmt::Signal(self.ident()?, self.string_opt()),
            "body" => return self.body().map(Stmt::Body),
            "constraint" => {
                // `constraint speed = …` constrains a coordinate named `speed`.
                let speed_form = matches!(&self.peek().tok, Tok::Ident(w) if w == "speed")
                    && !matches!(self.peek_at(1).tok, Tok::Eq);
                let explicit = matches!(self.peek().tok, Tok::Ident(_))
                    && matches!(self.peek_at(1).tok, Tok::Eq);
                if speed_form {
                    self.bump();
                    Stmt::SpeedConstraint(Box::new(self.implicit_constraint()?))
                } else if !explicit {
                    Stmt::ConfigurationConstraint(Box::new(self.implicit_constraint()?))
                } else {
                    let name = self.ident()?;
                    self.expect(Tok::Eq, "`=`")?;
                    Stmt::Constraint(name, self.expr()?)
                }
            }
            "rolling" => Stmt::Rolling(Box::new(self.rolling(kw.span)?)),
            "speed" => {
                let name = self.ident()?;
                self.expect(Tok::Eq, "`=`")?;
                Stmt::SpeedDefinition(name, self.expr()?)
            }
            "init" => Stmt::Init(self.init()?),
            "force" => Stmt::Force(Box::new(self.force()?)),
            "moment" => Stmt::Force(Box::new(self.moment()?)),
            "output" => {
                let name = self.ident()?;
                self.expect(Tok::Eq, "`=`")?;
                Stmt::Output(name, self.expr()?)
            }
            other => {
                let mut d = Diagnostic::new(format!("unknown statement `{other}`"), kw.span)
                    .label("not a statement keyword")
                    .help(format!("a statement starts with one of: {STATEMENTS}"));
                if PROPERTIES.split(", ").any(|p| p == other) {
                    d = d.help(format!(
                        "`{other}` is a body property: write it inside a `body NAME {{ ... }}` block"
                    ));
                }
                return Err(d);
            }
        };
        self.end_of_statement()?;
        Ok(stmt)
    }

    /// `LHS = RHS [dependent NAME]` after `constraint` (and `speed`).
    fn implicit_constraint(&mut self) -> PResult<ImplicitConstraintAst> {
        let lhs = self.expr()?;
        self.expect(Tok::Eq, "`=`")?;
        let rhs = self.expr()?;
        let dependent = if self.eat_kw("dependent").is_some() {
            Some(self.ident()?)
        } else {
            None
        };
        Ok(ImplicitConstraintAst {
            span: lhs.span.to(rhs.span),
            lhs,
            rhs,
            dependent,
        })
    }

    /// `WHEEL radius R axle AXIS dependent U1, U2 [height Q]` after `rolling`.
    fn rolling(&mut self, start: Span) -> PResult<RollingAst> {
        let wheel = self.ident()?;
        self.expect_kw("radius")?;
        let radius = self.quantity()?;
        self.expect_kw("axle")?;
        let axle = self.axis()?;
        self.expect_kw("dependent")?;
        let first = self.ident()?;
        self.expect(Tok::Comma, "`,`")?;
        let second = self.ident()?;
        let height = if self.eat_kw("height").is_some() {
            Some(self.ident()?)
        } else {
            None
        };
        let end = height.as_ref().map_or(second.span, |h| h.span);
        Ok(RollingAst {
            wheel,
            radius,
            axle,
            dependent: [first, second],
            height,
            span: start.to(end),
        })
    }

    /// `NAME = VALUE` after `init`.
    fn init(&mut self) -> PResult<InitAst> {
        let name = self.ident()?;
        self.expect(Tok::Eq, "`=`")?;
        let value = self.quantity()?;
        Ok(InitAst { name, value })
    }

    /// A `force` line: a line force `between` two points, or a point force.
    fn force(&mut self) -> PResult<ForceAst> {
        let name = self.ident()?;
        if self.eat_kw("between").is_some() {
            let a = self.point()?;
            let b = self.point()?;
            let (mut k, mut c, mut length) = (None, None, None);
            loop {
                let slot = if self.is_kw("spring") {
                    &mut k
                } else if self.is_kw("damper") {
                    &mut c
                } else if self.is_kw("length") {
                    &mut length
                } else {
                    break;
                };
                let t = self.bump();
                if slot.is_some() {
                    return Err(Diagnostic::new(
                        format!("{} given twice in one force", t.tok.describe()),
                        t.span,
                    )
                    .label("second time")
                    .help("give each of spring, damper, length at most once"));
                }
                *slot = Some(self.expr()?);
            }
            Ok(ForceAst {
                name,
                kind: ForceAstKind::Line { a, b, k, c, length },
            })
        } else if self.eat_kw("on").is_some() {
            let at = self.point()?;
            let (vector, frame, react) = self.vector_tail()?;
            Ok(ForceAst {
                name,
                kind: ForceAstKind::Point {
                    at,
                    vector,
                    frame,
                    react,
                },
            })
        } else {
            Err(self.expected("`between` or `on`").help(
                "write `force NAME between P1 P2 ...` or `force NAME on P vector (..) in FRAME`",
            ))
        }
    }

    /// A `moment NAME on BODY` line.
    fn moment(&mut self) -> PResult<ForceAst> {
        let name = self.ident()?;
        self.expect_kw("on")?;
        let on = self.ident()?;
        let (vector, frame, react) = self.vector_tail()?;
        Ok(ForceAst {
            name,
            kind: ForceAstKind::Moment {
                on,
                vector,
                frame,
                react,
            },
        })
    }

    /// `vector (..) [in FRAME] [react BODY]`
    fn vector_tail(&mut self) -> PResult<(VecAst, Option<Ident>, Option<Ident>)> {
        self.expect_kw("vector")?;
        let v = self.vector()?;
        let frame = if self.eat_kw("in").is_some() {
            Some(self.ident()?)
        } else {
            None
        };
        let react = if self.eat_kw("react").is_some() {
            Some(self.ident()?)
        } else {
            None
        };
        Ok((v, frame, react))
    }
}
