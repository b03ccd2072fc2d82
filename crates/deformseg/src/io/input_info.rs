//! What `deformseg info` tells about an input: its format, counts, degenerate triangles,
//! timing, bounding box over all frames and clips.

use rayon::prelude::*;
use serde::Serialize;

use crate::descriptor::strain::ReferenceShape;
use crate::error::Result;
use crate::io::gltf::Clip;
use crate::io::input::{Format, Input};
use crate::mesh::JoinedMesh;

/// A description of an input.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InputInfo {
    /// The format read.
    pub format: Format,
    /// M.
    pub frames: usize,
    /// V.
    pub vertices: usize,
    /// N (0 for a point cache or array read without a topology).
    pub triangles: usize,
    /// Triangles of (near) zero area in the first frame.
    pub degenerate_triangles: usize,
    /// Frames per second, where the format records it.
    pub frame_rate: Option<f64>,
    /// (M − 1) / frame rate, in seconds, where the frame rate is known.
    pub duration: Option<f64>,
    /// The smallest and largest x, y, z over every vertex of every frame.
    pub bounding_box: [[f64; 3]; 2],
    /// Known clips (a glTF document's animations).
    pub clips: Vec<Clip>,
    /// The meshes joined, for a format that holds several (an Alembic archive's); empty for
    /// the formats of one mesh.
    pub meshes: Vec<JoinedMesh>,
    /// How the input was read, where the user should know.
    pub notices: Vec<String>,
}

/// Reads every frame of `input` (in parallel) to describe it.
pub fn describe(input: &Input) -> Result<InputInfo> {
    let source = input.source();
    let frames = source.frame_count();
    let empty = [[f64::INFINITY; 3], [f64::NEG_INFINITY; 3]];
    let boxes: Vec<[[f64; 3]; 2]> = (0..frames)
        .into_par_iter()
        .map(|index| {
            let frame = source.frame(index).map_err(|e| e.in_frame(index))?;
            Ok(frame.iter().fold(empty, |[low, high], p| {
                [
                    std::array::from_fn(|a| low[a].min(p[a])),
                    std::array::from_fn(|a| high[a].max(p[a])),
                ]
            }))
        })
        .collect::<Result<_>>()?;
    let bounding_box = boxes.iter().fold(empty, |[low, high], [l, h]| {
        [
            std::array::from_fn(|a| low[a].min(l[a])),
            std::array::from_fn(|a| high[a].max(h[a])),
        ]
    });
    let topology = source.topology();
    let degenerate_triangles = match frames {
        0 => 0,
        _ => ReferenceShape::new(&source.frame(0)?, topology).degenerate_count(),
    };
    Ok(InputInfo {
        format: input.format,
        frames,
        vertices: topology.vertex_count,
        triangles: topology.triangle_count(),
        degenerate_triangles,
        frame_rate: input.frame_rate,
        duration: input
            .frame_rate
            .map(|rate| frames.saturating_sub(1) as f64 / rate),
        bounding_box,
        clips: input.clips.clone(),
        meshes: input.meshes.clone(),
        notices: input.notices.clone(),
    })
}
