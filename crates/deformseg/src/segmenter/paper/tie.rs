//! The tie rule: comparisons of D_s values that floating-point noise cannot flip.
//!
//! Two windows whose D_s are mathematically equal (a motion that repeats exactly, a hold)
//! get values that differ in their last bits, depending on the order of a sum, on `f32`
//! against `f64` storage, on the platform. A decision that compares two such values with a
//! plain `<` is then decided by rounding. So everywhere the method compares two D_s values —
//! Algorithm 1's choice among the windows of one length, the merge's choice of neighbour, the
//! θ1 sweep's breakpoints — values within a relative [`RELATIVE_TIE`] of each other are equal,
//! and a tie goes to the earlier window or neighbour. The comparison with ρ stays strict
//! (D_s < ρ), as in the paper; docs/method.md says why.

/// Two D_s values closer than this, relative to the larger, are a tie. Rounding noise in a
/// D_s is a few units in the last place of `f64` (≈ 1e-16 relative), and at most ≈ 1e-7 when
/// the inputs themselves were stored as `f32`; 1e-9 is far above the first and far below any
/// difference that a real change of pose makes.
pub const RELATIVE_TIE: f64 = 1e-9;

/// Whether `a` and `b` (finite, ≥ 0) are a tie: |a − b| ≤ [`RELATIVE_TIE`] · max(|a|, |b|).
///
/// ```
/// use deformseg::segmenter::paper::tie::ties;
/// assert!(ties(14.745552183060346, 14.745552183060342));
/// assert!(ties(0.0, 0.0));
/// assert!(!ties(1.0, 1.0 + 1e-6));
/// ```
pub fn ties(a: f64, b: f64) -> bool {
    (a - b).abs() <= RELATIVE_TIE * a.abs().max(b.abs())
}

/// Whether `a` is smaller than `b` by more than a tie.
pub fn clearly_less(a: f64, b: f64) -> bool {
    a < b && !ties(a, b)
}

/// Among `(value, item)` pairs in order, the first whose value ties the smallest value: the
/// earliest of the smallest. `None` when there are none. Taking the first within tolerance of
/// the minimum (rather than comparing neighbours one by one) makes the choice independent of
/// the order in which near-equal values are met.
///
/// ```
/// use deformseg::segmenter::paper::tie::earliest_smallest;
/// let windows = [(3.0, 'a'), (1.0 + 1e-12, 'b'), (1.0, 'c')];
/// assert_eq!(earliest_smallest(windows), Some('b'));
/// ```
pub fn earliest_smallest<T: Copy>(candidates: impl IntoIterator<Item = (f64, T)>) -> Option<T> {
    let candidates: Vec<(f64, T)> = candidates.into_iter().collect();
    let smallest = candidates.iter().map(|c| c.0).fold(f64::INFINITY, f64::min);
    candidates
        .into_iter()
        .find(|c| c.0 <= smallest || ties(c.0, smallest))
        .map(|c| c.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_bits_of_the_issue_are_a_tie_and_a_real_difference_is_not() {
        assert!(ties(14.745552183060346, 14.745552183060342));
        assert!(!clearly_less(14.745552183060342, 14.745552183060346));
        assert!(clearly_less(14.74, 14.75));
        assert!(!ties(1.0, 1.0 + 2e-9));
    }

    #[test]
    fn earliest_smallest_is_independent_of_noise_order() {
        // A chain of near-equal values: the answer is the first within a tie of the minimum.
        let values = [
            (1.0 + 0.6e-9, 0),
            (1.0 + 1.2e-9, 1),
            (1.0, 2),
            (1.0 + 0.3e-9, 3),
        ];
        assert_eq!(earliest_smallest(values), Some(0));
        assert_eq!(earliest_smallest(Vec::<(f64, usize)>::new()), None);
    }
}
