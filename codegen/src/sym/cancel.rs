//! Cancellation by selective distribution: inside a sum, a term `c X (a₁ + … + a_k)` is
//! multiplied out when the distributed terms then merge with or cancel against the sum's
//! other terms and the sum gets cheaper, as in
//! `F + g m c s − s (m l u² + g m c) = F − m l u² s`. A product of sums is never
//! multiplied out where that does not shrink it (unlike [`Pool::expand`], which
//! distributes everything).
//!
//! "Cheaper" is a local measure: the operations of the nodes within [`DEPTH`] levels of
//! the sum, where a node that other expressions share is free (it is computed anyway).

use super::hash::{FxMap, FxSet};
use super::num::Num;
use super::pool::{Id, Node, Pool};
use super::walk::postorder;
use modeldsl::Func;

/// How many levels below a sum the local cost looks.
const DEPTH: usize = 4;

/// Sums with more terms than this are not multiplied into their parent sum.
const MAX_FACTOR_TERMS: usize = 16;

/// What [`Pool::factor_key`] compares a factor by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Key {
    /// A factor as itself.
    Factor(Id),
    /// `sin² a` or `cos² a`, by `a`.
    SquaredTrig(Id),
}

impl Pool {
    /// `roots` with every sum rewritten by selective distribution (see the module
    /// documentation); values are unchanged, and so is every root that has nothing to
    /// cancel.
    pub fn cancel(&mut self, roots: &[Id]) -> Vec<Id> {
        let order = postorder(self, roots);
        let mut parents: FxMap<Id, usize> = FxMap::default();
        for r in roots {
            *parents.entry(*r).or_default() += 1;
        }
        for &n in &order {
            for &c in self.node(n).children().iter() {
                *parents.entry(c).or_default() += 1;
            }
        }
        let mut shared: FxSet<Id> = order
            .iter()
            .copied()
            .filter(|n| parents.get(n).copied().unwrap_or(0) >= 2)
            .collect();
        let mut new: FxMap<Id, Id> = FxMap::default();
        for &n in &order {
            let node = self.node(n).clone();
            let changed = node.children().iter().any(|c| new[c] != *c);
            let mut e = if changed {
                self.rebuild(&node, &|c| new[&c])
            } else {
                n
            };
            if matches!(self.node(e), Node::Add(_)) {
                e = self.join_angles(e);
            }
            if matches!(self.node(e), Node::Add(_)) {
                e = self.cancel_sum(e, &shared);
            }
            if shared.contains(&n) {
                shared.insert(e);
            }
            new.insert(n, e);
        }
        roots.iter().map(|r| new[r]).collect()
    }

    /// One sum, with its terms distributed one at a time while that lowers its cost.
    fn cancel_sum(&mut self, sum: Id, shared: &FxSet<Id>) -> Id {
        let mut cur = sum;
        let mut cost = self.local_cost(cur, shared);
        let Node::Add(first) = self.node(cur) else {
            return cur;
        };
        let mut budget = 4 * first.len() + 4;
        'improve: while budget > 0 {
            budget -= 1;
            let Node::Add(terms) = self.node(cur).clone() else {
                break;
            };
            let keys: Vec<Vec<Key>> = terms.iter().map(|&t| self.term_key(t)).collect();
            for (i, &t) in terms.iter().enumerate() {
                let Node::Mul(factors) = self.node(t).clone() else {
                    continue;
                };
                for (j, &a) in factors.iter().enumerate() {
                    let Node::Add(inner) = self.node(a).clone() else {
                        continue;
                    };
                    if inner.len() > MAX_FACTOR_TERMS {
                        continue;
                    }
                    let rest: Vec<Id> = factors
                        .iter()
                        .enumerate()
                        .filter(|&(k, _)| k != j)
                        .map(|(_, &f)| f)
                        .collect();
                    if !inner.iter().any(|&x| self.may_merge(&rest, x, &keys, i)) {
                        continue;
                    }
                    let other = self.product(&rest);
                    let mut out: Vec<Id> = terms
                        .iter()
                        .enumerate()
                        .filter(|&(k, _)| k != i)
                        .map(|(_, &x)| x)
                        .collect();
                    for &x in inner.iter() {
                        out.push(self.mul(other, x));
                    }
                    let candidate = self.sum(&out);
                    let c = self.local_cost(candidate, shared);
                    if c < cost {
                        cur = candidate;
                        cost = c;
                        if !matches!(self.node(cur), Node::Add(_)) {
                            break 'improve;
                        }
                        continue 'improve;
                    }
                }
            }
            break;
        }
        cur
    }

    /// False when the term `rest · x` (`rest` the other factors of a term of a sum, `x` a
    /// term of the sum they multiply) can neither merge with another of the sum's terms
    /// (whose keys are `keys`, `i` the term's own) nor simplify as a product: then
    /// distributing over `x` leaves the sum at least as costly, and the candidate need not
    /// be built. A cheap test that errs towards true.
    fn may_merge(&self, rest: &[Id], x: Id, keys: &[Vec<Key>], i: usize) -> bool {
        let own: Vec<Id> = rest
            .iter()
            .copied()
            .filter(|&f| self.as_num(f).is_none())
            .collect();
        let xs = self.rest_factors(x);
        if own.is_empty() || xs.is_empty() || matches!(self.node(x), Node::Add(_)) {
            return true;
        }
        // A base on both sides may combine into one power, or cancel.
        let base = |f: Id| match self.node(f) {
            Node::Pow(b, _) => *b,
            _ => f,
        };
        if own
            .iter()
            .chain(&xs)
            .any(|&f| self.as_num(base(f)).is_some())
            || own.iter().any(|&a| xs.iter().any(|&b| base(a) == base(b)))
        {
            return true;
        }
        let mut key: Vec<Key> = own.iter().chain(&xs).map(|&f| self.factor_key(f)).collect();
        key.sort_unstable();
        keys.iter()
            .enumerate()
            .any(|(k, other)| k != i && *other == key)
    }

    /// The non-numeric factors of `e` without its coefficient.
    fn rest_factors(&self, e: Id) -> Vec<Id> {
        let (_, r) = self.coef_rest(e);
        match self.node(r) {
            Node::Num(_) => Vec::new(),
            Node::Mul(f) => f
                .iter()
                .copied()
                .filter(|&f| self.as_num(f).is_none())
                .collect(),
            _ => vec![r],
        }
    }

    /// The sorted keys of a term's factors: two terms that merge in a sum (same factors,
    /// or the Pythagorean identity's `sin² a · R` and `cos² a · R`) have equal keys.
    fn term_key(&self, t: Id) -> Vec<Key> {
        let mut key: Vec<Key> = self
            .rest_factors(t)
            .into_iter()
            .map(|f| self.factor_key(f))
            .collect();
        key.sort_unstable();
        key
    }

    /// A factor's key: `sin² a` and `cos² a` share one, every other factor is itself.
    fn factor_key(&self, f: Id) -> Key {
        if let Node::Pow(b, e) = self.node(f)
            && self.as_num(*e).and_then(Num::as_int) == Some(2)
            && let Node::Call(Func::Sin | Func::Cos, a) = self.node(*b)
        {
            return Key::SquaredTrig(a[0]);
        }
        Key::Factor(f)
    }

    /// The operations of the nodes within [`DEPTH`] levels of `e` (each once); shared
    /// nodes below `e` are free and not looked into.
    fn local_cost(&self, e: Id, shared: &FxSet<Id>) -> usize {
        let mut seen: FxSet<Id> = FxSet::default();
        let mut stack = vec![(e, 0usize)];
        let mut total = 0;
        while let Some((n, d)) = stack.pop() {
            if !seen.insert(n) || (n != e && shared.contains(&n)) {
                continue;
            }
            total += self.own_cost(n);
            if d < DEPTH {
                for &c in self.node(n).children().iter() {
                    stack.push((c, d + 1));
                }
            }
        }
        total
    }

    /// The operations of one node, children excluded, as the tape counts them.
    fn own_cost(&self, n: Id) -> usize {
        match self.node(n) {
            Node::Num(_) | Node::Sym(_) => 0,
            Node::Add(k) => k.len() - 1,
            Node::Mul(k) => {
                let coef = self.as_num(k[0]);
                let factors = k.len() - usize::from(coef.is_some());
                let scaled = coef.is_some_and(|c| !c.is_one() && c != Num::NEG_ONE);
                factors - 1 + usize::from(scaled)
            }
            Node::Pow(..) | Node::Call(..) => 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::pool::Sym;
    use super::super::testutil::{T, close, env, point};
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn forcing_of_a_pendulum_on_a_cart_cancels_its_gravity_terms() {
        // F + 9.81 m c s − s (m l u² + 9.81 m c)  =  F − m l u² s
        let mut p = Pool::new();
        let (f, m, l) = (
            p.sym(Sym::Input(0)),
            p.sym(Sym::Param(0)),
            p.sym(Sym::Param(1)),
        );
        let q = p.sym(Sym::Coord(0));
        let u = p.sym(Sym::Speed(0));
        let (s, c) = (p.sin(q), p.cos(q));
        let g = p.num(9.81);
        let gmc = p.product(&[g, m, c]);
        let a = p.product(&[gmc, s]);
        let u2 = p.powi(u, 2);
        let mlu2 = p.product(&[m, l, u2]);
        let inner = p.add(mlu2, gmc);
        let b = p.mul(s, inner);
        let nb = p.neg(b);
        let e = p.sum(&[f, a, nb]);
        let got = p.cancel(&[e])[0];
        let t = p.product(&[m, l, u2, s]);
        let want = p.sub(f, t);
        assert_eq!(got, want);
    }

    #[test]
    fn a_product_of_sums_with_nothing_to_cancel_stays_factored() {
        let mut p = Pool::new();
        let [x, y, z, w] = [0, 1, 2, 3].map(|i| p.sym(Sym::Coord(i)));
        let s = p.add(x, y);
        let t = p.mul(s, z);
        let e = p.add(t, w);
        assert_eq!(p.cancel(&[e])[0], e);
    }

    #[test]
    fn cancellation_preserves_values() {
        let mut rng = ChaCha8Rng::seed_from_u64(41);
        for _ in 0..200 {
            let mut p = Pool::new();
            let trees: Vec<T> = (0..3).map(|_| T::random(&mut rng, 5)).collect();
            let roots: Vec<Id> = trees.iter().map(|t| t.build(&mut p)).collect();
            let got = p.cancel(&roots);
            let pt = point(&mut rng);
            for (g, w) in got.iter().zip(&roots) {
                let (a, b) = (p.eval(*g, &env(pt)), p.eval(*w, &env(pt)));
                assert!(close(a, b, 1e-10), "{a} vs {b}");
            }
        }
    }
}
