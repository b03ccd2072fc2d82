//! Ground-truth files: the true boundaries of a sequence.
//!
//! Two JSON forms are read: `{"boundaries": [0, 30, ...]}` (0-based first frames) and
//! `{"segments": [{"start": 0, "end": 29, "label": "walk"}, ...]}` (0-based, `end`
//! inclusive, `label` optional), which is also what `deformseg demo --out` writes (it has
//! both keys; `boundaries` wins). So are the forms a person or a script writes by hand
//! (since session 35): a bare JSON array of boundaries, `[0, 30, ...]`, and plain text, the
//! boundaries separated by white space or commas, lines from `#` on ignored (what
//! `np.savetxt` writes, one per line). A list of boundaries is sorted, deduplicated, and always
//! includes 0; segments must be in time order, each starting where the last ended, or the
//! file is refused. [`Truth::check_frames`] refuses boundaries past a sequence's last frame.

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
    /// Refuses truth that does not fit a sequence of `frames` frames: a boundary at or past
    /// the end. `path` names the truth file in the error.
    pub fn check_frames(&self, frames: usize, path: &Path) -> Result<()> {
        match self.boundaries.iter().find(|&&b| b >= frames) {
            Some(&past) => Err(Error::InvalidTruth {
                path: path.to_path_buf(),
                message: format!(
                    "boundary {past} is past the last frame of the sequence ({} frames, 0-based)",
                    frames
                ),
            }),
            None => Ok(()),
        }
    }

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

/// The `truth.json` that `deformseg demo --out DIR` writes beside its frames, for the
/// sequence of `inputs` (a folder, a sequence file, or frame files): in the folder, or in the
/// folder of the first file; `None` when there is none. `evaluate` and `fit-theta` read it
/// when no truth is named.
///
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// assert_eq!(deformseg::evaluation::truth::beside(&[dir.path().to_path_buf()]), None);
/// std::fs::write(dir.path().join("truth.json"), "[0, 30]").unwrap();
/// let frame = dir.path().join("f1.obj");
/// assert_eq!(deformseg::evaluation::truth::beside(&[frame]), Some(dir.path().join("truth.json")));
/// ```
pub fn beside(inputs: &[std::path::PathBuf]) -> Option<std::path::PathBuf> {
    let first = inputs.first()?;
    let folder = if first.is_dir() {
        first.as_path()
    } else {
        first
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
    };
    Some(folder.join("truth.json")).filter(|path| path.is_file())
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
    let start = text.trim_start();
    if start.starts_with('[') {
        let boundaries: Vec<usize> = serde_json::from_str(text).map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            line: e.line(),
            message: format!("not a list of boundaries (frame numbers from 0): {e}"),
        })?;
        return Ok(Truth::from_boundaries(boundaries));
    }
    if !start.starts_with('{') {
        return plain_text(text, path);
    }
    let file: TruthFile = serde_json::from_str(text).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        line: e.line(),
        message: format!("not a truth file: {e}"),
    })?;
    match (file.boundaries, file.segments) {
        (Some(boundaries), _) => Ok(Truth::from_boundaries(boundaries)),
        (None, Some(segments)) => {
            check_segments(&segments, path)?;
            let sorted = segments;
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

/// Boundaries written as plain text: frame numbers separated by white space or commas,
/// anything from `#` to the end of a line a comment.
fn plain_text(text: &str, path: &Path) -> Result<Truth> {
    let mut boundaries = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let content = line.split('#').next().unwrap_or_default();
        for word in content.split(|c: char| c.is_whitespace() || c == ',') {
            if word.is_empty() {
                continue;
            }
            let frame = word.parse().map_err(|_| Error::Parse {
                path: path.to_path_buf(),
                line: index + 1,
                message: format!(
                    "not a truth file: {} is not a frame number (a truth file is JSON, \
                     {{\"boundaries\": [...]}} or {{\"segments\": [...]}} or [...], or plain \
                     text of frame numbers from 0)",
                    crate::io::excerpt::quoted(word.as_bytes())
                ),
            })?;
            boundaries.push(frame);
        }
    }
    if boundaries.is_empty() {
        return Err(Error::Parse {
            path: path.to_path_buf(),
            line: 1,
            message: "not a truth file: it holds no boundaries".to_owned(),
        });
    }
    Ok(Truth::from_boundaries(boundaries))
}

/// Segments in time order, each starting just after the last one's end (when it has one).
fn check_segments(segments: &[TruthSegment], path: &Path) -> Result<()> {
    let refuse = |message: String| {
        Err(Error::InvalidTruth {
            path: path.to_path_buf(),
            message,
        })
    };
    for (k, pair) in segments.windows(2).enumerate() {
        let (first, next) = (&pair[0], &pair[1]);
        if next.start <= first.start {
            return refuse(format!(
                "segments are not in time order: segment {} starts at frame {} after segment {k} at {}",
                k + 1,
                next.start,
                first.start
            ));
        }
        if let Some(end) = first.end {
            if end + 1 != next.start || end < first.start {
                return refuse(format!(
                    "segment {k} ends at frame {end} but segment {} starts at {}: segments must \
                     meet, with no gap or overlap",
                    k + 1,
                    next.start
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_forms_are_read() {
        let truth = read(&b"{\"boundaries\": [30, 0, 12, 30]}"[..]).unwrap();
        assert_eq!(truth.boundaries, vec![0, 12, 30]);
        let text = br#"{"segments": [{"start": 0, "end": 9, "label": "a"}, {"start": 10, "end": 19, "label": "b"}]}"#;
        let truth = read(&text[..]).unwrap();
        assert_eq!(truth.boundaries, vec![0, 10]);
        assert_eq!(truth.labels, Some(vec!["a".to_owned(), "b".to_owned()]));
    }

    /// Regression: a bare JSON array of boundaries and a plain-text list (what `np.savetxt`
    /// writes) were refused as "not a truth file: invalid type: integer `0`".
    #[test]
    fn a_bare_array_and_plain_text_are_read_as_boundaries() {
        let truth = read(&b" [30, 0, 12]\n"[..]).unwrap();
        assert_eq!(truth.boundaries, vec![0, 12, 30]);
        let text = b"# boundaries\n0\n12 # the leg\n30, 45\n\n";
        assert_eq!(read(&text[..]).unwrap().boundaries, vec![0, 12, 30, 45]);
        let error = read(&b"0\n12\nwalk\n"[..]).unwrap_err().to_string();
        assert!(
            error.starts_with("<reader>:3: not a truth file: \"walk\""),
            "{error}"
        );
        let error = read(&b"# nothing\n"[..]).unwrap_err().to_string();
        assert!(error.contains("holds no boundaries"), "{error}");
        let error = read(&b"[0, -3]"[..]).unwrap_err().to_string();
        assert!(error.contains("not a list of boundaries"), "{error}");
    }

    /// Regression: unsorted segments and boundaries past the last frame were accepted.
    #[test]
    fn unsorted_or_gapped_segments_and_boundaries_past_the_end_are_refused() {
        let unsorted = br#"{"segments": [{"start": 10, "end": 19}, {"start": 0, "end": 9}]}"#;
        let error = read(&unsorted[..]).unwrap_err().to_string();
        assert!(error.contains("not in time order"), "{error}");
        let gapped = br#"{"segments": [{"start": 0, "end": 8}, {"start": 10, "end": 19}]}"#;
        let error = read(&gapped[..]).unwrap_err().to_string();
        assert!(error.contains("no gap or overlap"), "{error}");
        let truth = read(&b"{\"boundaries\": [0, 40]}"[..]).unwrap();
        assert!(truth.check_frames(41, Path::new("t.json")).is_ok());
        let error = truth
            .check_frames(40, Path::new("t.json"))
            .unwrap_err()
            .to_string();
        assert!(
            error.contains("t.json") && error.contains("boundary 40"),
            "{error}"
        );
    }

    #[test]
    fn a_file_without_either_key_is_an_error() {
        assert!(matches!(read(&b"{}"[..]), Err(Error::Parse { .. })));
        assert!(matches!(read(&b"[1, 2"[..]), Err(Error::Parse { .. })));
    }
}
