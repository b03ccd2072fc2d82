//! Ground-truth files: the true boundaries of a sequence.
//!
//! Two JSON forms are read: `{"boundaries": [0, 30, ...]}` (0-based first frames) and
//! `{"segments": [{"start": 0, "end": 29, "label": "walk"}, ...]}` (0-based, `end`
//! inclusive, `label` optional), which is also what `deformseg demo --out` writes (it has
//! both keys; `boundaries` wins). Boundaries are sorted, deduplicated, and always include 0.

use std::io::Read;
use std::path::Path;

use serde::Deserialize;

use crate::error::{Error, Result};

/// The true segmentation of one sequence.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Truth {
    /// First frame of every true segment, sorted, starting with 0.
    pub boundaries: Vec<usize>,
    /// The segments' labels, when the file gives them (one per boundary).
    pub labels: Option<Vec<String>>,
}

#[derive(Deserialize)]
struct TruthFile {
    boundaries: Option<Vec<usize>>,
    segments: Option<Vec<TruthSegment>>,
}

#[derive(Deserialize)]
struct TruthSegment {
    start: usize,
    #[allow(dead_code)]
    end: Option<usize>,
    label: Option<String>,
}

impl Truth {
    /// Truth from a list of boundaries (0 is added if missing).
    pub fn from_boundaries(mut boundaries: Vec<usize>) -> Self {
        boundaries.push(0);
        boundaries.sort_unstable();
        boundaries.dedup();
        Self {
            boundaries,
            labels: None,
        }
    }
}

/// Reads a truth file's JSON from `reader`; errors name it `<reader>`.
pub fn read(mut reader: impl Read) -> Result<Truth> {
    let mut text = String::new();
    reader
        .read_to_string(&mut text)
        .map_err(|source| Error::Io {
            path: "<reader>".into(),
            action: "cannot read",
            source,
        })?;
    parse(&text, Path::new("<reader>"))
}

/// Reads the truth file at `path`.
pub fn open(path: &Path) -> Result<Truth> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        action: "cannot read",
        source,
    })?;
    parse(&text, path)
}

fn parse(text: &str, path: &Path) -> Result<Truth> {
    let file: TruthFile = serde_json::from_str(text).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        line: e.line(),
        message: format!("not a truth file: {e}"),
    })?;
    match (file.boundaries, file.segments) {
        (Some(boundaries), _) => Ok(Truth::from_boundaries(boundaries)),
        (None, Some(segments)) => {
            let mut sorted = segments;
            sorted.sort_by_key(|s| s.start);
            let labels = sorted
                .iter()
                .map(|s| s.label.clone().unwrap_or_default())
                .collect();
            let mut truth = Truth::from_boundaries(sorted.iter().map(|s| s.start).collect());
            if truth.boundaries.len() == sorted.len() {
                truth.labels = Some(labels);
            }
            Ok(truth)
        }
        (None, None) => Err(Error::Parse {
            path: path.to_path_buf(),
            line: 1,
            message: "a truth file needs \"boundaries\" or \"segments\"".to_owned(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_forms_are_read() {
        let truth = read(&b"{\"boundaries\": [30, 0, 12, 30]}"[..]).unwrap();
        assert_eq!(truth.boundaries, vec![0, 12, 30]);
        let text = br#"{"segments": [{"start": 10, "end": 19, "label": "b"}, {"start": 0, "end": 9, "label": "a"}]}"#;
        let truth = read(&text[..]).unwrap();
        assert_eq!(truth.boundaries, vec![0, 10]);
        assert_eq!(truth.labels, Some(vec!["a".to_owned(), "b".to_owned()]));
    }

    #[test]
    fn a_file_without_either_key_is_an_error() {
        assert!(matches!(read(&b"{}"[..]), Err(Error::Parse { .. })));
        assert!(matches!(read(&b"[1, 2"[..]), Err(Error::Parse { .. })));
    }
}
