//! What a learned penalty knows of a sequence: the features of Hocking et al., "Learning
//! sparse penalties for change-point detection using max margin interval regression" (ICML
//! 2013) — its length, a noise level from first differences and the spread of D_f — on the
//! frames the kernel compares ([`super::embedding`]).
//!
//! All three are logarithms, so that a linear function of them is a penalty β = e^f that
//! scales as a power of each ([`crate::evaluation::penalty_learning`] fits it).

use super::order_statistics::upper_median;
use crate::descriptor::strain::StrainMatrix;

/// Distances below this are taken for it before their logarithm: a millionth of the
/// embedded frames' scale (unit directions, or eq. (1)'s values in [0, 1]). A sequence
/// whose consecutive frames are mostly identical (a hold) would otherwise give ln 0.
const FLOOR: f64 = 1e-6;

/// A sequence's features.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PenaltyFeatures {
    /// ln M, M the frames.
    pub log_frames: f64,
    /// ln of the median distance between consecutive embedded frames: what changes from one
    /// frame to the next, mostly noise where the motion is slow.
    pub log_noise: f64,
    /// ln of the median distance between any two embedded frames (the Gaussian kernel's
    /// bandwidth): how far apart the sequence's frames are.
    pub log_spread: f64,
}

impl PenaltyFeatures {
    /// The features of `embedded` (M frames × N values) whose median pairwise distance is
    /// `spread`.
    ///
    /// ```
    /// use deformseg::descriptor::strain::StrainMatrix;
    /// use deformseg::segmenter::kernel::penalty_features::PenaltyFeatures;
    /// let frames = StrainMatrix::from_frame_major(4, 1, vec![0.0, 1.0, 2.0, 3.0]);
    /// let features = PenaltyFeatures::new(&frames, 1.5);
    /// assert!((features.log_frames - 4f64.ln()).abs() < 1e-12);
    /// assert!(features.log_noise.abs() < 1e-12);
    /// ```
    pub fn new(embedded: &StrainMatrix, spread: f64) -> Self {
        let frames = embedded.frames();
        let steps: Vec<f64> = (1..frames)
            .map(|f| {
                embedded
                    .frame(f)
                    .iter()
                    .zip(embedded.frame(f - 1))
                    .map(|(&a, &b)| (f64::from(a) - f64::from(b)).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .collect();
        let noise = upper_median(&steps).unwrap_or(0.0);
        Self {
            log_frames: (frames.max(1) as f64).ln(),
            log_noise: noise.max(FLOOR).ln(),
            log_spread: spread.max(FLOOR).ln(),
        }
    }

    /// The features as a vector: ln M, ln noise, ln spread.
    pub fn values(&self) -> [f64; 3] {
        [self.log_frames, self.log_noise, self.log_spread]
    }
}
