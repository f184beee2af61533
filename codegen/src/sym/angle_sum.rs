//! The angle-sum identities, applied inside a sum: two terms that differ only in a
//! product of sines and cosines of the same two angles become one term,
//! `c R cos a cos b − c R sin a sin b = c R cos(a + b)` (and `cos(a − b)`,
//! `sin(a ± b)` likewise). A chain of rotations about one axis, composed as matrix
//! products, so gets back its absolute angles, and `cos²(a+b) + sin²(a+b) = 1` can fire.

use super::num::Num;
use super::pool::{Id, Node, Pool};
use modeldsl::Func;

/// Sums with more terms than this are not searched for pairs (the search is quadratic).
const MAX_TERMS: usize = 64;

/// A sine or cosine factor of a term, by its argument.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Trig {
    Sin(Id),
    Cos(Id),
}

/// The arguments `(a, b)` of a product `sin a cos b`, in either order.
fn sin_cos(t: [Trig; 2]) -> Option<(Id, Id)> {
    match t {
        [Trig::Sin(a), Trig::Cos(b)] | [Trig::Cos(b), Trig::Sin(a)] => Some((a, b)),
        _ => None,
    }
}

impl Pool {
    /// `sum` with every pair of terms that an angle-sum identity joins replaced by its
    /// single term, repeatedly; `sum` itself when no pair joins.
    pub(crate) fn join_angles(&mut self, sum: Id) -> Id {
        let mut cur = sum;
        'join: loop {
            let Node::Add(terms) = self.node(cur).clone() else {
                return cur;
            };
            if terms.len() > MAX_TERMS {
                return cur;
            }
            for i in 0..terms.len() {
                for j in i + 1..terms.len() {
                    if let Some(t) = self.angle_pair(terms[i], terms[j]) {
                        let mut out: Vec<Id> = terms
                            .iter()
                            .enumerate()
                            .filter(|&(k, _)| k != i && k != j)
                            .map(|(_, &x)| x)
                            .collect();
                        out.push(t);
                        cur = self.sum(&out);
                        continue 'join;
                    }
                }
            }
            return cur;
        }
    }

    fn trig(&self, f: Id) -> Option<Trig> {
        match self.node(f) {
            Node::Call(Func::Sin, a) if a.len() == 1 => Some(Trig::Sin(a[0])),
            Node::Call(Func::Cos, a) if a.len() == 1 => Some(Trig::Cos(a[0])),
            _ => None,
        }
    }

    fn factors_of(&self, rest: Id) -> Vec<Id> {
        match self.node(rest) {
            Node::Mul(k) => k.to_vec(),
            _ => vec![rest],
        }
    }

    /// The single term of `x + y` by an angle-sum identity, if there is one.
    fn angle_pair(&mut self, x: Id, y: Id) -> Option<Id> {
        let (cx, rx) = self.coef_rest(x);
        let (cy, ry) = self.coef_rest(y);
        if cx != cy && cx != -cy {
            return None;
        }
        let (fx, fy) = (self.factors_of(rx), self.factors_of(ry));
        let only = |a: &[Id], b: &[Id]| -> Vec<Id> {
            a.iter().copied().filter(|f| !b.contains(f)).collect()
        };
        let (ox, oy) = (only(&fx, &fy), only(&fy, &fx));
        if ox.len() != 2 || oy.len() != 2 {
            return None;
        }
        let tx = [self.trig(ox[0])?, self.trig(ox[1])?];
        let ty = [self.trig(oy[0])?, self.trig(oy[1])?];
        let common: Vec<Id> = fx.iter().copied().filter(|f| fy.contains(f)).collect();
        let same = cx == cy;
        let joined = self.joined(tx, ty, same)?;
        let (c, trig) = joined;
        // `trig` may carry a sign of its own (sin(−x) = −sin x): the product collects it
        // with the coefficient.
        let mut factors = common;
        factors.push(trig);
        factors.push(self.constant(c * cx));
        Some(self.product(&factors))
    }

    /// `coef · trig(a ± b)` for `X + s Y` where `X = tx[0] tx[1]`, `Y = ty[0] ty[1]` and
    /// `s = +1` when `same`, `−1` otherwise, as `(coef, trig node)`.
    fn joined(&mut self, tx: [Trig; 2], ty: [Trig; 2], same: bool) -> Option<(Num, Id)> {
        use Trig::{Cos, Sin};
        match (tx, ty) {
            // cos a cos b ∓ sin a sin b = cos(a ± b)
            ([Cos(a), Cos(b)], [Sin(c), Sin(d)]) if (a, b) == (c, d) || (a, b) == (d, c) => {
                Some((Num::ONE, self.cos_of(a, b, !same)))
            }
            ([Sin(c), Sin(d)], [Cos(a), Cos(b)]) if (a, b) == (c, d) || (a, b) == (d, c) => {
                // s (cos a cos b) + sin a sin b, scaled by s: s (cos a cos b + s sin a sin b)
                let sign = if same { Num::ONE } else { Num::NEG_ONE };
                Some((sign, self.cos_of(a, b, !same)))
            }
            // sin a cos b ± cos a sin b = sin(a ± b)
            _ => {
                let (Some((a, b)), Some((b2, a2))) = (sin_cos(tx), sin_cos(ty)) else {
                    return None;
                };
                if a != a2 || b != b2 || a == b {
                    return None;
                }
                let d = if same { self.add(a, b) } else { self.sub(a, b) };
                Some((Num::ONE, self.sin(d)))
            }
        }
    }

    /// `cos(a + b)` when `plus`, else `cos(a − b)`.
    fn cos_of(&mut self, a: Id, b: Id, plus: bool) -> Id {
        let d = if plus { self.add(a, b) } else { self.sub(a, b) };
        self.cos(d)
    }
}

#[cfg(test)]
mod tests {
    use super::super::pool::Sym;
    use super::*;

    /// True if no product below `e` has more than one numeric factor.
    fn one_coefficient_each(p: &Pool, e: Id) -> bool {
        super::super::walk::postorder(p, &[e])
            .iter()
            .all(|&n| match p.node(n) {
                Node::Mul(k) => k.iter().filter(|&&f| p.as_num(f).is_some()).count() <= 1,
                _ => true,
            })
    }

    #[test]
    fn a_joined_sine_of_a_negative_difference_keeps_one_coefficient() {
        // 3 m (sin b cos a − cos b sin a) = 3 m sin(b − a) = −3 m sin(a − b): the sine's
        // own sign meets the coefficient (it once gave a product with two numbers).
        let mut p = Pool::new();
        let (a, b, m) = (
            p.sym(Sym::Coord(0)),
            p.sym(Sym::Coord(1)),
            p.sym(Sym::Param(0)),
        );
        let (sa, ca, sb, cb) = (p.sin(a), p.cos(a), p.sin(b), p.cos(b));
        let three = p.int(3);
        let x = p.product(&[three, m, sb, ca]);
        let y = p.product(&[three, m, cb, sa]);
        let e = p.sub(x, y);
        let joined = p.join_angles(e);
        let d = p.sub(b, a);
        let sd = p.sin(d);
        let want = p.product(&[three, m, sd]);
        assert_eq!(joined, want);
        assert!(one_coefficient_each(&p, joined));
    }
}
