//! The automatic method (`--method auto`): its quality on generated sequences with known
//! truth, its invariance to rigid motion, and the pairs of routes that must agree.

mod common;

use deformseg::descriptor::rigid_parts::{RIGID_PARTS_SHARE, deforming_share};
use deformseg::descriptor::strain::StrainMatrix;
use deformseg::descriptor::{Descriptor, Kind};
use deformseg::dissimilarity::frame::frame_dissimilarity;
use deformseg::evaluation::corpus::{Generator, corpus, wider_development};
use deformseg::evaluation::metrics::score;
use deformseg::io::mesh_files::MeshFiles;
use deformseg::params::Params;
use deformseg::pipeline::{Reference, measure_strains, normalised_descriptors};
use deformseg::progress::Silent;
use deformseg::segmenter::auto;
use deformseg::segmenter::kernel::chunked::sampled_through_rest;
use deformseg::segmenter::kernel::cuts::cuts;
use deformseg::segmenter::kernel::descriptor_choice::strain_is_stronger;
use deformseg::segmenter::kernel::embedding::Embedding;
use deformseg::segmenter::kernel::gram::{KernelKind, into_kernel, median_distance};
use deformseg::segmenter::kernel::partition::{Partitions, segment_cost};
use deformseg::segmenter::kernel::penalty::{Penalty, choose};
use deformseg::segmenter::kernel::steps::Step;
use deformseg::segmenter::kernel::{KernelParams, KernelTable, LEARNED_SMOOTHING_PASSES, segment};
use deformseg::sequence::{FrameSource, Sequence};
use deformseg::synth::crossfade::{Crossfade, CrossfadeConfig};
use deformseg::synth::deformation_transfer::transfer;
use deformseg::synth::face::{Face, FaceConfig};
use deformseg::synth::{Animation, BodyPlan, SynthConfig, creature};
use std::path::Path;

fn run(source: &dyn FrameSource, descriptor: Descriptor) -> auto::AutoRun {
    run_with(source, descriptor, &KernelParams::default())
}

/// [`run`] with the automatic method's settings `kernel`.
fn run_with(
    source: &dyn FrameSource,
    descriptor: Descriptor,
    kernel: &KernelParams,
) -> auto::AutoRun {
    let params = Params {
        descriptor,
        ..Params::default()
    }
    .validate()
    .unwrap();
    auto::segment(source, &Reference::Frame(0), &params, kernel, &Silent).unwrap()
}

#[test]
fn creatures_segment_at_their_actions_with_no_parameter() {
    // Seeds outside both splits of the corpus.
    for (seed, body) in [(501, BodyPlan::Quadruped), (502, BodyPlan::Serpent)] {
        let config = SynthConfig {
            seed,
            body,
            sides: 8,
            rings_per_bone: 3,
            ..SynthConfig::default()
        };
        let animation = Animation::new(&config);
        let truth = animation.boundaries();
        let found = run(&animation, Descriptor::Strain).found;
        let f1 = score(&found.boundaries, &truth, animation.frame_count(), 3).f1;
        assert!(
            f1 >= 0.8,
            "seed {seed}: F1 {f1}, {:?} vs {truth:?}",
            found.boundaries
        );
    }
}

#[test]
fn face_ramps_segment_at_their_expressions() {
    let face = Face::new(&FaceConfig {
        seed: 501,
        frames: 400,
        ..FaceConfig::default()
    });
    let truth = face.boundaries();
    let found = run(&face, Descriptor::Strain).found;
    let f1 = score(&found.boundaries, &truth, face.frame_count(), 3).f1;
    assert!(f1 >= 0.7, "F1 {f1}: {:?} vs {truth:?}", found.boundaries);
}

/// The normalised strain descriptors of `source` (M × N), against its first frame.
fn strain_values(source: &dyn FrameSource) -> StrainMatrix {
    let params = Params::default().validate().unwrap();
    normalised_descriptors(source, &Reference::Frame(0), &params, &Silent)
        .unwrap()
        .values
}

/// F1 of the automatic method with strain on `source`, its boundaries placed at rest or not,
/// and how many it moved.
fn placed_and_not(source: &dyn FrameSource, truth: &[usize]) -> (f64, f64, usize) {
    let values = strain_values(source);
    let frames = source.frame_count();
    let placed = segment(&values, &KernelParams::default());
    let unplaced = segment(
        &values,
        &KernelParams {
            rest_placement: false,
            ..KernelParams::default()
        },
    );
    (
        score(&placed.boundaries, truth, frames, 3).f1,
        score(&unplaced.boundaries, truth, frames, 3).f1,
        placed.moved_to_rest,
    )
}

#[test]
fn noisy_faces_get_their_boundaries_at_the_rest_between_expressions() {
    // Seeds outside both splits; 0.2 mm of vertex noise, as the corpus's noisy faces.
    for seed in [3001, 3002] {
        let face = Face::new(&FaceConfig {
            seed,
            frames: 900,
            shapes: 8,
            overlap_frames: 2,
            noise: 0.0002,
            ..FaceConfig::default()
        });
        let (placed, unplaced, moved) = placed_and_not(&face, &face.boundaries());
        eprintln!(
            "face seed {seed}: F1 placed {placed:.2}, not placed {unplaced:.2}, {moved} moved"
        );
        assert!(moved > 0, "seed {seed}: no boundary moved");
        assert!(
            placed >= unplaced + 0.2,
            "seed {seed}: {placed} against {unplaced}"
        );
    }
}

#[test]
fn noisy_faces_whose_noise_fills_the_rest_are_still_segmented_as_faces() {
    // Seeds outside both splits; 0.4 mm of vertex noise on a finer grid than the corpus's,
    // where, on the frames as they are, noise fills the band of rest, the rest test fails
    // and the face was cut as a creature (F1 0 on such faces of the development side).
    let params = Params::default().validate().unwrap();
    for seed in [3101, 3102] {
        let face = Face::new(&FaceConfig {
            seed,
            frames: 800,
            resolution: 20,
            noise: 0.0004,
            ..FaceConfig::default()
        });
        let truth = face.boundaries();
        let f1_with = |passes: usize| {
            let kernel = KernelParams {
                smoothing_passes: passes,
                ..KernelParams::default()
            };
            let run =
                auto::segment(&face, &Reference::Frame(0), &params, &kernel, &Silent).unwrap();
            let f1 = score(&run.found.boundaries, &truth, face.frame_count(), 3).f1;
            (f1, run.smoothing_passes, run.found.through_rest)
        };
        let (smoothed, passes, through_rest) = f1_with(LEARNED_SMOOTHING_PASSES);
        let (as_they_are, ..) = f1_with(0);
        eprintln!("face seed {seed}: F1 {smoothed:.2} smoothed, {as_they_are:.2} as they are");
        assert!(
            through_rest && passes == LEARNED_SMOOTHING_PASSES,
            "seed {seed}: {passes} passes"
        );
        assert!(smoothed >= 0.5, "seed {seed}: F1 {smoothed}");
        assert!(
            smoothed >= as_they_are + 0.3,
            "seed {seed}: {smoothed} against {as_they_are}"
        );
    }
}

#[test]
fn a_rest_mesh_equal_to_the_first_frame_is_smoothed_as_the_first_frame_is() {
    // The first pass smooths every frame and the reference alike: a separate rest mesh
    // that is the first frame gives the boundaries of the first frame as reference.
    let face = Face::new(&FaceConfig {
        seed: 3103,
        frames: 400,
        noise: 0.0002,
        ..FaceConfig::default()
    });
    let params = Params::default().validate().unwrap();
    let rest = Reference::Mesh {
        name: "rest.obj".to_owned(),
        positions: face.frame(0).unwrap().into_owned(),
    };
    let kernel = KernelParams::default();
    let by_frame = auto::segment(&face, &Reference::Frame(0), &params, &kernel, &Silent).unwrap();
    let by_mesh = auto::segment(&face, &rest, &params, &kernel, &Silent).unwrap();
    assert_eq!(by_frame.smoothing_passes, LEARNED_SMOOTHING_PASSES);
    assert_eq!(by_mesh.found.boundaries, by_frame.found.boundaries);
    assert_eq!(by_mesh.found.strengths, by_frame.found.strengths);
}

#[test]
fn creatures_boundaries_are_not_placed_at_rest() {
    // Seeds outside both splits: a creature's boundaries between actions stay put.
    for (seed, body) in [
        (503, BodyPlan::Quadruped),
        (504, BodyPlan::Biped),
        (505, BodyPlan::Serpent),
    ] {
        let animation = Animation::new(&SynthConfig {
            seed,
            body,
            ..SynthConfig::default()
        });
        let (placed, unplaced, moved) = placed_and_not(&animation, &animation.boundaries());
        eprintln!(
            "creature seed {seed}: F1 placed {placed:.2}, not placed {unplaced:.2}, {moved} moved"
        );
        assert_eq!(moved, 0, "seed {seed}");
        assert_eq!(placed, unplaced);
    }
}

#[test]
fn faces_stay_on_directions_and_creatures_and_characters_switch_to_descriptors() {
    // Seeds outside both splits.
    let faces = [3003, 3004].map(|seed| {
        Face::new(&FaceConfig {
            seed,
            frames: 700,
            noise: 0.0002,
            ..FaceConfig::default()
        })
    });
    for face in &faces {
        let found = run(face, Descriptor::Strain).found;
        assert!(found.through_rest);
        assert_eq!(found.embedding, Embedding::Directions);
    }
    for (seed, body) in [(506, BodyPlan::Quadruped), (507, BodyPlan::Biped)] {
        let animation = Animation::new(&SynthConfig {
            seed,
            body,
            ..SynthConfig::default()
        });
        let values = strain_values(&animation);
        let found = segment(&values, &KernelParams::default());
        assert!(!found.through_rest, "seed {seed}");
        assert_eq!(found.embedding, Embedding::Descriptors, "seed {seed}");
        // Exactly the segmentation on descriptors, with nothing placed at rest.
        let again = KernelParams::default()
            .second_pass()
            .expect("a second embedding");
        assert_eq!(found, segment(&values, &again), "seed {seed}");
    }
}

#[test]
fn crossfaded_characters_switch_to_descriptors() {
    let test = "crossfaded_characters_switch_to_descriptors";
    // A seed outside both splits of the corpus.
    let config = CrossfadeConfig {
        seed: 2001,
        ..CrossfadeConfig::default()
    };
    let Some(robot) = crossfaded_robot(test, &config) else {
        return;
    };
    let found = run(&robot, Descriptor::Strain).found;
    assert!(!found.through_rest);
    assert_eq!(found.embedding, Embedding::Descriptors);
}

/// Regression (session 31): RobotExpressive's Dance, a clip of several quick moves, was cut
/// inside in most clip orders: the optimum gave a move a short segment of its own, step 5
/// folded it into one boundary at its middle, and that boundary, between two stretches of
/// the dance alike, cost less to remove than β. Dropped for not paying β, it leaves the clip
/// whole (development split, the robot's order of seed 1).
#[test]
fn a_quick_move_inside_a_dance_is_no_boundary() {
    let test = "a_quick_move_inside_a_dance_is_no_boundary";
    let Some(robot) = crossfaded_robot(test, &CrossfadeConfig::default()) else {
        return;
    };
    let (shipped, without) = fewer_inside_dance_with_the_drop(&robot, &KernelParams::default());
    let (truth, frames) = (robot.boundaries(), robot.frame_count());
    let f1 = |found: &[usize]| score(found, &truth, frames, 3).f1;
    assert!(f1(&shipped.found.boundaries) > f1(&without.found.boundaries));
}

/// Step 5's drop on the route of long sequences: the same robot taken in chunks of 300
/// frames (its 521 frames are short of the shipped 2,000), each boundary's strength measured
/// on its neighbouring segments cut to half a chunk, drops unpaid boundaries too, and fewer
/// boundaries are left inside Dance than with the drop left out.
#[test]
fn a_sequence_taken_in_chunks_drops_unpaid_boundaries_too() {
    let test = "a_sequence_taken_in_chunks_drops_unpaid_boundaries_too";
    let Some(robot) = crossfaded_robot(test, &CrossfadeConfig::default()) else {
        return;
    };
    let chunked = KernelParams {
        dp_frames: 300,
        ..KernelParams::default()
    };
    let (shipped, _) = fewer_inside_dance_with_the_drop(&robot, &chunked);
    assert_eq!(shipped.found.chunk_frames, 300);
}

/// The shared RobotExpressive's clips crossfaded as `config` asks, or `None` with `test`'s
/// skip recorded when `../shared` is absent.
fn crossfaded_robot(test: &str, config: &CrossfadeConfig) -> Option<Crossfade> {
    let path = common::shared(test, "gltf/RobotExpressive.glb")?;
    Some(Crossfade::open(&path, config, &[]).unwrap())
}

/// `robot`'s runs with `settings` and with step 5's drop left out, after checking that the
/// first drops a boundary, the second none, and that the first leaves fewer boundaries more
/// than 3 frames inside Dance.
fn fewer_inside_dance_with_the_drop(
    robot: &Crossfade,
    settings: &KernelParams,
) -> (auto::AutoRun, auto::AutoRun) {
    let truth = robot.boundaries();
    let dance = robot
        .clip_names()
        .iter()
        .position(|name| name == "Dance")
        .expect("RobotExpressive has a Dance");
    let (start, end) = (truth[dance], truth[dance + 1]);
    let inside = |found: &[usize]| {
        found
            .iter()
            .filter(|&&b| b > start + 3 && b + 3 < end)
            .count()
    };
    let shipped = run_with(robot, Descriptor::Strain, settings);
    let without = run_with(robot, Descriptor::Strain, &settings.without(Step::Unpaid));
    assert!(shipped.found.dropped_unpaid >= 1);
    assert_eq!(without.found.dropped_unpaid, 0);
    assert!(
        inside(&shipped.found.boundaries) < inside(&without.found.boundaries),
        "Dance {start}..{end}: {:?} against {:?}",
        shipped.found.boundaries,
        without.found.boundaries
    );
    (shipped, without)
}

/// Regression (session 25): Fox crossfaded as walk, run, then survey, whose survey returns
/// to a pose like the reference again and again after a walk and a run that never do, was
/// taken for a face on the survey's boundaries (six of seven at rest) and cut at every look
/// around (F1 0 or 0.25). Counted by their segments' frames, its boundaries fall short of
/// rest; it is segmented on the descriptors, into its three behaviours.
#[test]
fn a_character_at_rest_only_in_its_last_clip_is_not_taken_for_a_face() {
    let test = "a_character_at_rest_only_in_its_last_clip_is_not_taken_for_a_face";
    let Some(path) = common::shared(test, "gltf/Fox.glb") else {
        return;
    };
    // Fox's one take cut where its behaviour changes, as the corpus cuts it; seeds of the
    // development side outside both splits, whose order is walk, run, survey.
    let cuts = [214.0 / 30.0, 324.0 / 30.0];
    for seed in [16, 21] {
        let config = CrossfadeConfig {
            seed,
            ..CrossfadeConfig::default()
        };
        let fox = Crossfade::open(&path, &config, &cuts).unwrap();
        let truth = fox.boundaries();
        let found = run(&fox, Descriptor::Strain).found;
        assert!(!found.through_rest, "seed {seed}");
        assert_eq!(found.embedding, Embedding::Descriptors, "seed {seed}");
        assert_eq!(
            found.boundaries.len(),
            truth.len(),
            "seed {seed}: {:?}",
            found.boundaries
        );
        for (found, truth) in found.boundaries.iter().zip(&truth) {
            assert!(
                found.abs_diff(*truth) <= 6,
                "seed {seed}: {found} for {truth}"
            );
        }
    }
}

/// Regression: one frame strains by nothing, so it was taken for a mesh of rigid parts and
/// segmented on the rotation, with notices of rigid parts and rigid motion. Now it is not
/// switched to the rotation, and is one segment with the one-frame notice alone.
#[test]
fn one_frame_is_not_taken_for_a_mesh_of_rigid_parts() {
    let creature = creature(&SynthConfig {
        frames: Some(2),
        triangles: Some(200),
        ..SynthConfig::default()
    })
    .sequence;
    let one = Sequence::new(creature.topology().clone(), creature.frames()[..1].to_vec()).unwrap();
    let found = run(&one, Descriptor::Strain);
    assert_ne!(found.descriptor, Descriptor::Rotation);
    assert_eq!(found.found.boundaries, vec![0]);
    assert_eq!(
        found.notices,
        vec![deformseg::pipeline::ONE_FRAME_NOTICE.to_owned()]
    );
}

#[test]
fn a_mesh_of_rigid_parts_asked_for_strain_is_segmented_on_the_rotation() {
    let (arms, truth) = common::hinged_arms();
    let switched = run(&arms, Descriptor::Strain);
    assert_eq!(switched.descriptor, Descriptor::Rotation);
    assert_eq!(
        switched.kernel,
        KernelParams::for_descriptor(Descriptor::Rotation)
    );
    assert!(
        switched.notices.iter().any(|n| n.contains("rigid parts")),
        "{:?}",
        switched.notices
    );
    let found = &switched.found.boundaries;
    assert_eq!(found.len(), truth.len(), "{found:?}");
    for (f, t) in found.iter().zip(&truth) {
        assert!(f.abs_diff(*t) <= 3, "{found:?} against {truth:?}");
    }
    // Asked for strain by name: strain, which sees nothing of these arms.
    let kept = named_strain(&arms);
    assert_eq!(kept.descriptor, Descriptor::Strain);
    assert_eq!(kept.found.boundaries, vec![0]);
}

/// The automatic method with `--descriptor strain` named: strain throughout, whatever the
/// mesh.
fn named_strain(source: &dyn FrameSource) -> auto::AutoRun {
    let kernel = KernelParams {
        rotation_for_rigid_parts: false,
        rotation_off_rest: false,
        ..KernelParams::default()
    };
    let params = Params::default().validate().unwrap();
    auto::segment(source, &Reference::Frame(0), &params, &kernel, &Silent).unwrap()
}

#[test]
fn a_face_stays_on_strain_and_a_creature_turns_to_strain_and_rotation_off_rest() {
    let face = Face::new(&FaceConfig {
        seed: 3007,
        frames: 400,
        ..FaceConfig::default()
    });
    let animation = Animation::new(&SynthConfig {
        seed: 509,
        body: BodyPlan::Biped,
        ..SynthConfig::default()
    });
    let expected = [
        (&face as &dyn FrameSource, Descriptor::Strain),
        (&animation, Descriptor::StrainAndRotation),
    ];
    // Step 7's choice of strain alone when it is stronger is the next test's.
    let never_strain_alone = KernelParams::default().without(Step::StrainWhenStronger);
    for (source, descriptor) in expected {
        let found = run_with(source, Descriptor::Strain, &never_strain_alone);
        assert_eq!(found.descriptor, descriptor);
        assert!(found.notices.is_empty(), "{:?}", found.notices);
        let kinds: Vec<Kind> = found.sigmas.iter().map(|&(kind, _)| kind).collect();
        assert_eq!(kinds, descriptor.kinds());
    }
    let creature = run_with(&animation, Descriptor::Strain, &never_strain_alone);
    assert_eq!(creature.found.embedding, Embedding::Descriptors);
    assert_eq!(
        creature.kernel,
        KernelParams::for_descriptor(Descriptor::StrainAndRotation)
            .without(Step::StrainWhenStronger)
    );
    let truth = animation.boundaries();
    assert!(
        score(
            &creature.found.boundaries,
            &truth,
            animation.frame_count(),
            3
        )
        .f1 >= 0.9,
        "{:?} against {truth:?}",
        creature.found.boundaries
    );
    // Asked for strain by name: strain throughout.
    assert_eq!(named_strain(&animation).descriptor, Descriptor::Strain);
}

/// Two routes to step 7's choice: the shipped method's run is, of the run on strain and the
/// rotation alone and the run on strain alone, the one whose boundaries have the larger
/// median strength (a tie keeps strain and the rotation). Creatures where each wins and the
/// two differ: a serpent whose strain alone misses its first change yet is the stronger
/// (seed 15), and one whose strain alone adds a change the rotation keeps it from (seed 10).
#[test]
fn the_second_pass_keeps_whichever_of_strain_and_strain_with_rotation_is_stronger() {
    let mut winners = Vec::new();
    for seed in [15, 10] {
        let serpent = Animation::new(&SynthConfig {
            seed,
            body: BodyPlan::Serpent,
            ..SynthConfig::default()
        });
        let shipped = run(&serpent, Descriptor::Strain);
        let route = |step: Step| {
            let kernel = KernelParams::default().without(step);
            // The choice reads the strengths before step 12's splits.
            let before_splits = kernel.without(Step::HoldOscillation);
            let support = run_with(&serpent, Descriptor::Strain, &before_splits);
            (run_with(&serpent, Descriptor::Strain, &kernel), support)
        };
        let (both, both_support) = route(Step::StrainWhenStronger);
        let (alone, alone_support) = route(Step::SecondPassRotation);
        assert_eq!(both.descriptor, Descriptor::StrainAndRotation);
        assert_eq!(alone.descriptor, Descriptor::Strain);
        assert_ne!(both.found.boundaries, alone.found.boundaries, "seed {seed}");
        let strain_wins = strain_is_stronger(
            &alone_support.found.strengths,
            &both_support.found.strengths,
        );
        let chosen = if strain_wins { &alone } else { &both };
        assert_eq!(shipped.descriptor, chosen.descriptor, "seed {seed}");
        assert_eq!(shipped.found, chosen.found, "seed {seed}");
        assert_eq!(shipped.sigmas, chosen.sigmas, "seed {seed}");
        winners.push(shipped.descriptor);
    }
    assert_eq!(
        winners,
        [Descriptor::Strain, Descriptor::StrainAndRotation],
        "each route wins once"
    );
}

/// The creature of the development side (the corpus's development split or the wider
/// development side) whose name starts with `name`.
fn development_creature(name: &str) -> Animation {
    let entry = corpus()
        .into_iter()
        .chain(wider_development())
        .find(|e| e.name.starts_with(name))
        .unwrap_or_else(|| panic!("the development side has {name}"));
    let Generator::Creature(config) = entry.generator else {
        panic!("{name} is a creature");
    };
    Animation::new(&config)
}

/// Where in `creature` the action labelled `second` begins, after the one labelled `first`.
fn where_second_begins(creature: &Animation, first: &str, second: &str) -> usize {
    let actions = creature.actions();
    let at = actions
        .iter()
        .position(|a| a.label == second)
        .unwrap_or_else(|| panic!("the creature has {second:?}"));
    assert_eq!(actions[at - 1].label, first);
    actions[at].start
}

/// The shipped method's run on `creature` and its run without `step`, after checking that
/// the first has a boundary within 3 frames of `truth` and the second has none.
fn found_only_with(
    creature: &Animation,
    step: Step,
    truth: usize,
) -> (auto::AutoRun, auto::AutoRun) {
    let near = |found: &[usize]| found.iter().any(|&b| b.abs_diff(truth) <= 3);
    let shipped = run(creature, Descriptor::Strain);
    let without = run_with(
        creature,
        Descriptor::Strain,
        &KernelParams::default().without(step),
    );
    assert!(
        near(&shipped.found.boundaries),
        "{:?}",
        shipped.found.boundaries
    );
    assert!(
        !near(&without.found.boundaries),
        "{:?}",
        without.found.boundaries
    );
    (shipped, without)
}

#[test]
fn a_nod_after_a_held_bow_begins_where_its_blend_is_half_done() {
    // The wider development side's biped seed 233: its torso bows and holds, then the head
    // nods. The kernel's boundary lands on the first nod, 4 frames late; the bow's hold
    // ends where the blend into the nod begins, and the biped's blends between two holds
    // say how far from a hold a blend's middle lies (docs/method.md, step 13).
    let biped = development_creature("Biped seed 233,");
    let nod_begins = where_second_begins(&biped, "torso bows and holds", "head nods");
    let (shipped, without) = found_only_with(&biped, Step::HoldEdges, nod_begins);
    assert!(shipped.found.moved_from_hold_edges >= 1);
    assert_eq!(without.found.moved_from_hold_edges, 0);
    let truth = biped.boundaries();
    let f1 = |found: &[usize]| score(found, &truth, biped.frame_count(), 3).f1;
    assert_eq!(f1(&shipped.found.boundaries), 1.0);
    assert!(f1(&without.found.boundaries) < 1.0);
}

#[test]
fn an_arm_raised_and_held_then_waved_is_split_where_the_wave_begins() {
    // The development split's biped seed 10: its arm raises and holds (frames 29–63), then
    // waves (64–87), about nearly the same pose. The kernel joins the two (docs/method.md,
    // step 12); the frames' speeds part them.
    let biped = development_creature("Biped seed 10,");
    let wave_begins = where_second_begins(&biped, "right arm raises and holds", "right arm waves");
    let (shipped, without) = found_only_with(&biped, Step::HoldOscillation, wave_begins);
    assert_eq!(shipped.found.split_at_oscillations, 1);
    assert_eq!(without.found.split_at_oscillations, 0);
    let truth = biped.boundaries();
    let f1 = |found: &[usize]| score(found, &truth, biped.frame_count(), 3).f1;
    assert!(f1(&shipped.found.boundaries) > f1(&without.found.boundaries));
    assert_eq!(
        shipped.found.strengths.len(),
        shipped.found.boundaries.len() - 1
    );
}

#[test]
fn the_robot_moves_as_rigid_parts_and_the_fox_does_not() {
    let test = "the_robot_moves_as_rigid_parts_and_the_fox_does_not";
    let (Some(robot), Some(fox)) = (
        common::shared(test, "gltf/RobotExpressive.glb"),
        common::shared(test, "gltf/Fox.glb"),
    ) else {
        return;
    };
    // Seeds outside both splits of the corpus.
    let share = |path: &std::path::Path, seed: u64, cuts: &[f64]| {
        let config = CrossfadeConfig {
            seed,
            ..CrossfadeConfig::default()
        };
        let character = Crossfade::open(path, &config, cuts).unwrap();
        deforming_share(&strain_values_raw(&character))
    };
    let robot = share(&robot, 2002, &[]);
    // Fox.glb's one take cut into its three gaits, as the corpus cuts it.
    let fox = share(&fox, 2003, &[214.0 / 30.0, 324.0 / 30.0]);
    assert!(robot < RIGID_PARTS_SHARE, "{robot}");
    assert!(fox > RIGID_PARTS_SHARE, "{fox}");
}

/// The raw strains (before eq. 1) of every frame against the first.
fn strain_values_raw(source: &dyn FrameSource) -> StrainMatrix {
    let params = Params::default().validate().unwrap();
    measure_strains(source, &Reference::Frame(0), &params)
        .unwrap()
        .0
}

#[test]
fn a_creature_s_cuts_are_found_at_its_boundaries_and_a_face_has_none() {
    // Actions joined with no transition: each true boundary is a jump.
    let animation = Animation::new(&SynthConfig {
        seed: 510,
        transition_frames: 1,
        ..SynthConfig::default()
    });
    let truth = animation.boundaries();
    let found = cuts(&strain_values(&animation));
    for t in &truth[1..] {
        assert!(found.iter().any(|c| c.abs_diff(*t) <= 1), "{t}: {found:?}");
    }
    // Expressions ramp: nothing jumps, and step 8 changes nothing.
    let face = Face::new(&FaceConfig {
        seed: 3008,
        frames: 400,
        ..FaceConfig::default()
    });
    let values = strain_values(&face);
    assert!(cuts(&values).is_empty());
    let without = KernelParams {
        clips_at_cuts: false,
        ..KernelParams::default()
    };
    assert_eq!(
        segment(&values, &KernelParams::default()),
        segment(&values, &without)
    );
}

#[test]
fn clips_back_to_back_are_cut_where_their_clips_change() {
    let test = "clips_back_to_back_are_cut_where_their_clips_change";
    let Some(path) = common::shared(test, "gltf/RobotExpressive.glb") else {
        return;
    };
    // Clips back to back in orders outside both splits of the corpus.
    for seed in [2004, 2005] {
        let clips = back_to_back(&path, seed, 30.0);
        let truth = clips.boundaries();
        let run = run(&clips, Descriptor::Strain);
        let found = &run.found;
        assert!(found.clips_back_to_back, "seed {seed}");
        // Its boundaries are its cuts: none is moved to the middle of a blend.
        assert_eq!(found.moved_to_blend_middles, 0, "seed {seed}");
        // A clip's own animation can jump too, and a clip can end in the pose the next one
        // begins in: nearly every boundary, not every one, is a clip change.
        let on_truth = |from: &[usize], to: &[usize]| {
            from.iter()
                .filter(|b| to.iter().any(|t| t.abs_diff(**b) <= 1))
                .count()
        };
        let (boundaries, count) = (&found.boundaries, found.boundaries.len());
        assert!(
            on_truth(boundaries, &truth) + 1 >= count,
            "seed {seed}: {boundaries:?} against {truth:?}"
        );
        assert!(
            on_truth(&truth, boundaries) + 1 >= truth.len(),
            "seed {seed}: {boundaries:?} against {truth:?}"
        );
        assert_eq!(found.strengths.len(), count - 1);
        assert!(
            found.strengths.iter().all(|&s| s > 0.0),
            "{:?}",
            found.strengths
        );
        // Without the step, the kernel's optimum alone measures worse.
        let params = KernelParams {
            clips_at_cuts: false,
            ..run.kernel
        };
        let rotation = Params {
            descriptor: run.descriptor,
            ..Params::default()
        }
        .validate()
        .unwrap();
        let values = normalised_descriptors(&clips, &Reference::Frame(0), &rotation, &Silent)
            .unwrap()
            .values;
        let optimum = segment(&values, &params);
        let f1 = |b: &[usize]| score(b, &truth, clips.frame_count(), 3).f1;
        assert!(f1(boundaries) > f1(&optimum.boundaries), "seed {seed}");
    }
}

/// RobotExpressive's clips back to back in the order of `seed`, sampled at `fps`.
fn back_to_back(path: &Path, seed: u64, fps: f64) -> Crossfade {
    let config = CrossfadeConfig {
        seed,
        fps,
        min_crossfade_seconds: 0.0,
        max_crossfade_seconds: 0.0,
        min_clip_seconds: 0.0,
    };
    Crossfade::open(path, &config, &[]).unwrap()
}

#[test]
fn clips_back_to_back_at_60_fps_are_still_taken_for_clips() {
    // At 60 fps the optimum cut this order into 22 segments, only 10 of its 21 boundaries
    // at a cut, and a bar of half its boundaries missed the clips (F1 0.59).
    taken_for_clips(
        "clips_back_to_back_at_60_fps_are_still_taken_for_clips",
        2004,
        60.0,
    );
}

#[test]
fn clips_back_to_back_whose_cuts_meet_few_boundaries_are_still_taken_for_clips() {
    // In this order the optimum had 4 of its 9 boundaries at cuts but only 4 of the 13 cuts
    // at its boundaries, under the third asked before session 22: not taken for clips, F1
    // 0.36.
    taken_for_clips(
        "clips_back_to_back_whose_cuts_meet_few_boundaries_are_still_taken_for_clips",
        30,
        30.0,
    );
}

/// RobotExpressive's clips back to back in the order of `seed` at `fps` are taken for clips
/// back to back, and score F1 above 0.9 (skipped with a notice without `../shared`).
fn taken_for_clips(test: &str, seed: u64, fps: f64) {
    let Some(path) = common::shared(test, "gltf/RobotExpressive.glb") else {
        return;
    };
    let clips = back_to_back(&path, seed, fps);
    let found = run(&clips, Descriptor::Strain).found;
    assert!(found.clips_back_to_back, "{:?}", found.boundaries);
    let f1 = score(
        &found.boundaries,
        &clips.boundaries(),
        clips.frame_count(),
        3,
    )
    .f1;
    assert!(f1 > 0.9, "{f1}: {:?}", found.boundaries);
}

/// F1 at ±3 frames of the automatic method on `creature`, with `blend_placement` or not,
/// and how many boundaries it moved to the middle of a blend.
fn with_blends_or_not(creature: &Animation, blend_placement: bool) -> (f64, usize) {
    let params = Params::default().validate().unwrap();
    let kernel = KernelParams {
        blend_placement,
        ..KernelParams::default()
    };
    let found = auto::segment(creature, &Reference::Frame(0), &params, &kernel, &Silent)
        .unwrap()
        .found;
    let f1 = score(
        &found.boundaries,
        &creature.boundaries(),
        creature.frame_count(),
        3,
    )
    .f1;
    (f1, found.moved_to_blend_middles)
}

/// At 60 and 120 fps a transition of 15–30 frames of 30 fps spans 60 frames, across which
/// the kernel's cost is nearly flat: its boundaries landed 4–19 frames from the blends'
/// middles, or two to a blend. Placed at the middles of the bursts of speed between holds,
/// they score higher on every one of these creatures, none lower (seeds outside both splits
/// and the wider development side; measured when the step was added: a mean of 0.567
/// without it, 0.754 with it).
#[test]
fn long_blends_at_high_frame_rates_get_their_boundaries_at_their_middles() {
    let bodies = [BodyPlan::Quadruped, BodyPlan::Biped, BodyPlan::Serpent];
    let (mut without, mut with) = (0.0, 0.0);
    for i in 0..12 {
        let (frame_rate, transition_frames) = if i < 6 { (120.0, 15) } else { (60.0, 30) };
        let creature = Animation::new(&SynthConfig {
            seed: 601 + i as u64,
            body: bodies[i % 3],
            frame_rate,
            transition_frames,
            sides: 8,
            rings_per_bone: 3,
            ..SynthConfig::default()
        });
        let (off, _) = with_blends_or_not(&creature, false);
        let (on, moved) = with_blends_or_not(&creature, true);
        assert!(
            on >= off,
            "seed {}: {on} with the step, {off} without",
            601 + i
        );
        assert!(moved > 0, "seed {}", 601 + i);
        (without, with) = (without + off / 12.0, with + on / 12.0);
    }
    assert!(
        with >= without + 0.15,
        "{with} with the step, {without} without"
    );
}

/// The creature moved rigidly as a whole: a rotation about a tilted axis and a translation,
/// different in every frame.
fn rigidly_moved(sequence: &Sequence) -> Sequence {
    let frames: Vec<Vec<[f64; 3]>> = (0..sequence.frame_count())
        .map(|f| {
            let angle = 0.05 * f as f64;
            let (s, c) = angle.sin_cos();
            sequence
                .frame(f)
                .unwrap()
                .iter()
                .map(|p| {
                    let (x, y, z) = (p[0], p[1], p[2]);
                    [
                        c * x - s * z + 0.3 * f as f64,
                        y + 0.01 * f as f64,
                        s * x + c * z,
                    ]
                })
                .collect()
        })
        .collect();
    Sequence::new(sequence.topology().clone(), frames).unwrap()
}

#[test]
fn rigid_motion_of_the_whole_sequence_changes_no_boundary() {
    let original = creature(&SynthConfig {
        sides: 8,
        rings_per_bone: 3,
        ..SynthConfig::default()
    })
    .sequence;
    let moved = rigidly_moved(&original);
    for descriptor in [
        Descriptor::Strain,
        Descriptor::Rotation,
        Descriptor::StrainAndRotation,
    ] {
        let a = run(&original, descriptor).found.boundaries;
        let b = run(&moved, descriptor).found.boundaries;
        assert_eq!(a, b, "{descriptor:?}");
    }
}

/// Normalised descriptors of a creature, for the route-against-route tests.
fn normalised(frames: usize) -> StrainMatrix {
    let animation = Animation::new(&SynthConfig {
        seed: 7,
        frames: Some(frames),
        sides: 8,
        rings_per_bone: 3,
        ..SynthConfig::default()
    });
    strain_values(&animation)
}

/// Penalised optimal partitioning by its own recurrence, F(t) = min_s F(s) + C(s, t) + β,
/// with C by its definition: the route the K-table's choice must agree with.
fn penalised_directly(
    kernel: &deformseg::dissimilarity::matrix::SquareMatrix,
    beta: f64,
    min: usize,
) -> Vec<usize> {
    let frames = kernel.size();
    let mut best = vec![f64::INFINITY; frames + 1];
    let mut from = vec![0; frames + 1];
    best[0] = 0.0;
    for t in min..=frames {
        for s in (0..=t - min).filter(|&s| s == 0 || s >= min) {
            let value = best[s] + segment_cost(kernel, s, t) + beta;
            if value < best[t] {
                best[t] = value;
                from[t] = s;
            }
        }
    }
    let mut starts = Vec::new();
    let mut t = frames;
    while t > 0 {
        t = from[t];
        starts.push(t);
    }
    starts.reverse();
    starts
}

#[test]
fn the_penalised_route_and_the_table_of_every_k_give_one_segmentation() {
    // `segment` takes the penalised optimum directly on a short sequence; the table of every
    // K (which the study and the slope heuristic use) must give the same boundaries and
    // strengths, on directions with rest placement (a face) and on the descriptors (a
    // creature), with each descriptor's own β and ratio.
    let face = Face::new(&FaceConfig {
        seed: 502,
        frames: 500,
        ..FaceConfig::default()
    });
    let creature = normalised(400);
    for (values, embedding) in [
        (strain_values(&face), Embedding::Directions),
        (creature.clone(), Embedding::Descriptors),
        (creature, Embedding::Directions),
    ] {
        for descriptor in [Descriptor::Strain, Descriptor::StrainAndRotation] {
            let params = KernelParams {
                embedding,
                off_rest: None,
                clips_at_cuts: false,
                ..KernelParams::for_descriptor(descriptor)
            };
            let direct = segment(&values, &params);
            let table = KernelTable::new(&values, &params).segmentation(&values, params.penalty);
            assert_eq!(
                direct.boundaries, table.boundaries,
                "{embedding:?}, {descriptor:?}"
            );
            assert_eq!(
                direct.strengths, table.strengths,
                "{embedding:?}, {descriptor:?}"
            );
            assert_eq!(
                direct.selection, table.selection,
                "{embedding:?}, {descriptor:?}"
            );
            assert_eq!(direct.max_segments, table.max_segments);
            assert!(direct.boundaries.len() > 2, "{:?}", direct.boundaries);
        }
    }
}

#[test]
fn a_penalised_optimum_over_k_max_is_capped_as_the_table_caps_it() {
    // A tiny β would cut the creature every few frames; K_max caps it, on both routes.
    let values = normalised(400);
    let params = KernelParams {
        penalty: Penalty::PerSegment(1e-4),
        max_segments_per_frame: 0.01,
        off_rest: None,
        clips_at_cuts: false,
        transition_ratio: 0.0,
        ..KernelParams::default()
    };
    let direct = segment(&values, &params);
    let table = KernelTable::new(&values, &params).segmentation(&values, params.penalty);
    assert_eq!(direct.max_segments, 10);
    assert_eq!(direct.boundaries.len(), 10, "{:?}", direct.boundaries);
    assert_eq!(direct.boundaries, table.boundaries);
}

#[test]
fn the_penalised_choice_from_every_k_agrees_with_penalised_partitioning() {
    let values = normalised(90);
    let distances = frame_dissimilarity(&values);
    let bandwidth = median_distance(&distances);
    let kernel = into_kernel(distances, KernelKind::Gaussian, bandwidth);
    let partitions = Partitions::compute(&kernel, 45, 2);
    for beta in [0.5, 2.0, 3.0, 8.0] {
        let chosen = choose(partitions.costs(), 90, 1, Penalty::PerSegment(beta));
        assert_eq!(
            partitions.boundaries(chosen.segments),
            penalised_directly(&kernel, beta, 2),
            "β = {beta}"
        );
    }
}

#[test]
fn chunked_and_whole_routes_agree_within_a_frame() {
    let values = normalised(900);
    let whole = segment(&values, &KernelParams::default());
    let chunked = segment(
        &values,
        &KernelParams {
            dp_frames: 300,
            ..KernelParams::default()
        },
    );
    assert_eq!((whole.chunk_frames, chunked.chunk_frames), (0, 300));
    // A creature's boundaries do not pass through rest, on either route.
    assert_eq!(
        (whole.embedding, chunked.embedding),
        (Embedding::Descriptors, Embedding::Descriptors)
    );
    assert_eq!(
        whole.boundaries.len(),
        chunked.boundaries.len(),
        "{:?} vs {:?} (h {} vs {})",
        whole.boundaries,
        chunked.boundaries,
        whole.bandwidth,
        chunked.bandwidth
    );
    for (a, b) in whole.boundaries.iter().zip(&chunked.boundaries) {
        assert!(
            a.abs_diff(*b) <= 1,
            "{:?} vs {:?}",
            whole.boundaries,
            chunked.boundaries
        );
    }
    assert_eq!(chunked.strengths.len(), chunked.boundaries.len() - 1);
}

#[test]
fn a_long_sequence_judged_on_sampled_chunks_is_judged_as_on_all_of_them() {
    // In chunks of 300 frames: a creature of 2,400 frames (10 chunks, 4 sampled) and a face
    // of 1,800 (8 chunks), seeds outside both splits.
    let face = Face::new(&FaceConfig {
        seed: 3006,
        frames: 1800,
        shapes: 10,
        ..FaceConfig::default()
    });
    let face = strain_values(&face);
    let chunks = KernelParams {
        dp_frames: 300,
        ..KernelParams::default()
    };
    let directions_only = KernelParams {
        off_rest: None,
        ..chunks
    };
    for (values, is_face) in [(normalised(2400), false), (face, true)] {
        let on_all = segment(&values, &directions_only);
        assert_eq!(on_all.chunk_frames, 300);
        assert_eq!(on_all.through_rest, is_face);
        assert_eq!(sampled_through_rest(&values, &chunks, 3.0), is_face);
        let expected = if is_face {
            on_all
        } else {
            segment(&values, &chunks.second_pass().unwrap())
        };
        assert_eq!(segment(&values, &chunks), expected);
        // Without step 5's drop the sampled chunks measure no strength; the judgement
        // still agrees with the one on every chunk.
        let keeping_unpaid = KernelParams {
            unpaid_boundaries: false,
            ..directions_only
        };
        assert_eq!(segment(&values, &keeping_unpaid).through_rest, is_face);
        let chunks_keeping_unpaid = KernelParams {
            unpaid_boundaries: false,
            ..chunks
        };
        assert_eq!(
            sampled_through_rest(&values, &chunks_keeping_unpaid, 3.0),
            is_face
        );
    }
}

#[test]
fn decimated_and_full_rate_tables_agree_within_a_frame() {
    let values = normalised(900);
    let penalty = Penalty::PerSegment(2.0);
    let full = KernelTable::new(&values, &KernelParams::default()).segmentation(&values, penalty);
    let params = KernelParams {
        dp_frames: 300,
        ..KernelParams::default()
    };
    let decimated = KernelTable::new(&values, &params).segmentation(&values, penalty);
    assert_eq!(full.decimation, 1);
    assert_eq!(decimated.decimation, 3);
    assert_eq!(full.boundaries.len(), decimated.boundaries.len());
    for (a, b) in full.boundaries.iter().zip(&decimated.boundaries) {
        assert!(
            a.abs_diff(*b) <= 1,
            "{:?} vs {:?}",
            full.boundaries,
            decimated.boundaries
        );
    }
}

#[test]
fn strengths_rank_true_boundaries_above_spurious_ones() {
    let animation = Animation::new(&SynthConfig {
        seed: 11,
        sides: 8,
        rings_per_bone: 3,
        ..SynthConfig::default()
    });
    let found = run(&animation, Descriptor::Strain).found;
    assert_eq!(found.strengths.len(), found.boundaries.len() - 1);
    assert!(found.strengths.iter().all(|&s| s >= 0.0));
    // Keeping the strongest N, for N the true count, keeps boundaries near the truth.
    let truth = animation.boundaries();
    let mut ranked: Vec<(f64, usize)> = found
        .strengths
        .iter()
        .zip(&found.boundaries[1..])
        .map(|(&s, &b)| (s, b))
        .collect();
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
    let kept = ranked.len().min(truth.len() - 1);
    let mut strongest: Vec<usize> = std::iter::once(0)
        .chain(ranked[..kept].iter().map(|r| r.1))
        .collect();
    strongest.sort_unstable();
    let f1 = score(&strongest, &truth, animation.frame_count(), 3).f1;
    assert!(f1 >= 0.8, "F1 {f1}: {strongest:?} vs {truth:?}");
}

#[test]
fn two_gallop_cycles_segment_alike_with_the_automatic_method() {
    let Some(folder) = common::shared(
        "two_gallop_cycles_segment_alike_with_the_automatic_method",
        "horse-gallop",
    ) else {
        return;
    };
    let sequence = MeshFiles::open(&folder).unwrap();
    let params = Params::default().validate().unwrap();
    // The shipped penalty, which finds the gallop one motion, and a small one that cuts it
    // into phases: either way the two cycles must agree.
    for penalty in [Penalty::default(), Penalty::PerSegment(0.25)] {
        let kernel = KernelParams {
            penalty,
            ..KernelParams::default()
        };
        let boundaries = auto::segment(&sequence, &Reference::Frame(0), &params, &kernel, &Silent)
            .unwrap()
            .found
            .boundaries;
        let near = |target: usize| boundaries.iter().any(|&b| b.abs_diff(target) <= 1);
        for &b in boundaries.iter().filter(|&&b| b > 0) {
            let partner = if b < 24 { b + 24 } else { b - 24 };
            assert!(
                partner >= 48 || partner == 0 || near(partner),
                "{penalty:?}: boundary {b} has no partner near {partner} in {boundaries:?}"
            );
        }
        eprintln!("horse-gallop, {penalty:?}: {boundaries:?}");
    }
}

/// `rest` (V × 3) warped into another body: 30% longer along x, 20% flatter along y and
/// bent upwards towards the ends of x — neither rigid nor affine.
fn another_body(rest: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let extent = rest
        .iter()
        .map(|p| p[0].abs())
        .fold(0.0, f64::max)
        .max(1e-9);
    rest.iter()
        .map(|p| {
            let along = p[0] / extent;
            [
                1.3 * p[0],
                0.8 * p[1] + 0.15 * extent * along * along,
                0.9 * p[2],
            ]
        })
        .collect()
}

#[test]
fn the_same_motion_carried_onto_another_body_segments_alike() {
    for body in [BodyPlan::Quadruped, BodyPlan::Biped] {
        let source = creature(&SynthConfig {
            seed: 5,
            body,
            ..SynthConfig::default()
        });
        let rest = source.sequence.frame(0).unwrap().into_owned();
        let target = transfer(&source.sequence, &rest, &another_body(&rest)).unwrap();
        // The target is another shape: its first frame is far from the source's.
        let first = target.frame(0).unwrap();
        let apart = first
            .iter()
            .zip(&rest)
            .map(|(p, q)| (0..3).map(|i| (p[i] - q[i]).powi(2)).sum::<f64>().sqrt())
            .fold(0.0, f64::max);
        assert!(apart > 0.01, "{apart} m");
        for descriptor in [Descriptor::Strain, Descriptor::Rotation] {
            let original = run(&source.sequence, descriptor).found.boundaries;
            let carried = run(&target, descriptor).found.boundaries;
            assert_eq!(
                original.len(),
                carried.len(),
                "{body:?} {descriptor:?}: {original:?} against {carried:?}"
            );
            for (a, b) in original.iter().zip(&carried) {
                assert!(
                    a.abs_diff(*b) <= 1,
                    "{body:?} {descriptor:?}: {original:?} against {carried:?}"
                );
            }
        }
    }
}

/// Regression: a mesh that does not deform (here it turns rigidly as a whole) strains by
/// nothing, so step 0 took it for a mesh of rigid parts, and it was said to be one with the
/// rotation's floor notice beside it ("no turning parts"). It is one segment, with one
/// notice that says it neither deforms nor turns; rigid pieces that turn keep theirs.
#[test]
fn a_mesh_that_does_not_deform_is_not_said_to_be_of_rigid_parts() {
    let pose = creature(&SynthConfig {
        frames: Some(2),
        triangles: Some(200),
        ..SynthConfig::default()
    })
    .sequence;
    let turning = deformseg::synth::rigid_motion::turning(&pose.frames()[0], pose.topology(), 60);
    let found = run(&turning, Descriptor::Strain);
    assert_eq!(found.found.boundaries, vec![0]);
    assert_eq!(found.notices.len(), 1, "{:?}", found.notices);
    assert!(
        found.notices[0].starts_with("no deformation and no turning parts"),
        "{:?}",
        found.notices
    );
    let (arms, _) = common::hinged_arms();
    let switched = run(&arms, Descriptor::Strain);
    assert!(switched.notices.iter().any(|n| n.contains("rigid parts")));
}
