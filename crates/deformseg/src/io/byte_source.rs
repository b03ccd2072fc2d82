//! Random access to the bytes of a binary input, so that a reader can decode frame k without
//! reading frames 0..k, from any thread.
//!
//! Readers are written once against [`ByteSource`] and run on either rung of the ladder: bytes
//! in memory (what `read(impl Read)` collects, and what tests and fuzzers feed) or an open
//! file read with positioned reads (what `open(path)` gives, for inputs larger than memory).

use std::fs::File;
use std::path::Path;

use crate::error::{Error, Result};

/// Bytes that can be read at any offset, concurrently.
pub trait ByteSource: Sync + Send {
    /// Total length in bytes.
    fn len(&self) -> u64;

    /// Whether there are no bytes.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Fills `buffer` with the bytes at `offset..offset + buffer.len()`.
    fn read_at(&self, offset: u64, buffer: &mut [u8]) -> std::io::Result<()>;
}

impl ByteSource for Vec<u8> {
    fn len(&self) -> u64 {
        self.as_slice().len() as u64
    }

    fn read_at(&self, offset: u64, buffer: &mut [u8]) -> std::io::Result<()> {
        let end = offset
            .checked_add(buffer.len() as u64)
            .filter(|&end| end <= self.as_slice().len() as u64)
            .ok_or_else(|| std::io::Error::from(std::io::ErrorKind::UnexpectedEof))?;
        buffer.copy_from_slice(&self[offset as usize..end as usize]);
        Ok(())
    }
}

/// An open file and its length, read with positioned reads (no shared cursor).
#[derive(Debug)]
pub struct FileBytes {
    file: File,
    length: u64,
}

impl FileBytes {
    /// Opens `path` for reading.
    pub fn open(path: &Path) -> Result<Self> {
        let io_error = |source| Error::Io {
            path: path.to_path_buf(),
            action: "cannot open",
            source,
        };
        let file = File::open(path).map_err(io_error)?;
        let length = file.metadata().map_err(io_error)?.len();
        Ok(Self { file, length })
    }
}

impl ByteSource for FileBytes {
    fn len(&self) -> u64 {
        self.length
    }

    #[cfg(unix)]
    fn read_at(&self, offset: u64, buffer: &mut [u8]) -> std::io::Result<()> {
        std::os::unix::fs::FileExt::read_exact_at(&self.file, buffer, offset)
    }

    #[cfg(windows)]
    fn read_at(&self, mut offset: u64, mut buffer: &mut [u8]) -> std::io::Result<()> {
        while !buffer.is_empty() {
            let read = std::os::windows::fs::FileExt::seek_read(&self.file, buffer, offset)?;
            if read == 0 {
                return Err(std::io::ErrorKind::UnexpectedEof.into());
            }
            buffer = &mut buffer[read..];
            offset += read as u64;
        }
        Ok(())
    }
}

/// A window `start..start + length` of another source (a stored member of a zip archive).
#[derive(Debug)]
pub struct Window<B> {
    inner: B,
    start: u64,
    length: u64,
}

impl<B: ByteSource> Window<B> {
    /// The bytes `start..start + length` of `inner`; fails if they are not all there.
    pub fn new(inner: B, start: u64, length: u64, path: &Path) -> Result<Self> {
        check_available(&inner, path, start, length, "archive member")?;
        Ok(Self {
            inner,
            start,
            length,
        })
    }
}

impl<B: ByteSource> ByteSource for Window<B> {
    fn len(&self) -> u64 {
        self.length
    }

    fn read_at(&self, offset: u64, buffer: &mut [u8]) -> std::io::Result<()> {
        if offset.saturating_add(buffer.len() as u64) > self.length {
            return Err(std::io::ErrorKind::UnexpectedEof.into());
        }
        self.inner.read_at(self.start + offset, buffer)
    }
}

/// Reads `length` bytes at `offset`, or says which bytes of `path` are missing.
pub fn read_bytes(
    source: &dyn ByteSource,
    path: &Path,
    offset: u64,
    length: usize,
) -> Result<Vec<u8>> {
    check_available(source, path, offset, length as u64, "data")?;
    let mut buffer = vec![0; length];
    source
        .read_at(offset, &mut buffer)
        .map_err(|source| Error::Io {
            path: path.to_path_buf(),
            action: "cannot read",
            source,
        })?;
    Ok(buffer)
}

/// Fails with [`Error::Binary`] unless `offset..offset + length` lies within the source, so that
/// a count read from a header is checked against the file's real length before allocating.
pub fn check_available(
    source: &dyn ByteSource,
    path: &Path,
    offset: u64,
    length: u64,
    what: &str,
) -> Result<()> {
    let available = source.len().saturating_sub(offset);
    if length > available {
        return Err(Error::Binary {
            path: path.to_path_buf(),
            offset,
            message: format!(
                "the {what} here needs {length} bytes, but only {available} remain (file truncated, or a count is wrong)"
            ),
        });
    }
    Ok(())
}

/// Reads the whole file at `path`: what every `open(path)` of a whole-file format starts with.
pub fn read_file(path: &Path) -> Result<Vec<u8>> {
    std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        action: "cannot read",
        source,
    })
}

/// Reads everything from `reader` into memory: the first rung of every reader.
pub fn collect(mut reader: impl std::io::Read, path: &Path) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        action: "cannot read",
        source,
    })?;
    Ok(bytes)
}
