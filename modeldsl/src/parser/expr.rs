//! Expressions and the small pieces statements are built from: points, axes, vectors,
//! quantities with units. Precedence, loosest first: `+ -`, `* /`, unary `-`, `^` (right
//! associative), then numbers, names, calls, `pos(..).x in F` terms and parentheses.
//! Comparisons (`<`, `<=`, `>`, `>=`) are no operators of their own: one comparison is the
//! first argument of the conditional `if(l OP r, a, b)`, and nowhere else.

use super::{PResult, Parser};
use crate::ast::*;
use crate::diag::{Diagnostic, Span};
use crate::func::Cmp;
use crate::lexer::Tok;

/// Expressions nested deeper than this (parentheses, calls, signs, powers inside one
/// another) are rejected: it keeps the parser far from the stack limit.
const MAX_DEPTH: usize = 256;

/// Expressions whose tree is deeper than this (a long chain such as a sum of this many
/// terms, or nesting and chains together) are rejected: it keeps every later recursive
/// pass over the tree far from the stack limit. A length, not a nesting.
const MAX_TREE_DEPTH: usize = 1024;

/// Names of the kinematic functions usable in expressions.
impl Parser<'_> {
    /// A point: `body`, `body.cm`, `body.NAME` or `N`.
    pub(super) fn point(&mut self) -> PResult<PointAst> {
        let body = self.ident().map_err(|_| {
            self.expected("a point")
                .help("a point is `body`, `body.cm`, `body.NAME` or `N`")
        })?;
        let mut span = body.span;
        let point = if matches!(self.peek().tok, Tok::Dot) {
            self.bump();
            let p = self.ident()?;
            span = span.to(p.span);
            Some(p)
        } else {
            None
        };
        Ok(PointAst { body, point, span })
    }

    /// An axis: `x`, `-y`, … or a vector.
    pub(super) fn axis(&mut self) -> PResult<Axis> {
        let start = self.peek().span;
        let negative = matches!(self.peek().tok, Tok::Minus);
        let k = if negative { 1 } else { 0 };
        if let Tok::Ident(s) = &self.peek_at(k).tok {
            let index = match s.as_str() {
                "x" => Some(0),
                "y" => Some(1),
                "z" => Some(2),
                _ => None,
            };
            if let Some(index) = index {
                let end = self.peek_at(k).span;
                self.pos += k + 1;
                return Ok(Axis::Named {
                    index,
                    negative,
                    span: start.to(end),
                });
            }
        }
        if matches!(self.peek().tok, Tok::LParen) {
            return Ok(Axis::Vector(Box::new(self.vector()?)));
        }
        Err(self
            .expected("an axis")
            .help("an axis is `x`, `y`, `z`, `-x`, `-y`, `-z` or a vector `(a, b, c)`"))
    }

    /// A vector `(x, y, z)` of three expressions.
    pub(super) fn vector(&mut self) -> PResult<VecAst> {
        let open = self.expect(Tok::LParen, "a vector `(x, y, z)`")?;
        let a = self.expr()?;
        self.expect(Tok::Comma, "`,`")?;
        let b = self.expr()?;
        self.expect(Tok::Comma, "`,`")?;
        let c = self.expr()?;
        let close = self.expect(Tok::RParen, "`)`")?;
        Ok(VecAst {
            comps: [a, b, c],
            span: open.to(close),
        })
    }

    /// An expression followed by an optional unit such as `mm`, `N*m/rad` or `kg*m^2`
    /// (a keyword that may follow a quantity, `along`, `free` or `axle`, is not a unit).
    pub(super) fn quantity(&mut self) -> PResult<Quantity> {
        let expr = self.expr()?;
        let unit = match &self.peek().tok {
            Tok::Ident(s) if !matches!(s.as_str(), "along" | "free" | "axle") => Some(self.unit()?),
            _ => None,
        };
        Ok(Quantity { expr, unit })
    }

    /// A unit such as `N*m/rad` or `kg*m^2`, as its text and span.
    fn unit(&mut self) -> PResult<(String, Span)> {
        let first = self.ident()?;
        let mut text = first.name.clone();
        let mut span = first.span;
        loop {
            if matches!(self.peek().tok, Tok::Caret) {
                self.bump();
                text.push('^');
                if matches!(self.peek().tok, Tok::Minus) {
                    self.bump();
                    text.push('-');
                }
                match self.peek().tok {
                    Tok::Num(v) => {
                        span = span.to(self.bump().span);
                        text.push_str(&format!("{v}"));
                    }
                    _ => return Err(self.expected("an integer power")),
                }
            } else if matches!(self.peek().tok, Tok::Star | Tok::Slash) {
                let op = if matches!(self.bump().tok, Tok::Star) {
                    '*'
                } else {
                    '/'
                };
                text.push(op);
                let n = self.ident().map_err(|_| self.expected("a unit name"))?;
                span = span.to(n.span);
                text.push_str(&n.name);
            } else {
                break;
            }
        }
        Ok((text, span))
    }

    /// An expression.
    pub(super) fn expr(&mut self) -> PResult<Expr> {
        self.sum(0).map(|(e, _)| e)
    }

    /// The error for an expression nested more than `MAX_DEPTH` levels.
    fn too_deep(&self, span: Span) -> Diagnostic {
        Diagnostic::new("expression nested too deeply", span)
            .label(format!("more than {MAX_DEPTH} levels"))
            .help("split the expression into derived parameters")
    }

    /// The error for a chain of operations deeper than `MAX_TREE_DEPTH`.
    fn too_long(&self, span: Span) -> Diagnostic {
        Diagnostic::new("expression too long", span)
            .label(format!(
                "more than {MAX_TREE_DEPTH} operations in one chain"
            ))
            .help("split the expression into derived parameters")
    }

    /// `l op r`, with the depth of its tree (refused beyond `MAX_TREE_DEPTH`).
    fn bin(&self, op: BinOp, l: (Expr, usize), r: (Expr, usize)) -> PResult<(Expr, usize)> {
        let span = l.0.span.to(r.0.span);
        let d = l.1.max(r.1) + 1;
        if d > MAX_TREE_DEPTH {
            return Err(self.too_long(span));
        }
        Ok((
            Expr {
                kind: ExprKind::Bin(op, Box::new(l.0), Box::new(r.0)),
                span,
            },
            d,
        ))
    }

    /// A sum, which a comparison may not follow (comparisons are parsed only as the
    /// first argument of `if`, by [`Parser::conditional`]).
    fn sum(&mut self, depth: usize) -> PResult<(Expr, usize)> {
        let e = self.terms(depth)?;
        match self.comparison() {
            Some(_) => Err(Diagnostic::new("comparison outside `if`", self.peek().span)
                .label("a comparison is only allowed as the first argument of `if`")
                .help("write `if(a < b, x, y)` for `x` where `a < b` holds, else `y`")),
            None => Ok(e),
        }
    }

    /// The comparison operator at the cursor, if any.
    fn comparison(&self) -> Option<Cmp> {
        Some(match self.peek().tok {
            Tok::Lt => Cmp::Lt,
            Tok::Le => Cmp::Le,
            Tok::Gt => Cmp::Gt,
            Tok::Ge => Cmp::Ge,
            _ => return None,
        })
    }

    /// Terms joined by `+` and `-`.
    fn terms(&mut self, depth: usize) -> PResult<(Expr, usize)> {
        let mut lhs = self.product(depth)?;
        loop {
            let op = match self.peek().tok {
                Tok::Plus => BinOp::Add,
                Tok::Minus => BinOp::Sub,
                _ => return Ok(lhs),
            };
            self.bump();
            let rhs = self.product(depth)?;
            lhs = self.bin(op, lhs, rhs)?;
        }
    }

    /// Factors joined by `*` and `/`.
    fn product(&mut self, depth: usize) -> PResult<(Expr, usize)> {
        let mut lhs = self.unary(depth)?;
        loop {
            let op = match self.peek().tok {
                Tok::Star => BinOp::Mul,
                Tok::Slash => BinOp::Div,
                _ => return Ok(lhs),
            };
            self.bump();
            let rhs = self.unary(depth)?;
            lhs = self.bin(op, lhs, rhs)?;
        }
    }

    /// A signed factor: `-x`, `+x` (any number of signs), or a power.
    fn unary(&mut self, depth: usize) -> PResult<(Expr, usize)> {
        if depth > MAX_DEPTH {
            return Err(self.too_deep(self.peek().span));
        }
        match self.peek().tok {
            Tok::Minus => {
                let s = self.bump().span;
                let (e, d) = self.unary(depth + 1)?;
                let span = s.to(e.span);
                Ok((
                    Expr {
                        kind: ExprKind::Neg(Box::new(e)),
                        span,
                    },
                    d + 1,
                ))
            }
            Tok::Plus => {
                self.bump();
                self.unary(depth + 1)
            }
            _ => self.power(depth),
        }
    }

    /// A primary raised to a power with `^` (right-associative).
    fn power(&mut self, depth: usize) -> PResult<(Expr, usize)> {
        let base = self.primary(depth)?;
        if matches!(self.peek().tok, Tok::Caret) {
            self.bump();
            let exp = self.unary(depth + 1)?;
            return self.bin(BinOp::Pow, base, exp);
        }
        Ok(base)
    }

    /// A number, a name, a call, a kinematic term or a parenthesized expression.
    fn primary(&mut self, depth: usize) -> PResult<(Expr, usize)> {
        let t = self.peek();
        match &t.tok {
            Tok::Num(v) => {
                self.bump();
                Ok((
                    Expr {
                        kind: ExprKind::Num(*v),
                        span: t.span,
                    },
                    1,
                ))
            }
            Tok::LParen => {
                self.bump();
                let (e, d) = self.sum(depth + 1)?;
                self.expect(Tok::RParen, "`)`")?;
                Ok((e, d))
            }
            Tok::Ident(name) => {
                let id = Ident {
                    name: name.clone(),
                    span: t.span,
                };
                self.bump();
                if !matches!(self.peek().tok, Tok::LParen) {
                    return Ok((
                        Expr {
                            kind: ExprKind::Name(id.name),
                            span: id.span,
                        },
                        1,
                    ));
                }
                if crate::ir::Quantity::from_keyword(&id.name).is_some() {
                    return self.kinematic(id);
                }
                if id.name == "if" {
                    return self.conditional(id, depth);
                }
                self.bump();
                let mut args = Vec::new();
                let mut d = 1;
                if !matches!(self.peek().tok, Tok::RParen) {
                    loop {
                        let (a, ad) = self.sum(depth + 1)?;
                        d = d.max(ad + 1);
                        args.push(a);
                        if !self.eat(&Tok::Comma) {
                            break;
                        }
                    }
                }
                let close = self.expect(Tok::RParen, "`,` or `)`")?;
                Ok((
                    Expr {
                        kind: ExprKind::Call(id.clone(), args),
                        span: id.span.to(close),
                    },
                    d,
                ))
            }
            _ => Err(self.expected("an expression")),
        }
    }

    /// `(l OP r, then, otherwise)` after `if`.
    fn conditional(&mut self, name: Ident, depth: usize) -> PResult<(Expr, usize)> {
        let arity = |span: Span| {
            Diagnostic::new("`if` takes 3 arguments", span)
                .label("wrong number of arguments")
                .help("write `if(a < b, x, y)`: a comparison, then two values")
        };
        self.expect(Tok::LParen, "`(`")?;
        let (lhs, dl) = self.terms(depth + 1)?;
        let Some(cmp) = self.comparison() else {
            return Err(Diagnostic::new(
                "the first argument of `if` must be a comparison",
                lhs.span,
            )
            .label("not a comparison")
            .help("compare two values with `<`, `<=`, `>` or `>=`, e.g. `if(a < b, x, y)`"));
        };
        self.bump();
        let (rhs, dr) = self.terms(depth + 1)?;
        if self.comparison().is_some() {
            return Err(
                Diagnostic::new("comparisons cannot be chained", self.peek().span)
                    .label("a second comparison")
                    .help("nest conditionals instead: `if(a < b, if(b < c, x, y), y)`"),
            );
        }
        self.expect(Tok::Comma, "`,`")?;
        let (then, dt) = self.sum(depth + 1)?;
        if !self.eat(&Tok::Comma) {
            return Err(arity(name.span.to(self.peek().span)));
        }
        let (otherwise, doth) = self.sum(depth + 1)?;
        if matches!(self.peek().tok, Tok::Comma) {
            return Err(arity(name.span.to(self.peek().span)));
        }
        let close = self.expect(Tok::RParen, "`)`")?;
        let d = dl.max(dr).max(dt).max(doth) + 1;
        if d > MAX_TREE_DEPTH {
            return Err(self.too_long(name.span.to(close)));
        }
        let cond = IfAst {
            cmp,
            lhs,
            rhs,
            then,
            otherwise,
        };
        Ok((
            Expr {
                kind: ExprKind::If(Box::new(cond)),
                span: name.span.to(close),
            },
            d,
        ))
    }

    /// `pos(P).x [in FRAME]` after the function name.
    fn kinematic(&mut self, func: Ident) -> PResult<(Expr, usize)> {
        self.expect(Tok::LParen, "`(`")?;
        let arg = self.point()?;
        self.expect(Tok::RParen, "`)`")?;
        if !matches!(self.peek().tok, Tok::Dot) {
            return Err(self.expected("`.x`, `.y` or `.z`").help(format!(
                "`{}(..)` is a vector: pick a component, e.g. `{}(..).x`",
                func.name, func.name
            )));
        }
        self.bump();
        let component = self.ident().map_err(|_| self.expected("`x`, `y` or `z`"))?;
        let mut end = component.span;
        let frame = if self.eat_kw("in").is_some() {
            let f = self.ident()?;
            end = f.span;
            Some(f)
        } else {
            None
        };
        let span = func.span.to(end);
        Ok((
            Expr {
                kind: ExprKind::Kin {
                    func,
                    arg,
                    component,
                    frame,
                },
                span,
            },
            1,
        ))
    }
}
