//! Ogawa, the container under every Alembic archive written since Alembic 1.5 (2013): a
//! tree of groups and byte strings addressed by file offsets.
//!
//! Layout (little-endian): the magic `Ogawa`, a byte that is `0xff` once the writer has
//! closed the file, the version (`0`, `1`), and the root group's offset (u64). A group is a
//! count n (u64) and n children; a byte string is a length (u64) and its bytes. A child is a
//! u64 whose top bit says byte string (1) or group (0) and whose other 63 bits are its
//! offset; offset 0 is an empty group or an empty string. Nothing is compressed.
//!
//! Every count and offset read here is checked against the file's length before anything is
//! allocated, so a corrupt or hostile file costs at most its own size.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};
use crate::io::byte_source::{ByteSource, read_bytes};

/// The first five bytes of an Ogawa file.
pub const MAGIC: &[u8; 5] = b"Ogawa";

/// Bytes before the first group: magic, closed flag, version, root offset.
const HEADER_BYTES: u64 = 16;

/// The top bit of a child: a byte string, not a group.
const DATA_BIT: u64 = 1 << 63;

/// One child of a group.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Child {
    /// A group at this offset (0: empty).
    Group(u64),
    /// A byte string at this offset (0: empty).
    Data(u64),
}

impl Child {
    fn from_raw(raw: u64) -> Self {
        if raw & DATA_BIT != 0 {
            Self::Data(raw & !DATA_BIT)
        } else {
            Self::Group(raw)
        }
    }
}

/// An Ogawa file: its bytes and the root group's children.
pub struct Container<B> {
    bytes: B,
    path: PathBuf,
    root: Vec<Child>,
}

impl<B: ByteSource> Container<B> {
    /// Checks the header of `bytes` (the file `path`) and reads the root group.
    pub fn open(bytes: B, path: &Path) -> Result<Self> {
        let header = read_bytes(&bytes, path, 0, HEADER_BYTES as usize)?;
        let fail = |offset, message: &str| Error::Binary {
            path: path.to_path_buf(),
            offset,
            message: message.to_owned(),
        };
        if &header[..5] != MAGIC {
            return Err(fail(
                0,
                "not an Ogawa file (Alembic archives begin with `Ogawa`)",
            ));
        }
        if header[5] != 0xff {
            return Err(fail(
                5,
                "the archive was never closed: its writer stopped before finishing it",
            ));
        }
        if header[6..8] != [0, 1] {
            return Err(fail(
                6,
                &format!(
                    "Ogawa version {}.{}; deformseg reads 0.1",
                    header[6], header[7]
                ),
            ));
        }
        let root = u64::from_le_bytes(header[8..16].try_into().expect("8 bytes"));
        let mut container = Self {
            bytes,
            path: path.to_path_buf(),
            root: Vec::new(),
        };
        container.root = container.group(Child::Group(root), "the root group")?;
        Ok(container)
    }

    /// The root group's children.
    pub fn root(&self) -> &[Child] {
        &self.root
    }

    /// The file's path, for errors.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// An error at `location` (an object, a property) of this file.
    pub fn error(&self, location: &str, message: String) -> Error {
        Error::Alembic {
            path: self.path.clone(),
            location: location.to_owned(),
            message,
        }
    }

    /// The children of `child`, which must be a group; `location` names it in errors.
    pub fn group(&self, child: Child, location: &str) -> Result<Vec<Child>> {
        let offset = match child {
            Child::Group(0) => return Ok(Vec::new()),
            Child::Group(offset) => self.checked_offset(offset, location)?,
            Child::Data(_) => {
                return Err(self.error(location, "is a byte string where a group belongs".into()));
            }
        };
        let count = self.length_at(offset, 8, location, "children")?;
        let children = read_bytes(&self.bytes, &self.path, offset + 8, count as usize * 8)?;
        Ok(children
            .chunks_exact(8)
            .map(|raw| Child::from_raw(u64::from_le_bytes(raw.try_into().expect("8 bytes"))))
            .collect())
    }

    /// Where the bytes of `child`, which must be a byte string, lie: offset and length.
    pub fn data_span(&self, child: Child, location: &str) -> Result<(u64, u64)> {
        match child {
            Child::Data(0) => Ok((0, 0)),
            Child::Data(offset) => {
                let offset = self.checked_offset(offset, location)?;
                Ok((offset + 8, self.length_at(offset, 1, location, "bytes")?))
            }
            Child::Group(_) => Err(self.error(location, "is a group where bytes belong".into())),
        }
    }

    /// The bytes of `child`, which must be a byte string.
    pub fn data(&self, child: Child, location: &str) -> Result<Vec<u8>> {
        let (offset, length) = self.data_span(child, location)?;
        self.read(offset, length)
    }

    /// The byte string `child` with its 8-byte count before it, read at once, when it holds
    /// exactly `length` bytes; `None` when it is anything else, for the caller's checked
    /// path ([`data_span`](Self::data_span)) to say what. A frame's samples are read so: one
    /// read each instead of two, and no words for an error that does not happen.
    pub fn counted_data(&self, child: Child, length: u64) -> Option<Vec<u8>> {
        let Child::Data(offset) = child else {
            return None;
        };
        let total = length.checked_add(8)?;
        if offset < HEADER_BYTES || offset.checked_add(total)? > self.bytes.len() {
            return None;
        }
        let mut buffer = vec![0; usize::try_from(total).ok()?];
        self.bytes.read_at(offset, &mut buffer).ok()?;
        let count = u64::from_le_bytes(buffer[..8].try_into().expect("8 bytes"));
        (count == length).then_some(buffer)
    }

    /// `length` bytes at `offset`, already checked to lie in the file.
    pub fn read(&self, offset: u64, length: u64) -> Result<Vec<u8>> {
        read_bytes(&self.bytes, &self.path, offset, length as usize)
    }

    /// `offset`, refused when it points into the header or past the end.
    fn checked_offset(&self, offset: u64, location: &str) -> Result<u64> {
        if offset < HEADER_BYTES || offset >= self.bytes.len() {
            return Err(self.error(
                location,
                format!(
                    "points to byte {offset}, outside the file's {} bytes of groups and data",
                    self.bytes.len()
                ),
            ));
        }
        Ok(offset)
    }

    /// The count (u64) at `offset`, of items of `size` bytes that must follow it in the file.
    fn length_at(&self, offset: u64, size: u64, location: &str, what: &str) -> Result<u64> {
        let raw = read_bytes(&self.bytes, &self.path, offset, 8)?;
        let count = u64::from_le_bytes(raw.try_into().expect("8 bytes"));
        // The 8 bytes of the count were there, so this does not underflow.
        let room = (self.bytes.len() - offset - 8) / size;
        if count > room {
            return Err(self.error(
                location,
                format!(
                    "byte {offset}: declares {count} {what}, but the file has room for {room} \
                     after it (truncated or corrupt)"
                ),
            ));
        }
        Ok(count)
    }
}
