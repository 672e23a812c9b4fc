//! Fluid models: the force the surrounding liquid exerts on the moving sheet (Stokes flow).
//!
//! One model per scene:
//! - [`rft`]: resistive-force theory, local drag f = -(xi_t t t^T + xi_n n n^T) v;
//! - [`sbt`]: slender-body theory for the centreline (nonlocal);
//! - [`stokeslet`]: the regularized Stokeslet kernel and its free-surface image;
//! - [`surface_grid`]: point grids on surfaces and the blob-size rule;
//! - [`mobility`]: dense mobility matrices and their factorization (faer);
//! - [`stokeslet_sheet`]: the sheet as a surface of regularized Stokeslets driven by the
//!   centreline motion, giving a line force;
//! - [`line_force`]: the common output (line force per length along the centreline);
//! - [`unsteady`]: the water's inertia: Sader's oscillating-blade impedance and its memory kernel;
//! - [`reactive`]: Lighthill's reactive load of the added mass the sheet carries (local part and
//!   flux, with their derivatives);
//! - [`unsteady_stokeslet`]: the 3-D oscillatory (unsteady Stokes) Stokeslet and its bounded
//!   difference from the steady one;
//! - [`oscillatory_resistance`]: the 6x6 impedance of a rigid body from a surface of unsteady
//!   Stokeslets;
//! - [`plate_friction`]: the steady edgewise skin drag at finite U L / nu (Stokes drag blended
//!   with a laminar boundary layer);
//! - [`finite_width`]: the finite-width correction of Sader's strip law for a travelling wave
//!   (its table and the law that uses it);
//! - [`travelling_wave`]: the normal load on a sheet carrying a travelling wave (3-D solver and
//!   the closed-form plane sheet);
//! - [`plane_limit`]: the unsteady model's loads per area at unbounded width (its 2-D limit);
//! - [`surface_lid`]: a floating sheet's added mass under a pressure-release and a rigid-lid
//!   (capillary-stiff) surface, and the factor the latter puts on the unsteady model's;
//! - [`wave_thinning`]: the steady skin drag raised by the normal motion (Bone-Lighthill
//!   boundary-layer thinning).
pub mod finite_width;
pub mod line_force;
pub mod mobility;
pub mod oscillatory_resistance;
pub mod plane_limit;
pub mod plate_friction;
pub mod reactive;
pub mod rft;
pub mod sbt;
pub mod stokeslet;
pub mod stokeslet_sheet;
pub mod surface_grid;
pub mod surface_lid;
pub mod travelling_wave;
pub mod unsteady;
pub mod unsteady_stokeslet;
pub mod wave_thinning;
