//! How fast each frame's mesh moves: s_t = ‖x_{t+1} − x_{t−1}‖ over all vertices (Frobenius,
//! in the mesh's units per two frames), after the rigid motion that best maps x_{t+1} onto
//! x_{t−1} ([`super::rigid_alignment`]) is taken away, so that a mesh carried or turned as a
//! whole does not count. At the first and last frame the difference is taken with the one
//! neighbour there is.
//!
//! A blend from one held pose to another is a burst of speed between two stretches of
//! near-stillness, symmetric about the blend's middle when the blend weight eases in and out
//! as it does in animation tools; the automatic method places boundaries there
//! ([`crate::segmenter::kernel::blend_placement`]).

use std::borrow::Cow;

use rayon::prelude::*;

use super::rigid_alignment::align;
use super::vector3::{dot, sub};
use crate::error::Result;
use crate::progress::{Progress, Stage};
use crate::sequence::FrameSource;

/// Frames per task: each task reads its frames and one more either side, once.
const FRAMES_PER_TASK: usize = 64;

/// s_t for every frame of `source` (M values, the mesh's units), each frame read about once,
/// reporting [`Stage::FrameSpeeds`] to `progress`. A sequence of one frame has speed 0.
///
/// ```
/// use deformseg::descriptor::frame_speed::frame_speeds;
/// use deformseg::mesh::Topology;
/// use deformseg::progress::Silent;
/// use deformseg::sequence::Sequence;
/// // A triangle that stands still, then stretches by 0.1 a frame along x, then stands.
/// let stretch = [0.0, 0.0, 0.0, 0.1, 0.2, 0.3, 0.3, 0.3];
/// let frames = stretch.iter().map(|&s| vec![[0.0, 0.0, 0.0], [1.0 + s, 0.0, 0.0], [0.0, 1.0, 0.0]]);
/// let topology = Topology { vertex_count: 3, triangles: vec![[0, 1, 2]] };
/// let sequence = Sequence::new(topology, frames.collect())?;
/// let speeds = frame_speeds(&sequence, &Silent)?;
/// assert_eq!(speeds.len(), 8);
/// assert!(speeds[1] < 1e-12 && speeds[7] < 1e-12);  // still
/// assert!(speeds[3] > 0.1 && speeds[4] > 0.1);       // stretching
/// # Ok::<(), deformseg::Error>(())
/// ```
pub fn frame_speeds(source: &dyn FrameSource, progress: &dyn Progress) -> Result<Vec<f64>> {
    let frames = source.frame_count();
    progress.start(Stage::FrameSpeeds, frames as u64);
    let tasks: Vec<usize> = (0..frames).step_by(FRAMES_PER_TASK).collect();
    let speeds: Vec<Vec<f64>> = tasks
        .par_iter()
        .map(|&first| {
            let last = (first + FRAMES_PER_TASK).min(frames);
            let speeds = speeds_of(source, first..last)?;
            progress.advance((last - first) as u64);
            Ok(speeds)
        })
        .collect::<Result<_>>()?;
    Ok(speeds.concat())
}

/// s_t for t in `range`, reading frames range.start − 1 to range.end (those that exist) once
/// each, in order.
fn speeds_of(source: &dyn FrameSource, range: std::ops::Range<usize>) -> Result<Vec<f64>> {
    let frames = source.frame_count();
    let last_frame = frames - 1;
    let mut window: Vec<Cow<'_, [[f64; 3]]>> = Vec::with_capacity(3);
    let mut first_held = range.start.saturating_sub(1);
    let mut speeds = Vec::with_capacity(range.len());
    for t in range {
        let (before, after) = (t.saturating_sub(1), (t + 1).min(last_frame));
        while first_held < before {
            window.remove(0);
            first_held += 1;
        }
        while first_held + window.len() <= after {
            window.push(source.frame(first_held + window.len())?);
        }
        let (earlier, later) = (&window[before - first_held], &window[after - first_held]);
        speeds.push(if before == after {
            0.0
        } else {
            distance_after_alignment(later, earlier)
        });
    }
    Ok(speeds)
}

/// ‖align(later, earlier) − earlier‖ over all vertices.
fn distance_after_alignment(later: &[[f64; 3]], earlier: &[[f64; 3]]) -> f64 {
    align(later, earlier)
        .iter()
        .zip(earlier)
        .map(|(&p, &q)| {
            let d = sub(p, q);
            dot(d, d)
        })
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Silent;
    use crate::sequence::Sequence;
    use crate::synth::{SynthConfig, creature};

    /// The same frames moved rigidly as a whole, a different motion every frame.
    fn carried(sequence: &Sequence) -> Sequence {
        let frames = (0..sequence.frame_count())
            .map(|f| {
                let (s, c) = (0.07 * f as f64).sin_cos();
                sequence
                    .frame(f)
                    .unwrap()
                    .iter()
                    .map(|p| {
                        [
                            c * p[0] - s * p[2] + 0.5 * f as f64,
                            p[1] - 0.2,
                            s * p[0] + c * p[2],
                        ]
                    })
                    .collect()
            })
            .collect();
        Sequence::new(sequence.topology().clone(), frames).unwrap()
    }

    #[test]
    fn a_rigid_motion_of_every_frame_leaves_the_speeds_as_they_were() {
        let original = creature(&SynthConfig {
            frames: Some(150),
            sides: 6,
            rings_per_bone: 2,
            ..SynthConfig::default()
        })
        .sequence;
        let (a, b) = (
            frame_speeds(&original, &Silent).unwrap(),
            frame_speeds(&carried(&original), &Silent).unwrap(),
        );
        let top = a.iter().cloned().fold(0.0, f64::max);
        assert!(top > 0.0);
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-9 * top, "{x} vs {y}");
        }
    }

    #[test]
    fn tasks_read_their_neighbours_as_one_pass_over_the_frames_would() {
        // 200 frames: tasks of 64 meet at 64, 128 and 192, where each reads one frame of
        // the task before it; the speeds are those of the definition, frame by frame.
        let sequence = creature(&SynthConfig {
            frames: Some(200),
            sides: 5,
            rings_per_bone: 2,
            ..SynthConfig::default()
        })
        .sequence;
        let speeds = frame_speeds(&sequence, &Silent).unwrap();
        let last = sequence.frame_count() - 1;
        for (t, &speed) in speeds.iter().enumerate() {
            let (before, after) = (t.saturating_sub(1), (t + 1).min(last));
            let expected = distance_after_alignment(
                &sequence.frame(after).unwrap(),
                &sequence.frame(before).unwrap(),
            );
            assert_eq!(speed.to_bits(), expected.to_bits(), "frame {t}");
        }
    }

    #[test]
    fn a_single_frame_has_speed_zero() {
        let two = creature(&SynthConfig::default()).sequence;
        let one = Sequence::new(
            two.topology().clone(),
            vec![two.frame(5).unwrap().into_owned()],
        )
        .unwrap();
        assert_eq!(frame_speeds(&one, &Silent).unwrap(), vec![0.0]);
    }
}
