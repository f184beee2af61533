//! Canonical sums: flattening, like-term collection, constant folding, negation and the
//! Pythagorean identity.

use super::hash::FxMap;
use super::num::Num;
use super::pool::{Id, Node, ONE, Pool, ZERO};
use modeldsl::Func;
use std::ops::{Add as _, Mul as _, Neg as _};

impl Pool {
    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        // x + 0 = x
        if a == ZERO {
            return b;
        }
        if b == ZERO {
            return a;
        }
        self.sum(&[a, b])
    }

    /// `a - b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// `-a`.
    pub fn neg(&mut self, a: Id) -> Id {
        let (c, r) = self.coef_rest(a);
        self.scaled(c.neg(), r)
    }

    /// `c * rest` in canonical form (a coefficient `rest` carries is folded into `c`).
    pub fn scaled(&mut self, c: Num, rest: Id) -> Id {
        // 0 * x = 0
        if c.is_zero() {
            return ZERO;
        }
        // c * 1 = c
        if rest == ONE {
            return self.constant(c);
        }
        // c * (k x) = (c k) x: `rest` may carry a coefficient of its own
        let (k, bare) = self.coef_rest(rest);
        if !k.is_one() {
            return self.scaled(c.mul(k), bare);
        }
        // 1 * x = x
        if c.is_one() {
            return rest;
        }
        match self.node(rest) {
            // c * (a + b) = c*a + c*b  (numbers distribute over sums, so -(a-b) = b-a)
            Node::Add(terms) => {
                let terms = terms.clone();
                let scaled: Vec<Id> = terms
                    .iter()
                    .map(|&t| {
                        let (k, r) = self.coef_rest(t);
                        self.scaled(c.mul(k), r)
                    })
                    .collect();
                self.sum(&scaled)
            }
            Node::Mul(f) => {
                let f = f.clone();
                let mut v = Vec::with_capacity(f.len() + 1);
                let cid = self.constant(c);
                v.push(cid);
                v.extend_from_slice(&f);
                self.intern(Node::Mul(v.into()))
            }
            _ => {
                let cid = self.constant(c);
                self.intern(Node::Mul(Box::new([cid, rest])))
            }
        }
    }

    /// The sum of `terms`, flattened, with like terms collected (`2x + 3x = 5x`),
    /// numbers folded and `c*sin(x)^2 + c*cos(x)^2 = c` applied.
    pub fn sum(&mut self, terms: &[Id]) -> Id {
        let mut constant = Num::ZERO;
        let mut parts: Vec<(Id, Num)> = Vec::with_capacity(terms.len() + 4);
        for &t in terms {
            match self.node(t) {
                // (a + b) + c = a + b + c
                Node::Add(kids) => {
                    for &k in kids.iter() {
                        let (c, r) = self.coef_rest(k);
                        if r == ONE {
                            constant = constant.add(c);
                        } else {
                            parts.push((r, c));
                        }
                    }
                }
                _ => {
                    let (c, r) = self.coef_rest(t);
                    if r == ONE {
                        constant = constant.add(c);
                    } else {
                        parts.push((r, c));
                    }
                }
            }
        }
        loop {
            // a*x + b*x = (a+b)*x ; the sort is adaptive, so merging sorted sums is linear
            parts.sort_by_key(|p| p.0);
            let mut merged: Vec<(Id, Num)> = Vec::with_capacity(parts.len());
            for (r, c) in parts.drain(..) {
                match merged.last_mut() {
                    Some(last) if last.0 == r => last.1 = last.1.add(c),
                    _ => merged.push((r, c)),
                }
            }
            // 0*x = 0 (drop cancelled terms)
            merged.retain(|p| !p.1.is_zero());
            parts = merged;
            match self.pythagoras(&mut parts) {
                Some(extra) => constant = constant.add(extra),
                None => break,
            }
        }
        if parts.is_empty() {
            return self.constant(constant);
        }
        if parts.len() == 1 && constant.is_zero() {
            return self.scaled(parts[0].1, parts[0].0);
        }
        let mut kids = Vec::with_capacity(parts.len() + 1);
        if !constant.is_zero() {
            kids.push(self.constant(constant));
        }
        for (r, c) in parts {
            kids.push(self.scaled(c, r));
        }
        self.intern(Node::Add(kids.into()))
    }

    /// `c*m*sin(x)^2 + c*m*cos(x)^2 = c*m`: replaces such pairs in the collected `parts`.
    /// Returns `None` if nothing changed, else the constant part of the replacements
    /// (non-constant replacements are pushed back onto `parts`, unsorted).
    fn pythagoras(&mut self, parts: &mut Vec<(Id, Num)>) -> Option<Num> {
        // Cheap pre-check: the sum must contain both a sin² and a cos² factor.
        let (mut has_s, mut has_c) = (false, false);
        for &(r, _) in parts.iter() {
            self.for_each_square_trig(r, |f, _, _| match f {
                Func::Sin => has_s = true,
                _ => has_c = true,
            });
        }
        if !(has_s && has_c) {
            return None;
        }
        // key (is_sin, x, other factors, coef) -> term index
        let mut sin_terms: FxMap<(Id, Id, Num), usize> = FxMap::default();
        let mut cos_terms: Vec<((Id, Id, Num), usize)> = Vec::new();
        for (i, &(r, c)) in parts.iter().enumerate() {
            let mut found = Vec::new();
            self.for_each_square_trig(r, |f, x, pos| found.push((f, x, pos)));
            for (f, x, pos) in found {
                let others = self.without_factor(r, pos);
                if f == Func::Sin {
                    sin_terms.entry((x, others, c)).or_insert(i);
                } else {
                    cos_terms.push(((x, others, c), i));
                }
            }
        }
        let mut used = vec![false; parts.len()];
        let mut replaced: Vec<(Id, Num)> = Vec::new();
        for (key, ci) in cos_terms {
            if let Some(&si) = sin_terms.get(&key)
                && !used[si]
                && !used[ci]
                && si != ci
            {
                used[si] = true;
                used[ci] = true;
                replaced.push((key.1, key.2));
            }
        }
        if replaced.is_empty() {
            return None;
        }
        let mut i = 0;
        parts.retain(|_| {
            i += 1;
            !used[i - 1]
        });
        let mut constant = Num::ZERO;
        for (m, c) in replaced {
            let kids: Vec<Id> = match self.node(m) {
                Node::Add(k) => k.to_vec(),
                _ => vec![m],
            };
            for k in kids {
                let (kc, kr) = self.coef_rest(k);
                if kr == ONE {
                    constant = constant.add(c.mul(kc));
                } else {
                    parts.push((kr, c.mul(kc)));
                }
            }
        }
        Some(constant)
    }

    /// Calls `f(func, x, position)` for each factor `sin(x)^2` / `cos(x)^2` of the
    /// coefficient-free term `r` (position `usize::MAX` if `r` is that factor itself).
    fn for_each_square_trig(&self, r: Id, mut f: impl FnMut(Func, Id, usize)) {
        let mut check = |id: Id, pos: usize| {
            if let Node::Pow(b, e) = self.node(id)
                && self.as_num(*e).and_then(Num::as_int) == Some(2)
                && let Node::Call(func @ (Func::Sin | Func::Cos), a) = self.node(*b)
            {
                f(*func, a[0], pos);
            }
        };
        match self.node(r) {
            Node::Mul(fs) => {
                for (i, &x) in fs.iter().enumerate() {
                    check(x, i);
                }
            }
            _ => check(r, usize::MAX),
        }
    }

    /// The coefficient-free term `r` without its factor at `pos` (see above).
    fn without_factor(&mut self, r: Id, pos: usize) -> Id {
        if pos == usize::MAX {
            return ONE;
        }
        let Node::Mul(fs) = self.node(r) else {
            return ONE;
        };
        let rest: Vec<Id> = fs
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != pos)
            .map(|(_, &x)| x)
            .collect();
        if rest.len() == 1 {
            rest[0]
        } else {
            self.intern(Node::Mul(rest.into()))
        }
    }
}
