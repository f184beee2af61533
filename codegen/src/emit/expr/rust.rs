//! Rust token printing: valid f64 expressions (`x.sin()`, `x.powi(n)`, `y.atan2(x)`),
//! numbers as f64 literals, parenthesised by precedence. The branch functions print as
//! `x.abs()`, `a.min(b)`, `a.max(b)` (a number last: `x.max(0.0)`), `sign(x)` (the
//! generated module's own `sign`, 0 at 0, since `f64::signum(0.0)` is 1, see
//! [`SIGN_FN`]) and `if l < r { a } else { b }`, parenthesised inside operators. The
//! expressions are built as `syn` trees ([`super::syn_rust`]) and written as their tokens.

use super::syn_rust::{rust_syn, rust_syn_ir};
use crate::emit::EmitError;
use crate::sym::{Id, Node, Pool, Sym};
use modeldsl::Func;
use proc_macro2::{Ident, Span, TokenStream};
use quote::{ToTokens, quote};

/// The `sign` function of a generated module that uses `sign` (see [`uses_sign`]).
pub const SIGN_FN: &str = "sign";

/// The definition of the `sign` function that [`rust_tokens`] and [`rust_tokens_ir`] call
/// (see [`SIGN_FN`]): what a generated module or an FMU's crate that uses `sign` defines.
pub fn sign_fn_item() -> TokenStream {
    let f = Ident::new(SIGN_FN, Span::call_site());
    quote! {
        /// The sign of `x`: 1 if positive, -1 if negative, 0 at zero (where `f64::signum`
        /// gives 1), NaN for NaN.
        fn #f(x: f64) -> f64 {
            if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                x
            }
        }
    }
}

/// True if `roots` use `sign`, which the generated module then defines.
pub fn uses_sign(pool: &Pool, roots: &[Id]) -> bool {
    crate::sym::walk::postorder(pool, roots)
        .into_iter()
        .any(|n| matches!(pool.node(n), Node::Call(Func::Sign, _)))
}

/// Rust f64 expression tokens for `e`; `name` gives each symbol's tokens. The tokens of
/// the `syn` tree [`rust_syn`] builds.
pub fn rust_tokens(pool: &Pool, e: Id, name: &dyn Fn(Sym) -> TokenStream) -> TokenStream {
    rust_syn(pool, e, &|s| syn::Expr::Verbatim(name(s))).to_token_stream()
}

/// Rust f64 expression tokens for `e`, a model file's expression of numbers, `pi` and
/// parameters (`name` gives each parameter's tokens), in the same style as
/// [`rust_tokens`] but operation by operation as the model file writes them, so the
/// code computes what `modeldsl::eval_expr` computes. An error if `e` uses anything else
/// or calls a function with the wrong number of arguments.
pub fn rust_tokens_ir(
    e: &modeldsl::Expr,
    name: &dyn Fn(Sym) -> TokenStream,
) -> Result<TokenStream, EmitError> {
    Ok(rust_syn_ir(e, &|s| syn::Expr::Verbatim(name(s)))?.to_token_stream())
}

/// True if the model file's expression `e` calls `sign`.
pub fn ir_uses_sign(e: &modeldsl::Expr) -> bool {
    use modeldsl::Expr as E;
    match e {
        E::Call(f, args) => *f == Func::Sign || args.iter().any(ir_uses_sign),
        E::Neg(a) => ir_uses_sign(a),
        E::Add(a, b) | E::Sub(a, b) | E::Mul(a, b) | E::Div(a, b) | E::Pow(a, b) => {
            ir_uses_sign(a) || ir_uses_sign(b)
        }
        _ => false,
    }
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
                    f => {
                        let mut all = vec![x];
                        all.extend(args);
                        Func::from_name(f).unwrap().apply(&all)
                    }
                }
            }
            Expr::Call(c) if quote!(#c).to_string().starts_with(SIGN_FN) => {
                Func::Sign.apply(&[run(&c.args[0], p)])
            }
            Expr::If(i) => {
                let Expr::Binary(c) = &*i.cond else {
                    panic!("unexpected condition")
                };
                let (l, r) = (run(&c.left, p), run(&c.right, p));
                let holds = match c.op {
                    BinOp::Lt(_) => l < r,
                    BinOp::Le(_) => l <= r,
                    BinOp::Gt(_) => l > r,
                    BinOp::Ge(_) => l >= r,
                    _ => panic!("unexpected comparison"),
                };
                let branch = |b: &syn::Block| match &b.stmts[..] {
                    [syn::Stmt::Expr(e, None)] => run(e, p),
                    _ => panic!("unexpected branch"),
                };
                match &i.else_branch {
                    Some((_, e)) if !holds => run(e, p),
                    _ if holds => branch(&i.then_branch),
                    _ => panic!("an if without else"),
                }
            }
            Expr::Block(b) => match &b.block.stmts[..] {
                [syn::Stmt::Expr(e, None)] => run(e, p),
                _ => panic!("unexpected block"),
            },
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

    /// A random model-file expression of numbers, `pi` and the parameters 0 to 3.
    fn random_ir(rng: &mut ChaCha8Rng, depth: u32) -> modeldsl::Expr {
        use modeldsl::{Cmp, Expr as E};
        use rand::Rng;
        const NUMS: [f64; 8] = [0.5, 2.0, 3.0, 0.1, 1e-3, 7.25, -0.12, 0.0];
        if depth == 0 || rng.random_range(0..5) == 0 {
            return match rng.random_range(0..6) {
                0 | 1 => E::Num(NUMS[rng.random_range(0..NUMS.len())]),
                2 => E::Pi,
                _ => E::Param(rng.random_range(0..4)),
            };
        }
        let mut r = || Box::new(random_ir(rng, depth - 1));
        let (a, b) = (r(), r());
        let unary = [
            Func::Sin,
            Func::Cos,
            Func::Tan,
            Func::Atan,
            Func::Sqrt,
            Func::Exp,
        ];
        let more = [Func::Ln, Func::Abs, Func::Sign, Func::Asin, Func::Acos];
        let cmp = [Cmp::Lt, Cmp::Le, Cmp::Gt, Cmp::Ge];
        match rng.random_range(0..13) {
            0 => E::Neg(a),
            1 => E::Add(a, b),
            2 => E::Sub(a, b),
            3 | 4 => E::Mul(a, b),
            5 => E::Div(a, b),
            6 => E::Pow(a, b),
            7 => E::Call(unary[rng.random_range(0..unary.len())], vec![*a]),
            8 => E::Call(more[rng.random_range(0..more.len())], vec![*a]),
            9 => E::Call(
                [Func::Atan2, Func::Min, Func::Max][rng.random_range(0..3)],
                vec![*a, *b],
            ),
            10 => E::Pow(a, Box::new(E::Num(2.0))),
            _ => {
                let c = cmp[rng.random_range(0..cmp.len())];
                let (x, y) = (random_ir(rng, depth - 1), random_ir(rng, depth - 1));
                E::Call(Func::If(c), vec![*a, *b, x, y])
            }
        }
    }

    fn param(s: Sym) -> TokenStream {
        let Sym::Param(i) = s else {
            panic!("only parameters")
        };
        let id = Ident::new(&format!("s{i}"), Span::call_site());
        quote!(#id)
    }

    #[test]
    fn model_file_expressions_compute_what_eval_expr_computes_bit_for_bit() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut finite = 0;
        for _ in 0..2000 {
            let e = random_ir(&mut rng, 5);
            let ts = rust_tokens_ir(&e, &param).unwrap();
            let parsed: Expr = syn::parse2(ts.clone()).unwrap_or_else(|err| panic!("{err}: {ts}"));
            let pt = point(&mut rng);
            let got = run(&parsed, &pt);
            let want = modeldsl::eval_expr(&e, &pt).unwrap();
            let same = got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan());
            assert!(same, "{ts}: {got:e} vs {want:e} for {e:?}");
            finite += usize::from(want.is_finite());
        }
        assert!(finite > 1000, "only {finite} finite values");
    }

    #[test]
    fn model_file_expressions_keep_their_order_and_powf() {
        use modeldsl::Expr as E;
        let b = Box::new;
        // (p0 * 2) * p1 ^ 2 / 12: a left chain of products, the power through powf
        let e = E::Div(
            b(E::Mul(
                b(E::Mul(b(E::Param(0)), b(E::Num(2.0)))),
                b(E::Pow(b(E::Param(1)), b(E::Num(2.0)))),
            )),
            b(E::Num(12.0)),
        );
        let s = rust_tokens_ir(&e, &param).unwrap().to_string();
        assert_eq!(s, "s0 * 2.0 * s1 . powf (2.0) / 12.0");
        // p0 + (p1 + p2) keeps its parentheses; p0 - -p1 its negation
        let e = E::Add(b(E::Param(0)), b(E::Add(b(E::Param(1)), b(E::Param(2)))));
        assert_eq!(
            rust_tokens_ir(&e, &param).unwrap().to_string(),
            "s0 + (s1 + s2)"
        );
        let e = E::Sub(b(E::Param(0)), b(E::Neg(b(E::Param(1)))));
        assert_eq!(rust_tokens_ir(&e, &param).unwrap().to_string(), "s0 - - s1");
        let bad = E::Mul(b(E::Param(0)), b(E::Time));
        assert_eq!(
            rust_tokens_ir(&bad, &param).unwrap_err(),
            EmitError::NotAParameterExpression
        );
        let arity = E::Call(Func::Min, vec![E::Param(0)]);
        assert_eq!(
            rust_tokens_ir(&arity, &param).unwrap_err().to_string(),
            "`min` with 1 arguments"
        );
    }
}
