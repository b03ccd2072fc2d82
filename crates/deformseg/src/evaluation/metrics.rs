//! How close found boundaries are to true ones.
//!
//! Boundaries are first frames of segments (0-based, so both lists start with 0). With F the
//! found and T the true boundaries other than frame 0 (which every segmentation has, so it is
//! never counted), and a one-to-one matching of F to T within ±τ frames of maximum size m:
//!
//! - precision P = m / |F| (1 when F is empty), recall R = m / |T| (1 when T is empty),
//!   F1 = 2PR / (P + R) (0 when P + R = 0); missed = |T| − m, extra = |F| − m;
//! - Hausdorff distance between the full boundary sets (with 0):
//!   max(max_t min_f |t − f|, max_f min_t |f − t|), in frames;
//! - Rand index of the two frame labellings (each frame labelled by its segment): the
//!   fraction of the M(M − 1)/2 frame pairs on which they agree (both together or both
//!   apart). Computed from the contingency table of the segments, in O(M + K²).

use serde::Serialize;

/// Every metric of one comparison.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Scores {
    /// Matched / found.
    pub precision: f64,
    /// Matched / true.
    pub recall: f64,
    /// Harmonic mean of precision and recall.
    pub f1: f64,
    /// True boundaries (other than 0) with no match.
    pub missed: usize,
    /// Found boundaries (other than 0) with no match.
    pub extra: usize,
    /// Hausdorff distance between the boundary sets, in frames.
    pub hausdorff: usize,
    /// Rand index of the frame labellings, in [0, 1].
    pub rand_index: f64,
}

/// Compares found with true boundaries of a sequence of `frames` frames, matching within
/// ±`tolerance` frames.
///
/// ```
/// use deformseg::evaluation::metrics::score;
/// let s = score(&[0, 10, 31], &[0, 10, 30], 40, 3);
/// assert_eq!((s.precision, s.recall, s.hausdorff), (1.0, 1.0, 1));
/// ```
pub fn score(found: &[usize], truth: &[usize], frames: usize, tolerance: usize) -> Scores {
    let found = inner_boundaries(found);
    let truth = inner_boundaries(truth);
    let matched = matched_count(&found, &truth, tolerance);
    let precision = if found.is_empty() {
        1.0
    } else {
        matched as f64 / found.len() as f64
    };
    let recall = if truth.is_empty() {
        1.0
    } else {
        matched as f64 / truth.len() as f64
    };
    let f1 = if precision + recall == 0.0 {
        0.0
    } else {
        2.0 * precision * recall / (precision + recall)
    };
    let with_zero = |b: &[usize]| [&[0][..], b].concat();
    Scores {
        precision,
        recall,
        f1,
        missed: truth.len() - matched,
        extra: found.len() - matched,
        hausdorff: hausdorff(&with_zero(&found), &with_zero(&truth)),
        rand_index: rand_index(&with_zero(&found), &with_zero(&truth), frames),
    }
}

/// Sorted, deduplicated boundaries without frame 0.
fn inner_boundaries(boundaries: &[usize]) -> Vec<usize> {
    let mut inner: Vec<usize> = boundaries.iter().copied().filter(|&b| b > 0).collect();
    inner.sort_unstable();
    inner.dedup();
    inner
}

/// The size of a largest one-to-one matching within ±tolerance of two sorted lists: greedy
/// from the left is optimal for intervals on a line.
pub fn matched_count(found: &[usize], truth: &[usize], tolerance: usize) -> usize {
    let (mut i, mut j, mut matched) = (0, 0, 0);
    while i < found.len() && j < truth.len() {
        if found[i].abs_diff(truth[j]) <= tolerance {
            matched += 1;
            i += 1;
            j += 1;
        } else if found[i] < truth[j] {
            i += 1;
        } else {
            j += 1;
        }
    }
    matched
}

/// Hausdorff distance between two non-empty sets of frames.
pub fn hausdorff(a: &[usize], b: &[usize]) -> usize {
    let directed = |from: &[usize], to: &[usize]| {
        from.iter()
            .map(|&x| to.iter().map(|&y| x.abs_diff(y)).min().unwrap_or(0))
            .max()
            .unwrap_or(0)
    };
    directed(a, b).max(directed(b, a))
}

/// Rand index of the labellings that two boundary lists (sorted, with 0) give M frames.
pub fn rand_index(a: &[usize], b: &[usize], frames: usize) -> f64 {
    if frames < 2 {
        return 1.0;
    }
    let pairs = |n: usize| (n * n.saturating_sub(1) / 2) as f64;
    let lengths = |bounds: &[usize]| -> Vec<usize> {
        bounds
            .iter()
            .zip(bounds.iter().skip(1).chain(std::iter::once(&frames)))
            .map(|(s, e)| e - s)
            .collect()
    };
    // Contingency: frames in segment i of a and j of b, by sweeping both lists.
    let mut together_in_both = 0.0;
    let (mut i, mut j, mut frame) = (0, 0, 0);
    while frame < frames {
        let end_a = a.get(i + 1).copied().unwrap_or(frames);
        let end_b = b.get(j + 1).copied().unwrap_or(frames);
        let end = end_a.min(end_b);
        together_in_both += pairs(end - frame);
        frame = end;
        if end == end_a {
            i += 1;
        }
        if end == end_b {
            j += 1;
        }
    }
    let together_a: f64 = lengths(a).into_iter().map(pairs).sum();
    let together_b: f64 = lengths(b).into_iter().map(pairs).sum();
    let total = pairs(frames);
    let apart_in_both = total - together_a - together_b + together_in_both;
    (together_in_both + apart_in_both) / total
}

/// For every true boundary, the nearest found boundary within `tolerance` frames (the
/// earlier one on ties), or `None` when none is that close.
///
/// ```
/// let matches = deformseg::evaluation::metrics::nearest_within(&[0, 30, 60], &[0, 32, 70], 3);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_segmentations_score_perfectly() {
        for bounds in [vec![0], vec![0, 5], vec![0, 3, 9, 10, 20]] {
            let s = score(&bounds, &bounds, 25, 3);
            assert_eq!(
                (s.precision, s.recall, s.f1, s.rand_index),
                (1.0, 1.0, 1.0, 1.0)
            );
            assert_eq!((s.missed, s.extra, s.hausdorff), (0, 0, 0));
        }
    }

    #[test]
    fn small_cases_give_hand_computed_values() {
        // Truth 0 | 10 | 20 over 30 frames; found 0 | 12 | 25 | 27.
        let s = score(&[0, 12, 25, 27], &[0, 10, 20], 30, 3);
        // Matches: 12 ↔ 10 only (25 is 5 from 20). P = 1/3, R = 1/2, F1 = 0.4.
        assert!((s.precision - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(s.recall, 0.5);
        assert!((s.f1 - 0.4).abs() < 1e-12);
        assert_eq!((s.missed, s.extra), (1, 2));
        // Hausdorff: 27 is 7 from 20; 20 is 5 from 25; so 7.
        assert_eq!(s.hausdorff, 7);
        // One-to-one: two found boundaries near one true one match once.
        assert_eq!(matched_count(&[9, 11], &[10], 3), 1);
    }

    #[test]
    fn rand_index_by_hand() {
        // 4 frames: a = {0,1}{2,3}, b = {0,1,2}{3}. Pairs: (0,1) together in both;
        // (0,2),(1,2) apart in a, together in b; (0,3),(1,3) apart in both; (2,3) together
        // in a, apart in b. Agreements: 3 of 6.
        assert_eq!(rand_index(&[0, 2], &[0, 3], 4), 0.5);
        assert_eq!(rand_index(&[0], &[0], 4), 1.0);
    }
}
