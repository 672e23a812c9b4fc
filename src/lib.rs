//! magsheet: millimetre-scale soft magnetic swimming sheets.
//!
//! Data flows one way (DESIGN.md section 4): scene file -> [`scene::Scene`] -> model (chosen
//! physics terms) -> solver ([`statics`], [`dynamics`]) -> observers ([`analysis`]) -> outputs
//! ([`io`]).
#![forbid(unsafe_code)]

pub mod analysis;
pub mod dynamics;
pub mod io;
pub mod mesh;
pub mod physics;
pub mod scene;
pub mod statics;
pub mod study;
