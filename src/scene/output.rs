//! `[output]`: where a run writes its result.
use std::path::PathBuf;

use super::keys::{Key, Kind, Section};
use super::reader::Reader;
use super::SceneError;

#[derive(Debug, Clone, PartialEq, Default)]
pub struct OutputSpec {
    pub file: Option<PathBuf>,
}

pub const FILE: Key = Key::new(
    "output.file",
    Kind::Path,
    "HDF5 result file (the command's -o overrides it)",
)
.derived("none (no file unless -o)");

pub const SECTION: Section = Section {
    name: "output",
    doc: "Where a run writes its result.",
    required: false,
    keys: &[FILE],
};

pub fn read(r: &Reader) -> Result<OutputSpec, SceneError> {
    Ok(OutputSpec {
        file: r.path(&FILE)?,
    })
}
