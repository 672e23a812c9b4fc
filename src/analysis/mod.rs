//! Observers of computed shapes: the travelling-wave-component analysis ([`twc`]).
pub mod twc;
