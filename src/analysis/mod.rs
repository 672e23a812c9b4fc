//! Observers of computed shapes: the travelling-wave-component analysis ([`twc`]), swimming
//! observers ([`swim`]), regime numbers ([`regime`]), and the seed tool [`modulus`] (Young's
//! modulus from a force-displacement record, Eq. S5).
pub mod modulus;
pub mod regime;
pub mod response;
pub mod swim;
pub mod twc;
