//! Body blocks: `body NAME { properties }`, each property on its own line, with the
//! joint, `inertia` and name-list clauses they contain.

use super::help::with_syntax;
use super::{PROPERTIES, PResult, Parser, STATEMENTS};
use crate::ast::*;
use crate::diag::{Diagnostic, Span};
use crate::lexer::Tok;

impl Parser<'_> {
    /// A body block `NAME { properties }` after `body`; a bad property is reported and its
    /// line skipped.
    pub(super) fn body(&mut self) -> PResult<BodyAst> {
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
            self.expected("a joint kind").help(
                "joint kinds: revolute, prismatic, feather, flap, lag, free, free quaternion, spherical, fixed",
            )
        })?;
        let kind = match k.name.as_str() {
            "revolute" => JointKindAst::Revolute(self.axis()?),
            "prismatic" => JointKindAst::Prismatic(self.axis()?),
            "feather" => JointKindAst::Feather,
            "flap" => JointKindAst::Flap,
            "lag" => JointKindAst::Lag,
            "free" if matches!(&self.peek().tok, Tok::Ident(w) if w == "quaternion") => {
                self.bump();
                JointKindAst::FreeQuaternion
            }
            "free" => JointKindAst::Free,
            "spherical" => JointKindAst::Spherical,
            "fixed" => JointKindAst::Fixed,
            other => {
                return Err(
                    Diagnostic::new(format!("unknown joint kind `{other}`"), k.span)
                        .label("not a joint kind")
                        .help("joint kinds: revolute, prismatic, feather, flap, lag, free, free quaternion, spherical, fixed"),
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
}
