//! NumPy `.npz` archives holding a deforming mesh: `vertices` (M × V × 3, float32 or
//! float64) and `faces` (F × 3, any integer type).
//!
//! A stored (uncompressed, `np.savez`) `vertices.npy` is read one frame at a time from its
//! place in the archive. A deflated one (`np.savez_compressed`) cannot be read at an offset,
//! so it is inflated into memory first, after checking its declared size against what
//! deflate can reach from the compressed bytes (ratio ≤ 1032) so a hostile archive cannot ask
//! for absurd memory.

use std::io::{Read, Seek, Write};
use std::path::Path;

use zip::CompressionMethod;
use zip::write::SimpleFileOptions;

use crate::error::{Error, Result};
use crate::io::byte_source::{ByteSource, FileBytes, Window, collect};
use crate::io::npy::{self, VertexArray};
use crate::sequence::FrameSource;

/// Deflate's largest expansion of compressed bytes.
const DEFLATE_MAX_RATIO: u64 = 1032;

/// Where an archive's vertex array lives.
pub enum ArchiveBytes<B> {
    /// A stored member, read in place.
    Stored(Window<B>),
    /// An inflated member.
    Inflated(Vec<u8>),
}

impl<B: ByteSource> ByteSource for ArchiveBytes<B> {
    fn len(&self) -> u64 {
        match self {
            Self::Stored(window) => window.len(),
            Self::Inflated(bytes) => ByteSource::len(bytes),
        }
    }

    fn read_at(&self, offset: u64, buffer: &mut [u8]) -> std::io::Result<()> {
        match self {
            Self::Stored(window) => window.read_at(offset, buffer),
            Self::Inflated(bytes) => bytes.read_at(offset, buffer),
        }
    }
}

/// Reads an `.npz` from any reader (collected into memory).
pub fn read(reader: impl Read) -> Result<VertexArray<ArchiveBytes<Vec<u8>>>> {
    let path = Path::new("<npz>");
    let bytes = collect(reader, path)?;
    let (vertices, faces) = members(std::io::Cursor::new(&bytes), path)?;
    assemble(bytes, vertices, faces, path)
}

/// Opens an `.npz` file; a stored vertex array is read from the file frame by frame.
pub fn open(path: &Path) -> Result<VertexArray<ArchiveBytes<FileBytes>>> {
    let file = std::fs::File::open(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        action: "cannot open",
        source,
    })?;
    let (vertices, faces) = members(std::io::BufReader::new(file), path)?;
    assemble(FileBytes::open(path)?, vertices, faces, path)
}

/// What was found of one member: its data's place, or its inflated bytes.
enum Member {
    Stored { start: u64, size: u64 },
    Inflated(Vec<u8>),
}

fn archive_error(path: &Path, error: zip::result::ZipError) -> Error {
    Error::Unsupported {
        path: path.to_path_buf(),
        message: format!("not a readable .npz (zip) archive: {error}"),
    }
}

fn members(reader: impl Read + Seek, path: &Path) -> Result<(Member, Vec<u8>)> {
    let mut archive = zip::ZipArchive::new(reader).map_err(|e| archive_error(path, e))?;
    let vertices = member(&mut archive, path, "vertices", false)?;
    let Member::Inflated(faces) = member(&mut archive, path, "faces", true)? else {
        unreachable!("faces are always read into memory")
    };
    Ok((vertices, faces))
}

fn member(
    archive: &mut zip::ZipArchive<impl Read + Seek>,
    path: &Path,
    name: &str,
    into_memory: bool,
) -> Result<Member> {
    let entry_name = [format!("{name}.npy"), name.to_owned()]
        .into_iter()
        .find(|n| archive.index_for_name(n).is_some())
        .ok_or_else(|| Error::Unsupported {
            path: path.to_path_buf(),
            message: format!(
                "the archive has no array '{name}' (it holds {:?}); a deforming mesh .npz needs 'vertices' and 'faces'",
                archive.file_names().take(8).collect::<Vec<_>>()
            ),
        })?;
    let mut file = archive
        .by_name(&entry_name)
        .map_err(|e| archive_error(path, e))?;
    let size = file.size();
    if file.compression() == CompressionMethod::Stored && !into_memory {
        return Ok(Member::Stored {
            start: file.data_start(),
            size,
        });
    }
    if size
        > file
            .compressed_size()
            .saturating_mul(DEFLATE_MAX_RATIO)
            .saturating_add(1024)
    {
        return Err(Error::Binary {
            path: path.to_path_buf(),
            offset: file.data_start(),
            message: format!(
                "{entry_name} declares {size} bytes from {} compressed bytes, more than deflate can produce",
                file.compressed_size()
            ),
        });
    }
    let mut bytes = Vec::with_capacity(size as usize);
    file.by_ref()
        .take(size)
        .read_to_end(&mut bytes)
        .map_err(|source| Error::Io {
            path: path.to_path_buf(),
            action: "cannot inflate an archive member",
            source,
        })?;
    Ok(Member::Inflated(bytes))
}

fn assemble<B: ByteSource>(
    bytes: B,
    vertices: Member,
    faces: Vec<u8>,
    path: &Path,
) -> Result<VertexArray<ArchiveBytes<B>>> {
    let source = match vertices {
        Member::Stored { start, size } => {
            ArchiveBytes::Stored(Window::new(bytes, start, size, path)?)
        }
        Member::Inflated(inflated) => ArchiveBytes::Inflated(inflated),
    };
    let array = VertexArray::new(source, path).map_err(|e| in_member(e, "vertices.npy"))?;
    let vertex_count = array.topology().vertex_count;
    let triangles =
        npy::read_faces(&faces, path, vertex_count).map_err(|e| in_member(e, "faces.npy"))?;
    let topology = crate::mesh::Topology {
        vertex_count,
        triangles,
    };
    array.with_topology(topology, path)
}

/// An error at a byte of an archive member, said of the member: `f16.npz (vertices.npy):
/// byte 10: …`, its offset within the member, whether stored or inflated. Before session 36
/// it read `f16.npz: byte 10`, as if of the archive's own byte 10.
fn in_member(error: Error, member: &str) -> Error {
    match error {
        Error::Binary {
            path,
            offset,
            message,
        } => Error::Binary {
            path: format!("{} ({member})", path.display()).into(),
            offset,
            message,
        },
        other => other,
    }
}

/// Writes every frame of `source` as an `.npz` with stored `vertices.npy` (float32, or
/// float64 when `double`) and `faces.npy` (int32). `writer` must be seekable (a file).
pub fn write(writer: impl Write + Seek, source: &dyn FrameSource, double: bool) -> Result<()> {
    let io = |source: std::io::Error| Error::Io {
        path: "<npz output>".into(),
        action: "cannot write",
        source,
    };
    let zip_error = |e: zip::result::ZipError| io(std::io::Error::other(e));
    let mut archive = zip::ZipWriter::new(writer);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Stored)
        .large_file(true);
    let topology = source.topology();
    let (frames, vertices) = (source.frame_count(), topology.vertex_count);
    archive
        .start_file("vertices.npy", options)
        .map_err(zip_error)?;
    let descr = if double { "<f8" } else { "<f4" };
    npy::write_header(&mut archive, descr, &[frames, vertices, 3]).map_err(io)?;
    for index in 0..frames {
        let frame = source.frame(index)?;
        let block: Vec<u8> = if double {
            frame
                .iter()
                .flatten()
                .flat_map(|c| c.to_le_bytes())
                .collect()
        } else {
            frame
                .iter()
                .flatten()
                .flat_map(|&c| (c as f32).to_le_bytes())
                .collect()
        };
        archive.write_all(&block).map_err(io)?;
    }
    archive
        .start_file("faces.npy", options)
        .map_err(zip_error)?;
    npy::write_header(&mut archive, "<i4", &[topology.triangles.len(), 3]).map_err(io)?;
    archive
        .write_all(&topology.indices_as_i32_le())
        .map_err(io)?;
    archive.finish().map_err(zip_error)?;
    Ok(())
}
