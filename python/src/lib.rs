//! The compiled part of the `magsheet` Python package (`magsheet._magsheet`): thin bindings to
//! the library's entry points, with the Python API in `python/magsheet/__init__.py`.
//!
//! - scenes: [`CoreScene::from_toml_str`], [`CoreScene::from_file`],
//!   [`CoreScene::from_values`], [`CoreScene::with_values`], [`magsheet::assemble::resolved::resolved_parameters`];
//! - a dynamics run: [`PreparedRun`] (as `magsheet run`), its `--json` summary and its frames;
//! - statics: [`StaticsProblem::sweep`] and [`magsheet::statics::StaticSweep::to_json`] (as
//!   `magsheet statics --json --shapes`);
//! - sweeps: [`SweepSpec::over_scene`] and [`run_points`] (as `magsheet sweep`), and
//!   `quantity_si` for the swept values' SI numbers;
//! - sweeps on any executor: `SweepPlan`, `sweep_point` and `SweepStore` (`sweep_tasks`);
//! - the other studies, `response`, `track`, `mill`, `flow` and `convergence` (`studies`), each
//!   returning its command's `--json` text;
//! - a scene's own warnings (implausible plain numbers) for `magsheet.MagsheetWarning`.
//!
//! Every solve runs on a worker thread while the calling thread waits with the GIL released and
//! polls Python's signal handlers: Ctrl-C (SIGINT) sets the run's interrupt flag, the solver
//! stops at its next frame, and the call raises `KeyboardInterrupt` (a dynamics run with an
//! output file keeps its frames in `<file>.partial`). Errors become the exceptions of
//! `magsheet._errors` carrying the library's message (key and file named); a panic becomes
//! `MagsheetError`, never an abort. Results cross as JSON text (the CLI's `--json` objects,
//! float for float) and arrays as native-endian float64 bytes for `numpy.frombuffer`.
#![forbid(unsafe_code)]

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use magsheet::analysis::record::FrameRecord;
use magsheet::analysis::swim::centroid;
use magsheet::dynamics::driver::DynamicsError;
use magsheet::dynamics::time_scales::failure_advice;
use magsheet::error_chain;
use magsheet::run::scene_run::{OutputRequest, PreparedRun, SceneRunError};
use magsheet::scene::sweep_spec::SweepSpec;
use magsheet::scene::Scene as CoreScene;
use magsheet::staggered::node_angles;
use magsheet::statics::StaticsProblem;
use magsheet::study::sweep_run::run_points;

/// A validated scene (SI units inside); built by the `magsheet.Scene` class methods.
#[pyclass(frozen, module = "magsheet._magsheet", name = "Scene")]
struct Scene {
    inner: CoreScene,
}

/// The exception `name` of `magsheet._errors` with `message`.
fn error(py: Python<'_>, name: &str, message: String) -> PyErr {
    match py
        .import("magsheet._errors")
        .and_then(|m| m.getattr(name))
        .and_then(|class| class.call1((message.clone(),)))
    {
        Ok(exc) => PyErr::from_value(exc),
        Err(e) => e,
    }
}

fn scene_error(py: Python<'_>, e: &(dyn std::error::Error + 'static)) -> PyErr {
    error(py, "SceneError", error_chain(e))
}

/// A TOML value from a Python value (`key` names it in the error).
fn toml_value(v: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    use toml::Value;
    if v.is_instance_of::<PyBool>() {
        return Ok(Value::Boolean(v.extract()?));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(Value::String(s.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(Value::Integer(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(Value::Float(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            let k: String = k.extract()?;
            let inner = toml_value(&x, &format!("{key}.{k}"))?;
            t.insert(k, inner);
        }
        return Ok(Value::Table(t));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.extract()?;
        return items
            .iter()
            .map(|x| toml_value(x, key))
            .collect::<PyResult<Vec<_>>>()
            .map(Value::Array);
    }
    // numpy scalars and other numbers: integers by __index__, reals by __float__.
    if let Ok(i) = v.extract::<i64>() {
        return Ok(Value::Integer(i));
    }
    if let Ok(x) = v.extract::<f64>() {
        return Ok(Value::Float(x));
    }
    // A SceneError (not a bare TypeError) like every other bad scene value.
    Err(error(
        v.py(),
        "SceneError",
        format!(
            "key `{key}`: cannot use a value of type {} (expected a number in SI units, a \
             quantity string such as \"20 Hz\", a bool or a list)",
            v.get_type().name()?
        ),
    ))
}

fn values(pairs: Vec<(String, Bound<'_, PyAny>)>) -> PyResult<Vec<(String, toml::Value)>> {
    pairs
        .into_iter()
        .map(|(k, v)| toml_value(&v, &k).map(|t| (k, t)))
        .collect()
}

#[pymethods]
impl Scene {
    /// Parses scene text; `origin` names it in errors.
    #[staticmethod]
    fn from_text(py: Python<'_>, text: &str, origin: &str) -> PyResult<Scene> {
        CoreScene::from_toml_str(text, origin)
            .map(|inner| Scene { inner })
            .map_err(|e| scene_error(py, &e))
    }

    /// Reads a scene file.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Scene> {
        CoreScene::from_file(&path)
            .map(|inner| Scene { inner })
            .map_err(|e| scene_error(py, &e))
    }

    /// A scene from (dotted key, value) pairs alone.
    #[staticmethod]
    fn from_values(
        py: Python<'_>,
        pairs: Vec<(String, Bound<'_, PyAny>)>,
        origin: &str,
    ) -> PyResult<Scene> {
        CoreScene::from_values(&values(pairs)?, origin)
            .map(|inner| Scene { inner })
            .map_err(|e| scene_error(py, &e))
    }

    /// The built-in default scene.
    #[staticmethod]
    fn builtin_default() -> Scene {
        Scene {
            inner: CoreScene::builtin_default(),
        }
    }

    /// This scene with (dotted key, value) pairs set.
    fn with_values(
        &self,
        py: Python<'_>,
        pairs: Vec<(String, Bound<'_, PyAny>)>,
    ) -> PyResult<Scene> {
        self.inner
            .with_values(&values(pairs)?)
            .map(|inner| Scene { inner })
            .map_err(|e| scene_error(py, &e))
    }

    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    fn resolved_json(&self) -> String {
        magsheet::assemble::resolved::resolved_parameters(&self.inner).to_string()
    }

    #[getter]
    fn origin(&self) -> String {
        self.inner.origin.clone()
    }

    #[getter]
    fn ignored_keys(&self) -> Vec<String> {
        self.inner.ignored_keys.clone()
    }

    /// The scene's warnings (plain numbers outside a key's plausible range), each prefixed
    /// with the scene's origin as the CLI prints them.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner
            .warnings
            .iter()
            .map(|w| format!("{}: {w}", self.inner.origin))
            .collect()
    }
}

/// A swept value of the dotted scene key `key` in SI units and the SI unit's symbol: a quantity
/// key's number or quantity string, a count key's integer (unit ""); None for other keys
/// (choices, bools, paths) and for a value that does not parse (the sweep reports that).
#[pyfunction]
fn quantity_si(key: &str, value: &Bound<'_, PyAny>) -> PyResult<Option<(f64, &'static str)>> {
    use magsheet::scene::keys::{find, Kind};
    use magsheet::scene::units::value_quantity;
    let Some(k) = find(key) else {
        return Ok(None);
    };
    let v = toml_value(value, key)?;
    Ok(match (k.kind, &v) {
        (Kind::Quantity(dim), _) => value_quantity(&v, dim)
            .and_then(Result::ok)
            .map(|x| (x, k.si_unit())),
        (Kind::Count { .. }, toml::Value::Integer(i)) => Some((*i as f64, "")),
        _ => None,
    })
}

/// Runs `work` on a worker thread with the GIL released, polling Python's signal handlers; on a
/// pending signal (Ctrl-C) sets the flag `work` watches, waits for it to stop and raises the
/// signal's exception.
fn detached<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> T + Send + 'static,
) -> PyResult<T> {
    let cancel = Arc::new(AtomicBool::new(false));
    register_cancellable(&cancel);
    let flag = cancel.clone();
    let handle = std::thread::Builder::new()
        .name("magsheet".into())
        .spawn(move || work(&flag))
        .map_err(|e| error(py, "MagsheetError", format!("cannot start a thread: {e}")))?;
    let mut wait = Duration::from_millis(1);
    while !handle.is_finished() {
        py.detach(|| std::thread::sleep(wait));
        wait = (wait * 2).min(Duration::from_millis(50));
        if let Err(signal) = py.check_signals() {
            cancel.store(true, Ordering::SeqCst);
            py.detach(|| {
                let _ = handle.join();
            });
            return Err(signal);
        }
    }
    handle.join().map_err(|panic| {
        let text = magsheet::run::stepping::panic_text(&*panic);
        error(
            py,
            "MagsheetError",
            format!("internal error (panic): {text}"),
        )
    })
}

fn f64_bytes<'py>(py: Python<'py>, v: impl IntoIterator<Item = f64>) -> Bound<'py, PyBytes> {
    let b: Vec<u8> = v.into_iter().flat_map(f64::to_ne_bytes).collect();
    PyBytes::new(py, &b)
}

/// A dynamics run of `scene` as `magsheet run` does it. Returns a dict: `summary` (the `--json`
/// text), `warnings` (of the setup), `frames`, `nodes` and the float64 bytes `time`,
/// `field_angle` (F), `x`, `z`, `theta` (F x N, row-major) and `s` (N), and the motion series of
/// [`set_motion_series`].
#[pyfunction]
#[pyo3(signature = (scene, output, force, command_line, progress))]
fn run<'py>(
    py: Python<'py>,
    scene: &Scene,
    output: Option<PathBuf>,
    force: bool,
    command_line: String,
    progress: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let core = scene.inner.clone();
    let outcome = detached(py, move |cancel| {
        let mut prepared = PreparedRun::new(&core, None).map_err(|e| Box::new((e, None)))?;
        prepared.setup.progress = progress;
        let request = OutputRequest {
            file: output.or_else(|| core.output.file.clone()),
            force,
            command_line,
        };
        let done = prepared
            .execute(&request, &|| cancel.load(Ordering::SeqCst))
            .map_err(|e| {
                let advice = match &e {
                    SceneRunError::Dynamics(d) => failure_advice(d, &prepared.setup),
                    _ => None,
                };
                Box::new((e, advice))
            })?;
        Ok::<_, Box<(SceneRunError, Option<String>)>>((done, prepared.warnings))
    })?;
    let (done, warnings) = outcome.map_err(|failed| {
        let (e, advice) = *failed;
        run_error(py, e, advice)
    })?;
    let frames = &done.run.frames;
    let out = PyDict::new(py);
    out.set_item("summary", done.to_json().to_string())?;
    out.set_item("warnings", warnings)?;
    out.set_item("frames", frames.len())?;
    out.set_item("nodes", done.run.node_s.len())?;
    out.set_item("time", f64_bytes(py, frames.iter().map(|f| f.time)))?;
    out.set_item(
        "field_angle",
        f64_bytes(py, frames.iter().map(|f| f.field[1].atan2(f.field[0]))),
    )?;
    out.set_item(
        "x",
        f64_bytes(py, frames.iter().flat_map(|f| f.x.iter().copied())),
    )?;
    out.set_item(
        "z",
        f64_bytes(py, frames.iter().flat_map(|f| f.z.iter().copied())),
    )?;
    out.set_item(
        "theta",
        f64_bytes(py, frames.iter().flat_map(|f| node_angles(&f.theta))),
    )?;
    out.set_item("s", f64_bytes(py, done.run.node_s.iter().copied()))?;
    set_motion_series(py, &out, frames)?;
    Ok(out)
}

/// The motion series of a run's `frames`, as its result file holds them: `node_vx`, `node_vz`
/// (F x N, `/frames/vx`, `vz`), `centroid_x`, `centroid_z`, `centroid_vx`, `centroid_vz` (F,
/// `/analysis/centroid_*`, by [`centroid`]) and, when every frame has it (a sheet on a fixed
/// frame), `frame_force_x`, `frame_force_z` (F, `/analysis/frame_force_*`), all float64 bytes.
fn set_motion_series(
    py: Python<'_>,
    out: &Bound<'_, PyDict>,
    frames: &[FrameRecord],
) -> PyResult<()> {
    let nodes = |v: &dyn Fn(&FrameRecord) -> &[f64]| {
        f64_bytes(py, frames.iter().flat_map(|f| v(f).iter().copied()))
    };
    out.set_item("node_vx", nodes(&|f| f.vx.as_slice()))?;
    out.set_item("node_vz", nodes(&|f| f.vz.as_slice()))?;
    let series = |v: &dyn Fn(&FrameRecord) -> f64| f64_bytes(py, frames.iter().map(v));
    out.set_item("centroid_x", series(&|f| centroid(&f.x, &f.z)[0]))?;
    out.set_item("centroid_z", series(&|f| centroid(&f.x, &f.z)[1]))?;
    out.set_item("centroid_vx", series(&|f| centroid(&f.vx, &f.vz)[0]))?;
    out.set_item("centroid_vz", series(&|f| centroid(&f.vx, &f.vz)[1]))?;
    if !frames.is_empty() && frames.iter().all(|f| f.frame_force.is_some()) {
        let force = |i: usize| series(&move |f| f.frame_force.map_or(f64::NAN, |v| v[i]));
        out.set_item("frame_force_x", force(0))?;
        out.set_item("frame_force_z", force(1))?;
    }
    Ok(())
}

/// The Python exception of a failed dynamics run, with the hint of what to change in the scene
/// when there is one (the CLI's "hint:" line).
fn run_error(py: Python<'_>, e: SceneRunError, advice: Option<String>) -> PyErr {
    let class = match &e {
        SceneRunError::Setup(_) | SceneRunError::Dynamics(DynamicsError::Setup(_)) => "SceneError",
        SceneRunError::Output(_) | SceneRunError::Dynamics(DynamicsError::Output { .. }) => {
            "OutputError"
        }
        SceneRunError::Dynamics(DynamicsError::Interrupted { .. }) => "Cancelled",
        _ => "RunError",
    };
    let message = match advice {
        Some(hint) => format!("{}\nhint: {hint}", error_chain(&e)),
        None => error_chain(&e),
    };
    error(py, class, message)
}

/// The statics sweep of `scene` over its field directions: the `magsheet statics --json
/// --shapes` text; with `output`, also the statics result file.
#[pyfunction]
#[pyo3(signature = (scene, output, force, command_line))]
fn statics(
    py: Python<'_>,
    scene: &Scene,
    output: Option<PathBuf>,
    force: bool,
    command_line: String,
) -> PyResult<String> {
    let core = scene.inner.clone();
    let outcome = detached(py, move |_| {
        if let Some(path) = &output {
            magsheet::io::hdf5::ResultWriter::check_target(path, force)
                .map_err(|e| ("OutputError", error_chain(&e)))?;
        }
        let sweep = StaticsProblem::new(&core)
            .and_then(|p| p.sweep())
            .map_err(|e| ("RunError", error_chain(&e)))?;
        if let Some(path) = &output {
            sweep
                .write_hdf5(path, &core, force, command_line)
                .map_err(|e| ("OutputError", error_chain(&e)))?;
        }
        Ok(sweep.to_json(&core, true).to_string())
    })?;
    outcome.map_err(|(class, message): (&str, String)| error(py, class, message))
}

/// The sweep of `scene` over `grid` (dotted key -> list of values), keys sorted as in a sweep
/// file; a bad key or value raises `SceneError`.
fn sweep_over_scene(
    py: Python<'_>,
    scene: &Scene,
    grid: Vec<(String, Bound<'_, PyAny>)>,
) -> PyResult<SweepSpec> {
    let mut table = toml::Table::new();
    for (k, v) in values(grid)? {
        table.insert(k, v);
    }
    SweepSpec::over_scene(&scene.inner, &table, "<python sweep grid>")
        .map_err(|e| scene_error(py, &e))
}

/// The dynamics runs of a grid over `scene` (dotted key -> list of values) on `jobs` threads (0:
/// all cores), as `magsheet sweep`: a JSON array, one point per object in index order.
#[pyfunction]
#[pyo3(signature = (scene, grid, jobs))]
fn sweep(
    py: Python<'_>,
    scene: &Scene,
    grid: Vec<(String, Bound<'_, PyAny>)>,
    jobs: usize,
) -> PyResult<String> {
    let spec = sweep_over_scene(py, scene, grid)?;
    let runs = spec
        .points(None)
        .into_iter()
        .map(|p| spec.scene(&p).map(|s| (p, s)))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| scene_error(py, &e))?;
    let outcome = detached(py, move |cancel| {
        run_points(
            &runs,
            jobs,
            false,
            &|| cancel.load(Ordering::SeqCst),
            &mut |_| Ok(()),
        )
    })?;
    let points = outcome.map_err(|e| error(py, "RunError", error_chain(&e)))?;
    serde_json::to_string(&points).map_err(|e| error(py, "MagsheetError", e.to_string()))
}

mod simulation;
mod studies;
mod sweep_tasks;
use simulation::{cancel_all, register_cancellable, Simulation};

#[pymodule]
fn _magsheet(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Scene>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(statics, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(quantity_si, m)?)?;
    m.add_function(wrap_pyfunction!(studies::response, m)?)?;
    m.add_function(wrap_pyfunction!(studies::track, m)?)?;
    m.add_function(wrap_pyfunction!(studies::mill, m)?)?;
    m.add_function(wrap_pyfunction!(studies::flow, m)?)?;
    m.add_function(wrap_pyfunction!(studies::convergence, m)?)?;
    m.add_class::<sweep_tasks::SweepPlan>()?;
    m.add_class::<sweep_tasks::SweepStore>()?;
    m.add_function(wrap_pyfunction!(sweep_tasks::sweep_point, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_tasks::worker_threads, m)?)?;
    m.add_class::<Simulation>()?;
    m.add_function(wrap_pyfunction!(cancel_all, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
