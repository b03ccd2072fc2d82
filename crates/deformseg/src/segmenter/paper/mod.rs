//! The paper's segmenter: Algorithm 1 ([`algorithm1`]) on the within-segment
//! dissimilarities D_s, then the merging of segments shorter than θ2 · M ([`merge`]); every
//! comparison of two D_s values follows the tie rule ([`tie`]). [`consensus`] keeps the
//! boundaries that persist across a range of θ1.

pub mod algorithm1;
pub mod consensus;
pub mod merge;
pub mod tie;
