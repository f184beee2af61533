//! Shared sub-products and sub-sums: after [`super::cse`] has named the identical nodes, a
//! pair of factors that several products have in common (`m l` in `m l cos a` and
//! `m l u²`), or a pair of terms that several sums have in common, is named once and the
//! products or sums use the name, most frequent pair first. Each name costs one operation
//! and saves one in every product or sum that uses it.

use std::collections::HashMap;

use super::cse::Cse;
use super::hash::FxMap;
use super::pool::{Id, Node, Pool, Sym};
use super::walk::postorder;

/// Pairs are searched among the products' first factors only, up to this many per
/// product (the search is quadratic in it).
const MAX_FACTORS: usize = 12;

/// A factor pair, the smaller `Id` first.
type Pair = (Id, Id);

/// Whether a pair is of a product's factors or of a sum's terms.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum Kind {
    Product,
    Sum,
}

/// `c` with shared factor pairs of its products named, the definitions renumbered
/// consecutively from `first_var` in dependency order.
pub(crate) fn name_shared_products(pool: &mut Pool, mut c: Cse, first_var: u32) -> Cse {
    // Names made here start far above the CSE's own and are renumbered at the end.
    let mut next = first_var + c.defs.len() as u32 + 1_000_000;
    let mut originals: FxMap<u32, Id> = c
        .defs
        .iter()
        .map(|d| d.0)
        .zip(c.named.iter().copied())
        .collect();
    loop {
        let exprs: Vec<Id> = c
            .defs
            .iter()
            .map(|d| d.1)
            .chain(c.roots.iter().copied())
            .collect();
        let Some((kind, (a, b))) = best_pair(pool, &exprs) else {
            break;
        };
        let w = pool.sym(Sym::Var(next));
        let ab = match kind {
            Kind::Product => pool.mul(a, b),
            Kind::Sum => pool.add(a, b),
        };
        let mut new: FxMap<Id, Id> = FxMap::default();
        for n in postorder(pool, &exprs) {
            let node = pool.node(n).clone();
            let e = match &node {
                Node::Mul(k) | Node::Add(k)
                    if kind_of(&node) == Some(kind) && k.contains(&a) && k.contains(&b) =>
                {
                    let rest: Vec<Id> = k
                        .iter()
                        .filter(|&&f| f != a && f != b)
                        .map(|&f| new[&f])
                        .chain(std::iter::once(w))
                        .collect();
                    match kind {
                        Kind::Product => pool.product(&rest),
                        Kind::Sum => pool.sum(&rest),
                    }
                }
                _ if node.children().iter().any(|k| new[k] != *k) => {
                    pool.rebuild(&node, &|k| new[&k])
                }
                _ => n,
            };
            new.insert(n, e);
        }
        for d in &mut c.defs {
            d.1 = new[&d.1];
        }
        for r in &mut c.roots {
            *r = new[r];
        }
        // The definition goes right after the last definition it uses.
        let uses = pool.free_syms(ab);
        let at = c
            .defs
            .iter()
            .rposition(|d| uses.contains(&Sym::Var(d.0)))
            .map_or(0, |i| i + 1);
        c.defs.insert(at, (next, ab));
        let back: HashMap<Sym, Id> = originals.iter().map(|(&v, &n)| (Sym::Var(v), n)).collect();
        originals.insert(next, pool.subs(ab, &back));
        next += 1;
    }
    renumber(pool, c, &originals, first_var)
}

fn kind_of(node: &Node) -> Option<Kind> {
    match node {
        Node::Mul(_) => Some(Kind::Product),
        Node::Add(_) => Some(Kind::Sum),
        _ => None,
    }
}

/// The factor or term pair shared by the most products or sums of `exprs` (at least
/// two), if any.
fn best_pair(pool: &Pool, exprs: &[Id]) -> Option<(Kind, Pair)> {
    let mut counts: FxMap<(Kind, Pair), usize> = FxMap::default();
    for n in postorder(pool, exprs) {
        let node = pool.node(n);
        let (Some(kind), Node::Mul(k) | Node::Add(k)) = (kind_of(node), node) else {
            continue;
        };
        let f: Vec<Id> = k
            .iter()
            .copied()
            .filter(|&x| pool.as_num(x).is_none())
            .take(MAX_FACTORS)
            .collect();
        for i in 0..f.len() {
            for j in i + 1..f.len() {
                let pair = (f[i].min(f[j]), f[i].max(f[j]));
                *counts.entry((kind, pair)).or_default() += 1;
            }
        }
    }
    counts
        .into_iter()
        .filter(|&(_, k)| k >= 2)
        .max_by_key(|&(p, k)| (k, std::cmp::Reverse(p)))
        .map(|(p, _)| p)
}

/// `c` with its definitions numbered `first_var, first_var + 1, …` in their order.
fn renumber(pool: &mut Pool, c: Cse, originals: &FxMap<u32, Id>, first_var: u32) -> Cse {
    let map: HashMap<Sym, Id> = c
        .defs
        .iter()
        .enumerate()
        .map(|(i, d)| (Sym::Var(d.0), pool.sym(Sym::Var(first_var + i as u32))))
        .collect();
    let exprs: Vec<Id> = c
        .defs
        .iter()
        .map(|d| d.1)
        .chain(c.roots.iter().copied())
        .collect();
    let renamed = pool.subs_many(&exprs, &map);
    let (defs, roots) = renamed.split_at(c.defs.len());
    Cse {
        defs: defs
            .iter()
            .enumerate()
            .map(|(i, &e)| (first_var + i as u32, e))
            .collect(),
        roots: roots.to_vec(),
        named: c.defs.iter().map(|d| originals[&d.0]).collect(),
    }
}
