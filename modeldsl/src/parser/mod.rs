//! The parser: tokens to the syntax tree, by hand-written recursive descent.
//!
//! A syntax error abandons only the statement (or body property line) it is in: the parser
//! skips to the next line and carries on, so one run reports every broken line.

use crate::ast::*;
use crate::diag::{Diagnostic, Span};
use crate::lexer::{Tok, Token};

mod expr;
mod help;

use help::{GENERIC_HELP, with_syntax};

/// Statement keywords, for the help of "unknown statement".
const STATEMENTS: &str =
    "model, gravity, param, input, signal, body, constraint, init, force, moment, output";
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

    /// `NAME = VALUE` after `init`.
    fn init(&mut self) -> PResult<InitAst> {
        let name = self.ident()?;
        self.expect(Tok::Eq, "`=`")?;
        let value = self.quantity()?;
        Ok(InitAst { name, value })
    }

    /// A body block `NAME { properties }` after `body`; a bad property is reported and its
    /// line skipped.
    fn body(&mut self) -> PResult<BodyAst> {
        let name = self.ident()?;
        self.expect(Tok::LBrace, "`{`")?;
        let mut props = Vec::new();
        loop {
            self.skip_newlines();
            match self.peek().tok {
                Tok::RBrace => {
                    let span = self.bump().span;
                    self.end_of_statement()?;
                    return Ok(BodyAst { name, props, span });
                }
                Tok::Eof => {
                    let t = self.peek();
                    return Err(Diagnostic::new(
                        format!("unclosed body block `{}`", name.name),
                        t.span,
                    )
                    .label("the file ends here")
                    .secondary(name.span, "this block is never closed")
                    .help("close the block with `}`"));
                }
                _ => {}
            }
            match self.property() {
                Ok(p) => props.push(p),
                Err(e) => {
                    self.errs.push(e);
                    self.recover_line();
                }
            }
        }
    }

    /// One body property; an error carries the syntax of its keyword's property.
    fn property(&mut self) -> PResult<BodyPropAt> {
        let kw = match &self.peek().tok {
            Tok::Ident(s) => s.clone(),
            _ => String::new(),
        };
        self.property_inner().map_err(|d| with_syntax(d, &kw))
    }

    /// One body property, by its keyword.
    fn property_inner(&mut self) -> PResult<BodyPropAt> {
        let kw = self.ident().map_err(|_| {
            let t = self.peek();
            Diagnostic::new(
                format!("expected a body property, found {}", t.tok.describe()),
                t.span,
            )
            .label("expected a property name")
            .help(format!("a body property is one of: {PROPERTIES}"))
        })?;
        let prop = match kw.name.as_str() {
            "parent" => BodyProp::Parent(self.ident()?),
            "at" => BodyProp::At(self.vector()?),
            "orient" => {
                let axis = self.axis()?;
                BodyProp::Orient(axis, self.quantity()?)
            }
            "joint" => BodyProp::Joint(self.joint(kw.span)?),
            "mass" => BodyProp::Mass(self.quantity()?),
            "cm" => BodyProp::Cm(self.vector()?),
            "inertia" => BodyProp::Inertia(self.inertia()?),
            "spring" => {
                let k = self.quantity()?;
                let free = if self.eat_kw("free").is_some() {
                    Some(self.quantity()?)
                } else {
                    None
                };
                BodyProp::Spring(k, free)
            }
            "damper" => BodyProp::Damper(self.quantity()?),
            "point" => {
                let n = self.ident()?;
                BodyProp::Point(n, self.vector()?)
            }
            "speed" => BodyProp::Speed(self.ident()?),
            "init" => BodyProp::Init(self.init()?),
            other => {
                let mut d = Diagnostic::new(format!("unknown body property `{other}`"), kw.span)
                    .label("not a body property")
                    .help(format!("a body property is one of: {PROPERTIES}"));
                if STATEMENTS.split(", ").any(|p| p == other) {
                    d = d.help(format!(
                        "`{other}` is a statement: write it outside the body block (is a `}}` missing above?)"
                    ));
                }
                return Err(d);
            }
        };
        match self.peek().tok {
            Tok::Newline => {
                self.bump();
            }
            Tok::RBrace | Tok::Eof => {}
            _ => return Err(self.expected("the end of the line")),
        }
        Ok(BodyPropAt {
            prop,
            key_span: kw.span,
        })
    }

    /// A `joint` line's kind and clauses; `start` is the keyword.
    fn joint(&mut self, start: Span) -> PResult<JointAst> {
        let k = self.ident().map_err(|_| {
            self.expected("a joint kind")
                .help("joint kinds: revolute, prismatic, feather, flap, lag, free, fixed")
        })?;
        let kind = match k.name.as_str() {
            "revolute" => JointKindAst::Revolute(self.axis()?),
            "prismatic" => JointKindAst::Prismatic(self.axis()?),
            "feather" => JointKindAst::Feather,
            "flap" => JointKindAst::Flap,
            "lag" => JointKindAst::Lag,
            "free" => JointKindAst::Free,
            "fixed" => JointKindAst::Fixed,
            other => {
                return Err(
                    Diagnostic::new(format!("unknown joint kind `{other}`"), k.span)
                        .label("not a joint kind")
                        .help("joint kinds: revolute, prismatic, feather, flap, lag, free, fixed"),
                );
            }
        };
        let mut j = JointAst {
            kind,
            kind_span: k.span,
            coord: None,
            speed: None,
            coords: None,
            speeds: None,
            driven: None,
            span: start,
        };
        while let Tok::Ident(word) = &self.peek().tok {
            let wspan = self.peek().span;
            let dup = |what: &str| {
                Diagnostic::new(format!("`{what}` given twice in one joint"), wspan)
                    .label("second time")
                    .help(format!("give `{what}` once"))
            };
            match word.as_str() {
                "coord" => {
                    self.bump();
                    if j.coord.is_some() {
                        return Err(dup("coord"));
                    }
                    j.coord = Some(self.ident()?);
                }
                "speed" => {
                    self.bump();
                    if j.speed.is_some() {
                        return Err(dup("speed"));
                    }
                    j.speed = Some(self.ident()?);
                }
                "coords" => {
                    self.bump();
                    if j.coords.is_some() {
                        return Err(dup("coords"));
                    }
                    j.coords = Some(self.name_list()?);
                }
                "speeds" => {
                    self.bump();
                    if j.speeds.is_some() {
                        return Err(dup("speeds"));
                    }
                    j.speeds = Some(self.name_list()?);
                }
                "driven" => {
                    self.bump();
                    if j.driven.is_some() {
                        return Err(dup("driven"));
                    }
                    j.driven = Some(self.expr()?);
                }
                other => {
                    return Err(Diagnostic::new(
                        format!("unknown joint clause `{other}`"),
                        wspan,
                    )
                    .label("not a joint clause")
                    .help("after the joint kind come: coord NAME, speed NAME, driven EXPR, or for `free`: coords (..), speeds (..)"));
                }
            }
        }
        j.span = start.to(self.toks[self.pos.saturating_sub(1)].span);
        Ok(j)
    }

    /// A list of names `(a, b, …)`, with its span.
    fn name_list(&mut self) -> PResult<(Vec<Ident>, Span)> {
        let open = self.expect(Tok::LParen, "`(`")?;
        let mut names = vec![self.ident()?];
        while self.eat(&Tok::Comma) {
            names.push(self.ident()?);
        }
        let close = self.expect(Tok::RParen, "`,` or `)`")?;
        Ok((names, open.to(close)))
    }

    /// An inertia: its diagonal `(A, B, C)` or the full matrix.
    fn inertia(&mut self) -> PResult<InertiaAst> {
        if matches!(self.peek().tok, Tok::LParen) {
            return Ok(InertiaAst::Diag(Box::new(self.vector()?)));
        }
        let open = self.peek().span;
        if !matches!(self.peek().tok, Tok::LBracket) {
            return Err(self.expected("`(Ixx, Iyy, Izz)` or a `[[..], [..], [..]]` matrix"));
        }
        self.bump();
        let mut rows: Vec<[Expr; 3]> = Vec::new();
        for r in 0..3 {
            self.skip_newlines();
            if r > 0 {
                self.expect(Tok::Comma, "`,`")?;
                self.skip_newlines();
            }
            self.expect(Tok::LBracket, "`[`")?;
            let a = self.expr()?;
            self.expect(Tok::Comma, "`,`")?;
            let b = self.expr()?;
            self.expect(Tok::Comma, "`,`")?;
            let c = self.expr()?;
            self.expect(Tok::RBracket, "`]`")?;
            rows.push([a, b, c]);
        }
        self.skip_newlines();
        let close = self.expect(Tok::RBracket, "`]`")?;
        let mut it = rows.into_iter();
        match (it.next(), it.next(), it.next()) {
            (Some(a), Some(b), Some(c)) => {
                Ok(InertiaAst::Full(Box::new([a, b, c]), open.to(close)))
            }
            _ => Err(Diagnostic::new(
                "inertia matrix needs three rows",
                open.to(close),
            )),
        }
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
