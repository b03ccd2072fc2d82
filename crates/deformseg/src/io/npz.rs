//! NumPy `.npz` archives holding a deforming mesh: `vertices` (M × V × 3, float32 or
//! float64) and `faces` (F × 3, any integer type, 0-based).
//!
//! Research code saves them under other names too, so the vertices are the first of
//! [`VERTEX_NAMES`] the archive holds (`vertices`, `verts`, …) and the faces the first of
//! [`FACE_NAMES`] (`faces`, `f`, …); an archive with none of the vertex names is read as
//! `np.savez(path, vertices, faces)` saves unnamed arrays, `arr_0` and `arr_1`. Other names
//! than `vertices` and `faces` are said in a notice. Without faces the array has positions
//! only, as a `.npy` has, and its triangles come from a topology mesh (`--topology`), which
//! also replaces faces the archive holds.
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

/// The names a vertex array is saved under, in the order they are looked for: deformseg's
/// own, then what research code writes (`np.savez(path, verts=…)`).
pub const VERTEX_NAMES: [&str; 6] = ["vertices", "verts", "vertex", "v", "points", "positions"];

/// The names a face array is saved under, in the order they are looked for.
pub const FACE_NAMES: [&str; 5] = ["faces", "f", "triangles", "tris", "face"];

/// Reads an `.npz` from any reader (collected into memory).
pub fn read(reader: impl Read) -> Result<VertexArray<ArchiveBytes<Vec<u8>>>> {
    let path = Path::new("<npz>");
    let bytes = collect(reader, path)?;
    let found = members(std::io::Cursor::new(&bytes), path)?;
    assemble(bytes, found, path)
}

/// Opens an `.npz` file; a stored vertex array is read from the file frame by frame.
pub fn open(path: &Path) -> Result<VertexArray<ArchiveBytes<FileBytes>>> {
    let file = std::fs::File::open(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        action: "cannot open",
        source,
    })?;
    let found = members(std::io::BufReader::new(file), path)?;
    assemble(FileBytes::open(path)?, found, path)
}

/// What was found of one member: its data's place, or its inflated bytes.
enum Member {
    Stored { start: u64, size: u64 },
    Inflated(Vec<u8>),
}

/// The archive's vertex member and, when it has one, its faces, each with its entry name.
struct Found {
    vertices: (Member, String),
    faces: Option<(Vec<u8>, String)>,
}

fn archive_error(path: &Path, error: zip::result::ZipError) -> Error {
    Error::Unsupported {
        path: path.to_path_buf(),
        message: format!("not a readable .npz (zip) archive: {error}"),
    }
}

/// Finds the vertex and face arrays: the first of [`VERTEX_NAMES`] and of [`FACE_NAMES`]
/// the archive holds, or `arr_0` and `arr_1` (`np.savez(path, vertices, faces)`, whose
/// arrays are saved by position) when it holds none of the vertex names.
fn members(reader: impl Read + Seek, path: &Path) -> Result<Found> {
    let mut archive = zip::ZipArchive::new(reader).map_err(|e| archive_error(path, e))?;
    let named = |archive: &zip::ZipArchive<_>, names: &[&str]| {
        names.iter().find_map(|name| entry_name(archive, name))
    };
    let (vertices, faces) = match named(&archive, &VERTEX_NAMES) {
        Some(vertices) => (vertices, named(&archive, &FACE_NAMES)),
        None => match entry_name(&archive, "arr_0") {
            Some(vertices) => (vertices, entry_name(&archive, "arr_1")),
            None => return Err(no_vertices_error(&archive, path)),
        },
    };
    let vertex_member = member(&mut archive, path, &vertices, false)?;
    let faces = match faces {
        Some(name) => match member(&mut archive, path, &name, true)? {
            Member::Inflated(bytes) => Some((bytes, name)),
            Member::Stored { .. } => unreachable!("faces are always read into memory"),
        },
        None => None,
    };
    Ok(Found {
        vertices: (vertex_member, vertices),
        faces,
    })
}

/// The entry holding array `name`: `name.npy`, as NumPy writes it, or `name`.
fn entry_name(archive: &zip::ZipArchive<impl Read + Seek>, name: &str) -> Option<String> {
    [format!("{name}.npy"), name.to_owned()]
        .into_iter()
        .find(|n| archive.index_for_name(n).is_some())
}

fn no_vertices_error(archive: &zip::ZipArchive<impl Read + Seek>, path: &Path) -> Error {
    Error::Unsupported {
        path: path.to_path_buf(),
        message: format!(
            "the archive has no vertex array (it holds {:?}); deformseg reads the first of \
             {} (frames × vertices × 3), or arr_0 as np.savez names an unnamed array",
            archive.file_names().take(8).collect::<Vec<_>>(),
            quoted(&VERTEX_NAMES)
        ),
    }
}

/// `'a', 'b', 'c'`.
fn quoted(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|name| format!("'{name}'")).collect();
    quoted.join(", ")
}

fn member(
    archive: &mut zip::ZipArchive<impl Read + Seek>,
    path: &Path,
    entry_name: &str,
    into_memory: bool,
) -> Result<Member> {
    let mut file = archive
        .by_name(entry_name)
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
    found: Found,
    path: &Path,
) -> Result<VertexArray<ArchiveBytes<B>>> {
    let (vertices, vertex_name) = found.vertices;
    let source = match vertices {
        Member::Stored { start, size } => {
            ArchiveBytes::Stored(Window::new(bytes, start, size, path)?)
        }
        Member::Inflated(inflated) => ArchiveBytes::Inflated(inflated),
    };
    let mut array = VertexArray::new(source, path).map_err(|e| in_member(e, &vertex_name))?;
    let faces_entry = found.faces.as_ref().map(|(_, name)| name.as_str());
    if let Some(note) = names_note(path, &vertex_name, faces_entry) {
        array = array.with_note(note);
    }
    let Some((faces, face_name)) = found.faces else {
        // No faces: like a `.npy`, the array needs a topology mesh (`--topology`).
        return Ok(array);
    };
    let vertex_count = array.topology().vertex_count;
    let triangles =
        npy::read_faces(&faces, path, vertex_count).map_err(|e| in_member(e, &face_name))?;
    let topology = crate::mesh::Topology {
        vertex_count,
        triangles,
    };
    array.with_topology(topology, path)
}

/// Says which members were read when they are not deformseg's own `vertices` and `faces`,
/// so that a user whose archive holds several arrays knows which ones were taken.
fn names_note(path: &Path, vertices: &str, faces: Option<&str>) -> Option<String> {
    let own = |entry: &str, name: &str| entry.strip_suffix(".npy").unwrap_or(entry) == name;
    if own(vertices, "vertices") && faces.is_none_or(|entry| own(entry, "faces")) {
        return None;
    }
    let faces = match faces {
        None => "no face array (give --topology MESH for the triangles)".to_owned(),
        Some(entry) => format!("the faces from {entry}"),
    };
    Some(format!(
        "{}: the vertices were read from {vertices}, {faces}",
        path.display()
    ))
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
