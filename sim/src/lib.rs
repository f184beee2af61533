//! kanesim's simulator: the [`model::Model`] trait over the generated and interpreted
//! engines, integration, analysis, ANFIS, studies, and the `kanesim` command line.
#![warn(missing_docs)]

pub mod anfis;
pub mod animate;
pub mod choice;
pub mod cli;
/// Time integration (DOPRI5, DOP853, RK4): the `kanesim-integrate` crate, kept apart so
/// that the FMUs `kanesim fmu` builds step with the same integrator.
pub use kanesim_integrate as integrate;
pub mod fmu;
pub mod io;
pub mod linear;
pub mod model;
pub mod plot;
pub mod signal;
pub mod simulate;
pub mod spectrum;
pub mod study;
