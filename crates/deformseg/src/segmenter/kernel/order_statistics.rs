//! Order statistics of a step's values: the upper median and the quantiles by rank that the
//! automatic method's steps read (the frames' steps for cuts and penalty features, the
//! segment lengths for transitions and rests, the boundaries' strengths for step 7's choice,
//! the frames' speeds and their peaks for step 12, the sizes for the moves to rest).
//!
//! One module, so that every step takes a median the same way: the *upper* median (the
//! larger of the two middle values of an even count), which is a value the data holds.
//! Floats are ordered by [`f64::total_cmp`], so a NaN cannot make a sort panic or a median
//! depend on where it sits. Written by hand: the two lines of each are smaller than a
//! dependency, and the crates that compute medians interpolate between the two middle
//! values, which would change the values the steps' constants were chosen against.

use std::cmp::Ordering;

/// A value that order statistics can be taken of: a total order.
pub trait Ranked: Copy {
    /// The total order of `self` and `other`.
    fn order(&self, other: &Self) -> Ordering;
}

impl Ranked for f64 {
    fn order(&self, other: &Self) -> Ordering {
        self.total_cmp(other)
    }
}

impl Ranked for usize {
    fn order(&self, other: &Self) -> Ordering {
        self.cmp(other)
    }
}

/// The upper median of `values` (the larger middle value of an even count), `None` when
/// there are none.
///
/// ```
/// use deformseg::segmenter::kernel::order_statistics::upper_median;
/// assert_eq!(upper_median(&[3.0, 1.0, 2.0]), Some(2.0));
/// assert_eq!(upper_median(&[4.0, 1.0]), Some(4.0));
/// assert_eq!(upper_median(&[40_usize, 10, 30, 20]), Some(30));
/// assert_eq!(upper_median::<f64>(&[]), None);
/// ```
pub fn upper_median<T: Ranked>(values: &[T]) -> Option<T> {
    upper_median_in_place(&mut values.to_vec())
}

/// [`upper_median`] of `values`, reordering them in place instead of copying them (for the
/// M(M − 1)/2 entries of a dissimilarity matrix, a copy would double the memory).
pub fn upper_median_in_place<T: Ranked>(values: &mut [T]) -> Option<T> {
    if values.is_empty() {
        return None;
    }
    let middle = values.len() / 2;
    Some(*values.select_nth_unstable_by(middle, T::order).1)
}

/// How a quantile's rank (n − 1) · share, between two ranks, is made one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rank {
    /// The rank below (rounded down): the moves to rest's percentiles.
    Below,
    /// The nearest rank (rounded, halves up): step 12's floor of the speeds.
    Nearest,
}

/// The value at `share` (0 … 1) of the way through the sorted `values`, its rank made whole
/// by `rank`; `None` when there are none.
///
/// ```
/// use deformseg::segmenter::kernel::order_statistics::{Rank, quantile};
/// let values = [5.0, 1.0, 4.0, 2.0, 3.0, 6.0];
/// assert_eq!(quantile(&values, 0.1, Rank::Below), Some(1.0));
/// assert_eq!(quantile(&values, 0.5, Rank::Below), Some(3.0));
/// assert_eq!(quantile(&values, 0.5, Rank::Nearest), Some(4.0));
/// assert_eq!(quantile(&values, 1.0, Rank::Nearest), Some(6.0));
/// assert_eq!(quantile(&[], 0.5, Rank::Nearest), None);
/// ```
pub fn quantile(values: &[f64], share: f64, rank: Rank) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let position = (values.len() - 1) as f64 * share;
    let index = match rank {
        Rank::Below => position as usize,
        Rank::Nearest => position.round() as usize,
    };
    let mut copy = values.to_vec();
    Some(*copy.select_nth_unstable_by(index, f64::total_cmp).1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sorting and taking the middle, the way each step did before this module.
    fn sorted_middle(values: &[f64]) -> f64 {
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        sorted[sorted.len() / 2]
    }

    #[test]
    fn the_upper_median_agrees_with_sorting_and_taking_the_middle() {
        for count in 1..40 {
            let values: Vec<f64> = (0..count)
                .map(|i| ((i * 37) % 23) as f64 - 0.5 * i as f64)
                .collect();
            assert_eq!(
                upper_median(&values),
                Some(sorted_middle(&values)),
                "{count} values"
            );
        }
    }

    #[test]
    fn the_nearest_rank_median_is_the_upper_median() {
        // Step 12 took its medians as the 0.5 quantile by nearest rank; for every count
        // (n − 1) / 2 rounded with halves up is n / 2, the upper median's index.
        for count in 1..40 {
            let values: Vec<f64> = (0..count).map(|i| ((i * 11) % 17) as f64).collect();
            assert_eq!(quantile(&values, 0.5, Rank::Nearest), upper_median(&values));
        }
    }

    #[test]
    fn quantiles_agree_with_sorting_and_indexing() {
        let values: Vec<f64> = (0..101).map(|i| ((i * 53) % 101) as f64 * 0.25).collect();
        let mut sorted = values.clone();
        sorted.sort_by(f64::total_cmp);
        for share in [0.0, 0.1, 0.25, 0.5, 0.9, 1.0] {
            let position = (sorted.len() - 1) as f64 * share;
            assert_eq!(
                quantile(&values, share, Rank::Below),
                Some(sorted[position as usize])
            );
            assert_eq!(
                quantile(&values, share, Rank::Nearest),
                Some(sorted[position.round() as usize])
            );
        }
    }

    #[test]
    fn a_nan_neither_panics_nor_moves_the_median_of_the_rest_below_it() {
        // total_cmp puts a positive NaN above every number.
        assert_eq!(upper_median(&[1.0, f64::NAN, 2.0]), Some(2.0));
    }
}
