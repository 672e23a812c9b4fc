//! A summary of a result file (`magsheet inspect`): run kind, complete flag, provenance, frame
//! count and range, analysis and solver records.
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde_json::{json, Map, Value};

use super::hdf5::{DatasetSummary, OutputError, ResultFile, RunKind};

/// What `magsheet inspect` reports.
#[derive(Debug, Clone)]
pub struct Inspection {
    pub path: PathBuf,
    pub kind: RunKind,
    pub complete: bool,
    /// Why an unfinished run stopped, when it said so.
    pub incomplete_reason: Option<String>,
    pub format_version: Option<u32>,
    pub frame_count: usize,
    pub node_count: usize,
    /// First and last frame time, s.
    pub time_range: Option<(f64, f64)>,
    /// Smallest and largest field angle over the frames, rad.
    pub field_angle_range: Option<(f64, f64)>,
    /// `/provenance` (attributes, scene text, resolved parameters).
    pub provenance: Value,
    pub analysis: Vec<DatasetSummary>,
    pub solver: Vec<DatasetSummary>,
}

/// Reads the summary of `path` (complete or `.partial`).
pub fn inspect(path: &Path) -> Result<Inspection, OutputError> {
    let f = ResultFile::open(path)?;
    let times = f.times()?;
    let angles = f.field_angles()?;
    let range = |v: &[f64]| -> Option<(f64, f64)> {
        let finite: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
        if finite.is_empty() {
            return None;
        }
        let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Some((lo, hi))
    };
    Ok(Inspection {
        path: path.to_path_buf(),
        kind: f.kind(),
        complete: f.complete(),
        incomplete_reason: f.incomplete_reason(),
        format_version: f.format_version(),
        frame_count: f.frame_count(),
        node_count: f.node_count(),
        time_range: times.first().zip(times.last()).map(|(a, b)| (*a, *b)),
        field_angle_range: range(&angles),
        provenance: f.provenance()?,
        analysis: f.datasets_in("analysis")?,
        solver: f.datasets_in("solver")?,
    })
}

fn entries_json(entries: &[DatasetSummary]) -> Value {
    let mut map = Map::new();
    for e in entries {
        let mut v = Map::new();
        v.insert("shape".into(), json!(e.shape));
        if let Some(u) = &e.units {
            v.insert("units".into(), json!(u));
        }
        if let Some(s) = e.scalar {
            v.insert("value".into(), json!(s));
        }
        if let Some(j) = &e.json {
            v.insert("value".into(), j.clone());
        }
        map.insert(e.name.clone(), Value::Object(v));
    }
    Value::Object(map)
}

impl Inspection {
    /// The machine-readable form printed by `magsheet inspect --json`.
    pub fn to_json(&self) -> Value {
        json!({
            "path": self.path.display().to_string(),
            "run_kind": self.kind.as_str(),
            "complete": self.complete,
            "incomplete_reason": self.incomplete_reason,
            "format_version": self.format_version,
            "frame_axis": self.kind.frame_axis(),
            "frame_count": self.frame_count,
            "node_count": self.node_count,
            "time_range_s": self.time_range.map(|(a, b)| [a, b]),
            "field_angle_range_rad": self.field_angle_range.map(|(a, b)| [a, b]),
            "provenance": self.provenance,
            "analysis": entries_json(&self.analysis),
            "solver": entries_json(&self.solver),
        })
    }

    /// The short human summary printed by `magsheet inspect`.
    pub fn to_text(&self) -> String {
        let p = &self.provenance;
        let s = |key: &str| p.get(key).and_then(Value::as_str).unwrap_or("?");
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{}: {} result, {}",
            self.path.display(),
            self.kind.as_str(),
            if self.complete {
                "complete"
            } else {
                "INCOMPLETE (interrupted, failed or still running)"
            }
        );
        let _ = write!(
            out,
            "  frames: {} x {} nodes",
            self.frame_count, self.node_count
        );
        if let Some((a, b)) = self.time_range {
            let _ = write!(out, ", time {a} .. {b} s");
        }
        if let Some((a, b)) = self.field_angle_range {
            let _ = write!(
                out,
                ", field angle {:.2} .. {:.2} deg",
                a.to_degrees(),
                b.to_degrees()
            );
        }
        out.push('\n');
        if let Some(reason) = &self.incomplete_reason {
            let _ = writeln!(out, "  stopped: {reason}");
        }
        let wall = p
            .get("wall_time")
            .and_then(Value::as_f64)
            .unwrap_or(f64::NAN);
        let _ = writeln!(
            out,
            "  program: magsheet {} (git {}), started {}, wall time {wall:.3} s",
            s("program_version"),
            s("git_commit"),
            s("start_time"),
        );
        if p.get("command_line").is_some() {
            let _ = writeln!(out, "  command: {}", s("command_line"));
        }
        if p.get("scene_origin").is_some() {
            let _ = writeln!(out, "  scene: {}", s("scene_origin"));
        }
        if p.get("restart_from").is_some() {
            let t0 = p
                .get("restart_time")
                .and_then(Value::as_f64)
                .unwrap_or(f64::NAN);
            let _ = writeln!(out, "  restarted from: {} at t = {t0} s", s("restart_from"));
        }
        for (title, entries) in [("analysis", &self.analysis), ("solver", &self.solver)] {
            if entries.is_empty() {
                continue;
            }
            let _ = writeln!(out, "  {title}:");
            for e in entries {
                let units = e.units.as_deref().unwrap_or("");
                let _ = match (&e.scalar, &e.json) {
                    (Some(v), _) => writeln!(out, "    {} = {v:.6e} {units}", e.name),
                    (None, Some(j)) => writeln!(out, "    {} = {}", e.name, compact(j, 100)),
                    (None, None) => writeln!(out, "    {} {:?} {units}", e.name, e.shape),
                };
            }
        }
        out
    }
}

/// One-line JSON, cut at `max` characters.
fn compact(v: &Value, max: usize) -> String {
    let text = v.to_string();
    if text.chars().count() <= max {
        text
    } else {
        let cut: String = text.chars().take(max).collect();
        format!("{cut}...")
    }
}
