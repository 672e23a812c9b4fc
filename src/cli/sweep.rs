//! `magsheet sweep SWEEP.toml [--json] [-o FILE.h5] [--shard i/n] [--force] [--jobs N]`: a grid
//! over dotted scene keys run in parallel (file format in
//! `magsheet::scene::sweep_spec`). Writes the HDF5 points table, a CSV summary beside it and
//! (for a whole sweep, not a shard) the PNG figures beside it; `--json` prints one object per
//! point on stdout. Progress and ETA on stderr.
//!
//! Points are streamed as they finish to `<file>.h5.partial` (one record per point, flushed at
//! once) and `<file>.csv.partial`; only a finished sweep gets the final names. An interrupted
//! sweep (SIGINT/SIGTERM/SIGHUP) stops starting points, marks the partial file incomplete and
//! exits 128 + the signal number; a SIGKILL loses only the points in flight. `--resume` continues
//! the partial files of the same sweep (same hash of the sweep and scene text, same shard),
//! running only the points they lack.
use std::path::{Path, PathBuf};

use magsheet::io::interrupt;
use magsheet::results::sweep::{SweepDefinition, SweepResult, SweepStream};
use magsheet::scene::sweep_spec::{Shard, SweepPoint, SweepSpec, SweepSpecError};
use magsheet::scene::Scene;
use magsheet::study::sweep_plot::plot_sweep;
use magsheet::study::sweep_run::run_points;

use super::CliResult;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Sweep file (TOML): `scene = "..."` and a [grid] of dotted scene keys.
    pub sweep: PathBuf,
    /// Print a JSON array, one object per point, on stdout.
    #[arg(long)]
    pub json: bool,
    /// HDF5 result file (overrides [output] file; default: the sweep file's name with .h5 in
    /// the working directory, plus `.shard-i-of-n` for a shard).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Run only slice i of n (1 <= i <= n): the points k with k mod n = i - 1.
    #[arg(long)]
    pub shard: Option<String>,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
    /// Worker threads (default and 0: one per core; at most 4 per core, more is refused).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Continue an interrupted run of this sweep from its `.partial` files: only the points they
    /// lack are run (refused when the partial holds another sweep or shard).
    #[arg(long, conflicts_with = "force")]
    pub resume: bool,
    /// Do not write the PNG figures.
    #[arg(long)]
    pub no_plots: bool,
    /// No progress bar (it is shown only when stderr is a terminal).
    #[arg(short, long)]
    pub quiet: bool,
    /// Change a scene key (`section.key=value`, units allowed: `field.magnitude=9 mT`,
    /// `solver.periods=2`); repeatable, applied in order.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

pub fn run(args: Args) -> CliResult {
    interrupt::install();
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let spec = load_spec(&args)?;
    let runs = validated_runs(&spec, shard)?;
    let stem = args
        .sweep
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "sweep".into());
    let (h5, csv) = output_paths(&args, &spec, shard, &stem);
    magsheet::limits::worker_threads("--jobs", args.jobs)?;
    let mut stream = open_stream(&args, &spec, shard, &h5, &csv)?;
    let done = stream.done();
    let planned = runs.len();
    let todo: Vec<_> = runs
        .into_iter()
        .filter(|(p, _)| !done.contains(&p.index))
        .collect();
    announce(&args, &spec, shard, todo.len(), done.len());
    let progress = magsheet::progress::visible(args.quiet);
    let outcome = run_points(
        &todo,
        args.jobs,
        progress,
        &interrupt::requested,
        &mut |p| stream.record(p).map_err(|e| magsheet::error_chain(&e)),
    );
    if let Err(e) = outcome {
        let reason = format!(
            "{e} of this run; {} of {planned} points finished and kept",
            stream.finished()
        );
        let partial = stream.abandon(&reason)?;
        eprintln!(
            "finished points kept in {} and {}; `magsheet sweep {} --resume` runs the rest",
            partial.display(),
            magsheet::io::hdf5::partial_path(&csv).display(),
            args.sweep.display()
        );
        return Err(e.into());
    }
    let (result, written, csv) = stream.finish()?;
    let plots = if shard.is_none() && !args.no_plots {
        figures(&result, &written, stem)?
    } else {
        Vec::new()
    };
    report(&result, args.json, &written, &csv, &plots)
}

/// The sweep file with the `--set` values applied to its base scene.
fn load_spec(args: &Args) -> Result<SweepSpec, Box<dyn std::error::Error>> {
    load_spec_with(&args.sweep, &args.set)
}

/// The sweep file `path` with the `--set` values `sets` applied to its base scene.
pub(super) fn load_spec_with(
    path: &Path,
    sets: &[String],
) -> Result<SweepSpec, Box<dyn std::error::Error>> {
    let mut spec = SweepSpec::from_file(path)?;
    if !sets.is_empty() {
        let values = sets
            .iter()
            .map(|s| magsheet::scene::overrides::parse_assignment(s))
            .collect::<Result<Vec<_>, String>>()?;
        spec.set_base_values(&values)?;
        // A bad key or value a --set gave is that argument's fault, not the first point's.
        let first = (spec.point_count() > 0).then(|| spec.scene(&spec.point(0)));
        if let Some(Err(SweepSpecError::Scene { source, .. })) = first {
            if super::set_culprit(&source, sets, &values).is_some() {
                return Err(super::blame_set_argument(*source, sets, &values).into());
            }
        }
    }
    Ok(spec)
}

/// Every point of the shard with its scene, all validated (and within the memory limits)
/// before anything runs: a bad key or value stops here.
pub(super) fn validated_runs(
    spec: &SweepSpec,
    shard: Option<Shard>,
) -> Result<Vec<(SweepPoint, Scene)>, Box<dyn std::error::Error>> {
    // Each point holds its scene (table and text) and its outcome while the sweep runs.
    magsheet::limits::check(
        &spec.origin,
        "[grid]",
        format!("{} points", spec.point_count()),
        "the points' scenes and outcomes (about 16 kB a point)",
        spec.point_count() as f64 * 16e3,
    )?;
    let total = spec.point_count();
    // Building a scene takes about half a millisecond: a grid this large is minutes of it, said
    // at once (not a silent wait), each point made only when its turn comes, and stopped by a
    // signal within one scene.
    if total >= MANY_POINTS {
        eprintln!(
            "{}: validating the scenes of {total} points before any run (Ctrl-C stops it)",
            spec.origin
        );
    }
    let mut runs = Vec::new();
    for k in (0..total).filter(|&k| shard.is_none_or(|s| s.contains(k))) {
        if interrupt::requested() {
            return Err(format!(
                "{}: interrupted while validating the points' scenes ({k} of {total} done): \
                 nothing was run or written",
                spec.origin
            )
            .into());
        }
        let p = spec.point(k);
        let scene = spec.scene(&p)?;
        magsheet::limits::check_scene(&scene)?;
        runs.push((p, scene));
    }
    Ok(runs)
}

/// A grid of at least this many points is announced before its scenes are validated.
const MANY_POINTS: usize = 10_000;

/// The HDF5 file (`-o`, else `[output] file`, else `<stem>.h5` or its shard name) and the CSV
/// file (`[output] csv` of a whole sweep, else beside the HDF5 file).
fn output_paths(
    args: &Args,
    spec: &SweepSpec,
    shard: Option<Shard>,
    stem: &str,
) -> (PathBuf, PathBuf) {
    let h5 = args
        .output
        .clone()
        .or(spec.output_file.clone())
        .unwrap_or_else(|| {
            PathBuf::from(match shard {
                Some(s) => format!("{stem}.shard-{}-of-{}.h5", s.index, s.count),
                None => format!("{stem}.h5"),
            })
        });
    let csv = match (&args.output, &spec.output_csv) {
        (None, Some(c)) if shard.is_none() => c.clone(),
        _ => h5.with_extension("csv"),
    };
    (h5, csv)
}

/// The partial result files: resumed (`--resume`) or new, with the sweep's provenance.
fn open_stream(
    args: &Args,
    spec: &SweepSpec,
    shard: Option<Shard>,
    h5: &Path,
    csv: &Path,
) -> Result<SweepStream, Box<dyn std::error::Error>> {
    let base = Scene::from_toml_str(&spec.scene_text, &spec.scene_path.display().to_string())?;
    let definition = SweepDefinition::new(spec, shard);
    let command_line = magsheet::results::process_command_line();
    Ok(if args.resume {
        SweepStream::resume(h5, csv, definition)?
    } else {
        SweepStream::create(
            h5,
            csv,
            args.force,
            definition,
            &spec.scene_text,
            &magsheet::assemble::resolved::resolved_parameters(&base),
            command_line,
        )?
    })
}

/// The line on stderr saying what runs: points to do, shard, resumed points, threads.
fn announce(args: &Args, spec: &SweepSpec, shard: Option<Shard>, todo: usize, done: usize) {
    eprintln!(
        "sweep {} ({}): {} of {} points{}{}, {} worker threads",
        spec.origin,
        spec.hash(),
        todo,
        spec.point_count(),
        shard
            .map(|s| format!(" (shard {}/{})", s.index, s.count))
            .unwrap_or_default(),
        if args.resume {
            format!(" ({done} done before, resumed)")
        } else {
            String::new()
        },
        if args.jobs == 0 {
            rayon::current_num_threads()
        } else {
            args.jobs
        }
    );
}

/// The sweep's PNG figures beside the written HDF5 file, named after it.
fn figures(
    result: &SweepResult,
    written: &Path,
    stem: String,
) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let dir = written.parent().unwrap_or(Path::new("."));
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let h5_stem = written
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or(stem);
    Ok(plot_sweep(result, dir, &h5_stem)?)
}

/// Prints the `--json` array or the human table on stdout, and where the files went on stderr.
pub fn report(
    result: &SweepResult,
    json: bool,
    h5: &Path,
    csv: &Path,
    plots: &[PathBuf],
) -> CliResult {
    let failed = result.points.iter().filter(|p| p.error.is_some()).count();
    if json {
        let arr: Vec<_> = result.points.iter().map(|p| p.to_json()).collect();
        println!("{}", serde_json::to_string_pretty(&arr)?);
    } else {
        let keys = &result.definition.keys;
        println!(
            "{:>5}  {}  {:>14}  {:>12}  {:>8}  {:>6}  {:>8}",
            "point",
            keys.iter().map(|k| format!("{k:>22}")).collect::<String>(),
            "speed (mm/s)",
            "thrust_x (N)",
            "periodic",
            "steps",
            "wall_s"
        );
        for p in &result.points {
            let vals: String = keys
                .iter()
                .map(|k| {
                    let v = match p.values.get(k) {
                        Some(serde_json::Value::String(s)) => s.clone(),
                        Some(v) => v.to_string(),
                        None => String::new(),
                    };
                    format!("{v:>22}")
                })
                .collect();
            let num = |v: Option<f64>, scale: f64, prec: usize| {
                v.map(|x| format!("{:.*}", prec, x * scale))
                    .unwrap_or_else(|| "-".into())
            };
            println!(
                "{:>5}  {vals}  {:>14}  {:>12}  {:>8}  {:>6}  {:>8.3}{}",
                p.index,
                // A sheet on a fixed frame does not swim: its number is the thrust.
                if p.thrust_n.is_some() {
                    "-".into()
                } else {
                    num(p.swim_speed_m_s, 1e3, 4)
                },
                p.thrust_n
                    .map(|t| format!("{:.3e}", t[0]))
                    .unwrap_or_else(|| "-".into()),
                p.periodic_from_period
                    .map(|v| format!("from {v}"))
                    .unwrap_or_else(|| "no".into()),
                p.steps.map(|s| s.to_string()).unwrap_or_else(|| "-".into()),
                p.wall_s,
                p.error
                    .as_ref()
                    .map(|e| format!("  FAILED: {e}"))
                    .unwrap_or_default()
            );
        }
    }
    let missing = result.missing();
    let mut notes = vec![format!(
        "{} points, {failed} failed{}; results in {} and {}",
        result.points.len(),
        if missing.is_empty() {
            String::new()
        } else {
            format!(
                ", {} of {} grid points not in this file",
                missing.len(),
                result.definition.point_count
            )
        },
        h5.display(),
        csv.display()
    )];
    for p in plots {
        notes.push(format!("figure {}", p.display()));
    }
    // Where the files went: a note beside the results, on stderr (stdout is the table or JSON).
    for n in notes {
        eprintln!("{n}");
    }
    Ok(())
}
