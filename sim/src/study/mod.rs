//! Studies: complete analyses that simulate a model, analyse the results and write a
//! report with its tables, data and pictures.

pub mod bicycle;
pub mod builtin;
pub mod configuration;
mod error;
pub mod headline;
pub mod helicopter;
pub mod isolation;
pub mod outputs;
pub mod shares;
pub mod stability;
pub mod vibration;

pub use error::StudyError;
