//! The path-following result file (`run_kind = "track"`, `magsheet track -o`, layout in
//! `docs/hdf5.md`): the track per camera reading under `/analysis/track/`, the speed table under
//! `/analysis/speed_table/`, the yaw drag and a summary under `/analysis`.
use std::path::{Path, PathBuf};

use serde_json::json;

use super::create_scene_result;
use crate::analysis::track::{SpeedPoint, SpeedTable, Track};
use crate::io::hdf5::{OutputError, RunKind};
use crate::scene::Scene;

/// A path following of `scene` ([`crate::study::track`]) as it is stored.
pub struct TrackResult<'a> {
    pub scene: &'a Scene,
    pub track: &'a Track,
    pub table: &'a SpeedTable,
    /// The heading's time constant D / K at the scene's field, s.
    pub time_constant: f64,
}

impl TrackResult<'_> {
    /// Writes the result file `path` (`.partial` and locked until finished, `command_line` in
    /// `/provenance`); returns the final path.
    pub fn write_hdf5(
        &self,
        path: &Path,
        force: bool,
        command_line: String,
    ) -> Result<PathBuf, OutputError> {
        let (track, table) = (self.track, self.table);
        let mut w = create_scene_result(path, RunKind::Track, self.scene, force, command_line)?;
        for (name, v, unit) in [
            ("time", &track.time, "s"),
            ("x", &track.x, "m"),
            ("y", &track.y, "m"),
            ("heading", &track.heading, "rad"),
            ("speed", &track.speed, "m/s"),
            ("deviation", &track.deviation, "m"),
            ("segment_start", &track.segment_start, "s"),
        ] {
            w.write_series("analysis/track", name, v, unit)?;
        }
        let col =
            |f: &dyn Fn(&SpeedPoint) -> f64| -> Vec<f64> { table.points.iter().map(f).collect() };
        w.write_series("analysis/speed_table", "field", &col(&|p| p.field), "T")?;
        w.write_series("analysis/speed_table", "speed", &col(&|p| p.speed), "m/s")?;
        w.write_series(
            "analysis/speed_table",
            "stiffness",
            &col(&|p| p.stiffness),
            "N m",
        )?;
        w.write_scalar("analysis", "yaw_drag", table.drag, "N m s")?;
        let done_at = track.completed.then(|| *track.time.last().unwrap_or(&0.0));
        w.write_json(
            "analysis",
            "summary",
            &json!({
            "completed": track.completed, "time_to_complete_s": done_at,
            "max_deviation_m": track.max_deviation(), "mean_deviation_m": track.mean_deviation(),
            "stopped_because": track.stopped_because, "time_constant_s": self.time_constant}),
        )?;
        w.finish()
    }
}
