//! Graceful interrupts: after [`install`], SIGINT and SIGTERM set a flag instead of killing the
//! process, so a long loop (time stepping, a sweep) can poll [`requested`], stop with an
//! `Interrupted { t }` error and let its `ResultWriter` drop, which leaves a readable
//! `"<final>.partial"` marked `complete = false`. A second SIGINT/SIGTERM while the flag is set
//! terminates the process at once (exit status 130), for a loop that never polls.
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// The signals [`install`] handles.
pub const SIGNALS: [i32; 2] = [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM];

/// Error of registering the signal handlers.
#[derive(thiserror::Error, Debug)]
#[error("cannot install the SIGINT/SIGTERM handlers")]
pub struct InstallError(#[source] std::io::Error);

/// Installs the SIGINT/SIGTERM handlers (idempotent: later calls do nothing). On the unlikely
/// failure to register them, prints a warning on stderr; signals then keep their default action.
pub fn install() {
    if let Err(e) = try_install() {
        eprintln!("warning: {e}: {}", e.0);
    }
}

/// [`install`], reporting a registration failure.
pub fn try_install() -> Result<(), InstallError> {
    let mut result = Ok(());
    FLAG.get_or_init(|| {
        let flag = Arc::new(AtomicBool::new(false));
        for signal in SIGNALS {
            // Registered first, so it sees the flag as it was before this signal: the second
            // signal exits, the first only sets the flag.
            let second =
                signal_hook::flag::register_conditional_shutdown(signal, 130, flag.clone());
            let first = signal_hook::flag::register(signal, flag.clone());
            if let Err(e) = second.and(first) {
                result = Err(InstallError(e));
            }
        }
        flag
    });
    result
}

/// True once SIGINT or SIGTERM arrived after [`install`] (false when not installed).
pub fn requested() -> bool {
    FLAG.get().is_some_and(|f| f.load(Ordering::SeqCst))
}

/// Clears a pending request (for an interactive tool that handled it and goes on).
pub fn clear() {
    if let Some(f) = FLAG.get() {
        f.store(false, Ordering::SeqCst);
    }
}
