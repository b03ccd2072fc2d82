//! Boundaries beside a hold: where a boundary has a hold on one side only (a pose held, then
//! a nod, a wave, a long motion), it is placed as far from the hold's edge as the sequence's
//! own blends between two holds place their middles from theirs (docs/method.md, step 13).
//!
//! Step 11 ([`super::blend_placement`]) moves a boundary to the middle of the blend it lies
//! in when the blend is a burst of speed between two holds, whose two ends are plain. From
//! a hold into an oscillation the blend has one plain end, where the speed leaves the hold,
//! and none at the other, where the oscillation's first swings take over; the kernel's
//! optimum then lands on the first swing, 4–8 frames after the truth at 30–120 fps. The one
//! plain end and the sequence's other blends are enough:
//! 1. from each blend between two holds that step 11 finds at a boundary, the distance from
//!    the last still frame before it to its middle (the *rise*), and from its middle to the
//!    first still frame after it (the *fall*); the sequence's rise and fall are their upper
//!    medians;
//! 2. a boundary that is not in a hold, nor at a blend between two holds (step 11's), whose
//!    nearest still frame within [`REACH`](super::blend_placement::REACH) of the way to the boundary before it is the last
//!    of a hold (at least [`SHORTEST_HOLD`] still frames), with no such hold as near after
//!    it, moves to that frame plus the rise; with a hold after it and none before, to the
//!    hold's first frame minus the fall. Only motion lies between the boundary and its
//!    hold: a still frame between them (a character's idle, a swing's dip) leaves it.
//!
//! The rise is measured with the same still frames ([`still_speed`], step 12's) as the
//! boundary's own hold, so that a noise floor, which moves where a hold seems to end, moves
//! both alike: the step has no constant of its own beyond step 11's and step 12's. A
//! sequence with no blend between two holds has no rise, and nothing moves. A boundary moves
//! at most one blend width, and not to within [`MERGE_WITHIN`] frames of its neighbours.
//!
//! Written here rather than taken from a crate: like steps 11 and 12, it reads a speed
//! profile (holds and blends), no general algorithm a crate offers.

use super::blend_placement::{MERGE_WITHIN, blend_edges, share_of};
use super::hold_oscillation::{SHORTEST_HOLD, still_speed};
use super::order_statistics::upper_median;

/// What the sequence's blends between two holds measure, in frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Blends {
    /// The upper median of their widths, edge to edge.
    width: usize,
    /// From the last still frame before a blend to its middle.
    rise: usize,
    /// From a blend's middle to the first still frame after it.
    fall: usize,
}

/// `boundaries` (increasing, from 0) of a sequence whose frames move at `speeds` (M values),
/// each that has a hold on one side only placed the sequence's rise after it or its fall
/// before it; and how many moved. A boundary at or past M, or not between the ones beside
/// it, stays where it is.
///
/// ```
/// use deformseg::segmenter::kernel::hold_edge_placement::place_beside_holds;
/// // Held, a blend of 20 frames to another hold, held, then a blend into a nod.
/// let bell = |t: f64, start: f64| {
///     let u = (t - start) / 20.0;
///     if (0.0..=1.0).contains(&u) { 6.0 * u * (1.0 - u) } else { 0.0 }
/// };
/// let speed = |t: usize| {
///     let t = t as f64;
///     let nod = if t >= 110.0 { 2.5 + 0.5 * (0.8 * (t - 110.0)).sin() } else { 0.0 };
///     0.01 + bell(t, 40.0) + bell(t, 100.0).min(1.0) + nod
/// };
/// let speeds: Vec<f64> = (0..200).map(speed).collect();
/// // The blend between holds (40-60) is step 11's, and rises 10 frames from its hold to its
/// // middle; the boundary on the nod's first swings moves to 10 frames after the hold.
/// let (placed, moved) = place_beside_holds(&[0, 50, 116], &speeds);
/// assert_eq!((placed, moved), (vec![0, 50, 110], 1));
/// ```
pub fn place_beside_holds(boundaries: &[usize], speeds: &[f64]) -> (Vec<usize>, usize) {
    let still = still_speed(speeds);
    // The blend between two holds at each boundary after the first (step 11's), found once:
    // what the rise is measured on, and the boundaries this step leaves to step 11.
    let edges: Vec<Option<(usize, usize)>> = (1..boundaries.len())
        .map(|k| blend_edges(boundaries, k, speeds))
        .collect();
    let Some(blends) = measure_blends(edges.iter().flatten(), speeds, still) else {
        return (boundaries.to_vec(), 0);
    };
    let frames = speeds.len();
    let mut placed = boundaries.to_vec();
    let mut moved = 0;
    for k in 1..boundaries.len() {
        if edges[k - 1].is_some() {
            continue;
        }
        let boundary = boundaries[k];
        let after = boundaries.get(k + 1).copied().unwrap_or(frames).min(frames);
        let Some(target) = beside_hold(boundaries, k, speeds, still, blends) else {
            continue;
        };
        let room = target > placed[k - 1] + MERGE_WITHIN && target + MERGE_WITHIN < after;
        if room && target != boundary && target.abs_diff(boundary) <= blends.width {
            placed[k] = target;
            moved += 1;
        }
    }
    (placed, moved)
}

/// The rise, fall and width of the blends between two holds whose `edges` (first and last
/// frame) are given, if any has a still frame before it and one after it, however far: one
/// rise measured across other motion hardly moves the median, and no boundary moves more
/// than a blend width.
fn measure_blends<'a>(
    edges: impl Iterator<Item = &'a (usize, usize)>,
    speeds: &[f64],
    still: f64,
) -> Option<Blends> {
    let is_still = |t: usize| speeds[t] <= still;
    let (mut widths, mut rises, mut falls) = (Vec::new(), Vec::new(), Vec::new());
    for &(starts, ends) in edges {
        widths.push(ends - starts);
        let middle = (starts + ends).div_ceil(2);
        if let Some(left) = (0..=starts).rev().find(|&t| is_still(t)) {
            rises.push(middle - left);
        }
        if let Some(right) = (ends..speeds.len()).find(|&t| is_still(t)) {
            falls.push(right - middle);
        }
    }
    Some(Blends {
        width: upper_median(&widths)?,
        rise: upper_median(&rises)?,
        fall: upper_median(&falls)?,
    })
}

/// Where boundary `k` of `boundaries`, at no blend between two holds, belongs when it has a
/// hold on one side only: the hold's last frame plus the rise, or its first minus the fall.
fn beside_hold(
    boundaries: &[usize],
    k: usize,
    speeds: &[f64],
    still: f64,
    blends: Blends,
) -> Option<usize> {
    let frames = speeds.len();
    let boundary = boundaries[k];
    let before = boundaries[k - 1];
    let after = boundaries.get(k + 1).copied().unwrap_or(frames).min(frames);
    let is_still = |t: usize| speeds[t] <= still;
    if boundary >= frames || boundary <= before || after <= boundary || is_still(boundary) {
        return None;
    }
    // A hold is a run of SHORTEST_HOLD still frames between the neighbours; the boundary's
    // nearest still frame within reach must be its edge, so that the boundary is reached
    // from the hold by motion alone.
    let held = |from: usize| {
        from >= before
            && from + SHORTEST_HOLD <= after
            && (from..from + SHORTEST_HOLD).all(is_still)
    };
    let hold_before = (boundary - share_of(boundary - before)..boundary)
        .rev()
        .find(|&t| is_still(t))
        .filter(|&last| last + 1 >= SHORTEST_HOLD && held(last + 1 - SHORTEST_HOLD));
    let hold_after = (boundary + 1..(boundary + share_of(after - boundary)).min(frames))
        .find(|&t| is_still(t))
        .filter(|&first| held(first));
    match (hold_before, hold_after) {
        (Some(last), None) => Some(last + blends.rise),
        (None, Some(first)) => first.checked_sub(blends.fall),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The smoothstep blend's speed over `length` frames from `start` (its peak 1.5 × 20 /
    /// `length`), 0 elsewhere.
    fn bell(t: f64, start: f64, length: f64) -> f64 {
        let u = (t - start) / length;
        if (0.0..=1.0).contains(&u) {
            6.0 * u * (1.0 - u) * 20.0 / length
        } else {
            0.0
        }
    }

    /// A nod from `from` on: swings of period 2.5π frames between 2 and 3, which never fall
    /// far enough for step 11 to take them for holds.
    fn nod(t: f64, from: f64) -> f64 {
        if t >= from {
            2.5 + 0.5 * (0.8 * (t - from)).sin()
        } else {
            0.0
        }
    }

    /// Held, a blend of 20 frames at 40 to another hold (its middle 50, 10 frames from
    /// each hold), held, then a blend of 20 frames at 100 into a nod from 110.
    fn hold_then_nod() -> Vec<f64> {
        (0..200)
            .map(|t| {
                let t = t as f64;
                0.01 + bell(t, 40.0, 20.0) + bell(t, 100.0, 20.0).min(1.0) + nod(t, 110.0)
            })
            .collect()
    }

    #[test]
    fn a_boundary_on_the_first_swing_after_a_hold_moves_to_the_blend_s_middle() {
        let speeds = hold_then_nod();
        for found in [113, 116, 119] {
            let (placed, moved) = place_beside_holds(&[0, 50, found], &speeds);
            assert_eq!((placed, moved), (vec![0, 50, 110], 1), "found at {found}");
        }
    }

    #[test]
    fn a_boundary_before_a_hold_moves_back_by_the_fall() {
        // An oscillation, then a blend of 20 frames into a hold from 120; and a blend
        // between two holds at 160 to measure by.
        let speeds: Vec<f64> = (0..240)
            .map(|t| {
                let t = t as f64;
                let swings = if t <= 100.0 { nod(t, 0.0) } else { 0.0 };
                0.01 + swings + bell(t, 100.0, 20.0).min(1.0) + bell(t, 160.0, 20.0)
            })
            .collect();
        let (placed, moved) = place_beside_holds(&[0, 96, 170], &speeds);
        assert_eq!(moved, 1);
        // The blend at 160 rises 11 frames from its last still frame (159) to its middle
        // (170) and falls 10 to its first (180): 96 goes to the hold's first frame (120) − 10.
        assert_eq!(placed, vec![0, 110, 170]);
    }

    #[test]
    fn a_boundary_at_a_blend_between_two_holds_is_left_to_step_11() {
        let speeds = hold_then_nod();
        assert_eq!(place_beside_holds(&[0, 46, 116], &speeds).0[1], 46);
    }

    #[test]
    fn a_boundary_in_a_hold_stays() {
        let speeds = hold_then_nod();
        assert_eq!(
            place_beside_holds(&[0, 50, 80], &speeds),
            (vec![0, 50, 80], 0)
        );
    }

    #[test]
    fn without_a_blend_between_two_holds_nothing_moves() {
        let speeds: Vec<f64> = (0..200)
            .map(|t| 0.01 + bell(t as f64, 100.0, 20.0).min(1.0) + nod(t as f64, 110.0))
            .collect();
        assert_eq!(place_beside_holds(&[0, 116], &speeds), (vec![0, 116], 0));
    }

    #[test]
    fn boundaries_out_of_order_or_past_the_end_stay() {
        let speeds = hold_then_nod();
        let (placed, _) = place_beside_holds(&[0, 50, 116, 116, 90, 250], &speeds);
        assert_eq!(placed[3..], [116, 90, 250]);
        let (placed, _) = place_beside_holds(&[0, 50, 116, 90], &speeds);
        assert_eq!(placed[2..], [116, 90]);
    }

    #[test]
    fn a_boundary_moves_at_most_one_blend_width() {
        // 140's hold ends at 100, within its reach (half the way back to 50), but 110 is
        // 30 frames away, more than the blend's width (17 frames).
        let speeds = hold_then_nod();
        assert_eq!(
            place_beside_holds(&[0, 50, 140], &speeds),
            (vec![0, 50, 140], 0)
        );
    }
}
