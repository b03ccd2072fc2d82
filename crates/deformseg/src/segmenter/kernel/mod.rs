//! Kernel change-point detection with the number of segments chosen by a learned penalty
//! or the slope heuristic: the segmenter behind `--method auto`. The steps are numbered as
//! docs/method.md numbers them ("The automatic method"; step 0, a mesh of rigid parts, is
//! [`crate::segmenter::auto`]'s):
//!
//! 1. the frame vectors as they are or their directions ([`embedding`]);
//! 2. their kernel matrix: Gaussian on their distances (D_f for the vectors as they are)
//!    with the median heuristic's bandwidth, or linear ([`gram`]);
//! 3. the optimal partition into K segments for every K ≤ K_max ([`partition`]), or the
//!    penalised optimum directly ([`penalised_partition`](mod@penalised_partition));
//! 4. K chosen by a per-segment penalty learned once on a labelled corpus, or by the slope
//!    heuristic ([`penalty`], [`slope_heuristic`]);
//! 5. short segments between two others taken for transitions and folded into one boundary
//!    at their middle ([`transition`]), then the boundaries that no longer pay the
//!    per-segment penalty dropped, the weakest first ([`unpaid_boundaries`]);
//! 6. in a sequence whose boundaries pass through rest (a face's expressions), each boundary
//!    moved to the least-deformed frame near it ([`rest_placement`]);
//! 7. any other sequence (a creature's actions, a character's clips) segmented again, steps
//!    2–6, on [`KernelParams::off_rest`] (the descriptors themselves, with a penalty of
//!    their own; strain's or strain and rotation's, [`descriptor_choice`]);
//! 8. a strength for each boundary: how much the total cost would grow if it were removed
//!    and its two segments joined, C(a, c) − C(a, b) − C(b, c), in the kernel's units (frames
//!    for the Gaussian kernel);
//! 9. sequences longer than [`KernelParams::dp_frames`] taken chunk by chunk (below);
//! 10. a sequence whose boundaries and cuts (frames where the animation jumps) agree, taken
//!     for clips back to back and given its cuts for boundaries, with their strengths
//!     ([`cuts`]);
//! 11. in any other sequence, the second pass's boundaries that lie in a blend between two
//!     holds moved to its middle, on the frames' speeds ([`blend_placement`]);
//! 12. each of its segments that holds and oscillates split where the oscillation begins or
//!     ends ([`hold_oscillation`]);
//! 13. each boundary with a hold on one side only placed as far from the hold as the
//!     sequence's blends between holds place their middles ([`hold_edge_placement`]; steps
//!     11–13 applied by [`crate::segmenter::auto`], which reads the frames, through
//!     [`with_boundaries`]).
//!
//! The steps that are switches (the rigid parts' rotation, the drop of unpaid boundaries,
//! the moves to rest, the second pass's rotation and its choice of strain alone when that
//! is stronger ([`descriptor_choice`]), the cuts, the blends' middles, the holds beside
//! oscillations, the boundaries beside holds) can be left out by name ([`steps`]).
//!
//! Sequences longer than [`KernelParams::dp_frames`] are segmented chunk by chunk on every
//! frame when the penalty is per segment ([`chunked`]); with the slope heuristic, which
//! needs the costs of the whole sequence, they are segmented on every r-th frame
//! (r = ⌈M / dp_frames⌉), so that the DP stays O(K_max · dp_frames²) however long the capture;
//! each boundary found is then placed at the frame, within r of it, that minimises the cost
//! of its two neighbouring segments on every frame of a window around it ([`refine`]).

pub mod blend_placement;
pub mod chunked;
pub mod cuts;
pub mod descriptor_choice;
pub mod embedding;
pub mod gram;
pub mod hold_edge_placement;
pub mod hold_oscillation;
pub mod order_statistics;
pub mod partition;
pub mod penalised_partition;
pub mod penalty;
pub mod penalty_features;
pub mod refine;
pub mod rest_placement;
pub mod slope_heuristic;
pub mod steps;
pub mod transition;
pub mod unpaid_boundaries;

use crate::descriptor::Descriptor;
use crate::descriptor::strain::StrainMatrix;
use crate::dissimilarity::frame::frame_dissimilarity;
use crate::dissimilarity::matrix::SquareMatrix;
use chunked::{chunk_length_and_overlap, local_strength};
use embedding::Embedding;
use gram::{KernelKind, into_kernel, median_distance};
use partition::{Partitions, segment_cost};
use penalised_partition::penalised_partition;
use penalty::{
    LEARNED_OFF_REST_WITH_ROTATION, LEARNED_PER_SEGMENT, PenalisedPath, Penalty, choose,
    penalty_path,
};
use penalty_features::PenaltyFeatures;
use rayon::prelude::*;
use slope_heuristic::Selection;
use unpaid_boundaries::{Paid, drop_unpaid};

/// The kernel segmenter's settings; the defaults are those `--method auto` ships, chosen on
/// the development split of the corpus (docs/results.md).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct KernelParams {
    /// What of each frame the kernel compares.
    pub embedding: Embedding,
    /// The kernel on the embedded frames' distances.
    pub kernel: KernelKind,
    /// How the number of segments is chosen.
    pub penalty: Penalty,
    /// Segments per frame allowed at most: K_max = ⌈M × this⌉ (clamped to
    /// [[`Self::min_max_segments`], M / min_length]), well above any true count.
    pub max_segments_per_frame: f64,
    /// The least K_max, for short sequences.
    pub min_max_segments: usize,
    /// Shortest segment, frames.
    pub min_length: usize,
    /// Longest sequence the DP runs on every frame of; longer ones are decimated.
    pub dp_frames: usize,
    /// A segment shorter than this × the median segment length, between two others, is a
    /// transition, folded into one boundary at its middle ([`transition`]); 0 keeps all.
    pub transition_ratio: f64,
    /// Whether, after the transitions are folded, boundaries whose strength is below the
    /// per-segment penalty β are dropped, the weakest first ([`unpaid_boundaries`]): a
    /// folded transition's boundary between two segments alike is one the penalty would not
    /// have bought.
    pub unpaid_boundaries: bool,
    /// Whether boundaries that pass through rest are moved to it ([`rest_placement`]).
    pub rest_placement: bool,
    /// How a sequence whose boundaries, found with [`Self::embedding`], do not pass through
    /// rest ([`rest_placement::pass_through_rest`]) is segmented again, nothing placed at
    /// rest. `None` keeps [`Self::embedding`] for every sequence. Directions are what make a
    /// face's ramps one segment each; a creature's or a character's actions differ also in
    /// how much they deform, which directions discard. A sequence taken in chunks is judged
    /// first on a few of them ([`chunked::sampled_through_rest`]).
    pub off_rest: Option<OffRest>,
    /// Whether a mesh that moves as rigid parts, asked to be segmented on strain, is
    /// segmented on the rotation descriptor instead, with that descriptor's settings
    /// ([`crate::descriptor::rigid_parts`], [`crate::segmenter::auto`]). Off when the
    /// user asked for strain by name.
    pub rotation_for_rigid_parts: bool,
    /// Whether a sequence asked to be segmented on strain whose boundaries do not pass
    /// through rest (not a face's expressions) has its second pass ([`Self::off_rest`]) on
    /// strain and the rotation vector together, with the settings of strain+rotation
    /// ([`crate::segmenter::auto`]): a creature's or a character's parts turn about their
    /// joints, and about which axis the strain does not say. Off when the user asked for
    /// strain by name.
    pub rotation_off_rest: bool,
    /// With [`Self::rotation_off_rest`], whether that second pass also runs on strain alone,
    /// with strain's settings, and keeps strain's boundaries when they are the more strongly
    /// supported (a larger median strength, [`descriptor_choice`]): a character whose joints
    /// turn alike in two clips (a walk, a run) is told apart better by strain alone.
    pub strain_when_stronger: bool,
    /// Whether a sequence taken for clips back to back (its boundaries and its cuts, frames
    /// where the animation jumps, agree) is given its cuts for boundaries ([`cuts`]).
    pub clips_at_cuts: bool,
    /// Passes of the umbrella operator by which each frame's vertex positions are smoothed
    /// before the descriptors of the first pass ([`Self::embedding`], directions) are
    /// measured ([`crate::descriptor::smoothed_frames`]): vertex noise hides the rest
    /// between a face's expressions. The second pass ([`Self::off_rest`]) measures the
    /// frames as they are. 0: no smoothing. Applied by [`crate::segmenter::auto`], which
    /// reads the frames; [`segment`] takes descriptors already measured.
    pub smoothing_passes: usize,
    /// Whether the second pass's boundaries ([`Self::off_rest`]: a creature's, a
    /// character's) that lie in a blend between two holds move to its middle
    /// ([`blend_placement`], on the frames' speeds). Not for clips back to back, whose
    /// boundaries are their cuts. Applied by [`crate::segmenter::auto`], which reads the
    /// frames; [`segment`] does not move them.
    pub blend_placement: bool,
    /// Whether a second pass's segment that holds a pose and then oscillates about it (or
    /// the reverse) is split where the oscillation begins (or ends), on the frames' speeds
    /// ([`hold_oscillation`]), after [`Self::blend_placement`]. Not for clips back to back.
    /// Applied by [`crate::segmenter::auto`], which reads the frames.
    pub hold_oscillation: bool,
    /// Whether a second pass's boundary with a hold on one side only (a pose held, then a
    /// nod or a wave) is placed as far from the hold's edge as the sequence's blends between
    /// two holds place their middles ([`hold_edge_placement`], on the frames' speeds), after
    /// [`Self::hold_oscillation`]. Not for clips back to back. Applied by
    /// [`crate::segmenter::auto`], which reads the frames.
    pub hold_edge_placement: bool,
}

/// [`KernelParams::smoothing_passes`] as shipped: chosen on the development side (the
/// development split's faces and the 32 faces of
/// [`crate::evaluation::corpus::wider_development`]; 2, 4, 6, 8 and 12 passes tried), where
/// 8 had the best mean (docs/method.md, step 1).
pub const LEARNED_SMOOTHING_PASSES: usize = 8;

/// The second pass of [`segment`], for a sequence whose first boundaries do not pass
/// through rest.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OffRest {
    /// What of each frame the kernel compares there.
    pub embedding: Embedding,
    /// How the number of segments is chosen there.
    pub penalty: Penalty,
}

/// The shipped settings for the strain descriptor, the paper's ([`KernelParams::for_descriptor`]).
impl Default for KernelParams {
    fn default() -> Self {
        Self::for_descriptor(Descriptor::Strain)
    }
}

impl KernelParams {
    /// The settings `--method auto` ships for `descriptor`, each learned on the development
    /// split of the corpus (docs/method.md, docs/results.md): β = 3 on directions for every
    /// descriptor; on the descriptors, the second pass, β = 3 with strain and 4 with the
    /// rotation or both, whose frame vectors vary more within one action; transition ratio
    /// 0.25 with strain and 0.5 with the rotation or both.
    ///
    /// ```
    /// use deformseg::descriptor::Descriptor;
    /// use deformseg::segmenter::kernel::KernelParams;
    /// use deformseg::segmenter::kernel::penalty::Penalty;
    /// let rotation = KernelParams::for_descriptor(Descriptor::Rotation);
    /// assert_eq!(rotation.penalty, Penalty::PerSegment(3.0));
    /// assert_eq!(rotation.off_rest.unwrap().penalty, Penalty::PerSegment(4.0));
    /// assert_eq!(KernelParams::default(), KernelParams::for_descriptor(Descriptor::Strain));
    /// ```
    pub fn for_descriptor(descriptor: Descriptor) -> Self {
        let sees_rotation = descriptor != Descriptor::Strain;
        let off_rest_beta = if sees_rotation {
            LEARNED_OFF_REST_WITH_ROTATION
        } else {
            LEARNED_PER_SEGMENT
        };
        Self {
            embedding: Embedding::Directions,
            kernel: KernelKind::Gaussian,
            penalty: Penalty::default(),
            max_segments_per_frame: 0.1,
            min_max_segments: 10,
            min_length: 2,
            dp_frames: 2000,
            transition_ratio: if sees_rotation { 0.5 } else { 0.25 },
            rest_placement: true,
            off_rest: Some(OffRest {
                embedding: Embedding::Descriptors,
                penalty: Penalty::PerSegment(off_rest_beta),
            }),
            rotation_for_rigid_parts: true,
            rotation_off_rest: true,
            strain_when_stronger: true,
            clips_at_cuts: true,
            smoothing_passes: LEARNED_SMOOTHING_PASSES,
            blend_placement: true,
            hold_oscillation: true,
            hold_edge_placement: true,
            unpaid_boundaries: true,
        }
    }

    /// The settings for a mesh of rigid parts moved from strain to the rotation descriptor:
    /// the rotation's shipped penalties and transition ratio, unless these were set by hand
    /// (they differ from strain's shipped ones), which are kept; every other setting is kept.
    ///
    /// ```
    /// use deformseg::descriptor::Descriptor;
    /// use deformseg::segmenter::kernel::KernelParams;
    /// use deformseg::segmenter::kernel::penalty::Penalty;
    /// let rotation = KernelParams::for_descriptor(Descriptor::Rotation);
    /// let strain = KernelParams { clips_at_cuts: false, ..KernelParams::default() };
    /// assert_eq!(strain.for_rigid_parts(), KernelParams { clips_at_cuts: false, ..rotation });
    /// let by_hand = KernelParams::default().with_penalty(Penalty::PerSegment(5.0));
    /// assert_eq!(by_hand.for_rigid_parts(), by_hand);
    /// ```
    pub fn for_rigid_parts(&self) -> Self {
        Self::for_descriptor(Descriptor::Rotation).learned_unless_set_by_hand(self)
    }

    /// The settings of the second pass on strain+rotation of a sequence asked for strain
    /// ([`Self::rotation_off_rest`]): strain+rotation's shipped penalties and transition
    /// ratio, unless these were set by hand (they differ from strain's shipped ones), which
    /// are kept; every other setting is kept.
    ///
    /// ```
    /// use deformseg::descriptor::Descriptor;
    /// use deformseg::segmenter::kernel::KernelParams;
    /// use deformseg::segmenter::kernel::penalty::Penalty;
    /// let both = KernelParams::for_descriptor(Descriptor::StrainAndRotation);
    /// assert_eq!(KernelParams::default().for_rotation_off_rest(), both);
    /// let by_hand = KernelParams::default().with_penalty(Penalty::PerSegment(5.0));
    /// assert_eq!(by_hand.for_rotation_off_rest(), by_hand);
    /// ```
    pub fn for_rotation_off_rest(&self) -> Self {
        Self::for_descriptor(Descriptor::StrainAndRotation).learned_unless_set_by_hand(self)
    }

    /// `self` with this shipped descriptor's learned penalties and ratio in place of the
    /// defaults' (strain's), unless `by_hand` set its own; `by_hand`'s other settings.
    fn learned_unless_set_by_hand(&self, by_hand: &Self) -> Self {
        let strain = Self::for_descriptor(Descriptor::Strain);
        let learned = |p: &Self| (p.penalty, p.off_rest, p.transition_ratio);
        if learned(by_hand) != learned(&strain) {
            return *by_hand;
        }
        Self {
            penalty: self.penalty,
            off_rest: self.off_rest,
            transition_ratio: self.transition_ratio,
            ..*by_hand
        }
    }

    /// These settings with `penalty` for both passes (what `--auto-penalty` asks).
    pub fn with_penalty(self, penalty: Penalty) -> Self {
        Self {
            penalty,
            off_rest: self.off_rest.map(|o| OffRest { penalty, ..o }),
            ..self
        }
    }

    /// K_max for M frames (before the DP caps it at M / min_length).
    pub fn max_segments(&self, frames: usize) -> usize {
        ((frames as f64 * self.max_segments_per_frame).ceil() as usize).max(self.min_max_segments)
    }

    /// K_max as the DP of M `frames` has it: [`Self::max_segments`], at most M / the
    /// shortest segment, at least 1 (what [`Partitions::compute`] caps it to).
    pub fn capped_max_segments(&self, frames: usize) -> usize {
        self.max_segments(frames)
            .min(frames / self.min_length.max(1))
            .max(1)
    }

    /// The parameters a sequence whose boundaries do not pass through rest is segmented
    /// again with, if any ([`Self::off_rest`]).
    pub fn second_pass(&self) -> Option<KernelParams> {
        let other = self.off_rest.filter(|o| o.embedding != self.embedding)?;
        Some(KernelParams {
            embedding: other.embedding,
            penalty: other.penalty,
            rest_placement: false,
            off_rest: None,
            ..*self
        })
    }

    /// The penalty of the pass on `embedding`: the second pass's when it is on it, else the
    /// first's.
    pub fn penalty_on(&self, embedding: Embedding) -> Penalty {
        match self.second_pass() {
            Some(second) if second.embedding == embedding => second.penalty,
            _ => self.penalty,
        }
    }

    /// Whether every frame's deformation size is needed: to place boundaries at rest, or to
    /// test whether they pass through it.
    fn needs_sizes(&self) -> bool {
        self.rest_placement || self.second_pass().is_some()
    }
}

/// What the kernel segmenter found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct KernelSegmentation {
    /// First frame of every segment, from 0.
    pub boundaries: Vec<usize>,
    /// Per boundary after the first: the cost its removal would add (≥ 0).
    pub strengths: Vec<f64>,
    /// The bandwidth h of the Gaussian kernel (the median D_f; 0 for the linear kernel).
    pub bandwidth: f64,
    /// K_max the DP ran to.
    pub max_segments: usize,
    /// The slope heuristic's choice.
    pub selection: Selection,
    /// r: the DP saw every r-th frame (1: every frame).
    pub decimation: usize,
    /// Frames per chunk when a long sequence was segmented chunk by chunk ([`chunked`]);
    /// 0 when it was segmented whole.
    pub chunk_frames: usize,
    /// Boundaries moved to the rest near them, or merged at the rest between them
    /// ([`rest_placement`]); 0 when the step is off or the sequence's boundaries do not pass
    /// through rest.
    pub moved_to_rest: usize,
    /// The embedding these boundaries were found with.
    pub embedding: Embedding,
    /// Whether the sequence was taken for clips back to back, its boundaries its cuts
    /// ([`cuts`]); false when the step is off.
    pub clips_back_to_back: bool,
    /// Of the boundaries of clips back to back, those the optimal partition had not put
    /// within [`cuts::CUT_NEAR`] frames of them; 0 for any other sequence.
    pub placed_at_cuts: usize,
    /// Whether the boundaries found with [`KernelParams::embedding`] pass through rest
    /// ([`rest_placement::pass_through_rest`]); false when no size was measured.
    pub through_rest: bool,
    /// Boundaries moved to the middle of the blend they lay in, or merged with the one
    /// before at it ([`blend_placement`], [`KernelParams::blend_placement`]); 0 when the step
    /// is off or moved none.
    pub moved_to_blend_middles: usize,
    /// Segments split where an oscillation begins or ends beside a hold
    /// ([`hold_oscillation`], [`KernelParams::hold_oscillation`]); 0 when the step is off or
    /// split none.
    pub split_at_oscillations: usize,
    /// Boundaries placed from the edge of the hold beside them ([`hold_edge_placement`],
    /// [`KernelParams::hold_edge_placement`]); 0 when the step is off or moved none.
    pub moved_from_hold_edges: usize,
    /// Boundaries dropped after step 5 for not paying the per-segment penalty
    /// ([`unpaid_boundaries`], [`KernelParams::unpaid_boundaries`]); 0 when the step is off
    /// or dropped none.
    pub dropped_unpaid: usize,
}

/// Segments the normalised frame vectors (M frames × N values, M ≥ 1) with `params`.
///
/// ```
/// use deformseg::descriptor::strain::StrainMatrix;
/// use deformseg::segmenter::kernel::{segment, KernelParams};
/// // 60 frames of one vector, then 60 of another, with a little jitter.
/// let values: Vec<f32> = (0..120)
///     .flat_map(|f: usize| {
///         let jitter = ((f * 7919) % 13) as f32 * 0.01;
///         if f < 60 { [1.0 + jitter, 0.0] } else { [0.0, 1.0 + jitter] }
///     })
///     .collect();
/// let found = segment(&StrainMatrix::from_frame_major(120, 2, values), &KernelParams::default());
/// assert_eq!(found.boundaries, vec![0, 60]);
/// ```
pub fn segment(normalised: &StrainMatrix, params: &KernelParams) -> KernelSegmentation {
    with_cuts(normalised, params, segment_anywhere(normalised, params))
}

/// `found` after step 8: the cuts for boundaries when the sequence is taken for clips back
/// to back ([`at_cuts`]), each with its strength on the kernel `found` was found with.
fn with_cuts(
    normalised: &StrainMatrix,
    params: &KernelParams,
    mut found: KernelSegmentation,
) -> KernelSegmentation {
    let Some(boundaries) = at_cuts(normalised, params, &found.boundaries) else {
        return found;
    };
    let placed_at_cuts = boundaries[1..]
        .iter()
        .filter(|&&boundary| !cuts::near_one_of(boundary, &found.boundaries))
        .count();
    found = with_boundaries(normalised, params, found, boundaries);
    found.placed_at_cuts = placed_at_cuts;
    found.clips_back_to_back = true;
    found
}

/// `found` (by [`segment`] of `normalised` with `params`) with other `boundaries` (sorted,
/// from 0), each with its strength on the kernel `found` was found with: a whole sequence's
/// on its whole segments, as step 7 has them; a long one's on at most half a chunk either
/// side, as its chunks have them.
pub fn with_boundaries(
    normalised: &StrainMatrix,
    params: &KernelParams,
    mut found: KernelSegmentation,
    boundaries: Vec<usize>,
) -> KernelSegmentation {
    let frames = normalised.frames();
    let window = if in_chunks(frames, params) {
        chunk_length_and_overlap(params).0
    } else {
        2 * frames
    };
    let embedded = found.embedding.view(normalised);
    found.strengths = (1..boundaries.len())
        .into_par_iter()
        .map(|i| local_strength(&embedded, &boundaries, i, window, params, found.bandwidth))
        .collect();
    found.boundaries = boundaries;
    found
}

/// Step 8 on `boundaries` (of `normalised`'s frames, as [`segment`] finds them before it):
/// the boundaries of clips back to back, the sequence's cuts, when `params` ask for the step
/// and the sequence is taken for clips back to back ([`cuts::clips_back_to_back`]); `None`
/// when the boundaries stand.
pub fn at_cuts(
    normalised: &StrainMatrix,
    params: &KernelParams,
    boundaries: &[usize],
) -> Option<Vec<usize>> {
    if !params.clips_at_cuts {
        return None;
    }
    let cuts = cuts::cuts(normalised);
    cuts::clips_back_to_back(boundaries, &cuts)
        .then(|| cuts::boundaries_at_cuts(&cuts, normalised.frames(), params.min_length))
}

/// [`segment`] before step 8.
fn segment_anywhere(normalised: &StrainMatrix, params: &KernelParams) -> KernelSegmentation {
    first_pass_anywhere(normalised, params)
        .unwrap_or_else(|second| segment_with_embedding(normalised, &second))
}

/// Step 7's first pass alone, as [`segment`] gives it (step 8 included): `Ok` with its
/// boundaries when they stand (they pass through rest, or `params` have no second pass),
/// else `Err` with the settings of the second pass ([`KernelParams::second_pass`]), which
/// is to find them instead, on these frame vectors or on others.
pub fn first_pass(
    normalised: &StrainMatrix,
    params: &KernelParams,
) -> Result<KernelSegmentation, KernelParams> {
    first_pass_anywhere(normalised, params).map(|found| with_cuts(normalised, params, found))
}

/// [`first_pass`] before step 8.
fn first_pass_anywhere(
    normalised: &StrainMatrix,
    params: &KernelParams,
) -> Result<KernelSegmentation, KernelParams> {
    let Some(second) = params.second_pass() else {
        return Ok(segment_with_embedding(normalised, params));
    };
    // A long sequence is first judged on a few of its chunks: one that fails there is no
    // face, and goes straight to the second embedding.
    if let Penalty::PerSegment(beta) = params.penalty {
        let long = in_chunks(normalised.frames(), params);
        if long && !chunked::sampled_through_rest(normalised, params, beta) {
            return Err(second);
        }
    }
    let found = segment_with_embedding(normalised, params);
    if found.through_rest {
        Ok(found)
    } else {
        Err(second)
    }
}

/// [`segment`] with [`KernelParams::embedding`], whatever the boundaries.
fn segment_with_embedding(normalised: &StrainMatrix, params: &KernelParams) -> KernelSegmentation {
    match params.penalty {
        Penalty::PerSegment(beta) if in_chunks(normalised.frames(), params) => {
            chunked::segment(normalised, params, beta)
        }
        Penalty::PerSegment(beta) => penalised_whole(normalised, params, beta),
        _ => KernelTable::new(normalised, params).segmentation(normalised, params.penalty),
    }
}

/// Whether [`segment`] takes M frames chunk by chunk ([`chunked`]) rather than through one
/// [`KernelTable`]: a per-segment penalty on more than `dp_frames` frames.
pub fn in_chunks(frames: usize, params: &KernelParams) -> bool {
    matches!(params.penalty, Penalty::PerSegment(_)) && frames > params.dp_frames
}

/// Everything before the choice of K: the kernel of the (decimated) frames and the optimal
/// partitions for every K. Computed once, it answers for any penalty, which is how a
/// penalty is learned on a corpus without running the DP again per candidate.
#[derive(Debug, Clone)]
pub struct KernelTable {
    params: KernelParams,
    frames: usize,
    decimation: usize,
    bandwidth: f64,
    kernel: SquareMatrix,
    partitions: Partitions,
    features: PenaltyFeatures,
    /// Each frame's deformation size, for placing boundaries at rest (when the parameters
    /// ask for it).
    sizes: Option<Vec<f64>>,
}

impl KernelTable {
    /// The kernel and partitions of the normalised frame vectors (M × N, M ≥ 1).
    pub fn new(normalised: &StrainMatrix, params: &KernelParams) -> Self {
        let frames = normalised.frames();
        let decimation = frames.div_ceil(params.dp_frames.max(2)).max(1);
        let (view, sizes) = params
            .embedding
            .view_and_sizes(normalised, params.needs_sizes());
        let sampled = every_nth_frame(&view, decimation);
        let distances = frame_dissimilarity(&sampled);
        let spread = median_distance(&distances);
        let features = PenaltyFeatures::new(&sampled, spread);
        let bandwidth = match params.kernel {
            KernelKind::Gaussian => spread,
            KernelKind::Linear => 0.0,
        };
        let kernel = into_kernel(distances, params.kernel, bandwidth);
        let min_length = params.min_length.div_ceil(decimation).max(1);
        let partitions =
            Partitions::compute(&kernel, params.max_segments(sampled.frames()), min_length);
        Self {
            params: *params,
            frames,
            decimation,
            bandwidth,
            kernel,
            partitions,
            features,
            sizes,
        }
    }

    /// The sequence's features, for a penalty learned as a function of them.
    pub fn features(&self) -> PenaltyFeatures {
        self.features
    }

    /// Every segmentation a per-segment penalty can give, with the stretch of β that gives
    /// it ([`penalty_path`]), short segments folded at `transition_ratio` and the boundaries
    /// that do not pay a β inside the stretch dropped ([`unpaid_boundaries`]): what a
    /// penalty is learned from.
    pub fn penalised_path(
        &self,
        normalised: &StrainMatrix,
        transition_ratio: f64,
    ) -> PenalisedPath {
        let scale = self.decimation as f64;
        let costs: Vec<f64> = self.partitions.costs().iter().map(|c| c * scale).collect();
        penalty_path(&costs)
            .into_iter()
            .map(|step| {
                // A β inside the stretch: the boundaries that do not pay it are dropped
                // after the transitions are folded, as the method does with its own β.
                let inside = if step.high.is_finite() {
                    0.5 * (step.low + step.high)
                } else {
                    2.0 * step.low + 1.0
                };
                let boundaries = if self.decimation == 1 {
                    let folded = transition::collapse(
                        &self.partitions.boundaries(step.segments),
                        self.kernel.size(),
                        transition_ratio,
                    );
                    let paid = if self.params.unpaid_boundaries {
                        drop_unpaid(folded, inside, |boundaries, i| {
                            strength_of(&self.kernel, boundaries, i)
                        })
                        .boundaries
                    } else {
                        folded
                    };
                    placed_at_rest(paid, self.sizes.as_deref(), self.params.rest_placement).0
                } else {
                    self.segmentation_with(
                        normalised,
                        Penalty::PerSegment(inside),
                        transition_ratio,
                    )
                    .boundaries
                };
                (step, boundaries)
            })
            .collect()
    }

    /// The segmentation `penalty` chooses; `normalised` (the same frames as
    /// [`Self::new`]'s) places boundaries on every frame when the DP saw fewer.
    pub fn segmentation(&self, normalised: &StrainMatrix, penalty: Penalty) -> KernelSegmentation {
        self.segmentation_with(normalised, penalty, self.params.transition_ratio)
    }

    /// [`Self::segmentation`] with another transition ratio than the table's parameters'.
    pub fn segmentation_with(
        &self,
        normalised: &StrainMatrix,
        penalty: Penalty,
        transition_ratio: f64,
    ) -> KernelSegmentation {
        let place = self.params.rest_placement;
        let unpaid = self.params.unpaid_boundaries;
        self.segmentation_placed(normalised, penalty, transition_ratio, place, unpaid)
    }

    /// [`Self::segmentation`] with no boundary placed at rest, whatever the parameters: what
    /// the study compares the placement with.
    pub fn segmentation_unplaced(
        &self,
        normalised: &StrainMatrix,
        penalty: Penalty,
    ) -> KernelSegmentation {
        let (ratio, unpaid) = (self.params.transition_ratio, self.params.unpaid_boundaries);
        self.segmentation_placed(normalised, penalty, ratio, false, unpaid)
    }

    /// [`Self::segmentation`] keeping the boundaries that do not pay the penalty, whatever the
    /// parameters, placed at rest when `place`: what the study compares step 5's drop with.
    pub fn segmentation_keeping_unpaid(
        &self,
        normalised: &StrainMatrix,
        penalty: Penalty,
        place: bool,
    ) -> KernelSegmentation {
        let ratio = self.params.transition_ratio;
        self.segmentation_placed(normalised, penalty, ratio, place, false)
    }

    /// The segmentation `penalty` chooses, boundaries placed at rest when `place` and those
    /// that do not pay the penalty dropped when `unpaid`. (The table is of one embedding: it
    /// does not switch to [`KernelParams::off_rest`], which [`segment`] does.)
    fn segmentation_placed(
        &self,
        normalised: &StrainMatrix,
        penalty: Penalty,
        transition_ratio: f64,
        place: bool,
        unpaid: bool,
    ) -> KernelSegmentation {
        let sizes = self.sizes.as_deref();
        let params = &KernelParams {
            unpaid_boundaries: unpaid,
            ..self.params
        };
        let decimation = self.decimation;
        let selection = choose(self.partitions.costs(), self.frames, decimation, penalty);
        let starts = self.partitions.boundaries(selection.segments);
        let optimum = Optimum {
            kernel: &self.kernel,
            bandwidth: self.bandwidth,
            max_segments: self.partitions.max_segments(),
            selection,
            penalty,
        };
        if decimation == 1 {
            return optimum.finished(starts, params, sizes, transition_ratio, place);
        }
        let folded = transition::collapse(&starts, self.kernel.size(), transition_ratio);
        let paid = optimum.paid(folded, params, decimation);
        // On every r-th frame, boundaries are placed at rest after they are refined (the
        // strengths are those of the coarse ones, r frames a frame).
        let (strengths, dropped_unpaid) = (paid.strengths, paid.dropped);
        let full: Vec<usize> = paid.boundaries.iter().map(|&b| b * decimation).collect();
        let embedded = params.embedding.view(normalised);
        let refined = refine::refine(&embedded, &full, decimation, params, self.bandwidth);
        let (boundaries, moved_to_rest, through_rest) = placed_at_rest(refined, sizes, place);
        KernelSegmentation {
            boundaries,
            strengths,
            decimation,
            moved_to_rest,
            through_rest,
            dropped_unpaid,
            ..optimum.segmentation(params.embedding)
        }
    }
}

/// An optimal partition of every frame, and what it was found with.
struct Optimum<'a> {
    kernel: &'a SquareMatrix,
    bandwidth: f64,
    /// K_max the partition was allowed.
    max_segments: usize,
    selection: Selection,
    /// The penalty that chose the partition.
    penalty: Penalty,
}

impl Optimum<'_> {
    /// The optimal partition's first frames `starts` after steps 5 and 6: transitions
    /// folded at `transition_ratio`, boundaries placed at rest by `sizes` when `place`, and
    /// the strengths of the boundaries so placed.
    fn finished(
        &self,
        starts: Vec<usize>,
        params: &KernelParams,
        sizes: Option<&[f64]>,
        transition_ratio: f64,
        place: bool,
    ) -> KernelSegmentation {
        let folded = transition::collapse(&starts, self.kernel.size(), transition_ratio);
        let paid = self.paid(folded, params, 1);
        let (boundaries, moved_to_rest, through_rest) =
            placed_at_rest(paid.boundaries.clone(), sizes, place);
        // The strengths measured on the way hold unless a boundary moved to rest.
        let strengths = if boundaries == paid.boundaries {
            paid.strengths
        } else {
            strengths(self.kernel, &boundaries)
        };
        KernelSegmentation {
            strengths,
            boundaries,
            moved_to_rest,
            through_rest,
            dropped_unpaid: paid.dropped,
            ..self.segmentation(params.embedding)
        }
    }

    /// `folded` without the boundaries that do not pay the per-segment penalty, when
    /// `params` ask for it ([`unpaid_boundaries`], [`KernelParams::unpaid_boundaries`]), with
    /// the strengths of those left; the slope heuristic has no per-segment penalty to pay
    /// (nothing is dropped: a bar of 0). On every `decimation`-th frame a strength counts
    /// `decimation` frames a frame, as the costs do when β chooses K ([`choose`]).
    fn paid(&self, folded: Vec<usize>, params: &KernelParams, decimation: usize) -> Paid {
        let bar = match self.penalty {
            Penalty::PerSegment(beta) if params.unpaid_boundaries => beta,
            _ => 0.0,
        };
        drop_unpaid(folded, bar, |boundaries, i| {
            strength_of(self.kernel, boundaries, i) * decimation as f64
        })
    }

    /// Everything but the boundaries, strengths and placement at rest.
    fn segmentation(&self, embedding: Embedding) -> KernelSegmentation {
        KernelSegmentation {
            boundaries: Vec::new(),
            strengths: Vec::new(),
            bandwidth: self.bandwidth,
            max_segments: self.max_segments,
            selection: self.selection,
            decimation: 1,
            chunk_frames: 0,
            moved_to_rest: 0,
            clips_back_to_back: false,
            placed_at_cuts: 0,
            embedding,
            through_rest: false,
            moved_to_blend_middles: 0,
            split_at_oscillations: 0,
            moved_from_hold_edges: 0,
            dropped_unpaid: 0,
        }
    }
}

/// [`segment_with_embedding`] for a sequence of at most `dp_frames` frames with β: the
/// penalised optimum directly ([`penalised_starts`]), not from a [`KernelTable`] of every K,
/// which gives the same partition whenever the optimum has at most K_max segments.
fn penalised_whole(
    normalised: &StrainMatrix,
    params: &KernelParams,
    beta: f64,
) -> KernelSegmentation {
    let (view, sizes) = params
        .embedding
        .view_and_sizes(normalised, params.needs_sizes());
    let distances = frame_dissimilarity(&view);
    let bandwidth = match params.kernel {
        KernelKind::Gaussian => median_distance(&distances),
        KernelKind::Linear => 0.0,
    };
    let kernel = into_kernel(distances, params.kernel, bandwidth);
    let starts = penalised_starts(&kernel, params, beta);
    let optimum = Optimum {
        kernel: &kernel,
        bandwidth,
        max_segments: params.capped_max_segments(kernel.size()),
        selection: Selection {
            segments: starts.len(),
            constants: (beta, 0.0),
        },
        penalty: Penalty::PerSegment(beta),
    };
    let place = params.rest_placement;
    optimum.finished(
        starts,
        params,
        sizes.as_deref(),
        params.transition_ratio,
        place,
    )
}

/// The first frames of the partition of `kernel`'s frames that β chooses among those of at
/// most K_max segments ([`KernelParams::capped_max_segments`]): the penalised optimum
/// directly ([`penalised_partition`], O(M²)), or, when that has more segments than K_max
/// allows, the choice from the table of every K ≤ K_max (O(K_max · M²)), which caps it.
pub(crate) fn penalised_starts(
    kernel: &SquareMatrix,
    params: &KernelParams,
    beta: f64,
) -> Vec<usize> {
    let frames = kernel.size();
    let max_segments = params.capped_max_segments(frames);
    let starts = penalised_partition(kernel, beta, params.min_length);
    if starts.len() <= max_segments {
        return starts;
    }
    let partitions = Partitions::compute(kernel, max_segments, params.min_length);
    let selection = choose(partitions.costs(), frames, 1, Penalty::PerSegment(beta));
    partitions.boundaries(selection.segments)
}

/// `boundaries` placed at rest ([`rest_placement`]) by the frames' deformation `sizes`, when
/// given and `place`; how many of them moved (or were merged with a neighbour at the rest
/// between them); and whether they pass through rest.
pub(crate) fn placed_at_rest(
    boundaries: Vec<usize>,
    sizes: Option<&[f64]>,
    place: bool,
) -> (Vec<usize>, usize, bool) {
    let Some(sizes) = sizes else {
        return (boundaries, 0, false);
    };
    let (placed, through_rest) = rest_placement::tested_and_placed(&boundaries, sizes, place);
    let moved = boundaries
        .iter()
        .filter(|b| placed.binary_search(b).is_err())
        .count();
    (placed, moved, through_rest)
}

/// Rows 0, r, 2r, … of `values`.
fn every_nth_frame(values: &StrainMatrix, step: usize) -> StrainMatrix {
    if step == 1 {
        return values.clone();
    }
    rows(values, (0..values.frames()).step_by(step))
}

/// The rows `which` of `values` (M × N), in that order.
pub(crate) fn rows(values: &StrainMatrix, which: impl Iterator<Item = usize>) -> StrainMatrix {
    let picked: Vec<usize> = which.collect();
    let kept = picked
        .iter()
        .flat_map(|&row| values.frame(row).iter().copied())
        .collect();
    StrainMatrix::from_frame_major(picked.len(), values.triangles(), kept)
}

/// C(a, c) − C(a, b) − C(b, c) for each boundary b after the first, a and c its neighbours
/// (c = M after the last).
pub(crate) fn strengths(kernel: &SquareMatrix, boundaries: &[usize]) -> Vec<f64> {
    (1..boundaries.len())
        .map(|i| strength_of(kernel, boundaries, i))
        .collect()
}

/// [`strengths`] of boundary `i ≥ 1` alone.
fn strength_of(kernel: &SquareMatrix, boundaries: &[usize], i: usize) -> f64 {
    let (a, b) = (boundaries[i - 1], boundaries[i]);
    let c = boundaries.get(i + 1).copied().unwrap_or(kernel.size());
    let joined = segment_cost(kernel, a, c);
    (joined - segment_cost(kernel, a, b) - segment_cost(kernel, b, c)).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Four clips of 40 frames back to back, 3 values per frame: each sways smoothly about a
    /// pose of its own and jumps to the next; the third's pose is the second's moved a
    /// little, so that the kernel alone may join them.
    fn clips_back_to_back() -> StrainMatrix {
        let poses = [
            [0.9, 0.2, 0.5],
            [0.3, 0.8, 0.4],
            [0.33, 0.8, 0.43],
            [0.6, 0.5, 0.9],
        ];
        let values = (0..160)
            .flat_map(|frame: usize| {
                let sway = 0.01 * (frame as f32 * 0.3).sin();
                poses[frame / 40].map(|value| value + sway)
            })
            .collect();
        StrainMatrix::from_frame_major(160, 3, values)
    }

    #[test]
    fn clips_back_to_back_get_their_cuts_with_the_strengths_of_the_whole_kernel() {
        let values = clips_back_to_back();
        let params = KernelParams::default();
        let found = segment(&values, &params);
        assert!(found.clips_back_to_back);
        assert_eq!(found.boundaries, vec![0, 40, 80, 120]);
        // Two routes to the strengths: each boundary's two segments alone, and the kernel
        // of every frame.
        let view = found.embedding.view(&values);
        let distances = frame_dissimilarity(&view);
        let kernel = into_kernel(distances, params.kernel, found.bandwidth);
        let whole = strengths(&kernel, &found.boundaries);
        assert_eq!(found.strengths.len(), whole.len());
        for (alone, all) in found.strengths.iter().zip(&whole) {
            assert!(
                (alone - all).abs() <= 1e-9 * all.max(1.0),
                "{alone} against {all}"
            );
        }
        let off = KernelParams {
            clips_at_cuts: false,
            ..params
        };
        // The kernel alone joins the two clips that differ little; the cut between them
        // is placed.
        let optimum = segment(&values, &off);
        assert!(!optimum.clips_back_to_back);
        assert_eq!(optimum.boundaries, vec![0, 40, 120]);
        assert_eq!(found.placed_at_cuts, 1);
    }
}
