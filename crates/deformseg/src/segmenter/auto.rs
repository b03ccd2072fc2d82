//! `--method auto`: a sequence's segments with no per-sequence parameter.
//!
//! The descriptors are measured and normalised exactly as for the paper's method (eq. 1 per
//! kind), then segmented by kernel change-point detection with the number of segments chosen
//! by a penalty per segment learned once on the development split of a labelled corpus
//! ([`super::kernel`]). Of the automatic methods studied (this one, the slope heuristic, the
//! paper's Algorithm 1 with a θ1 learned on the corpus, PELT with a BIC penalty, the
//! unsupervised θ1, boundaries persisting over θ1) it measured best on the development split
//! (docs/results.md has both splits).
//!
//! A mesh that moves as rigid parts ([`crate::descriptor::rigid_parts`]: a robot, a machine)
//! has strain only along a few seams, so asked for strain (the default) it is measured again
//! and segmented on the rotation descriptor, with a notice saying so; asked for strain by name
//! ([`KernelParams::rotation_for_rigid_parts`] off), it is not.
//!
//! The first pass (on directions: the one whose boundaries a face's expressions keep)
//! measures its descriptors on frames smoothed over the mesh
//! ([`crate::descriptor::smoothed_frames`], [`KernelParams::smoothing_passes`]), so that
//! vertex noise does not hide the rest between two expressions; a second pass measures the
//! frames as they are.
//!
//! A sequence asked for strain (the default) whose boundaries on strain's directions do not
//! pass through rest (not a face's expressions: a creature, a character) is measured again
//! with strain and the rotation vector together, and its second pass runs on those, with
//! strain+rotation's settings ([`KernelParams::rotation_off_rest`]); asked for strain by
//! name, it stays on strain. Its second pass also runs on strain alone, and strain's
//! boundaries are kept when they are the more strongly supported
//! ([`kernel::descriptor_choice`], [`KernelParams::strain_when_stronger`]).
//!
//! The second pass's boundaries that lie in a blend between two holds then move to its
//! middle, found on the frames' speeds ([`blend_placement`],
//! [`KernelParams::blend_placement`]); the frames are read once more for it. On the same
//! speeds, each of its segments that holds a pose and oscillates about it is split where
//! the oscillation begins or ends ([`hold_oscillation`], [`KernelParams::hold_oscillation`]),
//! and each boundary with a hold on one side only is placed as far from the hold's edge as
//! the sequence's blends between two holds place their middles ([`hold_edge_placement`],
//! [`KernelParams::hold_edge_placement`]).

use crate::descriptor::frame_speed::frame_speeds;
use crate::descriptor::rigid_parts::RIGID_PARTS_SHARE;
use crate::descriptor::smoothed_frames::SmoothedFrames;
use crate::descriptor::{Descriptor, Kind};
use crate::error::Result;
use crate::params::ValidParams;
use crate::pipeline::{
    NormalisedDescriptors, Reference, normalised_descriptors, still_mesh_notice,
};
use crate::progress::Progress;
use crate::segmenter::kernel::descriptor_choice::strain_is_stronger;
use crate::segmenter::kernel::{
    self, KernelParams, KernelSegmentation, blend_placement, hold_edge_placement, hold_oscillation,
};
use crate::sequence::FrameSource;
use std::cell::OnceCell;

/// The automatic method's result, with what eq. (1) measured on the way.
#[derive(Debug, Clone)]
pub struct AutoRun {
    /// Boundaries, strengths and the choices the method made.
    pub found: KernelSegmentation,
    /// The descriptor the boundaries were found on: the one asked for, or the rotation for
    /// a mesh of rigid parts.
    pub descriptor: Descriptor,
    /// The kernel segmenter's settings used (those of the rotation for a mesh of rigid parts).
    pub kernel: KernelParams,
    /// δ of eq. (1) per kind.
    pub sigmas: Vec<(Kind, f64)>,
    /// Notices of kinds below the rounding floor, and of a switch to the rotation.
    pub notices: Vec<String>,
    /// Triangles with (near) zero reference area.
    pub degenerate_triangles: usize,
    /// Passes of the umbrella operator the frames these boundaries were found on were
    /// smoothed by ([`KernelParams::smoothing_passes`] when the first pass's boundaries stand,
    /// 0 when the second pass found them on the frames as they are).
    pub smoothing_passes: usize,
}

/// Segments `source` by the automatic method: `params` gives the descriptor, the strain
/// measure and δ; `kernel` the segmenter's settings (its defaults are the shipped method).
///
/// ```
/// use deformseg::{params::Params, pipeline::Reference, progress::Silent, synth};
/// use deformseg::descriptor::Descriptor;
/// use deformseg::segmenter::{auto, kernel::KernelParams};
/// let creature = synth::creature(&synth::SynthConfig::default());
/// let params = Params::default().validate()?;
/// let run = auto::segment(&creature.sequence, &Reference::Frame(0), &params,
///     &KernelParams::default(), &Silent)?;
/// assert_eq!(run.found.boundaries[0], 0);
/// assert_eq!(run.found.strengths.len(), run.found.boundaries.len() - 1);
/// // A creature deforms (no rigid parts), and its boundaries do not pass through rest:
/// // found on strain and the rotation together.
/// assert_eq!(run.descriptor, Descriptor::StrainAndRotation);
/// # Ok::<(), deformseg::Error>(())
/// ```
pub fn segment(
    source: &dyn FrameSource,
    reference: &Reference,
    params: &ValidParams,
    kernel: &KernelParams,
    progress: &dyn Progress,
) -> Result<AutoRun> {
    let measured = normalised_descriptors(source, reference, params, progress)?;
    let rigid = measured.rigid_parts && kernel.rotation_for_rigid_parts;
    let (descriptor, settings) = if rigid {
        (Descriptor::Rotation, kernel.for_rigid_parts())
    } else {
        (params.descriptor(), *kernel)
    };
    let still_strain = measured.below_floor.first().map(|&(_, largest)| largest);
    let mut notices: Vec<String> = rigid.then(rigid_parts_notice).into_iter().collect();
    let turning = !rigid && params.descriptor() == Descriptor::Strain && kernel.rotation_off_rest;
    let choosing = turning && kernel.strain_when_stronger;
    let measure = Measure {
        source,
        reference,
        params,
        progress,
        speeds: OnceCell::new(),
    };
    let passes = settings.smoothing_passes;
    // The frames as they are, for the second pass when it reads the same descriptor or may
    // choose it (and for the first too when nothing is smoothed); not kept when neither
    // will read them.
    let mut as_they_are = (!rigid && (passes == 0 || !turning || choosing)).then_some(measured);
    let mut first = match (passes, as_they_are.take()) {
        (0, Some(measured)) => measured,
        (_, kept) => {
            as_they_are = kept;
            measure.descriptors(descriptor, passes)?
        }
    };
    // A mesh that neither strains nor turns (still, or moved rigidly as a whole) passes
    // step 0's test, since none of its triangles strains, but is no mesh of rigid parts:
    // one notice says what it is, in place of the rigid parts' and the rotation's floor's.
    let still = match (rigid, still_strain, first.below_floor.first()) {
        (true, Some(strain), Some(&(_, rotation))) => {
            let floor = params.strain_floor();
            Some(still_mesh_notice(strain, rotation, floor))
        }
        _ => None,
    };
    if let Some(notice) = &still {
        notices = vec![notice.clone()];
        first.notices.clear();
    }
    let second = match kernel::first_pass(&first.values, &settings) {
        Ok(found) => {
            return Ok(with_found(
                first, descriptor, settings, found, passes, notices,
            ));
        }
        Err(second) => second,
    };
    if turning {
        // Strain alone's second pass, when step 7 may choose it, on the frames as they are:
        // those kept from the first measurement, or the first pass's own when nothing was
        // smoothed. When it may not, the closure drops the frames it holds, unread.
        let alone = choosing.then(|| as_they_are.unwrap_or(first));
        let strain = alone
            .map(|again| measure.second_pass(again, descriptor, &second, settings, notices.clone()))
            .transpose()?;
        let both = on_strain_and_rotation(&measure, kernel, notices)?;
        // The choice reads the boundaries' support before step 12, whose splits the kernel
        // does not support (that is why they are made), so they do not sway it.
        return Ok(match strain {
            Some((strain, support)) if strain_is_stronger(&support, &both.1) => strain,
            _ => both.0,
        });
    }
    let mut again = match as_they_are {
        Some(measured) => measured,
        None if passes == 0 => first,
        None => {
            drop(first);
            measure.descriptors(descriptor, 0)?
        }
    };
    if still.is_some() {
        again.notices.clear();
    }
    Ok(measure
        .second_pass(again, descriptor, &second, settings, notices)?
        .0)
}

/// What measures the descriptors of a run: its frames, reference, parameters and progress.
struct Measure<'a> {
    source: &'a dyn FrameSource,
    reference: &'a Reference,
    params: &'a ValidParams,
    progress: &'a dyn Progress,
    /// The frames' speeds, read once for steps 11 and 12 whichever routes need them.
    speeds: OnceCell<Vec<f64>>,
}

impl Measure<'_> {
    /// The run of a second pass on `measured`, the frames' `descriptor` as they are, with
    /// `second`, the settings the first pass handed on (`settings` are the run's own): its
    /// boundaries after the steps on the frames' speeds ([`Measure::on_speeds`]), and the
    /// strengths of its boundaries before step 12 (what step 7 compares).
    fn second_pass(
        &self,
        measured: NormalisedDescriptors,
        descriptor: Descriptor,
        second: &KernelParams,
        settings: KernelParams,
        notices: Vec<String>,
    ) -> Result<(AutoRun, Vec<f64>)> {
        let found = kernel::segment(&measured.values, second);
        let (found, support) = self.on_speeds(&measured, second, found)?;
        let run = with_found(measured, descriptor, settings, found, 0, notices);
        Ok((run, support))
    }

    /// The normalised `descriptor` of the frames smoothed by `passes` passes (0: as they
    /// are), against the reference smoothed alike ([`smoothed_descriptors`]).
    fn descriptors(&self, descriptor: Descriptor, passes: usize) -> Result<NormalisedDescriptors> {
        let asked = self.params.with_descriptor(descriptor);
        smoothed_descriptors(self.source, self.reference, &asked, passes, self.progress)
    }

    /// `found`, a second pass's boundaries on `measured` with `settings`, after the steps
    /// that read the frames' speeds: those that lie in a blend between two holds moved to
    /// its middle (step 11, [`blend_placement`]), then each segment that holds and
    /// oscillates split where the oscillation begins or ends (step 12,
    /// [`hold_oscillation`]), then each boundary with a hold on one side only placed from
    /// the hold's edge (step 13, [`hold_edge_placement`]), with their strengths; and the
    /// strengths after step 11 alone. No step applies to clips back to back (their
    /// boundaries are their cuts), nor when `settings` do not ask for it.
    fn on_speeds(
        &self,
        measured: &NormalisedDescriptors,
        settings: &KernelParams,
        mut found: KernelSegmentation,
    ) -> Result<(KernelSegmentation, Vec<f64>)> {
        let blends = settings.blend_placement && found.boundaries.len() >= 2;
        let any = blends || settings.hold_oscillation || settings.hold_edge_placement;
        if found.clips_back_to_back || !any {
            let support = found.strengths.clone();
            return Ok((found, support));
        }
        if self.speeds.get().is_none() {
            let _ = self.speeds.set(frame_speeds(self.source, self.progress)?);
        }
        let speeds = self.speeds.get().expect("the speeds were just read");
        if blends {
            let (placed, moved) =
                blend_placement::place_at_blend_middles(&found.boundaries, speeds);
            if moved > 0 {
                found = kernel::with_boundaries(&measured.values, settings, found, placed);
                found.moved_to_blend_middles = moved;
            }
        }
        let support = found.strengths.clone();
        // Steps 12 and 13 change the boundaries one after the other; their strengths are
        // computed once, on the boundaries both leave.
        let mut boundaries = found.boundaries.clone();
        let (mut splits, mut moved) = (0, 0);
        if settings.hold_oscillation {
            (boundaries, splits) =
                hold_oscillation::split_holds_from_oscillations(&boundaries, speeds);
        }
        if settings.hold_edge_placement && boundaries.len() >= 2 {
            (boundaries, moved) = hold_edge_placement::place_beside_holds(&boundaries, speeds);
        }
        if splits + moved > 0 {
            found = kernel::with_boundaries(&measured.values, settings, found, boundaries);
            found.split_at_oscillations = splits;
            found.moved_from_hold_edges = moved;
        }
        Ok((found, support))
    }
}

/// The normalised descriptors `params` ask for, of `source`'s frames smoothed by `passes`
/// passes over the mesh ([`SmoothedFrames`]; 0: the frames as they are), against
/// `reference` smoothed alike: what the first pass reads
/// ([`KernelParams::smoothing_passes`]).
pub fn smoothed_descriptors(
    source: &dyn FrameSource,
    reference: &Reference,
    params: &ValidParams,
    passes: usize,
    progress: &dyn Progress,
) -> Result<NormalisedDescriptors> {
    if passes == 0 {
        return normalised_descriptors(source, reference, params, progress);
    }
    let smoothed = SmoothedFrames::new(source, passes);
    normalised_descriptors(&smoothed, &smoothed.reference(reference), params, progress)
}

/// The second pass of a sequence asked for strain whose first boundaries do not pass
/// through rest: on strain and the rotation together, of the frames as they are, with
/// strain+rotation's settings ([`KernelParams::rotation_off_rest`]); and its boundaries'
/// strengths before step 12, as [`Measure::second_pass`] gives them.
fn on_strain_and_rotation(
    measure: &Measure,
    kernel: &KernelParams,
    notices: Vec<String>,
) -> Result<(AutoRun, Vec<f64>)> {
    let both = Descriptor::StrainAndRotation;
    let again = measure.descriptors(both, 0)?;
    let settings = kernel.for_rotation_off_rest();
    let second = settings.second_pass().unwrap_or(settings);
    measure.second_pass(again, both, &second, settings, notices)
}

/// The notice of a mesh of rigid parts segmented on the rotation.
fn rigid_parts_notice() -> String {
    format!(
        "fewer than {:.0} % of the triangles ever strain: a mesh of rigid parts, segmented on \
         the rotation descriptor (--descriptor strain keeps strain)",
        100.0 * RIGID_PARTS_SHARE
    )
}

/// The run that found `found` on `measured` (frames smoothed by `smoothing_passes`),
/// `descriptor`, with `kernel`'s settings; `notices` after the measurement's own.
fn with_found(
    measured: NormalisedDescriptors,
    descriptor: Descriptor,
    kernel: KernelParams,
    found: KernelSegmentation,
    smoothing_passes: usize,
    notices: Vec<String>,
) -> AutoRun {
    let NormalisedDescriptors {
        sigmas,
        notices: measured_notices,
        degenerate_triangles,
        ..
    } = measured;
    AutoRun {
        found,
        descriptor,
        kernel,
        sigmas,
        notices: measured_notices.into_iter().chain(notices).collect(),
        degenerate_triangles,
        smoothing_passes,
    }
}
