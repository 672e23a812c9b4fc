//! Close-on-exec for file descriptors that a C library opened.
//!
//! Rust's standard library opens every file with `O_CLOEXEC`; C libraries often do not. HDF5
//! opens its files with a plain `open(2)` and then takes an advisory `flock(2)` on the
//! descriptor (exclusive for writing, shared for reading). A descriptor without `FD_CLOEXEC` is
//! inherited by every child process started while it is open (`std::process::Command`, from
//! any thread) and stays open in the child for the child's whole life. The lock belongs to the
//! open file description, which the child now shares, so it outlives the parent's own close:
//! the parent's next open of the same file fails with `EAGAIN` ("unable to lock file") until
//! the child exits. [`set_close_on_exec`] sets `FD_CLOEXEC` so that `execve` in the child
//! closes its copy.
use std::io;
use std::os::fd::RawFd;

/// Sets `FD_CLOEXEC` on `fd`, keeping its other descriptor flags. An `fd` that is not open is
/// an error (`EBADF`), never undefined behaviour.
pub fn set_close_on_exec(fd: RawFd) -> io::Result<()> {
    // SAFETY: fcntl(F_GETFD) takes no pointer argument and only reads the kernel's descriptor
    // table; on a descriptor that is not open it returns -1 with errno EBADF.
    let flags = unsafe { libc::fcntl(fd, libc::F_GETFD) };
    if flags < 0 {
        return Err(io::Error::last_os_error());
    }
    if flags & libc::FD_CLOEXEC != 0 {
        return Ok(());
    }
    // SAFETY: as above; F_SETFD takes an integer argument, no memory is passed to the kernel.
    let done = unsafe { libc::fcntl(fd, libc::F_SETFD, flags | libc::FD_CLOEXEC) };
    if done < 0 {
        return Err(io::Error::last_os_error());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::fd::AsRawFd;

    fn close_on_exec(fd: RawFd) -> bool {
        // SAFETY: as in `set_close_on_exec`, F_GETFD only reads the descriptor table.
        let flags = unsafe { libc::fcntl(fd, libc::F_GETFD) };
        assert!(flags >= 0, "fcntl(F_GETFD) failed");
        flags & libc::FD_CLOEXEC != 0
    }

    #[test]
    fn sets_the_flag_on_an_inheritable_descriptor() {
        let file = std::fs::File::open("/dev/null").unwrap();
        let fd = file.as_raw_fd();
        // A duplicate made with F_DUPFD (not F_DUPFD_CLOEXEC) is inheritable, as HDF5's are.
        // SAFETY: F_DUPFD on an open descriptor returns a new descriptor or -1.
        let dup = unsafe { libc::fcntl(fd, libc::F_DUPFD, 0) };
        assert!(dup >= 0);
        assert!(
            !close_on_exec(dup),
            "F_DUPFD gives an inheritable descriptor"
        );
        set_close_on_exec(dup).unwrap();
        assert!(close_on_exec(dup));
        // Idempotent.
        set_close_on_exec(dup).unwrap();
        assert!(close_on_exec(dup));
        // SAFETY: `dup` is ours, opened above, and closed once.
        unsafe { libc::close(dup) };
    }

    #[test]
    fn a_closed_descriptor_is_an_error() {
        let err = set_close_on_exec(-1).unwrap_err();
        assert_eq!(err.raw_os_error(), Some(libc::EBADF));
    }
}
