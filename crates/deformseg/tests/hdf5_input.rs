//! HDF5 input (`io::hdf5`): DFAUST's layout (V × 3 × M, one dataset a sequence beside one
//! `faces`) and NumPy's (M × V × 3) read the frames they were written from, segment as the
//! same frames do from an `.npz`, and each way a file can be wrong is named. The files are
//! written with the `hdf5-writer` crate; `python/tests` writes them with h5py (libhdf5) too.

use std::path::Path;

use deformseg::Error;
use deformseg::io::hdf5::{self, Hdf5Options, Layout};
use deformseg::io::input::{self, Format, InputOptions};
use deformseg::io::npz;
use deformseg::mesh::Topology;
use deformseg::sequence::{FrameSource, Sequence};
use hdf5_writer::{ByteOrder, DatasetBuilder, FilterDescription, Hdf5Builder, WriteOptions};

mod common;
use common::{boundaries_at_theta_0_6, float32_creature, frames_of};

/// `sequence`'s coordinates in `layout` order, flat.
fn coordinates(sequence: &Sequence, layout: Layout) -> Vec<f64> {
    let (frames, vertices) = (sequence.frame_count(), sequence.topology().vertex_count);
    let mut values = Vec::with_capacity(frames * vertices * 3);
    match layout {
        Layout::FramesVerticesAxes => {
            for frame in sequence.frames() {
                values.extend(frame.iter().flatten());
            }
        }
        Layout::VerticesAxesFrames => {
            for vertex in 0..vertices {
                for axis in 0..3 {
                    values.extend(sequence.frames().iter().map(|f| f[vertex][axis]));
                }
            }
        }
    }
    values
}

fn shape(sequence: &Sequence, layout: Layout) -> Vec<u64> {
    let (frames, vertices) = (
        sequence.frame_count() as u64,
        sequence.topology().vertex_count as u64,
    );
    match layout {
        Layout::FramesVerticesAxes => vec![frames, vertices, 3],
        Layout::VerticesAxesFrames => vec![vertices, 3, frames],
    }
}

/// The dataset `name` of `sequence`'s vertices in `layout`, float32 or float64.
fn vertices(name: &str, sequence: &Sequence, layout: Layout, double: bool) -> DatasetBuilder {
    let values = coordinates(sequence, layout);
    let shape = shape(sequence, layout);
    if double {
        DatasetBuilder::typed_data::<f64>(name, shape, &values).unwrap()
    } else {
        let single: Vec<f32> = values.iter().map(|&c| c as f32).collect();
        DatasetBuilder::typed_data::<f32>(name, shape, &single).unwrap()
    }
}

fn faces(name: &str, topology: &Topology) -> DatasetBuilder {
    let indices: Vec<i32> = topology
        .triangles
        .iter()
        .flatten()
        .map(|&i| i as i32)
        .collect();
    DatasetBuilder::typed_data::<i32>(name, [topology.triangles.len() as u64, 3], &indices).unwrap()
}

fn write(path: &Path, datasets: Vec<DatasetBuilder>) {
    write_in(path, datasets, ByteOrder::LittleEndian);
}

/// Writes `datasets`, each of which must be in `byte_order`, as the file at `path`.
fn write_in(path: &Path, datasets: Vec<DatasetBuilder>, byte_order: ByteOrder) {
    let builder = datasets
        .into_iter()
        .fold(Hdf5Builder::new(), |builder, dataset| {
            builder.dataset(dataset)
        });
    let bytes = builder
        .into_plan()
        .unwrap()
        .encode(WriteOptions {
            byte_order,
            ..WriteOptions::default()
        })
        .unwrap();
    std::fs::write(path, bytes).unwrap();
}

fn open(path: &Path, dataset: Option<&str>) -> deformseg::Result<input::Input> {
    let options = InputOptions {
        hdf5: Hdf5Options {
            dataset: dataset.map(str::to_owned),
        },
        ..InputOptions::default()
    };
    input::open(&[path.to_path_buf()], &options)
}

/// The message of an `Error::Hdf5`, with its location.
fn hdf5_message(result: deformseg::Result<impl Sized>) -> String {
    match result {
        Err(error @ Error::Hdf5 { .. }) => error.to_string(),
        Err(other) => panic!("expected an HDF5 error, got {other}"),
        Ok(_) => panic!("expected an error"),
    }
}

#[test]
fn dfaust_and_numpy_layouts_read_back_the_frames_written() {
    let (sequence, _) = float32_creature();
    let dir = tempfile::tempdir().unwrap();
    for (layout, double) in [
        (Layout::VerticesAxesFrames, false),
        (Layout::VerticesAxesFrames, true),
        (Layout::FramesVerticesAxes, false),
        (Layout::FramesVerticesAxes, true),
    ] {
        let path = dir.path().join(format!("{layout:?}-{double}.h5"));
        write(
            &path,
            vec![
                vertices("50002_chicken_wings", &sequence, layout, double),
                faces("faces", sequence.topology()),
            ],
        );
        let input = open(&path, None).unwrap();
        assert_eq!(input.format, Format::Hdf5);
        assert_eq!(input.double_precision, double);
        assert_eq!(input.source().topology(), sequence.topology(), "{layout:?}");
        assert!(
            frames_of(input.source()) == frames_of(&sequence),
            "{layout:?} {double}: frames differ"
        );
        let read = hdf5::open(&path, &Hdf5Options::default()).unwrap();
        assert_eq!(read.dataset().1, layout);
        // `read` (any reader, in memory) and `open` (the file, read as needed) agree.
        let from_reader =
            hdf5::read(std::fs::File::open(&path).unwrap(), &Hdf5Options::default()).unwrap();
        assert!(frames_of(&from_reader) == frames_of(&read));
    }
}

#[test]
fn an_hdf5_sequence_segments_as_the_same_frames_from_an_npz() {
    let (sequence, truth) = float32_creature();
    let dir = tempfile::tempdir().unwrap();
    let hdf5_path = dir.path().join("registrations.hdf5");
    write(
        &hdf5_path,
        vec![
            faces("faces", sequence.topology()),
            vertices(
                "50002_jumping",
                &sequence,
                Layout::VerticesAxesFrames,
                false,
            ),
        ],
    );
    let npz_path = dir.path().join("same.npz");
    npz::write(std::fs::File::create(&npz_path).unwrap(), &sequence, false).unwrap();
    let from_npz = boundaries_at_theta_0_6(&npz_path);
    // A real segmentation to compare, not a trivial one.
    assert!(from_npz.len() > 2, "{from_npz:?} vs truth {truth:?}");
    assert_eq!(boundaries_at_theta_0_6(&hdf5_path), from_npz);
}

#[test]
fn a_chunked_deflated_big_endian_dataset_in_a_group_is_read() {
    let (sequence, _) = float32_creature();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("capture.h5");
    let values: Vec<f32> = coordinates(&sequence, Layout::FramesVerticesAxes)
        .iter()
        .map(|&c| c as f32)
        .collect();
    let frames = sequence.frame_count() as u64;
    let deflate = FilterDescription {
        id: 1,
        name: None,
        client_data: vec![4],
    };
    let vertices = DatasetBuilder::typed_with_order::<f32>(
        "take1/vertices",
        shape(&sequence, Layout::FramesVerticesAxes),
        ByteOrder::BigEndian,
    )
    .chunked([frames.min(7), 50, 3])
    .filter(deflate)
    .data(&values)
    .unwrap();
    let indices: Vec<i32> = (sequence.topology().triangles.iter().flatten())
        .map(|&i| i as i32)
        .collect();
    let faces = DatasetBuilder::typed_with_order::<i32>(
        "take1/faces",
        [indices.len() as u64 / 3, 3],
        ByteOrder::BigEndian,
    )
    .data(&indices)
    .unwrap();
    let timestamps =
        DatasetBuilder::typed_with_order::<f64>("take1/timestamps", [frames], ByteOrder::BigEndian)
            .data(&vec![0.0; frames as usize])
            .unwrap();
    write_in(
        &path,
        vec![vertices, faces, timestamps],
        ByteOrder::BigEndian,
    );
    let input = open(&path, None).unwrap();
    assert!(frames_of(input.source()) == frames_of(&sequence));
    assert!(input.notices.is_empty(), "{:?}", input.notices);
    let named = open(&path, Some("/take1/vertices")).unwrap();
    assert_eq!(named.source().frame_count(), sequence.frame_count());
}

#[test]
fn several_sequences_are_listed_until_one_is_chosen() {
    let (sequence, _) = float32_creature();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("registrations_m.hdf5");
    let short =
        Sequence::new(sequence.topology().clone(), sequence.frames()[..5].to_vec()).unwrap();
    write(
        &path,
        vec![
            faces("faces", sequence.topology()),
            vertices(
                "50002_chicken_wings",
                &sequence,
                Layout::VerticesAxesFrames,
                false,
            ),
            vertices(
                "50002_jumping_jacks",
                &short,
                Layout::VerticesAxesFrames,
                false,
            ),
        ],
    );
    let message = hdf5_message(open(&path, None));
    assert!(
        message.contains("holds 2 vertex datasets: 50002_chicken_wings (")
            && message.contains("50002_jumping_jacks (")
            && message.contains("choose one with --dataset NAME"),
        "{message}"
    );
    let chosen = open(&path, Some("50002_jumping_jacks")).unwrap();
    assert_eq!(chosen.source().frame_count(), 5);
    assert!(chosen.notices.is_empty());
    let missing = hdf5_message(open(&path, Some("50002_punching")));
    assert!(
        missing.contains("dataset 50002_punching: does not exist; the file holds 2"),
        "{missing}"
    );
    let not_vertices = hdf5_message(open(&path, Some("faces")));
    assert!(
        not_vertices.contains("dataset faces: is int32 of shape [")
            && not_vertices.contains("not float32 or float64 vertices"),
        "{not_vertices}"
    );
    let listed = hdf5::vertex_datasets(&path).unwrap();
    let names: Vec<&str> = listed.iter().map(|d| d.name.as_str()).collect();
    assert_eq!(names, ["50002_chicken_wings", "50002_jumping_jacks"]);
}

#[test]
fn the_dataset_named_vertices_is_taken_among_several_with_a_notice() {
    let (sequence, _) = float32_creature();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sim.h5");
    let rest = Sequence::new(sequence.topology().clone(), sequence.frames()[..1].to_vec()).unwrap();
    write(
        &path,
        vec![
            vertices("rest", &rest, Layout::FramesVerticesAxes, true),
            vertices("vertices", &sequence, Layout::FramesVerticesAxes, true),
            faces("faces", sequence.topology()),
        ],
    );
    let input = open(&path, None).unwrap();
    assert_eq!(input.source().frame_count(), sequence.frame_count());
    assert_eq!(input.notices.len(), 1);
    assert!(
        input.notices[0].contains("read the dataset vertices, one of 2 vertex datasets"),
        "{:?}",
        input.notices
    );
}

#[test]
fn a_face_past_the_last_vertex_is_named_by_row_and_column() {
    let (sequence, _) = float32_creature();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.h5");
    let mut topology = sequence.topology().clone();
    let vertex_count = topology.vertex_count;
    topology.triangles[7][2] = vertex_count as u32;
    write(
        &path,
        vec![
            vertices("v", &sequence, Layout::VerticesAxesFrames, false),
            faces("faces", &topology),
        ],
    );
    match open(&path, None) {
        Err(Error::IndexOutOfRange {
            location,
            face,
            index,
            vertices,
            ..
        }) => {
            assert_eq!(location, "dataset faces, row 7, column 2");
            assert_eq!(
                (face, index, vertices),
                (7, vertex_count as i64, vertex_count)
            );
        }
        other => panic!("expected an index error, got {other:?}"),
    }
}

#[test]
fn without_faces_the_positions_take_a_topology_mesh() {
    let (sequence, _) = float32_creature();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("positions.h5");
    write(
        &path,
        vec![vertices("v", &sequence, Layout::FramesVerticesAxes, false)],
    );
    let input = open(&path, None).unwrap();
    assert!(input.source().topology().triangles.is_empty());
    let read = hdf5::open(&path, &Hdf5Options::default()).unwrap();
    let with = read
        .with_topology(sequence.topology().clone(), Path::new("rest.obj"))
        .unwrap();
    assert_eq!(with.topology(), sequence.topology());
    let fewer = Topology {
        vertex_count: 3,
        triangles: vec![[0, 1, 2]],
    };
    let read = hdf5::open(&path, &Hdf5Options::default()).unwrap();
    assert!(matches!(
        read.with_topology(fewer, Path::new("rest.obj")),
        Err(Error::PointCountMismatch { .. })
    ));
}

#[test]
fn a_dataset_of_three_by_three_is_laid_out_by_its_faces() {
    // 4 vertices × 3 × 3 frames: a face naming vertex 3 rules out 4 frames of 3 vertices.
    let topology = Topology {
        vertex_count: 4,
        triangles: vec![[0, 1, 2], [1, 3, 2]],
    };
    let frames: Vec<Vec<[f64; 3]>> = (0..3)
        .map(|m| {
            let t = m as f64;
            vec![
                [0.0, 0.0, 0.0],
                [1.0 + t, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [1.0, 1.0, t],
            ]
        })
        .collect();
    let sequence = Sequence::new(topology.clone(), frames).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("square.h5");
    write(
        &path,
        vec![
            vertices("v", &sequence, Layout::VerticesAxesFrames, true),
            faces("faces", &topology),
        ],
    );
    let input = open(&path, None).unwrap();
    assert!(frames_of(input.source()) == frames_of(&sequence));
    // Without faces nothing tells the two layouts apart.
    let path = dir.path().join("ambiguous.h5");
    write(
        &path,
        vec![vertices("v", &sequence, Layout::VerticesAxesFrames, true)],
    );
    let message = hdf5_message(open(&path, None));
    assert!(
        message.contains("may be 4 frames of 3 vertices or 4 vertices over 3 frames"),
        "{message}"
    );
}

#[test]
fn a_non_finite_coordinate_is_named_by_dataset_frame_and_vertex() {
    let (sequence, _) = float32_creature();
    let mut frames = sequence.frames()[..8].to_vec();
    frames[5][11][1] = f64::NAN;
    let topology = sequence.topology();
    let mut values = Vec::new();
    for vertex in 0..topology.vertex_count {
        for axis in 0..3 {
            values.extend(frames.iter().map(|f| f[vertex][axis] as f32));
        }
    }
    let shape = [topology.vertex_count as u64, 3, frames.len() as u64];
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nan.h5");
    write(
        &path,
        vec![
            DatasetBuilder::typed_data::<f32>("seq", shape, &values).unwrap(),
            faces("faces", topology),
        ],
    );
    let input = open(&path, None).unwrap();
    assert!(input.source().frame(4).is_ok());
    let message = hdf5_message(input.source().frame(5));
    assert!(
        message.ends_with("nan.h5: dataset seq: frame 5, vertex 11: coordinate is not finite"),
        "{message}"
    );
}

#[test]
fn a_file_that_is_not_hdf5_inside_is_named_with_the_decoder_s_reason() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("truncated.h5");
    let mut bytes = hdf5::MAGIC.to_vec();
    bytes.extend_from_slice(&[0u8; 20]);
    std::fs::write(&path, bytes).unwrap();
    let error = open(&path, None).unwrap_err();
    let message = error.to_string();
    assert!(
        message.starts_with(&format!("{}: the file: cannot be read", path.display())),
        "{message}"
    );
    assert!(
        std::error::Error::source(&error).is_some(),
        "the decoder's reason is kept"
    );
}

#[cfg(unix)]
#[test]
fn a_fifo_named_h5_is_refused_before_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("pipe.h5");
    let name = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
    // SAFETY: `name` is a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(name.as_ptr(), 0o600) }, 0);
    let message = hdf5_message(hdf5::open(&path, &Hdf5Options::default()));
    assert!(
        message.ends_with("pipe.h5: the file: is not a regular file"),
        "{message}"
    );
}
