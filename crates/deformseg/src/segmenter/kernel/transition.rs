//! Transitions found as segments of their own, folded back into one boundary.
//!
//! Between two held poses or two clips, the frames of a transition (a blend, a crossfade)
//! resemble neither side, so the optimal partition often gives them a short segment of their
//! own, bounded by two boundaries a few frames apart where a person sees one change. A
//! segment much shorter than the sequence's typical segment (under `ratio` × the median
//! segment length) that lies between two others is therefore taken for a transition: its two
//! boundaries become one, at its middle, where the truth of a blend is marked. The rule is
//! relative to the sequence, so it needs no frame rate.

use super::order_statistics::upper_median;

/// `boundaries` (sorted, from 0) of `frames` frames with every short inner segment replaced
/// by one boundary at its middle, and a short first or last segment (the way into the first
/// pose, or out of the last) joined to its neighbour.
///
/// ```
/// use deformseg::segmenter::kernel::transition::collapse;
/// assert_eq!(collapse(&[0, 34, 36, 75, 77, 106], 140, 0.25), vec![0, 35, 76, 106]);
/// assert_eq!(collapse(&[0, 2, 40, 80], 82, 0.25), vec![0, 40]);
/// ```
pub fn collapse(boundaries: &[usize], frames: usize, ratio: f64) -> Vec<usize> {
    if boundaries.len() < 3 {
        return boundaries.to_vec();
    }
    let lengths: Vec<usize> = segment_lengths(boundaries, frames);
    let median = upper_median(&lengths).unwrap_or(0) as f64;
    let short = |length: usize| (length as f64) < ratio * median;
    let last = boundaries.len() - 1;
    let mut out = vec![0];
    // A short first segment: its end is no change a person would mark.
    let mut i = if short(lengths[0]) { 2 } else { 1 };
    while i <= last {
        if i < last && short(lengths[i]) {
            out.push((boundaries[i] + boundaries[i + 1]) / 2);
            i += 2;
        } else if i == last && short(lengths[i]) {
            // A short last segment joins the one before it.
            i += 1;
        } else {
            out.push(boundaries[i]);
            i += 1;
        }
    }
    out.dedup();
    out
}

/// The length of each segment: `boundaries[i]` to the next boundary (or `frames`).
fn segment_lengths(boundaries: &[usize], frames: usize) -> Vec<usize> {
    boundaries
        .iter()
        .zip(boundaries.iter().skip(1).chain([&frames]))
        .map(|(&start, &end)| end - start)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_short_last_segment_joins_its_neighbour() {
        assert_eq!(collapse(&[0, 40, 80], 82, 0.25), vec![0, 40]);
    }

    #[test]
    fn long_segments_are_left_alone() {
        assert_eq!(collapse(&[0, 30, 60, 90], 120, 0.25), vec![0, 30, 60, 90]);
    }
}
