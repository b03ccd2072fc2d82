//! Merging of short segments (the paper's θ2 rule, end of §3.2).

use crate::dissimilarity::symmetric::SymmetricMatrix;
use crate::segmenter::paper::algorithm1::Segment;
use crate::segmenter::paper::tie::clearly_less;

/// While some segment has fewer than `min_frames` frames (θ2 · M), the shortest one (the
/// earliest on ties) is merged into the neighbour that gives the merged segment the smaller
/// D_s (the earlier neighbour on ties: values within a relative 1e-9, [`crate::segmenter::paper::tie`]). Stops when one segment is left.
///
/// `segments` must cover the frames in time order; `within` is D_s (M × M).
pub fn merge_short_segments(
    segments: Vec<Segment>,
    within: &SymmetricMatrix,
    min_frames: f64,
) -> Vec<Segment> {
    merge_short_segments_by(segments, min_frames, |left, right| {
        within.get(left.start, right.end)
    })
}

/// The merge rule of [`merge_short_segments`], with `merged_within(left, right)` giving D_s of
/// the union of two adjacent segments (left just before right).
pub fn merge_short_segments_by(
    mut segments: Vec<Segment>,
    min_frames: f64,
    mut merged_within: impl FnMut(Segment, Segment) -> f64,
) -> Vec<Segment> {
    while segments.len() > 1 {
        let Some(index) = shortest_below(&segments, min_frames) else {
            break;
        };
        let short = segments[index];
        let before = (index > 0).then(|| merged_within(segments[index - 1], short));
        let after = segments
            .get(index + 1)
            .map(|&next| merged_within(short, next));
        let into_earlier = match (before, after) {
            (Some(before), Some(after)) => !clearly_less(after, before),
            (Some(_), None) => true,
            (None, _) => false,
        };
        if into_earlier {
            segments[index - 1].end = short.end;
        } else {
            segments[index + 1].start = short.start;
        }
        segments.remove(index);
    }
    segments
}

/// Index of the shortest segment with fewer than `min_frames` frames, the earliest on ties.
fn shortest_below(segments: &[Segment], min_frames: f64) -> Option<usize> {
    segments
        .iter()
        .enumerate()
        .filter(|(_, s)| (s.len() as f64) < min_frames)
        .min_by_key(|(index, s)| (s.len(), *index))
        .map(|(index, _)| index)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn segments(bounds: &[(usize, usize)]) -> Vec<Segment> {
        bounds
            .iter()
            .map(|&(start, end)| Segment { start, end })
            .collect()
    }

    /// D_s from explicit D_f: frames 0..=9.
    fn within_from(df: impl Fn(usize, usize) -> f64) -> SymmetricMatrix {
        let mut m = crate::dissimilarity::matrix::SquareMatrix::zeros(10);
        for p in 0..10 {
            for q in 0..10 {
                m.set(p, q, if p == q { 0.0 } else { df(p.min(q), p.max(q)) });
            }
        }
        crate::dissimilarity::within_segment::within_segment_dissimilarity(
            &SymmetricMatrix::from_upper(m),
        )
    }

    #[test]
    fn short_segment_joins_the_closer_later_neighbour() {
        // Frame 4 is like frames 5..=9 and unlike 0..=3.
        let within = within_from(|p, q| if p < 4 && q >= 4 { 1.0 } else { 0.1 });
        let merged = merge_short_segments(segments(&[(0, 3), (4, 4), (5, 9)]), &within, 2.0);
        assert_eq!(merged, segments(&[(0, 3), (4, 9)]));
    }

    #[test]
    fn short_segment_joins_the_closer_earlier_neighbour() {
        // Frame 4 is like frames 0..=3 and unlike 5..=9.
        let within = within_from(|p, q| if p <= 4 && q >= 5 { 1.0 } else { 0.1 });
        let merged = merge_short_segments(segments(&[(0, 3), (4, 4), (5, 9)]), &within, 2.0);
        assert_eq!(merged, segments(&[(0, 4), (5, 9)]));
    }

    #[test]
    fn equal_merge_costs_join_the_earlier_neighbour() {
        let within = within_from(|_, _| 0.5);
        let merged = merge_short_segments(segments(&[(0, 3), (4, 4), (5, 9)]), &within, 2.0);
        assert_eq!(merged, segments(&[(0, 4), (5, 9)]));
    }

    #[test]
    fn shortest_goes_first_and_edges_have_one_neighbour() {
        let within = within_from(|_, _| 0.5);
        // Lengths 1, 2, 7 with a minimum of 3: frame 0 joins 1..=2 (its only neighbour),
        // making a segment of 3 that stays.
        let merged = merge_short_segments(segments(&[(0, 0), (1, 2), (3, 9)]), &within, 3.0);
        assert_eq!(merged, segments(&[(0, 2), (3, 9)]));
        // A last short segment joins the one before it.
        let merged = merge_short_segments(segments(&[(0, 8), (9, 9)]), &within, 2.0);
        assert_eq!(merged, segments(&[(0, 9)]));
    }

    #[test]
    fn a_single_segment_is_never_merged_away() {
        let within = within_from(|_, _| 0.5);
        let merged = merge_short_segments(segments(&[(0, 9)]), &within, 100.0);
        assert_eq!(merged, segments(&[(0, 9)]));
    }
}
