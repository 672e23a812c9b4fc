//! HDF5 result files: one file per run, layout documented in `docs/hdf5.md`.
//!
//! - [`ResultWriter`] writes a run as it goes (frames chunked, extendable, flushed at least once a
//!   second) under `"<final>.partial"`, and only [`ResultWriter::finish`] marks it complete and
//!   renames it to the final name (plus the XDMF sidecar `"<final>.xdmf"`). A writer dropped
//!   without `finish` (an error, an interrupt) leaves a readable file marked `complete = false`
//!   under the temporary name; the final name is never touched. So that a SIGKILL inside a
//!   flush (several writes, each rewriting a piece of the metadata) cannot tear the `.partial`
//!   at the start or the end of a run, the file is made under `"<final>.partial.partial"` until
//!   its first frame is flushed, and the run's last writes go to a copy under that name.
//! - The schemas of the kinds of result file (which frames, which `/analysis`) live above this
//!   layer, in `crate::results` (dynamics, statics, flow, sweep, track, response): io knows
//!   the layout, not the analysis.
//! - [`ResultFile`] reads any result file (complete or not) back: provenance, mesh, frames,
//!   analysis and solver records; [`read_last_frame`] is the restart entry point.
//!
//! Statics, dynamics and sweeps share one layout; they differ in the root attribute `run_kind` and
//! in what indexes the frames (`frame_axis`: field angle for statics, time for dynamics).
mod child_processes;
mod dimension_scales;
mod reader;
mod writer;

use std::path::{Path, PathBuf};

pub(crate) use super::output_error::Hdf5Context;
pub use super::output_error::OutputError;
pub use super::run_kind::RunKind;
pub use reader::{read_last_frame, DatasetSummary, FrameData, ResultFile};
pub use writer::{Frame, Provenance, ResultWriter, FLUSH_INTERVAL};

/// Name of the file format, stored in the root attribute `format`.
pub const FORMAT_NAME: &str = "magsheet-result";
/// Version of the layout in `docs/hdf5.md`, stored in the root attribute `format_version`.
pub const FORMAT_VERSION: u32 = 1;

/// The temporary name a run is written under: `"<final>.partial"`.
pub fn partial_path(final_path: &Path) -> PathBuf {
    with_suffix(final_path, ".partial")
}

/// The XDMF sidecar of a result file: `"<final>.xdmf"`.
pub fn xdmf_path(final_path: &Path) -> PathBuf {
    with_suffix(final_path, ".xdmf")
}

fn with_suffix(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(suffix);
    PathBuf::from(name)
}

/// Program version as stored in `/provenance@program_version`.
pub fn program_version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The git commit the binary was built from, when the build saw a git checkout (see build.rs).
pub fn git_commit() -> Option<&'static str> {
    option_env!("MAGSHEET_GIT_COMMIT").filter(|c| !c.is_empty())
}
