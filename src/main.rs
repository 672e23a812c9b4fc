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
    /// Equilibrium shapes per field direction and their TWC analysis.
    Statics(cli::statics::Args),
    /// The seed's Table 1 recomputed beside the seed's values.
    Table1(cli::table1::Args),
    /// Young-Laplace meniscus table and its linear fit against the seed's Eq. 16.
    Meniscus(cli::meniscus::Args),
    /// Summarise a result file (HDF5): kind, complete flag, provenance, frames, analysis.
    Inspect(cli::inspect::Args),
    /// Make the PNG figures of a result file.
    Plot(cli::plot::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Some(Command::Info) | None => cli::info::run(),
        Some(Command::Statics(a)) => cli::statics::run(a),
        Some(Command::Table1(a)) => cli::table1::run(a),
        Some(Command::Meniscus(a)) => cli::meniscus::run(a),
        Some(Command::Inspect(a)) => cli::inspect::run(a),
        Some(Command::Plot(a)) => cli::plot::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            cli::report_error(e.as_ref());
            ExitCode::FAILURE
        }
    }
}
