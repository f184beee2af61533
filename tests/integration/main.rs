//! kanesim workspace integration tests: one binary, one module per subject.

mod bicycle;
mod bicycle_benchmark;
mod branches;
mod build;
mod constraints;
mod dynamics;
mod engines;
mod hand;
mod invariance;
mod linear;
mod quaternion;
mod reactions;
mod reference;
mod rolling;
mod signals;
mod snapshots;
mod speeds;
mod spherical;
mod support;
