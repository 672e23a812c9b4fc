//! magsheet: millimetre-scale soft magnetic swimming sheets.
//!
//! Data flows one way: scene file -> [`scene::Scene`] -> model (chosen
//! physics terms) -> solver ([`statics`], [`dynamics`]) -> observers ([`analysis`]) -> outputs
//! ([`io`]).
#![forbid(unsafe_code)]

pub mod analysis;
pub mod dynamics;
pub mod io;
pub mod limits;
pub mod mesh;
pub mod names;
pub mod physics;
pub mod scene;
pub mod staggered;
pub mod statics;
pub mod study;

/// An error and its chain of causes on one line: "error: cause: cause".
pub fn error_chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(cause) = source {
        text.push_str(": ");
        text.push_str(&cause.to_string());
        source = cause.source();
    }
    text
}
