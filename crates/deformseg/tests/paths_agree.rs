//! The dense and the banded path give identical segments: on random strains with many ties,
//! on sequences that are one segment or all single frames, across several tiles, and on the
//! synthetic creature with short segments merged.

use deformseg::descriptor::strain::StrainMatrix;
use deformseg::params::{MatrixPath, Params, ValidParams};
use deformseg::pipeline::{Analysis, Reference, analyse, analyse_strains};
use deformseg::synth::{SynthConfig, creature};
use proptest::prelude::*;

fn params(theta1: f64, theta2: f64, matrices: MatrixPath) -> ValidParams {
    Params {
        theta1,
        theta2,
        matrices,
        ..Params::default()
    }
    .validate()
    .unwrap()
}

fn both(strains: &StrainMatrix, theta1: f64, theta2: f64) -> (Analysis, Analysis) {
    let dense = analyse_strains(strains.clone(), &params(theta1, theta2, MatrixPath::Dense));
    let banded = analyse_strains(strains.clone(), &params(theta1, theta2, MatrixPath::Banded));
    assert_eq!(dense.path, MatrixPath::Dense);
    assert_eq!(banded.path, MatrixPath::Banded);
    (dense, banded)
}

fn assert_same(dense: &Analysis, banded: &Analysis) {
    assert_eq!(dense.max_dissimilarity, banded.max_dissimilarity);
    assert_eq!(dense.rho, banded.rho);
    assert_eq!(dense.unmerged, banded.unmerged);
    assert_eq!(dense.segments, banded.segments);
}

/// Strains as a random walk over a few levels, so that frames repeat exactly (ties) and
/// neighbours are alike.
fn walk(frames: usize, triangles: usize, steps: &[u8]) -> StrainMatrix {
    let mut values = vec![0.0; frames * triangles];
    let mut state = vec![0u8; triangles];
    for p in 0..frames {
        for (t, level) in state.iter_mut().enumerate() {
            let step = steps[(p * triangles + t) % steps.len()];
            if step % 5 == 0 {
                *level = step % 4;
            }
            values[p * triangles + t] = f32::from(*level) * 0.25;
        }
    }
    StrainMatrix::from_frame_major(frames, triangles, values)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn paths_agree_on_random_walks(
        frames in 1usize..320,
        triangles in 1usize..6,
        steps in proptest::collection::vec(any::<u8>(), 1..64),
        theta1 in 0.05f64..=1.0,
        theta2 in prop_oneof![Just(0.0), 0.0f64..0.1],
    ) {
        let strains = walk(frames, triangles, &steps);
        let (dense, banded) = both(&strains, theta1, theta2);
        prop_assert_eq!(&dense.unmerged, &banded.unmerged);
        prop_assert_eq!(&dense.segments, &banded.segments);
        prop_assert_eq!(dense.rho, banded.rho);
    }
}

#[test]
fn paths_agree_across_several_tiles() {
    let steps: Vec<u8> = (0..97u32).map(|i| (i * 37 % 251) as u8).collect();
    let strains = walk(900, 4, &steps);
    for theta1 in [0.1, 0.4, 0.8, 1.0] {
        let (dense, banded) = both(&strains, theta1, 0.0);
        assert_same(&dense, &banded);
        let (dense, banded) = both(&strains, theta1, 0.02);
        assert_same(&dense, &banded);
    }
}

#[test]
fn paths_agree_when_all_frames_are_one_segment() {
    let strains = StrainMatrix::from_frame_major(300, 3, vec![0.5; 900]);
    let (dense, banded) = both(&strains, 0.8, 0.02);
    assert_same(&dense, &banded);
    assert_eq!(dense.segments.len(), 1);
    assert_eq!(dense.max_dissimilarity, 0.0);
}

#[test]
fn paths_agree_when_every_frame_is_its_own_segment() {
    // Frames alternate between two far-apart states: with a tiny θ1 only single frames
    // qualify.
    let values: Vec<f32> = (0..400)
        .map(|p| if p % 2 == 0 { 0.0 } else { 3.0 })
        .collect();
    let strains = StrainMatrix::from_frame_major(400, 1, values);
    let (dense, banded) = both(&strains, 0.01, 0.0);
    assert_same(&dense, &banded);
    assert_eq!(dense.segments.len(), 400);
}

#[test]
fn paths_agree_on_the_synthetic_creature() {
    for seed in [1, 2, 3] {
        let synthetic = creature(&SynthConfig {
            seed,
            actions: 12,
            ..SynthConfig::default()
        });
        for theta2 in [0.0, 0.02, 0.1] {
            let run = |matrices| {
                analyse(
                    &synthetic.sequence,
                    &Reference::Frame(0),
                    &params(0.6, theta2, matrices),
                )
                .unwrap()
            };
            assert_same(&run(MatrixPath::Dense), &run(MatrixPath::Banded));
        }
    }
}

#[test]
fn auto_takes_the_band_when_the_dense_matrices_exceed_the_budget() {
    // D_s alone (written over D_f): 8·M² bytes below one block of 256 rows.
    let small = Params {
        memory_budget: 8 * 100 * 100,
        ..Params::default()
    }
    .validate()
    .unwrap();
    assert_eq!(small.matrix_path(100), MatrixPath::Dense);
    assert_eq!(small.matrix_path(101), MatrixPath::Banded);
    // D_f kept beside D_s, for the pictures: 16·M² bytes.
    let pictures = Params {
        memory_budget: 16 * 100 * 100,
        keep_frame_dissimilarity: true,
        ..Params::default()
    }
    .validate()
    .unwrap();
    assert_eq!(pictures.matrix_path(100), MatrixPath::Dense);
    assert_eq!(pictures.matrix_path(101), MatrixPath::Banded);
    // Above one block, only the upper triangle's row blocks are stored: M(M + 256)/2 values
    // for M a multiple of 256.
    let upper = Params {
        memory_budget: 8 * 1024 * (1024 + 256) / 2,
        ..Params::default()
    }
    .validate()
    .unwrap();
    assert_eq!(upper.matrix_path(1024), MatrixPath::Dense);
    assert_eq!(upper.matrix_path(1025), MatrixPath::Banded);
}
