//! One `--force` rule for every file a command writes: an existing file is kept unless `--force`,
//! and the check runs before any work, so a refused command costs nothing. HDF5 results add the
//! writer lock and the `.partial` name ([`crate::io::hdf5::ResultWriter`]); the other outputs
//! (meshes, CSV tables, figures) are checked here.
use std::path::Path;

use super::output_error::OutputError;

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

/// Writes a small text file (a scene, a schema) under the rule of the other outputs: refused when
/// it exists unless `force`, written as `"<path>.partial"` under the writer lock and renamed, so
/// a failed write never leaves a half file under the final name.
pub fn write_text_file(path: &Path, text: &str, force: bool) -> Result<(), OutputError> {
    check_new_files([path], force)?;
    let _lock = super::output_lock::OutputLock::acquire(path)?;
    let mut partial = path.as_os_str().to_owned();
    partial.push(".partial");
    let partial = std::path::PathBuf::from(partial);
    let fs_err = |action: &str, source| OutputError::Fs {
        path: path.to_path_buf(),
        action: action.into(),
        source,
    };
    std::fs::write(&partial, text).map_err(|e| fs_err("writing the .partial file", e))?;
    std::fs::rename(&partial, path).map_err(|e| fs_err("renaming the .partial file", e))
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

    #[test]
    fn text_files_need_force_and_leave_no_partial() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("scene.toml");
        write_text_file(&p, "a", false).unwrap();
        assert!(matches!(
            write_text_file(&p, "b", false),
            Err(OutputError::Exists { .. })
        ));
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "a");
        write_text_file(&p, "b", true).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "b");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "no .partial or .lock left");
    }
}
