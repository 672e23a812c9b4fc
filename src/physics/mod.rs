//! physics (to be filled).
pub mod fluid;
