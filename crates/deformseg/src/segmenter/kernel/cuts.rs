//! Cuts: frames where the animation jumps, and clips back to back segmented at them.
//!
//! Clips joined back to back with no crossfade (a glTF's animations one after another, takes
//! concatenated) jump from the last pose of one to the first of the next in one frame. The
//! kernel's optimal partition sees the two clips' frames, not that frame: its boundary can
//! land several frames inside either clip (where a clip's own motion changes), a clip whose
//! motion varies (a dance) is cut in pieces, and two clips that differ little (an idle and a
//! head shake) are joined. A cut is a frame t whose step from t − 1, ‖s̄_t − s̄_{t−1}‖ on the
//! normalised descriptors, is more than [`CUT_RATIO`] times every other step within
//! [`CUT_WINDOW`] frames and the median step of the sequence: smooth motion, even fast,
//! changes little from one frame to the next, and a crossfade spreads its change over many.
//!
//! A sequence is taken for clips back to back when the kernel and the jumps agree on where
//! clips change: at least [`CLIP_SHARE`] of the optimum's boundaries after frame 0 lie within
//! [`CUT_NEAR`] frames of a cut, and at least [`CUT_AGREEMENT`] of the cuts within as many
//! frames of one of those boundaries. (A crossfaded sequence jumps only now and then, where a
//! short clip loops without a seamless loop, and few of its boundaries are there; noise can
//! jump anywhere, and few of its jumps are at boundaries.) Its
//! boundaries are then its cuts, each at least the least segment length from the one before
//! and from the end: the clips themselves ([`boundaries_at_cuts`]).
//!
//! The constants were chosen on the development split (docs/method.md, step 10):
//! RobotExpressive's clips back to back in shuffled orders, where 53–71 % of the optimum's
//! boundaries are within 3 frames of a cut and 46–77 % of the cuts within 3 frames of a
//! boundary, against 0–8 % of the boundaries for the crossfaded characters and none for
//! faces; a creature whose actions change within one frame has its boundaries at cuts too
//! (6 of 6, and 6 of its 7 cuts), and keeps them.

use rayon::prelude::*;

use super::order_statistics::upper_median;
use crate::descriptor::strain::StrainMatrix;

/// How many times larger than its neighbours' (and than the median) a cut's step is.
pub const CUT_RATIO: f64 = 2.0;

/// Frames each side whose steps a cut's must exceed.
pub const CUT_WINDOW: usize = 3;

/// Frames within which a boundary of the optimum and a cut count as at one place.
pub const CUT_NEAR: usize = 3;

/// The least share of the optimum's boundaries after frame 0 within [`CUT_NEAR`] frames of a
/// cut for a sequence to be taken for clips back to back. A third, not a half: at 60 or 120
/// fps the per-segment penalty (in frames) lets the optimum cut more pieces, and fewer of
/// its boundaries lie at cuts (a half missed 4 of 7 clip orders at 60 fps and all 7 at 120).
pub const CLIP_SHARE: f64 = 1.0 / 3.0;

/// The least share of the cuts within [`CUT_NEAR`] frames of a boundary of the optimum for a
/// sequence to be taken for clips back to back: noise whose steps jump here and there is
/// not, whatever the optimum's few boundaries (the doc example of [`clips_back_to_back`]:
/// one cut in eight). A quarter, not a third (session 22): RobotExpressive's 14 clips back
/// to back in 20 more orders (seeds 11–30, outside the corpus) at 30, 60 and 120 fps had at
/// least 0.31 of their cuts at the optimum's boundaries, and the order of seed 30 at 30 fps
/// exactly 4 of 13, which a third missed; no crossfaded order passed the first test.
pub const CUT_AGREEMENT: f64 = 0.25;

/// The frames t ≥ 1 of `values` (M × N) into which the step is a cut, in order.
///
/// ```
/// use deformseg::descriptor::strain::StrainMatrix;
/// use deformseg::segmenter::kernel::cuts::cuts;
/// // A slow drift, then a jump at frame 6, then the drift again.
/// let values: Vec<f32> = (0..12).map(|f| 0.01 * f as f32 + if f >= 6 { 1.0 } else { 0.0 }).collect();
/// assert_eq!(cuts(&StrainMatrix::from_frame_major(12, 1, values)), vec![6]);
/// ```
pub fn cuts(values: &StrainMatrix) -> Vec<usize> {
    let steps = steps(values);
    let median = upper_median(&steps).unwrap_or(0.0);
    (0..steps.len())
        .filter(|&i| {
            let around = (i.saturating_sub(CUT_WINDOW)..(i + CUT_WINDOW + 1).min(steps.len()))
                .filter(|&j| j != i)
                .map(|j| steps[j])
                .fold(median, f64::max);
            steps[i] > CUT_RATIO * around
        })
        .map(|i| i + 1)
        .collect()
}

/// ‖values_t − values_{t−1}‖ for t = 1 … M − 1.
fn steps(values: &StrainMatrix) -> Vec<f64> {
    (1..values.frames())
        .into_par_iter()
        .map(|t| {
            let (now, before) = (values.frame(t), values.frame(t - 1));
            let squares: f64 = now
                .iter()
                .zip(before)
                .map(|(a, b)| f64::from(a - b).powi(2))
                .sum();
            squares.sqrt()
        })
        .collect()
}

/// Whether a sequence whose optimal partition starts at `boundaries` (sorted, from 0) and
/// whose cuts are `cuts` (sorted) is taken for clips back to back: the two agree, at least
/// [`CLIP_SHARE`] of the boundaries after frame 0 within [`CUT_NEAR`] frames of a cut, and at
/// least [`CUT_AGREEMENT`] of the cuts within [`CUT_NEAR`] frames of such a boundary.
///
/// ```
/// use deformseg::segmenter::kernel::cuts::clips_back_to_back;
/// assert!(clips_back_to_back(&[0, 41, 90, 150], &[40, 120, 152]));
/// assert!(!clips_back_to_back(&[0, 41, 90, 150, 200], &[40]));
/// // Noise whose steps jump here and there, and one real change among them.
/// assert!(!clips_back_to_back(&[0, 60], &[7, 13, 20, 26, 33, 60, 65, 72]));
/// ```
pub fn clips_back_to_back(boundaries: &[usize], cuts: &[usize]) -> bool {
    let inner = boundaries.get(1..).unwrap_or_default();
    let share = |of: &[usize], near: &[usize]| {
        let close = of.iter().filter(|&&frame| near_one_of(frame, near)).count();
        close as f64 / of.len().max(1) as f64
    };
    !inner.is_empty() && share(inner, cuts) >= CLIP_SHARE && share(cuts, inner) >= CUT_AGREEMENT
}

/// Whether one of `frames` (sorted) lies within [`CUT_NEAR`] frames of `frame`.
pub(crate) fn near_one_of(frame: usize, frames: &[usize]) -> bool {
    let first = frames.partition_point(|&other| other + CUT_NEAR < frame);
    frames
        .get(first)
        .is_some_and(|&other| other.abs_diff(frame) <= CUT_NEAR)
}

/// The boundaries of clips back to back of `frames` frames: 0, then each of `cuts` (sorted)
/// at least `min_length` frames after the boundary before it and before the end.
///
/// ```
/// use deformseg::segmenter::kernel::cuts::boundaries_at_cuts;
/// assert_eq!(boundaries_at_cuts(&[1, 40, 41, 90, 99], 100, 2), vec![0, 40, 90]);
/// ```
pub fn boundaries_at_cuts(cuts: &[usize], frames: usize, min_length: usize) -> Vec<usize> {
    let mut boundaries = vec![0];
    for &cut in cuts {
        let previous = boundaries[boundaries.len() - 1];
        if cut >= previous + min_length && cut + min_length <= frames {
            boundaries.push(cut);
        }
    }
    boundaries
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_boundary_counts_as_on_a_cut_within_three_frames_either_side() {
        assert!(near_one_of(43, &[10, 40]));
        assert!(near_one_of(37, &[40, 90]));
        assert!(!near_one_of(44, &[40, 48]));
        assert!(!near_one_of(5, &[]));
    }

    #[test]
    fn a_few_boundaries_at_cuts_among_many_are_no_clips_back_to_back() {
        let boundaries = [0, 30, 60, 90, 120];
        assert!(!clips_back_to_back(&boundaries, &[33]));
        assert!(clips_back_to_back(&boundaries, &[33, 62]));
        // Four of thirteen cuts at the optimum's boundaries are enough (as for
        // RobotExpressive's clips back to back in the order of seed 30), one of eight is not
        // (noise, the doc example).
        let cuts = [25, 50, 79, 126, 176, 205, 305, 334, 346, 367, 467, 517, 572];
        let found = [0, 79, 127, 177, 205, 314, 340, 391, 434, 525];
        assert!(clips_back_to_back(&found, &cuts));
        assert!(!clips_back_to_back(
            &[0, 30, 60, 90, 120, 150, 180, 210],
            &[33, 62]
        ));
        assert!(!clips_back_to_back(&[0], &[33, 62]));
    }

    #[test]
    fn no_clip_is_shorter_than_the_least_length() {
        assert_eq!(boundaries_at_cuts(&[1, 2, 5, 6, 9], 10, 2), vec![0, 2, 5]);
        assert_eq!(boundaries_at_cuts(&[], 10, 2), vec![0]);
    }

    #[test]
    fn smooth_motion_has_no_cut() {
        let values: Vec<f32> = (0..100).map(|f| (f as f32 * 0.2).sin()).collect();
        assert!(cuts(&StrainMatrix::from_frame_major(100, 1, values)).is_empty());
    }
}
