//! What the command's test files share: a skip that a person sees.

use std::path::Path;

/// Records that `test` did not run, and why: printed here (for `--nocapture`) and written
/// to `target/tmp/skipped-<test>.txt`, which `scripts/test` lists after the run, so that a
/// skipped test never reads as passed.
pub fn skipped(test: &str, why: &str) {
    println!("skipped: {why}");
    let file = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("skipped-{test}.txt"));
    let _ = std::fs::write(file, format!("{test}: {why}\n"));
}
