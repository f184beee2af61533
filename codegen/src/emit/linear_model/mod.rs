//! The documents of a model's symbolic linear model ([`crate::jacobian::Jacobians`]): an
//! M-file that builds `A, B, C, D` ([`emit_matlab`]) and a Markdown document
//! ([`emit_linear_markdown`]).

mod markdown;
mod matlab;

pub use markdown::emit_markdown as emit_linear_markdown;
pub use matlab::{Defaults, emit_matlab};

use crate::jacobian::Jacobians;
use crate::sym::{Cse, Id, Pool, cse};

/// The intermediate variables of a linear model, the same in its M-file and its
/// Markdown document: one common-subexpression pass over the mass matrix's upper
/// triangle (row by row), the forcing and every Jacobian block (row by row, in
/// [`Jacobians::blocks`] order), numbered from 1.
#[derive(Clone, Debug)]
pub struct LinearIntermediates {
    /// The Jacobians' pool, with the definitions added.
    pub pool: Pool,
    cse: Cse,
    n: usize,
    /// Where each block's entries start among the rewritten roots, and its row lengths.
    blocks: Vec<(usize, Vec<usize>)>,
}

impl LinearIntermediates {
    /// Names the common subexpressions of `jac`.
    pub fn of(jac: &Jacobians) -> LinearIntermediates {
        let n = jac.n_speeds();
        let mut roots: Vec<Id> = Vec::new();
        for r in 0..n {
            roots.extend_from_slice(&jac.mass[r][r..]);
        }
        roots.extend_from_slice(&jac.forcing);
        let mut blocks = Vec::new();
        for b in jac.blocks() {
            blocks.push((roots.len(), b.iter().map(Vec::len).collect()));
            for row in b {
                roots.extend_from_slice(row);
            }
        }
        let mut pool = jac.pool.clone();
        let cse = cse(&mut pool, &roots, 1);
        LinearIntermediates {
            pool,
            cse,
            n,
            blocks,
        }
    }

    /// The definitions `(k, expr)`, `z_k := expr`, in dependency order.
    pub fn defs(&self) -> &[(u32, Id)] {
        &self.cse.defs
    }

    /// Mass-matrix entry `(r, s)` (symmetric: either order).
    pub fn mass(&self, r: usize, s: usize) -> Id {
        let (r, s) = if r <= s { (r, s) } else { (s, r) };
        self.cse.roots[r * self.n - r * (r + 1) / 2 + s]
    }

    /// The forcing vector.
    pub fn forcing(&self) -> &[Id] {
        let start = self.n * (self.n + 1) / 2;
        &self.cse.roots[start..start + self.n]
    }

    /// Block `b` of [`Jacobians::blocks`], row by row.
    pub fn block(&self, b: usize) -> Vec<Vec<Id>> {
        let (start, rows) = &self.blocks[b];
        let mut k = *start;
        rows.iter()
            .map(|&len| {
                let row = self.cse.roots[k..k + len].to_vec();
                k += len;
                row
            })
            .collect()
    }
}
