//! A point cache's frames read on demand: the shared body of the PC2 and MDD readers.
//!
//! A cache stores, after its header, one block of `points × 3` float32 coordinates per frame.
//! Frame k is one positioned read of its block, so a cache of any length is segmented holding
//! only the frames being decoded (see [`crate::io::byte_source`]).

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::io::byte_source::{ByteSource, check_available, read_bytes};
use crate::mesh::Topology;
use crate::sequence::FrameSource;

/// Where the frames of a cache lie and how they are encoded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CacheLayout {
    /// Number of frames M.
    pub frames: usize,
    /// Points (vertices) per frame V.
    pub points: usize,
    /// Byte offset of frame 0's block.
    pub data_offset: u64,
    /// Whether coordinates are big-endian (MDD) rather than little-endian (PC2).
    pub big_endian: bool,
}

impl CacheLayout {
    /// Bytes per frame block: V × 3 × 4.
    pub fn frame_bytes(&self) -> u64 {
        self.points as u64 * 12
    }

    /// Fails unless every frame block lies inside `source`.
    pub fn check(&self, source: &dyn ByteSource, path: &Path) -> Result<()> {
        let total = self
            .frame_bytes()
            .checked_mul(self.frames as u64)
            .ok_or_else(|| Error::Binary {
                path: path.to_path_buf(),
                offset: 0,
                message: format!("{} frames of {} points overflow", self.frames, self.points),
            })?;
        check_available(source, path, self.data_offset, total, "frame data")
    }
}

/// What a cache's header says about time.
#[derive(Debug, Clone, PartialEq)]
pub enum CacheTiming {
    /// PC2: frame number of the first sample and frames between samples.
    Frames {
        /// The first sample's frame number.
        start: f32,
        /// Frames between two samples.
        sample_rate: f32,
    },
    /// MDD: the time of every frame, in seconds.
    Seconds(Vec<f32>),
}

/// A point cache with a topology: a [`FrameSource`] that reads each frame when asked.
pub struct PointCache<B> {
    bytes: B,
    path: PathBuf,
    layout: CacheLayout,
    timing: CacheTiming,
    topology: Topology,
}

impl<B: ByteSource> PointCache<B> {
    /// A parsed cache (its layout checked against the bytes) without triangles: its frames can
    /// be read and converted, but not segmented until [`Self::with_topology`].
    pub fn new(bytes: B, path: &Path, layout: CacheLayout, timing: CacheTiming) -> Result<Self> {
        if layout.points == 0 {
            // Zero-length frames would let a header declare billions of them in a tiny file.
            return Err(Error::Binary {
                path: path.to_path_buf(),
                offset: 0,
                message: format!("the cache declares {} frames of no points", layout.frames),
            });
        }
        layout.check(&bytes, path)?;
        let topology = Topology {
            vertex_count: layout.points,
            triangles: Vec::new(),
        };
        Ok(Self {
            bytes,
            path: path.to_path_buf(),
            layout,
            timing,
            topology,
        })
    }

    /// Takes the triangles of `topology` (read from `topology_path`), whose vertex count must
    /// equal the cache's point count.
    pub fn with_topology(mut self, topology: Topology, topology_path: &Path) -> Result<Self> {
        if topology.vertex_count != self.layout.points {
            return Err(Error::PointCountMismatch {
                path: self.path,
                topology: topology_path.to_path_buf(),
                points: self.layout.points,
                vertices: topology.vertex_count,
            });
        }
        self.topology = topology;
        Ok(self)
    }

    /// Where the frames lie.
    pub fn layout(&self) -> CacheLayout {
        self.layout
    }

    /// What the header says about time.
    pub fn timing(&self) -> &CacheTiming {
        &self.timing
    }

    /// Frames per second, where the format records it (MDD's frame times).
    pub fn frame_rate(&self) -> Option<f64> {
        match &self.timing {
            CacheTiming::Seconds(times) if times.len() >= 2 => {
                let step = f64::from(times[1]) - f64::from(times[0]);
                (step > 0.0).then(|| 1.0 / step)
            }
            _ => None,
        }
    }
}

/// Decodes one frame block (V × 3 float32) into positions, rejecting non-finite values with
/// the byte offset, frame and vertex.
pub fn decode_block(
    block: &[u8],
    big_endian: bool,
    path: &Path,
    block_offset: u64,
    frame: usize,
) -> Result<Vec<[f64; 3]>> {
    let decode = |bytes: &[u8]| {
        let bytes: [u8; 4] = bytes.try_into().expect("4 bytes");
        f64::from(if big_endian {
            f32::from_be_bytes(bytes)
        } else {
            f32::from_le_bytes(bytes)
        })
    };
    let mut positions = Vec::with_capacity(block.len() / 12);
    positions.extend(
        block
            .chunks_exact(12)
            .map(|p| [decode(&p[0..4]), decode(&p[4..8]), decode(&p[8..12])]),
    );
    // Checked after decoding, in one pass the compiler can vectorise; located only on failure.
    if !positions.iter().flatten().all(|c| c.is_finite()) {
        let index = positions
            .iter()
            .flatten()
            .position(|c| !c.is_finite())
            .expect("one");
        return Err(Error::NonFiniteSample {
            path: path.to_path_buf(),
            offset: block_offset + index as u64 * 4,
            frame,
            vertex: index / 3,
        });
    }
    Ok(positions)
}

impl<B: ByteSource> FrameSource for PointCache<B> {
    fn frame_count(&self) -> usize {
        self.layout.frames
    }

    fn topology(&self) -> &Topology {
        &self.topology
    }

    fn frame(&self, index: usize) -> Result<Cow<'_, [[f64; 3]]>> {
        let length = self.layout.frame_bytes();
        let offset = self.layout.data_offset + index as u64 * length;
        let block = read_bytes(&self.bytes, &self.path, offset, length as usize)?;
        decode_block(&block, self.layout.big_endian, &self.path, offset, index).map(Cow::Owned)
    }
}
