//! `magsheet statics SCENE [--json] [--shapes] [-o FILE.h5] [--plot DIR]`: equilibrium shapes
//! for every field direction of a scene (peak-to-peak deflection, TWC amplitude R and phase per
//! direction) and the TWC summary (R_nor, epsilon, psi, R_e). JSON layout: CONTRACTS.md 7.
use std::path::PathBuf;

use serde_json::json;

use super::CliResult;
use magsheet::scene::{Scene, StaticsMethod};
use magsheet::statics::{StaticSweep, StaticsProblem};

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (TOML).
    pub scene: PathBuf,
    /// Print machine-readable JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Include the shapes (s_m, x_m, w_m) in the JSON.
    #[arg(long)]
    pub shapes: bool,
    /// Write an HDF5 result file.
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Overwrite an existing output file.
    #[arg(long)]
    pub force: bool,
    /// Write PNG plots (shapes per direction, TWC polar plot) into this directory.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// List the scene keys the statics run does not use.
    #[arg(long)]
    pub verbose: bool,
}

/// The contract-7 JSON of a sweep.
pub fn sweep_json(scene: &Scene, sweep: &StaticSweep, shapes: bool) -> serde_json::Value {
    let frames: Vec<serde_json::Value> = sweep
        .shapes
        .iter()
        .zip(&sweep.vectors)
        .map(|(sh, v)| {
            let mut f = json!({
                "field_angle_rad": sh.field_angle,
                "peak_to_peak_m": sh.peak_to_peak(),
                "R_m": v.r,
                "phase_rad": v.phase,
                "rotation_rad": sh.rotation,
                "iterations": sh.iterations,
                "residual": sh.residual,
                "extras": sh.extras.iter().map(|(k, v)| (k.clone(), json!(v))).collect::<serde_json::Map<_, _>>(),
            });
            if shapes {
                f["s_m"] = json!(sh.s);
                f["x_m"] = json!(sh.x);
                f["w_m"] = json!(sh.w);
            }
            f
        })
        .collect();
    let t = &sweep.twc;
    json!({
        "scene": scene.origin,
        "frames": frames,
        "twc": {
            "R_nor": t.r_nor, "epsilon": t.epsilon, "psi": t.psi, "R_e_m": t.r_e,
            "swept_area_m2": t.swept_area, "overlap_area_m2": t.overlap_area,
            "winding": t.winding, "phase_steps_rad": t.phase_steps,
            "phase_sense": format!("{:?}", sweep.sense).to_lowercase(),
        },
        "solver": {
            "formulation": sweep.formulation,
            "method": match sweep.method { StaticsMethod::Newton => "newton", StaticsMethod::SeedRelaxation => "seed-relaxation" },
            "elements": scene.solver.elements,
            "tolerance": scene.solver.tolerance,
            "step_size": sweep.shapes.first().and_then(|s| s.step_size),
            "step_size_bound": sweep.step_size_bound,
            "iterations": sweep.shapes.iter().map(|s| s.iterations).collect::<Vec<_>>(),
            "max_residual": sweep.shapes.iter().map(|s| s.residual).fold(0.0, f64::max),
        },
        "ignored_keys": scene.ignored_by_statics(),
    })
}

pub fn run(args: Args) -> CliResult {
    let scene = Scene::from_file(&args.scene)?;
    magsheet::limits::check_scene(&scene)?;
    if args.verbose {
        for k in scene.ignored_by_statics() {
            eprintln!("note: key `{k}` is not used by a statics run");
        }
    }
    if let Some(path) = &args.output {
        // Refuse an existing output before the sweep, not after it.
        magsheet::io::hdf5::ResultWriter::check_target(path, args.force)?;
    }
    let sweep = StaticsProblem::new(&scene)?.sweep()?;
    if let Some(path) = &args.output {
        write_hdf5(path, &scene, &sweep, args.force)?;
        eprintln!("wrote {}", path.display());
    }
    if let Some(dir) = &args.plot {
        write_plots(dir, &scene, &sweep)?;
        eprintln!("wrote plots into {}", dir.display());
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&sweep_json(&scene, &sweep, args.shapes))?
        );
        return Ok(());
    }
    println!(
        "{}: {} statics ({}), {} elements",
        scene.origin,
        sweep.formulation,
        match sweep.method {
            StaticsMethod::Newton => "Newton",
            StaticsMethod::SeedRelaxation => "seed Algorithm 1",
        },
        scene.solver.elements
    );
    println!(
        "{:>10} {:>14} {:>10} {:>11} {:>6}",
        "field deg", "peak-peak um", "R um", "phase deg", "iter"
    );
    for (sh, v) in sweep.shapes.iter().zip(&sweep.vectors) {
        println!(
            "{:>10.1} {:>14.2} {:>10.2} {:>11.2} {:>6}",
            sh.field_angle.to_degrees(),
            sh.peak_to_peak() * 1e6,
            v.r * 1e6,
            v.phase.to_degrees(),
            sh.iterations
        );
    }
    let t = &sweep.twc;
    println!(
        "TWC: R_nor {:.4}  epsilon {:.4}  psi {:.4}  R_e {:.2} um  (phase sense {:?}, winding {:.2})",
        t.r_nor,
        t.epsilon,
        t.psi,
        t.r_e * 1e6,
        sweep.sense,
        t.winding
    );
    Ok(())
}

/// The sweep as an HDF5 result (CONTRACTS.md 5): one frame per field direction (time 0),
/// TWC series and summary, solver information.
fn write_hdf5(
    path: &std::path::Path,
    scene: &Scene,
    sweep: &StaticSweep,
    force: bool,
) -> CliResult {
    use magsheet::io::hdf5::{Frame, Provenance, ResultWriter, RunKind};
    let mut w = ResultWriter::create(path, RunKind::Statics, force)?;
    let resolved = scene.resolved_json();
    w.write_provenance(&Provenance {
        scene_text: &scene.text,
        scene_origin: &scene.origin,
        resolved: &resolved,
        command_line: std::env::args().collect::<Vec<_>>().join(" "),
    })?;
    if let Some(first) = sweep.shapes.first() {
        w.write_mesh(&first.s)?;
    }
    for sh in &sweep.shapes {
        w.append_frame(&Frame {
            time: 0.0,
            field_angle: sh.field_angle,
            x: &sh.x,
            z: &sh.w,
            theta: &sh.theta,
        })?;
    }
    let r: Vec<f64> = sweep.vectors.iter().map(|v| v.r).collect();
    let ph: Vec<f64> = sweep.vectors.iter().map(|v| v.phase).collect();
    let p2p: Vec<f64> = sweep.shapes.iter().map(|s| s.peak_to_peak()).collect();
    w.write_series("analysis", "twc_r", &r, "m")?;
    w.write_series("analysis", "twc_phase", &ph, "rad")?;
    w.write_series("analysis", "peak_to_peak", &p2p, "m")?;
    w.write_scalar("analysis", "R_nor", sweep.twc.r_nor, "1")?;
    w.write_scalar("analysis", "epsilon", sweep.twc.epsilon, "1")?;
    w.write_scalar("analysis", "psi", sweep.twc.psi, "1")?;
    w.write_scalar("analysis", "R_e", sweep.twc.r_e, "m")?;
    let summary = sweep_json(scene, sweep, false);
    w.write_json("analysis", "statics_summary", &summary)?;
    w.write_json("solver", "statics", &summary["solver"])?;
    w.finish()?;
    Ok(())
}

/// Fig. 7-like shapes per direction and the Fig. 8-like TWC polar plot.
fn write_plots(dir: &std::path::Path, scene: &Scene, sweep: &StaticSweep) -> CliResult {
    use magsheet::io::plot::{plot_polar, plot_shapes, Curve};
    std::fs::create_dir_all(dir)?;
    let curves: Vec<Curve> = sweep
        .shapes
        .iter()
        .map(|sh| Curve {
            label: format!("{:.0} deg", sh.field_angle.to_degrees()),
            x: sh.x.clone(),
            y: sh.w.clone(),
        })
        .collect();
    plot_shapes(
        &dir.join("statics_shapes.png"),
        &format!("{}: equilibrium shapes", scene.origin),
        &curves,
    )?;
    let pts: Vec<(f64, f64)> = sweep.vectors.iter().map(|v| (v.r, v.phase)).collect();
    plot_polar(
        &dir.join("statics_twc_polar.png"),
        &format!("TWC vectors (R_e {:.1} um)", sweep.twc.r_e * 1e6),
        &pts,
        Some(sweep.twc.r_e),
    )?;
    Ok(())
}
