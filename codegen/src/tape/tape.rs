//! A flat instruction tape: expressions compiled once into register instructions and
//! evaluated without allocation. Registers are reused once dead (see `regalloc.rs`);
//! symbols are read from a caller-supplied slot array.

use super::exec::Code;
use crate::sym::{FxMap, Id, Node, Num, Pool, Sym};
use modeldsl::{Cmp, Func};
use std::ops::Neg as _;

/// One tape instruction; operands are register indices.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Op {
    /// A constant.
    Const(f64),
    /// `slots[i]`.
    Load(u32),
    /// `Σ args[pos] - Σ args[neg]` (ranges into the argument list).
    Add { pos: (u32, u32), neg: (u32, u32) },
    /// `coef * Π args[range]`.
    Mul { coef: f64, args: (u32, u32) },
    /// `a / b`.
    Div(u32, u32),
    /// `-a`.
    Neg(u32),
    /// `a^n`.
    PowI(u32, i32),
    /// `a^b` (see `pow_f64`).
    PowF(u32, u32),
    /// `sqrt(a)`.
    Sqrt(u32),
    /// `f(a)`.
    Call1(Func, u32),
    /// `f(a, b)`.
    Call2(Func, u32, u32),
    /// The conditional: `args = [l, r, a, b]` (a range into the argument list), the
    /// value `a` where `l OP r` holds, else `b`. Both branches are evaluated.
    Select { cmp: Cmp, args: (u32, u32) },
}

/// Why a tape, a program or a solve plan could not be built.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TapeError {
    /// The expression uses a symbol that the slot layout does not place.
    #[error("symbol {0:?} has no slot in the layout")]
    UnboundSymbol(Sym),
    /// An elimination order of the wrong length.
    #[error("an order of {len} speeds for {n}")]
    OrderLength {
        /// The order's length.
        len: usize,
        /// The number of speeds.
        n: usize,
    },
    /// An elimination order that is not a permutation.
    #[error("{order:?} is not a permutation of 0..{n}")]
    NotAPermutation {
        /// The order given.
        order: Vec<usize>,
        /// The number of speeds.
        n: usize,
    },
}

/// Compiled, allocation-free evaluator of a list of root expressions.
#[derive(Clone, Debug)]
pub struct Tape {
    /// The instructions before lowering (what operation counts are taken over).
    pub(crate) ops: Vec<Op>,
    /// The executable form: `ops` scheduled, register-allocated and batched.
    code: Code,
    roots: Vec<u32>,
    n_regs: usize,
    n_slots: usize,
}

/// The nodes a node's instructions read (its "needs"): its children, except that the
/// bases of negative numeric powers in products and the factors of negated terms in sums
/// are read directly (the tape divides and subtracts instead of forming `x^-1` or `-x`).
pub(crate) fn needs(pool: &Pool, n: Id, out: &mut Vec<Id>) {
    match pool.node(n) {
        Node::Num(_) | Node::Sym(_) => {}
        Node::Add(kids) => {
            for &t in kids.iter() {
                if pool.coef_rest(t).0.is_negative() && matches!(pool.node(t), Node::Mul(_)) {
                    mul_needs(pool, t, out);
                } else if pool.as_num(t).is_none() {
                    out.push(t);
                }
            }
        }
        Node::Mul(_) => mul_needs(pool, n, out),
        Node::Pow(b, e) => {
            out.push(*b);
            if pool.as_num(*e).is_none() {
                out.push(*e);
            }
        }
        Node::Call(_, kids) => out.extend_from_slice(kids),
    }
}

fn neg_exponent(pool: &Pool, f: Id) -> Option<(Id, Num)> {
    match pool.node(f) {
        Node::Pow(b, e) => match pool.as_num(*e) {
            Some(n) if n.is_negative() => Some((*b, n.neg())),
            _ => None,
        },
        _ => None,
    }
}

fn mul_needs(pool: &Pool, n: Id, out: &mut Vec<Id>) {
    let Node::Mul(kids) = pool.node(n) else {
        return;
    };
    for &f in kids.iter() {
        if pool.as_num(f).is_some() {
            continue;
        }
        match neg_exponent(pool, f) {
            Some((b, _)) => out.push(b),
            None => out.push(f),
        }
    }
}

/// Reverse-free post-order over the needs graph.
pub(crate) fn needs_postorder(pool: &Pool, roots: &[Id]) -> Vec<Id> {
    let mut seen = crate::sym::FxSet::default();
    let mut out = Vec::new();
    let mut stack: Vec<(Id, Vec<Id>, usize)> = Vec::new();
    for &r in roots {
        if !seen.insert(r) {
            continue;
        }
        let mut k = Vec::new();
        needs(pool, r, &mut k);
        stack.push((r, k, 0));
        while let Some(top) = stack.last_mut() {
            if top.2 < top.1.len() {
                let c = top.1[top.2];
                top.2 += 1;
                if seen.insert(c) {
                    let mut k = Vec::new();
                    needs(pool, c, &mut k);
                    stack.push((c, k, 0));
                }
            } else {
                out.push(top.0);
                stack.pop();
            }
        }
    }
    out
}

/// A needs-graph node and the half-open range of the instructions compiled for it.
pub(crate) type Span = (Id, usize, usize);

struct Compiler<'a> {
    pool: &'a Pool,
    ops: Vec<Op>,
    args: Vec<u32>,
    reg: FxMap<Id, u32>,
    consts: FxMap<u64, u32>,
    n_slots: usize,
}

impl Compiler<'_> {
    fn emit(&mut self, op: Op) -> u32 {
        self.ops.push(op);
        (self.ops.len() - 1) as u32
    }

    fn constant(&mut self, x: f64) -> u32 {
        if let Some(&r) = self.consts.get(&x.to_bits()) {
            return r;
        }
        let r = self.emit(Op::Const(x));
        self.consts.insert(x.to_bits(), r);
        r
    }

    fn range(&mut self, regs: &[u32]) -> (u32, u32) {
        let start = self.args.len() as u32;
        self.args.extend_from_slice(regs);
        (start, regs.len() as u32)
    }

    /// `b^e` for a numeric exponent `e`.
    fn pow_num(&mut self, b: u32, e: Num) -> u32 {
        match e {
            Num::Rat(1, 1) => b,
            Num::Rat(1, 2) => self.emit(Op::Sqrt(b)),
            Num::Rat(n, 1) if i32::try_from(n).is_ok() => self.emit(Op::PowI(b, n as i32)),
            _ => {
                let c = self.constant(e.to_f64());
                self.emit(Op::PowF(b, c))
            }
        }
    }

    /// `scale * Π factors` of a product node, `scale` replacing its coefficient.
    fn product(&mut self, n: Id, scale: Num) -> u32 {
        let Node::Mul(kids) = self.pool.node(n) else {
            return self.reg[&n];
        };
        let (mut num, mut den) = (Vec::new(), Vec::new());
        for &f in kids.iter() {
            if self.pool.as_num(f).is_some() {
                continue;
            }
            match neg_exponent(self.pool, f) {
                Some((b, e)) => {
                    let br = self.reg[&b];
                    den.push(self.pow_num(br, e));
                }
                None => num.push(self.reg[&f]),
            }
        }
        let neg = scale.is_negative();
        let c = scale.abs().to_f64();
        let top = match (num.len(), c == 1.0) {
            (0, _) => self.constant(c),
            (1, true) => num[0],
            _ => {
                let args = self.range(&num);
                self.emit(Op::Mul { coef: c, args })
            }
        };
        let v = match den.len() {
            0 => top,
            1 => self.emit(Op::Div(top, den[0])),
            _ => {
                let args = self.range(&den);
                let d = self.emit(Op::Mul { coef: 1.0, args });
                self.emit(Op::Div(top, d))
            }
        };
        if neg { self.emit(Op::Neg(v)) } else { v }
    }

    fn node(&mut self, n: Id, slot_of: &dyn Fn(Sym) -> Option<usize>) -> Result<u32, TapeError> {
        let pool = self.pool;
        Ok(match pool.node(n) {
            Node::Num(x) => self.constant(x.to_f64()),
            Node::Sym(s) => {
                let slot = slot_of(*s).ok_or(TapeError::UnboundSymbol(*s))?;
                self.n_slots = self.n_slots.max(slot + 1);
                self.emit(Op::Load(slot as u32))
            }
            Node::Add(kids) => {
                let (mut pos, mut neg) = (Vec::new(), Vec::new());
                for &t in kids.iter() {
                    let (c, _) = pool.coef_rest(t);
                    if let Some(x) = pool.as_num(t) {
                        let r = self.constant(x.abs().to_f64());
                        if x.is_negative() {
                            neg.push(r)
                        } else {
                            pos.push(r)
                        }
                    } else if c.is_negative() && matches!(pool.node(t), Node::Mul(_)) {
                        neg.push(self.product(t, c.neg()));
                    } else {
                        pos.push(self.reg[&t]);
                    }
                }
                let pos = self.range(&pos);
                let neg = self.range(&neg);
                self.emit(Op::Add { pos, neg })
            }
            Node::Mul(_) => {
                let (c, _) = pool.coef_rest(n);
                self.product(n, c)
            }
            Node::Pow(b, e) => {
                let br = self.reg[b];
                match pool.as_num(*e) {
                    Some(x) if x.is_negative() => {
                        let d = self.pow_num(br, x.neg());
                        let one = self.constant(1.0);
                        self.emit(Op::Div(one, d))
                    }
                    Some(x) => self.pow_num(br, x),
                    None => {
                        let er = self.reg[e];
                        self.emit(Op::PowF(br, er))
                    }
                }
            }
            Node::Call(f, kids) => match (*f, kids.len()) {
                (Func::If(cmp), _) => {
                    let regs: Vec<u32> = kids.iter().map(|k| self.reg[k]).collect();
                    let args = self.range(&regs);
                    self.emit(Op::Select { cmp, args })
                }
                (f, 1) => {
                    let a = self.reg[&kids[0]];
                    self.emit(Op::Call1(f, a))
                }
                (f, _) => {
                    let (a, b) = (self.reg[&kids[0]], self.reg[&kids[1]]);
                    self.emit(Op::Call2(f, a, b))
                }
            },
        })
    }
}

impl Tape {
    /// Compiles `roots`; `slot_of` places each symbol in the slot array given to
    /// [`Tape::eval`]. Fails if a symbol has no slot.
    pub fn compile(
        pool: &Pool,
        roots: &[Id],
        slot_of: &dyn Fn(Sym) -> Option<usize>,
    ) -> Result<Tape, TapeError> {
        Ok(Tape::compile_counted(pool, roots, slot_of)?.0)
    }

    /// Compiles, also returning each needs-graph node's first and one-past-last
    /// instruction, in needs post-order.
    pub(crate) fn compile_counted(
        pool: &Pool,
        roots: &[Id],
        slot_of: &dyn Fn(Sym) -> Option<usize>,
    ) -> Result<(Tape, Vec<Span>), TapeError> {
        Tape::build(pool, roots, slot_of, true)
    }

    /// Compiles; `schedule` groups instructions by kind (off only to test that the
    /// order does not change any result).
    fn build(
        pool: &Pool,
        roots: &[Id],
        slot_of: &dyn Fn(Sym) -> Option<usize>,
        schedule: bool,
    ) -> Result<(Tape, Vec<Span>), TapeError> {
        let mut c = Compiler {
            pool,
            ops: Vec::new(),
            args: Vec::new(),
            reg: FxMap::default(),
            consts: FxMap::default(),
            n_slots: 0,
        };
        let mut spans = Vec::new();
        for n in needs_postorder(pool, roots) {
            let start = c.ops.len();
            let r = c.node(n, slot_of)?;
            c.reg.insert(n, r);
            spans.push((n, start, c.ops.len()));
        }
        let roots = roots.iter().map(|r| c.reg[r]).collect();
        let (mut ops, mut args) = (c.ops.clone(), c.args);
        let mut roots: Vec<u32> = roots;
        if schedule {
            super::schedule::by_kind(&mut ops, &mut args, &mut roots);
        }
        let (dst, n_regs) = super::regalloc::allocate(&mut ops, &mut args, &mut roots);
        let code = Code::lower(&ops, &dst, &args);
        let tape = Tape {
            ops: c.ops,
            code,
            roots,
            n_regs,
            n_slots: c.n_slots,
        };
        Ok((tape, spans))
    }

    /// Length of the scratch array [`Tape::eval`] needs.
    pub fn scratch_len(&self) -> usize {
        self.n_regs
    }

    /// Number of slots the tape reads (one more than the highest slot index used).
    pub fn slots_len(&self) -> usize {
        self.n_slots
    }

    /// Number of outputs (roots).
    pub fn outputs_len(&self) -> usize {
        self.roots.len()
    }

    /// Number of instructions.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// True if the tape has no instructions.
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Evaluates every root into `out` (`out.len() == roots`), using `scratch`
    /// (`scratch.len() >= scratch_len()`) and reading symbols from `slots`.
    /// Panics if the arrays are too short (a caller bug, not a data error).
    pub fn eval(&self, slots: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        self.code.run(slots, scratch);
        for (o, &r) in out.iter_mut().zip(&self.roots) {
            *o = scratch[r as usize];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sym::testutil::{SYMS, T, env, point};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn slot(s: Sym) -> Option<usize> {
        SYMS.iter().position(|&t| t == s)
    }

    #[test]
    fn tape_matches_pool_eval() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        let mut p = Pool::new();
        let mut worst = 0.0f64;
        for _ in 0..100 {
            let mut roots: Vec<Id> = (0..5)
                .map(|_| T::random(&mut rng, 6).build(&mut p))
                .collect();
            let d = p.diff(roots[0], Sym::Speed(0));
            roots.push(d);
            let tape = Tape::compile(&p, &roots, &slot).unwrap();
            let mut scratch = vec![0.0; tape.scratch_len()];
            let mut out = vec![0.0; roots.len()];
            for _ in 0..3 {
                let pt = point(&mut rng);
                tape.eval(&pt, &mut scratch, &mut out);
                let want = p.eval_many(&roots, &env(pt));
                for (g, w) in out.iter().zip(&want) {
                    let rel = (g - w).abs() / w.abs().max(1e-300);
                    if w.abs() > 1e-8 {
                        worst = worst.max(rel);
                    }
                    assert!(rel <= 1e-14 || (g - w).abs() <= 1e-14, "{g} vs {w}");
                }
            }
        }
        assert!(worst <= 1e-14);
    }

    #[test]
    fn scheduling_changes_no_bit_of_any_result() {
        // The batched order evaluates every instruction exactly as the needs order
        // does, so the results are identical, not merely close.
        let mut rng = ChaCha8Rng::seed_from_u64(33);
        let mut p = Pool::new();
        for _ in 0..50 {
            let roots: Vec<Id> = (0..8)
                .map(|_| T::random(&mut rng, 6).build(&mut p))
                .collect();
            let (batched, _) = Tape::build(&p, &roots, &slot, true).unwrap();
            let (plain, _) = Tape::build(&p, &roots, &slot, false).unwrap();
            assert!(batched.code.batches() <= plain.code.batches());
            let pt = point(&mut rng);
            let mut out = [vec![0.0; roots.len()], vec![0.0; roots.len()]];
            for (t, o) in [&batched, &plain].into_iter().zip(&mut out) {
                let mut scratch = vec![0.0; t.scratch_len()];
                t.eval(&pt, &mut scratch, o);
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&out[0]), bits(&out[1]));
        }
    }

    #[test]
    fn eval_many_equals_eval() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let mut p = Pool::new();
        let roots: Vec<Id> = (0..20)
            .map(|_| T::random(&mut rng, 5).build(&mut p))
            .collect();
        let pt = point(&mut rng);
        let many = p.eval_many(&roots, &env(pt));
        for (r, m) in roots.iter().zip(&many) {
            assert_eq!(p.eval(*r, &env(pt)).to_bits(), m.to_bits());
        }
    }

    #[test]
    fn unbound_symbols_are_an_error() {
        let mut p = Pool::new();
        let x = p.sym(Sym::Coord(0));
        let y = p.sym(Sym::Input(7));
        let e = p.mul(x, y);
        let err = Tape::compile(&p, &[e], &slot).unwrap_err();
        assert_eq!(err, TapeError::UnboundSymbol(Sym::Input(7)));
        let t =
            Tape::compile(&p, &[e], &|s| (s == Sym::Coord(0)).then_some(0).or(Some(1))).unwrap();
        let mut scratch = vec![0.0; t.scratch_len()];
        let mut out = [0.0];
        t.eval(&[3.0, 4.0], &mut scratch, &mut out);
        assert_eq!(out[0], 12.0);
        assert_eq!(t.slots_len(), 2);
    }

    #[test]
    fn tape_uses_subtraction_and_division() {
        // x - y/z compiles to loads, one division and one subtraction: no negation or
        // reciprocal instructions.
        let mut p = Pool::new();
        let (x, y, z) = (p.sym(SYMS[0]), p.sym(SYMS[1]), p.sym(SYMS[2]));
        let q = p.div(y, z);
        let e = p.sub(x, q);
        let t = Tape::compile(&p, &[e], &slot).unwrap();
        let kinds: Vec<&Op> = t.ops.iter().filter(|o| !matches!(o, Op::Load(_))).collect();
        assert_eq!(kinds.len(), 2, "{:?}", t.ops);
        let mut scratch = vec![0.0; t.scratch_len()];
        let mut out = [0.0];
        t.eval(&[1.0, 3.0, 4.0, 0.0], &mut scratch, &mut out);
        assert_eq!(out[0], 1.0 - 0.75);
        let c = super::super::op_count(&p, &[e]);
        assert_eq!((c.add, c.mul, c.div, c.total()), (1, 0, 1, 2));
    }
}
