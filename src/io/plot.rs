//! Plots (plotters, system sans-serif font), each written as a PNG and, beside it, an SVG of the
//! same picture (`a.png` and `a.svg`): sheet shapes (seed Fig. 7), curves on linear or
//! logarithmic axes, the TWC polar plot (seed Fig. 8), colour maps, and GIF animations of the
//! sheet.
//!
//! Every axis is laid out by [`crate::io::axis`] (ticks at 1, 2, 5 x 10^k with clean labels).
//! Log axes are drawn as linear axes of log10 of the data with labels at the tick values, so one
//! coordinate type serves both. Inputs are in SI; shapes and polar plots are drawn in mm or µm
//! (chosen from the data) with the unit in the axis label. Non-finite points are left out; a plot
//! with no finite point is an error rather than an empty picture. Maps of a signed quantity use a
//! diverging colour map symmetric about zero (white = 0).
use std::ops::Range;
use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::axis::{max_abs, Ticks};

/// Picture size in pixels.
const SIZE: (u32, u32) = (1000, 700);
/// More curves than this share a legend entry every few curves.
const MAX_LEGEND: usize = 12;

/// One labelled curve (SI values). A curve with an empty label is a guide (e.g. a vertical
/// line marking an event): [`LineChart`] draws it under the labelled curves, without point
/// markers, and leaves it out of the legend.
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
    #[error(transparent)]
    Output(#[from] crate::io::output_error::OutputError),
}

fn draw_err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> PlotError + '_ {
    move |e| draw_error(path, e)
}

fn draw_error<E: std::fmt::Display>(path: &Path, e: E) -> PlotError {
    PlotError::Draw {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// A distinct colour for curve `i` of `n` (hue sweep, dark enough on white).
pub fn colour(i: usize, n: usize) -> RGBColor {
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

/// The SVG twin of a PNG path (`a.png` -> `a.svg`).
pub fn svg_path(png: &Path) -> PathBuf {
    png.with_extension("svg")
}

/// Result of drawing on a backend `DB`.
type Drawn<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Draws the picture `$body` (an expression using the drawing area `$root`) once into the PNG
/// `$path` and once into its SVG twin.
macro_rules! png_and_svg {
    ($path:expr, $size:expr, |$root:ident| $body:expr) => {{
        let png: &Path = $path;
        let svg = svg_path(png);
        // Plotters writes into the path it is given: never into a FIFO or a device.
        crate::io::output_file::check_regular_or_absent(png)?;
        crate::io::output_file::check_regular_or_absent(&svg)?;
        {
            let $root = BitMapBackend::new(png, $size).into_drawing_area();
            $body.map_err(draw_err(png))?;
            $root.present().map_err(draw_err(png))?;
        }
        {
            let $root = SVGBackend::new(&svg, $size).into_drawing_area();
            $body.map_err(draw_err(&svg))?;
            $root.present().map_err(draw_err(&svg))?;
        }
        Ok(())
    }};
}

/// One axis: its ticks and its range in plot coordinates (log10 of the values on a log axis).
#[derive(Debug, Clone)]
struct Axis {
    log: bool,
    ticks: Ticks,
    range: Range<f64>,
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

/// Plotters draws an [`Axis`]: bold grid lines and labels at the major ticks, light lines at
/// every tick, labels from [`Ticks::label`].
impl Ranged for Axis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let (lo, hi) = (self.range.start, self.range.end);
        let t = (value - lo) / (hi - lo);
        limit.0 + (t * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        let ticks = if hint.weight().allow_light_points() {
            self.ticks.all()
        } else {
            self.ticks.major.clone()
        };
        ticks.iter().map(|&v| self.at(v)).collect()
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

impl ValueFormatter<f64> for Axis {
    fn format_ext(&self, value: &f64) -> String {
        self.label(*value)
    }
}

impl Axis {
    /// An axis over `data` (values, not log10), with about `target` labels when linear.
    fn new(data: Range<f64>, log: bool, target: usize) -> Axis {
        if log {
            Axis {
                log,
                ticks: Ticks::log(&data),
                range: data.start.log10()..data.end.log10(),
            }
        } else {
            Axis {
                log,
                ticks: Ticks::linear(&data, target),
                range: data,
            }
        }
    }

    /// Plot coordinate of the value `v`.
    fn at(&self, v: f64) -> f64 {
        if self.log {
            v.log10()
        } else {
            v
        }
    }

    fn label(&self, p: f64) -> String {
        self.ticks.label(if self.log { 10f64.powf(p) } else { p })
    }
}

/// A chart with the house style on `area`: caption, axes from [`Axis`], optional grid.
#[allow(clippy::too_many_arguments)]
fn chart_on<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    title: Option<&str>,
    x: &Axis,
    y: &Axis,
    x_label: &str,
    y_label: &str,
    grid: bool,
) -> Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let mut builder = ChartBuilder::on(area);
    if let Some(t) = title {
        builder.caption(t, ("sans-serif", 28));
    }
    let mut chart = builder
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(85)
        .build_cartesian_2d(x.clone(), y.clone())?;
    let mut mesh = chart.configure_mesh();
    mesh.x_desc(x_label)
        .y_desc(y_label)
        .axis_desc_style(("sans-serif", 22))
        .label_style(("sans-serif", 17))
        .bold_line_style(RGBColor(200, 200, 200))
        .light_line_style(RGBColor(238, 238, 238));
    if !grid {
        mesh.disable_mesh();
    }
    mesh.draw()?;
    Ok(chart)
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

/// `range` widened about its centre to at least `span` (no change when already wider).
fn at_least(range: Range<f64>, span: f64) -> Range<f64> {
    let width = range.end - range.start;
    if span.is_nan() || width.is_nan() || span <= width {
        return range;
    }
    let c = 0.5 * (range.start + range.end);
    c - 0.5 * span..c + 0.5 * span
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

/// A figure of curves y(x): titles, axes, and what the legend says besides the curve names.
#[derive(Debug, Clone)]
pub struct LineChart<'a> {
    pub title: &'a str,
    /// Axis labels; put the units in them.
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub log_x: bool,
    pub log_y: bool,
    /// The linear y axis spans at least this fraction of the largest |y| (0: fit the data), so a
    /// nearly constant curve is drawn nearly flat instead of zooming into its last digits.
    pub min_y_span: f64,
    /// Lines of text under the legend, e.g. which curves coincide and why.
    pub notes: Vec<String>,
    /// One colour per curve (default: distinct colours).
    pub colours: Option<Vec<RGBColor>>,
    /// Factors applied to x and y before drawing (unit scaling).
    pub scale: (f64, f64),
    /// One unit of x as long as one unit of y on screen (a path in the plane): the axis of the
    /// smaller extent is widened about its centre. Linear axes only.
    pub equal_aspect: bool,
}

impl<'a> LineChart<'a> {
    /// Linear axes, distinct colours, no notes, no scaling.
    pub fn new(title: &'a str, x_label: &'a str, y_label: &'a str) -> Self {
        LineChart {
            title,
            x_label,
            y_label,
            log_x: false,
            log_y: false,
            min_y_span: 0.0,
            notes: Vec::new(),
            colours: None,
            scale: (1.0, 1.0),
            equal_aspect: false,
        }
    }

    /// The same chart with log (true) or linear axes.
    pub fn log(mut self, log_x: bool, log_y: bool) -> Self {
        self.log_x = log_x;
        self.log_y = log_y;
        self
    }

    /// Writes the curves to `path` (PNG) and its SVG twin.
    pub fn draw(&self, path: &Path, curves: &[Curve]) -> Result<(), PlotError> {
        let (x, y) = self.axes(path, curves)?;
        png_and_svg!(path, SIZE, |root| self.draw_on(&root, curves, &x, &y))
    }

    /// The axes of the curves (scaled, padded, with clean ticks); checks the curves.
    fn axes(&self, path: &Path, curves: &[Curve]) -> Result<(Axis, Axis), PlotError> {
        check_curves(path, curves)?;
        let empty = |axis: &str| PlotError::Empty {
            path: path.to_path_buf(),
            what: format!("the {axis} values"),
        };
        let (sx, sy) = self.scale;
        let xs: Vec<f64> = curves.iter().flat_map(|c| &c.x).map(|v| v * sx).collect();
        let ys: Vec<f64> = curves.iter().flat_map(|c| &c.y).map(|v| v * sy).collect();
        let xr = if self.log_x {
            log_bounds(xs.iter())
        } else {
            bounds(xs.iter(), 0.02)
        }
        .ok_or_else(|| empty("x"))?;
        let yr = if self.log_y {
            log_bounds(ys.iter())
        } else {
            bounds(ys.iter(), 0.05).map(|r| at_least(r, self.min_y_span * max_abs(ys.iter())))
        }
        .ok_or_else(|| empty("y"))?;
        Ok((Axis::new(xr, self.log_x, 8), Axis::new(yr, self.log_y, 7)))
    }

    fn draw_on<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        curves: &[Curve],
        x: &Axis,
        y: &Axis,
    ) -> Drawn<DB> {
        let n = curves.len();
        let colour_of = |i: usize| match &self.colours {
            Some(c) if c.len() == n => c[i],
            _ => colour(i, n),
        };
        let every = n.div_ceil(MAX_LEGEND).max(1);
        let legend: Vec<(String, RGBColor)> = curves
            .iter()
            .enumerate()
            .filter(|(i, c)| !c.label.is_empty() && (i % every == 0 || *i == n - 1))
            .map(|(i, c)| (c.label.clone(), colour_of(i)))
            .collect();
        root.fill(&WHITE)?;
        let (plot_area, legend_area) = if legend.is_empty() && self.notes.is_empty() {
            (root.clone(), None)
        } else {
            let (a, b) = root.split_horizontally(SIZE.0 - LEGEND_WIDTH);
            (a, Some(b))
        };
        let titled;
        let (area, title, x, y) = if self.equal_aspect && !x.log && !y.log {
            titled = plot_area.titled(self.title, ("sans-serif", 28))?;
            let (x, y) = equal_aspect_axes(&titled, x, y)?;
            (&titled, None, x, y)
        } else {
            (&plot_area, Some(self.title), x.clone(), y.clone())
        };
        let (x, y) = (&x, &y);
        let mut chart = chart_on(area, title, x, y, self.x_label, self.y_label, true)?;
        let (sx, sy) = self.scale;
        // Unlabelled curves are guides (e.g. event marks): drawn first, under the data, and
        // without point markers, so that they never hide a data point.
        let (guides, data): (Vec<_>, Vec<_>) = curves
            .iter()
            .enumerate()
            .partition(|(_, c)| c.label.is_empty());
        for (i, c) in guides.into_iter().chain(data) {
            let col = colour_of(i);
            let pts: Vec<(f64, f64)> = c
                .x
                .iter()
                .zip(&c.y)
                .map(|(a, b)| (a * sx, b * sy))
                .filter(|(a, b)| {
                    a.is_finite() && b.is_finite() && (!x.log || *a > 0.0) && (!y.log || *b > 0.0)
                })
                .map(|(a, b)| (x.at(a), y.at(b)))
                .collect();
            if pts.len() <= 30 && !c.label.is_empty() {
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, col.filled())))?;
            }
            let pixels: Vec<_> = pts.iter().map(|p| chart.backend_coord(p)).collect();
            for piece in unfolded_pieces(&pixels) {
                chart.draw_series(LineSeries::new(
                    pts[piece].iter().copied(),
                    col.stroke_width(2),
                ))?;
            }
        }
        if let Some(area) = legend_area {
            draw_legend(&area, &legend, &self.notes)?;
        }
        Ok(())
    }
}

/// Height of one panel of [`draw_stacked`], pixels.
const PANEL_HEIGHT: u32 = 450;

/// Several charts stacked top to bottom in one picture (`path`, PNG, and its SVG twin), each
/// drawn as [`LineChart::draw`] draws it alone: e.g. amplitude over phase against frequency.
pub fn draw_stacked(path: &Path, panels: &[(LineChart, Vec<Curve>)]) -> Result<(), PlotError> {
    let axes = panels
        .iter()
        .map(|(chart, curves)| chart.axes(path, curves))
        .collect::<Result<Vec<_>, _>>()?;
    let size = (SIZE.0, PANEL_HEIGHT * panels.len().max(1) as u32);
    png_and_svg!(path, size, |root| {
        let areas = root.split_evenly((panels.len().max(1), 1));
        panels
            .iter()
            .zip(&axes)
            .zip(&areas)
            .try_for_each(|(((chart, curves), (x, y)), area)| chart.draw_on(area, curves, x, y))
    })
}

/// The axes widened so that a unit of x and of y have the same length in pixels on the plotting
/// area `chart_on` builds on `area` (without a caption): the axis of the smaller extent per
/// pixel grows about its centre.
fn equal_aspect_axes<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    x: &Axis,
    y: &Axis,
) -> Result<(Axis, Axis), DrawingAreaErrorKind<DB::ErrorType>> {
    let probe = ChartBuilder::on(area)
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(85)
        .build_cartesian_2d(x.clone(), y.clone())?;
    let (w, h) = probe.plotting_area().dim_in_pixel();
    let (w, h) = (f64::from(w.max(1)), f64::from(h.max(1)));
    let widen = |r: &Range<f64>, span: f64| {
        let c = 0.5 * (r.start + r.end);
        (c - 0.5 * span)..(c + 0.5 * span)
    };
    let (dx, dy) = (x.range.end - x.range.start, y.range.end - y.range.start);
    Ok(if dx / w > dy / h {
        (x.clone(), Axis::new(widen(&y.range, dx * h / w), false, 7))
    } else {
        (Axis::new(widen(&x.range, dy * w / h), false, 8), y.clone())
    })
}

/// Index ranges of a polyline (in pixels) split wherever it turns back by more than 90 degrees,
/// consecutive pieces sharing the turning point. The bitmap backend fills a thick line as one
/// polygon, which leaves holes and miter spikes (beyond the data) where a dense, noisy curve
/// folds back on itself; drawn piece by piece, it is solid.
fn unfolded_pieces(pixels: &[(i32, i32)]) -> Vec<Range<usize>> {
    let mut pieces = Vec::new();
    let (mut start, mut last, mut dir) = (0, 0, None::<(i64, i64)>);
    for (i, p) in pixels.iter().enumerate().skip(1) {
        let d = (
            i64::from(p.0 - pixels[last].0),
            i64::from(p.1 - pixels[last].1),
        );
        if d == (0, 0) {
            continue;
        }
        if dir.is_some_and(|o| o.0 * d.0 + o.1 * d.1 < 0) {
            pieces.push(start..last + 1);
            start = last;
        }
        dir = Some(d);
        last = i;
    }
    if !pixels.is_empty() {
        pieces.push(start..pixels.len());
    }
    pieces
}

/// Width of the legend strip right of a chart, pixels.
const LEGEND_WIDTH: u32 = 230;
/// Characters per line of a legend note.
const NOTE_WIDTH: usize = 26;

/// A legend as a column of (line sample, label) beside the chart, so it never hides a curve,
/// followed by the notes, wrapped.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(String, RGBColor)],
    notes: &[String],
) -> Drawn<DB> {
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
    let mut y = top + step * entries.len() as i32 + 10;
    let grey = RGBColor(70, 70, 70);
    for note in notes {
        for line in wrap(note, NOTE_WIDTH) {
            area.draw(&Text::new(
                line,
                (8, y),
                ("sans-serif", 15).into_font().color(&grey),
            ))?;
            y += 19;
        }
        y += 8;
    }
    Ok(())
}

/// `text` broken at spaces into lines of at most `width` characters (longer words stay whole).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// Sheet shapes z(x): each curve's `x` and `y` (= z) in m, drawn in mm or µm.
pub fn plot_shapes(path: &Path, title: &str, curves: &[Curve]) -> Result<(), PlotError> {
    plot_shapes_coloured(path, title, curves, None, Vec::new())
}

/// Sheet shapes z(x) as [`plot_shapes`], with one colour per curve (e.g. by phase, see
/// [`phase_colour`]) and notes under the legend.
pub fn plot_shapes_coloured(
    path: &Path,
    title: &str,
    curves: &[Curve],
    colours: Option<Vec<RGBColor>>,
    notes: Vec<String>,
) -> Result<(), PlotError> {
    check_curves(path, curves)?;
    let max = max_abs(curves.iter().flat_map(|c| c.x.iter().chain(&c.y)));
    if max.is_nan() || max <= 0.0 {
        return Err(PlotError::Empty {
            path: path.to_path_buf(),
            what: "the shapes".into(),
        });
    }
    let (s, unit) = length_unit(max);
    let (xl, yl) = (format!("x ({unit})"), format!("z ({unit})"));
    LineChart {
        colours,
        notes,
        scale: (s, s),
        ..LineChart::new(title, &xl, &yl)
    }
    .draw(path, curves)
}

/// Curves y(x) with caller-given axis labels (put the units in them), linear or log axes. Values
/// are drawn as given (no unit scaling); see [`LineChart`] for more control.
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
    LineChart::new(title, x_label, y_label)
        .log(log_x, log_y)
        .draw(path, curves)
}

/// A cyclic colour for a phase `t` in periods (0 and 1 give the same colour).
pub fn phase_colour(t: f64) -> RGBColor {
    let (r, g, b) = hsl_to_rgb(t.rem_euclid(1.0), 0.75, 0.45);
    RGBColor(r, g, b)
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
    let axis = Axis::new(-lim..lim, false, 6);
    let scaled: Vec<(f64, f64)> = pts.iter().map(|(x, y)| (x * s, y * s)).collect();
    let radius = circle_radius
        .filter(|r| r.is_finite() && *r > 0.0)
        .map(|r| r * s);
    png_and_svg!(path, (800, 800), |root| draw_polar_on(
        &root, title, &axis, unit, &scaled, radius
    ))
}

fn draw_polar_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    axis: &Axis,
    unit: &str,
    scaled: &[(f64, f64)],
    radius: Option<f64>,
) -> Drawn<DB> {
    root.fill(&WHITE)?;
    let mut chart = chart_on(
        root,
        Some(title),
        axis,
        axis,
        &format!("R cos φ ({unit})"),
        &format!("R sin φ ({unit})"),
        true,
    )?;
    let lim = axis.range.end;
    let grey = RGBColor(120, 120, 120);
    chart.draw_series([
        PathElement::new([(-lim, 0.0), (lim, 0.0)], grey),
        PathElement::new([(0.0, -lim), (0.0, lim)], grey),
    ])?;
    let blue = RGBColor(31, 119, 180);
    chart.draw_series(
        scaled
            .iter()
            .map(|&p| PathElement::new([(0.0, 0.0), p], blue.mix(0.25).stroke_width(1))),
    )?;
    chart
        .draw_series(LineSeries::new(
            scaled.iter().copied(),
            blue.stroke_width(2),
        ))?
        .label("TWC vector per frame")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], blue.stroke_width(3)));
    chart.draw_series(scaled.iter().map(|&p| Circle::new(p, 4, blue.filled())))?;
    let red = RGBColor(214, 39, 40);
    chart
        .draw_series([Circle::new(scaled[0], 7, red.stroke_width(2))])?
        .label("first frame")
        .legend(move |(x, y)| Circle::new((x + 12, y), 6, red.stroke_width(2)));
    if let Some(rc) = radius {
        let n = 180;
        let ring: Vec<(f64, f64)> = (0..=n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                (rc * a.cos(), rc * a.sin())
            })
            .collect();
        let dark = RGBColor(60, 60, 60);
        chart
            .draw_series(
                ring.windows(2)
                    .step_by(2)
                    .map(|w| PathElement::new([w[0], w[1]], dark.stroke_width(2))),
            )?
            .label(format!("R = {} {unit}", significant(rc, 4)))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], dark.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

/// A colour map figure: titles, the unit of the values, and whether x and y share one scale.
#[derive(Debug, Clone)]
pub struct MapChart<'a> {
    pub title: &'a str,
    pub x_label: &'a str,
    pub y_label: &'a str,
    /// Label of the colour bar (the values' unit).
    pub units: &'a str,
    /// One unit of x as long on the picture as one of y (for maps of a plane).
    pub equal_aspect: bool,
    /// The values are a signed quantity (a velocity component): the diverging map about 0
    /// even when the data have one sign, so that two pictures of opposite flows read alike.
    pub signed: bool,
}

/// Colour map of `values[iy][ix]` over cell centres `x`, `y`, axes labelled "x" and "y".
pub fn plot_map(
    path: &Path,
    title: &str,
    x: &[f64],
    y: &[f64],
    values: &[Vec<f64>],
    units: &str,
) -> Result<(), PlotError> {
    MapChart {
        title,
        x_label: "x",
        y_label: "y",
        units,
        equal_aspect: false,
        signed: false,
    }
    .draw(path, x, y, values)
}

impl MapChart<'_> {
    /// Writes the map of `values[iy][ix]` over cell centres `x`, `y` (drawn as given) with a
    /// colour bar to `path` (PNG) and its SVG twin. Non-finite cells are left white. Values of
    /// both signs use a diverging map about 0; others viridis.
    pub fn draw(
        &self,
        path: &Path,
        x: &[f64],
        y: &[f64],
        values: &[Vec<f64>],
    ) -> Result<(), PlotError> {
        let cells = self.cells(path, x, y, values)?;
        png_and_svg!(path, SIZE, |root| self.draw_on(&root, &cells, &[], &[]))
    }

    /// The map of `values` (as [`MapChart::draw`]) with velocity arrows and polylines drawn over
    /// it ([`Quiver`]).
    pub fn draw_with_arrows(
        &self,
        path: &Path,
        x: &[f64],
        y: &[f64],
        values: &[Vec<f64>],
        quiver: &Quiver,
    ) -> Result<(), PlotError> {
        let cells = self.cells(path, x, y, values)?;
        let arrows = quiver.arrows();
        png_and_svg!(path, SIZE, |root| self.draw_on(
            &root,
            &cells,
            &arrows,
            &quiver.lines
        ))
    }

    fn cells<'v>(
        &self,
        path: &Path,
        x: &[f64],
        y: &[f64],
        values: &'v [Vec<f64>],
    ) -> Result<Cells<'v>, PlotError> {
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
        let mut vr = bounds(values.iter().flatten(), 0.0).ok_or_else(|| empty("the map"))?;
        let signed = self.signed || (vr.start < 0.0 && vr.end > 0.0);
        if signed {
            let m = vr.start.abs().max(vr.end.abs());
            vr = -m..m;
        }
        let xe = edges(x).ok_or_else(|| empty("the map's x"))?;
        let ye = edges(y).ok_or_else(|| empty("the map's y"))?;
        Ok(Cells {
            xe,
            ye,
            values,
            vr,
            signed,
        })
    }

    fn draw_on<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        c: &Cells,
        arrows: &[[(f64, f64); 2]],
        lines: &[Vec<(f64, f64)>],
    ) -> Drawn<DB> {
        root.fill(&WHITE)?;
        let (main, bar) = root.split_horizontally(SIZE.0 - 150);
        let main = main.titled(self.title, ("sans-serif", 28))?;
        let (xe, ye) = (&c.xe, &c.ye);
        let x = Axis::new(xe[0]..xe[xe.len() - 1], false, 8);
        let y = Axis::new(ye[0]..ye[ye.len() - 1], false, 7);
        let main = if self.equal_aspect {
            equal_aspect_area(main, &x, &y)?
        } else {
            main
        };
        let mut chart = chart_on(&main, None, &x, &y, self.x_label, self.y_label, false)?;
        let colour_at = |v: f64| {
            let t = (v - c.vr.start) / (c.vr.end - c.vr.start);
            if c.signed {
                diverging(t)
            } else {
                viridis(t)
            }
        };
        chart.draw_series(c.values.iter().enumerate().flat_map(|(iy, row)| {
            row.iter()
                .enumerate()
                .filter(|(_, v)| v.is_finite())
                .map(move |(ix, &v)| {
                    Rectangle::new(
                        [(xe[ix], ye[iy]), (xe[ix + 1], ye[iy + 1])],
                        colour_at(v).filled(),
                    )
                })
        }))?;
        for l in lines {
            chart.draw_series(std::iter::once(PathElement::new(
                l.clone(),
                BLACK.stroke_width(3),
            )))?;
        }
        for [tail, head] in arrows {
            // The shaft and a head of two strokes at +-25 deg, a third of the arrow long (in
            // pixels, so that the head looks the same on any aspect).
            let (p0, p1) = (chart.backend_coord(tail), chart.backend_coord(head));
            let (dx, dy) = ((p1.0 - p0.0) as f64, (p1.1 - p0.1) as f64);
            let len = dx.hypot(dy);
            let style = BLACK.stroke_width(1);
            chart
                .plotting_area()
                .draw(&PathElement::new(vec![*tail, *head], style))?;
            if len >= 3.0 {
                let (ux, uy) = (dx / len, dy / len);
                let h = (len / 3.0).min(8.0);
                for a in [0.44f64, -0.44] {
                    let (c, s) = (a.cos(), a.sin());
                    let bx = p1.0 as f64 - h * (ux * c - uy * s);
                    let by = p1.1 as f64 - h * (ux * s + uy * c);
                    root.draw(&PathElement::new(
                        vec![p1, (bx.round() as i32, by.round() as i32)],
                        style,
                    ))?;
                }
            }
        }
        let bar_axis = Axis::new(c.vr.clone(), false, 7);
        // The bar spans the map's height (an equal-aspect map is shorter than the picture).
        let (_, rows) = chart.plotting_area().get_pixel_range();
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(rows.start.max(0))
            .margin_bottom((SIZE.1 as i32 - rows.end).max(0))
            .margin_right(10)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..1.0, bar_axis)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(self.units)
            .axis_desc_style(("sans-serif", 20))
            .label_style(("sans-serif", 15))
            .draw()?;
        let steps = 100;
        let dv = (c.vr.end - c.vr.start) / steps as f64;
        cb.draw_series((0..steps).map(|i| {
            let v0 = c.vr.start + i as f64 * dv;
            Rectangle::new(
                [(0.0, v0), (1.0, v0 + dv)],
                colour_at(v0 + 0.5 * dv).filled(),
            )
        }))?;
        Ok(())
    }
}

/// `area` shrunk (centred) so that a chart of `x` against `y` on it has the data's aspect in
/// pixels: one metre as long along x as along z.
fn equal_aspect_area<DB: DrawingBackend>(
    area: DrawingArea<DB, Shift>,
    x: &Axis,
    y: &Axis,
) -> Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    let probe = ChartBuilder::on(&area)
        .margin(20)
        .x_label_area_size(55)
        .y_label_area_size(85)
        .build_cartesian_2d(x.clone(), y.clone())?;
    let (w, h) = probe.plotting_area().dim_in_pixel();
    let (dx, dy) = (x.range.end - x.range.start, y.range.end - y.range.start);
    let (w, h) = (w as f64, h as f64);
    Ok(if dx / dy > w / h {
        let cut = (h - w * dy / dx).max(0.0) / 2.0;
        area.margin(cut as i32, cut as i32, 0, 0)
    } else {
        let cut = (w - h * dx / dy).max(0.0) / 2.0;
        area.margin(0, 0, cut as i32, cut as i32)
    })
}

/// Velocity arrows and lines drawn over a map ([`MapChart::draw_with_arrows`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Quiver {
    /// Arrow tails (plot coordinates).
    pub at: Vec<(f64, f64)>,
    /// Arrow vectors (any unit: they are scaled so that the longest is `max_length` long).
    pub vector: Vec<(f64, f64)>,
    /// Length of the longest arrow in plot coordinates.
    pub max_length: f64,
    /// Polylines (plot coordinates), e.g. the sheet.
    pub lines: Vec<Vec<(f64, f64)>>,
}

impl Quiver {
    /// (tail, head) of each finite arrow.
    fn arrows(&self) -> Vec<[(f64, f64); 2]> {
        let big = self
            .vector
            .iter()
            .map(|v| v.0.hypot(v.1))
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        if big.is_nan() || big <= 0.0 {
            return Vec::new();
        }
        let k = self.max_length / big;
        self.at
            .iter()
            .zip(&self.vector)
            .filter(|(_, v)| v.0.is_finite() && v.1.is_finite())
            .map(|(p, v)| [*p, (p.0 + k * v.0, p.1 + k * v.1)])
            .collect()
    }
}

/// The cells of a map: edges, values and the colour range.
struct Cells<'a> {
    xe: Vec<f64>,
    ye: Vec<f64>,
    values: &'a [Vec<f64>],
    vr: Range<f64>,
    signed: bool,
}

/// One picture of an animation of the sheet: its nodes (m) and the applied field.
#[derive(Debug, Clone, PartialEq)]
pub struct SheetFrame {
    pub time: f64,
    pub x: Vec<f64>,
    pub z: Vec<f64>,
    /// Direction of the applied field, rad from +x towards +z.
    pub field_angle: f64,
}

/// Pixel size of an animation.
const ANIMATION_SIZE: (u32, u32) = (640, 360);

/// Animated GIF (plotters' GIF backend, `gif` crate encoder) of the sheet in `frames`, one
/// picture per frame, `delay_ms` apart, on fixed axes in mm or µm holding every frame, with the
/// applied field drawn as an arrow in the top-left corner and the time in the title.
pub fn animate_sheet(
    path: &Path,
    title: &str,
    frames: &[SheetFrame],
    delay_ms: u32,
) -> Result<(), PlotError> {
    let empty = || PlotError::Empty {
        path: path.to_path_buf(),
        what: "the animation frames".into(),
    };
    let xr = bounds(frames.iter().flat_map(|f| &f.x), 0.04).ok_or_else(empty)?;
    let zr = bounds(frames.iter().flat_map(|f| &f.z), 0.1).ok_or_else(empty)?;
    let max = [xr.start, xr.end, zr.start, zr.end]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let (s, unit) = length_unit(max);
    // Room above the sheet for the field arrow: z spans at least a quarter of x.
    let zr = at_least(zr.start * s..zr.end * s, 0.25 * (xr.end - xr.start) * s);
    let x = Axis::new(xr.start * s..xr.end * s, false, 8);
    let z = Axis::new(zr, false, 5);
    crate::io::output_file::check_regular_or_absent(path)?;
    let root = BitMapBackend::gif(path, ANIMATION_SIZE, delay_ms)
        .map_err(|e| draw_error(path, e))?
        .into_drawing_area();
    let (xl, zl) = (format!("x ({unit})"), format!("z ({unit})"));
    for f in frames {
        root.fill(&WHITE).map_err(|e| draw_error(path, e))?;
        let caption = format!("{title}   t = {}", time_text(f.time));
        let mut chart = ChartBuilder::on(&root)
            .caption(caption, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x.clone(), z.clone())
            .map_err(|e| draw_error(path, e))?;
        chart
            .configure_mesh()
            .x_desc(xl.as_str())
            .y_desc(zl.as_str())
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15))
            .bold_line_style(RGBColor(215, 215, 215))
            .light_line_style(RGBColor(242, 242, 242))
            .draw()
            .map_err(|e| draw_error(path, e))?;
        let pts: Vec<(f64, f64)> =
            f.x.iter()
                .zip(&f.z)
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .map(|(a, b)| (a * s, b * s))
                .collect();
        let blue = RGBColor(31, 119, 180);
        chart
            .draw_series(LineSeries::new(pts, blue.stroke_width(4)))
            .map_err(|e| draw_error(path, e))?;
        // The field arrow, in pixels so that its angle is the true angle whatever the aspect.
        let area = chart.plotting_area().strip_coord_spec();
        let (cx, cy, len) = (48.0, 48.0, 34.0);
        let (ux, uy) = (f.field_angle.cos(), -f.field_angle.sin());
        let tip = (cx + len * ux, cy + len * uy);
        let tail = (cx - len * ux, cy - len * uy);
        let px = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
        let red = RGBColor(214, 39, 40);
        area.draw(&Circle::new(
            px((cx, cy)),
            (len + 6.0) as i32,
            RGBColor(225, 225, 225),
        ))
        .map_err(|e| draw_error(path, e))?;
        area.draw(&PathElement::new([px(tail), px(tip)], red.stroke_width(3)))
            .map_err(|e| draw_error(path, e))?;
        let head = |side: f64| {
            let a = std::f64::consts::PI * (1.0 - 0.15 * side);
            let (hx, hy) = (ux * a.cos() - uy * a.sin(), ux * a.sin() + uy * a.cos());
            px((tip.0 + 12.0 * hx, tip.1 + 12.0 * hy))
        };
        area.draw(&Polygon::new(
            vec![px(tip), head(1.0), head(-1.0)],
            red.filled(),
        ))
        .map_err(|e| draw_error(path, e))?;
        area.draw(&Text::new(
            "B",
            px((cx + len + 10.0, cy - 8.0)),
            ("sans-serif", 16).into_font().color(&red),
        ))
        .map_err(|e| draw_error(path, e))?;
        root.present().map_err(|e| draw_error(path, e))?;
    }
    Ok(())
}

/// A time in s or ms with 4 significant digits.
fn time_text(t: f64) -> String {
    if t.abs() < 1.0 && t != 0.0 {
        format!("{} ms", significant(t * 1e3, 4))
    } else {
        format!("{} s", significant(t, 4))
    }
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
    interpolate(&STOPS, t)
}

/// Diverging map (ColorBrewer RdBu, reversed) at `t` in [0, 1]: blue at 0, white at 1/2, red
/// at 1.
fn diverging(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 7] = [
        (33, 102, 172),
        (103, 169, 207),
        (209, 229, 240),
        (247, 247, 247),
        (253, 219, 199),
        (239, 138, 98),
        (178, 24, 43),
    ];
    interpolate(&STOPS, t)
}

/// Piecewise-linear colour through `stops` at `t` in [0, 1] (NaN: the first stop).
fn interpolate(stops: &[(u8, u8, u8)], t: f64) -> RGBColor {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let f = t * (stops.len() - 1) as f64;
    let i = (f.floor() as usize).min(stops.len() - 2);
    let u = f - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + u * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (stops[i], stops[i + 1]);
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
    fn diverging_is_white_at_zero() {
        assert_eq!(diverging(0.5), RGBColor(247, 247, 247));
        assert_eq!(diverging(0.0), RGBColor(33, 102, 172));
    }

    #[test]
    fn wraps_at_spaces() {
        assert_eq!(wrap("a bb ccc dddd", 6), ["a bb", "ccc", "dddd"]);
    }

    #[test]
    fn equal_aspect_draws_a_unit_of_x_as_long_as_a_unit_of_y() {
        let dir = tempfile::tempdir().unwrap();
        let png = dir.path().join("aspect.png");
        // A 3 x 1 rectangle: drawn with equal aspect, 3 times as wide as tall in pixels.
        let rect = Curve {
            label: "rectangle".into(),
            x: vec![0.0, 3.0, 3.0, 0.0, 0.0],
            y: vec![0.0, 0.0, 1.0, 1.0, 0.0],
        };
        let blue = RGBColor(31, 119, 180);
        let extent = |equal_aspect: bool| {
            LineChart {
                colours: Some(vec![blue]),
                equal_aspect,
                ..LineChart::new("aspect", "x (m)", "y (m)")
            }
            .draw(&png, std::slice::from_ref(&rect))
            .unwrap();
            let svg = std::fs::read_to_string(svg_path(&png)).unwrap();
            let (mut xs, mut ys) = (Vec::new(), Vec::new());
            for line in svg.split("<polyline").skip(1) {
                if !line.contains("stroke=\"#1F77B4\"") {
                    continue;
                }
                let points = line.split("points=\"").nth(1).unwrap();
                let points: Vec<&str> = points
                    .split('"')
                    .next()
                    .unwrap()
                    .split_whitespace()
                    .collect();
                // The legend's sample line has two points; the rectangle five.
                if points.len() < 5 {
                    continue;
                }
                for pair in points {
                    let (x, y) = pair.split_once(',').unwrap();
                    xs.push(x.parse::<f64>().unwrap());
                    ys.push(y.parse::<f64>().unwrap());
                }
            }
            let span = |v: &[f64]| {
                v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                    - v.iter().cloned().fold(f64::INFINITY, f64::min)
            };
            span(&xs) / span(&ys)
        };
        let ratio = extent(true);
        // One pixel of rounding on a side of about 150 pixels.
        assert!(
            (ratio / 3.0 - 1.0).abs() < 0.02,
            "pixel aspect {ratio}, want 3"
        );
        // Without it the rectangle fills the plot and is far from 3:1 (the test can fail).
        assert!((extent(false) / 3.0 - 1.0).abs() > 0.2);
    }

    #[test]
    fn guides_are_drawn_under_the_data_without_markers() {
        let dir = tempfile::tempdir().unwrap();
        let png = dir.path().join("marks.png");
        let (blue, grey) = (RGBColor(31, 119, 180), RGBColor(150, 150, 150));
        let data = Curve {
            label: "data".into(),
            x: vec![0.0, 1.0, 2.0],
            y: vec![0.0, 1.0, 0.0],
        };
        let mark = Curve {
            label: String::new(),
            x: vec![1.0, 1.0],
            y: vec![0.0, 1.0],
        };
        LineChart {
            colours: Some(vec![blue, grey]),
            ..LineChart::new("marks", "x", "y")
        }
        .draw(&png, &[data, mark])
        .unwrap();
        let svg = std::fs::read_to_string(svg_path(&png)).unwrap();
        let first = |what: &str| {
            svg.find(what)
                .unwrap_or_else(|| panic!("{what} in the SVG"))
        };
        assert!(first("stroke=\"#969696\"") < first("stroke=\"#1F77B4\""));
        assert_eq!(
            svg.matches("<circle").count(),
            3,
            "markers on the data only"
        );
    }

    #[test]
    fn polylines_split_where_they_fold_back() {
        // Right, right, back left (fold), left, a repeated pixel, then up (a right angle: kept).
        let px = [(0, 0), (5, 0), (9, 1), (4, 1), (2, 1), (2, 1), (2, -6)];
        assert_eq!(unfolded_pieces(&px), vec![0..3, 2..7]);
        assert_eq!(unfolded_pieces(&[(1, 1)]), vec![0..1]);
        assert!(unfolded_pieces(&[]).is_empty());
    }

    #[test]
    fn viridis_ends() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
    }
}
