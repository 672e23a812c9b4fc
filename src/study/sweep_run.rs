//! Running the points of a sweep in parallel (rayon): one dynamics run per point, built inside
//! its task (the IDA handle is not `Send`), a failing point recorded with its error text while
//! the others go on, a progress bar with ETA on stderr ([`Bar`]).
//!
//! Each point is run exactly like `magsheet run` on its scene ([`setup_from_scene`],
//! [`DynamicsSetup::run`], [`summarize_run`]); its swim speed is the mean speed along the
//! sheet's axis over the last field period, the thrust the mean force on a fixed frame over the
//! last period, and `periodic_from_period` the first period from which the motion repeated (see
//! [`crate::analysis::swim`]; `null` means the run was too short to become periodic).
//!
//! [`DynamicsSetup::run`]: crate::dynamics::setup::DynamicsSetup::run
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use rayon::prelude::*;

use crate::assemble::dynamics_setup::setup_from_scene;
use crate::dynamics::time_scales::failure_advice;
use crate::error_chain;
use crate::progress::Bar;
use crate::results::sweep::PointOutcome;
use crate::run::summary::summarize_run;
use crate::scene::sweep_spec::SweepPoint;
use crate::scene::Scene;

/// Runs one point's scene (no progress output); never panics on a failing run.
pub fn run_point(
    point: &SweepPoint,
    scene: &Scene,
    interrupted: &(dyn Fn() -> bool + Sync),
) -> PointOutcome {
    let start = Instant::now();
    let mut out = PointOutcome {
        index: point.index,
        values: point.values_json(),
        swim_speed_m_s: None,
        thrust_n: None,
        error: None,
        frequency_hz: scene.field.kind.frequency(),
        viscosity_m2_s: scene.environment.viscosity,
        dynamic_viscosity_pa_s: scene.environment.dynamic_viscosity(),
        periodic_from_period: None,
        r_nor: None,
        steps: None,
        wall_s: 0.0,
        warnings: Vec::new(),
    };
    let mut advice = None;
    let result = (|| -> Result<(), Box<dyn std::error::Error>> {
        let (mut setup, warnings) = setup_from_scene(scene)?;
        out.warnings = warnings;
        setup.progress = false;
        let run = setup
            .run(interrupted, &mut |_| Ok(()))
            .inspect_err(|e| advice = failure_advice(e, &setup))?;
        out.steps = Some(run.report.stats.steps);
        let summary = summarize_run(&setup, &run)?;
        out.warnings.extend(summary.warnings.iter().cloned());
        out.periodic_from_period = summary.swim.periodic_from;
        out.r_nor = Some(summary.twc.r_nor).filter(|v| v.is_finite());
        let speed = summary.swim.speed_along_axis;
        if !speed.is_finite() {
            return Err(format!("the swim speed is not finite ({speed})").into());
        }
        out.swim_speed_m_s = Some(speed);
        if let Some(t) = summary.swim.thrust {
            if !(t[0].is_finite() && t[1].is_finite()) {
                return Err(format!("the thrust is not finite ({t:?})").into());
            }
            out.thrust_n = Some(t);
        }
        Ok(())
    })();
    if let Err(e) = result {
        out.error = Some(match &advice {
            Some(hint) => format!("{} (hint: {hint})", error_chain(e.as_ref())),
            None => error_chain(e.as_ref()),
        });
    }
    out.warnings.sort();
    out.warnings.dedup();
    out.wall_s = start.elapsed().as_secs_f64();
    out
}

/// Why a sweep stopped.
#[derive(thiserror::Error, Debug)]
pub enum SweepRunError {
    #[error("cannot start {jobs} worker threads")]
    Pool {
        jobs: usize,
        #[source]
        source: rayon::ThreadPoolBuildError,
    },
    #[error(transparent)]
    Jobs(#[from] crate::limits::JobsError),
    #[error("interrupted after {done} of {total} points")]
    Interrupted { done: usize, total: usize },
    #[error("cannot record point {index}: {message}")]
    Record { index: usize, message: String },
}

/// Runs `points` (with their scenes) on `jobs` threads (0: all cores; more than
/// [`crate::limits::MAX_JOBS_PER_CORE`] per core refused); results in the order of
/// `points`. Each finished point is handed to `on_done` on the calling thread as soon as it
/// finishes (in completion order), so a caller can stream it to disk; a point cut short by the
/// interrupt is in flight, not finished, and is not handed over. Stops early (skipping the points
/// not started) when `interrupted` turns true or `on_done` fails.
pub fn run_points(
    points: &[(SweepPoint, Scene)],
    jobs: usize,
    progress: bool,
    interrupted: &(dyn Fn() -> bool + Sync),
    on_done: &mut dyn FnMut(&PointOutcome) -> Result<(), String>,
) -> Result<Vec<PointOutcome>, SweepRunError> {
    let jobs = crate::limits::worker_threads("jobs", jobs)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|source| SweepRunError::Pool { jobs, source })?;
    let bar = Bar::for_points(progress, points.len());
    let failed = AtomicUsize::new(0);
    // Set when `on_done` fails: the workers stop as on an interrupt.
    let record_failed = AtomicBool::new(false);
    let stop = || interrupted() || record_failed.load(Ordering::SeqCst);
    let (sender, receiver) = mpsc::channel::<PointOutcome>();
    let mut finished: Vec<PointOutcome> = Vec::with_capacity(points.len());
    let mut record_error = None;
    std::thread::scope(|scope| {
        let (bar, stop, failed) = (&bar, &stop, &failed);
        scope.spawn(move || {
            pool.install(|| {
                points
                    .par_iter()
                    .for_each_with(sender, |sender, (point, scene)| {
                        if stop() {
                            return;
                        }
                        let out = run_point(point, scene, stop);
                        if out.error.is_some() && stop() {
                            return; // cut short: in flight, not finished
                        }
                        let failed_so_far = failed
                            .fetch_add(usize::from(out.error.is_some()), Ordering::SeqCst)
                            + usize::from(out.error.is_some());
                        bar.point_done(failed_so_far);
                        let _ = sender.send(out);
                    })
            })
        });
        // Ends when every worker dropped its sender (the pool finished).
        for out in receiver {
            if record_error.is_none() {
                if let Err(message) = on_done(&out) {
                    record_failed.store(true, Ordering::SeqCst);
                    record_error = Some(SweepRunError::Record {
                        index: out.index,
                        message,
                    });
                }
            }
            finished.push(out);
        }
    });
    if let Some(e) = record_error {
        return Err(e);
    }
    bar.finish();
    if interrupted() {
        return Err(SweepRunError::Interrupted {
            done: finished.len(),
            total: points.len(),
        });
    }
    let order: std::collections::HashMap<usize, usize> = points
        .iter()
        .enumerate()
        .map(|(k, (p, _))| (p.index, k))
        .collect();
    finished.sort_by_key(|p| order.get(&p.index).copied().unwrap_or(usize::MAX));
    Ok(finished)
}
