//! Switching functions: where a right-hand side with branches changes branch.
//!
//! Every branch function has one: the argument `x` of `sign(x)` and `abs(x)`, `a - b` of
//! `min(a, b)` and `max(a, b)`, `l - r` of a conditional `if(l OP r, x, y)`. The
//! function's branch can change only where its switching function changes sign, so an
//! integrator that ends its steps at those sign changes never steps over a switch.

use super::hash::FxSet;
use super::pool::{Id, Node, Pool};
use super::walk::postorder;
use modeldsl::Func;

impl Pool {
    /// The switching functions of the branch functions in `roots`, each once: in the
    /// order a post-order walk over `roots` meets the branch points (inner ones first),
    /// each with the sign that makes its leading coefficient positive (`b - a` and
    /// `a - b` are one switching function). Numeric ones (branches that never switch) are
    /// left out.
    pub fn switching_functions(&mut self, roots: &[Id]) -> Vec<Id> {
        let mut out = Vec::new();
        let mut seen = FxSet::default();
        for n in postorder(self, roots) {
            let Node::Call(f, args) = self.node(n) else {
                continue;
            };
            let (f, args) = (*f, args.clone());
            let g = match f {
                Func::Abs | Func::Sign => args[0],
                Func::Min | Func::Max | Func::If(_) => self.sub(args[0], args[1]),
                _ => continue,
            };
            let g = if self.is_negative(g) { self.neg(g) } else { g };
            if self.as_num(g).is_none() && seen.insert(g) {
                out.push(g);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::pool::Sym;
    use super::*;
    use modeldsl::Cmp;

    #[test]
    fn one_switching_function_per_branch_point() {
        let mut p = Pool::new();
        let (x, y) = (p.sym(Sym::Coord(0)), p.sym(Sym::Speed(0)));
        let k = p.sym(Sym::Param(0));
        let zero = p.zero();
        // max(0, -x) + min(y, x) * sign(y) + if(y > x, |x|, 2) + max(x, 0) + sin(x)
        let nx = p.neg(x);
        let a = p.max(zero, nx);
        let b = p.min(y, x);
        let s = p.sign(y);
        let bs = p.mul(b, s);
        let ax = p.call(Func::Abs, &[x]);
        let two = p.int(2);
        let c = p.cond(Cmp::Gt, y, x, ax, two);
        let d = p.max(x, zero);
        let sx = p.sin(x);
        let ks = p.call(Func::Sign, &[k]);
        let e = p.sum(&[a, bs, c, d, sx, ks]);
        let g = p.switching_functions(&[e]);
        // `max(0, -x)`, `|x|` and `max(x, 0)` all switch at x = 0; `min(y, x)` and the
        // conditional both at y = x; `sign(y)` at y = 0; `sign(k)` at k = 0
        // `y - x` or `x - y`, whichever leads with a positive coefficient
        let ymx = p.sub(y, x);
        let ymx = if p.is_negative(ymx) { p.neg(ymx) } else { ymx };
        let mut want = vec![x, ymx, y, k];
        let mut got = g.clone();
        got.sort();
        want.sort();
        assert_eq!(got, want);
        // a pure number never switches
        let three = p.int(3);
        let m = p.max(two, three);
        assert!(p.switching_functions(&[m]).is_empty());
    }
}
