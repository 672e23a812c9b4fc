//! Sweeps whose points run anywhere (`magsheet.sweep(..., executor=...)`): a [`SweepPlan`] (the
//! grid over a scene, or a sweep file as `magsheet sweep` reads it) hands out each point as a task
//! of plain data, the base scene's TOML text and the point's values; [`sweep_point`] runs one
//! such task in whatever process receives it, building the point's scene with the same
//! [`point_scene`] as a sweep run here and running it with the same [`run_point`]; a
//! [`SweepStore`] streams the finished points into the result file of `magsheet sweep`
//! ([`SweepStream`]: `<file>.partial` and its CSV while running, one flushed record per point),
//! which a later sweep of the same grid and scene (from Python or `magsheet sweep --resume`)
//! continues, running only the points it lacks.
use std::path::PathBuf;
use std::sync::atomic::Ordering;

use pyo3::prelude::*;

use magsheet::error_chain;
use magsheet::results::sweep::PointOutcome;
use magsheet::results::sweep::{SweepDefinition, SweepStream};
use magsheet::scene::sweep_spec::{point_scene, toml_to_json, SweepPoint, SweepSpec};
use magsheet::study::sweep_run::run_point;

use super::{detached, error, scene_error, Scene};

/// The sweep of a grid over a scene (or of a sweep file), its points validated.
#[pyclass(frozen, module = "magsheet._magsheet", name = "SweepPlan")]
pub struct SweepPlan {
    spec: SweepSpec,
}

fn plan(py: Python<'_>, spec: SweepSpec) -> PyResult<SweepPlan> {
    // Every point's scene is built (and so validated) before any runs, as the local sweep does.
    for p in spec.points(None) {
        spec.scene(&p).map_err(|e| scene_error(py, &e))?;
    }
    Ok(SweepPlan { spec })
}

#[pymethods]
impl SweepPlan {
    /// The sweep of `scene` over `grid` (dotted key -> list of values), as `magsheet.sweep`.
    #[staticmethod]
    fn over_scene(
        py: Python<'_>,
        scene: &Scene,
        grid: Vec<(String, Bound<'_, PyAny>)>,
    ) -> PyResult<SweepPlan> {
        let spec = super::sweep_over_scene(py, scene, grid)?;
        plan(py, spec)
    }

    /// The sweep file `path` (its base scene beside it), as `magsheet sweep` reads it.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<SweepPlan> {
        let spec = SweepSpec::from_file(&path).map_err(|e| scene_error(py, &e))?;
        plan(py, spec)
    }

    /// The tasks as JSON: `{"scene_text", "scene_name", "sweep", "fixed": [[key, value]...],
    /// "keys", "points": [{"index", "values": [[key, value], ...]}]}`, values as given.
    fn tasks_json(&self) -> String {
        let spec = &self.spec;
        let pairs = |v: &[(String, toml::Value)]| -> Vec<serde_json::Value> {
            v.iter()
                .map(|(k, x)| serde_json::json!([k, toml_to_json(x)]))
                .collect()
        };
        let points: Vec<_> = spec
            .points(None)
            .iter()
            .map(|p| serde_json::json!({"index": p.index, "values": pairs(&p.values)}))
            .collect();
        serde_json::json!({
            "scene_text": spec.scene_text,
            "scene_name": spec.scene_path.display().to_string(),
            "sweep": spec.origin,
            "fixed": pairs(spec.solver_values()),
            "keys": spec.keys(),
            "points": points,
        })
        .to_string()
    }

    /// The hash `--resume` checks (of the sweep text and the base scene's text).
    #[getter]
    fn hash(&self) -> String {
        self.spec.hash()
    }

    /// A sweep file's `[output] file`, if it names one.
    #[getter]
    fn output_file(&self) -> Option<PathBuf> {
        self.spec.output_file.clone()
    }

    /// The result files of this sweep at `h5` (the CSV beside it): continued when `resume` and
    /// `<h5>.partial` exists (refused when it holds another sweep), new otherwise (refused when
    /// a file exists and `force` is false).
    #[pyo3(signature = (h5, resume, force, command_line))]
    fn open_store(
        &self,
        py: Python<'_>,
        h5: PathBuf,
        resume: bool,
        force: bool,
        command_line: String,
    ) -> PyResult<SweepStore> {
        let spec = &self.spec;
        let csv = h5.with_extension("csv");
        let definition = SweepDefinition::new(spec, None);
        let partial = magsheet::io::hdf5::partial_path(&h5);
        let opened = if resume && partial.exists() {
            SweepStream::resume(&h5, &csv, definition)
        } else {
            let base = magsheet::scene::Scene::from_toml_str(
                &spec.scene_text,
                &spec.scene_path.display().to_string(),
            )
            .map_err(|e| scene_error(py, &e))?;
            SweepStream::create(
                &h5,
                &csv,
                force,
                definition,
                &spec.scene_text,
                &magsheet::assemble::resolved::resolved_parameters(&base),
                command_line,
            )
        };
        let stream = opened.map_err(|e| error(py, "OutputError", error_chain(&e)))?;
        Ok(SweepStore {
            stream: Some(stream),
        })
    }
}

/// Runs one sweep point: the base scene `scene_text` (named `scene_name`) with `fixed` and then
/// the point's `values` set ([`point_scene`]), as [`run_point`] runs a point of a local sweep.
/// Returns the point's outcome as JSON (a failed run is an outcome with its `error`); a scene
/// that does not validate raises `SceneError`.
#[pyfunction]
#[pyo3(signature = (scene_text, scene_name, sweep, fixed, index, values))]
pub fn sweep_point(
    py: Python<'_>,
    scene_text: &str,
    scene_name: &str,
    sweep: &str,
    fixed: Vec<(String, Bound<'_, PyAny>)>,
    index: usize,
    values: Vec<(String, Bound<'_, PyAny>)>,
) -> PyResult<String> {
    let base: toml::Table = toml::from_str(scene_text).map_err(|e| {
        error(
            py,
            "SceneError",
            format!("{scene_name}: not valid TOML: {}", e.message()),
        )
    })?;
    let point = SweepPoint {
        index,
        values: super::values(values)?,
    };
    let scene = point_scene(&base, &super::values(fixed)?, &point, scene_name, sweep)
        .map_err(|e| scene_error(py, &e))?;
    let outcome = detached(py, move |cancel| {
        run_point(&point, &scene, &|| cancel.load(Ordering::SeqCst))
    })?;
    serde_json::to_string(&outcome).map_err(|e| error(py, "MagsheetError", e.to_string()))
}

/// A sweep's result files being written as its points finish ([`SweepStream`]).
#[pyclass(unsendable, module = "magsheet._magsheet", name = "SweepStore")]
pub struct SweepStore {
    /// None once finished or abandoned.
    stream: Option<SweepStream>,
}

impl SweepStore {
    fn stream(&mut self, py: Python<'_>) -> PyResult<&mut SweepStream> {
        self.stream.as_mut().ok_or_else(|| {
            error(
                py,
                "OutputError",
                "the sweep's result file is already closed".into(),
            )
        })
    }
}

#[pymethods]
impl SweepStore {
    /// The points already in the file (a resumed sweep's), as a JSON array of outcomes.
    fn points_json(&mut self, py: Python<'_>) -> PyResult<String> {
        let points = self.stream(py)?.points();
        serde_json::to_string(points).map_err(|e| error(py, "MagsheetError", e.to_string()))
    }

    /// Records one finished point (the JSON of [`sweep_point`]), flushed at once.
    fn record(&mut self, py: Python<'_>, point: &str) -> PyResult<()> {
        let outcome: PointOutcome = serde_json::from_str(point)
            .map_err(|e| error(py, "MagsheetError", format!("a point's outcome: {e}")))?;
        self.stream(py)?
            .record(&outcome)
            .map_err(|e| error(py, "OutputError", error_chain(&e)))
    }

    /// Completes the files under their final names; returns (HDF5 path, CSV path).
    fn finish(&mut self, py: Python<'_>) -> PyResult<(PathBuf, PathBuf)> {
        let stream = self.stream.take().ok_or_else(|| {
            error(
                py,
                "OutputError",
                "the sweep's result file is already closed".into(),
            )
        })?;
        let (_, h5, csv) = stream
            .finish()
            .map_err(|e| error(py, "OutputError", error_chain(&e)))?;
        Ok((h5, csv))
    }

    /// Leaves the files under their `.partial` names, marked incomplete with `reason` (a later
    /// sweep with `resume` continues them); returns the HDF5 partial path.
    fn abandon(&mut self, py: Python<'_>, reason: &str) -> PyResult<Option<PathBuf>> {
        match self.stream.take() {
            None => Ok(None),
            Some(s) => s
                .abandon(reason)
                .map(Some)
                .map_err(|e| error(py, "OutputError", error_chain(&e))),
        }
    }
}

/// The worker threads `jobs` asks for (0: one per core), refused (`RunError`) beyond the bound
/// every command has ([`magsheet::limits::worker_threads`]).
#[pyfunction]
pub fn worker_threads(py: Python<'_>, jobs: usize) -> PyResult<usize> {
    magsheet::limits::worker_threads("jobs", jobs)
        .map_err(|e| error(py, "RunError", error_chain(&e)))
}
