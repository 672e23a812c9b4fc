//! Observers of computed shapes: the frame records a run stores ([`record`]), the
//! travelling-wave-component analysis ([`twc`]), swimming observers ([`swim`]), regime numbers
//! ([`regime`]), the thrust budget ([`thrust_budget`]), a turning sheet's period-mean rotation rate ([`rotation`]), the fluid model's 2-D limit on prescribed kinematics ([`towed_sheet`]), a dynamics run's summary ([`summary`]), the flow around a Stokeslet swimmer
//! ([`flow_field`], from the stored frames and the fluid law of [`crate::physics::fluid`]), the
//! records of the path-following and frequency-response studies ([`track`], [`response`]), and
//! the seed tool [`modulus`] (Young's modulus from a force-displacement record, Eq. S5). Nothing
//! here depends on the solvers: they produce what these modules read.
pub mod flow_field;
pub mod modulus;
pub mod record;
pub mod regime;
pub mod response;
pub mod rotation;
pub mod summary;
pub mod swim;
pub mod thrust_budget;
pub mod towed_sheet;
pub mod track;
pub mod twc;
