//! The whole method, from frames to segments: strain (§3.1), eq. (1), eq. (2), eq. (3),
//! the threshold ρ, Algorithm 1 and the merging of short segments (§3.2).

use std::cell::RefCell;
use std::collections::HashMap;
use std::time::{Duration, Instant};

use rayon::prelude::*;

use crate::descriptor::normalise::{Run, gaussian_normalise_run, population_std_of_run};
use crate::descriptor::rigid_parts::moves_as_rigid_parts;
use crate::descriptor::rotation::ReferenceRotations;
use crate::descriptor::strain::{ReferenceShape, StrainMatrix, frame_strains};
use crate::descriptor::{Descriptor, Kind};
use crate::dissimilarity::band::Band;
use crate::dissimilarity::frame::{FrameVectors, TileBounds};
use crate::dissimilarity::symmetric::SymmetricMatrix;
use crate::dissimilarity::within_segment::{within_segment_dissimilarity, within_segment_in_place};
use crate::error::{Error, Result};
use crate::mesh::{Positions, Topology};
use crate::params::{MatrixPath, ValidParams};
use crate::progress::{Progress, Silent, Stage};
use crate::segmenter::paper::algorithm1::{
    Segment, segment_by_reach, temporal_segmentation, without_windows,
};
use crate::segmenter::paper::merge::{merge_short_segments, merge_short_segments_by};
use crate::sequence::FrameSource;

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
    /// Eq. (1), and centring the frame vectors.
    pub normalise: Duration,
    /// Eq. (2): the dense D_f, or (banded) the all-pairs maximum.
    pub frame_dissimilarity: Duration,
    /// Eq. (3): the dense D_s, or the band of D_f and D_s below ρ.
    pub within_segment: Duration,
    /// Algorithm 1 and the merge of short segments.
    pub segmentation: Duration,
}

/// Everything the method computed for one sequence.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// Triangles whose reference area is (near) zero: strain 0 in every frame.
    pub degenerate_triangles: usize,
    /// M, the number of frames.
    pub frame_count: usize,
    /// N, the number of triangles.
    pub triangle_count: usize,
    /// Raw descriptor values: M frames × N · [`Descriptor::values_per_triangle`] (each
    /// frame's strains, then its rotation vectors, three components in radians per triangle,
    /// side by side); `None` unless
    /// [`ValidParams::keep_strains`].
    pub strains: Option<StrainMatrix>,
    /// δ of eq. (1) of the descriptor's first kind: given, or the population standard
    /// deviation of all its M × N values.
    pub sigma: f64,
    /// δ of eq. (1) per kind of the descriptor, in its order (the first is [`Self::sigma`]).
    pub sigmas: Vec<(Kind, f64)>,
    /// The path taken: [`MatrixPath::Dense`] or [`MatrixPath::Banded`].
    pub path: MatrixPath,
    /// D_f, eq. (2): M × M, kept as its upper triangle ([`SymmetricMatrix::into_square`]
    /// gives the full matrix); `None` unless [`ValidParams::keep_frame_dissimilarity`] and on
    /// the dense path.
    pub frame_dissimilarity: Option<SymmetricMatrix>,
    /// D_s, eq. (3): M × M (dense path only), kept as its upper triangle.
    pub within_segment: Option<SymmetricMatrix>,
    /// Number of D_s values the banded path kept (banded path only).
    pub band_values: Option<usize>,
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
    /// What a user should know about the result (for example, that nothing deformed).
    pub notices: Vec<String>,
}

impl Analysis {
    /// M, the number of frames.
    pub fn frames(&self) -> usize {
        self.frame_count
    }

    /// N, the number of triangles.
    pub fn triangles(&self) -> usize {
        self.triangle_count
    }

    /// The first frame of every segment, starting with 0.
    pub fn boundaries(&self) -> Vec<usize> {
        crate::segmenter::paper::algorithm1::boundaries(&self.segments)
    }
}

/// What the matrix stages hand back, on either path.
struct Matrices {
    frame_dissimilarity: Option<SymmetricMatrix>,
    within_segment: Option<SymmetricMatrix>,
    band_values: Option<usize>,
    max_dissimilarity: f64,
    rho: f64,
    unmerged: Vec<Segment>,
    segments: Vec<Segment>,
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
    analyse_reporting(source, reference, params, &Silent)
}

/// [`analyse`], telling `progress` how far the strains, D_f and band stages have got (see
/// [`crate::progress`]).
pub fn analyse_reporting(
    source: &dyn FrameSource,
    reference: &Reference,
    params: &ValidParams,
    progress: &dyn Progress,
) -> Result<Analysis> {
    let frames = frame_count(source)?;
    check_memory(frames, source.topology().triangle_count(), params)?;
    let clock = Instant::now();
    let (strains, degenerate) = strains_reporting(source, reference, params, progress)?;
    let strain_time = clock.elapsed();
    let mut analysis = analyse_strains_reporting(strains, params, progress);
    analysis.degenerate_triangles = degenerate;
    analysis.timings.strain = strain_time;
    Ok(analysis)
}

/// M, refusing an empty sequence.
fn frame_count(source: &dyn FrameSource) -> Result<usize> {
    match source.frame_count() {
        0 => Err(Error::NoFrames {
            path: "<input>".into(),
            hint: "the sequence is empty".to_owned(),
        }),
        frames => Ok(frames),
    }
}

/// The descriptors of every frame, Gaussian-normalised per kind (eq. 1): the frame vectors
/// s̄^p that D_f compares, M frames × (kinds · N) values.
#[derive(Debug, Clone)]
pub struct NormalisedDescriptors {
    /// The normalised values, M × (kinds · N).
    pub values: StrainMatrix,
    /// δ of eq. (1) per kind.
    pub sigmas: Vec<(Kind, f64)>,
    /// Notices of kinds below the rounding floor.
    pub notices: Vec<String>,
    /// Triangles with (near) zero reference area.
    pub degenerate_triangles: usize,
    /// With the strain descriptor, whether the mesh moves as rigid parts: its strain sees
    /// only a few seams ([`crate::descriptor::rigid_parts`]); false for the other descriptors.
    pub rigid_parts: bool,
    /// The kinds wholly below the rounding floor (their values zeroed), each with its
    /// largest magnitude before: what the floor's notices say.
    pub below_floor: Vec<(Kind, f32)>,
}

/// The first two stages of [`analyse`] (the descriptors and eq. 1), for segmenters that
/// work on the frame vectors themselves. Refuses, before reading a frame, descriptors that
/// would not fit in the memory budget.
pub fn normalised_descriptors(
    source: &dyn FrameSource,
    reference: &Reference,
    params: &ValidParams,
    progress: &dyn Progress,
) -> Result<NormalisedDescriptors> {
    let frames = frame_count(source)?;
    check_strain_memory(frames, source.topology().triangle_count(), params)?;
    let (strains, degenerate_triangles) = strains_reporting(source, reference, params, progress)?;
    let mut normalised = normalise_descriptors(strains, params);
    normalised.degenerate_triangles = degenerate_triangles;
    Ok(normalised)
}

/// Eq. (1) per kind on descriptors already measured ([`measure_strains`]), in place;
/// `degenerate_triangles` is left at 0.
pub fn normalise_descriptors(strains: StrainMatrix, params: &ValidParams) -> NormalisedDescriptors {
    // One frame strains against nothing but itself (or a rest mesh): not evidence of how
    // the mesh moves.
    let rigid_parts = params.descriptor() == Descriptor::Strain
        && strains.frames() > 1
        && moves_as_rigid_parts(&strains);
    let NormalisedKinds {
        values,
        sigmas,
        notices,
        below_floor,
    } = normalise_kinds(strains, params.descriptor().kinds(), params);
    NormalisedDescriptors {
        values,
        sigmas,
        notices,
        degenerate_triangles: 0,
        rigid_parts,
        below_floor,
    }
}

/// Refuses, before reading a frame, a run whose strains (4·M·N bytes, twice when they are
/// kept) or, on the dense path, matrices ([`ValidParams::dense_bytes`]: about
/// 4·M(M + 256) bytes, twice that with D_f kept) would exceed the memory budget (the budget
/// is what the dense matrices may take, as `--compute auto` reads it).
fn check_memory(frames: usize, triangles: usize, params: &ValidParams) -> Result<()> {
    check_strain_memory(frames, triangles, params)?;
    if params.matrix_path(frames) == MatrixPath::Dense {
        check_dense_matrices(
            frames,
            params,
            "use --compute banded (the same segments in memory ∝ M); --theta1 auto, \
             --heatmap, --matrices and --report need the dense matrices",
        )?;
    }
    Ok(())
}

/// Refuses the dense matrices `params` keep for M `frames` ([`ValidParams::dense_bytes`])
/// over the memory budget, naming them.
fn check_dense_matrices(frames: usize, params: &ValidParams, hint: &'static str) -> Result<()> {
    let what = if params.keep_frame_dissimilarity() {
        format!("the dense matrices D_f and D_s of {frames} frames (their upper triangles)")
    } else {
        format!("the dense matrix D_s of {frames} frames (its upper triangle)")
    };
    params.check_memory(what, params.dense_bytes(frames), hint)
}

/// Refuses the dense D_f and D_s of M `frames` (about 8·M(M + 256) bytes), the pictures'
/// matrices, over the memory budget, with `hint` saying what would fit. [`analyse`] checks what it computes
/// itself; a caller that computes the pictures' matrices after other work (the automatic
/// method's pictures) checks first.
pub fn check_dense_memory(frames: usize, params: &ValidParams, hint: &'static str) -> Result<()> {
    check_dense_matrices(frames, &params.dense_with_frame_dissimilarity(), hint)
}

/// Refuses strains (4·M·N bytes per value a triangle has, twice when they are kept) over
/// the budget.
fn check_strain_memory(frames: usize, triangles: usize, params: &ValidParams) -> Result<()> {
    let copies = if params.keep_strains() { 2 } else { 1 };
    let values = params.descriptor().values_per_triangle() as u128;
    let strains = 4 * copies * values * (frames as u128) * (triangles as u128);
    params.check_memory(
        format!("the strains of {frames} frames × {triangles} triangles"),
        strains,
        "fewer frames would fit (a lower --fps for a glTF, or a part of the sequence), or a \
         larger --memory-budget",
    )
}

/// The strains of every frame of `source` against `reference` (M × N), and the number of
/// degenerate triangles: the first stage of [`analyse`], alone.
pub fn measure_strains(
    source: &dyn FrameSource,
    reference: &Reference,
    params: &ValidParams,
) -> Result<(StrainMatrix, usize)> {
    strains_reporting(source, reference, params, &Silent)
}

/// [`measure_strains`], reporting [`Stage::Strains`] to `progress`.
fn strains_reporting(
    source: &dyn FrameSource,
    reference: &Reference,
    params: &ValidParams,
    progress: &dyn Progress,
) -> Result<(StrainMatrix, usize)> {
    let positions = reference_positions(source, reference)?;
    let shapes = ReferenceShapes::new(&positions, source.topology(), params);
    let strains = sequence_strains(source, &shapes, params, progress)?;
    Ok((strains, shapes.strain.degenerate_count()))
}

/// Runs the method from eq. (1) on, on strains already measured (M frames × N triangles,
/// M ≥ 1). `degenerate_triangles` is left at 0. Eq. (1) and the centring run in place on
/// `strains`' buffer, which is copied first only if the strains are to be kept.
pub fn analyse_strains(strains: StrainMatrix, params: &ValidParams) -> Analysis {
    analyse_strains_reporting(strains, params, &Silent)
}

/// [`analyse_strains`], reporting the D_f and band stages to `progress`.
fn analyse_strains_reporting(
    strains: StrainMatrix,
    params: &ValidParams,
    progress: &dyn Progress,
) -> Analysis {
    let kinds = params.descriptor().kinds();
    let (frames, triangles) = (
        strains.frames(),
        strains.triangles() / params.descriptor().values_per_triangle(),
    );
    let mut timings = Timings::default();
    let clock = Instant::now();
    let kept = params.keep_strains().then(|| strains.clone());
    let NormalisedKinds {
        values: normalised,
        sigmas,
        notices,
        ..
    } = normalise_kinds(strains, kinds, params);
    let sigma = sigmas.first().map_or(0.0, |&(_, sigma)| sigma);
    let vectors = FrameVectors::new(normalised);
    timings.normalise = clock.elapsed();

    let path = match params.matrix_path(frames) {
        MatrixPath::Banded => MatrixPath::Banded,
        _ => MatrixPath::Dense,
    };
    let matrices = match path {
        MatrixPath::Banded => banded(&vectors, params, &mut timings, progress),
        _ => dense(&vectors, params, &mut timings, progress),
    };
    Analysis {
        degenerate_triangles: 0,
        frame_count: frames,
        triangle_count: triangles,
        strains: kept,
        sigma,
        sigmas,
        path,
        frame_dissimilarity: matrices.frame_dissimilarity,
        within_segment: matrices.within_segment,
        band_values: matrices.band_values,
        max_dissimilarity: matrices.max_dissimilarity,
        rho: matrices.rho,
        unmerged: matrices.unmerged,
        segments: matrices.segments,
        timings,
        notices,
    }
}

/// Eq. (1) on each kind of the descriptor with its own δ (given for the first kind, else the
/// population standard deviation of that kind's values), after zeroing a kind that lies
/// wholly below the rounding floor; in place, each kind read where it lies in the frame
/// vectors ([`Run`]), never copied out; with the notices and the kinds below the floor.
fn normalise_kinds(
    mut values: StrainMatrix,
    kinds: &[Kind],
    params: &ValidParams,
) -> NormalisedKinds {
    let width = values.triangles();
    let mut sigmas = Vec::new();
    let mut below_floor = Vec::new();
    for (index, (run, &kind)) in kind_runs(width, kinds).iter().zip(kinds).enumerate() {
        let given = if index == 0 { params.sigma() } else { None };
        let (sigma, largest) = normalise_kind(values.as_mut_slice(), run, given, params);
        sigmas.push((kind, sigma));
        below_floor.extend(largest.map(|largest| (kind, largest)));
    }
    let notices = if values.frames() == 1 {
        // One frame has no motion to explain, so what the floor's notices say of rounding
        // and rigid motion would mislead; the sequence is one segment for want of another
        // frame.
        vec![ONE_FRAME_NOTICE.to_owned()]
    } else {
        floor_notices(&below_floor, kinds.len(), params.strain_floor())
    };
    NormalisedKinds {
        values,
        sigmas,
        notices,
        below_floor,
    }
}

/// What [`normalise_kinds`] gives: the fields of [`NormalisedDescriptors`] it computes.
struct NormalisedKinds {
    values: StrainMatrix,
    sigmas: Vec<(Kind, f64)>,
    notices: Vec<String>,
    below_floor: Vec<(Kind, f32)>,
}

/// The notice of an input of one frame, whatever the method: a glob or a folder that
/// matched one file is the likely mistake.
pub const ONE_FRAME_NOTICE: &str =
    "the input has one frame: there is nothing to compare it with, so it is one segment";

/// The rounding floor, δ and eq. (1) in place on one kind's values; the kind's largest
/// magnitude when it lies wholly below the floor.
fn normalise_kind(
    values: &mut [f32],
    run: &Run,
    given: Option<f64>,
    params: &ValidParams,
) -> (f64, Option<f32>) {
    // Values below the rounding floor are zeroed first, so that δ is then 0.
    let largest = below_the_rounding_floor(values, run, params);
    let sigma = given.unwrap_or_else(|| population_std_of_run(values, run));
    gaussian_normalise_run(values, run, sigma);
    (sigma, largest)
}

/// Where each kind's values lie in frame vectors of `width` values.
fn kind_runs(width: usize, kinds: &[Kind]) -> Vec<Run> {
    let per_triangle: usize = kinds.iter().map(|k| k.values_per_triangle()).sum();
    let triangles = width / per_triangle.max(1);
    let mut start = 0;
    kinds
        .iter()
        .map(|kind| {
            let run = start..start + triangles * kind.values_per_triangle();
            start = run.end;
            Run { width, run }
        })
        .collect()
}

/// When every value of a kind is below the floor that rounding explains
/// ([`ValidParams::strain_floor`]), sets them all to 0 (so δ = 0, every s̄ is 1 and the kind
/// contributes nothing to D_f; with no other kind the sequence is one segment) and returns
/// their largest magnitude, for the notice; otherwise leaves them.
fn below_the_rounding_floor(values: &mut [f32], run: &Run, params: &ValidParams) -> Option<f32> {
    let floor = params.strain_floor();
    let rows = || {
        values
            .par_chunks(run.width.max(1))
            .map(|row| &row[run.run.clone()])
    };
    // A deforming sequence has a value above the floor among its first rows: the search
    // stops there, instead of a maximum over every value (a quarter of a millisecond of
    // Face2's eq. 1). The largest is needed only when nothing reaches the floor.
    let reaches_floor = rows().any(|row| row.iter().any(|v| f64::from(v.abs()) >= floor));
    if run.run.is_empty() || values.is_empty() || reaches_floor {
        return None;
    }
    let largest = rows()
        .map(|row| row.iter().fold(0.0f32, |l, v| l.max(v.abs())))
        .reduce(|| 0.0, f32::max);
    // A mesh that does not move at all has exact zeros: nothing to zero, the same notice.
    if largest > 0.0 {
        values
            .par_chunks_mut(run.width.max(1))
            .for_each(|row| row[run.run.clone()].fill(0.0));
    }
    Some(largest)
}

/// The notices of the kinds wholly below the rounding `floor` (`below_floor`, each with its
/// largest magnitude), of a descriptor of `kinds` kinds: one per kind, or, when every kind
/// of two lies below it, one that says the mesh neither deforms nor turns.
fn floor_notices(below_floor: &[(Kind, f32)], kinds: usize, floor: f64) -> Vec<String> {
    let notice = match below_floor {
        [] => return Vec::new(),
        [(Kind::Strain, strain), (Kind::Rotation, rotation)] => {
            still_mesh_notice(*strain, *rotation, floor)
        }
        [(Kind::Strain, largest)] if kinds == 1 => format!(
            "no deformation: every strain is below {floor:e} ({}), which is rounding of a \
             rigid motion, not deformation; the sequence is one segment. Parts that move \
             rigidly are seen by --descriptor rotation or strain+rotation",
            largest_magnitude(*largest, "the largest is")
        ),
        [(Kind::Strain, largest)] => format!(
            "no deformation: every strain is below {floor:e} ({}), rounding of rigid motion; \
             the segments come from the rotation alone",
            largest_magnitude(*largest, "the largest is")
        ),
        [(Kind::Rotation, largest)] if kinds == 1 => format!(
            "no turning parts: every rotation is below {floor:e} rad ({}), rounding of a rigid \
             motion of the whole mesh; the sequence is one segment",
            largest_magnitude(*largest, "the largest component is")
        ),
        [(Kind::Rotation, largest), ..] => format!(
            "no turning parts: every rotation is below {floor:e} rad ({}); the segments come \
             from the strain alone",
            largest_magnitude(*largest, "the largest component is")
        ),
        [(Kind::Strain, _), ..] => unreachable!("a descriptor holds strain once, first"),
    };
    vec![notice]
}

/// The one notice of a mesh whose strains and rotations both lie below the rounding
/// `floor` (`strain` and `rotation` their largest magnitudes): it moves rigidly as a whole,
/// or not at all. With strain+rotation, and from the automatic method, whose test of rigid
/// parts (step 0) such a mesh passes, since none of its triangles strains.
pub fn still_mesh_notice(strain: f32, rotation: f32, floor: f64) -> String {
    format!(
        "no deformation and no turning parts: every strain is below {floor:e} ({}) and every \
         rotation below {floor:e} rad ({}), rounding of a rigid motion of the whole mesh, or \
         no motion at all; the sequence is one segment",
        largest_magnitude(strain, "the largest is"),
        largest_magnitude(rotation, "the largest component is")
    )
}

/// `the largest is 7.8e-16`, or `all are 0` for a mesh that does not move at all.
fn largest_magnitude(largest: f32, said: &str) -> String {
    if largest == 0.0 {
        "all are 0".to_owned()
    } else {
        format!("{said} {largest:.1e}")
    }
}

/// Eq. (2) and (3) as M × M matrices, then Algorithm 1 and the merge.
fn dense(
    vectors: &FrameVectors,
    params: &ValidParams,
    timings: &mut Timings,
    progress: &dyn Progress,
) -> Matrices {
    let frames = vectors.frames();
    let clock = Instant::now();
    let frame = vectors.dense_reporting(progress);
    timings.frame_dissimilarity = clock.elapsed();

    let clock = Instant::now();
    let (frame, within) = if params.keep_frame_dissimilarity() {
        let within = within_segment_dissimilarity(&frame);
        (Some(frame), within)
    } else {
        (None, within_segment_in_place(frame))
    };
    timings.within_segment = clock.elapsed();

    let clock = Instant::now();
    let max_dissimilarity = whole_sequence(&within);
    let (rho, unmerged, segments) = segment_dense(&within, params, frames);
    timings.segmentation = clock.elapsed();
    Matrices {
        frame_dissimilarity: frame,
        within_segment: Some(within),
        band_values: None,
        max_dissimilarity,
        rho,
        unmerged,
        segments,
    }
}

/// max D_s = D_s(0, M − 1), the whole sequence's window, which eq. (3) makes the maximum of
/// every D_f: one entry instead of a pass over M² (a test checks it equals that pass).
fn whole_sequence(within: &SymmetricMatrix) -> f64 {
    match within.size() {
        0 => 0.0,
        frames => within.get(0, frames - 1),
    }
}

/// ρ, Algorithm 1 and the merge on a dense D_s.
fn segment_dense(
    within: &SymmetricMatrix,
    params: &ValidParams,
    frames: usize,
) -> (f64, Vec<Segment>, Vec<Segment>) {
    let rho = params.theta1() * whole_sequence(within);
    let unmerged = temporal_segmentation(within, rho);
    let segments = merge_short_segments(unmerged.clone(), within, params.theta2() * frames as f64);
    (rho, unmerged, segments)
}

impl Analysis {
    /// The same analysis segmented with other θ1 and θ2, reusing its dense D_f and D_s
    /// (which do not depend on them); `None` on the banded path, which keeps no D_s.
    pub fn resegmented(mut self, params: &ValidParams) -> Option<Analysis> {
        let within = self.within_segment.as_ref()?;
        let clock = Instant::now();
        let (rho, unmerged, segments) = segment_dense(within, params, self.frames());
        self.rho = rho;
        self.unmerged = unmerged;
        self.segments = segments;
        self.timings.segmentation = clock.elapsed();
        Some(self)
    }
}

/// The all-pairs maximum by tiles, the band below ρ, then Algorithm 1 on the reaches and the
/// merge with D_s of merged segments computed from tiles on demand.
fn banded(
    vectors: &FrameVectors,
    params: &ValidParams,
    timings: &mut Timings,
    progress: &dyn Progress,
) -> Matrices {
    let frames = vectors.frames();
    let clock = Instant::now();
    let max_dissimilarity = vectors.max_dissimilarity_reporting(progress);
    let rho = params.theta1() * max_dissimilarity;
    timings.frame_dissimilarity = clock.elapsed();

    if let Some(whole) = without_windows(frames, rho) {
        return Matrices {
            frame_dissimilarity: None,
            within_segment: None,
            band_values: None,
            max_dissimilarity,
            rho,
            unmerged: whole.clone(),
            segments: whole,
        };
    }
    let clock = Instant::now();
    let band = Band::new_reporting(vectors, rho, progress);
    timings.within_segment = clock.elapsed();

    let clock = Instant::now();
    let bounds = TileBounds::new(vectors);
    // D_s of windows that are not at their start's reach, from tiles on demand, each once.
    let on_demand: RefCell<HashMap<(usize, usize), f64>> = RefCell::new(HashMap::new());
    let within = |p: usize, q: usize| {
        if q == band.reach()[p] {
            return band.within_at_reach(p);
        }
        *on_demand
            .borrow_mut()
            .entry((p, q))
            .or_insert_with(|| vectors.max_over_window(p, q, &bounds))
    };
    let unmerged = segment_by_reach(band.reach(), within);
    let mut merged_values: HashMap<(usize, usize), f64> = HashMap::new();
    let within_of = |s: Segment, merged: &HashMap<(usize, usize), f64>| {
        if s.end <= band.reach()[s.start] {
            within(s.start, s.end)
        } else {
            merged[&(s.start, s.end)]
        }
    };
    let segments = merge_short_segments_by(
        unmerged.clone(),
        params.theta2() * frames as f64,
        |left, right| {
            let cross = vectors.max_over_rectangle_bounded(
                left.start..left.end + 1,
                right.start..right.end + 1,
                &bounds,
            );
            let value = within_of(left, &merged_values)
                .max(within_of(right, &merged_values))
                .max(cross);
            merged_values.insert((left.start, right.end), value);
            value
        },
    );
    timings.segmentation = clock.elapsed();
    Matrices {
        frame_dissimilarity: None,
        within_segment: None,
        band_values: Some(band.stored_values()),
        max_dissimilarity,
        rho,
        unmerged,
        segments,
    }
}

fn reference_positions<'a>(
    source: &'a dyn FrameSource,
    reference: &'a Reference,
) -> Result<std::borrow::Cow<'a, [[f64; 3]]>> {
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
            source.frame(*index).map_err(|e| e.in_frame(*index))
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
            Ok(std::borrow::Cow::Borrowed(positions))
        }
    }
}

/// Every frame's strains, frames read and measured in parallel; the error reported is the
/// one of the earliest failing frame, whatever the thread count.
fn sequence_strains(
    source: &dyn FrameSource,
    shapes: &ReferenceShapes,
    params: &ValidParams,
    progress: &dyn Progress,
) -> Result<StrainMatrix> {
    let kinds = params.descriptor().kinds();
    let (frames, triangles) = (source.frame_count(), shapes.strain.triangle_count());
    progress.start(Stage::Strains, frames as u64);
    let topology = source.topology();
    let width = triangles * params.descriptor().values_per_triangle();
    let runs = kind_runs(width, kinds);
    let mut values = vec![0.0f32; frames * width];
    let outcomes: Vec<Result<()>> = values
        .par_chunks_mut(width.max(1))
        .enumerate()
        .map(|(index, row)| {
            let positions = source.frame(index).map_err(|e| e.in_frame(index))?;
            for (&kind, run) in kinds.iter().zip(&runs) {
                let part = &mut row[run.run.clone()];
                shapes.measure(kind, &positions, topology, params, index, part)?;
            }
            progress.advance(1);
            Ok(())
        })
        .collect();
    outcomes.into_iter().collect::<Result<()>>()?;
    Ok(StrainMatrix::from_frame_major(frames, width, values))
}

/// What the reference frame contributes to each kind of the descriptor.
struct ReferenceShapes {
    strain: ReferenceShape,
    rotation: Option<ReferenceRotations>,
}

impl ReferenceShapes {
    fn new(positions: &[[f64; 3]], topology: &Topology, params: &ValidParams) -> Self {
        let rotation = params.descriptor().kinds().contains(&Kind::Rotation);
        Self {
            strain: ReferenceShape::new(positions, topology),
            rotation: rotation.then(|| ReferenceRotations::new(positions, topology)),
        }
    }

    /// One frame's values of `kind` into `out` (N times its values per triangle).
    fn measure(
        &self,
        kind: Kind,
        positions: &[[f64; 3]],
        topology: &Topology,
        params: &ValidParams,
        frame: usize,
        out: &mut [f32],
    ) -> Result<()> {
        match (kind, &self.rotation) {
            (Kind::Rotation, Some(rotation)) => rotation
                .frame_rotations(positions, topology, out)
                .map_err(|triangle| Error::NonFiniteStrain { frame, triangle }),
            _ => frame_strains(
                &self.strain,
                positions,
                topology,
                params.strain(),
                frame,
                out,
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;
    use crate::progress::record::{Recorded, Report};
    use crate::synth::{SynthConfig, creature};

    /// The stages `params` reports on a 600-frame creature (3 blocks of frames), and the
    /// boundaries found with and without a receiver.
    fn reported(matrices: MatrixPath) -> (Vec<Report>, Vec<usize>, Vec<usize>) {
        let config = SynthConfig {
            frames: Some(600),
            triangles: Some(400),
            ..SynthConfig::default()
        };
        let animation = creature(&config);
        let params = Params {
            matrices,
            ..Params::default()
        }
        .validate()
        .unwrap();
        let recorded = Recorded::default();
        let reference = Reference::default();
        let seen = analyse_reporting(&animation.sequence, &reference, &params, &recorded);
        let silent = analyse(&animation.sequence, &reference, &params).unwrap();
        let stages = recorded.stages.into_inner().unwrap();
        (stages, seen.unwrap().boundaries(), silent.boundaries())
    }

    #[test]
    fn the_whole_sequence_window_is_the_largest_of_every_dissimilarity() {
        let animation = creature(&SynthConfig {
            frames: Some(300),
            ..SynthConfig::default()
        });
        let params = Params {
            keep_frame_dissimilarity: true,
            ..Params::default()
        }
        .validate()
        .unwrap();
        let analysis = analyse(&animation.sequence, &Reference::default(), &params).unwrap();
        let (frame, within) = (
            analysis.frame_dissimilarity.as_ref().unwrap(),
            analysis.within_segment.as_ref().unwrap(),
        );
        assert_eq!(whole_sequence(within), within.max());
        assert_eq!(whole_sequence(within), frame.max());
        assert_eq!(analysis.max_dissimilarity, frame.max());
        assert_eq!(whole_sequence(&SymmetricMatrix::zeros(0)), 0.0);
    }

    #[test]
    fn d_s_written_over_d_f_equals_d_s_beside_a_kept_d_f() {
        let animation = creature(&SynthConfig {
            frames: Some(400),
            ..SynthConfig::default()
        });
        let run = |keep: bool| {
            let params = Params {
                matrices: MatrixPath::Dense,
                keep_frame_dissimilarity: keep,
                ..Params::default()
            }
            .validate()
            .unwrap();
            analyse(&animation.sequence, &Reference::default(), &params).unwrap()
        };
        let (kept, over) = (run(true), run(false));
        assert!(kept.frame_dissimilarity.is_some() && over.frame_dissimilarity.is_none());
        assert_eq!(kept.within_segment, over.within_segment);
        assert_eq!(kept.segments, over.segments);
        assert_eq!(kept.rho, over.rho);
    }

    /// Regression: an input of one frame was one segment with notices of rounding and
    /// rigid motion ("no deformation … rounding of a rigid motion"), which a single frame
    /// cannot show. Now one notice says what happened, with every descriptor and reference.
    #[test]
    fn one_frame_is_one_segment_with_a_notice_that_says_so() {
        let creature = creature(&SynthConfig {
            frames: Some(20),
            triangles: Some(200),
            ..SynthConfig::default()
        })
        .sequence;
        let frames = creature.frames();
        let one =
            crate::sequence::Sequence::new(creature.topology().clone(), vec![frames[10].clone()])
                .unwrap();
        let rest = Reference::Mesh {
            name: "rest".to_owned(),
            positions: frames[0].clone(),
        };
        for descriptor in [
            Descriptor::Strain,
            Descriptor::Rotation,
            Descriptor::StrainAndRotation,
        ] {
            let params = Params {
                descriptor,
                ..Params::default()
            }
            .validate()
            .unwrap();
            for reference in [Reference::Frame(0), rest.clone()] {
                let analysis = analyse(&one, &reference, &params).unwrap();
                assert_eq!(analysis.boundaries(), vec![0]);
                assert_eq!(analysis.notices, vec![ONE_FRAME_NOTICE.to_owned()]);
            }
        }
        // Two frames are a sequence: no such notice.
        let two = crate::sequence::Sequence::new(creature.topology().clone(), frames[..2].to_vec())
            .unwrap();
        let params = Params::default().validate().unwrap();
        let analysis = analyse(&two, &Reference::Frame(0), &params).unwrap();
        assert!(analysis.notices.is_empty(), "{:?}", analysis.notices);
    }

    /// The synthetic creature's first pose turned rigidly through three phases (about z,
    /// then x, then back, with a drift), 90 frames.
    fn rigidly_turning_creature() -> crate::sequence::Sequence {
        let rest = creature(&SynthConfig::default()).sequence;
        let pose = rest.frames()[0].clone();
        let frames: Vec<Positions> = (0..90)
            .map(|t| {
                let angle = f64::from(t) * 0.05;
                let (sin, cos) = angle.sin_cos();
                pose.iter()
                    .map(|&[x, y, z]| match t / 30 {
                        0 => [cos * x - sin * y, sin * x + cos * y, z],
                        1 => [x, cos * y - sin * z, sin * y + cos * z + 0.1],
                        _ => [cos * x + sin * z, y - 2.0, -sin * x + cos * z],
                    })
                    .collect()
            })
            .collect();
        crate::sequence::Sequence::new(rest.topology().clone(), frames).unwrap()
    }

    /// Regression: with strain+rotation, a mesh that neither deformed nor turned got two
    /// notices that contradicted each other ("the segments come from the rotation alone",
    /// "… from the strain alone"); and a mesh that did not move at all (every strain exactly
    /// 0) got none. Now one notice says what the mesh does.
    #[test]
    fn a_mesh_that_neither_strains_nor_turns_gets_one_notice_that_says_so() {
        let params = |descriptor| {
            Params {
                descriptor,
                ..Params::default()
            }
            .validate()
            .unwrap()
        };
        let turning = rigidly_turning_creature();
        let both = analyse(
            &turning,
            &Reference::Frame(0),
            &params(Descriptor::StrainAndRotation),
        );
        let both = both.unwrap();
        assert_eq!(both.boundaries(), vec![0]);
        assert_eq!(both.notices.len(), 1, "{:?}", both.notices);
        assert!(both.notices[0].starts_with("no deformation and no turning parts: every strain"));
        // A triangle in the axes' planes that never moves: its strains and rotations are 0.
        let triangle = Topology {
            vertex_count: 3,
            triangles: vec![[0, 1, 2]],
        };
        let pose = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let still = crate::sequence::Sequence::new(triangle, vec![pose; 5]).unwrap();
        for descriptor in [
            Descriptor::Strain,
            Descriptor::Rotation,
            Descriptor::StrainAndRotation,
        ] {
            let analysis = analyse(&still, &Reference::Frame(0), &params(descriptor)).unwrap();
            assert_eq!(analysis.boundaries(), vec![0]);
            assert_eq!(analysis.notices.len(), 1, "{:?}", analysis.notices);
            assert!(
                analysis.notices[0].contains("(all are 0)"),
                "{:?}",
                analysis.notices
            );
        }
    }

    /// Regression: a mesh that only rotates rigidly has strains of ≈ 1e-16, δ of ≈ 1e-16,
    /// and eq. (1) turned that rounding into 5 segments. Now: one segment, and a notice.
    #[test]
    fn a_rigidly_rotating_mesh_is_one_segment_with_a_notice() {
        let sequence = rigidly_turning_creature();
        let params = Params::default().validate().unwrap();
        let analysis = analyse(&sequence, &Reference::default(), &params).unwrap();
        assert_eq!(analysis.boundaries(), vec![0]);
        assert_eq!(analysis.notices.len(), 1, "{:?}", analysis.notices);
        assert!(analysis.notices[0].contains("no deformation"));
        // With the check off, the rounding noise is what eq. (1) segments.
        let unchecked = Params {
            strain_floor: 0.0,
            theta2: 0.0,
            ..Params::default()
        };
        let noisy = analyse(
            &sequence,
            &Reference::default(),
            &unchecked.validate().unwrap(),
        );
        assert!(noisy.unwrap().boundaries().len() > 1);
    }

    #[test]
    fn dense_path_reports_every_frame_and_tile_once() {
        let (stages, seen, silent) = reported(MatrixPath::Dense);
        assert_eq!(
            stages,
            vec![
                (Stage::Strains, 600, 600),
                (Stage::FrameDissimilarity, 6, 6)
            ]
        );
        assert_eq!(seen, silent);
    }

    #[test]
    fn banded_path_reports_every_tile_and_block_once() {
        let (stages, seen, silent) = reported(MatrixPath::Banded);
        assert_eq!(
            stages,
            vec![
                (Stage::Strains, 600, 600),
                (Stage::FrameDissimilarity, 6, 6),
                (Stage::Band, 6, 6)
            ]
        );
        assert_eq!(seen, silent);
    }
}
