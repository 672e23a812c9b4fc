//! Frequency response of a driven sheet (`magsheet response`): one run per drive frequency to a
//! periodic state, the tip's harmonic at the drive frequency ([`crate::analysis::response`]),
//! and the resonance fitted to the amplitudes.
//!
//! Each frequency runs `periods` field periods from rest; the last period gives the harmonic,
//! the one before it the periodicity check: the relative change of the complex amplitude
//! A e^{i phi} between them, which decays like exp(-pi / Q) per period for a resonance of
//! quality Q. Above [`PERIODIC_TOLERANCE`] the point is flagged (more periods are needed).
use rayon::prelude::*;

use crate::analysis::response::{fit_resonance, harmonic, Harmonic, Resonance};
use crate::dynamics::driver::DynamicsError;
use crate::dynamics::scene_setup::{setup_from_scene, SceneSetupError};
use crate::names::Named;
use crate::scene::{FieldKind, Scene};

/// Relative change of the tip's complex amplitude between the last two periods above which a
/// point is reported as not periodic.
pub const PERIODIC_TOLERANCE: f64 = 1e-3;

/// Why a response could not be computed.
#[derive(thiserror::Error, Debug)]
pub enum ResponseError {
    #[error("{origin}: `magsheet response` drives the sheet with `[field] kind = \"oscillating\"` (got {kind})")]
    NotOscillating { origin: String, kind: &'static str },
    #[error("frequency {0} Hz: frequencies must be positive and finite")]
    BadFrequency(f64),
    #[error("need at least 2 periods per frequency (got {0}): the last is measured, the one before checks periodicity")]
    TooFewPeriods(f64),
    #[error("{frequency} Hz: {source}")]
    Setup {
        frequency: f64,
        #[source]
        source: SceneSetupError,
    },
    #[error("{frequency} Hz: {source}")]
    Run {
        frequency: f64,
        #[source]
        source: DynamicsError,
    },
}

/// One frequency's result.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponsePoint {
    /// Hz.
    pub frequency: f64,
    /// Tip displacement along z: amplitude (m) and phase against the field's sin (rad).
    pub tip: Harmonic,
    /// Relative change of the complex amplitude over the last period.
    pub periodic_change: f64,
    pub wall_s: f64,
    pub steps: u64,
}

/// A response curve and its fitted resonance.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    pub points: Vec<ResponsePoint>,
    /// None with fewer than 4 frequencies or no fit.
    pub resonance: Option<Resonance>,
    pub warnings: Vec<String>,
}

/// Runs `scene` (an oscillating field) at each frequency for `periods` periods, `jobs` at a time.
pub fn frequency_response(
    scene: &Scene,
    frequencies: &[f64],
    periods: f64,
    jobs: usize,
    interrupted: &(dyn Fn() -> bool + Sync),
) -> Result<Response, ResponseError> {
    let FieldKind::Oscillating { angle, .. } = scene.field.kind else {
        return Err(ResponseError::NotOscillating {
            origin: scene.origin.clone(),
            kind: scene.field.kind.name().name(),
        });
    };
    if let Some(&f) = frequencies.iter().find(|f| !(**f > 0.0 && f.is_finite())) {
        return Err(ResponseError::BadFrequency(f));
    }
    if periods.is_nan() || periods < 2.0 {
        return Err(ResponseError::TooFewPeriods(periods));
    }
    let run_one = |&frequency: &f64| response_point(scene, angle, frequency, periods, interrupted);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .expect("a thread pool of a few threads");
    let results: Vec<_> = pool.install(|| frequencies.par_iter().map(run_one).collect());
    let mut points = Vec::new();
    let mut warnings: Vec<String> = Vec::new();
    for r in results {
        let (p, w) = r?;
        for w in w {
            if !warnings.contains(&w) {
                warnings.push(w);
            }
        }
        if p.periodic_change > PERIODIC_TOLERANCE {
            warnings.push(format!(
                "{} Hz: not periodic after {periods} periods (tip amplitude changed by {:.1e} in \
                 the last period); use more --periods",
                p.frequency, p.periodic_change
            ));
        }
        points.push(p);
    }
    let f: Vec<f64> = points.iter().map(|p| p.frequency).collect();
    let a: Vec<f64> = points.iter().map(|p| p.tip.amplitude).collect();
    let resonance = fit_resonance(&f, &a);
    warnings.extend(resonance.and_then(|r| outside_warning(&r, &f)));
    Ok(Response {
        points,
        resonance,
        warnings,
    })
}

/// One frequency: the run from rest, the tip's harmonic over the last period and its change
/// from the period before; with the run's warnings.
fn response_point(
    scene: &Scene,
    angle: f64,
    frequency: f64,
    periods: f64,
    interrupted: &(dyn Fn() -> bool + Sync),
) -> Result<(ResponsePoint, Vec<String>), ResponseError> {
    let mut sc = scene.clone();
    sc.field.kind = FieldKind::Oscillating { angle, frequency };
    sc.solver.periods = periods.ceil();
    let (mut setup, warnings) =
        setup_from_scene(&sc).map_err(|source| ResponseError::Setup { frequency, source })?;
    setup.progress = false;
    let run = setup
        .run(&|| interrupted(), &mut |_| Ok(()))
        .map_err(|source| ResponseError::Run { frequency, source })?;
    let per = sc.solver.frames_per_period;
    let frames = &run.frames;
    let period = 1.0 / frequency;
    let take = |from: usize| -> Option<Harmonic> {
        let slice = frames.get(from..from + per)?;
        let times: Vec<f64> = slice.iter().map(|f| f.time).collect();
        let z: Vec<f64> = slice.iter().map(|f| *f.z.last().unwrap_or(&0.0)).collect();
        harmonic(&times, &z, period)
    };
    let last_start = frames.len().saturating_sub(per + 1);
    let (Some(tip), Some(prev)) = (take(last_start), take(last_start.saturating_sub(per))) else {
        return Err(ResponseError::TooFewPeriods(periods));
    };
    let c = |h: Harmonic| nalgebra::Complex::from_polar(h.amplitude, h.phase);
    let periodic_change = (c(tip) - c(prev)).norm() / tip.amplitude.max(1e-300);
    Ok((
        ResponsePoint {
            frequency,
            tip,
            periodic_change,
            wall_s: run.report.wall_s,
            steps: run.report.stats.steps as u64,
        },
        warnings,
    ))
}

/// A warning when the fitted resonance lies outside the frequencies `f` that were run.
fn outside_warning(r: &Resonance, f: &[f64]) -> Option<String> {
    let (lo, hi) = f
        .iter()
        .fold((f64::MAX, 0.0f64), |(l, h), &x| (l.min(x), h.max(x)));
    (r.frequency < lo || r.frequency > hi).then(|| {
        format!(
            "the fitted resonance {:.4e} Hz lies outside the frequencies run ({lo} to {hi} Hz)",
            r.frequency
        )
    })
}
