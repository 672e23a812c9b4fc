//! Observers of computed shapes: the travelling-wave-component analysis ([`twc`]), swimming
//! observers ([`swim`]) and regime numbers ([`regime`]).
pub mod regime;
pub mod swim;
pub mod twc;
