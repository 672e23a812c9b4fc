//! The PNG figures of a sweep: swim speed against field frequency, one curve per combination of
//! the other swept values (e.g. per viscosity); the same against mu*omega (dynamic viscosity times
//! angular frequency, log axis), where curves of a Stokes-flow swimmer that differ only in
//! viscosity collapse (in Stokes flow with no inertia the dynamics depend on mu and omega only
//! through mu*omega, the ratio of drag to elastic and magnetic stresses); and, when the points have
//! a thrust (sheets on a fixed frame), the thrust along x against frequency. Failed points are
//! left out of the curves. Sheets on a fixed frame get thrust plots instead of speed plots.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::io::plot::{plot_lines, Curve, PlotError};
use crate::study::sweep_result::SweepResult;
use crate::study::sweep_run::PointOutcome;

/// A number read off a point (None: the point has none).
type Column<'a> = &'a dyn Fn(&PointOutcome) -> Option<f64>;
/// Curves by the values of the other keys: sort key -> (label, points).
type Groups = BTreeMap<Vec<String>, (String, Vec<(f64, f64)>)>;

/// The frequency key (its values make the x axis; the others make the curves).
pub const FREQUENCY_KEY: &str = "field.frequency";

/// Curves y(x) grouped by the values of every swept key except the frequency.
fn curves(result: &SweepResult, x: Column, y: Column) -> Vec<Curve> {
    let mut groups: Groups = BTreeMap::new();
    let others: Vec<&String> = result
        .definition
        .keys
        .iter()
        .filter(|k| k.as_str() != FREQUENCY_KEY)
        .collect();
    for p in &result.points {
        let (Some(xv), Some(yv)) = (x(p), y(p)) else {
            continue;
        };
        let label_parts: Vec<String> = others
            .iter()
            .map(|k| match p.values.get(k.as_str()) {
                Some(serde_json::Value::String(s)) => s.clone(),
                Some(v) => v.to_string(),
                None => String::new(),
            })
            .collect();
        // Order groups by the SI values so that "10 cSt" comes after "2 cSt".
        let order: Vec<String> = others
            .iter()
            .map(|k| {
                let (v, _) = p
                    .values
                    .get(k.as_str())
                    .map(crate::study::sweep_result::si_value)
                    .unwrap_or((f64::NAN, ""));
                if v.is_finite() {
                    format!("{:+030.15e}", v)
                } else {
                    String::new()
                }
            })
            .zip(&label_parts)
            .map(|(a, b)| format!("{a}|{b}"))
            .collect();
        let label = if label_parts.is_empty() {
            "all points".to_string()
        } else {
            label_parts.join(", ")
        };
        groups
            .entry(order)
            .or_insert_with(|| (label, Vec::new()))
            .1
            .push((xv, yv));
    }
    groups
        .into_values()
        .map(|(label, mut pts)| {
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            Curve {
                label,
                x: pts.iter().map(|p| p.0).collect(),
                y: pts.iter().map(|p| p.1).collect(),
            }
        })
        .collect()
}

/// Writes `<stem>_speed_vs_frequency.png` and `<stem>_speed_vs_mu_omega.png` into `dir` (for
/// sheets on a fixed frame, which do not swim, `<stem>_thrust_vs_...` with the mean thrust along
/// x instead). Returns the files written; no file when no point
/// has a frequency and a result.
pub fn plot_sweep(result: &SweepResult, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
    let mut written = Vec::new();
    let title = Path::new(&result.definition.sweep_file)
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let speed = |p: &PointOutcome| p.swim_speed_m_s.map(|v| v * 1e3);
    let freq = |p: &PointOutcome| p.frequency_hz;
    let mu_omega = |p: &PointOutcome| {
        p.frequency_hz
            .map(|f| p.dynamic_viscosity_pa_s * 2.0 * std::f64::consts::PI * f)
    };
    // A sheet on a fixed frame does not swim: its figures are the thrust's.
    let has_thrust = result.points.iter().any(|p| p.thrust_n.is_some());
    let thrust = |p: &PointOutcome| p.thrust_n.map(|t| t[0] * 1e6);
    let (name, y_label, y): (&str, &str, Column) = if has_thrust {
        ("thrust", "mean thrust on the frame, x (µN)", &thrust)
    } else {
        ("speed", "swim speed along the axis (mm/s)", &speed)
    };
    let c = curves(result, &freq, y);
    if !c.iter().any(|c| !c.x.is_empty()) {
        return Ok(written);
    }
    let p1 = dir.join(format!("{stem}_{name}_vs_frequency.png"));
    // Log y for quantities that are positive everywhere (thrust spans decades).
    let positive = |c: &[Curve]| c.iter().all(|c| c.y.iter().all(|v| *v > 0.0));
    plot_lines(
        &p1,
        &title,
        "field frequency (Hz)",
        y_label,
        &c,
        true,
        positive(&c),
    )?;
    written.push(p1);
    // The collapse: thrust is a function of mu*omega alone, the swim speed is omega times one.
    let per_period = |p: &PointOutcome| {
        p.swim_speed_m_s
            .zip(p.frequency_hz)
            .map(|(v, f)| v / f * 1e6)
    };
    let (y2_label, y2): (&str, Column) = if has_thrust {
        (y_label, y)
    } else {
        ("distance swum per field period (µm)", &per_period)
    };
    let p2 = dir.join(format!("{stem}_{name}_vs_mu_omega.png"));
    let c2 = curves(result, &mu_omega, y2);
    plot_lines(
        &p2,
        &title,
        "mu * omega (Pa)",
        y2_label,
        &c2,
        true,
        positive(&c2),
    )?;
    written.push(p2);
    Ok(written)
}
