//! # deformseg
//!
//! Temporal segmentation of deforming meshes, by the method of "Temporal Segmentation of
//! Deforming Meshes" (Luo, Seo, Cordier). The folders follow the method's stages:
//!
//! 1. [`descriptor`]: per-triangle strain against a reference frame
//!    ([`descriptor::strain`]), Gaussian-normalised (eq. 1, [`descriptor::normalise`]);
//! 2. [`dissimilarity`]: frame dissimilarities D_f (eq. 2, [`dissimilarity::frame`]) and
//!    within-segment dissimilarities D_s (eq. 3, [`dissimilarity::within_segment`], or
//!    [`dissimilarity::band`] on long inputs);
//! 3. [`segmenter`]: the threshold ρ = θ1 · max D_s and Algorithm 1
//!    ([`segmenter::paper::algorithm1`]), the merging of short segments
//!    ([`segmenter::paper::merge`]), and the baselines ([`segmenter::baseline`]);
//! 4. [`evaluation`]: scores against truth, θ1 fitting and the evaluation suite.
//!
//! [`pipeline::analyse`] runs the paper's route through them on any
//! [`sequence::FrameSource`]; [`io`] reads frames from files and [`synth`] makes sequences
//! with known truth.
//!
//! ```
//! use deformseg::{params::Params, pipeline::{analyse, Reference}, synth};
//! let creature = synth::creature(&synth::SynthConfig { seed: 3, ..Default::default() });
//! let params = Params { theta1: 0.8, ..Params::default() }.validate()?;
//! let analysis = analyse(&creature.sequence, &Reference::Frame(0), &params)?;
//! println!("found {:?}, truth {:?}", analysis.boundaries(), creature.boundaries);
//! # Ok::<(), deformseg::Error>(())
//! ```
#![deny(missing_docs)]

pub mod descriptor;
pub mod dissimilarity;
pub mod error;
pub mod evaluation;
pub mod io;
pub mod mesh;
pub mod params;
pub mod pipeline;
pub mod principal_patterns;
pub mod progress;
pub mod segmenter;
pub mod sequence;
pub mod synth;

pub use error::{Error, Result};
