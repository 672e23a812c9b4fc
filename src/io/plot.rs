//! PNG plots (plotters, bitmap backend, system sans-serif font): sheet shapes (seed Fig. 7),
//! curves on linear or logarithmic axes, the TWC polar plot (seed Fig. 8) and colour maps.
//!
//! Inputs are in SI; shapes and polar plots are drawn in mm or µm (chosen from the data) with the
//! unit in the axis label. Non-finite points are left out; a plot with no finite point is an
//! error rather than an empty picture.
use std::ops::Range;
use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

/// Picture size in pixels.
const SIZE: (u32, u32) = (1000, 700);
/// More curves than this share a legend entry every few curves.
const MAX_LEGEND: usize = 12;

/// One labelled curve (SI values).
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pub label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

/// Errors of plotting; each names the picture.
#[derive(thiserror::Error, Debug)]
pub enum PlotError {
    #[error("{path}: nothing to plot ({what} has no finite value)")]
    Empty { path: PathBuf, what: String },
    #[error("{path}: {what} has {got} values, expected {expected}")]
    Shape {
        path: PathBuf,
        what: String,
        got: usize,
        expected: usize,
    },
    #[error("{path}: drawing failed: {message}")]
    Draw { path: PathBuf, message: String },
}

fn draw_err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> PlotError + '_ {
    move |e| PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// A distinct colour for curve `i` of `n` (hue sweep, dark enough on white).
fn colour(i: usize, n: usize) -> RGBColor {
    const BASE: [RGBColor; 8] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(255, 127, 14),
        RGBColor(23, 190, 207),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
    ];
    if n <= BASE.len() {
        return BASE[i % BASE.len()];
    }
    let (r, g, b) = hsl_to_rgb(0.85 * i as f64 / n as f64, 0.8, 0.42);
    RGBColor(r, g, b)
}

fn hsl_to_rgb(h: f64, s: f64, l: f64) -> (u8, u8, u8) {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let hp = h * 6.0;
    let x = c * (1.0 - (hp % 2.0 - 1.0).abs());
    let (r, g, b) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let to = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    (to(r), to(g), to(b))
}

/// Smallest range holding every finite value (padded by `pad` of its width; a single value gets
/// a width of its own magnitude).
fn bounds<'a>(values: impl Iterator<Item = &'a f64>, pad: f64) -> Option<Range<f64>> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return None;
    }
    let mut width = hi - lo;
    if width <= f64::EPSILON * hi.abs().max(lo.abs()) {
        width = if hi.abs() > 0.0 { hi.abs() } else { 1.0 };
        return Some(lo - 0.5 * width..hi + 0.5 * width);
    }
    width *= pad;
    Some(lo - width..hi + width)
}

/// Positive finite range for a log axis (one decade each side of a single value).
fn log_bounds<'a>(values: impl Iterator<Item = &'a f64>) -> Option<Range<f64>> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in values.filter(|v| v.is_finite() && **v > 0.0) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return None;
    }
    if hi <= lo {
        return Some(lo / 10.0..hi * 10.0);
    }
    Some(lo / 1.2..hi * 1.2)
}

/// A length unit for values up to `max_abs` metres: (scale to apply, unit name).
fn length_unit(max_abs: f64) -> (f64, &'static str) {
    if max_abs >= 1e-3 {
        (1e3, "mm")
    } else {
        (1e6, "µm")
    }
}

fn check_curves(path: &Path, curves: &[Curve]) -> Result<(), PlotError> {
    for c in curves {
        if c.x.len() != c.y.len() {
            return Err(PlotError::Shape {
                path: path.to_path_buf(),
                what: format!("curve {:?} y", c.label),
                got: c.y.len(),
                expected: c.x.len(),
            });
        }
    }
    Ok(())
}

fn finite_points(c: &Curve, sx: f64, sy: f64, log_x: bool, log_y: bool) -> Vec<(f64, f64)> {
    c.x.iter()
        .zip(&c.y)
        .filter(|(x, y)| {
            x.is_finite() && y.is_finite() && (!log_x || **x > 0.0) && (!log_y || **y > 0.0)
        })
        .map(|(x, y)| (x * sx, y * sy))
        .collect()
}

/// Draws labelled curves into a chart with the given axis ranges (linear or log).
#[allow(clippy::too_many_arguments)]
fn draw_curves<X, Y>(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
    scale: (f64, f64),
    log: (bool, bool),
    x_range: X,
    y_range: Y,
) -> Result<(), PlotError>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let err = draw_err(path);
    let n = curves.len();
    let every = n.div_ceil(MAX_LEGEND).max(1);
    let legend: Vec<(String, RGBColor)> = curves
        .iter()
        .enumerate()
        .filter(|(i, c)| !c.label.is_empty() && (i % every == 0 || *i == n - 1))
        .map(|(i, c)| (c.label.clone(), colour(i, n)))
        .collect();
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(&err)?;
    let (plot_area, legend_area) = if legend.is_empty() {
        (root.clone(), None)
    } else {
        let (a, b) = root.split_horizontally(SIZE.0 - LEGEND_WIDTH);
        (a, Some(b))
    };
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(title, ("sans-serif", 28))
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(85)
        .build_cartesian_2d(x_range, y_range)
        .map_err(&err)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .axis_desc_style(("sans-serif", 22))
        .label_style(("sans-serif", 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(&err)?;
    for (i, c) in curves.iter().enumerate() {
        let col = colour(i, n);
        let pts = finite_points(c, scale.0, scale.1, log.0, log.1);
        if pts.len() <= 30 {
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, col.filled())))
                .map_err(&err)?;
        }
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), col.stroke_width(2)))
            .map_err(&err)?;
    }
    if let Some(area) = legend_area {
        draw_legend(&area, &legend).map_err(&err)?;
    }
    root.present().map_err(&err)?;
    Ok(())
}

/// Width of the legend strip right of a chart, pixels.
const LEGEND_WIDTH: u32 = 190;

/// A legend as a column of (line sample, label) beside the chart, so it never hides a curve.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(String, RGBColor)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let top = 80;
    let step = 26;
    for (k, (label, col)) in entries.iter().enumerate() {
        let y = top + step * k as i32;
        area.draw(&PathElement::new([(8, y), (36, y)], col.stroke_width(3)))?;
        area.draw(&Text::new(
            label.clone(),
            (44, y - 9),
            ("sans-serif", 16).into_font().color(&BLACK),
        ))?;
    }
    Ok(())
}

/// Sheet shapes z(x): each curve's `x` and `y` (= z) in m, drawn in mm or µm.
pub fn plot_shapes(path: &Path, title: &str, curves: &[Curve]) -> Result<(), PlotError> {
    check_curves(path, curves)?;
    let empty = || PlotError::Empty {
        path: path.to_path_buf(),
        what: "the shapes".into(),
    };
    let xr = bounds(curves.iter().flat_map(|c| &c.x), 0.03).ok_or_else(empty)?;
    let yr = bounds(curves.iter().flat_map(|c| &c.y), 0.08).ok_or_else(empty)?;
    let max = [xr.start, xr.end, yr.start, yr.end]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let (s, unit) = length_unit(max);
    draw_curves(
        path,
        title,
        &format!("x ({unit})"),
        &format!("z ({unit})"),
        curves,
        (s, s),
        (false, false),
        xr.start * s..xr.end * s,
        yr.start * s..yr.end * s,
    )
}

/// Curves y(x) with caller-given axis labels (put the units in them), linear or log axes. Values
/// are drawn as given (no unit scaling).
#[allow(clippy::too_many_arguments)]
pub fn plot_lines(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
    log_x: bool,
    log_y: bool,
) -> Result<(), PlotError> {
    check_curves(path, curves)?;
    let empty = |axis: &str| PlotError::Empty {
        path: path.to_path_buf(),
        what: format!("the {axis} values"),
    };
    let xs = || curves.iter().flat_map(|c| &c.x);
    let ys = || curves.iter().flat_map(|c| &c.y);
    let xr = if log_x {
        log_bounds(xs())
    } else {
        bounds(xs(), 0.02)
    }
    .ok_or_else(|| empty("x"))?;
    let yr = if log_y {
        log_bounds(ys())
    } else {
        bounds(ys(), 0.05)
    }
    .ok_or_else(|| empty("y"))?;
    macro_rules! draw {
        ($xr:expr, $yr:expr) => {
            draw_curves(
                path,
                title,
                x_label,
                y_label,
                curves,
                (1.0, 1.0),
                (log_x, log_y),
                $xr,
                $yr,
            )
        };
    }
    match (log_x, log_y) {
        (false, false) => draw!(xr, yr),
        (true, false) => draw!(xr.log_scale(), yr),
        (false, true) => draw!(xr, yr.log_scale()),
        (true, true) => draw!(xr.log_scale(), yr.log_scale()),
    }
}

/// TWC polar plot (seed Fig. 8): each point is a vector of length `r` (m) at angle `phase` (rad),
/// drawn at (r cos phase, r sin phase) in mm or µm and joined in order; `circle_radius` (m), when
/// given, is drawn dashed (e.g. the equivalent radius R_e).
pub fn plot_polar(
    path: &Path,
    title: &str,
    points: &[(f64, f64)],
    circle_radius: Option<f64>,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|(r, p)| r.is_finite() && p.is_finite())
        .map(|&(r, p)| (r * p.cos(), r * p.sin()))
        .collect();
    if pts.is_empty() {
        return Err(PlotError::Empty {
            path: path.to_path_buf(),
            what: "the TWC vectors".into(),
        });
    }
    let mut max = pts
        .iter()
        .fold(0.0f64, |m, (x, y)| m.max(x.abs()).max(y.abs()));
    if let Some(rc) = circle_radius.filter(|r| r.is_finite()) {
        max = max.max(rc.abs());
    }
    if max == 0.0 {
        max = 1e-6;
    }
    let (s, unit) = length_unit(max);
    let lim = 1.15 * max * s;
    let root = BitMapBackend::new(path, (800, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(&err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 28))
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(80)
        .build_cartesian_2d(-lim..lim, -lim..lim)
        .map_err(&err)?;
    chart
        .configure_mesh()
        .x_desc(format!("R cos φ ({unit})"))
        .y_desc(format!("R sin φ ({unit})"))
        .axis_desc_style(("sans-serif", 22))
        .label_style(("sans-serif", 17))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(&err)?;
    let grey = RGBColor(120, 120, 120);
    chart
        .draw_series([
            PathElement::new([(-lim, 0.0), (lim, 0.0)], grey),
            PathElement::new([(0.0, -lim), (0.0, lim)], grey),
        ])
        .map_err(&err)?;
    let blue = RGBColor(31, 119, 180);
    let scaled: Vec<(f64, f64)> = pts.iter().map(|(x, y)| (x * s, y * s)).collect();
    chart
        .draw_series(
            scaled
                .iter()
                .map(|&p| PathElement::new([(0.0, 0.0), p], blue.mix(0.25).stroke_width(1))),
        )
        .map_err(&err)?;
    chart
        .draw_series(LineSeries::new(
            scaled.iter().copied(),
            blue.stroke_width(2),
        ))
        .map_err(&err)?
        .label("TWC vector per frame")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], blue.stroke_width(3)));
    chart
        .draw_series(scaled.iter().map(|&p| Circle::new(p, 4, blue.filled())))
        .map_err(&err)?;
    let red = RGBColor(214, 39, 40);
    chart
        .draw_series([Circle::new(scaled[0], 7, red.stroke_width(2))])
        .map_err(&err)?
        .label("first frame")
        .legend(move |(x, y)| Circle::new((x + 12, y), 6, red.stroke_width(2)));
    if let Some(rc) = circle_radius.filter(|r| r.is_finite() && *r > 0.0) {
        let n = 180;
        let ring: Vec<(f64, f64)> = (0..=n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                (rc * s * a.cos(), rc * s * a.sin())
            })
            .collect();
        let dark = RGBColor(60, 60, 60);
        chart
            .draw_series(
                ring.windows(2)
                    .step_by(2)
                    .map(|w| PathElement::new([w[0], w[1]], dark.stroke_width(2))),
            )
            .map_err(&err)?
            .label(format!("R = {} {unit}", significant(rc * s, 4)))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], dark.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(&err)?;
    root.present().map_err(&err)?;
    Ok(())
}

/// Colour map of `values[iy][ix]` over cell centres `x`, `y`, axes labelled "x" and "y"; see
/// [`plot_map_with_axes`] to name them.
pub fn plot_map(
    path: &Path,
    title: &str,
    x: &[f64],
    y: &[f64],
    values: &[Vec<f64>],
    units: &str,
) -> Result<(), PlotError> {
    plot_map_with_axes(path, title, "x", "y", x, y, values, units)
}

/// Colour map of `values[iy][ix]` over cell centres `x`, `y` (drawn as given), with a colour bar
/// labelled `units`. Non-finite cells are left white.
#[allow(clippy::too_many_arguments)]
pub fn plot_map_with_axes(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    x: &[f64],
    y: &[f64],
    values: &[Vec<f64>],
    units: &str,
) -> Result<(), PlotError> {
    let err = draw_err(path);
    if values.len() != y.len() {
        return Err(PlotError::Shape {
            path: path.to_path_buf(),
            what: "map rows".into(),
            got: values.len(),
            expected: y.len(),
        });
    }
    for (iy, row) in values.iter().enumerate() {
        if row.len() != x.len() {
            return Err(PlotError::Shape {
                path: path.to_path_buf(),
                what: format!("map row {iy}"),
                got: row.len(),
                expected: x.len(),
            });
        }
    }
    let empty = |what: &str| PlotError::Empty {
        path: path.to_path_buf(),
        what: what.into(),
    };
    let vr = bounds(values.iter().flatten(), 0.0).ok_or_else(|| empty("the map"))?;
    let xe = edges(x).ok_or_else(|| empty("the map's x"))?;
    let ye = edges(y).ok_or_else(|| empty("the map's y"))?;
    let root = BitMapBackend::new(path, SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(&err)?;
    let (main, bar) = root.split_horizontally(SIZE.0 - 150);
    let mut chart = ChartBuilder::on(&main)
        .caption(title, ("sans-serif", 28))
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(85)
        .build_cartesian_2d(xe[0]..xe[xe.len() - 1], ye[0]..ye[ye.len() - 1])
        .map_err(&err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .axis_desc_style(("sans-serif", 22))
        .label_style(("sans-serif", 17))
        .draw()
        .map_err(&err)?;
    let norm = |v: f64| (v - vr.start) / (vr.end - vr.start);
    chart
        .draw_series(values.iter().enumerate().flat_map(|(iy, row)| {
            let (xe, ye) = (&xe, &ye);
            row.iter()
                .enumerate()
                .filter(|(_, v)| v.is_finite())
                .map(move |(ix, &v)| {
                    Rectangle::new(
                        [(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])],
                        viridis(norm(v)).filled(),
                    )
                })
        }))
        .map_err(&err)?;
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(60)
        .margin_bottom(75)
        .margin_right(10)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..1.0, vr.clone())
        .map_err(&err)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(units)
        .axis_desc_style(("sans-serif", 20))
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(&err)?;
    let steps = 100;
    let dv = (vr.end - vr.start) / steps as f64;
    cb.draw_series((0..steps).map(|i| {
        let v0 = vr.start + i as f64 * dv;
        Rectangle::new(
            [(0.0, v0), (1.0, v0 + dv)],
            viridis(norm(v0 + 0.5 * dv)).filled(),
        )
    }))
    .map_err(&err)?;
    root.present().map_err(&err)?;
    Ok(())
}

/// `v` with `digits` significant digits, without an exponent for everyday magnitudes.
fn significant(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    format!("{v:.decimals$}")
}

/// Cell edges around sorted cell centres (half-way between neighbours).
fn edges(c: &[f64]) -> Option<Vec<f64>> {
    if c.is_empty() || c.iter().any(|v| !v.is_finite()) {
        return None;
    }
    if c.len() == 1 {
        let h = if c[0] == 0.0 { 0.5 } else { 0.5 * c[0].abs() };
        return Some(vec![c[0] - h, c[0] + h]);
    }
    let mut e = Vec::with_capacity(c.len() + 1);
    e.push(c[0] - 0.5 * (c[1] - c[0]));
    for w in c.windows(2) {
        e.push(0.5 * (w[0] + w[1]));
    }
    let n = c.len();
    e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
    Some(e)
}

/// Viridis colour map at `t` in [0, 1] (piecewise linear through 6 of its stops).
fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 6] = [
        (68, 1, 84),
        (65, 68, 135),
        (42, 120, 142),
        (34, 168, 132),
        (122, 209, 81),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = t * (STOPS.len() - 1) as f64;
    let i = (f.floor() as usize).min(STOPS.len() - 2);
    let u = f - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + u * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_pad_and_degenerate() {
        let r = bounds([1.0, 3.0, f64::NAN].iter(), 0.5).unwrap();
        assert_eq!((r.start, r.end), (0.0, 4.0));
        let r = bounds([2.0].iter(), 0.1).unwrap();
        assert_eq!((r.start, r.end), (1.0, 3.0));
        assert!(bounds([f64::NAN].iter(), 0.1).is_none());
    }

    #[test]
    fn edges_halfway() {
        assert_eq!(edges(&[0.0, 1.0, 3.0]).unwrap(), vec![-0.5, 0.5, 2.0, 4.0]);
    }

    #[test]
    fn significant_digits() {
        assert_eq!(significant(250.0, 4), "250.0");
        assert_eq!(significant(0.012345, 3), "0.0123");
        assert_eq!(significant(12345.0, 2), "12345");
    }

    #[test]
    fn viridis_ends() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
    }
}
