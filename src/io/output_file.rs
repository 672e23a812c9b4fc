//! One `--force` rule for every file a command writes: an existing file is kept unless `--force`,
//! and the check runs before any work, so a refused command costs nothing. HDF5 results add the
//! writer lock and the `.partial` name ([`crate::io::hdf5::ResultWriter`]); the other outputs
//! (meshes, CSV tables, figures) are checked here.
use std::path::Path;

use super::hdf5::OutputError;

/// Refuses, before any work, to overwrite an existing file among `paths` unless `force`; also
/// refuses a path whose directory does not exist.
pub fn check_new_files<'a>(
    paths: impl IntoIterator<Item = &'a Path>,
    force: bool,
) -> Result<(), OutputError> {
    for path in paths {
        if !force && path.exists() {
            return Err(OutputError::Exists {
                path: path.to_path_buf(),
            });
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            if !dir.is_dir() {
                return Err(OutputError::Fs {
                    path: path.to_path_buf(),
                    action: format!("output directory {} does not exist", dir.display()),
                    source: std::io::Error::from(std::io::ErrorKind::NotFound),
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn existing_files_need_force() {
        let dir = tempfile::tempdir().unwrap();
        let old = dir.path().join("old.png");
        std::fs::write(&old, b"x").unwrap();
        let new = dir.path().join("new.png");
        assert!(matches!(
            check_new_files([old.as_path(), new.as_path()], false),
            Err(OutputError::Exists { path }) if path == old
        ));
        assert!(check_new_files([old.as_path(), new.as_path()], true).is_ok());
        let nowhere = dir.path().join("missing").join("a.csv");
        assert!(check_new_files([nowhere.as_path()], true).is_err());
    }
}
