//! `.npz` archives as research code saves them: vertices and faces under other names than
//! `vertices` and `faces`, unnamed (`arr_0`, `arr_1`), or vertices alone with the triangles
//! from `--topology`. Each reads the same frames and triangles as deformseg's own layout.

mod common;

use std::io::Write;

use deformseg::io::input::{self, Format, InputOptions};
use deformseg::io::{npy, npz, obj};
use deformseg::sequence::FrameSource;
use zip::write::SimpleFileOptions;

use common::{float32_creature, frames_of};

/// An `.npz` of the creature's frames (float32) and faces (int64) under the member names
/// given (`None` leaves that array out), stored or deflated as `np.savez` and
/// `np.savez_compressed` write them.
fn archive(vertices: &str, faces: Option<&str>, deflated: bool) -> Vec<u8> {
    let (sequence, _) = float32_creature();
    let frames = frames_of(&sequence);
    let mut vertex_array = Vec::new();
    let shape = [frames.len(), frames[0].len(), 3];
    npy::write_header(&mut vertex_array, "<f4", &shape).unwrap();
    for c in frames.iter().flatten().flatten() {
        vertex_array.extend_from_slice(&(*c as f32).to_le_bytes());
    }
    let triangles = &sequence.topology().triangles;
    let mut face_array = Vec::new();
    npy::write_header(&mut face_array, "<i8", &[triangles.len(), 3]).unwrap();
    for index in triangles.iter().flatten() {
        face_array.extend_from_slice(&i64::from(*index).to_le_bytes());
    }
    let method = if deflated {
        zip::CompressionMethod::Deflated
    } else {
        zip::CompressionMethod::Stored
    };
    let options = SimpleFileOptions::default().compression_method(method);
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    // An array that is neither, first, as a results file would hold it.
    zip.start_file("betas.npy", options).unwrap();
    npy::write_header(&mut zip, "<f8", &[0]).unwrap();
    zip.start_file(format!("{vertices}.npy"), options).unwrap();
    zip.write_all(&vertex_array).unwrap();
    if let Some(faces) = faces {
        zip.start_file(format!("{faces}.npy"), options).unwrap();
        zip.write_all(&face_array).unwrap();
    }
    zip.finish().unwrap().into_inner()
}

fn assert_reads_the_creature(source: &dyn FrameSource) {
    let (sequence, _) = float32_creature();
    assert_eq!(frames_of(source), frames_of(&sequence));
    assert_eq!(source.topology(), sequence.topology());
}

#[test]
fn vertices_and_faces_under_research_code_s_names_read_as_deformseg_s_own() {
    for (vertices, faces) in [("verts", "f"), ("v", "triangles"), ("points", "faces")] {
        for deflated in [false, true] {
            let array = npz::read(archive(vertices, Some(faces), deflated).as_slice()).unwrap();
            assert_reads_the_creature(&array);
            let notices = array.notices();
            let expected = format!(
                "<npz>: the vertices were read from {vertices}.npy, the faces from {faces}.npy"
            );
            assert_eq!(notices, [expected]);
        }
    }
    let own = npz::read(archive("vertices", Some("faces"), false).as_slice()).unwrap();
    assert_reads_the_creature(&own);
    assert!(own.notices().is_empty(), "{:?}", own.notices());
}

#[test]
fn deformseg_s_names_come_first_when_an_archive_holds_several() {
    // `vertices` is looked for before `verts`: an archive holding both reads `vertices`.
    let (sequence, _) = float32_creature();
    let mut bytes = Vec::new();
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(&mut bytes));
    let options = SimpleFileOptions::default();
    let mut wrong = Vec::new();
    npy::write_header(&mut wrong, "<f4", &[1, 1, 3]).unwrap();
    wrong.extend_from_slice(&[0; 12]);
    zip.start_file("verts.npy", options).unwrap();
    zip.write_all(&wrong).unwrap();
    zip.finish().unwrap();
    let mut own = std::io::Cursor::new(Vec::new());
    npz::write(&mut own, &sequence, false).unwrap();
    // Both archives' members in one: the one-vertex `verts` first, then the creature's.
    let mut merged = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for source in [bytes, own.into_inner()] {
        let mut archive = zip::ZipArchive::new(std::io::Cursor::new(source)).unwrap();
        for index in 0..archive.len() {
            merged
                .raw_copy_file(archive.by_index(index).unwrap())
                .unwrap();
        }
    }
    let bytes = merged.finish().unwrap().into_inner();
    let array = npz::read(bytes.as_slice()).unwrap();
    assert_reads_the_creature(&array);
}

#[test]
fn arrays_saved_unnamed_read_as_vertices_then_faces() {
    // np.savez(path, vertices, faces) names them arr_0 and arr_1.
    let array = npz::read(archive("arr_0", Some("arr_1"), false).as_slice()).unwrap();
    assert_reads_the_creature(&array);
    assert_eq!(
        array.notices(),
        ["<npz>: the vertices were read from arr_0.npy, the faces from arr_1.npy"]
    );
}

#[test]
fn an_npz_of_vertices_alone_takes_its_triangles_from_a_topology_mesh() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("verts.npz");
    std::fs::write(&path, archive("verts", None, false)).unwrap();
    let alone = npz::open(&path).unwrap();
    assert!(alone.topology().triangles.is_empty());
    assert_eq!(
        alone.notices(),
        [format!(
            "{}: the vertices were read from verts.npy, no face array (give --topology MESH \
             for the triangles)",
            path.display()
        )]
    );

    let (sequence, _) = float32_creature();
    let topology_path = dir.path().join("rest.obj");
    let rest = sequence.frame(0).unwrap();
    obj::write(
        std::fs::File::create(&topology_path).unwrap(),
        &rest,
        sequence.topology(),
    )
    .unwrap();
    let options = InputOptions {
        topology: Some(topology_path.clone()),
        ..InputOptions::default()
    };
    let opened = input::open(std::slice::from_ref(&path), &options).unwrap();
    assert_eq!(opened.format, Format::Npz);
    assert!(Format::Npz.takes_topology());
    assert_eq!(opened.files, [path, topology_path]);
    assert_reads_the_creature(opened.source());
}

#[test]
fn a_topology_mesh_replaces_the_faces_an_npz_holds() {
    // As for HDF5: the mesh given is the one the user asked for.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("anim.npz");
    std::fs::write(&path, archive("vertices", Some("faces"), false)).unwrap();
    let (sequence, _) = float32_creature();
    let mut reversed = sequence.topology().clone();
    reversed.triangles.reverse();
    let topology_path = dir.path().join("reversed.obj");
    let rest = sequence.frame(0).unwrap();
    obj::write(
        std::fs::File::create(&topology_path).unwrap(),
        &rest,
        &reversed,
    )
    .unwrap();
    let options = InputOptions {
        topology: Some(topology_path),
        ..InputOptions::default()
    };
    let opened = input::open(&[path], &options).unwrap();
    assert_eq!(opened.source().topology(), &reversed);
}

#[test]
fn an_npz_with_no_vertex_array_lists_what_it_holds_and_the_names_read() {
    let bytes = archive("poses", Some("faces"), false);
    let said = npz::read(bytes.as_slice())
        .err()
        .expect("no vertices")
        .to_string();
    assert!(
        said.contains(r#"it holds ["betas.npy", "poses.npy", "faces.npy"]"#),
        "{said}"
    );
    assert!(
        said.contains("'vertices', 'verts', 'vertex', 'v', 'points', 'positions'"),
        "{said}"
    );
    assert!(said.contains("arr_0"), "{said}");
}

#[test]
fn a_member_s_error_names_the_member_under_its_own_name() {
    // Faces of shape (F, 3) but floats: the error says which member, as saved.
    let (sequence, _) = float32_creature();
    let frames = frames_of(&sequence);
    let mut vertex_array = Vec::new();
    npy::write_header(
        &mut vertex_array,
        "<f4",
        &[frames.len(), frames[0].len(), 3],
    )
    .unwrap();
    vertex_array.resize(vertex_array.len() + frames.len() * frames[0].len() * 12, 0);
    let mut faces = Vec::new();
    npy::write_header(&mut faces, "<f8", &[1, 3]).unwrap();
    faces.extend_from_slice(&[0; 24]);
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default();
    zip.start_file("verts.npy", options).unwrap();
    zip.write_all(&vertex_array).unwrap();
    zip.start_file("f.npy", options).unwrap();
    zip.write_all(&faces).unwrap();
    let bytes = zip.finish().unwrap().into_inner();
    let said = npz::read(bytes.as_slice())
        .err()
        .expect("float faces")
        .to_string();
    assert!(said.starts_with("<npz> (f.npy): byte "), "{said}");
    assert!(said.contains("faces must be integers"), "{said}");
}

/// The reader's own layout, written by `npz::write`, still has nothing to say.
#[test]
fn deformseg_s_own_archives_read_without_a_notice() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("own.npz");
    let (sequence, _) = float32_creature();
    npz::write(std::fs::File::create(&path).unwrap(), &sequence, true).unwrap();
    let opened = input::open(&[path], &InputOptions::default()).unwrap();
    assert!(opened.notices.is_empty(), "{:?}", opened.notices);
    assert_reads_the_creature(opened.source());
}
