//! The library's messages in the Python package's terms.
//!
//! The library's errors and notices name the command line's options where they say what to
//! change (`use --compute banded`, `--descriptor strain keeps strain`), since the command
//! line is where most of them are read. A Python user has keyword arguments instead, so each
//! phrase that names an option is rewritten here, whole, into the keyword that does the
//! same (`compute="banded"`). Only whole phrases are replaced, so a path that happens to hold
//! `--fps` is left as it is. `python/tests` checks that the messages a Python user meets
//! carry no option of the command line (tests of this crate's own would not run: it builds
//! as an extension module, and its tests are Python's).

use pyo3::prelude::*;

/// Each phrase of the library's messages that names a command-line option, and what it says
/// in Python. Longer phrases first: a phrase is never a part of an earlier one's rewrite.
const PHRASES: [(&str, &str); 15] = [
    (
        "--theta1 auto, --heatmap, --matrices and --report need the dense matrices",
        "theta1=\"auto\" and matrices=True need the dense matrices",
    ),
    ("use --compute banded", "use compute=\"banded\""),
    ("a lower --fps for a glTF", "a lower fps for a glTF"),
    ("a larger --memory-budget", "a larger memory_budget"),
    (
        "--descriptor rotation or strain+rotation",
        "descriptor=\"rotation\" or \"strain+rotation\"",
    ),
    (
        "--descriptor strain keeps strain",
        "descriptor=\"strain\" keeps strain",
    ),
    (
        "segment several sequences with `deformseg segment-many INPUT... --output FILE.jsonl`",
        "segment several sequences with deformseg.segment_many",
    ),
    (
        "pass --gltf-buffers-anywhere if you trust the file",
        "pass gltf_buffers_anywhere=True if you trust the file",
    ),
    (
        "with its rest mesh as OBJ for --topology",
        "with its rest mesh as OBJ for topology=",
    ),
    (
        "choose one with --dataset NAME",
        "choose one with dataset=\"NAME\"",
    ),
    (
        "--dataset NAME reads another",
        "dataset=\"NAME\" reads another",
    ),
    (
        "--object NAME reads a mesh hidden or not",
        "objects=[\"NAME\"] reads a mesh hidden or not",
    ),
    (
        "name the others with --object NAME",
        "name the others in objects=[...]",
    ),
    ("as --object NAME names them", "as objects= names them"),
    ("(given as --object NAME)", "(given in objects=)"),
];

/// `message` with each phrase that names a command-line option in the Python package's
/// keywords: `"use --compute banded (…)"` becomes `"use compute=\"banded\" (…)"`.
#[pyfunction]
pub fn in_python_terms(message: &str) -> String {
    PHRASES
        .iter()
        .fold(message.to_owned(), |text, (cli, python)| {
            text.replace(cli, python)
        })
}
