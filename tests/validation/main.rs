//! Physics against independent references: the statics against the seed and large-deflection
//! solutions, the dynamics against linear theory and limits, the fluid models against exact and
//! asymptotic drags, the seed's tools. One binary (each module was a test binary of its own).

#[path = "../dynamics_support/mod.rs"]
mod dynamics_support;

mod cantilever_vacuum;
mod dynamics_frame;
mod dynamics_inertia;
mod dynamics_integrator;
mod dynamics_linear;
mod dynamics_statics_limit;
mod dynamics_symmetry;
mod fluid_drag;
mod fluid_dynamics;
mod fluid_oscillatory;
mod fluid_plate;
mod fluid_sbt;
mod fluid_sbt_swimmer;
mod fluid_sheet;
mod fluid_skin_friction;
mod fluid_surface_lid;
mod fluid_travelling_wave;
mod ns_swimmer;
mod period_map;
mod seedtools_field;
mod seedtools_modulus;
mod statics_large_deflection;
mod statics_seed;
mod statics_solvers;
mod statics_table1_readings;
mod thrust_budget;
mod unsteady_thrust;
mod warm_start;
