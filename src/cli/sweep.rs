//! `magsheet sweep SWEEP.toml [--json] [-o FILE.h5] [--shard i/n] [--force] [--jobs N]`: a grid
//! over dotted scene keys run in parallel (issue 7; file format in
//! `magsheet::study::sweep_spec`). Writes the HDF5 points table, a CSV summary beside it and
//! (for a whole sweep, not a shard) the PNG figures beside it; `--json` prints one object per
//! point on stdout. Progress and ETA on stderr. An interrupted sweep (SIGINT/SIGTERM) stops
//! starting points, reports how many finished and writes nothing.
use std::path::{Path, PathBuf};

use magsheet::io::interrupt;
use magsheet::scene::Scene;
use magsheet::study::sweep_plot::plot_sweep;
use magsheet::study::sweep_result::{SweepDefinition, SweepResult};
use magsheet::study::sweep_run::run_points;
use magsheet::study::sweep_spec::{Shard, SweepSpec};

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
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    pub jobs: usize,
    /// Do not write the PNG figures.
    #[arg(long)]
    pub no_plots: bool,
}

pub fn run(args: Args) -> CliResult {
    interrupt::install();
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let spec = SweepSpec::from_file(&args.sweep)?;
    let points = spec.points(shard);
    // Every point's scene is validated before anything runs: a bad key or value stops here.
    let runs: Vec<(_, Scene)> = points
        .into_iter()
        .map(|p| spec.scene(&p).map(|s| (p, s)))
        .collect::<Result<_, _>>()?;
    let stem = args
        .sweep
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "sweep".into());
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
    if !args.force {
        // Checked before the runs (the writer checks again at the end).
        let partial = magsheet::io::hdf5::partial_path(&h5);
        for p in [&h5, &partial, &csv] {
            if p.exists() {
                return Err(format!(
                    "output file {} already exists (use --force to overwrite it)",
                    p.display()
                )
                .into());
            }
        }
    }
    let base = Scene::from_toml_str(&spec.scene_text, &spec.scene_path.display().to_string())?;
    eprintln!(
        "sweep {} ({}): {} of {} points{}, {} worker threads",
        spec.origin,
        spec.hash(),
        runs.len(),
        spec.point_count(),
        shard
            .map(|s| format!(" (shard {}/{})", s.index, s.count))
            .unwrap_or_default(),
        if args.jobs == 0 {
            rayon::current_num_threads()
        } else {
            args.jobs
        }
    );
    let started = std::time::SystemTime::now();
    let outcomes = run_points(&runs, args.jobs, true, &interrupt::requested)?;
    let result = SweepResult {
        definition: SweepDefinition::new(&spec, shard),
        points: outcomes,
    };
    let written = result.write_hdf5(
        &h5,
        args.force,
        &spec.scene_text,
        &base.resolved_json(),
        std::env::args().collect::<Vec<_>>().join(" "),
        Some(started),
    )?;
    result.write_csv(&csv)?;
    let mut plots = Vec::new();
    if shard.is_none() && !args.no_plots {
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
        plots = plot_sweep(&result, dir, &h5_stem)?;
    }
    report(&result, args.json, &written, &csv, &plots)
}

/// Prints the `--json` array or the human table, and where the files went (stderr with --json).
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
    for n in notes {
        if json {
            eprintln!("{n}");
        } else {
            println!("{n}");
        }
    }
    Ok(())
}
