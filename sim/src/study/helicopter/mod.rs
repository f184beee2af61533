//! The helicopter studies' shared kernel: what the vibration, stability and isolation
//! studies all do with a model of the Calibre 3 kind (`models/calibre3.mdl`) before each
//! analyses it its own way. [`names`] lists the parameters, coordinates and outputs they
//! expect; [`rotor`] its rotor's closed-form frequencies and spectral lines; [`runs`] opens the model with a study's overrides, runs one simulation and
//! takes the fuselage's signals from it; [`steady`] is its rotor period, its support and
//! the periodic orbit a run may start from (by [`crate::linear::periodic`]).
//!
//! Everything model-independent lives below the studies (`crate::simulate`,
//! `crate::linear`, `crate::spectrum`); this module is where the studies' knowledge of
//! the helicopter's names is kept, in one place.

pub mod names;
pub mod rotor;
pub mod runs;
pub mod steady;
