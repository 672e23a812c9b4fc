//! `magsheet mill SCENE [--json] [--png F] [--force]`: the two-swimmer mill (seed 3.2.3,
//! Fig. S5) with the model of [`magsheet::study::mill`]: per field frequency of `[mill]
//! frequencies`, one dynamics run of the framed swimmer (its thrust on the held frame), then the
//! torque balance of the beam on its needle.
//!
//! Prints, per frequency, the thrust, the beam's angular velocity, its tip Reynolds number and
//! the shares of the drag law; `--json` prints `frequencies_Hz`, `angular_velocity_rad_s` and
//! besides them `thrust_N`, `reynolds`, `drag_parts_N_m` (`[linear, skin, form]` per frequency),
//! `shape_error`, `periods` (the periods each swimmer run lasted: it ends once periodic) and
//! `sense`. `--png F` draws the angular velocity against the frequency (and its
//! SVG).
use std::path::PathBuf;

use magsheet::io::interrupt;
use magsheet::io::output_file::check_new_files;
use magsheet::io::plot::{svg_path, Curve, LineChart};
use magsheet::names::Named;
use magsheet::study::mill::{compute, field_sense, mill_of, to_json};

use super::CliResult;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scene file (TOML) with a [mill] section.
    pub scene: PathBuf,
    /// Print the results as JSON on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write the angular velocity against the frequency to this PNG (and its SVG).
    #[arg(long, value_name = "F.png")]
    pub png: Option<PathBuf>,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub sets: super::SceneSets,
}

pub fn run(args: Args) -> CliResult {
    interrupt::install();
    let scene = super::load_scene(&args.scene, &args.sets.set)?;
    let spec = mill_of(&scene)?;
    if let Some(p) = &args.png {
        check_new_files([p.as_path(), svg_path(p).as_path()], args.force)?;
    }
    let sense = field_sense(&scene);
    eprintln!(
        "mill: {} dynamics runs of {} ...",
        spec.frequencies.len(),
        scene.origin
    );
    let (points, warnings) = compute(&scene, &spec, &interrupt::requested)?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    if let Some(p) = &args.png {
        let curve = Curve {
            label: format!("field {sense}"),
            x: points.iter().map(|q| q.frequency).collect(),
            y: points.iter().map(|q| q.angular_velocity).collect(),
        };
        let f = scene.field.magnitude * 1e3;
        LineChart {
            notes: vec![
                format!(
                    "{f:.0} mT rotating field; beam {:.0} mm; fluid model \"{}\"",
                    spec.beam_length * 1e3,
                    scene.fluid.model.name()
                ),
                "positive: counter-clockwise seen from above".into(),
            ],
            scale: (1.0, 1e3),
            ..LineChart::new(
                "Two-swimmer mill: beam angular velocity",
                "field frequency (Hz)",
                "angular velocity (mrad/s)",
            )
        }
        .draw(p, &[curve])?;
    }
    if args.json {
        println!("{}", to_json(&scene, &points, &warnings));
    } else {
        println!("mill of {} (field {sense}):", scene.origin);
        println!(
            "{:>8} {:>12} {:>12} {:>9} {:>24}",
            "f Hz", "thrust N", "Omega rad/s", "Re tip", "drag lin/skin/form %"
        );
        for q in &points {
            let total: f64 = q.drag_parts.iter().sum();
            let pc = q.drag_parts.map(|v| 100.0 * v / total);
            println!(
                "{:>8.2} {:>12.4e} {:>12.5} {:>9.2} {:>8.0}/{:>4.0}/{:>4.0}",
                q.frequency, q.thrust, q.angular_velocity, q.reynolds, pc[0], pc[1], pc[2]
            );
        }
        if let Some(p) = &args.png {
            eprintln!("wrote {}", p.display());
        }
    }
    Ok(())
}
