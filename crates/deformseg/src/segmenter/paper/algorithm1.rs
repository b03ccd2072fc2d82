//! The paper's Algorithm 1: longest sub-sequences below ρ first.
//!
//! The paper's listing mixes indices relative to the current interval with absolute ones;
//! here every index is absolute. On an interval [h, t], for l from t − h + 1 down to 1, the
//! qualifying window (D_s < ρ) of length l inside [h, t] with the smallest D_s is taken, the
//! earliest on ties (values within a relative 1e-9, [`crate::segmenter::paper::tie`]); its frames form a segment, and [h, p − 1] and [p + l, t] are segmented the same
//! way. An explicit work list replaces the recursion, so that long sequences cannot overflow
//! the stack.
//!
//! Scanning every length costs O(L²) per interval, O(M³) in all when every frame ends alone.
//! [`segment_by_reach`] makes the same choices from two facts: D_s only grows as a window
//! widens, so each start p has a reach r(p), the last q with D_s(p, q) < ρ; and r never
//! decreases with p. Inside [h, t] the starts with r(p) ≥ t form a suffix beginning at p_t
//! (binary search), whose longest window is [p_t, t]; before p_t the longest window from p
//! has length r(p) − p + 1, whose range maximum a sparse table answers in O(1). The windows
//! of the longest length are then found by descending the table, and only they are compared.
//! Each interval costs O(log M) per window of the longest length, instead of O(L²).
//! [`temporal_segmentation_by_scan`] is the listing itself, kept so that tests check the two
//! against each other.

use crate::dissimilarity::symmetric::SymmetricMatrix;
use crate::segmenter::paper::tie::earliest_smallest;

/// A segment of frames `start..=end` (0-based, `end` inclusive).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Segment {
    /// First frame.
    pub start: usize,
    /// Last frame (inclusive).
    pub end: usize,
}

impl Segment {
    /// Number of frames in the segment.
    pub fn len(&self) -> usize {
        self.end - self.start + 1
    }

    /// Always false: a segment holds at least one frame.
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// Algorithm 1 on a dense D_s (M × M): the segments in time order, covering every frame
/// exactly once. With `rho` ≤ 0 no window can qualify (the test is strict), and the whole
/// sequence is one segment.
pub fn temporal_segmentation(within: &SymmetricMatrix, rho: f64) -> Vec<Segment> {
    if let Some(segments) = without_windows(within.size(), rho) {
        return segments;
    }
    segment_by_reach(&reaches(within, rho), |p, q| within.get(p, q))
}

/// The segmentation when no window needs comparing: none for no frames, and the whole
/// sequence when ρ ≤ 0 (then no window qualifies, the test being strict).
pub fn without_windows(frames: usize, rho: f64) -> Option<Vec<Segment>> {
    match frames {
        0 => Some(Vec::new()),
        _ if rho <= 0.0 => Some(vec![Segment {
            start: 0,
            end: frames - 1,
        }]),
        _ => None,
    }
}

/// Algorithm 1 from the reaches r(p) (non-decreasing, r(p) ≥ p) and D_s of the qualifying
/// windows: `within(p, q)` is only asked for q ≤ r(p).
pub fn segment_by_reach(
    reach: &[usize],
    mut within: impl FnMut(usize, usize) -> f64,
) -> Vec<Segment> {
    let frames = reach.len();
    if frames == 0 {
        return Vec::new();
    }
    let lengths: Vec<usize> = reach.iter().enumerate().map(|(p, &r)| r - p + 1).collect();
    let table = RangeMax::new(&lengths);
    let mut segments = Vec::new();
    let mut pending = vec![(0, frames - 1)];
    while let Some((head, tail)) = pending.pop() {
        let (start, length) = longest_window(reach, &table, head, tail, &mut within);
        segments.push(Segment {
            start,
            end: start + length - 1,
        });
        push_interval(&mut pending, head, start);
        push_interval(&mut pending, start + length, tail + 1);
    }
    segments.sort_by_key(|s| s.start);
    segments
}

/// Inside [head, tail]: the longest qualifying window, the one with the smallest D_s among
/// those of that length (the earliest on ties, by the rule of [`crate::segmenter::paper::tie`]), as
/// (start, length).
fn longest_window(
    reach: &[usize],
    table: &RangeMax,
    head: usize,
    tail: usize,
    within: &mut impl FnMut(usize, usize) -> f64,
) -> (usize, usize) {
    // First start whose reach covers the tail; reach[tail] ≥ tail, so it exists.
    let suffix = head + reach[head..=tail].partition_point(|&r| r < tail);
    let suffix_length = tail - suffix + 1;
    let prefix_length = if suffix > head {
        table.max(head, suffix - 1)
    } else {
        0
    };
    let length = suffix_length.max(prefix_length);
    let mut candidates = Vec::new();
    if suffix > head {
        table.indices_at_least(head, suffix - 1, length, &mut candidates);
    }
    if suffix_length == length {
        candidates.push(suffix);
    }
    let start = earliest_smallest(
        candidates
            .into_iter()
            .map(|p| (within(p, p + length - 1), p)),
    )
    .expect("the window at the reach of the first start qualifies");
    (start, length)
}

/// A sparse table of range maxima over a fixed array.
struct RangeMax {
    levels: Vec<Vec<usize>>,
}

impl RangeMax {
    fn new(values: &[usize]) -> Self {
        let mut levels = vec![values.to_vec()];
        let mut width = 1;
        while 2 * width <= values.len() {
            let previous = levels.last().expect("level 0 exists");
            let next = (0..=values.len() - 2 * width)
                .map(|i| previous[i].max(previous[i + width]))
                .collect();
            levels.push(next);
            width *= 2;
        }
        Self { levels }
    }

    /// max of values[a..=b].
    fn max(&self, a: usize, b: usize) -> usize {
        let level = (b - a + 1).ilog2() as usize;
        let width = 1 << level;
        self.levels[level][a].max(self.levels[level][b + 1 - width])
    }

    /// Appends, in increasing order, every i in [a, b] with values[i] ≥ threshold.
    fn indices_at_least(&self, a: usize, b: usize, threshold: usize, out: &mut Vec<usize>) {
        if self.max(a, b) < threshold {
            return;
        }
        if a == b {
            out.push(a);
            return;
        }
        let middle = a + (b - a) / 2;
        self.indices_at_least(a, middle, threshold, out);
        self.indices_at_least(middle + 1, b, threshold, out);
    }
}

/// For every start p, the last q ≥ p with D_s(p, q) < ρ (ρ > 0, so q = p always qualifies).
pub fn reaches(within: &SymmetricMatrix, rho: f64) -> Vec<usize> {
    let frames = within.size();
    let mut reach = Vec::with_capacity(frames);
    let mut q = 0;
    for p in 0..frames {
        q = q.max(p);
        while q + 1 < frames && within.get(p, q + 1) < rho {
            q += 1;
        }
        reach.push(q);
    }
    reach
}

/// Pushes the half-open interval [from, to) if it holds a frame.
fn push_interval(pending: &mut Vec<(usize, usize)>, from: usize, to: usize) {
    if from < to {
        pending.push((from, to - 1));
    }
}

/// Algorithm 1 exactly as listed (with absolute indices): every length from the longest down,
/// every window of that length. O(M³) in the worst case; the reference for tests.
pub fn temporal_segmentation_by_scan(within: &SymmetricMatrix, rho: f64) -> Vec<Segment> {
    if let Some(segments) = without_windows(within.size(), rho) {
        return segments;
    }
    let frames = within.size();
    let mut segments = Vec::new();
    let mut pending = vec![(0, frames - 1)];
    while let Some((head, tail)) = pending.pop() {
        for length in (1..=tail - head + 1).rev() {
            let qualifying = (head..=tail + 1 - length)
                .map(|p| (within.get(p, p + length - 1), p))
                .filter(|&(value, _)| value < rho);
            if let Some(start) = earliest_smallest(qualifying) {
                segments.push(Segment {
                    start,
                    end: start + length - 1,
                });
                push_interval(&mut pending, head, start);
                push_interval(&mut pending, start + length, tail + 1);
                break;
            }
        }
    }
    segments.sort_by_key(|s| s.start);
    segments
}

/// The first frame of every segment (so the list starts with 0).
pub fn boundaries(segments: &[Segment]) -> Vec<usize> {
    segments.iter().map(|s| s.start).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dissimilarity::matrix::SquareMatrix;
    use crate::dissimilarity::within_segment::within_segment_dissimilarity;
    use proptest::prelude::*;

    /// The block of each frame, for blocks of these lengths.
    fn block_labels(lengths: &[usize]) -> Vec<usize> {
        lengths
            .iter()
            .enumerate()
            .flat_map(|(block, &n)| std::iter::repeat_n(block, n))
            .collect()
    }

    /// D_f of frames in blocks: 0.1 inside a block, `between` across blocks.
    pub(crate) fn block_matrix(lengths: &[usize], between: f64) -> SquareMatrix {
        let labels = block_labels(lengths);
        let frames = labels.len();
        let mut df = SquareMatrix::zeros(frames);
        for p in 0..frames {
            for q in 0..frames {
                if p != q {
                    df.set(p, q, if labels[p] == labels[q] { 0.1 } else { between });
                }
            }
        }
        df
    }

    /// D_s (eq. 3) of a D_f given in full.
    fn within_of(frame: SquareMatrix) -> SymmetricMatrix {
        within_segment_dissimilarity(&SymmetricMatrix::from_upper(frame))
    }

    fn starts(segments: &[Segment]) -> Vec<usize> {
        boundaries(segments)
    }

    #[test]
    fn block_matrix_gives_its_blocks() {
        let ds = within_of(block_matrix(&[5, 12, 3, 9], 1.0));
        let segments = temporal_segmentation(&ds, 0.8);
        assert_eq!(starts(&segments), vec![0, 5, 17, 20]);
        assert_eq!(segments.last().unwrap().end, 28);
        assert_eq!(segments, temporal_segmentation_by_scan(&ds, 0.8));
    }

    #[test]
    fn longest_window_is_taken_first() {
        // Two blocks (0..4 and 4..10) whose cross pairs are only mildly dissimilar (0.5),
        // with frames 0 and 9 far apart (1.0).
        let mut df = block_matrix(&[4, 6], 0.5);
        df.set(0, 9, 1.0);
        df.set(9, 0, 1.0);
        let ds = within_of(df);
        // ρ = 0.8: every window except those holding both 0 and 9 qualifies; the longest is
        // length 9, at 0..=8 (earliest of the two with D_s = 0.5), leaving frame 9 alone.
        let segments = temporal_segmentation(&ds, 0.8);
        assert_eq!(starts(&segments), vec![0, 9]);
    }

    #[test]
    fn ties_take_the_earliest_window() {
        // Only single frames qualify; all have D_s = 0, so each interval takes its first.
        let ds = within_of(block_matrix(&[1, 1, 1], 1.0));
        assert_eq!(starts(&temporal_segmentation(&ds, 0.5)), vec![0, 1, 2]);
        // Two windows of length 2 with equal D_s: [0, 1] and [1, 2]; the earliest is kept,
        // so frame 2 forms the second segment.
        let df = SquareMatrix::from_row_major(3, vec![0., 0.2, 0.9, 0.2, 0., 0.2, 0.9, 0.2, 0.]);
        let ds = within_of(df);
        assert_eq!(starts(&temporal_segmentation(&ds, 0.5)), vec![0, 2]);
        assert_eq!(starts(&temporal_segmentation_by_scan(&ds, 0.5)), vec![0, 2]);
    }

    #[test]
    fn zero_rho_gives_one_segment() {
        let ds = SymmetricMatrix::zeros(7);
        assert_eq!(
            temporal_segmentation(&ds, 0.0),
            vec![Segment { start: 0, end: 6 }]
        );
    }

    fn random_within(values: Vec<u8>, frames: usize) -> SymmetricMatrix {
        let mut df = SquareMatrix::zeros(frames);
        let mut next = values.into_iter().cycle();
        for p in 0..frames {
            for q in p + 1..frames {
                // Few distinct values, so that ties are common.
                df.set(p, q, f64::from(next.next().unwrap_or(0) % 8));
            }
        }
        df.mirror_upper();
        within_of(df)
    }

    /// D_f of blocks of frames: `inside` within a block, and between blocks a and b one of a
    /// few levels, so that many windows have mathematically equal D_s; each value times
    /// (1 + noise), noise drawn in ±`relative`.
    fn noisy_blocks(lengths: &[usize], levels: &[u8], relative: f64, seed: u64) -> SquareMatrix {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let labels = block_labels(lengths);
        let frames = labels.len();
        let mut df = SquareMatrix::zeros(frames);
        for p in 0..frames {
            for q in p + 1..frames {
                let (a, b) = (labels[p], labels[q]);
                let level = if a == b {
                    0.25
                } else {
                    1.0 + f64::from(levels[(a * 7 + b * 3) % levels.len()] % 3)
                };
                let noise = if relative > 0.0 {
                    1.0 + rng.random_range(-relative..relative)
                } else {
                    1.0
                };
                df.set(p, q, level * noise);
            }
        }
        df.mirror_upper();
        df
    }

    proptest! {
        #[test]
        fn noise_of_1e_13_on_equal_values_changes_no_boundary(
            lengths in proptest::collection::vec(1usize..12, 1..8),
            levels in proptest::collection::vec(any::<u8>(), 1..6),
            rho in prop_oneof![Just(0.5), Just(1.5), Just(2.5), Just(3.5)],
            theta2 in prop_oneof![Just(0.0), Just(0.1), Just(0.3)],
            seed in any::<u64>(),
        ) {
            let exact = within_of(noisy_blocks(&lengths, &levels, 0.0, seed));
            let noisy = within_of(noisy_blocks(&lengths, &levels, 1e-13, seed));
            let frames = exact.size() as f64;
            let segment = |within: &SymmetricMatrix| {
                let found = temporal_segmentation(within, rho);
                let by_scan = temporal_segmentation_by_scan(within, rho);
                let merged = crate::segmenter::paper::merge::merge_short_segments(found.clone(), within, theta2 * frames);
                (found, by_scan, merged)
            };
            let (found, by_scan, merged) = segment(&exact);
            prop_assert_eq!(&found, &by_scan);
            let (noisy_found, noisy_by_scan, noisy_merged) = segment(&noisy);
            prop_assert_eq!(&noisy_found, &found);
            prop_assert_eq!(&noisy_by_scan, &found);
            prop_assert_eq!(noisy_merged, merged);
        }

        #[test]
        fn reach_route_equals_listing(
            frames in 1usize..40,
            values in proptest::collection::vec(any::<u8>(), 1..200),
            rho in 0.0f64..9.0,
        ) {
            let ds = random_within(values, frames);
            let fast = temporal_segmentation(&ds, rho);
            prop_assert_eq!(&fast, &temporal_segmentation_by_scan(&ds, rho));
            // Every frame in exactly one segment.
            let mut next = 0;
            for s in &fast {
                prop_assert_eq!(s.start, next);
                next = s.end + 1;
            }
            prop_assert_eq!(next, frames);
        }
    }
}
