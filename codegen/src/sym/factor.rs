//! Common factors taken out of sums: after [`super::cse`] has named the identical nodes,
//! `p x + 9.81 p y` becomes `p (x + 9.81 y)` — one multiplication instead of three —
//! wherever a factor is shared by terms of one sum and taking it out saves work. The
//! factor shared by the most terms goes first; the inner sum and the rest of the outer one
//! are factored again.
//!
//! It runs on CSE's output, where every node used twice is already a name, so taking a
//! factor out of one sum never duplicates work another expression shares.

use super::cse::Cse;
use super::hash::FxMap;
use super::num::Num;
use super::pool::{Id, Node, Pool};
use super::walk::postorder;

/// Sums with more terms than this are left as they are (the search is linear in the
/// terms for each factor taken out).
const MAX_TERMS: usize = 64;

/// One term of a sum as a numeric coefficient times factors.
struct Term {
    coef: Num,
    factors: Vec<Id>,
}

/// `c` with the common factors of every sum in its definitions and roots taken out.
pub(crate) fn factor_sums(pool: &mut Pool, mut c: Cse) -> Cse {
    let exprs = c.exprs();
    let mut new: FxMap<Id, Id> = FxMap::default();
    for n in postorder(pool, &exprs) {
        let node = pool.node(n).clone();
        let mut e = if node.children().iter().any(|k| new[k] != *k) {
            pool.rebuild(&node, &|k| new[&k])
        } else {
            n
        };
        if let Node::Add(terms) = pool.node(e)
            && terms.len() <= MAX_TERMS
        {
            let terms = terms.to_vec();
            e = factor(pool, &terms);
        }
        new.insert(n, e);
    }
    for d in &mut c.defs {
        d.1 = new[&d.1];
    }
    for r in &mut c.roots {
        *r = new[r];
    }
    c
}

/// The sum of `terms` with its most shared factor taken out while that saves work.
fn factor(pool: &mut Pool, terms: &[Id]) -> Id {
    let split: Vec<Term> = terms.iter().map(|&t| term(pool, t)).collect();
    let Some(f) = best_factor(&split) else {
        return pool.sum(terms);
    };
    let mut inner = Vec::new();
    let mut outer = Vec::new();
    for (t, &id) in split.iter().zip(terms) {
        if t.factors.contains(&f) {
            let mut rest: Vec<Id> = vec![pool.constant(t.coef)];
            rest.extend(t.factors.iter().copied().filter(|&x| x != f));
            inner.push(pool.product(&rest));
        } else {
            outer.push(id);
        }
    }
    let inner = factor(pool, &inner);
    outer.push(pool.mul(f, inner));
    if outer.len() == 1 {
        return outer[0];
    }
    factor(pool, &outer)
}

/// `t` as a coefficient times factors (a number has no factors).
fn term(pool: &Pool, t: Id) -> Term {
    match pool.node(t) {
        Node::Num(n) => Term {
            coef: *n,
            factors: Vec::new(),
        },
        Node::Mul(k) => match pool.as_num(k[0]) {
            Some(coef) => Term {
                coef,
                factors: k[1..].to_vec(),
            },
            None => Term {
                coef: Num::ONE,
                factors: k.to_vec(),
            },
        },
        _ => Term {
            coef: Num::ONE,
            factors: vec![t],
        },
    }
}

/// The factor whose taking out saves the most, if any saves: taking `f` out of `k` terms
/// saves one multiplication in each term that is more than `±f` and costs one.
fn best_factor(terms: &[Term]) -> Option<Id> {
    let mut saved: FxMap<Id, usize> = FxMap::default();
    for t in terms {
        let more_than_f = t.factors.len() >= 2 || (t.coef != Num::ONE && t.coef != Num::NEG_ONE);
        if more_than_f {
            for &f in &t.factors {
                *saved.entry(f).or_default() += 1;
            }
        }
    }
    saved
        .into_iter()
        .filter(|&(_, k)| k >= 2)
        .max_by_key(|&(f, k)| (k, std::cmp::Reverse(f)))
        .map(|(f, _)| f)
}

#[cfg(test)]
mod tests {
    use super::super::cse::cse;
    use super::super::pool::Sym;
    use super::*;
    use crate::tape::op_count;

    #[test]
    fn a_shared_factor_comes_out_of_the_sum() {
        // p x + 9.81 p y  →  p (x + 9.81 y): 3 operations instead of 4
        let mut p = Pool::new();
        let [m, x, y] = [Sym::Param(0), Sym::Coord(0), Sym::Coord(1)].map(|s| p.sym(s));
        let g = p.num(9.81);
        let a = p.mul(m, x);
        let b = p.product(&[g, m, y]);
        let e = p.add(a, b);
        assert_eq!(op_count(&p, &[e]).total(), 4);
        let c = cse(&mut p, &[e], 1);
        assert!(c.defs.is_empty());
        let gy = p.mul(g, y);
        let inner = p.add(x, gy);
        let want = p.mul(m, inner);
        assert_eq!(c.roots[0], want);
        assert_eq!(op_count(&p, &c.roots).total(), 3);
    }

    #[test]
    fn a_factor_that_would_leave_bare_terms_stays() {
        // x + x y: taking x out gives x (1 + y), no cheaper
        let mut p = Pool::new();
        let [x, y] = [Sym::Coord(0), Sym::Coord(1)].map(|s| p.sym(s));
        let xy = p.mul(x, y);
        let e = p.add(x, xy);
        let c = cse(&mut p, &[e], 1);
        assert_eq!(c.roots[0], e);
    }
}
