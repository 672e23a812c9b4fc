//! `magsheet init [--example NAME] [-o FILE] [--force]`: a commented scene with every key, its
//! unit and its default; the example's keys set, the others commented out at their default.
use std::path::PathBuf;

use magsheet::scene::describe;

use super::CliResult;

#[derive(clap::Args)]
pub struct Args {
    /// The scene to start from: default, floating, submerged, underwater-frame, cantilever.
    #[arg(long, default_value = "default", value_name = "NAME")]
    pub example: String,
    /// Write the scene to this file (standard output when absent).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Overwrite an existing output file.
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: Args) -> CliResult {
    let text = describe::example(&args.example)?;
    let scene = describe::init_text(text, &format!("example {}", args.example))?;
    super::write_or_print(args.output.as_deref(), &scene, args.force)
}
