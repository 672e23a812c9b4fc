//! `magsheet info`: version and linked libraries.
use super::CliResult;

pub fn run() -> CliResult {
    println!(
        "magsheet {} (SUNDIALS {})",
        env!("CARGO_PKG_VERSION"),
        solver_ffi::sundials_version()
    );
    Ok(())
}
