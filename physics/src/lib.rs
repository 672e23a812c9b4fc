//! The pointwise laws of magsheet with their derivatives, one idea per module. The crate knows
//! no scene file, no output file and no solver: its laws take plain numbers and the plain enums
//! defined here (the magsheet crate's `assemble` module turns a parsed scene into these objects,
//! and its solvers evaluate them). Angles are measured from +x
//! towards +z (counter-clockwise); couples are positive counter-clockwise, forces positive along
//! +x and +z (up). SI units throughout.
//!
//! - [`field`]: the applied uniform field program B(t) (constant, rotating, steering, ramp);
//! - [`magnetization`]: the programmed magnetization angle in the material frame (seed Eq. 1);
//! - [`magnetic_couple`]: the couple per length A M |B| sin(beta) (seed Eq. 2);
//! - [`elasticity`]: the bending law of the planar Kirchhoff rod (seed Eq. 14);
//! - [`meniscus`]: the surface-tension angle theta_t(h) (seed Eqs. 15, 16);
//! - [`interface`]: buoyancy and surface-tension loads on a floating sheet (seed Eqs. 3-6).
//! - [`fluid`]: the liquid's force on the moving sheet (resistive-force theory, ...).
//! - [`stray_field`]: the stray field of the programmed flat sheet (seed Fig. 3).
//! - [`yaw`]: turning a floating sheet in the water plane: steering couple and yaw drag (seed 3.1.6).
//! - [`beam_drag`]: the drag torque on a beam turning about its centre in a liquid (seed Fig. S5).
//! - [`surface_mesh`]: nodes and cells of a surface (the geometry the surface fluid models use).
//! - [`ode_step`], [`root_bracket`]: the one RK4 step and the one bisection the laws and the
//!   magsheet crate's studies use.
#![forbid(unsafe_code)]

pub mod beam_drag;
pub mod elasticity;
pub mod field;
pub mod fluid;
pub mod interface;
pub mod magnetic_couple;
pub mod magnetization;
pub mod meniscus;
pub mod ode_step;
pub mod root_bracket;
pub mod stray_field;
pub mod surface_mesh;
pub mod yaw;
