//! Safe Rust API over SUNDIALS IDA. The only crate of the workspace with `unsafe`.

mod callback;
mod error;
mod handle;
mod ida;
mod jacobian;
mod problem;

pub use error::{return_code_info, CallbackError, IdaError};
pub use ida::{
    IcMode, Ida, IdaOptions, IdaStats, LinearSolverKind, OutcomeKind, SolveOutcome, Tolerance,
};
pub use jacobian::{DenseJacobian, JacobianMut};
pub use problem::DaeProblem;

/// Version of the SUNDIALS headers this crate was built against.
pub fn sundials_version() -> &'static str {
    std::str::from_utf8(sundials_sys::SUNDIALS_VERSION)
        .unwrap_or("unknown")
        .trim_end_matches('\0')
}
