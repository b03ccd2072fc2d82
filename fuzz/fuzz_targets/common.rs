//! What every target does with a source that parsed: read a bounded number of its frames,
//! which must either decode or fail with an error, never panic.

use deformseg::sequence::FrameSource;

/// Frames read per input: enough to reach every code path, few enough to stay fast.
const FRAMES: usize = 16;

pub fn read_frames(source: &dyn FrameSource) {
    let frames = source.frame_count();
    for index in (0..frames).take(FRAMES).chain(frames.checked_sub(1)) {
        if let Ok(frame) = source.frame(index) {
            assert_eq!(frame.len(), source.topology().vertex_count);
            assert!(frame.iter().flatten().all(|c| c.is_finite()));
        }
    }
    let vertices = source.topology().vertex_count;
    assert!(
        source
            .topology()
            .triangles
            .iter()
            .flatten()
            .all(|&i| (i as usize) < vertices)
    );
}
