//! The JSON document of a segmentation, as `deformseg segment --json` prints it.
//!
//! Frame indices are 0-based and `end` is inclusive; `boundaries` lists the first frame of
//! every segment, so it starts with 0.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::descriptor::Descriptor;
use crate::descriptor::strain::StrainMeasure;
use crate::io::gltf::Clip;
use crate::params::ValidParams;
use crate::pipeline::{Analysis, Reference};
use crate::segmenter::auto::AutoRun;
use crate::segmenter::baseline::Method;
use crate::segmenter::kernel::embedding::Embedding;
use crate::segmenter::kernel::gram::KernelKind;
use crate::segmenter::kernel::steps::Step;
use crate::sequence::FrameSource;

/// The whole document.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Summary {
    /// M.
    pub frames: usize,
    /// N.
    pub triangles: usize,
    /// Triangles with (near) zero reference area.
    pub degenerate_triangles: usize,
    /// The method that segmented.
    pub method: Method,
    /// What the paper's method ran with (absent for the baselines).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parameters: Option<SummaryParameters>,
    /// The segments in time order.
    pub segments: Vec<SummarySegment>,
    /// First frame of every segment.
    pub boundaries: Vec<usize>,
    /// The automatic method's strength of each boundary, in the order of `boundaries`: the
    /// cost its removal would add (null for frame 0, which is no change). Keep the N
    /// strongest to get N + 1 segments. Absent for the other methods.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub strengths: Vec<Option<f64>>,
    /// What the automatic method ran with and chose (absent for the others).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub auto: Option<AutoParameters>,
    /// The input's known clips (a glTF document's animations), when it has them.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub clips: Vec<Clip>,
    /// What the user should know about the result (for example, that nothing deformed);
    /// absent when there is nothing to say.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notices: Vec<String>,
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
    /// What was measured per triangle: `strain` (the paper's), `rotation` or
    /// `strain+rotation`.
    pub descriptor: Descriptor,
    /// The strain scalar.
    pub strain: StrainMeasure,
    /// δ of eq. (1) as used, for the descriptor's first kind.
    pub sigma: f64,
    /// δ of eq. (1) of every kind of the descriptor, by kind (`strain`, `rotation`).
    pub sigma_per_kind: BTreeMap<&'static str, f64>,
    /// ρ = θ1 · max D_s.
    pub rho: f64,
    /// max D_s.
    pub max_dissimilarity: f64,
}

/// The automatic method's settings and choices.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct AutoParameters {
    /// The reference: a frame index, or the rest mesh's file.
    pub reference: ReferenceLabel,
    /// What was measured per triangle for these boundaries: the descriptor asked for, or
    /// `rotation` for a mesh of rigid parts asked for strain by default (a notice says so),
    /// or `strain+rotation` for another sequence asked for strain by default whose second
    /// pass ran on both kinds (`strain` when strain alone's boundaries were the stronger).
    pub descriptor: Descriptor,
    /// The strain scalar.
    pub strain: StrainMeasure,
    /// δ of eq. (1) of every kind of the descriptor, by kind.
    pub sigma_per_kind: BTreeMap<&'static str, f64>,
    /// What the kernel compared for the boundaries given: `descriptors` (the frame vectors)
    /// or `directions`.
    pub embedding: Embedding,
    /// Whether the boundaries found first, with the parameters' own embedding (directions by
    /// default), pass through rest, the moments between two deformations.
    pub through_rest: bool,
    /// The embedding a sequence whose first boundaries do not pass through rest is segmented
    /// again with (`descriptors` by default; `null`: none).
    pub embedding_off_rest: Option<Embedding>,
    /// Passes of the umbrella operator by which each frame's vertex positions were smoothed
    /// before the descriptors of these boundaries were measured: the shipped 8 when the
    /// first pass's boundaries (on directions) stand, 0 when the second pass found them on
    /// the frames as they are.
    pub smoothing_passes: usize,
    /// The kernel: `gaussian` or `linear`.
    pub kernel: KernelKind,
    /// The Gaussian kernel's bandwidth h, the median D_f (0 for the linear kernel).
    pub bandwidth: f64,
    /// How K was chosen: `per-segment` (β learned on the development corpus) or
    /// `slope-ach` / `slope-lebarbier` (the slope heuristic).
    pub penalty: String,
    /// The penalty's constants: (β, 0), or the slope heuristic's calibrated (c1, c2).
    pub penalty_constants: (f64, f64),
    /// K_max, the most segments the dynamic programme considered.
    pub max_segments: usize,
    /// K̂, the number of segments chosen.
    pub chosen_segments: usize,
    /// Shortest segment allowed, frames.
    pub min_length: usize,
    /// The dynamic programme saw every r-th frame (1: all), boundaries then refined.
    pub decimation: usize,
    /// Frames per chunk of a long sequence segmented chunk by chunk (0: whole).
    pub chunk_frames: usize,
    /// Whether, after the transitions were folded, boundaries that do not pay the
    /// per-segment penalty were to be dropped.
    pub unpaid_boundaries: bool,
    /// How many were so dropped, in the pass whose boundaries these are (0: none, or the
    /// slope heuristic chose the number of segments).
    pub dropped_unpaid: usize,
    /// Whether boundaries that pass through rest were to be moved to it.
    pub rest_placement: bool,
    /// How many boundaries were moved to the rest near them, or merged with a neighbour at
    /// the rest between them (0: none, or the sequence's boundaries do not pass through
    /// rest).
    pub moved_to_rest: usize,
    /// Whether the sequence was taken for clips joined back to back (the optimum's boundaries
    /// and its cuts, frames where the animation jumps, agree) and given its cuts for
    /// boundaries.
    pub clips_back_to_back: bool,
    /// Of those boundaries, how many the optimum had not put within 3 frames of them (0 for
    /// any other sequence).
    pub placed_at_cuts: usize,
    /// Whether the second pass's boundaries that lie in a blend between two holds were to be
    /// moved to its middle.
    pub blend_placement: bool,
    /// How many boundaries were moved to the middle of the blend they lay in, or merged
    /// with the one before at it (0: none, or the boundaries are the first pass's, or clips
    /// back to back).
    pub moved_to_blend_middles: usize,
    /// Whether the second pass's segments that hold a pose and oscillate about it were to
    /// be split where the oscillation begins or ends.
    pub hold_oscillation: bool,
    /// How many such segments were split (0: none, or the boundaries are the first pass's,
    /// or clips back to back).
    pub split_at_oscillations: usize,
    /// Whether the second pass's boundaries with a hold on one side only were to be placed
    /// from the hold's edge as the sequence's blends between holds place their middles.
    pub hold_edge_placement: bool,
    /// How many boundaries were so placed (0: none, or the boundaries are the first pass's,
    /// or clips back to back).
    pub moved_from_hold_edges: usize,
    /// The steps left out (`--auto-without`), by name; empty for the method as shipped.
    pub without: Vec<Step>,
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

/// δ per kind, keyed by the kind's name, as the JSON shows it.
fn by_kind(sigmas: &[(crate::descriptor::Kind, f64)]) -> BTreeMap<&'static str, f64> {
    sigmas
        .iter()
        .map(|&(kind, sigma)| (kind.name(), sigma))
        .collect()
}

impl ReferenceLabel {
    /// The label of `reference`.
    pub fn of(reference: &Reference) -> Self {
        match reference {
            Reference::Frame(index) => ReferenceLabel::Frame(*index),
            Reference::Mesh { name, .. } => ReferenceLabel::File(name.clone()),
        }
    }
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
        let reference = ReferenceLabel::of(reference);
        let mut summary = Self::from_boundaries(
            Method::Paper,
            &analysis.boundaries(),
            source,
            analysis.degenerate_triangles,
        );
        summary.parameters = Some(SummaryParameters {
            theta1: params.theta1(),
            theta2: params.theta2(),
            reference,
            descriptor: params.descriptor(),
            strain: params.strain(),
            sigma: analysis.sigma,
            sigma_per_kind: by_kind(&analysis.sigmas),
            rho: analysis.rho,
            max_dissimilarity: analysis.max_dissimilarity,
        });
        summary.notices = analysis.notices.clone();
        summary
    }

    /// The document of the automatic method's run on `source`.
    pub fn from_auto(
        run: &AutoRun,
        source: &dyn FrameSource,
        reference: &Reference,
        params: &ValidParams,
    ) -> Self {
        let (found, kernel) = (&run.found, &run.kernel);
        let mut summary = Self::from_boundaries(
            Method::Auto,
            &found.boundaries,
            source,
            run.degenerate_triangles,
        );
        summary.strengths = std::iter::once(None)
            .chain(found.strengths.iter().map(|&s| Some(s)))
            .collect();
        summary.auto = Some(AutoParameters {
            reference: ReferenceLabel::of(reference),
            descriptor: run.descriptor,
            strain: params.strain(),
            sigma_per_kind: by_kind(&run.sigmas),
            embedding: found.embedding,
            through_rest: found.through_rest,
            embedding_off_rest: kernel.off_rest.map(|o| o.embedding),
            smoothing_passes: run.smoothing_passes,
            kernel: kernel.kernel,
            bandwidth: found.bandwidth,
            penalty: kernel.penalty.name(),
            penalty_constants: found.selection.constants,
            max_segments: found.max_segments,
            chosen_segments: found.selection.segments,
            min_length: kernel.min_length,
            decimation: found.decimation,
            chunk_frames: found.chunk_frames,
            unpaid_boundaries: kernel.unpaid_boundaries,
            dropped_unpaid: found.dropped_unpaid,
            rest_placement: kernel.rest_placement,
            moved_to_rest: found.moved_to_rest,
            clips_back_to_back: found.clips_back_to_back,
            placed_at_cuts: found.placed_at_cuts,
            blend_placement: kernel.blend_placement,
            moved_to_blend_middles: found.moved_to_blend_middles,
            hold_oscillation: kernel.hold_oscillation,
            split_at_oscillations: found.split_at_oscillations,
            hold_edge_placement: kernel.hold_edge_placement,
            moved_from_hold_edges: found.moved_from_hold_edges,
            without: kernel.left_out(),
        });
        summary.notices = run.notices.clone();
        summary
    }

    /// The document for any method's boundaries (sorted, starting with 0) on `source`.
    pub fn from_boundaries(
        method: Method,
        boundaries: &[usize],
        source: &dyn FrameSource,
        degenerate_triangles: usize,
    ) -> Self {
        let frames = source.frame_count();
        let ends = boundaries
            .iter()
            .skip(1)
            .map(|&b| b - 1)
            .chain([frames - 1]);
        Self {
            frames,
            triangles: source.topology().triangle_count(),
            degenerate_triangles,
            method,
            parameters: None,
            segments: boundaries
                .iter()
                .zip(ends)
                .map(|(&start, end)| SummarySegment {
                    start,
                    end,
                    frames: end - start + 1,
                    first_file: source.frame_name(start),
                })
                .collect(),
            boundaries: boundaries.to_vec(),
            strengths: Vec::new(),
            auto: None,
            clips: Vec::new(),
            notices: Vec::new(),
        }
    }

    /// The same document listing the input's clips.
    pub fn with_clips(mut self, clips: Vec<Clip>) -> Self {
        self.clips = clips;
        self
    }

    /// The document as pretty-printed JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary always serialises")
    }
}
