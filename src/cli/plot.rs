//! `magsheet plot FILE [--out DIR] [--json]`: PNG figures of a result file (shapes; for dynamics
//! z(s) snapshots; the TWC polar plot when the file has TWC vectors; for a sweep the sweep's
//! figures, as `magsheet sweep` draws them). Track and flow files are drawn by the commands that
//! make them (`track --png`, `flow --png`): for those it says so.
use std::path::{Path, PathBuf};

use magsheet::io::figures::plot_result;
use magsheet::io::hdf5::{ResultFile, RunKind};
use magsheet::results::sweep::SweepResult;
use magsheet::study::sweep_plot::plot_sweep;

use super::CliResult;

#[derive(clap::Args)]
pub struct Args {
    /// Result file (HDF5).
    pub file: PathBuf,
    /// Directory for the PNG files (created if missing; default: the file's directory).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the list of written files as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> CliResult {
    let dir = args.out.clone().unwrap_or_else(|| {
        args.file
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("."))
    });
    let kind = ResultFile::open(&args.file)?.kind();
    let written = match kind {
        RunKind::Sweep => sweep_figures(&args.file, &dir)?,
        RunKind::Track | RunKind::Flow | RunKind::Response => {
            return Err(drawn_elsewhere(&args.file, kind).into())
        }
        RunKind::Statics | RunKind::Dynamics => plot_result(&args.file, &dir)?,
    };
    if args.json {
        let files: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
        println!("{}", serde_json::json!({ "files": files }));
    } else if written.is_empty() {
        println!(
            "{}: nothing to plot (no frames, no TWC data)",
            args.file.display()
        );
    } else {
        for p in &written {
            println!("{}", p.display());
        }
    }
    Ok(())
}

/// The figures `magsheet sweep` draws, from a sweep result file, named after its stem.
fn sweep_figures(file: &Path, dir: &Path) -> Result<Vec<PathBuf>, Box<dyn std::error::Error>> {
    let result = SweepResult::read_hdf5(file)?;
    std::fs::create_dir_all(dir)?;
    let stem = file
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "sweep".into());
    Ok(plot_sweep(&result, dir, &stem)?)
}

/// What a track or flow file is, and which command draws its figures.
fn drawn_elsewhere(file: &Path, kind: RunKind) -> String {
    let (what, command) = match kind {
        RunKind::Track => (
            "a path-following result (`magsheet track`: the trajectory, no frames)",
            "`magsheet track SCENE --png PREFIX`",
        ),
        RunKind::Response => (
            "a frequency-response result (`magsheet response`: one row per drive frequency, no frames)",
            "`magsheet response SCENE --frequencies ... --png F.png`",
        ),
        _ => (
            "a flow-field result (`magsheet flow`: velocities on a plane, no frames)",
            "`magsheet flow RUN.h5 --plane ... --png F.png`",
        ),
    };
    format!(
        "{}: {what}; `magsheet plot` draws statics, dynamics and sweep files: its figures are \
         drawn by {command}",
        file.display()
    )
}
