//! Cuts: frames where the animation jumps, and boundaries moved to them.
//!
//! Clips joined back to back with no crossfade (a glTF's animations one after another, takes
//! concatenated) jump from the last pose of one to the first of the next in one frame. The
//! kernel's optimal partition sees the two clips' frames, not that frame, so its boundary
//! can land several frames inside either clip (where a clip's own motion changes, it is
//! drawn there). A cut is a frame t whose step from t − 1, ‖s̄_t − s̄_{t−1}‖ on the
//! normalised descriptors, is more than [`CUT_RATIO`] times every other step within
//! [`CUT_WINDOW`] frames and the median step of the sequence: smooth motion, even fast,
//! changes little from one frame to the next, and a crossfade spreads its change over many.
//! A sequence with cuts at no fewer than [`CUT_SHARE`] of its boundaries is taken for clips
//! joined back to back (a crossfaded one jumps only where a short clip loops without a seamless
//! loop, now and then). Then each cut takes the found boundary nearest it, if that is within
//! [`SNAP_REACH`] frames and not itself on a cut. Nothing is added or removed: the penalty's
//! number of segments stands.
//!
//! The constants were chosen on the development split (docs/method.md, step 10): RobotExpressive
//! and Fox clips back to back in shuffled orders, and every other family, where they move
//! nothing: there the crossfaded characters have cuts at 12–25 % of their boundaries, the
//! clips back to back at 40–100 %.

use rayon::prelude::*;

use crate::descriptor::strain::StrainMatrix;

/// How many times larger than its neighbours' (and than the median) a cut's step is.
pub const CUT_RATIO: f64 = 2.0;

/// Frames each side whose steps a cut's must exceed.
pub const CUT_WINDOW: usize = 3;

/// Frames at most by which a boundary moves to a cut.
pub const SNAP_REACH: usize = 40;

/// The least number of cuts, as a share of the boundaries found after frame 0, for a
/// sequence to be taken for clips back to back.
pub const CUT_SHARE: f64 = 1.0 / 3.0;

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
    let median = median(&steps);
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

/// The upper median of `values` (0 for none).
fn median(values: &[f64]) -> f64 {
    let mut copy = values.to_vec();
    if copy.is_empty() {
        return 0.0;
    }
    let middle = copy.len() / 2;
    *copy.select_nth_unstable_by(middle, f64::total_cmp).1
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

/// `boundaries` (sorted, from 0) of `frames` frames with, for each of `cuts` (sorted) in order, the
/// boundary nearest it moved there when it is within [`SNAP_REACH`], is not frame 0 nor
/// already on a cut, and no segment becomes shorter than `min_length`; and how many moved.
/// Unchanged when the cuts are fewer than [`CUT_SHARE`] of the boundaries after frame 0.
///
/// ```
/// use deformseg::segmenter::kernel::cuts::snap_to_cuts;
/// assert_eq!(snap_to_cuts(&[0, 40, 90], &[45, 200], 300, 2), (vec![0, 45, 90], 1));
/// ```
pub fn snap_to_cuts(
    boundaries: &[usize],
    cuts: &[usize],
    frames: usize,
    min_length: usize,
) -> (Vec<usize>, usize) {
    let mut out = boundaries.to_vec();
    let mut moved = 0;
    let inner = boundaries.len().saturating_sub(1);
    if (cuts.len() as f64) < CUT_SHARE * inner as f64 {
        return (out, 0);
    }
    for &cut in cuts {
        let Some(i) = (1..out.len()).min_by_key(|&i| out[i].abs_diff(cut)) else {
            break;
        };
        let before = out[i - 1];
        let after = out.get(i + 1).copied().unwrap_or(frames);
        let fits = cut >= before + min_length && cut + min_length <= after;
        let on_a_cut = cuts.binary_search(&out[i]).is_ok();
        if out[i] != cut && out[i].abs_diff(cut) <= SNAP_REACH && !on_a_cut && fits {
            out[i] = cut;
            moved += 1;
        }
    }
    (out, moved)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_boundary_already_on_a_cut_stays() {
        assert_eq!(snap_to_cuts(&[0, 40], &[40, 45], 100, 2), (vec![0, 40], 0));
    }

    #[test]
    fn no_segment_becomes_shorter_than_the_least_length() {
        assert_eq!(
            snap_to_cuts(&[0, 10, 12], &[11], 20, 2),
            (vec![0, 10, 12], 0)
        );
    }

    #[test]
    fn a_few_cuts_among_many_boundaries_move_nothing() {
        let boundaries = [0, 30, 60, 90, 120];
        assert_eq!(
            snap_to_cuts(&boundaries, &[33], 150, 2),
            (boundaries.to_vec(), 0)
        );
        assert_eq!(snap_to_cuts(&boundaries, &[33, 62], 150, 2).1, 2);
    }

    #[test]
    fn smooth_motion_has_no_cut() {
        let values: Vec<f32> = (0..100).map(|f| (f as f32 * 0.2).sin()).collect();
        assert!(cuts(&StrainMatrix::from_frame_major(100, 1, values)).is_empty());
    }
}
