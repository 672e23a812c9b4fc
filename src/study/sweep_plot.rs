//! The PNG figures of a sweep: swim speed against field frequency, one curve per combination of
//! the other swept values (e.g. per viscosity); the same against mu*omega (dynamic viscosity times
//! angular frequency, log axis), where curves of a Stokes-flow swimmer that differ only in
//! viscosity collapse (in Stokes flow with no inertia the dynamics depend on mu and omega only
//! through mu*omega, the ratio of drag to elastic and magnetic stresses); and, when the points have
//! a thrust (sheets on a fixed frame), the thrust along x against frequency. Failed points are
//! left out of the curves. Sheets on a fixed frame get thrust plots instead of speed plots.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::io::axis::{max_abs, si_scale};
use crate::io::plot::{Curve, LineChart, PlotError};
use crate::results::sweep::{PointOutcome, SweepResult};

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
                    .map(crate::results::sweep::si_value)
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

/// Notes for the legend when curves lie on top of each other: the largest relative gap between
/// any two curves at a shared x, and what that means (the swept keys other than the frequency do
/// not change the result there).
fn overlap_notes(curves: &[Curve], what: &str) -> Vec<String> {
    if curves.len() < 2 {
        return Vec::new();
    }
    let mut worst = 0.0f64;
    let mut shared = 0;
    for (i, a) in curves.iter().enumerate() {
        for b in &curves[i + 1..] {
            for (xa, ya) in a.x.iter().zip(&a.y) {
                for (xb, yb) in b.x.iter().zip(&b.y) {
                    if (xa - xb).abs() <= 1e-9 * xa.abs().max(xb.abs()) {
                        let scale = ya.abs().max(yb.abs());
                        if scale > 0.0 {
                            worst = worst.max((ya - yb).abs() / scale);
                            shared += 1;
                        }
                    }
                }
            }
        }
    }
    if shared == 0 || worst > OVERLAP {
        return Vec::new();
    }
    vec![format!(
        "The {} curves coincide (largest gap {}): {what}.",
        curves.len(),
        percent(worst)
    )]
}

/// Curves closer than this (relative) are said to coincide.
const OVERLAP: f64 = 0.005;

/// `v` (a fraction) as a percentage with 2 significant digits, e.g. `0.0017 %`.
fn percent(v: f64) -> String {
    let p = 100.0 * v;
    if p == 0.0 || !p.is_finite() {
        return format!("{p} %");
    }
    let e = p.abs().log10().floor() as i32;
    let rounded = (p / 10f64.powi(e - 1)).round() * 10f64.powi(e - 1);
    format!("{} %", crate::io::axis::number_label(rounded))
}

/// The spread of all y values about their mean, relative to |mean|.
fn relative_spread(curves: &[Curve]) -> Option<f64> {
    let ys: Vec<f64> = curves.iter().flat_map(|c| c.y.iter().copied()).collect();
    if ys.len() < 2 {
        return None;
    }
    let mean = ys.iter().sum::<f64>() / ys.len() as f64;
    let (lo, hi) = ys
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
            (l.min(v), h.max(v))
        });
    (mean != 0.0).then(|| (hi - lo) / mean.abs())
}

/// Writes `<stem>_speed_vs_frequency.png` and `<stem>_speed_vs_mu_omega.png` into `dir` (for
/// sheets on a fixed frame, which do not swim, `<stem>_thrust_vs_...` with the mean thrust along
/// x instead), each with its SVG twin. Units are scaled to the data (nN, µm/s ...). Returns the
/// PNG files written; no file when no point has a frequency and a result.
///
/// The collapse plot (against mu*omega) draws a quantity that Stokes flow makes a function of
/// mu*omega alone: the thrust, or the distance swum per period (speed / frequency). Its y axis
/// spans at least [`COLLAPSE_SPAN`] of the values, so a constant with solver noise in its fifth
/// digit is drawn flat, and the legend states the spread.
pub fn plot_sweep(result: &SweepResult, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
    let title = Path::new(&result.definition.sweep_file)
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let freq = |p: &PointOutcome| p.frequency_hz;
    // A sheet on a fixed frame does not swim: its figures are the thrust's.
    let has_thrust = result.points.iter().any(|p| p.thrust_n.is_some());
    let speed = |p: &PointOutcome| p.swim_speed_m_s;
    let thrust = |p: &PointOutcome| p.thrust_n.map(|t| t[0]);
    let (name, y): (&str, Column) = if has_thrust {
        ("thrust", &thrust)
    } else {
        ("speed", &speed)
    };
    let c = curves(result, &freq, y);
    if !c.iter().any(|c| !c.x.is_empty()) {
        return Ok(Vec::new());
    }
    let figure = SweepFigure {
        result,
        title: &title,
        has_thrust,
    };
    let p1 = dir.join(format!("{stem}_{name}_vs_frequency.png"));
    figure.against_frequency(&p1, &c)?;
    let p2 = dir.join(format!("{stem}_{name}_vs_mu_omega.png"));
    figure.collapse(&p2, y)?;
    Ok(vec![p1, p2])
}

/// What both sweep figures share: the result, the title, and whether they draw the thrust
/// (a sheet on a fixed frame) or the swim speed.
struct SweepFigure<'a> {
    result: &'a SweepResult,
    title: &'a str,
    has_thrust: bool,
}

impl SweepFigure<'_> {
    /// The quantity against the field frequency, one curve per value of the other keys.
    fn against_frequency(&self, path: &Path, c: &[Curve]) -> Result<(), PlotError> {
        let (sy, unit) = si_scale(
            max_abs(c.iter().flat_map(|c| &c.y)),
            if self.has_thrust { "N" } else { "m/s" },
        );
        let y_label = if self.has_thrust {
            format!("mean thrust on the frame, x ({unit})")
        } else {
            format!("swim speed along the axis ({unit})")
        };
        let others = self
            .result
            .definition
            .keys
            .iter()
            .filter(|k| k.as_str() != FREQUENCY_KEY)
            .cloned()
            .collect::<Vec<_>>()
            .join(", ");
        // Log y for quantities of one sign everywhere (thrust spans decades); negative speeds
        // are drawn as their magnitude with the sign in the label.
        let sign = drawn_sign(c, self.has_thrust);
        let positive =
            |c: &[Curve], sign: f64| c.iter().all(|c| c.y.iter().all(|v| sign * v > 0.0));
        let y_label = if sign < 0.0 {
            format!("swim speed towards s = 0 ({unit})")
        } else {
            y_label
        };
        LineChart {
            log_x: true,
            log_y: positive(c, sign),
            notes: overlap_notes(c, &format!("{others} does not change the result here")),
            scale: (1.0, sign * sy),
            ..LineChart::new(self.title, "field frequency (Hz)", &y_label)
        }
        .draw(path, c)
    }

    /// The collapse: thrust is a function of mu*omega alone, the swim speed is omega times one
    /// (drawn as the distance per period).
    fn collapse(&self, path: &Path, y: Column) -> Result<(), PlotError> {
        let mu_omega = |p: &PointOutcome| {
            p.frequency_hz
                .map(|f| p.dynamic_viscosity_pa_s * 2.0 * std::f64::consts::PI * f)
        };
        let per_period =
            |p: &PointOutcome| p.swim_speed_m_s.zip(p.frequency_hz).map(|(v, f)| v / f);
        let y2: Column = if self.has_thrust { y } else { &per_period };
        let c2 = curves(self.result, &mu_omega, y2);
        let (sy2, unit2) = si_scale(
            max_abs(c2.iter().flat_map(|c| &c.y)),
            if self.has_thrust { "N" } else { "m" },
        );
        // As in the frequency figure: a distance of one sign towards s = 0 is drawn as its
        // magnitude, so that the two figures read the same way.
        let sign = drawn_sign(&c2, self.has_thrust);
        let y2_label = if self.has_thrust {
            format!("mean thrust on the frame, x ({unit2})")
        } else if sign < 0.0 {
            format!("distance swum per field period towards s = 0 ({unit2})")
        } else {
            format!("distance swum per field period ({unit2})")
        };
        let mut notes = overlap_notes(
            &c2,
            "in Stokes flow the result depends on mu and omega only through mu*omega",
        );
        // Log y when the values are positive and span a decade or more; otherwise a linear axis
        // wide enough that the noise of a nearly constant quantity looks like noise.
        let ys = || c2.iter().flat_map(|c| c.y.iter().map(|v| sign * v));
        let (lo, hi) = ys().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
        let log_y = lo > 0.0 && hi >= 10.0 * lo;
        if let Some(s) = relative_spread(&c2).filter(|s| !log_y && *s < COLLAPSE_SPAN) {
            notes.push(format!(
                "All points lie within {} of their mean; the y axis spans {} of it.",
                percent(s),
                percent(COLLAPSE_SPAN)
            ));
        }
        LineChart {
            log_x: true,
            log_y,
            min_y_span: COLLAPSE_SPAN,
            notes,
            scale: (1.0, sign * sy2),
            ..LineChart::new(self.title, "mu * omega (Pa)", &y2_label)
        }
        .draw(path, &c2)
    }
}

/// -1 when every swim value is negative (drawn as its magnitude, "towards s = 0" in the
/// label), else 1; thrust keeps its sign.
fn drawn_sign(c: &[Curve], has_thrust: bool) -> f64 {
    if !has_thrust && c.iter().all(|c| c.y.iter().all(|v| *v < 0.0)) {
        -1.0
    } else {
        1.0
    }
}

/// Smallest span of the collapse plot's linear y axis, relative to the largest |value|.
pub const COLLAPSE_SPAN: f64 = 0.1;

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(y: &[f64]) -> Curve {
        Curve {
            label: String::new(),
            x: vec![1.0, 2.0, 3.0],
            y: y.to_vec(),
        }
    }

    #[test]
    fn coinciding_curves_get_a_note_and_distinct_ones_none() {
        let a = curve(&[1.0, 2.0, 3.0]);
        let b = curve(&[1.0, 2.0001, 3.0]);
        let notes = overlap_notes(&[a.clone(), b], "why");
        assert_eq!(notes.len(), 1);
        assert!(notes[0].contains("(largest gap 0.005 %)"), "{notes:?}");
        assert_eq!(percent(1.71863e-5), "0.0017 %");
        assert_eq!(percent(0.1), "10 %");
        assert!(overlap_notes(&[a, curve(&[2.0, 4.0, 6.0])], "why").is_empty());
    }
}
