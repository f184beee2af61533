//! Plain infix printing, for messages and tests: `2*x^2 - sin(y)/3`, functions by their
//! names in the language (`max(a, b)`, `if(a < b, x, y)`).

use super::print::{Exp, Item, Prec, Style, print};
use crate::sym::{Id, Num, Pool, Sym};
use modeldsl::Func;

struct Text<'a> {
    name: &'a dyn Fn(Sym) -> String,
    /// The name the conditional prints with: `if` (the language), or a function of the
    /// target's where `if` is a keyword.
    cond: &'a str,
}

/// `n`, `n/d` or the shortest round-trip float.
fn num_text(x: Num) -> String {
    match x {
        Num::Rat(n, 1) => n.to_string(),
        Num::Rat(n, d) => format!("{n}/{d}"),
        Num::Float(f) => format!("{f:?}"),
    }
}

fn par(i: Item<String>, below: Prec) -> String {
    if i.prec < below {
        format!("({})", i.out)
    } else {
        i.out
    }
}

impl Style for Text<'_> {
    type Out = String;
    fn number(&self, x: Num) -> Item<String> {
        let p = match x {
            Num::Rat(_, 1) | Num::Float(_) => Prec::Atom,
            Num::Rat(..) => Prec::Prod,
        };
        Item {
            out: num_text(x),
            prec: p,
            num: Some(x),
        }
    }
    fn symbol(&self, s: Sym) -> Item<String> {
        Item::new((self.name)(s), Prec::Atom)
    }
    fn neg(&self, x: Item<String>) -> Item<String> {
        Item::new(format!("-{}", par(x, Prec::Prod)), Prec::Neg)
    }
    fn sum(&self, first: Item<String>, rest: Vec<(bool, Item<String>)>) -> Item<String> {
        let mut s = first.out;
        for (minus, t) in rest {
            s.push_str(if minus { " - " } else { " + " });
            s.push_str(&par(t, Prec::Prod));
        }
        Item::new(s, Prec::Sum)
    }
    fn product(&self, factors: Vec<Item<String>>) -> Item<String> {
        let v: Vec<String> = factors.into_iter().map(|f| par(f, Prec::Pow)).collect();
        Item::new(v.join("*"), Prec::Prod)
    }
    fn div(&self, num: Item<String>, den: Item<String>) -> Item<String> {
        Item::new(
            format!("{}/{}", par(num, Prec::Prod), par(den, Prec::Pow)),
            Prec::Prod,
        )
    }
    fn pow(&self, base: Item<String>, exp: Exp<String>) -> Item<String> {
        let e = match exp {
            Exp::Num(Num::Rat(n, 1)) if n >= 0 => n.to_string(),
            Exp::Num(x) => format!("({})", num_text(x)),
            Exp::Expr(i) => par(i, Prec::Atom),
        };
        Item::new(format!("{}^{e}", par(base, Prec::Atom)), Prec::Pow)
    }
    fn sqrt(&self, x: Item<String>) -> Item<String> {
        Item::new(format!("sqrt({})", x.out), Prec::Atom)
    }
    fn call(&self, f: Func, args: Vec<Item<String>>) -> Item<String> {
        let a: Vec<String> = args.into_iter().map(|i| i.out).collect();
        let out = match f {
            // the language's own form: `if(l < r, a, b)`
            Func::If(c) => format!(
                "{}({} {} {}, {}, {})",
                self.cond,
                a[0],
                c.symbol(),
                a[1],
                a[2],
                a[3]
            ),
            f => format!("{}({})", f.name(), a.join(", ")),
        };
        Item::new(out, Prec::Atom)
    }
}

/// Plain infix text of `e`; `name` prints each symbol.
pub fn text(pool: &Pool, e: Id, name: &dyn Fn(Sym) -> String) -> String {
    print(pool, e, &Text { name, cond: "if" })
}

/// Plain infix text of `e` with the conditional written `cond(l < r, a, b)`, for targets
/// (MATLAB) where `if` is a keyword and `cond` is a function the caller defines.
pub fn text_with_conditional(
    pool: &Pool,
    e: Id,
    name: &dyn Fn(Sym) -> String,
    cond: &str,
) -> String {
    print(pool, e, &Text { name, cond })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn name(s: Sym) -> String {
        match s {
            Sym::Coord(i) => format!("q{i}"),
            Sym::Speed(i) => format!("u{i}"),
            s => format!("{s:?}"),
        }
    }

    #[test]
    fn prints_canonical_forms_readably() {
        let mut p = Pool::new();
        let q = p.sym(Sym::Coord(0));
        let u = p.sym(Sym::Speed(0));
        let two = p.int(2);
        let s = p.sin(q);
        let c = p.cos(q);
        let third = p.rational(1, 3);
        // 2 q^2 - sin(q)/3 + 1
        let q2 = p.powi(q, 2);
        let a = p.mul(two, q2);
        let b = p.mul(third, s);
        let nb = p.neg(b);
        let one = p.one();
        let e = p.sum(&[a, nb, one]);
        let t = text(&p, e, &name);
        assert!(
            t == "2*q0^2 - sin(q0)/3 + 1" || t == "-sin(q0)/3 + 2*q0^2 + 1",
            "{t}"
        );
        // u / (q cos q)
        let qc = p.mul(q, c);
        let d = p.div(u, qc);
        let t = text(&p, d, &name);
        assert_eq!(t, "u0/(q0*cos(q0))");
        // (q + u)^(3/2), sqrt
        let s = p.add(q, u);
        let h = p.rational(3, 2);
        let e = p.pow(s, h);
        assert_eq!(text(&p, e, &name), "(q0 + u0)^(3/2)");
        let r = p.sqrt(q);
        let ir = p.powi(r, -1);
        assert_eq!(text(&p, r, &name), "sqrt(q0)");
        assert_eq!(text(&p, ir, &name), "1/sqrt(q0)");
        // decimal rationals print as decimals: 9.81 q0
        let g = p.rational(981, 100);
        let gq = p.mul(g, q);
        assert_eq!(text(&p, gq, &name), "9.81*q0");
        let m = p.int(-3);
        assert_eq!(text(&p, m, &name), "-3");
        let mq = p.neg(q);
        assert_eq!(text(&p, mq, &name), "-q0");
    }

    /// A small recursive-descent evaluator of the printed text (independent of the
    /// pool): `+ -` < `* /` < unary `-` < `^` (right-assoc.) < atoms.
    struct Parser<'a> {
        s: &'a [u8],
        i: usize,
        vars: &'a dyn Fn(&str) -> f64,
    }

    impl Parser<'_> {
        fn peek(&mut self) -> u8 {
            while self.s.get(self.i) == Some(&b' ') {
                self.i += 1;
            }
            self.s.get(self.i).copied().unwrap_or(0)
        }
        fn sum(&mut self) -> f64 {
            let mut v = self.prod();
            loop {
                match self.peek() {
                    b'+' => {
                        self.i += 1;
                        v += self.prod();
                    }
                    b'-' => {
                        self.i += 1;
                        v -= self.prod();
                    }
                    _ => return v,
                }
            }
        }
        fn prod(&mut self) -> f64 {
            let mut v = self.unary();
            loop {
                match self.peek() {
                    b'*' => {
                        self.i += 1;
                        v *= self.unary();
                    }
                    b'/' => {
                        self.i += 1;
                        v /= self.unary();
                    }
                    _ => return v,
                }
            }
        }
        fn unary(&mut self) -> f64 {
            if self.peek() == b'-' {
                self.i += 1;
                return -self.unary();
            }
            let b = self.atom();
            if self.peek() == b'^' {
                self.i += 1;
                let e = self.unary();
                return crate::sym::pow_f64(b, e);
            }
            b
        }
        fn atom(&mut self) -> f64 {
            let c = self.peek();
            if c == b'(' {
                self.i += 1;
                let v = self.sum();
                assert_eq!(self.peek(), b')');
                self.i += 1;
                return v;
            }
            let start = self.i;
            if c.is_ascii_digit() {
                while self.i < self.s.len()
                    && (self.s[self.i].is_ascii_digit()
                        || b".e".contains(&self.s[self.i])
                        || (self.s[self.i] == b'-' && self.s[self.i - 1] == b'e'))
                {
                    self.i += 1;
                }
                let t = std::str::from_utf8(&self.s[start..self.i]).unwrap();
                return t.parse().unwrap();
            }
            while self.i < self.s.len() && self.s[self.i].is_ascii_alphanumeric() {
                self.i += 1;
            }
            let w = std::str::from_utf8(&self.s[start..self.i])
                .unwrap()
                .to_string();
            if self.peek() == b'(' {
                self.i += 1;
                let mut args = vec![self.sum()];
                while self.peek() == b',' {
                    self.i += 1;
                    args.push(self.sum());
                }
                assert_eq!(self.peek(), b')');
                self.i += 1;
                return match w.as_str() {
                    "sqrt" => args[0].sqrt(),
                    f => Func::from_name(f).unwrap().apply(&args),
                };
            }
            (self.vars)(&w)
        }
    }

    #[test]
    fn text_reads_back_to_the_same_value() {
        use crate::sym::testutil::{SYMS, T, close, env, point};
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        let mut p = Pool::new();
        let nm = |s: Sym| format!("s{}", SYMS.iter().position(|&t| t == s).unwrap_or(9));
        for _ in 0..300 {
            let e = T::random(&mut rng, 5).build(&mut p);
            let d = p.diff(e, SYMS[1]);
            for r in [e, d] {
                let t = text(&p, r, &nm);
                let pt = point(&mut rng);
                let vars = |w: &str| pt[w[1..].parse::<usize>().unwrap()];
                let mut parser = Parser {
                    s: t.as_bytes(),
                    i: 0,
                    vars: &vars,
                };
                let got = parser.sum();
                assert_eq!(parser.peek(), 0, "trailing text in {t}");
                let want = p.eval(r, &env(pt));
                assert!(close(got, want, 1e-12), "{t}: {got} vs {want}");
            }
        }
    }
}
