//! Instruction scheduling for the tape: a topological order of the instructions that
//! puts instructions of one kind next to each other, so that the executable form
//! (`exec.rs`) runs them as long batches. List scheduling: of the instructions whose
//! operands are all computed, take every one of the kind that has the most of them;
//! repeat. Deterministic: kinds are tried in order of first appearance and a batch keeps
//! the original order.

use super::exec::{Kind, kind_of};
use super::regalloc::operands;
use super::tape::Op;

/// Reorders virtual-register `ops` (operand `i` = the result of instruction `i`) and
/// rewrites their operands, the operand lists in `args` and `roots` to the new order.
pub(crate) fn by_kind(ops: &mut Vec<Op>, args: &mut [u32], roots: &mut [u32]) {
    let n = ops.len();
    let mut pending = vec![0u32; n];
    let mut users: Vec<Vec<u32>> = vec![Vec::new(); n];
    for (i, op) in ops.iter_mut().enumerate() {
        operands(op, args, &mut |r| {
            pending[i] += 1;
            users[*r as usize].push(i as u32);
        });
    }
    let mut kinds: Vec<Kind> = Vec::new();
    let mut kind = vec![0usize; n];
    for (i, op) in ops.iter().enumerate() {
        let k = kind_of(op);
        kind[i] = kinds.iter().position(|&x| x == k).unwrap_or_else(|| {
            kinds.push(k);
            kinds.len() - 1
        });
    }
    let mut ready: Vec<Vec<u32>> = vec![Vec::new(); kinds.len()];
    for i in 0..n {
        if pending[i] == 0 {
            ready[kind[i]].push(i as u32);
        }
    }
    let mut order: Vec<u32> = Vec::with_capacity(n);
    while order.len() < n {
        let mut best = 0;
        for (k, list) in ready.iter().enumerate() {
            if list.len() > ready[best].len() {
                best = k;
            }
        }
        let mut batch = std::mem::take(&mut ready[best]);
        batch.sort_unstable();
        for &i in &batch {
            for &u in &users[i as usize] {
                pending[u as usize] -= 1;
                if pending[u as usize] == 0 {
                    ready[kind[u as usize]].push(u);
                }
            }
        }
        order.extend_from_slice(&batch);
    }
    let mut new_index = vec![0u32; n];
    for (pos, &old) in order.iter().enumerate() {
        new_index[old as usize] = pos as u32;
    }
    for op in ops.iter_mut() {
        operands(op, args, &mut |r| *r = new_index[*r as usize]);
    }
    for r in roots.iter_mut() {
        *r = new_index[*r as usize];
    }
    *ops = order.iter().map(|&i| ops[i as usize].clone()).collect();
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reads(op: &Op, args: &[u32]) -> Vec<u32> {
        let (mut op, mut args) = (op.clone(), args.to_vec());
        let mut out = Vec::new();
        operands(&mut op, &mut args, &mut |r| out.push(*r));
        out
    }

    /// `x*y`, `x*z`, `y*z` (independent products), their sum, and its square root, with
    /// the loads interleaved the way the needs order emits them.
    fn tape() -> (Vec<Op>, Vec<u32>, Vec<u32>) {
        let ops = vec![
            Op::Load(0),
            Op::Load(1),
            Op::Mul {
                coef: 1.0,
                args: (0, 2),
            },
            Op::Load(2),
            Op::Mul {
                coef: 1.0,
                args: (2, 2),
            },
            Op::Mul {
                coef: 1.0,
                args: (4, 2),
            },
            Op::Add {
                pos: (6, 3),
                neg: (9, 0),
            },
            Op::Sqrt(6),
        ];
        let args = vec![0, 1, 0, 3, 1, 3, 2, 4, 5];
        (ops, args, vec![7, 2])
    }

    #[test]
    fn the_order_is_topological_and_groups_kinds() {
        let (mut ops, mut args, mut roots) = tape();
        let kinds_before: Vec<Kind> = ops.iter().map(kind_of).collect();
        by_kind(&mut ops, &mut args, &mut roots);
        for (i, op) in ops.iter().enumerate() {
            for r in reads(op, &args) {
                assert!(
                    (r as usize) < i,
                    "instruction {i} reads {r} before it is computed"
                );
            }
        }
        let kinds: Vec<Kind> = ops.iter().map(kind_of).collect();
        assert_eq!(
            kinds,
            [
                Kind::Load,
                Kind::Load,
                Kind::Load,
                Kind::Mul2,
                Kind::Mul2,
                Kind::Mul2,
                Kind::Add3,
                Kind::Sqrt
            ]
        );
        let mut a = kinds_before.clone();
        let mut b = kinds.clone();
        a.sort_by_key(|k| format!("{k:?}"));
        b.sort_by_key(|k| format!("{k:?}"));
        assert_eq!(a, b);
        // the roots follow their instructions: the square root and the product x*y
        assert_eq!(kind_of(&ops[roots[0] as usize]), Kind::Sqrt);
        assert_eq!(reads(&ops[roots[1] as usize], &args), [0, 1]);
    }
}
