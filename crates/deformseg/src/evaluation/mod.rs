//! Evaluation: truth, scores, θ1 fitting and the evaluation suite.
//!
//! - [`truth`]: files of true boundaries;
//! - [`metrics`]: precision, recall and F1 at a tolerance of frames;
//! - [`evaluate`]: any method on a sequence, scored against its truth;
//! - [`fit_theta`]: θ1 learned from labelled sequences, or chosen without truth;
//! - [`suite`]: every method on the labelled synthetic and shared sequences
//!   (`docs/results.md`).

pub mod evaluate;
pub mod fit_theta;
pub mod metrics;
pub mod suite;
pub mod truth;
