//! DeformingThings4D's `.anime` (`io::anime`): frame 0 and each later frame's offsets from
//! it read back as the frames written, segment as the same frames from an `.npz`, and each way
//! a file can be wrong is named by its byte. `python/tests` writes a file with NumPy, as the
//! dataset's own loader reads it, and compares.

use deformseg::Error;
use deformseg::io::input::{self, Format, InputOptions};
use deformseg::io::{anime, npz};
use deformseg::sequence::{FrameSource, Sequence};

mod common;
use common::{boundaries_at_theta_0_6, float32_creature, frames_of};

fn written(sequence: &Sequence) -> Vec<u8> {
    let mut bytes = Vec::new();
    anime::write(&mut bytes, sequence).unwrap();
    bytes
}

/// The header's three counts, then `rest`.
fn anime_bytes(frames: i32, vertices: i32, triangles: i32, rest: &[u8]) -> Vec<u8> {
    let mut bytes = Vec::new();
    for count in [frames, vertices, triangles] {
        bytes.extend_from_slice(&count.to_le_bytes());
    }
    bytes.extend_from_slice(rest);
    bytes
}

fn floats(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

fn binary_error(result: deformseg::Result<impl Sized>) -> (u64, String) {
    match result {
        Err(Error::Binary {
            offset, message, ..
        }) => (offset, message),
        Err(other) => panic!("expected a binary-format error, got {other}"),
        Ok(_) => panic!("expected an error"),
    }
}

#[test]
fn frames_read_back_within_a_float32_rounding_of_those_written() {
    let (sequence, _) = float32_creature();
    let bytes = written(&sequence);
    let (frames, vertices) = (sequence.frame_count(), sequence.topology().vertex_count);
    let triangles = sequence.topology().triangles.len();
    assert_eq!(
        bytes.len(),
        12 + vertices * 12 + triangles * 12 + (frames - 1) * vertices * 12
    );
    let read = anime::read(bytes.as_slice()).unwrap();
    assert_eq!(read.topology(), sequence.topology());
    assert_eq!(read.frame_count(), frames);
    assert_eq!(
        read.frame(0).unwrap().as_ref(),
        sequence.frames()[0].as_slice()
    );
    for index in 1..frames {
        let frame = read.frame(index).unwrap();
        for (found, wanted) in frame
            .iter()
            .flatten()
            .zip(sequence.frames()[index].iter().flatten())
        {
            // frame 0 + (frame − frame 0), each step rounded to float32.
            let scale = wanted.abs().max(
                sequence.frames()[0]
                    .iter()
                    .flatten()
                    .fold(0.0, |m: f64, c| m.max(c.abs())),
            );
            assert!(
                (found - wanted).abs() <= scale * 2f64.powi(-22),
                "frame {index}: {found} vs {wanted}"
            );
        }
    }
}

#[test]
fn an_anime_file_segments_as_its_frames_do_from_an_npz() {
    let (sequence, truth) = float32_creature();
    let dir = tempfile::tempdir().unwrap();
    let anime_path = dir.path().join("bear3EP_Agression.anime");
    std::fs::write(&anime_path, written(&sequence)).unwrap();
    let opened = input::open(std::slice::from_ref(&anime_path), &InputOptions::default()).unwrap();
    assert_eq!(opened.format, Format::Anime);
    // The .npz holds the very frames the .anime gives back, so the two routes must agree.
    let same = Sequence::new(sequence.topology().clone(), frames_of(opened.source())).unwrap();
    let npz_path = dir.path().join("same.npz");
    npz::write(std::fs::File::create(&npz_path).unwrap(), &same, false).unwrap();
    let from_npz = boundaries_at_theta_0_6(&npz_path);
    assert!(from_npz.len() > 2, "{from_npz:?} vs truth {truth:?}");
    assert_eq!(boundaries_at_theta_0_6(&anime_path), from_npz);
    // `open` (frames read from the file when asked) and `read` (any reader) agree.
    let from_reader = anime::read(std::fs::File::open(&anime_path).unwrap()).unwrap();
    for index in [0, 1, same.frame_count() - 1] {
        assert_eq!(
            from_reader.frame(index).unwrap(),
            opened.source().frame(index).unwrap()
        );
    }
}

#[test]
fn a_cut_short_or_overlong_file_is_named_by_the_byte_where_it_goes_wrong() {
    let (sequence, _) = float32_creature();
    let bytes = written(&sequence);
    let (offset, message) = binary_error(anime::read(&bytes[..bytes.len() - 5]));
    assert_eq!(offset, 12);
    assert!(message.contains("only"), "{message}");
    let mut longer = bytes.clone();
    longer.extend_from_slice(&[0; 7]);
    let (offset, message) = binary_error(anime::read(longer.as_slice()));
    assert_eq!(offset, bytes.len() as u64);
    assert!(
        message.starts_with("7 bytes follow the last frame"),
        "{message}"
    );
}

#[test]
fn counts_that_cannot_be_are_refused_at_their_byte() {
    let (offset, message) = binary_error(anime::read(anime_bytes(0, 3, 1, &[]).as_slice()));
    assert_eq!(
        (offset, message.as_str()),
        (0, "the frame count is 0; an animation needs at least 1")
    );
    let (offset, _) = binary_error(anime::read(anime_bytes(2, -1, 1, &[]).as_slice()));
    assert_eq!(offset, 4);
    let (offset, _) = binary_error(anime::read(anime_bytes(2, 3, -4, &[]).as_slice()));
    assert_eq!(offset, 8);
    // A count the file is far too short for is refused before anything is allocated.
    let (_, message) = binary_error(anime::read(
        anime_bytes(i32::MAX, i32::MAX, 0, &[]).as_slice(),
    ));
    assert!(
        message.contains("file truncated, or a count is wrong"),
        "{message}"
    );
}

#[test]
fn a_corner_past_the_last_vertex_is_named_by_face_and_byte() {
    let square = floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    let mut rest = square.clone();
    for index in [0i32, 1, 2, 0, 2, 3] {
        rest.extend_from_slice(&index.to_le_bytes());
    }
    match anime::read(anime_bytes(1, 3, 2, &rest).as_slice()) {
        Err(Error::IndexOutOfRange {
            location,
            face,
            index,
            vertices,
            ..
        }) => {
            // Faces start after 12 header bytes and 36 of positions; face 1's corner 2.
            assert_eq!(location, format!("byte {}", 12 + 36 + 12 + 8));
            assert_eq!((face, index, vertices), (1, 3, 3));
        }
        other => panic!("expected an index error, got {other:?}"),
    }
}

#[test]
fn an_offset_that_overflows_is_named_by_frame_vertex_and_byte() {
    let mut rest = floats(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    for index in [0i32, 1, 2] {
        rest.extend_from_slice(&index.to_le_bytes());
    }
    rest.extend(floats(&[0.0; 9]));
    // Frame 2: vertex 1's y offset is f32::MAX, and 0 + MAX is finite; its x is ∞.
    rest.extend(floats(&[
        0.0,
        0.0,
        0.0,
        f32::INFINITY,
        f32::MAX,
        0.0,
        0.0,
        0.0,
        0.0,
    ]));
    let animation = anime::read(anime_bytes(3, 3, 1, &rest).as_slice()).unwrap();
    assert!(animation.frame(1).is_ok());
    match animation.frame(2) {
        Err(Error::NonFiniteSample {
            offset,
            frame,
            vertex,
            ..
        }) => {
            let frame_2 = 12 + 36 + 12 + 36;
            assert_eq!((offset, frame, vertex), (frame_2 + 12, 2, 1));
        }
        other => panic!("expected a non-finite sample, got {other:?}"),
    }
}
