//! ANFIS, the adaptive-network-based fuzzy inference system of Jang (1993) that the
//! paper's controller uses to choose the damping C from the dominant vibration
//! frequencies (§6, equations 3–9).
//!
//! A first- or zero-order Takagi–Sugeno system with any number of inputs and one output:
//! membership functions ([`membership`]) give each input's degrees (layer 1), rules
//! ([`rules`]) multiply them into firing strengths (layer 2), which are normalised
//! (layer 3), weight the rules' linear outputs (layer 4) and are summed (layer 5) —
//! see [`forward`]. [`learning`] trains a system with Jang's hybrid rule: consequents by
//! least squares ([`lse`], QR + SVD) and premise parameters by gradient descent
//! ([`gradient`]) with a normalised step whose length adapts ([`stepsize`]).
//!
//! ```
//! use sim::anfis::{Anfis, MfKind, Order, RuleKind, Structure, TrainOptions, jang, train};
//! let data = jang::sinc_surface();
//! let structure = Structure { mfs: vec![4], mf_kind: MfKind::Gbell, rules: RuleKind::Grid, order: Order::First };
//! let mut fis = Anfis::initial(&structure, &["x".into(), "y".into()], "z", &data).unwrap();
//! let report = train(&mut fis, &data, None, &TrainOptions { epochs: 5, ..Default::default() }, |_| {}).unwrap();
//! assert_eq!(report.epochs.len(), 5);
//! assert!(fis.predict(&[0.0, 0.0]).is_some());
//! ```

pub mod data;
pub mod error;
pub mod forward;
pub mod gradient;
pub mod jang;
pub mod learning;
pub mod lse;
pub mod membership;
pub mod model;
pub mod rules;
pub mod stepsize;

#[cfg(test)]
mod validation;

pub use data::{Samples, Table};
pub use error::{AnfisError, Result};
pub use forward::Layers;
pub use learning::{EpochRecord, Method, StopReason, TrainOptions, TrainReport, train};
pub use membership::{MembershipFn, MfKind};
pub use model::{Anfis, Input, Order, Rule, Structure};
pub use rules::RuleKind;
pub use stepsize::StepSchedule;
