//! Where frames come from: the [`FrameSource`] interface that every reader implements,
//! [`Sequence`], a deforming mesh held in memory, and [`ArrayFrames`], one borrowed from a
//! flat M × V × 3 buffer (a numpy array, say) without a copy.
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
        check_triangles(&topology)?;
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

/// Coordinates of M frames × V vertices × 3, frame-major, in one flat buffer.
#[derive(Debug, Clone, Copy)]
pub enum FlatCoordinates<'a> {
    /// `f64` coordinates, handed out without a copy.
    Double(&'a [f64]),
    /// `f32` coordinates, widened to `f64` frame by frame.
    Single(&'a [f32]),
}

impl FlatCoordinates<'_> {
    fn len(&self) -> usize {
        match self {
            FlatCoordinates::Double(values) => values.len(),
            FlatCoordinates::Single(values) => values.len(),
        }
    }

    fn is_finite(&self, at: usize) -> bool {
        match self {
            FlatCoordinates::Double(values) => values[at].is_finite(),
            FlatCoordinates::Single(values) => values[at].is_finite(),
        }
    }
}

/// A deforming mesh borrowed from a flat buffer of M × V × 3 coordinates (frame-major, as a
/// C-contiguous numpy array of shape (M, V, 3)): `f64` frames are read in place.
#[derive(Debug, Clone)]
pub struct ArrayFrames<'a> {
    topology: Topology,
    coordinates: FlatCoordinates<'a>,
    frames: usize,
}

impl<'a> ArrayFrames<'a> {
    /// Checks, as [`Sequence::new`] does, that the buffer holds M × `topology.vertex_count` × 3
    /// finite values and that every triangle index is in range; `frames` is M.
    ///
    /// ```
    /// use deformseg::mesh::Topology;
    /// use deformseg::sequence::{ArrayFrames, FlatCoordinates, FrameSource};
    /// let topology = Topology { vertex_count: 3, triangles: vec![[0, 1, 2]] };
    /// let values = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0].repeat(2);
    /// let frames = ArrayFrames::new(topology, FlatCoordinates::Double(&values), 2)?;
    /// assert_eq!(frames.frame(1)?[1], [1.0, 0.0, 0.0]);
    /// # Ok::<(), deformseg::Error>(())
    /// ```
    pub fn new(
        topology: Topology,
        coordinates: FlatCoordinates<'a>,
        frames: usize,
    ) -> Result<Self> {
        let vertices = topology.vertex_count;
        check_triangles(&topology)?;
        if coordinates.len() != frames * vertices * 3 {
            return Err(Error::InvalidSequence {
                message: format!(
                    "{} coordinates are not {frames} frames × {vertices} vertices × 3",
                    coordinates.len()
                ),
            });
        }
        if let Some(at) = (0..coordinates.len()).find(|&at| !coordinates.is_finite(at)) {
            let per_frame = (vertices * 3).max(1);
            return Err(Error::NonFiniteCoordinate {
                path: "<array>".into(),
                line: 0,
                frame: at / per_frame,
                vertex: at % per_frame / 3,
            });
        }
        Ok(Self {
            topology,
            coordinates,
            frames,
        })
    }
}

impl FrameSource for ArrayFrames<'_> {
    fn frame_count(&self) -> usize {
        self.frames
    }

    fn topology(&self) -> &Topology {
        &self.topology
    }

    fn frame(&self, index: usize) -> Result<Cow<'_, [[f64; 3]]>> {
        let width = self.topology.vertex_count * 3;
        let range = index * width..(index + 1) * width;
        Ok(match self.coordinates {
            // [f64; 3] is three f64 in a row, so V × 3 values are V points in place.
            FlatCoordinates::Double(values) => Cow::Borrowed(bytemuck::cast_slice(&values[range])),
            FlatCoordinates::Single(values) => Cow::Owned(
                values[range]
                    .chunks_exact(3)
                    .map(|p| [p[0], p[1], p[2]].map(f64::from))
                    .collect(),
            ),
        })
    }
}

/// Fails unless every triangle index is below the vertex count.
fn check_triangles(topology: &Topology) -> Result<()> {
    let vertices = topology.vertex_count;
    match topology
        .triangles
        .iter()
        .enumerate()
        .find(|(_, tri)| tri.iter().any(|&i| i as usize >= vertices))
    {
        Some((t, _)) => Err(Error::InvalidSequence {
            message: format!("triangle {t} has a vertex index ≥ the vertex count {vertices}"),
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;
    use crate::pipeline::{Reference, analyse};
    use crate::synth::{SynthConfig, creature};

    #[test]
    fn borrowed_arrays_segment_as_the_sequence_they_hold() {
        let synthetic = creature(&SynthConfig {
            frames: Some(120),
            ..SynthConfig::default()
        });
        let sequence = &synthetic.sequence;
        let flat: Vec<f64> = sequence
            .frames()
            .iter()
            .flatten()
            .flatten()
            .copied()
            .collect();
        let single: Vec<f32> = flat.iter().map(|&v| v as f32).collect();
        let topology = sequence.topology().clone();
        let frames = sequence.frame_count();
        let params = Params::default().validate().unwrap();
        let expected = analyse(sequence, &Reference::Frame(0), &params).unwrap();
        let double =
            ArrayFrames::new(topology.clone(), FlatCoordinates::Double(&flat), frames).unwrap();
        let found = analyse(&double, &Reference::Frame(0), &params).unwrap();
        assert_eq!(found.boundaries(), expected.boundaries());
        assert_eq!(found.rho, expected.rho);
        let single =
            ArrayFrames::new(topology.clone(), FlatCoordinates::Single(&single), frames).unwrap();
        assert_eq!(single.frame(3).unwrap().len(), topology.vertex_count);
        assert!(matches!(
            ArrayFrames::new(
                topology.clone(),
                FlatCoordinates::Double(&flat[1..]),
                frames
            ),
            Err(Error::InvalidSequence { .. })
        ));
        let mut broken = flat.clone();
        broken[topology.vertex_count * 3 * 2 + 4] = f64::NAN;
        match ArrayFrames::new(topology, FlatCoordinates::Double(&broken), frames) {
            Err(Error::NonFiniteCoordinate { frame, vertex, .. }) => {
                assert_eq!((frame, vertex), (2, 1));
            }
            other => panic!("{other:?}"),
        }
    }
}
