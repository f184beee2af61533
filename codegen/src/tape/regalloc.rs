//! Register allocation for the tape: virtual register `i` (the result of instruction
//! `i`) is mapped onto a small set of scratch slots, reusing a slot once its last reader
//! has run, so the scratch array stays cache-sized for large models.

use super::tape::Op;

/// Calls `f` on each operand register of `op` (`args` holds the n-ary operand lists).
pub(crate) fn operands(op: &mut Op, args: &mut [u32], f: &mut dyn FnMut(&mut u32)) {
    let mut range = |(s, n): (u32, u32), f: &mut dyn FnMut(&mut u32)| {
        for r in &mut args[s as usize..(s + n) as usize] {
            f(r);
        }
    };
    match op {
        Op::Const(_) | Op::Load(_) => {}
        Op::Add { pos, neg } => {
            range(*pos, f);
            range(*neg, f);
        }
        Op::Mul { args: a, .. } | Op::Select { args: a, .. } => range(*a, f),
        Op::Div(a, b) | Op::PowF(a, b) | Op::Call2(_, a, b) => {
            f(a);
            f(b);
        }
        Op::Neg(a) | Op::PowI(a, _) | Op::Sqrt(a) | Op::Call1(_, a) => f(a),
    }
}

/// Rewrites operands and `roots` to physical registers; returns each instruction's
/// destination register and the number of registers used.
pub(crate) fn allocate(ops: &mut [Op], args: &mut [u32], roots: &mut [u32]) -> (Vec<u32>, usize) {
    let n = ops.len();
    // last[r] = index of the last instruction reading r (roots live to the end)
    let mut last = vec![0usize; n];
    for (i, op) in ops.iter_mut().enumerate() {
        operands(op, args, &mut |r| last[*r as usize] = i);
    }
    let mut is_root = vec![false; n];
    for &r in roots.iter() {
        last[r as usize] = usize::MAX;
        is_root[r as usize] = true;
    }
    let mut phys = vec![0u32; n];
    let mut freed = vec![false; n];
    let mut free: Vec<u32> = Vec::new();
    let mut used = 0u32;
    for i in 0..n {
        let mut dying = Vec::new();
        operands(&mut ops[i], args, &mut |r| {
            let v = *r as usize;
            *r = phys[v];
            if last[v] == i && !freed[v] {
                freed[v] = true;
                dying.push(phys[v]);
            }
        });
        // operands are read before the result is written, so the result may reuse them
        free.extend(dying);
        phys[i] = free.pop().unwrap_or_else(|| {
            used += 1;
            used - 1
        });
        if last[i] == 0 && !is_root[i] {
            // never read: its register is free again right away
            free.push(phys[i]);
        }
    }
    for r in roots.iter_mut() {
        *r = phys[*r as usize];
    }
    (phys, used as usize)
}
