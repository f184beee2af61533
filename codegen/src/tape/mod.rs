//! The run-time evaluator: derived equations compiled to instruction tapes and evaluated
//! without allocation, and the sparse solve of `M u' = f` executed from its plan. This is
//! the engine behind models that were not compiled into the binary, and the reference
//! the generated code is tested against.
//!
//! - `tape.rs`: expressions → register instructions ([`Tape`]); `schedule.rs` orders them
//!   by kind, `regalloc.rs` reuses dead registers, `exec.rs` lowers them to runs of one
//!   kind, each executed by its own loop; `count.rs` counts their operations ([`OpCount`]).
//! - `program.rs`: one model's tapes over one slot layout ([`Program`], [`Layout`]).
//! - `plan.rs`: the sparse LDLᵀ plan of the mass matrix's pattern ([`SolvePlan`]), which
//!   the Rust emitter unrolls and `solve.rs` executes ([`solve_planned`]).

mod count;
mod exec;
mod plan;
mod program;
mod regalloc;
mod schedule;
mod solve;
#[allow(clippy::module_inception)]
mod tape;

#[cfg(test)]
mod perf_tests;

pub use count::{OpCount, op_count, op_count_tree};
pub use plan::{FactorOp, PlanOpCount, SolvePlan, SolveStep};
pub use program::{Layout, Program, Terms, Workspace};
pub use solve::{solve_planned, solve_spd};
pub use tape::{Tape, TapeError};
