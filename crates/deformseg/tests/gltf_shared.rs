//! Real glTF files, when `../shared/data/gltf` is present (it is in CI): RobotExpressive's 14
//! named clips, and the Fox's skinned animation checked against an independent bake of it
//! (`../shared/data/fox-baked`). Skips with a notice otherwise.

mod common;

use common::shared;

use deformseg::descriptor::strain::ReferenceShape;
use deformseg::io::gltf::{self, GltfOptions};
use deformseg::io::mesh_files::MeshFiles;
use deformseg::sequence::FrameSource;

const ROBOT_CLIPS: [&str; 14] = [
    "Dance", "Death", "Idle", "Jump", "No", "Punch", "Running", "Sitting", "Standing", "ThumbsUp",
    "Walking", "WalkJump", "Wave", "Yes",
];

#[test]
fn robot_expressive_yields_its_fourteen_named_clips_back_to_back() {
    let Some(path) = shared(
        "robot_expressive_yields_its_fourteen_named_clips_back_to_back",
        "gltf/RobotExpressive.glb",
    ) else {
        return;
    };
    let sequence = gltf::open(&path, &GltfOptions::default()).unwrap();
    let names: Vec<&str> = sequence.clips().iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ROBOT_CLIPS);
    let mut next = 0;
    for clip in sequence.clips() {
        assert_eq!(clip.first, next, "{clip:?}");
        assert!(clip.last > clip.first, "{clip:?}");
        next = clip.last + 1;
    }
    assert_eq!(next, sequence.frame_count());
    for index in [0, sequence.frame_count() / 2, sequence.frame_count() - 1] {
        let frame = sequence.frame(index).unwrap();
        assert_eq!(frame.len(), sequence.topology().vertex_count);
        assert!(frame.iter().flatten().all(|c| c.is_finite()));
    }
    let one = gltf::open(
        &path,
        &GltfOptions {
            fps: 30.0,
            animation: Some("Wave".into()),
            ..GltfOptions::default()
        },
    )
    .unwrap();
    assert_eq!(one.clips().len(), 1);
    let wave = &sequence.clips()[12];
    assert_eq!(one.frame_count(), wave.last - wave.first + 1);
}

/// The Fox's rest-pose bounding box from its POSITION accessor's min/max, grown by half its
/// size on every side: a running fox stays within that.
fn plausible_box(frames: &[Vec<[f64; 3]>]) -> ([f64; 3], [f64; 3]) {
    let first = &frames[0];
    let low: [f64; 3] =
        std::array::from_fn(|a| first.iter().map(|p| p[a]).fold(f64::INFINITY, f64::min));
    let high: [f64; 3] =
        std::array::from_fn(|a| first.iter().map(|p| p[a]).fold(f64::NEG_INFINITY, f64::max));
    let size: Vec<f64> = (0..3).map(|a| high[a] - low[a]).collect();
    let reach = size.iter().cloned().fold(0.0, f64::max) * 0.5;
    (
        std::array::from_fn(|a| low[a] - reach),
        std::array::from_fn(|a| high[a] + reach),
    )
}

#[test]
fn fox_is_one_skinned_animation_with_plausible_frames_and_sound_triangles() {
    let Some(path) = shared(
        "fox_is_one_skinned_animation_with_plausible_frames_and_sound_triangles",
        "gltf/Fox.glb",
    ) else {
        return;
    };
    let sequence = gltf::open(&path, &GltfOptions::default()).unwrap();
    assert_eq!(sequence.clips().len(), 1);
    assert!(sequence.frame_count() > 400, "{}", sequence.frame_count());
    let frames: Vec<Vec<[f64; 3]>> = (0..sequence.frame_count())
        .map(|i| sequence.frame(i).unwrap().into_owned())
        .collect();
    let (low, high) = plausible_box(&frames);
    for (index, frame) in frames.iter().enumerate() {
        for p in frame {
            assert!(
                (0..3).all(|a| p[a] >= low[a] && p[a] <= high[a]),
                "frame {index}: {p:?} outside {low:?}..{high:?}"
            );
        }
        let shape = ReferenceShape::new(frame, sequence.topology());
        assert_eq!(
            shape.degenerate_count(),
            0,
            "frame {index} has degenerate triangles"
        );
    }
}

/// Our sampler against an independent linear-blend-skinning bake of the same take: every
/// vertex, matched to the baked vertex at its rest position, agrees to within 10⁻⁵ of the
/// fox's length in every frame (the bake's OBJ files hold about six significant digits).
/// Both sample the take from 0 s at 30 fps; its LINEAR keys start at 0.04 s.
#[test]
fn fox_matches_an_independent_bake() {
    let (Some(path), Some(baked)) = (
        shared("fox_matches_an_independent_bake", "gltf/Fox.glb"),
        shared("fox_matches_an_independent_bake", "fox-baked"),
    ) else {
        return;
    };
    let sequence = gltf::open(&path, &GltfOptions::default()).unwrap();
    let baked = MeshFiles::open(&baked).unwrap();
    let ours0 = sequence.frame(0).unwrap();
    let theirs0 = baked.frame(0).unwrap();
    let nearest: Vec<usize> = ours0
        .iter()
        .map(|p| {
            (0..theirs0.len())
                .min_by(|&a, &b| distance(p, &theirs0[a]).total_cmp(&distance(p, &theirs0[b])))
                .unwrap()
        })
        .collect();
    let size = (0..3)
        .map(|a| {
            let values = ours0.iter().map(|p| p[a]);
            values.clone().fold(f64::NEG_INFINITY, f64::max) - values.fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max);
    assert_eq!(baked.frame_count(), sequence.frame_count());
    let mut worst: f64 = 0.0;
    for index in 0..sequence.frame_count() {
        let (ours, theirs) = (sequence.frame(index).unwrap(), baked.frame(index).unwrap());
        for (p, &k) in ours.iter().zip(&nearest) {
            worst = worst.max(distance(p, &theirs[k]));
        }
    }
    println!("largest deviation from the bake: {worst:.2e} (fox length {size:.3})");
    assert!(
        worst < 1e-5 * size,
        "largest deviation {worst} against size {size}"
    );
}

fn distance(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}
