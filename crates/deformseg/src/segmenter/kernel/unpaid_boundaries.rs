//! Step 5's second half: boundaries that do not pay their penalty are dropped.
//!
//! The penalised optimum of step 4 minimises Σ (C(segment) + β), so each of its boundaries
//! pays for itself: removing it alone would save β and cost its strength,
//! C(a, c) − C(a, b) − C(b, c) ≥ β ([`super::KernelSegmentation::strengths`]). Step 5
//! folds each short segment (a transition) into one boundary at its middle. A boundary so
//! made, and its neighbours, whose segments changed, need not pay any more: a short
//! stretch that differs from both sides (a quick move inside a long clip, RobotExpressive's
//! Dance) gets a boundary between two segments that are alike. Such a boundary is one the
//! penalty would not have bought, so the weakest boundary whose strength is below β is
//! dropped, the strengths of its two neighbours are measured again, and so on until every
//! boundary pays (docs/method.md, step 5). No constant is added: the bar is the penalty the
//! partition was found with.

use rayon::prelude::*;

/// The boundaries that pay their penalty, with their strengths.
#[derive(Debug, Clone, PartialEq)]
pub struct Paid {
    /// The boundaries left, the first 0.
    pub boundaries: Vec<usize>,
    /// The strength of each boundary after the first, on its neighbours as they are left.
    pub strengths: Vec<f64>,
    /// How many boundaries were dropped.
    pub dropped: usize,
}

/// `boundaries` (the first 0) without those that do not pay `beta`: while the weakest
/// boundary after the first has a strength below `beta`, it is dropped (of equally weak
/// ones, the earliest) and the strengths of its neighbours are measured again.
/// `strength(boundaries, i)` measures boundary `i ≥ 1` on its neighbouring segments
/// (`boundaries[i − 1]` to the next boundary, or to the end).
///
/// Each boundary's strength is measured once, and again only when a neighbour is dropped:
/// O(B + D · B) for B boundaries of which D are dropped, besides the measures.
///
/// ```
/// use deformseg::segmenter::kernel::unpaid_boundaries::drop_unpaid;
/// // Strengths given per frame: boundary 20 is weak, the others pay β = 4.
/// let strength = |boundaries: &[usize], i: usize| if boundaries[i] == 20 { 1.0 } else { 9.0 };
/// let paid = drop_unpaid(vec![0, 10, 20, 30], 4.0, strength);
/// assert_eq!((paid.boundaries, paid.strengths, paid.dropped), (vec![0, 10, 30], vec![9.0, 9.0], 1));
/// assert_eq!(drop_unpaid(vec![0, 10, 30], 4.0, strength).dropped, 0);
/// ```
pub fn drop_unpaid(
    mut boundaries: Vec<usize>,
    beta: f64,
    strength: impl Fn(&[usize], usize) -> f64 + Sync,
) -> Paid {
    // strengths[k] is boundary k + 1's; measured in parallel, since a long sequence's
    // thousands of boundaries each build a kernel of their neighbourhood.
    let mut strengths: Vec<f64> = (1..boundaries.len())
        .into_par_iter()
        .map(|i| strength(&boundaries, i))
        .collect();
    let mut dropped = 0;
    // `min_by` keeps the first of equal values: of equally weak boundaries, the earliest.
    while let Some((k, _)) = strengths
        .iter()
        .enumerate()
        .filter(|(_, s)| **s < beta)
        .min_by(|a, b| a.1.total_cmp(b.1))
    {
        boundaries.remove(k + 1);
        strengths.remove(k);
        dropped += 1;
        // The boundaries either side of the dropped one now have a longer segment there.
        for neighbour in [k, k + 1] {
            if neighbour >= 1 && neighbour < boundaries.len() {
                strengths[neighbour - 1] = strength(&boundaries, neighbour);
            }
        }
    }
    Paid {
        boundaries,
        strengths,
        dropped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dissimilarity::matrix::SquareMatrix;
    use crate::segmenter::kernel::strengths;

    /// A kernel of `poses` (one value a frame), Gaussian of bandwidth 1.
    fn kernel_of(poses: &[f64]) -> SquareMatrix {
        let n = poses.len();
        let mut kernel = SquareMatrix::zeros(n);
        for p in 0..n {
            for q in 0..n {
                let d = poses[p] - poses[q];
                kernel.set(p, q, (-d * d / 2.0).exp());
            }
        }
        kernel
    }

    /// The boundaries left and how many were dropped.
    fn left(paid: Paid) -> (Vec<usize>, usize) {
        (paid.boundaries, paid.dropped)
    }

    /// The strength of boundary `i` on `kernel`, as the kernel segmenter measures it.
    fn on(kernel: &SquareMatrix) -> impl Fn(&[usize], usize) -> f64 + '_ {
        move |boundaries: &[usize], i: usize| strengths(kernel, boundaries)[i - 1]
    }

    #[test]
    fn a_boundary_between_two_stretches_alike_is_dropped_and_the_others_kept() {
        // Three poses of 30 frames; a boundary at 45 splits the second pose in two.
        let poses: Vec<f64> = (0..90).map(|f| [0.0, 3.0, 6.0][f / 30]).collect();
        let kernel = kernel_of(&poses);
        let paid = drop_unpaid(vec![0, 30, 45, 60], 4.0, on(&kernel));
        assert_eq!(paid.boundaries, vec![0, 30, 60]);
        assert_eq!(paid.dropped, 1);
        // Two routes to the strengths left: kept on the way, and measured afresh.
        assert_eq!(paid.strengths, strengths(&kernel, &paid.boundaries));
    }

    #[test]
    fn boundaries_that_pay_are_all_kept() {
        let poses: Vec<f64> = (0..90).map(|f| [0.0, 3.0, 6.0][f / 30]).collect();
        let kernel = kernel_of(&poses);
        assert_eq!(
            left(drop_unpaid(vec![0, 30, 60], 4.0, on(&kernel))),
            (vec![0, 30, 60], 0)
        );
    }

    #[test]
    fn a_neighbour_s_strength_is_measured_again_after_a_drop() {
        // Boundary 1 is weak only while boundary 2 is there: once 2 goes (the weaker),
        // 1 stands between two segments that differ, and stays.
        let strength = |boundaries: &[usize], i: usize| match (boundaries[i], boundaries.len()) {
            (20, _) => 1.0,
            (10, 4) => 3.0,
            _ => 9.0,
        };
        assert_eq!(
            left(drop_unpaid(vec![0, 10, 20, 30], 4.0, strength)),
            (vec![0, 10, 30], 1)
        );
    }

    #[test]
    fn of_equally_weak_boundaries_the_earliest_goes_first() {
        // Each weak while the other stands; once the earlier goes, the later pays.
        let strength =
            |boundaries: &[usize], _: usize| if boundaries.len() == 3 { 2.0 } else { 9.0 };
        assert_eq!(
            left(drop_unpaid(vec![0, 10, 20], 4.0, strength)),
            (vec![0, 20], 1)
        );
    }

    #[test]
    fn one_segment_has_nothing_to_drop() {
        assert_eq!(
            left(drop_unpaid(vec![0], 4.0, |_: &[usize], _| 0.0)),
            (vec![0], 0)
        );
    }
}
