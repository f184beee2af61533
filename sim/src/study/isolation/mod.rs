//! The camera isolation study (the paper's §5–7): the vision platform on a semi-active
//! isolator, the reference table of the best damping per pair of dominant mount
//! frequencies, an ANFIS trained on it, and the closed loop that picks the damping every
//! 0.5 s from the FFT of the fuselage mount's motion, compared with other strategies.

pub mod closed_loop;
pub mod learn;
pub mod metrics;
pub mod oracle;
pub mod plants;
pub mod platform;
pub mod table;

#[cfg(test)]
mod tests;
