//! The stored results: one schema per kind of result file, over io's [`ResultWriter`] (which
//! knows the file layout, `.partial` and locks, but no analysis). Every result file a scene
//! produces starts here, in [`create_scene_result`], with the scene and the command line in
//! `/provenance`.
//!
//! - [`dynamics_run`]: a dynamics run ([`DynamicsResult`]: frames as they come, `/analysis` at
//!   the end, from the run's summary);
//! - [`statics`]: a statics sweep (`StaticSweep::write_hdf5`);
//! - [`flow`]: the flow around a Stokeslet run ([`flow::FlowResult`], `magsheet flow`);
//! - [`track`]: a path following ([`track::TrackResult`], `magsheet track`);
//! - [`response`]: a frequency response (`Response::write_hdf5`, `magsheet response`);
//! - [`sweep`]: a sweep's points table and its CSV summary, streamed point by point
//!   ([`sweep::SweepStream`], resumable), read back ([`sweep::SweepResult`]) and shards joined
//!   ([`sweep::merge`]). A sweep file's provenance is the sweep text and its base scene, not one
//!   scene, so it is written there rather than by [`create_scene_result`].
use std::path::Path;

use crate::io::hdf5::{OutputError, Provenance, ResultWriter, RunKind};
use crate::scene::Scene;

pub mod dynamics_run;
pub mod flow;
pub mod response;
pub mod statics;
pub mod sweep;
pub mod track;

pub use dynamics_run::{DynamicsResult, RestartOrigin};

/// Starts the result file `path` of `kind` for `scene` (locked, under `<path>.partial` until
/// finished) with `/provenance`: the scene's text and origin, its resolved parameters
/// ([`crate::assemble::resolved::resolved_parameters`]) and `command_line`.
pub fn create_scene_result(
    path: &Path,
    kind: RunKind,
    scene: &Scene,
    force: bool,
    command_line: String,
) -> Result<ResultWriter, OutputError> {
    let mut writer = ResultWriter::create(path, kind, force)?;
    writer.write_provenance(&Provenance {
        scene_text: &scene.text,
        scene_origin: &scene.origin,
        resolved: &crate::assemble::resolved::resolved_parameters(scene),
        command_line,
    })?;
    Ok(writer)
}

/// This process's command line, as `/provenance@command_line` records it.
pub fn process_command_line() -> String {
    std::env::args().collect::<Vec<_>>().join(" ")
}
