//! Dissimilarities between frames and within windows of frames.
//!
//! - [`frame`]: D_f, eq. (2), the distance between two frames' normalised descriptors,
//!   computed tile by tile from Gram matrices ([`frame::FrameVectors`]);
//! - [`low_rank_bound`]: upper bounds on D_f from a few principal patterns, for the
//!   all-pairs maximum;
//! - [`within_segment`]: D_s, eq. (3), the largest D_f inside a window, as a dense matrix;
//! - [`band`]: what Algorithm 1 needs of D_s on long inputs, in O(M) memory;
//! - [`matrix`]: a dense M × M matrix;
//! - [`symmetric`]: D_f and D_s as their upper triangles, the full matrix on request;
//! - [`avx_transition`]: leaving faer's AVX-512 kernels cleanly;
//! - [`huge_pages`]: huge pages under the dense matrices' fresh allocations.

pub mod avx_transition;
pub mod band;
pub mod frame;
pub mod huge_pages;
pub mod low_rank_bound;
pub mod matrix;
pub mod symmetric;
pub mod within_segment;
