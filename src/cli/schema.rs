//! `magsheet schema [--markdown] [-o FILE] [--force]`: the JSON Schema of scene files (or the key
//! reference in Markdown), generated from the key tables; docs/scene.schema.json and
//! docs/scene.md are its output.
use std::path::PathBuf;

use magsheet::scene::describe;

use super::CliResult;

#[derive(clap::Args)]
pub struct Args {
    /// The key reference (docs/scene.md) instead of the JSON Schema.
    #[arg(long)]
    pub markdown: bool,
    /// Write to this file (standard output when absent).
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Overwrite an existing output file.
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: Args) -> CliResult {
    let text = if args.markdown {
        describe::markdown()
    } else {
        describe::json_schema_text()
    };
    super::write_or_print(args.output.as_deref(), &text, args.force)
}
