//! `magsheet run [SCENE] [--json] [-o FILE.h5] [--restart FILE.h5]`: a transient dynamics run
//! (issue 4).
//!
//! Without a scene, runs [`Scene::builtin_default`] (the floating Table 1 sheet at 9 mT, 40 Hz,
//! 1 cSt). Frames go to HDF5 (`-o`, or `[output] file`); a failed or interrupted run leaves only
//! `<file>.partial`, never the final name.
//!
//! `--restart FILE.h5` continues from the last frame of a dynamics result (complete or
//! `.partial`): see [`magsheet::dynamics::restart`] for the semantics.
use std::path::PathBuf;

use magsheet::dynamics::integrate::DynamicsError;
use magsheet::dynamics::restart::RestartSource;
use magsheet::dynamics::scene_setup::setup_from_scene;
use magsheet::dynamics::summary::summarize_run;
use magsheet::io::hdf5::{Frame, Provenance, ResultWriter, RunKind};
use magsheet::io::interrupt;
use magsheet::scene::Scene;

use super::CliResult;

#[derive(clap::Args, Debug, Default)]
#[command(after_long_help = RESTART_HELP)]
pub struct Args {
    /// Scene file (TOML); the built-in default scene when absent (with --restart: the scene
    /// stored in the restart file).
    pub scene: Option<PathBuf>,
    /// Continue from the last frame of this dynamics result file (see below).
    #[arg(long, value_name = "FILE.h5")]
    pub restart: Option<PathBuf>,
    /// Print a machine-readable JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the frames and results to this HDF5 file (overrides [output] file).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Overwrite an existing output file.
    #[arg(long)]
    pub force: bool,
    /// No progress bar (it is shown only when stderr is a terminal).
    #[arg(short, long)]
    pub quiet: bool,
}

const RESTART_HELP: &str = "Restart (--restart FILE.h5 [SCENE]):
  The run starts at the time t0 of FILE's last frame (a complete result or an interrupted
  FILE.partial) from its shape: reference node r_0 = (x_0, z_0) and the segment angles rebuilt
  from the node positions, theta_j = atan2(z_{j+1} - z_j, x_{j+1} - x_j) (unwrapped). The field
  program continues its phase (B is evaluated at t0, t0 + dt, ...); the run lasts the scene's
  [solver] periods more periods, to t0 + periods T. The scene is SCENE when given, otherwise the
  one stored in FILE (/provenance/scene_text); its element count and sheet length must match
  FILE's (a scene with rod inertia cannot restart: frames store no velocities). The new file records /provenance@restart_from (FILE) and @restart_time (t0); its
  frames start with t0 and its analysis covers the restarted part only. IDA starts a fresh step
  history, so the result equals an uninterrupted run to the integration tolerance (rtol), not
  bit for bit.";

pub fn run(args: Args) -> CliResult {
    interrupt::install();
    let restart = match &args.restart {
        Some(p) => Some(RestartSource::read(p)?),
        None => None,
    };
    let scene = match (&args.scene, &restart) {
        (Some(p), _) => Scene::from_file(p)?,
        (None, Some(r)) => r.stored_scene()?,
        (None, None) => Scene::builtin_default(),
    };
    magsheet::limits::check_scene(&scene)?;
    let (mut setup, warnings) = setup_from_scene(&scene)?;
    let start = match &restart {
        Some(r) => Some(r.initial_state(setup.elements, setup.sheet.length)?),
        None => None,
    };
    setup.progress = false;
    let bar = magsheet::io::progress::Bar::for_run(args.quiet, setup.periods * setup.period);
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    let out_path = args.output.clone().or_else(|| scene.output.file.clone());
    let mut writer = match &out_path {
        Some(p) => {
            let mut w = ResultWriter::create(p, RunKind::Dynamics, args.force)?;
            w.write_provenance(&Provenance {
                scene_text: &scene.text,
                scene_origin: &scene.origin,
                resolved: &scene.resolved_json(),
                command_line: std::env::args().collect::<Vec<_>>().join(" "),
            })?;
            if let (Some(r), Some(st)) = (&restart, &start) {
                w.write_restart_origin(&r.path, st.time)?;
            }
            w.write_mesh(&setup.build_model().node_s())?;
            Some(w)
        }
        None => None,
    };
    if let Some(r) = restart.as_ref().filter(|r| r.skipped_frames > 0) {
        eprintln!(
            "warning: {}: skipped {} torn frame(s) at the end (a kill during a write); restarting \
             from the last whole frame",
            r.path.display(),
            r.skipped_frames
        );
    }
    if let Some(st) = &start {
        eprintln!(
            "restarting from {} at t = {} s",
            args.restart
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            st.time
        );
    }
    let t0 = start.as_ref().map_or(0.0, |s| s.time);
    let outcome = setup.run_from(start.as_ref(), &interrupt::requested, &mut |f| {
        bar.set_time(f.time - t0, f.time);
        if let Some(w) = writer.as_mut() {
            let n = f.theta.len();
            let theta_node: Vec<f64> = (0..=n)
                .map(|k| match k {
                    0 => f.theta[0],
                    k if k == n => f.theta[n - 1],
                    k => 0.5 * (f.theta[k - 1] + f.theta[k]),
                })
                .collect();
            w.append_frame(&Frame {
                time: f.time,
                field_angle: f.field[1].atan2(f.field[0]),
                x: &f.x,
                z: &f.z,
                theta: &theta_node,
            })
            .map_err(|e| DynamicsError::Output {
                t: f.time,
                message: e.to_string(),
            })?;
        }
        Ok(())
    });
    bar.finish();
    let run = match outcome {
        Ok(run) => run,
        Err(e) => {
            // Keep the frames so far under `<file>.partial` with the reason (inspect shows it;
            // `run --restart <file>.partial` continues from the last frame).
            // A run that stopped before its first frame (a setup error) leaves nothing.
            if let Some(w) = writer {
                if w.frame_count() == 0 {
                    let partial = w.partial_path().to_path_buf();
                    drop(w);
                    let _ = std::fs::remove_file(partial);
                } else if let Ok(p) = w.abandon(&e.to_string()) {
                    eprintln!("frames so far kept in {}", p.display());
                }
            }
            return Err(e.into());
        }
    };
    let summary = summarize_run(&setup, &run)?;
    let json = summary.to_json();
    let mut written = None;
    if let Some(mut w) = writer {
        let times: Vec<f64> = run.frames.iter().map(|f| f.time).collect();
        let cx: Vec<f64> = run
            .frames
            .iter()
            .map(|f| magsheet::analysis::swim::centroid(&f.x, &f.z)[0])
            .collect();
        let cz: Vec<f64> = run
            .frames
            .iter()
            .map(|f| magsheet::analysis::swim::centroid(&f.x, &f.z)[1])
            .collect();
        w.write_series("analysis", "time", &times, "s")?;
        w.write_series("analysis", "centroid_x", &cx, "m")?;
        w.write_series("analysis", "centroid_z", &cz, "m")?;
        if run.frames[0].frame_force.is_some() {
            let fx: Vec<f64> = run
                .frames
                .iter()
                .map(|f| f.frame_force.unwrap()[0])
                .collect();
            let fz: Vec<f64> = run
                .frames
                .iter()
                .map(|f| f.frame_force.unwrap()[1])
                .collect();
            w.write_series("analysis", "frame_force_x", &fx, "N")?;
            w.write_series("analysis", "frame_force_z", &fz, "N")?;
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
        w.write_json("analysis", "summary", &json)?;
        written = Some(w.finish()?);
    }
    if args.json {
        let mut j = json;
        j["output_file"] = serde_json::json!(written.as_ref().map(|p| p.display().to_string()));
        if let (Some(r), Some(st)) = (&restart, &start) {
            j["restart_from"] =
                serde_json::json!({"file": r.path.display().to_string(), "time_s": st.time});
        }
        println!("{}", serde_json::to_string_pretty(&j)?);
    } else {
        println!("scene: {}", scene.origin);
        print!("{}", summary.to_text());
        if let Some(p) = written {
            println!("frames written to {}", p.display());
        }
    }
    Ok(())
}
