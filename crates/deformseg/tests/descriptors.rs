//! The rotation descriptor (issue 11 §1): rigid motion of the whole mesh changes nothing for
//! any descriptor; rigid pieces turning about joints have no strain but a rotation that
//! segments their motions; a pure stretch has no rotation.

mod common;

use common::{hinged_arms, rotate};
use deformseg::descriptor::Descriptor;
use deformseg::mesh::Positions;
use deformseg::params::{MatrixPath, Params, ValidParams};
use deformseg::pipeline::{Reference, analyse};
use deformseg::sequence::{FrameSource, Sequence};
use deformseg::synth::{SynthConfig, creature};

const DESCRIPTORS: [Descriptor; 3] = [
    Descriptor::Strain,
    Descriptor::Rotation,
    Descriptor::StrainAndRotation,
];

fn params(descriptor: Descriptor, matrices: MatrixPath) -> ValidParams {
    Params {
        descriptor,
        theta1: 0.6,
        matrices,
        keep_strains: true,
        ..Params::default()
    }
    .validate()
    .unwrap()
}

/// The largest absolute value.
fn largest(values: &[f32]) -> f32 {
    values.iter().fold(0.0, |m, &v| m.max(v.abs()))
}

#[test]
fn a_rigid_motion_per_frame_leaves_every_descriptor_s_boundaries_unchanged() {
    let synthetic = creature(&SynthConfig {
        seed: 5,
        frames: Some(240),
        ..SynthConfig::default()
    });
    let axis = [2.0 / 7.0, 3.0 / 7.0, 6.0 / 7.0];
    let moved: Vec<Positions> = synthetic
        .sequence
        .frames()
        .iter()
        .enumerate()
        .map(|(frame, positions)| {
            let (angle, shift) = (0.05 * frame as f64, [0.3 * frame as f64, -2.0, 0.01]);
            positions
                .iter()
                .map(|&p| {
                    let r = rotate(axis, angle, p);
                    std::array::from_fn(|i| r[i] + shift[i])
                })
                .collect()
        })
        .collect();
    let moved = Sequence::new(synthetic.sequence.topology().clone(), moved).unwrap();
    for descriptor in DESCRIPTORS {
        for matrices in [MatrixPath::Dense, MatrixPath::Banded] {
            let params = params(descriptor, matrices);
            let still = analyse(&synthetic.sequence, &Reference::Frame(0), &params).unwrap();
            let carried = analyse(&moved, &Reference::Frame(0), &params).unwrap();
            assert_eq!(
                still.boundaries(),
                carried.boundaries(),
                "{} on {matrices:?}",
                descriptor.name()
            );
            assert!(still.boundaries().len() > 3, "{:?}", still.boundaries());
        }
    }
}

#[test]
fn rigid_pieces_turning_about_joints_have_no_strain_but_a_rotation() {
    let (arms, truth) = hinged_arms();
    let strain = analyse(
        &arms,
        &Reference::Frame(0),
        &params(Descriptor::Strain, MatrixPath::Dense),
    )
    .unwrap();
    let largest_strain = largest(strain.strains.as_ref().unwrap().as_slice());
    assert!(largest_strain < 1e-9, "{largest_strain}");
    assert_eq!(strain.boundaries(), vec![0], "strain sees nothing");
    assert!(!strain.notices.is_empty());

    let rotation = analyse(
        &arms,
        &Reference::Frame(0),
        &params(Descriptor::Rotation, MatrixPath::Dense),
    )
    .unwrap();
    let largest_angle = largest(rotation.strains.as_ref().unwrap().as_slice());
    assert!(largest_angle > 0.3, "{largest_angle}");
    let found = rotation.boundaries();
    assert_eq!(found.len(), truth.len(), "{found:?}");
    for (f, t) in found.iter().zip(&truth) {
        assert!(f.abs_diff(*t) <= 3, "{found:?} against {truth:?}");
    }
}

#[test]
fn a_pure_stretch_has_no_rotation() {
    let synthetic = creature(&SynthConfig {
        seed: 2,
        frames: Some(30),
        ..SynthConfig::default()
    });
    let rest = synthetic.sequence.frames()[0].clone();
    let frames: Vec<Positions> = (0..30)
        .map(|frame| {
            let k = 1.0 + 0.02 * frame as f64;
            rest.iter()
                .map(|&[x, y, z]| [k * x, y / k, (0.5 + 0.5 * k) * z])
                .collect()
        })
        .collect();
    let stretched = Sequence::new(synthetic.sequence.topology().clone(), frames).unwrap();
    let analysis = analyse(
        &stretched,
        &Reference::Frame(0),
        &params(Descriptor::StrainAndRotation, MatrixPath::Dense),
    )
    .unwrap();
    let values = analysis.strains.as_ref().unwrap();
    let n = stretched.topology().triangle_count();
    let (mut strain, mut angle) = (0.0f32, 0.0f32);
    for frame in 0..values.frames() {
        let row = values.frame(frame);
        strain = strain.max(largest(&row[..n]));
        angle = angle.max(largest(&row[n..]));
    }
    assert!(strain > 0.1, "{strain}");
    assert!(angle < 1e-9, "{angle}");
    assert_eq!(analysis.triangle_count, n);
    assert_eq!(analysis.sigmas.len(), 2);
}
