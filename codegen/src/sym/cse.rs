//! Common-subexpression elimination: names every non-trivial node used more than once,
//! takes common factors out of sums ([`super::factor`]), then names the factor pairs
//! that several products share ([`super::pairs`]).

use super::hash::FxMap;
use super::pool::{Id, Node, Pool, Sym};
use super::walk::postorder;

/// The result of [`cse`]: intermediate definitions and the rewritten roots.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Cse {
    /// `(v, expr)`: `Sym::Var(v) := expr`; `expr` uses only `Var`s defined earlier.
    pub defs: Vec<(u32, Id)>,
    /// The roots rewritten in terms of the `Var`s.
    pub roots: Vec<Id>,
    /// The node each definition names, as it was before the rewriting (parallel to
    /// `defs`), so that further expressions can be written with the same names.
    pub named: Vec<Id>,
}

impl Cse {
    /// The definitions' expressions, then the roots: every expression the result holds.
    pub fn exprs(&self) -> Vec<Id> {
        self.defs
            .iter()
            .map(|d| d.1)
            .chain(self.roots.iter().copied())
            .collect()
    }
}

/// True for `c * x` with a number `c` (a "cheap" multiple, never named on its own).
fn is_scaled(pool: &Pool, n: Id) -> bool {
    matches!(pool.node(n), Node::Mul(k) if k.len() == 2 && pool.as_num(k[0]).is_some())
}

/// Rewrites `roots` so every non-leaf node referenced more than once (by roots or DAG
/// parents) becomes a `Sym::Var`, numbered from `first_var` in dependency
/// (first-use post-order) order. Numeric multiples `c*x` are never named themselves;
/// their uses count as uses of `x`.
pub fn cse(pool: &mut Pool, roots: &[Id], first_var: u32) -> Cse {
    let order = postorder(pool, roots);
    // uses[n] = root references + Σ over parents (a scaled parent passes its uses on)
    let mut uses: FxMap<Id, usize> = FxMap::default();
    for r in roots {
        *uses.entry(*r).or_default() += 1;
    }
    for &n in order.iter().rev() {
        let k = uses.get(&n).copied().unwrap_or(0);
        let pass = if is_scaled(pool, n) { k } else { 1 };
        for &c in pool.node(n).children().iter() {
            *uses.entry(c).or_default() += pass;
        }
    }
    let named = |pool: &Pool, n: Id| {
        !matches!(pool.node(n), Node::Num(_) | Node::Sym(_))
            && !is_scaled(pool, n)
            && uses.get(&n).copied().unwrap_or(0) >= 2
    };
    let mut new: FxMap<Id, Id> = FxMap::default();
    let mut defs = Vec::new();
    let mut originals = Vec::new();
    let mut next = first_var;
    for &n in &order {
        let node = pool.node(n).clone();
        let changed = node.children().iter().any(|c| new[c] != *c);
        let e = if changed {
            pool.rebuild(&node, &|c| new[&c])
        } else {
            n
        };
        if named(pool, n) {
            defs.push((next, e));
            originals.push(n);
            let v = pool.sym(Sym::Var(next));
            next += 1;
            new.insert(n, v);
        } else {
            new.insert(n, e);
        }
    }
    let identical = Cse {
        defs,
        roots: roots.iter().map(|r| new[r]).collect(),
        named: originals,
    };
    let factored = super::factor::factor_sums(pool, identical);
    super::pairs::name_shared_products(pool, factored, first_var)
}

#[cfg(test)]
mod tests {
    use super::super::testutil::{T, close, env, point};
    use super::*;
    use crate::tape::{op_count, op_count_tree};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// Evaluates the definitions in order, then the roots.
    fn eval_cse(pool: &Pool, c: &Cse, base: &dyn Fn(Sym) -> f64) -> Vec<f64> {
        let mut vars: FxMap<u32, f64> = FxMap::default();
        for &(v, e) in &c.defs {
            let x = pool.eval(e, &|s| match s {
                Sym::Var(i) => vars[&i],
                s => base(s),
            });
            vars.insert(v, x);
        }
        pool.eval_many(&c.roots, &|s| match s {
            Sym::Var(i) => vars[&i],
            s => base(s),
        })
    }

    #[test]
    fn cse_preserves_values_and_does_not_add_work() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..50 {
            let mut p = Pool::new();
            let trees: Vec<T> = (0..4).map(|_| T::random(&mut rng, 5)).collect();
            let mut roots: Vec<Id> = trees.iter().map(|t| t.build(&mut p)).collect();
            // add derivatives, which share much structure with their originals
            for i in 0..4 {
                let d = p.diff(roots[i], Sym::Coord(0));
                roots.push(d);
            }
            let c = cse(&mut p, &roots, 100);
            let pt = point(&mut rng);
            let want = p.eval_many(&roots, &env(pt));
            let got = eval_cse(&p, &c, &env(pt));
            for (g, w) in got.iter().zip(&want) {
                assert!(close(*g, *w, 1e-12), "{g} vs {w}");
            }
            // every Var is defined before use, numbered consecutively from 100
            for (k, &(v, e)) in c.defs.iter().enumerate() {
                assert_eq!(v, 100 + k as u32);
                for s in p.free_syms(e) {
                    if let Sym::Var(i) = s {
                        assert!(i < v);
                    }
                }
            }
            let after = c.op_count(&p).total();
            assert!(after <= op_count_tree(&p, &roots).total());
            // Naming a shared reciprocal 1/b trades its uses' divisions for one division
            // and a multiplication per use: at most one extra operation per such name.
            let reciprocals = c
                .defs
                .iter()
                .filter(|&&(_, e)| {
                    matches!(p.node(e), Node::Pow(_, k) if p.as_num(*k).is_some_and(|k| k.is_negative()))
                })
                .count();
            let dag = op_count(&p, &roots);
            assert!(
                after <= dag.total() + reciprocals,
                "{} vs {dag}",
                c.op_count(&p)
            );
        }
    }

    #[test]
    fn shared_nodes_are_named_but_negations_are_not() {
        let mut p = Pool::new();
        let x = p.sym(Sym::Coord(0));
        let y = p.sym(Sym::Coord(1));
        let s = p.add(x, y);
        let sn = p.sin(s);
        // roots: sin(x+y) * x  and  -sin(x+y) + y  and  -sin(x+y) * y
        let a = p.mul(sn, x);
        let nsn = p.neg(sn);
        let b = p.add(nsn, y);
        let m2 = p.int(-2);
        let c = p.mul(m2, sn);
        let out = cse(&mut p, &[a, b, c], 0);
        // x + y is used once (by sin) so it is not named; sin(x+y) is named once
        assert_eq!(out.defs.len(), 1);
        assert_eq!(out.defs[0], (0, sn));
        let v = p.sym(Sym::Var(0));
        assert_eq!(out.roots[0], p.mul(v, x));
        let nv = p.neg(v);
        assert_eq!(out.roots[1], p.add(nv, y));
        assert_eq!(out.roots[2], p.mul(m2, v));
    }

    #[test]
    fn cse_is_deterministic() {
        let build = || {
            let mut rng = ChaCha8Rng::seed_from_u64(9);
            let mut p = Pool::new();
            let roots: Vec<Id> = (0..6)
                .map(|_| T::random(&mut rng, 6).build(&mut p))
                .collect();
            let d: Vec<Id> = roots.iter().map(|&r| p.diff(r, Sym::Coord(1))).collect();
            let c = cse(&mut p, &d, 0);
            let name = |s: Sym| format!("{s:?}");
            let mut out: Vec<String> = c
                .defs
                .iter()
                .map(|&(v, e)| format!("v{v} = {}", crate::emit::text(&p, e, &name)))
                .collect();
            out.extend(c.roots.iter().map(|&r| crate::emit::text(&p, r, &name)));
            out
        };
        let (a, b) = (build(), build());
        assert!(!a.is_empty());
        assert_eq!(a, b);
    }
}
