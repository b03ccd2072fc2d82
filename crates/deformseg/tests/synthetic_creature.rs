//! The synthetic creature's true action boundaries are found by the whole pipeline.

use deformseg::evaluation::metrics::{nearest_within, unmatched};
use deformseg::params::Params;
use deformseg::pipeline::{Reference, analyse};
use deformseg::synth::{SynthConfig, creature};

/// The θ1 this test states: the demo's (see docs/method.md for why it is below 0.8).
const THETA1: f64 = 0.6;
const TOLERANCE: usize = 3;

#[test]
fn every_true_boundary_is_found_within_three_frames_for_six_seeds() {
    let params = Params {
        theta1: THETA1,
        ..Params::default()
    }
    .validate()
    .unwrap();
    for seed in 1..=6 {
        let synthetic = creature(&SynthConfig {
            seed,
            ..SynthConfig::default()
        });
        let analysis = analyse(&synthetic.sequence, &Reference::Frame(0), &params).unwrap();
        let found = analysis.boundaries();
        let matches = nearest_within(&synthetic.boundaries, &found, TOLERANCE);
        assert!(
            matches.iter().all(Option::is_some),
            "seed {seed}: truth {:?}, found {found:?}",
            synthetic.boundaries
        );
        assert!(
            unmatched(&found, &synthetic.boundaries, TOLERANCE).is_empty(),
            "seed {seed}: extra boundaries in {found:?} (truth {:?})",
            synthetic.boundaries
        );
    }
}

#[test]
fn generator_is_deterministic_and_its_truth_is_consistent() {
    let config = SynthConfig {
        seed: 42,
        ..SynthConfig::default()
    };
    let (a, b) = (creature(&config), creature(&config));
    assert_eq!(a.sequence, b.sequence);
    assert_eq!(a.boundaries, b.boundaries);
    let frames = a.sequence.frames().len();
    assert_eq!(a.actions.first().unwrap().start, 0);
    assert_eq!(a.actions.last().unwrap().end, frames - 1);
    for pair in a.actions.windows(2) {
        assert_eq!(pair[0].end + 1, pair[1].start);
    }
}

#[test]
fn rest_frame_is_the_reference_and_has_zero_strain() {
    let synthetic = creature(&SynthConfig::default());
    let params = Params {
        keep_strains: true,
        ..Params::default()
    }
    .validate()
    .unwrap();
    let analysis = analyse(&synthetic.sequence, &Reference::Frame(0), &params).unwrap();
    assert!(
        analysis
            .strains
            .as_ref()
            .unwrap()
            .frame(0)
            .iter()
            .all(|&s| s.abs() < 1e-12)
    );
    assert_eq!(analysis.degenerate_triangles, 0);
}

#[test]
fn every_body_plan_has_consistent_truth_and_noise_is_deterministic() {
    use deformseg::sequence::FrameSource;
    use deformseg::synth::{Animation, BodyPlan};
    for body in [BodyPlan::Quadruped, BodyPlan::Biped, BodyPlan::Serpent] {
        let config = SynthConfig {
            body,
            noise: 0.001,
            frame_rate: 60.0,
            ..SynthConfig::default()
        };
        let animation = Animation::new(&config);
        let actions = animation.actions();
        assert_eq!(actions.len(), 7, "{body:?}");
        assert_eq!(actions.last().unwrap().end, animation.frame_count() - 1);
        for pair in actions.windows(2) {
            assert_eq!(pair[0].end + 1, pair[1].start);
            assert_ne!(
                pair[0].label, pair[1].label,
                "{body:?}: an action follows itself"
            );
        }
        // 60 fps doubles the 24–40-frame actions.
        assert!(
            actions.iter().all(|a| a.end - a.start + 1 >= 40),
            "{body:?}"
        );
        // The same frame twice, in any order, has the same noise.
        assert_eq!(animation.frame(5).unwrap(), animation.frame(5).unwrap());
        let quiet = Animation::new(&SynthConfig {
            noise: 0.0,
            ..config
        });
        assert_ne!(animation.frame(5).unwrap(), quiet.frame(5).unwrap());
    }
    assert!(deformseg::evaluation::suite::cases().len() >= 20);
}

#[test]
fn strains_are_dropped_unless_asked_for() {
    let synthetic = creature(&SynthConfig::default());
    let params = Params::default().validate().unwrap();
    let analysis = analyse(&synthetic.sequence, &Reference::Frame(0), &params).unwrap();
    assert!(analysis.strains.is_none());
    let kept = Params {
        keep_strains: true,
        ..Params::default()
    }
    .validate()
    .unwrap();
    let with = analyse(&synthetic.sequence, &Reference::Frame(0), &kept).unwrap();
    assert_eq!(with.strains.as_ref().unwrap().frames(), with.frames());
    assert_eq!(with.boundaries(), analysis.boundaries());
}

/// Regression: fit-theta printed the ends of its best interval, rounded up, and
/// `segment --theta1 <end>` then gave another segmentation (F1 0.77 instead of 0.857). The
/// fit's `theta1` is one value inside the interval: segmenting every fitted sequence at it,
/// as `segment --theta1` does, gives the fitted mean F1 exactly; `--theta1 auto` likewise
/// reproduces at the value it reports.
#[test]
fn the_fitted_theta1_reproduces_the_fitted_f1_when_segmenting_again() {
    use deformseg::evaluation::fit_theta::{analyse_with_auto_theta1, fit, sweep};
    use deformseg::evaluation::metrics::score;
    use deformseg::progress::Silent;
    let params = Params::default().validate().unwrap().dense();
    let mut fitted = Vec::new();
    let mut sequences = Vec::new();
    for seed in [5, 11, 17] {
        let synthetic = creature(&SynthConfig {
            seed,
            ..SynthConfig::default()
        });
        let analysis = analyse(&synthetic.sequence, &Reference::Frame(0), &params).unwrap();
        let within = analysis.within_segment.as_ref().unwrap();
        let intervals = sweep(within, params.theta2() * analysis.frames() as f64);
        fitted.push((intervals, synthetic.boundaries.clone(), analysis.frames()));
        sequences.push(synthetic);
    }
    let result = fit(&fitted, TOLERANCE);
    assert!(result.theta1 > result.best.0 && result.theta1 <= result.best.1);
    let chosen = params.with_theta1(result.theta1).unwrap();
    let mut total = 0.0;
    for synthetic in &sequences {
        let found = analyse(&synthetic.sequence, &Reference::Frame(0), &chosen)
            .unwrap()
            .boundaries();
        total += score(
            &found,
            &synthetic.boundaries,
            synthetic.sequence.frames().len(),
            TOLERANCE,
        )
        .f1;
        // The auto choice, too, reproduces at the θ1 it reports.
        let (auto, theta1) =
            analyse_with_auto_theta1(&synthetic.sequence, &Reference::Frame(0), &params, &Silent)
                .unwrap();
        let again = analyse(
            &synthetic.sequence,
            &Reference::Frame(0),
            &params.with_theta1(theta1).unwrap(),
        )
        .unwrap();
        assert_eq!(again.boundaries(), auto.boundaries(), "auto θ1 {theta1}");
        // Printed with few digits: no 17-digit values.
        assert!(theta1.to_string().len() <= 8, "{theta1}");
    }
    let mean = total / sequences.len() as f64;
    assert_eq!(mean, result.f1, "θ1 {} in {:?}", result.theta1, result.best);
    assert!(result.theta1.to_string().len() <= 10, "{}", result.theta1);
}

#[test]
fn a_hold_repeats_one_pose_bit_for_bit_and_shifts_the_truth() {
    use deformseg::sequence::FrameSource;
    use deformseg::synth::Animation;
    let plain = Animation::new(&SynthConfig::default());
    let held = Animation::new(&SynthConfig {
        hold_frames: 50,
        ..SynthConfig::default()
    });
    assert_eq!(held.frame_count(), plain.frame_count() + 50);
    let first = plain.boundaries()[1];
    let (a, b) = (held.boundaries(), plain.boundaries());
    assert_eq!(a[0], 0);
    for (h, p) in a.iter().zip(&b).skip(1) {
        assert_eq!(*h, p + 50);
    }
    // The held frames are the frame before the second action's start, exactly.
    let start = first - 4 / 2; // the second action's start: the boundary is mid-transition
    let pose = held.frame(start - 1).unwrap().into_owned();
    for index in start..start + 50 {
        assert_eq!(
            held.frame(index).unwrap().into_owned(),
            pose,
            "frame {index}"
        );
    }
    assert_eq!(held.frame(start + 50).unwrap(), plain.frame(start).unwrap());
    // With --frames, the hold is part of the total.
    let sized = Animation::new(&SynthConfig {
        frames: Some(600),
        hold_frames: 300,
        triangles: Some(100),
        ..SynthConfig::default()
    });
    assert_eq!(sized.frame_count(), 600);
}

/// Regression: with `frames` set, an action cut at the very end could put its boundary (the
/// middle of its transition) past the last frame, and `demo --frames 120` wrote
/// `truth.json` with a boundary at 120.
#[test]
fn no_true_boundary_falls_past_the_last_frame() {
    use deformseg::synth::Animation;
    for frames in 100..160 {
        let animation = Animation::new(&SynthConfig {
            frames: Some(frames),
            triangles: Some(60),
            ..SynthConfig::default()
        });
        let boundaries = animation.boundaries();
        assert!(
            boundaries.iter().all(|&b| b < frames),
            "{frames}: {boundaries:?}"
        );
        let actions = animation.actions();
        assert_eq!(actions.len(), boundaries.len());
        assert_eq!(actions.last().unwrap().end, frames - 1);
    }
}

/// Regression: the truth of a transition was frame ⌊T / 2⌋ of it, so a cut (one frame of
/// transition, whose frame still shows the old pose) had its boundary on the last frame of
/// the old pose, one before the jump that the paper's method and the automatic one both find
/// (session 21). Now it is the first frame whose blend weight is ½ or more, ⌈T / 2⌉ in: the
/// first frame of the new pose for a cut.
#[test]
fn a_cut_s_true_boundary_is_the_first_frame_of_the_new_pose() {
    use deformseg::sequence::FrameSource;
    use deformseg::synth::Animation;
    let step = |animation: &Animation, to: usize| -> f64 {
        let (before, after) = (
            animation.frame(to - 1).unwrap(),
            animation.frame(to).unwrap(),
        );
        before
            .iter()
            .zip(after.iter())
            .map(|(a, b)| (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>())
            .sum::<f64>()
            .sqrt()
    };
    for seed in [510, 511, 512] {
        let config = |transition_frames| SynthConfig {
            seed,
            transition_frames,
            ..SynthConfig::default()
        };
        let cut = Animation::new(&config(1));
        for &boundary in &cut.boundaries()[1..] {
            // The jump is into the boundary frame: larger than the steps either side.
            let jump = step(&cut, boundary);
            for other in [boundary - 1, boundary + 1] {
                assert!(
                    jump > 2.0 * step(&cut, other),
                    "seed {seed}: boundary {boundary}, jump {jump}, step into {other}"
                );
            }
        }
        // The same script with three frames of transition: its boundaries are one frame
        // later than the cut's (frame 2 of the three, weight 0.74; frame 1 has 0.26), and
        // with two frames they are the cut's (frame 1 of the two, weight ½).
        let shifted: Vec<usize> = cut.boundaries()[1..].iter().map(|b| b + 1).collect();
        assert_eq!(Animation::new(&config(3)).boundaries()[1..], shifted[..]);
        assert_eq!(
            Animation::new(&config(2)).boundaries(),
            cut.boundaries(),
            "seed {seed}"
        );
    }
}
