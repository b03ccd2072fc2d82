//! Optimal partitions of a sequence into K segments, for every K ≤ K_max at once, by
//! dynamic programming on its kernel matrix (Harchaoui & Cappé 2007; the column recurrence of
//! Celisse et al. 2018, so no M × M table of segment costs is ever stored).
//!
//! The cost of a segment [s, t) is its scatter in the kernel's feature space,
//! C(s, t) = Σ_{i∈[s,t)} k(i, i) − (1 / (t − s)) · Σ_{i,j∈[s,t)} k(i, j),
//! and V_K(t), the least total cost of K segments covering [0, t), obeys
//! V_1(t) = C(0, t), V_K(t) = min_s V_{K−1}(s) + C(s, t).
//! At each end t the block sums S(s, t) = Σ_{i,j∈[s,t)} k(i, j) of every start s are
//! updated from S(s, t − 1) with one column of the kernel, in O(t); the K_max recurrences
//! then cost O(K_max · t). In all O(K_max · M²) time and O(K_max · M) memory. (With one
//! per-segment penalty only the partition it chooses is needed, and
//! [`super::penalised_partition::penalised_partition()`] finds it in O(M²).)
//!
//! Written here because no crate offers kernel change-point detection with every K: ruptures
//! (Python) has the same DP but neither the pruning-free every-K table reused by model
//! selection nor a Rust form.

use rayon::prelude::*;

use crate::dissimilarity::matrix::SquareMatrix;

/// For every K ≤ K_max: the least cost of K segments (each at least `min_length` frames) and
/// the start of each optimal partition's last segment, from which [`Self::boundaries`]
/// walks back.
#[derive(Debug, Clone)]
pub struct Partitions {
    frames: usize,
    /// `costs[K − 1]` = V_K(M).
    costs: Vec<f64>,
    /// `previous[(K − 1) · (M + 1) + t]`: where the last of K segments ending at t starts.
    previous: Vec<u32>,
}

/// Below this many (K, s) pairs per end the recurrences run on one thread.
const PARALLEL_WORK: usize = 1 << 15;

impl Partitions {
    /// Every optimal partition of the M frames of `kernel` (M × M) into K ≤ `max_segments`
    /// segments of at least `min_length` frames (K is capped at M / `min_length`).
    ///
    /// ```
    /// use deformseg::dissimilarity::matrix::SquareMatrix;
    /// use deformseg::segmenter::kernel::partition::Partitions;
    /// // Two blocks of similar frames: 0–2 and 3–5.
    /// let kernel = SquareMatrix::from_row_major(6, (0..36)
    ///     .map(|e| if (e / 6 < 3) == (e % 6 < 3) { 1.0 } else { 0.0 }).collect());
    /// let partitions = Partitions::compute(&kernel, 3, 1);
    /// assert_eq!(partitions.boundaries(2), vec![0, 3]);
    /// assert!(partitions.cost(2).abs() < 1e-12);
    /// ```
    pub fn compute(kernel: &SquareMatrix, max_segments: usize, min_length: usize) -> Self {
        let frames = kernel.size();
        let min_length = min_length.max(1);
        let max_segments = max_segments.min(frames / min_length).max(1);
        let width = frames + 1;
        let mut best = vec![f64::INFINITY; max_segments * width];
        let mut previous = vec![0u32; max_segments * width];
        let mut diagonal = vec![0.0; width];
        for i in 0..frames {
            diagonal[i + 1] = diagonal[i] + kernel.get(i, i);
        }
        let mut blocks = vec![0.0; frames];
        let mut costs = vec![0.0; frames];
        for end in 1..=frames {
            add_frame(kernel, end - 1, &mut blocks);
            for start in 0..end {
                let within = blocks[start] / (end - start) as f64;
                costs[start] = (diagonal[end] - diagonal[start] - within).max(0.0);
            }
            if end >= min_length {
                best[end] = costs[0];
            }
            let updates = recurrences(&best, &costs[..end], end, max_segments, min_length);
            for (segments, value, start) in updates {
                best[(segments - 1) * width + end] = value;
                previous[(segments - 1) * width + end] = start as u32;
            }
        }
        let costs = (0..max_segments)
            .map(|k| best[k * width + frames])
            .collect();
        Self {
            frames,
            costs,
            previous,
        }
    }

    /// K_max as computed (at most M / `min_length`).
    pub fn max_segments(&self) -> usize {
        self.costs.len()
    }

    /// V_K(M) for K = 1 ..= K_max, in order (non-increasing; ∞ where K segments do not fit).
    pub fn costs(&self) -> &[f64] {
        &self.costs
    }

    /// V_K(M), the least cost of `segments` segments.
    pub fn cost(&self, segments: usize) -> f64 {
        self.costs[segments - 1]
    }

    /// The optimal partition into `segments` segments: their first frames, from 0.
    pub fn boundaries(&self, segments: usize) -> Vec<usize> {
        let width = self.frames + 1;
        let mut starts = Vec::with_capacity(segments);
        let mut end = self.frames;
        for k in (1..=segments).rev() {
            let start = if k == 1 {
                0
            } else {
                self.previous[(k - 1) * width + end] as usize
            };
            starts.push(start);
            end = start;
        }
        starts.reverse();
        starts
    }
}

/// Extends every block sum S(s, ·) of `blocks` by the frame `frame`:
/// S(s, f + 1) = S(s, f) + 2 Σ_{i∈[s,f)} k(i, f) + k(f, f).
pub(super) fn add_frame(kernel: &SquareMatrix, frame: usize, blocks: &mut [f64]) {
    let row = kernel.row(frame);
    let own = row[frame];
    blocks[frame] = own;
    let mut column = 0.0;
    for start in (0..frame).rev() {
        column += row[start];
        blocks[start] += 2.0 * column + own;
    }
}

/// V_K(end) and its argmin for K = 2 ..= K_max, from V_{K−1} (already final for every end
/// before `end`) and the costs C(s, end). On ties the earliest start wins.
fn recurrences(
    best: &[f64],
    costs: &[f64],
    end: usize,
    max_segments: usize,
    min_length: usize,
) -> Vec<(usize, f64, usize)> {
    let row_width = best.len() / max_segments;
    let one = |segments: usize| -> Option<(usize, f64, usize)> {
        if end < segments * min_length {
            return None;
        }
        let earlier = &best[(segments - 2) * row_width..(segments - 1) * row_width];
        let first = (segments - 1) * min_length;
        let last = end - min_length;
        let mut value = f64::INFINITY;
        let mut argmin = first;
        for start in first..=last {
            let candidate = earlier[start] + costs[start];
            if candidate < value {
                value = candidate;
                argmin = start;
            }
        }
        Some((segments, value, argmin))
    };
    if max_segments * end < PARALLEL_WORK {
        (2..=max_segments).filter_map(one).collect()
    } else {
        (2..=max_segments).into_par_iter().filter_map(one).collect()
    }
}

/// C(s, t) by its definition, O((t − s)²): for strengths and for tests.
pub fn segment_cost(kernel: &SquareMatrix, start: usize, end: usize) -> f64 {
    let diagonal: f64 = (start..end).map(|i| kernel.get(i, i)).sum();
    let block: f64 = (start..end)
        .map(|i| kernel.row(i)[start..end].iter().sum::<f64>())
        .sum();
    (diagonal - block / (end - start) as f64).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_kernel(frames: usize, seed: u64) -> SquareMatrix {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let points: Vec<f64> = (0..frames).map(|_| rng.random::<f64>()).collect();
        let values = (0..frames * frames)
            .map(|e| {
                let d = points[e / frames] - points[e % frames];
                (-d * d * 8.0).exp()
            })
            .collect();
        SquareMatrix::from_row_major(frames, values)
    }

    /// Every partition of `frames` into `segments` pieces of ≥ `min_length`, by brute force.
    fn brute_force(kernel: &SquareMatrix, segments: usize, min_length: usize) -> f64 {
        fn walk(k: &SquareMatrix, start: usize, left: usize, min: usize) -> f64 {
            let frames = k.size();
            if left == 1 {
                return if frames - start >= min {
                    segment_cost(k, start, frames)
                } else {
                    f64::INFINITY
                };
            }
            (start + min..=frames.saturating_sub(min * (left - 1)))
                .map(|cut| segment_cost(k, start, cut) + walk(k, cut, left - 1, min))
                .fold(f64::INFINITY, f64::min)
        }
        walk(kernel, 0, segments, min_length)
    }

    #[test]
    fn dynamic_programming_agrees_with_brute_force() {
        for seed in 0..4 {
            let kernel = random_kernel(11, seed);
            for min_length in 1..=2 {
                let partitions = Partitions::compute(&kernel, 4, min_length);
                for segments in 1..=4 {
                    let expected = brute_force(&kernel, segments, min_length);
                    let got = partitions.cost(segments);
                    assert!(
                        (got - expected).abs() < 1e-9,
                        "{seed} {segments}: {got} {expected}"
                    );
                    let starts = partitions.boundaries(segments);
                    let ends = starts.iter().skip(1).copied().chain([11]);
                    let total: f64 = starts
                        .iter()
                        .zip(ends)
                        .map(|(&s, e)| segment_cost(&kernel, s, e))
                        .sum();
                    assert!((total - got).abs() < 1e-9);
                }
            }
        }
    }

    #[test]
    fn costs_do_not_increase_with_more_segments() {
        let partitions = Partitions::compute(&random_kernel(60, 9), 20, 1);
        for pair in partitions.costs().windows(2) {
            assert!(pair[1] <= pair[0] + 1e-12);
        }
    }

    #[test]
    fn parallel_recurrences_match_serial() {
        // 300 frames × 120 segments crosses PARALLEL_WORK, 40 segments stays below it for
        // most ends: the shared K's must agree exactly.
        let kernel = random_kernel(300, 5);
        let wide = Partitions::compute(&kernel, 120, 1);
        let narrow = Partitions::compute(&kernel, 40, 1);
        assert_eq!(&wide.costs()[..40], narrow.costs());
        assert_eq!(wide.boundaries(30), narrow.boundaries(30));
    }
}
