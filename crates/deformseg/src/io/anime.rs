//! DeformingThings4D's `.anime` files: 1,972 animations of humanoids and animals, one file
//! each, the largest public set of deforming meshes with a fixed connectivity.
//!
//! Layout (little-endian, as the dataset's NumPy loader reads it): frame count `nf`, vertex
//! count `nv` and triangle count `nt` (i32 each); frame 0's positions, `nv` × 3 float32; the
//! triangles, `nt` × 3 int32 (0-based); then, for each frame from the second to the last,
//! its vertices' offsets from frame 0, `nv` × 3 float32. Frame k ≥ 1 is frame 0 plus its
//! offsets, summed in float32 as the dataset's loader sums them (so the positions are the
//! ones its users see), then widened. The file has no signature; it is known by its
//! extension, and its length must be exactly what its counts say. Frame k is one positioned
//! read of its offsets, so an animation of any length is never held in memory.
//!
//! Hand-written: no crate reads the format, which is three counts and three arrays.

use std::borrow::Cow;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::io::byte_source::{ByteSource, FileBytes, check_available, collect, read_bytes};
use crate::mesh::Topology;
use crate::sequence::FrameSource;

/// The three counts before the data.
const HEADER_BYTES: u64 = 12;

/// A DeformingThings4D animation: a [`FrameSource`] reading each frame's offsets when asked.
pub struct Animation<B> {
    bytes: B,
    path: PathBuf,
    frames: usize,
    topology: Topology,
    /// Frame 0: V × 3 float32.
    first: Vec<f32>,
    /// Where frame 1's offsets begin.
    offsets_at: u64,
}

impl<B> std::fmt::Debug for Animation<B> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Animation")
            .field("path", &self.path)
            .field("frames", &self.frames)
            .field("vertices", &self.topology.vertex_count)
            .finish_non_exhaustive()
    }
}

/// Reads an `.anime` from any reader (collected into memory).
pub fn read(reader: impl std::io::Read) -> Result<Animation<Vec<u8>>> {
    let path = Path::new("<anime>");
    parse(collect(reader, path)?, path)
}

/// Opens an `.anime` file; frames are read from the file when asked for.
pub fn open(path: &Path) -> Result<Animation<FileBytes>> {
    parse(FileBytes::open(path)?, path)
}

fn binary_error(path: &Path, offset: u64, message: String) -> Error {
    Error::Binary {
        path: path.to_path_buf(),
        offset,
        message,
    }
}

/// Parses the counts, frame 0 and the triangles of `bytes`, and checks the file's length.
pub fn parse<B: ByteSource>(bytes: B, path: &Path) -> Result<Animation<B>> {
    let header = read_bytes(&bytes, path, 0, HEADER_BYTES as usize)?;
    let count = |at: usize, what: &str, least: i64| {
        let value = i32::from_le_bytes(header[at..at + 4].try_into().expect("4 bytes"));
        if i64::from(value) < least {
            return Err(binary_error(
                path,
                at as u64,
                format!("{what} is {value}; an animation needs at least {least}"),
            ));
        }
        Ok(value as u64)
    };
    let (frames, vertices, triangles) = (
        count(0, "the frame count", 1)?,
        count(4, "the vertex count", 1)?,
        count(8, "the triangle count", 0)?,
    );
    let faces_at = HEADER_BYTES + vertices * 12;
    let offsets_at = faces_at + triangles * 12;
    // Counts are below 2³¹, so only the frames' product can pass u64 (it saturates, and a
    // saturated size is more than any file holds).
    let expected = ((frames - 1) * vertices)
        .saturating_mul(12)
        .saturating_add(offsets_at);
    check_available(
        &bytes,
        path,
        HEADER_BYTES,
        expected - HEADER_BYTES,
        "frame data",
    )?;
    if bytes.len() > expected {
        return Err(binary_error(
            path,
            expected,
            format!(
                "{} bytes follow the last frame: {frames} frames of {vertices} vertices and \
                 {triangles} triangles take {expected} bytes",
                bytes.len() - expected
            ),
        ));
    }
    let first = floats(&read_bytes(
        &bytes,
        path,
        HEADER_BYTES,
        vertices as usize * 12,
    )?);
    check_finite(widened(&first), path, HEADER_BYTES, 0)?;
    let faces = read_bytes(&bytes, path, faces_at, triangles as usize * 12)?;
    let topology = Topology {
        vertex_count: vertices as usize,
        triangles: checked_triangles(&faces, vertices, path, faces_at)?,
    };
    Ok(Animation {
        bytes,
        path: path.to_path_buf(),
        frames: frames as usize,
        topology,
        first,
        offsets_at,
    })
}

fn widened(values: &[f32]) -> impl Iterator<Item = f64> + '_ {
    values.iter().map(|&c| f64::from(c))
}

fn floats(block: &[u8]) -> Vec<f32> {
    block
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().expect("4 bytes")))
        .collect()
}

/// The triangles' corners, each below `vertices`; an index out of range is named with its
/// face and byte.
fn checked_triangles(faces: &[u8], vertices: u64, path: &Path, at: u64) -> Result<Vec<[u32; 3]>> {
    faces
        .chunks_exact(12)
        .enumerate()
        .map(|(face, corners)| {
            let mut triangle = [0u32; 3];
            for (corner, slot) in triangle.iter_mut().enumerate() {
                let bytes = corners[corner * 4..corner * 4 + 4]
                    .try_into()
                    .expect("4 bytes");
                let index = i32::from_le_bytes(bytes);
                if index < 0 || index as u64 >= vertices {
                    let byte = at + (face * 12 + corner * 4) as u64;
                    return Err(Error::IndexOutOfRange {
                        path: path.to_path_buf(),
                        location: format!("byte {byte}"),
                        face,
                        index: i64::from(index),
                        vertices: vertices as usize,
                    });
                }
                *slot = index as u32;
            }
            Ok(triangle)
        })
        .collect()
}

/// Fails at the first coordinate of `values` (frame `frame`'s, stored from byte `at`, 4
/// bytes each) that is not finite.
fn check_finite(
    mut values: impl Iterator<Item = f64>,
    path: &Path,
    at: u64,
    frame: usize,
) -> Result<()> {
    match values.position(|c| !c.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFiniteSample {
            path: path.to_path_buf(),
            offset: at + index as u64 * 4,
            frame,
            vertex: index / 3,
        }),
    }
}

impl<B: ByteSource> FrameSource for Animation<B> {
    fn frame_count(&self) -> usize {
        self.frames
    }

    fn topology(&self) -> &Topology {
        &self.topology
    }

    fn frame(&self, index: usize) -> Result<Cow<'_, [[f64; 3]]>> {
        let positions: Vec<f64> = if index == 0 {
            widened(&self.first).collect()
        } else {
            let length = self.first.len() * 4;
            let at = self.offsets_at + (index as u64 - 1) * length as u64;
            let offsets = read_bytes(&self.bytes, &self.path, at, length)?;
            // Summed in float32, as the dataset's loader sums them, in one pass.
            let sums: Vec<f64> = (self.first.iter().zip(offsets.chunks_exact(4)))
                .map(|(p, o)| f64::from(p + f32::from_le_bytes(o.try_into().expect("4 bytes"))))
                .collect();
            check_finite(sums.iter().copied(), &self.path, at, index)?;
            sums
        };
        Ok(Cow::Owned(
            positions
                .chunks_exact(3)
                .map(|p| [p[0], p[1], p[2]])
                .collect(),
        ))
    }
}

/// Writes every frame of `source` as `.anime` (float32): frame 0, the triangles, and each
/// later frame's offsets from frame 0, computed in float32 from float32 positions.
pub fn write(mut writer: impl Write, source: &dyn FrameSource) -> Result<()> {
    let io = |source| Error::Io {
        path: "<anime output>".into(),
        action: "cannot write",
        source,
    };
    let count = |n: usize, what: &'static str| {
        i32::try_from(n).map_err(|_| Error::InvalidSequence {
            message: format!("{n} {what} do not fit an .anime header"),
        })
    };
    let topology = source.topology();
    let mut header = Vec::with_capacity(HEADER_BYTES as usize);
    for (n, what) in [
        (source.frame_count(), "frames"),
        (topology.vertex_count, "vertices"),
        (topology.triangles.len(), "triangles"),
    ] {
        header.extend_from_slice(&count(n, what)?.to_le_bytes());
    }
    writer.write_all(&header).map_err(io)?;
    let single =
        |frame: &[[f64; 3]]| -> Vec<f32> { frame.iter().flatten().map(|&c| c as f32).collect() };
    let first = single(&source.frame(0)?);
    let bytes: Vec<u8> = first.iter().flat_map(|c| c.to_le_bytes()).collect();
    writer.write_all(&bytes).map_err(io)?;
    writer
        .write_all(&topology.indices_as_i32_le())
        .map_err(io)?;
    for index in 1..source.frame_count() {
        let frame = single(&source.frame(index)?);
        let offsets: Vec<u8> = frame
            .iter()
            .zip(&first)
            .flat_map(|(p, f)| (p - f).to_le_bytes())
            .collect();
        writer.write_all(&offsets).map_err(io)?;
    }
    Ok(())
}
