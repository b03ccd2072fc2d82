//! Why a stage could not be read: openusd could not read or compose it, or deformseg found
//! a fault in what it holds (at a prim, an attribute, or the stage as a whole), or another
//! of deformseg's errors (the memory budget). Every step of reading returns a [`Reading`],
//! so that `?` carries each kind; [`super::open`] turns them into [`crate::Error`]s.

/// Why a stage could not be read.
#[derive(Debug)]
pub enum Failure {
    /// openusd's error (its errors are `anyhow::Error`s).
    Reader(anyhow::Error),
    /// A fault deformseg found.
    Fault {
        /// A prim's path, an attribute with a time, or "the stage".
        location: String,
        /// What is wrong.
        message: String,
    },
    /// Another of deformseg's errors.
    Error(crate::Error),
}

/// A step of reading a stage.
pub type Reading<T> = Result<T, Failure>;

/// A fault at `location`.
pub fn fault(location: impl Into<String>, message: impl Into<String>) -> Failure {
    Failure::Fault {
        location: location.into(),
        message: message.into(),
    }
}

impl From<anyhow::Error> for Failure {
    fn from(error: anyhow::Error) -> Self {
        Self::Reader(error)
    }
}

impl From<crate::Error> for Failure {
    fn from(error: crate::Error) -> Self {
        Self::Error(error)
    }
}
