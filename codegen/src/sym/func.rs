//! Canonical function calls: numeric folding, parity (`sin(-x) = -sin(x)`,
//! `cos(-x) = cos(x)`, `sign(-x) = -sign(x)`), inverse pairs, and the branch functions'
//! identities (`max(a, a) = a`, a conditional with numeric sides picks its branch).
//!
//! The branch functions (`abs`, `min`, `max`, `sign`, the conditional) are opaque calls
//! to every other pass: nothing distributes over them or moves a factor through them,
//! except the exact `|c x| = |c| |x|` and `sign(c x) = sign(c) sign(x)` for a number `c`.

use super::num::Num;
use super::pool::{Id, Node, Pool};
use modeldsl::{Cmp, Func};

impl Pool {
    /// `f(args)`; `args.len()` must equal `f.arity()` (a mismatch is a caller bug and
    /// panics).
    pub fn call(&mut self, f: Func, args: &[Id]) -> Id {
        assert_eq!(
            args.len(),
            f.arity(),
            "{} takes {} argument(s)",
            f.name(),
            f.arity()
        );
        // f(numbers) folds to a number when the result is finite
        if let Some(vals) = args
            .iter()
            .map(|&a| self.as_f64(a))
            .collect::<Option<Vec<f64>>>()
        {
            let v = f.apply(&vals);
            if v.is_finite() {
                return self.num(v);
            }
        }
        let a = args[0];
        match f {
            // sqrt(x) = x^(1/2)
            Func::Sqrt => {
                let half = self.constant(Num::Rat(1, 2));
                return self.pow(a, half);
            }
            // odd functions: f(-x) = -f(x)
            Func::Sin | Func::Tan | Func::Asin | Func::Atan | Func::Atan2 | Func::Sign
                if self.is_negative(a) =>
            {
                let na = self.neg(a);
                let mut new_args = args.to_vec();
                new_args[0] = na;
                let inner = self.call(f, &new_args);
                return self.neg(inner);
            }
            // even functions: f(-x) = f(x)
            Func::Cos | Func::Abs if self.is_negative(a) => {
                let na = self.neg(a);
                return self.call(f, &[na]);
            }
            Func::Abs => {
                let (c, r) = self.coef_rest(a);
                // |c x| = |c| |x|
                if !c.is_one() {
                    let inner = self.call(Func::Abs, &[r]);
                    return self.scaled(c.abs(), inner);
                }
                // ||x|| = |x|
                if matches!(self.node(a), Node::Call(Func::Abs, _)) {
                    return a;
                }
            }
            Func::Sign | Func::Min | Func::Max | Func::If(_) => {
                if let Some(r) = self.branch(f, args) {
                    return r;
                }
            }
            // exp(ln x) = x
            Func::Exp => {
                if let Node::Call(Func::Ln, x) = self.node(a) {
                    return x[0];
                }
            }
            // ln(exp x) = x
            Func::Ln => {
                if let Node::Call(Func::Exp, x) = self.node(a) {
                    return x[0];
                }
            }
            _ => {}
        }
        self.intern(Node::Call(f, args.into()))
    }

    /// The identities of `sign`, `min`, `max` and the conditional, if one applies.
    fn branch(&mut self, f: Func, args: &[Id]) -> Option<Id> {
        let a = args[0];
        match f {
            Func::Sign => {
                let (c, r) = self.coef_rest(a);
                // sign(c x) = sign(c) sign(x) for a number c > 0 (c < 0 is the odd rule)
                if !c.is_one() {
                    return Some(self.call(Func::Sign, &[r]));
                }
                // sign(sign(x)) = sign(x)
                if matches!(self.node(a), Node::Call(Func::Sign, _)) {
                    return Some(a);
                }
                None
            }
            // min(a, a) = max(a, a) = a
            Func::Min | Func::Max => (a == args[1]).then_some(a),
            Func::If(cmp) => {
                let (then, otherwise) = (args[2], args[3]);
                // if(c, x, x) = x
                if then == otherwise {
                    return Some(then);
                }
                // numeric sides: the branch the comparison picks
                let (l, r) = (self.as_f64(a)?, self.as_f64(args[1])?);
                Some(if cmp.holds(l, r) { then } else { otherwise })
            }
            _ => None,
        }
    }

    /// `min(a, b)`.
    pub fn min(&mut self, a: Id, b: Id) -> Id {
        self.call(Func::Min, &[a, b])
    }

    /// `max(a, b)`.
    pub fn max(&mut self, a: Id, b: Id) -> Id {
        self.call(Func::Max, &[a, b])
    }

    /// `sign(a)`: -1, 0 or 1.
    pub fn sign(&mut self, a: Id) -> Id {
        self.call(Func::Sign, &[a])
    }

    /// The conditional `if(l OP r, then, otherwise)`.
    pub fn cond(&mut self, cmp: Cmp, l: Id, r: Id, then: Id, otherwise: Id) -> Id {
        self.call(Func::If(cmp), &[l, r, then, otherwise])
    }

    /// `sin(a)`.
    pub fn sin(&mut self, a: Id) -> Id {
        self.call(Func::Sin, &[a])
    }

    /// `cos(a)`.
    pub fn cos(&mut self, a: Id) -> Id {
        self.call(Func::Cos, &[a])
    }

    /// `sqrt(a)` (stored as `a^(1/2)`).
    pub fn sqrt(&mut self, a: Id) -> Id {
        self.call(Func::Sqrt, &[a])
    }
}
