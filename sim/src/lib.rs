//! kanesim's simulator: the [`model::Model`] trait over the generated and interpreted
//! engines, integration, analysis, ANFIS, studies, and the `kanesim` command line.
#![warn(missing_docs)]

pub mod anfis;
pub mod cli;
pub mod integrate;
pub mod io;
pub mod linear;
pub mod model;
pub mod plot;
pub mod signal;
pub mod simulate;
pub mod spectrum;
pub mod study;
