//! Fluid terms: forces of the surrounding Stokes flow on the sheet.
//!
//! Nonlocal models (this file lists the fluids helper's modules; the dynamics helper adds the
//! local resistive-force theory `rft` and the fluid-term interface of the DAE):
//! - [`stokeslet`]: the regularized Stokeslet kernel and its free-surface image,
//! - [`surface_grid`]: point grids on surfaces and the blob-size rule,
//! - [`mobility`]: dense mobility matrices and their factorization (faer),
//! - [`stokeslet_sheet`]: the sheet as a surface of regularized Stokeslets driven by the
//!   centreline motion, giving a line force,
//! - [`sbt`]: slender-body theory for the centreline,
//! - [`line_force`]: the common output (line force per length along the centreline).
pub mod line_force;
pub mod mobility;
pub mod sbt;
pub mod stokeslet;
pub mod stokeslet_sheet;
pub mod surface_grid;
