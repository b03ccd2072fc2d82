//! Where frames come from: the [`FrameSource`] interface that every reader implements, and
//! [`Sequence`], a deforming mesh held in memory.
//!
//! A source hands out one frame at a time, by index and from any thread, so the pipeline can
//! compute strains in parallel while holding only the frames being worked on.

use std::borrow::Cow;

use crate::error::{Error, Result};
use crate::mesh::{Positions, Topology};

/// A deforming mesh: M frames sharing one [`Topology`], readable in any order from any thread.
pub trait FrameSource: Sync {
    /// M, the number of frames.
    fn frame_count(&self) -> usize;

    /// The connectivity every frame shares.
    fn topology(&self) -> &Topology;

    /// Frame `index` (0-based): V × 3 positions. A reader checks here that the frame is
    /// well-formed and has the shared connectivity.
    fn frame(&self, index: usize) -> Result<Cow<'_, [[f64; 3]]>>;

    /// Where frame `index` came from (its file), if it came from one.
    fn frame_name(&self, _index: usize) -> Option<String> {
        None
    }
}

/// A deforming mesh in memory: M frames × V vertices × 3, frame-major.
#[derive(Debug, Clone, PartialEq)]
pub struct Sequence {
    topology: Topology,
    frames: Vec<Positions>,
}

impl Sequence {
    /// Checks that every frame has `topology.vertex_count` finite positions and that every
    /// triangle index is in range.
    pub fn new(topology: Topology, frames: Vec<Positions>) -> Result<Self> {
        let vertices = topology.vertex_count;
        if let Some((t, _)) = topology
            .triangles
            .iter()
            .enumerate()
            .find(|(_, tri)| tri.iter().any(|&i| i as usize >= vertices))
        {
            return Err(Error::InvalidSequence {
                message: format!("triangle {t} has a vertex index ≥ the vertex count {vertices}"),
            });
        }
        for (index, frame) in frames.iter().enumerate() {
            if frame.len() != vertices {
                return Err(Error::InvalidSequence {
                    message: format!(
                        "frame {index} has {} vertices, the topology {vertices}",
                        frame.len()
                    ),
                });
            }
            if let Some(vertex) = frame.iter().position(|p| p.iter().any(|c| !c.is_finite())) {
                return Err(Error::NonFiniteCoordinate {
                    path: "<memory>".into(),
                    line: 0,
                    frame: index,
                    vertex,
                });
            }
        }
        Ok(Self { topology, frames })
    }

    /// The frames, M × V × 3.
    pub fn frames(&self) -> &[Positions] {
        &self.frames
    }
}

impl FrameSource for Sequence {
    fn frame_count(&self) -> usize {
        self.frames.len()
    }

    fn topology(&self) -> &Topology {
        &self.topology
    }

    fn frame(&self, index: usize) -> Result<Cow<'_, [[f64; 3]]>> {
        Ok(Cow::Borrowed(&self.frames[index]))
    }
}
