//! The tie rule (docs/method.md, "Ties"): decisions between D_s values that are
//! mathematically equal do not depend on rounding, storage, path or thread count.

use std::path::{Path, PathBuf};

use deformseg::io::input::{self, InputOptions};
use deformseg::io::mesh_file::MeshFormat;
use deformseg::io::mesh_files::write_folder;
use deformseg::io::{npz, pc2};
use deformseg::mesh::{Positions, Topology};
use deformseg::params::{MatrixPath, Params};
use deformseg::pipeline::{Reference, analyse};
use deformseg::sequence::{FrameSource, Sequence};

/// A strip of `columns` × 2 quads along x, curled in its plane with curvature κ: the centre
/// line keeps its length and the sides stretch by 1 − κ·v, so strain follows κ.
fn curled_strip(curvature: f64, columns: usize) -> Positions {
    let mut positions = Vec::new();
    for i in 0..=columns {
        let u = i as f64 / columns as f64 * 2.0;
        let angle = curvature * u;
        let (centre, normal) = if curvature.abs() < 1e-12 {
            ([u, 0.0], [0.0, 1.0])
        } else {
            (
                [angle.sin() / curvature, (1.0 - angle.cos()) / curvature],
                [-angle.sin(), angle.cos()],
            )
        };
        for v in [-0.2, 0.0, 0.2] {
            positions.push([centre[0] + v * normal[0], centre[1] + v * normal[1], 0.0]);
        }
    }
    positions
}

fn strip_topology(columns: usize) -> Topology {
    let mut triangles = Vec::new();
    for i in 0..columns as u32 {
        for j in 0..2u32 {
            let (a, b) = (3 * i + j, 3 * (i + 1) + j);
            triangles.push([a, b, b + 1]);
            triangles.push([a, b + 1, a + 1]);
        }
    }
    Topology {
        vertex_count: 3 * (columns + 1),
        triangles,
    }
}

/// A wag repeated exactly three times (each pose computed afresh from its own time, so the
/// copies differ in their last bits), a hold, and a faster wag about a bent pose; with its
/// true boundaries.
fn repeated_wag_then_hold() -> (Sequence, Vec<usize>) {
    let columns = 12;
    let mut frames = Vec::new();
    for t in 0..60 {
        let phase = std::f64::consts::TAU * f64::from(t) / 20.0;
        // Not odd in time: a pose and its mirror image (κ and −κ) are equal only up to the
        // rounding of float32 positions, which no tolerance of 1e-9 should be asked to hide.
        frames.push(curled_strip(
            0.8 * phase.sin() + 0.35 * (2.0 * phase).sin(),
            columns,
        ));
    }
    for _ in 0..40 {
        frames.push(curled_strip(1.6, columns));
    }
    for t in 0..48 {
        let phase = std::f64::consts::TAU * f64::from(t) / 12.0;
        frames.push(curled_strip(-0.9 + 0.3 * phase.sin(), columns));
    }
    let sequence = Sequence::new(strip_topology(columns), frames).unwrap();
    (sequence, vec![0, 60, 100])
}

/// The sequence written as OBJ (float64 text), PC2 (float32), NPZ float32 and float64.
fn written(sequence: &Sequence, dir: &Path) -> Vec<(&'static str, Vec<PathBuf>, InputOptions)> {
    let obj = dir.join("obj");
    std::fs::create_dir(&obj).unwrap();
    write_folder(sequence, &obj, "frame", MeshFormat::Obj, false).unwrap();
    let topology = InputOptions {
        topology: Some(obj.join("frame-0001.obj")),
        ..InputOptions::default()
    };
    let cache = dir.join("cache.pc2");
    pc2::write(std::fs::File::create(&cache).unwrap(), sequence, 1.0).unwrap();
    let single = dir.join("single.npz");
    npz::write(std::fs::File::create(&single).unwrap(), sequence, false).unwrap();
    let double = dir.join("double.npz");
    npz::write(std::fs::File::create(&double).unwrap(), sequence, true).unwrap();
    vec![
        ("OBJ", vec![obj], InputOptions::default()),
        ("PC2", vec![cache], topology),
        ("NPZ f32", vec![single], InputOptions::default()),
        ("NPZ f64", vec![double], InputOptions::default()),
    ]
}

fn boundaries_with(
    source: &dyn FrameSource,
    theta1: f64,
    matrices: MatrixPath,
    threads: usize,
) -> Vec<usize> {
    let params = Params {
        theta1,
        matrices,
        ..Params::default()
    }
    .validate()
    .unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| analyse(source, &Reference::Frame(0), &params))
        .unwrap()
        .boundaries()
}

/// The θ1 of a grid whose ρ is far (1e-5 relative) from every D_s: there the decisions
/// that can differ are between equal values only, not against ρ.
fn thetas_away_from_every_value(sequence: &Sequence) -> Vec<f64> {
    let dense = Params {
        matrices: MatrixPath::Dense,
        ..Params::default()
    };
    let analysis = analyse(sequence, &Reference::Frame(0), &dense.validate().unwrap()).unwrap();
    let within = analysis.within_segment.as_ref().unwrap();
    (4..=18)
        .map(|i| f64::from(i) * 0.05)
        .filter(|theta| {
            let rho = theta * analysis.max_dissimilarity;
            (0..within.size())
                .flat_map(|p| within.upper_row(p))
                .all(|&v| (v - rho).abs() > 1e-5 * rho)
        })
        .collect()
}

#[test]
fn repeated_poses_segment_alike_from_every_format_path_and_thread_count() {
    let (sequence, truth) = repeated_wag_then_hold();
    let dir = tempfile::tempdir().unwrap();
    let thetas = thetas_away_from_every_value(&sequence);
    assert!(thetas.len() >= 8, "{thetas:?}");
    let inputs: Vec<_> = written(&sequence, dir.path())
        .into_iter()
        .map(|(name, paths, options)| (name, input::open(&paths, &options).unwrap()))
        .collect();
    for theta1 in thetas {
        let expected = boundaries_with(&sequence, theta1, MatrixPath::Dense, 1);
        if theta1 == 0.5 {
            // A real segmentation with the motion's changes in it, not a trivial one.
            for boundary in &truth {
                assert!(
                    expected.iter().any(|b| b.abs_diff(*boundary) <= 3),
                    "{expected:?} misses {boundary} of {truth:?}"
                );
            }
        }
        for (name, input) in &inputs {
            for matrices in [MatrixPath::Dense, MatrixPath::Banded] {
                for threads in [1, 2] {
                    let found = boundaries_with(input.source(), theta1, matrices, threads);
                    assert_eq!(
                        found, expected,
                        "θ1 {theta1}: {name}, {matrices:?}, {threads} thread(s)"
                    );
                }
            }
        }
    }
}

#[test]
fn copies_of_a_pose_are_exact_ties_in_the_frame_dissimilarities() {
    // The hold's frames are bit-identical: D_f between any two of them is exactly 0, and
    // the wag's copies one period apart see the same D_f to every other frame, bit for bit.
    let (sequence, _) = repeated_wag_then_hold();
    let params = Params {
        matrices: MatrixPath::Dense,
        keep_frame_dissimilarity: true,
        ..Params::default()
    }
    .validate()
    .unwrap();
    let analysis = analyse(&sequence, &Reference::Frame(0), &params).unwrap();
    let df = analysis.frame_dissimilarity.unwrap();
    for p in 60..100 {
        for q in 60..100 {
            assert_eq!(df.get(p, q), 0.0, "hold frames {p}, {q}");
        }
    }
    let frames = sequence.frame_count();
    let mut equal_rows = 0;
    for p in 0..20 {
        let copy = p + 20;
        if sequence.frames()[p] == sequence.frames()[copy] {
            equal_rows += 1;
            for q in 0..frames {
                assert_eq!(df.get(p, q).to_bits(), df.get(copy, q).to_bits());
            }
        }
    }
    // Some copies differ in their last bits, some do not; the rule must hold either way.
    assert!(equal_rows > 0);
}
