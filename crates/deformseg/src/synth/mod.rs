//! Deforming meshes generated with their truth, for tests and for the labelled corpus:
//!
//! - [`creature()`]: tube creatures skinned to bone chains, performing scripted actions (a leg
//!   bends and holds, the tail wags), with transitions, speed changes, noise and any frame
//!   rate; its items are re-exported here (`synth::creature`, `synth::SynthConfig`, …);
//! - [`face`]: a face-like sheet whose blend-shape expressions ramp up and down without
//!   holds;
//! - [`crossfade`]: a glTF character's clips joined as game engines join them, each
//!   crossfading into the next;
//! - [`deformation_transfer`]: the motion of one mesh carried onto another shape of the
//!   same connectivity (Sumner & Popović 2004);
//! - [`noise`]: vertex noise independent of the order frames are posed in;
//! - [`rigid_motion`]: a mesh that only moves rigidly, whose truth is one segment.

pub mod creature;
pub mod crossfade;
pub mod deformation_transfer;
pub mod face;
pub mod noise;
pub mod rigid_motion;

pub use creature::*;

/// 3t² − 2t³ on t clamped to [0, 1]: the ease of a creature's transitions and of a face's
/// ramps.
pub(crate) fn smoothstep(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}
