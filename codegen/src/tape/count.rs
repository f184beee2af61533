//! Operation counts of expressions, counted exactly as the evaluation tape executes them.

use super::tape::{Op, Span, Tape, needs};
use crate::sym::{Cse, FxMap, Id, Pool};
use std::fmt;

/// Counts of arithmetic operations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Function calls (including square roots).
    pub func: usize,
    /// Powers.
    pub pow: usize,
}

impl OpCount {
    /// Total number of operations.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.func + self.pow
    }

    fn of_op(op: &Op) -> OpCount {
        let mut c = OpCount::default();
        match op {
            Op::Const(_) | Op::Load(_) | Op::Neg(_) => {}
            Op::Add { pos, neg } => c.add = (pos.1 + neg.1).saturating_sub(1) as usize,
            Op::Mul { coef, args } => {
                c.mul = args.1.saturating_sub(1) as usize + usize::from(*coef != 1.0)
            }
            Op::Div(..) => c.div = 1,
            Op::PowI(..) | Op::PowF(..) => c.pow = 1,
            Op::Sqrt(_) | Op::Call1(..) | Op::Call2(..) | Op::Select { .. } => c.func = 1,
        }
        c
    }

    fn plus_scaled(self, o: OpCount, k: usize) -> OpCount {
        OpCount {
            add: self.add.saturating_add(o.add.saturating_mul(k)),
            mul: self.mul.saturating_add(o.mul.saturating_mul(k)),
            div: self.div.saturating_add(o.div.saturating_mul(k)),
            func: self.func.saturating_add(o.func.saturating_mul(k)),
            pow: self.pow.saturating_add(o.pow.saturating_mul(k)),
        }
    }
}

impl fmt::Display for OpCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} ops ({} add, {} mul, {} div, {} func, {} pow)",
            self.total(),
            self.add,
            self.mul,
            self.div,
            self.func,
            self.pow
        )
    }
}

fn compiled(pool: &Pool, roots: &[Id]) -> (Tape, Vec<Span>) {
    match Tape::compile_counted(pool, roots, &|_| Some(0)) {
        Ok(t) => t,
        // Every symbol has a slot here, so compilation cannot fail.
        Err(_) => unreachable!("all symbols are bound"),
    }
}

/// Operations needed to evaluate `roots` over the DAG (each shared node once).
pub fn op_count(pool: &Pool, roots: &[Id]) -> OpCount {
    let (tape, _) = compiled(pool, roots);
    tape.ops.iter().fold(OpCount::default(), |c, op| {
        c.plus_scaled(OpCount::of_op(op), 1)
    })
}

/// Operations needed to evaluate `roots` as trees (shared nodes counted once per use;
/// saturating).
pub fn op_count_tree(pool: &Pool, roots: &[Id]) -> OpCount {
    let (tape, spans) = compiled(pool, roots);
    let mut paths: FxMap<Id, usize> = FxMap::default();
    for r in roots {
        *paths.entry(*r).or_default() += 1;
    }
    let mut total = OpCount::default();
    let mut kids = Vec::new();
    for &(n, start, end) in spans.iter().rev() {
        let k = paths.get(&n).copied().unwrap_or(0);
        let own = tape.ops[start..end]
            .iter()
            .filter(|op| !matches!(op, Op::Const(_)))
            .fold(OpCount::default(), |c, op| {
                c.plus_scaled(OpCount::of_op(op), 1)
            });
        total = total.plus_scaled(own, k);
        kids.clear();
        needs(pool, n, &mut kids);
        for &c in &kids {
            let e = paths.entry(c).or_default();
            *e = e.saturating_add(k);
        }
    }
    total
}

impl Cse {
    /// Operation count of evaluating the definitions and then the roots.
    pub fn op_count(&self, pool: &Pool) -> OpCount {
        op_count(pool, &self.exprs())
    }
}
