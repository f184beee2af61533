//! kanesim workspace integration tests: one binary, one module per subject.

mod branches;
mod build;
mod dynamics;
mod engines;
mod hand;
mod invariance;
mod linear;
mod reference;
mod signals;
mod snapshots;
mod support;
