//! A scene's dynamics run from start to finish, as `magsheet run` and the Python bindings do it:
//! the setup ([`setup_from_scene`]), an optional restart state, the integration with every frame
//! appended to an HDF5 result file as it comes, the summary ([`summarize_run`]) and the analysis
//! written at the end.
//!
//! Two steps, so that a caller can show the setup's warnings before a long integration:
//! [`PreparedRun::new`] builds the setup (and the restart state), [`PreparedRun::execute`] runs
//! it. A failed or interrupted run after its first frame leaves its frames in
//! `<file>.partial` with the reason; one that fails before its first frame leaves no file.
//!
//! Frames store the tangent angle per node (`/frames/theta`, [`crate::staggered::node_angles`]): the mean of the two
//! adjacent segment angles inside, the end segment's angle at the two ends.
use std::path::{Path, PathBuf};

use crate::analysis::record::FrameRecord;
use crate::analysis::swim::centroid;
use crate::dynamics::integrate::DynamicsError;
use crate::dynamics::restart::{RestartError, RestartSource};
use crate::dynamics::scene_setup::{setup_from_scene, SceneSetupError};
use crate::dynamics::setup::{DynamicsRun, DynamicsSetup, InitialState};
use crate::dynamics::summary::{summarize_run, RunSummary};
use crate::io::hdf5::{Frame, OutputError, Provenance, ResultWriter, RunKind};
use crate::scene::Scene;

/// Why a scene's dynamics run did not finish.
#[derive(thiserror::Error, Debug)]
pub enum SceneRunError {
    #[error(transparent)]
    Setup(#[from] SceneSetupError),
    #[error(transparent)]
    Restart(#[from] RestartError),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
}

/// Where a run's results go.
#[derive(Debug, Clone, Default)]
pub struct OutputRequest {
    /// HDF5 result file (`None`: no file).
    pub file: Option<PathBuf>,
    /// Overwrite an existing file.
    pub force: bool,
    /// The command that started the run (`/provenance@command_line`).
    pub command_line: String,
}

/// A scene's dynamics, set up and ready to integrate.
pub struct PreparedRun<'a> {
    pub scene: &'a Scene,
    pub setup: DynamicsSetup,
    /// What the user should know about the setup (before the run).
    pub warnings: Vec<String>,
    /// The restart file and its last frame, when the run continues one.
    pub restart: Option<(&'a RestartSource, InitialState)>,
}

/// A finished run: every frame, its summary and the file written.
pub struct SceneRun {
    pub run: DynamicsRun,
    pub summary: RunSummary,
    /// The complete result file, when one was requested.
    pub written: Option<PathBuf>,
    /// Restart file and start time, when the run continued one.
    pub restart_from: Option<(PathBuf, f64)>,
}

impl<'a> PreparedRun<'a> {
    /// Builds the dynamics setup of `scene` (and, with `restart`, the state of its last frame).
    pub fn new(
        scene: &'a Scene,
        restart: Option<&'a RestartSource>,
    ) -> Result<PreparedRun<'a>, SceneRunError> {
        let (setup, warnings) = setup_from_scene(scene)?;
        let restart = match restart {
            Some(r) => Some((r, r.initial_state(setup.elements, setup.sheet.length)?)),
            None => None,
        };
        Ok(PreparedRun {
            scene,
            setup,
            warnings,
            restart,
        })
    }

    /// Integrates, writing each frame to `output.file` as it comes; stops with
    /// [`DynamicsError::Interrupted`] when `interrupted` turns true.
    pub fn execute(
        &self,
        output: &OutputRequest,
        interrupted: &dyn Fn() -> bool,
    ) -> Result<SceneRun, SceneRunError> {
        let mut writer = match &output.file {
            Some(p) => Some(self.create_writer(p, output)?),
            None => None,
        };
        let start = self.restart.as_ref().map(|(_, st)| st);
        let outcome = self.setup.run_from(start, interrupted, &mut |f| {
            if let Some(w) = writer.as_mut() {
                append(w, f).map_err(|e| DynamicsError::Output {
                    t: f.time,
                    message: e.to_string(),
                })?;
            }
            Ok(())
        });
        let run = match outcome {
            Ok(run) => run,
            Err(e) => {
                if let Some(w) = writer {
                    keep_partial(w, &e);
                }
                return Err(e.into());
            }
        };
        let summary = summarize_run(&self.setup, &run)?;
        let written = match writer {
            Some(mut w) => {
                write_analysis(&mut w, &run, &summary)?;
                Some(w.finish()?)
            }
            None => None,
        };
        Ok(SceneRun {
            run,
            summary,
            written,
            restart_from: self
                .restart
                .as_ref()
                .map(|(r, st)| (r.path.clone(), st.time)),
        })
    }

    fn create_writer(
        &self,
        path: &Path,
        output: &OutputRequest,
    ) -> Result<ResultWriter, OutputError> {
        let scene = self.scene;
        let mut w = ResultWriter::create(path, RunKind::Dynamics, output.force)?;
        w.write_provenance(&Provenance {
            scene_text: &scene.text,
            scene_origin: &scene.origin,
            resolved: &scene.resolved_json(),
            command_line: output.command_line.clone(),
        })?;
        if let Some((r, st)) = &self.restart {
            w.write_restart_origin(&r.path, st.time)?;
        }
        w.write_mesh(&self.setup.build_model().node_s())?;
        Ok(w)
    }
}

impl SceneRun {
    /// The `magsheet run --json` object: the [`RunSummary::to_json`] keys, `output_file` and,
    /// for a restart, `restart_from`.
    pub fn to_json(&self) -> serde_json::Value {
        let mut j = self.summary.to_json();
        j["output_file"] =
            serde_json::json!(self.written.as_ref().map(|p| p.display().to_string()));
        if let Some((path, time)) = &self.restart_from {
            j["restart_from"] =
                serde_json::json!({"file": path.display().to_string(), "time_s": time});
        }
        j
    }
}

fn append(w: &mut ResultWriter, f: &FrameRecord) -> Result<(), OutputError> {
    w.append_frame(&Frame {
        time: f.time,
        field_angle: f.field[1].atan2(f.field[0]),
        x: &f.x,
        z: &f.z,
        theta: &f.node_angles(),
    })
}

/// Keeps the frames so far under `<file>.partial` with the reason (`run --restart` continues from
/// its last frame); a run that stopped before its first frame leaves nothing.
fn keep_partial(w: ResultWriter, e: &DynamicsError) {
    if w.frame_count() == 0 {
        let partial = w.partial_path().to_path_buf();
        drop(w);
        let _ = std::fs::remove_file(partial);
    } else if let Ok(p) = w.abandon(&e.to_string()) {
        eprintln!("frames so far kept in {}", p.display());
    }
}

/// `/analysis`: centroid and frame force per frame, TWC of the last period, swim speed, summary.
fn write_analysis(
    w: &mut ResultWriter,
    run: &DynamicsRun,
    summary: &RunSummary,
) -> Result<(), OutputError> {
    let series = |value: &dyn Fn(&FrameRecord) -> f64| -> Vec<f64> {
        run.frames.iter().map(value).collect()
    };
    w.write_series("analysis", "time", &series(&|f| f.time), "s")?;
    w.write_series(
        "analysis",
        "centroid_x",
        &series(&|f| centroid(&f.x, &f.z)[0]),
        "m",
    )?;
    w.write_series(
        "analysis",
        "centroid_z",
        &series(&|f| centroid(&f.x, &f.z)[1]),
        "m",
    )?;
    if run.frames.iter().all(|f| f.frame_force.is_some()) {
        let force = |i: usize| series(&|f| f.frame_force.map_or(f64::NAN, |v| v[i]));
        w.write_series("analysis", "frame_force_x", &force(0), "N")?;
        w.write_series("analysis", "frame_force_z", &force(1), "N")?;
    }
    let r: Vec<f64> = summary.twc_vectors.iter().map(|v| v.r).collect();
    let ph: Vec<f64> = summary.twc_vectors.iter().map(|v| v.phase).collect();
    w.write_series("analysis", "twc_r", &r, "m")?;
    w.write_series("analysis", "twc_phase", &ph, "rad")?;
    w.write_scalar(
        "analysis",
        "swim_speed",
        summary.swim.speed_along_axis,
        "m/s",
    )?;
    w.write_json("analysis", "summary", &summary.to_json())?;
    Ok(())
}
