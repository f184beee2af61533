//! Shared sub-products and sub-sums: after [`super::cse`] has named the identical nodes, a
//! pair of factors that several products have in common (`m l` in `m l cos a` and
//! `m l u²`), or a pair of terms that several sums have in common, is named once and the
//! products or sums use the name, most frequent pair first. Each name costs one operation
//! and saves one in every product or sum that uses it.
//!
//! The search is incremental (as in Re-Pair compression): every product and sum is read
//! once into a [`Site`], the pair counts are kept up to date as pairs are replaced, and a
//! priority queue hands out the most frequent pair; the expressions are rebuilt once at
//! the end. Its cost grows with the number of sites and the pairs they share, not with
//! the number of names times the size of the expressions.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, HashSet};

use super::cse::Cse;
use super::hash::FxMap;
use super::pool::{Id, Node, Pool, Sym};
use super::walk::postorder;

/// Pairs are searched among a product's or sum's first operands only, up to this many
/// (the pairs of one site are quadratic in it); the rest stay as they are.
const MAX_FACTORS: usize = 12;

/// Whether a pair is of a product's factors or of a sum's terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum Kind {
    Product,
    Sum,
}

/// A pair of operands of one kind, the smaller `Id` first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
struct Pair {
    kind: Kind,
    low: Id,
    high: Id,
}

impl Pair {
    fn new(kind: Kind, a: Id, b: Id) -> Pair {
        Pair {
            kind,
            low: a.min(b),
            high: a.max(b),
        }
    }
}

/// One product or sum of the expressions, as the pair search sees it.
struct Site {
    /// The node it was read from.
    node: Id,
    kind: Kind,
    /// Operands the search leaves alone: numbers, and those past [`MAX_FACTORS`].
    fixed: Vec<Id>,
    /// Operands pairs are counted among; named pairs are replaced by their name here.
    live: Vec<Id>,
}

/// A named pair: `Var(var) := low ∘ high`, with the operands as the sites hold them.
struct Named {
    var: u32,
    pair: Pair,
}

/// The pair counts with a priority queue over them (stale entries are skipped on pop).
#[derive(Default)]
struct Counts {
    count: FxMap<Pair, u32>,
    queue: BinaryHeap<(u32, Reverse<Pair>)>,
}

impl Counts {
    fn increment(&mut self, pair: Pair) {
        let k = self.count.entry(pair).or_default();
        *k += 1;
        if *k >= 2 {
            self.queue.push((*k, Reverse(pair)));
        }
    }

    fn decrement(&mut self, pair: Pair) {
        if let Some(k) = self.count.get_mut(&pair) {
            *k = k.saturating_sub(1);
        }
    }

    /// The pair shared by the most sites (at least two), the smallest first among equals.
    fn pop_best(&mut self) -> Option<Pair> {
        while let Some((k, Reverse(pair))) = self.queue.pop() {
            let now = self.count.get(&pair).copied().unwrap_or(0);
            if now == k && k >= 2 {
                return Some(pair);
            }
            // A count that fell since it was queued is queued again at its new value.
            if now < k && now >= 2 {
                self.queue.push((now, Reverse(pair)));
            }
        }
        None
    }
}

/// `c` with shared factor pairs of its products and term pairs of its sums named, the
/// definitions renumbered consecutively from `first_var` in dependency order.
pub(crate) fn name_shared_products(pool: &mut Pool, mut c: Cse, first_var: u32) -> Cse {
    let exprs = c.exprs();
    let order = postorder(pool, &exprs);
    let mut sites = read_sites(pool, &order);
    // Names made here start far above the CSE's own and are renumbered at the end.
    let first_pair_var = first_var + c.defs.len() as u32 + 1_000_000;
    let named = replace_pairs(pool, &mut sites, first_pair_var);
    if named.is_empty() {
        return c;
    }
    let new = rebuild(pool, &order, &sites);
    for d in &mut c.defs {
        d.1 = new[&d.1];
    }
    for r in &mut c.roots {
        *r = new[r];
    }
    let mut originals: HashMap<Sym, Id> = c
        .defs
        .iter()
        .zip(&c.named)
        .map(|(d, &n)| (Sym::Var(d.0), n))
        .collect();
    // An operand is an original node (rebuilt) or an earlier pair's name; once rebuilt,
    // an operand may also hold pairs named after its own, so the definitions go in in
    // the order of their dependencies, each right after the last definition it uses.
    let mapped = |x: Id| new.get(&x).copied().unwrap_or(x);
    let mut pending: Vec<(u32, Id)> = named
        .iter()
        .map(|pair| {
            let (a, b) = (mapped(pair.pair.low), mapped(pair.pair.high));
            (pair.var, combine(pool, pair.pair.kind, a, b))
        })
        .collect();
    let pair_vars: HashSet<Sym> = named.iter().map(|n| Sym::Var(n.var)).collect();
    let mut placed: HashSet<Sym> = HashSet::new();
    while !pending.is_empty() {
        let before = pending.len();
        let mut k = 0;
        while k < pending.len() {
            let (var, ab) = pending[k];
            let uses = pool.free_syms(ab);
            if uses
                .iter()
                .any(|u| pair_vars.contains(u) && !placed.contains(u))
            {
                k += 1;
                continue;
            }
            let at = c
                .defs
                .iter()
                .rposition(|d| uses.contains(&Sym::Var(d.0)))
                .map_or(0, |i| i + 1);
            c.defs.insert(at, (var, ab));
            let original = pool.subs(ab, &originals);
            originals.insert(Sym::Var(var), original);
            placed.insert(Sym::Var(var));
            pending.remove(k);
        }
        assert!(
            pending.len() < before,
            "pair definitions cannot depend on each other in a cycle"
        );
    }
    renumber(pool, c, &originals, first_var)
}

/// `a + b` or `a b`.
fn combine(pool: &mut Pool, kind: Kind, a: Id, b: Id) -> Id {
    match kind {
        Kind::Product => pool.mul(a, b),
        Kind::Sum => pool.add(a, b),
    }
}

/// Every product and sum among `order`, its operands split into fixed and live ones.
fn read_sites(pool: &Pool, order: &[Id]) -> Vec<Site> {
    let mut sites = Vec::new();
    for &n in order {
        let (kind, operands) = match pool.node(n) {
            Node::Mul(k) => (Kind::Product, k),
            Node::Add(k) => (Kind::Sum, k),
            _ => continue,
        };
        let mut site = Site {
            node: n,
            kind,
            fixed: Vec::new(),
            live: Vec::new(),
        };
        for &x in operands.iter() {
            if pool.as_num(x).is_none() && site.live.len() < MAX_FACTORS {
                site.live.push(x);
            } else {
                site.fixed.push(x);
            }
        }
        sites.push(site);
    }
    sites
}

/// Names the most frequent pair and replaces it in every site that has it, until no pair
/// is shared by two sites; the names are `Var(first_var)`, `Var(first_var + 1)`, … in the
/// order made.
fn replace_pairs(pool: &mut Pool, sites: &mut [Site], first_var: u32) -> Vec<Named> {
    let mut counts = Counts::default();
    // The sites each (kind, operand) has been live in; checked again on use.
    let mut holders: FxMap<(Kind, Id), Vec<usize>> = FxMap::default();
    for (s, site) in sites.iter().enumerate() {
        for (i, &a) in site.live.iter().enumerate() {
            holders.entry((site.kind, a)).or_default().push(s);
            for &b in &site.live[i + 1..] {
                counts.increment(Pair::new(site.kind, a, b));
            }
        }
    }
    let mut named = Vec::new();
    while let Some(pair) = counts.pop_best() {
        let var = first_var + named.len() as u32;
        let w = pool.sym(Sym::Var(var));
        let (a, b) = (pair.low, pair.high);
        let mut with_both: Vec<usize> = holders[&(pair.kind, a)]
            .iter()
            .copied()
            .filter(|&s| sites[s].live.contains(&a) && sites[s].live.contains(&b))
            .collect();
        with_both.dedup();
        for &s in &with_both {
            let site = &mut sites[s];
            site.live.retain(|&x| x != a && x != b);
            counts.decrement(pair);
            for &x in &site.live {
                counts.decrement(Pair::new(pair.kind, a, x));
                counts.decrement(Pair::new(pair.kind, b, x));
                counts.increment(Pair::new(pair.kind, w, x));
            }
            site.live.push(w);
            holders.entry((pair.kind, w)).or_default().push(s);
        }
        named.push(Named { var, pair });
    }
    named
}

/// The new node of every node of `order` (children first), with the sites' operands as
/// the pair search left them.
fn rebuild(pool: &mut Pool, order: &[Id], sites: &[Site]) -> FxMap<Id, Id> {
    let site_of: FxMap<Id, usize> = sites.iter().enumerate().map(|(s, x)| (x.node, s)).collect();
    let mut new: FxMap<Id, Id> = FxMap::default();
    for &n in order {
        let node = pool.node(n).clone();
        let e = if let Some(&s) = site_of.get(&n) {
            let site = &sites[s];
            let operands: Vec<Id> = site
                .fixed
                .iter()
                .chain(&site.live)
                .map(|x| new.get(x).copied().unwrap_or(*x))
                .collect();
            if operands.len() == node.children().len()
                && operands
                    .iter()
                    .zip(node.children().iter())
                    .all(|(x, k)| x == k)
            {
                n
            } else {
                match site.kind {
                    Kind::Product => pool.product(&operands),
                    Kind::Sum => pool.sum(&operands),
                }
            }
        } else if node.children().iter().any(|k| new[k] != *k) {
            pool.rebuild(&node, &|k| new[&k])
        } else {
            n
        };
        new.insert(n, e);
    }
    new
}

/// `c` with its definitions numbered `first_var, first_var + 1, …` in their order.
fn renumber(pool: &mut Pool, c: Cse, originals: &HashMap<Sym, Id>, first_var: u32) -> Cse {
    let map: HashMap<Sym, Id> = c
        .defs
        .iter()
        .enumerate()
        .map(|(i, d)| (Sym::Var(d.0), pool.sym(Sym::Var(first_var + i as u32))))
        .collect();
    let exprs = c.exprs();
    let renamed = pool.subs_many(&exprs, &map);
    let (defs, roots) = renamed.split_at(c.defs.len());
    Cse {
        defs: defs
            .iter()
            .enumerate()
            .map(|(i, &e)| (first_var + i as u32, e))
            .collect(),
        roots: roots.to_vec(),
        named: c.defs.iter().map(|d| originals[&Sym::Var(d.0)]).collect(),
    }
}
