//! The whole method, from frames to segments: strain (§3.1), eq. (1), eq. (2), eq. (3),
//! the threshold ρ, Algorithm 1 and the merging of short segments (§3.2).

use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::dissimilarity::frame_dissimilarity;
use crate::error::{Error, Result};
use crate::matrix::SquareMatrix;
use crate::merge::merge_short_segments;
use crate::mesh::Positions;
use crate::normalise::{gaussian_normalise, population_std};
use crate::params::ValidParams;
use crate::segment::{Segment, temporal_segmentation};
use crate::sequence::FrameSource;
use crate::strain::{ReferenceShape, StrainMatrix, frame_strains};
use crate::within_segment::within_segment_dissimilarity;

/// The frame that strains are measured against.
#[derive(Debug, Clone, PartialEq)]
pub enum Reference {
    /// Frame N of the sequence (0-based); the paper uses the first.
    Frame(usize),
    /// A separate rest mesh with the sequence's connectivity: V × 3 positions.
    Mesh {
        /// How to name it in output (its file).
        name: String,
        /// Its positions.
        positions: Positions,
    },
}

impl Default for Reference {
    fn default() -> Self {
        Reference::Frame(0)
    }
}

/// How long each stage took.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    /// Reading the frames and computing their strains (one parallel pass).
    pub strain: Duration,
    /// Eq. (1).
    pub normalise: Duration,
    /// Eq. (2).
    pub frame_dissimilarity: Duration,
    /// Eq. (3).
    pub within_segment: Duration,
    /// Algorithm 1 and the merge of short segments.
    pub segmentation: Duration,
}

/// Everything the method computed for one sequence.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// Triangles whose reference area is (near) zero: strain 0 in every frame.
    pub degenerate_triangles: usize,
    /// Raw strains s: M frames × N triangles.
    pub strains: StrainMatrix,
    /// δ of eq. (1): given, or the population standard deviation of all M × N strains.
    pub sigma: f64,
    /// D_f, eq. (2): M × M.
    pub frame_dissimilarity: SquareMatrix,
    /// D_s, eq. (3): M × M.
    pub within_segment: SquareMatrix,
    /// max D_s (= max D_f).
    pub max_dissimilarity: f64,
    /// ρ = θ1 · max D_s.
    pub rho: f64,
    /// Algorithm 1's segments, before short ones are merged.
    pub unmerged: Vec<Segment>,
    /// The final segments, in time order, covering every frame once.
    pub segments: Vec<Segment>,
    /// Time per stage.
    pub timings: Timings,
}

impl Analysis {
    /// M, the number of frames.
    pub fn frames(&self) -> usize {
        self.strains.frames()
    }

    /// N, the number of triangles.
    pub fn triangles(&self) -> usize {
        self.strains.triangles()
    }

    /// The first frame of every segment, starting with 0.
    pub fn boundaries(&self) -> Vec<usize> {
        crate::segment::boundaries(&self.segments)
    }
}

/// Runs the method on `source`.
///
/// ```
/// use deformseg::{params::Params, pipeline::{analyse, Reference}, synth};
/// let creature = synth::creature(&synth::SynthConfig::default());
/// let params = Params::default().validate()?;
/// let analysis = analyse(&creature.sequence, &Reference::default(), &params)?;
/// assert_eq!(analysis.boundaries()[0], 0);
/// # Ok::<(), deformseg::Error>(())
/// ```
pub fn analyse(
    source: &dyn FrameSource,
    reference: &Reference,
    params: &ValidParams,
) -> Result<Analysis> {
    let frames = source.frame_count();
    if frames == 0 {
        return Err(Error::NoFrames {
            path: "<input>".into(),
            hint: "the sequence is empty",
        });
    }
    let clock = Instant::now();
    let shape = reference_shape(source, reference)?;
    let strains = sequence_strains(source, &shape, params)?;
    let strain_time = clock.elapsed();

    let clock = Instant::now();
    let sigma = params
        .sigma()
        .unwrap_or_else(|| population_std(strains.as_slice()));
    let mut normalised = strains.clone();
    gaussian_normalise(normalised.as_mut_slice(), sigma);
    let normalise_time = clock.elapsed();

    let clock = Instant::now();
    let frame = frame_dissimilarity(&normalised);
    drop(normalised);
    let frame_time = clock.elapsed();

    let clock = Instant::now();
    let within = within_segment_dissimilarity(&frame);
    let within_time = clock.elapsed();

    let clock = Instant::now();
    let max_dissimilarity = within.max();
    let rho = params.theta1() * max_dissimilarity;
    let unmerged = temporal_segmentation(&within, rho);
    let segments = merge_short_segments(unmerged.clone(), &within, params.theta2() * frames as f64);
    let segmentation_time = clock.elapsed();

    Ok(Analysis {
        degenerate_triangles: shape.degenerate_count(),
        strains,
        sigma,
        frame_dissimilarity: frame,
        within_segment: within,
        max_dissimilarity,
        rho,
        unmerged,
        segments,
        timings: Timings {
            strain: strain_time,
            normalise: normalise_time,
            frame_dissimilarity: frame_time,
            within_segment: within_time,
            segmentation: segmentation_time,
        },
    })
}

fn reference_shape(source: &dyn FrameSource, reference: &Reference) -> Result<ReferenceShape> {
    let topology = source.topology();
    if topology.triangles.is_empty() {
        return Err(Error::NoTriangles {
            name: source.frame_name(0).unwrap_or_else(|| "<input>".to_owned()),
        });
    }
    match reference {
        Reference::Frame(index) => {
            if *index >= source.frame_count() {
                return Err(Error::ReferenceOutOfRange {
                    index: *index,
                    frames: source.frame_count(),
                });
            }
            let positions = source.frame(*index).map_err(|e| e.in_frame(*index))?;
            Ok(ReferenceShape::new(&positions, topology))
        }
        Reference::Mesh { name, positions } => {
            if positions.len() != topology.vertex_count {
                return Err(Error::VertexCountMismatch {
                    path: name.into(),
                    first: source.frame_name(0).unwrap_or_default().into(),
                    expected: topology.vertex_count,
                    found: positions.len(),
                });
            }
            Ok(ReferenceShape::new(positions, topology))
        }
    }
}

/// Every frame's strains, frames read and measured in parallel; the error reported is the
/// one of the earliest failing frame, whatever the thread count.
fn sequence_strains(
    source: &dyn FrameSource,
    shape: &ReferenceShape,
    params: &ValidParams,
) -> Result<StrainMatrix> {
    let (frames, triangles) = (source.frame_count(), shape.triangle_count());
    let topology = source.topology();
    let mut values = vec![0.0; frames * triangles];
    let outcomes: Vec<Result<()>> = values
        .par_chunks_mut(triangles)
        .enumerate()
        .map(|(index, row)| {
            let positions = source.frame(index).map_err(|e| e.in_frame(index))?;
            frame_strains(shape, &positions, topology, params.strain(), index, row)
        })
        .collect();
    outcomes.into_iter().collect::<Result<()>>()?;
    Ok(StrainMatrix::from_frame_major(frames, triangles, values))
}
