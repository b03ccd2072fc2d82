//! The JSON document of a segmentation, as `deformseg segment --json` prints it.
//!
//! Frame indices are 0-based and `end` is inclusive; `boundaries` lists the first frame of
//! every segment, so it starts with 0.

use serde::Serialize;

use crate::params::ValidParams;
use crate::pipeline::{Analysis, Reference};
use crate::sequence::FrameSource;
use crate::strain::StrainMeasure;

/// The whole document.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Summary {
    /// M.
    pub frames: usize,
    /// N.
    pub triangles: usize,
    /// Triangles with (near) zero reference area.
    pub degenerate_triangles: usize,
    /// What the method ran with.
    pub parameters: SummaryParameters,
    /// The segments in time order.
    pub segments: Vec<SummarySegment>,
    /// First frame of every segment.
    pub boundaries: Vec<usize>,
}

/// The parameters, given and derived.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SummaryParameters {
    /// θ1.
    pub theta1: f64,
    /// θ2.
    pub theta2: f64,
    /// The reference: a frame index, or the rest mesh's file.
    pub reference: ReferenceLabel,
    /// The strain scalar.
    pub strain: StrainMeasure,
    /// δ of eq. (1) as used.
    pub sigma: f64,
    /// ρ = θ1 · max D_s.
    pub rho: f64,
    /// max D_s.
    pub max_dissimilarity: f64,
}

/// A reference as JSON: a number for a frame, a string for a file.
#[derive(Debug, Clone, Serialize, PartialEq)]
#[serde(untagged)]
pub enum ReferenceLabel {
    /// A frame of the sequence.
    Frame(usize),
    /// A separate rest mesh.
    File(String),
}

/// One segment.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SummarySegment {
    /// First frame.
    pub start: usize,
    /// Last frame, inclusive.
    pub end: usize,
    /// Number of frames.
    pub frames: usize,
    /// The first frame's file, when frames come from files.
    pub first_file: Option<String>,
}

impl Summary {
    /// Builds the document from an analysis of `source`.
    pub fn new(
        analysis: &Analysis,
        source: &dyn FrameSource,
        reference: &Reference,
        params: &ValidParams,
    ) -> Self {
        let reference = match reference {
            Reference::Frame(index) => ReferenceLabel::Frame(*index),
            Reference::Mesh { name, .. } => ReferenceLabel::File(name.clone()),
        };
        Self {
            frames: analysis.frames(),
            triangles: analysis.triangles(),
            degenerate_triangles: analysis.degenerate_triangles,
            parameters: SummaryParameters {
                theta1: params.theta1(),
                theta2: params.theta2(),
                reference,
                strain: params.strain(),
                sigma: analysis.sigma,
                rho: analysis.rho,
                max_dissimilarity: analysis.max_dissimilarity,
            },
            segments: analysis
                .segments
                .iter()
                .map(|s| SummarySegment {
                    start: s.start,
                    end: s.end,
                    frames: s.len(),
                    first_file: source.frame_name(s.start),
                })
                .collect(),
            boundaries: analysis.boundaries(),
        }
    }

    /// The document as pretty-printed JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary always serialises")
    }
}
