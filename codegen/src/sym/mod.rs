//! kanesim's symbolic engine, the algebra only: a hash-consed pool of canonical
//! expressions with exact rational arithmetic, differentiation, substitution, expansion,
//! reference evaluation and common-subexpression elimination. Printing lives in
//! [`crate::emit`], run-time evaluation in [`crate::tape`].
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
//! use codegen::sym::{Pool, Sym};
//! let mut p = Pool::new();
//! let q = p.sym(Sym::Coord(0));
//! let (s, c) = (p.sin(q), p.cos(q));
//! let s2 = p.powi(s, 2);
//! let c2 = p.powi(c, 2);
//! let one = p.add(s2, c2);
//! assert_eq!(p.as_f64(one), Some(1.0));
//! let d = p.diff(s2, Sym::Coord(0)); // 2 sin(q) cos(q)
//! let x = p.eval(d, &|_| 0.3);
//! assert!((x - (0.6f64).sin()).abs() < 1e-15);
//! ```

mod angle_sum;
mod cancel;
mod cse;
mod diff;
mod eval;
mod expand;
mod factor;
mod func;
mod hash;
mod num;
mod pairs;
mod pool;
mod product;
mod subs;
mod sum;
mod switches;
mod trig_split;
pub mod walk;

#[cfg(test)]
mod branch_tests;
#[cfg(test)]
mod canon_tests;
#[cfg(test)]
pub(crate) mod testutil;

pub use cse::{Cse, cse};
pub(crate) use eval::pow_f64;
pub(crate) use hash::{FxMap, FxSet};
pub use modeldsl::Func;
pub use num::Num;
pub use pool::{Id, Kids, Node, Pool, Sym};
