//! What the library's test files share: a skip that a person sees, and the shared data.
#![allow(dead_code)] // each test file uses only part of it

use std::path::{Path, PathBuf};

/// Records that `test` did not run, and why: printed here (for `--nocapture`) and written
/// to `target/tmp/skipped-<test>.txt`, which `scripts/test` lists after the run, so that a
/// skipped test never reads as passed.
pub fn skipped(test: &str, why: &str) {
    println!("skipped: {why}");
    let file = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("skipped-{test}.txt"));
    let _ = std::fs::write(file, format!("{test}: {why}\n"));
}

/// `../shared/data/<relative>` beside the clone, or `None` (recorded as a skip of `test`)
/// when a fresh clone has no `../shared`.
pub fn shared(test: &str, relative: &str) -> Option<PathBuf> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data")
        .join(relative);
    if path.exists() {
        return Some(path);
    }
    skipped(
        test,
        &format!(
            "{} is absent (a fresh clone has no ../shared)",
            path.display()
        ),
    );
    None
}
