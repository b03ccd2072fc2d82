//! How close found boundaries are to true ones.

/// For every true boundary, the nearest found boundary within `tolerance` frames (the
/// earlier one on ties), or `None` when none is that close.
///
/// ```
/// let matches = deformseg::metrics::nearest_within(&[0, 30, 60], &[0, 32, 70], 3);
/// assert_eq!(matches, vec![Some(0), Some(32), None]);
/// ```
pub fn nearest_within(truth: &[usize], found: &[usize], tolerance: usize) -> Vec<Option<usize>> {
    truth
        .iter()
        .map(|&t| {
            found
                .iter()
                .copied()
                .filter(|&f| f.abs_diff(t) <= tolerance)
                .min_by_key(|&f| (f.abs_diff(t), f))
        })
        .collect()
}

/// The found boundaries that are not within `tolerance` frames of any true boundary.
pub fn unmatched(found: &[usize], truth: &[usize], tolerance: usize) -> Vec<usize> {
    found
        .iter()
        .copied()
        .filter(|&f| truth.iter().all(|&t| f.abs_diff(t) > tolerance))
        .collect()
}
