//! Files that are either untouched or complete: each is written beside its target under the
//! temporary name `.NAME.tmp-PID` and renamed into place, so a reader, a crash or a full disk
//! never sees half a file under the target's name. Images, plots, tables and checkpoints are
//! all written this way ([`crate::checkpoint`] also syncs the folder, for durability).

use crate::error::Error;
use std::path::{Path, PathBuf};

/// The temporary name `path` is written under before the rename: `.NAME.tmp-PID` in the same
/// folder.
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Runs `write` on the temporary path of `path`, then renames the result into place. On any
/// failure the temporary file is removed, `path` is left as it was, and the error names
/// `path`.
pub fn write_through_temp<T>(path: &Path, write: impl FnOnce(&Path) -> Result<T, String>) -> Result<T, Error> {
    let tmp = temp_path(path);
    let io_err = |reason: String| Error::Io { path: path.display().to_string(), reason };
    let value = write(&tmp).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io_err(e)
    })?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io_err(e.to_string())
    })?;
    Ok(value)
}

/// Writes `bytes` to `path` through its temporary file.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    write_through_temp(path, |tmp| std::fs::write(tmp, bytes).map_err(|e| e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write_bytes(&p, b"old").unwrap();
        let e = write_through_temp(&p, |tmp| {
            std::fs::write(tmp, b"half").unwrap();
            Err::<(), _>("disk full".to_string())
        })
        .unwrap_err();
        assert!(e.to_string().contains("a.txt") && e.to_string().contains("disk full"), "{e}");
        assert_eq!(std::fs::read(&p).unwrap(), b"old");
        assert!(!temp_path(&p).exists());
        write_bytes(&p, b"new").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"new");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "only the file itself");
    }
}
