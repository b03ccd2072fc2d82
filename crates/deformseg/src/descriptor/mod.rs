//! Descriptors: what is measured per triangle and frame, and its normalisation.
//!
//! - [`strain`]: the paper's descriptor, each triangle's principal strain against the
//!   reference frame (§3.1);
//! - [`normalise`]: the Gaussian normalisation of eq. (1), which turns a descriptor into the
//!   frame vectors s̄ that [`crate::dissimilarity`] compares.
//!
//! A new descriptor is a module here that yields an M frames × N values matrix
//! ([`strain::StrainMatrix`]), normalised per kind by eq. (1).

pub mod normalise;
pub mod strain;
