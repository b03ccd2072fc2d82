//! MDD, the point cache of LightWave, Blender and Maya exporters.
//!
//! Layout (big-endian): frame count (i32), point count (i32), the time of every frame in
//! seconds (float32 × frames), then one block of point count × 3 float32 per frame.
//!
//! Blender's exporter writes one block more than the frame count: a rest pose before the
//! frames. A file with exactly one extra block is read as that: the first block is skipped.
//! Any other disagreement between the counts and the file's length is an error.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};
use crate::io::byte_source::{ByteSource, FileBytes, check_available, collect, read_bytes};
use crate::io::point_cache::{CacheLayout, CacheTiming, PointCache};
use crate::sequence::FrameSource;

/// Reads an MDD cache from any reader (collected into memory).
pub fn read(reader: impl std::io::Read) -> Result<PointCache<Vec<u8>>> {
    let path = Path::new("<mdd>");
    parse(collect(reader, path)?, path)
}

/// Opens an MDD file; frames are read from the file when asked for.
pub fn open(path: &Path) -> Result<PointCache<FileBytes>> {
    parse(FileBytes::open(path)?, path)
}

/// Parses the header and frame times of `bytes` and checks the frame data against the real
/// length.
pub fn parse<B: ByteSource>(bytes: B, path: &Path) -> Result<PointCache<B>> {
    let header = read_bytes(&bytes, path, 0, 8)?;
    let count = |at: usize, what: &str| {
        let value = i32::from_be_bytes(header[at..at + 4].try_into().expect("4 bytes"));
        usize::try_from(value).map_err(|_| Error::Binary {
            path: path.to_path_buf(),
            offset: at as u64,
            message: format!("negative {what} {value}"),
        })
    };
    let frames = count(0, "frame count")?;
    let points = count(4, "point count")?;
    check_available(&bytes, path, 8, frames as u64 * 4, "frame times")?;
    let times: Vec<f32> = read_bytes(&bytes, path, 8, frames * 4)?
        .chunks_exact(4)
        .map(|b| f32::from_be_bytes(b.try_into().expect("4 bytes")))
        .collect();
    if let Some(bad) = times.iter().position(|t| !t.is_finite()) {
        return Err(Error::Binary {
            path: path.to_path_buf(),
            offset: 8 + bad as u64 * 4,
            message: format!("the time of frame {bad} is not finite"),
        });
    }
    let times_end = 8 + frames as u64 * 4;
    let block = points as u64 * 12;
    let data = bytes.len() - times_end;
    let rest_blocks = if block > 0 && data == block * (frames as u64 + 1) {
        1
    } else {
        0
    };
    let layout = CacheLayout {
        frames,
        points,
        data_offset: times_end + rest_blocks * block,
        big_endian: true,
    };
    if block.checked_mul(frames as u64 + rest_blocks) != Some(data) {
        return Err(Error::Binary {
            path: path.to_path_buf(),
            offset: times_end,
            message: format!(
                "{frames} frames of {points} points need {} bytes of frame data, but {data} follow",
                block.saturating_mul(frames as u64)
            ),
        });
    }
    PointCache::new(bytes, path, layout, CacheTiming::Seconds(times))
}

/// Writes every frame of `source` as MDD (float32), frame k at time k / `frame_rate` seconds,
/// with no rest block.
pub fn write(mut writer: impl Write, source: &dyn FrameSource, frame_rate: f64) -> Result<()> {
    let io = |source| Error::Io {
        path: "<mdd output>".into(),
        action: "cannot write",
        source,
    };
    let count = |n: usize, what: &'static str| {
        i32::try_from(n).map_err(|_| Error::InvalidSequence {
            message: format!("{n} {what} do not fit an MDD header"),
        })
    };
    let frames = source.frame_count();
    let mut header = Vec::with_capacity(8 + frames * 4);
    header.extend_from_slice(&count(frames, "frames")?.to_be_bytes());
    header.extend_from_slice(&count(source.topology().vertex_count, "points")?.to_be_bytes());
    for k in 0..frames {
        header.extend_from_slice(&((k as f64 / frame_rate) as f32).to_be_bytes());
    }
    writer.write_all(&header).map_err(io)?;
    for index in 0..frames {
        let frame = source.frame(index)?;
        let block: Vec<u8> = frame
            .iter()
            .flatten()
            .flat_map(|&c| (c as f32).to_be_bytes())
            .collect();
        writer.write_all(&block).map_err(io)?;
    }
    Ok(())
}
