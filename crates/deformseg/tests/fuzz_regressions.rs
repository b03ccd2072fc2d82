//! Every input the fuzzers found a fault with (`fuzz/regressions/<reader>/`), fed to its reader
//! as the fuzz target does: each must now give a clean error, or frames that are finite, with
//! no panic and no hang.

use std::path::Path;

use deformseg::io::gltf::{self, GltfOptions};
use deformseg::io::hdf5::{self, Hdf5Options};
use deformseg::io::ply;
use deformseg::sequence::FrameSource;

fn findings(reader: &str) -> Vec<(String, Vec<u8>)> {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fuzz/regressions")
        .join(reader);
    let mut found: Vec<(String, Vec<u8>)> = std::fs::read_dir(&folder)
        .unwrap()
        .map(|entry| {
            let path = entry.unwrap().path();
            (path.display().to_string(), std::fs::read(&path).unwrap())
        })
        .collect();
    found.sort();
    assert!(!found.is_empty(), "no findings in {}", folder.display());
    found
}

#[test]
fn ply_findings_read_without_hanging() {
    for (name, bytes) in findings("ply") {
        if let Ok(mesh) = ply::read(bytes.as_slice()) {
            assert!(
                mesh.positions.iter().flatten().all(|c| c.is_finite()),
                "{name}"
            );
        }
    }
}

#[test]
fn gltf_findings_give_errors_or_finite_frames() {
    for (name, bytes) in findings("gltf") {
        let Ok(sequence) = gltf::read(bytes.as_slice(), &GltfOptions::default()) else {
            continue;
        };
        for index in 0..sequence.frame_count().min(16) {
            if let Ok(frame) = sequence.frame(index) {
                assert!(
                    frame.iter().flatten().all(|c| c.is_finite()),
                    "{name}, frame {index}"
                );
            }
        }
    }
}

/// Session 38's finding: a dataset whose chunks were never written (they read as its fill
/// value) declared 6 × 3,604,484 × 3 float64 in a file of 8 kB, and reading its frames took
/// minutes. Such a dataset is now refused before any of it is read.
#[test]
fn hdf5_datasets_larger_than_their_file_could_hold_are_refused_before_reading() {
    for (name, bytes) in findings("hdf5") {
        match hdf5::read(bytes.as_slice(), &Hdf5Options::default()) {
            Err(error) => assert!(
                error
                    .to_string()
                    .contains("file could hold even compressed"),
                "{name}: {error}"
            ),
            Ok(_) => panic!("{name}: read"),
        }
    }
}
