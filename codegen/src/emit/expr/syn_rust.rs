//! The Rust printer: `syn` expressions built directly. The generated module splices them
//! into its parsed items (no tokens written and parsed back, most of the emitter's time
//! for a large model); [`super::rust_tokens`] writes their tokens.
//!
//! Every expression is built as `syn` would parse its tokens: operators associate to the
//! left, and a unary minus in front of a product binds to its first factor (`-a * b` is
//! `(-a) * b`), so that `prettyplease` prints no parentheses the tokens do not have.

use super::ir::print_ir;
use super::print::{Exp, Item, Prec, Style, print};
use super::rust::SIGN_FN;
use crate::emit::EmitError;
use crate::sym::{Id, Num, Pool, Sym};
use modeldsl::{Cmp, Func};
use proc_macro2::{Ident, Literal, Span};
use syn::punctuated::Punctuated;
use syn::{BinOp, Expr, ExprBinary, ExprLit, ExprMethodCall, ExprParen, ExprUnary, UnOp};

struct SynRust<'a> {
    name: &'a dyn Fn(Sym) -> Expr,
}

/// A path expression of one identifier.
pub fn path(id: Ident) -> Expr {
    Expr::Path(syn::ExprPath {
        attrs: Vec::new(),
        qself: None,
        path: id.into(),
    })
}

fn span() -> Span {
    Span::call_site()
}

fn binary(left: Expr, op: BinOp, right: Expr) -> Expr {
    Expr::Binary(ExprBinary {
        attrs: Vec::new(),
        left: Box::new(left),
        op,
        right: Box::new(right),
    })
}

/// `-x` as parsed: in front of a product or quotient the minus takes the first factor.
fn negate(x: Expr) -> Expr {
    match x {
        Expr::Binary(mut b) if matches!(b.op, BinOp::Mul(_) | BinOp::Div(_)) => {
            let first = std::mem::replace(&mut *b.left, Expr::Verbatim(Default::default()));
            *b.left = negate(first);
            Expr::Binary(b)
        }
        x => Expr::Unary(ExprUnary {
            attrs: Vec::new(),
            op: UnOp::Neg(Default::default()),
            expr: Box::new(x),
        }),
    }
}

fn paren(x: Expr) -> Expr {
    Expr::Paren(ExprParen {
        attrs: Vec::new(),
        paren_token: Default::default(),
        expr: Box::new(x),
    })
}

/// An f64 literal with a decimal point or exponent (`suffix` adds `_f64`, needed when the
/// literal receives a method call).
fn lit(x: f64, suffix: bool) -> Expr {
    if !x.is_finite() {
        let name = if x.is_nan() {
            "NAN"
        } else if x > 0.0 {
            "INFINITY"
        } else {
            "NEG_INFINITY"
        };
        let mut p: syn::Path = Ident::new("f64", span()).into();
        p.segments.push(Ident::new(name, span()).into());
        return Expr::Path(syn::ExprPath {
            attrs: Vec::new(),
            qself: None,
            path: p,
        });
    }
    let mut s = format!("{:?}", x.abs());
    if !s.contains(['.', 'e']) {
        s.push_str(".0");
    }
    if suffix {
        s.push_str("_f64");
    }
    let l = Expr::Lit(ExprLit {
        attrs: Vec::new(),
        lit: syn::Lit::Float(syn::LitFloat::new(&s, span())),
    });
    if x < 0.0 { negate(l) } else { l }
}

fn par(i: Item<Expr>, below: Prec) -> Expr {
    if i.prec < below { paren(i.out) } else { i.out }
}

/// A method-call receiver: literals get a type suffix, non-atoms parentheses.
fn receiver(i: Item<Expr>) -> Expr {
    match i.num {
        Some(n) if n.is_negative() => paren(lit(n.to_f64(), true)),
        Some(n) => lit(n.to_f64(), true),
        None => par(i, Prec::Atom),
    }
}

fn method_call(receiver: Expr, method: &str, args: Vec<Expr>) -> Expr {
    Expr::MethodCall(ExprMethodCall {
        attrs: Vec::new(),
        receiver: Box::new(receiver),
        dot_token: Default::default(),
        method: Ident::new(method, span()),
        turbofish: None,
        paren_token: Default::default(),
        args: args
            .into_iter()
            .collect::<Punctuated<Expr, syn::Token![,]>>(),
    })
}

fn method(f: Func) -> &'static str {
    match f {
        Func::Ln => "ln",
        f => f.name(),
    }
}

impl Style for SynRust<'_> {
    type Out = Expr;
    fn number(&self, x: Num) -> Item<Expr> {
        let (out, prec) = match x {
            Num::Rat(n, d) if d != 1 => {
                let (a, b) = (lit(n as f64, false), lit(d as f64, false));
                (binary(a, BinOp::Div(Default::default()), b), Prec::Prod)
            }
            x => (lit(x.to_f64(), false), Prec::Atom),
        };
        Item {
            out,
            prec,
            num: Some(x),
        }
    }
    fn reading_order(&self) -> bool {
        false
    }
    fn symbol(&self, s: Sym) -> Item<Expr> {
        Item::new((self.name)(s), Prec::Atom)
    }
    fn neg(&self, x: Item<Expr>) -> Item<Expr> {
        Item::new(negate(par(x, Prec::Prod)), Prec::Neg)
    }
    fn sum(&self, first: Item<Expr>, rest: Vec<(bool, Item<Expr>)>) -> Item<Expr> {
        let mut s = par(first, Prec::Sum);
        for (minus, t) in rest {
            let op = if minus {
                BinOp::Sub(Default::default())
            } else {
                BinOp::Add(Default::default())
            };
            s = binary(s, op, par(t, Prec::Prod));
        }
        Item::new(s, Prec::Sum)
    }
    fn product(&self, factors: Vec<Item<Expr>>) -> Item<Expr> {
        let mut v = factors.into_iter().map(|f| par(f, Prec::Pow));
        let mut s = v.next().unwrap_or_else(|| lit(1.0, false));
        for f in v {
            s = binary(s, BinOp::Mul(Default::default()), f);
        }
        Item::new(s, Prec::Prod)
    }
    fn div(&self, num: Item<Expr>, den: Item<Expr>) -> Item<Expr> {
        let (n, d) = (par(num, Prec::Prod), par(den, Prec::Pow));
        Item::new(binary(n, BinOp::Div(Default::default()), d), Prec::Prod)
    }
    fn pow(&self, base: Item<Expr>, exp: Exp<Expr>) -> Item<Expr> {
        let b = receiver(base);
        let out = match exp {
            Exp::Num(Num::Rat(n, 1)) if i32::try_from(n).is_ok() => {
                let n = Literal::i32_unsuffixed(n as i32);
                let n = Expr::Lit(ExprLit {
                    attrs: Vec::new(),
                    lit: syn::Lit::Int(n.into()),
                });
                method_call(b, "powi", vec![n])
            }
            Exp::Num(x) => method_call(b, "powf", vec![lit(x.to_f64(), false)]),
            Exp::Expr(i) => method_call(b, "powf", vec![i.out]),
        };
        Item::new(out, Prec::Atom)
    }
    fn sqrt(&self, x: Item<Expr>) -> Item<Expr> {
        Item::new(method_call(receiver(x), "sqrt", Vec::new()), Prec::Atom)
    }
    fn call(&self, f: Func, mut args: Vec<Item<Expr>>) -> Item<Expr> {
        match f {
            Func::Sign => {
                let x = args.remove(0).out;
                let call = Expr::Call(syn::ExprCall {
                    attrs: Vec::new(),
                    func: Box::new(path(Ident::new(SIGN_FN, span()))),
                    paren_token: Default::default(),
                    args: std::iter::once(x).collect(),
                });
                return Item::new(call, Prec::Atom);
            }
            Func::If(c) => return conditional(c, args),
            // `x.max(0.0)` reads better than `0.0_f64.max(x)`; both give the same value
            Func::Min | Func::Max if args[0].num.is_some() && args[1].num.is_none() => {
                args.swap(0, 1);
            }
            _ => {}
        }
        let rest: Vec<Expr> = args.drain(1..).map(|a| a.out).collect();
        let b = receiver(args.remove(0));
        Item::new(method_call(b, method(f), rest), Prec::Atom)
    }
}

/// A block of one expression, `{ x }`.
fn block(x: Expr) -> syn::Block {
    syn::Block {
        brace_token: Default::default(),
        stmts: vec![syn::Stmt::Expr(x, None)],
    }
}

/// `if l OP r { a } else { b }` from the items `[l, r, a, b]`.
fn conditional(c: Cmp, args: Vec<Item<Expr>>) -> Item<Expr> {
    let [l, r, a, b]: [Item<Expr>; 4] = match args.try_into() {
        Ok(v) => v,
        Err(_) => unreachable!("a conditional has four arguments"),
    };
    let (l, r) = (par(l, Prec::Sum), par(r, Prec::Sum));
    let op = match c {
        Cmp::Lt => BinOp::Lt(Default::default()),
        Cmp::Le => BinOp::Le(Default::default()),
        Cmp::Gt => BinOp::Gt(Default::default()),
        Cmp::Ge => BinOp::Ge(Default::default()),
    };
    let otherwise = Expr::Block(syn::ExprBlock {
        attrs: Vec::new(),
        label: None,
        block: block(b.out),
    });
    let e = Expr::If(syn::ExprIf {
        attrs: Vec::new(),
        if_token: Default::default(),
        cond: Box::new(binary(l, op, r)),
        then_branch: block(a.out),
        else_branch: Some((Default::default(), Box::new(otherwise))),
    });
    Item::new(e, Prec::Cond)
}

/// The `syn` expression of `e` that [`super::rust_tokens`] would write as tokens; `name`
/// gives each symbol's expression (an identifier's path, or a field of one).
pub fn rust_syn(pool: &Pool, e: Id, name: &dyn Fn(Sym) -> Expr) -> Expr {
    print(pool, e, &SynRust { name })
}

/// The `syn` expression of `e`, a model file's expression, operation by operation (see
/// [`super::rust_tokens_ir`]); `name` gives each symbol's expression.
pub fn rust_syn_ir(e: &modeldsl::Expr, name: &dyn Fn(Sym) -> Expr) -> Result<Expr, EmitError> {
    Ok(print_ir(e, &SynRust { name })?.out)
}
