//! Running the points of a sweep in parallel (rayon): one dynamics run per point, built inside
//! its task (the IDA handle is not `Send`), a failing point recorded with its error text while
//! the others go on, progress and ETA on stderr.
//!
//! Each point is run exactly like `magsheet run` on its scene ([`setup_from_scene`],
//! [`DynamicsSetup::run`], [`summarize_run`]); its swim speed is the mean speed along the
//! sheet's axis over the last field period, the thrust the mean force on a fixed frame over the
//! last period, and `periodic_from_period` the first period from which the motion repeated (see
//! [`crate::analysis::swim`]; `null` means the run was too short to become periodic).
//!
//! [`DynamicsSetup::run`]: crate::dynamics::setup::DynamicsSetup::run
use std::io::Write;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use rayon::prelude::*;

use crate::dynamics::scene_setup::setup_from_scene;
use crate::dynamics::summary::summarize_run;
use crate::error_chain;
use crate::scene::Scene;
use crate::study::sweep_spec::SweepPoint;

/// The result of one point (the rows of the sweep's points table).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PointOutcome {
    pub index: usize,
    /// `{key: value as given in the sweep file}`.
    pub values: serde_json::Map<String, serde_json::Value>,
    pub swim_speed_m_s: Option<f64>,
    #[serde(rename = "thrust_N")]
    pub thrust_n: Option<[f64; 2]>,
    pub error: Option<String>,
    /// Field frequency of the point's scene (None: constant field), Hz.
    pub frequency_hz: Option<f64>,
    pub viscosity_m2_s: f64,
    pub dynamic_viscosity_pa_s: f64,
    pub periodic_from_period: Option<usize>,
    pub r_nor: Option<f64>,
    pub steps: Option<i64>,
    pub wall_s: f64,
    pub warnings: Vec<String>,
}

impl PointOutcome {
    /// The `--json` object of issue 7: values, swim speed, thrust, error.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "values": self.values,
            "swim_speed_m_s": self.swim_speed_m_s,
            "thrust_N": self.thrust_n,
            "error": self.error,
        })
    }
}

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
    let result = (|| -> Result<(), Box<dyn std::error::Error>> {
        let (mut setup, warnings) = setup_from_scene(scene)?;
        out.warnings = warnings;
        setup.progress = false;
        let run = setup.run(interrupted, &mut |_| Ok(()))?;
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
        out.error = Some(error_chain(e.as_ref()));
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
    #[error("interrupted after {done} of {total} points")]
    Interrupted { done: usize, total: usize },
}

/// Progress bar and ETA on stderr, redrawn at most every 0.2 s and at the end.
struct Progress {
    total: usize,
    done: AtomicUsize,
    failed: AtomicUsize,
    start: Instant,
    last: Mutex<Option<Instant>>,
    enabled: bool,
}

impl Progress {
    fn tick(&self, failed: bool) {
        let done = self.done.fetch_add(1, Ordering::SeqCst) + 1;
        if failed {
            self.failed.fetch_add(1, Ordering::SeqCst);
        }
        if !self.enabled {
            return;
        }
        let mut last = self.last.lock().unwrap_or_else(|e| e.into_inner());
        if done < self.total && last.is_some_and(|l| l.elapsed().as_secs_f64() < 0.2) {
            return;
        }
        *last = Some(Instant::now());
        let elapsed = self.start.elapsed().as_secs_f64();
        let eta = elapsed / done as f64 * (self.total - done) as f64;
        let width = 30;
        let filled = width * done / self.total.max(1);
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\r[{}{}] {done}/{} points, {} failed, {:.1} s elapsed, ETA {:.1} s   ",
            "#".repeat(filled),
            ".".repeat(width - filled),
            self.total,
            self.failed.load(Ordering::SeqCst),
            elapsed,
            eta
        );
        if done == self.total {
            let _ = writeln!(err);
        }
    }
}

/// Runs `points` (with their scenes) on `jobs` threads (0: all cores); results in the order of
/// `points`. Stops early (skipping the points not started) when `interrupted` turns true.
pub fn run_points(
    points: &[(SweepPoint, Scene)],
    jobs: usize,
    progress: bool,
    interrupted: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<PointOutcome>, SweepRunError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|source| SweepRunError::Pool { jobs, source })?;
    let bar = Progress {
        total: points.len(),
        done: AtomicUsize::new(0),
        failed: AtomicUsize::new(0),
        start: Instant::now(),
        last: Mutex::new(None),
        enabled: progress,
    };
    let results: Vec<Option<PointOutcome>> = pool.install(|| {
        points
            .par_iter()
            .map(|(point, scene)| {
                if interrupted() {
                    return None;
                }
                let out = run_point(point, scene, interrupted);
                bar.tick(out.error.is_some());
                Some(out)
            })
            .collect()
    });
    if interrupted() {
        if progress {
            eprintln!();
        }
        return Err(SweepRunError::Interrupted {
            done: results.iter().filter(|r| r.is_some()).count(),
            total: points.len(),
        });
    }
    Ok(results.into_iter().flatten().collect())
}
