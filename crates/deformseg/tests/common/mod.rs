//! What the library's test files share: a skip that a person sees, and the shared data.
#![allow(dead_code)] // each test file uses only part of it

use std::path::{Path, PathBuf};

use deformseg::mesh::{Positions, Topology};
use deformseg::sequence::{FrameSource, Sequence};
use deformseg::synth::{self, SynthConfig};

/// Records that `test` did not run, and why: printed here (for `--nocapture`) and written
/// to `target/tmp/skipped-<test>.txt`, which `scripts/test` lists after the run, so that a
/// skipped test never reads as passed.
pub fn skipped(test: &str, why: &str) {
    println!("skipped: {why}");
    let file = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("skipped-{test}.txt"));
    let _ = std::fs::write(file, format!("{test}: {why}\n"));
}

/// `../shared/data/<relative>` beside the clone, or `None` (recorded as a skip of `test`)
/// when a fresh clone has no `../shared`.
pub fn shared(test: &str, relative: &str) -> Option<PathBuf> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(relative);
    if path.exists() {
        return Some(path);
    }
    skipped(
        test,
        &format!(
            "{} is absent (a fresh clone has no ../shared)",
            path.display()
        ),
    );
    None
}

/// Rotation by `angle` about the unit axis `axis` (Rodrigues), applied to `p`.
pub fn rotate(axis: [f64; 3], angle: f64, p: [f64; 3]) -> [f64; 3] {
    let (s, c) = angle.sin_cos();
    let dot = axis[0] * p[0] + axis[1] * p[1] + axis[2] * p[2];
    let cross = [
        axis[1] * p[2] - axis[2] * p[1],
        axis[2] * p[0] - axis[0] * p[2],
        axis[0] * p[1] - axis[1] * p[0],
    ];
    std::array::from_fn(|i| p[i] * c + cross[i] * s + axis[i] * dot * (1.0 - c))
}

/// Three separate arms (two triangles each, a square) hinged at the origin; each turns
/// about its own axis through the origin, in three motions of 40 frames: arm 1 is raised by
/// 0.8 rad and swings ±0.1 rad about that (4 swings of 10 frames), then arm 2, then arm 3,
/// while the others rest.
pub fn hinged_arms() -> (Sequence, Vec<usize>) {
    let mut rest: Positions = Vec::new();
    let mut triangles = Vec::new();
    for arm in 0..3u32 {
        let offset = 1.0 + f64::from(arm);
        let base = rest.len() as u32;
        rest.extend([
            [offset, 0.0, 0.0],
            [offset + 1.0, 0.0, 0.0],
            [offset + 1.0, 0.5, 0.0],
            [offset, 0.5, 0.0],
        ]);
        triangles.extend([[base, base + 1, base + 2], [base, base + 2, base + 3]]);
    }
    let topology = Topology {
        vertex_count: rest.len(),
        triangles,
    };
    let axes = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]];
    let frames = (0..120)
        .map(|frame| {
            let angles: Vec<f64> = (0..3)
                .map(|arm| {
                    if frame / 40 == arm {
                        let phase = std::f64::consts::TAU * (frame % 10) as f64 / 10.0;
                        0.8 + 0.1 * phase.sin()
                    } else {
                        0.0
                    }
                })
                .collect();
            rest.iter()
                .enumerate()
                .map(|(vertex, &p)| {
                    let arm = vertex / 4;
                    rotate(axes[arm], angles[arm], p)
                })
                .collect()
        })
        .collect();
    (Sequence::new(topology, frames).unwrap(), vec![0, 40, 80])
}

/// A small synthetic creature (seed 4, 400 triangles) with every coordinate rounded to
/// float32, so that every format, float32 or not, holds exactly the same numbers; and its
/// true boundaries.
pub fn float32_creature() -> (Sequence, Vec<usize>) {
    let config = SynthConfig {
        seed: 4,
        triangles: Some(400),
        ..SynthConfig::default()
    };
    let synthetic = synth::creature(&config);
    let source = &synthetic.sequence;
    let frames = (0..source.frame_count())
        .map(|i| {
            let frame = source.frame(i).unwrap();
            frame
                .iter()
                .map(|p| p.map(|c| f64::from(c as f32)))
                .collect()
        })
        .collect();
    let sequence = Sequence::new(source.topology().clone(), frames).unwrap();
    (sequence, synthetic.boundaries)
}

/// Every frame of `source`, in memory.
pub fn frames_of(source: &dyn FrameSource) -> Vec<Vec<[f64; 3]>> {
    (0..source.frame_count())
        .map(|i| source.frame(i).unwrap().into_owned())
        .collect()
}

/// The paper's boundaries at θ1 = 0.6, from frame 0, of the input at `path` read with the
/// default options: what the tests of each format compare between two files.
pub fn boundaries_at_theta_0_6(path: &Path) -> Vec<usize> {
    let params = deformseg::params::Params {
        theta1: 0.6,
        ..deformseg::params::Params::default()
    }
    .validate()
    .unwrap();
    let options = deformseg::io::input::InputOptions::default();
    let input = deformseg::io::input::open(&[path.to_path_buf()], &options).unwrap();
    deformseg::pipeline::analyse(
        input.source(),
        &deformseg::pipeline::Reference::Frame(0),
        &params,
    )
    .unwrap()
    .boundaries()
}
