//! Boundaries at the middle of a blend: where a sequence's boundary lies in a burst of
//! motion between two holds, it moves to the burst's middle.
//!
//! A creature, a character or a rig that goes from one held pose to the next blends the two
//! over a transition, its weight easing in and out; the change a person marks, and the
//! corpus's truth, is the transition's middle. The kernel's cost is nearly flat across a
//! long blend (both poses are half there), so its optimum lands anywhere in it: at 60 and 120
//! fps, where a blend of half a second spans 30–60 frames, 4–19 frames from the middle, and
//! sometimes with a short segment of its own, two boundaries for one change
//! (docs/method.md, step 11). The frames' speeds ([`crate::descriptor::frame_speed`]) show a
//! blend plainly: a bell between two stretches of near-stillness, whose ends are the
//! transition's, so their midpoint is its middle whatever the bell's skew.
//!
//! For each boundary b (its neighbours a before and c after):
//! 1. the fastest frame p within [`REACH`] of the way to either neighbour;
//! 2. the burst around p: the frames from p out to the first at or below [`HOLD_SHARE`] of
//!    p's speed, each side, and each side still (every frame at or below that share) for
//!    [`SHORTEST_HOLD`] frames, or a quarter of the burst's width if more, so that an
//!    oscillation's brief dips do not pass for holds;
//! 3. the burst's edges: from p out to the first frame at or below [`EDGE_SHARE`] of the way
//!    from the slowest frame on that side (within twice the search's longer reach) to p's
//!    speed;
//! 4. b moves to the edges' midpoint, ⌈(start + end) / 2⌉, when it lies between them: a
//!    boundary in a hold, or at another burst than the fastest, stays.
//!
//! A boundary that lands within [`MERGE_WITHIN`] frames of the one before it is merged into
//! it (two boundaries of one blend become one). Ties go to the earliest frame. The constants
//! were chosen on the development side only (docs/method.md, step 11).

/// How far a boundary's fastest frame is looked for: this share of the way to either
/// neighbouring boundary (or to the sequence's end).
pub const REACH: f64 = 0.5;

/// A frame at or below this share of the burst's peak speed is still.
pub const HOLD_SHARE: f64 = 0.45;

/// The burst's edges: this share of the way from the slowest frame on a side to the peak.
pub const EDGE_SHARE: f64 = 0.3;

/// Still frames needed on each side of a burst, at least.
pub const SHORTEST_HOLD: usize = 3;

/// A boundary placed within this many frames after the one before it is merged into it.
pub const MERGE_WITHIN: usize = 3;

/// `boundaries` (increasing, from 0) of a sequence whose frames move at `speeds` (M values),
/// each moved to the middle of the blend it lies in, and how many were moved or merged. A
/// boundary at or past M, or not after the one before it, stays where it is.
///
/// ```
/// use deformseg::segmenter::kernel::blend_placement::place_at_blend_middles;
/// // Still for 40 frames, a blend of 60 frames (weights easing in and out), still again.
/// let weight = |t: f64| { let u = ((t - 40.0) / 60.0).clamp(0.0, 1.0); u * u * (3.0 - 2.0 * u) };
/// let speeds: Vec<f64> = (0..140).map(|t| (weight(t as f64 + 1.0) - weight(t as f64 - 1.0)).abs()).collect();
/// let (placed, moved) = place_at_blend_middles(&[0, 58], &speeds);
/// assert_eq!((placed, moved), (vec![0, 70], 1));
/// ```
pub fn place_at_blend_middles(boundaries: &[usize], speeds: &[f64]) -> (Vec<usize>, usize) {
    let Some(&first) = boundaries.first() else {
        return (Vec::new(), 0);
    };
    let mut placed = vec![first];
    let mut moved = 0;
    for k in 1..boundaries.len() {
        let target = blend_middle(boundaries, k, speeds).unwrap_or(boundaries[k]);
        let last = *placed
            .last()
            .expect("placed starts with the first boundary");
        if target > last + MERGE_WITHIN {
            placed.push(target);
            moved += usize::from(target != boundaries[k]);
        } else {
            moved += 1;
        }
    }
    (placed, moved)
}

/// The middle of the blend boundary `k` of `boundaries` lies in, if it lies in one.
fn blend_middle(boundaries: &[usize], k: usize, speeds: &[f64]) -> Option<usize> {
    let (starts, ends) = blend_edges(boundaries, k, speeds)?;
    (starts..=ends)
        .contains(&boundaries[k])
        .then_some((starts + ends).div_ceil(2))
}

/// The edges (first and last frame) of the burst between two holds nearest boundary `k` of
/// `boundaries`, if its fastest frame nearby is one.
pub(super) fn blend_edges(
    boundaries: &[usize],
    k: usize,
    speeds: &[f64],
) -> Option<(usize, usize)> {
    let frames = speeds.len();
    let boundary = boundaries[k];
    let before = boundaries[k - 1];
    if boundary >= frames || boundary <= before {
        return None;
    }
    let after = boundaries.get(k + 1).copied().unwrap_or(frames);
    if after < boundary {
        return None;
    }
    let low = boundary - share_of(boundary - before);
    let high = (boundary + share_of(after - boundary)).min(frames - 1);
    let peak_at = fastest(speeds, low, high);
    let peak = speeds[peak_at];
    if peak.is_nan() || peak <= 0.0 {
        return None;
    }
    // The burst's edges are looked for within twice the search's longer reach (and a few
    // frames) either side, so that a burst wider than the search still ends in its holds.
    let around = 2 * (peak_at - low).max(high - peak_at) + 8;
    let floor_from = peak_at.saturating_sub(around);
    let floor_to = (peak_at + around).min(frames - 1);
    let hold = HOLD_SHARE * peak;
    let held_from = walk_down(speeds, peak_at, floor_from, hold);
    let held_to = walk_up(speeds, peak_at, floor_to, hold);
    if speeds[held_from] > hold || speeds[held_to] > hold {
        return None;
    }
    let need = SHORTEST_HOLD.max((held_to - held_from) / 4);
    let still_before = held_from >= need
        && speeds[held_from + 1 - need..=held_from]
            .iter()
            .all(|&s| s <= hold);
    let still_after =
        held_to + need <= frames && speeds[held_to..held_to + need].iter().all(|&s| s <= hold);
    if !(still_before && still_after) {
        return None;
    }
    let edge = |floor: f64| floor + EDGE_SHARE * (peak - floor);
    let starts = walk_down(
        speeds,
        peak_at,
        floor_from,
        edge(slowest(&speeds[floor_from..=peak_at])),
    );
    let ends = walk_up(
        speeds,
        peak_at,
        floor_to,
        edge(slowest(&speeds[peak_at..=floor_to])),
    );
    Some((starts, ends))
}

/// ⌊[`REACH`] × `distance`⌋.
pub(super) fn share_of(distance: usize) -> usize {
    (distance as f64 * REACH) as usize
}

/// The first fastest frame in `low..=high`.
fn fastest(speeds: &[f64], low: usize, high: usize) -> usize {
    (low..=high).fold(
        low,
        |best, t| if speeds[t] > speeds[best] { t } else { best },
    )
}

/// The least of `speeds`.
fn slowest(speeds: &[f64]) -> f64 {
    speeds.iter().copied().fold(f64::INFINITY, f64::min)
}

/// From `from` down to the first frame at or below `level`, or to `limit`.
fn walk_down(speeds: &[f64], from: usize, limit: usize, level: f64) -> usize {
    let mut t = from;
    while t > limit && speeds[t] > level {
        t -= 1;
    }
    t
}

/// From `from` up to the first frame at or below `level`, or to `limit`.
fn walk_up(speeds: &[f64], from: usize, limit: usize, level: f64) -> usize {
    let mut t = from;
    while t < limit && speeds[t] > level {
        t += 1;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The smoothstep blend weight of a transition of `length` frames starting at `start`.
    fn weight(t: f64, start: f64, length: f64) -> f64 {
        let u = ((t - start) / length).clamp(0.0, 1.0);
        u * u * (3.0 - 2.0 * u)
    }

    /// Speeds of holds joined by blends: (start, length) of each blend, the pose index
    /// rising by one over each; central differences, as [`crate::descriptor::frame_speed`].
    fn blends(frames: usize, transitions: &[(f64, f64)]) -> Vec<f64> {
        let pose = |t: f64| {
            transitions
                .iter()
                .map(|&(s, l)| weight(t, s, l))
                .sum::<f64>()
        };
        (0..frames)
            .map(|t| {
                let t = t as f64;
                (pose(t + 1.0) - pose((t - 1.0).max(0.0))).abs()
            })
            .collect()
    }

    #[test]
    fn a_boundary_in_a_blend_moves_to_its_middle_from_either_side() {
        let speeds = blends(300, &[(100.0, 60.0), (200.0, 40.0)]);
        for found in [108, 122, 141, 155] {
            let (placed, _) = place_at_blend_middles(&[0, found, 215], &speeds);
            assert_eq!(placed, vec![0, 130, 220], "from {found}");
        }
    }

    #[test]
    fn two_boundaries_of_one_blend_become_one() {
        let speeds = blends(300, &[(100.0, 60.0)]);
        let (placed, moved) = place_at_blend_middles(&[0, 112, 150], &speeds);
        assert_eq!((placed, moved), (vec![0, 130], 2));
    }

    #[test]
    fn a_boundary_in_a_hold_stays() {
        // The fastest frame in reach is the blend's, but the boundary is not in it.
        let speeds = blends(300, &[(100.0, 40.0)]);
        let (placed, moved) = place_at_blend_middles(&[0, 170, 260], &speeds);
        assert_eq!((placed, moved), (vec![0, 170, 260], 0));
    }

    #[test]
    fn a_cut_stays_on_its_first_new_frame() {
        // A jump between frames 99 and 100: central differences are fast at 99 and 100.
        let speeds = blends(200, &[(99.5, 0.5)]);
        assert!(speeds[99] > 0.0 && speeds[100] > 0.0 && speeds[98] == 0.0);
        let (placed, _) = place_at_blend_middles(&[0, 100], &speeds);
        assert_eq!(placed, vec![0, 100]);
    }

    #[test]
    fn an_oscillation_is_no_blend() {
        // A wave from frame 100 on: |sin|-like speed whose dips last a frame or two.
        let speeds: Vec<f64> = (0..300)
            .map(|t| {
                if t < 100 {
                    0.0
                } else {
                    (t as f64 * 0.8).sin().abs() + 0.1
                }
            })
            .collect();
        let (placed, moved) = place_at_blend_middles(&[0, 150, 220], &speeds);
        assert_eq!((placed, moved), (vec![0, 150, 220], 0));
    }

    #[test]
    fn still_frames_only_move_nothing() {
        let speeds = vec![0.0; 50];
        assert_eq!(
            place_at_blend_middles(&[0, 20, 35], &speeds),
            (vec![0, 20, 35], 0)
        );
        assert_eq!(place_at_blend_middles(&[], &speeds), (vec![], 0));
    }
}
