//! `magsheet track SCENE [--json] [-o F.h5] [--png PREFIX] [--force]`: closed-loop path following
//! of a floating sheet (seed 3.1.6, Fig. 9) along the scene's `[path]` waypoints, with the model
//! of [`magsheet::study::track`]: a speed and steering table U(B_a), K(B_a) from dynamics runs
//! of the scene, then the heading and position equations under the proportional controller.
//!
//! Prints the table, the time to complete and the deviation from the path (mean and largest);
//! `--json` prints `time_s`, `x_m`, `y_m`, `heading_rad`, `speed_m_s` (per camera reading),
//! `max_deviation_m`, `mean_deviation_m`, `completed`, and besides them `deviation_m`,
//! `segment_start_s`, `time_to_complete_s`, `stopped_because`, `time_constant_s` and
//! `speed_table`. `--png PREFIX` writes `PREFIX_path.png` (path and centroids),
//! `PREFIX_speed.png` and `PREFIX_deviation.png` (against time, segment starts marked), each with
//! its SVG. `-o F.h5` writes the trajectory and the table (`run_kind = "track"`).
use std::path::PathBuf;

use magsheet::analysis::track::Track;
use magsheet::io::hdf5::ResultWriter;
use magsheet::io::interrupt;
use magsheet::io::output_file::check_new_files;
use magsheet::io::plot::{svg_path, Curve, LineChart};
use magsheet::results::process_command_line;
use magsheet::results::track::TrackResult;
use magsheet::scene::path::PathSpec;
use magsheet::study::track::{path_of, speed_table_fields, track_scene, TrackStudy};

use super::CliResult;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scene file (TOML) with a [path] section.
    pub scene: PathBuf,
    /// Print the results as JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the trajectory and the speed table to this HDF5 file.
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Write PREFIX_path.png, PREFIX_speed.png and PREFIX_deviation.png (and SVGs).
    #[arg(long, value_name = "PREFIX")]
    pub png: Option<String>,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub sets: super::SceneSets,
}

fn figure_paths(prefix: &str) -> [PathBuf; 3] {
    ["path", "speed", "deviation"].map(|n| PathBuf::from(format!("{prefix}_{n}.png")))
}

pub fn run(args: Args) -> CliResult {
    interrupt::install();
    let scene = super::load_scene(&args.scene, &args.sets.set)?;
    let spec = path_of(&scene)?;
    // Every output checked before any work.
    let figures = args.png.as_deref().map(figure_paths);
    let mut targets: Vec<PathBuf> = Vec::new();
    if let Some(f) = &figures {
        for p in f {
            targets.push(p.clone());
            targets.push(svg_path(p));
        }
    }
    check_new_files(targets.iter().map(PathBuf::as_path), args.force)?;
    if let Some(o) = &args.output {
        ResultWriter::check_target(o, args.force)?;
    }

    eprintln!(
        "speed table: {} dynamics runs of {} ...",
        speed_table_fields(&scene, &spec).len(),
        scene.origin
    );
    let study = track_scene(&scene, spec, &interrupt::requested)?;
    let TrackStudy {
        spec,
        table,
        track,
        time_constant: tau,
    } = &study;
    let tau = *tau;

    if let Some(o) = &args.output {
        let file = TrackResult {
            scene: &scene,
            track,
            table,
            time_constant: tau,
        };
        file.write_hdf5(o, args.force, process_command_line())?;
    }
    if let Some(f) = &figures {
        plot(f, spec, track)?;
    }
    let done_at = study.time_to_complete();
    if args.json {
        println!("{}", study.to_json());
    } else {
        println!("speed table ({}):", scene.origin);
        println!(
            "{:>8} {:>12} {:>12} {:>10} {:>8}",
            "B_a mT", "U mm/s", "K N m", "tau s", "wall s"
        );
        for p in &table.points {
            println!(
                "{:>8.3} {:>12.5} {:>12.4e} {:>10.3} {:>8.2}",
                p.field * 1e3,
                p.speed * 1e3,
                p.stiffness,
                table.drag / p.stiffness,
                p.wall_s
            );
        }
        println!("yaw drag D = {:.4e} N m s", table.drag);
        match done_at {
            Some(t) => println!("path completed in {t:.2} s"),
            None => println!("path not completed: {}", track.stopped_because),
        }
        println!(
            "deviation from the path: mean {:.4} mm, largest {:.4} mm",
            track.mean_deviation() * 1e3,
            track.max_deviation() * 1e3
        );
        if let Some(f) = &figures {
            for p in f {
                eprintln!("wrote {}", p.display());
            }
        }
    }
    if !track.completed {
        return Err(format!("{}: {}", scene.origin, track.stopped_because).into());
    }
    Ok(())
}

/// Vertical grey lines at the segment starts (after the first), spanning `lo..hi`.
fn segment_marks(track: &Track, lo: f64, hi: f64) -> Vec<Curve> {
    track.segment_start[1..]
        .iter()
        .map(|&t| Curve {
            label: String::new(),
            x: vec![t, t],
            y: vec![lo, hi],
        })
        .collect()
}

fn plot(
    paths: &[PathBuf; 3],
    spec: &PathSpec,
    track: &Track,
) -> Result<(), Box<dyn std::error::Error>> {
    let grey = plotters::style::RGBColor(150, 150, 150);
    let blue = plotters::style::RGBColor(31, 119, 180);
    let red = plotters::style::RGBColor(214, 39, 40);
    // (a) the path and the centroids.
    let path = Curve {
        label: "path".into(),
        x: spec.waypoints.iter().map(|p| p[0]).collect(),
        y: spec.waypoints.iter().map(|p| p[1]).collect(),
    };
    let centroid = Curve {
        label: "centroid".into(),
        x: track.x.clone(),
        y: track.y.clone(),
    };
    LineChart {
        scale: (1e3, 1e3),
        equal_aspect: true,
        colours: Some(vec![grey, red]),
        notes: vec![format!(
            "centroid at {:.0} Hz camera readings; {} segments",
            spec.camera_rate,
            spec.waypoints.len() - 1
        )],
        ..LineChart::new("Path following: path and centroid", "x (mm)", "y (mm)")
    }
    .draw(&paths[0], &[path, centroid])?;
    // (b) speed and (c) deviation against time.
    for (k, values, title, label, scale) in [
        (1, &track.speed, "Swimming speed", "speed (mm/s)", 1e3),
        (
            2,
            &track.deviation,
            "Deviation from the path",
            "deviation (mm)",
            1e3,
        ),
    ] {
        let hi = values.iter().copied().fold(0.0, f64::max);
        let mut curves = vec![Curve {
            label: label.split(' ').next().unwrap_or("").into(),
            x: track.time.clone(),
            y: values.clone(),
        }];
        let marks = segment_marks(track, 0.0, hi);
        let n = marks.len();
        curves.extend(marks);
        let mut colours = vec![blue];
        colours.extend(std::iter::repeat_n(grey, n));
        LineChart {
            scale: (1.0, scale),
            colours: Some(colours),
            notes: vec!["grey lines: a new segment begins".into()],
            ..LineChart::new(title, "time (s)", label)
        }
        .draw(&paths[k], &curves)?;
    }
    Ok(())
}
