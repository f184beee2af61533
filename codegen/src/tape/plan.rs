//! A sparse LDLᵀ plan for the mass matrix: the solve of `M u' = f` specialised to the
//! structural nonzero pattern of the symmetric `M`.
//!
//! [`SolvePlan`] picks an elimination order that keeps the factor sparse (greedy minimum
//! degree, ties broken by the smaller speed index), computes the pattern of the factor
//! `L` after fill (the symbolic factorisation), and lists the arithmetic of the numeric
//! factorisation and of the three triangular/diagonal solves. The emitter turns the lists
//! into straight-line Rust; the simulator's interpreted engine executes them.
//!
//! The arithmetic, with every index a *speed* index and "earlier" meaning earlier in the
//! elimination order: for each speed `a` in order, for each earlier `b` with `L_ab ≠ 0`,
//!
//! * `U_ab = M_ab − Σ_k U_ak L_bk` and `L_ab = U_ab · (1 / d_b)`, where `U_ab = L_ab d_b`
//!   and `k` runs over the earlier speeds of the `terms` of [`FactorOp::OffDiagonal`];
//! * then `d_a = M_aa − Σ_k U_ak L_ak`, which must be `> 0` (see [`SolvePlan`] on the pivot
//!   contract).
//!
//! The solves: `w_a = b_a − Σ_k L_ak w_k` in order ([`SolvePlan::forward`]),
//! `y_a = w_a · (1 / d_a)`, and `x_a = y_a − Σ_k L_ka x_k` in reverse order
//! ([`SolvePlan::backward`]); `x` is `u'` in speed order.

use super::TapeError;
use crate::kane::Equations;

/// One step of the numeric factorisation, in speed indices.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FactorOp {
    /// An entry of the factor below the diagonal (in elimination order):
    /// `U_row,col = M_row,col − Σ_k U_row,k L_col,k` (the `M` term only if `from_mass`),
    /// then `L_row,col = U_row,col / d_col`.
    OffDiagonal {
        /// The speed whose row of `L` this entry is in (eliminated after `col`).
        row: usize,
        /// The speed whose column of `L` this entry is in (eliminated before `row`).
        col: usize,
        /// False if `M_row,col` is a structural zero (the entry is fill).
        from_mass: bool,
        /// The speeds `k` eliminated before `col` with `L_row,k ≠ 0` and `L_col,k ≠ 0`,
        /// in elimination order.
        terms: Vec<usize>,
    },
    /// A pivot: `d_row = M_row,row − Σ_k U_row,k L_row,k`, checked to be `> 0`.
    Pivot {
        /// The speed whose pivot this is.
        row: usize,
        /// False if `M_row,row` is a structural zero.
        from_mass: bool,
        /// The speeds `k` eliminated before `row` with `L_row,k ≠ 0`, in elimination order.
        terms: Vec<usize>,
    },
}

/// One step of the forward or backward solve, in speed indices.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SolveStep {
    /// The speed whose component this step computes.
    pub target: usize,
    /// The speeds `k` of the factor entries it subtracts (`L_target,k w_k` forward,
    /// `L_k,target x_k` backward), in elimination order.
    pub terms: Vec<usize>,
}

/// How much arithmetic a plan does (each count is of floating-point operations).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanOpCount {
    /// Products subtracted in the factorisation (`U_ak L_bk` and `U_ak L_ak` terms).
    pub factor_terms: usize,
    /// Entries of `L` below the diagonal (one multiplication by `1 / d` each).
    pub factor_entries: usize,
    /// Pivots (one reciprocal each).
    pub pivots: usize,
    /// Products subtracted in the forward solve.
    pub forward_terms: usize,
    /// Products subtracted in the backward solve.
    pub backward_terms: usize,
}

impl PlanOpCount {
    /// The total number of floating-point operations: each subtracted product counts
    /// two, each multiplication by a reciprocal one, each pivot two (its reciprocal and
    /// the diagonal solve's multiplication).
    pub fn flops(&self) -> usize {
        2 * (self.factor_terms + self.forward_terms + self.backward_terms)
            + self.factor_entries
            + 2 * self.pivots
    }
}

/// The sparse LDLᵀ solve of one symmetric positive definite matrix pattern.
///
/// Pivot contract: the factorisation visits the speeds in [`SolvePlan::order`]; the first
/// pivot that is not `> 0` (zero, negative or NaN) stops it, and the solve reports that
/// pivot's speed index `k`. It means the principal submatrix of `M` on the speeds
/// eliminated so far, `k` included, is not positive definite (while the one without `k`
/// is), so `M` is not positive definite at this state. With the identity order this is
/// the pivot index of the dense LDLᵀ.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SolvePlan {
    n: usize,
    order: Vec<usize>,
    /// `lower[a][b]`: `L_ab ≠ 0` for `b` eliminated before `a` (speed indices).
    lower: Vec<Vec<bool>>,
    fill: usize,
    factor: Vec<FactorOp>,
    forward: Vec<SolveStep>,
    backward: Vec<SolveStep>,
}

impl SolvePlan {
    /// The plan for the mass matrix of `eq`: its structural nonzeros are the entries that
    /// are not the pool's zero node (read from the upper triangle, as the emitter does).
    pub fn of(eq: &Equations) -> SolvePlan {
        let n = eq.mass.len();
        let pattern = |r: usize, s: usize| !eq.pool.is_zero(eq.mass[r.min(s)][r.max(s)]);
        SolvePlan::from_pattern(n, &pattern)
    }

    /// The plan for an `n × n` symmetric matrix whose entry `(r, s)` may be nonzero when
    /// `pattern(r, s)` or `pattern(s, r)` is true, eliminated in minimum-degree order.
    pub fn from_pattern(n: usize, pattern: &dyn Fn(usize, usize) -> bool) -> SolvePlan {
        let adj = symmetric(n, pattern);
        let order = minimum_degree(&adj);
        SolvePlan::build(adj, order)
    }

    /// The plan for the same kind of pattern eliminated in a given `order` (a permutation
    /// of `0..n`, first eliminated first); `Err` if `order` is not one.
    pub fn with_order(
        n: usize,
        pattern: &dyn Fn(usize, usize) -> bool,
        order: &[usize],
    ) -> Result<SolvePlan, TapeError> {
        let mut seen = vec![false; n];
        if order.len() != n {
            return Err(TapeError::OrderLength {
                len: order.len(),
                n,
            });
        }
        for &k in order {
            if k >= n || seen[k] {
                return Err(TapeError::NotAPermutation {
                    order: order.to_vec(),
                    n,
                });
            }
            seen[k] = true;
        }
        Ok(SolvePlan::build(symmetric(n, pattern), order.to_vec()))
    }

    fn build(adj: Vec<Vec<bool>>, order: Vec<usize>) -> SolvePlan {
        let n = adj.len();
        let (lower, fill) = symbolic(&adj, &order);
        let mut pos = vec![0; n];
        for (i, &a) in order.iter().enumerate() {
            pos[a] = i;
        }
        // Speeds of row `a` of L, in elimination order.
        let row_of = |a: usize| -> Vec<usize> {
            order[..pos[a]]
                .iter()
                .copied()
                .filter(|&b| lower[a][b])
                .collect()
        };
        let mut factor = Vec::new();
        let mut forward = Vec::with_capacity(n);
        for &a in &order {
            let row = row_of(a);
            for &b in &row {
                let terms = row
                    .iter()
                    .copied()
                    .take_while(|&k| pos[k] < pos[b])
                    .filter(|&k| lower[b][k])
                    .collect();
                factor.push(FactorOp::OffDiagonal {
                    row: a,
                    col: b,
                    from_mass: adj[a][b],
                    terms,
                });
            }
            factor.push(FactorOp::Pivot {
                row: a,
                from_mass: adj[a][a],
                terms: row.clone(),
            });
            forward.push(SolveStep {
                target: a,
                terms: row,
            });
        }
        let backward = order
            .iter()
            .rev()
            .map(|&a| SolveStep {
                target: a,
                terms: order[pos[a] + 1..]
                    .iter()
                    .copied()
                    .filter(|&k| lower[k][a])
                    .collect(),
            })
            .collect();
        SolvePlan {
            n,
            order,
            lower,
            fill,
            factor,
            forward,
            backward,
        }
    }

    /// The size of the matrix (the number of speeds).
    pub fn n(&self) -> usize {
        self.n
    }

    /// The elimination order: `order()[i]` is the speed eliminated `i`-th.
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    /// True if the factor has a (structurally) nonzero entry coupling speeds `r` and `s`:
    /// `L_rs` or `L_sr` below the diagonal in elimination order; true on the diagonal.
    pub fn factor_nonzero(&self, r: usize, s: usize) -> bool {
        r == s || self.lower[r][s] || self.lower[s][r]
    }

    /// The number of entries of `L` that are structural zeros of `M` (the fill).
    pub fn fill(&self) -> usize {
        self.fill
    }

    /// The numeric factorisation, step by step; each pivot comes after the entries of its
    /// row, and every value a step reads is computed by an earlier step.
    pub fn factor(&self) -> &[FactorOp] {
        &self.factor
    }

    /// The forward solve `L w = b`, in elimination order.
    pub fn forward(&self) -> &[SolveStep] {
        &self.forward
    }

    /// The backward solve `Lᵀ x = y`, in reverse elimination order (the diagonal solve
    /// `y = D⁻¹ w` in between takes one multiplication per speed).
    pub fn backward(&self) -> &[SolveStep] {
        &self.backward
    }

    /// How much arithmetic the plan does.
    pub fn op_count(&self) -> PlanOpCount {
        let mut c = PlanOpCount {
            factor_terms: 0,
            factor_entries: 0,
            pivots: 0,
            forward_terms: 0,
            backward_terms: 0,
        };
        for op in &self.factor {
            match op {
                FactorOp::OffDiagonal { terms, .. } => {
                    c.factor_entries += 1;
                    c.factor_terms += terms.len();
                }
                FactorOp::Pivot { terms, .. } => {
                    c.pivots += 1;
                    c.factor_terms += terms.len();
                }
            }
        }
        c.forward_terms = self.forward.iter().map(|s| s.terms.len()).sum();
        c.backward_terms = self.backward.iter().map(|s| s.terms.len()).sum();
        c
    }
}

/// The symmetric adjacency of `pattern` (the diagonal as `pattern` says).
fn symmetric(n: usize, pattern: &dyn Fn(usize, usize) -> bool) -> Vec<Vec<bool>> {
    (0..n)
        .map(|r| (0..n).map(|s| pattern(r, s) || pattern(s, r)).collect())
        .collect()
}

/// Greedy minimum degree on the elimination graph: repeatedly eliminate the remaining
/// vertex with the fewest remaining neighbours (the smallest index among equals), joining
/// its neighbours into a clique.
fn minimum_degree(adj: &[Vec<bool>]) -> Vec<usize> {
    let n = adj.len();
    let mut g = adj.to_vec();
    let mut done = vec![false; n];
    let mut order = Vec::with_capacity(n);
    for _ in 0..n {
        let degree = |v: usize| (0..n).filter(|&w| w != v && !done[w] && g[v][w]).count();
        let Some(v) = (0..n).filter(|&v| !done[v]).min_by_key(|&v| (degree(v), v)) else {
            break;
        };
        eliminate(&mut g, &done, v);
        done[v] = true;
        order.push(v);
    }
    order
}

/// Joins the remaining neighbours of `v` into a clique.
fn eliminate(g: &mut [Vec<bool>], done: &[bool], v: usize) {
    let n = g.len();
    let nbrs: Vec<usize> = (0..n).filter(|&w| w != v && !done[w] && g[v][w]).collect();
    for &a in &nbrs {
        for &b in &nbrs {
            g[a][b] = true;
        }
    }
}

/// The symbolic factorisation in `order`: `lower[a][b]` for `b` eliminated before `a`, and
/// the number of those entries that are zero in `adj`.
fn symbolic(adj: &[Vec<bool>], order: &[usize]) -> (Vec<Vec<bool>>, usize) {
    let n = adj.len();
    let mut g = adj.to_vec();
    let mut done = vec![false; n];
    let mut lower = vec![vec![false; n]; n];
    let mut fill = 0;
    for &v in order {
        for w in 0..n {
            if w != v && !done[w] && g[v][w] {
                lower[w][v] = true;
                if !adj[w][v] {
                    fill += 1;
                }
            }
        }
        eliminate(&mut g, &done, v);
        done[v] = true;
    }
    (lower, fill)
}

#[cfg(test)]
#[path = "plan_tests.rs"]
mod tests;
