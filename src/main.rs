//! The `magsheet` command line. Each subcommand lives in its own file under `src/cli/`; this file
//! only dispatches and reports errors (the error's chain of causes, no backtrace).
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cli;

#[derive(Parser)]
#[command(
    name = "magsheet",
    version,
    about = "Simulate millimetre-scale soft magnetic swimming sheets",
    long_about = "Simulate millimetre-scale soft magnetic swimming sheets: elastomer sheets with a \
                  sinusoidal magnetization that a rotating uniform field bends into a travelling \
                  wave. Without a subcommand, runs the built-in default scene."
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Print version, linked libraries and build information.
    Info,
    /// Write the flat reference surface grid of a sheet as a Gmsh MSH 2.2 file.
    Mesh(cli::mesh::Args),
    /// Resistance of the flat sheet under the nonlocal fluid models, side by side.
    CompareFluids(cli::compare_fluids::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Info) | None => cli::info::run(),
        Some(Command::Mesh(args)) => cli::mesh::run(args),
        Some(Command::CompareFluids(args)) => cli::compare_fluids::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            cli::report_error(e.as_ref());
            ExitCode::FAILURE
        }
    }
}
