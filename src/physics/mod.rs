//! Physics terms.
pub mod fluid;
