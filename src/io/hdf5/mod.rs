//! HDF5 result files: one file per run, layout documented in `docs/hdf5.md`.
//!
//! - [`ResultWriter`] writes a run as it goes (frames chunked, extendable, flushed at least once a
//!   second) under `"<final>.partial"`, and only [`ResultWriter::finish`] marks it complete and
//!   renames it to the final name (plus the XDMF sidecar `"<final>.xdmf"`). A writer dropped
//!   without `finish` (an error, an interrupt) leaves a readable file marked `complete = false`
//!   under the temporary name; the final name is never touched.
//! - [`DynamicsResult`] owns the schema of a dynamics result (frames as they come, `/analysis`
//!   at the end); the statics schema is `StaticSweep::write_hdf5` (`crate::statics`), the
//!   sweep schema `SweepResult` and `SweepStream` (`crate::study::sweep_result`).
//! - [`ResultFile`] reads any result file (complete or not) back: provenance, mesh, frames,
//!   analysis and solver records; [`read_last_frame`] is the restart entry point.
//!
//! Statics, dynamics and sweeps share one layout; they differ in the root attribute `run_kind` and
//! in what indexes the frames (`frame_axis`: field angle for statics, time for dynamics).
mod dynamics_result;
mod reader;
mod writer;

use std::path::{Path, PathBuf};

use crate::names::Named;

pub use dynamics_result::{DynamicsResult, RestartOrigin};
pub use reader::{read_last_frame, DatasetSummary, FrameData, ResultFile};
pub use writer::{Frame, Provenance, ResultWriter, FLUSH_INTERVAL};

/// Name of the file format, stored in the root attribute `format`.
pub const FORMAT_NAME: &str = "magsheet-result";
/// Version of the layout in `docs/hdf5.md`, stored in the root attribute `format_version`.
pub const FORMAT_VERSION: u32 = 1;

/// What produced a result file; decides what indexes the frames.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunKind {
    /// Equilibrium shapes, one frame per field direction (frames indexed by field angle).
    Statics,
    /// Time integration, one frame per output time (frames indexed by time).
    Dynamics,
    /// A parameter sweep: frames (if any) are indexed by the sweep point, results in /analysis.
    Sweep,
    /// A simulated path following (`magsheet track`): no frames, the trajectory in /analysis.
    Track,
    /// The fluid velocity on a plane around a Stokeslet run (`magsheet flow`): no frames, the
    /// velocities in /flow, indexed by the run's frame times.
    Flow,
}

crate::named_enum!(RunKind {
    Statics => "statics",
    Dynamics => "dynamics",
    Sweep => "sweep",
    Track => "track",
    Flow => "flow",
});

impl RunKind {
    /// The value of the root attribute `run_kind` (its [`Named`] spelling).
    pub fn as_str(self) -> &'static str {
        self.name()
    }

    /// Parses the root attribute `run_kind`.
    pub fn parse(text: &str) -> Option<RunKind> {
        RunKind::from_name(text)
    }

    /// The value of the root attribute `frame_axis`: which frame dataset orders the frames.
    pub fn frame_axis(self) -> &'static str {
        match self {
            RunKind::Statics => "field_angle",
            RunKind::Dynamics => "time",
            RunKind::Sweep => "index",
            RunKind::Track => "time",
            RunKind::Flow => "time",
        }
    }
}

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

/// Errors of writing or reading result files; each names the file (and dataset) concerned.
#[derive(thiserror::Error, Debug)]
pub enum OutputError {
    #[error("output file {path} already exists (use --force to overwrite it)")]
    Exists { path: PathBuf },
    #[error(
        "another process is writing {path} (it holds the lock {lock}); refused before touching \
         anything: wait for it to end or choose another output name"
    )]
    Busy { path: PathBuf, lock: PathBuf },
    #[error("{path}: HDF5 error while {action}")]
    Hdf5 {
        path: PathBuf,
        action: String,
        #[source]
        source: ::hdf5::Error,
    },
    #[error("{path}: {action}")]
    Fs {
        path: PathBuf,
        action: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: {what} has {got} values, expected {expected}")]
    Shape {
        path: PathBuf,
        what: String,
        got: usize,
        expected: usize,
    },
    #[error("{path}: invalid name {name:?} for {what} (use letters, digits, '_', '-', '.')")]
    BadName {
        path: PathBuf,
        what: &'static str,
        name: String,
    },
    #[error("{path}: {what} was already written")]
    AlreadyWritten { path: PathBuf, what: String },
    #[error("{path}: not a magsheet result file ({reason})")]
    NotAResult { path: PathBuf, reason: String },
    #[error("{path}: the file has no frames")]
    NoFrames { path: PathBuf },
    #[error("{path}: cannot encode {what} as JSON")]
    Json {
        path: PathBuf,
        what: String,
        #[source]
        source: serde_json::Error,
    },
}

/// Attaches a file and an action to an HDF5 error.
pub(crate) trait Hdf5Context<T> {
    fn ctx(self, path: &Path, action: impl FnOnce() -> String) -> Result<T, OutputError>;
}

impl<T> Hdf5Context<T> for ::hdf5::Result<T> {
    fn ctx(self, path: &Path, action: impl FnOnce() -> String) -> Result<T, OutputError> {
        self.map_err(|source| OutputError::Hdf5 {
            path: path.to_path_buf(),
            action: action(),
            source,
        })
    }
}

/// Program version as stored in `/provenance@program_version`.
pub fn program_version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The git commit the binary was built from, when the build saw a git checkout (see build.rs).
pub fn git_commit() -> Option<&'static str> {
    option_env!("MAGSHEET_GIT_COMMIT").filter(|c| !c.is_empty())
}
