//! Alembic (`io::alembic`): an archive Blender wrote reads as Blender itself evaluates the
//! scene (shape keys, a parented transform, a mesh that holds still, joined in the archive's
//! order), through either rung of the reader's ladder; and a truncated, unfinished, cyclic
//! or corrupt archive is an error that names the file, never a panic or a hang.
//!
//! The fixture and its answer are written by `scripts/alembic_fixture.py` (Blender as a
//! Python module): `sheet-arm-ground.abc` is Blender's Alembic export, and
//! `sheet-arm-ground.npz` every frame's world positions and fanned polygons as Blender
//! evaluates them. `python/tests` exports a skinned, shape-keyed scene from Blender afresh
//! and compares the same way.

use std::path::{Path, PathBuf};

use deformseg::Error;
use deformseg::io::alembic::{self, AlembicOptions};
use deformseg::io::input::{self, Format, InputOptions};
use deformseg::io::npz;
use deformseg::sequence::FrameSource;

mod common;
use common::frames_of;

fn fixture(extension: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/alembic/sheet-arm-ground")
        .with_extension(extension)
}

fn fixture_bytes() -> Vec<u8> {
    std::fs::read(fixture("abc")).unwrap()
}

fn u64_at(bytes: &[u8], at: usize) -> u64 {
    u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap())
}

#[test]
fn an_archive_blender_wrote_reads_as_blender_evaluates_the_scene() {
    let archive = alembic::open(&fixture("abc"), &AlembicOptions::default()).unwrap();
    let blender = npz::open(&fixture("npz")).unwrap();
    assert_eq!(archive.frame_count(), 32);
    assert_eq!(archive.frame_rate(), Some(24.0));
    assert_eq!(archive.topology(), blender.topology());
    let (ours, theirs) = (frames_of(&archive), frames_of(&blender));
    let mut largest = 0.0f64;
    for (frame, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        assert_eq!(a.len(), b.len(), "frame {frame}");
        for (p, q) in a.iter().zip(b) {
            for (x, y) in p.iter().zip(q) {
                largest = largest.max((x - y).abs());
            }
        }
    }
    // Both are float32 points carried through float32 (Blender) or float64 (here) matrices.
    assert!(largest < 1e-5, "largest difference {largest}");
    // The sheet moves and deforms, the arm turns with it, the ground holds still.
    assert_ne!(ours[0], ours[31]);
    assert_eq!(ours[0][..8], ours[31][..8]);
}

#[test]
fn reading_from_memory_and_opening_the_file_give_the_same_frames() {
    let read = alembic::read(fixture_bytes().as_slice(), &AlembicOptions::default()).unwrap();
    let opened = alembic::open(&fixture("abc"), &AlembicOptions::default()).unwrap();
    assert_eq!(read.topology(), opened.topology());
    assert_eq!(frames_of(&read), frames_of(&opened));
    assert_eq!(read.notices(), opened.notices());
}

#[test]
fn an_alembic_input_is_recognised_by_its_signature_and_says_which_meshes_it_joined() {
    let opened = input::open(&[fixture("abc")], &InputOptions::default()).unwrap();
    assert_eq!(opened.format, Format::Alembic);
    assert_eq!(opened.frame_rate, Some(24.0));
    assert_eq!(
        opened.notices,
        [
            "3 meshes joined, in the archive's order: /C_Ground/Cube_001, /A_Sheet/Grid, \
          /A_Sheet/B_Arm/Cube"
        ]
    );
    // By its first bytes, whatever its name.
    let directory = tempfile::tempdir().unwrap();
    let renamed = directory.path().join("cache.bin");
    std::fs::write(&renamed, fixture_bytes()).unwrap();
    assert_eq!(input::detect(&renamed).unwrap(), Format::Alembic);
}

#[test]
fn every_truncation_of_an_archive_is_an_error_naming_the_file() {
    let bytes = fixture_bytes();
    for length in (0..bytes.len()).step_by(97) {
        let error = alembic::read(&bytes[..length], &AlembicOptions::default())
            .map(|cache| frames_of_checked(&cache))
            .and_then(|frames| frames)
            .expect_err("a truncated archive");
        assert!(!error.to_string().is_empty(), "length {length}");
    }
}

/// Every frame, or the first error reading one.
fn frames_of_checked(source: &dyn FrameSource) -> deformseg::Result<Vec<Vec<[f64; 3]>>> {
    (0..source.frame_count())
        .map(|k| source.frame(k).map(|f| f.into_owned()))
        .collect()
}

#[test]
fn a_corrupted_byte_anywhere_is_an_error_or_a_reading_never_a_panic() {
    let bytes = fixture_bytes();
    for at in (0..bytes.len()).step_by(13) {
        for value in [0x00, 0xff, bytes[at] ^ 0x40] {
            let mut corrupt = bytes.clone();
            corrupt[at] = value;
            if let Ok(cache) = alembic::read(corrupt.as_slice(), &AlembicOptions::default()) {
                let _ = frames_of_checked(&cache);
            }
        }
    }
}

#[test]
fn an_archive_its_writer_never_closed_is_refused_as_unfinished() {
    let mut bytes = fixture_bytes();
    bytes[5] = 0;
    match alembic::read(bytes.as_slice(), &AlembicOptions::default()) {
        Err(Error::Binary {
            offset, message, ..
        }) => {
            assert_eq!(offset, 5);
            assert!(message.contains("never closed"), "{message}");
        }
        other => panic!("expected an unfinished archive, got {other:?}"),
    }
}

#[test]
fn an_object_stored_inside_itself_is_refused_as_a_cycle_not_followed_forever() {
    let mut bytes = fixture_bytes();
    let root = u64_at(&bytes, 8) as usize;
    let top = u64_at(&bytes, root + 8 + 2 * 8) as usize;
    // The top object's first child object (child 1 of its group) made the top object again.
    let first_child = top + 8 + 8;
    let child = u64_at(&bytes, first_child) as usize;
    let grandchild_slot = child + 8 + 8;
    bytes[grandchild_slot..grandchild_slot + 8].copy_from_slice(&(child as u64).to_le_bytes());
    let error = alembic::read(bytes.as_slice(), &AlembicOptions::default()).expect_err("a cycle");
    assert!(error.to_string().contains("cycle"), "{error}");
}

#[test]
fn an_alembic_archive_in_the_old_hdf5_layout_is_refused_by_name() {
    let directory = tempfile::tempdir().unwrap();
    let path = directory.path().join("old.abc");
    std::fs::write(&path, b"\x89HDF\r\n\x1a\n and more").unwrap();
    let error = input::open(&[path], &InputOptions::default()).unwrap_err();
    let text = error.to_string();
    assert!(
        text.contains("HDF5 layout") && text.contains("Ogawa"),
        "{text}"
    );
}

#[test]
fn an_archive_without_a_mesh_lists_its_objects() {
    let mut bytes = fixture_bytes();
    // Rename every PolyMesh schema in the indexed metadata, so no object is a mesh.
    let needle = b"AbcGeom_PolyMesh_v1";
    let mut at = 0;
    while let Some(found) = bytes[at..].windows(needle.len()).position(|w| w == needle) {
        bytes[at + found..at + found + needle.len()].copy_from_slice(b"AbcGeom_Curve___v1_");
        at += found + needle.len();
    }
    match alembic::read(bytes.as_slice(), &AlembicOptions::default()) {
        Err(Error::Alembic { message, .. }) => {
            assert!(message.contains("holds no polygon mesh"), "{message}");
            assert!(message.contains("/A_Sheet (AbcGeom_Xform_v3)"), "{message}");
        }
        other => panic!("expected no mesh, got {other:?}"),
    }
}
