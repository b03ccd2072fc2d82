//! # deformseg
//!
//! Temporal segmentation of deforming meshes, by the method of "Temporal Segmentation of
//! Deforming Meshes" (Luo, Seo, Cordier): per-triangle strain against a reference frame
//! ([`strain`]), Gaussian-normalised (eq. 1, [`normalise`]); frame dissimilarities D_f
//! (eq. 2, [`dissimilarity`]); within-segment dissimilarities D_s (eq. 3,
//! [`within_segment`]); the threshold ρ = θ1 · max D_s and Algorithm 1 ([`segment`]); and the
//! merging of short segments ([`merge`]). [`pipeline::analyse`] runs them all on any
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

pub mod avx_transition;
pub mod band;
pub mod baseline;
pub mod byte_size;
pub mod dissimilarity;
pub mod error;
pub mod evaluate;
pub mod fit_theta;
pub mod input_info;
pub mod io;
pub mod matrix;
pub mod merge;
pub mod mesh;
pub mod metrics;
pub mod normalise;
pub mod params;
pub mod pipeline;
pub mod progress;
pub mod segment;
pub mod sequence;
pub mod strain;
pub mod suite;
pub mod summary;
pub mod synth;
pub mod tie;
pub mod truth;
pub mod within_segment;

pub use error::{Error, Result};
