//! Mesh and tolerance convergence of a dynamics scene: error against wall time.
//!
//! Error measure: the centreline at the end time (after `periods` field periods), max over the
//! shared nodes of |r_k - r_ref(s_k)| / L. Element series N = N_0/8 .. N_0 (N_0 the scene's
//! elements rounded to a power of two times 8) at rtol 1e-9, against a reference at 4 N_0 and
//! rtol 1e-10 (its nodes contain every coarser mesh's nodes); tolerance series rtol = 1e-3 ..
//! 1e-7 at N_0/2, against N_0/2 at rtol 1e-10 (time-integration error only). Observed orders are
//! least-squares slopes of log(error) against log(h) and log(rtol).
use std::time::Instant;

use crate::dynamics::integrate::{DynamicsError, FrameRecord};
use crate::dynamics::scene_setup::{setup_from_scene, SceneSetupError};
use crate::scene::Scene;

/// One run of the study.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ConvergenceRow {
    /// "elements" or "rtol".
    pub series: &'static str,
    pub elements: usize,
    pub rtol: f64,
    /// Relative end-shape error (see the module doc).
    pub error: f64,
    pub wall_s: f64,
    pub steps: i64,
}

/// The study's result.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ConvergenceStudy {
    pub rows: Vec<ConvergenceRow>,
    /// Observed order in the element size h.
    pub order_elements: f64,
    /// Observed order in rtol.
    pub order_rtol: f64,
    pub reference_elements: usize,
    pub periods: f64,
}

#[derive(thiserror::Error, Debug)]
pub enum ConvergenceError {
    #[error(transparent)]
    Setup(#[from] SceneSetupError),
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
}

fn end_frame(
    scene: &Scene,
    elements: usize,
    rtol: f64,
    periods: f64,
    interrupted: &dyn Fn() -> bool,
) -> Result<(FrameRecord, f64, i64), ConvergenceError> {
    let mut sc = scene.clone();
    sc.solver.elements = elements;
    sc.solver.rtol = rtol;
    sc.solver.atol = rtol * 1e-4 * sc.sheet.length;
    sc.solver.periods = periods;
    sc.solver.frames_per_period = 1;
    let (mut setup, _) = setup_from_scene(&sc)?;
    setup.progress = false;
    let start = Instant::now();
    let run = setup.run(interrupted, &mut |_| Ok(()))?;
    let wall = start.elapsed().as_secs_f64();
    Ok((
        run.frames.last().cloned().expect("frames"),
        wall,
        run.report.stats.steps,
    ))
}

fn error(coarse: &FrameRecord, fine: &FrameRecord, length: f64) -> f64 {
    let nc = coarse.x.len() - 1;
    let nf = fine.x.len() - 1;
    let stride = nf / nc;
    (0..=nc)
        .map(|k| {
            let (dx, dz) = (
                coarse.x[k] - fine.x[k * stride],
                coarse.z[k] - fine.z[k * stride],
            );
            (dx * dx + dz * dz).sqrt()
        })
        .fold(0.0, f64::max)
        / length
}

/// Least-squares slope of log(y) against log(x).
pub fn log_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.max(1e-300).ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let num: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let den: f64 = lx.iter().map(|a| (a - mx).powi(2)).sum();
    num / den
}

/// Runs the study on `scene` over `periods` field periods.
pub fn study(
    scene: &Scene,
    periods: f64,
    interrupted: &dyn Fn() -> bool,
) -> Result<ConvergenceStudy, ConvergenceError> {
    let n0 = (scene.solver.elements.max(16) as f64 / 8.0)
        .log2()
        .round()
        .exp2() as usize
        * 8;
    let length = scene.sheet.length;
    let (reference, _, _) = end_frame(scene, 4 * n0, 1e-10, periods, interrupted)?;
    let mut rows = Vec::new();
    let mut h = Vec::new();
    let mut e = Vec::new();
    for n in [n0 / 8, n0 / 4, n0 / 2, n0] {
        let (f, wall, steps) = end_frame(scene, n, 1e-9, periods, interrupted)?;
        let err = error(&f, &reference, length);
        h.push(length / n as f64);
        e.push(err);
        rows.push(ConvergenceRow {
            series: "elements",
            elements: n,
            rtol: 1e-9,
            error: err,
            wall_s: wall,
            steps,
        });
    }
    let nt = n0 / 2;
    let (tight, _, _) = end_frame(scene, nt, 1e-10, periods, interrupted)?;
    let mut tols = Vec::new();
    let mut et = Vec::new();
    for rtol in [1e-3, 1e-4, 1e-5, 1e-6, 1e-7] {
        let (f, wall, steps) = end_frame(scene, nt, rtol, periods, interrupted)?;
        let err = error(&f, &tight, length);
        tols.push(rtol);
        et.push(err);
        rows.push(ConvergenceRow {
            series: "rtol",
            elements: nt,
            rtol,
            error: err,
            wall_s: wall,
            steps,
        });
    }
    Ok(ConvergenceStudy {
        rows,
        order_elements: log_slope(&h, &e),
        order_rtol: log_slope(&tols, &et),
        reference_elements: 4 * n0,
        periods,
    })
}
