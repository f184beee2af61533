//! Sines and cosines of sums evaluated by the addition formulas where the parts' sines
//! and cosines are computed anyway: `sin(a + b) = sin a cos b + cos a sin b`. The angle
//! sums that the simplification brings back ([`super::angle_sum`]) so cost three
//! arithmetic operations instead of a call to the math library (tens of operations' time
//! each). An evaluation choice for emitters: the values are the same to rounding.

use super::hash::FxMap;
use super::pool::{Id, Node, Pool};
use super::walk::postorder;
use modeldsl::Func;

/// The sine and cosine nodes present for one argument.
#[derive(Clone, Copy, Default)]
struct SinCos {
    sin: Option<Id>,
    cos: Option<Id>,
}

impl Pool {
    /// `roots` with every `sin(X)`, `cos(X)` of a sum `X = Y + t` rewritten by the
    /// addition formulas when both the sine and the cosine of `Y` and of `t` are among
    /// the nodes of `roots` (or, for `Y`, can be rewritten so themselves).
    pub fn split_trig_sums(&mut self, roots: &[Id]) -> Vec<Id> {
        let order = postorder(self, roots);
        let mut have: FxMap<Id, SinCos> = FxMap::default();
        for &n in &order {
            match self.node(n) {
                Node::Call(Func::Sin, a) if a.len() == 1 => {
                    have.entry(a[0]).or_default().sin = Some(n)
                }
                Node::Call(Func::Cos, a) if a.len() == 1 => {
                    have.entry(a[0]).or_default().cos = Some(n)
                }
                _ => {}
            }
        }
        // The rewritten (sin, cos) of each argument that has both, by argument.
        let mut split: FxMap<Id, (Id, Id)> = FxMap::default();
        let mut args: Vec<Id> = have
            .iter()
            .filter(|(_, sc)| sc.sin.is_some() && sc.cos.is_some())
            .map(|(&a, _)| a)
            .collect();
        // Shorter sums first, so that a sum's parts are done before it.
        args.sort_by_key(|&a| (self.terms_len(a), a));
        for a in args {
            let Node::Add(terms) = self.node(a).clone() else {
                continue;
            };
            let parts = terms.iter().rev().find_map(|&t| {
                let rest: Vec<Id> = terms.iter().copied().filter(|&x| x != t).collect();
                let y = self.sum(&rest);
                let ty = self.sin_cos_of(y, &have, &split)?;
                let tt = self.sin_cos_of(t, &have, &split)?;
                Some((ty, tt))
            });
            if let Some(((sy, cy), (st, ct))) = parts {
                let (a1, a2) = (self.mul(sy, ct), self.mul(cy, st));
                let s = self.add(a1, a2);
                let (b1, b2) = (self.mul(cy, ct), self.mul(sy, st));
                let c = self.sub(b1, b2);
                split.insert(a, (s, c));
            }
        }
        if split.is_empty() {
            return roots.to_vec();
        }
        let mut new: FxMap<Id, Id> = FxMap::default();
        for &n in &order {
            let node = self.node(n).clone();
            let e = match &node {
                Node::Call(Func::Sin, a) if split.contains_key(&a[0]) => split[&a[0]].0,
                Node::Call(Func::Cos, a) if split.contains_key(&a[0]) => split[&a[0]].1,
                _ if node.children().iter().any(|c| new[c] != *c) => {
                    self.rebuild(&node, &|c| new[&c])
                }
                _ => n,
            };
            new.insert(n, e);
        }
        roots.iter().map(|r| new[r]).collect()
    }

    fn terms_len(&self, a: Id) -> usize {
        match self.node(a) {
            Node::Add(k) => k.len(),
            _ => 1,
        }
    }

    /// The (sin, cos) to use for argument `x`: its rewritten pair, else its own nodes.
    fn sin_cos_of(
        &self,
        x: Id,
        have: &FxMap<Id, SinCos>,
        split: &FxMap<Id, (Id, Id)>,
    ) -> Option<(Id, Id)> {
        if let Some(&p) = split.get(&x) {
            return Some(p);
        }
        let sc = have.get(&x)?;
        Some((sc.sin?, sc.cos?))
    }
}

#[cfg(test)]
mod tests {
    use super::super::pool::Sym;
    use super::*;

    #[test]
    fn a_chain_of_angle_sums_uses_the_parts_sines_and_cosines() {
        let mut p = Pool::new();
        let [a, b, c] = [0, 1, 2].map(|i| p.sym(Sym::Coord(i)));
        let ab = p.add(a, b);
        let abc = p.sum(&[a, b, c]);
        let mut roots = Vec::new();
        for x in [a, b, c, ab, abc] {
            roots.push(p.sin(x));
            roots.push(p.cos(x));
        }
        let got = p.split_trig_sums(&roots);
        let calls = postorder(&p, &got)
            .into_iter()
            .filter(|&n| matches!(p.node(n), Node::Call(..)))
            .count();
        assert_eq!(calls, 6, "only sin and cos of a, b, c remain");
        let env = |s: Sym| match s {
            Sym::Coord(i) => 0.3 + 0.4 * f64::from(i),
            _ => 0.0,
        };
        for (g, w) in got.iter().zip(&roots) {
            let (x, y) = (p.eval(*g, &env), p.eval(*w, &env));
            assert!((x - y).abs() < 1e-15, "{x} vs {y}");
        }
    }

    #[test]
    fn a_sum_whose_parts_are_not_computed_keeps_its_call() {
        let mut p = Pool::new();
        let [a, b] = [0, 1].map(|i| p.sym(Sym::Coord(i)));
        let ab = p.add(a, b);
        let (s, c, sa) = (p.sin(ab), p.cos(ab), p.sin(a));
        let roots = [s, c, sa];
        assert_eq!(p.split_trig_sums(&roots), roots.to_vec());
    }
}
