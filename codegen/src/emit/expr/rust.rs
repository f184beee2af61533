//! Rust token printing: valid f64 expressions (`x.sin()`, `x.powi(n)`, `y.atan2(x)`),
//! numbers as f64 literals, parenthesised by precedence. The branch functions print as
//! `x.abs()`, `a.min(b)`, `a.max(b)` (a number last: `x.max(0.0)`), `sign(x)` (the
//! generated module's own `sign`, 0 at 0, since `f64::signum(0.0)` is 1, see
//! [`SIGN_FN`]) and `if l < r { a } else { b }`, parenthesised inside operators.

use super::print::{Exp, Item, Prec, Style, print};
use crate::sym::{Id, Node, Num, Pool, Sym};
use modeldsl::{Cmp, Func};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

struct Rust<'a> {
    name: &'a dyn Fn(Sym) -> TokenStream,
}

/// An f64 literal with a decimal point or exponent (`suffix` adds `_f64`, needed when the
/// literal receives a method call).
fn lit(x: f64, suffix: bool) -> TokenStream {
    if x.is_nan() {
        return quote!(f64::NAN);
    }
    if x.is_infinite() {
        return if x > 0.0 {
            quote!(f64::INFINITY)
        } else {
            quote!(f64::NEG_INFINITY)
        };
    }
    let mut s = format!("{:?}", x.abs());
    if !s.contains(['.', 'e']) {
        s.push_str(".0");
    }
    if suffix {
        s.push_str("_f64");
    }
    let l: Literal = s
        .parse()
        .unwrap_or_else(|_| Literal::f64_unsuffixed(x.abs()));
    if x < 0.0 { quote!(-#l) } else { quote!(#l) }
}

fn par(i: Item<TokenStream>, below: Prec) -> TokenStream {
    let o = i.out;
    if i.prec < below { quote!((#o)) } else { o }
}

/// A method-call receiver: literals get a type suffix, non-atoms parentheses.
fn receiver(i: Item<TokenStream>) -> TokenStream {
    match i.num {
        Some(n) if n.is_negative() => {
            let l = lit(n.to_f64(), true);
            quote!((#l))
        }
        Some(n) => lit(n.to_f64(), true),
        None => par(i, Prec::Atom),
    }
}

/// The `sign` function of a generated module that uses `sign` (see [`uses_sign`]).
pub const SIGN_FN: &str = "sign";

/// True if `roots` use `sign`, which the generated module then defines.
pub fn uses_sign(pool: &Pool, roots: &[Id]) -> bool {
    crate::sym::walk::postorder(pool, roots)
        .into_iter()
        .any(|n| matches!(pool.node(n), Node::Call(Func::Sign, _)))
}

fn method(f: Func) -> &'static str {
    match f {
        Func::Ln => "ln",
        f => f.name(),
    }
}

impl Style for Rust<'_> {
    type Out = TokenStream;
    fn number(&self, x: Num) -> Item<TokenStream> {
        let (out, prec) = match x {
            Num::Rat(n, d) if d != 1 => {
                let (a, b) = (lit(n as f64, false), lit(d as f64, false));
                (quote!(#a / #b), Prec::Prod)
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
    fn symbol(&self, s: Sym) -> Item<TokenStream> {
        Item::new((self.name)(s), Prec::Atom)
    }
    fn neg(&self, x: Item<TokenStream>) -> Item<TokenStream> {
        let o = par(x, Prec::Prod);
        Item::new(quote!(-#o), Prec::Neg)
    }
    fn sum(
        &self,
        first: Item<TokenStream>,
        rest: Vec<(bool, Item<TokenStream>)>,
    ) -> Item<TokenStream> {
        // extend in place: re-quoting the accumulated stream would be quadratic
        let mut s = par(first, Prec::Sum);
        for (minus, t) in rest {
            s.extend(if minus { quote!(-) } else { quote!(+) });
            s.extend(par(t, Prec::Prod));
        }
        Item::new(s, Prec::Sum)
    }
    fn product(&self, factors: Vec<Item<TokenStream>>) -> Item<TokenStream> {
        let mut v = factors.into_iter().map(|f| par(f, Prec::Pow));
        let mut s = v.next().unwrap_or_else(|| quote!(1.0));
        for f in v {
            s.extend(quote!(*));
            s.extend(f);
        }
        Item::new(s, Prec::Prod)
    }
    fn div(&self, num: Item<TokenStream>, den: Item<TokenStream>) -> Item<TokenStream> {
        let (n, d) = (par(num, Prec::Prod), par(den, Prec::Pow));
        Item::new(quote!(#n / #d), Prec::Prod)
    }
    fn pow(&self, base: Item<TokenStream>, exp: Exp<TokenStream>) -> Item<TokenStream> {
        let b = receiver(base);
        let out = match exp {
            Exp::Num(Num::Rat(n, 1)) if i32::try_from(n).is_ok() => {
                let n = Literal::i32_unsuffixed(n as i32);
                quote!(#b.powi(#n))
            }
            Exp::Num(x) => {
                let e = lit(x.to_f64(), false);
                quote!(#b.powf(#e))
            }
            Exp::Expr(i) => {
                let e = i.out;
                quote!(#b.powf(#e))
            }
        };
        Item::new(out, Prec::Atom)
    }
    fn sqrt(&self, x: Item<TokenStream>) -> Item<TokenStream> {
        let b = receiver(x);
        Item::new(quote!(#b.sqrt()), Prec::Atom)
    }
    fn call(&self, f: Func, mut args: Vec<Item<TokenStream>>) -> Item<TokenStream> {
        match f {
            Func::Sign => {
                let (s, x) = (Ident::new(SIGN_FN, Span::call_site()), args.remove(0).out);
                return Item::new(quote!(#s(#x)), Prec::Atom);
            }
            Func::If(c) => return conditional(c, args),
            // `x.max(0.0)` reads better than `0.0_f64.max(x)`; both give the same value
            Func::Min | Func::Max if args[0].num.is_some() && args[1].num.is_none() => {
                args.swap(0, 1);
            }
            _ => {}
        }
        let m = Ident::new(method(f), Span::call_site());
        let rest: Vec<TokenStream> = args.drain(1..).map(|a| a.out).collect();
        let b = receiver(args.remove(0));
        Item::new(quote!(#b.#m(#(#rest),*)), Prec::Atom)
    }
}

/// `if l OP r { a } else { b }` from the items `[l, r, a, b]`.
fn conditional(c: Cmp, args: Vec<Item<TokenStream>>) -> Item<TokenStream> {
    let [l, r, a, b]: [Item<TokenStream>; 4] = match args.try_into() {
        Ok(v) => v,
        Err(_) => unreachable!("a conditional has four arguments"),
    };
    let (l, r, a, b) = (par(l, Prec::Sum), par(r, Prec::Sum), a.out, b.out);
    let op: TokenStream = match c {
        Cmp::Lt => quote!(<),
        Cmp::Le => quote!(<=),
        Cmp::Gt => quote!(>),
        Cmp::Ge => quote!(>=),
    };
    Item::new(quote!(if #l #op #r { #a } else { #b }), Prec::Cond)
}

/// Rust f64 expression tokens for `e`; `name` gives each symbol's tokens.
pub fn rust_tokens(pool: &Pool, e: Id, name: &dyn Fn(Sym) -> TokenStream) -> TokenStream {
    print(pool, e, &Rust { name })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sym::testutil::{SYMS, T, close, env, point};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use syn::{BinOp, Expr, Lit, UnOp};

    fn name(s: Sym) -> TokenStream {
        let i = SYMS.iter().position(|&t| t == s).unwrap_or(0);
        let id = Ident::new(&format!("s{i}"), Span::call_site());
        quote!(#id)
    }

    /// A tiny interpreter of the f64 Rust subset the printer emits.
    fn run(e: &Expr, p: &[f64; 4]) -> f64 {
        match e {
            Expr::Paren(x) => run(&x.expr, p),
            Expr::Group(x) => run(&x.expr, p),
            Expr::Lit(l) => match &l.lit {
                Lit::Float(f) => f.base10_parse::<f64>().unwrap(),
                Lit::Int(i) => i.base10_parse::<f64>().unwrap(),
                _ => panic!("unexpected literal"),
            },
            Expr::Path(path) => {
                let s = path.path.segments[0].ident.to_string();
                p[s[1..].parse::<usize>().unwrap()]
            }
            Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => -run(&u.expr, p),
            Expr::Binary(b) => {
                let (l, r) = (run(&b.left, p), run(&b.right, p));
                match b.op {
                    BinOp::Add(_) => l + r,
                    BinOp::Sub(_) => l - r,
                    BinOp::Mul(_) => l * r,
                    BinOp::Div(_) => l / r,
                    _ => panic!("unexpected operator"),
                }
            }
            Expr::MethodCall(m) => {
                let x = run(&m.receiver, p);
                let args: Vec<f64> = m.args.iter().map(|a| run(a, p)).collect();
                match m.method.to_string().as_str() {
                    "powi" => x.powi(args[0] as i32),
                    "powf" => x.powf(args[0]),
                    "sqrt" => x.sqrt(),
                    "atan2" => x.atan2(args[0]),
                    f => Func::from_name(f).unwrap().apply(&[x]),
                }
            }
            other => panic!("unexpected {}", quote!(#other)),
        }
    }

    #[test]
    fn output_parses_and_evaluates_like_the_pool() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut p = Pool::new();
        for _ in 0..300 {
            let t = T::random(&mut rng, 5);
            let e = t.build(&mut p);
            let d = p.diff(e, Sym::Coord(0));
            for r in [e, d] {
                let ts = rust_tokens(&p, r, &name);
                let parsed: Expr =
                    syn::parse2(ts.clone()).unwrap_or_else(|err| panic!("{err}: {ts}"));
                let pt = point(&mut rng);
                let (got, want) = (run(&parsed, &pt), p.eval(r, &env(pt)));
                assert!(close(got, want, 1e-12), "{ts}: {got} vs {want}");
            }
        }
    }

    #[test]
    fn literals_and_receivers() {
        let mut p = Pool::new();
        let x = p.sym(Sym::Coord(0));
        let two = p.int(2);
        let e = p.pow(two, x);
        assert_eq!(rust_tokens(&p, e, &name).to_string(), "2.0_f64 . powf (s0)");
        let h = p.rational(1, 2);
        let hx = p.add(h, x);
        let s = rust_tokens(&p, hx, &name).to_string();
        assert!(s == "s0 + 1.0 / 2.0", "{s}");
        let x3 = p.powi(x, 3);
        assert_eq!(rust_tokens(&p, x3, &name).to_string(), "s0 . powi (3)");
    }
}
