//! The studies of the CLI for Python: `response`, `track`, `mill`, `flow` and `convergence`,
//! each calling the library function its command calls and returning the command's `--json`
//! text, built by the same function ([`Response::to_json`], [`TrackStudy::to_json`],
//! [`magsheet::study::mill::to_json`], [`FlowResult::summary_json`], [`studies_json`]).
//!
//! Each solve runs detached from the GIL ([`detached`]), its runs polling the cancel flag that
//! Ctrl-C sets. A scene the study cannot use raises `SceneError`, a failed run `RunError` (with
//! the CLI's "hint:" line when there is one), a file that cannot be read `OutputError`.
use std::path::PathBuf;
use std::sync::atomic::Ordering;

use pyo3::prelude::*;

use magsheet::analysis::response::Response;
use magsheet::error_chain;
use magsheet::results::flow::FlowResult;
use magsheet::study::convergence::{studies_json, work_precision, ConvergenceError};
use magsheet::study::flow::{compute as flow_of_run, plane_grid};
use magsheet::study::mill::{compute as mill_points, mill_of, to_json as mill_json, MillError};
use magsheet::study::response::{
    check_frequency_count, frequency_response, ResponseError, DEFAULT_MAX_PERIODS,
};
use magsheet::study::track::{path_of, track_scene, TrackError, TrackStudy};

use super::{detached, error, Scene};

/// A study's failure: the exception class of `magsheet._errors` and the message.
type Failure = (&'static str, String);

/// The `--json` text of a study's result, or the failure's exception.
fn finish(py: Python<'_>, outcome: Result<serde_json::Value, Failure>) -> PyResult<String> {
    outcome
        .map(|v| v.to_string())
        .map_err(|(class, message)| error(py, class, message))
}

/// As `magsheet response SCENE --frequencies ... --periods P --jobs J --json`: the frequencies
/// in Hz, `periods` the cap per frequency (None: the CLI's default), `jobs` 0 for one per core.
#[pyfunction]
#[pyo3(signature = (scene, frequencies, periods, jobs))]
pub fn response(
    py: Python<'_>,
    scene: &Scene,
    frequencies: Vec<f64>,
    periods: Option<usize>,
    jobs: usize,
) -> PyResult<String> {
    let core = scene.inner.clone();
    let outcome = detached(py, move |cancel| {
        let bad = |message: String| ("SceneError", format!("frequencies: {message}"));
        check_frequency_count(frequencies.len()).map_err(bad)?;
        if frequencies.is_empty() {
            return Err(bad("no frequency given".into()));
        }
        let jobs = magsheet::limits::worker_threads("jobs", jobs)
            .map_err(|e| ("RunError", error_chain(&e)))?;
        let periods = periods.unwrap_or(DEFAULT_MAX_PERIODS);
        let interrupted = || cancel.load(Ordering::SeqCst);
        frequency_response(&core, &frequencies, periods, jobs, &interrupted)
            .map(|r: Response| r.to_json(&core))
            .map_err(response_failure)
    })?;
    finish(py, outcome)
}

fn response_failure(e: ResponseError) -> Failure {
    let class = match &e {
        ResponseError::Run { .. } => "RunError",
        _ => "SceneError",
    };
    let message = match &e {
        ResponseError::Run {
            advice: Some(hint), ..
        } => format!("{}\nhint: {hint}", error_chain(&e)),
        _ => error_chain(&e),
    };
    (class, message)
}

/// `SceneError` for a scene the study cannot use, else `RunError`, with the error's chain.
fn classified(scene_fault: bool, e: &(dyn std::error::Error + 'static)) -> Failure {
    let class = if scene_fault {
        "SceneError"
    } else {
        "RunError"
    };
    (class, error_chain(e))
}

/// As `magsheet track SCENE --json`: the speed table, the path followed and its deviation.
/// A path not completed is not an error here (`completed` and `stopped_because` say so; the
/// CLI exits non-zero after printing the same JSON).
#[pyfunction]
pub fn track(py: Python<'_>, scene: &Scene) -> PyResult<String> {
    let core = scene.inner.clone();
    let outcome = detached(py, move |cancel| {
        let failure = |e: TrackError| classified(e.is_scene_error(), &e);
        let spec = path_of(&core).map_err(failure)?;
        track_scene(&core, spec, &|| cancel.load(Ordering::SeqCst))
            .map(|study: TrackStudy| study.to_json())
            .map_err(failure)
    })?;
    finish(py, outcome)
}

/// As `magsheet mill SCENE --json`: per frequency of `[mill] frequencies` the thrust and the
/// beam's angular velocity.
#[pyfunction]
pub fn mill(py: Python<'_>, scene: &Scene) -> PyResult<String> {
    let core = scene.inner.clone();
    let outcome = detached(py, move |cancel| {
        let failure = |e: MillError| classified(e.is_scene_error(), &e);
        let spec = mill_of(&core).map_err(failure)?;
        mill_points(&core, &spec, &|| cancel.load(Ordering::SeqCst))
            .map(|(points, warnings)| mill_json(&core, &points, &warnings))
            .map_err(failure)
    })?;
    finish(py, outcome)
}

/// As `magsheet flow RUN --plane P --x ... --y ... --z ... --json` (no output file): `run` as
/// given appears in the JSON's `run`; the ranges are the CLI's `LOW:HIGH:COUNT` texts, None for
/// the plane's normal.
#[pyfunction]
#[pyo3(signature = (run, plane, x, y, z))]
pub fn flow(
    py: Python<'_>,
    run: PathBuf,
    plane: String,
    x: Option<String>,
    y: Option<String>,
    z: Option<String>,
) -> PyResult<String> {
    let outcome = detached(py, move |_| {
        let grid = plane_grid(&plane, [x.as_deref(), y.as_deref(), z.as_deref()])
            .map_err(|m| ("SceneError", m))?;
        let started = std::time::Instant::now();
        let r: FlowResult = flow_of_run(&run, grid).map_err(|e| {
            let class = if run.is_file() {
                "RunError"
            } else {
                "OutputError"
            };
            (class, error_chain(e.as_ref()))
        })?;
        let wall = started.elapsed().as_secs_f64();
        Ok(r.summary_json(&run.display().to_string(), wall, None))
    })?;
    finish(py, outcome)
}

/// As `magsheet convergence SCENE --periods P [--fluid a,b] --json`: one study (a JSON object)
/// per fluid model (an array for several; `fluids` empty: the scene's own model).
#[pyfunction]
#[pyo3(signature = (scene, fluids, periods))]
pub fn convergence(
    py: Python<'_>,
    scene: &Scene,
    fluids: Vec<String>,
    periods: f64,
) -> PyResult<String> {
    let core = scene.inner.clone();
    let outcome = detached(py, move |cancel| {
        if !(periods.is_finite() && periods > 0.0) {
            return Err((
                "SceneError",
                format!("periods = {periods}: must be a positive number of field periods"),
            ));
        }
        magsheet::limits::check_scene(&core).map_err(|e| ("SceneError", error_chain(&*e)))?;
        let studies = work_precision(&core, &fluids, periods, &|| cancel.load(Ordering::SeqCst))
            .map_err(|e| {
                let class = match &e {
                    ConvergenceError::Dynamics(_) => "RunError",
                    _ => "SceneError",
                };
                (class, error_chain(&e))
            })?;
        studies_json(&studies).map_err(|e| ("MagsheetError", e.to_string()))
    })?;
    finish(py, outcome)
}
