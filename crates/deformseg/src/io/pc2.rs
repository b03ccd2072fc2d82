//! PC2, the point cache of Blender and 3ds Max.
//!
//! Layout (little-endian): `POINTCACHE2\0` (12 bytes), version (i32, 1), point count (i32),
//! start frame (f32), sample rate (f32, frames between samples), sample count (i32), then one
//! block of point count × 3 float32 (x, y, z) per sample. The file holds no triangles: a
//! topology mesh supplies them ([`PointCache::with_topology`]).

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};
use crate::io::byte_source::{ByteSource, FileBytes, collect, read_bytes};
use crate::io::point_cache::{CacheLayout, CacheTiming, PointCache};
use crate::sequence::FrameSource;

/// The signature every PC2 file starts with.
pub const MAGIC: &[u8; 12] = b"POINTCACHE2\0";
const HEADER_BYTES: usize = 32;

/// Reads a PC2 cache from any reader (collected into memory).
pub fn read(reader: impl std::io::Read) -> Result<PointCache<Vec<u8>>> {
    let path = Path::new("<pc2>");
    parse(collect(reader, path)?, path)
}

/// Opens a PC2 file; frames are read from the file when asked for.
pub fn open(path: &Path) -> Result<PointCache<FileBytes>> {
    parse(FileBytes::open(path)?, path)
}

/// Parses the header of `bytes` and checks the frame data against the real length.
pub fn parse<B: ByteSource>(bytes: B, path: &Path) -> Result<PointCache<B>> {
    let header = read_bytes(&bytes, path, 0, HEADER_BYTES)?;
    if &header[..12] != MAGIC {
        return Err(Error::Binary {
            path: path.to_path_buf(),
            offset: 0,
            message: "not a PC2 file: it does not start with POINTCACHE2".into(),
        });
    }
    let int = |at: usize| i32::from_le_bytes(header[at..at + 4].try_into().expect("4 bytes"));
    let float = |at: usize| f32::from_le_bytes(header[at..at + 4].try_into().expect("4 bytes"));
    let count = |at: usize, what: &str| {
        usize::try_from(int(at)).map_err(|_| Error::Binary {
            path: path.to_path_buf(),
            offset: at as u64,
            message: format!("negative {what} {}", int(at)),
        })
    };
    let version = int(12);
    if version != 1 {
        return Err(Error::Binary {
            path: path.to_path_buf(),
            offset: 12,
            message: format!("version {version}, only version 1 is known"),
        });
    }
    let points = count(16, "point count")?;
    let frames = count(28, "sample count")?;
    let layout = CacheLayout {
        frames,
        points,
        data_offset: HEADER_BYTES as u64,
        big_endian: false,
    };
    let timing = CacheTiming::Frames {
        start: float(20),
        sample_rate: float(24),
    };
    PointCache::new(bytes, path, layout, timing)
}

/// Writes every frame of `source` as PC2 (float32), starting at frame `start`, one sample per
/// frame.
pub fn write(mut writer: impl Write, source: &dyn FrameSource, start: f32) -> Result<()> {
    let points = source.topology().vertex_count;
    let io = |source| Error::Io {
        path: "<pc2 output>".into(),
        action: "cannot write",
        source,
    };
    let count = |n: usize, what: &'static str| {
        i32::try_from(n).map_err(|_| Error::InvalidSequence {
            message: format!("{n} {what} do not fit a PC2 header"),
        })
    };
    let mut header = Vec::with_capacity(HEADER_BYTES);
    header.extend_from_slice(MAGIC);
    header.extend_from_slice(&1i32.to_le_bytes());
    header.extend_from_slice(&count(points, "points")?.to_le_bytes());
    header.extend_from_slice(&start.to_le_bytes());
    header.extend_from_slice(&1f32.to_le_bytes());
    header.extend_from_slice(&count(source.frame_count(), "frames")?.to_le_bytes());
    writer.write_all(&header).map_err(io)?;
    for index in 0..source.frame_count() {
        let frame = source.frame(index)?;
        let block: Vec<u8> = frame
            .iter()
            .flatten()
            .flat_map(|&c| (c as f32).to_le_bytes())
            .collect();
        writer.write_all(&block).map_err(io)?;
    }
    Ok(())
}
