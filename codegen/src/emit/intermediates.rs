//! The intermediate variables of a model's equations, named once for every document.
//!
//! The generated Rust and the Markdown document print the same [`Intermediates`]: an
//! intermediate has the same number in both (`z12` in Rust, `z_{12}` in LaTeX, see
//! [`super::names`]), so the two documents of one model can be read side by side.
//!
//! Separate passes of common-subexpression elimination, because the generated module
//! evaluates them in three functions: the dynamics (kinematical equations, the mass
//! matrix's upper triangle row by row, the forcing) are `z_1 … z_K`; the outputs, which
//! the module evaluates on their own, are shown as `z_{K+1}, …`, and the switching
//! functions after them. In the pool the outputs' and the switching functions' passes
//! number their variables from 1 again (reusing the `Var` symbols of the dynamics): the
//! order of the terms of every printed sum follows the pool's node order, so this keeps
//! the generated outputs' floating-point operations in the order they have always had.
//! Print an output expression with [`Intermediates::output_namer`], a switching
//! function with [`Intermediates::switch_namer`]; the speed constraints' residuals, a
//! fourth pass, are shown after the switching functions. Further expressions (the document's
//! kinematics) are written with the dynamics' names by [`Intermediates::rewrite_all`],
//! then named by a pass of their own, [`Intermediates::further`], shown after the
//! constraints': printed without it, what the dynamics do not name would print
//! as trees, exponentially long in a chain's length.

use std::collections::HashMap;

use crate::kane::Equations;
use crate::sym::walk::postorder;
use crate::sym::{Cse, Id, Node, Pool, Sym, cse};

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
    /// The switching functions' definitions (numbered after the outputs') and rewritten
    /// switching functions.
    switches: Cse,
    /// The speed constraints' residuals' definitions (numbered after the switching
    /// functions') and rewritten residuals.
    constraints: Cse,
    /// Number of speeds.
    n: usize,
    /// Each named node of the dynamics → its `Var` symbol.
    names: HashMap<Id, Id>,
    /// The dynamics' pool `Var` numbers → what they are shown as.
    dynamics_shown: Shown,
    /// The outputs' pool `Var` numbers → what they are shown as.
    outputs_shown: Shown,
    /// The switching functions' pool `Var` numbers → what they are shown as.
    switches_shown: Shown,
    /// The constraint residuals' pool `Var` numbers → what they are shown as.
    constraints_shown: Shown,
}

/// One shown intermediate: `z_k := expr` with `k` its shown number; print `expr` with the
/// namer of its part ([`Intermediates::dynamics_namer`] or [`Intermediates::output_namer`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Definition {
    /// The shown number `k` of `z_k`.
    pub shown: u32,
    /// The definition's expression, in the pool's numbering.
    pub expr: Id,
}

/// How one CSE pass's `Var` symbols are shown: each is either a shown intermediate (with
/// its consecutive number) or an alias of another symbol.
#[derive(Clone, Debug, Default)]
struct Shown {
    /// Pool `Var` number → the symbol printed for it.
    symbol: HashMap<u32, Sym>,
    /// The shown definitions, in dependency order.
    defs: Vec<Definition>,
}

impl Shown {
    /// Numbers the definitions of `cse` from `first`, skipping aliases (a definition whose
    /// expression is a bare symbol prints as that symbol, itself resolved: by this pass,
    /// else by `outer`).
    fn of(pool: &Pool, cse: &Cse, first: u32, outer: &dyn Fn(Sym) -> Sym) -> Shown {
        let mut shown = Shown::default();
        let mut next = first;
        for &(k, e) in &cse.defs {
            let sym = match pool.node(e) {
                Node::Sym(s @ Sym::Var(v)) if !shown.symbol.contains_key(v) => outer(*s),
                Node::Sym(s) => shown.name(*s),
                _ => {
                    shown.defs.push(Definition {
                        shown: next,
                        expr: e,
                    });
                    next += 1;
                    Sym::Var(next - 1)
                }
            };
            shown.symbol.insert(k, sym);
        }
        shown
    }

    /// The symbol printed for `s`: a `Var` of this pass by its shown number or what it
    /// aliases, any other symbol itself.
    fn name(&self, s: Sym) -> Sym {
        match s {
            Sym::Var(k) => self.symbol.get(&k).copied().unwrap_or(s),
            s => s,
        }
    }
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
        let switches = cse(&mut pool, &eq.switches, 1);
        let residuals = eq.constraint_residuals();
        let constraints = cse(&mut pool, &residuals, 1);
        let names = dynamics
            .named
            .iter()
            .zip(&dynamics.defs)
            .map(|(&node, &(v, _))| (node, pool.sym(Sym::Var(v))))
            .collect();
        let dynamics_shown = Shown::of(&pool, &dynamics, 1, &|s| s);
        let first_output = dynamics_shown.defs.len() as u32 + 1;
        let outputs_shown = Shown::of(&pool, &outputs, first_output, &|s| s);
        let first_switch = first_output + outputs_shown.defs.len() as u32;
        let switches_shown = Shown::of(&pool, &switches, first_switch, &|s| s);
        let first_constraint = first_switch + switches_shown.defs.len() as u32;
        let constraints_shown = Shown::of(&pool, &constraints, first_constraint, &|s| s);
        Intermediates {
            pool,
            dynamics,
            outputs,
            switches,
            constraints,
            n,
            names,
            dynamics_shown,
            outputs_shown,
            switches_shown,
            constraints_shown,
        }
    }

    /// The dynamics' shown definitions, in dependency order (print them with
    /// [`Intermediates::dynamics_namer`]).
    pub fn dynamics_defs(&self) -> &[Definition] {
        &self.dynamics_shown.defs
    }

    /// The outputs' shown definitions, numbered after the dynamics', in dependency order
    /// (print them, and the outputs, with [`Intermediates::output_namer`]).
    pub fn output_defs(&self) -> &[Definition] {
        &self.outputs_shown.defs
    }

    /// The switching functions' shown definitions, numbered after the outputs', in
    /// dependency order (print them, and the switching functions, with
    /// [`Intermediates::switch_namer`]).
    pub fn switch_defs(&self) -> &[Definition] {
        &self.switches_shown.defs
    }

    /// The symbol to print for `s` in a switching function's expression: its own
    /// intermediates by their shown numbers, after the outputs', every other symbol itself.
    pub fn switch_namer(&self) -> impl Fn(Sym) -> Sym + '_ {
        move |s| self.switches_shown.name(s)
    }

    /// The switching functions, in the equations' order.
    pub fn switches(&self) -> &[Id] {
        &self.switches.roots
    }

    /// The speed constraints' residuals' shown definitions, numbered after the switching
    /// functions', in dependency order (print them, and the residuals, with
    /// [`Intermediates::constraint_namer`]).
    pub fn constraint_defs(&self) -> &[Definition] {
        &self.constraints_shown.defs
    }

    /// The symbol to print for `s` in a constraint residual: its own intermediates by
    /// their shown numbers, after the switching functions', every other symbol itself.
    pub fn constraint_namer(&self) -> impl Fn(Sym) -> Sym + '_ {
        move |s| self.constraints_shown.name(s)
    }

    /// The speed constraints' residuals, in the model's order.
    pub fn constraints(&self) -> &[Id] {
        &self.constraints.roots
    }

    /// The symbol to print for `s` in a dynamics expression: an intermediate by its shown
    /// number (an alias by what it stands for), every other symbol itself.
    pub fn dynamics_namer(&self) -> impl Fn(Sym) -> Sym + '_ {
        move |s| self.dynamics_shown.name(s)
    }

    /// The symbol to print for `s` in an output expression: an output intermediate by its
    /// shown number, after the dynamics' (an alias by what it stands for), every other
    /// symbol itself.
    pub fn output_namer(&self) -> impl Fn(Sym) -> Sym + '_ {
        move |s| self.outputs_shown.name(s)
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

    /// True when `s` is one of the dynamics' intermediates (or an alias among them).
    pub fn is_dynamics_var(&self, s: Sym) -> bool {
        matches!(s, Sym::Var(k) if self.dynamics_shown.symbol.contains_key(&k))
    }

    /// `e` written with the dynamics' intermediates wherever it contains a node they
    /// name; no new intermediate is introduced.
    pub fn rewrite(&mut self, e: Id) -> Id {
        self.rewrite_all(&[e])[0]
    }

    /// [`Intermediates::rewrite`] of each of `roots`, in one walk of their graph.
    pub fn rewrite_all(&mut self, roots: &[Id]) -> Vec<Id> {
        let mut new: HashMap<Id, Id> = HashMap::new();
        for n in postorder(&self.pool, roots) {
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
        roots.iter().map(|r| new[r]).collect()
    }

    /// Names the common subexpressions of `roots`, expressions written with the
    /// dynamics' intermediates (by [`Intermediates::rewrite_all`]), in a pass of their
    /// own whose intermediates are shown after the constraints'. Print them with
    /// [`Intermediates::further_namer`].
    pub fn further(&mut self, roots: &[Id]) -> Further {
        // Pool numbers above every dynamics `Var`, so the two passes' symbols differ.
        let first = self.dynamics.defs.len() as u32 + 1;
        let cse = cse(&mut self.pool, roots, first);
        let shown_first = (self.dynamics_shown.defs.len()
            + self.outputs_shown.defs.len()
            + self.switches_shown.defs.len()
            + self.constraints_shown.defs.len()) as u32
            + 1;
        let dynamics = &self.dynamics_shown;
        let shown = Shown::of(&self.pool, &cse, shown_first, &|s| dynamics.name(s));
        Further { cse, shown, first }
    }

    /// The symbol to print for `s` in an expression of `further`: its own intermediates
    /// by their shown numbers, the dynamics' by theirs, every other symbol itself.
    pub fn further_namer<'a>(&'a self, further: &'a Further) -> impl Fn(Sym) -> Sym + 'a {
        move |s| match s {
            Sym::Var(k) if k >= further.first => further.shown.name(s),
            s => self.dynamics_shown.name(s),
        }
    }
}

/// Expressions beyond the equations, named by [`Intermediates::further`].
#[derive(Clone, Debug)]
pub struct Further {
    /// The pass's definitions and rewritten roots.
    cse: Cse,
    /// How its `Var`s are shown.
    shown: Shown,
    /// The first pool `Var` number of the pass.
    first: u32,
}

impl Further {
    /// The shown definitions, in dependency order.
    pub fn defs(&self) -> &[Definition] {
        &self.shown.defs
    }

    /// The roots, in the order given, written with the intermediates.
    pub fn roots(&self) -> &[Id] {
        &self.cse.roots
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        // Evaluates the shown definitions in order, each with its part's namer.
        let run = |defs: &[Definition], namer: &dyn Fn(Sym) -> Sym| {
            let mut vals: HashMap<u32, f64> = HashMap::new();
            for d in defs {
                let v = eval_shown(&z.pool, d.expr, namer, &vals, &env);
                vals.insert(d.shown, v);
            }
            vals
        };
        let (dyn_namer, out_namer) = (z.dynamics_namer(), z.output_namer());
        let vals = run(z.dynamics_defs(), &dyn_namer);
        let output_vals = run(z.output_defs(), &out_namer);
        let eval = |e: Id| eval_shown(&z.pool, e, &dyn_namer, &vals, &env);
        // Named shared sub-products re-associate products: equal to rounding.
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        for r in 0..n {
            for s in 0..n {
                let want = eq.pool.eval(eq.mass[r][s], &env);
                let got = eval(z.mass(r, s));
                assert!(same(got, want), "M[{r}][{s}]: {got} vs {want}");
            }
            let (got, want) = (eval(z.forcing()[r]), eq.pool.eval(eq.forcing[r], &env));
            assert!(same(got, want), "f[{r}]: {got} vs {want}");
            assert_eq!(eval(z.qdot()[r]), eq.pool.eval(eq.qdot[r], &env));
        }
        let got = eval_shown(&z.pool, z.outputs()[0], &out_namer, &output_vals, &env);
        let want = eq.pool.eval(eq.outputs[0], &env);
        assert!(same(got, want), "output 0: {got} vs {want}");
        // The shown names are consecutive, the outputs' after the dynamics'.
        let shown: Vec<u32> = z
            .dynamics_defs()
            .iter()
            .chain(z.output_defs())
            .map(|d| d.shown)
            .collect();
        assert_eq!(shown, (1..=shown.len() as u32).collect::<Vec<_>>());
        assert_eq!(out_namer(Sym::Param(0)), Sym::Param(0));
    }

    /// `e` evaluated with its `Var`s printed by `namer` and read from `vals`.
    fn eval_shown(
        pool: &Pool,
        e: Id,
        namer: &dyn Fn(Sym) -> Sym,
        vals: &HashMap<u32, f64>,
        env: &dyn Fn(Sym) -> f64,
    ) -> f64 {
        pool.eval(e, &|s| match namer(s) {
            Sym::Var(k) => vals[&k],
            s => env(s),
        })
    }

    #[test]
    fn no_shown_definition_is_a_bare_symbol() {
        let eq = equations(include_str!("../../../models/calibre3.mdl"));
        let z = Intermediates::of(&eq);
        let aliases = z.dynamics.defs.len() + z.outputs.defs.len()
            - z.dynamics_defs().len()
            - z.output_defs().len();
        // The CSE passes leave some (calibre3: dozens); none is shown.
        assert!(aliases > 0, "calibre3's CSE leaves aliases to drop");
        for d in z.dynamics_defs().iter().chain(z.output_defs()) {
            assert!(!matches!(z.pool.node(d.expr), Node::Sym(_)));
        }
    }

    #[test]
    fn rewriting_uses_the_dynamics_names_and_keeps_the_value() {
        let eq = equations(PENDULUM_CART);
        let mut z = Intermediates::of(&eq);
        // A name of a whole node, here a sine or cosine (a named pair of factors or terms
        // is found only as that pair).
        let Some((&(k, _), &node)) = z
            .dynamics
            .defs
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
