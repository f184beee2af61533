//! kanesim's symbolic engine: a hash-consed pool of canonical expressions with exact
//! rational arithmetic, differentiation, substitution, evaluation, common-subexpression
//! elimination, an allocation-free evaluation tape and printers (text, LaTeX, Rust).
//!
//! Every constructor on [`Pool`] returns the canonical simplified node, so structurally
//! equal expressions share one [`Id`]. Each simplification rule lives in one place, with
//! a comment naming its identity:
//!
//! - `sum.rs`: flattening, like terms (`2x + 3x = 5x`), `x + 0 = x`, numbers distribute
//!   over sums (`-(a - b) = b - a`), `c m sin²x + c m cos²x = c m`;
//! - `product.rs`: flattening, equal bases (`x x = x²`, `xᵃ xᵇ = xᵃ⁺ᵇ`), one numeric
//!   coefficient, `0 x = 0`, `x¹ = x`, `x⁰ = 1`, `(x y)ⁿ = xⁿ yⁿ`, `(xᵉ)ⁿ = xᵉⁿ`,
//!   `(-A)ⁿ = (-1)ⁿ Aⁿ` for sums `A`, number powers folded;
//! - `func.rs`: numeric folding, parity (`sin(-x) = -sin x`, `cos(-x) = cos x`, …),
//!   `sqrt x = x^(1/2)`, `exp(ln x) = x`, `ln(exp x) = x`, `|c x| = |c| |x|`.
//!
//! Products are never distributed over sums implicitly; [`Pool::expand`] does it on
//! request (e.g. to bring a mass-matrix entry to its textbook form).
//!
//! Children of sums and products are ordered by `Id`, so output is deterministic for a
//! deterministic construction order. Every whole-DAG pass (derivatives, substitution,
//! evaluation, CSE, tape compilation, printing) is iterative, so depth is unbounded.
//!
//! ```
//! use codegen::sym::{Pool, Sym, Tape, text};
//! let mut p = Pool::new();
//! let q = p.sym(Sym::Coord(0));
//! let (s, c) = (p.sin(q), p.cos(q));
//! let s2 = p.powi(s, 2);
//! let c2 = p.powi(c, 2);
//! let one = p.add(s2, c2);
//! assert_eq!(p.as_f64(one), Some(1.0));
//! let d = p.diff(s2, Sym::Coord(0)); // 2 sin(q) cos(q)
//! let tape = Tape::compile(&p, &[d], &|s| (s == Sym::Coord(0)).then_some(0)).unwrap();
//! let (mut scratch, mut out) = (vec![0.0; tape.scratch_len()], [0.0]);
//! tape.eval(&[0.3], &mut scratch, &mut out);
//! assert!((out[0] - (0.6f64).sin()).abs() < 1e-15);
//! assert_eq!(text(&p, q, &|_| "q".into()), "q");
//! ```

mod count;
mod cse;
mod diff;
mod eval;
mod exec;
mod expand;
mod func;
mod hash;
mod latex;
mod num;
mod pool;
mod print;
mod product;
mod regalloc;
mod rust;
mod schedule;
mod subs;
mod sum;
mod tape;
mod text;
pub mod walk;

#[cfg(test)]
mod canon_tests;
#[cfg(test)]
mod perf_tests;
#[cfg(test)]
mod testutil;

pub use count::{OpCount, op_count, op_count_tree};
pub use cse::{Cse, cse};
pub use latex::latex;
pub use modeldsl::Func;
pub use num::Num;
pub use pool::{Id, Kids, Node, Pool, Sym};
pub use rust::rust_tokens;
pub use tape::{Tape, TapeError};
pub use text::text;
