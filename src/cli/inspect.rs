//! `magsheet inspect FILE [--json]`: summary of a result file (complete or `.partial`).
use std::io::Write as _;
use std::path::PathBuf;

use magsheet::io::inspect::inspect;

use super::CliResult;

#[derive(clap::Args)]
pub struct Args {
    /// Result file (HDF5) written by statics, run/dynamics or a sweep.
    pub file: PathBuf,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> CliResult {
    let summary = inspect(&args.file)?;
    let text = if args.json {
        serde_json::to_string_pretty(&summary.to_json())? + "\n"
    } else {
        summary.to_text()
    };
    // A reader that stops early (`| head`) is not an error.
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        other => Ok(other?),
    }
}
