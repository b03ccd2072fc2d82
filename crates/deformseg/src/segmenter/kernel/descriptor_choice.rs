//! Step 7's choice of descriptor for the second pass of a sequence asked for strain (a
//! creature's, a character's): strain and the rotation together, or strain alone, whichever
//! supports its own boundaries more strongly.
//!
//! A creature's parts turn about their joints, and the rotation says about which axis, so
//! strain and the rotation together tell its actions apart better than strain alone (the
//! development creatures 0.974 against 0.936). A skinned character that walks and then runs
//! (Fox) turns the same joints about the same axes in both, and there the rotation blurs the
//! change that strain sees (docs/method.md, step 7). Both routes run, and the one whose
//! boundaries are the more clearly separated wins: each boundary's strength is the cost its
//! removal would add, in frames, on the route's own kernel (its bandwidth the median
//! distance, so both are on one scale), and the route with the larger median strength is
//! kept. The median, not the mean or the least, so that one strong or one weak boundary does
//! not decide. A tie (within
//! [`RELATIVE_TIE`](crate::segmenter::paper::tie::RELATIVE_TIE)) keeps strain and the rotation, the route the
//! method had before the choice. Chosen on the development side only: the shipped choice,
//! the mean, the least strength and the strength per frame were compared there (the mean
//! and the strength per frame lost creatures, the least lost Fox).

use super::order_statistics::upper_median;
use crate::segmenter::paper::tie::ties;

/// The median of `strengths` (the upper one of an even count: the larger of two), 0 when
/// there are none.
///
/// ```
/// use deformseg::segmenter::kernel::descriptor_choice::median_strength;
/// assert_eq!(median_strength(&[3.0, 1.0, 2.0]), 2.0);
/// assert_eq!(median_strength(&[4.0, 1.0]), 4.0);
/// assert_eq!(median_strength(&[]), 0.0);
/// ```
pub fn median_strength(strengths: &[f64]) -> f64 {
    upper_median(strengths).unwrap_or(0.0)
}

/// Whether strain alone's boundaries, of `strain_strengths`, are more strongly supported
/// than strain and the rotation's, of `both_strengths`: a larger median strength by more
/// than a tie.
///
/// ```
/// use deformseg::segmenter::kernel::descriptor_choice::strain_is_stronger;
/// assert!(strain_is_stronger(&[72.0, 60.0], &[62.0, 40.0]));
/// assert!(!strain_is_stronger(&[11.0, 12.0, 9.0], &[13.0, 12.5, 10.0]));
/// assert!(!strain_is_stronger(&[5.0], &[5.0 + 1e-12]));
/// ```
pub fn strain_is_stronger(strain_strengths: &[f64], both_strengths: &[f64]) -> bool {
    let strain = median_strength(strain_strengths);
    let both = median_strength(both_strengths);
    strain > both && !ties(strain, both)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segmenter::paper::tie::RELATIVE_TIE;

    #[test]
    fn a_tie_keeps_strain_and_the_rotation_either_way_round() {
        let near = 7.0 * (1.0 + RELATIVE_TIE / 2.0);
        assert!(!strain_is_stronger(&[near], &[7.0]));
        assert!(!strain_is_stronger(&[7.0], &[near]));
        assert!(strain_is_stronger(&[7.1], &[7.0]));
    }

    #[test]
    fn a_route_without_boundaries_has_no_strength() {
        assert!(!strain_is_stronger(&[], &[]));
        assert!(!strain_is_stronger(&[], &[1.0]));
        assert!(strain_is_stronger(&[1.0], &[]));
    }

    #[test]
    fn one_outlying_boundary_does_not_decide() {
        // Strain's boundaries are weaker but for one very strong one.
        assert!(!strain_is_stronger(&[100.0, 5.0, 5.0], &[8.0, 8.0, 8.0]));
    }
}
