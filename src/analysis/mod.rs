//! Observers of computed shapes: the frame records a run stores ([`record`]), the
//! travelling-wave-component analysis ([`twc`]), swimming observers ([`swim`]), regime numbers
//! ([`regime`]), a dynamics run's summary ([`summary`]), and the seed tool [`modulus`] (Young's modulus from a force-displacement
//! record, Eq. S5). Nothing here depends on the solvers: they produce what these modules read.
pub mod modulus;
pub mod record;
pub mod regime;
pub mod response;
pub mod summary;
pub mod swim;
pub mod twc;
