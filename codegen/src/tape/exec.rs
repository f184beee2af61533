//! The tape's executable form: runs of instructions of one kind ("batches"), each run
//! executed by a tight loop of its own. The scheduler (`schedule.rs`) orders the
//! instructions so that runs are long; executing a run costs one dispatch instead of
//! one per instruction, and its instructions are independent of each other, so the
//! processor overlaps them. Every instruction computes exactly what its [`Op`] did, in
//! the same order of floating-point operations.

use super::tape::Op;
use crate::sym::pow_f64;
use modeldsl::{Cmp, Func};

/// The shape of an instruction: what a batch's loop computes for each of its entries.
/// `r` is the register file, `a`, `b`, `c` the entry's operand registers, `k` its
/// coefficient (see [`Ins`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Kind {
    /// `k`.
    Const,
    /// `slots[a]`.
    Load,
    /// `r[a] + r[b]`.
    Add2,
    /// `r[a] + r[b] + r[c]`.
    Add3,
    /// `r[a] - r[b]`.
    Sub,
    /// `r[a] + r[b] - r[c]`.
    Add2Sub,
    /// `Σ r[args[a..a+b]] - Σ r[args[a+b..a+b+c]]`.
    AddN,
    /// `r[a] * r[b]`.
    Mul2,
    /// `r[a] * r[b] * r[c]`.
    Mul3,
    /// `k * r[a]`.
    Scale,
    /// `k * (r[a] * r[b])`.
    Scale2,
    /// `k * Π r[args[a..a+b]]` (`k == 1` skips the scaling).
    MulN,
    /// `r[a] / r[b]`.
    Div,
    /// `-r[a]`.
    Neg,
    /// `r[a] * r[a]`.
    Sq,
    /// `r[a]^c` (`c` holds the `i32` exponent's bits).
    PowI,
    /// `r[a]^r[b]` (see `pow_f64`).
    PowF,
    /// `sqrt(r[a])`.
    Sqrt,
    /// `f(r[a])`.
    Call1(Func),
    /// `f(r[a], r[b])`.
    Call2(Func),
    /// The conditional: with `[l, m, x, y] = args[a..a+4]`, `r[x]` where `r[l] OP r[m]`
    /// holds, else `r[y]`.
    Select(Cmp),
}

/// The kind an allocated or virtual `op` lowers to (it depends on the shape only).
pub(crate) fn kind_of(op: &Op) -> Kind {
    match *op {
        Op::Const(_) => Kind::Const,
        Op::Load(_) => Kind::Load,
        Op::Add { pos, neg } => match (pos.1, neg.1) {
            (2, 0) => Kind::Add2,
            (3, 0) => Kind::Add3,
            (1, 1) => Kind::Sub,
            (2, 1) => Kind::Add2Sub,
            _ => Kind::AddN,
        },
        Op::Mul { coef, args } => match (args.1, coef == 1.0) {
            (2, true) => Kind::Mul2,
            (3, true) => Kind::Mul3,
            (1, false) => Kind::Scale,
            (2, false) => Kind::Scale2,
            _ => Kind::MulN,
        },
        Op::Div(..) => Kind::Div,
        Op::Neg(_) => Kind::Neg,
        Op::PowI(_, 2) => Kind::Sq,
        Op::PowI(..) => Kind::PowI,
        Op::PowF(..) => Kind::PowF,
        Op::Sqrt(_) => Kind::Sqrt,
        Op::Call1(f, _) => Kind::Call1(f),
        Op::Call2(f, ..) => Kind::Call2(f),
        Op::Select { cmp, .. } => Kind::Select(cmp),
    }
}

/// One entry of a batch: destination register `d`, operands `a`, `b`, `c` and
/// coefficient `k`, read as its batch's [`Kind`] says.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Ins {
    d: u32,
    a: u32,
    b: u32,
    c: u32,
    k: f64,
}

/// A run of entries `start..end` of one kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Batch {
    kind: Kind,
    start: u32,
    end: u32,
}

/// The executable program: batches over entries, with the operand lists of the n-ary
/// kinds.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Code {
    batches: Vec<Batch>,
    ins: Vec<Ins>,
    args: Vec<u32>,
}

impl Code {
    /// Lowers allocated `ops` (destinations `dst`, operand lists in `args`), grouping
    /// consecutive instructions of one kind into a batch.
    pub(crate) fn lower(ops: &[Op], dst: &[u32], args: &[u32]) -> Code {
        let list = |(s, n): (u32, u32)| &args[s as usize..(s + n) as usize];
        let mut code = Code::default();
        for (op, &d) in ops.iter().zip(dst) {
            let kind = kind_of(op);
            // the operand registers, in order (a sum's negated terms after its others)
            let (regs, k): (Vec<u32>, f64) = match *op {
                Op::Const(x) => (Vec::new(), x),
                Op::Load(s) => (vec![s], 0.0),
                Op::Add { pos, neg } => ([list(pos), list(neg)].concat(), 0.0),
                Op::Mul { coef, args: r } => (list(r).to_vec(), coef),
                Op::Select { args: r, .. } => (list(r).to_vec(), 0.0),
                Op::Div(a, b) | Op::PowF(a, b) | Op::Call2(_, a, b) => (vec![a, b], 0.0),
                Op::PowI(a, n) => (vec![a, 0, n as u32], 0.0),
                Op::Neg(a) | Op::Sqrt(a) | Op::Call1(_, a) => (vec![a], 0.0),
            };
            let ins = match (kind, op) {
                // n-ary kinds: the operands go to the argument list; `a` is its start,
                // `b` the number of (positive) terms, `c` the number of negated ones
                (Kind::AddN, &Op::Add { pos, neg }) => {
                    let start = code.args.len() as u32;
                    code.args.extend_from_slice(&regs);
                    Ins {
                        d,
                        a: start,
                        b: pos.1,
                        c: neg.1,
                        k,
                    }
                }
                (Kind::MulN, &Op::Mul { args: r, .. })
                | (Kind::Select(_), &Op::Select { args: r, .. }) => {
                    let start = code.args.len() as u32;
                    code.args.extend_from_slice(&regs);
                    Ins {
                        d,
                        a: start,
                        b: r.1,
                        c: 0,
                        k,
                    }
                }
                _ => {
                    let at = |i: usize| regs.get(i).copied().unwrap_or(0);
                    Ins {
                        d,
                        a: at(0),
                        b: at(1),
                        c: at(2),
                        k,
                    }
                }
            };
            let end = code.ins.len() as u32;
            match code.batches.last_mut() {
                Some(b) if b.kind == kind => b.end = end + 1,
                _ => code.batches.push(Batch {
                    kind,
                    start: end,
                    end: end + 1,
                }),
            }
            code.ins.push(ins);
        }
        code
    }

    /// Number of batches (one dispatch each).
    #[cfg(test)]
    pub(crate) fn batches(&self) -> usize {
        self.batches.len()
    }

    /// Runs the program over the registers `r`, reading symbols from `slots`.
    pub(crate) fn run(&self, slots: &[f64], r: &mut [f64]) {
        let args = &self.args;
        let list = |s: u32, n: u32| &args[s as usize..(s + n) as usize];
        for b in &self.batches {
            let ins = &self.ins[b.start as usize..b.end as usize];
            macro_rules! each {
                (|$i:ident| $v:expr) => {
                    for $i in ins {
                        r[$i.d as usize] = $v;
                    }
                };
            }
            match b.kind {
                Kind::Const => each!(|i| i.k),
                Kind::Load => each!(|i| slots[i.a as usize]),
                Kind::Add2 => each!(|i| r[i.a as usize] + r[i.b as usize]),
                Kind::Add3 => each!(|i| r[i.a as usize] + r[i.b as usize] + r[i.c as usize]),
                Kind::Sub => each!(|i| r[i.a as usize] - r[i.b as usize]),
                Kind::Add2Sub => each!(|i| r[i.a as usize] + r[i.b as usize] - r[i.c as usize]),
                Kind::AddN => each!(|i| {
                    let p: f64 = list(i.a, i.b).iter().map(|&j| r[j as usize]).sum();
                    if i.c == 0 {
                        p
                    } else {
                        let m: f64 = list(i.a + i.b, i.c).iter().map(|&j| r[j as usize]).sum();
                        p - m
                    }
                }),
                Kind::Mul2 => each!(|i| r[i.a as usize] * r[i.b as usize]),
                Kind::Mul3 => each!(|i| r[i.a as usize] * r[i.b as usize] * r[i.c as usize]),
                Kind::Scale => each!(|i| i.k * r[i.a as usize]),
                Kind::Scale2 => each!(|i| i.k * (r[i.a as usize] * r[i.b as usize])),
                Kind::MulN => each!(|i| {
                    let p: f64 = list(i.a, i.b).iter().map(|&j| r[j as usize]).product();
                    if i.k == 1.0 { p } else { i.k * p }
                }),
                Kind::Div => each!(|i| r[i.a as usize] / r[i.b as usize]),
                Kind::Neg => each!(|i| -r[i.a as usize]),
                Kind::Sq => each!(|i| r[i.a as usize] * r[i.a as usize]),
                Kind::PowI => each!(|i| r[i.a as usize].powi(i.c as i32)),
                Kind::PowF => each!(|i| pow_f64(r[i.a as usize], r[i.b as usize])),
                Kind::Sqrt => each!(|i| r[i.a as usize].sqrt()),
                Kind::Call1(Func::Sin) => each!(|i| r[i.a as usize].sin()),
                Kind::Call1(Func::Cos) => each!(|i| r[i.a as usize].cos()),
                Kind::Call1(f) => each!(|i| f.apply(&[r[i.a as usize]])),
                Kind::Call2(f) => each!(|i| f.apply(&[r[i.a as usize], r[i.b as usize]])),
                Kind::Select(c) => each!(|i| {
                    let [l, m, x, y] = [0, 1, 2, 3].map(|k| r[args[(i.a + k) as usize] as usize]);
                    if c.holds(l, m) { x } else { y }
                }),
            }
        }
    }
}
