//! Writing output files and folders atomically, and never over an input.

use std::fs::File;
use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result, bail};

/// Writes `bytes` to `path` through a temporary file in the same folder, renamed into place,
/// so a reader never sees a half-written file. Refuses a path that is one of `inputs`.
pub fn write_atomically(path: &Path, bytes: &[u8], inputs: &[&Path]) -> Result<()> {
    write_file_atomically(path, inputs, |file| {
        file.write_all(bytes)
            .with_context(|| format!("{}: cannot write", path.display()))
    })
}

/// Like [`write_atomically`], with the contents streamed by `fill` into the temporary file.
pub fn write_file_atomically(
    path: &Path,
    inputs: &[&Path],
    fill: impl FnOnce(&mut File) -> Result<()>,
) -> Result<()> {
    refuse_inputs(path, inputs)?;
    let mut file = tempfile::NamedTempFile::new_in(parent(path))
        .with_context(|| format!("{}: cannot create a temporary file", parent(path).display()))?;
    fill(file.as_file_mut())?;
    make_ordinary(file.path(), 0o644)?;
    file.persist(path)
        .with_context(|| format!("{}: cannot write", path.display()))?;
    Ok(())
}

/// Fills a new folder at `path` through a temporary folder beside it, renamed into place. An
/// existing folder at `path` must be empty (it is replaced); anything else there is refused.
pub fn write_folder_atomically(
    path: &Path,
    inputs: &[&Path],
    fill: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    refuse_inputs(path, inputs)?;
    if path.exists() {
        let empty = path.is_dir()
            && std::fs::read_dir(path)
                .with_context(|| format!("{}: cannot list", path.display()))?
                .next()
                .is_none();
        if !empty {
            bail!(
                "{}: exists and is not an empty folder; remove it or choose another output",
                path.display()
            );
        }
    }
    let folder = tempfile::Builder::new()
        .prefix(".deformseg-")
        .tempdir_in(parent(path))
        .with_context(|| {
            format!(
                "{}: cannot create a temporary folder",
                parent(path).display()
            )
        })?;
    fill(folder.path())?;
    make_ordinary(folder.path(), 0o755)?;
    if path.exists() {
        std::fs::remove_dir(path).with_context(|| format!("{}: cannot replace", path.display()))?;
    }
    let kept = folder.keep();
    std::fs::rename(&kept, path).with_context(|| format!("{}: cannot write", path.display()))?;
    Ok(())
}

fn refuse_inputs(path: &Path, inputs: &[&Path]) -> Result<()> {
    if let Ok(target) = path.canonicalize() {
        for input in inputs {
            let canonical = input.canonicalize();
            // An output folder holding an input would be replaced with it.
            if canonical.is_ok_and(|i| i == target || i.starts_with(&target)) {
                bail!("{}: refusing to overwrite an input", path.display());
            }
        }
    }
    Ok(())
}

fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Temporary files and folders are private (0600, 0700); an output is an ordinary one.
fn make_ordinary(path: &Path, mode: u32) -> Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode))
            .with_context(|| format!("{}: cannot set permissions", path.display()))?;
    }
    let _ = (path, mode);
    Ok(())
}
