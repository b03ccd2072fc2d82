//! Where a value is in a mesh file, for errors: a line of text or a byte of binary.

use std::path::Path;

use crate::error::Error;

/// A 1-based line of a text file, or a 0-based byte offset of a binary one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// A 1-based line.
    Line(usize),
    /// A 0-based byte offset.
    Byte(usize),
}

impl Location {
    /// "line 12" or "byte 4096", as errors name a place.
    pub fn describe(self) -> String {
        match self {
            Location::Line(line) => format!("line {line}"),
            Location::Byte(offset) => format!("byte {offset}"),
        }
    }

    /// The error `message` at this place of `path`: [`Error::Parse`] for a line,
    /// [`Error::Binary`] for a byte.
    ///
    /// ```
    /// use deformseg::io::location::Location;
    /// let error = Location::Byte(80).error(std::path::Path::new("m.stl"), "cut short".into());
    /// assert_eq!(error.to_string(), "m.stl: byte 80: cut short");
    /// ```
    pub fn error(self, path: &Path, message: String) -> Error {
        match self {
            Location::Line(line) => Error::Parse {
                path: path.to_path_buf(),
                line,
                message,
            },
            Location::Byte(offset) => Error::Binary {
                path: path.to_path_buf(),
                offset: offset as u64,
                message,
            },
        }
    }
}
