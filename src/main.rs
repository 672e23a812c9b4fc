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
    /// Transient dynamics of a scene (IDA): swim speed, thrust, TWC, regime numbers.
    /// Without a subcommand, `magsheet` runs this on the built-in default scene.
    Run(cli::run::Args),
    /// Equilibrium shapes per field direction and their TWC analysis.
    Statics(cli::statics::Args),
    /// The seed's Table 1 recomputed beside the seed's values.
    Table1(cli::table1::Args),
    /// Young-Laplace meniscus table and its linear fit against the seed's Eq. 16.
    Meniscus(cli::meniscus::Args),
    /// Stray field of the programmed sheet on a plane (seed Fig. 3).
    Field(cli::field::Args),
    /// Young's modulus from a force-displacement record (seed Eq. S5).
    Modulus(cli::modulus::Args),
    /// Summarise a result file (HDF5): kind, complete flag, provenance, frames, analysis.
    Inspect(cli::inspect::Args),
    /// Make the PNG figures of a result file.
    Plot(cli::plot::Args),
    /// Write the flat reference surface grid of a sheet as a Gmsh MSH 2.2 file.
    Mesh(cli::mesh::Args),
    /// Resistance of the flat sheet under the nonlocal fluid models, side by side.
    CompareFluids(cli::compare_fluids::Args),
    /// Print version, linked libraries and build information.
    Info,
    /// Mesh and tolerance convergence of a dynamics scene (error against wall time).
    Convergence(cli::convergence::Args),
    /// A grid of runs over dotted scene keys, in parallel: HDF5 points table, CSV, figures.
    Sweep(cli::sweep::Args),
    /// Frequency response of a sheet in an oscillating field: tip amplitude and phase per
    /// frequency, fitted resonance frequency and quality factor.
    Response(cli::response::Args),
    /// Join the shard results of one sweep (`sweep --shard i/n`) into one result.
    Merge(cli::merge::Args),
}

/// `magsheet ... | head` closes stdout early: Rust's print macros then panic with EPIPE. Exit
/// quietly with the shell's SIGPIPE status instead of printing a panic message.
fn quiet_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let msg = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if msg.contains("failed printing to stdout") && msg.contains("Broken pipe") {
            std::process::exit(141);
        }
        default(info);
    }));
}

fn main() -> ExitCode {
    quiet_broken_pipe();
    let cli = Cli::parse();
    let result = match cli.command {
        None => cli::run::run(cli::run::Args::default()),
        Some(Command::Run(a)) => cli::run::run(a),
        Some(Command::Response(a)) => cli::response::run(a),
        Some(Command::Info) => cli::info::run(),
        Some(Command::Statics(a)) => cli::statics::run(a),
        Some(Command::Table1(a)) => cli::table1::run(a),
        Some(Command::Meniscus(a)) => cli::meniscus::run(a),
        Some(Command::Field(a)) => cli::field::run(a),
        Some(Command::Modulus(a)) => cli::modulus::run(a),
        Some(Command::Inspect(a)) => cli::inspect::run(a),
        Some(Command::Plot(a)) => cli::plot::run(a),
        Some(Command::Mesh(a)) => cli::mesh::run(a),
        Some(Command::CompareFluids(a)) => cli::compare_fluids::run(a),
        Some(Command::Convergence(a)) => cli::convergence::run(a),
        Some(Command::Sweep(a)) => cli::sweep::run(a),
        Some(Command::Merge(a)) => cli::merge::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            cli::report_error(e.as_ref());
            ExitCode::FAILURE
        }
    }
}
