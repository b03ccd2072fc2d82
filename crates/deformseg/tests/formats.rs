//! Every reader against every writer: round trips are exact, segmentation does not depend
//! on the format, and each class of bad input is rejected with its kind and location.

use std::path::{Path, PathBuf};

use deformseg::Error;
use deformseg::io::input::{self, Format, InputOptions};
use deformseg::io::mesh_file::MeshFormat;
use deformseg::io::mesh_files::write_folder;
use deformseg::io::{mdd, npy, npz, off, pc2, ply};
use deformseg::mesh::Topology;
use deformseg::params::Params;
use deformseg::pipeline::{Reference, analyse};
use deformseg::sequence::{FrameSource, Sequence};

mod common;
use common::{float32_creature, frames_of};

/// Writes `sequence` in every format under `dir`; returns (format, inputs, options).
fn write_all(sequence: &Sequence, dir: &Path) -> Vec<(Format, Vec<PathBuf>, InputOptions)> {
    let mut written = Vec::new();
    for format in [
        MeshFormat::Obj,
        MeshFormat::Ply,
        MeshFormat::Off,
        MeshFormat::Stl,
    ] {
        let folder = dir.join(format.extension());
        std::fs::create_dir(&folder).unwrap();
        write_folder(sequence, &folder, "frame", format, false).unwrap();
        let kind = match format {
            MeshFormat::Obj => Format::Obj,
            MeshFormat::Ply => Format::Ply,
            MeshFormat::Off => Format::Off,
            MeshFormat::Stl => Format::Stl,
        };
        written.push((kind, vec![folder], InputOptions::default()));
    }
    let topology = InputOptions {
        topology: Some(dir.join("obj").join("frame-0001.obj")),
        ..InputOptions::default()
    };
    let pc2_path = dir.join("cache.pc2");
    pc2::write(std::fs::File::create(&pc2_path).unwrap(), sequence, 1.0).unwrap();
    written.push((Format::Pc2, vec![pc2_path], topology.clone()));
    let mdd_path = dir.join("cache.mdd");
    mdd::write(std::fs::File::create(&mdd_path).unwrap(), sequence, 25.0).unwrap();
    written.push((Format::Mdd, vec![mdd_path], topology));
    for (name, double) in [("single.npz", false), ("double.npz", true)] {
        let path = dir.join(name);
        npz::write(std::fs::File::create(&path).unwrap(), sequence, double).unwrap();
        written.push((Format::Npz, vec![path], InputOptions::default()));
    }
    written
}

#[test]
fn every_writer_reads_back_identical() {
    let (sequence, _) = float32_creature();
    let dir = tempfile::tempdir().unwrap();
    let expected = frames_of(&sequence);
    for (format, inputs, options) in write_all(&sequence, dir.path()) {
        let input = input::open(&inputs, &options).unwrap();
        assert_eq!(input.format, format, "{inputs:?}");
        if format == Format::Stl {
            // STL keeps each triangle's corners, not the vertex list: this creature's parts
            // have vertices at one place, which STL joins, so only the corners must agree.
            let read = input.source().topology().vertex_count;
            assert!(read < sequence.topology().vertex_count, "{read}");
            assert!(
                corners_of(input.source()) == corners_of(&sequence),
                "STL corners differ"
            );
            continue;
        }
        assert_eq!(input.source().topology(), sequence.topology(), "{format:?}");
        assert!(
            frames_of(input.source()) == expected,
            "{format:?} frames differ"
        );
    }
}

/// Each frame's triangles, as their corners' positions (T triangles × 3 corners a frame).
fn corners_of(source: &dyn FrameSource) -> Vec<Vec<[[f64; 3]; 3]>> {
    let triangles = &source.topology().triangles;
    frames_of(source)
        .iter()
        .map(|frame| {
            triangles
                .iter()
                .map(|t| t.map(|v| frame[v as usize]))
                .collect()
        })
        .collect()
}

#[test]
fn segmenting_from_every_format_gives_the_same_boundaries() {
    let (sequence, truth) = float32_creature();
    let params = Params {
        theta1: 0.6,
        ..Params::default()
    }
    .validate()
    .unwrap();
    let reference = Reference::Frame(0);
    let in_memory = analyse(&sequence, &reference, &params)
        .unwrap()
        .boundaries();
    // A real segmentation to compare, not a trivial one.
    assert!(in_memory.len() > 2, "{in_memory:?} vs truth {truth:?}");
    let dir = tempfile::tempdir().unwrap();
    for (format, inputs, options) in write_all(&sequence, dir.path()) {
        let input = input::open(&inputs, &options).unwrap();
        let boundaries = analyse(input.source(), &reference, &params)
            .unwrap()
            .boundaries();
        assert_eq!(boundaries, in_memory, "{format:?}");
    }
}

#[test]
fn point_cache_and_array_headers_carry_their_counts_and_rates() {
    let (sequence, _) = float32_creature();
    let mut bytes = Vec::new();
    mdd::write(&mut bytes, &sequence, 25.0).unwrap();
    let cache = mdd::read(bytes.as_slice()).unwrap();
    assert_eq!(cache.frame_count(), sequence.frame_count());
    assert!((cache.frame_rate().unwrap() - 25.0).abs() < 1e-3);
    let mut bytes = Vec::new();
    pc2::write(&mut bytes, &sequence, 1.0).unwrap();
    assert_eq!(&bytes[..12], pc2::MAGIC);
    assert_eq!(
        bytes.len(),
        32 + sequence.frame_count() * sequence.topology().vertex_count * 12
    );
}

// ---- bad input, one test per class ----

/// A PC2 header for `points` points and `frames` frames, then `data` bytes.
fn pc2_bytes(points: i32, frames: i32, data: &[u8]) -> Vec<u8> {
    let mut bytes = pc2::MAGIC.to_vec();
    bytes.extend_from_slice(&1i32.to_le_bytes());
    bytes.extend_from_slice(&points.to_le_bytes());
    bytes.extend_from_slice(&0f32.to_le_bytes());
    bytes.extend_from_slice(&1f32.to_le_bytes());
    bytes.extend_from_slice(&frames.to_le_bytes());
    bytes.extend_from_slice(data);
    bytes
}

fn expect_binary(result: deformseg::Result<impl Sized>, offset: u64, words: &str) {
    match result {
        Err(Error::Binary {
            offset: found,
            message,
            ..
        }) => {
            assert_eq!(found, offset, "{message}");
            assert!(message.contains(words), "{message}");
        }
        Err(other) => panic!("expected a binary-format error, got {other}"),
        Ok(_) => panic!("expected an error"),
    }
}

#[test]
fn truncated_files_are_rejected_at_the_offset_where_data_is_missing() {
    // PC2: 2 frames of 1 point need 24 bytes after the 32-byte header; 20 are there.
    expect_binary(
        pc2::read(pc2_bytes(1, 2, &[0; 20]).as_slice()),
        32,
        "remain",
    );
    // PC2 header itself cut short.
    expect_binary(pc2::read(&pc2_bytes(1, 2, &[])[..20]), 0, "remain");
    // Binary PLY: 3 vertices declared, the file ends inside the second.
    let mut ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n".to_vec();
    let body = ply.len() as u64;
    ply.extend_from_slice(&[0; 12 + 4]);
    expect_binary(ply::read(ply.as_slice()), body, "need at least 36 bytes");
    // OFF: two vertices declared, one given.
    match off::read(b"OFF\n2 0 0\n0 0 0\n".as_slice()) {
        Err(Error::Parse { line, message, .. }) => assert!(
            line == 4 && message.contains("vertex 1"),
            "{line}: {message}"
        ),
        other => panic!("expected a parse error, got {other:?}"),
    }
    // NPY: shape (2, 1, 3) float32 needs 24 data bytes.
    let mut array = Vec::new();
    npy::write_header(&mut array, "<f4", &[2, 1, 3]).unwrap();
    let data = array.len() as u64;
    array.extend_from_slice(&[0; 12]);
    expect_binary(npy::read(array.as_slice()), data, "remain");
}

#[test]
fn counts_that_disagree_with_the_file_size_are_rejected() {
    // MDD: 2 frames of 1 point, times, then 3 blocks (neither 2 nor 2 + a rest block).
    let mut bytes = Vec::new();
    bytes.extend_from_slice(&2i32.to_be_bytes());
    bytes.extend_from_slice(&1i32.to_be_bytes());
    bytes.extend_from_slice(&0f32.to_be_bytes());
    bytes.extend_from_slice(&0.04f32.to_be_bytes());
    bytes.extend_from_slice(&[0; 36 + 12]);
    expect_binary(mdd::read(bytes.as_slice()), 16, "need 24 bytes");
}

#[test]
fn absurd_counts_are_rejected_before_allocating() {
    // Two billion points: 24 GB per frame, in a 44-byte file.
    expect_binary(
        pc2::read(pc2_bytes(i32::MAX, 1, &[0; 12]).as_slice()),
        32,
        "remain",
    );
    // A negative count.
    expect_binary(pc2::read(pc2_bytes(-5, 1, &[]).as_slice()), 16, "negative");
    // PLY: four billion vertices declared in a tiny file.
    let ply = b"ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n";
    match ply::read(ply.as_slice()) {
        Err(Error::Parse { line, message, .. }) => assert!(
            line == 8 && message.contains("4000000000"),
            "{line}: {message}"
        ),
        other => panic!("expected a parse error, got {other:?}"),
    }
    // NPY: shape of 10¹⁸ bytes.
    let mut array = Vec::new();
    npy::write_header(&mut array, "<f8", &[1_000_000_000, 1_000_000_000, 3]).unwrap();
    match npy::read(array.as_slice()) {
        Err(Error::Binary { message, .. }) => assert!(
            message.contains("remain") || message.contains("overflow"),
            "{message}"
        ),
        other => panic!("expected a binary error, got {:?}", other.err()),
    }
    // OFF: a billion vertices declared in a few bytes.
    match off::read(b"OFF\n1000000000 1 0\n".as_slice()) {
        Err(Error::Parse {
            line: 2, message, ..
        }) => assert!(message.contains("cannot fit"), "{message}"),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

fn expect_index_error(
    result: deformseg::Result<impl Sized>,
    location: &str,
    face: usize,
    index: i64,
) {
    match result {
        Err(Error::IndexOutOfRange {
            location: found,
            face: f,
            index: i,
            ..
        }) => {
            assert_eq!((found.as_str(), f, i), (location, face, index));
        }
        Err(other) => panic!("expected an index error, got {other}"),
        Ok(_) => panic!("expected an error"),
    }
}

#[test]
fn face_indices_out_of_range_name_the_face_and_where_it_is() {
    let ascii = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 7\n";
    expect_index_error(ply::read(ascii.as_slice()), "line 14", 1, 7);
    let mut binary = b"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n".to_vec();
    for c in [0.0f64, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        binary.extend_from_slice(&c.to_be_bytes());
    }
    let face = binary.len();
    binary.push(3);
    for i in [0u32, 5, 1] {
        binary.extend_from_slice(&i.to_be_bytes());
    }
    expect_index_error(ply::read(binary.as_slice()), &format!("byte {face}"), 0, 5);
    expect_index_error(
        off::read(b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n".as_slice()),
        "line 6",
        0,
        -1,
    );
}

#[test]
fn non_finite_coordinates_name_frame_vertex_and_offset() {
    // PC2: frame 1, vertex 0, y is NaN.
    let mut data = vec![0u8; 24];
    data[12 + 4..12 + 8].copy_from_slice(&f32::NAN.to_le_bytes());
    let cache = pc2::read(pc2_bytes(1, 2, &data).as_slice()).unwrap();
    assert!(cache.frame(0).is_ok());
    match cache.frame(1) {
        Err(Error::NonFiniteSample {
            offset,
            frame,
            vertex,
            ..
        }) => assert_eq!((offset, frame, vertex), (32 + 16, 1, 0)),
        other => panic!("expected a non-finite sample, got {other:?}"),
    }
    let ply = b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 inf 0\n";
    assert!(matches!(
        ply::read(ply.as_slice()),
        Err(Error::NonFiniteCoordinate {
            line: 9,
            vertex: 1,
            ..
        })
    ));
    assert!(matches!(
        off::read(b"OFF\n3 0 0\n0 0 0\n1 0 0\nnan 1 0\n".as_slice()),
        Err(Error::NonFiniteCoordinate {
            line: 5,
            vertex: 2,
            ..
        })
    ));
}

#[test]
fn a_point_count_that_disagrees_with_the_topology_is_rejected() {
    let cache = pc2::read(pc2_bytes(4, 1, &[0; 48]).as_slice()).unwrap();
    let triangle = Topology {
        vertex_count: 3,
        triangles: vec![[0, 1, 2]],
    };
    match cache.with_topology(triangle, Path::new("triangle.obj")) {
        Err(Error::PointCountMismatch {
            points,
            vertices,
            topology,
            ..
        }) => {
            assert_eq!((points, vertices), (4, 3));
            assert_eq!(topology, Path::new("triangle.obj"));
        }
        other => panic!("expected a point count mismatch, got {:?}", other.err()),
    }
}

/// The bytes of an `.npz` of one frame of one triangle, as `npz::write` makes it.
fn one_triangle_npz() -> Vec<u8> {
    let triangle = Sequence::new(
        Topology {
            vertex_count: 3,
            triangles: vec![[0, 1, 2]],
        },
        vec![vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]],
    )
    .unwrap();
    let mut cursor = std::io::Cursor::new(Vec::new());
    npz::write(&mut cursor, &triangle, false).unwrap();
    cursor.into_inner()
}

/// Regression: an `.npz` of float16 vertices failed as "f16.npz: byte 10: unsupported dtype
/// <f2", a byte of the member read as the archive's and no word of why. The error now names
/// the member, what deformseg reads, and why float16 is not among it.
#[test]
fn an_npz_member_s_header_error_names_the_member_and_what_is_read() {
    let mut bytes = one_triangle_npz();
    // The vertices' dtype, float32 or float64 as written, made float16.
    let descr = bytes.windows(3).position(|w| w == b"'<f").unwrap();
    bytes[descr + 3] = b'2';
    let error = npz::read(bytes.as_slice())
        .err()
        .expect("float16 is refused");
    let said = error.to_string();
    assert!(
        said.contains(" (vertices.npy): byte 10: unsupported dtype <f2"),
        "{said}"
    );
    assert!(
        said.ends_with("give positions of float32 or float64 precision"),
        "{said}"
    );
}

#[test]
fn npz_faces_out_of_range_name_the_byte() {
    // An .npz whose faces.npy refers to vertex 9 of 3.
    let mut bytes = one_triangle_npz();
    // The last face index (int32 2) is the archive's faces.npy data before the directory.
    let at = bytes
        .windows(12)
        .rposition(|w| w == [0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0])
        .unwrap();
    bytes[at + 8] = 9;
    match npz::read(bytes.as_slice()) {
        Err(Error::IndexOutOfRange {
            face: 0,
            index: 9,
            vertices: 3,
            location,
            ..
        }) => assert!(location.starts_with("byte "), "{location}"),
        other => panic!("expected an index error, got {:?}", other.err()),
    }
}

/// A float32 `.npy` of `frames` in Fortran order (what `np.save` writes for a transposed
/// array): element (m, v, a) at m + M·(v + V·a). Returns the bytes and the data offset.
fn fortran_npy(frames: &[Vec<[f64; 3]>]) -> (Vec<u8>, usize) {
    let (m, v) = (frames.len(), frames[0].len());
    let mut bytes = Vec::new();
    npy::write_header(&mut bytes, "<f4", &[m, v, 3]).unwrap();
    let (c_order, fortran) = (b"'fortran_order': False, ", b"'fortran_order': True,  ");
    let at = bytes
        .windows(c_order.len())
        .position(|w| w == c_order)
        .expect("write_header writes C order");
    bytes[at..at + fortran.len()].copy_from_slice(fortran);
    let data = bytes.len();
    for axis in 0..3 {
        for vertex in 0..v {
            for frame in frames {
                bytes.extend_from_slice(&(frame[vertex][axis] as f32).to_le_bytes());
            }
        }
    }
    (bytes, data)
}

#[test]
fn a_fortran_ordered_vertex_array_reads_like_a_c_ordered_one() {
    let (sequence, _) = float32_creature();
    let frames = frames_of(&sequence);
    let (bytes, _) = fortran_npy(&frames);
    let array = npy::read(bytes.as_slice()).unwrap();
    let notices = array.notices();
    let notice = notices
        .first()
        .expect("a notice that it was held in memory");
    assert!(notice.contains("Fortran-ordered"), "{notice}");
    assert_eq!(frames_of(&array), frames);
    // The C-ordered twin, as every writer makes it, streams and has nothing to say.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("c.npz");
    npz::write(std::fs::File::create(&path).unwrap(), &sequence, false).unwrap();
    let c_ordered = npz::open(&path).unwrap();
    assert!(c_ordered.notices().is_empty());
    assert_eq!(frames_of(&c_ordered), frames);
}

#[test]
fn a_non_finite_value_in_a_fortran_array_names_its_own_byte() {
    let frames = vec![vec![[0.0; 3]; 4]; 3];
    let (mut bytes, data) = fortran_npy(&frames);
    // Frame 1, vertex 2, y: element 1 + 3·(2 + 4·1) = 19.
    let at = data + 19 * 4;
    bytes[at..at + 4].copy_from_slice(&f32::INFINITY.to_le_bytes());
    let array = npy::read(bytes.as_slice()).unwrap();
    assert!(array.frame(0).is_ok() && array.frame(2).is_ok());
    match array.frame(1) {
        Err(Error::NonFiniteSample {
            offset,
            frame,
            vertex,
            ..
        }) => assert_eq!((offset, frame, vertex), (at as u64, 1, 2)),
        other => panic!("expected a non-finite sample, got {other:?}"),
    }
}

/// Regression: a wrong dtype printed `Dtype { kind: 105, … }` at "byte 0"; now NumPy's name
/// and descr, at the header's byte.
#[test]
fn a_wrong_dtype_is_named_as_numpy_names_it_at_the_header() {
    let mut bytes = Vec::new();
    npy::write_header(&mut bytes, "<i8", &[2, 3, 3]).unwrap();
    bytes.extend(std::iter::repeat_n(0u8, 2 * 3 * 3 * 8));
    let error = npy::read(bytes.as_slice())
        .err()
        .expect("an integer array")
        .to_string();
    assert!(error.contains("int64 ('<i8')"), "{error}");
    assert!(!error.contains("Dtype {"), "{error}");
    assert!(error.contains("byte 10"), "{error}");
}

/// Regression: `deformseg segment a/ b/` read both as frame files and failed on the first
/// with "a: cannot read: Is a directory", and `segment frames/*` on Blender's OBJ export
/// failed on its first `.mtl` with "unknown statement newmtl". A list that holds a folder,
/// a file of a whole sequence or a file that sits beside frames is refused before any
/// frame is read, with what to do instead.
#[test]
fn a_list_of_frames_that_holds_a_folder_or_a_sequence_file_is_refused_up_front() {
    let (sequence, _) = float32_creature();
    let dir = tempfile::tempdir().unwrap();
    write_all(&sequence, dir.path());
    let folder = dir.path().join("obj");
    let frame = folder.join("frame-0001.obj");
    let materials = folder.join("frame-0001.mtl");
    std::fs::write(&materials, "newmtl Material\nKd 0.8 0.8 0.8\n").unwrap();
    for (entry, what) in [
        (dir.path().join("ply"), "is a folder"),
        (dir.path().join("cache.pc2"), "holds a whole sequence"),
        (materials, "a .mtl file is not a frame"),
    ] {
        let inputs = [frame.clone(), entry.clone()];
        let error = input::open(&inputs, &InputOptions::default())
            .err()
            .unwrap();
        let message = error.to_string();
        assert!(
            message.starts_with(&format!("{}: {what}", entry.display())),
            "{message}"
        );
        assert!(
            message.contains("segment-many") || message.contains("give the folder"),
            "{message}"
        );
    }
    // Frame files alone are a list, as before.
    let frames = [frame, folder.join("frame-0002.obj")];
    assert_eq!(
        input::open(&frames, &InputOptions::default())
            .unwrap()
            .source()
            .frame_count(),
        2
    );
}

/// The error of opening `bytes` written to `name` in `dir`, which must fail.
fn refusal(dir: &Path, name: &str, bytes: &[u8]) -> String {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    let error = input::open(&[path], &InputOptions::default()).err();
    error.expect("the file is refused").to_string()
}

/// Regression: a simulator's frame as VTK (legacy or XML, or ParaView's collection of them)
/// or Houdini geometry got only "unknown format"; the error now names it and how to write
/// frames deformseg reads.
#[test]
fn formats_that_simulators_write_are_named_with_the_frames_to_write() {
    let dir = tempfile::tempdir().unwrap();
    let vtk: [(&str, &[u8]); 4] = [
        ("f0001.vtk", b"# vtk DataFile Version 3.0\n"),
        ("f0001", b"# vtk DataFile Version 5.1\n"),
        ("f0001.vtu", b"<?xml version=\"1.0\"?>\n"),
        ("run.pvd", b"<?xml version=\"1.0\"?>\n"),
    ];
    let houdini: [(&str, &[u8]); 1] = [("cloth.0001.bgeo", b"BgeoV\x00")];
    for (files, said, advice) in [
        (&vtk[..], "VTK", "meshio convert"),
        (&houdini[..], "Houdini geometry", "ROP Geometry Output"),
    ] {
        for (name, bytes) in files {
            let message = refusal(dir.path(), name, bytes);
            assert!(
                message.contains(&format!("it looks like {said}")),
                "{message}"
            );
            assert!(message.contains(advice), "{message}");
        }
    }
}

/// Regression: an FBX or a BVH (what animation tools write most, with Alembic and USD, read
/// since sessions 39 and 42: tests/alembic_input.rs, tests/usd_input.rs) got only "unknown
/// format"; the error now names what the file looks like and the export that gives a format
/// deformseg reads.
#[test]
fn formats_that_animation_tools_write_are_named_with_the_export_to_use() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bytes, said) in [
        ("rig.fbx", &b"Kaydara FBX Binary  \x00"[..], "an FBX file"),
        (
            "walk.bvh",
            &b"HIERARCHY\nROOT Hips\n"[..],
            "BVH, a skeleton's motion without a mesh",
        ),
    ] {
        let message = refusal(dir.path(), name, bytes);
        assert!(
            message.contains(&format!("it looks like {said}")),
            "{message}"
        );
        assert!(message.contains("glTF 2.0"), "{message}");
    }
}

/// Regression (session 38): a FIFO given as the input, alone or as a frame of a list, hung
/// while its first bytes were read to tell its format (they wait for a writer). Now it is
/// refused, as a device is, before anything is read.
#[cfg(unix)]
#[test]
fn a_fifo_or_device_given_as_the_input_is_refused_before_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("capture.pc2");
    let name = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: `name` is a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(name.as_ptr(), 0o600) }, 0);
    let frame = dir.path().join("f1.obj");
    std::fs::write(&frame, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    for inputs in [
        vec![fifo.clone()],
        vec![frame, fifo.clone()],
        vec![PathBuf::from("/dev/null")],
    ] {
        match input::open(&inputs, &InputOptions::default()) {
            Err(Error::Unsupported { path, message }) => {
                assert_eq!(&path, inputs.last().unwrap());
                assert!(message.starts_with("is not a regular file"), "{message}");
            }
            other => panic!("{inputs:?}: expected a refusal, got {other:?}"),
        }
    }
}
