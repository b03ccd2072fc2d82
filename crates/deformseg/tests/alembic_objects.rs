//! Which meshes of an Alembic archive are read (`--object`, `AlembicOptions::objects`) and
//! which are left out as hidden, on the Blender-written fixture of `tests/alembic_input.rs`
//! (the ground `/C_Ground/Cube_001`, vertices 0..8; the sheet `/A_Sheet/Grid`, 8..44; the arm
//! `/A_Sheet/B_Arm/Cube` under the sheet, 44..52). Two routes to one answer: the meshes read
//! alone are the rows of the joined frames that [`alembic::Cache::meshes`] places them at.
//! Visibility is set by writing the fixture's own `visible` samples (Blender writes one on
//! each transform, 1 for shown), as Maya and Houdini write a hidden object.

use std::path::{Path, PathBuf};

use deformseg::Error;
use deformseg::io::alembic::archive::Archive;
use deformseg::io::alembic::ogawa::{Child, Container};
use deformseg::io::alembic::{self, AlembicOptions};
use deformseg::io::input::{self, InputOptions};
use deformseg::mesh::JoinedMesh;
use deformseg::sequence::FrameSource;

mod common;
use common::frames_of;

const GROUND: &str = "/C_Ground/Cube_001";
const SHEET: &str = "/A_Sheet/Grid";
const ARM: &str = "/A_Sheet/B_Arm/Cube";

fn fixture() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/alembic/sheet-arm-ground.abc")
}

fn selecting(objects: &[&str]) -> AlembicOptions {
    AlembicOptions {
        objects: objects.iter().map(|s| s.to_string()).collect(),
    }
}

fn read(bytes: &[u8], objects: &[&str]) -> deformseg::Result<alembic::Cache<Vec<u8>>> {
    alembic::read(bytes, &selecting(objects))
}

fn names(meshes: &[JoinedMesh]) -> Vec<&str> {
    meshes.iter().map(|mesh| mesh.name.as_str()).collect()
}

/// The fixture with the `visible` property of each transform named in `settings` set to its
/// value at every sample. Ogawa stores equal samples once (Blender's `visible` = 1 of every
/// transform is one byte string), so each value is appended as a byte string of its own, a
/// 16-byte digest and the int8, and the property's samples are pointed at it.
fn with_visibility(settings: &[(&str, i8)]) -> Vec<u8> {
    const DATA_BIT: u64 = 1 << 63;
    let original = std::fs::read(fixture()).unwrap();
    let archive = Archive::new(Container::open(original.clone(), &fixture()).unwrap()).unwrap();
    let mut bytes = original;
    for &(wanted, value) in settings {
        let mut pending = vec![archive.top().unwrap()];
        let object = loop {
            let object = pending.pop().expect("the transform is in the fixture");
            if object.path == wanted {
                break object;
            }
            for (path, schema, child) in &object.children {
                pending.push(
                    archive
                        .object(*child, path.clone(), schema.clone())
                        .unwrap(),
                );
            }
        };
        let properties = archive.compound(object.properties, wanted).unwrap();
        let (header, child) = properties.get("visible").expect("Blender writes `visible`");
        let Child::Group(group) = child else {
            panic!("a property is a group of its samples")
        };
        let block = bytes.len() as u64;
        bytes.extend_from_slice(&17u64.to_le_bytes());
        bytes.extend_from_slice(&[0; 16]);
        bytes.push(value as u8);
        for stored in 0..header.stored() as usize {
            let slot = group as usize + 8 + 8 * stored;
            bytes[slot..slot + 8].copy_from_slice(&(block | DATA_BIT).to_le_bytes());
        }
    }
    bytes
}

/// The rows `mesh` gives of every frame of `joined`, and its triangles renumbered from 0.
fn slice_of(joined: &impl FrameSource, mesh: &JoinedMesh) -> (Vec<Vec<[f64; 3]>>, Vec<[u32; 3]>) {
    let vertices = mesh.first_vertex..mesh.first_vertex + mesh.vertices;
    let frames = frames_of(joined)
        .into_iter()
        .map(|frame| frame[vertices.clone()].to_vec())
        .collect();
    let first = mesh.first_vertex as u32;
    let triangles = joined.topology().triangles
        [mesh.first_triangle..mesh.first_triangle + mesh.triangles]
        .iter()
        .map(|t| t.map(|v| v - first))
        .collect();
    (frames, triangles)
}

#[test]
fn each_mesh_read_alone_is_the_rows_the_listing_places_it_at() {
    let bytes = std::fs::read(fixture()).unwrap();
    let joined = read(&bytes, &[]).unwrap();
    let meshes = joined.meshes();
    assert_eq!(names(&meshes), [GROUND, SHEET, ARM]);
    assert_eq!(
        meshes
            .iter()
            .map(|m| (m.first_vertex, m.vertices, m.first_triangle, m.triangles))
            .collect::<Vec<_>>(),
        [(0, 8, 0, 12), (8, 36, 12, 50), (44, 8, 62, 12)]
    );
    for mesh in &meshes {
        let alone = read(&bytes, &[&mesh.name]).unwrap();
        assert_eq!(names(&alone.meshes()), [mesh.name.as_str()]);
        let (frames, triangles) = slice_of(&joined, mesh);
        assert_eq!(frames_of(&alone), frames, "{}", mesh.name);
        assert_eq!(alone.topology().triangles, triangles, "{}", mesh.name);
        // A mesh that holds still, read alone, still has the archive's 32 frames.
        assert_eq!((alone.frame_count(), alone.frame_rate()), (32, Some(24.0)));
    }
}

#[test]
fn a_path_selects_the_objects_under_it_and_a_name_matches_anywhere_along_a_path() {
    let bytes = std::fs::read(fixture()).unwrap();
    let joined = read(&bytes, &[]).unwrap();
    let under_sheet = read(&bytes, &["/A_Sheet"]).unwrap();
    assert_eq!(names(&under_sheet.meshes()), [SHEET, ARM]);
    let sheet_and_arm: Vec<Vec<[f64; 3]>> = frames_of(&joined)
        .into_iter()
        .map(|frame| frame[8..].to_vec())
        .collect();
    assert_eq!(frames_of(&under_sheet), sheet_and_arm);
    // By name: the transform B_Arm, and the mesh Grid; the archive's order, not the flags'.
    let by_names = read(&bytes, &["B_Arm", "Grid"]).unwrap();
    assert_eq!(names(&by_names.meshes()), [SHEET, ARM]);
    assert_eq!(frames_of(&by_names), sheet_and_arm);
    assert_eq!(
        names(&read(&bytes, &["/"]).unwrap().meshes()),
        [GROUND, SHEET, ARM]
    );
}

#[test]
fn an_object_that_selects_no_mesh_is_refused_naming_the_meshes() {
    let bytes = std::fs::read(fixture()).unwrap();
    // A path matches whole names only; a name must be one of the path's names.
    for selector in ["/A_She", "Sheet", "/C_Ground/Cube_001/more"] {
        match read(&bytes, &["Grid", selector]) {
            Err(Error::Alembic { message, .. }) => {
                assert!(message.contains(&format!("`{selector}`")), "{message}");
                assert!(
                    message.contains(GROUND) && message.contains(ARM),
                    "{message}"
                );
            }
            other => panic!("expected {selector} refused, got {other:?}"),
        }
    }
}

#[test]
fn a_mesh_hidden_at_every_sample_is_left_out_with_a_notice() {
    let bytes = with_visibility(&[("/C_Ground", 0)]);
    let cache = read(&bytes, &[]).unwrap();
    assert_eq!(names(&cache.meshes()), [SHEET, ARM]);
    let shown = read(&std::fs::read(fixture()).unwrap(), &["/A_Sheet"]).unwrap();
    assert_eq!(frames_of(&cache), frames_of(&shown));
    assert_eq!(cache.topology(), shown.topology());
    let notice = cache
        .notices()
        .iter()
        .find(|n| n.contains("hidden at every sample left out"))
        .expect("a notice of the hidden mesh");
    assert!(
        notice.contains(GROUND) && notice.contains("--object"),
        "{notice}"
    );
}

#[test]
fn a_hidden_transform_hides_the_meshes_under_it_whatever_their_own_visibility() {
    // The arm's own transform says "as its parent" (−1) or "visible" (1): hidden all the same.
    for arm in [-1, 1] {
        let bytes = with_visibility(&[("/A_Sheet", 0), ("/A_Sheet/B_Arm", arm)]);
        let cache = read(&bytes, &[]).unwrap();
        assert_eq!(names(&cache.meshes()), [GROUND], "arm {arm}");
    }
    // The arm's transform hidden, its parent shown: the arm alone is left out.
    let bytes = with_visibility(&[("/A_Sheet/B_Arm", 0)]);
    assert_eq!(names(&read(&bytes, &[]).unwrap().meshes()), [GROUND, SHEET]);
}

#[test]
fn an_object_named_is_read_though_hidden_and_the_notice_says_so() {
    let bytes = with_visibility(&[("/C_Ground", 0)]);
    let cache = read(&bytes, &["C_Ground"]).unwrap();
    assert_eq!(names(&cache.meshes()), [GROUND]);
    assert!(
        cache
            .notices()
            .iter()
            .any(|n| n.contains("read, as --object NAME names them") && n.contains(GROUND)),
        "{:?}",
        cache.notices()
    );
}

#[test]
fn an_archive_whose_meshes_are_all_hidden_is_refused_saying_so() {
    let bytes = with_visibility(&[("/C_Ground", 0), ("/A_Sheet", 0)]);
    match read(&bytes, &[]) {
        Err(Error::Alembic { message, .. }) => {
            assert!(message.contains("every one is hidden"), "{message}");
            assert!(
                message.contains(GROUND) && message.contains("--object"),
                "{message}"
            );
        }
        other => panic!("expected every mesh hidden, got {other:?}"),
    }
}

#[test]
fn the_input_lists_the_meshes_read_and_no_other_format_lists_any() {
    let options = InputOptions {
        alembic: selecting(&["/A_Sheet"]),
        ..InputOptions::default()
    };
    let opened = input::open(&[fixture()], &options).unwrap();
    assert_eq!(names(&opened.meshes), [SHEET, ARM]);
    assert_eq!(opened.source.topology().vertex_count, 44);
    // Blender writes float32 points: strains are floored at float32 rounding.
    assert!(!opened.double_precision);
    let npz = fixture().with_extension("npz");
    let other = input::open(&[npz], &InputOptions::default()).unwrap();
    assert!(other.meshes.is_empty());
}
