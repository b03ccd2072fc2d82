//! The optimal partition under a per-segment penalty β, directly: argmin over every
//! partition of Σ (C(segment) + β), by the recurrence F(t) = min_s F(s) + C(s, t) + β,
//! F(0) = 0 (optimal partitioning, Jackson et al. 2005; PELT prunes the same recurrence).
//!
//! It is the partition that [`super::penalty::choose`] picks from the table of every K
//! ([`super::partition::Partitions`]) when the optimum has at most K_max segments, in
//! O(M²) time instead of O(K_max · M²): the block sums S(s, t) of every start are updated
//! from one kernel column per end as there, and one minimum over the starts replaces K_max
//! of them. The automatic method's shipped penalty needs nothing else; model selection (the
//! slope heuristic) and learning a penalty need the costs of every K, and keep the table.
//! On ties the earliest start wins, as in the table; F adds β at every segment where the
//! table adds β K at the end, so the two can differ only where two partitions' penalised
//! costs agree to rounding.

use super::partition::add_frame;
use crate::dissimilarity::matrix::SquareMatrix;

/// The first frames of the segments (from 0) of the partition of `kernel`'s M frames
/// (M × M, M ≥ 1) into segments of at least `min_length` frames that minimises the total
/// cost plus `beta` per segment; one segment when M < 2 · `min_length`.
///
/// ```
/// use deformseg::dissimilarity::matrix::SquareMatrix;
/// use deformseg::segmenter::kernel::penalised_partition::penalised_partition;
/// // Two blocks of similar frames: 0–2 and 3–5. Splitting them saves 3 frames of cost.
/// let kernel = SquareMatrix::from_row_major(6, (0..36)
///     .map(|e| if (e / 6 < 3) == (e % 6 < 3) { 1.0 } else { 0.0 }).collect());
/// assert_eq!(penalised_partition(&kernel, 1.0, 1), vec![0, 3]);
/// assert_eq!(penalised_partition(&kernel, 4.0, 1), vec![0]);
/// ```
pub fn penalised_partition(kernel: &SquareMatrix, beta: f64, min_length: usize) -> Vec<usize> {
    let frames = kernel.size();
    let min_length = min_length.max(1);
    if frames < 2 * min_length {
        return vec![0];
    }
    let mut diagonal = vec![0.0; frames + 1];
    for i in 0..frames {
        diagonal[i + 1] = diagonal[i] + kernel.get(i, i);
    }
    // best[t] = F(t), the least penalised cost of [0, t); from[t] the last segment's start.
    let mut best = vec![f64::INFINITY; frames + 1];
    let mut from = vec![0usize; frames + 1];
    best[0] = 0.0;
    let mut blocks = vec![0.0; frames];
    for end in 1..=frames {
        add_frame(kernel, end - 1, &mut blocks);
        if end < min_length {
            continue;
        }
        let mut value = f64::INFINITY;
        let mut argmin = 0;
        // Starts 1 .. min_length − 1 have F = ∞ (no segment fits before them).
        for start in (0..=end - min_length).filter(|&s| s == 0 || s >= min_length) {
            let within = blocks[start] / (end - start) as f64;
            let cost = (diagonal[end] - diagonal[start] - within).max(0.0);
            let candidate = best[start] + cost + beta;
            if candidate < value {
                value = candidate;
                argmin = start;
            }
        }
        best[end] = value;
        from[end] = argmin;
    }
    let mut starts = Vec::new();
    let mut end = frames;
    while end > 0 {
        end = from[end];
        starts.push(end);
    }
    starts.reverse();
    starts
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segmenter::kernel::partition::Partitions;
    use crate::segmenter::kernel::penalty::{Penalty, choose};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A Gaussian kernel of points on a line that jumps between a few levels.
    fn kernel_of_levels(frames: usize, seed: u64) -> SquareMatrix {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut level = 0.0;
        let points: Vec<f64> = (0..frames)
            .map(|_| {
                if rng.random::<f64>() < 0.05 {
                    level = rng.random::<f64>() * 4.0;
                }
                level + 0.3 * rng.random::<f64>()
            })
            .collect();
        let values = (0..frames * frames)
            .map(|e| {
                let d = points[e / frames] - points[e % frames];
                (-d * d / 2.0).exp()
            })
            .collect();
        SquareMatrix::from_row_major(frames, values)
    }

    #[test]
    fn the_penalised_recurrence_agrees_with_the_choice_from_every_k() {
        for seed in 0..20 {
            let kernel = kernel_of_levels(150, seed);
            let table = Partitions::compute(&kernel, 75, 2);
            for beta in [0.25, 1.0, 3.0, 4.0, 10.0, 100.0] {
                let chosen = choose(table.costs(), 150, 1, Penalty::PerSegment(beta));
                assert_eq!(
                    penalised_partition(&kernel, beta, 2),
                    table.boundaries(chosen.segments),
                    "seed {seed}, β = {beta}"
                );
            }
        }
    }

    #[test]
    fn segments_keep_the_shortest_length_and_short_sequences_are_one() {
        let kernel = kernel_of_levels(40, 3);
        for min_length in [1, 2, 5] {
            let starts = penalised_partition(&kernel, 0.01, min_length);
            let mut ends = starts[1..].to_vec();
            ends.push(40);
            assert!(starts.iter().zip(&ends).all(|(s, e)| e - s >= min_length));
        }
        assert_eq!(
            penalised_partition(&kernel_of_levels(3, 1), 0.0, 2),
            vec![0]
        );
    }
}
