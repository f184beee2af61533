//! The printing engine's second input: a model file's own expression tree
//! (`modeldsl::Expr`, of numbers, `pi` and parameters), printed operation by operation in
//! the order the tree gives, so that the printed code computes what
//! `modeldsl::eval_expr` computes, bit for bit (no operand reordered, no number folded,
//! every power through `powf`). The FMU's calculated parameters are printed this way.

use std::f64::consts::PI;

use modeldsl::Expr;

use super::print::{Exp, Item, Style};
use crate::emit::EmitError;
use crate::sym::{Num, Sym};

/// A number as written: negative ones as the negation of their magnitude.
fn number<S: Style>(s: &S, v: f64) -> Item<S::Out> {
    if v < 0.0 {
        let mut i = s.neg(s.number(Num::Float(-v)));
        i.num = Some(Num::Float(v));
        i
    } else {
        s.number(Num::Float(v))
    }
}

/// The factors of a left-leaning chain of products, `((a * b) * c)` → `[a, b, c]`
/// (printed `a * b * c`, which Rust evaluates in the same order).
fn factors<'e>(e: &'e Expr, out: &mut Vec<&'e Expr>) {
    match e {
        Expr::Mul(a, b) => {
            factors(a, out);
            out.push(b);
        }
        e => out.push(e),
    }
}

/// Prints `e`, an expression of numbers, `pi` and parameters, in style `s`.
pub(crate) fn print_ir<S: Style>(e: &Expr, s: &S) -> Result<Item<S::Out>, EmitError> {
    let r = |x: &Expr| print_ir(x, s);
    Ok(match e {
        Expr::Num(v) => number(s, *v),
        Expr::Pi => number(s, PI),
        Expr::Param(i) => s.symbol(Sym::Param(*i as u32)),
        Expr::Neg(a) => s.neg(r(a)?),
        Expr::Add(a, b) => s.sum(r(a)?, vec![(false, r(b)?)]),
        Expr::Sub(a, b) => s.sum(r(a)?, vec![(true, r(b)?)]),
        Expr::Mul(..) => {
            let mut fs = Vec::new();
            factors(e, &mut fs);
            let items: Result<Vec<_>, _> = fs.into_iter().map(r).collect();
            s.product(items?)
        }
        Expr::Div(a, b) => s.div(r(a)?, r(b)?),
        Expr::Pow(a, b) => s.pow(r(a)?, Exp::Expr(r(b)?)),
        Expr::Call(f, args) => {
            if args.len() != f.arity() {
                return Err(EmitError::Arity {
                    function: f.name(),
                    args: args.len(),
                });
            }
            let items: Result<Vec<_>, _> = args.iter().map(r).collect();
            s.call(*f, items?)
        }
        Expr::Time | Expr::Input(_) | Expr::Coord(_) | Expr::Speed(_) | Expr::Kin { .. } => {
            return Err(EmitError::NotAParameterExpression);
        }
    })
}
