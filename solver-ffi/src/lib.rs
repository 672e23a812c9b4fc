//! Safe Rust API over SUNDIALS IDA. The only crate of the workspace with `unsafe`.

/// Version of the SUNDIALS headers this crate was built against.
pub fn sundials_version() -> &'static str {
    std::str::from_utf8(sundials_sys::SUNDIALS_VERSION)
        .unwrap_or("unknown")
        .trim_end_matches('\0')
}
