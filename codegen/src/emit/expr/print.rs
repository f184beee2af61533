//! The printing engine shared by the text, LaTeX and Rust printers: it walks the DAG
//! bottom-up (no recursion) and asks a [`Style`] to format each construct, tracking
//! precedence so styles know when to parenthesise.

use crate::sym::walk::postorder;
use crate::sym::{FxMap, Id, Node, Num, Pool, Sym};
use modeldsl::Func;
use std::ops::Neg as _;

/// Binding strength of a printed item, weakest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Prec {
    /// a Rust `if l < r { a } else { b }` (binds weaker than any operator)
    Cond,
    /// `a + b`
    Sum,
    /// `a * b`, `a / b`
    Prod,
    /// `-a`
    Neg,
    /// `a ^ b`
    Pow,
    /// symbols, numbers, calls, parenthesised items
    Atom,
}

/// A printed sub-expression.
#[derive(Clone, Debug)]
pub(crate) struct Item<O> {
    pub out: O,
    pub prec: Prec,
    /// Set when the item is just a number (styles may reformat it).
    pub num: Option<Num>,
}

impl<O> Item<O> {
    pub fn new(out: O, prec: Prec) -> Item<O> {
        Item {
            out,
            prec,
            num: None,
        }
    }
}

/// The exponent of a power.
pub(crate) enum Exp<O> {
    Num(Num),
    Expr(Item<O>),
}

/// How to format each construct.
pub(crate) trait Style {
    type Out: Clone;
    /// A non-negative number.
    fn number(&self, x: Num) -> Item<Self::Out>;
    fn symbol(&self, s: Sym) -> Item<Self::Out>;
    fn neg(&self, x: Item<Self::Out>) -> Item<Self::Out>;
    /// `first ± rest...` (`true` = minus); terms are never sums.
    fn sum(&self, first: Item<Self::Out>, rest: Vec<(bool, Item<Self::Out>)>) -> Item<Self::Out>;
    fn product(&self, factors: Vec<Item<Self::Out>>) -> Item<Self::Out>;
    fn div(&self, num: Item<Self::Out>, den: Item<Self::Out>) -> Item<Self::Out>;
    fn pow(&self, base: Item<Self::Out>, exp: Exp<Self::Out>) -> Item<Self::Out>;
    fn sqrt(&self, x: Item<Self::Out>) -> Item<Self::Out>;
    fn call(&self, f: Func, args: Vec<Item<Self::Out>>) -> Item<Self::Out>;
    /// True if factors should be shown in reading order (symbols, then functions, then
    /// sums) rather than in the pool's canonical order.
    fn reading_order(&self) -> bool {
        true
    }
}

/// Prints `e` in the given style.
///
/// A node's printed form is read by its parents and, through negated terms and
/// negative powers, by up to its great-grandparents; it is dropped after its last
/// reader, so printing a deep chain keeps memory proportional to the output.
pub(crate) fn print<S: Style>(pool: &Pool, e: Id, style: &S) -> S::Out {
    let order = postorder(pool, &[e]);
    let pos: FxMap<Id, usize> = order.iter().enumerate().map(|(i, &n)| (n, i)).collect();
    // last[n] = (last parent, last grandparent, last great-grandparent) position
    let mut last: FxMap<Id, [usize; 3]> = FxMap::default();
    for &n in order.iter().rev() {
        let l = last.get(&n).copied().unwrap_or([0; 3]);
        for &c in pool.node(n).children().iter() {
            let lc = last.entry(c).or_insert([0; 3]);
            lc[0] = lc[0].max(pos[&n]);
            lc[1] = lc[1].max(l[0]);
            lc[2] = lc[2].max(l[1]);
        }
    }
    let mut dies: Vec<Vec<Id>> = vec![Vec::new(); order.len()];
    for (&n, l) in &last {
        let d = l[0].max(l[1]).max(l[2]);
        dies[d].push(n);
    }
    let mut memo: FxMap<Id, Item<S::Out>> = FxMap::default();
    for (i, &n) in order.iter().enumerate() {
        let item = render(pool, n, style, &memo);
        memo.insert(n, item);
        for d in &dies[i] {
            memo.remove(d);
        }
    }
    memo.remove(&e)
        .map(|i| i.out)
        .unwrap_or_else(|| style.number(Num::ZERO).out)
}

/// Display rank of a factor: symbols and their powers first (in symbol order), then
/// functions, then everything else, then sums.
fn reading_key(pool: &Pool, f: Id) -> (u8, Option<Sym>) {
    let base = match pool.node(f) {
        Node::Pow(b, _) => *b,
        _ => f,
    };
    match pool.node(base) {
        Node::Sym(s) => (0, Some(*s)),
        Node::Call(..) => (1, None),
        Node::Add(_) => (3, None),
        _ => (2, None),
    }
}

/// How a number is shown: rationals whose denominator is a multiple of 10 dividing
/// 10^6 (`981/100`) print as the decimal they are (`9.81`, the same f64).
fn shown(x: Num) -> Num {
    match x {
        Num::Rat(p, q) if q % 10 == 0 && 1_000_000 % q == 0 => Num::Float(p as f64 / q as f64),
        x => x,
    }
}

fn signed<S: Style>(style: &S, x: Num) -> Item<S::Out> {
    let x = shown(x);
    if x.is_negative() {
        let mut i = style.neg(style.number(x.neg()));
        i.num = Some(x);
        i
    } else {
        style.number(x)
    }
}

fn render<S: Style>(pool: &Pool, n: Id, s: &S, memo: &FxMap<Id, Item<S::Out>>) -> Item<S::Out> {
    match pool.node(n) {
        Node::Num(x) => signed(s, *x),
        Node::Sym(sym) => s.symbol(*sym),
        Node::Add(kids) => {
            // numbers first in the node, printed last
            let mut order: Vec<Id> = kids
                .iter()
                .copied()
                .filter(|&k| pool.as_num(k).is_none())
                .collect();
            order.extend(kids.iter().copied().filter(|&k| pool.as_num(k).is_some()));
            let mut terms = order.iter().map(|&t| {
                let (c, _) = pool.coef_rest(t);
                if c.is_negative() {
                    (true, abs_term(pool, t, s, memo))
                } else {
                    (false, memo[&t].clone())
                }
            });
            let (neg0, first) = terms.next().unwrap_or((false, s.number(Num::ZERO)));
            let first = if neg0 { s.neg(first) } else { first };
            s.sum(first, terms.collect())
        }
        Node::Mul(kids) => {
            let (c, _) = pool.coef_rest(n);
            let fs: Vec<Id> = kids
                .iter()
                .copied()
                .filter(|&k| pool.as_num(k).is_none())
                .collect();
            factors(pool, c, &fs, s, memo)
        }
        Node::Pow(b, e) => match pool.as_num(*e) {
            Some(x) if x.is_negative() => factors(pool, Num::ONE, &[n], s, memo),
            Some(x) => pow_num(s, memo[b].clone(), x),
            None => s.pow(memo[b].clone(), Exp::Expr(memo[e].clone())),
        },
        Node::Call(f, kids) => s.call(*f, kids.iter().map(|k| memo[k].clone()).collect()),
    }
}

/// `|t|` for a negative term of a sum.
fn abs_term<S: Style>(pool: &Pool, t: Id, s: &S, memo: &FxMap<Id, Item<S::Out>>) -> Item<S::Out> {
    match pool.node(t) {
        Node::Num(x) => s.number(shown(x.abs())),
        Node::Mul(kids) => {
            let (c, _) = pool.coef_rest(t);
            let fs: Vec<Id> = kids
                .iter()
                .copied()
                .filter(|&k| pool.as_num(k).is_none())
                .collect();
            factors(pool, c.abs(), &fs, s, memo)
        }
        _ => memo[&t].clone(),
    }
}

fn pow_num<S: Style>(s: &S, base: Item<S::Out>, e: Num) -> Item<S::Out> {
    match e {
        Num::Rat(1, 1) => base,
        Num::Rat(1, 2) => s.sqrt(base),
        _ => s.pow(base, Exp::Num(e)),
    }
}

/// `c * Π fs`, with negative powers and the coefficient's denominator moved below a
/// fraction bar.
fn factors<S: Style>(
    pool: &Pool,
    c: Num,
    fs: &[Id],
    s: &S,
    memo: &FxMap<Id, Item<S::Out>>,
) -> Item<S::Out> {
    let (mut num, mut den) = (Vec::new(), Vec::new());
    match shown(c.abs()) {
        Num::Rat(p, q) => {
            if p != 1 {
                num.push(s.number(Num::Rat(p, 1)));
            }
            if q != 1 {
                den.push(s.number(Num::Rat(q, 1)));
            }
        }
        x => num.push(s.number(x)),
    }
    let mut fs = fs.to_vec();
    if s.reading_order() {
        fs.sort_by_key(|&f| reading_key(pool, f));
    }
    for f in fs {
        match pool.node(f) {
            Node::Pow(b, e) if pool.as_num(*e).is_some_and(Num::is_negative) => {
                let e = pool.as_num(*e).map(Num::neg).unwrap_or(Num::ONE);
                den.push(pow_num(s, memo[b].clone(), e));
            }
            _ => num.push(memo[&f].clone()),
        }
    }
    let join = |mut v: Vec<Item<S::Out>>| {
        if v.len() == 1 {
            v.remove(0)
        } else {
            s.product(v)
        }
    };
    let top = if num.is_empty() {
        s.number(Num::ONE)
    } else {
        join(num)
    };
    let v = if den.is_empty() {
        top
    } else {
        s.div(top, join(den))
    };
    if c.is_negative() { s.neg(v) } else { v }
}
