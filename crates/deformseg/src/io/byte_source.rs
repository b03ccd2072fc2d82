//! Random access to the bytes of a binary input, so that a reader can decode frame k without
//! reading frames 0..k, from any thread.
//!
//! Readers are written once against [`ByteSource`] and run on either rung of the ladder: bytes
//! in memory (what `read(impl Read)` collects, and what tests and fuzzers feed) or an open
//! file read with positioned reads (what `open(path)` gives, for inputs larger than memory).
//! Whole files are read here too: [`read_file`], and [`with_file_bytes`] for the many small
//! files of a folder of frames.

use std::cell::Cell;
use std::fs::File;
use std::io::{ErrorKind, Read};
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

/// The largest buffer, in bytes, that [`with_file_bytes`] keeps for the thread's next file.
/// Frames in a folder are alike in size, so one buffer serves them all; a larger file's buffer
/// is freed after use, so that a thread does not hold on to it.
const KEPT_BUFFER_LIMIT: usize = 1 << 20;

/// How many bytes [`with_file_bytes`] first reads into: more than a typical frame file.
const FIRST_BUFFER: usize = 64 * 1024;

thread_local! {
    /// The calling thread's buffer for [`with_file_bytes`], taken out while in use (so a
    /// nested call gets a buffer of its own, not a panic).
    static FILE_BUFFER: Cell<Vec<u8>> = const { Cell::new(Vec::new()) };
}

/// Reads the whole file at `path`, as [`read_file`] does, into a buffer the calling thread
/// keeps for its next file, and hands the bytes to `use_bytes`. For the many small files of
/// a folder of frames: there `std::fs::read`'s query of each file's size and its fresh
/// allocation cost about as much as copying the bytes (BENCHMARKS.md, session 33). Errors are
/// [`read_file`]'s, then `use_bytes`'s.
pub fn with_file_bytes<T>(path: &Path, use_bytes: impl FnOnce(&[u8]) -> Result<T>) -> Result<T> {
    let mut buffer = FILE_BUFFER.take();
    let result = fill(&mut buffer, path).and_then(|length| use_bytes(&buffer[..length]));
    if buffer.len() <= KEPT_BUFFER_LIMIT {
        FILE_BUFFER.set(buffer);
    }
    result
}

/// Reads the file at `path` into the start of `buffer`, growing it as needed (its length
/// is its usable size; bytes past what is read are left as they were): the file's length.
fn fill(buffer: &mut Vec<u8>, path: &Path) -> Result<usize> {
    let io_error = |source| Error::Io {
        path: path.to_path_buf(),
        action: "cannot read",
        source,
    };
    let mut file = File::open(path).map_err(io_error)?;
    let mut length = 0;
    loop {
        if length == buffer.len() {
            buffer.resize(larger_buffer(&file, length), 0);
        }
        match file.read(&mut buffer[length..]) {
            Ok(0) => return Ok(length),
            Ok(read) => length += read,
            Err(error) if error.kind() == ErrorKind::Interrupted => {}
            Err(error) => return Err(io_error(error)),
        }
    }
}

/// The size to grow a buffer to when `file`'s first `length` bytes filled it: the file's
/// size, with a sixteenth more so that the folder's next, slightly larger frame fits too;
/// twice the buffer when the size is no help (a file that grows while it is read). Only a
/// file that fills the buffer asks for its size, so a small one is read without asking.
fn larger_buffer(file: &File, length: usize) -> usize {
    if length == 0 {
        return FIRST_BUFFER;
    }
    match file.metadata().map(|m| usize::try_from(m.len())) {
        Ok(Ok(size)) if size >= length => size + size / 16 + 1,
        _ => 2 * length,
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Files of `sizes` bytes (each byte from its file's index and offset) in a fresh folder.
    fn files_of(sizes: &[usize]) -> (tempfile::TempDir, Vec<std::path::PathBuf>) {
        let folder = tempfile::tempdir().unwrap();
        let paths = sizes
            .iter()
            .enumerate()
            .map(|(index, &size)| {
                let path = folder.path().join(format!("f{index}.bin"));
                let bytes: Vec<u8> = (0..size).map(|k| (k * 7 + index * 13) as u8).collect();
                std::fs::write(&path, bytes).unwrap();
                path
            })
            .collect();
        (folder, paths)
    }

    #[test]
    fn the_reused_buffer_gives_each_file_what_read_file_gives() {
        // Around the first buffer's size, past the kept limit, and smaller files after
        // larger ones, whose stale bytes must not show.
        let sizes = [
            FIRST_BUFFER + 1,
            0,
            1,
            FIRST_BUFFER - 1,
            FIRST_BUFFER,
            3 * FIRST_BUFFER + 5,
            KEPT_BUFFER_LIMIT + 3,
            10,
            KEPT_BUFFER_LIMIT,
            200,
        ];
        let (_folder, paths) = files_of(&sizes);
        for (path, &size) in paths.iter().zip(&sizes) {
            let read = with_file_bytes(path, |bytes| Ok(bytes.to_vec())).unwrap();
            assert_eq!(read.len(), size, "{}", path.display());
            assert_eq!(read, read_file(path).unwrap(), "{}", path.display());
            // The thread keeps a buffer that fits the file, unless the file is large.
            let kept = FILE_BUFFER.take();
            match size + size / 16 + 1 > KEPT_BUFFER_LIMIT {
                true => assert!(kept.is_empty(), "kept {} bytes", kept.len()),
                false => assert!(kept.len() > size, "kept {} bytes", kept.len()),
            }
            FILE_BUFFER.set(kept);
        }
    }

    #[test]
    fn a_file_read_while_another_is_in_use_gets_a_buffer_of_its_own() {
        let (_folder, paths) = files_of(&[5_000, 70_000]);
        let (outer, inner) = with_file_bytes(&paths[0], |outer| {
            let inner = with_file_bytes(&paths[1], |inner| Ok(inner.to_vec()))?;
            Ok((outer.to_vec(), inner))
        })
        .unwrap();
        assert_eq!(outer, read_file(&paths[0]).unwrap());
        assert_eq!(inner, read_file(&paths[1]).unwrap());
    }

    #[test]
    fn a_file_that_cannot_be_read_is_named() {
        let folder = tempfile::tempdir().unwrap();
        let missing = folder.path().join("missing.obj");
        match with_file_bytes(&missing, |_| Ok(())) {
            Err(Error::Io { path, action, .. }) => {
                assert_eq!(path, missing);
                assert_eq!(action, "cannot read");
            }
            other => panic!("expected an I/O error naming the file, got {other:?}"),
        }
        // A folder opens on Linux but cannot be read: the error still names it.
        assert!(matches!(
            with_file_bytes(folder.path(), |_| Ok(())),
            Err(Error::Io { path, .. }) if path == folder.path()
        ));
    }
}
