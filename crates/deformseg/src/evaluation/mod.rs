//! Evaluation: truth, scores, θ1 fitting and the evaluation suite.
//!
//! - [`corpus`]: the labelled corpus, its families and its development and validation
//!   splits;
//! - [`truth`]: files of true boundaries;
//! - [`metrics`]: precision, recall and F1 at a tolerance of frames;
//! - [`evaluate`]: any method on a sequence, scored against its truth;
//! - [`fit_theta`]: θ1 learned from labelled sequences, or chosen without truth;
//! - [`penalty_learning`]: a per-segment penalty learned as a function of each sequence's
//!   features, by max-margin interval regression;
//! - [`study`]: the automatic methods, every descriptor and the baselines on both splits
//!   of the corpus, with θ1 and β learned on development;
//! - [`suite`]: every method on the labelled synthetic and shared sequences
//!   (`docs/results.md`).

pub mod corpus;
pub mod evaluate;
pub mod fit_theta;
pub mod metrics;
pub mod penalty_learning;
pub mod study;
pub mod suite;
pub mod truth;
