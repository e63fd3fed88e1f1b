//! Writing a file the user named without ever replacing an input: the target is resolved to
//! its canonical directory, compared with every file the command read by canonical path and
//! (device, inode), and written beside and renamed into place. A leaf module: `output` checks a
//! path before computing, `plot` (and any writer) writes through [`write_file`].

use super::error::CliError;
use model_core::__private::brake::{files_read, shown, FileId};
use std::path::{Path, PathBuf};

/// Whether two output paths name the same file (by their canonical directory and name).
pub fn same_target(a: &Path, b: &Path) -> bool {
    matches!((target_of(a, ""), target_of(b, "")), (Ok(x), Ok(y)) if x == y)
}

/// Where `path` is written: its canonical directory joined with its file name (the name itself
/// may be a symlink: the write replaces the link, [`write_file`]).
pub fn target_of(path: &Path, flag: &str) -> Result<PathBuf, CliError> {
    let plot = shown(path);
    let name = path
        .file_name()
        .ok_or_else(|| CliError::usage(format!("{flag} {plot}: not a file name")))?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let dir = parent.canonicalize().map_err(|e| {
        CliError::usage(format!(
            "{flag} {plot}: the directory {} cannot be used: {e}",
            shown(&parent)
        ))
    })?;
    if !dir.is_dir() {
        return Err(CliError::usage(format!(
            "{flag} {plot}: {} is not a directory",
            shown(&parent)
        )));
    }
    Ok(dir.join(name))
}

/// Refuses an output whose target is one of the command's inputs: one of `inputs` or any file
/// read so far ([`model_core::__private::brake::files_read`]: variant bases, .mtx files, scatter files,
/// shards), compared by canonical path and by (device, inode), so that neither a symlink nor a
/// hard link to an input passes.
pub fn refuse_inputs(
    path: &Path,
    flag: &str,
    target: &Path,
    inputs: &[&Path],
) -> Result<(), CliError> {
    // The target as it is now (through a symlink, the file it points at) and the path itself.
    let existing = FileId::of(target).ok();
    let is_target = |input: &FileId| {
        input.canonical == target || existing.as_ref().is_some_and(|t| t.same_file(input))
    };
    let named = inputs
        .iter()
        .filter_map(|p| FileId::of(p).ok().map(|id| (shown(p), id)));
    let read = files_read()
        .into_iter()
        .map(|id| (shown(&id.canonical), id));
    match named.chain(read).find(|(_, id)| is_target(id)) {
        Some((input, _)) => Err(CliError::usage(format!(
            "{flag} {}: that is the command's input {input}; refusing to write over it",
            shown(path)
        ))),
        None => Ok(()),
    }
}

/// Writes the file `path` (given with `flag`) by `write` into a temporary file beside it,
/// renamed into place once complete (a failed or interrupted write leaves any old file whole),
/// after checking again that it is none of the files the command read ([`refuse_inputs`]).
pub fn write_file(
    path: &Path,
    flag: &str,
    write: impl FnOnce(&Path) -> Result<(), CliError>,
) -> Result<(), CliError> {
    let target = target_of(path, flag)?;
    refuse_inputs(path, flag, &target, &[])?;
    let name = target.file_name().unwrap_or_default().to_string_lossy();
    // The extension stays last: the PNG encoder chooses the format by it.
    let ext = target.extension().unwrap_or_default().to_string_lossy();
    let tmp = target.with_file_name(format!(".{name}.{}.partial.{ext}", std::process::id()));
    let written = write(&tmp).and_then(|()| {
        std::fs::rename(&tmp, &target)
            .map_err(|e| CliError::failure(format!("writing {}: {e}", shown(path))))
    });
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}
