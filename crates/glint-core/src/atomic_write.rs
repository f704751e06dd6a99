//! Writing a file so that a failure never leaves a truncated one where a
//! good one was: the content goes to a temporary file next to the target,
//! which is renamed into place (atomic on one file system). Images, scene
//! files and the inspector's screenshots are all written this way.

use std::path::{Path, PathBuf};

/// A write that failed, with the path it was for.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct WriteError {
    pub path: PathBuf,
    pub message: String,
}

/// `NAME.tmp` beside `path`.
fn temp_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Writes a file by letting `write` fill a temporary file next to `path`
/// and renaming it into place: a failed or interrupted write leaves what was
/// at `path` untouched (the temporary file is removed on failure).
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), String>,
) -> Result<(), WriteError> {
    let tmp = temp_path(path);
    let werr = |message: String| WriteError {
        path: path.to_path_buf(),
        message,
    };
    if let Err(e) = write(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(werr(e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        werr(format!("cannot move the finished file into place: {e}"))
    })
}
