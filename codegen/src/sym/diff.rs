//! Differentiation: partial derivatives (memoised in the pool per symbol) and total time
//! derivatives, both by an iterative post-order walk so DAG depth is unbounded.

use super::hash::FxMap;
use super::num::Num;
use super::pool::{Id, NEG_ONE, Node, ONE, Pool, Sym, ZERO, sym_bit};
use modeldsl::{Cmp, Func};

impl Pool {
    /// Partial derivative `∂e/∂s`, memoised per `(node, s)` for the pool's lifetime.
    pub fn diff(&mut self, e: Id, s: Sym) -> Id {
        let mut memo = self.diff_memo.remove(&s).unwrap_or_default();
        let target = self.sym(s);
        let d = self.derive(e, &mut memo, sym_bit(s), &mut |_, leaf| {
            if leaf == target { ONE } else { ZERO }
        });
        self.diff_memo.insert(s, memo);
        d
    }

    /// Total derivative `de/dt = ∂e/∂t + Σ ∂e/∂s · rate(s)`, where `rate(s)` gives the
    /// time derivative of each symbol (`None` = constant). `Sym::Time` has rate 1 unless
    /// `rate` says otherwise. Memoised within the call.
    pub fn dt(&mut self, e: Id, rate: &dyn Fn(Sym) -> Option<Id>) -> Id {
        let mut memo = FxMap::default();
        self.derive(
            e,
            &mut memo,
            u64::MAX,
            &mut |pool, leaf| match pool.node(leaf) {
                Node::Sym(s) => rate(*s).unwrap_or(if *s == Sym::Time { ONE } else { ZERO }),
                _ => ZERO,
            },
        )
    }

    /// Forward-mode derivative of `e`: `leaf(pool, sym_node)` is the derivative of a
    /// symbol; nodes whose bloom filter misses `mask` have derivative 0.
    fn derive(
        &mut self,
        e: Id,
        memo: &mut FxMap<Id, Id>,
        mask: u64,
        leaf: &mut dyn FnMut(&mut Pool, Id) -> Id,
    ) -> Id {
        let mut stack: Vec<(Id, bool)> = vec![(e, false)];
        while let Some((n, expanded)) = stack.pop() {
            if memo.contains_key(&n) {
                continue;
            }
            if self.meta(n).bloom & mask == 0 {
                memo.insert(n, ZERO);
                continue;
            }
            let node = self.node(n).clone();
            if let Node::Num(_) = node {
                memo.insert(n, ZERO);
                continue;
            }
            if let Node::Sym(_) = node {
                let d = leaf(self, n);
                memo.insert(n, d);
                continue;
            }
            if !expanded {
                stack.push((n, true));
                for &c in node.children().iter() {
                    if !memo.contains_key(&c) {
                        stack.push((c, false));
                    }
                }
                continue;
            }
            let d = self.derive_node(&node, n, memo);
            memo.insert(n, d);
        }
        memo[&e]
    }

    /// The derivative of one node given the derivatives of its children in `memo`.
    fn derive_node(&mut self, node: &Node, n: Id, memo: &FxMap<Id, Id>) -> Id {
        let d = |c: &Id| memo[c];
        match node {
            Node::Num(_) | Node::Sym(_) => ZERO,
            // (a + b)' = a' + b'
            Node::Add(kids) => {
                let ds: Vec<Id> = kids.iter().map(d).filter(|&x| x != ZERO).collect();
                self.sum(&ds)
            }
            // (f g h)' = f' g h + f g' h + f g h'
            Node::Mul(kids) => {
                let mut terms = Vec::new();
                for i in 0..kids.len() {
                    let di = d(&kids[i]);
                    if di == ZERO {
                        continue;
                    }
                    let mut fs: Vec<Id> = Vec::with_capacity(kids.len());
                    fs.extend(
                        kids.iter()
                            .enumerate()
                            .filter(|&(j, _)| j != i)
                            .map(|(_, &k)| k),
                    );
                    fs.push(di);
                    terms.push(self.product(&fs));
                }
                self.sum(&terms)
            }
            Node::Pow(b, e) => {
                let (db, de) = (d(b), d(e));
                if de == ZERO {
                    // (b^e)' = e b^(e-1) b'
                    let em1 = self.add(*e, NEG_ONE);
                    let p = self.pow(*b, em1);
                    self.product(&[*e, p, db])
                } else {
                    // (b^e)' = b^e (e' ln b + e b'/b)
                    let lnb = self.call(Func::Ln, &[*b]);
                    let t1 = self.mul(de, lnb);
                    let q = self.div(db, *b);
                    let t2 = self.mul(*e, q);
                    let s = self.add(t1, t2);
                    self.mul(n, s)
                }
            }
            Node::Call(f, args) => self.derive_call(*f, args, n, memo),
        }
    }

    /// The derivative of `f(args)` (the node `n`) by the chain rule, given its
    /// arguments' derivatives in `memo`.
    fn derive_call(&mut self, f: Func, args: &[Id], n: Id, memo: &FxMap<Id, Id>) -> Id {
        let d = |c: &Id| memo[c];
        let a = args[0];
        let da = d(&a);
        let outer = match f {
            // the branch functions: one-sided, the derivative of the branch taken
            Func::Sign | Func::Min | Func::Max | Func::If(_) => {
                return self.derive_branch(f, args, memo);
            }
            // sin' = cos
            Func::Sin => self.cos(a),
            // cos' = -sin
            Func::Cos => {
                let s = self.sin(a);
                self.neg(s)
            }
            // tan' = 1 + tan^2
            Func::Tan => {
                let t2 = self.powi(n, 2);
                self.add(ONE, t2)
            }
            // asin' = (1 - x^2)^(-1/2)
            Func::Asin | Func::Acos => {
                let x2 = self.powi(a, 2);
                let one_m = self.sub(ONE, x2);
                let mh = self.constant(Num::Rat(-1, 2));
                let r = self.pow(one_m, mh);
                // acos' = -(1 - x^2)^(-1/2)
                if f == Func::Acos { self.neg(r) } else { r }
            }
            // atan' = 1 / (1 + x^2)
            Func::Atan => {
                let x2 = self.powi(a, 2);
                let den = self.add(ONE, x2);
                self.powi(den, -1)
            }
            // atan2(y, x)' = (x y' - y x') / (x^2 + y^2)
            Func::Atan2 => {
                let x = args[1];
                let dx = d(&x);
                let t1 = self.mul(x, da);
                let t2 = self.mul(a, dx);
                let numer = self.sub(t1, t2);
                let x2 = self.powi(x, 2);
                let y2 = self.powi(a, 2);
                let den = self.add(x2, y2);
                return self.div(numer, den);
            }
            // sqrt is stored as a power; kept for completeness: sqrt' = 1/(2 sqrt)
            Func::Sqrt => {
                let two = self.int(2);
                let two_s = self.mul(two, n);
                self.powi(two_s, -1)
            }
            // exp' = exp
            Func::Exp => n,
            // ln' = 1/x
            Func::Ln => self.powi(a, -1),
            // |x|' = sign(x), 0 at x = 0
            Func::Abs => self.sign(a),
        };
        self.mul(outer, da)
    }

    /// The derivative of a branch function given its arguments' derivatives in `memo`:
    /// `sign' = 0` (away from 0; at 0 the jump has no derivative),
    /// `max(a, b)' = if(a >= b, a', b')`, `min(a, b)' = if(a <= b, a', b')`,
    /// `if(c, a, b)' = if(c, a', b')`. At a tie this is the derivative of the branch the
    /// function takes there, so linearising at a kink gives that branch's slope.
    fn derive_branch(&mut self, f: Func, args: &[Id], memo: &FxMap<Id, Id>) -> Id {
        let d = |c: &Id| memo[c];
        match f {
            Func::Max => self.cond(Cmp::Ge, args[0], args[1], d(&args[0]), d(&args[1])),
            Func::Min => self.cond(Cmp::Le, args[0], args[1], d(&args[0]), d(&args[1])),
            Func::If(cmp) => self.cond(cmp, args[0], args[1], d(&args[2]), d(&args[3])),
            _ => ZERO,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::{SYMS, T, close, env, point};
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn derivatives_match_central_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut p = Pool::new();
        let mut checked = 0;
        for _ in 0..300 {
            let t = T::random(&mut rng, 4);
            let e = t.build(&mut p);
            let pt = point(&mut rng);
            for (k, &s) in SYMS.iter().enumerate() {
                let d = p.diff(e, s);
                let got = p.eval(d, &env(pt));
                let h = 1e-5;
                let (mut a, mut b) = (pt, pt);
                a[k] += h;
                b[k] -= h;
                let fd = (t.value(&a) - t.value(&b)) / (2.0 * h);
                assert!(
                    close(got, fd, 1e-5),
                    "d/d{s:?} {t:?} at {pt:?}: {got} vs {fd}"
                );
                checked += 1;
            }
        }
        assert_eq!(checked, 1200);
    }

    #[test]
    fn known_derivatives() {
        let mut p = Pool::new();
        let x = p.sym(Sym::Coord(0));
        let y = p.sym(Sym::Coord(1));
        let sx = p.sin(x);
        let cx = p.cos(x);
        // d/dx sin(x)^2 = 2 sin x cos x
        let s2 = p.powi(sx, 2);
        let d = p.diff(s2, Sym::Coord(0));
        let two = p.int(2);
        assert_eq!(d, p.product(&[two, sx, cx]));
        // d/dx cos x = -sin x ; d/dy cos x = 0
        let dc = p.diff(cx, Sym::Coord(0));
        assert_eq!(dc, p.neg(sx));
        let dy = p.diff(cx, Sym::Coord(1));
        assert!(p.is_zero(dy));
        // d/dx x^3 y = 3 x^2 y
        let x3 = p.powi(x, 3);
        let e = p.mul(x3, y);
        let d = p.diff(e, Sym::Coord(0));
        let three = p.int(3);
        let x2 = p.powi(x, 2);
        assert_eq!(d, p.product(&[three, x2, y]));
        // d/dx sqrt(x) = 1/(2 sqrt x)
        let r = p.sqrt(x);
        let d = p.diff(r, Sym::Coord(0));
        let mh = p.rational(-1, 2);
        let xm = p.pow(x, mh);
        let half = p.rational(1, 2);
        assert_eq!(d, p.mul(half, xm));
        // d/dx ln x = 1/x
        let l = p.call(Func::Ln, &[x]);
        let d = p.diff(l, Sym::Coord(0));
        assert_eq!(d, p.powi(x, -1));
        // memoised: asking again returns the same Id without growing the pool
        let n = p.len();
        assert_eq!(p.diff(l, Sym::Coord(0)), d);
        assert_eq!(p.len(), n);
    }

    #[test]
    fn total_time_derivative_uses_rates() {
        // d/dt sin(q) with q' = u is cos(q) u
        let mut p = Pool::new();
        let q = p.sym(Sym::Coord(0));
        let u = p.sym(Sym::Speed(0));
        let s = p.sin(q);
        let tt = p.sym(Sym::Time);
        let e = p.mul(s, tt);
        let d = p.dt(e, &|sym| (sym == Sym::Coord(0)).then_some(u));
        let c = p.cos(q);
        let a = p.product(&[c, u, tt]);
        let expect = p.add(a, s);
        assert_eq!(d, expect);
    }

    #[test]
    fn deep_chains_do_not_overflow_the_stack() {
        // e_k = sin(e_{k-1}) * x + y, 5000 levels deep; checked against the chain rule
        // evaluated numerically alongside.
        let mut p = Pool::new();
        let x = p.sym(Sym::Coord(0));
        let y = p.sym(Sym::Coord(1));
        let (xv, yv) = (0.7f64, 0.3f64);
        let mut e = x;
        let (mut v, mut dv) = (xv, 1.0);
        for _ in 0..5000 {
            let s = p.sin(e);
            let m = p.mul(s, x);
            e = p.add(m, y);
            dv = v.cos() * dv * xv + v.sin();
            v = v.sin() * xv + yv;
        }
        let d = p.diff(e, Sym::Coord(0));
        // the other whole-DAG passes are iterative too
        let c = super::super::cse(&mut p, &[e, d], 0);
        assert!(c.defs.len() >= 5000);
        let t = crate::emit::text(&p, e, &|s| format!("{s:?}"));
        assert_eq!(t.matches("sin(").count(), 5000);
        let tape = crate::tape::Tape::compile(&p, &[e, d], &|s| match s {
            Sym::Coord(i) => Some(i as usize),
            _ => None,
        })
        .unwrap();
        let mut scratch = vec![0.0; tape.scratch_len()];
        let mut out = [0.0; 2];
        tape.eval(&[xv, yv], &mut scratch, &mut out);
        assert!(close(out[0], v, 1e-12) && close(out[1], dv, 1e-10));
        let envf = |s: Sym| if s == Sym::Coord(0) { xv } else { yv };
        assert!(close(p.eval(e, &envf), v, 1e-12));
        assert!(close(p.eval(d, &envf), dv, 1e-10));
        assert!(p.depends_on(d, Sym::Coord(1)));
        assert!(!p.depends_on(d, Sym::Speed(3)));
    }
}
