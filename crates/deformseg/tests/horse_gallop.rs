//! Real data: the Sumner & Popović horse gallop (two identical 24-frame cycles), when
//! `../shared/data/horse-gallop` is present (it is in CI). Skips with a notice otherwise.

mod common;

use deformseg::io::mesh_files::MeshFiles;
use deformseg::params::Params;
use deformseg::pipeline::{Reference, analyse};

const PERIOD: usize = 24;

/// Every boundary b of one cycle has b ± 24 within one frame among the boundaries.
fn assert_periodic(boundaries: &[usize], frames: usize, theta1: f64) {
    let near = |target: usize| boundaries.iter().any(|&b| b.abs_diff(target) <= 1);
    for &b in boundaries {
        let partner = if b < PERIOD { b + PERIOD } else { b - PERIOD };
        assert!(
            partner >= frames || near(partner),
            "θ1 = {theta1}: boundary {b} has no partner near {partner} in {boundaries:?}"
        );
    }
}

#[test]
fn two_gallop_cycles_segment_identically() {
    let Some(folder) = common::shared("two_gallop_cycles_segment_identically", "horse-gallop")
    else {
        return;
    };
    let sequence = MeshFiles::open(&folder).unwrap();
    assert_eq!(sequence.files().len(), 48);
    for theta1 in [0.6, 0.7, 0.8, 0.9] {
        let params = Params {
            theta1,
            ..Params::default()
        }
        .validate()
        .unwrap();
        let analysis = analyse(&sequence, &Reference::Frame(0), &params).unwrap();
        assert_eq!(analysis.triangles(), 16843);
        let boundaries = analysis.boundaries();
        assert!(boundaries.len() > 2, "θ1 = {theta1}: {boundaries:?}");
        assert_periodic(&boundaries, 48, theta1);
    }
}
