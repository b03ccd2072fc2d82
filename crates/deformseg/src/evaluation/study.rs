//! The study of automatic methods on the labelled corpus ([`super::corpus`]): every
//! method and descriptor on both splits, anything learned learned on development only.
//!
//! Per sequence and descriptor the expensive parts run once: the descriptors and eq. (1),
//! the θ1 sweep of the paper's method ([`super::fit_theta::sweep`], which gives its result at
//! every θ1), and the kernel segmenter's table of optimal partitions
//! ([`crate::segmenter::kernel::KernelTable`], which gives its result for every penalty).
//! Then:
//!
//! - the paper's method at θ1 = 0.8 (its default), at the unsupervised θ1 (`--theta1 auto`)
//!   and at the θ1 learned on the development split ([`super::fit_theta::fit`]);
//! - the kernel segmenter with a per-segment penalty β learned on the development split
//!   (the grid [`PENALTY_GRID`], the best mean over families), with the shipped β
//!   ([`crate::segmenter::kernel::penalty::LEARNED_PER_SEGMENT`]), and with the slope
//!   heuristic in both penalty shapes;
//! - the kernel segmenter with a per-segment penalty that is a function of each sequence's
//!   features, learned by max-margin interval regression on the development split
//!   ([`super::penalty_learning`]);
//! - the paper's method keeping the boundaries that persist across θ1 ∈ (0.2, 1]
//!   ([`crate::segmenter::paper::consensus`]), the persistence learned on development;
//! - the baselines with their defaults, on the same normalised descriptors.
//!
//! A family's figure is the mean F1 (± tolerance frames) of its sequences; a split's, the mean
//! of its families', so that no family outweighs another by its number of sequences.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;

use crate::descriptor::Descriptor;
use crate::descriptor::frame_speed::frame_speeds;
use crate::descriptor::rigid_parts::{DEFORMING_STRAIN, RIGID_PARTS_SHARE};
use crate::descriptor::strain::StrainMatrix;
use crate::error::Result;
use crate::evaluation::corpus::{Entry, Family, Split, corpus};
use crate::evaluation::fit_theta::{ThetaInterval, auto_theta1, fit, sweep};
use crate::evaluation::metrics::score;
use crate::evaluation::penalty_learning::{LearnedPenalty, at_beta, target_interval};
use crate::params::{Params, ValidParams};
use crate::pipeline::{Reference, analyse_strains, measure_strains, normalise_descriptors};
use crate::progress::{Progress, Silent, Stage};
use crate::segmenter::auto;
use crate::segmenter::baseline::{BaselineOptions, Features, Method};
use crate::segmenter::kernel::blend_placement::place_at_blend_middles;
use crate::segmenter::kernel::descriptor_choice::strain_is_stronger;
use crate::segmenter::kernel::embedding::Embedding;
use crate::segmenter::kernel::hold_edge_placement::place_beside_holds;
use crate::segmenter::kernel::hold_oscillation::split_holds_from_oscillations;
use crate::segmenter::kernel::penalty::{PathStep, PenalisedPath, Penalty};
use crate::segmenter::kernel::penalty_features::PenaltyFeatures;
use crate::segmenter::kernel::slope_heuristic::PenaltyShape;
use crate::segmenter::kernel::{
    KernelParams, KernelSegmentation, KernelTable, at_cuts, first_pass, in_chunks, segment,
    with_boundaries,
};
use crate::segmenter::paper::consensus::persistent_boundaries;
use crate::sequence::FrameSource;

/// The descriptors studied.
pub const DESCRIPTORS: [Descriptor; 3] = [
    Descriptor::Strain,
    Descriptor::Rotation,
    Descriptor::StrainAndRotation,
];

/// The per-segment penalties β (frames) tried on the development split.
pub const PENALTY_GRID: [f64; 10] = [0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0, 12.0, 16.0];

/// The kernel segmenter's embeddings studied.
pub const EMBEDDINGS: [Embedding; 2] = [Embedding::Descriptors, Embedding::Directions];

/// The transition ratios studied ([`crate::segmenter::kernel::transition`]).
pub const TRANSITION_RATIOS: [f64; 2] = [0.25, 0.5];

/// The penalties of one table: each β of the grid, then the slope heuristic's two shapes.
fn penalties() -> impl Iterator<Item = Penalty> {
    PENALTY_GRID
        .iter()
        .map(|&beta| Penalty::PerSegment(beta))
        .chain([
            Penalty::SlopeHeuristic(PenaltyShape::ArlotCelisseHarchaoui),
            Penalty::SlopeHeuristic(PenaltyShape::Lebarbier),
        ])
}

/// Penalties per (embedding, ratio) in [`Measured::kernel`].
const PER_TABLE: usize = PENALTY_GRID.len() + 2;

/// The index in [`Measured::kernel`] of an (embedding, ratio, penalty) triple.
fn kernel_index(embedding: usize, ratio: usize, penalty: usize) -> usize {
    (embedding * TRANSITION_RATIOS.len() + ratio) * PER_TABLE + penalty
}

/// The index of the shipped configuration, after the grid.
fn shipped_index() -> usize {
    EMBEDDINGS.len() * TRANSITION_RATIOS.len() * PER_TABLE
}

/// The index of the shipped configuration without its placement at rest.
fn without_rest_index() -> usize {
    shipped_index() + 1
}

/// The index of the shipped configuration on its first embedding (directions) for every
/// sequence, never switching to [`KernelParams::off_rest`].
fn one_embedding_index() -> usize {
    shipped_index() + 2
}

/// The index of the shipped configuration without step 10 (clips back to back not cut at
/// their cuts).
fn without_cuts_index() -> usize {
    shipped_index() + 3
}

/// The index of the shipped configuration without step 11 (no boundary moved to the middle
/// of a blend).
fn without_blends_index() -> usize {
    shipped_index() + 4
}

/// The index of the shipped configuration without step 12 (no segment split where an
/// oscillation begins or ends beside a hold).
fn without_holds_index() -> usize {
    shipped_index() + 5
}

/// The index of the shipped configuration without step 13 (no boundary placed from the edge
/// of the hold beside it).
fn without_hold_edges_index() -> usize {
    shipped_index() + 6
}

/// The index of the shipped configuration without step 5's drop (boundaries that do not
/// pay the penalty kept), last.
fn without_unpaid_index() -> usize {
    shipped_index() + 7
}

/// One embedding's table segmentations at the shipped penalty: with and without placement
/// at rest, each also keeping the boundaries that do not pay the penalty.
struct Whole {
    embedding: Embedding,
    placed: KernelSegmentation,
    unplaced: KernelSegmentation,
    /// `placed`, the boundaries that do not pay the penalty kept (step 5's drop left out).
    placed_keeping_unpaid: KernelSegmentation,
    /// `unplaced`, the boundaries that do not pay the penalty kept.
    unplaced_keeping_unpaid: KernelSegmentation,
}

impl Whole {
    /// The segmentations of `table` (of `values`) at `penalty`.
    fn of(
        embedding: Embedding,
        table: &KernelTable,
        values: &StrainMatrix,
        penalty: Penalty,
    ) -> Self {
        Whole {
            embedding,
            placed: table.segmentation(values, penalty),
            unplaced: table.segmentation_unplaced(values, penalty),
            placed_keeping_unpaid: table.segmentation_keeping_unpaid(values, penalty, true),
            unplaced_keeping_unpaid: table.segmentation_keeping_unpaid(values, penalty, false),
        }
    }
}

/// The range of θ1 over which boundaries must persist, (low, high].
pub const CONSENSUS_RANGE: (f64, f64) = (0.2, 1.0);

/// Frames by which a boundary at another θ1 still counts as the same boundary.
pub const CONSENSUS_TOLERANCE: usize = 2;

/// The persistences tried on the development split.
pub const PERSISTENCE_GRID: [f64; 9] = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9];

/// The baselines studied, with their defaults. PCA, PCA-both and PPCA, whose windowed
/// eigendecompositions take minutes on the corpus's longer sequences, are measured by the
/// synthetic suite instead (docs/results.md, above).
const BASELINES: [Method; 1] = [Method::Pelt];

/// What one sequence gave under one descriptor.
struct Measured {
    entry: usize,
    descriptor: Descriptor,
    /// With strain, whether the mesh moves as rigid parts (the shipped method then segments
    /// it on the rotation descriptor).
    rigid_parts: bool,
    frames: usize,
    truth: Vec<usize>,
    intervals: Vec<ThetaInterval>,
    /// Boundaries per (embedding, ratio, penalty) ([`kernel_index`]), then the shipped
    /// configuration's, then the shipped configuration's without placement at rest, then
    /// its on one embedding for every sequence, then its without step 10 (cuts), without
    /// step 11 (blends), without step 12 (holds beside oscillations), without step 13
    /// (boundaries beside holds) and without step 5's drop (unpaid boundaries kept)
    /// ([`shipped_runs`]).
    kernel: Vec<Vec<usize>>,
    /// Whether the shipped first pass's boundaries stand (they pass through rest), so that
    /// no second pass runs ([`first_pass`]); and whether they do without step 5's drop.
    first_pass_stands: [bool; 2],
    /// The shipped second pass alone ([`KernelParams::second_pass`]): its boundaries as
    /// shipped, without step 10 (cuts), without step 11 (blends), without step 12 (holds
    /// beside oscillations), without step 13 (boundaries beside holds) and without step 5's
    /// drop. What strain's shipped method takes from strain+rotation where its first pass
    /// does not stand ([`KernelParams::rotation_off_rest`]).
    second_pass: [Vec<usize>; 6],
    /// The strengths of [`Self::second_pass`]'s boundaries, row by row, on its kernel: what
    /// step 7's choice between strain and strain+rotation compares
    /// ([`crate::segmenter::kernel::descriptor_choice`]).
    second_pass_strengths: [Vec<f64>; 6],
    /// Per embedding: the sequence's features and its penalised path at the shipped
    /// transition ratio.
    paths: Vec<(PenaltyFeatures, PenalisedPath)>,
    baselines: Vec<Vec<usize>>,
}

/// One candidate's mean F1 per (split, family).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Candidate {
    /// What ran, with any learned value.
    pub label: String,
    /// The descriptor.
    pub descriptor: Descriptor,
    /// Mean F1 per split and family; absent where the family had no sequence.
    pub means: Vec<(Split, Family, f64)>,
}

impl Candidate {
    /// The mean F1 on `split` of `family`.
    pub fn mean(&self, split: Split, family: Family) -> Option<f64> {
        self.means
            .iter()
            .find(|(s, f, _)| *s == split && *f == family)
            .map(|m| m.2)
    }

    /// The mean over the families of `split` (each family counted once).
    pub fn split_mean(&self, split: Split) -> f64 {
        let values: Vec<f64> = self
            .means
            .iter()
            .filter(|(s, ..)| *s == split)
            .map(|m| m.2)
            .collect();
        values.iter().sum::<f64>() / values.len().max(1) as f64
    }
}

/// The automatic method's result on one validation sequence.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Detail {
    /// The sequence.
    pub name: String,
    /// Its family.
    pub family: Family,
    /// Frames.
    pub frames: usize,
    /// True segments.
    pub true_segments: usize,
    /// Segments found.
    pub found_segments: usize,
    /// F1.
    pub f1: f64,
}

/// Everything the study measured.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Study {
    /// Matching tolerance, frames.
    pub tolerance: usize,
    /// Sequences per split and family.
    pub counts: Vec<(Split, Family, usize)>,
    /// Entries left out because `../shared` is absent.
    pub skipped: Vec<String>,
    /// Every candidate on every descriptor.
    pub candidates: Vec<Candidate>,
    /// Per descriptor: the θ1 learned on the development split, and the kernel
    /// configuration with the best development mean.
    pub learned: Vec<(Descriptor, f64, String)>,
    /// Per descriptor and embedding: the penalty learned as a function of the features.
    pub penalty_models: Vec<(Descriptor, Embedding, LearnedPenalty)>,
    /// The shipped automatic method on each validation sequence, per descriptor.
    pub details: Vec<(Descriptor, Vec<Detail>)>,
    /// Seconds the study took.
    pub seconds: f64,
}

/// Runs the study on the whole corpus; `shared` is `../shared/data`.
pub fn run(shared: &Path, tolerance: usize, progress: &dyn Progress) -> Result<Study> {
    run_on(&corpus(), shared, tolerance, progress)
}

/// Runs the study on `entries`.
pub fn run_on(
    entries: &[Entry],
    shared: &Path,
    tolerance: usize,
    progress: &dyn Progress,
) -> Result<Study> {
    let clock = Instant::now();
    let jobs: Vec<(usize, Descriptor)> = (0..entries.len())
        .flat_map(|e| DESCRIPTORS.map(|d| (e, d)))
        .collect();
    progress.start(Stage::Sequences, jobs.len() as u64);
    let measured: Vec<Option<Measured>> = jobs
        .par_iter()
        .map(|&(entry, descriptor)| {
            let result = measure(entries, entry, descriptor, shared, tolerance);
            progress.advance(1);
            result
        })
        .collect::<Result<_>>()?;
    let skipped: Vec<String> = entries
        .iter()
        .enumerate()
        .filter(|(e, _)| !measured.iter().flatten().any(|m| m.entry == *e))
        .map(|(_, entry)| entry.name.clone())
        .collect();
    let measured: Vec<Measured> = measured.into_iter().flatten().collect();
    let mut counts = BTreeMap::new();
    for m in measured
        .iter()
        .filter(|m| m.descriptor == Descriptor::Strain)
    {
        let entry = &entries[m.entry];
        *counts.entry((entry.split, entry.family)).or_insert(0) += 1;
    }
    let mut candidates = Vec::new();
    let mut learned = Vec::new();
    let mut details = Vec::new();
    let mut penalty_models = Vec::new();
    for descriptor in DESCRIPTORS {
        let runs: Vec<&Measured> = measured
            .iter()
            .filter(|m| m.descriptor == descriptor)
            .collect();
        let theta1 = learn_theta(entries, &runs, tolerance);
        let table = |label: String, pick: &dyn Fn(&Measured) -> Vec<usize>| Candidate {
            label,
            descriptor,
            means: family_means(entries, &runs, tolerance, pick),
        };
        candidates.push(table("paper, θ1 = 0.8 (default)".into(), &|m| {
            at_theta(m, 0.8)
        }));
        candidates.push(table("paper, θ1 = auto".into(), &|m| {
            at_theta(m, auto_theta1(&m.intervals, m.frames))
        }));
        candidates.push(table(format!("paper, θ1 = {theta1} (learned)"), &|m| {
            at_theta(m, theta1)
        }));
        let mut best_kernel = (f64::NEG_INFINITY, String::new());
        for (e, embedding) in EMBEDDINGS.iter().enumerate() {
            let (ratio, beta, dev) = learn_kernel(entries, &runs, tolerance, e);
            let label = format!(
                "kernel on {}, β = {}, transition ratio {} (learned)",
                embedding.name(),
                PENALTY_GRID[beta],
                TRANSITION_RATIOS[ratio]
            );
            if dev > best_kernel.0 {
                best_kernel = (dev, label.clone());
            }
            candidates.push(table(label, &|m| {
                m.kernel[kernel_index(e, ratio, beta)].clone()
            }));
            for (offset, shape) in [(0, "ACH"), (1, "Lebarbier")] {
                let penalty = PENALTY_GRID.len() + offset;
                candidates.push(table(
                    format!("kernel on {}, slope heuristic ({shape})", embedding.name()),
                    &|m| m.kernel[kernel_index(e, 0, penalty)].clone(),
                ));
            }
        }
        for (e, embedding) in EMBEDDINGS.iter().enumerate() {
            let model = learn_penalty(entries, &runs, tolerance, e);
            candidates.push(table(
                format!(
                    "kernel on {}, β from ln M, noise and spread (interval regression), \
                     transition ratio {}",
                    embedding.name(),
                    KernelParams::for_descriptor(descriptor).transition_ratio
                ),
                &|m| at_beta(&m.paths[e].1, model.beta(&m.paths[e].0)),
            ));
            penalty_models.push((descriptor, *embedding, model));
        }
        let persistence = learn_persistence(entries, &runs, tolerance);
        candidates.push(table(
            format!(
                "paper, boundaries persisting over θ1 ∈ ({}, {}] at ≥ {persistence} \
                 (consensus, learned)",
                CONSENSUS_RANGE.0, CONSENSUS_RANGE.1
            ),
            &|m| consensus(m, persistence),
        ));
        learned.push((descriptor, theta1, best_kernel.1));
        // The shipped method segments a mesh of rigid parts asked for strain on the rotation,
        // and the second pass of any other sequence asked for strain on strain+rotation.
        let run_of = |m: &Measured, other: Descriptor| {
            measured
                .iter()
                .find(|r| r.entry == m.entry && r.descriptor == other)
                .expect("every sequence is measured with every descriptor")
        };
        // A row's boundaries where strain's second pass is taken from strain+rotation, or,
        // when `choosing`, from strain alone where its boundaries are the more strongly
        // supported (step 7's choice): the second pass alone, with or without cuts as the
        // row asks; none on one embedding.
        let turning_or_not = |m: &Measured, index: usize, choosing: bool| {
            let stands = m.first_pass_stands[usize::from(index == without_unpaid_index())];
            if descriptor != Descriptor::Strain || stands || index == one_embedding_index() {
                return None;
            }
            let both = run_of(m, Descriptor::StrainAndRotation);
            let row = match index {
                i if i == without_cuts_index() => 1,
                i if i == without_blends_index() => 2,
                i if i == without_holds_index() => 3,
                i if i == without_hold_edges_index() => 4,
                i if i == without_unpaid_index() => 5,
                _ => 0,
            };
            let strain_wins = choosing
                && strain_is_stronger(
                    &m.second_pass_strengths[row],
                    &both.second_pass_strengths[row],
                );
            let chosen = if strain_wins { m } else { both };
            Some(chosen.second_pass[row].clone())
        };
        let turning = |m: &Measured, index: usize| turning_or_not(m, index, true);
        // The row on the descriptor asked for, the rotation for a mesh of rigid parts.
        let strain_alone = |m: &Measured, index: usize| {
            let source = if m.rigid_parts {
                run_of(m, Descriptor::Rotation)
            } else {
                m
            };
            source.kernel[index].clone()
        };
        let shipped_run = |m: &Measured, index: usize| {
            let turned = (!m.rigid_parts).then(|| turning(m, index)).flatten();
            turned.unwrap_or_else(|| strain_alone(m, index))
        };
        candidates.push(table("auto, as shipped".into(), &|m| {
            shipped_run(m, shipped_index())
        }));
        candidates.push(table(
            "auto, as shipped but no boundary placed at rest".into(),
            &|m| shipped_run(m, without_rest_index()),
        ));
        candidates.push(table(
            format!(
                "auto, as shipped but on {} for every sequence",
                KernelParams::default().embedding.name()
            ),
            &|m| shipped_run(m, one_embedding_index()),
        ));
        candidates.push(table(
            "auto, as shipped but clips back to back not cut at their cuts".into(),
            &|m| shipped_run(m, without_cuts_index()),
        ));
        candidates.push(table(
            "auto, as shipped but no boundary moved to the middle of a blend".into(),
            &|m| shipped_run(m, without_blends_index()),
        ));
        candidates.push(table(
            "auto, as shipped but no segment split beside an oscillation".into(),
            &|m| shipped_run(m, without_holds_index()),
        ));
        candidates.push(table(
            "auto, as shipped but no boundary placed from the edge of a hold".into(),
            &|m| shipped_run(m, without_hold_edges_index()),
        ));
        candidates.push(table(
            "auto, as shipped but boundaries that do not pay the penalty kept".into(),
            &|m| shipped_run(m, without_unpaid_index()),
        ));
        if descriptor == Descriptor::Strain {
            candidates.push(table(
                "auto, as shipped but on strain for meshes of rigid parts too".into(),
                &|m| {
                    turning(m, shipped_index()).unwrap_or_else(|| m.kernel[shipped_index()].clone())
                },
            ));
            candidates.push(table(
                "auto, as shipped but the second pass on strain alone".into(),
                &|m| strain_alone(m, shipped_index()),
            ));
            candidates.push(table(
                "auto, as shipped but the second pass on strain+rotation, never strain alone"
                    .into(),
                &|m| {
                    let turned = (!m.rigid_parts)
                        .then(|| turning_or_not(m, shipped_index(), false))
                        .flatten();
                    turned.unwrap_or_else(|| strain_alone(m, shipped_index()))
                },
            ));
        }
        for (b, method) in BASELINES.iter().enumerate() {
            candidates.push(table(format!("{} (defaults)", method.name()), &|m| {
                m.baselines[b].clone()
            }));
        }
        details.push((
            descriptor,
            runs.iter()
                .filter(|m| entries[m.entry].split == Split::Validation)
                .map(|m| {
                    let found = &shipped_run(m, shipped_index());
                    Detail {
                        name: entries[m.entry].name.clone(),
                        family: entries[m.entry].family,
                        frames: m.frames,
                        true_segments: m.truth.len(),
                        found_segments: found.len(),
                        f1: score(found, &m.truth, m.frames, tolerance).f1,
                    }
                })
                .collect(),
        ));
    }
    Ok(Study {
        tolerance,
        counts: counts.into_iter().map(|((s, f), n)| (s, f, n)).collect(),
        skipped,
        candidates,
        learned,
        penalty_models,
        details,
        seconds: clock.elapsed().as_secs_f64(),
    })
}

/// The paper's boundaries at `theta1`, from the sweep.
fn at_theta(measured: &Measured, theta1: f64) -> Vec<usize> {
    measured
        .intervals
        .iter()
        .find(|i| theta1 > i.low && theta1 <= i.high)
        .map_or_else(|| vec![0], |i| i.boundaries.clone())
}

/// Everything about one sequence under one descriptor; `None` when it needs the shared data
/// and that is absent.
fn measure(
    entries: &[Entry],
    entry: usize,
    descriptor: Descriptor,
    shared: &Path,
    tolerance: usize,
) -> Result<Option<Measured>> {
    let Some(opened) = entries[entry].open(shared)? else {
        return Ok(None);
    };
    let source = opened.source.as_ref();
    let frames = source.frame_count();
    let params = Params {
        descriptor,
        ..Params::default()
    }
    .validate()?
    .dense();
    let (strains, _) = measure_strains(source, &Reference::Frame(0), &params)?;
    let analysis = analyse_strains(strains.clone(), &params);
    let within = analysis.within_segment.expect("the dense path keeps D_s");
    let intervals = sweep(&within, params.theta2() * frames as f64);
    drop(within);
    let normalised = normalise_descriptors(strains, &params);
    let rigid_parts = normalised.rigid_parts;
    let normalised = normalised.values;
    let shipped_params = KernelParams::for_descriptor(descriptor);
    // The first pass's embedding is measured on smoothed frames, as `auto::segment` measures
    // it ([`KernelParams::smoothing_passes`]); the other on the frames as they are.
    let smoothed = smoothed_descriptors(source, &params, shipped_params.smoothing_passes)?;
    let speeds = frame_speeds(source, &Silent)?;
    let passes = Passes {
        first: smoothed.as_ref().unwrap_or(&normalised),
        second: &normalised,
        speeds: &speeds,
    };
    let mut kernel = Vec::new();
    let mut paths = Vec::new();
    // Per embedding, the shipped penalty's segmentation with and without placement at rest,
    // when the shipped method runs through one table: no second DP for it.
    let mut whole = Vec::new();
    for embedding in EMBEDDINGS {
        let kernel_params = KernelParams {
            embedding,
            ..shipped_params
        };
        let values = passes.of(embedding, &shipped_params);
        let table = KernelTable::new(values, &kernel_params);
        paths.push((
            table.features(),
            table.penalised_path(values, shipped_params.transition_ratio),
        ));
        for ratio in TRANSITION_RATIOS {
            for penalty in penalties() {
                kernel.push(table.segmentation_with(values, penalty, ratio).boundaries);
            }
        }
        if !in_chunks(frames, &shipped_params) {
            let penalty = shipped_params.penalty_on(embedding);
            whole.push(Whole::of(embedding, &table, values, penalty));
        }
    }
    kernel.extend(shipped_runs(&passes, &shipped_params, &whole));
    let SecondPass {
        stands: first_pass_stands,
        boundaries: second_pass,
        strengths: second_pass_strengths,
    } = second_pass_alone(
        &passes,
        &shipped_params,
        &whole,
        matches!(
            descriptor,
            Descriptor::Strain | Descriptor::StrainAndRotation
        ),
    );
    drop(smoothed);
    let features = Features::from_normalised(&normalised);
    let baselines = BASELINES
        .iter()
        .map(|method| {
            method
                .run_baseline(&features, &BaselineOptions::default(), tolerance)
                .expect("a baseline")
        })
        .collect();
    Ok(Some(Measured {
        entry,
        descriptor,
        rigid_parts,
        frames,
        truth: opened.truth,
        intervals,
        kernel,
        first_pass_stands,
        second_pass,
        second_pass_strengths,
        paths,
        baselines,
    }))
}

/// The normalised descriptors of `source`'s frames smoothed by `passes` passes, as the
/// shipped first pass reads them ([`auto::smoothed_descriptors`]); `None` for 0 passes.
fn smoothed_descriptors(
    source: &dyn FrameSource,
    params: &ValidParams,
    passes: usize,
) -> Result<Option<StrainMatrix>> {
    if passes == 0 {
        return Ok(None);
    }
    let measured =
        auto::smoothed_descriptors(source, &Reference::Frame(0), params, passes, &Silent)?;
    Ok(Some(measured.values))
}

/// The frame vectors each pass of the shipped method reads: the first pass's from smoothed
/// frames ([`KernelParams::smoothing_passes`]), the second's from the frames as they are.
struct Passes<'a> {
    first: &'a StrainMatrix,
    second: &'a StrainMatrix,
    /// The frames' speeds ([`frame_speeds`]), for steps 11–13.
    speeds: &'a [f64],
}

impl Passes<'_> {
    /// The frame vectors of the pass on `embedding`: the first's for the shipped first
    /// embedding, else the second's.
    fn of(&self, embedding: Embedding, shipped: &KernelParams) -> &StrainMatrix {
        if embedding == shipped.embedding {
            self.first
        } else {
            self.second
        }
    }

    /// What `auto::segment` finds with `params` once its descriptors are measured: the first
    /// pass on [`Self::first`], and when its boundaries do not stand, the second on
    /// [`Self::second`].
    fn segment(&self, params: &KernelParams) -> Vec<usize> {
        match first_pass(self.first, params) {
            Ok(found) => found.boundaries,
            Err(second) => {
                let found = segment(self.second, &second);
                if found.clips_back_to_back {
                    found.boundaries
                } else {
                    self.on_speeds(&second, &found.boundaries, false)
                }
            }
        }
    }

    /// `boundaries` after step 10 (the cuts of clips back to back), on the frame vectors of
    /// the pass that found them (the first when `from_first`), and when they are not cuts,
    /// after steps 11–13 ([`Self::on_speeds`]).
    fn with_cuts(
        &self,
        params: &KernelParams,
        boundaries: &[usize],
        from_first: bool,
    ) -> Vec<usize> {
        let values = if from_first { self.first } else { self.second };
        at_cuts(values, params, boundaries)
            .unwrap_or_else(|| self.on_speeds(params, boundaries, from_first))
    }

    /// `boundaries` after the steps on the frames' speeds: a second pass's (not
    /// `from_first`) moved to the middles of the blends they lie in, when `params` ask for
    /// it ([`KernelParams::blend_placement`]), then its segments that hold and oscillate
    /// split ([`KernelParams::hold_oscillation`]), then its boundaries beside a hold placed
    /// from the hold's edge ([`KernelParams::hold_edge_placement`]), as `auto::segment` does.
    fn on_speeds(
        &self,
        params: &KernelParams,
        boundaries: &[usize],
        from_first: bool,
    ) -> Vec<usize> {
        if from_first {
            return boundaries.to_vec();
        }
        let placed = if params.blend_placement && boundaries.len() >= 2 {
            place_at_blend_middles(boundaries, self.speeds).0
        } else {
            boundaries.to_vec()
        };
        let split = if params.hold_oscillation {
            split_holds_from_oscillations(&placed, self.speeds).0
        } else {
            placed
        };
        if params.hold_edge_placement && split.len() >= 2 {
            place_beside_holds(&split, self.speeds).0
        } else {
            split
        }
    }
}

/// The shipped second pass alone ([`second_pass_alone`]): whether the first pass stands
/// (as shipped, and without step 5's drop), the second's boundaries as shipped, without
/// step 10, without step 11, without step 12, without step 13 and without step 5's drop,
/// and their strengths on the second pass's kernel.
struct SecondPass {
    stands: [bool; 2],
    boundaries: [Vec<usize>; 6],
    strengths: [Vec<f64>; 6],
}

/// Whether the shipped first pass stands (as shipped, and without step 5's drop), and the
/// shipped second pass's boundaries alone as shipped, without step 10, without step 11,
/// without step 12, without step 13 and without step 5's drop
/// ([`Measured::second_pass`]), with their
/// strengths when `reads_strengths` ([`Measured::second_pass_strengths`]; empty otherwise):
/// from the tables' `whole` segmentations, or by [`first_pass`] and [`segment`] when the
/// sequence is taken in chunks.
fn second_pass_alone(
    passes: &Passes,
    shipped: &KernelParams,
    whole: &[Whole],
    reads_strengths: bool,
) -> SecondPass {
    let Some(second) = shipped.second_pass() else {
        return SecondPass {
            stands: [true; 2],
            boundaries: Default::default(),
            strengths: Default::default(),
        };
    };
    let keeping_unpaid = |params: &KernelParams| KernelParams {
        unpaid_boundaries: false,
        ..*params
    };
    let of = |embedding: Embedding| whole.iter().find(|w| w.embedding == embedding);
    let (stands, found, found_keeping_unpaid) = match (of(shipped.embedding), of(second.embedding))
    {
        (Some(first), Some(again)) => (
            [
                first.placed.through_rest,
                first.placed_keeping_unpaid.through_rest,
            ],
            again.unplaced.clone(),
            again.unplaced_keeping_unpaid.clone(),
        ),
        _ => {
            let without_cuts = KernelParams {
                clips_at_cuts: false,
                ..second
            };
            let stands = [
                first_pass(passes.first, shipped).is_ok(),
                first_pass(passes.first, &keeping_unpaid(shipped)).is_ok(),
            ];
            (
                stands,
                segment(passes.second, &without_cuts),
                segment(passes.second, &keeping_unpaid(&without_cuts)),
            )
        }
    };
    let without_blends = KernelParams {
        blend_placement: false,
        ..second
    };
    let without_holds = |params: &KernelParams| KernelParams {
        hold_oscillation: false,
        ..*params
    };
    let without_hold_edges = |params: &KernelParams| KernelParams {
        hold_edge_placement: false,
        ..*params
    };
    let before_holds = |params: &KernelParams| without_hold_edges(&without_holds(params));
    let rows = |second: &KernelParams, without_blends: &KernelParams| {
        [
            passes.with_cuts(second, &found.boundaries, false),
            passes.on_speeds(second, &found.boundaries, false),
            passes.with_cuts(without_blends, &found.boundaries, false),
            passes.with_cuts(&without_holds(second), &found.boundaries, false),
            passes.with_cuts(&without_hold_edges(second), &found.boundaries, false),
            passes.with_cuts(second, &found_keeping_unpaid.boundaries, false),
        ]
    };
    let boundaries = rows(&second, &without_blends);
    // Step 7's choice between strain and strain+rotation reads their strengths before steps
    // 12 and 13 (`auto::segment`'s strengths of the same boundaries, on the same kernel); no
    // other descriptor's are read.
    let strengths = if reads_strengths {
        let before = rows(&before_holds(&second), &before_holds(&without_blends));
        // The last row's boundaries are found keeping the unpaid ones.
        std::array::from_fn(|row| {
            let found = if row == 5 {
                &found_keeping_unpaid
            } else {
                &found
            };
            with_boundaries(passes.second, &second, found.clone(), before[row].clone()).strengths
        })
    } else {
        Default::default()
    };
    SecondPass {
        stands,
        boundaries,
        strengths,
    }
}

/// The shipped method's boundaries, without placement at rest, on its first embedding for
/// every sequence, without step 10, without step 11, without step 12, without step 13 and
/// without step 5's drop (the last eight rows of [`Measured::kernel`]): composed from the
/// tables' `whole` segmentations as `auto::segment` composes them, or by its two passes
/// themselves ([`Passes::segment`]) when it takes the sequence in chunks.
fn shipped_runs(passes: &Passes, shipped: &KernelParams, whole: &[Whole]) -> [Vec<usize>; 8] {
    let one_embedding = KernelParams {
        off_rest: None,
        ..*shipped
    };
    let without_cuts = KernelParams {
        clips_at_cuts: false,
        ..*shipped
    };
    let without_blends = KernelParams {
        blend_placement: false,
        ..*shipped
    };
    let without_holds = KernelParams {
        hold_oscillation: false,
        ..*shipped
    };
    let without_hold_edges = KernelParams {
        hold_edge_placement: false,
        ..*shipped
    };
    let without_unpaid = KernelParams {
        unpaid_boundaries: false,
        ..*shipped
    };
    if whole.is_empty() {
        let without_rest = KernelParams {
            rest_placement: false,
            ..*shipped
        };
        return [
            shipped,
            &without_rest,
            &one_embedding,
            &without_cuts,
            &without_blends,
            &without_holds,
            &without_hold_edges,
            &without_unpaid,
        ]
        .map(|params| passes.segment(params));
    }
    let ([placed, unplaced, one], from_first) = composed(shipped, whole);
    let (kept, kept_from_first) = composed_keeping_unpaid(shipped, whole);
    [
        passes.with_cuts(shipped, &placed, from_first),
        passes.with_cuts(shipped, &unplaced, from_first),
        passes.with_cuts(shipped, &one, true),
        passes.on_speeds(shipped, &placed, from_first),
        passes.with_cuts(&without_blends, &placed, from_first),
        passes.with_cuts(&without_holds, &placed, from_first),
        passes.with_cuts(&without_hold_edges, &placed, from_first),
        passes.with_cuts(&without_unpaid, &kept, kept_from_first),
    ]
}

/// The shipped method's boundaries before step 10 (cuts), without placement at rest, and on
/// its first embedding for every sequence, composed from the tables' `whole` segmentations;
/// and whether the first two are the first pass's.
fn composed(shipped: &KernelParams, whole: &[Whole]) -> ([Vec<usize>; 3], bool) {
    let of = |embedding: Embedding| embedding_of(whole, embedding);
    let Whole {
        placed, unplaced, ..
    } = of(shipped.embedding);
    match shipped.second_pass() {
        Some(other) if !placed.through_rest => {
            let again = &of(other.embedding).unplaced;
            let rows = [
                again.boundaries.clone(),
                again.boundaries.clone(),
                placed.boundaries.clone(),
            ];
            (rows, false)
        }
        _ => {
            let rows = [
                placed.boundaries.clone(),
                unplaced.boundaries.clone(),
                placed.boundaries.clone(),
            ];
            (rows, true)
        }
    }
}

/// [`composed`]'s first row keeping the boundaries that do not pay the penalty (step 5's
/// drop left out), and whether it is the first pass's.
fn composed_keeping_unpaid(shipped: &KernelParams, whole: &[Whole]) -> (Vec<usize>, bool) {
    let first = &embedding_of(whole, shipped.embedding).placed_keeping_unpaid;
    match shipped.second_pass() {
        Some(other) if !first.through_rest => {
            let again = &embedding_of(whole, other.embedding).unplaced_keeping_unpaid;
            (again.boundaries.clone(), false)
        }
        _ => (first.boundaries.clone(), true),
    }
}

/// The segmentations of `embedding` in `whole`.
fn embedding_of(whole: &[Whole], embedding: Embedding) -> &Whole {
    whole
        .iter()
        .find(|w| w.embedding == embedding)
        .expect("every embedding has its table")
}

/// A sentence on what `--method auto` ships per descriptor ([`KernelParams::for_descriptor`]).
fn shipped_settings() -> String {
    let each: Vec<String> = DESCRIPTORS
        .iter()
        .map(|&descriptor| {
            let shipped = KernelParams::for_descriptor(descriptor);
            let beta = |penalty: Penalty| match penalty {
                Penalty::PerSegment(beta) => format!("β = {beta}"),
                other => other.name(),
            };
            let second = shipped.second_pass().map_or(String::new(), |second| {
                format!(
                    ", then off rest on {} with {}",
                    second.embedding.name(),
                    beta(second.penalty)
                )
            });
            format!(
                "{}: on {} with {}{second}, transition ratio {}",
                descriptor.name(),
                shipped.embedding.name(),
                beta(shipped.penalty),
                shipped.transition_ratio
            )
        })
        .collect();
    format!(
        "\nShipped as `--method auto` (each chosen on development): {}. A mesh of rigid parts \
         (fewer than {:.0} % of its triangles ever strain by more than {}) asked for strain by default is \
         segmented on the rotation, with the rotation's settings; any other sequence asked for \
         strain by default whose boundaries on directions do not pass through rest has its second \
         pass on strain+rotation, with strain+rotation's settings.\n",
        each.join("; "),
        100.0 * RIGID_PARTS_SHARE,
        DEFORMING_STRAIN
    )
}

/// The development split of `runs`.
fn development<'a>(entries: &[Entry], runs: &[&'a Measured]) -> Vec<&'a Measured> {
    runs.iter()
        .copied()
        .filter(|m| entries[m.entry].split == Split::Development)
        .collect()
}

/// The θ1 with the best development mean F1 ([`fit`]).
fn learn_theta(entries: &[Entry], runs: &[&Measured], tolerance: usize) -> f64 {
    let sequences: Vec<(Vec<ThetaInterval>, Vec<usize>, usize)> = development(entries, runs)
        .iter()
        .map(|m| (m.intervals.clone(), m.truth.clone(), m.frames))
        .collect();
    if sequences.is_empty() {
        0.8
    } else {
        fit(&sequences, tolerance).theta1
    }
}

/// For one embedding: the (ratio, β) indices with the best development mean of family
/// means, and that mean; on a tie the earlier (smaller ratio, smaller β).
fn learn_kernel(
    entries: &[Entry],
    runs: &[&Measured],
    tolerance: usize,
    embedding: usize,
) -> (usize, usize, f64) {
    let development = development(entries, runs);
    let mut best = (0, 0, f64::NEG_INFINITY);
    for ratio in 0..TRANSITION_RATIOS.len() {
        for beta in 0..PENALTY_GRID.len() {
            let index = kernel_index(embedding, ratio, beta);
            let means = family_means(entries, &development, tolerance, &|m| {
                m.kernel[index].clone()
            });
            let mean = means.iter().map(|m| m.2).sum::<f64>() / means.len().max(1) as f64;
            if mean > best.2 {
                best = (ratio, beta, mean);
            }
        }
    }
    best
}

/// The penalty as a function of the features, fitted on the development split's target
/// intervals for `embedding`.
fn learn_penalty(
    entries: &[Entry],
    runs: &[&Measured],
    tolerance: usize,
    embedding: usize,
) -> LearnedPenalty {
    let samples: Vec<_> = development(entries, runs)
        .iter()
        .map(|m| {
            let (features, path) = &m.paths[embedding];
            let scored: Vec<(PathStep, f64)> = path
                .iter()
                .map(|(step, found)| (*step, score(found, &m.truth, m.frames, tolerance).f1))
                .collect();
            (*features, target_interval(&scored))
        })
        .collect();
    LearnedPenalty::fit(&samples)
}

/// The paper's boundaries that persist over [`CONSENSUS_RANGE`] at `persistence`.
fn consensus(measured: &Measured, persistence: f64) -> Vec<usize> {
    let (low, high) = CONSENSUS_RANGE;
    let scales: Vec<(f64, &[usize])> = measured
        .intervals
        .iter()
        .map(|i| {
            (
                (i.high.min(high) - i.low.max(low)).max(0.0),
                i.boundaries.as_slice(),
            )
        })
        .filter(|s| s.0 > 0.0)
        .collect();
    persistent_boundaries(&scales, CONSENSUS_TOLERANCE, persistence)
}

/// The persistence of [`PERSISTENCE_GRID`] with the best development mean of family means;
/// on a tie the smaller.
fn learn_persistence(entries: &[Entry], runs: &[&Measured], tolerance: usize) -> f64 {
    let development = development(entries, runs);
    let mut best = (PERSISTENCE_GRID[0], f64::NEG_INFINITY);
    for persistence in PERSISTENCE_GRID {
        let means = family_means(entries, &development, tolerance, &|m| {
            consensus(m, persistence)
        });
        let mean = means.iter().map(|m| m.2).sum::<f64>() / means.len().max(1) as f64;
        if mean > best.1 {
            best = (persistence, mean);
        }
    }
    best.0
}

/// Mean F1 per (split, family) of the boundaries `pick` gives.
fn family_means(
    entries: &[Entry],
    runs: &[&Measured],
    tolerance: usize,
    pick: &dyn Fn(&Measured) -> Vec<usize>,
) -> Vec<(Split, Family, f64)> {
    let mut sums: BTreeMap<(Split, Family), (f64, usize)> = BTreeMap::new();
    for m in runs {
        let entry = &entries[m.entry];
        let f1 = score(&pick(m), &m.truth, m.frames, tolerance).f1;
        let slot = sums.entry((entry.split, entry.family)).or_insert((0.0, 0));
        slot.0 += f1;
        slot.1 += 1;
    }
    sums.into_iter()
        .map(|((s, f), (sum, n))| (s, f, sum / n as f64))
        .collect()
}

impl Study {
    /// The study as Markdown, for docs/results.md.
    pub fn to_markdown(&self) -> String {
        let mut out = String::new();
        out += "## Automatic methods on the labelled corpus\n\n";
        out += &format!(
            "Mean F1 at ±{} frames per family (`deformseg evaluate --suite`, {:.0} s). \
             Development: where θ1 and β are learned. Validation: other seeds and scripts, \
             never used to choose anything; its figures are the ones to quote. (The 21 \
             sequences of the synthetic suite above come from the development split's \
             generator, so its `auto` row is no validation figure.)\n\n",
            self.tolerance, self.seconds
        );
        out += "| split | family | sequences |\n|---|---|---:|\n";
        for (split, family, n) in &self.counts {
            out += &format!("| {} | {} | {n} |\n", split_name(*split), family.name());
        }
        if !self.skipped.is_empty() {
            out += &format!(
                "\nSkipped (no `../shared/data`): {}.\n",
                self.skipped.join("; ")
            );
        }
        out += "\nLearned on development: ";
        out += &self
            .learned
            .iter()
            .map(|(d, theta, kernel)| format!("{}: θ1 {theta}, {kernel}", d.name()))
            .collect::<Vec<_>>()
            .join("; ");
        out += ".\n";
        out += &shipped_settings();
        if !self.penalty_models.is_empty() {
            out += "\nPenalties learned as functions of the features (ln β = b + Σ w_i (x_i − \
                    mean_i) / sd_i over x = ln M, ln noise, ln spread; max-margin interval \
                    regression on development):\n\n";
            out += "| descriptor | embedding | b | w (ln M, ln noise, ln spread) | means | sds |\n";
            out += "|---|---|---:|---|---|---|\n";
            let triple = |v: [f64; 3]| format!("{:.3}, {:.3}, {:.3}", v[0], v[1], v[2]);
            for (descriptor, embedding, model) in &self.penalty_models {
                out += &format!(
                    "| {} | {} | {:.3} | {} | {} | {} |\n",
                    descriptor.name(),
                    embedding.name(),
                    model.intercept,
                    triple(model.weights),
                    triple(model.mean),
                    triple(model.scale)
                );
            }
        }
        for split in [Split::Validation, Split::Development] {
            out += &format!("\n### {}\n\n", split_name(split));
            let families: Vec<Family> = Family::ALL
                .into_iter()
                .filter(|f| self.candidates.iter().any(|c| c.mean(split, *f).is_some()))
                .collect();
            out += "| method | descriptor |";
            for f in &families {
                out += &format!(" {} |", f.name());
            }
            out += " mean |\n|---|---|";
            out += &"---:|".repeat(families.len() + 1);
            out += "\n";
            for c in &self.candidates {
                out += &format!("| {} | {} |", c.label, c.descriptor.name());
                for f in &families {
                    out += &c
                        .mean(split, *f)
                        .map_or(" — |".to_owned(), |v| format!(" {v:.2} |"));
                }
                out += &format!(" {:.2} |\n", c.split_mean(split));
            }
        }
        for (descriptor, details) in &self.details {
            out += &format!(
                "\n### `--method auto --descriptor {}` on each validation sequence\n\n",
                descriptor.name()
            );
            out += "| sequence | family | frames | true segments | found | F1 |\n";
            out += "|---|---|---:|---:|---:|---:|\n";
            for d in details {
                out += &format!(
                    "| {} | {} | {} | {} | {} | {:.2} |\n",
                    d.name,
                    d.family.name(),
                    d.frames,
                    d.true_segments,
                    d.found_segments,
                    d.f1
                );
            }
        }
        out
    }
}

fn split_name(split: Split) -> &'static str {
    match split {
        Split::Development => "development",
        Split::Validation => "validation",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::normalised_descriptors;
    use crate::sequence::FrameSource;
    use crate::synth::face::{Face, FaceConfig};
    use crate::synth::{Animation, SynthConfig};

    /// The tables' segmentations at the shipped penalty, as [`measure`] keeps them.
    fn whole(passes: &Passes, shipped: &KernelParams) -> Vec<Whole> {
        EMBEDDINGS
            .iter()
            .map(|&embedding| {
                let values = passes.of(embedding, shipped);
                let table = KernelTable::new(
                    values,
                    &KernelParams {
                        embedding,
                        ..*shipped
                    },
                );
                Whole::of(embedding, &table, values, shipped.penalty_on(embedding))
            })
            .collect()
    }

    #[test]
    fn the_shipped_rows_from_the_tables_are_those_segment_gives() {
        // A face with vertex noise (its boundaries pass through rest once its frames are
        // smoothed) and a creature (they do not), seeds outside both splits.
        let face = Face::new(&FaceConfig {
            seed: 3005,
            frames: 500,
            noise: 0.0002,
            ..FaceConfig::default()
        });
        let animation = Animation::new(&SynthConfig {
            seed: 508,
            ..SynthConfig::default()
        });
        let sources: [&dyn FrameSource; 2] = [&face, &animation];
        // Strain, whose two passes share β, and the rotation, whose second pass has its own.
        for descriptor in [Descriptor::Strain, Descriptor::Rotation] {
            let params = Params {
                descriptor,
                ..Params::default()
            }
            .validate()
            .unwrap();
            let shipped = KernelParams::for_descriptor(descriptor);
            let mut switched = Vec::new();
            for source in sources {
                let values = normalised_descriptors(source, &Reference::Frame(0), &params, &Silent)
                    .unwrap()
                    .values;
                let smoothed = smoothed_descriptors(source, &params, shipped.smoothing_passes)
                    .unwrap()
                    .expect("the shipped method smooths its first pass");
                let speeds = frame_speeds(source, &Silent).unwrap();
                let passes = Passes {
                    first: &smoothed,
                    second: &values,
                    speeds: &speeds,
                };
                let from_tables = shipped_runs(&passes, &shipped, &whole(&passes, &shipped));
                let from_segment = shipped_runs(&passes, &shipped, &[]);
                assert_eq!(from_tables, from_segment, "{descriptor:?}");
                // The study's shipped row is what `auto::segment` finds, the second pass on
                // the descriptor asked for (the study takes strain's from strain+rotation's
                // runs itself).
                let kernel = KernelParams {
                    rotation_off_rest: false,
                    rotation_for_rigid_parts: false,
                    ..shipped
                };
                let run =
                    auto::segment(source, &Reference::Frame(0), &params, &kernel, &Silent).unwrap();
                assert_eq!(from_tables[0], run.found.boundaries, "{descriptor:?}");
                switched.push(run.smoothing_passes == 0);
            }
            assert_eq!(switched, [false, true], "{descriptor:?}");
        }
    }
}
