//! Whether a mesh moves as rigid parts: the share of its triangles that ever strain.
//!
//! A character skinned to one bone per part (a robot, a machine, a rigid-body simulation)
//! strains only along the seams between its parts, if anywhere: of RobotExpressive's
//! triangles 6 % ever strain by more than 0.1 %, against at least 67 % for every creature,
//! face and the Fox of the development corpus. Strain then sees a few seams and nothing of
//! the motion, and the automatic method segments such a mesh on the rotation descriptor
//! instead ([`crate::segmenter::auto`]).

use crate::descriptor::strain::StrainMatrix;

/// The least strain that is deformation (0.1 %); below it a triangle counts as rigid. Far
/// above what rounding gives a rigid motion (1e-16 in `f64`, 1e-7 in `f32`).
pub const DEFORMING_STRAIN: f32 = 1e-3;

/// Below this share of triangles that ever strain by [`DEFORMING_STRAIN`] or more, a mesh
/// moves as rigid parts. Chosen on the development split of the corpus, where it lies in the
/// gap between RobotExpressive (0.06) and everything else (0.67 and above).
pub const RIGID_PARTS_SHARE: f64 = 0.25;

/// The share of the N triangles whose strain (M frames × N, raw, before eq. 1) exceeds
/// [`DEFORMING_STRAIN`] in some frame; 1 for a mesh without triangles.
///
/// ```
/// use deformseg::descriptor::rigid_parts::{deforming_share, moves_as_rigid_parts};
/// use deformseg::descriptor::strain::StrainMatrix;
/// // Four triangles over two frames; only the last one ever strains.
/// let strains = StrainMatrix::from_frame_major(2, 4, vec![0.0, 0.0, 0.0, 0.0, 0.0, 1e-9, 0.0, 0.2]);
/// assert_eq!(deforming_share(&strains), 0.25);
/// assert!(!moves_as_rigid_parts(&strains));
/// ```
pub fn deforming_share(strains: &StrainMatrix) -> f64 {
    let triangles = strains.triangles();
    if triangles == 0 {
        return 1.0;
    }
    let mut deforming = vec![false; triangles];
    for frame in 0..strains.frames() {
        for (flag, value) in deforming.iter_mut().zip(strains.frame(frame)) {
            *flag |= value.abs() > DEFORMING_STRAIN;
        }
    }
    deforming.iter().filter(|&&d| d).count() as f64 / triangles as f64
}

/// Whether fewer than [`RIGID_PARTS_SHARE`] of the triangles ever strain.
pub fn moves_as_rigid_parts(strains: &StrainMatrix) -> bool {
    deforming_share(strains) < RIGID_PARTS_SHARE
}
