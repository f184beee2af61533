//! The intermediate variables of a model's equations, named once for every document.
//!
//! The generated Rust and the Markdown document print the same [`Intermediates`]: an
//! intermediate has the same number in both (`z12` in Rust, `z_{12}` in LaTeX, see
//! [`super::names`]), so the two documents of one model can be read side by side.
//!
//! Two passes of common-subexpression elimination, because the generated module
//! evaluates them in two functions: the dynamics (kinematical equations, the mass
//! matrix's upper triangle row by row, the forcing) are `z_1 … z_K`; the outputs, which
//! the module evaluates on their own, are shown as `z_{K+1}, …`. In the pool the
//! outputs' pass numbers its variables from 1 again (reusing the `Var` symbols of the
//! dynamics): the order of the terms of every printed sum follows the pool's node order,
//! so this keeps the generated outputs' floating-point operations in the order they have
//! always had. Print an output expression with [`Intermediates::output_namer`]. Further
//! expressions (the document's kinematics) are written with the dynamics' names by
//! [`Intermediates::rewrite`], which adds no new ones.

use std::collections::HashMap;

use crate::kane::Equations;
use crate::sym::walk::postorder;
use crate::sym::{Cse, Id, Pool, Sym, cse};

/// The intermediate variables of one model's equations and the equations rewritten in
/// terms of them; every expression lives in [`Intermediates::pool`].
#[derive(Clone, Debug)]
pub struct Intermediates {
    /// The equations' pool, with the intermediates' definitions added.
    pub pool: Pool,
    /// The dynamics' definitions and rewritten roots: `qdot`, the mass matrix's upper
    /// triangle row by row, the forcing.
    dynamics: Cse,
    /// The outputs' definitions (numbered after the dynamics') and rewritten outputs.
    outputs: Cse,
    /// Number of speeds.
    n: usize,
    /// Each named node of the dynamics → its `Var` symbol.
    names: HashMap<Id, Id>,
}

/// The index of mass-matrix entry `(r, s)`, `r ≤ s`, among the upper triangle's entries
/// listed row by row.
fn upper_index(n: usize, r: usize, s: usize) -> usize {
    r * n - r * (r + 1) / 2 + s
}

impl Intermediates {
    /// Names the common subexpressions of `eq`'s dynamics and outputs.
    pub fn of(eq: &Equations) -> Intermediates {
        let mut pool = eq.pool.clone();
        let n = eq.model.speeds.len();
        let mut roots = eq.qdot.clone();
        for r in 0..n {
            roots.extend_from_slice(&eq.mass[r][r..]);
        }
        roots.extend_from_slice(&eq.forcing);
        let roots = pool.split_trig_sums(&roots);
        let dynamics = cse(&mut pool, &roots, 1);
        let outputs = cse(&mut pool, &eq.outputs, 1);
        let names = dynamics
            .named
            .iter()
            .zip(&dynamics.defs)
            .map(|(&node, &(v, _))| (node, pool.sym(Sym::Var(v))))
            .collect();
        Intermediates {
            pool,
            dynamics,
            outputs,
            n,
            names,
        }
    }

    /// The dynamics' definitions `(k, expr)`: `z_k := expr`, in dependency order.
    pub fn dynamics_defs(&self) -> &[(u32, Id)] {
        &self.dynamics.defs
    }

    /// The outputs' definitions `(k, expr)` in the pool's numbering (from 1; shown as
    /// `z_{K+k}`, see [`Intermediates::output_number`]); print them, and the outputs, with
    /// [`Intermediates::output_namer`].
    pub fn output_defs(&self) -> &[(u32, Id)] {
        &self.outputs.defs
    }

    /// The number an output intermediate `Var(k)` is shown with: after the dynamics'.
    pub fn output_number(&self, k: u32) -> u32 {
        k + self.dynamics.defs.len() as u32
    }

    /// The symbol to print for `s` in an output expression: `Var(k)` becomes the
    /// `Var` of its shown number, every other symbol is itself.
    pub fn output_namer(&self) -> impl Fn(Sym) -> Sym + '_ {
        move |s| match s {
            Sym::Var(k) => Sym::Var(self.output_number(k)),
            s => s,
        }
    }

    /// The kinematical equations: the rate of the free coordinate of each speed.
    pub fn qdot(&self) -> &[Id] {
        &self.dynamics.roots[..self.n]
    }

    /// Mass-matrix entry `(r, s)` (symmetric: either order).
    pub fn mass(&self, r: usize, s: usize) -> Id {
        let (r, s) = if r <= s { (r, s) } else { (s, r) };
        self.dynamics.roots[self.n + upper_index(self.n, r, s)]
    }

    /// The forcing vector.
    pub fn forcing(&self) -> &[Id] {
        let start = self.n + self.n * (self.n + 1) / 2;
        &self.dynamics.roots[start..]
    }

    /// The outputs, in model order.
    pub fn outputs(&self) -> &[Id] {
        &self.outputs.roots
    }

    /// `e` written with the dynamics' intermediates wherever it contains a node they
    /// name; no new intermediate is introduced.
    pub fn rewrite(&mut self, e: Id) -> Id {
        let mut new: HashMap<Id, Id> = HashMap::new();
        for n in postorder(&self.pool, &[e]) {
            let out = match self.names.get(&n) {
                Some(&v) => v,
                None => {
                    let node = self.pool.node(n).clone();
                    if node.children().iter().any(|c| new[c] != *c) {
                        self.pool.rebuild(&node, &|c| new[&c])
                    } else {
                        n
                    }
                }
            };
            new.insert(n, out);
        }
        new[&e]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sym::Node;

    fn equations(src: &str) -> Equations {
        let model = modeldsl::compile(src, "test.mdl").unwrap();
        crate::kane::derive(&model).unwrap()
    }

    const PENDULUM_CART: &str = include_str!("../../../models/pendulum_cart.mdl");

    #[test]
    fn entries_are_where_the_equations_put_them() {
        let eq = equations(PENDULUM_CART);
        let z = Intermediates::of(&eq);
        let n = eq.model.speeds.len();
        // Substituting the definitions back gives the equations' own values.
        let env = |s: Sym| match s {
            Sym::Coord(_) => 0.3,
            Sym::Speed(_) => -0.7,
            Sym::Param(i) => 1.0 + f64::from(i),
            _ => 0.0,
        };
        let eval = |e: Id, vals: &HashMap<u32, f64>| {
            z.pool.eval(e, &|s| match s {
                Sym::Var(k) => vals[&k],
                s => env(s),
            })
        };
        let mut vals: HashMap<u32, f64> = HashMap::new();
        for &(k, e) in z.dynamics_defs() {
            let v = eval(e, &vals);
            vals.insert(k, v);
        }
        let mut output_vals: HashMap<u32, f64> = HashMap::new();
        for &(k, e) in z.output_defs() {
            let v = eval(e, &output_vals);
            output_vals.insert(k, v);
        }
        // Named shared sub-products re-associate products: equal to rounding.
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        for r in 0..n {
            for s in 0..n {
                let want = eq.pool.eval(eq.mass[r][s], &env);
                let got = eval(z.mass(r, s), &vals);
                assert!(same(got, want), "M[{r}][{s}]: {got} vs {want}");
            }
            let (got, want) = (
                eval(z.forcing()[r], &vals),
                eq.pool.eval(eq.forcing[r], &env),
            );
            assert!(same(got, want), "f[{r}]: {got} vs {want}");
            assert_eq!(eval(z.qdot()[r], &vals), eq.pool.eval(eq.qdot[r], &env));
        }
        let (got, want) = (
            eval(z.outputs()[0], &output_vals),
            eq.pool.eval(eq.outputs[0], &env),
        );
        assert!(same(got, want), "output 0: {got} vs {want}");
        // The outputs' names are shown after the dynamics'.
        let last = z.dynamics_defs().last().map_or(0, |d| d.0);
        assert!(z.output_defs().iter().all(|d| z.output_number(d.0) > last));
        let namer = z.output_namer();
        assert_eq!(namer(Sym::Var(1)), Sym::Var(last + 1));
        assert_eq!(namer(Sym::Param(0)), Sym::Param(0));
    }

    #[test]
    fn rewriting_uses_the_dynamics_names_and_keeps_the_value() {
        let eq = equations(PENDULUM_CART);
        let mut z = Intermediates::of(&eq);
        // A name of a whole node, here a sine or cosine (a named pair of factors or terms
        // is found only as that pair).
        let Some((&(k, _), &node)) = z
            .dynamics_defs()
            .iter()
            .zip(&z.dynamics.named)
            .find(|&(_, &node)| matches!(z.pool.node(node), Node::Call(..)))
        else {
            panic!("the pendulum on a cart has shared subexpressions");
        };
        let v = z.pool.sym(Sym::Var(k));
        assert_eq!(z.rewrite(node), v);
        let two = z.pool.int(2);
        let e = z.pool.mul(two, node);
        let r = z.rewrite(e);
        assert!(z.pool.free_syms(r).contains(&Sym::Var(k)));
    }
}
