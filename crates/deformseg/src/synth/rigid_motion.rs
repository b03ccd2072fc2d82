//! A mesh that only moves rigidly: no deformation and no turning part, whose truth is one
//! segment whatever it is compared by. What every method must not cut into pieces of
//! rounding.

use crate::mesh::Topology;
use crate::sequence::Sequence;

/// `pose` (V × 3, with `topology`'s vertices) turned about the y axis by 0.04 rad a frame
/// and lifted by 0.01 a frame, for `frames` frames: one segment.
///
/// ```
/// use deformseg::sequence::FrameSource;
/// use deformseg::synth::{self, rigid_motion};
/// let creature = synth::creature(&synth::SynthConfig::default()).sequence;
/// let turning = rigid_motion::turning(&creature.frames()[0], creature.topology(), 30);
/// assert_eq!(turning.frame_count(), 30);
/// ```
pub fn turning(pose: &[[f64; 3]], topology: &Topology, frames: usize) -> Sequence {
    let posed = (0..frames)
        .map(|frame| {
            let turn = 0.04 * frame as f64;
            let (sin, cos) = turn.sin_cos();
            let lift = 0.01 * frame as f64;
            pose.iter()
                .map(|&[x, y, z]| [cos * x - sin * z, y + lift, sin * x + cos * z])
                .collect()
        })
        .collect();
    Sequence::new(topology.clone(), posed).expect("the pose has the topology's vertices")
}
