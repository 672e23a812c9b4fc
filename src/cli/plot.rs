//! `magsheet plot FILE [--out DIR] [--json]`: PNG figures of a result file (shapes; for dynamics
//! z(s) snapshots; the TWC polar plot when the file has TWC vectors).
use std::path::PathBuf;

use magsheet::io::figures::plot_result;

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
    let written = plot_result(&args.file, &dir)?;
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
