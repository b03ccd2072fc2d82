//! Writing output files and folders atomically, and never over an input.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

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
///
/// Atomic replacement is for regular files only: a symlink is followed and its target
/// replaced (the link stays a link); a device, FIFO or other special file (`/dev/null`,
/// `/dev/stdout`, a named pipe) is written directly, as a shell's `>` would; a folder is
/// refused. A file is never swapped for a different kind of file.
pub fn write_file_atomically(
    path: &Path,
    inputs: &[&Path],
    fill: impl FnOnce(&mut File) -> Result<()>,
) -> Result<()> {
    if is_standard_output(path) {
        let mut file = standard_output()?;
        fill(&mut file)?;
        return file.flush().context("standard output: cannot write");
    }
    refuse_inputs(path, inputs)?;
    let (target, mode) = match destination(path)? {
        Destination::Special(target) => {
            let mut file = std::fs::OpenOptions::new()
                .write(true)
                .open(&target)
                .with_context(|| format!("{}: cannot open for writing", path.display()))?;
            fill(&mut file)?;
            return file
                .flush()
                .with_context(|| format!("{}: cannot write", path.display()));
        }
        Destination::Regular { target, mode } => (target, mode),
    };
    let mut file = tempfile::NamedTempFile::new_in(parent(&target)).with_context(|| {
        format!(
            "{}: cannot create a temporary file",
            parent(&target).display()
        )
    })?;
    fill(file.as_file_mut())?;
    make_ordinary(file.path(), mode)?;
    file.persist(&target)
        .with_context(|| format!("{}: cannot write", path.display()))?;
    Ok(())
}

/// Whether an output path is `-`, standard output (the commands that take it say so; the
/// others refuse it with [`refuse_standard_output`] rather than write a file named `-`).
pub fn is_standard_output(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// Refuses `-` for an output that cannot go to standard output (`why`), a usage error: it
/// would otherwise be written as a file named `-`.
pub fn refuse_standard_output(option: &str, path: &Path, why: &str) -> Result<()> {
    if is_standard_output(path) {
        return Err(crate::usage::usage(format!(
            "{option} -: {why}; name a file"
        )));
    }
    Ok(())
}

/// Standard output as a file of its own (a duplicate of its descriptor), so that an output
/// is streamed to it as to any file.
fn standard_output() -> Result<File> {
    #[cfg(unix)]
    {
        use std::os::fd::AsFd;
        let owned = std::io::stdout()
            .as_fd()
            .try_clone_to_owned()
            .context("standard output: cannot open for writing")?;
        Ok(File::from(owned))
    }
    #[cfg(windows)]
    {
        use std::os::windows::io::AsHandle;
        let owned = std::io::stdout()
            .as_handle()
            .try_clone_to_owned()
            .context("standard output: cannot open for writing")?;
        Ok(File::from(owned))
    }
}

/// Where an output goes, by the kind of file that is there.
enum Destination {
    /// A regular file or nothing yet: replaced atomically, with these permissions.
    Regular { target: PathBuf, mode: u32 },
    /// A device, FIFO or socket: written in place.
    Special(PathBuf),
}

/// Follows symlinks (up to 40, as the kernel does) to the file an output really names, and
/// says how to write it.
fn destination(path: &Path) -> Result<Destination> {
    let mut target = path.to_path_buf();
    for _ in 0..40 {
        let metadata = match std::fs::symlink_metadata(&target) {
            Ok(metadata) => metadata,
            Err(error) if error.kind() == std::io::ErrorKind::NotFound => {
                let folder = parent(&target);
                if !folder.is_dir() {
                    bail!(
                        "{}: the folder {} does not exist; create it first",
                        path.display(),
                        folder.display()
                    );
                }
                return Ok(Destination::Regular {
                    target,
                    mode: 0o644,
                });
            }
            Err(error) => {
                return Err(error).with_context(|| format!("{}: cannot inspect", path.display()));
            }
        };
        let kind = metadata.file_type();
        if kind.is_symlink() {
            let link = std::fs::read_link(&target)
                .with_context(|| format!("{}: cannot read the link", target.display()))?;
            target = parent(&target).join(link);
        } else if kind.is_dir() {
            bail!("{}: is a folder; give a file name", path.display());
        } else if kind.is_file() {
            return Ok(Destination::Regular {
                target,
                mode: permissions_of(&metadata),
            });
        } else {
            return Ok(Destination::Special(target));
        }
    }
    bail!("{}: too many levels of symbolic links", path.display())
}

fn permissions_of(metadata: &std::fs::Metadata) -> u32 {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        metadata.permissions().mode() & 0o7777
    }
    #[cfg(not(unix))]
    {
        let _ = metadata;
        0o644
    }
}

/// Checks, before any work is done, that an output file could be written: not an input, not
/// a folder, in a folder that exists. The write itself checks again.
pub fn check_output(path: &Path, inputs: &[&Path]) -> Result<()> {
    if is_standard_output(path) {
        return Ok(());
    }
    refuse_inputs(path, inputs)?;
    destination(path).map(|_| ())
}

/// Fills a new folder at `path` through a temporary folder beside it, renamed into place. An
/// existing folder at `path` must be empty (it is replaced); anything else there is refused.
pub fn write_folder_atomically(
    path: &Path,
    inputs: &[&Path],
    fill: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    refuse_standard_output(
        "the output",
        path,
        "a folder of frames cannot go to standard output",
    )?;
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
