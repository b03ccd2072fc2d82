//! Multi-scale consensus: the boundaries that persist across a range of θ1.
//!
//! The paper's method gives one segmentation per θ1; a boundary a person would mark tends
//! to appear at many θ1 (it separates frames that differ whatever the threshold), while one
//! that rounding or a single threshold creates comes and goes. Each boundary found at any
//! scale gets a **persistence**: the share of the range of θ1 whose segmentation has a
//! boundary within `tolerance` frames of it. Boundaries at least `persistence` persistent
//! are kept, the most persistent first, none within `tolerance` of one already kept.

/// The boundaries of `scales` (each a weight — the length of the stretch of θ1 it holds —
/// and its sorted boundaries from 0) whose persistence is at least `persistence`, sorted;
/// always frame 0.
///
/// ```
/// use deformseg::segmenter::paper::consensus::persistent_boundaries;
/// // 40 is found at every scale (once as 41), 70 at a tenth of the range.
/// let scales = [(0.5, vec![0, 40]), (0.4, vec![0, 41]), (0.1, vec![0, 40, 70])];
/// let scales: Vec<(f64, &[usize])> = scales.iter().map(|(w, b)| (*w, b.as_slice())).collect();
/// assert_eq!(persistent_boundaries(&scales, 2, 0.5), vec![0, 40]);
/// assert_eq!(persistent_boundaries(&scales, 2, 0.05), vec![0, 40, 70]);
/// ```
pub fn persistent_boundaries(
    scales: &[(f64, &[usize])],
    tolerance: usize,
    persistence: f64,
) -> Vec<usize> {
    let total: f64 = scales.iter().map(|s| s.0).sum();
    if total <= 0.0 {
        return vec![0];
    }
    let mut candidates: Vec<usize> = scales
        .iter()
        .flat_map(|s| s.1.iter().copied())
        .filter(|&b| b > 0)
        .collect();
    candidates.sort_unstable();
    candidates.dedup();
    let near = |boundaries: &[usize], frame: usize| {
        let first = boundaries.partition_point(|&b| b + tolerance < frame);
        boundaries
            .get(first)
            .is_some_and(|&b| b <= frame + tolerance)
    };
    let mut ranked: Vec<(f64, usize)> = candidates
        .into_iter()
        .map(|frame| {
            let support: f64 = scales
                .iter()
                .filter(|s| near(s.1, frame))
                .map(|s| s.0)
                .sum();
            (support / total, frame)
        })
        .collect();
    // Most persistent first; on a tie the earlier frame.
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let mut kept: Vec<usize> = vec![0];
    for (support, frame) in ranked {
        if support < persistence {
            break;
        }
        if kept.iter().all(|&k| k.abs_diff(frame) > tolerance) {
            kept.push(frame);
        }
    }
    kept.sort_unstable();
    kept
}
