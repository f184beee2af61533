//! LaTeX printing (GitHub-renderable): `\sin`, `\cos`, `\frac` for short divisions,
//! `^{}`, `\left( \right)`, and `\,` between factors. The branch functions print as
//! `\left|x\right|`, `\min(a, b)`, `\max(a, b)`, `\operatorname{sign}(x)` and
//! `\operatorname{if}(l \lt r,\ a,\ b)`.

use super::print::{Exp, Item, Prec, Style, print};
use crate::sym::{Id, Num, Pool, Sym};
use modeldsl::{Cmp, Func};

/// Divisions whose numerator and denominator print shorter than this use `\frac`.
const FRAC_MAX: usize = 60;

struct Latex<'a> {
    name: &'a dyn Fn(Sym) -> String,
}

fn par(i: Item<String>, below: Prec) -> String {
    if i.prec < below {
        format!("\\left({}\\right)", i.out)
    } else {
        i.out
    }
}

fn num_tex(x: Num) -> String {
    match x {
        Num::Rat(n, 1) => n.to_string(),
        Num::Rat(n, d) if n < 0 => format!("-\\frac{{{}}}{{{d}}}", -n),
        Num::Rat(n, d) => format!("\\frac{{{n}}}{{{d}}}"),
        Num::Float(f) => {
            let s = format!("{f:?}");
            match s.split_once('e') {
                Some((m, e)) => format!("{m} \\times 10^{{{e}}}"),
                None => s,
            }
        }
    }
}

fn func_tex(f: Func) -> &'static str {
    match f {
        Func::Sin => "\\sin",
        Func::Cos => "\\cos",
        Func::Tan => "\\tan",
        Func::Asin => "\\arcsin",
        Func::Acos => "\\arccos",
        Func::Atan => "\\arctan",
        Func::Atan2 => "\\operatorname{atan2}",
        Func::Sqrt => "\\sqrt",
        Func::Exp => "\\exp",
        Func::Ln => "\\ln",
        Func::Abs => "\\operatorname{abs}",
        Func::Min => "\\min",
        Func::Max => "\\max",
        Func::Sign => "\\operatorname{sign}",
        Func::If(_) => "\\operatorname{if}",
    }
}

/// A comparison in LaTeX (`\lt` and `\gt`, not `<` and `>`, which Markdown may read as
/// HTML).
fn cmp_tex(c: Cmp) -> &'static str {
    match c {
        Cmp::Lt => "\\lt",
        Cmp::Le => "\\le",
        Cmp::Gt => "\\gt",
        Cmp::Ge => "\\ge",
    }
}

impl Style for Latex<'_> {
    type Out = String;
    fn number(&self, x: Num) -> Item<String> {
        let p = if matches!(x, Num::Float(f) if format!("{f:?}").contains('e')) {
            Prec::Prod
        } else {
            Prec::Atom
        };
        Item {
            out: num_tex(x),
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
        Item::new(v.join(" \\, "), Prec::Prod)
    }
    fn div(&self, num: Item<String>, den: Item<String>) -> Item<String> {
        if num.out.len() + den.out.len() <= FRAC_MAX
            && !num.out.contains("\\frac")
            && !den.out.contains("\\frac")
        {
            Item::new(format!("\\frac{{{}}}{{{}}}", num.out, den.out), Prec::Prod)
        } else {
            Item::new(
                format!("{} / {}", par(num, Prec::Prod), par(den, Prec::Pow)),
                Prec::Prod,
            )
        }
    }
    fn pow(&self, base: Item<String>, exp: Exp<String>) -> Item<String> {
        let e = match exp {
            Exp::Num(x) => num_tex(x),
            Exp::Expr(i) => i.out,
        };
        // sin(x)^2 prints as \sin^{2}\left(x\right)
        if base.prec == Prec::Atom {
            for f in [Func::Sin, Func::Cos, Func::Tan] {
                let head = format!("{}\\left(", func_tex(f));
                if let Some(rest) = base.out.strip_prefix(&head) {
                    let s = format!("{}^{{{e}}}\\left({rest}", func_tex(f));
                    return Item::new(s, Prec::Pow);
                }
            }
        }
        Item::new(format!("{}^{{{e}}}", par(base, Prec::Atom)), Prec::Pow)
    }
    fn sqrt(&self, x: Item<String>) -> Item<String> {
        Item::new(format!("\\sqrt{{{}}}", x.out), Prec::Atom)
    }
    fn call(&self, f: Func, args: Vec<Item<String>>) -> Item<String> {
        let a: Vec<String> = args.into_iter().map(|i| i.out).collect();
        let s = match f {
            Func::Abs => format!("\\left|{}\\right|", a[0]),
            Func::Sqrt => format!("\\sqrt{{{}}}", a[0]),
            Func::Exp => format!("e^{{{}}}", a[0]),
            // if(l < r, a, b) keeps the language's form: \operatorname{if}(l \lt r,\ a,\ b)
            Func::If(c) => format!(
                "{}\\left({} {} {},\\ {},\\ {}\\right)",
                func_tex(f),
                a[0],
                cmp_tex(c),
                a[1],
                a[2],
                a[3]
            ),
            _ => format!("{}\\left({}\\right)", func_tex(f), a.join(", ")),
        };
        let prec = if f == Func::Exp {
            Prec::Pow
        } else {
            Prec::Atom
        };
        Item::new(s, prec)
    }
}

/// LaTeX of `e`; `name` prints each symbol (e.g. `q_{1}`).
pub fn latex(pool: &Pool, e: Id, name: &dyn Fn(Sym) -> String) -> String {
    print(pool, e, &Latex { name })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn name(s: Sym) -> String {
        match s {
            Sym::Coord(i) => format!("q_{{{i}}}"),
            Sym::Param(i) => format!("m_{{{i}}}"),
            s => format!("{s:?}"),
        }
    }

    #[test]
    fn latex_forms() {
        let mut p = Pool::new();
        let q = p.sym(Sym::Coord(1));
        let m = p.sym(Sym::Param(0));
        let s = p.sin(q);
        let s2 = p.powi(s, 2);
        let two = p.int(2);
        let e = p.product(&[two, m, s2]);
        let t = latex(&p, e, &name);
        assert_eq!(t, "2 \\, m_{0} \\, \\sin^{2}\\left(q_{1}\\right)");
        let d = p.div(m, q);
        let t = latex(&p, d, &name);
        assert_eq!(t, "\\frac{m_{0}}{q_{1}}");
        let qm = p.add(q, m);
        let inv = p.powi(qm, -2);
        let t = latex(&p, inv, &name);
        assert!(
            t == "\\frac{1}{\\left(q_{1} + m_{0}\\right)^{2}}"
                || t == "\\frac{1}{\\left(m_{0} + q_{1}\\right)^{2}}",
            "{t}"
        );
        let r = p.sqrt(qm);
        let t = latex(&p, r, &name);
        assert!(t.starts_with("\\sqrt{") && t.ends_with('}'), "{t}");
        let h = p.rational(-1, 2);
        let hq = p.mul(h, q);
        assert_eq!(latex(&p, hq, &name), "-\\frac{q_{1}}{2}");
    }
}
