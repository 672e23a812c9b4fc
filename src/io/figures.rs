//! The standard PNG figures of a result file (`magsheet plot`): centreline shapes (seed Fig. 7;
//! statics: one curve per field direction, dynamics: the frames of the last field period), for
//! dynamics the deflection z(s) of the same frames, and the TWC polar plot (seed Fig. 8) when the
//! file has `/analysis/twc_r` and `/analysis/twc_phase`.
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::hdf5::{FrameData, OutputError, ResultFile, RunKind};
use super::plot::{plot_lines, plot_polar, plot_shapes, Curve, PlotError};

/// At most this many frames are drawn in a shape plot.
const MAX_CURVES: usize = 12;

/// Errors of making the figures of a result file.
#[derive(thiserror::Error, Debug)]
pub enum FigureError {
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Plot(#[from] PlotError),
    #[error("{path}: cannot create the plot directory")]
    Dir {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// Writes the figures of `result` into `out_dir` (created if missing) as `<stem>_shapes.png`,
/// `<stem>_z_of_s.png` (dynamics) and `<stem>_twc_polar.png` (with TWC data). Returns the files.
pub fn plot_result(result: &Path, out_dir: &Path) -> Result<Vec<PathBuf>, FigureError> {
    let f = ResultFile::open(result)?;
    std::fs::create_dir_all(out_dir).map_err(|source| FigureError::Dir {
        path: out_dir.to_path_buf(),
        source,
    })?;
    let stem = stem(result);
    let name = result
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let incomplete = if f.complete() { "" } else { " (incomplete)" };
    let mut written = Vec::new();

    let frames = chosen_frames(&f)?;
    if !frames.is_empty() {
        let data: Vec<FrameData> = frames
            .iter()
            .map(|&k| f.frame(k))
            .collect::<Result<_, _>>()?;
        let label = |d: &FrameData| match f.kind() {
            RunKind::Statics => format!("field at {:.0}°", d.field_angle.to_degrees()),
            RunKind::Dynamics => format!("t = {:.4} s", d.time),
            RunKind::Sweep => String::new(),
        };
        let shapes: Vec<Curve> = data
            .iter()
            .map(|d| Curve {
                label: label(d),
                x: d.x.clone(),
                y: d.z.clone(),
            })
            .collect();
        let out = out_dir.join(format!("{stem}_shapes.png"));
        plot_shapes(
            &out,
            &format!("{name}: centreline shapes{incomplete}"),
            &shapes,
        )?;
        written.push(out);

        if f.kind() == RunKind::Dynamics {
            let s_mesh = f.mesh_s()?;
            let curves: Vec<Curve> = data
                .iter()
                .map(|d| {
                    let s = match &s_mesh {
                        Some(s) if s.len() == d.x.len() => s.clone(),
                        _ => arc_length(&d.x, &d.z),
                    };
                    Curve {
                        label: label(d),
                        x: s.iter().map(|v| v * 1e3).collect(),
                        y: d.z.iter().map(|v| v * 1e3).collect(),
                    }
                })
                .collect();
            let out = out_dir.join(format!("{stem}_z_of_s.png"));
            plot_lines(
                &out,
                &format!("{name}: deflection along the sheet{incomplete}"),
                "arc length s (mm)",
                "z (mm)",
                &curves,
                false,
                false,
            )?;
            written.push(out);
        }
    }

    let h5 = f.hdf5();
    if h5.link_exists("analysis/twc_r") && h5.link_exists("analysis/twc_phase") {
        let r = f.read_vec("analysis/twc_r")?;
        let phase = f.read_vec("analysis/twc_phase")?;
        let points: Vec<(f64, f64)> = r.iter().copied().zip(phase.iter().copied()).collect();
        let radius = equivalent_radius(&f)?;
        let out = out_dir.join(format!("{stem}_twc_polar.png"));
        plot_polar(
            &out,
            &format!("{name}: travelling-wave vectors{incomplete}"),
            &points,
            radius,
        )?;
        written.push(out);
    }
    Ok(written)
}

/// Statics: every frame (at most [`MAX_CURVES`], evenly spaced); dynamics: frames of the last
/// field period (from the resolved rotating-field frequency, else the last `frames_per_period`
/// frames, else the last frames), evenly thinned to [`MAX_CURVES`].
fn chosen_frames(f: &ResultFile) -> Result<Vec<usize>, OutputError> {
    let n = f.frame_count();
    if n == 0 {
        return Ok(Vec::new());
    }
    let first = match f.kind() {
        RunKind::Dynamics => {
            let times = f.times()?;
            let resolved = f
                .provenance()?
                .get("resolved_parameters")
                .cloned()
                .unwrap_or(Value::Null);
            let t_end = times[n - 1];
            let frequency = resolved
                .pointer("/field/program/frequency_hz")
                .and_then(Value::as_f64)
                .filter(|v| *v > 0.0);
            let per_period = resolved
                .pointer("/solver/frames_per_period")
                .and_then(Value::as_u64)
                .filter(|v| *v > 0);
            match (frequency, per_period) {
                (Some(fq), _) => times
                    .iter()
                    .position(|&t| t >= t_end - 1.0 / fq * (1.0 - 1e-9))
                    .unwrap_or(0),
                (None, Some(p)) => n.saturating_sub(p as usize),
                (None, None) => n.saturating_sub(MAX_CURVES),
            }
        }
        _ => 0,
    };
    let count = n - first;
    let take = count.min(MAX_CURVES);
    let mut ks: Vec<usize> = (0..take)
        .map(|i| {
            first
                + if take > 1 {
                    i * (count - 1) / (take - 1)
                } else {
                    count - 1
                }
        })
        .collect();
    ks.dedup();
    Ok(ks)
}

/// The equivalent TWC radius R_e (m) when the file records it: a number under a key `R_e_m` in
/// any JSON document of `/analysis`, or the scalar `/analysis/twc_r_e`.
fn equivalent_radius(f: &ResultFile) -> Result<Option<f64>, OutputError> {
    for entry in f.datasets_in("analysis")? {
        if entry.name == "twc_r_e" {
            if let Some(v) = entry.scalar {
                return Ok(Some(v));
            }
        }
        if let Some(v) = entry.json.as_ref().and_then(|j| find_number(j, "R_e_m")) {
            return Ok(Some(v));
        }
    }
    Ok(None)
}

fn find_number(v: &Value, key: &str) -> Option<f64> {
    match v {
        Value::Object(map) => map
            .get(key)
            .and_then(Value::as_f64)
            .or_else(|| map.values().find_map(|c| find_number(c, key))),
        Value::Array(items) => items.iter().find_map(|c| find_number(c, key)),
        _ => None,
    }
}

/// Arc length along a polyline, from its first node.
fn arc_length(x: &[f64], z: &[f64]) -> Vec<f64> {
    let mut s = Vec::with_capacity(x.len());
    let mut acc = 0.0;
    for i in 0..x.len() {
        if i > 0 {
            acc += (x[i] - x[i - 1]).hypot(z[i] - z[i - 1]);
        }
        s.push(acc);
    }
    s
}

/// The file name without `.partial` and `.h5`/`.hdf5`.
fn stem(path: &Path) -> String {
    let mut name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "result".into());
    for suffix in [".partial", ".h5", ".hdf5"] {
        if let Some(s) = name.strip_suffix(suffix) {
            name = s.to_owned();
        }
    }
    name
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_length_of_a_3_4_5_polyline() {
        assert_eq!(
            arc_length(&[0.0, 3.0, 3.0], &[0.0, 4.0, 4.0]),
            vec![0.0, 5.0, 5.0]
        );
    }

    #[test]
    fn stems() {
        assert_eq!(stem(Path::new("a/run.h5.partial")), "run");
        assert_eq!(stem(Path::new("fig7.hdf5")), "fig7");
    }

    #[test]
    fn finds_nested_numbers() {
        let v = serde_json::json!({"twc": {"R_nor": 0.1, "R_e_m": 2e-4}});
        assert_eq!(find_number(&v, "R_e_m"), Some(2e-4));
        assert_eq!(find_number(&v, "missing"), None);
    }
}
