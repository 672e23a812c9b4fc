//! Keeping HDF5's file descriptors out of child processes.
//!
//! HDF5 opens a file with a plain `open(2)` (no `O_CLOEXEC`) and locks it with `flock(2)`. A
//! child process started while the file is open (by any thread of the process: a test harness
//! running the `magsheet` binary, a Python user's `subprocess`) inherits the descriptor and,
//! with it, the lock, for the child's whole life; the next open of that file in this process
//! then fails with "unable to lock file, errno = 11". [`keep_out_of_child_processes`] finds the
//! descriptors that point at a file just opened (`/proc/self/fd`) and sets close-on-exec on
//! them ([`solver_ffi::set_close_on_exec`]), so a child's `execve` closes its copy.
//!
//! That is best effort: where `/proc` is missing the file is left as HDF5 opened it, and a
//! child started in the instant between HDF5's `open` and this call still inherits it (seen in
//! CI, where tests start children from several threads). So [`file_builder`] also switches
//! HDF5's own `flock` off for every result file: an inherited descriptor then holds no lock.
//! Writers are kept apart by magsheet's own lock (`crate::io::output_lock`, opened by the
//! standard library with close-on-exec), and readers of a file being written see a
//! `complete = false` file flushed between frames, as a restart reads it.
use std::path::Path;

/// The builder every result file is created or opened with: HDF5's file locking off (see the
/// module doc).
pub(super) fn file_builder() -> ::hdf5::FileBuilder {
    let mut builder = ::hdf5::File::with_options();
    builder.fapl().file_locking(false);
    builder
}

/// Sets close-on-exec on every descriptor of this process open on `path`.
pub(super) fn keep_out_of_child_processes(path: &Path) {
    let Ok(target) = path.canonicalize() else {
        return;
    };
    let Ok(entries) = std::fs::read_dir("/proc/self/fd") else {
        return;
    };
    for entry in entries.flatten() {
        let Some(fd) = entry.file_name().to_str().and_then(|n| n.parse().ok()) else {
            continue;
        };
        if std::fs::read_link(entry.path()).is_ok_and(|p| p == target) {
            // A descriptor closed since the listing is EBADF: nothing left to keep out.
            let _ = solver_ffi::set_close_on_exec(fd);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The descriptor flags of `/proc/self/fdinfo/N` ("flags:" in octal) for the descriptors
    /// open on `path`; `O_CLOEXEC` is 0o2000000 on Linux.
    fn open_flags(path: &Path) -> Vec<u32> {
        let target = path.canonicalize().unwrap();
        let mut flags = Vec::new();
        for entry in std::fs::read_dir("/proc/self/fd").unwrap().flatten() {
            if std::fs::read_link(entry.path()).is_ok_and(|p| p == target) {
                let name = entry.file_name().into_string().unwrap();
                let info = std::fs::read_to_string(format!("/proc/self/fdinfo/{name}"));
                let Ok(info) = info else { continue };
                let line = info.lines().find(|l| l.starts_with("flags:")).unwrap();
                flags.push(u32::from_str_radix(line[6..].trim(), 8).unwrap());
            }
        }
        flags
    }

    const O_CLOEXEC: u32 = 0o2000000;

    #[test]
    fn hdf5_descriptors_become_close_on_exec() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f.h5");
        let file = ::hdf5::File::create(&path).unwrap();
        let before = open_flags(&path);
        assert!(!before.is_empty(), "HDF5 holds a descriptor on the file");
        assert!(
            before.iter().any(|f| f & O_CLOEXEC == 0),
            "HDF5 opens without O_CLOEXEC (else this test checks nothing): {before:?}"
        );
        keep_out_of_child_processes(&path);
        let after = open_flags(&path);
        assert!(
            after.iter().all(|f| f & O_CLOEXEC != 0),
            "flags after: {after:?}"
        );
        drop(file);
    }
}
